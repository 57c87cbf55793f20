//! The transport-velocity formulation of Adami, Hu & Adams (2013), J. Comput. Phys.
//! 241:292-307: particles move with an advection velocity ṽ that a constant background
//! pressure p_b pushes towards a uniform arrangement, and the momentum equation carries the
//! extra stress A = ρ v ⊗ (ṽ − v) that the difference between ṽ and v makes.
//!
//! * **Advection velocity** (their Eq. 13 and the integration of their Section 3):
//!   ṽ_i − v_i = ½Δt â_i, â_i = −(p_b,i / m_i) Σ_j (V_i² + V_j²) ∇_iW_ij, the sum over
//!   fluid neighbours of every phase and wall particles (V = m/ρ). Over a step a particle
//!   moves by Δt ṽ: Δt v from the integrator and ½Δt² â from this stage, at most `max_step`
//!   h_i (the cap [`crate::integrate::Shift`] applies to particle shifting too).
//! * **Extra stress** (the second term of their Eq. 8):
//!   dv_i/dt += (1/m_i) Σ_j (V_i² + V_j²) ½(A_i + A_j)·∇_iW_ij, with
//!   (A·∇W)_α = ρ v_α (ṽ − v)·∇W. Each fluid pair's terms on i and j are m_i a_i = −m_j a_j,
//!   so the term conserves momentum (`conservation::total_momentum_is_conserved_to_round_off`);
//!   wall particles carry A = 0.
//! * **Background pressure.** p_b,k = `background_factor` ρ0,k c² for phase k, with c the
//!   largest c0 of the case's phases: for one phase, Adami et al.'s p_b = p0 = ρ0 c0² (their
//!   EOS has γ = 1). Over phases of different densities and sound speeds this keeps
//!   ½Δt² â the same length scale in every phase: the acoustic step is Δt = C h/c, so
//!   ½Δt² â ≈ C² h² Σ_j V_j ∇W_ij, about C² h times the lattice's disorder
//!   h |Σ_j V_j ∇W_ij|. (With each phase's own c0 instead, the gas of Hysing's test case 1,
//!   whose c0 is 3.2 times the liquid's, moved ten times as far per step and mixed into the
//!   liquid.)
//! * **Which phases.** `phases` lists the phases whose particles are advected with ṽ (all
//!   when empty). Rezavand, Zhang & Hu (2020), J. Comput. Phys. 402:109092, apply the
//!   correction to the light phase of a water-air flow only.
//! * **Free surfaces and interfaces.** Adami et al. write the formulation for confined flows:
//!   at a free surface the truncated kernel makes â point out of the fluid. A particle in
//!   the free-surface band moves only along the surface: the treatment of
//!   [`super::shifting`]. An interface needs none: the sum runs over both phases with
//!   weights V_i² + V_j², so the particles on each side push each other off it (on a
//!   perturbed two-phase lattice they settle 0.37 Δx from it and none crosses,
//!   `regularisation::the_transport_velocity_never_carries_a_particle_across_an_interface`);
//!   `interface = true` adds the shifting's interface treatment (a particle next to another
//!   phase moves only along the interface, never towards the nearest particle of another
//!   phase).
//! * **Density** (`density_correction`). A particle advected with ṽ carries its density
//!   through the field: dρ_i/dt = −ρ_i ∇·v + (ṽ_i − v_i)·∇ρ_i (the continuity equation in
//!   the frame moving with ṽ), ∇ρ the renormalised gradient within the particle's phase of
//!   [`crate::scheme::density_gradient`]. Adami et al. sum the density from the particles'
//!   positions and need no such term; with the continuity equation it is the displacement's
//!   share of the density change (`density_correction = false` leaves it out, as δ⁺-SPH
//!   leaves out its shift's).
//!
//! Time step: the displacement ½Δt² |â| is of order C² h per step (above), well below the
//! cap; the formulation adds no limit of its own.
//!
//! Units: p_b Pa; â m/s²; ṽ − v m/s; A Pa (kg/(m s²)).

use super::{constrained_sums, Constraint, Inputs};
use crate::case::regularisation::TransportVelocity as Params;
use crate::kernel::Kernel;
use crate::particles::{Fluid, V2};
use rayon::prelude::*;

