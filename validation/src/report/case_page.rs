//! A page per case: status, checks, plots of every probe with its reference and tolerance
//! band, dam-break profiles against Stoker, a sweep's runs on one chart, particle snapshots,
//! the parameters used.

use super::html::{case_status, checks_table, esc, num, outcome_html, page_head};
use crate::report::plots::{self, Chart, Colour, Series, Style};
use crate::results::{write_atomic, CaseResult, ToleranceKind};
use std::fmt::Write;
use std::path::Path;

/// A series column with a companion reference column and the check that sets its band.
const REFERENCE_COLUMNS: [(&str, &str, &str); 5] = [
    ("bore_x_from_gate", "stoker_bore_x", "bore_x@t=0.28"),
    ("pressure_jump", "laplace_jump", "pressure_jump"),
    ("circularity", "reference_circularity", "c_min"),
    ("yc", "reference_yc", "yc_t3"),
    ("vc", "reference_vc", "v_max"),
];

fn read_csv(path: &Path) -> Option<(Vec<String>, Vec<Vec<f64>>)> {
    let mut rdr = csv::Reader::from_path(path).ok()?;
    let cols: Vec<String> = rdr.headers().ok()?.iter().map(|s| s.to_string()).collect();
    let rows = rdr
        .records()
        .filter_map(|r| r.ok())
        .map(|r| {
            r.iter()
                .map(|v| v.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    Some((cols, rows))
}

fn band_for(
    r: &CaseResult,
    id_prefix: &str,
    reference: &[(f64, f64)],
) -> (Vec<(f64, f64, f64)>, String) {
    let Some(c) = r.checks.iter().find(|c| c.id.starts_with(id_prefix)) else {
        return (Vec::new(), String::new());
    };
    let band = reference
        .iter()
        .map(|&(x, y)| match c.tolerance_kind {
            ToleranceKind::Abs => (x, y - c.tolerance, y + c.tolerance),
            ToleranceKind::Rel => (x, y - c.tolerance * y.abs(), y + c.tolerance * y.abs()),
            ToleranceKind::AtLeast => (x, y - c.tolerance, y - c.tolerance),
            ToleranceKind::AtMost => (x, y + c.tolerance, y + c.tolerance),
        })
        .collect();
    let label = match c.tolerance_kind {
        ToleranceKind::Abs => format!("tolerance ± {}", num(c.tolerance)),
        ToleranceKind::Rel => format!("tolerance ± {} %", num(100.0 * c.tolerance)),
        ToleranceKind::AtLeast => format!("bound: at least reference − {}", num(c.tolerance)),
        ToleranceKind::AtMost => format!("bound: at most reference + {}", num(c.tolerance)),
    };
    (band, label)
}

/// The figures of a page: (file, caption), with the page's folder.
struct Figures<'a> {
    dir: &'a Path,
    case: &'a str,
    list: Vec<(String, String)>,
}

impl Figures<'_> {
    /// Records a figure that was drawn, or warns of one that could not be.
    fn add(&mut self, file: &str, caption: String, res: Result<(), String>) {
        match res {
            Ok(()) => self.list.push((file.to_string(), caption)),
            Err(e) => eprintln!("warning: plot {} of {}: {e}", file, self.case),
        }
    }
}

/// Writes `dir/index.html` and its PNGs for one case.
pub fn write(dir: &Path, r: &CaseResult) -> std::io::Result<()> {
    let mut figs = Figures {
        dir,
        case: &r.case,
        list: Vec::new(),
    };
    series_figures(r, &mut figs);
    wet_profiles(r, &mut figs);
    sweep_figures(r, &mut figs);
    snapshot_figures(r, &mut figs)?;
    write_atomic(&dir.join("index.html"), page(dir, r, &figs.list).as_bytes())
}

/// Each probe of `series.csv` over time, with its reference column and tolerance band
/// where it has one.
fn series_figures(r: &CaseResult, figs: &mut Figures) {
    let dir = figs.dir;
    if let Some((cols, rows)) = read_csv(&dir.join("series.csv")) {
        let col = |name: &str| cols.iter().position(|c| c == name);
        let t = col("t").unwrap_or(0);
        let refs: Vec<&str> = REFERENCE_COLUMNS.iter().map(|x| x.1).collect();
        for (k, name) in cols.iter().enumerate() {
            // T is only a rescaled time (the dry dam break plots Z against it below).
            if k == t || refs.contains(&name.as_str()) || name == "T" {
                continue;
            }
            let pts: Vec<(f64, f64)> = rows.iter().map(|row| (row[t], row[k])).collect();
            let mut chart = Chart {
                title: format!("{} — {name}", r.case),
                x: "t (s)".into(),
                y: name.clone(),
                series: vec![Series {
                    label: "simulation".into(),
                    points: pts,
                    style: Style::Line,
                }],
                ..Chart::default()
            };
            if let Some((_, rc, check)) = REFERENCE_COLUMNS.iter().find(|x| x.0 == name) {
                if let Some(kr) = col(rc) {
                    let rp: Vec<(f64, f64)> = rows.iter().map(|row| (row[t], row[kr])).collect();
                    let (band, label) = band_for(r, check, &rp);
                    chart.band = band;
                    chart.band_label = label;
                    chart.series.push(Series {
                        label: format!("reference ({rc})"),
                        points: rp,
                        style: Style::Dashed,
                    });
                }
            }
            let file = format!("series_{name}.png");
            figs.add(
                &file,
                format!("{name} over time"),
                plots::line_chart(&dir.join(&file), &chart),
            );
        }
        surge_front(r, &cols, &rows, figs);
    }
}

/// The dry dam break: the surge front against the experiments.
fn surge_front(r: &CaseResult, cols: &[String], rows: &[Vec<f64>], figs: &mut Figures) {
    let dir = figs.dir;
    let col = |name: &str| cols.iter().position(|c| c == name);
    // Dry dam break: the surge front against the experiments.
    if let (Some(kt), Some(kz), Some(refs)) = (
        col("T"),
        col("Z"),
        r.extra.get("references").and_then(|v| v.as_array()),
    ) {
        let mut chart = Chart {
            title: format!("{} — surge front", r.case),
            x: "T = t (2g/a)^1/2".into(),
            y: "Z = x/a".into(),
            series: vec![Series {
                label: "simulation".into(),
                points: rows.iter().map(|row| (row[kt], row[kz])).collect(),
                style: Style::Line,
            }],
            ..Chart::default()
        };
        for s in refs {
            let name = s["name"].as_str().unwrap_or("reference").to_string();
            let pts: Vec<(f64, f64)> = s["t"]
                .as_array()
                .into_iter()
                .flatten()
                .zip(s["z"].as_array().into_iter().flatten())
                .filter_map(|(a, b)| Some((a.as_f64()?, b.as_f64()?)))
                .collect();
            if name.starts_with("Koshizuka") {
                let (band, label) = band_for(r, "front_rms", &pts);
                chart.band = band;
                chart.band_label = format!("{label} around Koshizuka & Oka");
            }
            chart.series.push(Series {
                label: name,
                points: pts,
                style: Style::Points,
            });
        }
        figs.add(
            "surge_front.png",
            "surge front against the experiments".into(),
            plots::line_chart(&dir.join("surge_front.png"), &chart),
        );
    }
}

/// The wet dam break: depth profiles against Stoker.
fn wet_profiles(r: &CaseResult, figs: &mut Figures) {
    let dir = figs.dir;
    if let Some(profiles) = r.extra.get("profiles").and_then(|v| v.as_array()) {
        for (k, p) in profiles.iter().enumerate() {
            let get = |key: &str| -> Vec<f64> {
                p[key]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .filter_map(|v| v.as_f64())
                    .collect()
            };
            let (x, d, st) = (get("x_from_gate"), get("depth"), get("stoker"));
            let t = p["t"].as_f64().unwrap_or(f64::NAN);
            let lo = p["valid_from"].as_f64().unwrap_or(f64::NEG_INFINITY);
            let hi = r.extra["stoker"]["bore_speed"].as_f64().unwrap_or(0.0) * t + 0.05;
            let stoker: Vec<(f64, f64)> = x.iter().zip(&st).map(|(&a, &b)| (a, b)).collect();
            let valid: Vec<(f64, f64)> = stoker
                .iter()
                .cloned()
                .filter(|p| p.0 >= lo && p.0 <= hi)
                .collect();
            let (band, label) = band_for(r, "depth_rms", &valid);
            let chart = Chart {
                title: format!("{} — depth at t = {t:.3} s", r.case),
                x: "x from the gate (m)".into(),
                y: "depth (m)".into(),
                series: vec![
                    Series {
                        label: "simulation".into(),
                        points: x.iter().zip(&d).map(|(&a, &b)| (a, b)).collect(),
                        style: Style::Line,
                    },
                    Series {
                        label: "Stoker (1957)".into(),
                        points: stoker,
                        style: Style::Dashed,
                    },
                ],
                band,
                band_label: format!("{label} (valid region)"),
            };
            let file = format!("profile_{k}.png");
            figs.add(
                &file,
                format!("depth profile at t = {t:.3} s against Stoker"),
                plots::line_chart(&dir.join(&file), &chart),
            );
        }
    }
}

/// A sweep (rising bubbles over the density ratio): each probe over time, one line per run,
/// like the paper's Figures 7-10 and 12-14.
fn sweep_figures(r: &CaseResult, figs: &mut Figures) {
    let dir = figs.dir;
    if let (Some(inputs), Some(ratios)) = (
        r.extra.get("inputs").and_then(|v| v.as_array()),
        r.extra.get("ratios").and_then(|v| v.as_array()),
    ) {
        let parent = dir.parent().unwrap_or(dir);
        let runs: Vec<(String, Vec<String>, Vec<Vec<f64>>)> = inputs
            .iter()
            .zip(ratios)
            .filter_map(|(n, ratio)| {
                let (cols, rows) = read_csv(&parent.join(n.as_str()?).join("series.csv"))?;
                Some((format!("ρ_g/ρ_f = {}", ratio.as_f64()?), cols, rows))
            })
            .collect();
        if let Some((_, first_cols, _)) = runs.first() {
            for name in first_cols.iter().filter(|c| *c != "t") {
                let series: Vec<Series> = runs
                    .iter()
                    .filter_map(|(label, cols, rows)| {
                        let (kt, k) = (
                            cols.iter().position(|c| c == "t")?,
                            cols.iter().position(|c| c == name)?,
                        );
                        Some(Series {
                            label: label.clone(),
                            points: rows.iter().map(|row| (row[kt], row[k])).collect(),
                            style: Style::Line,
                        })
                    })
                    .collect();
                let chart = Chart {
                    title: format!("{} — {name}", r.case),
                    x: "t (s)".into(),
                    y: name.clone(),
                    series,
                    ..Chart::default()
                };
                let file = format!("sweep_{name}.png");
                figs.add(
                    &file,
                    format!("{name} over time for every density ratio"),
                    plots::line_chart(&dir.join(&file), &chart),
                );
            }
        }
    }
}

/// The particle snapshots, coloured by phase, speed and pressure.
fn snapshot_figures(r: &CaseResult, figs: &mut Figures) -> std::io::Result<()> {
    let dir = figs.dir;
    let mut snaps: Vec<_> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.starts_with("snapshot_") && n.ends_with(".csv"))
        .collect();
    snaps.sort();
    for name in snaps {
        let Some((cols, rows)) = read_csv(&dir.join(&name)) else {
            continue;
        };
        let c = |n: &str| cols.iter().position(|x| x == n);
        let (Some(kx), Some(ky), Some(ku), Some(kv), Some(kp), Some(kph)) =
            (c("x"), c("y"), c("u"), c("v"), c("p"), c("phase"))
        else {
            continue;
        };
        let xy: Vec<(f64, f64)> = rows.iter().map(|r| (r[kx], r[ky])).collect();
        let stem = name.trim_end_matches(".csv");
        let label = stem.trim_start_matches("snapshot_");
        for (colour, key, vals) in [
            (
                Colour::Phase,
                "phase",
                rows.iter().map(|r| r[kph]).collect::<Vec<_>>(),
            ),
            (
                Colour::Speed,
                "speed",
                rows.iter()
                    .map(|r| (r[ku] * r[ku] + r[kv] * r[kv]).sqrt())
                    .collect(),
            ),
            (
                Colour::Pressure,
                "pressure",
                rows.iter().map(|r| r[kp]).collect(),
            ),
        ] {
            let file = format!("{stem}_{key}.png");
            figs.add(
                &file,
                format!("particles at {label}, coloured by {key}"),
                plots::particles(
                    &dir.join(&file),
                    &format!("{} {label}", r.case),
                    &xy,
                    &vals,
                    colour,
                ),
            );
        }
    }
    Ok(())
}

