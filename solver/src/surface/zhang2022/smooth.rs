//! The "regression or smoothing" of Section 2.2 (curvature averaged over the fitted
//! interface particles) and the spreading of Section 5 (each particle's force distributed
//! conservatively over its neighbours).

use super::{weight, weight_sq, FitPoints, Params, Scratch};
use crate::neighbours::{CellGrid, ChunkedLists};
use crate::particles::{Fluid, V2};
use crate::periodic::Periodic;
use crate::surface::{Interface, SurfaceState};
use rayon::prelude::*;

/// Replaces κ_i by its weighted mean over the fitted interface particles within the fit
/// radius that the fit goes through (same phase, or every phase) and rescales the force
/// accordingly (the direction is kept).
pub fn smooth_curvature(
    params: &Params,
    fluid: &Fluid,
    periodic: Periodic,
    grid: &CellGrid,
    sorted: &[u32],
    state: &mut SurfaceState,
    tmp: &mut Vec<V2>,
) {
    let Fluid { pos, h, phase, .. } = fluid;
    let kappa = &state.kappa;
    let flags = &state.flag;
    let all = params.fit_points == FitPoints::AllPhases;
    // tmp.x holds the smoothed κ (tmp is a reused V2 buffer).
    tmp.clear();
    tmp.resize(kappa.len(), V2::zeros());
    tmp.par_iter_mut()
        .enumerate()
        .with_min_len(64)
        .for_each(|(i, out)| {
            let pbc = periodic; // a local copy: the image test stays out of the pair loop
            let fitted = |j: usize| {
                matches!(flags[j], Interface::Interface | Interface::FreeSurface)
                    && kappa[j].is_finite()
            };
            if !fitted(i) {
                out.x = kappa[i];
                return;
            }
            let rfit = params.fit_radius * h[i];
            // A bound on r² a little above r_fit² (by far more than the roundings of r²,
            // √ and r_fit²), so the square root is taken only near the stencil; r < r_fit
            // decides.
            let r2_bound = rfit * rfit * (1.0 + 1e-12);
            let (mut s, mut w) = (kappa[i], 1.0);
            grid.for_each_candidate_range(pos[i], |range| {
                for k in range {
                    let j = sorted[k] as usize;
                    if j != i && (all || phase[j] == phase[i]) && fitted(j) {
                        let r2 = pbc.image(pos[j] - pos[i]).norm_squared();
                        if r2 >= r2_bound {
                            continue;
                        }
                        let r = r2.sqrt();
                        if r < rfit {
                            let wj = weight(r / rfit);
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
/// S_j = Σ_{k ∈ N(j) ∪ {j}} V_k w_jk (needed, and computed, only where F_j ≠ 0), with V the
/// particles' `vol` (volumes, or masses for the mass-weighted split).
pub fn spread(
    fluid: &Fluid,
    vol: &[f64],
    nb: &ChunkedLists,
    state: &mut SurfaceState,
    scratch: &mut Scratch,
) {
    let n = fluid.len();
    let per = nb.periodic();
    let Fluid { pos, mass, h, .. } = fluid;
    // w_ij = (1 − r²/(2 h_ij)²)², h_ij = (h_i + h_j)/2.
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
            let pbc = per; // a local copy: the image test stays out of the pair loop
            if force[j] == V2::zeros() {
                return;
            }
            let mut acc = vol[j];
            for &k in nb.get(j) {
                let k = k as usize;
                acc +=
                    vol[k] * weight_sq(pbc.image(pos[j] - pos[k]).norm_squared() * inv_4h2(j, k));
            }
            *s = acc;
        });
    // Only a forced particle and its neighbours receive force (the lists are symmetric):
    // the others keep a zero acceleration without a pass over their lists.
    scratch.near.clear();
    scratch.near.resize(n, false);
    for j in (0..n).filter(|&j| force[j] != V2::zeros()) {
        scratch.near[j] = true;
        for &k in nb.get(j) {
            scratch.near[k as usize] = true;
        }
    }
    let (norm, near) = (&scratch.spread_norm, &scratch.near);
    state
        .accel
        .par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, a)| {
            if !near[i] {
                *a = V2::zeros();
                return;
            }
            let pbc = per; // a local copy: the image test stays out of the pair loop
            let vi = vol[i];
            let mut f = if force[i] != V2::zeros() {
                force[i] * vi / norm[i]
            } else {
                V2::zeros()
            };
            for &j in nb.get(i) {
                let j = j as usize;
                if force[j] != V2::zeros() {
                    let w = weight_sq(pbc.image(pos[i] - pos[j]).norm_squared() * inv_4h2(i, j));
                    f += force[j] * vi * w / norm[j];
                }
            }
            *a = f / mass[i];
        });
}
