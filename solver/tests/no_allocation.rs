//! After the first steps, a step allocates nothing: every buffer is kept and reused.
//! (`allocation-counter` counts per thread, so the step runs on a one-thread pool that
//! includes the measuring thread.)

mod common;

use solver::scheme::Simulation;

fn count_step_allocations(pool: &rayon::ThreadPool, text: &str, sets: &[(&str, &str)]) -> u64 {
    let o: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let case = common::harness_case(text, "case.toml", &o);
    pool.install(|| {
        let mut sim = Simulation::new(&case).unwrap();
        for _ in 0..20 {
            sim.step().unwrap();
        }
        let info = allocation_counter::measure(|| {
            for _ in 0..20 {
                sim.step().unwrap();
            }
        });
        info.count_total
    })
}

#[test]
fn a_step_allocates_nothing() {
    let wet = include_str!("../../validation/cases/dam-break-wet.toml");
    let drop = include_str!("../../validation/cases/laplace-drop.toml");
    // The test thread is the pool's only worker, so the counter sees all the work.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .use_current_thread()
        .build()
        .unwrap();
    // The counter does see allocations made inside rayon's parallel iterators here.
    let seen = pool.install(|| {
        use rayon::prelude::*;
        allocation_counter::measure(|| {
            let v: Vec<Vec<usize>> = (0..1000).into_par_iter().map(|i| vec![i]).collect();
            std::hint::black_box(v);
        })
        .count_total
    });
    assert!(seen >= 1000, "the counter saw only {seen} allocations");
    let n = count_step_allocations(
        &pool,
        wet,
        &[
            ("numerics.kernel", "wendland_c2"),
            ("numerics.dx", "0.01"),
            ("domain.max[0]", "1.5"),
            ("blocks[1].shape.max[0]", "1.5"),
        ],
    );
    assert_eq!(
        n, 0,
        "dam break (walls, Eq. 5 viscosity, δ-SPH): {n} allocations in 20 steps"
    );
    let n = count_step_allocations(&pool, drop, &[("numerics.dx", "0.04")]);
    assert_eq!(
        n, 0,
        "Laplace drop (two phases, surface tension, walls): {n} allocations in 20 steps"
    );
    let n = count_step_allocations(
        &pool,
        drop,
        &[
            ("numerics.dx", "0.04"),
            ("numerics.smoothing_length", "variable"),
            ("numerics.integrator", "symplectic"),
        ],
    );
    assert_eq!(n, 0, "variable h, symplectic: {n} allocations in 20 steps");
    let n = count_step_allocations(
        &pool,
        wet,
        &[
            ("numerics.kernel", "wendland_c2"),
            ("numerics.dx", "0.01"),
            ("domain.max[0]", "1.5"),
            ("blocks[1].shape.max[0]", "1.5"),
            ("numerics.shifting", "{ velocity_scale = 1.0 }"),
        ],
    );
    assert_eq!(n, 0, "dam break with shifting: {n} allocations in 20 steps");
    // Reused lists (the rows above use the default skin): with a skin of 1 % of 2h several
    // rebuilds happen in the 20 steps, and allocate nothing either.
    let n = count_step_allocations(
        &pool,
        drop,
        &[("numerics.dx", "0.04"), ("numerics.neighbour_skin", "0.01")],
    );
    assert_eq!(n, 0, "reused lists: {n} allocations in 20 steps");
    // And a fresh search at every evaluation.
    let n = count_step_allocations(
        &pool,
        drop,
        &[("numerics.dx", "0.04"), ("numerics.neighbour_skin", "0")],
    );
    assert_eq!(n, 0, "fresh search: {n} allocations in 20 steps");
    // Hysing's bubble: the hydrostatic split and the viscous transpose term.
    let hysing = include_str!("../../validation/cases/hysing-tc1.toml");
    let n = count_step_allocations(&pool, hysing, &[("numerics.dx", "0.05")]);
    assert_eq!(
        n, 0,
        "hysing (split pressure, viscous transpose): {n} allocations in 20 steps"
    );
}
