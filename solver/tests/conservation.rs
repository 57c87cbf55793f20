//! Conservation: pair forces equal and opposite (total momentum to round-off), and the
//! symmetric force pass equal to Eqs. 4-5 written out one particle at a time.

mod common;

use common::{free_block, free_block_with_surface_tension};
use solver::kernel::KernelKind;
use solver::particles::V2;
use solver::scheme::Simulation;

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
                    case.numerics.transport_velocity = Some(
                        toml::from_str::<solver::case::regularisation::TransportVelocity>("")
                            .unwrap(),
                    );
                } else if integrator == "symplectic" {
                    case.numerics.shifting = Some(solver::case::regularisation::Shifting {
                        model: solver::case::regularisation::ShiftingModel::Sun2017,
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
