//! The rising bubbles' probes: per group of particles (the gas, the liquid, and in case B each
//! bubble by the block it started in) the plain particle means of Eqs. 17-19, and the gas's
//! body: centroid, top, area, contour circularity, deformation, integrity and mixing.

use crate::probes::body::{block_member, body, outline, Contacts};
use solver::case::Case;
use solver::particles::V2;
use solver::scheme::Simulation;
use solver::surface::Interface;

/// Two gas particles of different bubbles closer than this (in Δx) have merged.
const MERGE_GAP: f64 = 1.5;

/// A group of particles probed together.
#[derive(Clone)]
pub(super) struct Group {
    name: String,
    phase: u8,
    /// Blocks it takes particles from (empty: the whole phase).
    blocks: Vec<u16>,
}

impl Group {
    fn holds(&self, phase: u8, block: u16) -> bool {
        phase == self.phase && (self.blocks.is_empty() || self.blocks.contains(&block))
    }
}

/// Case B's two bubbles ('lb', 'ub': their blocks) and when they first touched.
pub(super) struct PairProbe {
    blocks: (u16, u16),
    dx: f64,
    /// When an 'lb' and a 'ub' particle first came closer than [`MERGE_GAP`] Δx, s.
    pub(super) merged_at: Option<f64>,
}

/// The per-group means, in their column order: (column suffix, what it is).
const MEANS: [&str; 9] = [
    "vy", "rho", "fs", "fsv", "kappa", "kappa19", "power", "h", "y",
];

/// The groups of a case (gas, liquid, and each gas block when there are two) and, for two,
/// the pair's probe.
pub(super) fn groups(case: &Case, gas: u8, liquid: u8) -> (Vec<Group>, Option<PairProbe>) {
    let whole = |name: &str, phase| Group {
        name: name.into(),
        phase,
        blocks: vec![],
    };
    let mut groups = vec![whole("gas", gas), whole("liquid", liquid)];
    let bubbles: Vec<(u16, String)> = case
        .blocks
        .iter()
        .enumerate()
        .filter(|(_, b)| case.phase_index(&b.phase) == Some(gas as usize))
        .map(|(k, b)| (k as u16, b.label.clone().unwrap_or(format!("b{k}"))))
        .collect();
    if bubbles.len() != 2 {
        return (groups, None);
    }
    for (k, label) in &bubbles {
        groups.push(Group {
            name: label.clone(),
            phase: gas,
            blocks: vec![*k],
        });
    }
    let pair = PairProbe {
        blocks: (bubbles[0].0, bubbles[1].0),
        dx: case.numerics.dx,
        merged_at: None,
    };
    (groups, Some(pair))
}

/// The columns, in sample order.
pub(super) fn columns(groups: &[Group], pair: bool) -> Vec<String> {
    let mut c: Vec<String> = groups
        .iter()
        .flat_map(|g| MEANS.iter().map(move |p| format!("{}_{p}", g.name)))
        .collect();
    c.extend(
        [
            "gas_x",
            "gas_top",
            "circularity",
            "gas_area",
            "integrity",
            "mixing",
            "deformation",
            "max_speed",
        ]
        .map(String::from),
    );
    if pair {
        c.extend(["pair_gap", "merged", "lb_integrity", "ub_integrity"].map(String::from));
    }
    c
}

/// One sample: the row in column order, and the gas's top (m).
pub(super) fn sample(
    sim: &Simulation,
    groups: &[Group],
    gas: u8,
    pair: Option<&mut PairProbe>,
) -> (Vec<f64>, f64) {
    let f = &sim.fluid;
    let mut row: Vec<f64> = groups.iter().flat_map(|g| means(sim, g)).collect();
    let g = body(sim, gas);
    let member: Vec<bool> = f.phase.iter().map(|&p| p == gas).collect();
    let contacts = Contacts::of(sim);
    let max_speed = f.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
    row.extend([
        g.centre.x,
        g.top,
        outline(sim, &member).circularity,
        g.area,
        contacts.integrity(&member),
        contacts.mixing(&member),
        deformation(sim, &member, g.centre),
        max_speed,
    ]);
    if let Some(p) = pair {
        row.extend(pair_sample(sim, gas, p, &contacts));
    }
    (row, g.top)
}

