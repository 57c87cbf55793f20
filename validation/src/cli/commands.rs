//! `list`, `compare` and `report`.

use super::args::{CompareArgs, ReportArgs};
use super::output::emit;
use super::run::derive_all;
use std::process::ExitCode;
use validation::cases;
use validation::results::read_results;

/// `list`: the registered cases, file by file (each run with its variant's reason and its
/// level), and the derived results.
pub fn list() -> ExitCode {
    use std::fmt::Write;
    let mut text = String::from(
        "profiles: quick (tests), standard (default), paper (the paper's resolution)\n",
    );
    let mut file = "";
    for r in cases::registry() {
        if r.file != file {
            file = &r.file;
            let _ = writeln!(text, "\n{file}: {}", r.file_summary);
        }
        let mut what = Vec::new();
        if let Some(reason) = &r.reason {
            what.push(format!("variant: {reason}"));
        }
        if let Some(level) = &r.level {
            what.push(format!("level: {level}"));
        }
        if what.is_empty() {
            what.push("the file as written".to_string());
        }
        let _ = writeln!(text, "  {:<42} {}", r.name, what.join("; "));
    }
    text.push_str("\nderived results:\n");
    for d in cases::derived() {
        let _ = writeln!(
            text,
            "  {:<42} {} (from {})",
            d.name,
            d.summary,
            d.inputs.join(", ")
        );
    }
    emit(&text);
    ExitCode::SUCCESS
}

/// `compare`: two result folders side by side.
pub fn compare(a: CompareArgs) -> ExitCode {
    let html = a.html.unwrap_or_else(|| a.new.join("compare.html"));
    match validation::report::compare::compare(&a.base, &a.new, &html) {
        Ok((text, _)) => {
            emit(&text);
            eprintln!("comparison page: {}", html.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!(
                "error: cannot compare {} with {}: {e}",
                a.base.display(),
                a.new.display()
            );
            ExitCode::from(2)
        }
    }
}

/// `report`: the derived results and the report from the results in a folder.
pub fn report(a: ReportArgs) -> ExitCode {
    derive_all(&a.out);
    let all = match read_results(&a.out) {
        Ok(all) if all.is_empty() => {
            eprintln!("error: no */result.json in {}", a.out.display());
            return ExitCode::from(2);
        }
        Ok(all) => all,
        Err(e) => {
            eprintln!("error: cannot read results in {}: {e}", a.out.display());
            return ExitCode::from(2);
        }
    };
    match validation::report::write(&a.out, &all) {
        Ok(()) => {
            eprintln!(
                "report of {} cases: {}",
                all.len(),
                a.out.join("index.html").display()
            );
            if let Some(to) = &a.findings {
                if let Err(e) = std::fs::copy(a.out.join("findings.md"), to) {
                    eprintln!("error: cannot write {}: {e}", to.display());
                    return ExitCode::from(2);
                }
                eprintln!("findings: {}", to.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: cannot write the report in {}: {e}", a.out.display());
            ExitCode::from(2)
        }
    }
}
