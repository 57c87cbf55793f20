//! The quick profile end to end: `validation all --profile quick` writes a result for every
//! registered case and a summary, in the results contract; the summaries are snapshotted, one
//! snapshot per case file (rounded to what the profile resolves, no step counts, no timings);
//! and the same cases run with another thread count, in two merged shards, give bitwise the
//! same series and snapshots.

mod common;

use common::{bin, read, tmp};
use std::path::Path;
use std::process::Command;

/// `validation --threads T all --profile quick --quiet --jobs 2`: two cases side by side,
/// T/2 threads each.
fn quick_all(threads: &str) -> Command {
    let mut c = bin();
    c.args(["--threads", threads, "all", "--profile", "quick", "--quiet"])
        .args(["--jobs", "2"]);
    c
}

/// The whole quick profile with two threads per case.
fn run_quick(out: &Path) -> std::process::Output {
    quick_all("4")
        .arg("--out")
        .arg(out)
        .output()
        .expect("the validation binary runs")
}

/// The quick profile with one thread per case, as `--shard 1/2` and `--shard 2/2` into `out`,
/// then `report --out out` (which merges them).
fn sharded_quick_run(out: &Path) {
    for shard in ["1/2", "2/2"] {
        let st = quick_all("2")
            .args(["--shard", shard, "--out"])
            .arg(out)
            .status()
            .unwrap();
        assert!(matches!(st.code(), Some(0..=2)), "shard {shard}: {st}");
    }
    let st = bin().args(["report", "--out"]).arg(out).status().unwrap();
    assert!(st.success(), "report of the shards: {st}");
}

fn round(v: f64, sig: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let m = 10f64.powi(sig - 1 - v.abs().log10().floor() as i32);
    (v * m).round() / m
}

