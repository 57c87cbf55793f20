//! The force stage: continuity and momentum (Zhang et al. 2022, Eq. 4) with the Eq. 5 stress
//! or the viscosity of Morris, Fox & Zhu (1997), Monaghan's artificial viscosity, δ-SPH
//! density diffusion (Molteni & Colagrossi 2009 with the hydrostatic correction of Fourtakas
//! et al. 2019, linearised), the walls (Adami et al. 2012), gravity, surface tension and the
//! buoyancy of Eq. 6.
//!
//! The fluid-fluid pairs are taken once each by the symmetric pass of [`crate::neighbours::scatter`];
//! the rest is a gather per particle.
//!
//! Units: a m/s², dρ/dt kg/(m³ s).

use super::{Derived, PhaseConsts, Settings};
use crate::boundary::adami2012;
use crate::case::{PressureForm, Viscosity};
use crate::kernel::Kernel;
use crate::neighbours::periodic::Periodic;
use crate::neighbours::scatter::{Acc4, BlockScatter};
use crate::neighbours::ChunkedLists;
use crate::particles::{Fluid, Sym2, WallParticles, V2};
use rayon::prelude::*;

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
    stress: &'a [Sym2],
    phase: &'a [u8],
    phases: &'a [PhaseConsts],
    alpha: f64,
    g: V2,
    /// The renormalised density gradient (Antuono et al. 2010) when the diffusion uses it,
    /// else empty.
    grad_rho: &'a [V2],
    /// The kernel gradient correction L ([`super::kernel_correction`]) when on, else empty.
    correction: &'a [Sym2],
    /// The Morris term's pair viscosity is 4μ_iμ_j/(μ_i + μ_j) instead of μ_i + μ_j.
    harmonic: bool,
    /// Whether the δ-SPH term is on (δ > 0).
    diffusion: bool,
    /// The periodic axes: pair separations by their minimum image.
    periodic: Periodic,
}

/// The first n entries of `column` where it is read, else `column` as it is.
#[inline(always)]
fn first_if<T>(column: &[T], n: usize, read: bool) -> &[T] {
    if read {
        &column[..n]
    } else {
        column
    }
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
    stress: Sym2,
    mu: f64,
    phase: u8,
    m: f64,
    inv_m: f64,
    inv_rho: f64,
    vol: f64,
    vol2: f64,
    hydro_k: f64,
    grad_rho: V2,
    /// L_i, the unit without the correction.
    l: Sym2,
}

impl<'a> PairCols<'a> {
    /// The same columns, each of length n (the number of particles), so that once the
    /// pair loop has checked `pos[j]` the compiler can drop the other bounds checks of j.
    /// `grad_rho` and `correction` are sliced only when they are read (else they may be
    /// empty).
    #[inline(always)]
    fn of_len(&self, n: usize, grad_rho: bool, correction: bool) -> PairCols<'a> {
        PairCols {
            pos: &self.pos[..n],
            vel: &self.vel[..n],
            rho: &self.rho[..n],
            mass: &self.mass[..n],
            vol: &self.vol[..n],
            inv_rho: &self.inv_rho[..n],
            inv_m: &self.inv_m[..n],
            h: &self.h[..n],
            p: &self.p[..n],
            c: &self.c[..n],
            stress: &self.stress[..n],
            phase: &self.phase[..n],
            grad_rho: first_if(self.grad_rho, n, grad_rho),
            correction: first_if(self.correction, n, correction),
            ..*self
        }
    }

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
            stress: self.stress[i],
            mu: pc.mu,
            phase: ph,
            m: self.mass[i],
            inv_m: self.inv_m[i],
            inv_rho: self.inv_rho[i],
            vol,
            vol2: vol * vol,
            hydro_k: pc.hydro_k,
            grad_rho: self.grad_rho.get(i).copied().unwrap_or_else(V2::zeros),
            l: self.correction.get(i).copied().unwrap_or([1.0, 0.0, 1.0]),
        }
    }

    #[inline(always)]
    fn wall_particle(&self, me: &PairSelf) -> adami2012::Particle {
        adami2012::Particle {
            x: me.x,
            v: me.v,
            rho: me.rho,
            h: me.h,
            p: me.p,
            p_rho2: me.p_rho2,
            c: me.c,
            phase: me.phase,
            mu: me.mu,
            m: me.m,
            vol2: me.vol2,
            correction: (!self.correction.is_empty()).then_some(me.l),
            periodic: self.periodic,
        }
    }
}

