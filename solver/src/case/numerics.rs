//! The schema of `[numerics]` and `[time.step]`: the lattice, kernel, smoothing length,
//! viscosity, pressure form, diffusion, corrections, integrator and the time-step control, each
//! key with its unit and default (`docs/case-format.md`).

use crate::kernel::KernelKind;
use serde::{Deserialize, Serialize};

/// The lattice the blocks are filled on (`crate::setup::lattice`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LatticeKind {
    /// Δx × Δx cells.
    #[default]
    Square,
    /// Every other row shifted by half a column: the triangular packing of cells of area
    /// near Δx², fitted to the domain box.
    Hexagonal,
}

/// How the smoothing length evolves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SmoothingLength {
    /// h = η Δx for every particle, all run long.
    #[default]
    Fixed,
    /// h_i = η (m_i/ρ_i)^(1/2) (Zhang et al. 2022, Section 4.1.3), pair h_ij = (h_i + h_j)/2.
    Variable,
}

/// Viscous term of the momentum equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Viscosity {
    /// Zhang et al. 2022 Eqs. 4-5: the strain-rate tensor of each particle inside the
    /// symmetric momentum sum (one extra neighbour pass).
    #[default]
    Zhang2022,
    /// Morris, Fox & Zhu 1997 laminar term (one pass).
    Morris1997,
}

/// The pair viscosity of the Morris et al. (1997) term across two phases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ViscosityMean {
    /// μ_i + μ_j (twice the arithmetic mean), as Morris et al. (1997) write it.
    #[default]
    Arithmetic,
    /// 4 μ_i μ_j/(μ_i + μ_j) (twice the harmonic mean; Hu & Adams 2006, J. Comput. Phys.
    /// 213:844): continuity of the shear stress across an interface; equal to the
    /// arithmetic form within one phase.
    Harmonic,
}

/// The density-diffusion term D_i = δ h c0 Σ_j ψ_ij (x_j − x_i)·∇_iW_ij/|x_j − x_i|² V_j,
/// summed over the particle's own phase only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DensityDiffusionForm {
    /// ψ_ij = 2(ρ_j − ρ_i − ρ_ij^H) with the hydrostatic part ρ_ij^H = ρ0 g·(x_j − x_i)/c0²,
    /// linearised with the phase's reference state (Molteni & Colagrossi 2009; Fourtakas et
    /// al. 2019, Comput. Fluids 190:346).
    #[default]
    Fourtakas2019,
    /// ψ_ij = 2(ρ_j − ρ_i) − (⟨∇ρ⟩_i^L + ⟨∇ρ⟩_j^L)·(x_j − x_i) with the renormalised density
    /// gradient of each phase (Antuono et al. 2010, Comput. Phys. Commun. 181:532): consistent
    /// where the support is cut by an interface or a free surface, and zero for the local
    /// hydrostatic gradient at any compression.
    Antuono2010,
}

/// Kernel gradient correction of the force stage (see `scheme::kernel_correction`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum KernelCorrection {
    /// The kernel's gradient as it is.
    #[default]
    None,
    /// ∇W_ij replaced by L_i ∇W_ij, L_i = [Σ_j V_j (x_j − x_i) ⊗ ∇W_ij]⁻¹ (Bonet & Lok
    /// 1999, Comput. Methods Appl. Mech. Engrg. 180:97-115, gradient correction), averaged over the pair
    /// ½(L_i + L_j) in the pair terms so that momentum stays conserved.
    BonetLok1999,
    /// The same with one constant L for every particle: the inverse of the moment matrix of
    /// a particle inside the case's full fill lattice (`numerics.lattice`, its kernel and
    /// η), i.e. Bonet & Lok's L where the particles sit on that lattice. It undoes the
    /// kernel's lattice moment (0.985 for Wendland C2 on the hexagonal lattice at η = 1.3)
    /// and leaves the gradient as antisymmetric and as uniform as it is.
    Lattice,
}

