//! Regularising displacements: particle shifting ([`shifting`], Lind et al. 2012 in the
//! δ⁺-SPH form of Sun et al. 2017) and the transport-velocity formulation
//! ([`transport_velocity`], Adami, Hu & Adams 2013). Both move each particle by a capped
//! displacement summed over its neighbours (walls included) and keep it off free surfaces and,
//! if asked, interfaces: the constrained pass here, which both call with their own weights.
//! Their parameters are `crate::case::regularisation`.

pub mod shifting;
pub mod transport_velocity;

use crate::kernel::Kernel;
use crate::particles::{Fluid, V2};
use rayon::prelude::*;

/// What the stages read.
pub use crate::neighbours::Neighbourhood as Inputs;

/// Per-particle sums of the first pass.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sums {
    /// Σ_j w_ij ∇_iW_ij with the pass's weight w_ij (shifting: [1 + R (W_ij/W(Δx))ⁿ] V_j, 1/m).
    grad_c: V2,
    /// Σ_j V_j ∇_iW_ij (walls included): the free-surface normal is its opposite, made unit
    /// where a particle is in the band.
    kernel_grad: V2,
    /// Whether the particle is on the free surface.
    surface: bool,
    /// Unit interface normal, or zero.
    interface: V2,
    /// Unit vector towards the nearest particle of another phase, or zero.
    nearest_other: V2,
}

/// Scratch of the constrained pass.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    sums: Vec<Sums>,
    /// W(Δx) at each particle's h.
    w_dx: Vec<f64>,
}

/// How a regularising displacement is kept off free surfaces and interfaces.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Constraint {
    /// Fraction of the full-lattice position divergence below which a particle is on a
    /// free surface.
    pub free_surface_threshold: f64,
    /// Whether a particle next to another phase moves only along the interface.
    pub interface: bool,
}

/// Writes `coefficient(i) Σ_j weight(i)(V_j, r_ij, h_ij) ∇_iW_ij` (walls included, with
/// h_i for h_ij) for every particle into `out`, with the free-surface and interface
/// treatment of the module's doc applied (the interface part only when `rule.interface`):
/// the pass that particle shifting and the transport velocity share.
pub(crate) fn constrained_sums<K: Kernel, W: Fn(f64, f64, f64) -> f64>(
    inp: &Inputs,
    rule: &Constraint,
    weight: impl Fn(usize) -> W + Sync,
    coefficient: impl Fn(usize) -> f64 + Sync,
    scratch: &mut Scratch,
    out: &mut Vec<V2>,
) {
    let n = inp.fluid.len();
    assert!(
        !inp.fluid_lists.later_only(),
        "a regularising displacement needs whole neighbour lists"
    );
    scratch.sums.clear();
    scratch.sums.resize(n, Sums::default());
    let th = rule.free_surface_threshold;
    // The interface's columns only where the rule reads them: the pass is monomorphic in it.
    let first = |i: usize| match rule.interface {
        true => first_pass::<K, true, _>(th, &weight, inp, i),
        false => first_pass::<K, false, _>(th, &weight, inp, i),
    };
    scratch
        .sums
        .par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, s)| *s = first(i));
    let sums = &scratch.sums;
    // Without a free-surface particle there is no band to look for.
    let any_surface = sums.iter().any(|s| s.surface);
    let lists = inp.fluid_lists;
    out.clear();
    out.resize(n, V2::zeros());
    out.par_iter_mut()
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, du)| {
            let s = &sums[i];
            let d = coefficient(i) * s.grad_c;
            // The free-surface band: on the surface, or next to a particle that is.
            let band = any_surface
                && (s.surface || lists.get(i).iter().any(|&j| sums[j as usize].surface));
            let surface_normal = if band {
                unit(-s.kernel_grad)
            } else {
                V2::zeros()
            };
            let (ni, e) = if rule.interface {
                (s.interface, s.nearest_other)
            } else {
                (V2::zeros(), V2::zeros())
            };
            *du = constrained(d, surface_normal, ni, e);
        });
}

/// The shift `d` with the components along the free-surface normal `ns` and the interface
/// normal `ni` removed (either zero where it does not apply), and none towards the nearest
/// particle of another phase (`e`); where both normals apply (a free surface meets an
/// interface) the particle does not shift.
fn constrained(d: V2, ns: V2, ni: V2, e: V2) -> V2 {
    let zero = V2::zeros();
    match (ns != zero, ni != zero) {
        (false, false) => d,
        (true, false) => d - d.dot(&ns) * ns,
        (true, true) => zero,
        (false, true) => {
            let d = d - d.dot(&ni) * ni;
            // The colour normal of a disordered band is only an estimate: never move
            // towards the nearest particle of the other phase either.
            let towards = d.dot(&e);
            if towards > 0.0 {
                d - towards * e
            } else {
                d
            }
        }
    }
}

/// `v` made unit, or zero.
fn unit(v: V2) -> V2 {
    let m = v.norm();
    if m > 0.0 {
        v / m
    } else {
        V2::zeros()
    }
}

/// The sums of particle i; the interface normal and the nearest particle of another phase
/// only when `INTERFACE` (else zero).
fn first_pass<K: Kernel, const INTERFACE: bool, W: Fn(f64, f64, f64) -> f64>(
    threshold: f64,
    weight: &impl Fn(usize) -> W,
    inp: &Inputs,
    i: usize,
) -> Sums {
    let Fluid { pos, h, phase, .. } = inp.fluid;
    // Columns of one length: after `pos[j]` the other checks of j are dropped.
    let n = pos.len();
    let (h, phase, volume) = (&h[..n], &phase[..n], &inp.volume[..n]);
    let (xi, hi, phi) = (pos[i], h[i], phase[i]);
    let weight = weight(i);
    let (mut grad_c, mut kernel_grad, mut colour) = (V2::zeros(), V2::zeros(), V2::zeros());
    let mut div = 0.0;
    let mut other = false;
    let (mut nearest, mut nearest_r2) = (V2::zeros(), f64::INFINITY);
    let per = inp.fluid_lists.periodic();
    let (js, fws) = inp.fluid_lists.get_with(i);
    for (&j, &fw) in js.iter().zip(fws) {
        let j = j as usize;
        let rij = per.image(xi - pos[j]);
        let r2 = rij.norm_squared();
        let g = rij * fw;
        let vj = volume[j];
        let hij = 0.5 * (hi + h[j]);
        grad_c += weight(vj, r2.sqrt(), hij) * g;
        kernel_grad += vj * g;
        div -= vj * fw * r2;
        if INTERFACE && phase[j] != phi {
            other = true;
            colour += vj * g;
            if r2 < nearest_r2 {
                (nearest, nearest_r2) = (-rij, r2);
            }
        }
    }
    let si = K::scale(hi);
    let walls = inp.walls;
    let (wpos, wvol) = (&walls.pos[..], &walls.volume[..walls.len()]);
    for &w in inp.fluid_wall.get(i) {
        let w = w as usize;
        let riw = per.image(xi - wpos[w]);
        let r2 = riw.norm_squared();
        let r = r2.sqrt();
        let fw = K::grad_factor_at(r, &si);
        let g = riw * fw;
        let vw = wvol[w];
        grad_c += weight(vw, r, hi) * g;
        kernel_grad += vw * g;
        div -= vw * fw * r2;
    }
    Sums {
        grad_c,
        kernel_grad,
        surface: div < threshold * inp.full_lattice_divergence,
        interface: if other { unit(colour) } else { V2::zeros() },
        nearest_other: unit(nearest),
    }
}
