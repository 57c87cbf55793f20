//! The subcommands' arguments.

use clap::Args;
use std::path::PathBuf;
use validation::cases::{self, Profile};

#[derive(Args)]
pub struct BenchArgs {
    /// Registered case name or case file (default: the wet dam break with Wendland C2).
    #[arg(long, default_value = "dam-break-wet-wendland-c2")]
    pub case: String,
    /// Target particle count: Δx is scaled from the standard profile to reach it, and the
    /// step becomes adaptive (CFL 0.25).
    #[arg(long)]
    pub particles: Option<usize>,
    /// Steps to time (after 10 warm-up steps).
    #[arg(long, default_value_t = 200)]
    pub steps: u64,
    /// Override a case key (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = solver::case::parse_override)]
    pub sets: Vec<(String, String)>,
}

#[derive(Args)]
pub struct CompareArgs {
    /// The reference result folder.
    pub base: PathBuf,
    /// The result folder to judge.
    pub new: PathBuf,
    /// Where to write the HTML page (default NEW/compare.html).
    #[arg(long)]
    pub html: Option<PathBuf>,
}

#[derive(Args)]
pub struct Common {
    /// Resolution profile.
    #[arg(long, value_enum, default_value = "standard")]
    pub profile: Profile,
    /// Output folder.
    #[arg(long, default_value = "reports")]
    pub out: PathBuf,
    /// Override a case key, e.g. --set numerics.kernel=wendland_c2 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = solver::case::parse_override)]
    pub sets: Vec<(String, String)>,
    /// No progress output.
    #[arg(long)]
    pub quiet: bool,
    /// Also write ParaView files (OUT/CASE/vtk/particles_*.vtk and particles.pvd) at every
    /// output time.
    #[arg(long)]
    pub vtk: bool,
    /// Run each case N times, members 1..N from initial positions perturbed by at most
    /// 1e-6 Δx (seeded, deterministic; member 0 unperturbed, written where a single run
    /// writes, the others in OUT/CASE/ensemble/member-K): a check passes or fails only where
    /// every member agrees, else it is inconclusive. Without it, the rising-bubble runs of
    /// the standard profile run as ensembles of three, every other case once.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub ensemble: Option<u64>,
}

impl Common {
    /// The ensemble size of case `name`: `--ensemble`, else the case's default.
    pub fn members(&self, name: &str) -> u64 {
        self.ensemble
            .unwrap_or_else(|| cases::find(name).map_or(1, |r| r.members(self.profile)))
    }
}

#[derive(Args)]
pub struct RunArgs {
    /// Registered case name or path of a case file.
    pub case: String,
    #[command(flatten)]
    pub common: Common,
    /// Write a checkpoint (OUT/CASE/checkpoint.bin) every this many simulated seconds.
    #[arg(long, value_name = "SIM_SECONDS", value_parser = parse_positive)]
    pub checkpoint_every: Option<f64>,
    /// Continue from the case's last checkpoint, if there is one.
    #[arg(long)]
    pub resume: bool,
}

pub fn parse_positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v.is_finite() => Ok(v),
        _ => Err(format!("`{s}` is not a positive number of seconds")),
    }
}

#[derive(Args)]
pub struct AllArgs {
    #[command(flatten)]
    pub common: Common,
    /// Run only the I-th of N shares of the cases (1-based), e.g. --shard 2/4.
    #[arg(long, value_parser = parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// Cases run side by side, the threads shared out among them (each case gets
    /// threads / jobs, at least one). The results are bitwise those of `--jobs 1`.
    #[arg(long, default_value_t = DEFAULT_JOBS, value_parser = clap::value_parser!(u64).range(1..))]
    pub jobs: u64,
}

/// Cases side by side by default: see `docs/performance.md` for the measurement.
pub const DEFAULT_JOBS: u64 = 2;

#[derive(Args)]
pub struct ReportArgs {
    /// Folder with the results.
    #[arg(long, default_value = "reports")]
    pub out: PathBuf,
    /// Also write the findings (`OUT/findings.md`) to this file, e.g. docs/findings.md.
    #[arg(long, value_name = "FILE")]
    pub findings: Option<PathBuf>,
}

pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("`{s}` is not a shard I/N with 1 <= I <= N (for example 2/4)");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (i.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
    if n == 0 || i == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}
