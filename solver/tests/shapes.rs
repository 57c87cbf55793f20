//! Block shapes fill the lattice: an ellipse claims exactly the lattice points inside it, its
//! count matches its area, and cut out of a rectangle it leaves the complement, so the two
//! blocks together fill the rectangle with no point claimed twice. Initial velocity fields
//! given as expressions of x and y are what each particle starts with, and a block's pressure
//! field replaces the hydrostatic column for that block.

use solver::case::Case;
use solver::scheme::Simulation;

#[test]
fn an_ellipse_and_its_cut_fill_the_box_once() {
    let (a, b, cx, cy, dx) = (0.3, 0.15, 0.5, 0.4, 0.01);
    let text = format!(
        r#"
version = 1
name = "ellipse"
domain = {{ min = [0.0, 0.0], max = [1.0, 0.8] }}
[[phases]]
name = "outer"
rho0 = 1.0
mu = 0.0
eos = {{ p_r = 10.0, gamma = 7.0, p0 = 1.0 }}
[[phases]]
name = "inner"
rho0 = 1.0
mu = 0.0
eos = {{ p_r = 10.0, gamma = 7.0, p0 = 1.0 }}
[[blocks]]
phase = "outer"
shape = {{ kind = "rectangle", min = [0.0, 0.0], max = [1.0, 0.8] }}
cut = [{{ kind = "ellipse", center = [{cx}, {cy}], semi_axes = [{a}, {b}] }}]
[[blocks]]
phase = "inner"
shape = {{ kind = "ellipse", center = [{cx}, {cy}], semi_axes = [{a}, {b}] }}
[numerics]
dx = {dx}
kernel = "wendland_c2"
eta = 1.3
[time]
end = 0.1
output_interval = 0.1
step = {{ mode = "adaptive" }}
"#
    );
    let case = Case::from_toml_str(&text, "ellipse.toml", &[]).expect("valid case");
    let sim = Simulation::new(&case).unwrap();
    let f = &sim.fluid;
    assert_eq!(f.len(), 100 * 80, "the two blocks fill the box once");
    let inside = |p: &solver::particles::V2| {
        let (u, v) = ((p.x - cx) / a, (p.y - cy) / b);
        u * u + v * v < 1.0
    };
    let mut n_inner = 0;
    for (p, &ph) in f.pos.iter().zip(&f.phase) {
        assert_eq!(ph == 1, inside(p), "particle at {p:?} in phase {ph}");
        n_inner += usize::from(ph == 1);
    }
    let area = std::f64::consts::PI * a * b / (dx * dx);
    println!("ellipse: {n_inner} lattice points, area / Δx² = {area:.1}");
    assert!(
        (n_inner as f64 / area - 1.0).abs() < 0.01,
        "{n_inner} vs {area}"
    );
    assert!((case.blocks[1].shape.area() - std::f64::consts::PI * a * b).abs() < 1e-15);
}

/// A Taylor-Green field u = sin(2πx) cos(2πy), v = −cos(2πx) sin(2πy) given as
/// `velocity_field`: every particle starts with the field's value at its position.
#[test]
fn a_velocity_field_is_each_particles_initial_velocity() {
    let text = r#"
version = 1
name = "taylor-green"
domain = { min = [0.0, 0.0], max = [1.0, 1.0] }
[[phases]]
name = "water"
rho0 = 1.0
mu = 0.01
eos = { p_r = 100.0, gamma = 7.0, p0 = 10.0 }
[[blocks]]
phase = "water"
shape = { kind = "rectangle", min = [0.0, 0.0], max = [1.0, 1.0] }
velocity_field = ["sin(2*PI*x)*cos(2*PI*y)", "-cos(2*PI*x)*sin(2*PI*y)"]
[numerics]
dx = 0.02
kernel = "wendland_c2"
eta = 1.3
[time]
end = 0.1
output_interval = 0.1
step = { mode = "adaptive" }
"#;
    let case = Case::from_toml_str(text, "tg.toml", &[]).expect("valid case");
    let sim = Simulation::new(&case).unwrap();
    let tau = 2.0 * std::f64::consts::PI;
    let mut worst: f64 = 0.0;
    for (p, v) in sim.fluid.pos.iter().zip(&sim.fluid.vel) {
        let u = (tau * p.x).sin() * (tau * p.y).cos();
        let w = -(tau * p.x).cos() * (tau * p.y).sin();
        worst = worst.max((v.x - u).abs()).max((v.y - w).abs());
    }
    assert_eq!(sim.fluid.len(), 2500);
    assert!(worst < 1e-14, "largest difference {worst}");
    let back = Case::from_toml_str(&case.to_toml(), "tg.toml", &[]).expect("round trip");
    assert_eq!(back.blocks[0].velocity_field, case.blocks[0].velocity_field);
}

