//! Kernel evaluation throughput: W and ∇W per second for each kernel (∇W both from h and from
//! the precomputed constants of `Kernel::scale`, as the solver's pair loops use it).
#![allow(missing_docs)]
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use solver::kernel::{CubicSpline, Kernel, WendlandC2, Zhang2022};

fn bench_kernel<K: Kernel>(c: &mut Criterion, name: &str) {
    let h = 0.013;
    let rs: Vec<f64> = (0..4096)
        .map(|k| 2.0 * h * (k as f64 + 0.5) / 4096.0)
        .collect();
    let mut g = c.benchmark_group(format!("kernel/{name}"));
    g.throughput(Throughput::Elements(rs.len() as u64));
    g.bench_function("w", |b| {
        b.iter(|| rs.iter().map(|&r| K::w(black_box(r), h)).sum::<f64>())
    });
    g.bench_function("grad", |b| {
        b.iter(|| {
            rs.iter()
                .map(|&r| K::grad_factor(black_box(r), h))
                .sum::<f64>()
        })
    });
    // What the solver's pair loops call: the constants of h computed once per particle.
    let s = K::scale(h);
    g.bench_function("grad_at_scale", |b| {
        b.iter(|| {
            rs.iter()
                .map(|&r| K::grad_factor_at(black_box(r), &s))
                .sum::<f64>()
        })
    });
    g.finish();
}

fn kernels(c: &mut Criterion) {
    bench_kernel::<Zhang2022>(c, "zhang2022");
    bench_kernel::<CubicSpline>(c, "cubic_spline");
    bench_kernel::<WendlandC2>(c, "wendland_c2");
}

criterion_group!(benches, kernels);
criterion_main!(benches);
