//! Equation of state per phase, Zhang et al. 2022 Eq. 8 (Tait form after Vergnaud et al. 2022):
//! p = p_r ((ρ/ρ0)^γ − 1) + p0.
//!
//! Units: p, p_r, p0 in Pa; ρ, ρ0 in kg/m³; sound speed in m/s.

use crate::case::Phase;

/// The EOS of one phase, with its constants pre-computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tait {
    /// Reference density ρ0, kg/m³.
    pub rho0: f64,
    /// Reference pressure p_r, Pa.
    pub p_r: f64,
    /// Exponent γ.
    pub gamma: f64,
    /// Background pressure p0, Pa.
    pub p0: f64,
}

/// Smallest value of (p − p0)/p_r + 1 that [`Tait::density`] accepts; lower pressures are
/// clamped (a wall's extrapolated pressure can be far below any state the fluid reaches).
pub const MIN_RELATIVE_STATE: f64 = 1e-3;

impl Tait {
    /// From a phase of a case file.
    pub fn from_phase(p: &Phase) -> Self {
        Tait {
            rho0: p.rho0,
            p_r: p.eos.p_r,
            gamma: p.eos.gamma,
            p0: p.eos.p0,
        }
    }

    /// (ρ/ρ0)^γ: by repeated multiplication when γ is a whole number up to 16 (γ = 7 in
    /// every case here), within 4 ulp of `powf` for γ = 7
    /// (`ratio_pow_is_within_4_ulp_of_powf`) and cheaper than `powf` (docs/performance.md).
    #[inline(always)]
    fn ratio_pow(&self, rho: f64) -> f64 {
        let x = rho / self.rho0;
        let n = self.gamma as i32;
        if (1..=16).contains(&n) && n as f64 == self.gamma {
            x.powi(n)
        } else {
            x.powf(self.gamma)
        }
    }

    /// Eq. 8 from s = (ρ/ρ0)^γ, Pa.
    #[inline(always)]
    fn pressure_at_ratio(&self, s: f64) -> f64 {
        self.p_r * (s - 1.0) + self.p0
    }

    /// Pressure at density `rho`, Pa.
    #[inline(always)]
    pub fn pressure(&self, rho: f64) -> f64 {
        self.pressure_at_ratio(self.ratio_pow(rho))
    }

    /// Density at pressure `p` (inverse of Eq. 8), kg/m³; clamped at [`MIN_RELATIVE_STATE`].
    #[inline(always)]
    pub fn density(&self, p: f64) -> f64 {
        let s = ((p - self.p0) / self.p_r + 1.0).max(MIN_RELATIVE_STATE);
        self.rho0 * s.powf(1.0 / self.gamma)
    }

    /// Sound speed c = (dp/dρ)^(1/2) at density `rho`, m/s.
    #[inline(always)]
    pub fn sound_speed(&self, rho: f64) -> f64 {
        (self.gamma * self.p_r / self.rho0 * (rho / self.rho0).powf(self.gamma - 1.0))
            .max(0.0)
            .sqrt()
    }

    /// Pressure and sound speed at density `rho` with one power instead of two:
    /// c² = γ p_r (ρ/ρ0)^γ / ρ. Agrees with [`Tait::pressure`] exactly and with
    /// [`Tait::sound_speed`] to rounding.
    #[inline(always)]
    pub fn pressure_and_sound_speed(&self, rho: f64) -> (f64, f64) {
        let s = self.ratio_pow(rho);
        let c = (self.gamma * self.p_r * s / rho).max(0.0).sqrt();
        (self.pressure_at_ratio(s), c)
    }