/// The fluid-fluid part of the force pass for the pairs (i, j), j > i, of one particle i,
/// each pair computed once ([`crate::neighbours::scatter`]): j's share is added to `out[j − i]` and i's
/// returned, as [a_x, a_y, Σ V_j v_ij·∇W_ij, δ-SPH sum]. With the Hu & Adams pressure term
/// when `HU_ADAMS` (else the paper's p/ρ² form) and the Eq. 5 viscous stress when
/// `STRAIN_VISCOSITY` (else Morris et al. 1997); Monaghan's artificial viscosity where α > 0
/// and the δ-SPH term of Fourtakas et al. 2019 where δ > 0 (with α = 0 or δ = 0 the terms
/// would be exact zeros, and leaving them out changes no sum: an accumulator that starts at
/// +0 never holds −0). `UNIFORM_H`: every h is the same. `RENORMALISED`: δ-SPH with the
/// renormalised density gradients (Antuono et al. 2010) instead of the linearised
/// hydrostatic correction. `CORRECTED`: the gradient g is ½(L_i + L_j) ∇_iW_ij (Bonet & Lok
/// 1999), still antisymmetric in (i, j); the r·∇W of the Laplacian forms stays uncorrected.
/// Monomorphic in these choices; the two switches are loop-invariant branches. Its only
/// data-dependent branch is the same-phase test of δ-SPH (the approaching-pair test is a
/// `min`), besides the bounds checks.
///
/// With r = x_i − x_j, v = v_i − v_j and g = ∇_i W_ij = r F_ij (∇_j W_ji = −g), every term
/// is a pair factor symmetric in (i, j) times g or v and a factor of the other side:
/// continuity V_j v·g and V_i v·g; the pressure and Π_ij terms −m_j s g and +m_i s g
/// (Hu & Adams: ∓(V_i² + V_j²) p̃_ij g/m); the Eq. 5 stress +m_j S g and −m_i S g with
/// S = μ_i ε̇_i/ρ_i² + μ_j ε̇_j/ρ_j²; Morris +m_j K v and −m_i K v; δ-SPH +V_j ψ and −V_i ψ.
/// In the paper's pressure form the pressure, Π_ij and Eq. 5 terms are one, ±m (σ_i + σ_j −
/// Π_ij I)·g, with the per-particle stress column σ = μ ε̇/ρ² − (p/ρ²) I.
#[inline(always)]
fn fluid_pairs<
    const HU_ADAMS: bool,
    const STRAIN_VISCOSITY: bool,
    const UNIFORM_H: bool,
    const RENORMALISED: bool,
    const CORRECTED: bool,
