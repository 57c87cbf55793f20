//! Measures of a phase's body on the current state: its centroid, area, top and boundary
//! points ([`body`]), its outline and integrity ([`body_shape`], [`block_integrity`]), the
//! mean pressure over an annulus ([`mean_pressure`]), shared by the observers.

use solver::case::Case;
use solver::particles::V2;
use solver::scheme::Simulation;
use solver::surface::Interface;

/// Geometry of one phase's body: volume-weighted centroid and vertical velocity, area, the
/// highest particle, and the boundary points (the phase's particles flagged as interface,
/// free surface or unfitted interface by the surface-tension stage).
pub struct Body {
    /// Volume-weighted centroid, m.
    pub centre: V2,
    /// Volume-weighted mean vertical velocity, m/s.
    pub vy: f64,
    /// Area Σ m/ρ, m².
    pub area: f64,
    /// The highest particle, m.
    pub top: f64,
    /// The boundary particles' positions.
    pub boundary: Vec<[f64; 2]>,
}

/// The [`Body`] of `phase` now.
pub fn body(sim: &Simulation, phase: u8) -> Body {
    let f = &sim.fluid;
    let (mut c, mut vy, mut a) = (V2::zeros(), 0.0, 0.0);
    let mut top = f64::NEG_INFINITY;
    let mut boundary = Vec::new();
    for i in 0..f.len() {
        if f.phase[i] != phase {
            continue;
        }
        let v = f.mass[i] / f.rho[i];
        c += v * f.pos[i];
        vy += v * f.vel[i].y;
        a += v;
        top = top.max(f.pos[i].y);
        if matches!(
            sim.surface.flag.get(i),
            Some(Interface::Interface | Interface::FreeSurface | Interface::NoFit)
        ) {
            boundary.push([f.pos[i].x, f.pos[i].y]);
        }
    }
    Body {
        centre: c / a,
        vy: vy / a,
        area: a,
        top,
        boundary,
    }
}

/// The outline of a phase's body (contour perimeter and circularity,
/// [`crate::metrics::contour`]) and its integrity (share of its particles in its largest
/// connected cluster, [`crate::metrics::cluster`]).
pub struct BodyShape {
    /// Its C = ½ contour.
    pub outline: crate::metrics::contour::Outline,
    /// The share of its particles in its largest cluster.
    pub integrity: f64,
}

/// The [`BodyShape`] of `phase` now.
pub fn body_shape(sim: &Simulation, phase: u8) -> BodyShape {
    let f = &sim.fluid;
    let member: Vec<bool> = f.phase.iter().map(|&p| p == phase).collect();
    let vol: Vec<f64> = f.mass.iter().zip(&f.rho).map(|(m, r)| m / r).collect();
    BodyShape {
        outline: crate::metrics::contour::outline(&f.pos, &vol, &member),
        integrity: integrity(sim, &member),
    }
}

/// The share of the particles `member` selects in their largest connected cluster, over the
/// simulation's neighbour lists ([`crate::metrics::cluster`]).
fn integrity(sim: &Simulation, member: &[bool]) -> f64 {
    let n = sim.fluid.len();
    let lists = sim.fluid_neighbours();
    let pairs = (0..n).flat_map(|i| lists.get(i).iter().map(move |&j| (i, j as usize)));
    crate::metrics::cluster::largest_cluster_share(n, member, pairs)
}

/// The share of the particles of `phase` that started in `block` in their largest connected
/// cluster ([`crate::metrics::cluster`]): one bubble's integrity while others share its phase.
pub fn block_integrity(sim: &Simulation, phase: u8, block: u16) -> f64 {
    let f = &sim.fluid;
    let member: Vec<bool> = (0..f.len())
        .map(|i| f.phase[i] == phase && f.block[i] == block)
        .collect();
    integrity(sim, &member)
}

/// Mean pressure of `phase` particles with distance to `c` in [r0, r1), at least `wall_gap`
/// from the domain box.
pub fn mean_pressure(sim: &Simulation, phase: u8, c: V2, r0: f64, r1: f64, wall_gap: f64) -> f64 {
    let f = &sim.fluid;
    let (lo, hi) = (sim.case.domain.min, sim.case.domain.max);
    let (mut s, mut n) = (0.0, 0usize);
    for i in 0..f.len() {
        let p = f.pos[i];
        let r = (p - c).norm();
        let inside_box = p.x > lo[0] + wall_gap
            && p.x < hi[0] - wall_gap
            && p.y > lo[1] + wall_gap
            && p.y < hi[1] - wall_gap;
        if f.phase[i] == phase && r >= r0 && r < r1 && inside_box {
            s += f.p[i];
            n += 1;
        }
    }
    if n == 0 {
        f64::NAN
    } else {
        s / n as f64
    }
}

/// σ of the case's surface-tension model, N/m (0 without one).
pub fn sigma(case: &Case) -> f64 {
    case.physics
        .surface_tension
        .as_ref()
        .map_or(0.0, |s| s.sigma())
}
