//! A square of one fluid inside another relaxing under surface tension to a disk, with a
//! consistent weakly compressible EOS (the rule is in each case file): the drop of Morris
//! (2000) and Adami et al. (2010) at a density ratio of 1, and the paper's square bubble
//! (Section 3.3) at 0.1. At the end the body must be round by its contour (circularity
//! within 1 % of 1), hold the Laplace jump σ/R within 3 %, and have stayed one body. The square
//! bubble runs twice: with the paper's quadratic curve fit and with a circle fit
//! (`curve = "circle"`), so the report shows what the quadratic's curvature bias does to Δp.
//! The paper-parameter square cases (`square-drop`, `square-bubble`) keep their own checks;
//! the claims' checks of a square on the paper's ladders are [`super::square::SquareClaims`]'s.

use super::square::SquareClaims;
use super::Observer;
use crate::probes::body::{body, body_shape, pressure_jump, sigma};
use crate::results::{Check, CheckSpec, Expect, Series};
use solver::case::Case;
use solver::scheme::Simulation;

/// Samples the body's contour circularity, integrity, area radius, pressure jump and the
/// largest speed.
pub struct Rounding {
    phase: u8,
    sigma: f64,
    h: f64,
    claims: SquareClaims,
}

impl Rounding {
    pub(crate) fn new(case: &Case, phase: u8) -> Rounding {
        Rounding {
            phase,
            sigma: sigma(case),
            h: case.numerics.eta * case.numerics.dx,
            claims: SquareClaims::new(case, phase),
        }
    }
}

impl Observer for Rounding {
    fn columns(&self) -> Vec<String> {
        [
            "circularity",
            "integrity",
            "mixing",
            "radius",
            "pressure_jump",
            "max_speed",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        self.claims.sample(sim);
        let b = body(sim, self.phase);
        let shape = body_shape(sim, self.phase);
        let r = b.radius();
        let vmax = sim.fluid.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        vec![
            shape.outline.circularity,
            shape.integrity,
            shape.mixing,
            r,
            pressure_jump(sim, self.phase, b.centre, r, self.h),
            vmax,
        ]
    }

    fn checks(&self, s: &Series) -> Vec<Check> {
        let col = |n: &str| s.column(n).unwrap_or_default();
        let t = col("t");
        let n = t.len();
        let tail = |v: Vec<f64>| -> f64 {
            let k = n - (n / 5).max(1).min(n);
            let v = &v[k..];
            v.iter().sum::<f64>() / v.len() as f64
        };
        if n == 0 {
            return Vec::new();
        }
        let t_end = t[n - 1];
        let r = tail(col("radius"));
        let worst_integrity = col("integrity").into_iter().fold(1.0, f64::min);
        let mut out = self.claims.checks(s);
        out.extend([
            Check::from(CheckSpec {
                id: "circularity@end".into(),
                metric: "contour circularity 2(πA)^½/P of the body at the end".into(),
                at: Some(t_end),
                value: col("circularity")[n - 1],
                expect: Expect::abs(1.0, 0.01),
                unit: "-".into(),
                source: "a body at rest under surface tension alone is a disk (circularity 1)".into(),
                basis: "measurement error: the contour of sampled disks reads 1 within 0.5 % (metrics::contour tests); 1 % leaves the rest for a residual oscillation (a value above 1 is a measurement error of a coarse contour, so it is judged both ways)".into(),
            }),
            Check::from(CheckSpec {
                id: "pressure_jump@end".into(),
                metric: "mean p inside (r < R/2) minus outside (r > R + 3h, 3h from the walls), last 20 % of the run".into(),
                at: Some(t_end),
                value: tail(col("pressure_jump")),
                expect: Expect::rel(self.sigma / r, 0.03),
                unit: "Pa".into(),
                source: "Laplace law in 2D: Δp = σ/R, R from the body's area".into(),
                basis: "discretisation error measured: the two-phase Laplace drops at R/Δx = 12.5 and 25 hold Δp within +2.6 % and −2.4 % (docs/model.md)".into(),
            }),
            Check::from(CheckSpec {
                id: "integrity".into(),
                metric: "smallest share of the body's particles in its largest cluster over the run".into(),
                at: None,
                value: worst_integrity,
                expect: Expect::at_least(crate::metrics::cluster::INTEGRITY_THRESHOLD, 0.0),
                unit: "-".into(),
                source: "the body stays one body".into(),
                basis: "the body-integrity threshold of the harness (metrics::cluster)".into(),
            }),
        ]);
        out
    }

    fn snapshot_times(&self) -> Vec<f64> {
        vec![self.claims.snapshot_time()]
    }

    fn at_time(&mut self, target: f64, sim: &Simulation) {
        self.claims.at_time(target, sim);
    }

    fn checks_before_divergence(&self, s: &Series) -> Vec<Check> {
        self.claims.checks_before_divergence(s)
    }

    fn extra(&self, s: &Series) -> serde_json::Value {
        serde_json::json!({ "measures": self.claims.measured(s).to_json() })
    }

    fn save_state(&self) -> serde_json::Value {
        self.claims.save_state()
    }

    fn load_state(&mut self, state: &serde_json::Value) {
        self.claims.load_state(state);
    }
}
