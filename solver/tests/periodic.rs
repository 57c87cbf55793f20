//! Periodic boundaries (`boundaries.periodic`): a disordered two-phase lattice translated
//! across a periodic side keeps every neighbour list and every rate (continuity, momentum,
//! surface tension, kernel correction, particle shifting), for each surface-tension model and with walls on the other axis; total
//! momentum is conserved in a periodic box; results do not depend on the thread count; a
//! particle that leaves through one side comes back through the other.

mod common;

use common::periodic_box;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use solver::particles::V2;
use solver::scheme::Simulation;

/// Random displacements (±0.15 Δx), velocities and densities: a disordered state.
fn disorder(sim: &mut Simulation, seed: u64) {
    let dx = sim.case.numerics.dx;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for (p, v) in sim.fluid.pos.iter_mut().zip(sim.fluid.vel.iter_mut()) {
        *p += V2::new(rng.gen_range(-0.15..0.15), rng.gen_range(-0.15..0.15)) * dx;
        *v = V2::new(rng.gen_range(-0.1..0.1), rng.gen_range(-0.1..0.1));
    }
    for r in sim.fluid.rho.iter_mut() {
        *r *= 1.0 + rng.gen_range(-1e-3..1e-3);
    }
}

/// Per id: acceleration, dρ/dt, the ids of its fluid neighbours (sorted; whole lists only,
/// else empty), surface acceleration.
fn rates(sim: &Simulation) -> Vec<(V2, f64, Vec<u32>, V2, V2)> {
    let mut out = vec![(V2::zeros(), 0.0, Vec::new(), V2::zeros(), V2::zeros()); sim.n_fluid()];
    let lists = sim.fluid_neighbours();
    for i in 0..sim.n_fluid() {
        let st = sim.surface.accel.get(i).copied().unwrap_or_else(V2::zeros);
        let mut ids: Vec<u32> = if lists.later_only() {
            Vec::new()
        } else {
            lists
                .get(i)
                .iter()
                .map(|&j| sim.fluid.id[j as usize])
                .collect()
        };
        ids.sort_unstable();
        let shift = sim
            .derived
            .shift_velocity
            .get(i)
            .copied()
            .unwrap_or_else(V2::zeros);
        out[sim.fluid.id[i] as usize] = (sim.fluid.acc[i], sim.fluid.drho[i], ids, st, shift);
    }
    out
}

/// Translates every particle by `shift` (wrapped into the box) and recomputes the rates.
fn translated(sim: &Simulation, shift: V2) -> Simulation {
    let mut t = sim.clone();
    let per = t.settings.periodic;
    for p in t.fluid.pos.iter_mut() {
        *p = per.wrap(*p + shift);
    }
    t.compute_derivatives();
    t
}

fn assert_same_rates(a: &Simulation, b: &Simulation, what: &str) {
    let (ra, rb) = (rates(a), rates(b));
    let scale_a = ra.iter().map(|r| r.0.norm()).fold(0.0, f64::max);
    let scale_d = ra.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    let scale_s = ra
        .iter()
        .map(|r| r.3.norm())
        .fold(0.0, f64::max)
        .max(1e-300);
    let scale_u = ra
        .iter()
        .map(|r| r.4.norm())
        .fold(0.0, f64::max)
        .max(1e-300);
    for (id, (x, y)) in ra.iter().zip(&rb).enumerate() {
        assert_eq!(x.2, y.2, "{what}: neighbours of particle {id}");
        assert!(
            (x.0 - y.0).norm() <= 1e-9 * scale_a,
            "{what}: acceleration of {id}: {:?} vs {:?}",
            x.0.as_slice(),
            y.0.as_slice()
        );
        assert!(
            (x.1 - y.1).abs() <= 1e-9 * scale_d,
            "{what}: dρ/dt of {id}: {} vs {}",
            x.1,
            y.1
        );
        assert!(
            (x.4 - y.4).norm() <= 1e-8 * scale_u,
            "{what}: shifting velocity of {id}"
        );
        assert!(
            (x.3 - y.3).norm() <= 1e-8 * scale_s,
            "{what}: surface acceleration of {id}: {:?} vs {:?}",
            x.3.as_slice(),
            y.3.as_slice()
        );
    }
}

#[test]
fn a_translated_lattice_keeps_every_neighbour_list_and_rate() {
    let models = [
        "",
        r#"surface_tension = { model = "zhang2022", sigma = 0.5 }"#,
        r#"surface_tension = { model = "morris2000", sigma = 0.5 }"#,
        r#"surface_tension = { model = "adami2010", sigma = 0.5 }"#,
    ];
    for (walls_y, shifts) in [
        (
            false,
            // The disk (centre (0.1, 0.2), radius 0.08) ends up across x = 0, across y = 0,
            // across both, and away from the sides.
            vec![
                V2::new(0.33, 0.0),
                V2::new(0.0, 0.17),
                V2::new(0.317, 0.183),
                V2::new(0.13, 0.0),
            ],
        ),
        // With walls on y the shift along x is a whole number of Δx, so the fluid meets the
        // wall lattice as before; the disk ends up across x = 0 and away from it.
        (true, vec![V2::new(0.32, 0.0), V2::new(0.14, 0.0)]),
    ] {
        for physics in models {
            for extra in [
                "",
                r#"kernel_correction = "bonet_lok1999""#,
                "shifting = { velocity_scale = 0.1 }",
            ] {
                let mut sim = Simulation::new(&periodic_box(walls_y, physics, extra)).unwrap();
                disorder(&mut sim, 7);
                sim.compute_derivatives();
                let mut straddled = [false; 2];
                for &s in &shifts {
                    let what = format!("walls {walls_y}, [{physics}], [{extra}], shift {s:?}");
                    let t = translated(&sim, s);
                    assert_same_rates(&sim, &t, &what);
                    for (k, seen) in straddled.iter_mut().enumerate() {
                        let gas = (0..t.n_fluid()).filter(|&i| t.fluid.phase[i] == 1);
                        let (lo, hi) = gas.fold((false, false), |(lo, hi), i| {
                            let x = t.fluid.pos[i][k];
                            (lo || x < 0.05, hi || x > 0.35)
                        });
                        *seen |= lo && hi;
                    }
                }
                // The interface was carried across each periodic side at least once.
                assert_eq!(straddled, [true, !walls_y], "{physics} {extra}");
            }
        }
    }
}

