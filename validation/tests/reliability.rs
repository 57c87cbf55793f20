//! Reliability: kill and resume, refused checkpoints (thread-count reproducibility of every
//! quick case is in `quick_profile.rs`, which runs the whole profile anyway).

mod common;

use common::{bin, read, tmp};
use std::path::Path;
use std::process::Command;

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
