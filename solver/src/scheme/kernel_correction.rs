//! Kernel gradient correction (Bonet & Lok 1999, Comput. Methods Appl. Mech. Engrg.
//! 180:97-115): the matrix
//!
//! L_i = [Σ_j V_j (x_j − x_i) ⊗ ∇_iW_ij + Σ_w V_w (x_w − x_i) ⊗ ∇_iW_iw]⁻¹
//!
//! over every fluid neighbour (either phase) and wall particle, so that Σ_j V_j (x_j − x_i)
//! ⊗ L_i ∇_iW_ij = I: the corrected gradient Σ_j V_j (f_j − f_i) L_i ∇_iW_ij is exact for a
//! linear field f, whatever the kernel's own gradient moment (0.779 of the unit for the
//! paper's kernel, Eq. 9, on a full lattice at h = 1.5 Δx) and the particles' disorder.
//! As ∇_iW_ij ∥ (x_i − x_j) the sum is symmetric and so is L_i, stored as [xx, xy, yy].
//!
//! Near a free surface the support is cut and M loses up to half its normal eigenvalue: L_i
//! would amplify the one-sided normal gradient by up to twice the kernel's own deficit, and
//! a free-surface dam break with the paper's kernel diverged within 0.11 s so. There the
//! correction is blended out: with λ the smaller eigenvalue of M over that of a full square
//! lattice (half its position divergence), the matrix used is w L_i + (1 − w) I with
//! w = (λ − 0.6)/0.3 clamped to [0, 1]: the whole correction in a support at least 90 %
//! full in every direction, none below 60 % (a particle on the surface reads about 50 %,
//! one row in about 75-85 %). Walls and interfaces do not cut the support (wall particles
//! and the other phase fill it). Where M is close to singular, det M ≤ 10⁻⁶ (tr M)², L_i =
//! I.
//!
//! The force stage uses ½(L_i + L_j) ∇_iW_ij in every pair term built on the gradient
//! (continuity, pressure, Monaghan's Π_ij, the Eq. 5 stress), antisymmetric in (i, j) like
//! ∇_iW_ij itself, so the pairs still conserve momentum; the wall terms use L_i ∇_iW_iw; the
//! strain rate of Eq. 5 uses L_i ∇_iW_ij. The Laplacian forms built on r·∇W (the viscosity
//! of Morris et al. 1997, the δ-SPH diffusion) are left as they are.
//!
//! Units: L m⁰ (V m² times ∇W 1/m³ times r m gives a dimensionless M).

use crate::kernel::Kernel;
use crate::neighbours::ChunkedLists;
use crate::particles::{Fluid, Sym2, WallParticles, V2};
use crate::setup::lattice::Lattice;
use rayon::prelude::*;

/// Support fill (smaller eigenvalue of M over the full lattice's) below which nothing is
/// corrected.
pub const FILL_NONE: f64 = 0.6;
/// Support fill from which the whole correction is applied.
pub const FILL_FULL: f64 = 0.9;

/// Fills `out` with the correction of every fluid particle. `lists` are whole fluid lists
/// with ∇W_ij/r_ij per pair, `volume` the particles' m/ρ, `fluid_wall` the wall particles
/// within reach of each fluid particle, `full_divergence` the position divergence tr M of a
/// full square lattice at this kernel and η.
pub fn compute<K: Kernel>(
    full_divergence: f64,
    fluid: &Fluid,
    volume: &[f64],
    lists: &ChunkedLists,
    fluid_wall: &ChunkedLists,
    walls: &WallParticles,
    out: &mut Vec<Sym2>,
) {
    assert!(
        !lists.later_only(),
        "the kernel gradient correction needs whole neighbour lists"
    );
    let Fluid { pos, h, .. } = fluid;
    let per = lists.periodic();
    out.clear();
    out.resize(fluid.len(), [1.0, 0.0, 1.0]);
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, l_out)| {
            let pbc = per; // a local copy: the image test stays out of the pair loop
            let xi = pos[i];
            // M = −Σ V r ⊗ r F with r = x_i − x_j and ∇_iW_ij = r F.
            let mut m = [0.0f64; 3];
            let mut add = |r: V2, vf: f64| {
                m[0] -= vf * r.x * r.x;
                m[1] -= vf * r.x * r.y;
                m[2] -= vf * r.y * r.y;
            };
            let (js, fws) = lists.get_with(i);
            for (&j, &fw) in js.iter().zip(fws) {
                let j = j as usize;
                add(pbc.image(xi - pos[j]), volume[j] * fw);
            }
            let si = K::scale(h[i]);
            for &w in fluid_wall.get(i) {
                let w = w as usize;
                let r = pbc.image(xi - walls.pos[w]);
                add(r, walls.volume[w] * K::grad_factor_at(r.norm(), &si));
            }
            *l_out = blended(m, full_divergence);
        });
}

