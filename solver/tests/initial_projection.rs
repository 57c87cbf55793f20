//! The initial pressure's projection (`[initial.projection]`, `solver::setup::projection`), by
//! property on whole simulations: in a closed box it keeps the fluid's mass and removes most
//! of the divergence of the first accelerations of a bubble started from the liquid's
//! column; under a free surface it builds a still pool's column from a uniform pressure.

mod common;

use common::bubble_box;
use solver::case::Case;
use solver::scheme::Simulation;

#[test]
fn in_a_closed_box_the_projection_keeps_the_mass_and_removes_the_starts_divergence() {
    let plain = Simulation::new(&bubble_box("")).unwrap();
    let sim = Simulation::new(&bubble_box("[initial.projection]\npasses = 3")).unwrap();
    assert!(plain.projection_divergence.is_empty());
    let d = &sim.projection_divergence;
    assert_eq!(d.len(), 4);
    assert!(d[0] > 1.0, "the start's divergence {d:?}");
    assert!(
        d[3] < 0.25 * d[0],
        "divergence before and after the passes {d:?}"
    );
    let mass = |s: &Simulation| s.fluid.mass.iter().sum::<f64>();
    let (m0, m1) = (mass(&plain), mass(&sim));
    assert!((m1 - m0).abs() < 1e-12 * m0, "mass {m0} before, {m1} after");
    // Positions and velocities are untouched; each particle's density is its pressure's.
    for k in 0..sim.fluid.len() {
        assert_eq!(sim.fluid.vel[k], plain.fluid.vel[k]);
        let ph = &sim.phases[sim.fluid.phase[k] as usize].eos;
        assert!((ph.density(ph.pressure(sim.fluid.rho[k])) / sim.fluid.rho[k] - 1.0).abs() < 1e-12);
    }
    // The gas, which the start accelerates hardest, is where the pressure changed.
    let dp = |phase: u8| {
        let (mut s, mut n) = (0.0, 0);
        let by_id = |s: &Simulation| {
            let mut v = vec![0.0; s.fluid.len()];
            for k in 0..s.fluid.len() {
                v[s.fluid.id[k] as usize] = s.fluid.p[k];
            }
            v
        };
        let (a, b) = (by_id(&plain), by_id(&sim));
        for k in 0..sim.fluid.len() {
            if sim.fluid.phase[k] == phase {
                let id = sim.fluid.id[k] as usize;
                s += (b[id] - a[id]).abs();
                n += 1;
            }
        }
        s / n as f64
    };
    assert!(dp(1) > 0.0 && dp(0) > 0.0);
}

/// A pool of liquid 1 m deep in a 1 m × 2 m box open above it, every particle at p0.
fn pool(extra: &str) -> Case {
    let text = format!(
        r#"
version = 1
name = "pool"
domain = {{ min = [0.0, 0.0], max = [1.0, 2.0] }}
walls = {{ sides = ["left", "right", "bottom"] }}
[[phases]]
name = "liquid"
rho0 = 1000.0
mu = 1.0
eos = {{ p_r = 14285.714285714286, gamma = 7.0, p0 = 0.0 }}
[[blocks]]
phase = "liquid"
shape = {{ kind = "rectangle", min = [0.0, 0.0], max = [1.0, 1.0] }}
{extra}
[numerics]
dx = 0.025
kernel = "wendland_c2"
eta = 1.5
[time]
end = 1.0
output_interval = 0.1
step = {{ mode = "adaptive", cfl = 0.25 }}
[physics]
gravity = [0.0, -9.81]
"#
    );
    Case::from_toml_str(&text, "pool.toml", &[]).unwrap()
}

#[test]
fn under_a_free_surface_the_projection_builds_the_column_from_a_uniform_pressure() {
    let sim = Simulation::new(&pool("[initial.projection]\npasses = 2")).unwrap();
    let (rho_g, depth) = (1000.0 * 9.81, 1.0);
    let (mut s, mut n) = (0.0, 0);
    for k in 0..sim.fluid.len() {
        let y = sim.fluid.pos[k].y;
        // Away from the surface, whose grid cell holds p′ = 0 half a cell above it.
        if y < 0.8 {
            let exact = rho_g * (depth - y);
            s += (sim.fluid.p[k] - exact).powi(2);
            n += 1;
        }
    }
    let rms = (s / n as f64).sqrt();
    assert!(
        rms < 0.03 * rho_g * depth,
        "RMS error of the column {rms} Pa"
    );
    let d = &sim.projection_divergence;
    assert!(
        d[2] < 0.2 * d[0],
        "divergence before and after the passes {d:?}"
    );
}
