//! The particle-scale surface-tension force of Zhang et al. 2022 (Energies 15:7132),
//! Eqs. 7 and 11-16, read as a recipe (`docs/model.md`, "Surface tension").
//!
//! 1. **Interface index (Eq. 11).** Particle i is an interface particle when a particle of
//!    another phase lies within c·h_i (`c`, default 1). With `free_surface = true`, a particle
//!    with no other phase near it is a free-surface particle when its position divergence
//!    ∇·r = −Σ_j V_j r_ij·∇_iW_ij falls below `free_surface_threshold` times the value of a
//!    full lattice (the void is then the other side).
//! 2. **Local curve (Eqs. 12-13, 16).** Through i and its interface neighbours of the same
//!    phase (within its support), a weighted least-squares quadratic y = a0 + a1 s + a2 s² in
//!    a local frame (s along the principal direction of the points, y across it; weights
//!    (1 − (r/2h)²)²). At the particle: tangent ∝ (1, a1), curvature κ = 2|a2|/(1 + a1²)^(3/2),
//!    normal along d²g/ds², i.e. towards the centre of curvature. Fewer than
//!    `min_fit_points` points, or a degenerate fit: flag [`Interface::NoFit`], no force.
//! 3. **Orientation (Eqs. 14-15).** `geometric`: n points to the centre of curvature.
//!    `density_gradient`: n is flipped to agree with ∇ρ_i = Σ_j (x_j − x_i)(ρ_i − ρ_j) (Eq. 15
//!    relabelled for particle i; as written it points to the lighter side); against void, the
//!    lighter side is −Σ_j V_j ∇_iW_ij.
//! 4. **Magnitude (Eq. 7).** f_S = 2 δ_S σ κ n, with 2δ_S read as the surface delta of one side
//!    of the interface: each side's band of interface particles (one or two layers, paper
//!    Figure 1) carries half of σκ per unit length on a two-phase interface, and all of it on
//!    a free surface. Per unit volume f_i = σ κ_i n_i / (n_sides ℓ_i), with ℓ_i the local
//!    thickness of the particle's band: ℓ_i = Σ_j V_j w(s_j) / ∫w ds over the band particles
//!    (w(s) = (1 − (s/2h)²)², ∫w ds = 32h/15). Then Σ over a strip of both bands of V_i f_i
//!    equals σκ times the strip's length: the Laplace jump σ/R in 2D.
//! 5. **Spreading (Section 5).** `spreading = "kernel"` distributes each particle's force
//!    F_j = V_j f_j over its neighbours with weights V_i w_ij / Σ_k V_k w_kj: conservative,
//!    Σ_i F̃_i = Σ_j F_j. `none` leaves the force on the interface particles.
//!
//! Units: σ N/m, κ 1/m, f_S/ρ m/s².

use super::{Interface, SurfaceState};
use crate::kernel::Kernel;
use crate::neighbours::{CellGrid, ChunkedLists};
use crate::particles::{Fluid, Walls, V2};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// How the sign of the normal is chosen (Eqs. 14-15 or the curve's own).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum NormalSign {
    /// Towards the centre of curvature of the fitted curve.
    #[default]
    Geometric,
    /// Along the density gradient of Eq. 15 (towards the lighter side), Eq. 14.
    DensityGradient,
}

/// How the magnitude of Eq. 7, f_S = 2 δ_S σ κ n, is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Magnitude {
    /// Normalised so that the force across the interface per unit length is σκ (each side's
    /// band carries half on a two-phase interface): f_S/ρ = σκn/(n_sides ℓ ρ). The Laplace
    /// law holds (`laplace-drop-*`).
    #[default]
    Laplace,
    /// Literal: δ_S is the 0/1 interface indicator of Eq. 11 and f_S = 2σκn is added to
    /// dv/dt as it stands (the paper's Eq. 4). Dimensionally an acceleration only if σ is
    /// read per unit mass and length; kept to test what the paper's text gives.
    Literal,
}

