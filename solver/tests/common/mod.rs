//! Helpers shared by the integration tests (`mod common;` in each test file that uses them;
//! each test binary uses some of them, so the others are dead code there).
#![allow(dead_code)]

use solver::case::Case;

/// The top-level sections of a case file that the harness (`validation`) owns and the solver
/// does not read (`validation::cases::file::HARNESS_KEYS`).
const HARNESS_SECTIONS: [&str; 7] = [
    "harness", "profiles", "levels", "variants", "derived", "probes", "checks",
];

/// One of the harness's case files (`validation/cases/`) as the solver reads it: its own
/// sections dropped, `sets` applied.
pub fn harness_case(text: &str, file: &str, sets: &[(String, String)]) -> Case {
    let mut tree = solver::case::parse_toml(text, file).unwrap();
    for key in HARNESS_SECTIONS {
        tree.remove(key);
    }
    for (k, v) in sets {
        solver::case::apply_override(&mut tree, k, v).unwrap();
    }
    Case::from_table(tree, file).unwrap()
}
use solver::scheme::Simulation;

/// The bits of every fluid particle's position, velocity and density, in the particles'
/// order: two runs that went the same way give the same vector.
pub fn state_bits(s: &Simulation) -> Vec<u64> {
    let f = &s.fluid;
    f.pos
        .iter()
        .chain(&f.vel)
        .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
        .chain(f.rho.iter().map(|r| r.to_bits()))
        .collect()
}

/// A water tank W x H, water-like (ρ0 = 1000, μ = 1e-3, c0 = 20 m/s ≈ 10 (gH)^(1/2)),
/// walls left, right and bottom, open top, hydrostatic initial state.
pub fn tank(kernel: &str, eta: f64, dx: f64, end: f64) -> Case {
    let text = format!(
        r#"
version = 1
name = "hydrostatic-tank"
domain = {{ min = [0.0, 0.0], max = [0.4, 0.6] }}
walls = {{ sides = ["left", "right", "bottom"], condition = "no_slip" }}
[[phases]]
name = "water"
rho0 = 1000.0
mu = 1.0e-3
eos = {{ p_r = 57142.857142857145, gamma = 7.0, p0 = 0.0 }}
[[blocks]]
phase = "water"
shape = {{ kind = "rectangle", min = [0.0, 0.0], max = [0.4, 0.4] }}
[initial.hydrostatic]
phase = "water"
surface = 0.4
[numerics]
dx = {dx}
kernel = "{kernel}"
eta = {eta}
artificial_viscosity = 0.02
density_diffusion = 0.1
[time]
end = {end}
output_interval = 0.1
step = {{ mode = "adaptive", cfl = 0.25 }}
[physics]
gravity = [0.0, -9.81]
[health]
density_band = 0.1
"#
    );
    Case::from_toml_str(&text, "tank.toml", &[]).expect("valid tank case")
}

pub fn free_block(kernel: &str, viscosity: &str) -> Case {
    free_block_with(kernel, viscosity, "")
}

/// With surface tension the fluid lists are whole (the surface models need them); without,
/// they hold only the later neighbours j > i.
pub fn free_block_with_surface_tension(kernel: &str, viscosity: &str) -> Case {
    free_block_with(
        kernel,
        viscosity,
        "[physics.surface_tension]\nmodel = \"zhang2022\"\nsigma = 0.01\n",
    )
}

pub fn free_block_with(kernel: &str, viscosity: &str, extra: &str) -> Case {
    let text = format!(
        r#"
version = 1
name = "momentum"
domain = {{ min = [-1.0, -1.0], max = [2.0, 2.0] }}
[[phases]]
name = "a"
rho0 = 1.0
mu = 0.05
eos = {{ p_r = 10.0, gamma = 7.0, p0 = 0.0 }}
[[phases]]
name = "b"
rho0 = 0.5
mu = 0.01
eos = {{ p_r = 10.0, gamma = 7.0, p0 = 0.0 }}
[[blocks]]
phase = "a"
shape = {{ kind = "rectangle", min = [0.0, 0.0], max = [1.0, 1.0] }}
cut = [{{ kind = "circle", center = [0.5, 0.5], radius = 0.2 }}]
[[blocks]]
phase = "b"
shape = {{ kind = "circle", center = [0.5, 0.5], radius = 0.2 }}
[numerics]
dx = 0.04
kernel = "{kernel}"
eta = 1.3
smoothing_length = "variable"
viscosity = "{viscosity}"
artificial_viscosity = 0.1
density_diffusion = 0.1
[time]
end = 1.0
output_interval = 1.0
step = {{ mode = "fixed", dt = 1.0e-3 }}
{extra}
"#
    );
    Case::from_toml_str(&text, "momentum.toml", &[]).unwrap()
}

