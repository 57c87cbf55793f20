//! Whole steps of the harness's own cases as the standard profile runs them, surface
//! tension on: the Hysing rising bubble at R/Δx = 10 and 20, the paper's rising bubble
//! (case A, 0.11 m) at Δx = 0.1 and 0.05 m, and the static drop at its finest level.
//! `validation bench --case NAME [--set numerics.dx=...]` times the same steps with the
//! share of each stage.
#![allow(missing_docs)]
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use solver::scheme::Simulation;
use validation::cases::{self, Profile};

/// (bench label, registered case, Δx override)
const CASES: &[(&str, &str, Option<&str>)] = &[
    ("hysing-tc1-medium", "hysing-tc1-medium", None),
    ("hysing-tc1-fine", "hysing-tc1-fine", None),
    (
        "rising-bubble-0.11-dx0.1",
        "rising-bubble-0.11",
        Some("0.1"),
    ),
    (
        "rising-bubble-0.11-dx0.05",
        "rising-bubble-0.11",
        Some("0.05"),
    ),
    ("laplace-drop-fine", "laplace-drop-fine", None),
];

fn harness_cases(c: &mut Criterion) {
    let mut g = c.benchmark_group("case");
    g.sample_size(10);
    for (label, name, dx) in CASES {
        let sets: Vec<(String, String)> = dx
            .iter()
            .map(|dx| ("numerics.dx".to_string(), dx.to_string()))
            .collect();
        let case = cases::find(name)
            .expect("registered case")
            .load(Profile::Standard, &sets)
            .expect("case loads")
            .case;
        let mut sim = Simulation::new(&case).expect("case sets up");
        for _ in 0..10 {
            sim.step().expect("warm-up steps");
        }
        g.throughput(Throughput::Elements(sim.n_fluid() as u64));
        g.bench_function(*label, |b| b.iter(|| sim.step().expect("step")));
    }
    g.finish();
}

criterion_group!(benches, harness_cases);
criterion_main!(benches);
