//! Whole steps of the wet dam break (Wendland C2, h/Δx = 1.3) at about 30,000 and 300,000
//! particles, and the surface-tension stage on the static two-phase drop and on the Hysing
//! rising bubble (each with and without surface tension).
#![allow(missing_docs)]
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use solver::case::Case;
use solver::scheme::Simulation;

const WET: &str = include_str!("../../validation/cases/dam-break-wet.toml");
const DROP: &str = include_str!("../../validation/cases/laplace-drop.toml");
const BUBBLE: &str = include_str!("../../validation/cases/hysing-tc1.toml");

fn case(text: &str, sets: &[(&str, String)]) -> Case {
    let o: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect();
    validation::cases::file::load(text, "bench.toml", &validation::cases::file::parsed(&o))
        .expect("bench case loads")
        .case
}

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    g.sample_size(10);
    for (label, dx) in [("dam-break-30k", 0.00182), ("dam-break-300k", 0.000576)] {
        let k = case(
            WET,
            &[
                ("numerics.kernel", "wendland_c2".into()),
                ("numerics.dx", dx.to_string()),
                ("domain.max[0]", "1.5".into()),
                ("blocks[1].shape.max[0]", "1.5".into()),
                ("time.step", "{ mode = \"adaptive\", cfl = 0.25 }".into()),
            ],
        );
        let mut sim = Simulation::new(&k).unwrap();
        g.throughput(Throughput::Elements(sim.n_fluid() as u64));
        g.bench_function(label, |b| b.iter(|| sim.step().unwrap()));
    }
    let k = case(DROP, &[("numerics.dx", "0.005".into())]);
    let mut sim = Simulation::new(&k).unwrap();
    g.throughput(Throughput::Elements(sim.n_fluid() as u64));
    g.bench_function("laplace-drop-40k-with-surface-tension", |b| {
        b.iter(|| sim.step().unwrap())
    });
    let mut k = case(DROP, &[("numerics.dx", "0.005".into())]);
    k.physics.surface_tension = None;
    let mut sim = Simulation::new(&k).unwrap();
    g.bench_function("laplace-drop-40k-without-surface-tension", |b| {
        b.iter(|| sim.step().unwrap())
    });
    // The Hysing rising bubble at Δx = 0.0125 m (R/Δx = 20, ~13k particles), the paper's
    // surface-tension model on and off.
    for (label, st) in [
        ("hysing-bubble-13k-with-surface-tension", true),
        ("hysing-bubble-13k-without-surface-tension", false),
    ] {
        let mut k = case(BUBBLE, &[("numerics.dx", "0.0125".into())]);
        if !st {
            k.physics.surface_tension = None;
        }
        let mut sim = Simulation::new(&k).unwrap();
        g.throughput(Throughput::Elements(sim.n_fluid() as u64));
        g.bench_function(label, |b| b.iter(|| sim.step().unwrap()));
    }
    g.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
