//! `validation`: run the cases, compare with reference data, write results and the report.

use clap::{Args, Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use validation::cases::{self, Profile};
use validation::results::{read_results, CaseResult, Status};
use validation::runner::{self, Job};

#[derive(Parser)]
#[command(
    name = "validation",
    version,
    about = "Runs the SPH validation cases, checks them against reference data and writes the report"
)]
struct Cli {
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the registered cases and their profiles.
    List,
    /// Run one case: a registered name or the path of a TOML case file.
    Run(RunArgs),
    /// Run every case (or one shard of them), then build the report.
    All(AllArgs),
    /// Rebuild the report from the results already in the output folder (merges shards).
    Report(ReportArgs),
    /// Compare two result folders: every check's change, flipped checks, throughput ratio.
    Compare(CompareArgs),
    /// Time whole steps of a case and print one JSON object (throughput).
    Bench(BenchArgs),
}

#[derive(Args)]
struct BenchArgs {
    /// Registered case name or case file (default: the wet dam break with Wendland C2).
    #[arg(long, default_value = "dam-break-wet-wendland-c2")]
    case: String,
    /// Target particle count: Δx is scaled from the standard profile to reach it, and the
    /// step becomes adaptive (CFL 0.25).
    #[arg(long)]
    particles: Option<usize>,
    /// Steps to time (after 10 warm-up steps).
    #[arg(long, default_value_t = 200)]
    steps: u64,
    /// Override a case key (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = solver::case::parse_override)]
    sets: Vec<(String, String)>,
}

#[derive(Args)]
struct CompareArgs {
    /// The reference result folder.
    base: PathBuf,
    /// The result folder to judge.
    new: PathBuf,
    /// Where to write the HTML page (default NEW/compare.html).
    #[arg(long)]
    html: Option<PathBuf>,
}

#[derive(Args)]
struct Common {
    /// Resolution profile.
    #[arg(long, value_enum, default_value = "standard")]
    profile: Profile,
    /// Output folder.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
    /// Override a case key, e.g. --set numerics.kernel=wendland_c2 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = solver::case::parse_override)]
    sets: Vec<(String, String)>,
    /// No progress output.
    #[arg(long)]
    quiet: bool,
    /// Also write ParaView files (OUT/CASE/vtk/particles_*.vtk and particles.pvd) at every
    /// output time.
    #[arg(long)]
    vtk: bool,
    /// Run each case N times, members 1..N from initial positions perturbed by at most
    /// 1e-6 Δx (seeded, deterministic; member 0 unperturbed, written where a single run
    /// writes, the others in OUT/CASE/ensemble/member-K): a check passes or fails only where
    /// every member agrees, else it is inconclusive. Without it, the rising-bubble runs of
    /// the standard profile run as ensembles of three, every other case once.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    ensemble: Option<u64>,
}

impl Common {
    /// The ensemble size of case `name`: `--ensemble`, else the case's default.
    fn members(&self, name: &str) -> u64 {
        self.ensemble
            .unwrap_or_else(|| cases::find(name).map_or(1, |r| r.members(self.profile)))
    }
}

#[derive(Args)]
struct RunArgs {
    /// Registered case name or path of a case file.
    case: String,
    #[command(flatten)]
    common: Common,
    /// Write a checkpoint (OUT/CASE/checkpoint.bin) every this many simulated seconds.
    #[arg(long, value_name = "SIM_SECONDS", value_parser = parse_positive)]
    checkpoint_every: Option<f64>,
    /// Continue from the case's last checkpoint, if there is one.
    #[arg(long)]
    resume: bool,
}

fn parse_positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v.is_finite() => Ok(v),
        _ => Err(format!("`{s}` is not a positive number of seconds")),
    }
}

#[derive(Args)]
struct AllArgs {
    #[command(flatten)]
    common: Common,
    /// Run only the I-th of N shares of the cases (1-based), e.g. --shard 2/4.
    #[arg(long, value_parser = parse_shard)]
    shard: Option<(usize, usize)>,
    /// Cases run side by side, the threads shared out among them (each case gets
    /// threads / jobs, at least one). The results are bitwise those of `--jobs 1`.
    #[arg(long, default_value_t = DEFAULT_JOBS, value_parser = clap::value_parser!(u64).range(1..))]
    jobs: u64,
}

/// Cases side by side by default: see `docs/performance.md` for the measurement.
const DEFAULT_JOBS: u64 = 2;

#[derive(Args)]
struct ReportArgs {
    /// Folder with the results.
    #[arg(long, default_value = "reports")]
    out: PathBuf,
}

fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("`{s}` is not a shard I/N with 1 <= I <= N (for example 2/4)");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (i.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
    if n == 0 || i == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

fn job_for(name: &str, c: &Common) -> Result<Job<'static>, Box<CaseResult>> {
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

/// Writes `text` to standard output. A reader that has gone away (`validation list | head`)
/// ends the program quietly with success, as other command-line tools do, instead of the
/// panic of `println!`; any other failure to write is an error (exit code 2).
fn emit(text: &str) {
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

fn print_result(r: &CaseResult) {
    eprint!("{}", result_lines(r));
}

/// The lines that tell how a case ended: its status and figures, then each check that is
/// unresolved or failed.
fn result_lines(r: &CaseResult) -> String {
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

fn exit_for(results: &[CaseResult]) -> ExitCode {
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

fn bench(a: BenchArgs) -> ExitCode {
    let load = |sets: &[(String, String)]| -> Result<solver::case::Case, String> {
        match cases::find(&a.case) {
            Some(reg) => reg.load(Profile::Standard, sets),
            None => cases::load_path(Path::new(&a.case), Profile::Standard, sets)
                .map(|(loaded, _)| loaded),
        }
        .map(|loaded| loaded.case)
        .map_err(|e| e.to_string())
    };
    let mut case = match load(&a.sets) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(n) = a.particles {
        let est = case.estimated_particles().max(1.0);
        let dx = case.numerics.dx * (est / n as f64).sqrt();
        let mut sets = a.sets.clone();
        sets.push(("numerics.dx".into(), format!("{dx:e}")));
        // A rescaled Δx needs its own stable step: a fixed one would break the acoustic limit.
        sets.push((
            "time.step".into(),
            "{ mode = \"adaptive\", cfl = 0.25 }".into(),
        ));
        case = match load(&sets) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
    }
    let mut sim = match solver::scheme::Simulation::new(&case) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    // The steps run on a worker of the pool, as a harness run does (`runner::concurrent`):
    // from outside it, every parallel section would wake a worker and wait for it.
    let run = |sim: &mut solver::scheme::Simulation, steps: u64| -> Result<f64, String> {
        rayon::scope(|_| {
            let t0 = std::time::Instant::now();
            for _ in 0..steps {
                sim.step().map_err(|e| e.to_string())?;
            }
            Ok(t0.elapsed().as_secs_f64())
        })
    };
    if let Err(e) = run(&mut sim, 10) {
        eprintln!("error: warm-up: {e}");
        return ExitCode::from(2);
    }
    sim.reset_stage_seconds();
    let rebuilds_before = sim.neighbour_rebuilds();
    let seconds = match run(&mut sim, a.steps) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let n = sim.n_fluid();
    let out = serde_json::json!({
        "case": a.case,
        "particles": n,
        "steps": a.steps,
        "seconds": seconds,
        "particle_steps_per_second": n as f64 * a.steps as f64 / seconds,
        "threads": rayon::current_num_threads(),
        "neighbours_per_particle": sim.mean_neighbours(),
        "force_passes_per_step": sim.force_passes_per_step(),
        "kernel": case.numerics.kernel.name(),
        "dx": case.numerics.dx,
        "stage_seconds": sim.stage_seconds(),
        "neighbour_rebuilds": sim.neighbour_rebuilds() - rebuilds_before,
    });
    emit(&format!("{out}\n"));
    ExitCode::SUCCESS
}

/// Computes every derived result whose inputs are all in `out`, writes it, prints it.
fn derive_all(out: &Path) -> Vec<CaseResult> {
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
        let r = validation::ensemble::derive_over_members(out, &inputs, |m| d.derive(m));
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(e) = cases::check_registry() {
        eprintln!("error: the case files do not register: {e}");
        return ExitCode::from(2);
    }
    if let Some(n) = cli.threads {
        if n == 0 {
            eprintln!("error: --threads must be at least 1");
            return ExitCode::from(2);
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .expect("thread pool is built once");
    }
    match cli.command {
        Command::List => list(),
        Command::Run(a) => run(a),
        Command::All(a) => all(a),
        Command::Bench(a) => bench(a),
        Command::Compare(a) => compare(a),
        Command::Report(a) => report(a),
    }
}

/// `list`: the registered cases, file by file (each run with its variant's reason and its
/// level), and the derived results.
fn list() -> ExitCode {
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

/// `run`: one case (an ensemble of it with `--ensemble`).
fn run(a: RunArgs) -> ExitCode {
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
/// or with `members` > 1 their combination ([`validation::ensemble::combine`]), written over
/// member 0's `result.json`.
fn combined(ran: Vec<CaseResult>, members: u64, out: &Path) -> CaseResult {
    if members == 1 {
        return ran.into_iter().next().expect("one member");
    }
    let r = validation::ensemble::combine(&ran);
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
fn all(a: AllArgs) -> ExitCode {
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
fn largest_first(names: &[String], c: &Common) -> Vec<String> {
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

/// `compare`: two result folders side by side.
fn compare(a: CompareArgs) -> ExitCode {
    let html = a.html.unwrap_or_else(|| a.new.join("compare.html"));
    match validation::compare::compare(&a.base, &a.new, &html) {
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
fn report(a: ReportArgs) -> ExitCode {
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
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: cannot write the report in {}: {e}", a.out.display());
            ExitCode::from(2)
        }
    }
}
