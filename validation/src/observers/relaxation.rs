//! A square of one phase (the paper's square drop, Section 3.2, and square bubble, Section
//! 3.3) relaxing to a disk with the paper's parameters: roundness over time, the final radius,
//! radial spread and pressure jump. The claims' checks (the force at the corners at t = 0,
//! the first motion, the roundness) are [`super::square::SquareClaims`]'s.

use super::square::SquareClaims;
use super::{Observer, ASSUMED};
use crate::metrics::radial_profile;
use crate::probes::body::{body, body_shape, pressure_jump, sigma};
use crate::results::{Check, CheckSpec, Expect, Series};
use solver::case::Case;
use solver::scheme::Simulation;

/// Relaxation of a square (drop or bubble) to a circle.
pub struct Relaxation {
    phase: u8,
    sigma: f64,
    h: f64,
    dx: f64,
    bubble: bool,
    claims: SquareClaims,
}

impl Relaxation {
    pub(crate) fn new(case: &Case, phase: u8, bubble: bool) -> Self {
        Relaxation {
            phase,
            sigma: sigma(case),
            h: case.numerics.eta * case.numerics.dx,
            dx: case.numerics.dx,
            bubble,
            claims: SquareClaims::new(case, phase),
        }
    }

    /// This observer's own checks at the end: radial spread, radius, pressure jump.
    fn own_checks(&self, s: &Series) -> Vec<Check> {
        let col = |n: &str| s.column(n).unwrap_or_default();
        let t_end = col("t").last().copied().unwrap_or(0.0);
        let last = |n: &str| col(n).last().copied().unwrap_or(f64::NAN);
        let paper = "Zhang et al. 2022";
        let spec = |id: &str, metric: &str, value: f64, expect, unit: &str, source: String| {
            Check::from(CheckSpec {
                id: id.into(),
                metric: metric.into(),
                at: Some(t_end),
                value,
                expect,
                unit: unit.into(),
                source,
                basis: ASSUMED.into(),
            })
        };
        let mut radius = spec(
            "radius@end",
            "mean boundary radius + Δx/2 at the end",
            last("radius"),
            Expect::rel(
                self.claims.square().side / std::f64::consts::PI.sqrt(),
                0.05,
            ),
            "m",
            "area conservation: a square of side L becomes a disk of radius L/√π".into(),
        );
        radius.basis = "assumed: weakly compressible SPH conserves area within a few per cent when the density varies by a few per cent".into();
        vec![
            spec(
                "radial_deviation@end",
                "std of the boundary particles' radius over its mean, at the end",
                last("radial_deviation"),
                Expect::abs(0.0, 0.05),
                "-",
                format!("{paper}: nearly perfect disk"),
            ),
            radius,
            spec(
                "pressure_jump@end",
                "mean p inside (r < R/2) minus outside (void: 0; liquid: r > R + 3h), at the end",
                last("pressure_jump"),
                Expect::rel(last("laplace_jump"), 0.2),
                "Pa",
                "Laplace law in 2D: Δp = σ/R, R the radius (A/π)^½ of the body's area".into(),
            ),
        ]
    }
}

impl Observer for Relaxation {
    fn columns(&self) -> Vec<String> {
        [
            "circularity",
            "radial_deviation",
            "radius",
            "area_radius",
            "pressure_jump",
            "laplace_jump",
            "max_speed",
            "integrity",
            "mixing",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        self.claims.sample(sim);
        let b = body(sim, self.phase);
        let profile = radial_profile(&b.boundary, [b.centre.x, b.centre.y], self.dx);
        let r = profile.mean_radius + 0.5 * self.dx; // outermost particles sit Δx/2 inside
        let r_area = b.radius();
        let jump = pressure_jump(sim, self.phase, b.centre, r_area, self.h);
        let vmax = sim.fluid.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let shape = body_shape(sim, self.phase);
        vec![
            shape.outline.circularity,
            profile.radial_deviation,
            r,
            r_area,
            jump,
            self.sigma / r_area,
            vmax,
            shape.integrity,
            shape.mixing,
        ]
    }

    fn save_state(&self) -> serde_json::Value {
        self.claims.save_state()
    }

    fn load_state(&mut self, state: &serde_json::Value) {
        self.claims.load_state(state);
    }

    fn snapshot_times(&self) -> Vec<f64> {
        let mut t = if self.bubble {
            vec![0.05, 0.5, 1.0, 2.0]
        } else {
            vec![1.0, 5.0, 20.0, 150.0]
        };
        t.push(self.claims.snapshot_time());
        t
    }

    fn at_time(&mut self, target: f64, sim: &Simulation) {
        self.claims.at_time(target, sim);
    }

    fn checks(&self, s: &Series) -> Vec<Check> {
        let mut out = self.claims.checks(s);
        out.extend(self.own_checks(s));
        out
    }

    fn checks_before_divergence(&self, s: &Series) -> Vec<Check> {
        self.claims.checks_before_divergence(s)
    }

    fn extra(&self, s: &Series) -> serde_json::Value {
        serde_json::json!({ "measures": self.claims.measured(s).to_json() })
    }
}
