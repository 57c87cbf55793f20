//! The simulation: state, the scheme's stages, and the time integrator.
//!
//! # Scheme (one step)
//! 1. choose Δt (fixed, or the smallest of the limits in [`crate::timestep`]);
//! 2. integrate ([`Integrator`]): `verlet` (Monaghan 1989, as in DualSPHysics; one force
//!    evaluation per step) or `symplectic` (position Verlet, two evaluations per step);
//! 3. each evaluation ([`Simulation::compute_derivatives`]): smoothing length → cell sort →
//!    EOS (Eq. 8) → neighbour lists, which store ∇W_ij/r_ij per pair and sum the fluid part
//!    of the strain rate (Eq. 5) in the same pass → wall extrapolation (Adami et al. 2012) →
//!    surface tension → the strain rate's walls' part → continuity and momentum (Eq. 4)
//!    with gravity and the optional buoyancy of Eq. 6. The two passes over fluid pairs (the
//!    search with the strain rate, and the forces) take each pair once and add its terms
//!    to both particles ([`crate::scatter`]);
//! 4. health check: NaN/∞, density band, domain box, in one pass with the extremes the next
//!    step's limits need (a second pass names the first bad particle when there is one).
//!
//! A kick-drift-kick leapfrog that kicks ρ like v, with both rates taken at the same half
//! state, integrates the acoustic ρ–v oscillation like forward Euler and grows without bound
//! at any Courant number (this was measured on the hydrostatic tank); both schemes here
//! treat ρ consistently.
//!
//! Density is integrated like velocity (continuity equation, Eq. 4), so the singular
//! `zhang2022` kernel is never evaluated at r = 0.
//!
//! # Walls (Adami, Hu & Adams 2012, J. Comput. Phys. 231:7057)
//! Dummy particles outside the domain take the pressure p_w = (Σ_f p_f W_wf + g·Σ_f ρ_f r_wf
//! W_wf)/Σ_f W_wf (their Eq. 27, fixed walls) and, for each phase, the density that phase's EOS
//! gives at p_w. A fluid particle sees a wall particle in the continuity equation (with the
//! wall's own velocity, so the wall is impermeable) and in the pressure term of Eq. 4. The
//! viscous wall term uses the ghost velocity 2 v_wall − ṽ_f (their Eq. 22-23) in the laminar
//! form of Morris et al. 1997, whatever the fluid's viscous model; a free-slip wall has none.
//!
//! # Determinism
//! Neighbour lists are built in chunks fixed by the particles alone; the symmetric pair
//! passes add in fixed blocks, each in index order ([`crate::scatter`]); every other sum is
//! a gather over a list in its order. So results are bitwise identical for any thread count.

use crate::case::{Case, Integrator, PressureForm, SmoothingLength, StepControl, Viscosity};
use crate::eos::Tait;
use crate::error::{CaseError, Diverged, DivergenceReason};
use crate::kernel::{Kernel, KernelKind, Scale};
use crate::neighbours::{CellGrid, ChunkedLists};
use crate::particles::{Fluid, PermuteScratch, Sym2, Walls, V2};
use crate::scatter::{Acc4, BlockScatter};
use crate::setup;
use crate::surface::{zhang2022, Interface, SurfaceState, SurfaceTension};
use crate::timestep::{DtLimits, Governing, StateExtremes};
use rayon::prelude::*;
use std::time::Instant;

/// Per-phase constants used in the inner loops.
#[derive(Debug, Clone, Copy)]
pub struct PhaseConsts {
    /// EOS.
    pub eos: Tait,
    /// Dynamic viscosity, Pa·s.
    pub mu: f64,
    /// Sound speed at ρ0, m/s.
    pub c0: f64,
    /// ρ0/c0², s²/m² (the linearised hydrostatic density difference of δ-SPH).
    pub hydro_k: f64,
    /// Healthy density band [ρ_min, ρ_max] (ρ_min never below 0), kg/m³.
    pub rho_band: (f64, f64),
}

/// What one step did.
#[derive(Debug, Clone, Copy)]
pub struct StepInfo {
    /// The limits and the step taken.
    pub limits: DtLimits,
    /// Fluid-fluid neighbour pairs (directed) this step.
    pub pairs: usize,
}

/// Wall-clock seconds spent in each stage of the scheme since the simulation was built (or
/// since [`Simulation::reset_stage_seconds`]); the bench command prints them.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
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
}

impl StageSeconds {
    /// The stages of [`Simulation::compute_derivatives`], summed.
    pub fn derivatives(&self) -> f64 {
        self.sort
            + self.neighbours
            + self.eos_and_walls
            + self.surface_tension
            + self.strain_rate
            + self.forces
    }
}

/// Whether a particle at x with velocity v and density ρ is healthy: finite, ρ inside its
/// band [ρ_min, ρ_max] and above 0, inside the domain box widened by the margin
/// (`bx` = [x_min, x_max, y_min, y_max]). The one definition of health: the step's scan
/// calls it, and `Simulation::health_of` only names what failed.
#[inline(always)]
fn healthy(x: V2, v: V2, rho: f64, band: (f64, f64), bx: &[f64; 4]) -> bool {
    // Comparisons are false for NaN, so a NaN or infinite coordinate or density fails them.
    v.x.is_finite()
        && v.y.is_finite()
        && rho > 0.0
        && rho >= band.0
        && rho <= band.1
        && x.x >= bx[0]
        && x.x <= bx[1]
        && x.y >= bx[2]
        && x.y <= bx[3]
}

/// ∇W factor of the pair (i, j) at h_ij = (h_i + h_j)/2, from the [`Scale`] of i when h_j = h_i
/// (the usual case: then h_ij = h_i exactly and nothing is divided).
#[inline(always)]
fn pair_grad_factor<K: Kernel>(r: f64, si: &Scale, hj: f64) -> f64 {
    if hj == si.h {
        K::grad_factor_at(r, si)
    } else {
        K::grad_factor(r, 0.5 * (si.h + hj))
    }
}

/// The fluid columns and constants the force pass reads for a neighbour j.
struct PairCols<'a> {
    pos: &'a [V2],
    vel: &'a [V2],
    rho: &'a [f64],
    mass: &'a [f64],
    vol: &'a [f64],
    inv_rho: &'a [f64],
    inv_m: &'a [f64],
    h: &'a [f64],
    p: &'a [f64],
    c: &'a [f64],
    sigma: &'a [Sym2],
    phase: &'a [u8],
    phases: &'a [PhaseConsts],
    alpha: f64,
    g: V2,
}

