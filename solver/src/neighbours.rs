//! Cell-linked-list neighbour search.
//!
//! A dense grid of square cells, each at least as wide as the largest support 2·h_max, is
//! rebuilt every step by a stable counting sort. Fluid particles are then stored in cell
//! order (row-major), so the 3x3 block of cells around a particle is three contiguous ranges
//! of indices, one per row, and the neighbours after a particle in that order are the rest
//! of its own row's range and the row above. Neighbour lists are built in parallel over
//! chunks of consecutive particles ([`ChunkedLists`]), of [`CHUNK`] particles or, for the
//! fluid lists, of the blocks of the symmetric search ([`crate::scatter`]): the chunking
//! does not depend on the number of threads, so lists, and everything computed from them,
//! are identical for any thread count.
//!
//! A pair (i, j) are neighbours when |x_i − x_j| ≤ 2 h_ij with h_ij = (h_i + h_j)/2; the
//! inclusive bound matters for the `zhang2022` kernel, whose support includes q = 2.
//! [`brute_force`] is the test oracle and the bench baseline.

use crate::particles::{Fluid, WallParticles, V2};
use crate::periodic::Periodic;
use rayon::prelude::*;
use std::ops::Range;

/// Particles per chunk of a neighbour list.
pub const CHUNK: usize = 256;

/// A uniform grid of square cells over a fixed box, with the cell ranges of one sorted set.
#[derive(Debug, Clone, Default)]
pub struct CellGrid {
    lo: V2,
    cell: f64,
    /// 1/(cell width) along x and y: equal, but along a periodic axis, whose cells tile
    /// its length exactly.
    inv_cell: [f64; 2],
    nx: usize,
    ny: usize,
    /// Whether x and y wrap round (see [`crate::periodic`]).
    periodic: [bool; 2],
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
        self.reshape_periodic(lo, hi, cell, [false, false])
    }

    /// As [`CellGrid::reshape`], with the axes that wrap round: along a periodic axis the
    /// box must be the periodic length itself, and its cells (at least `cell` wide) tile it
    /// exactly, so that the cells beyond either end are those at the other.
    pub fn reshape_periodic(&mut self, lo: V2, hi: V2, cell: f64, periodic: [bool; 2]) -> bool {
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
        let mut n = [nx, ny];
        let mut inv = [1.0 / c; 2];
        for k in 0..2 {
            if periodic[k] {
                let len = if k == 0 { hi.x - lo.x } else { hi.y - lo.y };
                n[k] = ((len / cell).floor() as usize).max(1);
                inv[k] = n[k] as f64 / len;
            }
        }
        let [nx, ny] = n;
        let changed = self.nx != nx
            || self.ny != ny
            || self.cell != c
            || self.lo != lo
            || self.periodic != periodic
            || self.inv_cell != inv;
        self.lo = lo;
        self.cell = c;
        self.inv_cell = inv;
        self.nx = nx;
        self.ny = ny;
        self.periodic = periodic;
        changed
    }

    /// Whether some axis wraps round.
    #[inline(always)]
    pub fn is_periodic(&self) -> bool {
        self.periodic[0] || self.periodic[1]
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
        let fx = ((p.x - self.lo.x) * self.inv_cell[0]).floor();
        let fy = ((p.y - self.lo.y) * self.inv_cell[1]).floor();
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
    /// `(start, end)` pairs: the row below, the row of `p`, the row above, in increasing
    /// index order (rows outside the grid give the empty range (0, 0)). Loops over these keep
    /// their sums in registers (a closure's captured sums live in memory);
    /// [`CellGrid::for_each_candidate_range`] is the closure form. The particles after a
    /// particle i in cell order that can be its neighbours are `i + 1..` the end of its own
    /// row's range and the whole row above.
    #[inline(always)]
    pub fn candidate_ranges(&self, p: V2) -> [(usize, usize); 3] {
        let (cx, cy) = self.coords(p);
        let x0 = cx.saturating_sub(1);
        let x1 = (cx + 1).min(self.nx - 1);
        let row = |r: usize| {
            (
                self.start[r * self.nx + x0] as usize,
                self.start[r * self.nx + x1 + 1] as usize,
            )
        };
        [
            if cy > 0 { row(cy - 1) } else { (0, 0) },
            row(cy),
            if cy + 1 < self.ny {
                row(cy + 1)
            } else {
                (0, 0)
            },
        ]
    }

    /// The largest sorted index that can be a neighbour of a particle at `p` (the end of the
    /// 3x3 block, less one), or 0 for an empty block.
    #[inline(always)]
    pub fn last_candidate(&self, p: V2) -> usize {
        if self.is_periodic() {
            let (r, k) = self.periodic_ranges(p);
            return r[..k]
                .iter()
                .map(|r| r.1)
                .max()
                .unwrap_or(0)
                .saturating_sub(1);
        }
        let [_, own, above] = self.candidate_ranges(p);
        above.1.max(own.1).saturating_sub(1)
    }

    /// The ranges of sorted indices in the 3x3 cells around `p` on a grid with periodic
    /// axes, the cells beyond an end of a periodic axis taken from its other end: at most
    /// nine ranges, disjoint, in increasing order (cells that are contiguous in the sort
    /// merged), and how many there are. A cell is listed once even when the axis has fewer
    /// than three cells.
    pub fn periodic_ranges(&self, p: V2) -> ([(usize, usize); 9], usize) {
        let (cx, cy) = self.coords(p);
        let cols = around(cx, self.nx, self.periodic[0]);
        let rows = around(cy, self.ny, self.periodic[1]);
        let mut out = [(0usize, 0usize); 9];
        let mut k = 0;
        for &r in rows.0[..rows.1].iter() {
            for &c in cols.0[..cols.1].iter() {
                let cell = r * self.nx + c;
                let (a, b) = (self.start[cell] as usize, self.start[cell + 1] as usize);
                if a < b {
                    out[k] = (a, b);
                    k += 1;
                }
            }
        }
        out[..k].sort_unstable();
        // Merge ranges that touch (neighbouring cells of one row).
        let mut m = 0;
        for l in 0..k {
            if m > 0 && out[m - 1].1 == out[l].0 {
                out[m - 1].1 = out[l].1;
            } else {
                out[m] = out[l];
                m += 1;
            }
        }
        (out, m)
    }

    /// Calls `f` with the ranges of sorted indices in the 3x3 cells around `p` (one range
    /// per row of cells, in increasing order).
    #[inline(always)]
    pub fn for_each_candidate_range(&self, p: V2, mut f: impl FnMut(Range<usize>)) {
        if self.is_periodic() {
            let (r, k) = self.periodic_ranges(p);
            for &(a, b) in &r[..k] {
                f(a..b);
            }
            return;
        }
        for (a, b) in self.candidate_ranges(p) {
            if a < b {
                f(a..b);
            }
        }
    }
}