/// The whole quick profile, twice at the same time (results must not depend on the
/// machine's load either): with two threads per case, checked against the results contract
/// and snapshotted, and with one thread per case in two shards merged by `report`, which
/// must give the same summary and bitwise the same series and snapshots, case by case.
#[test]
fn quick_profile_writes_every_result_and_the_summary() {
    let shards = tmp("quick-shards");
    let sharding = {
        let d = shards.clone();
        std::thread::spawn(move || sharded_quick_run(&d))
    };
    let out = tmp("quick");
    let o = run_quick(&out);
    let stderr = String::from_utf8_lossy(&o.stderr);
    // Exit code 0 (all pass), 1 (a check failed) or 2 (a case diverged or errored): all are
    // reported outcomes; a crash is not.
    assert!(matches!(o.status.code(), Some(0..=2)), "crashed: {stderr}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let cases = summary["cases"].as_array().unwrap();
    let mut names: Vec<&str> = validation::cases::registry()
        .iter()
        .map(|r| r.name.as_str())
        .collect();
    names.extend(validation::cases::derived().iter().map(|d| d.name.as_str()));
    assert_eq!(cases.len(), names.len(), "{stderr}");
    let mut families: std::collections::BTreeMap<String, String> = Default::default();
    for (c, name) in cases.iter().zip(&names) {
        assert_eq!(c["case"], *name);
        assert_contract(name, c);
        let dir = out.join(name);
        assert!(dir.join("result.json").is_file(), "{name}");
        let derived = validation::cases::derived().iter().any(|d| d.name == *name);
        if !derived {
            assert!(dir.join("series.csv").is_file(), "{name}: no series");
            assert!(
                dir.join("snapshot_t0.csv").is_file(),
                "{name}: no initial snapshot"
            );
        }
        families
            .entry(family_of(name))
            .or_default()
            .push_str(&rounded_summary(name, c));
    }
    assert!(out.join("index.html").is_file());
    every_link_resolves(&out);
    comparing_a_run_with_itself_flips_nothing(&out);
    for (family, text) in &families {
        insta::assert_snapshot!(family.as_str(), text);
    }
    insta::assert_snapshot!("claims", claims_summary(&out));
    sharding.join().expect("the sharded run");
    assert_same_summaries(&shards, &out);
    assert_same_files(&shards, &out);
    let _ = (
        std::fs::remove_dir_all(&out),
        std::fs::remove_dir_all(&shards),
    );
}

/// The case file a result belongs to (a derived result's is the file that declares it): its
/// regression snapshot is that family's.
fn family_of(name: &str) -> String {
    let file = validation::cases::find(name)
        .map(|r| r.file.clone())
        .or_else(|| {
            let d = validation::cases::derived().iter().find(|d| d.name == name);
            d.map(|d| d.file.clone())
        })
        .expect("a registered run or derived result");
    let stem = std::path::Path::new(&file).file_stem().unwrap();
    stem.to_string_lossy().into_owned()
}

/// Every key of the results contract in a result and its checks.
fn assert_contract(name: &str, c: &serde_json::Value) {
    for key in [
        "case",
        "profile",
        "status",
        "particles",
        "steps",
        "sim_time",
        "wall_seconds",
        "particle_steps_per_second",
        "threads",
        "git_commit",
        "checks",
    ] {
        assert!(c.get(key).is_some(), "{name}: no `{key}`");
    }
    for k in c["checks"].as_array().unwrap() {
        for key in [
            "id",
            "metric",
            "at",
            "value",
            "reference",
            "tolerance",
            "tolerance_kind",
            "unit",
            "source",
            "pass",
        ] {
            assert!(k.get(key).is_some(), "{name}: check without `{key}`");
        }
    }
}

/// A result as its regression snapshot holds it, rounded to what the quick profile resolves:
/// its status, particle count and end time (3 significant digits), each check's value (2)
/// beside its reference and tolerance (3, so that a changed tolerance shows) and its verdict,
/// and a divergence's reason; no step counts, no timings (measurements of the machine, not
/// of the physics).
fn rounded_summary(name: &str, c: &serde_json::Value) -> String {
    let mut snap = format!(
        "{name}: {} particles={} t={}\n",
        c["status"].as_str().unwrap(),
        c["particles"],
        round(c["sim_time"].as_f64().unwrap(), 3)
    );
    for k in c["checks"].as_array().unwrap() {
        let verdict = if k.get("unresolved").is_some() {
            "UNRESOLVED"
        } else if k.get("inconclusive").is_some() {
            "INCONCLUSIVE"
        } else if k["pass"].as_bool().unwrap() {
            "pass"
        } else {
            "FAIL"
        };
        snap.push_str(&format!(
            "  {} = {} (ref {} ± {} {}) {verdict}\n",
            k["id"].as_str().unwrap(),
            round(k["value"].as_f64().unwrap_or(f64::NAN), 2),
            round(k["reference"].as_f64().unwrap_or(f64::NAN), 3),
            round(k["tolerance"].as_f64().unwrap_or(f64::NAN), 3),
            k["tolerance_kind"].as_str().unwrap(),
        ));
    }
    if let Some(d) = c["divergence"].as_object() {
        snap.push_str(&format!(
            "  diverged ({})\n",
            d["reason"].as_str().unwrap_or("")
        ));
    }
    snap
}

/// The summary of two merged shards equals an unsharded run's, case by case.
fn assert_same_summaries(sharded: &Path, whole: &Path) {
    let load = |d: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap()
    };
    let (sa, sb) = (load(sharded), load(whole));
    let (ca, cb) = (
        sa["cases"].as_array().unwrap(),
        sb["cases"].as_array().unwrap(),
    );
    assert_eq!(ca.len(), cb.len());
    for (x, y) in ca.iter().zip(cb) {
        for key in [
            "case",
            "status",
            "particles",
            "steps",
            "sim_time",
            "checks",
            "divergence",
            "dx",
        ] {
            assert_eq!(
                x[key], y[key],
                "{}: `{key}` differs in the shards",
                x["case"]
            );
        }
    }
}

/// Every case's series and first and final snapshots are byte for byte the same in both runs.
fn assert_same_files(sharded: &Path, whole: &Path) {
    let names: Vec<&str> = validation::cases::registry()
        .iter()
        .map(|r| r.name.as_str())
        .collect();
    let mut compared = 0;
    for name in &names {
        for f in ["series.csv", "snapshot_final.csv", "snapshot_t0.csv"] {
            let base = whole.join(name).join(f);
            if !base.is_file() {
                continue;
            }
            assert!(
                read(&sharded.join(name).join(f)) == read(&base),
                "{name}/{f} differs between two threads per case and one in two shards"
            );
            compared += 1;
        }
    }
    assert!(
        compared >= 2 * names.len(),
        "only {compared} files compared"
    );
}