/// What the force pass knows of particle i.
struct PairSelf {
    x: V2,
    v: V2,
    rho: f64,
    h: f64,
    p: f64,
    p_rho2: f64,
    c: f64,
    sigma: Sym2,
    mu: f64,
    phase: u8,
    m: f64,
    inv_m: f64,
    inv_rho: f64,
    vol: f64,
    vol2: f64,
    hydro_k: f64,
}

impl PairCols<'_> {
    #[inline(always)]
    fn me(&self, i: usize) -> PairSelf {
        let ph = self.phase[i];
        let pc = &self.phases[ph as usize];
        let vol = self.vol[i];
        PairSelf {
            x: self.pos[i],
            v: self.vel[i],
            rho: self.rho[i],
            h: self.h[i],
            p: self.p[i],
            p_rho2: self.p[i] * (self.inv_rho[i] * self.inv_rho[i]),
            c: self.c[i],
            sigma: self.sigma[i],
            mu: pc.mu,
            phase: ph,
            m: self.mass[i],
            inv_m: self.inv_m[i],
            inv_rho: self.inv_rho[i],
            vol,
            vol2: vol * vol,
            hydro_k: pc.hydro_k,
        }
    }
}

/// The fluid-fluid part of the force pass for the pairs (i, j), j > i, of one particle i,
/// each pair computed once ([`crate::scatter`]): j's share is added to `out[j − i]` and i's
/// returned, as [a_x, a_y, Σ V_j v_ij·∇W_ij, δ-SPH sum]. With the Hu & Adams pressure
/// term when `HU` (else the paper's p/ρ² form) and the Eq. 5 viscous stress when `ZV` (else
/// Morris et al. 1997); Monaghan's artificial viscosity and the δ-SPH term of Fourtakas et
/// al. 2019 are always summed (they vanish with α = 0 and δ = 0). `UH`: every h is the same.
/// Monomorphic in the choices, so the pair loop tests no option: its only data-dependent
/// branch is the same-phase test of δ-SPH (the approaching-pair test is a `min`), besides
/// the bounds checks.
///
/// With r = x_i − x_j, v = v_i − v_j and g = ∇_i W_ij = r F_ij (∇_j W_ji = −g), every term
/// is a pair factor symmetric in (i, j) times g or v and a factor of the other side:
/// continuity V_j v·g and V_i v·g; the pressure and Π_ij terms −m_j s g and +m_i s g
/// (Hu & Adams: ∓(V_i² + V_j²) p̃_ij g/m); the Eq. 5 stress +m_j S g and −m_i S g with
/// S = μ_i ε̇_i/ρ_i² + μ_j ε̇_j/ρ_j²; Morris +m_j K v and −m_i K v; δ-SPH +V_j ψ and −V_i ψ.
/// In the paper's pressure form the pressure, Π_ij and Eq. 5 terms are one, ±m (σ_i + σ_j −
/// Π_ij I)·g, with the per-particle σ = μ ε̇/ρ² − (p/ρ²) I.
#[inline(always)]
fn fluid_pairs<const HU: bool, const ZV: bool, const UH: bool>(
    c: &PairCols,
    me: &PairSelf,
    nbl: &[u32],
    fws: &[f64],
    i: usize,
    out: &mut [Acc4],
) -> Acc4 {
    let (mut ax, mut ay, mut d, mut f) = (0.0, 0.0, 0.0, 0.0);
    for (&j, &fw) in nbl.iter().zip(fws) {
        let j = j as usize;
        let (xj, vj_vel) = (c.pos[j], c.vel[j]);
        let (rx, ry) = (me.x.x - xj.x, me.x.y - xj.y);
        let r2 = rx.mul_add(rx, ry * ry);
        // UH: every h is the same, so h_ij = h_i without reading h_j.
        let hij = if UH { me.h } else { 0.5 * (me.h + c.h[j]) };
        let (gx, gy) = (rx * fw, ry * fw);
        let (vx, vy) = (me.v.x - vj_vel.x, me.v.y - vj_vel.y);
        let (rhoj, mj, vj) = (c.rho[j], c.mass[j], c.vol[j]);
        // One division per pair: 1/((r² + 0.01 h²)(ρ_i + ρ_j)) gives both reciprocals.
        let (den, rho_sum) = ((0.01 * hij).mul_add(hij, r2), me.rho + rhoj);
        let inv_both = 1.0 / (den * rho_sum);
        let (inv_den, inv_rho_sum) = (rho_sum * inv_both, den * inv_both);
        let vg = vx.mul_add(gx, vy * gy);
        d = vj.mul_add(vg, d);
        let dj = me.vol * vg;
        // Monaghan's Π_ij (approaching pairs only).
        let vr = vx.mul_add(rx, vy * ry).min(0.0);
        let pi_ij = -c.alpha * (me.c + c.c[j]) * (hij * vr * inv_den) * inv_rho_sum;
        let (mut ajx, mut ajy) = (0.0, 0.0);
        if ZV || !HU {
            // The stress part, S·g with S = σ_i + σ_j (− Π_ij I in the paper's form).
            let sj = c.sigma[j];
            let (mut s0, s1, mut s2) = (
                me.sigma[0] + sj[0],
                me.sigma[1] + sj[1],
                me.sigma[2] + sj[2],
            );
            if !HU {
                s0 -= pi_ij;
                s2 -= pi_ij;
            }
            let (tx, ty) = (s0.mul_add(gx, s1 * gy), s1.mul_add(gx, s2 * gy));
            ax = mj.mul_add(tx, ax);
            ay = mj.mul_add(ty, ay);
            ajx = -me.m * tx;
            ajy = -me.m * ty;
        }
        if HU {
            // Hu & Adams: ∓(V_i² + V_j²) p̃_ij g/m, and Π_ij along g.
            let pij = rhoj.mul_add(me.p, me.rho * c.p[j]) * inv_rho_sum;
            let pv = vj.mul_add(vj, me.vol2) * pij;
            let along_i = pv.mul_add(me.inv_m, mj * pi_ij);
            let along_j = pv.mul_add(c.inv_m[j], me.m * pi_ij);
            ax = (-along_i).mul_add(gx, ax);
            ay = (-along_i).mul_add(gy, ay);
            ajx = along_j.mul_add(gx, ajx);
            ajy = along_j.mul_add(gy, ajy);
        }
        let phj = c.phase[j];
        let q = r2 * fw * inv_den;
        if !ZV {
            // (μ_i + μ_j)/(ρ_i ρ_j) (r·∇W)/(r² + 0.01 h²), times m_j for i and m_i for j.
            let muj = c.phases[phj as usize].mu;
            let k = (me.mu + muj) * (me.inv_rho * c.inv_rho[j]) * q;
            let (kx, ky) = (k * vx, k * vy);
            ax = mj.mul_add(kx, ax);
            ay = mj.mul_add(ky, ay);
            ajx = (-me.m).mul_add(kx, ajx);
            ajy = (-me.m).mul_add(ky, ajy);
        }
        let mut fj = 0.0;
        if phj == me.phase {
            // Hydrostatic part of ρ_j − ρ_i, linearised (Fourtakas et al. 2019): ρ0 g·(x_j −
            // x_i)/c0², removed so diffusion leaves hydrostatics alone; same phase only.
            let rho_h = me.hydro_k * c.g.x.mul_add(-rx, c.g.y * -ry);
            let psi = (rhoj - me.rho - rho_h) * (-2.0 * q);
            f = vj.mul_add(psi, f);
            fj = -me.vol * psi;
        }
        let o = &mut out[j - i];
        o[0] += ajx;
        o[1] += ajy;
        o[2] += dj;
        o[3] += fj;
    }
    [ax, ay, d, f]
}