/// p_b of each phase, Pa (0 for a phase not advected with ṽ), from each phase's name,
/// ρ0 and c0.
pub fn background_pressures(p: &Params, phases: &[(&str, f64, f64)]) -> Vec<f64> {
    let c = phases.iter().map(|p| p.2).fold(0.0, f64::max);
    phases
        .iter()
        .map(|&(name, rho0, _)| {
            let on = p.phases.is_empty() || p.phases.iter().any(|p| p == name);
            if on {
                p.background_factor * rho0 * c * c
            } else {
                0.0
            }
        })
        .collect()
}

/// Scratch of the stage.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    sums: super::Scratch,
}

/// Writes ṽ − v = ½Δt â of every particle into `out` (m/s); `p_b` by phase index, Pa;
/// `dt` the step the displacement is for, s.
pub fn compute<K: Kernel>(
    p: &Params,
    inp: &Inputs,
    p_b: &[f64],
    dt: f64,
    scratch: &mut Scratch,
    out: &mut Vec<V2>,
) {
    let Fluid { phase, mass, .. } = inp.fluid;
    let volume = inp.volume;
    let weight = |i: usize| {
        let vi2 = volume[i] * volume[i];
        move |vj: f64, _r: f64, _h: f64| vi2 + vj * vj
    };
    let coefficient = |i: usize| -0.5 * dt * p_b[phase[i] as usize] / mass[i];
    let rule = Constraint {
        free_surface_threshold: p.free_surface_threshold,
        interface: p.interface,
    };
    constrained_sums::<K, _>(inp, &rule, weight, coefficient, &mut scratch.sums, out);
}

/// Adds the extra stress of Eq. 8 to `acc` (m/s²) from the advection velocity's difference
/// `delta_u` = ṽ − v (m/s) that [`compute`] wrote.
pub fn add_extra_stress<K: Kernel>(inp: &Inputs, delta_u: &[V2], acc: &mut [V2]) {
    let Fluid {
        pos,
        vel,
        rho,
        mass,
        ..
    } = inp.fluid;
    let (volume, lists, walls) = (inp.volume, inp.fluid_lists, inp.walls);
    let per = lists.periodic();
    acc.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, a)| {
            let (xi, vi2) = (pos[i], volume[i] * volume[i]);
            let own = rho[i] * vel[i];
            let mut sum = V2::zeros();
            let (js, fws) = lists.get_with(i);
            for (&j, &fw) in js.iter().zip(fws) {
                let j = j as usize;
                let g = per.image(xi - pos[j]) * fw;
                let vj = volume[j];
                let stress = own * delta_u[i].dot(&g) + rho[j] * vel[j] * delta_u[j].dot(&g);
                sum += (vi2 + vj * vj) * 0.5 * stress;
            }
            let si = K::scale(inp.fluid.h[i]);
            for &w in inp.fluid_wall.get(i) {
                let w = w as usize;
                let riw = per.image(xi - walls.pos[w]);
                let g = riw * K::grad_factor_at(riw.norm(), &si);
                let vw = walls.volume[w];
                sum += (vi2 + vw * vw) * 0.5 * own * delta_u[i].dot(&g);
            }
            *a += sum / mass[i];
        });
}

/// Adds (ṽ_i − v_i)·∇ρ_i to each dρ_i/dt (kg/(m³ s)): `delta_u` = ṽ − v (m/s), `grad_rho` the
/// density gradient within each particle's phase (kg/m⁴).
pub fn add_density_convection(delta_u: &[V2], grad_rho: &[V2], drho: &mut [f64]) {
    drho.par_iter_mut()
        .zip(delta_u.par_iter().zip(grad_rho.par_iter()))
        .with_min_len(2048)
        .for_each(|(d, (du, g))| *d += du.dot(g));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_phase_takes_its_density_times_the_largest_sound_speed_squared() {
        let p: Params = toml::from_str("").unwrap();
        let phases = [("liquid", 1000.0, 10.0), ("gas", 100.0, 30.0)];
        assert_eq!(background_pressures(&p, &phases), vec![9.0e5, 9.0e4]);
        let gas_only: Params =
            toml::from_str("phases = [\"gas\"]\nbackground_factor = 0.5").unwrap();
        assert_eq!(background_pressures(&gas_only, &phases), vec![0.0, 4.5e4]);
    }
}
