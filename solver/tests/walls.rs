//! Walls do not leak: a jet of water fired at a wall at Mach 0.4 splashes on it and, with the
//! wall guard, no particle passes it, for every wall condition and both integrators.

use solver::case::Case;
use solver::scheme::Simulation;

/// A 0.1 m x 0.1 m block of water moving at `speed` towards the right wall of a closed
/// 0.4 m x 0.3 m box, no gravity, c0 = 20 m/s; `guard`: the wall guard on or off.
fn jet(condition: &str, integrator: &str, speed: f64, guard: bool) -> Case {
    let text = format!(
        r#"
version = 1
name = "jet"
domain = {{ min = [0.0, 0.0], max = [0.4, 0.3] }}
walls = {{ sides = ["left", "right", "bottom", "top"], condition = "{condition}", guard = {guard} }}
[[phases]]
name = "water"
rho0 = 1000.0
mu = 1.0e-3
eos = {{ p_r = 57142.857142857145, gamma = 7.0, p0 = 0.0 }}
[[blocks]]
phase = "water"
shape = {{ kind = "rectangle", min = [0.2, 0.1], max = [0.3, 0.2] }}
velocity = [{speed}, 0.0]
[numerics]
dx = 0.005
kernel = "wendland_c2"
eta = 1.3
artificial_viscosity = 0.1
density_diffusion = 0.1
integrator = "{integrator}"
[time]
end = 0.06
output_interval = 0.01
step = {{ mode = "adaptive", cfl = 0.25 }}
[health]
density_band = 0.9
domain_margin = 0.05
"#
    );
    Case::from_toml_str(&text, "jet.toml", &[]).expect("valid case")
}

/// The guard's rate as a health measure: the same jet stopped once the guard moves more
/// than a set share of the particles per step over its window, with that reason.
#[test]
fn a_run_that_needs_the_guard_too_often_stops_and_says_why() {
    let mut case = jet("free_slip", "symplectic", 8.0, true);
    case.health.guard_rate = 0.002;
    let mut sim = Simulation::new(&case).unwrap();
    let err = loop {
        match sim.step() {
            Ok(_) if sim.time < case.time.end => {}
            Ok(_) => panic!(
                "the jet ran to its end: {} guard events",
                sim.guard_events()
            ),
            Err(e) => break e,
        }
    };
    assert!(
        matches!(
            err.reason,
            solver::error::DivergenceReason::WallGuard { limit, share, .. } if limit == 0.002 && share > limit
        ),
        "{err}"
    );
    assert!(err.to_string().contains("wall guard moved"), "{err}");
    // At the default rate the jet runs to its end (the test above).
    assert_eq!(solver::case::Health::default().guard_rate, 0.05);
}

/// Runs the jet and returns the largest x any particle reached beyond the wall face
/// (x = 0.4), m (negative when none passed), and how often the guard acted.
fn fire(condition: &str, integrator: &str, speed: f64, guard: bool) -> (f64, u64) {
    let mut sim = Simulation::new(&jet(condition, integrator, speed, guard)).unwrap();
    let mut worst = f64::NEG_INFINITY;
    while sim.time < sim.case.time.end {
        sim.step()
            .unwrap_or_else(|e| panic!("{condition}, {integrator}: {e}"));
        let x = sim.fluid.pos.iter().map(|p| p.x).fold(f64::MIN, f64::max);
        worst = worst.max(x - 0.4);
    }
    (worst, sim.guard_events())
}

#[test]
fn a_jet_at_mach_0_4_does_not_pass_the_wall() {
    for condition in ["no_slip", "free_slip"] {
        for integrator in ["verlet", "symplectic"] {
            let (beyond, events) = fire(condition, integrator, 8.0, true);
            let (unguarded, _) = fire(condition, integrator, 8.0, false);
            println!(
                "{condition}, {integrator}: with the guard {beyond:.2e} m from the face ({events} guard events); without it {unguarded:.2e} m"
            );
            assert!(
                beyond <= 0.0,
                "{condition}, {integrator}: a particle passed the wall by {beyond} m"
            );
            // What the dummy particles alone allow: within a tenth of Δx of the face.
            assert!(
                unguarded < 0.1 * 0.005,
                "{condition}, {integrator}: {unguarded} m beyond the face without the guard"
            );
        }
    }
}