/// A running simulation.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The case it runs.
    pub case: Case,
    /// Per-phase constants, by phase index.
    pub phases: Vec<PhaseConsts>,
    /// Fluid particles (in cell order; see `Fluid::id`).
    pub fluid: Fluid,
    /// Wall particles.
    pub walls: Walls,
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// The limits of the last step.
    pub last_limits: DtLimits,
    /// The last step taken, s (0 before the first; the Verlet scheme needs it).
    pub last_dt: f64,
    /// Sound speed of each fluid particle this step, m/s (derived from ρ).
    pub sound_speed: Vec<f64>,
    /// Volume m/ρ of each fluid particle this step, m² (derived, read by the neighbour passes).
    vol: Vec<f64>,
    /// 1/ρ and 1/m of each fluid particle this step (derived, for the pair passes).
    inv_rho: Vec<f64>,
    inv_m: Vec<f64>,
    /// The particle's own part of the pair stress over ρ² in Eq. 4: μ ε̇/ρ² − (p/ρ²) I in
    /// the paper's pressure form, μ ε̇/ρ² alone in Hu & Adams' (whose pressure term is not a
    /// sum of the two sides); μ ε̇/ρ² is zero but with the Eq. 5 viscosity. Derived: the EOS
    /// pass writes the pressure part and the strain-rate pass adds the viscous one.
    sigma: Vec<Sym2>,
    /// Interface flags, curvature, normals and surface-tension accelerations of this step.
    pub surface: SurfaceState,
    surface_scratch: zhang2022::Scratch,
    /// Position divergence of a full lattice for this kernel and η (free-surface detection).
    div_full: f64,
    gravity: V2,
    buoyancy: Option<(u8, f64)>,
    grid_lo: V2,
    grid_hi: V2,
    grid: CellGrid,
    wall_grid: CellGrid,
    wall_sorted: Vec<u32>,
    nb_fluid: ChunkedLists,
    nb_wall: ChunkedLists,
    nb_wall_fluid: ChunkedLists,
    keys: Vec<u32>,
    perm: Vec<u32>,
    scratch: PermuteScratch,
    /// Block buffers of the symmetric fluid-fluid force pass.
    pair_sums: BlockScatter,
    /// Block buffers of the fluid part of the strain rate (summed in the search).
    strain_sums: BlockScatter,
    stage: StageSeconds,
    /// The time-step extremes of the current state, from the health check that ended the last
    /// step (cleared whenever the derivatives are recomputed).
    next_extremes: Option<StateExtremes>,
    /// The cell side the fluid grid was last built for (2 h_max), m.
    search_cell: f64,
    /// The smoothing length when every fluid particle has the same fixed one (a fixed h
    /// never changes, so this is decided once, at set-up).
    h_uniform: Option<f64>,
}

impl Simulation {
    /// Builds particles from a validated case and computes the initial derivatives.
    pub fn new(case: &Case) -> Result<Simulation, CaseError> {
        Self::new_named(case, "<case>")
    }

    /// As [`Simulation::new`], naming the case file in set-up errors.
    pub fn new_named(case: &Case, file: &str) -> Result<Simulation, CaseError> {
        case.validate(file)?;
        let (fluid, walls) = setup::build(case, file)?;
        let phases: Vec<PhaseConsts> = case
            .phases
            .iter()
            .map(|p| {
                let eos = Tait::from_phase(p);
                let c0 = eos.sound_speed(p.rho0);
                let band = case.health.density_band;
                PhaseConsts {
                    eos,
                    mu: p.mu,
                    c0,
                    hydro_k: eos.rho0 / (c0 * c0),
                    rho_band: ((p.rho0 * (1.0 - band)).max(0.0), p.rho0 * (1.0 + band)),
                }
            })
            .collect();
        let layers = setup::wall_layers(case) as f64;
        let pad = (layers + 2.0) * case.numerics.dx + case.health.domain_margin;
        let grid_lo = V2::new(case.domain.min[0] - pad, case.domain.min[1] - pad);
        let grid_hi = V2::new(case.domain.max[0] + pad, case.domain.max[1] + pad);
        let buoyancy = case.physics.explicit_buoyancy.as_ref().map(|b| {
            let k = case.phase_index(&b.liquid).expect("validated");
            (k as u8, case.phases[k].rho0)
        });
        let mut sim = Simulation {
            case: case.clone(),
            phases,
            fluid,
            walls,
            time: 0.0,
            step: 0,
            last_limits: DtLimits::default(),
            last_dt: 0.0,
            sound_speed: Vec::new(),
            vol: Vec::new(),
            inv_rho: Vec::new(),
            inv_m: Vec::new(),
            sigma: Vec::new(),
            surface: SurfaceState::default(),
            surface_scratch: zhang2022::Scratch::default(),
            div_full: crate::with_kernel!(case.numerics.kernel, K => {
                zhang2022::full_lattice_divergence::<K>(case.numerics.dx, case.numerics.eta)
            }),
            gravity: V2::from(case.physics.gravity),
            buoyancy,
            grid_lo,
            grid_hi,
            grid: CellGrid::default(),
            wall_grid: CellGrid::default(),
            wall_sorted: Vec::new(),
            nb_fluid: ChunkedLists::default(),
            nb_wall: ChunkedLists::default(),
            nb_wall_fluid: ChunkedLists::default(),
            keys: Vec::new(),
            perm: Vec::new(),
            scratch: PermuteScratch::default(),
            pair_sums: BlockScatter::default(),
            strain_sums: BlockScatter::default(),
            stage: StageSeconds::default(),
            next_extremes: None,
            search_cell: 0.0,
            h_uniform: None,
        };
        if sim.case.numerics.smoothing_length == SmoothingLength::Fixed {
            let h = &sim.fluid.h;
            sim.h_uniform = h.first().copied().filter(|&h0| h.iter().all(|&x| x == h0));
        }
        let nw = sim.walls.len();
        sim.walls.rho = vec![0.0; nw * sim.phases.len()];
        sim.compute_derivatives();
        Ok(sim)
    }

