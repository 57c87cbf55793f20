//! The neighbour search as the scheme uses it: the fused search equals brute force and the
//! kernel, each list notes where it passes its particle, and reused lists equal brute force
//! while the particles move and keep the walls' rates.

mod common;

use common::{free_block, free_block_with_surface_tension};
use solver::case::Case;
use solver::kernel::KernelKind;
use solver::particles::V2;
use solver::scheme::Simulation;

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
            let case = common::harness_case(text, "dam-break-wet.toml", &sets);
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
