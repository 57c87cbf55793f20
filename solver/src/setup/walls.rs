//! Wall particles: the square lattice of Δx continued outside the domain box, `layers` deep on
//! every side that has a wall (corners included), each with the velocity of its side.

use crate::case::{Case, Side};
use crate::particles::{WallParticles, V2};

/// Number of wall layers a case gets: `walls.layers`, or ceil(2.4 η) (support 2h plus 20 %
/// for a smoothing length that grows where the density falls).
pub fn wall_layers(case: &Case) -> usize {
    case.walls
        .layers
        .unwrap_or_else(|| (2.4 * case.numerics.eta).ceil() as usize)
}

/// The prescribed velocity of a wall particle beyond `sides`: that of the sides when they
/// all have the same (`walls.velocity`), else at rest.
fn wall_velocity(case: &Case, sides: &[Side]) -> V2 {
    let of = |s: &Side| case.walls.velocity.get(s).copied().unwrap_or([0.0; 2]);
    let first = of(&sides[0]);
    if sides.iter().all(|s| of(s) == first) {
        V2::from(first)
    } else {
        V2::zeros()
    }
}

pub(super) fn build_walls(case: &Case) -> WallParticles {
    let mut w = WallParticles::default();
    if case.walls.sides.is_empty() {
        return w;
    }
    let dx = case.numerics.dx;
    let (lo, hi) = (case.domain.min, case.domain.max);
    let layers = wall_layers(case) as i64;
    let has = |s: Side| case.walls.sides.contains(&s);
    let nx = ((hi[0] - lo[0]) / dx).round() as i64;
    let ny = ((hi[1] - lo[1]) / dx).round() as i64;
    let no_slip_side = |s: Side| {
        case.walls.condition == crate::case::WallCondition::NoSlip
            && !case.walls.free_slip_sides.contains(&s)
    };
    for j in -layers..ny + layers {
        for i in -layers..nx + layers {
            let x = lo[0] + (i as f64 + 0.5) * dx;
            let y = lo[1] + (j as f64 + 0.5) * dx;
            let left = x < lo[0];
            let right = x > hi[0];
            let bottom = y < lo[1];
            let top = y > hi[1];
            if !(left || right || bottom || top) {
                continue;
            }
            // A point belongs to a wall if it lies beyond a side that has one; a corner
            // point belongs to either adjacent wall.
            let sides: Vec<Side> = [
                (left, Side::Left),
                (right, Side::Right),
                (bottom, Side::Bottom),
                (top, Side::Top),
            ]
            .into_iter()
            .filter(|&(beyond, s)| beyond && has(s))
            .map(|(_, s)| s)
            .collect();
            if sides.is_empty() {
                continue;
            }
            // Beyond an open side as well as a walled one (e.g. above an open top, left of
            // the left wall): keep only if the open side is not crossed.
            let crosses_open = [
                (left, Side::Left),
                (right, Side::Right),
                (bottom, Side::Bottom),
                (top, Side::Top),
            ]
            .into_iter()
            .any(|(beyond, s)| beyond && !has(s));
            if crosses_open {
                continue;
            }
            w.pos.push(V2::new(x, y));
            w.volume.push(dx * dx);
            w.vel.push(wall_velocity(case, &sides));
            w.no_slip.push(sides.iter().all(|&s| no_slip_side(s)));
            w.p.push(0.0);
            w.ghost_vel.push(V2::zeros());
        }
    }
    w
}
