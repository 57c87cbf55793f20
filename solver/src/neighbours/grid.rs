//! The cell grid: a uniform grid of square cells over a fixed box, each at least as wide as
//! the largest support 2·h_max, rebuilt by a stable counting sort; the 3x3 block of cells
//! around a particle as index ranges, wrapped round periodic axes.

use crate::particles::V2;
use rayon::prelude::*;
use std::ops::Range;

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
    /// Whether x and y wrap round (see [`crate::neighbours::periodic`]).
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
