//! Cell-linked-list neighbour search.
//!
//! A dense grid of square cells, each at least as wide as the largest support 2·h_max, is
//! rebuilt every step by a stable counting sort. Fluid particles are then stored in cell
//! order (row-major), so the 3x3 block of cells around a particle is three contiguous ranges
//! of indices, one per row, and the neighbours after a particle in that order are the rest
//! of its own row's range and the row above. Neighbour lists are built in parallel over
//! chunks of consecutive particles ([`ChunkedLists`]), of [`CHUNK`] particles or, for the
//! fluid lists, of the blocks of the symmetric search ([`crate::neighbours::scatter`]): the chunking
//! does not depend on the number of threads, so lists, and everything computed from them,
//! are identical for any thread count.
//!
//! A pair (i, j) are neighbours when |x_i − x_j| ≤ 2 h_ij with h_ij = (h_i + h_j)/2; the
//! inclusive bound matters for the `zhang2022` kernel, whose support includes q = 2.
//! [`brute_force`] is the test oracle and the bench baseline.

pub mod grid;
pub mod lists;
pub mod periodic;
pub mod scatter;

pub use grid::CellGrid;
pub use lists::{ChunkedLists, Csr};

use crate::particles::{Fluid, WallParticles, V2};
use periodic::Periodic;
use rayon::prelude::*;

/// Particles per chunk of a neighbour list.
pub const CHUNK: usize = 256;

/// What a stage that looks at each fluid particle's neighbourhood reads (the surface model
/// `zhang2022` and particle shifting): the fluid, its volumes, the whole fluid lists with
/// ∇W_ij/r_ij per pair, the wall particles within reach, and the position divergence of a
/// full lattice (their free-surface criterion).
#[derive(Clone, Copy)]
pub struct Neighbourhood<'a> {
    /// The fluid, in its current order.
    pub fluid: &'a Fluid,
    /// Each particle's volume m/ρ, m².
    pub volume: &'a [f64],
    /// Whole fluid lists with ∇W_ij/r_ij stored per pair.
    pub fluid_lists: &'a ChunkedLists,
    /// Wall particles within reach of each fluid particle.
    pub fluid_wall: &'a ChunkedLists,
    /// The walls.
    pub walls: &'a WallParticles,
    /// Position divergence −Σ_j V_j r_ij·∇_iW_ij of a full lattice at this kernel and η.
    pub full_lattice_divergence: f64,
}

///
/// `pos` and `h` must be in the order the grid was sorted to (i.e. already permuted).
pub fn grid_neighbours(grid: &CellGrid, pos: &[V2], h: &[f64], lists: &mut ChunkedLists) {
    grid_neighbours_periodic(grid, Periodic::none(), pos, h, lists);
}

/// As [`grid_neighbours`] on a grid with periodic axes (built by
/// [`CellGrid::reshape_periodic`] with the same axes), pairs taken by their minimum image.
pub fn grid_neighbours_periodic(
    grid: &CellGrid,
    periodic: Periodic,
    pos: &[V2],
    h: &[f64],
    lists: &mut ChunkedLists,
) {
    lists.set_periodic(periodic);
    lists.build(pos.len(), |i, out| {
        let (xi, hi) = (pos[i], h[i]);
        grid.for_each_candidate_range(xi, |range| {
            for j in range {
                if j == i {
                    continue;
                }
                let s = hi + h[j]; // 2 h_ij
                if periodic.image(xi - pos[j]).norm_squared() <= s * s {
                    out.push(j as u32);
                }
            }
        });
    });
}

/// Brute-force neighbour lists, O(N²): the oracle for tests and the baseline for benches.
pub fn brute_force(pos: &[V2], h: &[f64]) -> Vec<Vec<u32>> {
    brute_force_periodic(Periodic::none(), pos, h)
}

