//! A square of one phase (the paper's square drop, Section 3.2, and square bubble, Section
//! 3.3) relaxing to a disk: roundness over time, the force at the corners at t = 0, the final
//! radius and pressure jump.

use super::{Observer, ASSUMED};
use crate::metrics::radial_profile;
use crate::probes::body::{body, body_shape, pressure_jump, sigma};
use crate::results::{Check, CheckSpec, Expect, Series};
use solver::case::Case;
use solver::particles::V2;
use solver::scheme::Simulation;

/// Relaxation of a square (drop or bubble) to a circle: roundness over time, force at the
/// corners at t = 0, final radius and pressure jump.
pub struct Relaxation {
    phase: u8,
    sigma: f64,
    h: f64,
    dx: f64,
    bubble: bool,
    side: f64,
    corners: Vec<V2>,
    corner_share: Option<f64>,
}

impl Relaxation {
    pub(crate) fn new(case: &Case, phase: u8, bubble: bool) -> Self {
        let b = case
            .blocks
            .iter()
            .find(|b| case.phase_index(&b.phase) == Some(phase as usize))
            .expect("block of the phase");
        let (lo, hi) = b.shape.bounds();
        Relaxation {
            phase,
            sigma: sigma(case),
            h: case.numerics.eta * case.numerics.dx,
            dx: case.numerics.dx,
            bubble,
            side: hi[0] - lo[0],
            corners: vec![
                V2::new(lo[0], lo[1]),
                V2::new(hi[0], lo[1]),
                V2::new(lo[0], hi[1]),
                V2::new(hi[0], hi[1]),
            ],
            corner_share: None,
        }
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
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let f = &sim.fluid;
        if self.corner_share.is_none() {
            // Share of Σ|f_S| carried by particles within 0.2 L of a corner, at t = 0.
            let (mut near, mut all) = (0.0, 0.0);
            for i in 0..f.len() {
                if f.phase[i] != self.phase {
                    continue;
                }
                let fs = f.mass[i] * sim.surface.accel[i].norm();
                all += fs;
                if self
                    .corners
                    .iter()
                    .any(|c| (f.pos[i] - c).norm() < 0.2 * self.side)
                {
                    near += fs;
                }
            }
            self.corner_share = Some(if all > 0.0 { near / all } else { f64::NAN });
        }
        let b = body(sim, self.phase);
        let profile = radial_profile(&b.boundary, [b.centre.x, b.centre.y], self.dx);
        let r = profile.mean_radius + 0.5 * self.dx; // outermost particles sit Δx/2 inside
        let r_area = b.radius();
        let jump = pressure_jump(sim, self.phase, b.centre, r_area, self.h);
        let vmax = f.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        vec![
            body_shape(sim, self.phase).outline.circularity,
            profile.radial_deviation,
            r,
            r_area,
            jump,
            self.sigma / r_area,
            vmax,
        ]
    }

    fn save_state(&self) -> serde_json::Value {
        serde_json::json!({ "corner_share_bits": self.corner_share.map(f64::to_bits) })
    }

    fn load_state(&mut self, state: &serde_json::Value) {
        self.corner_share = state["corner_share_bits"].as_u64().map(f64::from_bits);
    }

    fn snapshot_times(&self) -> Vec<f64> {
        if self.bubble {
            vec![0.05, 0.5, 1.0, 2.0]
        } else {
            vec![1.0, 5.0, 20.0, 150.0]
        }
    }

    fn checks(&self, s: &Series) -> Vec<Check> {
        let col = |n: &str| s.column(n).unwrap_or_default();
        let t = col("t");
        let t_end = t.last().copied().unwrap_or(0.0);
        let last = |n: &str| col(n).last().copied().unwrap_or(f64::NAN);
        let what = if self.bubble { "bubble" } else { "drop" };
        let paper = "Zhang et al. 2022";
        let mut out = Vec::new();
        if !self.bubble {
            out.push(Check::from(CheckSpec {
                id: "corner_force_share@t=0".into(),
                metric: "share of Σ|f_S| on particles within 0.2 L of a corner at t = 0".into(),
                at: Some(0.0),
                value: self.corner_share.unwrap_or(f64::NAN),
                expect: Expect::abs(1.0, 0.10),
                unit: "-".into(),
                source: format!(
                    "{paper} Sec. 3.2 (Fig. 3a): the force is generated only at the four corners"
                ),
                basis: ASSUMED.into(),
            }));
        }
        if self.bubble {
            // The paper: nearly circular by t ≈ 2 s (Fig. 4h).
            if let Some(k) = t.iter().position(|&x| x >= 2.0 - 1e-9) {
                out.push(Check::from(CheckSpec {
                    id: "circularity@t=2".into(),
                    metric: "circularity of the bubble's C = ½ contour at t = 2 s".into(),
                    at: Some(t[k]),
                    value: col("circularity")[k],
                    expect: Expect::abs(1.0, 0.05),
                    unit: "-".into(),
                    source: format!("{paper} Sec. 3.3 (Fig. 4h): nearly circular by t ≈ 2 s"),
                    basis: ASSUMED.into(),
                }));
            }
        }
        out.push(Check::from(CheckSpec {
            id: "circularity@end".into(),
            metric: format!("circularity of the {what}'s C = ½ contour at the end"),
            at: Some(t_end),
            value: last("circularity"),
            expect: Expect::abs(1.0, 0.05),
            unit: "-".into(),
            source: format!("{paper}: the {what} becomes a nearly perfect disk"),
            basis: ASSUMED.into(),
        }));
        out.push(Check::from(CheckSpec {
            id: "radial_deviation@end".into(),
            metric: "std of the boundary particles' radius over its mean, at the end".into(),
            at: Some(t_end),
            value: last("radial_deviation"),
            expect: Expect::abs(0.0, 0.05),
            unit: "-".into(),
            source: format!("{paper}: nearly perfect disk"),
            basis: ASSUMED.into(),
        }));
        out.push(Check::from(CheckSpec {
            id: "radius@end".into(),
            metric: "mean boundary radius + Δx/2 at the end".into(),
            at: Some(t_end),
            value: last("radius"),
            expect: Expect::rel(self.side / std::f64::consts::PI.sqrt(), 0.05),
            unit: "m".into(),
            source: "area conservation: a square of side L becomes a disk of radius L/√π".into(),
            basis: "assumed: weakly compressible SPH conserves area within a few per cent when the density varies by a few per cent".into(),
        }));
        out.push(Check::from(CheckSpec {
            id: "pressure_jump@end".into(),
            metric:
                "mean p inside (r < R/2) minus outside (void: 0; liquid: r > R + 3h), at the end"
                    .into(),
            at: Some(t_end),
            value: last("pressure_jump"),
            expect: Expect::rel(last("laplace_jump"), 0.2),
            unit: "Pa".into(),
            source: "Laplace law in 2D: Δp = σ/R, R the radius (A/π)^½ of the body's area".into(),
            basis: ASSUMED.into(),
        }));
        out
    }
}