/// A fluid at rest with ν = 0.2 m²/s in a closed 1 m box (Δx = 1.25 cm, no gravity, no
/// surface tension) stays at rest with no-slip walls. The ghost velocities of the no-slip
/// walls double the shear across them, so the viscous step limit is halved there
/// (`Settings::viscous_wall_factor`); at the limit of a free-slip box, 0.125 ρh²/μ, the same
/// box (filled as two blocks) lost a corner particle through a wall at t = 0.054 s.
#[test]
fn a_very_viscous_fluid_at_rest_in_a_no_slip_box_stays_at_rest() {
    let case = |condition: &str| {
        let text = format!(
            r#"
version = 1
name = "viscous-box"
domain = {{ min = [0.0, 0.0], max = [1.0, 1.0] }}
walls = {{ sides = ["left", "right", "bottom", "top"], condition = "{condition}" }}
[[phases]]
name = "oil"
rho0 = 1.0
mu = 0.2
eos = {{ p_r = 89.28571428571429, gamma = 7.0, p0 = 20.0 }}
[[blocks]]
phase = "oil"
shape = {{ kind = "rectangle", min = [0.0, 0.0], max = [1.0, 1.0] }}
[numerics]
dx = 0.0125
kernel = "wendland_c2"
eta = 1.5
[time]
end = 0.15
output_interval = 0.05
step = {{ mode = "adaptive" }}
"#
        );
        Case::from_toml_str(&text, "viscous-box.toml", &[]).expect("valid case")
    };
    let free = Simulation::new(&case("free_slip")).unwrap();
    assert_eq!(free.settings.viscous_wall_factor, 1.0);
    let c = case("no_slip");
    let mut sim = Simulation::new(&c).unwrap();
    assert_eq!(sim.settings.viscous_wall_factor, 0.5);
    sim.run_until(c.time.end)
        .unwrap_or_else(|d| panic!("the box at rest diverged: {d}"));
    let vmax = sim.fluid.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
    println!("largest speed after {} steps: {vmax:.2e} m/s", sim.step);
    assert!(vmax < 1e-6, "largest speed {vmax} m/s");
}

#[test]
fn a_moving_wall_carries_its_velocity_and_drags_the_fluid() {
    // A lid-driven box: the top wall slides at 1 m/s; its corner particles (beyond the top
    // and a side at rest) stay at rest, every other top-wall particle moves.
    let mut case = jet("no_slip", "verlet", 0.0, false);
    case.walls
        .velocity
        .insert(solver::case::Side::Top, [1.0, 0.0]);
    case.blocks[0].shape = solver::case::Shape::Rectangle {
        min: [0.0, 0.0],
        max: [0.4, 0.3],
    };
    case.time.end = 0.02;
    let mut sim = Simulation::new(&case).unwrap();
    let w = &sim.walls;
    let (mut moving, mut corner_moving) = (0, 0);
    for k in 0..w.len() {
        let p = w.pos[k];
        let beyond_top = p.y > 0.3;
        let beyond_side = p.x < 0.0 || p.x > 0.4;
        if beyond_top && !beyond_side {
            assert_eq!(
                w.vel[k].as_slice(),
                &[1.0, 0.0],
                "top wall particle at {p:?}"
            );
            moving += 1;
        } else {
            corner_moving += (w.vel[k].norm() != 0.0) as usize;
        }
    }
    assert!(moving > 0);
    assert_eq!(corner_moving, 0, "wall particles at rest elsewhere");
    sim.run_until(case.time.end).unwrap();
    // The layer under the lid moves with it.
    let f = &sim.fluid;
    let (mut top_u, mut n) = (0.0, 0);
    for i in 0..f.len() {
        if f.pos[i].y > 0.3 - 0.005 && (0.05..0.35).contains(&f.pos[i].x) {
            top_u += f.vel[i].x;
            n += 1;
        }
    }
    let top_u = top_u / n as f64;
    assert!(
        top_u > 0.2 && top_u < 1.0,
        "mean u under the lid {top_u} m/s"
    );
}
