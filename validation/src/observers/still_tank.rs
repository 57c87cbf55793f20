//! The still tank: water at rest under gravity between walls, started hydrostatic, must stay
//! so. With the standard kernels it checks walls, EOS and pressure gradient together; with
//! the paper's kernel (Eq. 9) it shows the kernel's gradient deficit (a pressure gradient
//! built on a first moment of 0.78 settles about 30 % above hydrostatic), and with the
//! kernel gradient correction (Bonet & Lok 1999) whether the correction removes it.

use super::Observer;
use crate::results::{Check, CheckSpec, Expect, Series};
use solver::case::Case;
use solver::scheme::Simulation;

/// Samples the mean of p/(ρ0 g d) over the tank's interior and the largest speed.
pub struct StillTank {
    rho0: f64,
    g: f64,
    h: f64,
    x_range: [f64; 2],
    end: f64,
}

impl StillTank {
    /// For a loaded tank case.
    pub fn new(case: &Case) -> StillTank {
        let [gx, gy] = case.physics.gravity;
        StillTank {
            rho0: case.phases[0].rho0,
            g: gx.hypot(gy),
            h: case.numerics.eta * case.numerics.dx,
            x_range: [case.domain.min[0], case.domain.max[0]],
            end: case.time.end,
        }
    }

    /// Mean p/(ρ0 g d) over the particles deeper than a fifth of the column and at least
    /// 3h from the walls, d measured from the free surface (the highest particle plus half
    /// a spacing).
    fn pressure_ratio(&self, sim: &Simulation) -> f64 {
        let f = &sim.fluid;
        let half_dx = 0.5 * sim.case.numerics.dx;
        let top = f.pos.iter().map(|p| p.y).fold(f64::MIN, f64::max) + half_dx;
        let bottom = sim.case.domain.min[1];
        let (lo, hi) = (
            self.x_range[0] + 3.0 * self.h,
            self.x_range[1] - 3.0 * self.h,
        );
        let (mut s, mut n) = (0.0, 0usize);
        for (x, p) in f.pos.iter().zip(&f.p) {
            let d = top - x.y;
            if d > 0.2 * (top - bottom) && x.x > lo && x.x < hi && x.y > bottom + 3.0 * self.h {
                s += p / (self.rho0 * self.g * d);
                n += 1;
            }
        }
        s / n as f64
    }
}

impl Observer for StillTank {
    fn columns(&self) -> Vec<String> {
        vec!["p_over_hydrostatic".into(), "max_speed".into()]
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let vmax = sim.fluid.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
        vec![self.pressure_ratio(sim), vmax]
    }

    fn checks(&self, series: &Series) -> Vec<Check> {
        let t = series.column("t").unwrap_or_default();
        let ratio = series.column("p_over_hydrostatic").unwrap_or_default();
        let (at, value) = match (t.last(), ratio.last()) {
            (Some(&t), Some(&r)) if t >= self.end - 1e-9 => (Some(t), r),
            _ => (t.last().copied(), f64::NAN),
        };
        vec![Check::from(CheckSpec {
            id: "pressure_over_hydrostatic".into(),
            metric: "mean p/(ρ0 g d) below a fifth of the depth, 3h from the walls, at the end".into(),
            at,
            value,
            expect: Expect::rel(1.0, 0.02),
            unit: "1".into(),
            source: "hydrostatics: p = ρ0 g d".into(),
            basis: "discretisation error measured: the same tank at Δx = 1 cm holds 0.73 % (Wendland C2, h/Δx = 1.5) and 0.38 % (cubic spline, h/Δx = 1.3) row by row (solver/tests/hydrostatics.rs, hydrostatic_tank_holds_water)".into(),
        })]
    }
}