/// How the force is distributed.
///
/// Decided by the static Laplace drop (R/Δx = 12.5, `laplace-drop-medium`, measured before
/// curvature smoothing was added): with `none` the curvature noise of single particles tore
/// the interface apart (speeds of 2 m/s at t = 1.8 s); with `kernel` the drop held with Δp
/// within 1.5 % of σ/R.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Spreading {
    /// On the interface particles only.
    None,
    /// Conservatively over each interface particle's neighbours (paper Section 5).
    #[default]
    Kernel,
}

fn one() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}
fn threshold() -> f64 {
    0.75
}
fn min_points() -> usize {
    4
}
fn fit_radius() -> f64 {
    5.0
}

/// Parameters of the model (`[physics.surface_tension]` with `model = "zhang2022"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Surface-tension coefficient σ, N/m.
    pub sigma: f64,
    /// Coefficient c of the interface index, Eq. 11 (dimensionless).
    #[serde(default = "one")]
    pub c: f64,
    /// Orientation rule.
    #[serde(default)]
    pub normal_sign: NormalSign,
    /// Detect free-surface particles (single-phase drops).
    #[serde(default = "yes")]
    pub free_surface: bool,
    /// Fraction of the full-lattice position divergence below which a particle is on a free
    /// surface (dimensionless).
    #[serde(default = "threshold")]
    pub free_surface_threshold: f64,
    /// Fewest points (the particle included) for a curve fit.
    #[serde(default = "min_points")]
    pub min_fit_points: usize,
    /// Radius of the curve fit, in units of the particle's h: the interface particles of the
    /// same phase within this distance are fitted. A lattice-cut interface is a staircase
    /// with steps of Δx/2; the fit must span several steps to see the curve, not the stairs.
    /// Measured on lattice drops (solver/tests/surface_tension.rs): at 2h the mean curvature
    /// was off by 158 %, at 4h by 3.5 % with a 29 % spread, at 5h by 0.3-7.8 % (R/Δx = 12.5
    /// to 35) with a 10-44 % spread.
    #[serde(default = "fit_radius")]
    pub fit_radius: f64,
    /// Force distribution.
    #[serde(default)]
    pub spreading: Spreading,
    /// Reading of Eq. 7's magnitude.
    #[serde(default)]
    pub magnitude: Magnitude,
    /// Average each particle's curvature over the fitted interface particles of its stencil
    /// (weights (1 − (r/R_fit)²)²) before the force is formed ("regression or smoothing",
    /// Section 2.2).
    #[serde(default = "yes")]
    pub smooth_curvature: bool,
}

#[inline(always)]
fn bump(r: f64, h: f64) -> f64 {
    let q = r / (2.0 * h);
    if q >= 1.0 {
        0.0
    } else {
        let t = 1.0 - q * q;
        t * t
    }
}

/// [`bump`] from r² and 1/(2h)² (no square root, no division).
#[inline(always)]
fn bump_sq(r2: f64, inv_4h2: f64) -> f64 {
    let t = (1.0 - r2 * inv_4h2).max(0.0);
    t * t
}

/// Position divergence −Σ_j V_j r_ij·∇_iW_ij of a particle in a full square lattice of
/// spacing dx with h = η dx (2 in the continuum for a kernel that vanishes at its edge).
pub fn full_lattice_divergence<K: Kernel>(dx: f64, eta: f64) -> f64 {
    let h = eta * dx;
    let n = (2.0 * eta).ceil() as i64 + 1;
    let mut s = 0.0;
    for i in -n..=n {
        for j in -n..=n {
            if i == 0 && j == 0 {
                continue;
            }
            let r = ((i * i + j * j) as f64).sqrt() * dx;
            if r <= 2.0 * h {
                s -= dx * dx * K::grad_factor(r, h) * r * r;
            }
        }
    }
    s
}

