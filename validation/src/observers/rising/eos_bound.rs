//! What the equation of state alone gives for a rising bubble's density drop (claims A3 and
//! B1): a bubble in pressure equilibrium with a hydrostatic column of liquid has the gas
//! density of its EOS (Zhang et al. 2022 Eq. 8) at the column's pressure,
//! ρ_g(y) = ρ_g(p_f(H − y)), with p_f(d) the exact hydrostatic pressure of the liquid's EOS at
//! depth d ([`solver::eos::Tait::hydrostatic_pressure`]). Between two heights its mean
//! density then falls by 1 − ρ_g(y₂)/ρ_g(y₁), whatever the surface-tension model does.
//!
//! Units: heights in m, densities in kg/m³.

use solver::case::Case;
use solver::eos::Tait;

/// The hydrostatic column of a case.
#[derive(Debug, Clone, Copy)]
pub(super) struct Column {
    liquid: Tait,
    gas: Tait,
    /// |g|, m/s².
    g: f64,
    /// Height of the column's free surface (p = p0), m.
    surface: f64,
}

impl Column {
    /// The column of a case that starts from `initial.hydrostatic`, none otherwise.
    pub(super) fn of(case: &Case, liquid: usize, gas: usize) -> Option<Column> {
        let hs = case.initial.hydrostatic.as_ref()?;
        let g = case.physics.gravity;
        Some(Column {
            liquid: Tait::from_phase(case.phases.get(liquid)?),
            gas: Tait::from_phase(case.phases.get(gas)?),
            g: (g[0] * g[0] + g[1] * g[1]).sqrt(),
            surface: hs.surface,
        })
    }

    /// Gas density in equilibrium with the column at height `y`, kg/m³.
    pub(super) fn gas_density(&self, y: f64) -> f64 {
        let depth = (self.surface - y).max(0.0);
        self.gas
            .density(self.liquid.hydrostatic_pressure(self.g, depth))
    }

    /// Relative density drop of a bubble moving from height `from` to `to`.
    pub(super) fn drop(&self, from: f64, to: f64) -> f64 {
        1.0 - self.gas_density(to) / self.gas_density(from)
    }

    /// The drop the EOS gives for a run's series of a bubble's mean height `y` and mean
    /// density `rho` up to the sample `end` (included): from its height at the largest mean
    /// density to its height at `end` (the two samples the measured drop
    /// (largest − at the end)/largest is taken at); NaN for an empty series.
    pub(super) fn expected_drop(&self, y: &[f64], rho: &[f64], end: usize) -> f64 {
        let upto = (end + 1).min(rho.len());
        let largest = rho[..upto]
            .iter()
            .enumerate()
            .filter(|(_, r)| r.is_finite())
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, _)| k);
        match (largest, y.get(end)) {
            (Some(k), Some(&at)) => self.drop(y[k], at),
            _ => f64::NAN,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_column() -> Column {
        // The paper's case A: γ = 7, p_r = 1 Pa, p0 = 3.92 Pa, ρ_f = 1, ρ_g = 0.11, 8 m bed.
        let t = |rho0| Tait {
            rho0,
            p_r: 1.0,
            gamma: 7.0,
            p0: 3.92,
        };
        Column {
            liquid: t(1.0),
            gas: t(0.11),
            g: 9.81,
            surface: 8.0,
        }
    }

    #[test]
    fn the_gas_density_follows_the_closed_form_column() {
        // P^(6/7) = 1 + (6/7) ρ g d / p_r at d = 7 m, ρ_g = ρ_g0 P^(1/7).
        let c = paper_column();
        let big_p = (1.0 + 6.0 / 7.0 * 9.81 * 7.0f64).powf(7.0 / 6.0);
        let expect = 0.11 * big_p.powf(1.0 / 7.0);
        assert!((c.gas_density(1.0) - expect).abs() < 1e-12 * expect);
        assert!((c.gas_density(8.0) - 0.11).abs() < 1e-15);
        // The paper's EOS compresses the floor to about twice ρ0.
        assert!((c.gas_density(0.0) / 0.11 - 2.0).abs() < 0.1);
    }

    #[test]
    fn the_expected_drop_is_taken_between_the_largest_and_the_end_sample() {
        let c = paper_column();
        let y = [1.0, 1.5, 4.0, 7.0];
        let rho = [0.2, 0.21, 0.18, 0.15];
        let d = c.expected_drop(&y, &rho, 3);
        assert!((d - c.drop(1.5, 7.0)).abs() < 1e-15);
        assert!((c.expected_drop(&y, &rho, 2) - c.drop(1.5, 4.0)).abs() < 1e-15);
        assert!(d > 0.0 && d < 1.0);
        // A bubble carried from 1 m to the lid of the paper's bed cannot lose more than this.
        assert!(
            (c.drop(1.0, 8.0) - 0.495).abs() < 0.01,
            "{}",
            c.drop(1.0, 8.0)
        );
        assert!(c.expected_drop(&[], &[], 0).is_nan());
    }
}