/// As [`brute_force`], pairs taken by their minimum image under `periodic`.
pub fn brute_force_periodic(periodic: Periodic, pos: &[V2], h: &[f64]) -> Vec<Vec<u32>> {
    (0..pos.len())
        .into_par_iter()
        .map(|i| {
            (0..pos.len())
                .filter(|&j| {
                    let s = h[i] + h[j];
                    j != i && periodic.image(pos[i] - pos[j]).norm_squared() <= s * s
                })
                .map(|j| j as u32)
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn check(points: &[(f64, f64, f64)], lo: V2, hi: V2) -> Result<(), TestCaseError> {
        let pos0: Vec<V2> = points.iter().map(|&(x, y, _)| V2::new(x, y)).collect();
        let h0: Vec<f64> = points.iter().map(|&(_, _, h)| h).collect();
        let hmax = h0.iter().cloned().fold(0.0, f64::max);
        let mut grid = CellGrid::new(lo, hi, 2.0 * hmax);
        let (mut keys, mut perm) = (Vec::new(), Vec::new());
        grid.sort(&pos0, &mut keys, &mut perm);
        let pos: Vec<V2> = perm.iter().map(|&k| pos0[k as usize]).collect();
        let h: Vec<f64> = perm.iter().map(|&k| h0[k as usize]).collect();
        let mut lists = ChunkedLists::default();
        grid_neighbours(&grid, &pos, &h, &mut lists);
        let oracle = brute_force(&pos0, &h0);
        for (k, &orig) in perm.iter().enumerate() {
            let mut got: Vec<u32> = lists.get(k).iter().map(|&j| perm[j as usize]).collect();
            got.sort_unstable();
            prop_assert_eq!(&got, &oracle[orig as usize], "particle {}", orig);
        }
        Ok(())
    }

    /// Points in the box [0, 1] x [0, 2] with the given periodic axes: grid lists (in
    /// increasing order) equal the brute-force minimum-image lists.
    fn check_periodic(points: &[(f64, f64, f64)], axes: [bool; 2]) -> Result<(), TestCaseError> {
        let (lo, hi) = (V2::new(0.0, 0.0), V2::new(1.0, 2.0));
        let per = Periodic::new([0.0, 0.0], [1.0, 2.0], axes);
        let pos0: Vec<V2> = points.iter().map(|&(x, y, _)| V2::new(x, y)).collect();
        let h0: Vec<f64> = points.iter().map(|&(_, _, h)| h).collect();
        let hmax = h0.iter().cloned().fold(0.0, f64::max);
        let mut grid = CellGrid::default();
        grid.reshape_periodic(lo, hi, 2.0 * hmax, axes);
        let (mut keys, mut perm) = (Vec::new(), Vec::new());
        grid.sort(&pos0, &mut keys, &mut perm);
        let pos: Vec<V2> = perm.iter().map(|&k| pos0[k as usize]).collect();
        let h: Vec<f64> = perm.iter().map(|&k| h0[k as usize]).collect();
        let mut lists = ChunkedLists::default();
        grid_neighbours_periodic(&grid, per, &pos, &h, &mut lists);
        let oracle = brute_force_periodic(per, &pos0, &h0);
        for (k, &orig) in perm.iter().enumerate() {
            let sorted = lists.get(k);
            prop_assert!(
                sorted.windows(2).all(|w| w[0] < w[1]),
                "list of {} not increasing",
                orig
            );
            prop_assert!(grid.last_candidate(pos[k]) >= sorted.last().map_or(0, |&j| j as usize));
            let mut got: Vec<u32> = sorted.iter().map(|&j| perm[j as usize]).collect();
            got.sort_unstable();
            prop_assert_eq!(&got, &oracle[orig as usize], "particle {}", orig);
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn periodic_grid_equals_brute_force_minimum_image(
            pts in prop::collection::vec((0.0f64..1.0, 0.0f64..2.0, 0.01f64..0.12), 1..300),
            ax in 0usize..3,
        ) {
            let axes = [[true, false], [false, true], [true, true]][ax];
            check_periodic(&pts, axes)?;
        }

        #[test]
        fn grid_equals_brute_force_random(
            pts in prop::collection::vec((0.0f64..1.0, 0.0f64..2.0, 0.01f64..0.08), 1..400)
        ) {
            check(&pts, V2::new(0.0, 0.0), V2::new(1.0, 2.0))?;
        }

        #[test]
        fn grid_equals_brute_force_on_cell_and_domain_edges(
            idx in prop::collection::vec((0u32..=20, 0u32..=20, 1u32..4), 1..300)
        ) {
            // Points exactly on multiples of the cell size (0.1), including the box edges
            // x = 0, x = 2 and y = 0, y = 2, and pairs exactly at distance 2 h_ij.
            let pts: Vec<_> = idx.iter().map(|&(i, j, k)| {
                (i as f64 * 0.1, j as f64 * 0.1, 0.025 * k as f64)
            }).collect();
            check(&pts, V2::new(0.0, 0.0), V2::new(2.0, 2.0))?;
        }
    }

    #[test]
    fn clustered_and_outside_points() {
        // A tight cluster plus points outside the grid box (clamped to border cells).
        let mut pts = vec![];
        for k in 0..200 {
            let t = k as f64 * 0.37;
            pts.push((0.5 + 0.01 * t.sin(), 0.5 + 0.01 * t.cos(), 0.02));
        }
        pts.push((-0.01, 0.5, 0.02));
        pts.push((1.005, 1.005, 0.02));
        pts.push((1.0, 1.0, 0.02));
        check(&pts, V2::new(0.0, 0.0), V2::new(1.0, 1.0)).unwrap();
    }
}