/// Scratch reused between steps.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    lighter: Vec<V2>,
    spread_norm: Vec<f64>,
    force: Vec<V2>,
    /// Indices of the interface particles, then sorted by the fit grid.
    members: Vec<u32>,
    member_pos: Vec<V2>,
    sorted: Vec<u32>,
    keys: Vec<u32>,
    perm: Vec<u32>,
    grid: CellGrid,
}

/// Runs the model: fills `state` for the current particle order. `nb` are the whole
/// fluid lists with ∇W_ij/r_ij stored per pair, `vol` each particle's m/ρ.
#[allow(clippy::too_many_arguments)]
pub fn compute<K: Kernel>(
    prm: &Params,
    fluid: &Fluid,
    vol: &[f64],
    nb: &ChunkedLists,
    nbw: &ChunkedLists,
    walls: &Walls,
    div_full: f64,
    state: &mut SurfaceState,
    scratch: &mut Scratch,
) {
    let n = fluid.len();
    assert!(
        !nb.later_only(),
        "the surface model needs whole neighbour lists"
    );
    state.reset(n);
    scratch.lighter.clear();
    scratch.lighter.resize(n, V2::zeros());
    let Fluid {
        pos, rho, h, phase, ..
    } = fluid;
    // Pass A: classification and the lighter-side direction.
    state
        .flag
        .par_iter_mut()
        .zip(scratch.lighter.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (flag, light))| {
            let (xi, hi, phi, rhoi) = (pos[i], h[i], phase[i], rho[i]);
            let reach = prm.c * hi;
            let mut other = false;
            let mut grad = V2::zeros();
            let mut div = 0.0;
            let mut kernel_sum = V2::zeros();
            let (js, fws) = nb.get_with(i);
            for (&j, &fw) in js.iter().zip(fws) {
                let j = j as usize;
                let d = pos[j] - xi;
                let r2 = d.norm_squared();
                if phase[j] != phi && r2 <= reach * reach {
                    other = true;
                }
                grad += d * (rhoi - rho[j]);
                let vj = vol[j];
                div -= vj * fw * r2;
                kernel_sum += vj * fw * (-d);
            }
            let si = K::scale(hi);
            for &w in nbw.get(i) {
                let w = w as usize;
                let d = walls.pos[w] - xi;
                let r2 = d.norm_squared();
                let fw = K::grad_factor_at(r2.sqrt(), &si);
                div -= walls.volume[w] * fw * r2;
                kernel_sum += walls.volume[w] * fw * (-d);
            }
            if other {
                *flag = Interface::Interface;
                *light = grad;
            } else if prm.free_surface && div < prm.free_surface_threshold * div_full {
                *flag = Interface::FreeSurface;
                // Σ V_j ∇_iW_ij points into the fluid; the void (lighter) is opposite.
                *light = -kernel_sum;
            }
        });
    // Interface particles on a grid of their own, for the wider fit stencil.
    scratch.members.clear();
    scratch.members.extend((0..n as u32).filter(|&i| {
        matches!(
            state.flag[i as usize],
            Interface::Interface | Interface::FreeSurface
        )
    }));
    scratch.member_pos.clear();
    scratch
        .member_pos
        .extend(scratch.members.iter().map(|&i| pos[i as usize]));
    if scratch.members.is_empty() {
        return;
    }
    let hmax = scratch
        .members
        .iter()
        .map(|&i| h[i as usize])
        .fold(0.0, f64::max);
    let (lo, hi) = scratch.member_pos.iter().fold(
        (V2::repeat(f64::INFINITY), V2::repeat(f64::NEG_INFINITY)),
        |(a, b), p| (a.inf(p), b.sup(p)),
    );
    let reach = prm.fit_radius * hmax;
    scratch
        .grid
        .reshape(lo - V2::repeat(reach), hi + V2::repeat(reach), reach);
    scratch
        .grid
        .sort(&scratch.member_pos, &mut scratch.keys, &mut scratch.perm);
    scratch.sorted.clear();
    scratch
        .sorted
        .extend(scratch.perm.iter().map(|&k| scratch.members[k as usize]));
    let sorted = &scratch.sorted;
    let grid = &scratch.grid;
    // Pass B: local curve, curvature, normal, band thickness, force.
    let flags = &state.flag;
    let lighter = &scratch.lighter;
    let sigma = prm.sigma;
    let fit_r = prm.fit_radius;
    let magnitude = prm.magnitude;
    state
        .kappa
        .par_iter_mut()
        .zip(state.normal.par_iter_mut())
        .zip(state.accel.par_iter_mut().zip(state.band.par_iter_mut()))
        .enumerate()
        .with_min_len(64)
        .for_each(|(i, ((kappa, normal), (accel, band)))| {
            let fl = flags[i];
            if !matches!(fl, Interface::Interface | Interface::FreeSurface) {
                return;
            }
            let (xi, hi, phi) = (pos[i], h[i], phase[i]);
            let rfit = fit_r * hi;
            let hw = 0.5 * rfit; // bump(r, hw) vanishes at r = rfit
                                 // Same-phase interface particles within the fit radius, i excluded, visited
                                 // without collecting them (a step allocates nothing).
            let visit = |f: &mut dyn FnMut(usize, V2)| {
                grid.for_each_candidate_range(xi, |range| {
                    for k in range {
                        let j = sorted[k] as usize;
                        if j != i && phase[j] == phi {
                            let d = pos[j] - xi;
                            if d.norm_squared() < rfit * rfit {
                                f(j, d);
                            }
                        }
                    }
                });
            };
            let mut count = 1usize;
            // Principal direction of the points around i (i included), weighted.
            let (mut sw, mut c) = (1.0, V2::zeros());
            visit(&mut |_, d| {
                let w = bump(d.norm(), hw);
                sw += w;
                c += w * d;
                count += 1;
            });
            if count < prm.min_fit_points {
                *kappa = f64::NAN;
                return;
            }
            let c = c / sw;
            let (mut cxx, mut cxy, mut cyy) = (c.x * c.x, c.x * c.y, c.y * c.y);
            visit(&mut |_, d| {
                let w = bump(d.norm(), hw);
                let e = d - c;
                cxx += w * e.x * e.x;
                cxy += w * e.x * e.y;
                cyy += w * e.y * e.y;
            });
            let theta = 0.5 * (2.0 * cxy).atan2(cxx - cyy);
            let t = V2::new(theta.cos(), theta.sin());
            let n0 = V2::new(-t.y, t.x);
            // Weighted least squares y = a0 + a1 s + a2 s² (normal equations, 3x3), and the
            // band thickness from a strip of half-length 2h along the tangent.
            let mut m = [[0.0f64; 3]; 3];
            let mut b = [0.0f64; 3];
            let mut add = |s: f64, y: f64, w: f64| {
                let p3 = [1.0, s, s * s];
                for r in 0..3 {
                    for q in 0..3 {
                        m[r][q] += w * p3[r] * p3[q];
                    }
                    b[r] += w * p3[r] * y;
                }
            };
            add(0.0, 0.0, 1.0);
            let big_l = 2.0 * hi;
            let wl = |s: f64| {
                let q = s / big_l;
                if q.abs() >= 1.0 {
                    0.0
                } else {
                    (1.0 - q * q) * (1.0 - q * q)
                }
            };
            let mut ell = vol[i] * wl(0.0);
            visit(&mut |j, d| {
                let (s, y) = (d.dot(&t), d.dot(&n0));
                add(s, y, bump(d.norm(), hw));
                if y.abs() < big_l {
                    ell += vol[j] * wl(s);
                }
            });
            let ell = ell / (16.0 * big_l / 15.0);
            let Some(a) = solve3(m, b, hi) else {
                *kappa = f64::NAN;
                return;
            };
            let (a1, a2) = (a[1], a[2]);
            let g = (1.0 + a1 * a1).sqrt();
            let k = 2.0 * a2.abs() / (g * g * g);
            let nl = (-a1 * t + n0) / g; // unit normal on the +y side
            let mut nn = if a2 >= 0.0 { nl } else { -nl };
            if prm.normal_sign == NormalSign::DensityGradient && lighter[i].dot(&nn) < 0.0 {
                nn = -nn;
            }
            let sides = if fl == Interface::Interface { 2.0 } else { 1.0 };
            *kappa = k;
            *normal = nn;
            *band = ell;
            *accel = match magnitude {
                Magnitude::Laplace => sigma * k * nn / (sides * ell * rho[i]),
                Magnitude::Literal => 2.0 * sigma * k * nn,
            };
        });
    if prm.smooth_curvature {
        smooth_curvature(prm, fluid, grid, sorted, state, &mut scratch.force);
    }
    for (f, k) in state.flag.iter_mut().zip(&state.kappa) {
        if k.is_nan() {
            *f = Interface::NoFit;
        }
    }
    for k in state.kappa.iter_mut() {
        if k.is_nan() {
            *k = 0.0;
        }
    }
    if prm.spreading == Spreading::Kernel {
        spread(fluid, vol, nb, state, scratch);
    }
}