/// The cells c − 1, c, c + 1 of an axis of n cells, wrapped round when `periodic`, else
/// cut at the ends; each once, in increasing order, and how many.
fn around(c: usize, n: usize, periodic: bool) -> ([usize; 3], usize) {
    let mut out = [0usize; 3];
    let mut k = 0;
    let mut push = |x: usize| {
        if !out[..k].contains(&x) {
            out[k] = x;
            k += 1;
        }
    };
    if periodic {
        push((c + n - 1) % n);
        push(c);
        push((c + 1) % n);
    } else {
        if c > 0 {
            push(c - 1);
        }
        push(c);
        if c + 1 < n {
            push(c + 1);
        }
    }
    out[..k].sort_unstable();
    (out, k)
}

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

/// One chunk's neighbour lists in compressed-row form, with an optional value per pair.
#[derive(Debug, Clone, Default)]
pub struct Csr {
    /// `idx[offsets[l]..offsets[l + 1]]` are the neighbours of the chunk's l-th particle.
    pub(crate) offsets: Vec<u32>,
    pub(crate) idx: Vec<u32>,
    /// One value per pair, or none.
    pub(crate) val: Vec<f64>,
    /// Per particle, how many of its neighbours come before it (j < i), where the builder
    /// noted it; empty otherwise.
    pub(crate) split: Vec<u32>,
}

impl Csr {
    /// Empties the chunk, keeping its buffers.
    fn clear(&mut self) {
        self.offsets.clear();
        self.idx.clear();
        self.val.clear();
        self.split.clear();
        self.offsets.push(0);
    }

    /// Ends the current particle's list.
    #[inline(always)]
    pub(crate) fn end_particle(&mut self) {
        self.offsets.push(self.idx.len() as u32);
    }
}

/// Neighbour lists for `n` particles, stored in chunks of consecutive particles (of
/// [`CHUNK`] particles, or of the blocks of a symmetric pass, see [`crate::scatter`]).
///
/// A list holds either every neighbour j of i or, when [`ChunkedLists::later_only`], only
/// those with j > i (the fluid lists of a case without surface tension, whose passes are all
/// symmetric). Either way a list is in increasing order of j.
#[derive(Debug, Clone)]
pub struct ChunkedLists {
    n: usize,
    chunk: usize,
    later_only: bool,
    chunks: Vec<Csr>,
    /// The periodic axes the lists were built with: a pair's separation is
    /// `periodic.image(x_i − x_j)`.
    periodic: Periodic,
}

impl Default for ChunkedLists {
    fn default() -> Self {
        ChunkedLists {
            n: 0,
            chunk: CHUNK,
            later_only: false,
            chunks: Vec::new(),
            periodic: Periodic::none(),
        }
    }
}

impl ChunkedLists {
    /// Rebuilds the lists: `fill(i, out)` appends the neighbours of particle i to `out`.
    /// Buffers are reused, so after the first steps no allocation happens.
    pub fn build(&mut self, n: usize, fill: impl Fn(usize, &mut Vec<u32>) + Sync) {
        self.build_noting(n, false, fill);
    }

