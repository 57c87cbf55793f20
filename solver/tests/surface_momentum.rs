//! Momentum with surface tension: a drop at rest in a fully periodic box (no walls, no
//! gravity), so every other force is a pair force with equal and opposite sides. With each
//! interface's net force removed (`momentum = "conserved"`, the default) the total momentum
//! stays at zero to round-off for every model; each model's force as its paper gives it
//! (`"as_computed"`) does not sum to zero on the discrete interface and the drop gains
//! momentum.

use solver::case::Case;
use solver::scheme::Simulation;

/// The Laplace drop of `validation/cases/laplace-drop.toml` (R = 0.25 m, σ = 1 N/m, equal
/// densities, hexagonal lattice) in a periodic 1 m box, off the lattice's symmetry (so no
/// mirror image cancels a net force), with `model` and `momentum`.
fn periodic_drop(model: &str, momentum: &str) -> Case {
    let curve = if model == "zhang2022" {
        "curve = \"circle\"\n"
    } else {
        ""
    };
    let text = format!(
        r#"
version = 1
name = "periodic-drop"
domain = {{ min = [0.0, 0.0], max = [1.0, 1.0] }}
boundaries = {{ periodic = [["left", "right"], ["bottom", "top"]] }}
[[phases]]
name = "drop"
rho0 = 1.0
mu = 0.05
eos = {{ p_r = 57.142857142857146, gamma = 7.0, p0 = 10.0 }}
[[phases]]
name = "outer"
rho0 = 1.0
mu = 0.05
eos = {{ p_r = 57.142857142857146, gamma = 7.0, p0 = 10.0 }}
[[blocks]]
phase = "outer"
shape = {{ kind = "rectangle", min = [0.0, 0.0], max = [1.0, 1.0] }}
cut = [{{ kind = "circle", center = [0.487, 0.513], radius = 0.25 }}]
[[blocks]]
phase = "drop"
shape = {{ kind = "circle", center = [0.487, 0.513], radius = 0.25 }}
[numerics]
dx = 0.025
lattice = "hexagonal"
kernel = "wendland_c2"
eta = 1.3
density_diffusion = 0.1
[time]
end = 1.0
output_interval = 0.1
step = {{ mode = "adaptive", cfl = 0.25 }}
[physics.surface_tension]
model = "{model}"
sigma = 1.0
momentum = "{momentum}"
{curve}"#
    );
    Case::from_toml_str(&text, "periodic-drop.toml", &[]).expect("valid case")
}

/// |Σ m v| after `steps` steps over Σm (σ/ρR)^½, the momentum the capillary speed gives.
fn momentum_after(model: &str, momentum: &str, steps: usize) -> f64 {
    let mut sim = Simulation::new(&periodic_drop(model, momentum)).unwrap();
    let total_mass: f64 = sim.fluid.mass.iter().sum();
    let scale = total_mass * (1.0f64 / (1.0 * 0.25)).sqrt();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    sim.fluid.momentum().norm() / scale
}

#[test]
fn a_drop_at_rest_in_a_periodic_box_keeps_zero_momentum() {
    for model in ["zhang2022", "morris2000", "adami2010"] {
        let kept = momentum_after(model, "conserved", 200);
        println!("{model}: conserved {kept:.2e}");
        assert!(kept < 1e-12, "{model}: |P| = {kept:e} of Σm (σ/ρR)^½");
    }
}

#[test]
fn the_papers_forces_as_computed_do_not_keep_it() {
    for model in ["zhang2022", "morris2000", "adami2010"] {
        let drift = momentum_after(model, "as_computed", 200);
        println!("{model}: as computed {drift:.2e}");
        assert!(
            drift > 1e-9,
            "{model}: |P| = {drift:e}: the force summed to zero"
        );
    }
}

/// The paper's square drop (Sec. 3.2: 1,600 particles, free surface, its kernel) at t = 0:
/// its four corners carry the force and its flat sides none, yet the sides join the corners
/// into one closed interface, whose net force is zero by symmetry up to the fits' round-off
/// (8e-6 of the largest force here); the correction leaves the corner forces as the model
/// computed them (rather than removing each corner's own, as it would if the corners were
/// interfaces of their own).
#[test]
fn a_symmetric_square_keeps_its_corner_forces() {
    let square = |momentum: &str| {
        let text = format!(
            r#"
version = 1
name = "square-drop"
domain = {{ min = [-1.0, -1.0], max = [2.0, 2.0] }}
[[phases]]
name = "liquid"
rho0 = 1.0
mu = 0.001
eos = {{ p_r = 1.0, gamma = 2.0, p0 = 1.0 }}
[[blocks]]
phase = "liquid"
shape = {{ kind = "rectangle", min = [0.0, 0.0], max = [1.0, 1.0] }}
[numerics]
dx = 0.025
kernel = "zhang2022"
eta = 1.3
[time]
end = 1.0
output_interval = 0.1
step = {{ mode = "fixed", dt = 5e-5 }}
[physics.surface_tension]
model = "zhang2022"
sigma = 10.0
momentum = "{momentum}"
"#
        );
        let case = Case::from_toml_str(&text, "square.toml", &[]).unwrap();
        Simulation::new(&case).unwrap().surface.accel
    };
    let (kept, computed) = (square("conserved"), square("as_computed"));
    let largest = computed.iter().map(|a| a.norm()).fold(0.0, f64::max);
    let moved = kept
        .iter()
        .zip(&computed)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    assert!(largest > 0.0);
    assert!(
        moved < 1e-4 * largest,
        "the correction moved a force by {moved:e} of {largest:e}"
    );
}
