//! The initial pressure's projection on a running [`Simulation`] (`[initial.projection]`):
//! each pass deposits the first accelerations on the grid of [`crate::setup::projection`], adds the
//! correction p′ to every particle's pressure, sets its density and mass through its
//! phase's EOS, and recomputes the rates.

use super::Simulation;
use crate::case::Projection;
use crate::setup::projection::{self, Grid};

impl Simulation {
    /// Runs the passes of `pr` on the state at t = 0 and records the grid divergence of the
    /// acceleration field before each pass and after the last
    /// ([`Simulation::projection_divergence`]).
    pub(super) fn project_initial_pressure(&mut self, pr: &Projection) {
        let d = &self.case.domain;
        let grid = Grid::fitted(d.min, d.max, pr.cell * self.case.numerics.dx);
        for _ in 0..pr.passes {
            let (f, vol) = (&self.fluid, self.volumes());
            let c = projection::correction(&grid, &f.pos, &vol, &f.rho, &f.acc);
            self.projection_divergence.push(c.divergence_rms);
            let shift = if c.enclosed {
                self.mass_keeping_shift(&vol, &c.p)
            } else {
                0.0
            };
            self.add_pressure(&vol, &c.p, shift);
            self.compute_derivatives();
        }
        let (f, vol) = (&self.fluid, self.volumes());
        self.projection_divergence.push(projection::divergence_rms(
            &grid, &f.pos, &vol, &f.rho, &f.acc,
        ));
    }

    /// Each particle's volume m/ρ, m² (its lattice cell's area).
    fn volumes(&self) -> Vec<f64> {
        let f = &self.fluid;
        f.mass.iter().zip(&f.rho).map(|(m, r)| m / r).collect()
    }

    /// The pressure of each particle raised by `dp + shift`, its density and mass (ρ × its
    /// volume) following.
    fn add_pressure(&mut self, vol: &[f64], dp: &[f64], shift: f64) {
        let f = &mut self.fluid;
        for i in 0..f.len() {
            let eos = &self.phases[f.phase[i] as usize].eos;
            let rho = eos.density(eos.pressure(f.rho[i]) + dp[i] + shift);
            f.rho[i] = rho;
            f.rho_prev[i] = rho;
            f.mass[i] = rho * vol[i];
        }
    }

    /// The constant added to every p′ that keeps the fluid's total mass (Newton's method on
    /// Σ V_i ρ_i(p_i + p′_i + C) = M, dρ/dp = 1/c²).
    fn mass_keeping_shift(&self, vol: &[f64], dp: &[f64]) -> f64 {
        let f = &self.fluid;
        let total: f64 = f.mass.iter().sum();
        let mut shift = 0.0;
        for _ in 0..50 {
            let (mut m, mut dm) = (0.0, 0.0);
            for i in 0..f.len() {
                let eos = &self.phases[f.phase[i] as usize].eos;
                let rho = eos.density(eos.pressure(f.rho[i]) + dp[i] + shift);
                let c = eos.sound_speed(rho);
                m += vol[i] * rho;
                dm += vol[i] / (c * c);
            }
            let step = (m - total) / dm;
            shift -= step;
            if (m - total).abs() <= 1e-14 * total {
                break;
            }
        }
        shift
    }
}