>(
    c: &PairCols,
    me: &PairSelf,
    neighbours: &[u32],
    grad_factors: &[f64],
    i: usize,
    out: &mut [Acc4],
) -> Acc4 {
    let c = &c.of_len(c.pos.len(), RENORMALISED, CORRECTED);
    let (mut ax, mut ay, mut d, mut f) = (0.0, 0.0, 0.0, 0.0);
    for (&j, &fw) in neighbours.iter().zip(grad_factors) {
        let j = j as usize;
        let (xj, vj_vel) = (c.pos[j], c.vel[j]);
        let (mut rx, mut ry) = (me.x.x - xj.x, me.x.y - xj.y);
        if c.periodic.any() {
            let r = c.periodic.image(V2::new(rx, ry));
            (rx, ry) = (r.x, r.y);
        }
        let r2 = rx.mul_add(rx, ry * ry);
        // Every h is the same: h_ij = h_i without reading h_j.
        let hij = if UNIFORM_H {
            me.h
        } else {
            0.5 * (me.h + c.h[j])
        };
        let (gx, gy) = if CORRECTED {
            let lj = c.correction[j];
            let (l0, l1, l2) = (me.l[0] + lj[0], me.l[1] + lj[1], me.l[2] + lj[2]);
            let hf = 0.5 * fw;
            (hf * l0.mul_add(rx, l1 * ry), hf * l1.mul_add(rx, l2 * ry))
        } else {
            (rx * fw, ry * fw)
        };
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
        let pi_ij = if c.alpha != 0.0 {
            let vr = vx.mul_add(rx, vy * ry).min(0.0);
            -c.alpha * (me.c + c.c[j]) * (hij * vr * inv_den) * inv_rho_sum
        } else {
            0.0
        };
        let (mut ajx, mut ajy) = (0.0, 0.0);
        if STRAIN_VISCOSITY || !HU_ADAMS {
            // The stress part, S·g with S = σ_i + σ_j (− Π_ij I in the paper's form).
            let sj = c.stress[j];
            let (mut s0, s1, mut s2) = (
                me.stress[0] + sj[0],
                me.stress[1] + sj[1],
                me.stress[2] + sj[2],
            );
            if !HU_ADAMS {
                s0 -= pi_ij;
                s2 -= pi_ij;
            }
            let (tx, ty) = (s0.mul_add(gx, s1 * gy), s1.mul_add(gx, s2 * gy));
            ax = mj.mul_add(tx, ax);
            ay = mj.mul_add(ty, ay);
            ajx = -me.m * tx;
            ajy = -me.m * ty;
        }
        if HU_ADAMS {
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
        if !STRAIN_VISCOSITY {
            // (μ_i + μ_j)/(ρ_i ρ_j) (r·∇W)/(r² + 0.01 h²), times m_j for i and m_i for j.
            let muj = c.phases[phj as usize].mu;
            let mu_pair = if c.harmonic && phj != me.phase && me.mu + muj > 0.0 {
                4.0 * me.mu * muj / (me.mu + muj)
            } else {
                me.mu + muj
            };
            let k = mu_pair * (me.inv_rho * c.inv_rho[j]) * q;
            let (kx, ky) = (k * vx, k * vy);
            ax = mj.mul_add(kx, ax);
            ay = mj.mul_add(ky, ay);
            ajx = (-me.m).mul_add(kx, ajx);
            ajy = (-me.m).mul_add(ky, ajy);
        }
        let mut fj = 0.0;
        if c.diffusion && phj == me.phase {
            // The part of ρ_j − ρ_i that diffusion leaves alone; same phase only: with the
            // renormalised gradients ½(⟨∇ρ⟩_i + ⟨∇ρ⟩_j)·(x_j − x_i) (Antuono et al. 2010),
            // else the hydrostatic part, linearised (Fourtakas et al. 2019): ρ0 g·(x_j −
            // x_i)/c0².
            let rho_h = if RENORMALISED {
                let (gi, gj) = (me.grad_rho, c.grad_rho[j]);
                -0.5 * ((gi.x + gj.x) * rx + (gi.y + gj.y) * ry)
            } else {
                me.hydro_k * c.g.x.mul_add(-rx, c.g.y * -ry)
            };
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

/// What the force stage reads besides the fluid state.
pub struct Inputs<'a> {
    /// Per-phase constants.
    pub phases: &'a [PhaseConsts],
    /// The derived columns of this evaluation.
    pub derived: &'a Derived,
    /// Fluid-fluid lists with ∇W_ij/r_ij per pair.
    pub fluid_lists: &'a ChunkedLists,
    /// Wall particles within reach of each fluid particle.
    pub fluid_wall: &'a ChunkedLists,
    /// The walls.
    pub walls: &'a WallParticles,
    /// Surface-tension accelerations, when the case has a model.
    pub surface_accel: Option<&'a [V2]>,
}

/// Fills `fluid.acc` and `fluid.drho`: the fluid-fluid pairs once each into `pair_sums`,
/// then per particle the wall pairs, gravity, surface tension and the buoyancy of Eq. 6.
/// Under the hydrostatic split the pressure terms read `derived.split_pressure` and the
/// walls' split pressures, and the split-off column's −(ρ0/ρ) g is added.
pub fn compute<K: Kernel>(
    s: &Settings,
    inp: &Inputs,
    pair_sums: &mut BlockScatter,
    fluid: &mut Fluid,
) {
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
    } = fluid;
    let cols = PairCols {
        pos,
        vel,
        rho,
        mass,
        vol: &inp.derived.volume,
        inv_rho: &inp.derived.inv_rho,
        inv_m: &inp.derived.inv_mass,
        h,
        p: if s.pressure_split.is_some() {
            &inp.derived.split_pressure[..]
        } else {
            p
        },
        c: &inp.derived.sound_speed,
        stress: &inp.derived.stress,
        phase,
        phases: inp.phases,
        alpha: s.artificial_viscosity,
        g: s.gravity,
        grad_rho: if s.renormalised_diffusion {
            &inp.derived.density_gradient[..]
        } else {
            &[]
        },
        correction: if s.kernel_correction.is_on() {
            &inp.derived.kernel_correction[..]
        } else {
            &[]
        },
        harmonic: s.harmonic_viscosity,
        diffusion: s.density_diffusion != 0.0,
        periodic: inp.fluid_lists.periodic(),
    };
    fluid_pass(s, &cols, inp.fluid_lists, pair_sums);
    let sums = &*pair_sums;
    let (form, alpha, delta) = (s.pressure_form, s.artificial_viscosity, s.density_diffusion);
    acc.par_iter_mut()
        .zip(drho.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (ai_out, di_out))| {
            let [ax, ay, mut di, diff] = sums.total(i);
            let mut ai = V2::new(ax, ay);
            let me = cols.me(i);
            adami2012::add_forces::<K>(
                inp.walls,
                inp.fluid_wall.get(i),
                &cols.wall_particle(&me),
                form,
                alpha,
                &mut ai,
                &mut di,
            );
            ai += s.gravity;
            if let Some(sp) = s.pressure_split {
                // −∇p_h/ρ of the split-off column, exactly.
                ai -= (sp.rho0 * me.inv_rho) * s.gravity;
            }
            if let Some(st) = inp.surface_accel {
                ai += st[i];
            }
            if let Some((liq, rho_l)) = s.buoyancy {
                if me.phase != liq {
                    ai -= ((rho_l - me.rho) / rho_l) * s.gravity;
                }
            }
            *ai_out = ai;
            *di_out = me.rho * di + delta * me.h * inp.phases[me.phase as usize].c0 * diff;
        });
}

/// The symmetric pass over the fluid pairs (j > i), monomorphic in the pressure form, the
/// viscosity, uniform h, the diffusion's form and the kernel correction.
fn fluid_pass(s: &Settings, cols: &PairCols, nb: &ChunkedLists, pair_sums: &mut BlockScatter) {
    let (form, visc, uniform) = (s.pressure_form, s.viscosity, s.h_uniform.is_some());
    let (renormalised, corrected) = (s.renormalised_diffusion, s.kernel_correction.is_on());
    // Lists are in increasing index order, so the pairs with j > i are a suffix (all of
    // it when the lists hold only the later neighbours), which the search noted.
    let later = |i: usize| nb.later_with(i);
    pair_sums.run(
        cols.pos.len(),
        |i| nb.get(i).last().map_or(i, |&j| (j as usize).max(i)),
        |i, out| {
            let (neighbours, grad_factors) = later(i);
            let me = cols.me(i);
            macro_rules! pairs {
                ($hu:literal, $zv:literal) => {
                    match (uniform, renormalised, corrected) {
                        (true, false, false) => pairs!($hu, $zv, true, false, false),
                        (false, false, false) => pairs!($hu, $zv, false, false, false),
                        (true, true, false) => pairs!($hu, $zv, true, true, false),
                        (false, true, false) => pairs!($hu, $zv, false, true, false),
                        (true, false, true) => pairs!($hu, $zv, true, false, true),
                        (false, false, true) => pairs!($hu, $zv, false, false, true),
                        (true, true, true) => pairs!($hu, $zv, true, true, true),
                        (false, true, true) => pairs!($hu, $zv, false, true, true),
                    }
                };
                ($hu:literal, $zv:literal, $u:literal, $r:literal, $c:literal) => {
                    fluid_pairs::<$hu, $zv, $u, $r, $c>(cols, &me, neighbours, grad_factors, i, out)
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
}