/// Replaces κ_i by its weighted mean over the fitted same-phase interface particles within
/// the fit radius and rescales the force accordingly (the direction is kept).
fn smooth_curvature(
    prm: &Params,
    fluid: &Fluid,
    grid: &CellGrid,
    sorted: &[u32],
    state: &mut SurfaceState,
    tmp: &mut Vec<V2>,
) {
    let Fluid { pos, h, phase, .. } = fluid;
    let kappa = &state.kappa;
    let flags = &state.flag;
    // tmp.x holds the smoothed κ (tmp is a reused V2 buffer).
    tmp.clear();
    tmp.resize(kappa.len(), V2::zeros());
    tmp.par_iter_mut()
        .enumerate()
        .with_min_len(64)
        .for_each(|(i, out)| {
            let fitted = |j: usize| {
                matches!(flags[j], Interface::Interface | Interface::FreeSurface)
                    && kappa[j].is_finite()
            };
            if !fitted(i) {
                out.x = kappa[i];
                return;
            }
            let rfit = prm.fit_radius * h[i];
            let (mut s, mut w) = (kappa[i], 1.0);
            grid.for_each_candidate_range(pos[i], |range| {
                for k in range {
                    let j = sorted[k] as usize;
                    if j != i && phase[j] == phase[i] && fitted(j) {
                        let r = (pos[j] - pos[i]).norm();
                        if r < rfit {
                            let q = r / rfit;
                            let wj = (1.0 - q * q) * (1.0 - q * q);
                            s += wj * kappa[j];
                            w += wj;
                        }
                    }
                }
            });
            out.x = s / w;
        });
    for i in 0..kappa.len() {
        let k_old = state.kappa[i];
        let k_new = tmp[i].x;
        if k_old.is_finite() && k_old > 0.0 {
            state.accel[i] *= k_new / k_old;
        } else if k_old == 0.0 && k_new > 0.0 {
            // A straight piece in a curved neighbourhood keeps no force: its normal is
            // undefined.
        }
        if k_old.is_finite() {
            state.kappa[i] = if k_old > 0.0 { k_new } else { k_old };
        }
    }
}

