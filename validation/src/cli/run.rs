//! `run` and `all`: cases run as jobs (ensembles as their members), the derived results, the
//! report.

use super::args::{AllArgs, Common, RunArgs};
use super::output::{exit_for, print_result, result_lines};
use std::path::Path;
use std::process::ExitCode;
use validation::cases;
use validation::results::{read_results, CaseResult};
use validation::runner::{self, Job};

pub fn job_for(name: &str, c: &Common) -> Result<Job<'static>, Box<CaseResult>> {
    let error = |n: &str, e: String| Box::new(runner::error_result(n, c.profile, e));
    if let Some(reg) = cases::find(name) {
        let loaded = reg
            .load(c.profile, &c.sets)
            .map_err(|e| error(&reg.name, e.to_string()))?;
        let observer = reg
            .observe(&loaded)
            .map_err(|e| error(&reg.name, e.to_string()))?;
        return Ok(Job {
            name: reg.name.clone(),
            profile: c.profile,
            case: loaded.case,
            file: reg.file.clone(),
            observer,
            checkpoint_every: None,
            resume: false,
            vtk: c.vtk,
            member: 0,
        });
    }
    let path = Path::new(name);
    if path.extension().is_some_and(|e| e == "toml") || path.exists() {
        let (loaded, observer) =
            cases::load_path(path, c.profile, &c.sets).map_err(|e| error(name, e.to_string()))?;
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("custom")
            .to_string();
        return Ok(Job {
            name: stem,
            profile: c.profile,
            case: loaded.case,
            file: name.to_string(),
            observer,
            checkpoint_every: None,
            resume: false,
            vtk: c.vtk,
            member: 0,
        });
    }
    let names: Vec<&str> = cases::registry().iter().map(|r| r.name.as_str()).collect();
    Err(error(
        name,
        format!(
            "no case named `{name}` and no such case file; registered cases: {}",
            names.join(", ")
        ),
    ))
}

/// Computes every derived result whose inputs are all in `out`, writes it, prints it.
pub fn derive_all(out: &Path) -> Vec<CaseResult> {
    let have = read_results(out).unwrap_or_default();
    let mut made = Vec::new();
    for d in cases::derived() {
        let inputs: Vec<CaseResult> = d
            .inputs
            .iter()
            .filter_map(|n| have.iter().find(|r| r.case == *n).cloned())
            .collect();
        if inputs.len() != d.inputs.len() {
            continue;
        }
        let r = validation::judge::ensemble::derive_over_members(out, &inputs, |m| d.derive(m));
        if let Ok(text) = serde_json::to_string_pretty(&r) {
            let _ = validation::results::write_atomic(
                &out.join(&d.name).join("result.json"),
                text.as_bytes(),
            );
        }
        print_result(&r);
        made.push(r);
    }
    made
}

/// `run`: one case (an ensemble of it with `--ensemble`).
pub fn run(a: RunArgs) -> ExitCode {
    let display = runner::Display::new(a.common.quiet);
    let members = a.common.members(&a.case);
    let threads = rayon::current_num_threads();
    let tasks: Vec<(String, u64)> = (0..members).map(|k| (a.case.clone(), k)).collect();
    let ran = runner::concurrent::run(
        &tasks,
        1,
        threads,
        |(name, k)| match job_for(name, &a.common) {
            Ok(mut job) => {
                job.checkpoint_every = a.checkpoint_every;
                job.resume = a.resume;
                job.member = *k;
                runner::run(job, &a.common.out, &display)
            }
            Err(r) => *r,
        },
        |_, _| {},
    );
    let result = combined(ran, members, &a.common.out);
    print_result(&result);
    exit_for(std::slice::from_ref(&result))
}

