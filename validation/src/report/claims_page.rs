//! The claims page: one table, claim by claim ([`crate::judge::claims`]): the paper's statement
//! and value, each measure's value at every resolution, the ensemble's spread, the weakly
//! compressible variant's value, the EOS figure, the verdict and its reason.

use super::html::{esc, num, page_head, short};
use crate::judge::claims::{ClaimRow, Reading};
use std::fmt::Write;

/// A reading as a cell: value, verdict, spread.
fn reading_cell(r: &Reading) -> String {
    let eos = r.eos.map_or(String::new(), |e| {
        format!("<br><small>EOS: {}</small>", num(e))
    });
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
        "<a href=\"{0}/index.html\">{1}</a> <span class=\"{2}\">{3}</span>{spread}{dx}{eos}",
        esc(&r.case),
        value,
        esc(class),
        esc(&r.verdict)
    )
}

/// The claims page.
pub fn page(rows: &[ClaimRow]) -> String {
    let mut h = page_head("The paper's claims");
    h.push_str("<p><a href=\"index.html\">← all cases</a></p>\n<h1>The paper's claims</h1>\n");
    h.push_str("<p>Each claim of Zhang et al. (2022) with the checks that measure it. <b>resolved</b>: the paper-parameter run of this profile (members' range when it ran as an ensemble); <b>coarser</b>: the same at twice the particle spacing; <b>weakly compressible</b>: the variant with c0 ≥ 10 × the largest flow speed (its rule is in the case file); <b>EOS</b> (beside a density drop): what the hydrostatics of the run's own equation of state alone give for it, between the bubble's heights at its largest and at its final mean density. A verdict that differs between the resolutions is <span class=\"inconclusive\">inconclusive</span>; a paper-parameter run that did not reach its end fails its claims.</p>\n");
    let counts = |v: &str| rows.iter().filter(|c| c.verdict == v).count();
    let _ = writeln!(
        h,
        "<p>{} claims: {} pass, {} fail, {} inconclusive, {} unresolved.</p>",
        rows.len(),
        counts("pass"),
        counts("fail"),
        counts("inconclusive"),
        counts("unresolved")
    );
    h.push_str("<table class=\"cards\"><tr><th>claim</th><th>check</th><th>expected</th><th>resolved</th><th>coarser</th><th>weakly compressible</th><th>verdict</th></tr>\n");
    for c in rows {
        let _ = writeln!(
            h,
            "<tr class=\"claim\"><td colspan=\"7\" data-label=\"claim\"><b>{}</b> <span class=\"{}\">{}</span> {}<br><small>paper: {}</small></td></tr>",
            esc(&c.code),
            esc(&c.verdict),
            esc(&c.verdict),
            esc(&c.statement),
            esc(&c.paper)
        );
        for m in &c.measures {
            let level = |k: usize| m.levels.get(k).map_or("–".into(), reading_cell);
            let _ = writeln!(
                h,
                "<tr><td data-label=\"claim\">{}</td><td data-label=\"check\">{}</td><td data-label=\"expected\">{} {}</td><td data-label=\"resolved\">{}</td><td data-label=\"coarser\">{}</td><td data-label=\"weakly compressible\">{}</td><td data-label=\"verdict\"><span class=\"{}\">{}</span><br><small>{}</small></td></tr>",
                esc(&c.code),
                esc(&m.check),
                esc(&m.expected),
                esc(if m.unit == "-" { "" } else { &m.unit }),
                level(0),
                level(1),
                match &m.wc {
                    Some(w) if m.levels.first().is_some_and(|l| l.case == w.case) =>
                        "the same run: its EOS is weakly compressible".into(),
                    Some(w) => reading_cell(w),
                    None => "–".into(),
                },
                esc(&m.verdict),
                esc(&m.verdict),
                esc(&m.reason)
            );
        }
    }
    h.push_str("</table>\n</body></html>\n");
    h
}
