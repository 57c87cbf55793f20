//! Physical tests of the solver core (small sizes, run in `cargo test`).

use solver::case::Case;
use solver::kernel::KernelKind;
use solver::particles::V2;
use solver::scheme::Simulation;

/// A water tank W x H, water-like (ρ0 = 1000, μ = 1e-3, c0 = 20 m/s ≈ 10 (gH)^(1/2)),
/// walls left, right and bottom, open top, hydrostatic initial state.
fn tank(kernel: &str, eta: f64, dx: f64, end: f64) -> Case {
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

fn free_block(kernel: &str, viscosity: &str) -> Case {
    free_block_with(kernel, viscosity, "")
}

/// With surface tension the fluid lists are whole (the surface models need them); without,
/// they hold only the later neighbours j > i.
fn free_block_with_surface_tension(kernel: &str, viscosity: &str) -> Case {
    free_block_with(
        kernel,
        viscosity,
        "[physics.surface_tension]\nmodel = \"zhang2022\"\nsigma = 0.01\n",
    )
}

fn free_block_with(kernel: &str, viscosity: &str, extra: &str) -> Case {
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

/// Two phases, random velocities, variable h, every viscous and diffusive term on, no walls
/// and no gravity: pair forces are equal and opposite, so Σ m v stays put to round-off.
#[test]
fn total_momentum_is_conserved_to_round_off() {
    use rand::{Rng, SeedableRng};
    for kernel in KernelKind::ALL {
        for visc in ["zhang2022", "morris1997"] {
            for (integrator, form, corrected, transport) in [
                (
                    "verlet",
                    solver::case::PressureForm::Zhang2022,
                    false,
                    false,
                ),
                (
                    "symplectic",
                    solver::case::PressureForm::Zhang2022,
                    false,
                    false,
                ),
                (
                    "verlet",
                    solver::case::PressureForm::HuAdams2006,
                    false,
                    false,
                ),
                ("verlet", solver::case::PressureForm::Zhang2022, true, false),
                (
                    "verlet",
                    solver::case::PressureForm::HuAdams2006,
                    true,
                    false,
                ),
                (
                    "symplectic",
                    solver::case::PressureForm::HuAdams2006,
                    false,
                    true,
                ),
            ] {
                let mut case = free_block(kernel.name(), visc);
                case.numerics.pressure_form = form;
                // The kernel gradient correction averages L over each pair, keeping the
                // pair terms antisymmetric.
                if corrected {
                    case.numerics.kernel_correction = solver::case::KernelCorrection::BonetLok1999;
                }
                // The symplectic runs also shift particles and use the renormalised δ-SPH:
                // neither acts on the pair forces' antisymmetry.
                // The transport velocity's extra stress is a pair term with equal and
                // opposite sides too (its displacement does not touch the velocities).
                if transport {
                    case.numerics.transport_velocity =
                        Some(toml::from_str::<solver::transport_velocity::Params>("").unwrap());
                } else if integrator == "symplectic" {
                    case.numerics.shifting = Some(solver::scheme::shifting::Params {
                        model: solver::scheme::shifting::Model::Sun2017,
                        velocity_scale: 0.2,
                        tensile_r: 0.2,
                        tensile_n: 4,
                        max_step: 0.1,
                        free_surface_threshold: 0.75,
                        interface: true,
                    });
                    case.numerics.density_diffusion_form =
                        solver::case::DensityDiffusionForm::Antuono2010;
                }
                case.numerics.integrator = match integrator {
                    "verlet" => solver::case::Integrator::Verlet,
                    _ => solver::case::Integrator::Symplectic,
                };
                let mut sim = Simulation::new(&case).unwrap();
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
                for v in sim.fluid.vel.iter_mut() {
                    *v = V2::new(rng.gen_range(-0.2..0.2), rng.gen_range(-0.2..0.2));
                }
                sim.compute_derivatives();
                let p0 = sim.fluid.momentum();
                let scale: f64 = sim
                    .fluid
                    .mass
                    .iter()
                    .zip(&sim.fluid.vel)
                    .map(|(m, v)| m * v.norm())
                    .sum();
                for _ in 0..200 {
                    sim.step().unwrap();
                }
                let dp = (sim.fluid.momentum() - p0).norm();
                println!(
                    "{} / {visc} / {integrator} / {form:?} / corrected {corrected} / transport {transport}: |ΔP| / Σ m|v| = {:.2e}",
                    kernel.name(),
                    dp / scale
                );
                assert!(
                    dp < 1e-12 * scale,
                    "{} / {visc} / {integrator}: ΔP = {dp:e}",
                    kernel.name()
                );
            }
        }
    }
}

/// The free block at Δx = 0.02 m (2,500 particles) with the Eq. 5 viscosity: whole lists
/// (with surface tension) or the later neighbours only, variable or fixed h.
fn lists_block(kernel: KernelKind, variable: bool, whole: bool) -> Case {
    let mut case = if whole {
        free_block_with_surface_tension(kernel.name(), "zhang2022")
    } else {
        free_block(kernel.name(), "zhang2022")
    };
    case.numerics.dx = 0.02;
    if !variable {
        case.numerics.smoothing_length = solver::case::SmoothingLength::Fixed;
    }
    case
}

/// The neighbour search is also the strain-rate pass (each pair once, scattered to both
/// sides) and stores ∇W_ij/r_ij per pair: its lists must equal brute force (only the later
/// neighbours without surface tension, all with it), its values the kernel, and its strain
/// rate the Eq. 5 sum written out directly, for every kernel, with fixed and variable h;
/// 2,500 particles, so the pass runs in several blocks.
#[test]
fn fused_search_equals_brute_force_and_the_kernel() {
    use rand::{Rng, SeedableRng};
    for kernel in KernelKind::ALL {
        for (variable, whole) in [(false, false), (true, false), (false, true), (true, true)] {
            let case = lists_block(kernel, variable, whole);
            let mut sim = Simulation::new(&case).unwrap();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
            for v in sim.fluid.vel.iter_mut() {
                *v = V2::new(rng.gen_range(-0.2..0.2), rng.gen_range(-0.2..0.2));
            }
            for _ in 0..5 {
                sim.step().unwrap();
            }
            let f = &sim.fluid;
            assert!(sim.pair_blocks() >= 4, "{} blocks only", sim.pair_blocks());
            let oracle = solver::neighbours::brute_force(&f.pos, &f.h);
            let nb = sim.fluid_neighbours();
            assert_eq!(nb.later_only(), !whole);
            let scale = kernel.grad_factor(f.h[0], f.h[0]).abs();
            let mut pairs = 0;
            for i in 0..f.len() {
                let (js, vals) = nb.get_with(i);
                assert!(
                    js.windows(2).all(|w| w[0] < w[1]),
                    "list of {i} not increasing"
                );
                let want_js: Vec<u32> = oracle[i]
                    .iter()
                    .copied()
                    .filter(|&j| whole || j as usize > i)
                    .collect();
                assert_eq!(
                    js,
                    &want_js[..],
                    "{kernel:?} variable h {variable} whole {whole}: particle {i}"
                );
                for (&j, &val) in js.iter().zip(vals) {
                    let j = j as usize;
                    let rij = f.pos[i] - f.pos[j];
                    let want = kernel.grad_factor(rij.norm(), 0.5 * (f.h[i] + f.h[j]));
                    assert!(
                        (val - want).abs() <= 1e-12 * (want.abs() + scale),
                        "{kernel:?}: pair ({i}, {j}) {val} vs {want}"
                    );
                }
                let (mut e, mut size) = ([0.0; 3], 0.0);
                for &j in &oracle[i] {
                    let j = j as usize;
                    let rij = f.pos[i] - f.pos[j];
                    let w = kernel.grad_factor(rij.norm(), 0.5 * (f.h[i] + f.h[j]));
                    let (gw, v, vol) = (rij * w, f.vel[j] - f.vel[i], f.mass[j] / f.rho[j]);
                    let d = v.dot(&gw);
                    let t = [
                        vol * (2.0 * v.x * gw.x - (2.0 / 3.0) * d),
                        vol * (v.x * gw.y + v.y * gw.x),
                        vol * (2.0 * v.y * gw.y - (2.0 / 3.0) * d),
                    ];
                    for k in 0..3 {
                        e[k] += t[k];
                        size += t[k].abs();
                    }
                    pairs += 1;
                }
                for k in 0..3 {
                    assert!(
                        (f.strain[i][k] - e[k]).abs() <= 1e-12 * size.max(1e-300),
                        "{kernel:?} variable h {variable}: strain of {i}[{k}] {} vs {}",
                        f.strain[i][k],
                        e[k]
                    );
                }
            }
            assert!(pairs > 10 * f.len(), "only {pairs} pairs");
        }
    }
}

/// Where each list passes its own particle, as the search notes it: the later neighbours
/// that [`ChunkedLists::later_with`] gives (what the symmetric force pass reads) are the
/// suffix with j > i, found here by bisection, with their values; for whole and half lists,
/// fixed and variable h, with and without reused lists, before and after particles move.
///
/// [`ChunkedLists::later_with`]: solver::neighbours::ChunkedLists::later_with
#[test]
fn the_noted_split_of_each_list_is_where_it_passes_its_particle() {
    use rand::{Rng, SeedableRng};
    for (variable, whole) in [(false, false), (true, false), (false, true), (true, true)] {
        for skin in [0.0, 0.3] {
            let mut case = lists_block(KernelKind::WendlandC2, variable, whole);
            case.numerics.neighbour_skin = skin;
            let mut sim = Simulation::new(&case).unwrap();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
            for v in sim.fluid.vel.iter_mut() {
                *v = V2::new(rng.gen_range(-0.5..0.5), rng.gen_range(-0.5..0.5));
            }
            for step in 0..12 {
                let nb = sim.fluid_neighbours();
                for i in 0..sim.n_fluid() {
                    let (js, vals) = nb.get_with(i);
                    let k = js.partition_point(|&j| (j as usize) < i);
                    let (later, later_vals) = nb.later_with(i);
                    let what = format!("variable {variable}, whole {whole}, skin {skin}, step {step}, particle {i}");
                    assert_eq!(later, &js[k..], "{what}");
                    assert_eq!(later_vals, &vals[k..], "{what}");
                }
                sim.step().unwrap();
            }
        }
    }
}

/// Reused lists (`numerics.neighbour_skin`): at every step, between and across rebuilds,
/// the filtered lists equal brute force at the current positions (whole lists and the later
/// neighbours only, fixed and variable h), with the kernel's values; the rates stay within
/// round-off of a fresh search at every evaluation; and the lists were indeed reused.
#[test]
fn reused_lists_equal_brute_force_while_the_particles_move() {
    use rand::{Rng, SeedableRng};
    let kernel = KernelKind::WendlandC2;
    for (variable, whole) in [(false, false), (true, false), (false, true), (true, true)] {
        let mut case = lists_block(kernel, variable, whole);
        let mut fresh = case.clone();
        fresh.numerics.neighbour_skin = 0.0;
        case.numerics.neighbour_skin = 0.3;
        let mut sim = Simulation::new(&case).unwrap();
        let mut reference = Simulation::new(&fresh).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for k in 0..sim.fluid.len() {
            let v = V2::new(rng.gen_range(-0.5..0.5), rng.gen_range(-0.5..0.5));
            sim.fluid.vel[k] = v;
            reference.fluid.vel[k] = v;
        }
        let steps = 40;
        for step in 0..steps {
            sim.step().unwrap();
            reference.step().unwrap();
            let f = &sim.fluid;
            let oracle = solver::neighbours::brute_force(&f.pos, &f.h);
            let nb = sim.fluid_neighbours();
            for i in 0..f.len() {
                let (js, vals) = nb.get_with(i);
                let want: Vec<u32> = oracle[i]
                    .iter()
                    .copied()
                    .filter(|&j| whole || j as usize > i)
                    .collect();
                assert_eq!(js, &want[..], "step {step}, particle {i}");
                for (&j, &val) in js.iter().zip(vals) {
                    let r = (f.pos[i] - f.pos[j as usize]).norm();
                    let w = kernel.grad_factor(r, 0.5 * (f.h[i] + f.h[j as usize]));
                    assert!((val - w).abs() <= 1e-12 * w.abs().max(1e-300) + 1e-9);
                }
            }
        }
        // The particle orders differ (the reference re-sorts at every evaluation): compare
        // by id.
        let (worst, scale) =
            largest_difference(&accelerations_by_id(&sim), &accelerations_by_id(&reference));
        let rebuilds = sim.neighbour_rebuilds();
        println!(
            "variable h {variable}, whole {whole}: {rebuilds} rebuilds in {steps} steps, \
             largest acceleration difference {:.2e} of the largest",
            worst / scale
        );
        assert!(
            worst <= 1e-8 * scale,
            "accelerations differ by {worst} of {scale}"
        );
        assert!(
            rebuilds >= 2 && rebuilds < steps as u64 / 2,
            "{rebuilds} rebuilds in {steps} steps"
        );
    }
}

/// The fluid's accelerations indexed by particle id.
fn accelerations_by_id(sim: &Simulation) -> Vec<V2> {
    let mut a = vec![V2::zeros(); sim.fluid.len()];
    for (k, &id) in sim.fluid.id.iter().enumerate() {
        a[id as usize] = sim.fluid.acc[k];
    }
    a
}

/// (largest |a − b|, largest |b|).
fn largest_difference(a: &[V2], b: &[V2]) -> (f64, f64) {
    let scale = b.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let worst = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max);
    (worst, scale)
}

/// Reused lists next to walls: a dam break's rates (wall pressure extrapolation, the walls'
/// share of every sum) stay within round-off of a fresh search at every evaluation, by
/// particle id, with both integrators.
#[test]
fn reused_lists_keep_the_walls_rates() {
    let text = include_str!("../../validation/cases/dam-break-wet.toml");
    for integrator in ["verlet", "symplectic"] {
        let run = |skin: &str| {
            let sets = [
                ("numerics.dx".to_string(), "0.02".to_string()),
                ("numerics.kernel".to_string(), "wendland_c2".to_string()),
                ("numerics.integrator".to_string(), integrator.to_string()),
                ("numerics.neighbour_skin".to_string(), skin.to_string()),
            ];
            let case = Case::from_toml_str(text, "dam-break-wet.toml", &sets).unwrap();
            let mut sim = Simulation::new(&case).unwrap();
            for _ in 0..400 {
                sim.step().unwrap();
            }
            (accelerations_by_id(&sim), sim.neighbour_rebuilds())
        };
        let ((a, rebuilds), (b, _)) = (run("0.1"), run("0"));
        let (worst, scale) = largest_difference(&a, &b);
        println!(
            "{integrator}: {rebuilds} rebuilds in 400 steps, largest acceleration difference \
             {:.2e} of the largest",
            worst / scale
        );
        assert!(worst <= 1e-8 * scale, "{integrator}: {worst} of {scale}");
        assert!(
            (2..200).contains(&rebuilds),
            "{integrator}: {rebuilds} rebuilds in 400 steps"
        );
    }
}

/// The symmetric force pass (each fluid pair once, scattered to both sides) against Eqs.
/// 4-5 written out one particle at a time, with every term on: two phases, random
/// velocities and densities, gravity (for the δ-SPH hydrostatic part), both pressure forms,
/// both viscous models, fixed and variable h, every kernel, and with surface tension (whole
/// neighbour lists) and without (later neighbours only); 2,500 particles, so the pass runs
/// in several blocks.
#[test]
fn symmetric_forces_equal_the_equations_written_out() {
    use rand::{Rng, SeedableRng};
    use solver::case::{PressureForm, SmoothingLength};
    for kernel in KernelKind::ALL {
        for visc in ["zhang2022", "morris1997"] {
            for form in [PressureForm::Zhang2022, PressureForm::HuAdams2006] {
                for (variable, whole) in
                    [(false, false), (true, false), (false, true), (true, true)]
                {
                    let mut case = if whole {
                        free_block_with_surface_tension(kernel.name(), visc)
                    } else {
                        free_block(kernel.name(), visc)
                    };
                    case.numerics.dx = 0.02;
                    case.numerics.pressure_form = form;
                    case.physics.gravity = [0.0, -9.81];
                    if !variable {
                        case.numerics.smoothing_length = SmoothingLength::Fixed;
                    }
                    let mut sim = Simulation::new(&case).unwrap();
                    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
                    for (v, r) in sim.fluid.vel.iter_mut().zip(sim.fluid.rho.iter_mut()) {
                        *v = V2::new(rng.gen_range(-0.2..0.2), rng.gen_range(-0.2..0.2));
                        *r *= 1.0 + rng.gen_range(-0.01..0.01);
                    }
                    sim.compute_derivatives();
                    let f = &sim.fluid;
                    let (alpha, delta) = (
                        case.numerics.artificial_viscosity,
                        case.numerics.density_diffusion,
                    );
                    let g = V2::from(case.physics.gravity);
                    let zv = visc == "zhang2022";
                    let oracle = solver::neighbours::brute_force(&f.pos, &f.h);
                    assert!(sim.pair_blocks() >= 4, "{} blocks only", sim.pair_blocks());
                    for i in 0..f.len() {
                        let ph_i = &sim.phases[f.phase[i] as usize];
                        let tau = |k: usize| {
                            let mu = sim.phases[f.phase[k] as usize].mu;
                            f.strain[k].map(|e| mu * e / (f.rho[k] * f.rho[k]))
                        };
                        let (mut a, mut d, mut diff) = (V2::zeros(), 0.0, 0.0);
                        // Σ of the magnitudes of the terms: the scale of round-off.
                        let (mut size, mut d_size, mut diff_size) = (0.0, 0.0, 0.0);
                        for &j in &oracle[i] {
                            let j = j as usize;
                            let ph_j = &sim.phases[f.phase[j] as usize];
                            let r = f.pos[i] - f.pos[j];
                            let hij = 0.5 * (f.h[i] + f.h[j]);
                            let gw = r * kernel.grad_factor(r.norm(), hij);
                            let v = f.vel[i] - f.vel[j];
                            let (mj, vj) = (f.mass[j], f.mass[j] / f.rho[j]);
                            let den = r.norm_squared() + 0.01 * hij * hij;
                            d += vj * v.dot(&gw);
                            d_size += (vj * v.dot(&gw)).abs();
                            let mut t = match form {
                                PressureForm::Zhang2022 => {
                                    -mj * (f.p[i] / (f.rho[i] * f.rho[i])
                                        + f.p[j] / (f.rho[j] * f.rho[j]))
                                        * gw
                                }
                                PressureForm::HuAdams2006 => {
                                    let vi = f.mass[i] / f.rho[i];
                                    let pij = (f.rho[j] * f.p[i] + f.rho[i] * f.p[j])
                                        / (f.rho[i] + f.rho[j]);
                                    -(vi * vi + vj * vj) * pij / f.mass[i] * gw
                                }
                            };
                            if v.dot(&r) < 0.0 {
                                let mu_ij = hij * v.dot(&r) / den;
                                let c_ij =
                                    0.5 * (sim.derived.sound_speed[i] + sim.derived.sound_speed[j]);
                                let pi_ij = -alpha * c_ij * mu_ij / (0.5 * (f.rho[i] + f.rho[j]));
                                t -= mj * pi_ij * gw;
                            }
                            if zv {
                                let (ti, tj) = (tau(i), tau(j));
                                let s = [ti[0] + tj[0], ti[1] + tj[1], ti[2] + tj[2]];
                                t += mj
                                    * V2::new(s[0] * gw.x + s[1] * gw.y, s[1] * gw.x + s[2] * gw.y);
                            } else {
                                t += mj * (ph_i.mu + ph_j.mu) / (f.rho[i] * f.rho[j]) * r.dot(&gw)
                                    / den
                                    * v;
                            }
                            a += t;
                            size += t.norm();
                            if f.phase[i] == f.phase[j] {
                                let rho_h = ph_i.hydro_k * g.dot(&(f.pos[j] - f.pos[i]));
                                let psi =
                                    vj * 2.0 * (f.rho[j] - f.rho[i] - rho_h) * (-r.dot(&gw)) / den;
                                diff += psi;
                                diff_size += psi.abs();
                            }
                        }
                        a += g;
                        if whole {
                            a += sim.surface.accel[i];
                            size += sim.surface.accel[i].norm();
                        }
                        let k_diff = delta * f.h[i] * ph_i.c0;
                        let drho = f.rho[i] * d + k_diff * diff;
                        let drho_size = f.rho[i] * d_size + k_diff * diff_size;
                        let what = format!(
                            "{kernel:?} {visc} {form:?} variable h {variable} whole lists {whole}: particle {i}"
                        );
                        assert!(
                            (f.acc[i] - a).norm() <= 1e-10 * (size + g.norm()),
                            "{what}: a {} vs {a}",
                            f.acc[i]
                        );
                        assert!(
                            (f.drho[i] - drho).abs() <= 1e-10 * drho_size,
                            "{what}: dρ/dt {} vs {drho}",
                            f.drho[i]
                        );
                    }
                }
            }
        }
    }
}

fn run_with_threads(case: &Case, threads: usize, steps: usize) -> Simulation {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = Simulation::new(case).unwrap();
        for _ in 0..steps {
            sim.step().unwrap();
        }
        sim
    })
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

