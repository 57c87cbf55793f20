//! Reused neighbour lists (Verlet lists with a skin; Verlet 1967, Phys. Rev. 159:98; in SPH
//! e.g. Domínguez et al. 2011, Int. J. Numer. Meth. Fluids 67:2026), `numerics.neighbour_skin`.
//!
//! At a rebuild the fluid is sorted into cell order as at every evaluation without a skin,
//! the positions and smoothing lengths are kept as anchors, and candidate lists are built
//! from them: every fluid pair within (h_i + h_j) + s, every wall particle within 2h_i + s
//! of a fluid particle, where the skin distance s = `neighbour_skin` × 2 h_max. Until the
//! next rebuild each evaluation filters the candidates down to the pairs within the support
//! at the current positions and smoothing lengths; that is every such pair as long as
//! 2 max_i (|x_i − a_i| + max(0, h_i − h_a,i)) ≤ s (two particles approach by at most the sum
//! of their displacements, and the support grows by at most the sum of their growths), which
//! is checked before every evaluation. The filtered lists are the fresh search's lists in
//! the same ascending order, for the particle order of the last rebuild; the particle order
//! itself only changes at a rebuild, so results differ from a fresh search at every
//! evaluation by round-off (the summation order), not by pairs.
//!
//! A checkpoint stores the anchors, and a resumed run builds the candidates from them in the
//! stored order without sorting: the filtered lists, and so the run, are bitwise those of
//! the run that wrote it.

use super::Settings;
use crate::neighbours::{CellGrid, ChunkedLists};
use crate::particles::{Fluid, WallParticles, V2};
use rayon::prelude::*;

/// The candidate lists and their anchors.
#[derive(Debug, Clone, Default)]
pub struct Reuse {
    /// Fluid candidates of each fluid particle (j > i only when the fluid lists hold only
    /// the later neighbours), ascending.
    pub fluid: ChunkedLists,
    /// Wall candidates of each fluid particle.
    pub fluid_wall: ChunkedLists,
    /// Fluid candidates of each wall particle, ascending.
    pub wall_fluid: ChunkedLists,
    /// Positions at the last rebuild, m.
    pub anchor: Vec<V2>,
    /// Smoothing lengths at the last rebuild, m.
    pub anchor_h: Vec<f64>,
    /// The skin distance s of the last rebuild, m.
    pub skin: f64,
    /// Whether the anchors and candidates belong to the current particles.
    pub valid: bool,
    /// Rebuilds so far.
    pub rebuilds: u64,
    grid: CellGrid,
    keys: Vec<u32>,
    perm: Vec<u32>,
    wall_grid: CellGrid,
    wall_perm: Vec<u32>,
}

/// Whether the lists must be searched afresh before this evaluation: always without a skin;
/// with one, when the anchors are missing or some particle has used up half the skin.
pub fn needs_rebuild(s: &Settings, r: &Reuse, fluid: &Fluid) -> bool {
    if s.neighbour_skin == 0.0 || !r.valid || r.anchor.len() != fluid.len() {
        return true;
    }
    let per = s.periodic;
    let worst = fluid
        .pos
        .par_iter()
        .zip(fluid.h.par_iter())
        .zip(r.anchor.par_iter().zip(r.anchor_h.par_iter()))
        .with_min_len(4096)
        .map(|((x, h), (a, ha))| per.image(*x - *a).norm() + (h - ha).max(0.0))
        .reduce(|| 0.0, f64::max);
    2.0 * worst > r.skin
}

/// Keeps the current positions and smoothing lengths as the anchors of a rebuild.
pub fn anchor(s: &Settings, r: &mut Reuse, fluid: &Fluid) {
    r.anchor.clear();
    r.anchor.extend_from_slice(&fluid.pos);
    r.anchor_h.clear();
    r.anchor_h.extend_from_slice(&fluid.h);
    r.skin = skin_distance(s, &r.anchor_h);
    r.valid = true;
    r.rebuilds += 1;
}

/// Restores the anchors (from a checkpoint) for the current particle order.
pub fn restore(s: &Settings, r: &mut Reuse, pos: Vec<V2>, h: Vec<f64>) {
    r.skin = skin_distance(s, &h);
    r.valid = !pos.is_empty() && s.neighbour_skin > 0.0;
    r.anchor = pos;
    r.anchor_h = h;
}

/// s = `neighbour_skin` × 2 h_max of the anchors, m.
fn skin_distance(s: &Settings, h: &[f64]) -> f64 {
    s.neighbour_skin * 2.0 * h.iter().cloned().fold(0.0, f64::max)
}

/// Builds the candidate lists from the anchors, whatever the particles' order: each fluid
/// list ascending, so filtering it gives the order of a fresh search.
pub fn build_candidates(s: &Settings, r: &mut Reuse, walls: &WallParticles) {
    let Reuse {
        fluid,
        fluid_wall,
        wall_fluid,
        anchor: pos,
        anchor_h: h,
        skin,
        grid,
        keys,
        perm,
        wall_grid,
        wall_perm,
        ..
    } = r;
    let (pos, h, skin, per) = (&pos[..], &h[..], *skin, s.periodic);
    let hmax = h.iter().cloned().fold(0.0, f64::max);
    grid.reshape_periodic(s.grid_lo, s.grid_hi, 2.0 * hmax + skin, s.periodic_axes());
    grid.sort(pos, keys, perm);
    let (grid, perm) = (&*grid, &perm[..]);
    let later_only = s.later_only;
    fluid.set_periodic(per);
    fluid.build_ascending(pos.len(), |i, out| {
        let (xi, start) = (pos[i], out.len());
        grid.for_each_candidate_range(xi, |range| {
            for &j in &perm[range] {
                let j = j as usize;
                if j == i || (later_only && j < i) {
                    continue;
                }
                let lim = h[i] + h[j] + skin;
                if per.image(xi - pos[j]).norm_squared() <= lim * lim {
                    out.push(j as u32);
                }
            }
        });
        out[start..].sort_unstable();
    });
    fluid_wall.set_periodic(per);
    wall_fluid.set_periodic(per);
    if walls.is_empty() {
        fluid_wall.build(pos.len(), |_, _| {});
        wall_fluid.build(0, |_, _| {});
        return;
    }
    let wpos = &walls.pos;
    // Walls do not move: their grid order is sorted again only when the cells change.
    let cell = 2.0 * hmax + skin;
    if wall_grid.reshape_periodic(s.grid_lo, s.grid_hi, cell, s.periodic_axes())
        || wall_perm.len() != wpos.len()
    {
        wall_grid.sort(wpos, keys, wall_perm);
    }
    let (wall_grid, wperm) = (&*wall_grid, &wall_perm[..]);
    fluid_wall.build(pos.len(), |i, out| {
        let (xi, lim) = (pos[i], 2.0 * h[i] + skin);
        wall_grid.for_each_candidate_range(xi, |range| {
            for &w in &wperm[range] {
                if per.image(xi - wpos[w as usize]).norm_squared() <= lim * lim {
                    out.push(w);
                }
            }
        });
    });
    wall_fluid.build(wpos.len(), |w, out| {
        let (xw, start) = (wpos[w], out.len());
        grid.for_each_candidate_range(xw, |range| {
            for &j in &perm[range] {
                let lim = 2.0 * h[j as usize] + skin;
                if per.image(xw - pos[j as usize]).norm_squared() <= lim * lim {
                    out.push(j);
                }
            }
        });
        out[start..].sort_unstable();
    });
}
