//! Colour-function continuum surface force of Brackbill et al. (1992) in the SPH form of
//! Morris (2000), "Simulating surface tension with smoothed particle hydrodynamics",
//! Int. J. Numer. Meth. Fluids 33:333-353 (his Eqs. 8, 18-20 and the kernel-sum correction of
//! the curvature, Section 3.2). The discretisation is in [`super::csf`].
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

/// Parameters (`[physics.surface_tension]` with `model = "morris2000"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Surface-tension coefficient σ, N/m.
    pub sigma: f64,
    /// ε of the normal filter |∇C| > ε/h (Morris 2000 uses 0.01).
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
    csf::compute::<K>(Form::Morris2000, prm.sigma, prm.threshold, fluid, nb, state);
}
