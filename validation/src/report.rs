//! The report: `summary.json` and an offline HTML page with every case's checks.

use crate::results::{write_atomic, CaseResult, Status, Summary, ToleranceKind};
use std::fmt::Write;
use std::path::Path;

/// HTML-escapes text.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Name of a status.
pub fn status_name(s: Status) -> &'static str {
    match s {
        Status::Pass => "pass",
        Status::Fail => "fail",
        Status::Diverged => "diverged",
        Status::Error => "error",
    }
}

/// Style sheet shared by every page: readable on a narrow screen, no network.
pub const CSS: &str = "body { font-family: sans-serif; margin: 1em; max-width: 70em; } \
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; } \
td, th { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: left; vertical-align: top; } \
.pass { color: #066; font-weight: bold; } .fail, .diverged, .error { color: #b00; font-weight: bold; } \
.scroll { overflow-x: auto; } small { color: #555; } img { max-width: 100%; height: auto; } \
pre { overflow-x: auto; background: #f6f6f6; padding: 0.5em; font-size: 0.8em; }";

/// The start of every page up to and including `<body>`: charset, narrow-screen viewport,
/// the title and the shared style sheet (no network).
pub fn page_head(title: &str) -> String {
    format!(
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>{}</title><style>{CSS}</style></head><body>\n",
        esc(title)
    )
}

/// Number formatting for tables: 4 significant digits.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// Writes `summary.json` and `index.html` for the results in `dir`.
///
/// Cases appear in registry order, then any others (custom case files) by name.
pub fn write(dir: &Path, results: &[CaseResult]) -> std::io::Result<()> {
    let mut order: Vec<&str> = crate::cases::registry().iter().map(|r| r.name).collect();
    order.extend(crate::cases::derived().iter().map(|d| d.name));
    let mut results = results.to_vec();
    results.sort_by_key(|r| {
        (
            order
                .iter()
                .position(|n| *n == r.case)
                .unwrap_or(usize::MAX),
            r.case.clone(),
        )
    });
    let results = &results[..];
    let commit = results
        .first()
        .map(|r| r.git_commit.clone())
        .unwrap_or_default();
    let mut profiles: Vec<&str> = results.iter().map(|r| r.profile.as_str()).collect();
    profiles.sort();
    profiles.dedup();
    let summary = Summary {
        profile: profiles.join("+"),
        git_commit: commit.clone(),
        cases: results.to_vec(),
    };
    let json = serde_json::to_string_pretty(&summary).map_err(std::io::Error::other)?;
    write_atomic(&dir.join("summary.json"), json.as_bytes())?;
    for c in results {
        let case_dir = dir.join(&c.case);
        if case_dir.is_dir() {
            crate::pages::write_case_page(&case_dir, c)?;
        }
    }
    if results.iter().any(|c| in_scorecard(&c.case)) {
        write_atomic(&dir.join("scorecard.html"), scorecard(results).as_bytes())?;
    }
    write_atomic(&dir.join("index.html"), html(&summary).as_bytes())
}

fn in_scorecard(case: &str) -> bool {
    crate::cases::scorecard()
        .iter()
        .any(|(_, runs)| runs.iter().any(|(_, n)| *n == case))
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
fn scorecard(results: &[CaseResult]) -> String {
    let card = crate::cases::scorecard();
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
                        Status::Pass | Status::Fail => "stable".to_string(),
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
                        status_name(r.status),
                        esc(&stable)
                    );
                    for k in &r.checks {
                        let _ = write!(
                            h,
                            "<small>{}: {} <span class=\"{}\">{}</span></small><br>",
                            esc(&k.id),
                            esc(&check_error(k)),
                            if k.pass { "pass" } else { "fail" },
                            if k.pass { "pass" } else { "fail" }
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
    h.push_str("<div class=\"scroll\"><table><tr><th>check</th><th>at (s)</th><th>value</th><th>reference</th><th>tolerance</th><th>unit</th><th>result</th><th>source and basis</th></tr>\n");
    for k in &c.checks {
        let tol = match k.tolerance_kind {
            ToleranceKind::Abs => format!("± {}", num(k.tolerance)),
            ToleranceKind::Rel => format!("± {} %", num(100.0 * k.tolerance)),
            ToleranceKind::AtLeast => format!("≥ reference − {}", num(k.tolerance)),
            ToleranceKind::AtMost => format!("≤ reference + {}", num(k.tolerance)),
        };
        let _ = writeln!(
                h,
                "<tr><td>{}<br><small>{}</small></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"{}\">{}</td><td><small>{}<br><i>{}</i></small></td></tr>",
                esc(&k.id),
                esc(&k.metric),
                k.at.map_or("–".into(), num),
                num(k.value),
                num(k.reference),
                tol,
                esc(&k.unit),
                if k.pass { "pass" } else { "fail" },
                if k.pass { "pass" } else { "fail" },
                esc(&k.source),
                esc(&k.basis)
            );
    }
    h.push_str("</table></div>\n");
    h
}

fn html(s: &Summary) -> String {
    let mut h = String::new();
    let machine = format!(
        "{} threads, {} {}",
        s.cases.first().map_or(0, |c| c.threads),
        std::env::consts::OS,
        std::env::consts::ARCH
    );
    h.push_str(&page_head("Validation report"));
    let _ = write!(
        h,
        r#"<h1>Validation report</h1>
<p>Profile <b>{}</b>, commit <code>{}</code>, machine: {}. Each case links to its page with plots.</p>
<div class="scroll"><table><tr><th>case</th><th>status</th><th>checks passed</th><th>particles</th><th>steps</th><th>particle-steps/s</th><th>wall s</th><th>kernel</th><th>Δt governed by</th></tr>
"#,
        esc(&s.profile),
        esc(&s.git_commit),
        esc(&machine)
    );
    for c in &s.cases {
        let passed = c.checks.iter().filter(|k| k.pass).count();
        let gov: Vec<String> = c
            .dt_governing
            .iter()
            .map(|(k, v)| format!("{k}: {v}"))
            .collect();
        let _ = writeln!(
            h,
            "<tr><td><a href=\"{0}/index.html\">{0}</a></td><td class=\"{1}\">{1}</td><td>{2} / {3}</td><td>{4}</td><td>{5}</td><td>{6:.3e}</td><td>{7:.1}</td><td>{8}</td><td>{9}</td></tr>",
            esc(&c.case),
            status_name(c.status),
            passed,
            c.checks.len(),
            c.particles,
            c.steps,
            c.particle_steps_per_second,
            c.wall_seconds,
            esc(&c.kernel),
            esc(&gov.join(", "))
        );
    }
    h.push_str("</table></div>\n");
    if s.cases.iter().any(|c| in_scorecard(&c.case)) {
        h.push_str("<p><a href=\"scorecard.html\">Scorecard: every surface-tension model on the same tests</a></p>\n");
    }
    for c in &s.cases {
        let _ = writeln!(
            h,
            "<h2 id=\"{0}\">{0} <span class=\"{1}\">{1}</span></h2>",
            esc(&c.case),
            status_name(c.status)
        );
        h.push_str(&outcome_html(c));
        if c.checks.is_empty() {
            continue;
        }
        h.push_str(&checks_table(c));
    }
    h.push_str("</body></html>\n");
    h
}
