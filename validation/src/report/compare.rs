//! `validation compare BASE NEW`: two result folders side by side: every check's change,
//! the checks that flipped, status changes and the throughput ratio, and each of the paper's
//! claims ([`crate::judge::claims`]) with the verdicts of its measures in both, as text and HTML.

use crate::report::html::{case_status, esc, num, page_head};
use crate::results::{read_results, write_atomic, CaseResult};
use std::fmt::Write;
use std::path::Path;

/// One case in both folders.
pub struct Row<'a> {
    /// Case name.
    pub case: &'a str,
    /// Result in BASE, if any.
    pub base: Option<&'a CaseResult>,
    /// Result in NEW, if any.
    pub new: Option<&'a CaseResult>,
}

/// Pairs the cases of two result sets by name (BASE order, then cases only in NEW).
pub fn pair<'a>(base: &'a [CaseResult], new: &'a [CaseResult]) -> Vec<Row<'a>> {
    let mut rows: Vec<Row> = base
        .iter()
        .map(|b| Row {
            case: &b.case,
            base: Some(b),
            new: new.iter().find(|n| n.case == b.case),
        })
        .collect();
    rows.extend(
        new.iter()
            .filter(|n| !base.iter().any(|b| b.case == n.case))
            .map(|n| Row {
                case: &n.case,
                base: None,
                new: Some(n),
            }),
    );
    rows
}

/// The comparison as text (returned) and as `out_html`.
pub fn compare(
    base_dir: &Path,
    new_dir: &Path,
    out_html: &Path,
) -> std::io::Result<(String, usize)> {
    let base = read_results(base_dir)?;
    let new = read_results(new_dir)?;
    let rows = pair(&base, &new);
    let mut text = String::new();
    let mut flipped = 0usize;
    let mut html = page_head("compare");
    let _ = write!(
        html,
        "<h1>Comparison</h1><p>BASE <code>{}</code> against NEW <code>{}</code>.</p>\n<div class=\"scroll\"><table><tr><th>case</th><th>check</th><th>base</th><th>new</th><th>change</th><th>base → new</th></tr>\n",
        esc(&base_dir.display().to_string()),
        esc(&new_dir.display().to_string())
    );
    for r in &rows {
        case_row(r, &mut text, &mut html);
        flipped += check_rows(r, &mut text, &mut html);
    }
    html.push_str("</table></div>\n");
    let (claims_text, claims_html) = claims(&base, &new);
    text.push_str(&claims_text);
    html.push_str(&claims_html);
    let _ = writeln!(text, "{flipped} checks flipped");
    html.push_str("</body></html>\n");
    write_atomic(out_html, html.as_bytes())?;
    Ok((text, flipped))
}

/// A case's row: its status in both sets and the throughput's ratio.
fn case_row(r: &Row, text: &mut String, html: &mut String) {
    let (b, n) = (r.base, r.new);
    let status = |x: Option<&CaseResult>| x.map_or("absent", case_status);
    let ratio = match (b, n) {
        (Some(b), Some(n)) if b.particle_steps_per_second > 0.0 => {
            n.particle_steps_per_second / b.particle_steps_per_second
        }
        _ => f64::NAN,
    };
    let _ = writeln!(
        text,
        "{}: {} -> {}, throughput x{:.3} ({} -> {} particle-steps/s)",
        r.case,
        status(b),
        status(n),
        ratio,
        b.map_or("-".into(), |c| format!(
            "{:.3e}",
            c.particle_steps_per_second
        )),
        n.map_or("-".into(), |c| format!(
            "{:.3e}",
            c.particle_steps_per_second
        )),
    );
    let _ = writeln!(
        html,
        "<tr><td><b>{}</b></td><td>status, throughput ×{:.3}</td><td class=\"{2}\">{2}</td><td class=\"{3}\">{3}</td><td></td><td></td></tr>",
        esc(r.case),
        ratio,
        status(b),
        status(n)
    );
}

