//! The lattice the blocks are filled on (`numerics.lattice`).
//!
//! * `square` (the default): x = domain.min + ((i + ½) Δx, (j + ½) Δx), a cell of Δx².
//! * `hexagonal`: rows of spacing b, every other row shifted by half a column spacing a:
//!   x = domain.min + ((i + ¼) a, (j + ½) b) in even rows and ((i + ¾) a, (j + ½) b) in odd
//!   ones. The ideal triangular lattice of the same particle density has a b = Δx² and
//!   b = a √3/2, so b₀ = Δx (3/4)^¼ and a₀ = Δx²/b₀. The lattice takes an even number of
//!   rows n_y and n_x columns of the domain box W × H, b = H/n_y, a = W/n_x, so that it
//!   closes up across the box (and across periodic sides): of the counts next to H/b₀ and
//!   W/a₀, those whose cell comes closest to both the area Δx² and the shape √3/2
//!   ([`hexagonal_spacings`]; within 3 % of each in a box of 50 Δx or more a side, 1.5 %
//!   from 100 Δx; small boxes, where one row is a coarse step, come out farther). The first
//!   and last particles of a row sit a/4 and 3a/4 from the box's sides, alternately, so
//!   each side sees the square lattice's mean gap a/2.
//!
//! A square lattice at rest under a positive pressure is not the arrangement SPH particles
//! settle into: they leave it for hexagonal domains whose boundaries slip (`validation/cases/laplace-drop.md`;
//! "Laplace drop, measured"). The hexagonal lattice starts them where they settle.
//!
//! Wall particles stay on the square lattice of Δx continued outside the box
//! ([`crate::setup`]). Units: m, m².

use crate::case::{Case, LatticeKind};

/// The fill lattice of one case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lattice {
    /// The domain box's lower corner, m.
    pub origin: [f64; 2],
    /// Column spacing a, m (Δx on the square lattice).
    pub a: f64,
    /// Row spacing b, m (Δx on the square lattice).
    pub b: f64,
    /// Whether odd rows are shifted (hexagonal).
    pub hexagonal: bool,
}

impl Lattice {
    /// The lattice of `case`'s `numerics.lattice` over its domain box.
    pub fn of(case: &Case) -> Lattice {
        let dx = case.numerics.dx;
        let origin = case.domain.min;
        match case.numerics.lattice {
            LatticeKind::Square => Lattice {
                origin,
                a: dx,
                b: dx,
                hexagonal: false,
            },
            LatticeKind::Hexagonal => {
                let width = case.domain.max[0] - origin[0];
                let height = case.domain.max[1] - origin[1];
                let (a, b) = hexagonal_spacings(dx, width, height);
                Lattice {
                    origin,
                    a,
                    b,
                    hexagonal: true,
                }
            }
        }
    }

    /// The point (i, j), m.
    #[inline]
    pub fn point(&self, i: i64, j: i64) -> [f64; 2] {
        let shift = if !self.hexagonal {
            0.5
        } else if j.rem_euclid(2) == 0 {
            0.25
        } else {
            0.75
        };
        [
            self.origin[0] + (i as f64 + shift) * self.a,
            self.origin[1] + (j as f64 + 0.5) * self.b,
        ]
    }

    /// The indices (i0, i1, j0, j1) of every point with i, j ≥ 0 inside the box [lo, hi]
    /// (a few more at the ends; callers test each point).
    pub fn index_bounds(&self, lo: [f64; 2], hi: [f64; 2]) -> (i64, i64, i64, i64) {
        let (a, b, o) = (self.a, self.b, self.origin);
        // The square lattice's shift ½ is its least and largest; the hexagonal's ¼ and ¾.
        let (least, most) = if self.hexagonal {
            (0.25, 0.75)
        } else {
            (0.5, 0.5)
        };
        let i0 = (((lo[0] - o[0]) / a - most).floor().max(0.0)) as i64;
        let i1 = ((hi[0] - o[0]) / a - least).ceil() as i64;
        let j0 = (((lo[1] - o[1]) / b - 0.5).floor().max(0.0)) as i64;
        let j1 = ((hi[1] - o[1]) / b - 0.5).ceil() as i64;
        (i0, i1, j0, j1)
    }
}

/// The hexagonal lattice's (a, b) over a box `width` × `height` for the spacing `dx` (see
/// the module doc), m: of the even row counts and column counts next to the ideal ones,
/// the pair whose cell comes closest to both the area Δx² and the equilateral shape
/// b/a = √3/2 (the least sum of the two squared logarithmic errors).
pub fn hexagonal_spacings(dx: f64, width: f64, height: f64) -> (f64, f64) {
    let b0 = dx * 0.75f64.powf(0.25);
    let a0 = dx * dx / b0;
    let rows0 = (height / (2.0 * b0)).round() as i64;
    let cols0 = (width / a0).round() as i64;
    let error = |a: f64, b: f64| {
        let area = (a * b / (dx * dx)).ln();
        let shape = (b / a / 0.75f64.sqrt()).ln();
        area * area + shape * shape
    };
    let mut best = (f64::INFINITY, width, height);
    for half_rows in (rows0 - 1).max(1)..=rows0 + 1 {
        for cols in (cols0 - 2).max(1)..=cols0 + 2 {
            let (a, b) = (width / cols as f64, height / (2 * half_rows) as f64);
            let e = error(a, b);
            if e < best.0 {
                best = (e, a, b);
            }
        }
    }
    (best.1, best.2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hexagonal_cell_keeps_the_square_cells_area_and_the_equilateral_shape() {
        // Boxes of 50-100 Δx and of 100-200 Δx a side: the bounds the module doc states.
        for (least, bound) in [(50.0, 0.03), (100.0, 0.015)] {
            for k in 0..40 {
                for l in 0..40 {
                    let (w, h) = (
                        least * (1.0 + k as f64 / 40.0),
                        least * (1.0 + l as f64 / 40.0),
                    );
                    let (a, b) = hexagonal_spacings(1.0, w, h);
                    assert!((a * b - 1.0).abs() < bound, "{w} x {h}: area {}", a * b);
                    let shape = b / a / 0.75f64.sqrt();
                    assert!((shape - 1.0).abs() < bound, "{w} x {h}: shape {shape}");
                    let (rows, cols) = (h / b, w / a);
                    assert!((rows - rows.round()).abs() < 1e-9 && rows.round() as i64 % 2 == 0);
                    assert!((cols - cols.round()).abs() < 1e-9);
                }
            }
        }
    }

    #[test]
    fn every_hexagonal_point_has_six_nearest_neighbours_at_one_distance() {
        let l = Lattice {
            origin: [0.0, 0.0],
            a: 1.0,
            b: 0.75f64.sqrt(),
            hexagonal: true,
        };
        let pts: Vec<[f64; 2]> = (0..8)
            .flat_map(|j| (0..8).map(move |i| (i, j)))
            .map(|(i, j)| l.point(i, j))
            .collect();
        let p = l.point(3, 4);
        let near = pts
            .iter()
            .map(|q| ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt())
            .filter(|&d| d > 1e-9 && d < 1.0 + 1e-9)
            .count();
        assert_eq!(near, 6);
    }
}
