//! Periodic boundaries: a pair of opposite sides of the domain box that are one and the
//! same, so the box tiles the plane along that axis.
//!
//! A particle that leaves through one side comes back through the other (the position is
//! wrapped into [min, max) after every position update), and two particles are neighbours
//! through the side: every pair's separation is the *minimum image* x_i − x_j − n L with
//! n ∈ {−1, 0, 1} chosen so that the component is at most L/2 in size. The cell grid tiles
//! a periodic axis exactly and its candidate cells wrap round ([`crate::neighbours`]); every
//! stage takes a pair's separation through [`Periodic::image`], so the neighbour lists, the
//! wall terms and the surface-tension models see one continuous fluid. A periodic length
//! must hold at least three kernel supports (the case validation checks it), so the minimum
//! image is the only image within reach.

use crate::particles::V2;

/// The periodic axes of a case: the box's lower corner and, per axis, its length when that
/// axis is periodic (m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Periodic {
    lo: [f64; 2],
    /// Length of each periodic axis, m; 0 where the axis is not periodic.
    len: [f64; 2],
    any: bool,
}

impl Periodic {
    /// No periodic axis.
    pub fn none() -> Self {
        Periodic::default()
    }

    /// Periodic along x and/or y over the box [lo, hi].
    pub fn new(lo: [f64; 2], hi: [f64; 2], axes: [bool; 2]) -> Self {
        let len = [0, 1].map(|k| if axes[k] { hi[k] - lo[k] } else { 0.0 });
        Periodic {
            lo,
            len,
            any: axes[0] || axes[1],
        }
    }

    /// Whether some axis is periodic.
    #[inline(always)]
    pub fn any(&self) -> bool {
        self.any
    }

    /// Whether axis k (0 = x, 1 = y) is periodic.
    #[inline(always)]
    pub fn on(&self, k: usize) -> bool {
        self.len[k] > 0.0
    }

    /// The box's lower corner, m.
    pub fn lo(&self) -> [f64; 2] {
        self.lo
    }

    /// Length of axis k, m (0 when it is not periodic).
    pub fn length(&self, k: usize) -> f64 {
        self.len[k]
    }

    /// The minimum image of a separation d = x_i − x_j of two particles inside the box.
    #[inline(always)]
    pub fn image(&self, d: V2) -> V2 {
        if !self.any {
            return d;
        }
        V2::new(image_1d(d.x, self.len[0]), image_1d(d.y, self.len[1]))
    }

    /// A position brought back into the box along each periodic axis.
    #[inline(always)]
    pub fn wrap(&self, x: V2) -> V2 {
        if !self.any {
            return x;
        }
        V2::new(
            wrap_1d(x.x, self.lo[0], self.len[0]),
            wrap_1d(x.y, self.lo[1], self.len[1]),
        )
    }
}

#[inline(always)]
fn image_1d(d: f64, l: f64) -> f64 {
    if l == 0.0 {
        d
    } else if d > 0.5 * l {
        d - l
    } else if d < -0.5 * l {
        d + l
    } else {
        d
    }
}

#[inline(always)]
fn wrap_1d(x: f64, lo: f64, l: f64) -> f64 {
    if l == 0.0 || x.is_nan() {
        return x;
    }
    let mut x = x;
    if x < lo || x >= lo + l {
        x = lo + (x - lo).rem_euclid(l);
        // rem_euclid can round up to l itself.
        if x >= lo + l {
            x = lo;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn image_takes_the_nearest_copy() {
        let p = Periodic::new([0.0, 0.0], [1.0, 2.0], [true, false]);
        assert_eq!(p.image(V2::new(0.9, 1.5)), V2::new(0.9 - 1.0, 1.5));
        assert_eq!(p.image(V2::new(-0.7, -1.5)), V2::new(-0.7 + 1.0, -1.5));
        assert_eq!(p.image(V2::new(0.3, 0.0)), V2::new(0.3, 0.0));
        let none = Periodic::none();
        assert_eq!(none.image(V2::new(0.9, 5.0)), V2::new(0.9, 5.0));
    }

    #[test]
    fn wrap_brings_positions_into_the_box() {
        let p = Periodic::new([-1.0, 0.0], [1.0, 1.0], [true, true]);
        let w = p.wrap(V2::new(1.25, -0.25));
        assert!((w.x - (-0.75)).abs() < 1e-15 && (w.y - 0.75).abs() < 1e-15);
        assert_eq!(p.wrap(V2::new(1.0, 0.5)), V2::new(-1.0, 0.5));
        assert_eq!(p.wrap(V2::new(0.5, 0.5)), V2::new(0.5, 0.5));
        let w = p.wrap(V2::new(-1.0 - 1e-18, 0.5));
        assert!(w.x >= -1.0 && w.x < 1.0);
    }
}