/// The claims page's table (`claims.json`), rounded: each claim's verdict on each rung and on
/// the last, each measure's reading on each rung, at the coarser level and in the readings,
/// its verdict and reason.
fn claims_summary(out: &Path) -> String {
    let claims: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("claims.json")).unwrap()).unwrap();
    let mut text = String::new();
    let reading = |r: &serde_json::Value| {
        if r.is_null() {
            return "-".to_string();
        }
        format!(
            "{} {} {}",
            r["case"].as_str().unwrap(),
            round(r["value"].as_f64().unwrap_or(f64::NAN), 3),
            r["verdict"].as_str().unwrap()
        )
    };
    let list = |v: &serde_json::Value| -> String {
        let items: Vec<String> = v.as_array().unwrap().iter().map(reading).collect();
        items.join("; ")
    };
    for c in claims.as_array().unwrap() {
        let rungs: Vec<&str> = c["rung_verdicts"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        text.push_str(&format!(
            "{} ({}): [{}] -> {}: {}\n",
            c["code"].as_str().unwrap(),
            c["ladder"].as_str().unwrap(),
            rungs.join(", "),
            c["verdict"].as_str().unwrap(),
            c["summary"].as_str().unwrap()
        ));
        for m in c["measures"].as_array().unwrap() {
            text.push_str(&format!(
                "  {} [{}] coarser: [{}] readings: [{}] -> {} ({})\n",
                m["check"].as_str().unwrap(),
                list(&m["rungs"]),
                list(&m["coarser"]),
                list(&m["readings"]),
                m["verdict"].as_str().unwrap(),
                m["reason"].as_str().unwrap()
            ));
        }
    }
    assert!(
        text.contains("A1 (A): ") && text.contains("D1 (D): "),
        "{text}"
    );
    text
}

/// Every `href` and `src` of the report's pages names a file that exists, relative to the
/// page (the report works offline from its folder), and every PNG is under 300 KB.
fn every_link_resolves(out: &Path) {
    let mut pages = vec![out.join("index.html")];
    assert!(out.join("claims.html").is_file(), "no claims page");
    pages.push(out.join("claims.html"));
    // The scorecard cases are in every profile, so the page is always written.
    assert!(out.join("scorecard.html").is_file(), "no scorecard page");
    pages.push(out.join("scorecard.html"));
    for e in std::fs::read_dir(out).unwrap().flatten() {
        let p = e.path().join("index.html");
        if p.is_file() {
            pages.push(p);
        }
    }
    let mut links = 0;
    for page in &pages {
        let html = std::fs::read_to_string(page).unwrap();
        assert!(
            !html.contains("http://") && !html.contains("https://"),
            "{}: network link",
            page.display()
        );
        for attr in ["href=\"", "src=\""] {
            for part in html.split(attr).skip(1) {
                let target = part.split('"').next().unwrap();
                let file = target.split('#').next().unwrap();
                if file.is_empty() {
                    continue;
                }
                let path = page.parent().unwrap().join(file);
                assert!(
                    path.is_file(),
                    "{} links to missing {}",
                    page.display(),
                    file
                );
                if file.ends_with(".png") {
                    let size = std::fs::metadata(&path).unwrap().len();
                    assert!(size < 300 * 1024, "{file}: {size} bytes");
                }
                links += 1;
            }
        }
    }
    assert!(links > pages.len(), "the pages link to nothing");
}

fn comparing_a_run_with_itself_flips_nothing(out: &Path) {
    let o = bin().arg("compare").arg(out).arg(out).output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.trim_end().ends_with("0 checks flipped"), "{text}");
    assert!(out.join("compare.html").is_file());
}

#[test]
fn an_unknown_case_is_an_error_result_naming_the_registered_ones() {
    let out = tmp("unknown");
    let o = bin()
        .args(["run", "no-such-case", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("no case named `no-such-case`") && stderr.contains("dam-break-wet"),
        "{stderr}"
    );
}

#[test]
fn bad_arguments_are_refused_with_a_message() {
    for (args, expect) in [
        (vec!["all", "--shard", "3/2"], "is not a shard I/N"),
        (vec!["all", "--shard", "x"], "is not a shard I/N"),
        (
            vec!["run", "dam-break-dry", "--set", "numerics.dx"],
            "is not KEY=VALUE",
        ),
        (
            vec!["run", "dam-break-dry", "--profile", "huge"],
            "invalid value 'huge'",
        ),
    ] {
        let o = bin().args(&args).output().unwrap();
        assert!(!o.status.success(), "{args:?} accepted");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
    }
}

#[test]
fn a_bad_set_value_is_an_error_result_naming_the_key() {
    let out = tmp("badset");
    let o = bin()
        .args([
            "run",
            "dam-break-dry",
            "--quiet",
            "--set",
            "numerics.dx=-1",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("key `numerics.dx`: must be greater than zero, got -1"),
        "{stderr}"
    );
}

/// Output to a reader that has gone away (`validation list | head`) ends the program quietly
/// with success: no panic, nothing on standard error. The pipe's read end is closed before
/// the program starts, so every write fails with a broken pipe.
#[test]
fn a_closed_output_pipe_ends_the_program_quietly() {
    for args in [
        vec!["list"],
        vec!["bench", "--particles", "500", "--steps", "2"],
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = bin()
            .args(&args)
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{args:?}: {:?} {stderr}", o.status);
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}
