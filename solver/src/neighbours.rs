//! Cell-linked-list neighbour search.
//!
//! A dense grid of square cells, each at least as wide as the largest support 2·h_max, is
//! rebuilt every step by a stable counting sort. Fluid particles are then stored in cell
//! order (row-major), so the 3x3 block of cells around a particle is three contiguous ranges
//! of indices, one per row. Neighbour lists are built in parallel over fixed-size chunks of
//! particles ([`ChunkedLists`]): the chunking does not depend on the number of threads, so
//! lists, and everything computed from them, are identical for any thread count.
//!
//! A pair (i, j) are neighbours when |x_i − x_j| ≤ 2 h_ij with h_ij = (h_i + h_j)/2; the
//! inclusive bound matters for the `zhang2022` kernel, whose support includes q = 2.
//! [`brute_force`] is the test oracle and the bench baseline.

use crate::particles::V2;
use rayon::prelude::*;
use std::ops::Range;

/// Particles per chunk of a neighbour list.
pub const CHUNK: usize = 256;

/// A uniform grid of square cells over a fixed box, with the cell ranges of one sorted set.
#[derive(Debug, Clone, Default)]
pub struct CellGrid {
    lo: V2,
    cell: f64,
    inv_cell: f64,
    nx: usize,
    ny: usize,
    /// `start[c]..start[c+1]` are the sorted indices of the particles in cell c.
    start: Vec<u32>,
    counts: Vec<u32>,
}

impl CellGrid {
    /// A grid over [lo, hi] with cells of side at least `cell`.
    pub fn new(lo: V2, hi: V2, cell: f64) -> Self {
        let mut g = CellGrid::default();
        g.reshape(lo, hi, cell);
        g
    }

    /// Changes the geometry; returns whether anything changed.
    pub fn reshape(&mut self, lo: V2, hi: V2, cell: f64) -> bool {
        assert!(
            cell > 0.0 && cell.is_finite(),
            "cell size must be positive, got {cell}"
        );
        let nx = (((hi.x - lo.x) / cell).floor() as usize).max(1);
        let ny = (((hi.y - lo.y) / cell).floor() as usize).max(1);
        // Cells widened so that nx cells cover the box exactly: never narrower than `cell`.
        let cell_x = (hi.x - lo.x) / nx as f64;
        let cell_y = (hi.y - lo.y) / ny as f64;
        let c = cell_x.max(cell_y).max(cell);
        let nx = (((hi.x - lo.x) / c).ceil() as usize).max(1);
        let ny = (((hi.y - lo.y) / c).ceil() as usize).max(1);
        let changed = self.nx != nx || self.ny != ny || self.cell != c || self.lo != lo;
        self.lo = lo;
        self.cell = c;
        self.inv_cell = 1.0 / c;
        self.nx = nx;
        self.ny = ny;
        changed
    }

    /// Cell side, m.
    pub fn cell_size(&self) -> f64 {
        self.cell
    }