    /// Recomputes everything derived (neighbours, pressure, walls, surface, strain rate, the
    /// rates a and dρ/dt) after the state columns were restored from a checkpoint. The store
    /// was saved in cell order, so the sort keeps it, and the rates come out bit for bit as
    /// the step that wrote the checkpoint left them (the kill/resume test checks this).
    pub fn refresh_after_restore(&mut self) {
        self.compute_derivatives();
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
        match self.case.numerics.integrator {
            Integrator::Verlet => self.verlet_step(limits.dt),
            Integrator::Symplectic => self.symplectic_step(limits.dt),
        }
        // What the integrator's own loops took: the step less its derivative stages.
        self.stage.integrate += t0.elapsed().as_secs_f64() - (self.stage.derivatives() - before);
        self.last_dt = limits.dt;
        self.last_limits = limits;
        let t0 = Instant::now();
        // The health check and the next step's limits in one pass over the particles.
        let (bad, ext) = self.scan(true, true);
        self.next_extremes = Some(ext);
        let health = if bad { self.check_health() } else { Ok(()) };
        self.stage.limits_and_health += t0.elapsed().as_secs_f64();
        health?;
        Ok(StepInfo {
            limits,
            pairs: self.nb_fluid.pairs(),
        })
    }

    /// Steps until `time >= t_end` (the last step is not shortened).
    pub fn run_until(&mut self, t_end: f64) -> Result<(), Diverged> {
        while self.time < t_end {
            self.step()?;
        }
        Ok(())
    }

    /// Verlet (Monaghan 1989; DualSPHysics): with a^n and D^n = (dρ/dt)^n at the current
    /// state, v^{n+1} = v^{n-1} + (Δt_n + Δt_{n-1}) a^n, ρ^{n+1} = ρ^{n-1} + (Δt_n + Δt_{n-1}) D^n,
    /// x^{n+1} = x^n + Δt v^n + ½Δt² a^n; every `verlet_reset` steps (and at the first) the
    /// Euler form v^{n+1} = v^n + Δt a^n, ρ^{n+1} = ρ^n + Δt D^n.
    fn verlet_step(&mut self, dt: f64) {
        let euler = self.step % self.case.numerics.verlet_reset == 0 || self.last_dt == 0.0;
        let span = if euler { dt } else { dt + self.last_dt };
        {
            let Fluid {
                pos,
                vel,
                rho,
                acc,
                drho,
                vel_prev,
                rho_prev,
                ..
            } = &mut self.fluid;
            pos.par_iter_mut()
                .zip(vel.par_iter_mut().zip(vel_prev.par_iter_mut()))
                .zip(rho.par_iter_mut().zip(rho_prev.par_iter_mut()))
                .zip(acc.par_iter().zip(drho.par_iter()))
                .with_min_len(2048)
                .for_each(|(((x, (v, vp)), (r, rp)), (a, d))| {
                    *x += dt * *v + 0.5 * dt * dt * a;
                    let (v_base, r_base) = if euler { (*v, *r) } else { (*vp, *rp) };
                    *vp = *v;
                    *rp = *r;
                    *v = v_base + span * a;
                    *r = r_base + span * d;
                });
        }
        self.time += dt;
        self.step += 1;
        self.compute_derivatives();
    }

    /// Symplectic position-Verlet: x^{n+½} = x^n + ½Δt v^n, v^{n+½} = v^n + ½Δt a^n,
    /// ρ^{n+½} = ρ^n + ½Δt D^n; forces at n+½; v^{n+1} = v^n + Δt a^{n+½},
    /// x^{n+1} = x^{n+½} + ½Δt v^{n+1}, ρ^{n+1} = ρ^n (2 − ε)/(2 + ε) with
    /// ε = −(D^{n+½}/ρ^{n+½}) Δt; forces at n+1 for the next step.
    fn symplectic_step(&mut self, dt: f64) {
        let hdt = 0.5 * dt;
        {
            let Fluid {
                pos,
                vel,
                rho,
                acc,
                drho,
                vel_prev,
                rho_prev,
                ..
            } = &mut self.fluid;
            pos.par_iter_mut()
                .zip(vel.par_iter_mut().zip(vel_prev.par_iter_mut()))
                .zip(rho.par_iter_mut().zip(rho_prev.par_iter_mut()))
                .zip(acc.par_iter().zip(drho.par_iter()))
                .with_min_len(2048)
                .for_each(|(((x, (v, vp)), (r, rp)), (a, d))| {
                    *vp = *v;
                    *rp = *r;
                    *x += hdt * *v;
                    *v += hdt * a;
                    *r += hdt * d;
                });
        }
        self.time += hdt;
        self.compute_derivatives();
        {
            let Fluid {
                pos,
                vel,
                rho,
                acc,
                drho,
                vel_prev,
                rho_prev,
                ..
            } = &mut self.fluid;
            pos.par_iter_mut()
                .zip(vel.par_iter_mut().zip(vel_prev.par_iter()))
                .zip(rho.par_iter_mut().zip(rho_prev.par_iter()))
                .zip(acc.par_iter().zip(drho.par_iter()))
                .with_min_len(2048)
                .for_each(|(((x, (v, vp)), (r, rp)), (a, d))| {
                    *v = vp + dt * a;
                    *x += hdt * *v;
                    let eps = -(d / *r) * dt;
                    *r = rp * (2.0 - eps) / (2.0 + eps);
                });
        }
        self.time += hdt;
        self.step += 1;
        self.compute_derivatives();
    }

    /// The time-step limits for the current state, and the step to take.
    pub fn limits(&self) -> DtLimits {
        self.limits_from(self.scan(false, true).1)
    }

    /// σ of the surface-tension model, 0 without one.
    fn sigma(&self) -> f64 {
        self.case
            .physics
            .surface_tension
            .as_ref()
            .map_or(0.0, |s| s.sigma())
    }

