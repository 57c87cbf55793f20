//! The case registry: every case the harness runs, read from the case files of
//! `validation/cases/` (embedded in the binary, so the harness runs from anywhere).
//!
//! A registered case is a case file ([`mod@file`]: its levels, profiles, variants and derived
//! results are data in the file) and the observer the file names, which records probes over
//! time and turns them into checks, beside the probes and checks the file declares
//! ([`declared`]). [`registry`] builds the names from the files: `<file>`, `<file>-<level>`,
//! `<file>-<variant>`, `<file>-<variant>-<level>`.

pub mod dam_break;
pub mod declared;
pub mod file;
pub mod hysing;
mod registry;
pub mod rising;
pub mod rounding;
pub mod still_tank;
pub mod surface;

use crate::results::Check;
pub use registry::{check_registry, derived, find, load_path, registry, Derived, Registered};
use solver::particles::V2;
use solver::scheme::Simulation;
use solver::surface::Interface;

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

/// Probes over time, as a table with `t` first.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Column names, `t` first.
    pub columns: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

impl Series {
    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }
}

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

/// Geometry of one phase's body: volume-weighted centroid and vertical velocity, area, the
/// highest particle, and the boundary points (the phase's particles flagged as interface,
/// free surface or unfitted interface by the surface-tension stage).
pub(crate) struct Body {
    pub centre: V2,
    pub vy: f64,
    pub area: f64,
    pub top: f64,
    pub boundary: Vec<[f64; 2]>,
}

/// The [`Body`] of `phase` now.
pub(crate) fn body(sim: &Simulation, phase: u8) -> Body {
    let f = &sim.fluid;
    let (mut c, mut vy, mut a) = (V2::zeros(), 0.0, 0.0);
    let mut top = f64::NEG_INFINITY;
    let mut boundary = Vec::new();
    for i in 0..f.len() {
        if f.phase[i] != phase {
            continue;
        }
        let v = f.mass[i] / f.rho[i];
        c += v * f.pos[i];
        vy += v * f.vel[i].y;
        a += v;
        top = top.max(f.pos[i].y);
        if matches!(
            sim.surface.flag.get(i),
            Some(Interface::Interface | Interface::FreeSurface | Interface::NoFit)
        ) {
            boundary.push([f.pos[i].x, f.pos[i].y]);
        }
    }
    Body {
        centre: c / a,
        vy: vy / a,
        area: a,
        top,
        boundary,
    }
}

/// The outline of a phase's body (contour perimeter and circularity,
/// [`crate::metrics::contour`]) and its integrity (share of its particles in its largest
/// connected cluster, [`crate::metrics::cluster`]).
pub(crate) struct BodyShape {
    pub outline: crate::metrics::contour::Outline,
    pub integrity: f64,
}

/// The [`BodyShape`] of `phase` now.
pub(crate) fn body_shape(sim: &Simulation, phase: u8) -> BodyShape {
    let f = &sim.fluid;
    let member: Vec<bool> = f.phase.iter().map(|&p| p == phase).collect();
    let vol: Vec<f64> = f.mass.iter().zip(&f.rho).map(|(m, r)| m / r).collect();
    BodyShape {
        outline: crate::metrics::contour::outline(&f.pos, &vol, &member),
        integrity: integrity(sim, &member),
    }
}

/// The share of the particles `member` selects in their largest connected cluster, over the
/// simulation's neighbour lists ([`crate::metrics::cluster`]).
fn integrity(sim: &Simulation, member: &[bool]) -> f64 {
    let n = sim.fluid.len();
    let lists = sim.fluid_neighbours();
    let pairs = (0..n).flat_map(|i| lists.get(i).iter().map(move |&j| (i, j as usize)));
    crate::metrics::cluster::largest_cluster_share(n, member, pairs)
}

/// The share of the particles of `phase` that started in `block` in their largest connected
/// cluster ([`crate::metrics::cluster`]): one bubble's integrity while others share its phase.
pub(crate) fn block_integrity(sim: &Simulation, phase: u8, block: u16) -> f64 {
    let f = &sim.fluid;
    let member: Vec<bool> = (0..f.len())
        .map(|i| f.phase[i] == phase && f.block[i] == block)
        .collect();
    integrity(sim, &member)
}

/// Marks the checks in `checks` that `on_body` selects unresolved when the body's integrity
/// (`integrity` at the times `t`; NaN where it does not count) fell below
/// [`crate::metrics::cluster::INTEGRITY_THRESHOLD`] at some sample: what they measure was no
/// longer one body.
pub(crate) fn unresolved_if_broken(
    checks: &mut [Check],
    t: &[f64],
    integrity: &[f64],
    what: &str,
    on_body: impl Fn(&Check) -> bool,
) {
    let threshold = crate::metrics::cluster::INTEGRITY_THRESHOLD;
    let worst = t
        .iter()
        .zip(integrity)
        .filter(|(_, s)| s.is_finite())
        .min_by(|a, b| a.1.total_cmp(b.1));
    if let Some((&at, &share)) = worst {
        if share < threshold {
            let why = format!(
                "the {what} broke up: {:.1} % of its particles in its largest cluster at t = {at:.3} s (below {:.0} %)",
                100.0 * share,
                100.0 * threshold
            );
            for c in checks.iter_mut().filter(|c| on_body(c)) {
                c.mark_unresolved(&why);
            }
        }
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
