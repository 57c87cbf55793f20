//! The strain-rate stage (Zhang et al. 2022, Eq. 5): ε̇ = ∇v + ∇vᵀ − (2/3)(∇·v) I per
//! particle, from the fluid sums of the search and the no-slip walls' ghost velocities
//! (Adami et al. 2012); adds μ ε̇/ρ² to the pair stress column the force pass reads.
//!
//! Units: ε̇ 1/s; μ ε̇/ρ², like the whole stress column, Pa m⁶/kg².

use super::PhaseConsts;
use crate::boundary::adami2012;
use crate::kernel::Kernel;
use crate::neighbours::scatter::BlockScatter;
use crate::neighbours::ChunkedLists;
use crate::particles::{Fluid, Sym2, WallParticles};
use rayon::prelude::*;

/// Writes `fluid.strain` and adds μ ε̇/ρ² to `stress`: `sums` holds the fluid part
/// Σ_j V_j (v_j − v_i) ⊗ ∇W_ij of each particle as [xx, xy, yx, yy]; `fluid_wall` the wall
/// particles within reach; `correction` the kernel gradient correction L_i
/// ([`super::kernel_correction`]), empty without one: then ∇W_ij becomes L_i ∇W_ij, i.e.
/// the velocity gradient A becomes A L_i (L_i symmetric).
pub fn compute<K: Kernel>(
    phases: &[PhaseConsts],
    sums: &BlockScatter,
    correction: &[Sym2],
    fluid_wall: &ChunkedLists,
    walls: &WallParticles,
    fluid: &mut Fluid,
    stress: &mut [Sym2],
) {
    let Fluid {
        pos,
        vel,
        h,
        rho,
        phase,
        strain,
        ..
    } = fluid;
    let (pos, vel, h, rho, phase) = (&*pos, &*vel, &*h, &*rho, &*phase);
    strain
        .par_iter_mut()
        .zip(stress.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (e, sigma))| {
            let [mut axx, mut axy, mut ayx, mut ayy] = sums.total(i);
            let l = correction.get(i);
            if let Some(l) = l {
                (axx, axy) = (axx * l[0] + axy * l[1], axx * l[1] + axy * l[2]);
                (ayx, ayy) = (ayx * l[0] + ayy * l[1], ayx * l[1] + ayy * l[2]);
            }
            let d = axx + ayy;
            let mut eij = [
                2.0 * axx - (2.0 / 3.0) * d,
                axy + ayx,
                2.0 * ayy - (2.0 / 3.0) * d,
            ];
            adami2012::add_strain_rate::<K>(
                walls,
                fluid_wall.periodic(),
                fluid_wall.get(i),
                pos[i],
                vel[i],
                h[i],
                l,
                &mut eij,
            );
            *e = eij;
            let k = phases[phase[i] as usize].mu / (rho[i] * rho[i]);
            sigma[0] += k * eij[0];
            sigma[1] += k * eij[1];
            sigma[2] += k * eij[2];
        });
}