    /// One parallel pass over the particles: whether any is unhealthy (when `health`) and the
    /// extremes of the time-step limits (when `extremes`). The step runs both at its end, so
    /// the next step's limits need no pass of their own (the state does not change in
    /// between); only when a particle is unhealthy does a second pass find the first one.
    fn scan(&self, health: bool, extremes: bool) -> (bool, StateExtremes) {
        let sigma = self.sigma();
        let f = &self.fluid;
        let cs = &self.sound_speed;
        let bx = self.health_box();
        let flags = &self.surface.flag;
        let two_pi_sigma = 2.0 * std::f64::consts::PI * sigma;
        (0..f.len())
            .into_par_iter()
            .with_min_len(2048)
            .fold(
                || (false, StateExtremes::IDENTITY),
                |(mut bad, mut e), i| {
                    let (v, r, h) = (f.vel[i], f.rho[i], f.h[i]);
                    let pc = &self.phases[f.phase[i] as usize];
                    if health {
                        bad |= !healthy(f.pos[i], v, r, pc.rho_band, &bx);
                    }
                    if extremes {
                        e.acoustic = e.acoustic.min(h / (cs[i] + v.norm()));
                        let mu = pc.mu;
                        if mu > 0.0 {
                            e.viscous = e.viscous.min(r * h * h / mu);
                        }
                        let a = f.acc[i].norm();
                        if a > 0.0 {
                            e.body_force = e.body_force.min((h / a).sqrt());
                        }
                        if sigma > 0.0
                            && matches!(
                                flags.get(i),
                                Some(Interface::Interface | Interface::FreeSurface)
                            )
                        {
                            e.capillary = e.capillary.min((r * h * h * h / two_pi_sigma).sqrt());
                        }
                    }
                    (bad, e)
                },
            )
            .reduce(
                || (false, StateExtremes::IDENTITY),
                |(b1, e1), (b2, e2)| (b1 || b2, StateExtremes::merge(e1, e2)),
            )
    }

    /// The domain box widened by the health margin: [x_min, x_max, y_min, y_max], m.
    fn health_box(&self) -> [f64; 4] {
        let m = self.case.health.domain_margin;
        let (lo, hi) = (self.case.domain.min, self.case.domain.max);
        [lo[0] - m, hi[0] + m, lo[1] - m, hi[1] + m]
    }

    /// The limits and the step from the extremes of the current state.
    fn limits_from(&self, ext: StateExtremes) -> DtLimits {
        let (cfl, visc, force, max_dt) = match &self.case.time.step {
            StepControl::Adaptive {
                cfl,
                viscous,
                force,
                max_dt,
                ..
            } => (*cfl, *viscous, *force, *max_dt),
            // Report limits with the usual coefficients when the step is fixed.
            StepControl::Fixed { .. } => (0.25, 0.125, 0.25, None),
        };
        let mut l = DtLimits {
            acoustic: cfl * ext.acoustic,
            viscous: visc * ext.viscous,
            body_force: force * ext.body_force,
            capillary: 0.25 * ext.capillary,
            dt: 0.0,
            governing: Governing::Fixed,
        };
        match &self.case.time.step {
            StepControl::Fixed { dt } => {
                l.dt = *dt;
                l.governing = Governing::Fixed;
            }
            StepControl::Adaptive { .. } => {
                let (dt, g) = l.smallest();
                l.dt = dt;
                l.governing = g;
                if let Some(m) = max_dt {
                    if m < l.dt {
                        l.dt = m;
                        l.governing = Governing::MaxDt;
                    }
                }
            }
        }
        l
    }

