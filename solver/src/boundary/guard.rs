//! The wall guard: a kinematic last line of defence behind the walls of
//! [`super::adami2012`]. A fluid particle that has passed the face of a walled side of the
//! domain box by at most the guard depth (Δx/2, where the first layer of dummy particles
//! sits: the dummy particles' pressure did not stop it within the step) is mirrored back
//! inside, and its velocity component towards the face (also in the integrator's previous
//! velocity) is set to zero. A particle found deeper has gone through the wall in one step:
//! the guard leaves it, and the health check stops the run (a broken run stays diverged). The guard changes nothing while no particle passes a
//! face; the simulation counts how often it acted (`Simulation::guard_events`),
//! and the jet test (`walls::a_jet_at_mach_0_4_does_not_pass_the_wall`) reports how far
//! particles get without it.

use crate::case::{Case, Side};
use crate::particles::Fluid;
use rayon::prelude::*;

/// The faces of the walled sides: [left, right, bottom, top] positions, m (None where the
/// side is open), and the guard depth, m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Faces(pub [Option<f64>; 4], pub f64);

impl Faces {
    /// The walled faces of a case.
    pub fn of_case(case: &Case) -> Faces {
        let has = |s: Side| case.walls.sides.contains(&s);
        let (lo, hi) = (case.domain.min, case.domain.max);
        Faces(
            [
                has(Side::Left).then_some(lo[0]),
                has(Side::Right).then_some(hi[0]),
                has(Side::Bottom).then_some(lo[1]),
                has(Side::Top).then_some(hi[1]),
            ],
            0.5 * case.numerics.dx,
        )
    }

    /// Whether there is no walled face.
    pub fn is_empty(&self) -> bool {
        self.0.iter().all(Option::is_none)
    }
}

/// Mirrors back every particle beyond a walled face; returns how many were moved and the
/// index of the first of them (in the store's current order).
pub fn apply(faces: &Faces, fluid: &mut Fluid) -> Moved {
    if faces.is_empty() {
        return Moved::default();
    }
    let ([left, right, bottom, top], depth) = (faces.0, faces.1);
    let Fluid {
        pos, vel, vel_prev, ..
    } = fluid;
    pos.par_iter_mut()
        .zip(vel.par_iter_mut().zip(vel_prev.par_iter_mut()))
        .enumerate()
        .with_min_len(2048)
        .map(|(i, (x, (v, vp)))| {
            let mut moved = 0;
            // (face, axis, whether the outside is above the face)
            for (face, axis, above) in [
                (left, 0, false),
                (right, 0, true),
                (bottom, 1, false),
                (top, 1, true),
            ] {
                let Some(f) = face else { continue };
                let past = if above { x[axis] - f } else { f - x[axis] };
                if past > 0.0 && past <= depth {
                    x[axis] = 2.0 * f - x[axis];
                    for w in [&mut *v, &mut *vp] {
                        let outward = if above { w[axis] > 0.0 } else { w[axis] < 0.0 };
                        if outward {
                            w[axis] = 0.0;
                        }
                    }
                    moved = 1;
                }
            }
            Moved {
                count: moved,
                first: (moved > 0).then_some(i),
            }
        })
        .reduce(Moved::default, Moved::join)
}

/// What one pass of the guard moved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Moved {
    /// How many particles.
    pub count: usize,
    /// The lowest index among them.
    pub first: Option<usize>,
}

impl Moved {
    /// Both passes' particles together.
    pub fn join(self, other: Moved) -> Moved {
        let first = match (self.first, other.first) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        Moved {
            count: self.count + other.count,
            first,
        }
    }
}

/// The steps over which the guard's rate is taken.
pub const RATE_WINDOW: usize = 100;

/// The guard's rate over the last [`RATE_WINDOW`] steps: a run whose walls need the guard
/// for more than `health.guard_rate` of its particles per step is blowing up against them
/// and is stopped, naming the last particle the guard moved. A resumed run starts the window
/// afresh.
#[derive(Debug, Clone)]
pub struct Rate {
    /// Moves per step, a ring over the last `len` steps (no allocation while stepping).
    window: [usize; RATE_WINDOW],
    next: usize,
    len: usize,
    sum: usize,
    last_particle: Option<usize>,
}

impl Default for Rate {
    fn default() -> Self {
        Rate {
            window: [0; RATE_WINDOW],
            next: 0,
            len: 0,
            sum: 0,
            last_particle: None,
        }
    }
}

impl Rate {
    /// Records one step's moves.
    pub fn record(&mut self, moved: Moved) {
        if self.len == RATE_WINDOW {
            self.sum -= self.window[self.next];
        } else {
            self.len += 1;
        }
        self.window[self.next] = moved.count;
        self.sum += moved.count;
        self.next = (self.next + 1) % RATE_WINDOW;
        if moved.first.is_some() {
            self.last_particle = moved.first;
        }
    }

    /// The moves per step over the window, as a share of `n` particles.
    pub fn share(&self, n: usize) -> f64 {
        self.sum as f64 / (self.len.max(1) * n.max(1)) as f64
    }

    /// The index of the last particle moved (in the store's order at that step).
    pub fn last_particle(&self) -> Option<usize> {
        self.last_particle
    }

    /// The moves over the window and its length in steps.
    pub fn moves(&self) -> (usize, usize) {
        (self.sum, self.len)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::V2;

    #[test]
    fn a_particle_beyond_a_face_is_mirrored_and_stopped() {
        let mut f = Fluid::default();
        for (x, v) in [
            (V2::new(1.02, 0.5), V2::new(3.0, 1.0)),
            (V2::new(0.5, 0.5), V2::new(3.0, 1.0)),
        ] {
            f.pos.push(x);
            f.vel.push(v);
            f.vel_prev.push(v);
        }
        let faces = Faces([Some(0.0), Some(1.0), Some(0.0), None], 0.05);
        assert_eq!(
            apply(&faces, &mut f),
            Moved {
                count: 1,
                first: Some(0)
            }
        );
        assert!((f.pos[0] - V2::new(0.98, 0.5)).norm() < 1e-12);
        assert_eq!(f.vel[0], V2::new(0.0, 1.0));
        assert_eq!(f.vel_prev[0], V2::new(0.0, 1.0));
        assert_eq!(f.pos[1], V2::new(0.5, 0.5));
        assert_eq!(f.vel[1], V2::new(3.0, 1.0));
        // Deeper than the guard depth: through the wall in one step, left for the health check.
        f.pos[0] = V2::new(1.2, 0.5);
        assert_eq!(apply(&faces, &mut f).count, 0);
        assert_eq!(f.pos[0], V2::new(1.2, 0.5));
    }

    #[test]
    fn the_rate_is_taken_over_the_last_window_of_steps() {
        let mut r = Rate::default();
        let one = Moved {
            count: 2,
            first: Some(7),
        };
        for _ in 0..RATE_WINDOW {
            r.record(one);
        }
        assert_eq!(r.moves(), (2 * RATE_WINDOW, RATE_WINDOW));
        assert!((r.share(100) - 0.02).abs() < 1e-15);
        for _ in 0..RATE_WINDOW {
            r.record(Moved::default());
        }
        assert_eq!(r.moves(), (0, RATE_WINDOW));
        assert_eq!(r.last_particle(), Some(7));
    }
}