/// The hexagonal lattice over a doubly periodic box (not a whole number of Δx) with a disk
/// cut out: the two blocks fill the box once, the particles carry the box's mass, and every
/// particle, across the periodic sides too, has its six nearest neighbours where the lattice
/// puts them: two at a along its row, four at (a²/4 + b²)^½ in the rows beside it.
#[test]
fn a_hexagonal_lattice_fills_a_periodic_box_with_six_neighbours_each() {
    let text = r#"
version = 1
name = "hexagonal"
domain = { min = [0.0, 0.0], max = [0.6, 0.5] }
[boundaries]
periodic = [["left", "right"], ["bottom", "top"]]
[[phases]]
name = "outer"
rho0 = 2.0
mu = 0.0
eos = { p_r = 10.0, gamma = 7.0, p0 = 1.0 }
[[phases]]
name = "inner"
rho0 = 2.0
mu = 0.0
eos = { p_r = 10.0, gamma = 7.0, p0 = 1.0 }
[[blocks]]
phase = "outer"
shape = { kind = "rectangle", min = [0.0, 0.0], max = [0.6, 0.5] }
cut = [{ kind = "circle", center = [0.3, 0.25], radius = 0.12 }]
[[blocks]]
phase = "inner"
shape = { kind = "circle", center = [0.3, 0.25], radius = 0.12 }
[numerics]
dx = 0.0213
lattice = "hexagonal"
kernel = "wendland_c2"
eta = 1.3
[time]
end = 0.1
output_interval = 0.1
step = { mode = "adaptive" }
"#;
    let case = Case::from_toml_str(text, "hexagonal.toml", &[]).expect("valid case");
    let lattice = solver::setup::lattice::Lattice::of(&case);
    let sim = Simulation::new(&case).unwrap();
    let f = &sim.fluid;
    let (cols, rows) = (0.6 / lattice.a, 0.5 / lattice.b);
    assert_eq!(f.len(), (cols.round() * rows.round()) as usize);
    let mass: f64 = f.mass.iter().sum();
    assert!(
        (mass / (2.0 * 0.6 * 0.5) - 1.0).abs() < 1e-12,
        "mass {mass}"
    );
    let image = |d: f64, len: f64| d - len * (d / len).round();
    let diagonal = (0.5 * lattice.a).hypot(lattice.b);
    for (i, p) in f.pos.iter().enumerate() {
        let mut d: Vec<f64> = f
            .pos
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .map(|(_, q)| image(q.x - p.x, 0.6).hypot(image(q.y - p.y, 0.5)))
            .collect();
        d.sort_by(f64::total_cmp);
        let mut want = [lattice.a, lattice.a, diagonal, diagonal, diagonal, diagonal];
        want.sort_by(f64::total_cmp);
        let at = |r: f64, w: f64| (r / w - 1.0).abs() < 1e-9;
        assert!(
            d[..6].iter().zip(want).all(|(&r, w)| at(r, w)) && d[6] > 1.2 * want[5],
            "particle {i} at {p:?}: nearest {:?}, want {want:?}",
            &d[..7]
        );
    }
}

/// With `[initial.hydrostatic]`, a block that gives its own `pressure_field` (a bubble's gas
/// at the liquid's pressure plus the Laplace jump) takes its pressure from the field, and
/// every other block from the column.
#[test]
fn a_blocks_pressure_field_replaces_the_column_for_that_block_only() {
    let text = r#"
version = 1
name = "bubble"
domain = { min = [0.0, 0.0], max = [1.0, 2.0] }
walls = { sides = ["left", "right", "bottom", "top"], condition = "no_slip" }
[[phases]]
name = "liquid"
rho0 = 1000.0
mu = 10.0
eos = { p_r = 57142.857142857145, gamma = 7.0, p0 = 1000.0 }
[[phases]]
name = "gas"
rho0 = 100.0
mu = 1.0
eos = { p_r = 22857.142857142857, gamma = 7.0, p0 = 1000.0 }
[[blocks]]
phase = "liquid"
shape = { kind = "rectangle", min = [0.0, 0.0], max = [1.0, 2.0] }
cut = [{ kind = "circle", center = [0.5, 0.5], radius = 0.25 }]
[[blocks]]
phase = "gas"
shape = { kind = "circle", center = [0.5, 0.5], radius = 0.25 }
pressure_field = "2570 + 98*(0.5 - y)"
[initial.hydrostatic]
phase = "liquid"
surface = 2.0
[numerics]
dx = 0.05
kernel = "wendland_c2"
eta = 1.5
[time]
end = 0.1
output_interval = 0.1
step = { mode = "adaptive" }
[physics]
gravity = [0.0, -0.98]
"#;
    let case = Case::from_toml_str(text, "bubble.toml", &[]).expect("valid case");
    let sim = Simulation::new(&case).unwrap();
    let f = &sim.fluid;
    let (liquid, gas) = (
        solver::eos::Tait::from_phase(&case.phases[0]),
        solver::eos::Tait::from_phase(&case.phases[1]),
    );
    let (mut n_gas, mut n_liquid) = (0, 0);
    for k in 0..f.len() {
        let y = f.pos[k].y;
        let expected = if f.phase[k] == 1 {
            n_gas += 1;
            gas.density(2570.0 + 98.0 * (0.5 - y))
        } else {
            n_liquid += 1;
            liquid.density(liquid.hydrostatic_pressure(0.98, 2.0 - y))
        };
        assert!(
            (f.rho[k] - expected).abs() < 1e-12 * expected,
            "particle {k} of phase {} at y = {y}: ρ = {} against {expected}",
            f.phase[k],
            f.rho[k]
        );
    }
    assert!(
        n_gas > 50 && n_liquid > 500,
        "{n_gas} gas, {n_liquid} liquid"
    );
}