    /// Number of cells (nx, ny).
    pub fn dims(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// Cell coordinates of a point; points outside the box are clamped to the border cells.
    #[inline(always)]
    pub fn coords(&self, p: V2) -> (usize, usize) {
        let fx = ((p.x - self.lo.x) * self.inv_cell).floor();
        let fy = ((p.y - self.lo.y) * self.inv_cell).floor();
        let cx = if fx.is_nan() {
            0.0
        } else {
            fx.clamp(0.0, (self.nx - 1) as f64)
        } as usize;
        let cy = if fy.is_nan() {
            0.0
        } else {
            fy.clamp(0.0, (self.ny - 1) as f64)
        } as usize;
        (cx, cy)
    }

    /// Stable counting sort of `pos` by cell: on return `perm[k]` is the original index of
    /// the particle that goes to sorted position k, and the cell ranges refer to sorted
    /// positions. `keys` is scratch.
    pub fn sort(&mut self, pos: &[V2], keys: &mut Vec<u32>, perm: &mut Vec<u32>) {
        let ncell = self.nx * self.ny;
        keys.clear();
        keys.resize(pos.len(), 0);
        keys.par_iter_mut()
            .zip(pos.par_iter())
            .with_min_len(4096)
            .for_each(|(k, p)| {
                let (cx, cy) = self.coords(*p);
                *k = (cy * self.nx + cx) as u32;
            });
        self.counts.clear();
        self.counts.resize(ncell, 0);
        for &k in keys.iter() {
            self.counts[k as usize] += 1;
        }
        self.start.clear();
        self.start.resize(ncell + 1, 0);
        let mut acc = 0u32;
        for c in 0..ncell {
            self.start[c] = acc;
            acc += self.counts[c];
        }
        self.start[ncell] = acc;
        // Reuse counts as the running insertion point.
        self.counts.copy_from_slice(&self.start[..ncell]);
        perm.clear();
        perm.resize(pos.len(), 0);
        for (i, &k) in keys.iter().enumerate() {
            let slot = &mut self.counts[k as usize];
            perm[*slot as usize] = i as u32;
            *slot += 1;
        }
    }

    /// The ranges of sorted indices in the 3x3 cells around `p`, one per row of cells, as
    /// `(start, end)` pairs (rows outside the grid and empty rows give empty ranges). Loops
    /// over these keep their sums in registers (a closure's captured sums live in memory);
    /// [`CellGrid::for_each_candidate_range`] is the closure form.
    #[inline(always)]
    pub fn candidate_ranges(&self, p: V2) -> [(usize, usize); 3] {
        let (cx, cy) = self.coords(p);
        let x0 = cx.saturating_sub(1);
        let x1 = (cx + 1).min(self.nx - 1);
        let y0 = cy.saturating_sub(1);
        let y1 = (cy + 1).min(self.ny - 1);
        let mut out = [(0, 0); 3];
        for (k, row) in (y0..=y1).enumerate() {
            out[k] = (
                self.start[row * self.nx + x0] as usize,
                self.start[row * self.nx + x1 + 1] as usize,
            );
        }
        out
    }

    /// Calls `f` with the ranges of sorted indices in the 3x3 cells around `p` (one range
    /// per row of cells, in increasing order).
    #[inline(always)]
    pub fn for_each_candidate_range(&self, p: V2, mut f: impl FnMut(Range<usize>)) {
        for (a, b) in self.candidate_ranges(p) {
            if a < b {
                f(a..b);
            }
        }
    }
}

/// One chunk's neighbour lists in compressed-row form, with an optional value per pair.
#[derive(Debug, Clone, Default)]
pub struct Csr {
    offsets: Vec<u32>,
    idx: Vec<u32>,
    val: Vec<f64>,
}

impl Csr {
    /// Empties the chunk, keeping its buffers.
    fn clear(&mut self) {
        self.offsets.clear();
        self.idx.clear();
        self.val.clear();
        self.offsets.push(0);
    }
}

/// Neighbour lists for `n` particles, stored in fixed chunks of [`CHUNK`] particles.
#[derive(Debug, Clone, Default)]
pub struct ChunkedLists {
    n: usize,
    chunks: Vec<Csr>,
}

impl ChunkedLists {
    /// Rebuilds the lists: `fill(i, out)` appends the neighbours of particle i to `out`.
    /// Buffers are reused, so after the first steps no allocation happens.
    pub fn build(&mut self, n: usize, fill: impl Fn(usize, &mut Vec<u32>) + Sync) {
        self.chunks_for(n)
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, csr)| {
                csr.clear();
                for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    fill(i, &mut csr.idx);
                    csr.offsets.push(csr.idx.len() as u32);
                }
            });
    }

    /// Rebuilds the lists with one value per pair and one output per particle:
    /// `fill(i, out_i, idx, val)` appends the neighbours of particle i to `idx` and as many
    /// values to `val`, and may write `out_i` (`out` has one entry per particle). Chunked like
    /// [`ChunkedLists::build`], so the result does not depend on the number of threads.
    pub fn build_with<T: Send>(
        &mut self,
        n: usize,
        out: &mut [T],
        fill: impl Fn(usize, &mut T, &mut Vec<u32>, &mut Vec<f64>) + Sync,
    ) {
        assert_eq!(out.len(), n, "one output per particle");
        self.chunks_for(n)
            .par_iter_mut()
            .zip(out.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(c, (csr, out))| {
                csr.clear();
                for (l, o) in out.iter_mut().enumerate() {
                    fill(c * CHUNK + l, o, &mut csr.idx, &mut csr.val);
                    debug_assert_eq!(csr.idx.len(), csr.val.len(), "one value per pair");
                    csr.offsets.push(csr.idx.len() as u32);
                }
            });
    }

    /// The chunks for `n` particles (kept from earlier builds, so no allocation after the
    /// first steps).
    fn chunks_for(&mut self, n: usize) -> &mut [Csr] {
        self.n = n;
        let nchunks = n.div_ceil(CHUNK);
        if self.chunks.len() < nchunks {
            self.chunks.resize_with(nchunks, Csr::default);
        }
        &mut self.chunks[..nchunks]
    }

    /// Neighbours of particle i.
    #[inline(always)]
    pub fn get(&self, i: usize) -> &[u32] {
        let csr = &self.chunks[i / CHUNK];
        let l = i % CHUNK;
        &csr.idx[csr.offsets[l] as usize..csr.offsets[l + 1] as usize]
    }

    /// Neighbours of particle i and their values (lists built by
    /// [`ChunkedLists::build_with`]; empty values otherwise).
    #[inline(always)]
    pub fn get_with(&self, i: usize) -> (&[u32], &[f64]) {
        let csr = &self.chunks[i / CHUNK];
        let l = i % CHUNK;
        let r = csr.offsets[l] as usize..csr.offsets[l + 1] as usize;
        (&csr.idx[r.clone()], csr.val.get(r).unwrap_or(&[]))
    }

    /// Number of particles the lists were built for.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the lists are empty.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Total number of (directed) pairs.
    pub fn pairs(&self) -> usize {
        self.chunks[..self.n.div_ceil(CHUNK)]
            .iter()
            .map(|c| c.idx.len())
            .sum()
    }
}

/// The neighbours of every particle among a cell-sorted set, by the grid.
///
/// `pos` and `h` must be in the order the grid was sorted to (i.e. already permuted).
pub fn grid_neighbours(grid: &CellGrid, pos: &[V2], h: &[f64], lists: &mut ChunkedLists) {
    lists.build(pos.len(), |i, out| {
        let (xi, hi) = (pos[i], h[i]);
        grid.for_each_candidate_range(xi, |range| {
            for j in range {
                if j == i {
                    continue;
                }
                let s = hi + h[j]; // 2 h_ij
                if (xi - pos[j]).norm_squared() <= s * s {
                    out.push(j as u32);
                }
            }
        });
    });
}

/// Brute-force neighbour lists, O(N²): the oracle for tests and the baseline for benches.
pub fn brute_force(pos: &[V2], h: &[f64]) -> Vec<Vec<u32>> {
    (0..pos.len())
        .into_par_iter()
        .map(|i| {
            (0..pos.len())
                .filter(|&j| {
                    let s = h[i] + h[j];
                    j != i && (pos[i] - pos[j]).norm_squared() <= s * s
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

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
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
