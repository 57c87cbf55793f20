//! The continuum-surface-force engine shared by [`super::morris2000`] and
//! [`super::adami2010`] (Brackbill, Kothe & Zemach 1992, J. Comput. Phys. 100:335, in SPH).
//!
//! Colour: from particle i's side, C = 1 on its own phase and 0 on the others, so ∇C_i points
//! into i's own phase on both sides of an interface. Both models use the difference form,
//! which vanishes identically away from other phases:
//! * Morris (2000): ∇C_i = Σ_j V_j (C_j − C_i) ∇_iW_ij = −Σ_{j ∉ phase(i)} V_j ∇_iW_ij;
//! * Adami, Hu & Adams (2010): ∇C_i = (1/V_i) Σ_j (V_i² + V_j²) (C̃_ij − C_i) ∇_iW_ij, with
//!   the density-weighted inter-particle colour C̃_ij = (ρ_j C_i + ρ_i C_j)/(ρ_i + ρ_j).
//!
//! A particle carries a normal n̂_i = ∇C_i/|∇C_i| when |∇C_i| > ε/h_i (ε = `threshold`,
//! 0.01 in Morris 2000). A neighbour of another phase enters the divergence with −n̂_j
//! (its own colour points the other way). Curvature κ_i = −∇·n̂_i:
//! * Morris (2000): ∇·n̂_i = Σ_j N_j V_j (n̂_j − n̂_i)·∇_iW_ij / Σ_j N_j V_j W_ij (sums over
//!   neighbours with a normal, i included in the denominator: the kernel-deficit correction);
//! * Adami et al. (2010), reproducing divergence: ∇·n̂_i = d Σ_j N_j V_j (n̂_j − n̂_i)·∇_iW_ij /
//!   Σ_j N_j V_j |r_ij| |∇_iW_ij|, d = 2.
//!
//! Force per unit volume f_i = σ κ_i ∇C_i (towards the centre of curvature on both sides);
//! the state holds f_i/ρ_i. Across a flat-enough interface ∫|∇C| dn = 1, so the pressure jump
//! is σκ (Laplace). At a free surface (no other phase) the difference form gives no force:
//! these models are for two fluids.
//!
//! Units: σ N/m, ∇C 1/m, κ 1/m, f/ρ m/s².

use super::{Interface, SurfaceState};
use crate::kernel::Kernel;
use crate::neighbours::ChunkedLists;
use crate::particles::{Fluid, V2};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

fn eps() -> f64 {
    0.01
}

/// Parameters of both CSF models (`[physics.surface_tension]` with `model = "morris2000"` or
/// `"adami2010"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Surface-tension coefficient σ, N/m.
    pub sigma: f64,
    /// ε of the normal filter |∇C| > ε/h (Morris 2000 uses 0.01), dimensionless.
    #[serde(default = "eps")]
    pub threshold: f64,
    /// Whether each interface's net force is removed ([`super::momentum`]).
    #[serde(default)]
    pub momentum: super::momentum::Momentum,
}

impl Params {
    /// Checks the parameters of the model named `model`; `key` is the section's path in the
    /// case file. The colour and curvature sums include W(0), so the singular `zhang2022`
    /// kernel is refused.
    pub fn validate(
        &self,
        file: &str,
        key: &str,
        model: &str,
        kernel: crate::kernel::KernelKind,
    ) -> Result<(), crate::error::CaseError> {
        use crate::error::{non_negative, positive};
        non_negative(file, &format!("{key}.sigma"), self.sigma)?;
        positive(file, &format!("{key}.threshold"), self.threshold)?;
        if kernel == crate::kernel::KernelKind::Zhang2022 {
            return Err(crate::error::CaseError::invalid(
                file,
                format!("{key}.model"),
                format!(
                    "`{model}` needs a kernel that is finite at r = 0 (its colour and curvature sums include W(0)); the zhang2022 kernel is singular there: use wendland_c2 or cubic_spline"
                ),
            ));
        }
        Ok(())
    }
}

/// Which paper's discretisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// Morris (2000), Int. J. Numer. Meth. Fluids 33:333.
    Morris2000,
    /// Adami, Hu & Adams (2010), J. Comput. Phys. 229:5011.
    Adami2010,
}

/// Runs a CSF model: fills `state` (flag, ∇C, n̂, κ, f/ρ) for the current particle order.
pub fn compute<K: Kernel>(
    form: Form,
    params: &Params,
    fluid: &Fluid,
    nb: &ChunkedLists,
    state: &mut SurfaceState,
) {
    let n = fluid.len();
    state.reset(n);
    let Fluid {
        pos,
        rho,
        mass,
        h,
        phase,
        ..
    } = fluid;
    let per = nb.periodic();
    // Pass 1: colour gradient and normal.
    state
        .grad
        .par_iter_mut()
        .zip(state.normal.par_iter_mut().zip(state.flag.par_iter_mut()))
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (g, (nrm, flag)))| {
            let pbc = per; // a local copy: the image test stays out of the pair loop
            let (xi, phi, rhoi) = (pos[i], phase[i], rho[i]);
            let vi = mass[i] / rhoi;
            let mut s = V2::zeros();
            for &j in nb.get(i) {
                let j = j as usize;
                if phase[j] == phi {
                    continue;
                }
                let rij = pbc.image(xi - pos[j]);
                let hij = 0.5 * (h[i] + h[j]);
                let gw = rij * K::grad_factor(rij.norm(), hij);
                let vj = mass[j] / rho[j];
                s -= match form {
                    Form::Morris2000 => vj * gw,
                    Form::Adami2010 => (vi * vi + vj * vj) / vi * rhoi / (rhoi + rho[j]) * gw,
                };
            }
            *g = s;
            let m = s.norm();
            if m > params.threshold / h[i] {
                *nrm = s / m;
                *flag = Interface::Interface;
            }
        });
    // Pass 2: curvature and force.
    let (grad, normal, flag) = (&state.grad, &state.normal, &state.flag);
    state
        .kappa
        .par_iter_mut()
        .zip(state.accel.par_iter_mut())
        .enumerate()
        .with_min_len(256)
        .for_each(|(i, (k, a))| {
            let pbc = per; // a local copy: the image test stays out of the pair loop
            if flag[i] != Interface::Interface {
                return;
            }
            let (xi, phi, ni) = (pos[i], phase[i], normal[i]);
            let (mut num, mut den) = (0.0, 0.0);
            if form == Form::Morris2000 {
                den += mass[i] / rho[i] * K::w(0.0, h[i]);
            }
            for &j in nb.get(i) {
                let j = j as usize;
                if flag[j] != Interface::Interface {
                    continue;
                }
                let rij = pbc.image(xi - pos[j]);
                let r = rij.norm();
                let hij = 0.5 * (h[i] + h[j]);
                let fw = K::grad_factor(r, hij);
                let vj = mass[j] / rho[j];
                let nj = if phase[j] == phi {
                    normal[j]
                } else {
                    -normal[j]
                };
                num += vj * (nj - ni).dot(&(rij * fw));
                den += match form {
                    Form::Morris2000 => vj * K::w(r, hij),
                    Form::Adami2010 => vj * r * r * fw.abs(),
                };
            }
            let div = match form {
                Form::Morris2000 => num / den,
                Form::Adami2010 => 2.0 * num / den,
            };
            if den > 0.0 && div.is_finite() {
                *k = -div;
                *a = params.sigma * *k * grad[i] / rho[i];
            }
        });
}