    /// Pressure at depth `d` below a free surface where p = p0, for a column of this fluid
    /// under gravity `g` (m/s², magnitude), integrating dp/dz = −ρ(p) g exactly:
    /// with P = (p − p0)/p_r + 1, P(d) = (1 + (1 − 1/γ) ρ0 g d / p_r)^(γ/(γ−1)).
    pub fn hydrostatic_pressure(&self, g: f64, d: f64) -> f64 {
        let k = 1.0 - 1.0 / self.gamma;
        let base = 1.0 + k * self.rho0 * g * d / self.p_r;
        let big_p = if (self.gamma - 1.0).abs() < 1e-12 {
            // γ = 1: dP/dd = (ρ0 g / p_r) P gives P = exp(ρ0 g d / p_r).
            (self.rho0 * g * d / self.p_r).exp()
        } else {
            base.max(MIN_RELATIVE_STATE).powf(1.0 / k)
        };
        self.p_r * (big_p - 1.0) + self.p0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn water() -> Tait {
        Tait {
            rho0: 1000.0,
            p_r: 1000.0 * 20.0f64.powi(2) / 7.0,
            gamma: 7.0,
            p0: 0.0,
        }
    }

    #[test]
    fn density_inverts_pressure() {
        let t = Tait {
            p0: 3.92,
            ..water()
        };
        for rho in [950.0, 1000.0, 1013.7, 1100.0] {
            assert!((t.density(t.pressure(rho)) - rho).abs() < 1e-9 * rho);
        }
    }

    #[test]
    fn sound_speed_is_the_derivative() {
        let t = water();
        let rho = 1010.0;
        let e = 1e-4;
        let dp = (t.pressure(rho + e) - t.pressure(rho - e)) / (2.0 * e);
        assert!((t.sound_speed(rho).powi(2) - dp).abs() < 1e-6 * dp);
        assert!((t.sound_speed(1000.0) - 20.0).abs() < 1e-12);
    }

    /// The paper's case-A liquid (p_r = 1 Pa, γ = 7, ρ0 = 1) with background pressure p0.
    fn paper_liquid(p0: f64) -> Tait {
        Tait {
            rho0: 1.0,
            p_r: 1.0,
            gamma: 7.0,
            p0,
        }
    }

    #[test]
    fn ratio_pow_is_within_4_ulp_of_powf() {
        let t = paper_liquid(0.0);
        let n = 200_000;
        let worst = (0..=n)
            .map(|k| {
                let x = 0.3 + 2.7 * k as f64 / n as f64;
                let (a, b) = (t.ratio_pow(x), x.powf(7.0));
                (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
            })
            .max()
            .unwrap();
        assert!(worst <= 4, "{worst} ulp");
    }

    #[test]
    fn pressure_and_sound_speed_agree_with_the_separate_forms() {
        for t in [water(), paper_liquid(3.92)] {
            for x in [0.3, 0.9, 0.999, 1.0, 1.0001, 1.05, 2.0] {
                let rho = x * t.rho0;
                let (p, c) = t.pressure_and_sound_speed(rho);
                assert_eq!(p, t.pressure(rho));
                let c1 = t.sound_speed(rho);
                assert!((c - c1).abs() <= 1e-14 * c1, "{rho}: {c} vs {c1}");
            }
        }
    }

    #[test]
    fn hydrostatic_pressure_solves_the_column() {
        // Paper case A liquid: p_r = 1, γ = 7, strongly compressed at depth.
        let t = paper_liquid(3.92);
        let g = 9.81;
        let n = 200_000;
        let depth = 7.0;
        let mut p = t.p0;
        let dd = depth / n as f64;
        for _ in 0..n {
            // RK2 on dp/dd = ρ(p) g
            let k1 = t.density(p) * g;
            let k2 = t.density(p + 0.5 * dd * k1) * g;
            p += dd * k2;
        }
        let exact = t.hydrostatic_pressure(g, depth);
        assert!((p - exact).abs() < 1e-6 * exact, "{p} vs {exact}");
        // Nearly incompressible water: ρ0 g d.
        let w = water();
        let p1 = w.hydrostatic_pressure(9.81, 0.5);
        assert!((p1 - 1000.0 * 9.81 * 0.5).abs() < 0.01 * p1);
    }
}
