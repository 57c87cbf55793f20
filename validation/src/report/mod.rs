//! The report: `summary.json`; the index page, which opens with the answer (the claims'
//! verdicts, each group's statuses, the key figures), then each group's cases, then every
//! case's checks; a page per case ([`case_page`]); the paper's claims ([`claims_page`],
//! `claims.json`); the scorecard of the surface-tension models ([`scorecard`]); `findings.md`
//! ([`findings`]). Shared HTML
//! pieces are in [`html`]; plots in [`crate::report::plots`].

pub mod case_page;
pub mod claims_page;
pub mod compare;
pub mod findings;
pub mod html;
pub mod plots;
pub mod scorecard;

use crate::results::{write_atomic, CaseResult, Status, Summary};
use html::{case_status, checks_table, esc, num, outcome_html, page_head, status_name, NO_CHECKS};
use rayon::prelude::*;
use scorecard::in_scorecard;
use std::fmt::Write;
use std::path::Path;

/// Writes `summary.json` and `index.html` for the results in `dir`.
///
/// Cases appear in registry order, then any others (custom case files) by name.
pub fn write(dir: &Path, results: &[CaseResult]) -> std::io::Result<()> {
    let mut order: Vec<&str> = crate::cases::registry()
        .iter()
        .map(|r| r.name.as_str())
        .collect();
    order.extend(crate::cases::derived().iter().map(|d| d.name.as_str()));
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
    // Each case page and its plots are independent of the others.
    results.par_iter().try_for_each(|c| {
        let case_dir = dir.join(&c.case);
        if case_dir.is_dir() {
            case_page::write(&case_dir, c)?;
        }
        Ok::<(), std::io::Error>(())
    })?;
    if results.iter().any(|c| in_scorecard(&c.case)) {
        write_atomic(
            &dir.join("scorecard.html"),
            scorecard::page(results).as_bytes(),
        )?;
    }
    let claims = crate::judge::claims::table(results);
    if !claims.is_empty() {
        let json = serde_json::to_string_pretty(&claims).map_err(std::io::Error::other)?;
        write_atomic(&dir.join("claims.json"), json.as_bytes())?;
        write_atomic(
            &dir.join("claims.html"),
            claims_page::page(&claims).as_bytes(),
        )?;
    }
    write_atomic(
        &dir.join("findings.md"),
        findings::markdown(results, &claims).as_bytes(),
    )?;
    write_atomic(&dir.join("index.html"), html(&summary, &claims).as_bytes())
}

/// The report's groups, in the order the index shows them.
pub const GROUPS: [&str; 4] = [
    "The paper's claims",
    "Standard benchmarks and verification",
    "Model comparison",
    "Convergence studies",
];

/// The group (an index into [`GROUPS`]) a case belongs to, from its name: the studies over
/// resolutions; the runs of another surface-tension model or of the kernel gradient
/// correction beside the paper's; the paper's own cases (rising bubbles, square drop and
/// bubble, dam breaks) with their variants and sweeps; every other case.
pub fn group_of(case: &str) -> usize {
    const PAPER: [&str; 5] = [
        "rising-bubble",
        "bubble-pair",
        "square-drop",
        "square-bubble",
        "dam-break",
    ];
    const OTHER: [&str; 3] = ["-morris2000", "-adami2010", "-bonet-lok1999"];
    if case.ends_with("-convergence") {
        3
    } else if OTHER.iter().any(|m| case.contains(m)) {
        2
    } else if PAPER.iter().any(|p| case.starts_with(p)) {
        0
    } else {
        1
    }
}

/// The key figures the index shows first: (case, check).
const KEY_FIGURES: [(&str, &str); 8] = [
    ("hysing-tc1-fine", "v_max"),
    ("hysing-tc1-fine", "v_max_period_mean"),
    ("hysing-tc1-fine", "c_min"),
    ("hysing-tc1-fine", "yc_t3"),
    ("laplace-drop-fine", "pressure_jump"),
    ("laplace-drop-fine", "spurious_velocity"),
    ("dam-break-wet-wendland-c2", "bore_x@t=0.47"),
    (
        "dam-break-dry-wendland-c2",
        "front_rms:Koshizuka & Oka 1996",
    ),
];

