//! The neighbour-search stage: the cell sort of the fluid, the fluid-fluid lists with
//! ∇W_ij/r_ij per pair (and, with the Eq. 5 viscosity, the fluid part of the strain rate in
//! the same pass), and the fluid-wall and wall-fluid lists.

use super::Settings;
use crate::kernel::Kernel;
use crate::neighbours::scatter::BlockScatter;
use crate::neighbours::{CellGrid, ChunkedLists};
use crate::particles::{Fluid, PermuteScratch, WallParticles};
use rayon::prelude::*;

/// The grids and lists of one evaluation, with their scratch.
#[derive(Debug, Clone, Default)]
pub struct Neighbours {
    /// The fluid's cell grid (cells of side 2 h_max).
    pub grid: CellGrid,
    /// Fluid-fluid lists (with ∇W_ij/r_ij per pair), whole or the later neighbours only
    /// ([`ChunkedLists::later_only`]).
    pub fluid: ChunkedLists,
    /// Wall particles within reach of each fluid particle.
    pub fluid_wall: ChunkedLists,
    /// Fluid particles within reach of each wall particle.
    pub wall_fluid: ChunkedLists,
    wall_grid: CellGrid,
    wall_sorted: Vec<u32>,
    keys: Vec<u32>,
    perm: Vec<u32>,
    /// The cell side the fluid grid was last built for (2 h_max), m.
    cell: f64,
    /// Candidate lists kept between evaluations (with `numerics.neighbour_skin` > 0).
    pub reuse: super::list_reuse::Reuse,
}

/// h_i = η (m_i/ρ_i)^(1/2) (Zhang et al. 2022, Section 4.1.3) with a variable smoothing
/// length; a fixed one is left as set up.
pub fn update_smoothing_length(s: &Settings, fluid: &mut Fluid) {
    if s.smoothing_length == crate::case::SmoothingLength::Fixed {
        return;
    }
    let eta = s.eta;
    let Fluid { h, mass, rho, .. } = fluid;
    h.par_iter_mut()
        .zip(mass.par_iter().zip(rho.par_iter()))
        .with_min_len(2048)
        .for_each(|(h, (m, r))| *h = eta * (m / r).sqrt());
}

/// Sorts the fluid into cell order (cells of side 2 h_max) and permutes its columns.
pub fn sort(s: &Settings, nb: &mut Neighbours, fluid: &mut Fluid, scratch: &mut PermuteScratch) {
    let hmax = fluid
        .h
        .par_iter()
        .cloned()
        .reduce(|| 0.0, f64::max)
        .max(1e-300);
    let cell = 2.0 * hmax;
    nb.cell = cell;
    nb.grid
        .reshape_periodic(s.grid_lo, s.grid_hi, cell, s.periodic_axes());
    nb.grid.sort(&fluid.pos, &mut nb.keys, &mut nb.perm);
    fluid.permute(&nb.perm, scratch);
}

/// ∇W factor of the pair (i, j) at h_ij = (h_i + h_j)/2, from the [`Scale`] of i when h_j =
/// h_i (the usual case: then h_ij = h_i exactly and nothing is divided).
///
/// [`Scale`]: crate::kernel::Scale
#[inline(always)]
fn pair_grad_factor<K: Kernel>(r: f64, si: &crate::kernel::Scale, hj: f64) -> f64 {
    if hj == si.h {
        K::grad_factor_at(r, si)
    } else {
        K::grad_factor(r, 0.5 * (si.h + hj))
    }
}

