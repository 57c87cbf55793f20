//! Determinism: one and two threads give bitwise the same states.

mod common;

use common::{free_block, tank};
use solver::case::Case;
use solver::particles::V2;
use solver::scheme::Simulation;

fn run_with_threads(case: &Case, threads: usize, steps: usize) -> Simulation {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = Simulation::new(case).unwrap();
        for _ in 0..steps {
            sim.step().unwrap();
        }
        sim
    })
}

#[test]
fn one_and_two_threads_give_bitwise_identical_states() {
    for case in [
        // 6,400 and 2,500 particles: several blocks of the symmetric passes.
        tank("zhang2022", 1.3, 0.005, 1.0),
        {
            let mut c = free_block("wendland_c2", "zhang2022");
            c.numerics.dx = 0.02;
            c
        },
    ] {
        let a = run_with_threads(&case, 1, 150);
        let b = run_with_threads(&case, 2, 150);
        assert!(a.pair_blocks() >= 4, "{} blocks only", a.pair_blocks());
        assert_eq!(a.time.to_bits(), b.time.to_bits());
        assert_eq!(a.fluid.id, b.fluid.id);
        let bits = |v: &[V2]| {
            v.iter()
                .flat_map(|x| [x.x.to_bits(), x.y.to_bits()])
                .collect::<Vec<_>>()
        };
        let fbits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.fluid.pos), bits(&b.fluid.pos));
        assert_eq!(bits(&a.fluid.vel), bits(&b.fluid.vel));
        assert_eq!(fbits(&a.fluid.rho), fbits(&b.fluid.rho));
        assert_eq!(fbits(&a.fluid.h), fbits(&b.fluid.h));
    }
}