/// Counts of each status among some cases, as text (`3 pass, 2 fail`).
fn status_counts<'a>(cases: impl Iterator<Item = &'a CaseResult> + Clone) -> String {
    let all = [
        Status::Pass,
        Status::Fail,
        Status::Inconclusive,
        Status::Unresolved,
        Status::Diverged,
        Status::Error,
    ];
    let names = all.iter().map(|&st| status_name(st)).chain([NO_CHECKS]);
    let parts: Vec<String> = names
        .filter_map(|name| {
            let n = cases.clone().filter(|c| case_status(c) == name).count();
            let with = if name == NO_CHECKS { "with " } else { "" };
            (n > 0).then(|| format!("{n} {with}{name}"))
        })
        .collect();
    parts.join(", ")
}

/// The answer first: the claims' verdicts, each group's count of statuses, the key figures.
fn answer(s: &Summary, claims: &[crate::judge::claims::ClaimRow]) -> String {
    let mut h = String::from("<h2>The answer</h2>\n<ul>\n");
    if !claims.is_empty() {
        let counts = |at: &dyn Fn(&crate::judge::claims::ClaimRow) -> &str| {
            let n = |v: &str| claims.iter().filter(|c| at(c) == v).count();
            format!(
                "{} pass, {} fail, {} diverged, {} inconclusive, {} unresolved, {} not run",
                n("pass"),
                n("fail"),
                n("diverged"),
                n("inconclusive"),
                n("unresolved"),
                n("not run")
            )
        };
        let _ = writeln!(
            h,
            "<li><a href=\"claims.html\">The paper's {} claims, one by one</a>: on the paper's scheme as written (rung 0 of each ladder) {}; on the harness's scheme (each measure on the last rung that reads it) {}.</li>",
            claims.len(),
            counts(&|c| c.rung_verdicts.first().map_or("not run", String::as_str)),
            counts(&|c| c.verdict.as_str()),
        );
    }
    for (g, name) in GROUPS.iter().enumerate() {
        let cases = s.cases.iter().filter(move |c| group_of(&c.case) == g);
        let count = cases.clone().count();
        if count > 0 {
            let _ = writeln!(
                h,
                "<li><a href=\"#group-{g}\">{}</a>: {count} cases: {}.</li>",
                esc(name),
                status_counts(cases)
            );
        }
    }
    h.push_str("</ul>\n");
    let keys: Vec<(&CaseResult, &crate::results::Check)> = KEY_FIGURES
        .iter()
        .filter_map(|(case, id)| {
            let c = s.cases.iter().find(|c| c.case == *case)?;
            Some((c, c.checks.iter().find(|k| k.id == *id)?))
        })
        .collect();
    if !keys.is_empty() {
        h.push_str("<h3>Key figures</h3>\n<table class=\"cards\"><tr><th>case</th><th>check</th><th>value</th><th>reference</th><th>result</th></tr>\n");
        for (c, k) in keys {
            let _ = writeln!(
                h,
                "<tr><td data-label=\"case\"><a href=\"{0}/index.html\">{0}</a></td><td data-label=\"check\">{1}</td><td data-label=\"value\">{2} {3}</td><td data-label=\"reference\">{4} {3}</td><td data-label=\"result\" class=\"{5}\">{5}</td></tr>",
                esc(&c.case),
                esc(&k.id),
                num(k.value),
                esc(if k.unit == "-" { "" } else { &k.unit }),
                num(k.reference),
                k.verdict()
            );
        }
        h.push_str("</table>\n");
    }
    h
}