/// The result of one case from its members' (in order, member 0 first): member 0's alone,
/// or with `members` > 1 their combination ([`validation::judge::ensemble::combine`]), written over
/// member 0's `result.json`.
pub fn combined(ran: Vec<CaseResult>, members: u64, out: &Path) -> CaseResult {
    if members == 1 {
        return ran.into_iter().next().expect("one member");
    }
    let r = validation::judge::ensemble::combine(&ran);
    if let Ok(text) = serde_json::to_string_pretty(&r) {
        let _ = validation::results::write_atomic(
            &out.join(&r.case).join("result.json"),
            text.as_bytes(),
        );
    }
    r
}

/// `all`: every case of the shard (`--jobs` of them at a time, the largest first), the
/// derived results, the report.
pub fn all(a: AllArgs) -> ExitCode {
    let names: Vec<&str> = cases::registry().iter().map(|r| r.name.as_str()).collect();
    let mine: Vec<String> = names
        .iter()
        .enumerate()
        .filter(|(k, _)| a.shard.is_none_or(|(i, n)| k % n == i - 1))
        .map(|(_, n)| n.to_string())
        .collect();
    let jobs = usize::try_from(a.jobs).unwrap_or(usize::MAX);
    let threads = (rayon::current_num_threads() / jobs).max(1);
    let order = largest_first(&mine, &a.common);
    let display = runner::Display::new(a.common.quiet);
    let tasks: Vec<(String, u64)> = order
        .iter()
        .flat_map(|n| (0..a.common.members(n)).map(move |k| (n.clone(), k)))
        .collect();
    let ran = runner::concurrent::run(
        &tasks,
        jobs,
        threads,
        |(name, k)| match job_for(name, &a.common) {
            Ok(mut job) => {
                job.member = *k;
                runner::run(job, &a.common.out, &display)
            }
            Err(r) => *r,
        },
        |(name, k), r| {
            if a.common.members(name) == 1 {
                display.println(&result_lines(r));
            } else {
                display.println(&format!("  {} member {k}: done\n", r.case));
            }
        },
    );
    let mut results: Vec<CaseResult> = Vec::new();
    for n in &mine {
        let of_case: Vec<CaseResult> = tasks
            .iter()
            .zip(&ran)
            .filter(|((name, _), _)| name == n)
            .map(|(_, r)| r.clone())
            .collect();
        let members = a.common.members(n);
        let r = combined(of_case, members, &a.common.out);
        if members > 1 {
            print_result(&r);
        }
        results.push(r);
    }
    results.extend(derive_all(&a.common.out));
    match read_results(&a.common.out).and_then(|all| validation::report::write(&a.common.out, &all))
    {
        Ok(()) => eprintln!("report: {}", a.common.out.join("index.html").display()),
        Err(e) => eprintln!(
            "error: cannot write the report in {}: {e}",
            a.common.out.display()
        ),
    }
    exit_for(&results)
}

/// The cases ordered by their expected work, the largest first, so that the last case to
/// start is a short one: the particle-steps of the result already in the output folder
/// when every case has one, else each case's particle count times its end time over its
/// first step.
pub fn largest_first(names: &[String], c: &Common) -> Vec<String> {
    let previous = read_results(&c.out).unwrap_or_default();
    let done = |name: &str| {
        previous
            .iter()
            .find(|r| r.case == name && r.profile == c.profile.name() && r.steps > 0)
            .map(|r| r.particles as f64 * r.steps as f64)
    };
    let estimate = |name: &str| {
        let case = cases::find(name)?.load(c.profile, &c.sets).ok()?.case;
        let sim = solver::scheme::Simulation::new(&case).ok()?;
        Some(sim.n_fluid() as f64 * case.time.end / sim.limits().dt)
    };
    let done: Vec<Option<f64>> = names.iter().map(|n| done(n)).collect();
    let all_done = done.iter().all(Option::is_some);
    let mut costed: Vec<(f64, &String)> = names
        .iter()
        .zip(&done)
        .map(|(n, d)| {
            let work = if all_done { *d } else { estimate(n) };
            (work.unwrap_or(0.0), n)
        })
        .collect();
    costed.sort_by(|a, b| b.0.total_cmp(&a.0));
    costed.into_iter().map(|(_, n)| n.clone()).collect()
}
