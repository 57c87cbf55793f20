//! The "regression or smoothing" of Section 2.2 (curvature averaged over the fitted
//! interface particles) and the spreading of Section 5 (each particle's force distributed
//! conservatively over its neighbours).

use super::{weight, weight_sq, Params, Scratch};
use crate::neighbours::periodic::Periodic;
use crate::neighbours::ChunkedLists;
use crate::particles::{Fluid, V2};
use crate::surface::{Interface, SurfaceState};
use rayon::prelude::*;

/// Replaces κ_i by its weighted mean over the fitted interface particles within the fit
/// radius that the fit goes through (same phase, or every phase) and rescales the force
/// accordingly (the direction is kept). Only the fitted members change, so only the members
/// are passed (in parallel, each mean into `smoothed`).
pub fn smooth_curvature(
    params: &Params,
    fluid: &Fluid,
    periodic: Periodic,
    members: &Members,
    state: &mut SurfaceState,
    smoothed: &mut Vec<f64>,
) {
    let Fluid { pos, h, .. } = fluid;
    let Members { list, stencils } = *members;
    let kappa = &state.kappa;
    let flags = &state.flag;
    let fitted = |j: usize| {
        matches!(flags[j], Interface::Interface | Interface::FreeSurface) && kappa[j].is_finite()
    };
    smoothed.clear();
    smoothed.resize(list.len(), 0.0);
    smoothed
        .par_iter_mut()
        .zip(list.par_iter())
        .enumerate()
        .with_min_len(8)
        .for_each(|(k, (out, &i))| {
            let i = i as usize;
            let pbc = periodic; // a local copy: the image test stays out of the pair loop
            if !fitted(i) {
                *out = kappa[i];
                return;
            }
            let rfit = params.fit_radius * h[i];
            // The stencil holds the members within a bound a little above r_fit²
            // ([`super::fit::stencil_bound`]); r < r_fit decides.
            let (mut s, mut w) = (kappa[i], 1.0);
            let xi = pos[i];
            for &j in stencils.get(k) {
                let j = j as usize;
                if !fitted(j) {
                    continue;
                }
                let r = pbc.image(pos[j] - xi).norm_squared().sqrt();
                if r < rfit {
                    let wj = weight(r / rfit);
                    s += wj * kappa[j];
                    w += wj;
                }
            }
            *out = s / w;
        });
    for (&k_new, &i) in smoothed.iter().zip(list) {
        let i = i as usize;
        let k_old = state.kappa[i];
        // A straight piece (κ = 0) in a curved neighbourhood keeps no force: its normal is
        // undefined.
        if k_old.is_finite() && k_old > 0.0 {
            state.accel[i] *= k_new / k_old;
            state.kappa[i] = k_new;
        }
    }
}

/// The members of the fit (interface and free-surface particles) and their stencils.
#[derive(Debug, Clone, Copy)]
pub struct Members<'a> {
    /// Ascending.
    pub list: &'a [u32],
    /// The stencil of each, in the order of `list` ([`super::fit::stencils`]).
    pub stencils: &'a ChunkedLists,
}

/// Conservative spreading of F_j = m_j a_j: F̃_i = Σ_{j ∈ N(i) ∪ {i}} F_j V_i w_ij / S_j,
/// S_j = Σ_{k ∈ N(j) ∪ {j}} V_k w_jk (needed, and computed, only where F_j ≠ 0), with V the
/// particles' `vol` (volumes, or masses for the mass-weighted split). Only the members carry
/// a force (`scratch.members`, ascending), and only they and their neighbours receive one.
pub fn spread(
    fluid: &Fluid,
    vol: &[f64],
    nb: &ChunkedLists,
    state: &mut SurfaceState,
    scratch: &mut Scratch,
) {
    let members = &scratch.members[..];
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
    // S_j of each forced member, in the order of `members`, then into its row.
    scratch.member_values.clear();
    scratch.member_values.resize(members.len(), 0.0);
    scratch
        .member_values
        .par_iter_mut()
        .zip(members.par_iter())
        .with_min_len(16)
        .for_each(|(s, &j)| {
            let j = j as usize;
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
    for (&s, &j) in scratch.member_values.iter().zip(members) {
        scratch.spread_norm[j as usize] = s;
    }
    // Only a forced particle and its neighbours receive force (the lists are symmetric);
    // every other particle's acceleration is zero.
    scratch.near.clear();
    scratch.near.resize(n, false);
    for &j in members {
        let j = j as usize;
        if force[j] != V2::zeros() {
            scratch.near[j] = true;
            for &k in nb.get(j) {
                scratch.near[k as usize] = true;
            }
        }
    }
    scratch.near_list.clear();
    scratch
        .near_list
        .extend((0..n as u32).filter(|&i| scratch.near[i as usize]));
    let norm = &scratch.spread_norm;
    scratch.near_accel.clear();
    scratch
        .near_accel
        .resize(scratch.near_list.len(), V2::zeros());
    scratch
        .near_accel
        .par_iter_mut()
        .zip(scratch.near_list.par_iter())
        .with_min_len(32)
        .for_each(|(a, &i)| {
            let i = i as usize;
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
    state.accel.fill(V2::zeros());
    for (&a, &i) in scratch.near_accel.iter().zip(&scratch.near_list) {
        state.accel[i as usize] = a;
    }
}
