//! HTML pieces every page shares: escaping, number formatting, the page head with its style
//! sheet, status names, the checks table and a case's outcome.

use crate::results::{CaseResult, Status, ToleranceKind};
use std::fmt::Write;

/// HTML-escapes text.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The name of a run that reached its end with no checks declared.
pub const NO_CHECKS: &str = "no checks";

/// Name of a status.
pub fn status_name(s: Status) -> &'static str {
    s.name()
}

/// The name a report gives a case's run: its status's, except [`NO_CHECKS`] for a run that
/// judged nothing ([`CaseResult::judged_nothing`]).
pub fn case_status(r: &CaseResult) -> &'static str {
    if r.judged_nothing() {
        NO_CHECKS
    } else {
        status_name(r.status)
    }
}

/// Style sheet shared by every page, no network. On a narrow screen (below 40 em) a table of
/// class `cards` shows each row as a card, each cell headed by its `data-label`, so no
/// column is off-screen.
pub const CSS: &str = "body { font-family: sans-serif; margin: 1em; max-width: 70em; } \
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; } \
td, th { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: left; vertical-align: top; } \
.pass { color: #066; font-weight: bold; } .fail, .diverged, .error { color: #b00; font-weight: bold; } .unresolved, .inconclusive { color: #a60; font-weight: bold; } \
.scroll { overflow-x: auto; } small { color: #555; } img { max-width: 100%; height: auto; } \
pre { overflow-x: auto; background: #f6f6f6; padding: 0.5em; font-size: 0.8em; } \
tr.claim td { background: #f3f3f3; } \
@media (max-width: 40em) { body { margin: 0.5em; } \
table.cards, table.cards tbody, table.cards tr, table.cards td { display: block; } \
table.cards tr:first-child { display: none; } \
table.cards tr { border: 1px solid #ccc; margin: 0 0 0.6em; padding: 0.2em; } \
table.cards td { border: none; padding: 0.1em 0.3em; } \
table.cards td[data-label]::before { content: attr(data-label) \": \"; font-weight: bold; color: #333; } }";

/// The start of every page up to and including `<body>`: charset, narrow-screen viewport,
/// the title and the shared style sheet (no network).
pub fn page_head(title: &str) -> String {
    format!(
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{}</title><style>{CSS}</style></head><body>\n",
        esc(title)
    )
}

pub use crate::results::{num, short};

/// The divergence or error of a case, as HTML paragraphs (empty when it ran through).
pub fn outcome_html(c: &CaseResult) -> String {
    let mut h = String::new();
    if let Some(d) = &c.divergence {
        let _ = writeln!(
            h,
            "<p class=\"diverged\">Diverged at step {}, t = {:.6} s, particle {}: {}. Last good snapshot: {}.</p>",
            d.step,
            d.time,
            d.particle,
            esc(&d.reason),
            esc(d.last_good_snapshot.as_deref().unwrap_or("none"))
        );
    }
    if let Some(e) = &c.error {
        let _ = writeln!(h, "<p class=\"error\">{}</p>", esc(e));
    }
    h
}

/// The checks of a case as an HTML table.
pub fn checks_table(c: &CaseResult) -> String {
    let mut h = String::new();
    h.push_str("<div class=\"scroll\"><table class=\"cards\"><tr><th>check</th><th>at (s)</th><th>value</th><th>reference</th><th>tolerance</th><th>unit</th><th>result</th><th>source and basis</th></tr>\n");
    for k in &c.checks {
        let tol = match k.tolerance_kind {
            ToleranceKind::Abs => format!("± {}", num(k.tolerance)),
            ToleranceKind::Rel => format!("± {} %", num(100.0 * k.tolerance)),
            ToleranceKind::AtLeast => format!("≥ reference − {}", num(k.tolerance)),
            ToleranceKind::AtMost => format!("≤ reference + {}", num(k.tolerance)),
        };
        let _ = writeln!(
                h,
                "<tr><td data-label=\"check\">{}<br><small>{}</small></td><td data-label=\"at (s)\">{}</td><td data-label=\"value\">{}</td><td data-label=\"reference\">{}</td><td data-label=\"tolerance\">{}</td><td data-label=\"unit\">{}</td><td data-label=\"result\" class=\"{}\">{}{}</td><td data-label=\"source and basis\"><small>{}<br><i>{}</i></small></td></tr>",
                esc(&k.id),
                esc(&k.metric),
                k.at.map_or("–".into(), num),
                num(k.value),
                num(k.reference),
                tol,
                esc(&k.unit),
                k.verdict(),
                k.verdict(),
                k.unresolved
                    .as_deref()
                    .or(k.inconclusive.as_deref())
                    .map_or(String::new(), |w| format!("<br><small>{}</small>", esc(w))),
                esc(&k.source),
                esc(&k.basis)
            );
    }
    h.push_str("</table></div>\n");
    h
}
