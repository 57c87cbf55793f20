//! Observers of the surface-tension cases: static Laplace drops (two-phase and free surface)
//! and the paper's square drop (Table 1) and square bubble (Table 2) relaxing to a disk.

use super::{body, Observer, Series};
use crate::metrics::roundness;
use crate::results::{Check, CheckSpec, Expect};
use solver::case::Case;
use solver::particles::V2;
use solver::scheme::Simulation;
use solver::surface::Interface;

/// Mean pressure of `phase` particles with distance to `c` in [r0, r1), at least `wall_gap`
/// from the domain box.
pub(crate) fn mean_pressure(
    sim: &Simulation,
    phase: u8,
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
pub(crate) fn sigma(case: &Case) -> f64 {
    case.physics
        .surface_tension
        .as_ref()
        .map_or(0.0, |s| s.sigma())
}

const ASSUMED: &str = "assumed, not from data: fixed before the first run and never changed after";

/// Static drop: curvature, pressure jump and spurious velocities, averaged over the last
/// 20 % of the run (the drop's capillary oscillation has decayed by then; the average
/// removes what is left).
pub struct Laplace {
    phase: u8,
    dx: f64,
    sigma: f64,
    h: f64,
    two_phase: bool,
    rho0: f64,
}

impl Laplace {
    pub(crate) fn new(case: &Case, phase: u8) -> Self {
        Laplace {
            phase,
            dx: case.numerics.dx,
            sigma: sigma(case),
            h: case.numerics.eta * case.numerics.dx,
            two_phase: case.phases.len() > 1,
            rho0: case.phases[phase as usize].rho0,
        }
    }
}

impl Observer for Laplace {
    fn columns(&self) -> Vec<String> {
        [
            "radius",
            "mean_kappa",
            "band_radius",
            "kappa_spread",
            "pressure_jump",
            "laplace_jump",
            "max_speed",
            "circularity",
            "no_fit",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let f = &sim.fluid;
        let b = body(sim, self.phase);
        let r = (b.area / std::f64::consts::PI).sqrt();
        let (mut k, mut k2, mut band, mut n, mut nofit) = (0.0, 0.0, 0.0, 0usize, 0usize);
        for i in 0..f.len() {
            if f.phase[i] != self.phase {
                continue;
            }
            match sim.surface.flag[i] {
                Interface::Interface | Interface::FreeSurface => {
                    k += sim.surface.kappa[i];
                    k2 += sim.surface.kappa[i].powi(2);
                    band += (f.pos[i] - b.centre).norm();
                    n += 1;
                }
                Interface::NoFit => nofit += 1,
                Interface::Bulk => {}
            }
        }
        let mean = k / n.max(1) as f64;
        let spread = ((k2 / n.max(1) as f64 - mean * mean).max(0.0)).sqrt() / mean;
        let p_in = mean_pressure(sim, self.phase, b.centre, 0.0, r - 3.0 * self.h, 0.0);
        let p_out = if self.two_phase {
            mean_pressure(
                sim,
                1 - self.phase,
                b.centre,
                r + 3.0 * self.h,
                f64::INFINITY,
                3.0 * self.h,
            )
        } else {
            0.0
        };
        let vmax = f.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let round = roundness(&b.boundary, [b.centre.x, b.centre.y], b.area, self.dx);
        vec![
            r,
            mean,
            // No interface particles, no circle: NaN, so the κ check cannot pass against 1/0.
            if n > 0 { band / n as f64 } else { f64::NAN },
            spread,
            p_in - p_out,
            self.sigma / r,
            vmax,
            round.circularity,
            nofit as f64,
        ]
    }

    fn checks(&self, s: &Series) -> Vec<Check> {
        let col = |n: &str| s.column(n).unwrap_or_default();
        let (t, r, k, r_band, dp, vmax) = (
            col("t"),
            col("radius"),
            col("mean_kappa"),
            col("band_radius"),
            col("pressure_jump"),
            col("max_speed"),
        );
        let t_end = t.last().copied().unwrap_or(0.0);
        let tail: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= 0.8 * t_end).collect();
        let mean = |v: &[f64]| tail.iter().map(|&i| v[i]).sum::<f64>() / tail.len().max(1) as f64;
        let max = |v: &[f64]| tail.iter().map(|&i| v[i]).fold(0.0, f64::max);
        let r_end = mean(&r);
        let u_cap = (self.sigma / (self.rho0 * r_end)).sqrt();
        let at = Some(t_end);
        vec![
            Check::from(CheckSpec {
                id: "mean_curvature".into(),
                metric: "mean κ of the drop's interface particles over the last 20 % of the run".into(),
                at,
                value: mean(&k),
                expect: Expect::rel(1.0 / mean(&r_band), 0.10),
                unit: "1/m".into(),
                source: "geometry: κ = 1/r of the circle through those particles (r their mean distance from the drop's centre; the band lies about Δx/2 inside the drop's radius R)".into(),
                basis: "discretisation error measured: lattice drops at R/Δx = 12.5 recover κ within 7.8 % (solver/tests/surface_tension.rs)".into(),
            }),
            Check::from(CheckSpec {
                id: "pressure_jump".into(),
                metric: "mean p inside (r < R − 3h) minus mean p outside (r > R + 3h), last 20 %".into(),
                at,
                value: mean(&dp),
                expect: Expect::rel(self.sigma / r_end, 0.10),
                unit: "Pa".into(),
                source: "Laplace law in 2D: Δp = σ/R".into(),
                basis: ASSUMED.into(),
            }),
            Check::from(CheckSpec {
                id: "spurious_velocity".into(),
                metric: "largest particle speed over the last 20 % of the run".into(),
                at,
                value: max(&vmax),
                expect: Expect::abs(0.0, 0.01 * u_cap),
                unit: "m/s".into(),
                source: "a static drop has no flow; tolerance 1 % of the capillary velocity (σ/(ρR))^(1/2)".into(),
                basis: ASSUMED.into(),
            }),
        ]
    }
}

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
        let round = roundness(&b.boundary, [b.centre.x, b.centre.y], b.area, self.dx);
        let r = round.mean_radius + 0.5 * self.dx; // outermost particles sit Δx/2 inside
        let r_area = (b.area / std::f64::consts::PI).sqrt();
        let p_in = mean_pressure(sim, self.phase, b.centre, 0.0, 0.5 * r, 0.0);
        let p_out = if self.bubble {
            mean_pressure(
                sim,
                1 - self.phase,
                b.centre,
                r + 3.0 * self.h,
                f64::INFINITY,
                3.0 * self.h,
            )
        } else {
            0.0
        };
        let vmax = f.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        vec![
            round.circularity,
            round.radial_deviation,
            r,
            r_area,
            p_in - p_out,
            self.sigma / r,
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
                    metric: "circularity of the bubble boundary at t = 2 s".into(),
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
            metric: format!("circularity of the {what} boundary at the end"),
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
            source: "Laplace law in 2D: Δp = σ/R at the measured radius".into(),
            basis: ASSUMED.into(),
        }));
        out
    }
}

