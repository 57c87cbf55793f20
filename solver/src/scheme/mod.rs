//! The scheme: the [`Simulation`], its step and the list of stages.
//!
//! # One step
//! 1. choose Δt (fixed, or the smallest of the limits in [`crate::timestep`]);
//! 2. integrate ([`crate::integrate`]): `verlet` (one evaluation of the rates per step) or
//!    `symplectic` (two);
//! 3. each evaluation ([`Simulation::compute_derivatives`]) runs the stages in order:
//!    smoothing length and cell sort ([`search::sort`]) → EOS ([`pressure`]) → neighbour
//!    lists, which store ∇W_ij/r_ij per pair and sum the fluid part of the strain rate
//!    (Eq. 5) in the same pass ([`search`]) → wall extrapolation
//!    ([`crate::boundary::adami2012`]) → surface tension ([`crate::surface`]) → the strain
//!    rate with the walls' part ([`strain_rate`]) → continuity and momentum (Eq. 4) with
//!    gravity and the optional buoyancy of Eq. 6 ([`forces`]; the pressure terms read the
//!    hydrostatic split of [`pressure`] when the case asks for it) → the optional viscous
//!    transpose term ([`viscous_transpose`]). The two passes over fluid
//!    pairs (the search with the strain rate, and the forces) take each pair once and add its
//!    terms to both particles ([`crate::neighbours::scatter`]);
//! 4. health check ([`crate::health`]): NaN/∞, density band, domain box, in one pass with
//!    the extremes the next step's limits need.
//!
//! Density is integrated like velocity (continuity equation, Eq. 4), so the singular
//! `zhang2022` kernel is never evaluated at r = 0.
//!
//! # Determinism
//! Neighbour lists are built in chunks fixed by the particles alone; the symmetric pair
//! passes add in fixed blocks, each in index order ([`crate::neighbours::scatter`]); every other sum is
//! a gather over a list in its order. So results are bitwise identical for any thread count.

pub mod density_gradient;
mod evaluate;
pub mod forces;
mod initial_projection;
pub mod kernel_correction;
pub mod list_reuse;
pub mod pressure;
pub mod regularisation;
pub mod search;
mod settings;
pub mod strain_rate;
mod timing;
pub mod viscous_transpose;

pub use crate::phases::PhaseConsts;
pub use settings::{GradientCorrection, Settings};
pub use timing::StageSeconds;

use crate::case::{Case, Integrator, StepControl, Viscosity};
use crate::error::{CaseError, Diverged, DivergenceReason};
use crate::health;
use crate::integrate::{symplectic, verlet};
use crate::kernel::KernelKind;
use crate::neighbours::scatter::BlockScatter;
use crate::neighbours::ChunkedLists;
use crate::particles::{Fluid, PermuteScratch, Sym2, WallParticles, V2};
use crate::setup;
use crate::surface::SurfaceState;
use crate::timestep::{self, DtLimits, StateExtremes};
use evaluate::shift_of;
use search::Neighbours;
use std::time::Instant;

/// What one step did.
#[derive(Debug, Clone, Copy)]
pub struct StepInfo {
    /// The limits and the step taken.
    pub limits: DtLimits,
    /// Fluid-fluid neighbour pairs (directed) this step.
    pub pairs: usize,
}

/// Per-particle quantities derived from the state at each evaluation (in the fluid's
/// current order).
#[derive(Debug, Clone, Default)]
pub struct Derived {
    /// Sound speed, m/s.
    pub sound_speed: Vec<f64>,
    /// Volume m/ρ, m².
    pub volume: Vec<f64>,
    /// 1/ρ, m³/kg.
    pub inv_rho: Vec<f64>,
    /// 1/m, 1/kg.
    pub inv_mass: Vec<f64>,
    /// The particle's own part of the pair stress over ρ² in Eq. 4, [xx, xy, yy] in
    /// Pa m⁶/kg²: μ ε̇/ρ² − (p/ρ²) I in the paper's pressure form, μ ε̇/ρ² alone in Hu &
    /// Adams' (whose pressure term is not a sum of the two sides); μ ε̇/ρ² is zero but with
    /// the Eq. 5 viscosity. The EOS stage writes the pressure part and the strain-rate stage
    /// adds the viscous one.
    pub stress: Vec<Sym2>,
    /// Shifting velocity δu of [`regularisation::shifting`], or the advection velocity's difference ṽ − v
    /// of [`regularisation::transport_velocity`], m/s (empty without either).
    pub shift_velocity: Vec<V2>,
    /// Renormalised density gradient of [`density_gradient`], kg/m⁴ (empty unless the
    /// density diffusion or the transport velocity's density convection uses it).
    pub density_gradient: Vec<V2>,
    /// Kernel gradient correction L of [`kernel_correction`], [xx, xy, yy] (empty unless the
    /// case asks for it).
    pub kernel_correction: Vec<Sym2>,
    /// The pressure the pair sums read under the hydrostatic split, p − p_h, Pa
    /// ([`pressure`]; empty without the split, when they read p).
    pub split_pressure: Vec<f64>,
}

