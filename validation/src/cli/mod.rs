//! The `validation` command line: its subcommands ([`args`]), running cases one at a time or
//! all of them ([`run`]), timing steps ([`bench`]), listing, comparing and reporting
//! ([`commands`]), and what the console shows ([`output`]).

pub mod args;
pub mod bench;
pub mod commands;
pub mod output;
pub mod run;

use args::{AllArgs, BenchArgs, CompareArgs, ReportArgs, RunArgs};
use clap::{Parser, Subcommand};
use std::process::ExitCode;
use validation::cases;

#[derive(Parser)]
#[command(
    name = "validation",
    version,
    about = "Runs the SPH validation cases, checks them against reference data and writes the report"
)]
pub struct Cli {
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    pub threads: Option<usize>,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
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

/// Parses the command line and runs the subcommand.
pub fn main() -> ExitCode {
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
        Command::List => commands::list(),
        Command::Run(a) => run::run(a),
        Command::All(a) => run::all(a),
        Command::Bench(a) => bench::bench(a),
        Command::Compare(a) => commands::compare(a),
        Command::Report(a) => commands::report(a),
    }
}
