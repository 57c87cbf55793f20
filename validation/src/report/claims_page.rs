//! The claims page: each claim of the paper ([`crate::judge::claims`]) across its ladder's
//! rungs: the paper's words and place, the claim's verdict on every rung and the sentence that
//! names where it changes, and each measure's value and verdict on every rung (with the
//! rung's coarser level where it has one) and on the readings.

use super::html::{esc, num, page_head, short};
use crate::judge::claims::{claims, ClaimRow, Reading};
use std::fmt::Write;

/// A reading as a cell: value, verdict, spread, spacing.
fn reading_cell(r: Option<&Reading>) -> String {
    let Some(r) = r else {
        return "–".into();
    };
    let spread = r.spread.map_or(String::new(), |[lo, hi]| {
        format!("<br><small>members {} … {}</small>", num(lo), num(hi))
    });
    let value = if r.value.is_finite() {
        num(r.value)
    } else {
        "–".into()
    };
    let class = r.verdict.split(' ').next().unwrap_or("");
    let dx = if r.dx > 0.0 {
        format!("<br><small>Δx = {} m</small>", short(r.dx))
    } else {
        String::new()
    };
    format!(
        "<a href=\"{0}/index.html\">{1}</a> <span class=\"{2}\">{3}</span>{spread}{dx}",
        esc(&r.case),
        value,
        esc(class),
        esc(&r.verdict)
    )
}

/// A measure's cell on rung `k`: its reading, the coarser level's, and the rung's verdict
/// where it is not the reading's own (the coarser level disagrees).
fn rung_cell(m: &crate::judge::claims::MeasureRow, k: usize) -> String {
    let mut cell = reading_cell(m.rungs[k].as_ref());
    if let Some(c) = &m.coarser[k] {
        let _ = write!(
            cell,
            "<br><small>coarser: {}</small>",
            reading_cell(Some(c))
        );
    }
    let own = m.rungs[k].as_ref().map(|r| r.verdict.as_str());
    if let Some(v) = &m.rung_verdicts[k] {
        if Some(v.as_str()) != own && v != "not run" && v != "diverged" {
            let _ = write!(cell, "<br><span class=\"{0}\">{0}</span>", esc(v));
        }
    }
    cell
}

/// The ladders' rungs, each with its run and change.
fn ladders() -> String {
    let mut h = String::from("<h2>The ladders</h2>\n");
    for l in &claims().ladders {
        let _ = writeln!(
            h,
            "<h3>{} — {}</h3>\n<ol start=\"0\">",
            esc(&l.name),
            esc(&l.what)
        );
        for r in &l.rungs {
            let _ = writeln!(
                h,
                "<li><a href=\"{0}/index.html\">{0}</a>: {1}</li>",
                esc(&r.run),
                esc(&r.change)
            );
        }
        h.push_str("</ol>\n");
        for r in &l.readings {
            let _ = writeln!(
                h,
                "<p>Reading: <a href=\"{0}/index.html\">{0}</a>: {1}</p>",
                esc(&r.run),
                esc(&r.change)
            );
        }
    }
    h
}

/// One claim's table: the measures across the rungs.
fn claim_table(c: &ClaimRow) -> String {
    let n = c.rung_verdicts.len();
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<h3 id=\"{0}\">{0} <span class=\"{1}\">{1}</span> (ladder {2})</h3>\n<p><b>{3}</b> — {4}</p>\n<p>{5}</p>\n<p><small>{6}: “{7}”</small></p>\n<p><small>paper: {8}</small></p>",
        esc(&c.code),
        esc(&c.verdict),
        esc(&c.ladder),
        esc(&c.summary),
        esc(&c.statement),
        esc(&c.place),
        esc(&c.place),
        esc(&c.quote),
        esc(&c.paper)
    );
    h.push_str("<div class=\"scroll\"><table><tr><th>measure</th><th>expected</th>");
    for k in 0..n {
        let _ = write!(h, "<th title=\"{}\">rung {k}</th>", esc(&c.changes[k]));
    }
    for (k, r) in c.reading_changes.iter().enumerate() {
        let _ = write!(h, "<th title=\"{}\">reading {k}</th>", esc(r));
    }
    h.push_str("<th>verdict (the last rung that reads it)</th></tr>\n<tr><td><b>the claim</b></td><td></td>");
    for v in &c.rung_verdicts {
        let _ = write!(h, "<td><span class=\"{0}\">{0}</span></td>", esc(v));
    }
    h.push_str(&"<td></td>".repeat(c.reading_changes.len()));
    let _ = writeln!(
        h,
        "<td><span class=\"{0}\">{0}</span></td></tr>",
        esc(&c.verdict)
    );
    for m in &c.measures {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{} {}</td>",
            esc(&m.check),
            esc(&m.expected),
            esc(if m.unit == "-" { "" } else { &m.unit })
        );
        for k in 0..m.rungs.len() {
            let _ = write!(h, "<td>{}</td>", rung_cell(m, k));
        }
        for r in &m.readings {
            let _ = write!(h, "<td>{}</td>", reading_cell(r.as_ref()));
        }
        let _ = writeln!(
            h,
            "<td><span class=\"{0}\">{0}</span><br><small>{1}</small></td></tr>",
            esc(&m.verdict),
            esc(&m.reason)
        );
    }
    h.push_str("</table></div>\n");
    h
}

/// The claims page.
pub fn page(rows: &[ClaimRow]) -> String {
    let mut h = page_head("The paper's claims");
    h.push_str("<p><a href=\"index.html\">← all cases</a></p>\n<h1>The paper's claims</h1>\n");
    h.push_str("<p>Each claim of Zhang et al. (2022) is judged on a ladder of runs: rung 0 is the paper's scheme as written, each further rung changes one named thing towards the scheme the harness trusts (the last rung), and the sentence under each claim names the rung at which its verdict changes. A claim's verdict on a rung is the worst of its measures' (fail, diverged, inconclusive, unresolved, not run, pass); on a rung with a coarser level a measure is <span class=\"inconclusive\">inconclusive</span> when that level's verdict differs. A run that diverged gives the measures it took before (the force at t = 0); a bubble that broke up or mixed into the liquid leaves the measures on it <span class=\"unresolved\">unresolved</span>. A sweep's measure (over the density ratio) is read on the rung with the sweep only. A claim's verdict on the harness's scheme is the worst of its measures' on the last rung that reads each. Readings test parameters the paper does not state.</p>\n");
    let counts = |v: &str| rows.iter().filter(|c| c.verdict == v).count();
    let _ = writeln!(
        h,
        "<p>{} claims on the harness's scheme: {} pass, {} fail, {} inconclusive, {} unresolved, {} diverged.</p>\n<ul>",
        rows.len(),
        counts("pass"),
        counts("fail"),
        counts("inconclusive"),
        counts("unresolved"),
        counts("diverged")
    );
    for c in rows {
        let _ = writeln!(
            h,
            "<li><a href=\"#{0}\">{0}</a> <span class=\"{1}\">{1}</span>: {2}</li>",
            esc(&c.code),
            esc(&c.verdict),
            esc(&c.summary)
        );
    }
    h.push_str("</ul>\n");
    h.push_str(&ladders());
    h.push_str("<h2>The claims</h2>\n");
    for c in rows {
        h.push_str(&claim_table(c));
    }
    h.push_str("</body></html>\n");
    h
}