/// A running simulation.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The case it runs.
    pub case: Case,
    /// The case's settings, resolved once.
    pub settings: Settings,
    /// Per-phase constants, by phase index.
    pub phases: Vec<PhaseConsts>,
    /// Fluid particles (in cell order; see `Fluid::id`).
    pub fluid: Fluid,
    /// Wall particles.
    pub walls: WallParticles,
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// The limits of the last step.
    pub last_limits: DtLimits,
    /// The last step taken, s (0 before the first; the Verlet scheme needs it).
    pub last_dt: f64,
    /// Derived per-particle columns of this evaluation.
    pub derived: Derived,
    /// Interface flags, curvature, normals and surface-tension accelerations of this step.
    pub surface: SurfaceState,
    surface_scratch: crate::surface::Scratch,
    shifting_scratch: regularisation::Scratch,
    transport_scratch: regularisation::transport_velocity::Scratch,
    /// The step the next evaluation's rates are for, s: the transport velocity's ṽ − v
    /// = ½Δt â depends on it (the step under way; at the end of a step, that step's).
    evaluation_dt: f64,
    pub(crate) neighbours: Neighbours,
    permute_scratch: PermuteScratch,
    /// Block buffers of the symmetric fluid-fluid force pass.
    pair_sums: BlockScatter,
    /// Block buffers of the fluid part of the strain rate (summed in the search).
    strain_sums: BlockScatter,
    stage: StageSeconds,
    /// How many times the wall guard moved a particle back inside.
    guard_events: u64,
    /// What the guard moved in the current step.
    guard_step: crate::boundary::guard::Moved,
    /// The guard's rate over its window of steps.
    guard_rate: crate::boundary::guard::Rate,
    /// The time-step extremes of the current state, from the health check that ended the last
    /// step (cleared whenever the derivatives are recomputed).
    next_extremes: Option<StateExtremes>,
    /// With `[initial.projection]`: the RMS grid divergence of the acceleration field at
    /// t = 0 before each projection pass and after the last, 1/s² (`crate::setup::projection`).
    pub projection_divergence: Vec<f64>,
}

impl Simulation {
    /// Builds particles from a validated case and computes the initial derivatives (after
    /// the initial pressure's projection when the case asks for it, `[initial.projection]`).
    pub fn new(case: &Case) -> Result<Simulation, CaseError> {
        Self::new_named(case, "<case>")
    }

    /// As [`Simulation::new`], naming the case file in set-up errors.
    pub fn new_named(case: &Case, file: &str) -> Result<Simulation, CaseError> {
        let mut sim = Self::unprojected(case, file)?;
        if let Some(pr) = sim.case.initial.projection.clone() {
            sim.project_initial_pressure(&pr);
        }
        Ok(sim)
    }

    /// The particles of a validated case with their first derivatives, without the initial
    /// pressure's projection: what a checkpoint's state columns are restored into (they
    /// overwrite whatever the projection would have set).
    pub(crate) fn unprojected(case: &Case, file: &str) -> Result<Simulation, CaseError> {
        case.validate(file)?;
        let (fluid, mut walls) = setup::build(case, file)?;
        let phases = PhaseConsts::of_case(case);
        walls.rho = vec![0.0; walls.len() * phases.len()];
        let mut sim = Simulation {
            case: case.clone(),
            settings: Settings::of_case(case, &fluid.h),
            phases,
            fluid,
            walls,
            time: 0.0,
            step: 0,
            last_limits: DtLimits::default(),
            last_dt: 0.0,
            derived: Derived::default(),
            surface: SurfaceState::default(),
            surface_scratch: crate::surface::Scratch::default(),
            shifting_scratch: regularisation::Scratch::default(),
            transport_scratch: Default::default(),
            evaluation_dt: 0.0,
            neighbours: Neighbours::default(),
            permute_scratch: PermuteScratch::default(),
            pair_sums: BlockScatter::default(),
            strain_sums: BlockScatter::default(),
            stage: StageSeconds::default(),
            guard_events: 0,
            guard_step: Default::default(),
            guard_rate: Default::default(),
            next_extremes: None,
            projection_divergence: Vec::new(),
        };
        sim.compute_derivatives();
        Ok(sim)
    }

