//! Observers: what each family of cases samples over time and how it turns the samples into
//! checks (each file names its observer in `[harness]`; `crate::cases` builds it).
//!
//! * [`dam_break`]: the wet bed against Stoker's solution, the dry bed against the experiments;
//! * [`still_tank`]: water at rest against hydrostatics;
//! * [`laplace`]: a static drop; [`relaxation`]: the paper's squares relaxing to a disk;
//!   [`rounding`]: a square relaxing with a consistent EOS; [`square`]: the paper's claims of
//!   both;
//! * [`rising`]: the paper's rising bubbles (cases A and B); [`hysing`]: Hysing et al.'s
//!   test case 1;
//! * [`declared`]: the probes and checks a case file declares, beside any of them.

pub mod dam_break;
pub mod declared;
pub mod hysing;
pub mod laplace;
pub mod relaxation;
pub mod rising;
pub mod rounding;
pub mod square;
pub mod still_tank;

use crate::results::{Check, Series};
use solver::scheme::Simulation;

/// The basis of a tolerance chosen without data.
pub(crate) const ASSUMED: &str =
    "assumed, not from data: fixed before the first run and never changed after";

/// Records what a case measures and turns it into checks.
pub trait Observer {
    /// Names of the probe columns (without `t`).
    fn columns(&self) -> Vec<String>;
    /// Probe values now (one per column).
    fn sample(&mut self, sim: &Simulation) -> Vec<f64>;
    /// Times at which [`Observer::at_time`] is called and a snapshot written, s.
    fn snapshot_times(&self) -> Vec<f64> {
        Vec::new()
    }
    /// Called at the first step at or after each snapshot time.
    fn at_time(&mut self, _target: f64, _sim: &Simulation) {}
    /// The checks, from the recorded series and snapshots.
    fn checks(&self, series: &Series) -> Vec<Check>;
    /// The checks a run that diverged still gives: those its samples before the divergence
    /// decide (e.g. the force at t = 0); none by default.
    fn checks_before_divergence(&self, _series: &Series) -> Vec<Check> {
        Vec::new()
    }
    /// Case-specific data for the report (and for sweeps over runs), from the recorded series.
    fn extra(&self, _series: &Series) -> serde_json::Value {
        serde_json::Value::Null
    }
    /// State to carry through a checkpoint (what `at_time`/`sample` accumulated).
    fn save_state(&self) -> serde_json::Value {
        serde_json::Value::Null
    }
    /// Restores what [`Observer::save_state`] returned.
    fn load_state(&mut self, _state: &serde_json::Value) {}
    /// Whether the run has reached what it was for (e.g. the bubble reached the top) and may
    /// stop before `time.end`; asked after each sample.
    fn finished(&self) -> bool {
        false
    }
}

/// The observer of a case file that names none: no probes of its own (its declared probes
/// and checks follow, [`declared::WithDeclared`]).
pub struct FileOnly;

impl Observer for FileOnly {
    fn columns(&self) -> Vec<String> {
        Vec::new()
    }
    fn sample(&mut self, _sim: &Simulation) -> Vec<f64> {
        Vec::new()
    }
    fn checks(&self, _series: &Series) -> Vec<Check> {
        Vec::new()
    }
}

/// The observer of a case file without a `[harness]` section, and `observer = "generic"`:
/// energy and momentum over time, no checks (the file's declared probes and checks follow,
/// [`declared::WithDeclared`]).
pub struct Generic;

impl Observer for Generic {
    fn columns(&self) -> Vec<String> {
        [
            "kinetic_energy",
            "momentum_x",
            "momentum_y",
            "max_speed",
            "mean_density",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }
    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let f = &sim.fluid;
        let p = f.momentum();
        let vmax = f.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let rho = f.rho.iter().sum::<f64>() / f.len().max(1) as f64;
        vec![f.kinetic_energy(), p.x, p.y, vmax, rho]
    }
    fn checks(&self, _series: &Series) -> Vec<Check> {
        Vec::new()
    }
}
