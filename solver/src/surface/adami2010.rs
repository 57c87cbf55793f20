//! The multi-phase surface-tension formulation of Adami, Hu & Adams (2010), "A new
//! surface-tension formulation for multi-phase SPH using a reproducing divergence
//! approximation", J. Comput. Phys. 229:5011-5021: the density-weighted colour gradient (their
//! Eqs. 10-11) and the reproducing divergence for the curvature (their Eq. 20), with the force
//! σκ∇C. The discretisation is in [`super::csf`].
//!
//! Units: σ N/m; `threshold` ε dimensionless (a normal is kept where |∇C| > ε/h).

use super::csf::{self, Form};
use super::SurfaceState;
use crate::kernel::Kernel;
use crate::neighbours::ChunkedLists;
use crate::particles::Fluid;
use serde::{Deserialize, Serialize};

fn eps() -> f64 {
    0.01
}

/// Parameters (`[physics.surface_tension]` with `model = "adami2010"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Surface-tension coefficient σ, N/m.
    pub sigma: f64,
    /// ε of the normal filter |∇C| > ε/h.
    #[serde(default = "eps")]
    pub threshold: f64,
}

/// Runs the model for the current particle order.
pub fn compute<K: Kernel>(
    prm: &Params,
    fluid: &Fluid,
    nb: &ChunkedLists,
    state: &mut SurfaceState,
) {
    csf::compute::<K>(Form::Adami2010, prm.sigma, prm.threshold, fluid, nb, state);
}
