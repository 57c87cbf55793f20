//! The renormalised density gradient of δ-SPH (Antuono, Colagrossi, Marrone & Molteni 2010,
//! Comput. Phys. Commun. 181:532-549, their Eqs. 8-9), within each phase:
//!
//! ⟨∇ρ⟩_i^L = Σ_{j ∈ phase(i)} (ρ_j − ρ_i) L_i ∇_iW_ij V_j,
//! L_i = [Σ_{j ∈ phase(i)} (x_j − x_i) ⊗ ∇_iW_ij V_j]⁻¹,
//!
//! so that the gradient is exact for a linear density field also where the particle's
//! support is cut by an interface, a free surface or a wall. The force stage then uses
//! ψ_ij = 2(ρ_j − ρ_i) − (⟨∇ρ⟩_i^L + ⟨∇ρ⟩_j^L)·(x_j − x_i) in the diffusive term
//! (`numerics.density_diffusion_form = "antuono2010"`), which vanishes for any linear field:
//! the hydrostatic state of either phase, at its own local density gradient, whatever its
//! compression. Where L_i cannot be inverted (fewer than a line of same-phase neighbours)
//! the plain gradient (L = I) is used.
//!
//! Units: ∇ρ kg/m⁴.

use crate::neighbours::ChunkedLists;
use crate::particles::{Fluid, V2};
use rayon::prelude::*;

/// Fills `out` with ⟨∇ρ⟩^L of every particle. `lists` are whole fluid lists with
/// ∇W_ij/r_ij per pair, `volume` the particles' m/ρ.
pub fn compute(fluid: &Fluid, volume: &[f64], lists: &ChunkedLists, out: &mut Vec<V2>) {
    assert!(
        !lists.later_only(),
        "the renormalised gradient needs whole neighbour lists"
    );
    let Fluid {
        pos, rho, phase, ..
    } = fluid;
    let per = lists.periodic();
    out.clear();
    out.resize(fluid.len(), V2::zeros());
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, g_out)| {
            let pbc = per; // a local copy: the image test stays out of the pair loop
            let (xi, ri, phi) = (pos[i], rho[i], phase[i]);
            let (mut g, mut m) = (V2::zeros(), [0.0f64; 4]);
            let (js, fws) = lists.get_with(i);
            for (&j, &fw) in js.iter().zip(fws) {
                let j = j as usize;
                if phase[j] != phi {
                    continue;
                }
                let r = pbc.image(xi - pos[j]);
                let gw = r * fw; // ∇_iW_ij
                let v = volume[j];
                g += (rho[j] - ri) * v * gw;
                // (x_j − x_i) ⊗ ∇_iW_ij V_j = −r ⊗ gw V_j
                m[0] -= v * r.x * gw.x;
                m[1] -= v * r.x * gw.y;
                m[2] -= v * r.y * gw.x;
                m[3] -= v * r.y * gw.y;
            }
            let det = m[0] * m[3] - m[1] * m[2];
            let tr = m[0] + m[3];
            *g_out = if det.abs() > 1e-6 * tr * tr {
                solve_transposed(m, det, g)
            } else {
                g
            };
        });
}

/// The renormalised gradient from g = Σ_j (ρ_j − ρ_i) ∇_iW_ij V_j and M (stored as [xx,
/// xy, yx, yy]) with M_kl = Σ_j (x_j − x_i)_k (∇_iW_ij)_l V_j: for a linear field ρ_j − ρ_i
/// = a·(x_j − x_i), g_l = Σ_k a_k M_kl, i.e. g = Mᵀ a, so the gradient is a = M⁻ᵀ g.
fn solve_transposed(m: [f64; 4], det: f64, g: V2) -> V2 {
    // Mᵀ = [[m0, m2], [m1, m3]]; its inverse is [[m3, −m2], [−m1, m0]]/det.
    V2::new(
        (m[3] * g.x - m[2] * g.y) / det,
        (-m[1] * g.x + m[0] * g.y) / det,
    )
}
