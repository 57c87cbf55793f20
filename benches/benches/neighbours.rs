//! Neighbour search: grid build (counting sort) and list construction at N = 1e4, 1e5,
//! 1e6, uniform and clustered, against brute force where it is feasible (N = 1e4). Seeded.
#![allow(missing_docs)]
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use solver::neighbours::{brute_force, grid_neighbours, CellGrid, ChunkedLists};
use solver::particles::V2;

/// N points in the unit square at lattice density (h = 1.3 Δx), uniform or clustered
/// (a quarter of the points in a disk of radius 0.1).
fn points(n: usize, clustered: bool) -> (Vec<V2>, Vec<f64>) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
    let dx = 1.0 / (n as f64).sqrt();
    let pos: Vec<V2> = (0..n)
        .map(|k| {
            if clustered && k % 4 == 0 {
                let (r, t) = (
                    0.1 * rng.gen::<f64>().sqrt(),
                    rng.gen::<f64>() * std::f64::consts::TAU,
                );
                V2::new(0.5 + r * t.cos(), 0.5 + r * t.sin())
            } else {
                V2::new(rng.gen(), rng.gen())
            }
        })
        .collect();
    (pos, vec![1.3 * dx; n])
}

fn search(c: &mut Criterion) {
    let mut g = c.benchmark_group("neighbours");
    g.sample_size(10);
    for &n in &[10_000usize, 100_000, 1_000_000] {
        for clustered in [false, true] {
            let (pos0, h) = points(n, clustered);
            let label = format!("{n}/{}", if clustered { "clustered" } else { "uniform" });
            g.throughput(Throughput::Elements(n as u64));
            let mut grid = CellGrid::new(V2::new(0.0, 0.0), V2::new(1.0, 1.0), 2.0 * h[0]);
            let (mut keys, mut perm) = (Vec::new(), Vec::new());
            g.bench_function(BenchmarkId::new("sort", &label), |b| {
                b.iter(|| grid.sort(&pos0, &mut keys, &mut perm))
            });
            grid.sort(&pos0, &mut keys, &mut perm);
            let pos: Vec<V2> = perm.iter().map(|&k| pos0[k as usize]).collect();
            let mut lists = ChunkedLists::default();
            g.bench_function(BenchmarkId::new("lists", &label), |b| {
                b.iter(|| grid_neighbours(&grid, &pos, &h, &mut lists))
            });
            if n <= 10_000 {
                g.bench_function(BenchmarkId::new("brute_force", &label), |b| {
                    b.iter(|| brute_force(&pos, &h))
                });
            }
        }
    }
    g.finish();
}

criterion_group!(benches, search);
criterion_main!(benches);