/// Conservative spreading of F_j = m_j a_j: F̃_i = Σ_{j ∈ N(i) ∪ {i}} F_j V_i w_ij / S_j,
/// S_j = Σ_{k ∈ N(j) ∪ {j}} V_k w_jk (needed, and computed, only where F_j ≠ 0).
fn spread(
    fluid: &Fluid,
    vol: &[f64],
    nb: &ChunkedLists,
    state: &mut SurfaceState,
    scratch: &mut Scratch,
) {
    let n = fluid.len();
    let Fluid { pos, mass, h, .. } = fluid;
    // w_ij = bump(r_ij, h_ij) = (1 − r²/(2 h_ij)²)², h_ij = (h_i + h_j)/2.
    let inv_4h2 = |i: usize, j: usize| {
        let s = h[i] + h[j]; // 2 h_ij
        1.0 / (s * s)
    };
    scratch.spread_norm.clear();
    scratch.spread_norm.resize(n, 0.0);
    scratch.force.clear();
    scratch
        .force
        .extend(state.accel.iter().zip(mass).map(|(a, m)| *a * *m));
    let force = &scratch.force;
    scratch
        .spread_norm
        .par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(j, s)| {
            if force[j] == V2::zeros() {
                return;
            }
            let mut acc = vol[j];
            for &k in nb.get(j) {
                let k = k as usize;
                acc += vol[k] * bump_sq((pos[j] - pos[k]).norm_squared(), inv_4h2(j, k));
            }
            *s = acc;
        });
    let norm = &scratch.spread_norm;
    state
        .accel
        .par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, a)| {
            let vi = vol[i];
            let mut f = if force[i] != V2::zeros() {
                force[i] * vi / norm[i]
            } else {
                V2::zeros()
            };
            for &j in nb.get(i) {
                let j = j as usize;
                if force[j] != V2::zeros() {
                    let w = bump_sq((pos[i] - pos[j]).norm_squared(), inv_4h2(i, j));
                    f += force[j] * vi * w / norm[j];
                }
            }
            *a = f / mass[i];
        });
}