/// The means of one group: 1/N Σ over its N particles (Eqs. 17-19; κ also over the interface
/// particles alone); NaN for an empty group.
fn means(sim: &Simulation, g: &Group) -> [f64; 9] {
    let f = &sim.fluid;
    let s = &sim.surface;
    let (mut n, mut nk) = (0.0, 0.0);
    let (mut vy, mut rho, mut fs, mut k, mut pw, mut h, mut y) = Default::default();
    let mut fsv = V2::zeros();
    for i in 0..f.len() {
        if !g.holds(f.phase[i], f.block[i]) {
            continue;
        }
        let force = s.accel.get(i).copied().unwrap_or_else(V2::zeros) * f.rho[i];
        n += 1.0;
        vy += f.vel[i].y;
        rho += f.rho[i];
        fs += force.norm();
        fsv += force;
        pw += force.dot(&f.vel[i]);
        h += f.h[i];
        y += f.pos[i].y;
        if matches!(
            s.flag.get(i),
            Some(Interface::Interface | Interface::FreeSurface)
        ) {
            k += s.kappa[i];
            nk += 1.0;
        }
    }
    let per = |x: f64, d: f64| if d > 0.0 { x / d } else { f64::NAN };
    [
        per(vy, n),
        per(rho, n),
        per(fs, n),
        per(fsv.norm(), n),
        per(k, nk),
        per(k, n),
        per(pw, n),
        per(h, n),
        per(y, n),
    ]
}

/// (I_xx − I_yy)/(I_xx + I_yy) of the second moments of the members' volumes about `c`.
fn deformation(sim: &Simulation, member: &[bool], c: V2) -> f64 {
    let f = &sim.fluid;
    let (mut ixx, mut iyy) = (0.0, 0.0);
    for i in (0..f.len()).filter(|&i| member[i]) {
        let (d, v) = (f.pos[i] - c, f.mass[i] / f.rho[i]);
        ixx += v * d.x * d.x;
        iyy += v * d.y * d.y;
    }
    (ixx - iyy) / (ixx + iyy)
}

/// Case B: the smallest 'lb'-'ub' gap in Δx (over the neighbour pairs, looked at from both
/// ends, so it holds whether the lists hold every neighbour or only the later ones; 99
/// beyond their reach), whether they have merged, each bubble's integrity.
fn pair_sample(sim: &Simulation, gas: u8, p: &mut PairProbe, contacts: &Contacts) -> [f64; 4] {
    let f = &sim.fluid;
    let (lb, ub) = p.blocks;
    let nb = sim.fluid_neighbours();
    let gas_block = |k: usize| (f.phase[k] == gas).then_some(f.block[k]);
    let mut gap = f64::INFINITY;
    for i in 0..f.len() {
        let Some(bi) = gas_block(i) else { continue };
        if bi != lb && bi != ub {
            continue;
        }
        for &j in nb.get(i) {
            let j = j as usize;
            let bj = gas_block(j);
            if (bi == lb && bj == Some(ub)) || (bi == ub && bj == Some(lb)) {
                gap = gap.min((f.pos[i] - f.pos[j]).norm() / p.dx);
            }
        }
    }
    let gap = if gap.is_finite() { gap } else { 99.0 };
    if gap < MERGE_GAP && p.merged_at.is_none() {
        p.merged_at = Some(sim.time);
    }
    [
        gap,
        if p.merged_at.is_some() { 1.0 } else { 0.0 },
        contacts.integrity(&block_member(sim, gas, lb)),
        contacts.integrity(&block_member(sim, gas, ub)),
    ]
}