/// `kernel_correction = "lattice"`: the inverse of the moment matrix M = Σ_j V (x_j − x_i) ⊗
/// ∇_iW_ij of a particle inside the full `lattice` (every point within its support, V = a b,
/// h = η Δx), the L of Bonet & Lok where the particles sit on that lattice; the unit where
/// M is singular.
pub fn lattice_correction<K: Kernel>(lattice: &Lattice, dx: f64, eta: f64) -> Sym2 {
    let h = eta * dx;
    let (a, b) = (lattice.a, lattice.b);
    let origin = lattice.point(0, 0);
    let n = (2.0 * h / a.min(b)).ceil() as i64 + 2;
    let mut m = [0.0f64; 3];
    for j in -n..=n {
        for i in -n..=n {
            let p = lattice.point(i, j);
            let r = V2::new(origin[0] - p[0], origin[1] - p[1]);
            let d = r.norm();
            if d == 0.0 || d > 2.0 * h {
                continue;
            }
            let vf = a * b * K::grad_factor(d, h);
            m[0] -= vf * r.x * r.x;
            m[1] -= vf * r.x * r.y;
            m[2] -= vf * r.y * r.y;
        }
    }
    inverse(m).unwrap_or([1.0, 0.0, 1.0])
}

/// w L + (1 − w) I for the moment matrix `m`, w from its fill (see the module's doc).
pub fn blended(m: Sym2, full_divergence: f64) -> Sym2 {
    let Some(l) = inverse(m) else {
        return [1.0, 0.0, 1.0];
    };
    let (half_tr, half_diff) = (0.5 * (m[0] + m[2]), 0.5 * (m[0] - m[2]));
    let lambda_min = half_tr - half_diff.hypot(m[1]);
    let fill = lambda_min / (0.5 * full_divergence);
    let w = ((fill - FILL_NONE) / (FILL_FULL - FILL_NONE)).clamp(0.0, 1.0);
    if w == 1.0 {
        return l;
    }
    [w * l[0] + (1.0 - w), w * l[1], w * l[2] + (1.0 - w)]
}

/// The inverse of the symmetric [xx, xy, yy], or `None` when det ≤ 10⁻⁶ (tr)².
pub fn inverse(m: Sym2) -> Option<Sym2> {
    let det = m[0] * m[2] - m[1] * m[1];
    let tr = m[0] + m[2];
    (det > 1e-6 * tr * tr).then(|| [m[2] / det, -m[1] / det, m[0] / det])
}

/// L g for the symmetric L = [xx, xy, yy] ([`crate::particles::sym2_times`]).
pub use crate::particles::sym2_times as apply;

#[cfg(test)]
mod tests {
    use super::*;

    /// On the square lattice at η = 1.5 Wendland C2's moment is 0.9974 (h/Δx 1.3: 0.9739),
    /// on the hexagonal one at η = 1.3 0.9852: L is its inverse times the unit.
    #[test]
    fn the_lattice_correction_is_the_inverse_of_the_lattice_moment() {
        use crate::kernel::WendlandC2;
        let square = Lattice {
            origin: [0.0, 0.0],
            a: 0.1,
            b: 0.1,
            hexagonal: false,
        };
        let a = 0.1 * (2.0 / 3f64.sqrt()).sqrt();
        let hexagonal = Lattice {
            origin: [0.0, 0.0],
            a,
            b: a * 3f64.sqrt() / 2.0,
            hexagonal: true,
        };
        for (lattice, eta, moment) in [
            (square, 1.5, 0.9974),
            (square, 1.3, 0.9739),
            (hexagonal, 1.3, 0.9852),
        ] {
            let l = lattice_correction::<WendlandC2>(&lattice, 0.1, eta);
            assert!((1.0 / l[0] - moment).abs() < 1e-4, "{l:?}");
            assert!(
                (l[0] - l[2]).abs() < 1e-12 * l[0] && l[1].abs() < 1e-12,
                "{l:?}"
            );
        }
    }

    /// Inside the full hexagonal lattice the corrected gradient of a linear field is its
    /// gradient, where the uncorrected one reads 0.985 of it.
    #[test]
    fn on_its_lattice_the_constant_correction_makes_the_gradient_of_a_linear_field_exact() {
        use crate::kernel::WendlandC2;
        let dx = 0.1;
        let a = dx * (2.0 / 3f64.sqrt()).sqrt();
        let lattice = Lattice {
            origin: [0.0, 0.0],
            a,
            b: a * 3f64.sqrt() / 2.0,
            hexagonal: true,
        };
        let (eta, grad) = (1.3, V2::new(3.0, -2.0));
        let l = lattice_correction::<WendlandC2>(&lattice, dx, eta);
        let h = eta * dx;
        let xi = lattice.point(0, 0);
        let (mut plain, mut corrected) = (V2::zeros(), V2::zeros());
        for j in -8..=8 {
            for i in -8..=8 {
                let p = lattice.point(i, j);
                let r = V2::new(xi[0] - p[0], xi[1] - p[1]);
                if r.norm() == 0.0 || r.norm() > 2.0 * h {
                    continue;
                }
                let g = r * WendlandC2::grad_factor(r.norm(), h);
                let df = -grad.dot(&r); // f_j − f_i
                plain += g * (lattice.a * lattice.b * df);
                corrected += apply(&l, g) * (lattice.a * lattice.b * df);
            }
        }
        assert!(
            (plain - grad * 0.9852).norm() < 1e-3 * grad.norm(),
            "{plain}"
        );
        assert!(
            (corrected - grad).norm() < 1e-12 * grad.norm(),
            "{corrected}"
        );
    }

    #[test]
    fn the_inverse_of_a_symmetric_matrix_times_it_is_the_unit() {
        let m = [2.0, 0.3, 0.7];
        let l = inverse(m).unwrap();
        let g = apply(&l, apply(&m, V2::new(0.4, -1.3)));
        assert!((g - V2::new(0.4, -1.3)).norm() < 1e-14);
        assert!(inverse([1.0, 1.0, 1.0]).is_none());
    }
}
