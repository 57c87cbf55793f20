//! The probes a case file declares (`[[probes]]`, schema in [`super::spec`]), sampled at every
//! output time: over the probe's particles (its phase, its block label, or all the fluid).

use super::spec::{Axis, End, Probe, ProbeKind, Quantity};
use solver::case::Case;
use solver::particles::V2;
use solver::scheme::Simulation;

/// The declared probes of a case, with their selections resolved.
pub struct DeclaredProbes {
    probes: Vec<Probe>,
    /// Per probe: the block indices its label selects (empty when it has none).
    label_blocks: Vec<Vec<u16>>,
    /// Per probe: the phase index it selects.
    phase: Vec<Option<u8>>,
}

impl DeclaredProbes {
    /// The probes of `case` (validated against it).
    pub fn new(case: &Case, probes: &[Probe]) -> DeclaredProbes {
        let label_blocks = probes
            .iter()
            .map(|p| match &p.label {
                Some(l) => (0..case.blocks.len() as u16)
                    .filter(|&b| case.blocks[b as usize].label.as_deref() == Some(l))
                    .collect(),
                None => Vec::new(),
            })
            .collect();
        let phase = probes
            .iter()
            .map(|p| {
                p.phase
                    .as_ref()
                    .and_then(|ph| case.phase_index(ph))
                    .map(|k| k as u8)
            })
            .collect();
        DeclaredProbes {
            probes: probes.to_vec(),
            label_blocks,
            phase,
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.probes.is_empty()
    }

    /// Their columns, in order.
    pub fn columns(&self) -> Vec<String> {
        self.probes.iter().flat_map(Probe::columns).collect()
    }

    /// Every probe's values now, in column order.
    pub fn sample(&self, sim: &Simulation) -> Vec<f64> {
        let mut out = Vec::new();
        for k in 0..self.probes.len() {
            self.sample_probe(k, sim, &mut out);
        }
        out
    }

    /// Whether fluid particle i belongs to probe k's particles.
    fn selects(&self, k: usize, sim: &Simulation, i: usize) -> bool {
        let f = &sim.fluid;
        if let Some(ph) = self.phase[k] {
            return f.phase[i] == ph;
        }
        if self.probes[k].label.is_some() {
            return self.label_blocks[k].contains(&f.block[i]);
        }
        true
    }

    fn sample_probe(&self, k: usize, sim: &Simulation, out: &mut Vec<f64>) {
        let p = &self.probes[k];
        let f = &sim.fluid;
        let sel: Vec<usize> = (0..f.len()).filter(|&i| self.selects(k, sim, i)).collect();
        let vol = |i: usize| f.mass[i] / f.rho[i];
        let stats = || super::body::stats(sim, |i| self.selects(k, sim, i));
        match p.kind {
            ProbeKind::Centroid => {
                let c = stats().centre;
                out.extend([c.x, c.y]);
            }
            ProbeKind::MeanVelocity => {
                let c = stats().velocity;
                out.extend([c.x, c.y]);
            }
            ProbeKind::Area => out.push(stats().area),
            ProbeKind::Circularity => {
                let mut member = vec![false; f.len()];
                for &i in &sel {
                    member[i] = true;
                }
                out.push(super::body::outline(sim, &member).circularity);
            }
            ProbeKind::Field => out.push(field(
                sim,
                p.quantity.expect("validated"),
                V2::from(p.point.expect("validated")),
            )),
            ProbeKind::MaxSpeed => out.push(
                sel.iter()
                    .map(|&i| f.vel[i].norm())
                    .fold(f64::NAN, f64::max),
            ),
            ProbeKind::KineticEnergy => out.push(
                sel.iter()
                    .map(|&i| 0.5 * f.mass[i] * f.vel[i].norm_squared())
                    .sum(),
            ),
            ProbeKind::Deformation => {
                let c = stats().centre;
                let (mut ixx, mut iyy) = (0.0, 0.0);
                for &i in &sel {
                    let d = f.pos[i] - c;
                    ixx += vol(i) * d.x * d.x;
                    iyy += vol(i) * d.y * d.y;
                }
                out.push((ixx - iyy) / (ixx + iyy));
            }
            ProbeKind::Front => {
                let a = match p.axis.expect("validated") {
                    Axis::X => 0,
                    Axis::Y => 1,
                };
                let xs = sel.iter().map(|&i| f.pos[i][a]);
                out.push(match p.end.unwrap_or_default() {
                    End::Max => xs.fold(f64::NAN, f64::max),
                    End::Min => xs.fold(f64::NAN, f64::min),
                });
            }
        }
    }
}

/// A quantity at `x`: Σ_j V_j f_j W_j / Σ_j V_j W_j over the fluid, with the case's kernel
/// at each particle's h and the minimum image on periodic axes; NaN where no particle
/// reaches.
fn field(sim: &Simulation, q: Quantity, x: V2) -> f64 {
    let f = &sim.fluid;
    let per = sim.settings.periodic;
    let value = |i: usize| match q {
        Quantity::U => f.vel[i].x,
        Quantity::V => f.vel[i].y,
        Quantity::Speed => f.vel[i].norm(),
        Quantity::P => f.p[i],
        Quantity::Rho => f.rho[i],
    };
    solver::with_kernel!(sim.kernel(), K => {
        use solver::kernel::Kernel;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..f.len() {
            let r = per.image(x - f.pos[i]).norm();
            if r > 2.0 * f.h[i] {
                continue;
            }
            let w = f.mass[i] / f.rho[i] * K::w(r, f.h[i]);
            num += w * value(i);
            den += w;
        }
        if den > 0.0 { num / den } else { f64::NAN }
    })
}
