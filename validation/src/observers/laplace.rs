//! A static drop or bubble (the Laplace law): the mean curvature of its interface particles,
//! the pressure jump σ/R, and the spurious speeds, averaged over the last 20 % of the run.

use super::{Observer, ASSUMED};
use crate::probes::body::{body, body_shape, pressure_jump, sigma};
use crate::results::{Check, CheckSpec, Expect, Series};
use solver::case::Case;
use solver::scheme::Simulation;
use solver::surface::Interface;

/// Static drop: curvature, pressure jump and spurious velocities, averaged over the last
/// 20 % of the run (the drop's capillary oscillation has decayed by then; the average
/// removes what is left).
pub struct Laplace {
    phase: u8,
    sigma: f64,
    h: f64,
    rho0: f64,
}

impl Laplace {
    pub(crate) fn new(case: &Case, phase: u8) -> Self {
        Laplace {
            phase,
            sigma: sigma(case),
            h: case.numerics.eta * case.numerics.dx,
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
            "mixing",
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
        let jump = pressure_jump(sim, self.phase, b.centre, r, self.h);
        let vmax = f.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let shape = body_shape(sim, self.phase);
        vec![
            r,
            mean,
            // No interface particles, no circle: NaN, so the κ check cannot pass against 1/0.
            if n > 0 { band / n as f64 } else { f64::NAN },
            spread,
            jump,
            self.sigma / r,
            vmax,
            shape.outline.circularity,
            nofit as f64,
            shape.mixing,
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
                metric: "mean p inside (r < R/2) minus mean p outside (r > R + 3h), last 20 %".into(),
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
            sigma: 1.0,
            h: 0.026,
            rho0: 1.0,
        };
        let on_band = kappa_check(&obs, &[(1.0 / 0.24, 0.24); 5]);
        assert!(on_band.pass, "{on_band:?}");
        assert!((on_band.reference - 1.0 / 0.24).abs() < 1e-12);
        let no_band = kappa_check(&obs, &[(0.0, f64::NAN); 5]);
        assert!(!no_band.pass, "{no_band:?}");
    }
}