/// A case's checks, one row each, in BASE's order then NEW's own; how many changed verdict.
fn check_rows(r: &Row, text: &mut String, html: &mut String) -> usize {
    let (b, n) = (r.base, r.new);
    let mut flipped = 0usize;
    let mut ids: Vec<&str> = b
        .into_iter()
        .flat_map(|c| c.checks.iter().map(|k| k.id.as_str()))
        .collect();
    for k in n.into_iter().flat_map(|c| c.checks.iter()) {
        if !ids.contains(&k.id.as_str()) {
            ids.push(&k.id);
        }
    }
    for id in ids {
        let kb = b.and_then(|c| c.checks.iter().find(|k| k.id == id));
        let kn = n.and_then(|c| c.checks.iter().find(|k| k.id == id));
        let pf = |k: Option<&crate::results::Check>| k.map_or("absent", |k| k.verdict());
        let flip = kb.map(|k| k.verdict()) != kn.map(|k| k.verdict());
        if flip {
            flipped += 1;
        }
        let change = match (kb, kn) {
            (Some(x), Some(y)) => num(y.value - x.value),
            _ => "–".into(),
        };
        let _ = writeln!(
            text,
            "  {}{}: {} -> {} ({}){}",
            if flip { "FLIPPED " } else { "" },
            id,
            kb.map_or("-".into(), |k| num(k.value)),
            kn.map_or("-".into(), |k| num(k.value)),
            change,
            if flip {
                format!(" {} -> {}", pf(kb), pf(kn))
            } else {
                String::new()
            }
        );
        let _ = writeln!(
            html,
            "<tr><td></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}{} → <span class=\"{}\">{}</span></td></tr>",
            esc(id),
            kb.map_or("–".into(), |k| num(k.value)),
            kn.map_or("–".into(), |k| num(k.value)),
            change,
            if flip { "<b>flipped</b>: " } else { "" },
            pf(kb),
            pf(kn),
            pf(kn)
        );
    }
    flipped
}

/// The paper's claims judged from both result sets: each claim's verdict in BASE and NEW and
/// every measure whose verdict differs, as text and an HTML table (empty without claims).
fn claims(base: &[CaseResult], new: &[CaseResult]) -> (String, String) {
    let (cb, cn) = (
        crate::judge::claims::table(base),
        crate::judge::claims::table(new),
    );
    if cb.is_empty() && cn.is_empty() {
        return (String::new(), String::new());
    }
    let mut text = String::new();
    let mut html = String::from(
        "<h2>The paper's claims</h2>\n<div class=\"scroll\"><table><tr><th>claim</th><th>measure</th><th>base</th><th>new</th></tr>\n",
    );
    let mut changed = 0usize;
    for c in &cn {
        let old = cb.iter().find(|x| x.code == c.code);
        let before = old.map_or("absent", |o| o.verdict.as_str());
        let _ = writeln!(text, "claim {}: {before} -> {}", c.code, c.verdict);
        let _ = writeln!(
            html,
            "<tr><td><b>{0}</b></td><td></td><td class=\"{1}\">{1}</td><td class=\"{2}\">{2}</td></tr>",
            esc(&c.code),
            esc(before),
            esc(&c.verdict)
        );
        for (k, m) in c.measures.iter().enumerate() {
            let was = old
                .and_then(|o| o.measures.get(k))
                .filter(|o| o.check == m.check)
                .map_or("absent", |o| o.verdict.as_str());
            if was == m.verdict {
                continue;
            }
            changed += 1;
            let last = m.rungs.get(m.judged_at).and_then(Option::as_ref);
            let case = last.map_or("", |l| l.case.as_str());
            let _ = writeln!(
                text,
                "  CHANGED {} ({case}): {was} -> {}",
                m.check, m.verdict
            );
            let _ = writeln!(
                html,
                "<tr><td></td><td>{0} ({1})</td><td class=\"{2}\">{2}</td><td class=\"{3}\">{3}</td></tr>",
                esc(&m.check),
                esc(case),
                esc(was),
                esc(&m.verdict)
            );
        }
    }
    let _ = writeln!(text, "{changed} claim measures changed verdict");
    html.push_str("</table></div>\n");
    (text, html)
}