/// Pressure term of the momentum equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PressureForm {
    /// Zhang et al. 2022 Eq. 4: −Σ m_j (p_i/ρ_i² + p_j/ρ_j²) ∇W.
    #[default]
    Zhang2022,
    /// Hu & Adams 2006 (J. Comput. Phys. 213:844), for large density ratios:
    /// −(1/m_i) Σ (V_i² + V_j²) p̃_ij ∇W with p̃_ij = (ρ_j p_i + ρ_i p_j)/(ρ_i + ρ_j).
    HuAdams2006,
}

/// Time integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Verlet scheme of Monaghan (1989) as in DualSPHysics (Crespo et al. 2015, Comput.
    /// Phys. Commun. 187:204): v and ρ leapfrog over two steps, x by Taylor to second order,
    /// and an Euler step every `verlet_reset` steps to couple the two leapfrog chains.
    /// One force evaluation per step.
    #[default]
    Verlet,
    /// Symplectic position-Verlet (Leimkuhler, Reich & Skeel 1996; DualSPHysics): predictor
    /// to the half step, forces there, corrector; density by the exact update of
    /// dρ/dt = −ρ ∇·v over the step. Two force evaluations per step.
    Symplectic,
}

/// Discretisation choices.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Numerics {
    /// Lattice spacing Δx, m.
    pub dx: f64,
    /// The lattice the blocks are filled on (`crate::setup::lattice`).
    #[serde(default)]
    pub lattice: LatticeKind,
    /// Smoothing kernel.
    pub kernel: KernelKind,
    /// η: h = η Δx (fixed) or h = η (m/ρ)^(1/2) (variable); dimensionless.
    pub eta: f64,
    /// Fixed or variable smoothing length.
    #[serde(default)]
    pub smoothing_length: SmoothingLength,
    /// Viscous term.
    #[serde(default)]
    pub viscosity: Viscosity,
    /// Pair viscosity of the Morris term between phases.
    #[serde(default)]
    pub viscosity_mean: ViscosityMean,
    /// Monaghan (1992) artificial viscosity α, dimensionless; 0 switches it off.
    #[serde(default)]
    pub artificial_viscosity: f64,
    /// Density diffusion δ of Molteni & Colagrossi (2009) with the hydrostatic correction of
    /// Fourtakas et al. (2019, Comput. Fluids 190:346), linearised; dimensionless, within a
    /// phase only; 0 switches it off.
    #[serde(default)]
    pub density_diffusion: f64,
    /// Form of the density-diffusion term (with `density_diffusion` > 0).
    #[serde(default)]
    pub density_diffusion_form: DensityDiffusionForm,
    /// Pressure term of the momentum equation.
    #[serde(default)]
    pub pressure_form: PressureForm,
    /// Kernel gradient correction of the continuity, pressure and viscous-stress terms.
    #[serde(default)]
    pub kernel_correction: KernelCorrection,
    /// Time integrator.
    #[serde(default)]
    pub integrator: Integrator,
    /// Verlet only: an Euler step every this many steps. The leapfrog chains amplify the
    /// diffusive terms (viscosity, density diffusion) between resets: on the hydrostatic tank
    /// with δ = 0.1 a reset every 40 steps (DualSPHysics' default) diverged and every 10 held.
    #[serde(default = "default_verlet_reset")]
    pub verlet_reset: u64,
    /// Particle shifting (`[numerics.shifting]`, see `crate::scheme::regularisation::shifting`), if any.
    #[serde(default)]
    pub shifting: Option<super::regularisation::Shifting>,
    /// The transport-velocity formulation (`[numerics.transport_velocity]`, see
    /// `crate::scheme::regularisation::transport_velocity`), if any; not together with `shifting`.
    #[serde(default)]
    pub transport_velocity: Option<super::regularisation::TransportVelocity>,
    /// Skin of the reused neighbour lists (Verlet lists), as a fraction of the support
    /// 2 h_max; 0 searches afresh at every evaluation. With a skin s the search lists every
    /// pair within (h_i + h_j) + 2 s h_max and later evaluations only filter those lists,
    /// until some particle has moved (plus grown its h) by half the skin
    /// (`crate::scheme::list_reuse`). The default 0.1 was measured on the harness's cases
    /// (docs/performance.md); results differ from a fresh search by round-off only.
    #[serde(default = "default_neighbour_skin")]
    pub neighbour_skin: f64,
    /// The hydrostatic split of the pressure terms (`[numerics.pressure_split]`), if any.
    #[serde(default)]
    pub pressure_split: Option<PressureSplit>,
    /// Whether the momentum equation adds (∇v)ᵀ·∇μ/ρ, the part of ∇·(μ(∇v + ∇vᵀ)) that the
    /// Morris et al. (1997) Laplacian leaves out where μ varies (`crate::scheme::viscous_transpose`);
    /// `viscosity = "morris1997"` only.
    #[serde(default)]
    pub viscosity_transpose: bool,
}