/// A 0.4 m × 0.4 m box of liquid, periodic in x (and in y unless `walls_y`), with a disk of
/// a lighter phase near the left side (the translations below carry it across); `extra`
/// adds keys to `[numerics]` and `physics` to `[physics]`.
pub fn periodic_box(walls_y: bool, physics: &str, extra: &str) -> Case {
    let (walls, periodic) = if walls_y {
        (
            r#"walls = { sides = ["bottom", "top"] }"#,
            r#"[["left", "right"]]"#,
        )
    } else {
        ("", r#"[["left", "right"], ["bottom", "top"]]"#)
    };
    let text = format!(
        r#"
version = 1
name = "periodic"
domain = {{ min = [0.0, 0.0], max = [0.4, 0.4] }}
{walls}
boundaries = {{ periodic = {periodic} }}
[[phases]]
name = "liquid"
rho0 = 1000.0
mu = 0.05
eos = {{ p_r = 2e4, gamma = 7.0 }}
[[phases]]
name = "gas"
rho0 = 500.0
mu = 0.005
eos = {{ p_r = 2e4, gamma = 7.0 }}
[[blocks]]
phase = "liquid"
shape = {{ kind = "rectangle", min = [0.0, 0.0], max = [0.4, 0.4] }}
cut = [{{ kind = "circle", center = [0.1, 0.2], radius = 0.08 }}]
[[blocks]]
phase = "gas"
shape = {{ kind = "circle", center = [0.1, 0.2], radius = 0.08 }}
[numerics]
dx = 0.02
kernel = "wendland_c2"
eta = 1.3
{extra}
[time]
end = 1.0
output_interval = 0.1
step = {{ mode = "adaptive" }}
[physics]
{physics}
"#
    );
    Case::from_toml_str(&text, "periodic.toml", &[]).expect("valid case")
}

/// Hysing et al.'s test case 1 at Δx = 0.05 m (R/Δx = 5): a bubble of ρ 100 in a box of
/// liquid of ρ 1000 started from the liquid's column, surface tension on.
pub fn bubble_box(extra: &str) -> Case {
    let text = format!(
        r#"
version = 1
name = "bubble-box"
domain = {{ min = [0.0, 0.0], max = [1.0, 2.0] }}
walls = {{ sides = ["left", "right", "bottom", "top"], condition = "no_slip", free_slip_sides = ["left", "right"] }}
[[phases]]
name = "liquid"
rho0 = 1000.0
mu = 10.0
eos = {{ p_r = 57142.857142857145, gamma = 7.0, p0 = 1000.0 }}
[[phases]]
name = "gas"
rho0 = 100.0
mu = 1.0
eos = {{ p_r = 22857.142857142857, gamma = 7.0, p0 = 1000.0 }}
[[blocks]]
phase = "liquid"
shape = {{ kind = "rectangle", min = [0.0, 0.0], max = [1.0, 2.0] }}
cut = [{{ kind = "circle", center = [0.5, 0.5], radius = 0.25 }}]
[[blocks]]
phase = "gas"
shape = {{ kind = "circle", center = [0.5, 0.5], radius = 0.25 }}
[initial.hydrostatic]
phase = "liquid"
surface = 2.0
{extra}
[numerics]
dx = 0.05
kernel = "wendland_c2"
eta = 1.5
viscosity = "morris1997"
pressure_form = "hu_adams2006"
[time]
end = 1.0
output_interval = 0.1
step = {{ mode = "adaptive", cfl = 0.25 }}
[physics]
gravity = [0.0, -0.98]
[physics.surface_tension]
model = "zhang2022"
sigma = 24.5
"#
    );
    Case::from_toml_str(&text, "bubble-box.toml", &[]).unwrap()
}