#[cfg(test)]
mod laplace_tests {
    use super::*;

    /// A Laplace series of `rows` samples, each (κ mean, band radius).
    fn series(obs: &Laplace, rows: &[(f64, f64)]) -> Series {
        let mut columns = vec!["t".to_string()];
        columns.extend(obs.columns());
        let at = |name: &str| columns.iter().position(|c| c == name).unwrap();
        let (kk, kb, kr) = (at("mean_kappa"), at("band_radius"), at("radius"));
        let rows = rows
            .iter()
            .enumerate()
            .map(|(i, &(k, band))| {
                let mut row = vec![0.0; columns.len()];
                row[0] = i as f64;
                (row[kk], row[kb], row[kr]) = (k, band, 0.25);
                row
            })
            .collect();
        Series { columns, rows }
    }

    fn kappa_check(obs: &Laplace, rows: &[(f64, f64)]) -> Check {
        let checks = obs.checks(&series(obs, rows));
        checks
            .into_iter()
            .find(|c| c.id == "mean_curvature")
            .unwrap()
    }

    /// κ is judged against the circle of the band, and a run with no interface particles
    /// (no band, NaN) cannot pass against 1/0.
    #[test]
    fn the_curvature_check_reads_the_bands_circle_and_fails_without_a_band() {
        let obs = Laplace {
            phase: 1,
            dx: 0.02,
            sigma: 1.0,
            h: 0.026,
            two_phase: true,
            rho0: 1.0,
        };
        let on_band = kappa_check(&obs, &[(1.0 / 0.24, 0.24); 5]);
        assert!(on_band.pass, "{on_band:?}");
        assert!((on_band.reference - 1.0 / 0.24).abs() < 1e-12);
        let no_band = kappa_check(&obs, &[(0.0, f64::NAN); 5]);
        assert!(!no_band.pass, "{no_band:?}");
    }
}
