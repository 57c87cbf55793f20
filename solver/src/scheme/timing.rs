//! Where the time goes: wall-clock seconds per stage of the scheme.

use std::time::Instant;

/// Wall-clock seconds spent in each stage of the scheme since the simulation was built (or
/// since [`super::Simulation::reset_stage_seconds`]); the bench command prints them.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StageSeconds {
    /// The health check and the time-step limits (one pass at the end of each step).
    pub limits_and_health: f64,
    /// Integrator updates of x, v, ρ.
    pub integrate: f64,
    /// Smoothing length, cell sort and permutation of the columns.
    pub sort: f64,
    /// Neighbour lists (fluid-fluid with ∇W/r per pair, fluid-wall, wall-fluid) and, with the
    /// Eq. 5 viscosity, the fluid part of the strain rate summed in the same pass.
    pub neighbours: f64,
    /// EOS and wall extrapolation.
    pub eos_and_walls: f64,
    /// The surface-tension model.
    pub surface_tension: f64,
    /// The Eq. 5 strain rate from the fluid sums of the search, with the walls' part, and
    /// μ ε̇/ρ² (the fluid pairs' work is in `neighbours`).
    pub strain_rate: f64,
    /// The force pass (continuity and momentum).
    pub forces: f64,
    /// Particle shifting or the transport velocity (its displacement and extra stress).
    pub shifting: f64,
}

impl StageSeconds {
    /// Every stage with a name for people, in the order of a step.
    pub fn named(&self) -> [(&'static str, f64); 9] {
        [
            ("limits and health", self.limits_and_health),
            ("integrator", self.integrate),
            ("sort", self.sort),
            ("neighbour lists", self.neighbours),
            ("EOS and walls", self.eos_and_walls),
            ("surface tension", self.surface_tension),
            ("strain rate", self.strain_rate),
            ("forces", self.forces),
            ("shifting", self.shifting),
        ]
    }

    /// The stages of [`super::Simulation::compute_derivatives`], summed.
    pub fn derivatives(&self) -> f64 {
        self.sort
            + self.neighbours
            + self.eos_and_walls
            + self.surface_tension
            + self.strain_rate
            + self.forces
            + self.shifting
    }
}

/// Wall-clock laps of the stages of one evaluation.
pub(super) struct Stopwatch(Instant);

impl Stopwatch {
    pub(super) fn start() -> Stopwatch {
        Stopwatch(Instant::now())
    }

    /// Adds the time since the last lap (or the start) to `slot`.
    pub(super) fn lap(&mut self, slot: &mut f64) {
        let now = Instant::now();
        *slot += (now - self.0).as_secs_f64();
        self.0 = now;
    }
}