/// The pressure terms of the momentum equation read p − p_h, with p_h(x) = p_b + ρ0 g·(x −
/// (0, surface)) the hydrostatic column of one phase (ρ0 its reference density, its free
/// surface at y = `surface` for gravity along −y; p_b its background pressure p0 with
/// `background = true`, else 0), and the gradient of p_h is added exactly:
/// −∇p/ρ = −∇(p − p_h)/ρ − (ρ0/ρ) g (`crate::scheme::pressure`). The continuum equations are
/// unchanged; the SPH pressure sums see only the departure from the column, so their
/// zeroth-order error, which scales with the absolute pressure a particle carries, no longer
/// grows with depth, and with `background` no longer carries p0 either (whose share of the
/// error otherwise acts as a drag on a moving interface; see docs/model.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressureSplit {
    /// The phase whose column is split off (its ρ0).
    pub phase: String,
    /// Height of the column's free surface (p_h = p_b there), m.
    pub surface: f64,
    /// Whether p_h also holds the phase's background pressure p0 (uniform, so only the pair
    /// sums' error changes). Without another regulariser the particles then lose the order
    /// p0 gave them: pair it with `transport_velocity`.
    #[serde(default)]
    pub background: bool,
}

fn default_verlet_reset() -> u64 {
    10
}

fn default_neighbour_skin() -> f64 {
    0.1
}

/// Time-step control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum StepControl {
    /// A fixed step (the paper uses 5e-5 s in every case).
    Fixed {
        /// Step, s.
        dt: f64,
    },
    /// The smallest of the acoustic, viscous, body-force (and capillary) limits.
    Adaptive {
        /// Courant number of the acoustic limit C h/(c + |v|).
        #[serde(default = "default_cfl")]
        cfl: f64,
        /// Coefficient of the viscous limit C ρ h²/μ.
        #[serde(default = "default_viscous")]
        viscous: f64,
        /// Coefficient of the body-force limit C (h/|a|)^(1/2).
        #[serde(default = "default_force")]
        force: f64,
        /// Largest step allowed, s.
        #[serde(default)]
        max_dt: Option<f64>,
        /// A step below this stops the run as diverged, s.
        #[serde(default = "default_min_dt")]
        min_dt: f64,
    },
}

/// Default Courant number of the acoustic limit.
pub const DEFAULT_CFL: f64 = 0.25;
/// Default coefficient of the viscous limit.
pub const DEFAULT_VISCOUS: f64 = 0.125;
/// Default coefficient of the body-force limit.
pub const DEFAULT_FORCE: f64 = 0.25;
/// Default smallest adaptive step before a run counts as diverged, s.
pub const DEFAULT_MIN_DT: f64 = 1e-12;

fn default_cfl() -> f64 {
    DEFAULT_CFL
}
fn default_viscous() -> f64 {
    DEFAULT_VISCOUS
}
fn default_force() -> f64 {
    DEFAULT_FORCE
}
fn default_min_dt() -> f64 {
    DEFAULT_MIN_DT
}
