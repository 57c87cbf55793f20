//! Divergence: a run that blows up stops with step, time, particle and reason.

mod common;

use common::tank;
use solver::scheme::Simulation;

#[test]
fn a_run_that_blows_up_names_step_time_particle_and_reason() {
    // A fixed step 100x the acoustic limit with a tight density band.
    let mut case = tank("wendland_c2", 1.3, 0.02, 1.0);
    case.time.step = solver::case::StepControl::Fixed { dt: 0.02 };
    let mut sim = Simulation::new(&case).unwrap();
    let err = sim.run_until(1.0).unwrap_err();
    let text = err.to_string();
    assert!(text.starts_with("run diverged at step "), "{text}");
    assert!(text.contains("particle "), "{text}");
    assert!(err.step >= 1 && err.time > 0.0);
    assert!((err.particle as usize) < sim.n_fluid());
}

#[test]
fn a_negative_density_is_a_divergence_even_with_a_wide_band() {
    let mut case = tank("wendland_c2", 1.3, 0.02, 1.0);
    case.health.density_band = 5.0;
    let mut sim = Simulation::new(&case).unwrap();
    sim.fluid.rho[7] = -1.0;
    sim.fluid.rho_prev[7] = -1.0;
    let err = sim.step().unwrap_err();
    assert!(
        matches!(err.reason, solver::error::DivergenceReason::DensityOutOfBand { min, .. } if min == 0.0),
        "{err}"
    );
}