#[test]
fn one_and_two_threads_give_bitwise_identical_states() {
    for case in [
        // 6,400 and 2,500 particles: several blocks of the symmetric passes.
        tank("zhang2022", 1.3, 0.005, 1.0),
        {
            let mut c = free_block("wendland_c2", "zhang2022");
            c.numerics.dx = 0.02;
            c
        },
    ] {
        let a = run_with_threads(&case, 1, 150);
        let b = run_with_threads(&case, 2, 150);
        assert!(a.pair_blocks() >= 4, "{} blocks only", a.pair_blocks());
        assert_eq!(a.time.to_bits(), b.time.to_bits());
        assert_eq!(a.fluid.id, b.fluid.id);
        let bits = |v: &[V2]| {
            v.iter()
                .flat_map(|x| [x.x.to_bits(), x.y.to_bits()])
                .collect::<Vec<_>>()
        };
        let fbits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.fluid.pos), bits(&b.fluid.pos));
        assert_eq!(bits(&a.fluid.vel), bits(&b.fluid.vel));
        assert_eq!(fbits(&a.fluid.rho), fbits(&b.fluid.rho));
        assert_eq!(fbits(&a.fluid.h), fbits(&b.fluid.h));
    }
}

#[test]
fn a_run_that_blows_up_names_step_time_particle_and_reason() {
    // A fixed step 100x the acoustic limit with a tight density band.
    let mut case = tank("wendland_c2", 1.3, 0.02, 1.0);
    case.time.step = solver::case::StepControl::Fixed { dt: 0.02 };
    let mut sim = Simulation::new(&case).unwrap();
    let err = sim.run_until(1.0).unwrap_err();
    let text = err.to_string();
    assert!(text.starts_with("run diverged at step "), "{text}");
    assert!(text.contains("particle "), "{text}");
    assert!(err.step >= 1 && err.time > 0.0);
    assert!((err.particle as usize) < sim.n_fluid());
}

#[test]
fn a_negative_density_is_a_divergence_even_with_a_wide_band() {
    let mut case = tank("wendland_c2", 1.3, 0.02, 1.0);
    case.health.density_band = 5.0;
    let mut sim = Simulation::new(&case).unwrap();
    sim.fluid.rho[7] = -1.0;
    sim.fluid.rho_prev[7] = -1.0;
    let err = sim.step().unwrap_err();
    assert!(
        matches!(err.reason, solver::error::DivergenceReason::DensityOutOfBand { min, .. } if min == 0.0),
        "{err}"
    );
}