    /// [`ChunkedLists::build`] for lists of particles of one set, each filled in ascending
    /// order, noting where each list passes its own particle ([`ChunkedLists::later_with`]).
    pub fn build_ascending(&mut self, n: usize, fill: impl Fn(usize, &mut Vec<u32>) + Sync) {
        self.build_noting(n, true, fill);
    }

    fn build_noting(&mut self, n: usize, split: bool, fill: impl Fn(usize, &mut Vec<u32>) + Sync) {
        self.chunks_for(n, CHUNK, false)
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, csr)| {
                for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let start = csr.idx.len();
                    fill(i, &mut csr.idx);
                    if split {
                        let k = csr.idx[start..].partition_point(|&j| (j as usize) < i);
                        csr.split.push(k as u32);
                    }
                    csr.end_particle();
                }
            });
    }

    /// The chunks for `n` particles in chunks of `chunk`, emptied (kept from earlier
    /// builds, so no allocation after the first steps). Chunk c holds particles
    /// `c·chunk..(c + 1)·chunk`, each ended by [`Csr::end_particle`]; `later_only` says
    /// whether the lists will hold only the neighbours j > i.
    pub(crate) fn chunks_for(&mut self, n: usize, chunk: usize, later_only: bool) -> &mut [Csr] {
        assert!(chunk > 0, "chunk of 0 particles");
        self.n = n;
        self.chunk = chunk;
        self.later_only = later_only;
        let nchunks = n.div_ceil(chunk);
        if self.chunks.len() < nchunks {
            self.chunks.resize_with(nchunks, Csr::default);
        }
        let chunks = &mut self.chunks[..nchunks];
        for c in chunks.iter_mut() {
            c.clear();
        }
        chunks
    }

    /// The periodic axes the lists were built with ([`crate::periodic`]): every stage takes
    /// the separation of a listed pair as `periodic().image(x_i − x_j)`.
    #[inline(always)]
    pub fn periodic(&self) -> Periodic {
        self.periodic
    }

    /// Sets the periodic axes of the lists (the search does, as it builds them).
    pub fn set_periodic(&mut self, periodic: Periodic) {
        self.periodic = periodic;
    }

    /// Whether each list holds only the neighbours j > i (see the type's doc).
    pub fn later_only(&self) -> bool {
        self.later_only
    }

    /// Neighbours of particle i.
    #[inline(always)]
    pub fn get(&self, i: usize) -> &[u32] {
        let csr = &self.chunks[i / self.chunk];
        let l = i % self.chunk;
        &csr.idx[csr.offsets[l] as usize..csr.offsets[l + 1] as usize]
    }

    /// Neighbours of particle i and their values (one per pair when the builder stored
    /// them, as the fluid search does; empty otherwise).
    #[inline(always)]
    pub fn get_with(&self, i: usize) -> (&[u32], &[f64]) {
        let csr = &self.chunks[i / self.chunk];
        let l = i % self.chunk;
        let r = csr.offsets[l] as usize..csr.offsets[l + 1] as usize;
        (&csr.idx[r.clone()], csr.val.get(r).unwrap_or(&[]))
    }

    /// The neighbours j > i of particle i (a list is ascending, so they are its suffix) and
    /// their values, as [`ChunkedLists::get_with`] gives them: from the split the builder
    /// noted, else found by bisection.
    #[inline(always)]
    pub fn later_with(&self, i: usize) -> (&[u32], &[f64]) {
        let (csr, a, b, k) = self.located(i);
        (&csr.idx[a + k..b], csr.val.get(a + k..b).unwrap_or(&[]))
    }

    /// The neighbours of particle i split into those before it (j < i) and after it (j > i),
    /// with the split the builder noted, else found by bisection.
    #[inline(always)]
    pub fn split_at_self(&self, i: usize) -> (&[u32], &[u32]) {
        let (csr, a, b, k) = self.located(i);
        csr.idx[a..b].split_at(k)
    }

    /// Particle i's chunk, its list's range there, and how many of its neighbours come
    /// before it.
    #[inline(always)]
    fn located(&self, i: usize) -> (&Csr, usize, usize, usize) {
        let csr = &self.chunks[i / self.chunk];
        let l = i % self.chunk;
        let (a, b) = (csr.offsets[l] as usize, csr.offsets[l + 1] as usize);
        let k = if self.later_only {
            0
        } else {
            match csr.split.get(l) {
                Some(&k) => k as usize,
                None => csr.idx[a..b].partition_point(|&j| (j as usize) < i),
            }
        };
        (csr, a, b, k)
    }

    /// Number of particles the lists were built for.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the lists are empty.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Total number of directed pairs (i, j) and (j, i) counted apart, whether the lists
    /// hold both or only the later one.
    pub fn pairs(&self) -> usize {
        if self.n == 0 {
            return 0;
        }
        let stored: usize = self.chunks[..self.n.div_ceil(self.chunk)]
            .iter()
            .map(|c| c.idx.len())
            .sum();
        if self.later_only {
            2 * stored
        } else {
            stored
        }
    }
}

/// The neighbours of every particle among a cell-sorted set, by the grid.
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