/// Fluid-fluid lists with ∇W_ij/r_ij stored per pair and, with the Eq. 5 viscosity, the
/// fluid part of the strain rate summed in the same pass into `strain_sums`, each pair once
/// ([`crate::neighbours::scatter`]: Σ_j V_j (v_j − v_i) ⊗ ∇W_ij for i and Σ V_i (v_j − v_i) ⊗ ∇W_ij for
/// j); the strain-rate stage adds the walls' part once the ghost velocities are known.
/// Without surface tension every pass over fluid pairs is symmetric and the lists hold only
/// the later neighbours j > i (half the candidates tested); with it the surface models need
/// whole lists, and the earlier neighbours are listed too (without adding to the strain
/// rate: their pairs add when the earlier particle is passed).
pub fn fluid_lists<K: Kernel>(
    s: &Settings,
    fluid: &Fluid,
    volume: &[f64],
    nb: &mut Neighbours,
    strain_sums: &mut BlockScatter,
) {
    let with_strain = s.with_strain_rate();
    let (h_uniform, later_only) = (s.h_uniform, s.later_only);
    let grid = &nb.grid;
    let per = s.periodic;
    nb.fluid.set_periodic(per);
    let Fluid { pos, vel, h, .. } = fluid;
    let n = pos.len();
    // With a skin the pairs come from the candidate lists (ascending), else from the grid.
    let cand = (s.neighbour_skin > 0.0).then_some(&nb.reuse.fluid);
    let last = |i: usize| match cand {
        Some(c) => c.get(i).last().map_or(i, |&j| (j as usize).max(i)),
        None => grid.last_candidate(pos[i]).max(i),
    };
    let (block, _) = strain_sums.plan(n, last);
    let chunks = nb.fluid.chunks_for(n, block, later_only);
    strain_sums.run_blocks(chunks, last, |i, csr, out| {
        // Columns of one length: after `pos[j]` the other checks of j are dropped.
        let (pos, vel, h, volume) = (&pos[..n], &vel[..n], &h[..n], &volume[..n]);
        let (xi, vi, hi, voli) = (pos[i], vel[i], h[i], volume[i]);
        let si = K::scale(hi);
        // With one h for all (the usual case) the support test needs no load of h_j.
        let uniform = h_uniform == Some(hi);
        let s2 = 4.0 * hi * hi;
        // Where the list passes i: the earlier neighbours are all pushed before the later.
        let (start, mut split) = (csr.idx.len(), 0);
        // Σ_j V_j (v_j − v_i) ⊗ ∇W_ij as [xx, xy, yx, yy]; Eq. 5 is formed from it later.
        let (mut axx, mut axy, mut ayx, mut ayy) = (0.0, 0.0, 0.0, 0.0);
        // `$periodic` is a literal, so the loop without periodic sides has no image step.
        macro_rules! scan {
            ($range:expr, $later:literal, $periodic:literal) => {
                for j in $range {
                    let rij = if $periodic {
                        per.image(xi - pos[j])
                    } else {
                        xi - pos[j]
                    };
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
                        let vj = volume[j];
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
        if let Some(c) = cand {
            let (early, late) = c.split_at_self(i);
            let (early, late) = (
                early.iter().map(|&j| j as usize),
                late.iter().map(|&j| j as usize),
            );
            if per.any() {
                if !later_only {
                    scan!(early, false, true);
                    split = csr.idx.len() - start;
                }
                scan!(late, true, true);
            } else {
                if !later_only {
                    scan!(early, false, false);
                    split = csr.idx.len() - start;
                }
                scan!(late, true, false);
            }
        } else if per.any() {
            // Up to nine ranges in increasing order, wrapped round the periodic axes.
            let (ranges, k) = grid.periodic_ranges(xi);
            for &(a, b) in &ranges[..k] {
                if !later_only && a < i {
                    scan!(a..b.min(i), false, true);
                    split = csr.idx.len() - start;
                }
                scan!(a.max(i + 1)..b, true, true);
            }
        } else {
            let [below, own, above] = grid.candidate_ranges(xi);
            if !later_only {
                scan!(below.0..below.1, false, false);
                scan!(own.0..i, false, false);
                split = csr.idx.len() - start;
            }
            scan!(i + 1..own.1, true, false);
            scan!(above.0..above.1, true, false);
        }
        csr.split.push(split as u32);
        csr.end_particle();
        [axx, axy, ayx, ayy]
    });
}

/// The fluid-wall and wall-fluid lists (|x_i − x_w| ≤ 2 h_i, with the fluid particle's h).
pub fn wall_lists(s: &Settings, fluid: &Fluid, walls: &WallParticles, nb: &mut Neighbours) {
    let per = s.periodic;
    nb.fluid_wall.set_periodic(per);
    nb.wall_fluid.set_periodic(per);
    if walls.is_empty() {
        nb.fluid_wall.build(fluid.len(), |_, _| {});
        return;
    }
    if s.neighbour_skin > 0.0 {
        filter_wall_lists(s, fluid, walls, nb);
        return;
    }
    let axes = s.periodic_axes();
    if nb
        .wall_grid
        .reshape_periodic(s.grid_lo, s.grid_hi, nb.cell, axes)
        || nb.wall_sorted.is_empty()
    {
        nb.wall_grid
            .sort(&walls.pos, &mut nb.keys, &mut nb.wall_sorted);
    }
    let (grid, wall_grid) = (&nb.grid, &nb.wall_grid);
    let (fpos, fh) = (&fluid.pos, &fluid.h);
    let (wpos, wsorted) = (&walls.pos, &nb.wall_sorted);
    nb.fluid_wall.build(fpos.len(), |i, out| {
        let (xi, s) = (fpos[i], 2.0 * fh[i]);
        wall_grid.for_each_candidate_range(xi, |range| {
            for k in range {
                let w = wsorted[k] as usize;
                if per.image(xi - wpos[w]).norm_squared() <= s * s {
                    out.push(w as u32);
                }
            }
        });
    });
    nb.wall_fluid.build(wpos.len(), |w, out| {
        let xw = wpos[w];
        grid.for_each_candidate_range(xw, |range| {
            for j in range {
                let s = 2.0 * fh[j];
                if per.image(xw - fpos[j]).norm_squared() <= s * s {
                    out.push(j as u32);
                }
            }
        });
    });
}

/// The wall lists filtered from the candidates of the last rebuild ([`super::list_reuse`]),
/// with the fresh search's test.
fn filter_wall_lists(s: &Settings, fluid: &Fluid, walls: &WallParticles, nb: &mut Neighbours) {
    let per = s.periodic;
    let (fpos, fh, wpos) = (&fluid.pos, &fluid.h, &walls.pos);
    let r = &nb.reuse;
    nb.fluid_wall.build(fpos.len(), |i, out| {
        let (xi, s) = (fpos[i], 2.0 * fh[i]);
        for &w in r.fluid_wall.get(i) {
            if per.image(xi - wpos[w as usize]).norm_squared() <= s * s {
                out.push(w);
            }
        }
    });
    nb.wall_fluid.build(wpos.len(), |w, out| {
        let xw = wpos[w];
        for &j in r.wall_fluid.get(w) {
            let s = 2.0 * fh[j as usize];
            if per.image(xw - fpos[j as usize]).norm_squared() <= s * s {
                out.push(j);
            }
        }
    });
}