    fn choose_dt(&mut self) -> Result<DtLimits, Diverged> {
        let ext = match self.next_extremes.take() {
            Some(e) => e,
            None => self.scan(false, true).1,
        };
        let l = self.limits_from(ext);
        if let StepControl::Adaptive { min_dt, .. } = &self.case.time.step {
            // NaN counts as collapsed too.
            if l.dt.is_nan() || l.dt < *min_dt {
                // A broken state (negative density, NaN) makes the limits meaningless: name
                // that first.
                self.check_health()?;
                // The particle that sets the acoustic limit is the likeliest culprit.
                let i = self.worst_acoustic_particle();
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

    fn worst_acoustic_particle(&self) -> usize {
        let f = &self.fluid;
        (0..f.len())
            .min_by(|&a, &b| {
                let ka = f.h[a] / (self.sound_speed[a] + f.vel[a].norm());
                let kb = f.h[b] / (self.sound_speed[b] + f.vel[b].norm());
                ka.partial_cmp(&kb).unwrap_or(std::cmp::Ordering::Less)
            })
            .unwrap_or(0)
    }

    /// Recomputes every derived quantity and the rates (a, dρ/dt) from positions,
    /// velocities and densities: the body of stage 4 of the scheme.
    pub fn compute_derivatives(&mut self) {
        // The state is about to change: extremes of the last health check no longer hold.
        self.next_extremes = None;
        let kernel = self.case.numerics.kernel;
        let mut clock = Instant::now();
        let mut lap = |slot: &mut f64| {
            let now = Instant::now();
            *slot += (now - clock).as_secs_f64();
            clock = now;
        };
        let mut st = self.stage;
        self.update_smoothing_length();
        self.sort();
        lap(&mut st.sort);
        self.update_pressure();
        lap(&mut st.eos_and_walls);
        crate::with_kernel!(kernel, K => {
            self.search::<K>();
            lap(&mut st.neighbours);
            self.extrapolate_walls::<K>();
            lap(&mut st.eos_and_walls);
            self.surface_tension::<K>();
            lap(&mut st.surface_tension);
            if self.case.numerics.viscosity == Viscosity::Zhang2022 {
                self.strain_rate::<K>();
            }
            lap(&mut st.strain_rate);
            self.forces::<K>();
            lap(&mut st.forces);
        });
        self.stage = st;
    }

    /// Seconds spent in each stage so far.
    pub fn stage_seconds(&self) -> StageSeconds {
        self.stage
    }

    /// Restarts the stage clocks (e.g. after warm-up steps).
    pub fn reset_stage_seconds(&mut self) {
        self.stage = StageSeconds::default();
    }

    fn update_smoothing_length(&mut self) {
        let eta = self.case.numerics.eta;
        match self.case.numerics.smoothing_length {
            SmoothingLength::Fixed => {}
            SmoothingLength::Variable => {
                let Fluid { h, mass, rho, .. } = &mut self.fluid;
                h.par_iter_mut()
                    .zip(mass.par_iter().zip(rho.par_iter()))
                    .with_min_len(2048)
                    .for_each(|(h, (m, r))| *h = eta * (m / r).sqrt());
            }
        }
    }

    fn sort(&mut self) {
        let hmax = self
            .fluid
            .h
            .par_iter()
            .cloned()
            .reduce(|| 0.0, f64::max)
            .max(1e-300);
        let cell = 2.0 * hmax;
        self.search_cell = cell;
        self.grid.reshape(self.grid_lo, self.grid_hi, cell);
        self.grid
            .sort(&self.fluid.pos, &mut self.keys, &mut self.perm);
        self.fluid.permute(&self.perm, &mut self.scratch);
    }

    /// Fluid-fluid lists with ∇W_ij/r_ij stored per pair and, with the Eq. 5 viscosity, the
    /// fluid part of the strain rate summed in the same pass, each pair once
    /// ([`crate::scatter`]: Σ_j V_j (v_j − v_i) ⊗ ∇W_ij for i and Σ V_i (v_j − v_i) ⊗ ∇W_ij for
    /// j); [`Simulation::strain_rate`] adds the walls' part once the ghost velocities are
    /// known. Without surface tension every pass over fluid pairs is symmetric and the
    /// lists hold only the later neighbours j > i (half the candidates tested); with it the
    /// surface models need whole lists, and the earlier neighbours are listed too (without
    /// adding to the strain rate: their pairs add when the earlier particle is passed). Then
    /// the fluid-wall and wall-fluid lists.
    fn search<K: Kernel>(&mut self) {
        let cell = self.search_cell;
        let with_strain = self.case.numerics.viscosity == Viscosity::Zhang2022;
        let h_uniform = self.h_uniform;
        // Without surface tension every pass over fluid pairs is symmetric: the lists need
        // hold only the later neighbours.
        let later_only = self.case.physics.surface_tension.is_none();
        {
            let grid = &self.grid;
            let vol = &self.vol;
            let Fluid { pos, vel, h, .. } = &self.fluid;
            let n = pos.len();
            let last = |i: usize| grid.last_candidate(pos[i]).max(i);
            let (block, _) = self.strain_sums.plan(n, last);
            let chunks = self.nb_fluid.chunks_for(n, block, later_only);
            self.strain_sums.run_blocks(chunks, last, |i, csr, out| {
                let (xi, vi, hi, voli) = (pos[i], vel[i], h[i], vol[i]);
                let si = K::scale(hi);
                // With one h for all (the usual case) the support test needs no load of h_j.
                let uniform = h_uniform == Some(hi);
                let s2 = 4.0 * hi * hi;
                // Σ_j V_j (v_j − v_i) ⊗ ∇W_ij as [xx, xy, yx, yy]; Eq. 5 is formed from it later.
                let (mut axx, mut axy, mut ayx, mut ayy) = (0.0, 0.0, 0.0, 0.0);
                let [below, own, above] = grid.candidate_ranges(xi);
                macro_rules! scan {
                    ($range:expr, $later:literal) => {
                        for j in $range {
                            let rij = xi - pos[j];
                            let r2 = rij.x.mul_add(rij.x, rij.y * rij.y);
                            let inside = if uniform {
                                r2 <= s2
                            } else {
                                let s = hi + h[j]; // 2 h_ij
                                r2 <= s * s
                            };
                            if !inside {
                                continue;
                            }
                            let fw = if uniform {
                                K::grad_factor_at(r2.sqrt(), &si)
                            } else {
                                pair_grad_factor::<K>(r2.sqrt(), &si, h[j])
                            };
                            csr.idx.push(j as u32);
                            csr.val.push(fw);
                            if $later && with_strain {
                                let (gx, gy) = (rij.x * fw, rij.y * fw);
                                let (ux, uy) = (vel[j].x - vi.x, vel[j].y - vi.y);
                                let t = [ux * gx, ux * gy, uy * gx, uy * gy];
                                let vj = vol[j];
                                axx = vj.mul_add(t[0], axx);
                                axy = vj.mul_add(t[1], axy);
                                ayx = vj.mul_add(t[2], ayx);
                                ayy = vj.mul_add(t[3], ayy);
                                let o = &mut out[j - i];
                                for (o, t) in o.iter_mut().zip(t) {
                                    *o = voli.mul_add(t, *o);
                                }
                            }
                        }
                    };
                }
                if !later_only {
                    scan!(below.0..below.1, false);
                    scan!(own.0..i, false);
                }
                scan!(i + 1..own.1, true);
                scan!(above.0..above.1, true);
                csr.end_particle();
                [axx, axy, ayx, ayy]
            });
        }
        if self.walls.is_empty() {
            self.nb_wall.build(self.fluid.len(), |_, _| {});
            return;
        }
        if self.wall_grid.reshape(self.grid_lo, self.grid_hi, cell) || self.wall_sorted.is_empty() {
            self.wall_grid
                .sort(&self.walls.pos, &mut self.keys, &mut self.wall_sorted);
        }
        let (grid, wall_grid) = (&self.grid, &self.wall_grid);
        let (fpos, fh) = (&self.fluid.pos, &self.fluid.h);
        let (wpos, wsorted) = (&self.walls.pos, &self.wall_sorted);
        self.nb_wall.build(fpos.len(), |i, out| {
            let (xi, s) = (fpos[i], 2.0 * fh[i]);
            wall_grid.for_each_candidate_range(xi, |range| {
                for k in range {
                    let w = wsorted[k] as usize;
                    if (xi - wpos[w]).norm_squared() <= s * s {
                        out.push(w as u32);
                    }
                }
            });
        });
        self.nb_wall_fluid.build(wpos.len(), |w, out| {
            let xw = wpos[w];
            grid.for_each_candidate_range(xw, |range| {
                for j in range {
                    let s = 2.0 * fh[j];
                    if (xw - fpos[j]).norm_squared() <= s * s {
                        out.push(j as u32);
                    }
                }
            });
        });
    }

    fn update_pressure(&mut self) {
        let phases = &self.phases;
        let hu = self.case.numerics.pressure_form == PressureForm::HuAdams2006;
        let Fluid {
            p,
            rho,
            mass,
            phase,
            ..
        } = &mut self.fluid;
        let n = rho.len();
        self.sound_speed.resize(n, 0.0);
        self.vol.resize(n, 0.0);
        self.inv_rho.resize(n, 0.0);
        self.inv_m.resize(n, 0.0);
        self.sigma.resize(n, [0.0; 3]);
        p.par_iter_mut()
            .zip(self.sound_speed.par_iter_mut())
            .zip(self.vol.par_iter_mut().zip(self.sigma.par_iter_mut()))
            .zip(self.inv_rho.par_iter_mut().zip(self.inv_m.par_iter_mut()))
            .zip(rho.par_iter().zip(phase.par_iter().zip(mass.par_iter())))
            .with_min_len(2048)
            .for_each(|((((p, c), (v, sg)), (ir, im)), (r, (ph, m)))| {
                let e = &phases[*ph as usize].eos;
                (*p, *c) = e.pressure_and_sound_speed(*r);
                *v = m / r;
                *ir = 1.0 / r;
                *im = 1.0 / m;
                // The pressure part of σ (the strain-rate pass adds the viscous part).
                let pr = if hu { 0.0 } else { -*p * (*ir * *ir) };
                *sg = [pr, 0.0, pr];
            });
    }

    fn extrapolate_walls<K: Kernel>(&mut self) {
        if self.walls.is_empty() {
            return;
        }
        let g = self.gravity;
        let f = &self.fluid;
        let nb = &self.nb_wall_fluid;
        let phases = &self.phases;
        let nw = self.walls.len();
        let clamp = self.case.walls.clamp_negative_pressure;
        let Walls {
            pos,
            vel,
            p,
            ghost_vel,
            rho,
            ..
        } = &mut self.walls;
        p.par_iter_mut()
            .zip(ghost_vel.par_iter_mut())
            .enumerate()
            .with_min_len(256)
            .for_each(|(w, (pw, gv))| {
                let xw = pos[w];
                let (mut sw, mut sp, mut srho_r) = (0.0, 0.0, V2::zeros());
                let mut sv = V2::zeros();
                for &j in nb.get(w) {
                    let j = j as usize;
                    let r_wf = xw - f.pos[j];
                    let wk = K::w(r_wf.norm(), f.h[j]);
                    sw += wk;
                    sp += f.p[j] * wk;
                    srho_r += f.rho[j] * wk * r_wf;
                    sv += wk * f.vel[j];
                }
                if sw > 0.0 {
                    *pw = (sp + g.dot(&srho_r)) / sw;
                    if clamp {
                        *pw = pw.max(0.0);
                    }
                    *gv = 2.0 * vel[w] - sv / sw;
                } else {
                    // No fluid within reach: the wall particle is seen by no one this step.
                    *pw = 0.0;
                    *gv = vel[w];
                }
            });
        // Density of each wall particle as seen by each phase (inverse EOS at p_w).
        let pw = &*p;
        rho.par_chunks_mut(nw).enumerate().for_each(|(k, rk)| {
            let e = &phases[k].eos;
            for (r, p) in rk.iter_mut().zip(pw) {
                *r = e.density(*p);
            }
        });
    }

    fn surface_tension<K: Kernel>(&mut self) {
        match &self.case.physics.surface_tension {
            None => {}
            Some(SurfaceTension::Zhang2022(p)) => zhang2022::compute::<K>(
                p,
                &self.fluid,
                &self.vol,
                &self.nb_fluid,
                &self.nb_wall,
                &self.walls,
                self.div_full,
                &mut self.surface,
                &mut self.surface_scratch,
            ),
            Some(SurfaceTension::Morris2000(p)) => crate::surface::morris2000::compute::<K>(
                p,
                &self.fluid,
                &self.nb_fluid,
                &mut self.surface,
            ),
            Some(SurfaceTension::Adami2010(p)) => crate::surface::adami2010::compute::<K>(
                p,
                &self.fluid,
                &self.nb_fluid,
                &mut self.surface,
            ),
        }
    }

    /// The Eq. 5 strain rate: the fluid part summed in [`Simulation::search`], symmetrised,
    /// plus the no-slip walls' part (ghost velocities, Adami et al. 2012); adds μ ε̇/ρ² to the
    /// force pass's σ.
    fn strain_rate<K: Kernel>(&mut self) {
        let sums = &self.strain_sums;
        let nbw = &self.nb_wall;
        let walls = &self.walls;
        let phases = &self.phases;
        let Fluid {
            pos,
            vel,
            h,
            rho,
            phase,
            strain,
            ..
        } = &mut self.fluid;
        let (pos, vel, h, rho, phase) = (&*pos, &*vel, &*h, &*rho, &*phase);
        strain
            .par_iter_mut()
            .zip(self.sigma.par_iter_mut())
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, (e, sigma))| {
                let [axx, axy, ayx, ayy] = sums.total(i);
                let d = axx + ayy;
                let (mut exx, mut exy, mut eyy) = (
                    2.0 * axx - (2.0 / 3.0) * d,
                    axy + ayx,
                    2.0 * ayy - (2.0 / 3.0) * d,
                );
                let nw = nbw.get(i);
                if !nw.is_empty() {
                    let (xi, vi) = (pos[i], vel[i]);
                    let si = K::scale(h[i]);
                    for &w in nw {
                        let w = w as usize;
                        if !walls.no_slip[w] {
                            continue;
                        }
                        let rij = xi - walls.pos[w];
                        let gw = rij * K::grad_factor_at(rij.norm(), &si);
                        let (vol, vji) = (walls.volume[w], walls.ghost_vel[w] - vi);
                        let d = vji.dot(&gw);
                        exx += vol * (2.0 * vji.x * gw.x - (2.0 / 3.0) * d);
                        exy += vol * (vji.x * gw.y + vji.y * gw.x);
                        eyy += vol * (2.0 * vji.y * gw.y - (2.0 / 3.0) * d);
                    }
                }
                *e = [exx, exy, eyy];
                let k = phases[phase[i] as usize].mu / (rho[i] * rho[i]);
                sigma[0] += k * exx;
                sigma[1] += k * exy;
                sigma[2] += k * eyy;
            });
    }

    /// Continuity and momentum (Eq. 4): the fluid-fluid pairs once each, by the symmetric
    /// pass of [`crate::scatter`], then per particle the wall pairs, gravity, surface
    /// tension and the buoyancy of Eq. 6.
    fn forces<K: Kernel>(&mut self) {
        let nb = &self.nb_fluid;
        let nbw = &self.nb_wall;
        let walls = &self.walls;
        let nw = walls.len();
        let phases = &self.phases;
        let visc = self.case.numerics.viscosity;
        let alpha = self.case.numerics.artificial_viscosity;
        let delta = self.case.numerics.density_diffusion;
        let form = self.case.numerics.pressure_form;
        let g = self.gravity;
        let buoy = self.buoyancy;
        let st_accel: Option<&[V2]> = self
            .case
            .physics
            .surface_tension
            .as_ref()
            .map(|_| &self.surface.accel[..]);
        let Fluid {
            pos,
            vel,
            rho,
            mass,
            h,
            p,
            phase,
            acc,
            drho,
            ..
        } = &mut self.fluid;
        let uniform = self.h_uniform.is_some();
        let cols = PairCols {
            pos,
            vel,
            rho,
            mass,
            vol: &self.vol,
            inv_rho: &self.inv_rho,
            inv_m: &self.inv_m,
            h,
            p,
            c: &self.sound_speed,
            sigma: &self.sigma,
            phase,
            phases,
            alpha,
            g,
        };
        // Lists are in increasing index order, so the pairs with j > i are a suffix (all of
        // it when the lists hold only the later neighbours).
        let later_only = nb.later_only();
        let later = |i: usize| {
            let (nbl, fws) = nb.get_with(i);
            let k = if later_only {
                0
            } else {
                nbl.partition_point(|&j| (j as usize) < i)
            };
            (&nbl[k..], &fws[k..])
        };
        self.pair_sums.run(
            pos.len(),
            |i| nb.get(i).last().map_or(i, |&j| (j as usize).max(i)),
            |i, out| {
                let (nbl, fws) = later(i);
                let me = cols.me(i);
                macro_rules! pairs {
                    ($hu:literal, $zv:literal) => {
                        if uniform {
                            fluid_pairs::<$hu, $zv, true>(&cols, &me, nbl, fws, i, out)
                        } else {
                            fluid_pairs::<$hu, $zv, false>(&cols, &me, nbl, fws, i, out)
                        }
                    };
                }
                match (form, visc) {
                    (PressureForm::Zhang2022, Viscosity::Zhang2022) => pairs!(false, true),
                    (PressureForm::Zhang2022, Viscosity::Morris1997) => pairs!(false, false),
                    (PressureForm::HuAdams2006, Viscosity::Zhang2022) => pairs!(true, true),
                    (PressureForm::HuAdams2006, Viscosity::Morris1997) => pairs!(true, false),
                }
            },
        );
        let sums = &self.pair_sums;
        acc.par_iter_mut()
            .zip(drho.par_iter_mut())
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, (ai_out, di_out))| {
                let [ax, ay, mut di, diff] = sums.total(i);
                let mut ai = V2::new(ax, ay);
                let me = cols.me(i);
                let (xi, vi, rhoi, hi, phi, mui, mi) =
                    (me.x, me.v, me.rho, me.h, me.phase, me.mu, me.m);
                let nwl = nbw.get(i);
                if !nwl.is_empty() {
                    let sci = K::scale(hi);
                    for &w in nwl {
                        let w = w as usize;
                        let riw = xi - walls.pos[w];
                        let r2 = riw.norm_squared();
                        let fw = K::grad_factor_at(r2.sqrt(), &sci);
                        let gw = riw * fw;
                        let rhow = walls.rho[phi as usize * nw + w];
                        let vw = walls.volume[w];
                        let mw = rhow * vw;
                        di += vw * (vi - walls.vel[w]).dot(&gw);
                        match form {
                            PressureForm::Zhang2022 => {
                                ai -= mw * (me.p_rho2 + walls.p[w] / (rhow * rhow)) * gw;
                            }
                            PressureForm::HuAdams2006 => {
                                let pij = (rhow * me.p + rhoi * walls.p[w]) / (rhoi + rhow);
                                ai -= (me.vol2 + vw * vw) * pij / mi * gw;
                            }
                        }
                        if walls.no_slip[w] && mui > 0.0 {
                            let k = 2.0 * mui / (rhoi * rhow) * (r2 * fw) / (r2 + 0.01 * hi * hi);
                            ai += mw * k * (vi - walls.ghost_vel[w]);
                        }
                        if alpha > 0.0 {
                            let viw = vi - walls.vel[w];
                            let vr = viw.dot(&riw);
                            if vr < 0.0 {
                                let muij = hi * vr / (r2 + 0.01 * hi * hi);
                                let pij = -alpha * me.c * muij / (0.5 * (rhoi + rhow));
                                ai -= mw * pij * gw;
                            }
                        }
                    }
                }
                ai += g;
                if let Some(st) = st_accel {
                    ai += st[i];
                }
                if let Some((liq, rho_l)) = buoy {
                    if phi != liq {
                        ai -= ((rho_l - rhoi) / rho_l) * g;
                    }
                }
                *ai_out = ai;
                *di_out = rhoi * di + delta * hi * phases[phi as usize].c0 * diff;
            });
    }

    fn check_health(&self) -> Result<(), Diverged> {
        let bx = self.health_box();
        let bad = (0..self.fluid.len())
            .into_par_iter()
            .with_min_len(2048)
            .find_map_first(|i| self.health_of(i, &bx).map(|r| (i, r)));
        match bad {
            None => Ok(()),
            Some((i, reason)) => Err(Diverged {
                step: self.step,
                time: self.time,
                particle: self.fluid.id[i],
                reason,
            }),
        }
    }

    /// What is wrong with particle i, if anything (see [`healthy`]), in the order NaN/∞
    /// position, velocity, density; density out of its band (or ≤ 0); outside the box.
    fn health_of(&self, i: usize, bx: &[f64; 4]) -> Option<DivergenceReason> {
        let f = &self.fluid;
        let (x, v, r) = (f.pos[i], f.vel[i], f.rho[i]);
        let (min, max) = self.phases[f.phase[i] as usize].rho_band;
        if healthy(x, v, r, (min, max), bx) {
            return None;
        }
        Some(if !(x.x.is_finite() && x.y.is_finite()) {
            DivergenceReason::NotFinite { field: "position" }
        } else if !(v.x.is_finite() && v.y.is_finite()) {
            DivergenceReason::NotFinite { field: "velocity" }
        } else if !r.is_finite() {
            DivergenceReason::NotFinite { field: "density" }
        } else if !(r > 0.0 && r >= min && r <= max) {
            DivergenceReason::DensityOutOfBand { rho: r, min, max }
        } else {
            DivergenceReason::LeftDomain { x: x.x, y: x.y }
        })
    }

    /// Fluid-fluid neighbour lists of the current step (for probes and surface models): each
    /// list in increasing order, holding every neighbour when the case has surface tension
    /// and only the later ones (j > i) when it has not ([`ChunkedLists::later_only`] says
    /// which); a probe that looks at pairs from both ends works with either.
    pub fn fluid_neighbours(&self) -> &ChunkedLists {
        &self.nb_fluid
    }

    /// Blocks of the last symmetric force pass ([`crate::scatter`]; for tests).
    pub fn pair_blocks(&self) -> usize {
        self.pair_sums.blocks()
    }

    /// The kernel in use.
    pub fn kernel(&self) -> KernelKind {
        self.case.numerics.kernel
    }

    /// Mean number of fluid neighbours per fluid particle.
    pub fn mean_neighbours(&self) -> f64 {
        if self.fluid.is_empty() {
            0.0
        } else {
            self.nb_fluid.pairs() as f64 / self.fluid.len() as f64
        }
    }

    /// Neighbour passes over the fluid per step (strain rate and forces), for throughput
    /// accounting.
    pub fn force_passes_per_step(&self) -> usize {
        let per_eval = match self.case.numerics.viscosity {
            Viscosity::Zhang2022 => 2,
            Viscosity::Morris1997 => 1,
        };
        let evals = match self.case.numerics.integrator {
            Integrator::Verlet => 1,
            Integrator::Symplectic => 2,
        };
        per_eval * evals
    }
}
