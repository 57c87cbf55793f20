//! Time integrators. Each updates the fluid's state columns (x, v, ρ and the integrator's
//! own v_prev, ρ_prev) from the rates a and dρ/dt; the scheme evaluates the rates between
//! the updates.
//!
//! A kick-drift-kick leapfrog that kicks ρ like v, with both rates taken at the same half
//! state, integrates the acoustic ρ–v oscillation like forward Euler and grows without bound
//! at any Courant number (measured on the hydrostatic tank); both schemes here treat ρ
//! consistently.
//!
//! | `numerics.integrator` | module | evaluations per step |
//! |---|---|---|
//! | `verlet` | [`verlet`] (Monaghan 1989, as in DualSPHysics) | 1 |
//! | `symplectic` | [`symplectic`] (position Verlet, Leimkuhler, Reich & Skeel 1996) | 2 |

pub mod symplectic;
pub mod verlet;

use crate::particles::V2;

/// Particles per parallel task in the integrators' loops.
pub(crate) const MIN_LEN: usize = 2048;

/// A particle shift ([`crate::scheme::regularisation`]) added to the position update: each
/// particle moves by Δt δu besides its velocity, at most `max_step` h.
#[derive(Debug, Clone, Copy)]
pub struct Shift<'a> {
    /// Shifting velocity δu per particle, m/s.
    pub velocity: &'a [V2],
    /// Largest shift per step, in units of the particle's h.
    pub max_step: f64,
}

impl Shift<'_> {
    /// The shift of particle i over `dt`, with smoothing length `h`.
    #[inline]
    pub fn of(&self, i: usize, dt: f64, h: f64) -> V2 {
        let d = dt * self.velocity[i];
        let cap = self.max_step * h;
        let m = d.norm();
        if m > cap {
            d * (cap / m)
        } else {
            d
        }
    }
}

/// Adds the shift to every position.
pub(crate) fn apply_shift(pos: &mut [V2], h: &[f64], dt: f64, shift: &Shift) {
    use rayon::prelude::*;
    pos.par_iter_mut()
        .zip(h.par_iter())
        .enumerate()
        .with_min_len(MIN_LEN)
        .for_each(|(i, (x, &h))| *x += shift.of(i, dt, h));
}