    /// Recomputes everything derived (neighbours, pressure, walls, surface, strain rate, the
    /// rates a and dρ/dt) after the state columns were restored from a checkpoint. The store
    /// was saved in cell order, so the sort keeps it, and the rates come out bit for bit as
    /// the step that wrote the checkpoint left them (the kill/resume test checks this).
    pub fn refresh_after_restore(&mut self) {
        self.evaluation_dt = self.last_dt;
        self.evaluate(true);
    }

    /// Sets the step the next [`Simulation::compute_derivatives`] is for (the transport
    /// velocity's ṽ − v = ½Δt â depends on it); [`Simulation::step`] sets it itself, so only
    /// a caller that evaluates the rates outside a step needs this.
    pub fn set_evaluation_dt(&mut self, dt: f64) {
        self.evaluation_dt = dt;
    }

    /// Number of fluid particles.
    pub fn n_fluid(&self) -> usize {
        self.fluid.len()
    }

    /// Advances one step.
    pub fn step(&mut self) -> Result<StepInfo, Diverged> {
        let t0 = Instant::now();
        let limits = self.choose_dt()?;
        self.stage.limits_and_health += t0.elapsed().as_secs_f64();
        let (t0, before) = (Instant::now(), self.stage.derivatives());
        self.evaluation_dt = limits.dt;
        match self.settings.integrator {
            Integrator::Verlet => self.verlet_step(limits.dt),
            Integrator::Symplectic => self.symplectic_step(limits.dt),
        }
        // What the integrator's own loops took: the step less its derivative stages.
        self.stage.integrate += t0.elapsed().as_secs_f64() - (self.stage.derivatives() - before);
        self.last_dt = limits.dt;
        self.last_limits = limits;
        let t0 = Instant::now();
        // The health check and the next step's limits in one pass over the particles.
        let (bad, ext) = self.scan();
        self.next_extremes = Some(ext);
        self.guard_rate.record(std::mem::take(&mut self.guard_step));
        let health = if bad {
            self.check_health()
        } else {
            self.check_guard_rate()
        };
        self.stage.limits_and_health += t0.elapsed().as_secs_f64();
        health?;
        Ok(StepInfo {
            limits,
            pairs: self.neighbours.fluid.pairs(),
        })
    }

    /// Steps until `time >= t_end` (the last step is not shortened).
    pub fn run_until(&mut self, t_end: f64) -> Result<(), Diverged> {
        while self.time < t_end {
            self.step()?;
        }
        Ok(())
    }

    fn verlet_step(&mut self, dt: f64) {
        let s = &self.settings;
        let euler = verlet::is_euler_step(self.step, s.verlet_reset, self.last_dt);
        let shift = shift_of(&self.settings, &self.derived);
        verlet::advance(&mut self.fluid, dt, self.last_dt, euler, shift);
        self.guard();
        self.time += dt;
        self.step += 1;
        self.compute_derivatives();
    }

    fn symplectic_step(&mut self, dt: f64) {
        let hdt = 0.5 * dt;
        symplectic::predict(&mut self.fluid, dt);
        self.guard();
        self.time += hdt;
        self.compute_derivatives();
        let shift = shift_of(&self.settings, &self.derived);
        symplectic::correct(&mut self.fluid, dt, shift);
        self.guard();
        self.time += hdt;
        self.step += 1;
        self.compute_derivatives();
    }

    /// After a position update: positions wrapped round the periodic axes, and the wall
    /// guard.
    fn guard(&mut self) {
        let per = self.settings.periodic;
        if per.any() {
            use rayon::prelude::*;
            self.fluid
                .pos
                .par_iter_mut()
                .with_min_len(4096)
                .for_each(|x| *x = per.wrap(*x));
        }
        let moved = crate::boundary::guard::apply(&self.settings.guard_faces, &mut self.fluid);
        self.guard_events += moved.count as u64;
        self.guard_step = self.guard_step.join(moved);
    }

    /// How many times the wall guard has moved a particle back inside a walled face
    /// ([`crate::boundary::guard`]); 0 in a run whose walls held every particle.
    pub fn guard_events(&self) -> u64 {
        self.guard_events
    }

    /// The time-step limits for the current state, and the step to take.
    pub fn limits(&self) -> DtLimits {
        timestep::limits(&self.settings.step, self.scan().1)
    }

