//! Measures of a phase's body on the current state: its centroid, area, top and boundary
//! points ([`stats`], [`body`]), its outline, integrity and mixing ([`body_shape`], from the
//! particles' [`Contacts`]), the pressure jump across its interface ([`pressure_jump`]),
//! shared by the observers and the declared probes.

use solver::case::Case;
use solver::particles::V2;
use solver::scheme::Simulation;
use solver::surface::Interface;

/// Volume-weighted statistics of a set of particles: centroid, mean velocity, area, and the
/// highest particle.
pub struct Stats {
    /// Centroid Σ V x / Σ V, m.
    pub centre: V2,
    /// Mean velocity Σ V v / Σ V, m/s.
    pub velocity: V2,
    /// Area Σ V = Σ m/ρ, m².
    pub area: f64,
    /// The highest particle, m.
    pub top: f64,
}

/// The [`Stats`] of the particles `member` selects, in index order.
pub fn stats(sim: &Simulation, member: impl Fn(usize) -> bool) -> Stats {
    let f = &sim.fluid;
    let (mut c, mut v, mut a) = (V2::zeros(), V2::zeros(), 0.0);
    let mut top = f64::NEG_INFINITY;
    for i in (0..f.len()).filter(|&i| member(i)) {
        let vol = f.mass[i] / f.rho[i];
        c += vol * f.pos[i];
        v += vol * f.vel[i];
        a += vol;
        top = top.max(f.pos[i].y);
    }
    Stats {
        centre: c / a,
        velocity: v / a,
        area: a,
        top,
    }
}

/// Geometry of one phase's body: its [`Stats`] and its boundary points (the phase's
/// particles flagged as interface, free surface or unfitted interface by the
/// surface-tension stage).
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

impl Body {
    /// The radius of the disk of its area, (A/π)^½, m.
    pub fn radius(&self) -> f64 {
        (self.area / std::f64::consts::PI).sqrt()
    }
}

/// The [`Body`] of `phase` now.
pub fn body(sim: &Simulation, phase: u8) -> Body {
    let f = &sim.fluid;
    let s = stats(sim, |i| f.phase[i] == phase);
    let boundary = (0..f.len())
        .filter(|&i| f.phase[i] == phase)
        .filter(|&i| {
            matches!(
                sim.surface.flag.get(i),
                Some(Interface::Interface | Interface::FreeSurface | Interface::NoFit)
            )
        })
        .map(|i| [f.pos[i].x, f.pos[i].y])
        .collect();
    Body {
        centre: s.centre,
        vy: s.velocity.y,
        area: s.area,
        top: s.top,
        boundary,
    }
}

/// The outline of a phase's body (contour perimeter and circularity,
/// [`crate::metrics::contour`]), its integrity (share of its particles in its largest
/// cluster of particles in contact, [`crate::metrics::cluster`]) and its mixing (share of its
/// particles whose contacts are mostly of another phase, [`crate::metrics::mixing`]).
pub struct BodyShape {
    /// Its C = ½ contour.
    pub outline: crate::metrics::contour::Outline,
    /// The share of its particles in its largest cluster.
    pub integrity: f64,
    /// The share of its particles mixed into another phase.
    pub mixing: f64,
}

/// The [`BodyShape`] of `phase` now.
pub fn body_shape(sim: &Simulation, phase: u8) -> BodyShape {
    let member: Vec<bool> = sim.fluid.phase.iter().map(|&p| p == phase).collect();
    let contacts = Contacts::of(sim);
    BodyShape {
        outline: outline(sim, &member),
        integrity: contacts.integrity(&member),
        mixing: contacts.mixing(&member),
    }
}

/// The C = ½ contour of the particles `member` selects ([`crate::metrics::contour`]).
pub fn outline(sim: &Simulation, member: &[bool]) -> crate::metrics::contour::Outline {
    let f = &sim.fluid;
    let vol: Vec<f64> = f.mass.iter().zip(&f.rho).map(|(m, r)| m / r).collect();
    crate::metrics::contour::outline(&f.pos, &vol, member)
}

/// The pairs of fluid particles in contact now (within [`crate::metrics::mixing::CONTACT`]
/// Δx), from the simulation's neighbour lists, each pair once or twice.
pub struct Contacts {
    n: usize,
    pairs: Vec<(usize, usize)>,
}

impl Contacts {
    /// The contacts of the current state.
    pub fn of(sim: &Simulation) -> Contacts {
        let f = &sim.fluid;
        let lists = sim.fluid_neighbours();
        let per = lists.periodic();
        let reach = crate::metrics::mixing::CONTACT * sim.case.numerics.dx;
        let pairs = (0..f.len())
            .flat_map(|i| lists.get(i).iter().map(move |&j| (i, j as usize)))
            .filter(|&(i, j)| per.image(f.pos[i] - f.pos[j]).norm() <= reach)
            .collect();
        Contacts { n: f.len(), pairs }
    }

    /// The share of the particles `member` selects in their largest cluster.
    pub fn integrity(&self, member: &[bool]) -> f64 {
        let pairs = self.pairs.iter().copied();
        crate::metrics::cluster::largest_cluster_share(self.n, member, pairs)
    }

    /// The share of the particles `member` selects whose contacts are mostly non-members.
    pub fn mixing(&self, member: &[bool]) -> f64 {
        // A pair listed from both ends would count twice at each: take each once.
        let once = self.pairs.iter().copied().filter(|&(i, j)| i < j);
        crate::metrics::mixing::mixed_share(self.n, member, once)
    }
}

/// The particles of `phase` that started in `block`.
pub fn block_member(sim: &Simulation, phase: u8, block: u16) -> Vec<bool> {
    let f = &sim.fluid;
    (0..f.len())
        .map(|i| f.phase[i] == phase && f.block[i] == block)
        .collect()
}

/// The pressure jump across the interface of a round body of `phase` centred at `c`, of
/// radius `r`: the mean pressure of its particles within r/2 of `c` minus that of the other
/// phases' particles beyond r + 3h and at least 3h from the domain box (0 without another
/// phase: a free surface, the void outside), Pa; NaN where either region holds no particle.
/// With h the kernel's smoothing length, both regions lie beyond the support 2h of the
/// interface band whatever the resolution, as long as r > 4h.
pub fn pressure_jump(sim: &Simulation, phase: u8, c: V2, r: f64, h: f64) -> f64 {
    let f = &sim.fluid;
    let inside = mean_pressure(sim, |i| f.phase[i] == phase, c, 0.0, 0.5 * r, 0.0);
    let outside = if sim.case.phases.len() > 1 {
        mean_pressure(
            sim,
            |i| f.phase[i] != phase,
            c,
            r + 3.0 * h,
            f64::INFINITY,
            3.0 * h,
        )
    } else {
        0.0
    };
    inside - outside
}

/// Mean pressure of the particles `member` selects with distance to `c` in [r0, r1), at
/// least `wall_gap` from the domain box.
fn mean_pressure(
    sim: &Simulation,
    member: impl Fn(usize) -> bool,
    c: V2,
    r0: f64,
    r1: f64,
    wall_gap: f64,
) -> f64 {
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
        if member(i) && r >= r0 && r < r1 && inside_box {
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
