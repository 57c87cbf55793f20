//! Particle shifting: the Fickian shift of Lind, Xu, Stansby & Rogers (2012), J. Comput.
//! Phys. 231:1499-1523, in the δ⁺-SPH form of Sun, Colagrossi, Marrone & Zhang (2017),
//! Comput. Methods Appl. Mech. Engrg. 315:25-49 (their Eq. 20), with the free-surface
//! treatment of both papers and, at an interface between phases, the same treatment across
//! the interface normal (as Mokos et al. 2017 do for multiphase flows).
//!
//! The shift of particle i over a step Δt is
//!
//! δr_i = −CFL · Ma · (2h_i)² Σ_j [1 + R (W_ij / W(Δx))ⁿ] ∇_iW_ij V_j,
//!
//! the sum over fluid neighbours of every phase and wall particles. With CFL · Ma = U Δt/h
//! (U the velocity scale of the flow), δr_i = Δt δu_i with the shifting velocity
//! δu_i = −4 U h_i Σ_j [...] ∇_iW_ij V_j; this stage writes δu (m/s) and the integrator moves
//! each particle by Δt δu, capped at `max_step` h_i per step. The term R (W_ij/W(Δx))ⁿ
//! (R = 0.2, n = 4) keeps pairs from clumping. Velocities and densities are not corrected
//! for the shift (δ⁺-SPH neglects those terms).
//!
//! * **Free surface.** A particle whose position divergence −Σ_j V_j r_ij·∇_iW_ij (walls
//!   included) falls below `free_surface_threshold` times a full lattice's is on the free
//!   surface; it and every particle with such a neighbour shift only along the surface: the
//!   component along n = −Σ_j V_j ∇_iW_ij/|…| (the outward normal of the kernel deficit) is
//!   removed, δu ← (I − n⊗n) δu.
//! * **Interface.** A particle with a neighbour of another phase shifts only along the
//!   interface: the component along the colour normal n = Σ_{j ∉ phase(i)} V_j ∇_iW_ij/|…| is
//!   removed, and so is any component towards the nearest particle of another phase (the
//!   colour normal of a disordered band is only an estimate). So the shift does not carry
//!   particles across an interface
//!   (`regularisation::shifting_never_carries_a_particle_across_an_interface`);
//!   `interface = false` switches this treatment off.
//!
//! Time step: the shift moves a particle by about 4 U h Δt |∇C| ≤ `max_step` h per step; it
//! adds no limit of its own (the acoustic limit with c0 ≥ 10 U keeps U Δt ≪ h).
//!
//! Units: U, δu m/s; h, r m; W 1/m².

use super::{constrained_sums, Constraint, Inputs, Scratch};
use crate::case::regularisation::Shifting as Params;
use crate::kernel::Kernel;
use crate::particles::V2;

/// Writes the shifting velocity δu of every particle into `out` (m/s).
/// `dx` is the lattice spacing Δx, m (for W(Δx)).
pub fn compute<K: Kernel>(
    p: &Params,
    inp: &Inputs,
    dx: f64,
    scratch: &mut Scratch,
    out: &mut Vec<V2>,
) {
    let h = &inp.fluid.h;
    let (r_coef, n_exp) = (p.tensile_r, p.tensile_n);
    // W(Δx) at the particle's own h, as Sun et al. write it: once per particle, not per pair
    // (taken out of the scratch while the pass borrows it, so it keeps its capacity).
    let mut w_dx = std::mem::take(&mut scratch.w_dx);
    w_dx.clear();
    w_dx.extend(h.iter().map(|&hi| K::w(dx, hi)));
    let weight = |i: usize| {
        let w_dx_i = w_dx[i];
        move |vj: f64, r: f64, hij: f64| vj * (1.0 + r_coef * (K::w(r, hij) / w_dx_i).powi(n_exp))
    };
    let coefficient = |i: usize| -4.0 * p.velocity_scale * h[i];
    let rule = Constraint {
        free_surface_threshold: p.free_surface_threshold,
        interface: p.interface,
    };
    constrained_sums::<K, _>(inp, &rule, weight, coefficient, scratch, out);
    scratch.w_dx = w_dx;
}