/// Where the stepping's time went: each stage's seconds and share, largest first (empty for
/// derived results).
fn stages_html(r: &CaseResult) -> String {
    let Some(st) = r.stage_seconds else {
        return String::new();
    };
    let mut stages = st.named();
    let total: f64 = stages.iter().map(|s| s.1).sum();
    if total <= 0.0 {
        return String::new();
    }
    stages.sort_by(|a, b| b.1.total_cmp(&a.1));
    let parts: Vec<String> = stages
        .iter()
        .filter(|s| s.1 > 0.0)
        .map(|(name, t)| format!("{name} {t:.2} s ({:.0} %)", 100.0 * t / total))
        .collect();
    let searches = if r.neighbour_rebuilds > 0 {
        format!(
            "; the reused neighbour lists searched afresh {} times",
            r.neighbour_rebuilds
        )
    } else {
        String::new()
    };
    format!(
        "<p>Stages of the stepping: {}{searches}.</p>\n",
        parts.join(", ")
    )
}

/// The page's HTML: the run, its outcome, checks, plots, files and parameters.
fn page(dir: &Path, r: &CaseResult, figs: &[(String, String)]) -> String {
    let mut h = String::new();
    let gov: Vec<String> = r
        .dt_governing
        .iter()
        .map(|(k, v)| format!("{k}: {v} steps"))
        .collect();
    h.push_str(&page_head(&r.case));
    let _ = write!(
        h,
        "<p><a href=\"../index.html\">← all cases</a></p>\n<h1>{0} <span class=\"{1}\">{1}</span></h1>\n<p>Profile {2}, {3} particles, Δx = {4} m, kernel {5}, {6} steps to t = {7:.4} s, {8:.3e} particle-steps/s ({9} neighbour passes per step, {10:.1} neighbours per particle), {11:.1} s wall, {12} threads, commit <code>{13}</code>. Δt from {14:.3e} to {15:.3e} s, governed by {16}.</p>\n",
        esc(&r.case),
        case_status(r),
        esc(&r.profile),
        r.particles,
        num(r.dx),
        esc(&r.kernel),
        r.steps,
        r.sim_time,
        r.particle_steps_per_second,
        r.force_passes_per_step,
        r.neighbours_per_particle,
        r.wall_seconds,
        r.threads,
        esc(&r.git_commit),
        r.dt_range[0],
        r.dt_range[1],
        esc(&gov.join(", "))
    );
    h.push_str(&stages_html(r));
    h.push_str(&outcome_html(r));
    if !r.checks.is_empty() {
        h.push_str("<h2>Checks</h2>\n");
        h.push_str(&checks_table(r));
    }
    if !figs.is_empty() {
        h.push_str("<h2>Plots</h2>\n");
        for (file, caption) in figs {
            let _ = writeln!(h, "<figure><img src=\"{0}\" alt=\"{1}\" loading=\"lazy\"><figcaption>{1}</figcaption></figure>", esc(file), esc(caption));
        }
    }
    h.push_str("<h2>Files</h2>\n<ul>");
    for f in ["result.json", "series.csv", "case.toml"] {
        if dir.join(f).is_file() {
            let _ = write!(h, "<li><a href=\"{f}\">{f}</a></li>");
        }
    }
    h.push_str("</ul>\n");
    if let Ok(toml) = std::fs::read_to_string(dir.join("case.toml")) {
        let _ = write!(h, "<h2>Parameters used</h2>\n<pre>{}</pre>\n", esc(&toml));
    }
    h.push_str("</body></html>\n");
    h
}
