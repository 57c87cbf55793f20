//! Walls of dummy particles after Adami, Hu & Adams (2012), "A generalized wall boundary
//! condition for smoothed particle hydrodynamics", J. Comput. Phys. 231:7057-7075.
//!
//! Dummy particles outside the domain take the pressure p_w = (Σ_f p_f W_wf + g·Σ_f ρ_f r_wf
//! W_wf)/Σ_f W_wf (their Eq. 27, fixed walls) and, for each phase, the density that phase's EOS
//! gives at p_w. A fluid particle sees a wall particle in the continuity equation (with the
//! wall's own velocity, so the wall is impermeable) and in the pressure term of Eq. 4 of Zhang
//! et al. 2022. The viscous wall term uses the ghost velocity 2 v_wall − ṽ_f (their Eqs.
//! 22-23) in the laminar form of Morris et al. 1997, whatever the fluid's viscous model; a
//! free-slip wall has none.
//!
//! Units: p Pa, ρ kg/m³, v m/s, a m/s², dρ/dt kg/(m³ s).

use crate::case::PressureForm;
use crate::kernel::Kernel;
use crate::neighbours::periodic::Periodic;
use crate::neighbours::ChunkedLists;
use crate::particles::{Fluid, Sym2, WallParticles, V2};
use crate::phases::PhaseConsts;
use rayon::prelude::*;

/// Extrapolates the wall pressure (Eq. 27, clamped at 0 when `clamp`) and the ghost velocity
/// (Eq. 23) from the fluid particles in `wall_fluid`, then each phase's wall density.
pub fn extrapolate<K: Kernel>(
    fluid: &Fluid,
    wall_fluid: &ChunkedLists,
    phases: &[PhaseConsts],
    g: V2,
    clamp: bool,
    walls: &mut WallParticles,
) {
    if walls.is_empty() {
        return;
    }
    let f = fluid;
    let per = wall_fluid.periodic();
    let nw = walls.len();
    let WallParticles {
        pos,
        vel,
        p,
        ghost_vel,
        rho,
        ..
    } = walls;
    p.par_iter_mut()
        .zip(ghost_vel.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .for_each(|(w, (pw, gv))| {
            let pbc = per; // a local copy: the image test stays out of the pair loop
            let xw = pos[w];
            let (mut sw, mut sp, mut srho_r) = (0.0, 0.0, V2::zeros());
            let mut sv = V2::zeros();
            for &j in wall_fluid.get(w) {
                let j = j as usize;
                let r_wf = pbc.image(xw - f.pos[j]);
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

/// Adds the no-slip walls' part of the Eq. 5 strain rate of a fluid particle at `xi` with
/// velocity `vi` and smoothing length `hi` to `e` ([xx, xy, yy], 1/s), from the ghost
/// velocities; with the kernel gradient correction `l` (L_i) on ∇W; separations by their
/// minimum image under `periodic`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn add_strain_rate<K: Kernel>(
    walls: &WallParticles,
    periodic: Periodic,
    near: &[u32],
    xi: V2,
    vi: V2,
    hi: f64,
    l: Option<&Sym2>,
    e: &mut Sym2,
) {
    if near.is_empty() {
        return;
    }
    let si = K::scale(hi);
    for &w in near {
        let w = w as usize;
        if !walls.no_slip[w] {
            continue;
        }
        let rij = periodic.image(xi - walls.pos[w]);
        let mut gw = rij * K::grad_factor_at(rij.norm(), &si);
        if let Some(l) = l {
            gw = crate::particles::sym2_times(l, gw);
        }
        let (vol, vji) = (walls.volume[w], walls.ghost_vel[w] - vi);
        let d = vji.dot(&gw);
        e[0] += vol * (2.0 * vji.x * gw.x - (2.0 / 3.0) * d);
        e[1] += vol * (vji.x * gw.y + vji.y * gw.x);
        e[2] += vol * (2.0 * vji.y * gw.y - (2.0 / 3.0) * d);
    }
}

/// What the wall terms know of the fluid particle they act on.
#[derive(Debug, Clone, Copy)]
pub struct Particle {
    /// Position, m.
    pub x: V2,
    /// Velocity, m/s.
    pub v: V2,
    /// Density, kg/m³.
    pub rho: f64,
    /// Smoothing length, m.
    pub h: f64,
    /// Pressure, Pa.
    pub p: f64,
    /// p/ρ², Pa m⁶/kg² (the paper's pressure form).
    pub p_rho2: f64,
    /// Sound speed, m/s.
    pub c: f64,
    /// Phase index.
    pub phase: u8,
    /// Dynamic viscosity, Pa·s.
    pub mu: f64,
    /// Mass, kg/m.
    pub m: f64,
    /// V², m⁴.
    pub vol2: f64,
    /// The kernel gradient correction L_i, if on.
    pub correction: Option<Sym2>,
    /// The periodic axes (separations by their minimum image).
    pub periodic: Periodic,
}

/// Adds the walls' terms to a fluid particle's acceleration `a` and to its Σ V_j v_ij·∇W_ij
/// (`div`): pressure (in the case's form), continuity with the wall velocity, the no-slip
/// viscous term with the ghost velocity and Monaghan's Π_ij with the wall velocity.
#[inline(always)]
pub fn add_forces<K: Kernel>(
    walls: &WallParticles,
    near: &[u32],
    me: &Particle,
    form: PressureForm,
    alpha: f64,
    a: &mut V2,
    div: &mut f64,
) {
    if near.is_empty() {
        return;
    }
    let nw = walls.len();
    let (xi, vi, rhoi, hi) = (me.x, me.v, me.rho, me.h);
    let sci = K::scale(hi);
    for &w in near {
        let w = w as usize;
        let riw = me.periodic.image(xi - walls.pos[w]);
        let r2 = riw.norm_squared();
        let fw = K::grad_factor_at(r2.sqrt(), &sci);
        let mut gw = riw * fw;
        if let Some(l) = &me.correction {
            gw = crate::particles::sym2_times(l, gw);
        }
        let rhow = walls.rho[me.phase as usize * nw + w];
        let vw = walls.volume[w];
        let mw = rhow * vw;
        *div += vw * (vi - walls.vel[w]).dot(&gw);
        match form {
            PressureForm::Zhang2022 => {
                *a -= mw * (me.p_rho2 + walls.p[w] / (rhow * rhow)) * gw;
            }
            PressureForm::HuAdams2006 => {
                let pij = (rhow * me.p + rhoi * walls.p[w]) / (rhoi + rhow);
                *a -= (me.vol2 + vw * vw) * pij / me.m * gw;
            }
        }
        if walls.no_slip[w] && me.mu > 0.0 {
            let k = 2.0 * me.mu / (rhoi * rhow) * (r2 * fw) / (r2 + 0.01 * hi * hi);
            *a += mw * k * (vi - walls.ghost_vel[w]);
        }
        if alpha > 0.0 {
            let viw = vi - walls.vel[w];
            let vr = viw.dot(&riw);
            if vr < 0.0 {
                let muij = hi * vr / (r2 + 0.01 * hi * hi);
                let pij = -alpha * me.c * muij / (0.5 * (rhoi + rhow));
                *a -= mw * pij * gw;
            }
        }
    }
}
