//! Hydrostatics: a tank at rest holds its water at the hydrostatic pressure with the standard
//! kernels; the paper's kernel settles above it by its gradient's moment deficit.

mod common;

use common::tank;
use solver::scheme::Simulation;

/// Mean relative pressure error per row of particles deeper than a fifth of the column and
/// at least 3h from the side walls: (max over rows, max over particles).
fn hydrostatic_error(sim: &Simulation, depth: f64) -> (f64, f64) {
    let f = &sim.fluid;
    let h = sim.case.numerics.eta * sim.case.numerics.dx;
    let dx = sim.case.numerics.dx;
    let rho0 = 1000.0;
    let g = 9.81;
    // The free surface settles slightly below its initial height: measure it.
    let top = f.pos.iter().map(|p| p.y).fold(f64::MIN, f64::max) + 0.5 * dx;
    let mut rows: std::collections::BTreeMap<i64, (f64, f64, usize)> = Default::default();
    let mut worst_particle: f64 = 0.0;
    for i in 0..f.len() {
        let x = f.pos[i];
        let d = top - x.y;
        if d < 0.2 * depth || x.x < 3.0 * h || x.x > 0.4 - 3.0 * h || x.y < 3.0 * h {
            continue;
        }
        let p_ref = rho0 * g * d;
        worst_particle = worst_particle.max((f.p[i] - p_ref).abs() / p_ref);
        let e = rows.entry((x.y / dx).round() as i64).or_default();
        e.0 += f.p[i];
        e.1 += p_ref;
        e.2 += 1;
    }
    let worst_row = rows
        .values()
        .map(|(p, r, _)| (p - r).abs() / r)
        .fold(0.0, f64::max);
    (worst_row, worst_particle)
}

/// Runs the tank to t = 3 s: (simulation, worst row-mean error, KE samples).
fn settle(kernel: &str, eta: f64) -> (Simulation, f64, Vec<f64>) {
    let case = tank(kernel, eta, 0.01, 3.0);
    let mut sim = Simulation::new(&case).unwrap();
    let mut ke = Vec::new();
    while sim.time < case.time.end {
        sim.step().unwrap_or_else(|e| panic!("{kernel}: {e}"));
        if sim.step % 50 == 0 {
            ke.push(sim.fluid.kinetic_energy());
        }
    }
    let (row, _) = hydrostatic_error(&sim, 0.4);
    (sim, row, ke)
}

/// Standard kernels: the pressure at depth is hydrostatic within 2 %. Wendland C2 runs at
/// h/Δx = 1.5 because at 1.3 its discrete gradient moment on a square lattice is 0.974,
/// which shows up as a 2.7 % steeper pressure gradient (measured).
#[test]
fn hydrostatic_tank_holds_water() {
    for (kernel, eta) in [("wendland_c2", 1.5), ("cubic_spline", 1.3)] {
        let (sim, row, ke) = settle(kernel, eta);
        // No particle crossed a wall or left the box.
        for x in &sim.fluid.pos {
            assert!(
                x.x > 0.0 && x.x < 0.4 && x.y > 0.0,
                "{kernel}: particle at {x:?}"
            );
        }
        println!(
            "{kernel} (h/dx = {eta}): {} particles, {} steps, worst row-mean pressure error {:.3} %",
            sim.n_fluid(),
            sim.step,
            100.0 * row
        );
        assert!(row < 0.02, "{kernel}: row-mean pressure error {row}");
        // Kinetic energy decays: the square lattice rearranges (the peak), then settles.
        let peak = ke.iter().cloned().fold(0.0, f64::max);
        let tail = &ke[ke.len() * 3 / 4..];
        let tail_mean = tail.iter().sum::<f64>() / tail.len() as f64;
        println!("{kernel}: peak KE {peak:.3e} J/m, last-quarter mean {tail_mean:.3e} J/m");
        assert!(
            tail_mean < 0.5 * peak,
            "{kernel}: KE does not decay: {tail_mean} vs {peak}"
        );
    }
}

/// The paper's kernel (Eq. 9) does not vanish at q = 2, so its discrete gradient misses the
/// boundary term: the continuum first moment is 1 − π (2h)² W(2h) = 1 − 30/136 = 0.779 and
/// an SPH pressure gradient built on it is too weak by that factor. In the tank the pressure
/// settles about 1/0.779 − 1 ≈ 28 % above hydrostatic. This test pins that documented
/// behaviour; the tank still holds its water.
#[test]
fn zhang2022_kernel_tank_pressure_is_too_high_by_its_moment_deficit() {
    let (sim, row, _) = settle("zhang2022", 1.3);
    for x in &sim.fluid.pos {
        assert!(x.x > 0.0 && x.x < 0.4 && x.y > 0.0, "particle at {x:?}");
    }
    let f = &sim.fluid;
    let top = f.pos.iter().map(|p| p.y).fold(f64::MIN, f64::max) + 0.005;
    // Mean of p / (ρ0 g d) over the interior below a fifth of the depth.
    let (mut s, mut n) = (0.0, 0);
    for i in 0..f.len() {
        let d = top - f.pos[i].y;
        if d > 0.08 && f.pos[i].x > 0.04 && f.pos[i].x < 0.36 && f.pos[i].y > 0.04 {
            s += f.p[i] / (1000.0 * 9.81 * d);
            n += 1;
        }
    }
    let ratio = s / n as f64;
    println!(
        "zhang2022: mean p / p_hydrostatic = {ratio:.4}, worst row error {:.2} %",
        100.0 * row
    );
    assert!(ratio > 1.15 && ratio < 1.40, "ratio {ratio}");
}
