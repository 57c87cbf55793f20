//! Building particles from a case: blocks filled on the global lattice, walls outside the box.
//!
//! The lattice is global ([`crate::lattice`]: square, x = domain.min + (i + ½) Δx, or
//! hexagonal), so a block and a block cut out of another tile the plane without gaps or
//! doubled points; each particle's mass is ρ times its lattice cell's area. A lattice point
//! claimed by two blocks is an error (overlapping blocks). Wall particles sit on the square
//! lattice of Δx continued outside the domain box, `layers` deep on every side that has a
//! wall (corners included), each with the velocity of its side (`walls.velocity`).

use crate::case::{Case, Side};
use crate::eos::Tait;
use crate::error::CaseError;
use crate::lattice::Lattice;
use crate::particles::{Fluid, WallParticles, V2};

/// Number of wall layers a case gets: `walls.layers`, or ceil(2.4 η) (support 2h plus 20 %
/// for a smoothing length that grows where the density falls).
pub fn wall_layers(case: &Case) -> usize {
    case.walls
        .layers
        .unwrap_or_else(|| (2.4 * case.numerics.eta).ceil() as usize)
}

/// Fluid and wall particles of a case, in set-up order (ids 0..n).
pub fn build(case: &Case, file: &str) -> Result<(Fluid, WallParticles), CaseError> {
    let dx = case.numerics.dx;
    let lattice = Lattice::of(case);
    let g = V2::from(case.physics.gravity);
    let hydro = case.initial.hydrostatic.as_ref().map(|hs| {
        let k = case.phase_index(&hs.phase).expect("validated");
        (Tait::from_phase(&case.phases[k]), hs.surface)
    });
    let gmag = g.norm();
    let up = if gmag > 0.0 {
        -g / gmag
    } else {
        V2::new(0.0, 1.0)
    };
    let mut fluid = Fluid::default();
    for (bi, b) in case.blocks.iter().enumerate() {
        let ph = case.phase_index(&b.phase).expect("validated");
        let velocity_field = b.velocity_field.as_ref().map(|[u, v]| {
            let parse = |t: &str| crate::case::field::Field::parse(file, "", t).expect("validated");
            (parse(u), parse(v))
        });
        let eos = Tait::from_phase(&case.phases[ph]);
        let pressure_field = b
            .pressure_field
            .as_ref()
            .map(|t| crate::case::field::Field::parse(file, "", t).expect("validated"));
        let (blo, bhi) = b.shape.bounds();
        let (i0, i1, j0, j1) = lattice.index_bounds(blo, bhi);
        let mut count = 0usize;
        for j in j0..=j1 {
            for i in i0..=i1 {
                let [x, y] = lattice.point(i, j);
                if x >= case.domain.max[0] || y >= case.domain.max[1] {
                    continue;
                }
                if !claims(case, bi, x, y) {
                    continue;
                }
                if let Some(other) = (0..bi).find(|&o| claims(case, o, x, y)) {
                    return Err(CaseError::invalid(
                        file,
                        format!("blocks[{bi}].shape"),
                        format!(
                            "overlaps blocks[{other}] at the lattice point ({x:.6}, {y:.6}); cut one out of the other"
                        ),
                    ));
                }
                let rho = match (&hydro, &pressure_field) {
                    (_, Some(pf)) => {
                        let p = pf.at(x, y);
                        let rho = eos.density(p);
                        if !(p.is_finite() && rho.is_finite() && rho > 0.0) {
                            return Err(CaseError::invalid(
                                file,
                                format!("blocks[{bi}].pressure_field"),
                                format!("gives p = {p} Pa (ρ = {rho}) at the lattice point ({x:.6}, {y:.6})"),
                            ));
                        }
                        rho
                    }
                    (Some((col, surface)), None) => {
                        let surface = b.hydrostatic_surface.unwrap_or(*surface);
                        let depth = (surface - V2::new(x, y).dot(&up)).max(0.0);
                        eos.density(col.hydrostatic_pressure(gmag, depth))
                    }
                    (None, None) => eos.rho0,
                };
                let h = case.numerics.eta * dx;
                fluid.id.push(fluid.pos.len() as u32);
                fluid.phase.push(ph as u8);
                fluid.block.push(bi as u16);
                fluid.pos.push(V2::new(x, y));
                let vel = match &velocity_field {
                    Some((u, v)) => V2::new(u.at(x, y), v.at(x, y)),
                    None => V2::from(b.velocity),
                };
                if !(vel.x.is_finite() && vel.y.is_finite()) {
                    return Err(CaseError::invalid(
                        file,
                        format!("blocks[{bi}].velocity_field"),
                        format!(
                            "gives ({}, {}) at the lattice point ({x:.6}, {y:.6})",
                            vel.x, vel.y
                        ),
                    ));
                }
                fluid.vel.push(vel);
                fluid.rho.push(rho);
                fluid.mass.push(rho * lattice.a * lattice.b);
                fluid.p.push(eos.pressure(rho));
                fluid.h.push(h);
                fluid.acc.push(V2::zeros());
                fluid.drho.push(0.0);
                fluid.strain.push([0.0; 3]);
                fluid.vel_prev.push(vel);
                fluid.rho_prev.push(rho);
                count += 1;
            }
        }
        if count == 0 {
            return Err(CaseError::invalid(
                file,
                format!("blocks[{bi}].shape"),
                format!("holds no lattice point at Δx = {dx}: the block is empty"),
            ));
        }
    }
    let walls = build_walls(case);
    Ok((fluid, walls))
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

fn claims(case: &Case, bi: usize, x: f64, y: f64) -> bool {
    let b = &case.blocks[bi];
    b.shape.contains(x, y) && !b.cut.iter().any(|c| c.contains(x, y))
}

fn build_walls(case: &Case) -> WallParticles {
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