#[test]
fn a_full_periodic_lattice_has_full_neighbourhoods() {
    // Every particle of an undisturbed doubly periodic lattice sees the same number of
    // neighbours, as on an infinite lattice, and the fluid is at rest: a = 0.
    let sim = Simulation::new(&periodic_box(
        false,
        "",
        r#"kernel_correction = "bonet_lok1999""#,
    ))
    .unwrap();
    let lists = sim.fluid_neighbours();
    assert!(!lists.later_only());
    let counts: Vec<usize> = (0..sim.n_fluid()).map(|i| lists.get(i).len()).collect();
    assert!(
        counts.iter().all(|&c| c == counts[0]),
        "neighbour counts {:?}",
        &counts[..10]
    );
    assert!(counts[0] > 12);
    let worst = sim.fluid.acc.iter().map(|a| a.norm()).fold(0.0, f64::max);
    assert!(worst < 1e-9, "a lattice at rest gets |a| up to {worst}");
}

/// The search notes where each list passes its particle; through periodic sides (up to
/// nine ranges of cells, wrapped round) the later neighbours it gives are still the suffix
/// with j > i, with and without reused lists.
#[test]
fn the_noted_split_of_each_list_holds_through_periodic_sides() {
    for extra in ["neighbour_skin = 0.0", "neighbour_skin = 0.3"] {
        for walls_y in [false, true] {
            let physics = r#"surface_tension = { model = "zhang2022", sigma = 0.5 }"#;
            let mut sim = Simulation::new(&periodic_box(walls_y, physics, extra)).unwrap();
            disorder(&mut sim, 9);
            for step in 0..6 {
                sim.compute_derivatives();
                let nb = sim.fluid_neighbours();
                assert!(!nb.later_only());
                for i in 0..sim.n_fluid() {
                    let (js, vals) = nb.get_with(i);
                    let k = js.partition_point(|&j| (j as usize) < i);
                    let (later, later_vals) = nb.later_with(i);
                    let what = format!("[{extra}], walls {walls_y}, step {step}, particle {i}");
                    assert_eq!(later, &js[k..], "{what}");
                    assert_eq!(later_vals, &vals[k..], "{what}");
                }
                sim.step().unwrap();
            }
        }
    }
}

#[test]
fn momentum_is_conserved_in_a_periodic_box() {
    for physics in [
        "",
        r#"surface_tension = { model = "morris2000", sigma = 0.5 }"#,
    ] {
        let mut sim = Simulation::new(&periodic_box(false, physics, "")).unwrap();
        disorder(&mut sim, 11);
        sim.compute_derivatives();
        let f = &sim.fluid;
        let total: V2 = (0..f.len()).map(|i| f.mass[i] * f.acc[i]).sum();
        let scale: f64 = (0..f.len()).map(|i| f.mass[i] * f.acc[i].norm()).sum();
        // Morris' CSF force is not antisymmetric; without surface tension the pair terms are.
        if physics.is_empty() {
            assert!(total.norm() <= 1e-12 * scale, "Σ m a = {total} of {scale}");
        }
        let p0: V2 = (0..f.len()).map(|i| f.mass[i] * f.vel[i]).sum();
        if physics.is_empty() {
            sim.run_until(0.01).unwrap();
            let f = &sim.fluid;
            let p1: V2 = (0..f.len()).map(|i| f.mass[i] * f.vel[i]).sum();
            let m: f64 = f.mass.iter().sum();
            assert!((p1 - p0).norm() <= 1e-12 * m, "momentum {p0} → {p1}");
        }
    }
}

#[test]
fn particles_come_back_through_the_opposite_side() {
    let mut c = periodic_box(false, "", "");
    c.blocks.truncate(1);
    c.blocks[0].cut.clear();
    c.phases.truncate(1);
    c.blocks[0].velocity = [3.0, -2.0];
    let mut sim = Simulation::new(&c).unwrap();
    sim.run_until(0.2).unwrap();
    let f = &sim.fluid;
    assert!(f
        .pos
        .iter()
        .all(|p| (0.0..0.4).contains(&p.x) && (0.0..0.4).contains(&p.y)));
    // A uniform flow through a periodic box stays uniform.
    let worst = f
        .vel
        .iter()
        .map(|v| (v - V2::new(3.0, -2.0)).norm())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-3,
        "a uniform stream got a disturbance of {worst} m/s"
    );
}

#[test]
fn the_rates_do_not_depend_on_the_thread_count() {
    let c = periodic_box(
        true,
        r#"surface_tension = { model = "zhang2022", sigma = 0.5 }"#,
        "",
    );
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut sim = Simulation::new(&c).unwrap();
            disorder(&mut sim, 5);
            sim.compute_derivatives();
            for _ in 0..5 {
                sim.step().unwrap();
            }
            sim.fluid
                .acc
                .iter()
                .chain(&sim.fluid.pos)
                .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
                .collect::<Vec<u64>>()
        })
    };
    assert_eq!(run(1), run(2));
}
