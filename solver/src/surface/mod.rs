//! Surface-tension models and the per-particle interface state they produce.
//!
//! | `physics.surface_tension.model` | module | reference |
//! |---|---|---|
//! | `zhang2022` | [`zhang2022`] | Zhang et al. 2022, Energies 15:7132, Eqs. 7, 11-16 |
//! | `morris2000` | [`morris2000`] | Morris 2000, Int. J. Numer. Meth. Fluids 33:333 (CSF of Brackbill et al. 1992) |
//! | `adami2010` | [`adami2010`] | Adami, Hu & Adams 2010, J. Comput. Phys. 229:5011 |
//!
//! Every model fills a [`SurfaceState`]: for each fluid particle its interface flag, the
//! curvature κ (1/m), the unit normal n and the surface-tension acceleration f_S/ρ (m/s²),
//! which the momentum equation adds (Eq. 4). Each interface's net force is then removed
//! ([`momentum`]) unless the case keeps the model's force as computed.

pub mod adami2010;
pub mod csf;
pub mod momentum;
pub mod morris2000;
pub mod zhang2022;

use crate::particles::V2;
use serde::{Deserialize, Serialize};

/// Surface-tension settings of a case (`[physics.surface_tension]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum SurfaceTension {
    /// The particle-scale model of Zhang et al. 2022.
    Zhang2022(zhang2022::Params),
    /// Colour-function CSF, Morris 2000.
    Morris2000(csf::Params),
    /// Multi-phase CSF with reproducing divergence, Adami, Hu & Adams 2010.
    Adami2010(csf::Params),
}

impl SurfaceTension {
    /// Surface-tension coefficient σ, N/m.
    pub fn sigma(&self) -> f64 {
        match self {
            SurfaceTension::Zhang2022(p) => p.sigma,
            SurfaceTension::Morris2000(p) => p.sigma,
            SurfaceTension::Adami2010(p) => p.sigma,
        }
    }

    /// Whether the model's force keeps momentum ([`momentum`]).
    pub fn momentum(&self) -> momentum::Momentum {
        match self {
            SurfaceTension::Zhang2022(p) => p.momentum,
            SurfaceTension::Morris2000(p) => p.momentum,
            SurfaceTension::Adami2010(p) => p.momentum,
        }
    }

    /// Model name.
    pub fn name(&self) -> &'static str {
        match self {
            SurfaceTension::Zhang2022(_) => "zhang2022",
            SurfaceTension::Morris2000(_) => "morris2000",
            SurfaceTension::Adami2010(_) => "adami2010",
        }
    }
}

/// Buffers the surface-tension stage reuses between steps (no allocation while stepping).
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    /// The zhang2022 model's.
    pub zhang2022: zhang2022::Scratch,
    /// The momentum correction's.
    pub momentum: momentum::Scratch,
}

/// Interface classification of a particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[repr(u8)]
pub enum Interface {
    /// Not on an interface.
    #[default]
    Bulk = 0,
    /// On an interface with another phase (Eq. 11) and carrying a force.
    Interface = 1,
    /// On a free surface (single-phase side against void) and carrying a force.
    FreeSurface = 2,
    /// On an interface, but its local curve could not be fitted (too few interface
    /// neighbours or a degenerate fit): no force.
    NoFit = 3,
}

/// Per-particle results of the surface-tension stage, in the fluid store's current order.
#[derive(Debug, Clone, Default)]
pub struct SurfaceState {
    /// Classification.
    pub flag: Vec<Interface>,
    /// Curvature κ, 1/m (0 where not fitted).
    pub kappa: Vec<f64>,
    /// Unit normal the force acts along.
    pub normal: Vec<V2>,
    /// Surface-tension acceleration f_S/ρ, m/s².
    pub accel: Vec<V2>,
    /// Local band thickness ℓ used in the normalisation, m (zhang2022 only).
    pub band: Vec<f64>,
    /// Colour gradient ∇C, 1/m (CSF models only).
    pub grad: Vec<V2>,
}

impl SurfaceState {
    /// Resizes every column to n, zeroed.
    pub fn reset(&mut self, n: usize) {
        self.flag.clear();
        self.flag.resize(n, Interface::Bulk);
        self.kappa.clear();
        self.kappa.resize(n, 0.0);
        self.normal.clear();
        self.normal.resize(n, V2::zeros());
        self.accel.clear();
        self.accel.resize(n, V2::zeros());
        self.band.clear();
        self.band.resize(n, 0.0);
        self.grad.clear();
        self.grad.resize(n, V2::zeros());
    }
}
