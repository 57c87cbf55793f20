//! What the console shows: each case's result, the exit code of a run of cases.

use std::process::ExitCode;
use validation::results::{CaseResult, Status};

/// Writes `text` to standard output. A reader that has gone away (`validation list | head`)
/// ends the program quietly with success, as other command-line tools do, instead of the
/// panic of `println!`; any other failure to write is an error (exit code 2).
pub fn emit(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(2);
    }
}

pub fn print_result(r: &CaseResult) {
    eprint!("{}", result_lines(r));
}

/// The lines that tell how a case ended: its status and figures, then each check that is
/// unresolved or failed.
pub fn result_lines(r: &CaseResult) -> String {
    use std::fmt::Write;
    let mut text = String::new();
    let passed = r.checks.iter().filter(|c| c.pass).count();
    let what = match r.status {
        Status::Pass if r.judged_nothing() => "ran to its end (no checks)".to_string(),
        Status::Pass => "pass".to_string(),
        Status::Fail => "FAIL".to_string(),
        Status::Unresolved => "UNRESOLVED".to_string(),
        Status::Inconclusive => "INCONCLUSIVE".to_string(),
        Status::Diverged => {
            let d = r
                .divergence
                .as_ref()
                .expect("diverged results carry their divergence");
            format!(
                "DIVERGED at step {}, t = {:.6} s, particle {}: {}",
                d.step, d.time, d.particle, d.reason
            )
        }
        Status::Error => format!("ERROR: {}", r.error.as_deref().unwrap_or("")),
    };
    let _ = writeln!(
        text,
        "{:<28} {what}  ({passed}/{} checks, {} particles, {} steps, {:.2e} particle-steps/s, {:.1} s)",
        r.case,
        r.checks.len(),
        r.particles,
        r.steps,
        r.particle_steps_per_second,
        r.wall_seconds
    );
    for c in r.checks.iter().filter(|c| c.inconclusive.is_some()) {
        let _ = writeln!(
            text,
            "    inconclusive {}: {}",
            c.id,
            c.inconclusive.as_deref().unwrap_or("")
        );
    }
    for c in r.checks.iter().filter(|c| c.unresolved.is_some()) {
        let _ = writeln!(
            text,
            "    unresolved {}: {}",
            c.id,
            c.unresolved.as_deref().unwrap_or("")
        );
    }
    for c in r.checks.iter().filter(|c| c.failed()) {
        let _ = writeln!(
            text,
            "    failed {}: value {} vs reference {} (tolerance {} {:?})",
            c.id, c.value, c.reference, c.tolerance, c.tolerance_kind
        );
    }
    text
}

pub fn exit_for(results: &[CaseResult]) -> ExitCode {
    let bad: Vec<String> = results
        .iter()
        .filter(|r| r.status != Status::Pass)
        .map(|r| format!("{} ({:?})", r.case, r.status).to_lowercase())
        .collect();
    if bad.is_empty() {
        let unchecked = results.iter().filter(|r| r.judged_nothing()).count();
        if unchecked == 0 {
            eprintln!("all {} cases passed", results.len());
        } else {
            eprintln!(
                "all {} cases ran to their end; {unchecked} of them declare no checks, so nothing was judged there",
                results.len()
            );
        }
        return ExitCode::SUCCESS;
    }
    eprintln!(
        "{} of {} cases did not pass: {}",
        bad.len(),
        results.len(),
        bad.join(", ")
    );
    if results
        .iter()
        .any(|r| matches!(r.status, Status::Diverged | Status::Error))
    {
        ExitCode::from(2)
    } else {
        ExitCode::from(1)
    }
}