/// The table of a group's cases.
fn cases_table<'a>(cases: impl Iterator<Item = &'a CaseResult>) -> String {
    let mut h = String::from("<div class=\"scroll\"><table class=\"cards\"><tr><th>case</th><th>status</th><th>checks passed</th><th>particles</th><th>steps</th><th>particle-steps/s</th><th>wall s</th><th>kernel</th><th>Δt governed by</th></tr>\n");
    for c in cases {
        let passed = c.checks.iter().filter(|k| k.pass).count();
        let gov: Vec<String> = c
            .dt_governing
            .iter()
            .map(|(k, v)| format!("{k}: {v}"))
            .collect();
        let _ = writeln!(
            h,
            "<tr><td data-label=\"case\"><a href=\"{0}/index.html\">{0}</a></td><td data-label=\"status\" class=\"{1}\">{1}</td><td data-label=\"checks passed\">{2} / {3}</td><td data-label=\"particles\">{4}</td><td data-label=\"steps\">{5}</td><td data-label=\"particle-steps/s\">{6:.3e}</td><td data-label=\"wall s\">{7:.1}</td><td data-label=\"kernel\">{8}</td><td data-label=\"Δt governed by\">{9}</td></tr>",
            esc(&c.case),
            case_status(c),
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
    h
}

/// "1 thread per case", "2 threads per case", or the range where cases differ.
fn threads_per_case(s: &Summary) -> String {
    let ts = s.cases.iter().map(|c| c.threads).filter(|&t| t > 0);
    let (lo, hi) = ts.fold((usize::MAX, 0), |(a, b), t| (a.min(t), b.max(t)));
    match (lo, hi) {
        (usize::MAX, _) => "threads not recorded".into(),
        (1, 1) => "1 thread per case".into(),
        (a, b) if a == b => format!("{a} threads per case"),
        (a, b) => format!("{a}-{b} threads per case"),
    }
}

fn html(s: &Summary, claims: &[crate::judge::claims::ClaimRow]) -> String {
    let mut h = String::new();
    let machine = format!(
        "{} {}, {}",
        std::env::consts::OS,
        std::env::consts::ARCH,
        threads_per_case(s)
    );
    h.push_str(&page_head("Validation report"));
    let _ = writeln!(
        h,
        "<h1>Validation report</h1>\n<p>Profile <b>{}</b>, commit <code>{}</code>, machine: {}. Each case links to its page with plots.</p>",
        esc(&s.profile),
        esc(&s.git_commit),
        esc(&machine)
    );
    h.push_str(&answer(s, claims));
    for (g, name) in GROUPS.iter().enumerate() {
        let cases = s.cases.iter().filter(move |c| group_of(&c.case) == g);
        if cases.clone().count() == 0 {
            continue;
        }
        let _ = writeln!(
            h,
            "<h2 id=\"group-{g}\">{}</h2>\n<p>{}.</p>",
            esc(name),
            status_counts(cases.clone())
        );
        if g == 0 && !claims.is_empty() {
            h.push_str("<p><a href=\"claims.html\">The claims, one by one</a></p>\n");
        }
        if g == 2 && s.cases.iter().any(|c| in_scorecard(&c.case)) {
            h.push_str("<p><a href=\"scorecard.html\">Scorecard: every surface-tension model on the same tests</a></p>\n");
        }
        h.push_str(&cases_table(cases));
    }
    h.push_str("<h2>Every case's checks</h2>\n");
    for c in &s.cases {
        let _ = writeln!(
            h,
            "<h3 id=\"{0}\">{0} <span class=\"{1}\">{1}</span></h3>",
            esc(&c.case),
            case_status(c)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_registered_case_falls_in_its_group() {
        assert_eq!(group_of("rising-bubble-0.11-coarse"), 0);
        assert_eq!(group_of("dam-break-wet-wendland-c2"), 0);
        assert_eq!(group_of("hysing-tc1-fine"), 1);
        assert_eq!(group_of("hysing-tc1-medium-morris2000"), 2);
        assert_eq!(group_of("laplace-drop-zhang2022-kernel-bonet-lok1999"), 2);
        assert_eq!(group_of("hysing-tc1-convergence"), 3);
        // A derived result is a study over resolutions, or one of the paper's cases' (the
        // sweeps over the density ratio, case B against case A) with the paper's cases.
        for d in crate::cases::derived() {
            let g = group_of(&d.name);
            let studies = d.name.ends_with("-convergence");
            assert!((studies && g == 3) || (!studies && g == 0), "{}", d.name);
        }
    }
}
