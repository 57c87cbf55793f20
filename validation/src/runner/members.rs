//! The perturbation of an ensemble's members ([`crate::judge::ensemble`]): member k ≥ 1 starts
//! from positions moved by a seeded, deterministic offset of at most
//! [`crate::judge::ensemble::AMPLITUDE`] Δx.

use crate::judge::ensemble::AMPLITUDE;
use solver::particles::V2;
use solver::scheme::Simulation;

/// SplitMix64 (Steele, Lea & Flood 2014): one well-mixed 64-bit word from a counter.
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A number in [−1, 1) from a word.
fn unit(w: u64) -> f64 {
    (w >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// Moves every fluid particle of member `k` (k ≥ 1) by up to [`AMPLITUDE`] Δx in x and y,
/// each offset a function of (k, the particle's id) alone, so the same member is the same
/// whatever the particles' order; then recomputes the derivatives. Member 0 is left alone.
pub fn perturb(sim: &mut Simulation, k: u64) {
    if k == 0 {
        return;
    }
    let a = AMPLITUDE * sim.case.numerics.dx;
    let f = &mut sim.fluid;
    for (p, &id) in f.pos.iter_mut().zip(&f.id) {
        let seed = splitmix64(k.wrapping_mul(0x1_0000_0001) ^ u64::from(id));
        let (wx, wy) = (splitmix64(seed), splitmix64(seed ^ 0xA5A5_A5A5));
        *p += V2::new(unit(wx), unit(wy)) * a;
    }
    sim.compute_derivatives();
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Member 0 is untouched; member k moves every particle by at most the amplitude, the
    /// same on a rerun, differently from another member.
    #[test]
    fn perturbations_are_small_deterministic_and_differ_between_members() {
        let case = crate::cases::find("still-tank")
            .unwrap()
            .load(crate::cases::Profile::Quick, &[])
            .unwrap()
            .case;
        let base = Simulation::new(&case).unwrap();
        let moved = |k: u64| {
            let mut sim = base.clone();
            perturb(&mut sim, k);
            sim.fluid.pos
        };
        let dx = case.numerics.dx;
        assert_eq!(moved(0), base.fluid.pos);
        let (one, again, two) = (moved(1), moved(1), moved(2));
        assert_eq!(one, again);
        assert_ne!(one, two);
        let largest = one
            .iter()
            .zip(&base.fluid.pos)
            .map(|(a, b)| (a - b).abs().max())
            .fold(0.0, f64::max);
        assert!(
            largest <= AMPLITUDE * dx && largest > 0.5 * AMPLITUDE * dx,
            "{largest}"
        );
    }
}
