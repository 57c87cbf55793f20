//! The walkthrough of `docs/guide-case.md`, run as a new user would: the case file and the
//! reference CSV are taken from the guide's code blocks (```toml file=… and ```csv file=…),
//! written to an empty folder, run with `validation run`, and the report is rebuilt; the
//! case's page, its declared probes and its checks must appear.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The guide's code blocks that name a file: (file name, text without the list indentation).
fn blocks(guide: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut lines = guide.lines();
    while let Some(line) = lines.next() {
        let t = line.trim_start();
        let Some(rest) = t.strip_prefix("```") else {
            continue;
        };
        let Some(name) = rest
            .split_whitespace()
            .find_map(|w| w.strip_prefix("file="))
        else {
            continue;
        };
        let indent = line.len() - t.len();
        let mut text = String::new();
        for l in lines.by_ref() {
            if l.trim_start().starts_with("```") {
                break;
            }
            text.push_str(l.get(indent..).unwrap_or(l.trim_start()));
            text.push('\n');
        }
        out.push((name.to_string(), text));
    }
    out
}

fn empty_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn validation(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_validation"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("validation runs")
}

/// Rebuilds the report of `dir/reports` and returns its `index.html`.
fn rebuilt_index(dir: &Path) -> String {
    let report = validation(dir, &["report"]);
    assert!(
        report.status.success(),
        "{}",
        String::from_utf8_lossy(&report.stderr)
    );
    std::fs::read_to_string(dir.join("reports/index.html")).unwrap()
}

#[test]
fn the_guide_case_runs_and_its_checks_reach_the_report() {
    let guide = include_str!("../../docs/guide-case.md");
    let files = blocks(guide);
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        ["my-dam-break.toml", "front.csv"],
        "the guide's files"
    );
    let dir = empty_dir("guide-case");
    for (name, text) in &files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let run = validation(
        &dir,
        &["--threads", "1", "run", "my-dam-break.toml", "--quiet"],
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    let stderr = String::from_utf8_lossy(&run.stderr);
    // A check may pass or fail (exit code 1); it must not be an error (exit code 2).
    assert_ne!(run.status.code(), Some(2), "{stdout}\n{stderr}");
    let result = std::fs::read_to_string(dir.join("reports/my-dam-break/result.json")).unwrap();
    let r: serde_json::Value = serde_json::from_str(&result).unwrap();
    assert!(
        matches!(r["status"].as_str(), Some("pass" | "fail")),
        "{}",
        r["status"]
    );
    let ids: Vec<&str> = r["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["front:rms_to_curve", "energy:time_of_max"]);
    for c in r["checks"].as_array().unwrap() {
        assert!(c["value"].as_f64().is_some_and(f64::is_finite), "{c}");
    }
    let series = std::fs::read_to_string(dir.join("reports/my-dam-break/series.csv")).unwrap();
    let header = series.lines().next().unwrap();
    assert!(header.ends_with(",front,energy"), "{header}");
    let index = rebuilt_index(&dir);
    assert!(index.contains("my-dam-break"));
    let page = std::fs::read_to_string(dir.join("reports/my-dam-break/index.html")).unwrap();
    for needle in [
        "front:rms_to_curve",
        "Martin &amp; Moyce",
        "energy:time_of_max",
    ] {
        assert!(page.contains(needle), "the case page lacks {needle}");
    }
    // A mistake in the file is refused with its key, and nothing runs.
    let bad = std::fs::read_to_string(dir.join("my-dam-break.toml"))
        .unwrap()
        .replace("file = \"front.csv\"", "file = \"missing.csv\"");
    std::fs::write(dir.join("bad.toml"), bad).unwrap();
    let out = validation(
        &dir,
        &["run", "bad.toml", "--quiet", "--out", "bad-reports"],
    );
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(out.status.code(), Some(2), "{text}");
    assert!(text.contains("checks[0].file"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A case file without checks runs, and the console and the report say nothing was judged
/// rather than that it passed.
#[test]
fn a_case_without_checks_is_not_called_a_pass() {
    let dir = empty_dir("no-checks");
    // The project's still tank as a plain file, without the harness's sections (its checks
    // come with the observer its `[harness]` names); shortened and coarsened to a few steps.
    let tank = include_str!("../cases/still-tank.toml");
    let plain = &tank[..tank.find("\n[harness]").expect("the file has a [harness]")];
    std::fs::write(dir.join("tank.toml"), plain).unwrap();
    let run = validation(
        &dir,
        &[
            "--threads",
            "1",
            "run",
            "tank.toml",
            "--quiet",
            "--set",
            "time.end=0.002",
            "--set",
            "numerics.dx=0.05",
        ],
    );
    let (stdout, stderr) = (
        String::from_utf8_lossy(&run.stdout),
        String::from_utf8_lossy(&run.stderr),
    );
    assert_eq!(run.status.code(), Some(0), "{stdout}\n{stderr}");
    assert!(stderr.contains("ran to its end (no checks)"), "{stderr}");
    assert!(!stderr.contains(" pass "), "{stderr}");
    assert!(stderr.contains("1 of them declare no checks"), "{stderr}");
    // The report says so too: the case's row, its heading and its page, and the counts.
    let index = rebuilt_index(&dir);
    let page = std::fs::read_to_string(dir.join("reports/tank/index.html")).unwrap();
    for (name, html) in [("index.html", &index), ("the case page", &page)] {
        assert!(html.contains(">no checks<"), "{name} lacks 'no checks'");
        assert!(!html.contains(">pass<"), "{name} calls the run a pass");
    }
    assert!(index.contains("1 with no checks"), "the counts");
    // And `compare` of the folder with itself.
    let cmp = validation(&dir, &["compare", "reports", "reports"]);
    let text = String::from_utf8_lossy(&cmp.stdout);
    assert!(cmp.status.success(), "{text}");
    assert!(text.contains("tank: no checks -> no checks"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}
