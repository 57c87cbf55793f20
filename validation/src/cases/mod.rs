//! The case registry: every case the harness runs, read from the case files of
//! `validation/cases/` (embedded in the binary, so the harness runs from anywhere).
//!
//! A registered case is a case file ([`mod@file`]: its levels, profiles, variants and derived
//! results are data in the file) and the observer the file names, which records probes over
//! time and turns them into checks ([`crate::observers`]), beside the probes and checks the
//! file declares. [`registry`] builds the names from the files: `<file>`, `<file>-<level>`,
//! `<file>-<variant>`, `<file>-<variant>-<level>`.

pub mod file;
mod registry;
mod runs;

pub use registry::{check_registry, derived, find, load_path, registry, Derived, Registered};

/// Resolution and length of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Profile {
    /// For tests: all quick runs together well under 5 minutes on 2 cores.
    Quick,
    /// The default: resolved enough that the checks mean something.
    Standard,
    /// The paper's particle counts, Δt and end times.
    Paper,
}

impl Profile {
    /// Name used in results.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Quick => "quick",
            Profile::Standard => "standard",
            Profile::Paper => "paper",
        }
    }
}