    /// One pass over the particles: whether any is unhealthy, and the extremes of the limits.
    /// The viscous extreme carries the no-slip walls' factor ([`Settings::viscous_wall_factor`]).
    fn scan(&self) -> (bool, StateExtremes) {
        let s = &self.settings;
        let (bad, mut ext) = health::scan(
            &self.fluid,
            &health::ScanInputs {
                phases: &self.phases,
                sound_speed: &self.derived.sound_speed,
                flags: &self.surface.flag,
                sigma: s.surface_tension_coefficient,
                health_box: s.health_box,
            },
        );
        ext.viscous *= s.viscous_wall_factor;
        (bad, ext)
    }

    /// Stops a run whose walls needed the guard for more than `health.guard_rate` of its
    /// particles per step over the guard's window.
    fn check_guard_rate(&self) -> Result<(), Diverged> {
        let r = &self.guard_rate;
        let share = r.share(self.fluid.len());
        if share <= self.settings.guard_rate {
            return Ok(());
        }
        let (moved, steps) = r.moves();
        let i = r.last_particle().unwrap_or(0);
        Err(Diverged {
            step: self.step,
            time: self.time,
            particle: self.fluid.id.get(i).copied().unwrap_or(0),
            reason: DivergenceReason::WallGuard {
                moved,
                steps,
                share,
                limit: self.settings.guard_rate,
            },
        })
    }

    fn check_health(&self) -> Result<(), Diverged> {
        let bx = &self.settings.health_box;
        health::check(&self.fluid, &self.phases, bx, self.step, self.time)
    }

    fn choose_dt(&mut self) -> Result<DtLimits, Diverged> {
        let ext = match self.next_extremes.take() {
            Some(e) => e,
            None => self.scan().1,
        };
        let l = timestep::limits(&self.settings.step, ext);
        if let StepControl::Adaptive { min_dt, .. } = &self.settings.step {
            // NaN counts as collapsed too.
            if l.dt.is_nan() || l.dt < *min_dt {
                // A broken state (negative density, NaN) makes the limits meaningless: name
                // that first.
                self.check_health()?;
                let i = health::worst_acoustic(&self.fluid, &self.derived.sound_speed);
                return Err(Diverged {
                    step: self.step,
                    time: self.time,
                    particle: self.fluid.id.get(i).copied().unwrap_or(0),
                    reason: DivergenceReason::TimeStepCollapsed {
                        dt: l.dt,
                        min: *min_dt,
                    },
                });
            }
        }
        Ok(l)
    }

    /// How many times the neighbour lists were searched afresh while reused between
    /// evaluations (`numerics.neighbour_skin` > 0; 0 without a skin, which searches at every
    /// evaluation).
    pub fn neighbour_rebuilds(&self) -> u64 {
        self.neighbours.reuse.rebuilds
    }

    /// Seconds spent in each stage so far.
    pub fn stage_seconds(&self) -> StageSeconds {
        self.stage
    }

    /// Restarts the stage clocks (e.g. after warm-up steps).
    pub fn reset_stage_seconds(&mut self) {
        self.stage = StageSeconds::default();
    }

    /// Fluid-fluid neighbour lists of the current step (for probes and surface models): each
    /// list in increasing order, holding every neighbour when the case has surface tension
    /// and only the later ones (j > i) when it has not ([`ChunkedLists::later_only`] says
    /// which); a probe that looks at pairs from both ends works with either.
    pub fn fluid_neighbours(&self) -> &ChunkedLists {
        &self.neighbours.fluid
    }

    /// Blocks of the last symmetric force pass ([`crate::neighbours::scatter`]; for tests).
    pub fn pair_blocks(&self) -> usize {
        self.pair_sums.blocks()
    }

    /// The kernel in use.
    pub fn kernel(&self) -> KernelKind {
        self.settings.kernel
    }

    /// Mean number of fluid neighbours per fluid particle.
    pub fn mean_neighbours(&self) -> f64 {
        if self.fluid.is_empty() {
            0.0
        } else {
            self.neighbours.fluid.pairs() as f64 / self.fluid.len() as f64
        }
    }

    /// Neighbour passes over the fluid per step (strain rate and forces), for throughput
    /// accounting.
    pub fn force_passes_per_step(&self) -> usize {
        let per_eval = match self.settings.viscosity {
            Viscosity::Zhang2022 => 2,
            Viscosity::Morris1997 => 1,
        };
        let evals = match self.settings.integrator {
            Integrator::Verlet => 1,
            Integrator::Symplectic => 2,
        };
        per_eval * evals
    }
}
