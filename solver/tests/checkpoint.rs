//! Checkpoints: a run written to a checkpoint and resumed goes on bitwise as the run that
//! wrote it (a periodic channel with a moving wall, reused neighbour lists between two
//! rebuilds, a run whose initial pressure was projected).

mod common;

use common::{bubble_box, periodic_box};
use solver::scheme::Simulation;

#[test]
fn a_checkpoint_of_a_periodic_channel_with_a_moving_wall_resumes_bitwise() {
    resumes_bitwise("neighbour_skin = 0.0", false);
}

/// With reused neighbour lists the checkpoint carries their anchors: a run resumed between
/// two rebuilds goes on bitwise as the run that wrote it.
#[test]
fn a_checkpoint_with_reused_neighbour_lists_resumes_bitwise() {
    resumes_bitwise("neighbour_skin = 0.3", true);
}

fn resumes_bitwise(numerics: &str, between_rebuilds: bool) {
    let mut c = periodic_box(
        true,
        r#"surface_tension = { model = "zhang2022", sigma = 0.5 }"#,
        numerics,
    );
    c.walls.velocity.insert(solver::case::Side::Top, [0.5, 0.0]);
    let mut sim = Simulation::new(&c).unwrap();
    for _ in 0..5 {
        sim.step().unwrap();
    }
    if between_rebuilds {
        // Written between rebuilds: the lists of the initial search are still in use.
        assert_eq!(sim.neighbour_rebuilds(), 1);
    }
    let bytes = solver::checkpoint::to_bytes(&sim, b"x");
    for _ in 0..5 {
        sim.step().unwrap();
    }
    let (mut back, extra) = solver::checkpoint::from_bytes(&c, &bytes, "ck").unwrap();
    assert_eq!(extra, b"x");
    for _ in 0..5 {
        back.step().unwrap();
    }
    assert_eq!(common::state_bits(&sim), common::state_bits(&back));
}

/// A checkpoint of a projected run restores the projected state as it was written and does
/// not project again (the restored columns are the run's, not a new start's): the resumed
/// run goes on bitwise as the run that wrote it.
#[test]
fn a_checkpoint_of_a_projected_run_resumes_bitwise_without_projecting_again() {
    let c = bubble_box("[initial.projection]\npasses = 2");
    let mut sim = Simulation::new(&c).unwrap();
    assert_eq!(sim.projection_divergence.len(), 3);
    for _ in 0..3 {
        sim.step().unwrap();
    }
    let bytes = solver::checkpoint::to_bytes(&sim, b"");
    for _ in 0..3 {
        sim.step().unwrap();
    }
    let (mut back, _) = solver::checkpoint::from_bytes(&c, &bytes, "ck").unwrap();
    assert!(back.projection_divergence.is_empty(), "projected again");
    for _ in 0..3 {
        back.step().unwrap();
    }
    assert_eq!(common::state_bits(&sim), common::state_bits(&back));
}