/// Solves the 3x3 system by Cramer's rule; None when it is singular relative to its scale
/// (lengths scaled by h).
fn solve3(m: [[f64; 3]; 3], b: [f64; 3], h: f64) -> Option<[f64; 3]> {
    // Scale s by h so the matrix entries are O(1): columns/rows 1 and 2 carry h and h².
    let sc = [1.0, h, h * h];
    let mut a = [[0.0; 3]; 3];
    let mut bb = [0.0; 3];
    for r in 0..3 {
        for q in 0..3 {
            a[r][q] = m[r][q] / (sc[r] * sc[q]);
        }
        bb[r] = b[r] / sc[r];
    }
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(&a);
    let scale = a[0][0] * a[1][1] * a[2][2];
    if d.is_nan() || d.abs() <= 1e-8 * scale.abs() || scale == 0.0 {
        return None;
    }
    let mut x = [0.0; 3];
    for k in 0..3 {
        let mut ak = a;
        for r in 0..3 {
            ak[r][k] = bb[r];
        }
        x[k] = det(&ak) / d / sc[k];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve3_recovers_a_parabola() {
        let (a0, a1, a2) = (0.01, -0.3, 2.5);
        let mut m = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for k in -3..=3 {
            let s = k as f64 * 0.01;
            let y = a0 + a1 * s + a2 * s * s;
            let p = [1.0, s, s * s];
            for r in 0..3 {
                for q in 0..3 {
                    m[r][q] += p[r] * p[q];
                }
                b[r] += p[r] * y;
            }
        }
        let x = solve3(m, b, 0.013).unwrap();
        assert!((x[0] - a0).abs() < 1e-12 && (x[1] - a1).abs() < 1e-10 && (x[2] - a2).abs() < 1e-7);
    }

    #[test]
    fn the_band_weight_integrates_as_stated() {
        let l = 0.7;
        let n = 100_000;
        let ds = 2.0 * l / n as f64;
        let s: f64 = (0..n)
            .map(|k| {
                let q = (-l + (k as f64 + 0.5) * ds) / l;
                (1.0 - q * q).powi(2) * ds
            })
            .sum();
        assert!((s - 16.0 * l / 15.0).abs() < 1e-9);
    }
}
