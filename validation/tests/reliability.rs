//! Reliability: kill and resume, refused checkpoints, thread-count reproducibility.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_validation"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("validation-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

const CASE: &str = "dam-break-dry-wendland-c2";

/// `validation run CASE --profile quick --quiet EXTRA... --out OUT`.
fn quick_run(out: &Path, extra: &[&str]) -> Command {
    let mut c = bin();
    c.args(["run", CASE, "--profile", "quick", "--quiet"])
        .args(extra)
        .arg("--out")
        .arg(out);
    c
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// SIGKILL at a random moment, resume, and the final state and every probe are bitwise
/// identical to an uninterrupted run (snapshots hold shortest round-trip numbers).
#[test]
fn a_killed_run_resumes_to_a_bitwise_identical_result() {
    let (a, b) = (tmp("killed"), tmp("whole"));
    let st = quick_run(&b, &[]).status().unwrap();
    assert!(matches!(st.code(), Some(0 | 1)));
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .subsec_nanos();
    let delay = 150 + (nanos % 700) as u64;
    let mut child = quick_run(&a, &["--checkpoint-every", "0.02"])
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(delay));
    child.kill().unwrap(); // SIGKILL on Unix
    let _ = child.wait();
    let had_checkpoint = a.join(CASE).join("checkpoint.bin").is_file();
    println!("killed after {delay} ms; checkpoint present: {had_checkpoint}");
    let st = quick_run(&a, &["--checkpoint-every", "0.02", "--resume"])
        .status()
        .unwrap();
    assert!(matches!(st.code(), Some(0 | 1)));
    for f in ["snapshot_final.csv", "series.csv"] {
        assert!(
            read(&a.join(CASE).join(f)) == read(&b.join(CASE).join(f)),
            "{f} differs after resume"
        );
    }
    let ra: serde_json::Value =
        serde_json::from_slice(&read(&a.join(CASE).join("result.json"))).unwrap();
    let rb: serde_json::Value =
        serde_json::from_slice(&read(&b.join(CASE).join("result.json"))).unwrap();
    assert_eq!(ra["checks"], rb["checks"]);
    assert_eq!(ra["steps"], rb["steps"]);
    let _ = (std::fs::remove_dir_all(&a), std::fs::remove_dir_all(&b));
}

/// Resumes the short quick run in `out`; returns what it printed on stderr.
fn resume_short(out: &Path) -> String {
    let o = quick_run(out, &["--resume", "--set", "time.end=0.12"])
        .output()
        .unwrap();
    String::from_utf8_lossy(&o.stderr).to_string()
}

#[test]
fn a_checkpoint_from_another_case_or_version_is_refused() {
    let a = tmp("refuse");
    let st = quick_run(
        &a,
        &["--checkpoint-every", "0.05", "--set", "time.end=0.12"],
    )
    .status()
    .unwrap();
    assert!(st.code().is_some());
    let ck = read(&a.join(CASE).join("checkpoint.bin"));
    // Same folder name, other settings: refused.
    let o = quick_run(
        &a,
        &[
            "--resume",
            "--set",
            "numerics.eta=1.4",
            "--set",
            "time.end=0.12",
        ],
    )
    .output()
    .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("checkpoint belongs to another case or other settings"),
        "{err}"
    );
    // Another format version: refused with both versions named.
    let mut bad = ck.clone();
    bad[8..12].copy_from_slice(&99u32.to_le_bytes());
    std::fs::write(a.join(CASE).join("checkpoint.bin"), &bad).unwrap();
    let err = resume_short(&a);
    assert!(
        err.contains("checkpoint format version 99, this solver reads version 2"),
        "{err}"
    );
    // Not a checkpoint at all.
    std::fs::write(a.join(CASE).join("checkpoint.bin"), b"garbage").unwrap();
    let err = resume_short(&a);
    assert!(err.contains("not a checkpoint of this solver"), "{err}");
    let _ = std::fs::remove_dir_all(&a);
}

/// `--threads 2 all --profile quick --jobs 2 --shard I/2` for both halves into `out`, then
/// `report --out out` (which merges them).
fn sharded_quick_run(out: &Path) {
    for shard in ["1/2", "2/2"] {
        let st = bin()
            .args([
                "--threads",
                "2",
                "all",
                "--profile",
                "quick",
                "--quiet",
                "--jobs",
                "2",
                "--shard",
                shard,
                "--out",
            ])
            .arg(out)
            .status()
            .unwrap();
        assert!(matches!(st.code(), Some(0..=2)), "shard {shard}: {st}");
    }
    let st = bin().args(["report", "--out"]).arg(out).status().unwrap();
    assert!(st.success(), "report of the shards: {st}");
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

/// Every quick case gives identical probes and final states with two threads of its own
/// (`--threads 4 --jobs 2`: two cases side by side) and with one (`--threads 2 --jobs 2`)
/// in two shards merged by `report` (the same summary too). The runs run at the same time
/// (results must not depend on the machine's load either).
#[test]
fn every_quick_case_is_identical_across_thread_counts_reruns_and_shards() {
    let shards = tmp("shards");
    let sharding = {
        let d = shards.clone();
        std::thread::spawn(move || sharded_quick_run(&d))
    };
    let whole = tmp("t4-jobs2");
    let st = bin()
        .args([
            "--threads",
            "4",
            "all",
            "--profile",
            "quick",
            "--quiet",
            "--jobs",
            "2",
            "--out",
        ])
        .arg(&whole)
        .status()
        .unwrap();
    assert!(matches!(st.code(), Some(0..=2)), "4 threads, 2 jobs: {st}");
    sharding.join().expect("the sharded run");
    assert_same_summaries(&shards, &whole);
    let names: Vec<&str> = validation::cases::registry()
        .iter()
        .map(|r| r.name)
        .collect();
    let mut compared = 0;
    for name in &names {
        for f in ["series.csv", "snapshot_final.csv", "snapshot_t0.csv"] {
            let base = whole.join(name).join(f);
            if !base.is_file() {
                continue;
            }
            assert!(
                read(&shards.join(name).join(f)) == read(&base),
                "{name}/{f} differs between two threads per case and one in two shards"
            );
            compared += 1;
        }
    }
    assert!(
        compared >= 2 * names.len(),
        "only {compared} files compared"
    );
    let _ = (
        std::fs::remove_dir_all(&whole),
        std::fs::remove_dir_all(&shards),
    );
}
