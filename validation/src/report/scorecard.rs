//! The scorecard page: each surface-tension model (columns) on each test (rows).

use super::html::{case_status, esc, num, page_head};
use crate::results::{CaseResult, Status, ToleranceKind};
use std::fmt::Write;

/// The scorecard's tests: (row label, the case that runs it with the paper's model). Each
/// other model runs it as `<case>-<model>`, a variant in the case's file. The square cases
/// use Wendland C2, which the CSF models need.
const TESTS: [(&str, &str); 5] = [
    ("Laplace drop (medium)", "laplace-drop-medium"),
    ("square drop (Wendland C2)", "square-drop-wendland-c2"),
    ("square bubble (Wendland C2)", "square-bubble-wendland-c2"),
    ("Hysing test case 1 (medium)", "hysing-tc1-medium"),
    ("rising bubble, ratio 0.11", "rising-bubble-0.11"),
];

/// Surface-tension models run beside the paper's on the scorecard's tests.
pub const OTHER_MODELS: [&str; 2] = ["morris2000", "adami2010"];

/// The scorecard: (test, (model, the run of it)), the paper's model first.
pub fn scorecard() -> Vec<(&'static str, Vec<(&'static str, String)>)> {
    TESTS
        .iter()
        .map(|&(test, base)| {
            let mut v = vec![("zhang2022", base.to_string())];
            v.extend(OTHER_MODELS.iter().map(|m| (*m, format!("{base}-{m}"))));
            (test, v)
        })
        .collect()
}

/// Whether a case is one of the scorecard's runs.
pub fn in_scorecard(case: &str) -> bool {
    scorecard()
        .iter()
        .any(|(_, runs)| runs.iter().any(|(_, n)| n == case))
}

/// Error of a check as text: relative to a non-zero reference, else the value.
fn check_error(k: &crate::results::Check) -> String {
    if k.reference != 0.0 && matches!(k.tolerance_kind, ToleranceKind::Abs | ToleranceKind::Rel) {
        format!(
            "{:+.1} %",
            100.0 * (k.value - k.reference) / k.reference.abs()
        )
    } else {
        num(k.value)
    }
}

/// The scorecard page: each surface-tension model (columns) on each test (rows): whether it
/// ran stably, every check's error and pass or fail, and the cost.
pub fn page(results: &[CaseResult]) -> String {
    let card = scorecard();
    let models: Vec<&str> = card
        .first()
        .map(|(_, r)| r.iter().map(|(m, _)| *m).collect())
        .unwrap_or_default();
    let mut h = page_head("Scorecard");
    let _ = write!(
        h,
        "<p><a href=\"index.html\">← all cases</a></p>\n<h1>Surface-tension scorecard</h1>\n<p>Each cell: status (ran stably to its end or not), every check as error against its reference (relative for two-sided checks, the value for one-sided ones) and pass or fail, then the cost in particle-steps/s. Models: zhang2022 (Zhang et al. 2022), morris2000 (Morris 2000, CSF), adami2010 (Adami, Hu &amp; Adams 2010).</p>\n<div class=\"scroll\"><table><tr><th>test</th>"
    );
    for m in &models {
        let _ = write!(h, "<th>{}</th>", esc(m));
    }
    h.push_str("</tr>\n");
    for (test, runs) in &card {
        let _ = write!(h, "<tr><td>{}</td>", esc(test));
        for (_, name) in runs {
            match results.iter().find(|r| r.case == *name) {
                None => h.push_str("<td>not run</td>"),
                Some(r) => {
                    let stable = match r.status {
                        Status::Pass | Status::Fail | Status::Unresolved | Status::Inconclusive => {
                            "stable".to_string()
                        }
                        Status::Diverged => format!(
                            "diverged at t = {}",
                            r.divergence.as_ref().map_or("?".into(), |d| num(d.time))
                        ),
                        Status::Error => "error".to_string(),
                    };
                    let _ = write!(
                        h,
                        "<td><a href=\"{0}/index.html\">{0}</a><br><span class=\"{1}\">{1}</span> ({2})<br>",
                        esc(name),
                        case_status(r),
                        esc(&stable)
                    );
                    for k in &r.checks {
                        let _ = write!(
                            h,
                            "<small>{}: {} <span class=\"{}\">{}</span></small><br>",
                            esc(&k.id),
                            esc(&check_error(k)),
                            k.verdict(),
                            k.verdict()
                        );
                    }
                    let _ = write!(
                        h,
                        "{:.2e} particle-steps/s</td>",
                        r.particle_steps_per_second
                    );
                }
            }
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</table></div>\n</body></html>\n");
    h
}
