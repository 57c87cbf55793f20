//! The case-file schema: every section and key, with its unit and default
//! (`docs/case-format.md` lists them for users).

use crate::kernel::KernelKind;
use serde::{Deserialize, Serialize};

/// A complete case: geometry, phases, numerics, time and physics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Format version; must equal [`super::CASE_VERSION`].
    pub version: u32,
    /// Short name used in outputs.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The box that holds the fluid (m). Walls are built outside it.
    pub domain: Domain,
    /// Solid walls on the sides of the domain box.
    #[serde(default)]
    pub walls: Walls,
    /// Sides of the domain box that are not walls: periodic pairs.
    #[serde(default, skip_serializing_if = "Boundaries::is_empty")]
    pub boundaries: Boundaries,
    /// Fluid phases (at least one).
    pub phases: Vec<Phase>,
    /// Blocks of particles on the global lattice.
    pub blocks: Vec<Block>,
    /// Initial state beyond rest: hydrostatic pressure.
    #[serde(default)]
    pub initial: Initial,
    /// Discretisation choices.
    pub numerics: Numerics,
    /// End time, output interval and step control.
    pub time: Time,
    /// Body forces and interfacial forces.
    #[serde(default)]
    pub physics: Physics,
    /// Health checks that stop a run that blew up.
    #[serde(default)]
    pub health: Health,
    /// Probes the harness records over time (`[[probes]]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub probes: Vec<super::probes::Probe>,
    /// Checks the harness makes on the probes (`[[checks]]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub checks: Vec<super::probes::DeclaredCheck>,
}

/// The fluid domain box, m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Lower-left corner [x, y], m.
    pub min: [f64; 2],
    /// Upper-right corner [x, y], m.
    pub max: [f64; 2],
}

/// A side of the domain box.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// x = domain.min\[0\].
    Left,
    /// x = domain.max\[0\].
    Right,
    /// y = domain.min\[1\].
    Bottom,
    /// y = domain.max\[1\].
    Top,
}

impl Default for Walls {
    fn default() -> Self {
        Walls {
            sides: Vec::new(),
            condition: WallCondition::NoSlip,
            free_slip_sides: Vec::new(),
            layers: None,
            clamp_negative_pressure: true,
            guard: false,
            velocity: std::collections::BTreeMap::new(),
        }
    }
}

/// Boundaries of the domain box other than walls.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Boundaries {
    /// Pairs of opposite sides that are periodic (`[["left", "right"]]`, `[["bottom",
    /// "top"]]` or both; see `crate::periodic`): the box's length along the pair must be a
    /// whole number of Δx and hold at least three kernel supports 2ηΔx, and neither side
    /// may carry a wall.
    #[serde(default)]
    pub periodic: Vec<[Side; 2]>,
}

impl Boundaries {
    /// Whether nothing is set.
    pub fn is_empty(&self) -> bool {
        self.periodic.is_empty()
    }
}

impl Side {
    /// The side across the box.
    pub fn opposite(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
            Side::Bottom => Side::Top,
            Side::Top => Side::Bottom,
        }
    }

    /// The axis normal to the side (0 = x, 1 = y).
    pub fn axis(self) -> usize {
        match self {
            Side::Left | Side::Right => 0,
            Side::Bottom | Side::Top => 1,
        }
    }
}

/// Velocity condition at the walls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum WallCondition {
    /// Ghost velocity 2 v_wall − ṽ (Adami et al. 2012, Eq. 22-23).
    #[default]
    NoSlip,
    /// No viscous interaction with the wall.
    FreeSlip,
}

/// Walls: layers of dummy particles outside the domain box (Adami, Hu & Adams 2012).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Walls {
    /// Sides that carry a wall; the others are open.
    #[serde(default)]
    pub sides: Vec<Side>,
    /// Velocity condition on every wall side, unless overridden per side below.
    #[serde(default)]
    pub condition: WallCondition,
    /// Sides with free slip even when `condition` is no-slip (e.g. Hysing's side walls).
    #[serde(default)]
    pub free_slip_sides: Vec<Side>,
    /// Layers of wall particles; default ceil(2.4 η), enough for the support 2h.
    #[serde(default)]
    pub layers: Option<usize>,
    /// Clamp the extrapolated wall pressure at zero: a negative p_w pulls free-surface
    /// particles onto the wall (measured: without it the dry dam break lost a particle
    /// through the back wall at t = 0.07 s).
    #[serde(default = "default_true")]
    pub clamp_negative_pressure: bool,
    /// Mirror back a fluid particle that passed the face of a walled side by at most Δx/2
    /// (the `boundary::guard` module); it acts only on a particle the walls did not stop. Off by
    /// default: a run that has blown up then goes on with particles held at the walls
    /// instead of stopping when one leaves (measured: the quick square-bubble runs took
    /// 10-30 times as many steps to diverge).
    #[serde(default)]
    pub guard: bool,
    /// Velocity of the wall on a side, [u, v] in m/s (`velocity = { top = [1.0, 0.0] }`);
    /// sides not listed are at rest. The wall particles keep their places and carry the
    /// velocity into the no-slip condition, the continuity term and Π_ij, which models a
    /// wall sliding along itself (Couette flow): the velocity must be tangential to the
    /// side. A corner particle moves only if every walled side it lies beyond has the same
    /// velocity.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub velocity: std::collections::BTreeMap<Side, [f64; 2]>,
}

fn default_true() -> bool {
    true
}

/// Equation of state, Zhang et al. 2022 Eq. 8: p = p_r ((ρ/ρ0)^γ − 1) + p0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Eos {
    /// Reference pressure p_r, Pa (= ρ0 c0²/γ for a sound speed c0).
    pub p_r: f64,
    /// Exponent γ, dimensionless.
    pub gamma: f64,
    /// Background pressure p0, Pa.
    #[serde(default)]
    pub p0: f64,
}

/// A fluid phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Phase {
    /// Name referred to by blocks.
    pub name: String,
    /// Reference density ρ0, kg/m³.
    pub rho0: f64,
    /// Dynamic viscosity μ, Pa·s.
    pub mu: f64,
    /// Equation of state.
    pub eos: Eos,
}

/// A geometric shape on the plane, m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Shape {
    /// Axis-aligned rectangle.
    Rectangle {
        /// Lower-left corner, m.
        min: [f64; 2],
        /// Upper-right corner, m.
        max: [f64; 2],
    },
    /// Disk.
    Circle {
        /// Centre, m.
        center: [f64; 2],
        /// Radius, m.
        radius: f64,
    },
    /// Axis-aligned ellipse (x − c_x)²/a² + (y − c_y)²/b² < 1.
    Ellipse {
        /// Centre, m.
        center: [f64; 2],
        /// Semi-axes [a along x, b along y], m.
        semi_axes: [f64; 2],
    },
}

impl Shape {
    /// Whether the point lies inside (boundary included for rectangles' lower edges only,
    /// so adjacent rectangles never share a lattice point).
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match self {
            Shape::Rectangle { min, max } => x >= min[0] && x < max[0] && y >= min[1] && y < max[1],
            Shape::Circle { center, radius } => {
                let (dx, dy) = (x - center[0], y - center[1]);
                dx * dx + dy * dy < radius * radius
            }
            Shape::Ellipse { center, semi_axes } => {
                let (u, v) = (
                    (x - center[0]) / semi_axes[0],
                    (y - center[1]) / semi_axes[1],
                );
                u * u + v * v < 1.0
            }
        }
    }

    /// Bounding box (min, max), m.
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        match self {
            Shape::Rectangle { min, max } => (*min, *max),
            Shape::Circle { center, radius } => (
                [center[0] - radius, center[1] - radius],
                [center[0] + radius, center[1] + radius],
            ),
            Shape::Ellipse { center, semi_axes } => (
                [center[0] - semi_axes[0], center[1] - semi_axes[1]],
                [center[0] + semi_axes[0], center[1] + semi_axes[1]],
            ),
        }
    }

    /// Area, m².
    pub fn area(&self) -> f64 {
        match self {
            Shape::Rectangle { min, max } => (max[0] - min[0]) * (max[1] - min[1]),
            Shape::Circle { radius, .. } => std::f64::consts::PI * radius * radius,
            Shape::Ellipse { semi_axes, .. } => std::f64::consts::PI * semi_axes[0] * semi_axes[1],
        }
    }
}

/// A block of particles of one phase: a shape with optional holes, filled on the global
/// lattice (`numerics.lattice`; square: x = domain.min + (i + ½) Δx).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Block {
    /// Name of the phase.
    pub phase: String,
    /// Region to fill.
    pub shape: Shape,
    /// Regions cut out of `shape`.
    #[serde(default)]
    pub cut: Vec<Shape>,
    /// Label carried by every particle of the block (e.g. "lb", "ub"), for probes.
    #[serde(default)]
    pub label: Option<String>,
    /// Initial velocity [u, v], m/s.
    #[serde(default)]
    pub velocity: [f64; 2],
    /// Initial velocity as expressions of x and y (m) for [u, v], m/s (see
    /// [`crate::case::field`]); instead of `velocity`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_field: Option<[String; 2]>,
    /// Initial pressure as an expression of x and y (m), Pa: each particle gets the density
    /// its phase's EOS gives at that pressure, and the mass ρ × its lattice cell's area
    /// (instead of `initial.hydrostatic`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_field: Option<String>,
    /// Free-surface height of this block's hydrostatic column, m; overrides
    /// `initial.hydrostatic.surface` (e.g. a reservoir beside shallower tail water).
    #[serde(default)]
    pub hydrostatic_surface: Option<f64>,
}

/// Initial state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// Hydrostatic initial pressure under gravity, if set.
    #[serde(default)]
    pub hydrostatic: Option<Hydrostatic>,
    /// Correct the initial pressure so that the first accelerations are divergence-free
    /// (`crate::projection`), if set.
    #[serde(default)]
    pub projection: Option<Projection>,
}

/// The initial pressure's projection (`crate::projection`): a pressure correction p′ solved
/// on a grid over the domain box and added to every particle's pressure (its density and
/// mass follow through its EOS; in a box full of fluid a constant keeps the total mass),
/// then the rates recomputed, `passes` times.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Projection {
    /// Grid spacing in units of Δx.
    #[serde(default = "default_projection_cell")]
    pub cell: f64,
    /// How many times the correction is solved and the rates recomputed.
    #[serde(default = "default_projection_passes")]
    pub passes: usize,
}

fn default_projection_cell() -> f64 {
    2.0
}

fn default_projection_passes() -> usize {
    8
}

/// Hydrostatic initial state: the pressure of a column of `phase` whose free surface is at
/// height `surface`, integrated exactly through the phase's EOS (compressible column);
/// every particle gets the density its own phase's EOS gives at that pressure, and the mass
/// ρ × its lattice cell's area.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hydrostatic {
    /// Phase of the column (the liquid).
    pub phase: String,
    /// Height of the free surface, m (where p = p0 of that phase).
    pub surface: f64,
}

/// The lattice the blocks are filled on (`crate::lattice`).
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
    /// The lattice the blocks are filled on (`crate::lattice`).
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
    /// Particle shifting (`[numerics.shifting]`, see `crate::shifting`), if any.
    #[serde(default)]
    pub shifting: Option<crate::shifting::Params>,
    /// The transport-velocity formulation (`[numerics.transport_velocity]`, see
    /// `crate::transport_velocity`), if any; not together with `shifting`.
    #[serde(default)]
    pub transport_velocity: Option<crate::transport_velocity::Params>,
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

/// End time and output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// Simulated end time, s.
    pub end: f64,
    /// Interval between outputs (probes and snapshots), s.
    pub output_interval: f64,
    /// Step control.
    pub step: StepControl,
}

/// Explicit buoyancy, Zhang et al. 2022 Eq. 6: f_B = −((ρ_l − ρ_i)/ρ_l) g on every particle
/// of a phase other than the liquid, with ρ_l the liquid's reference density.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExplicitBuoyancy {
    /// Name of the liquid phase.
    pub liquid: String,
}

/// Body forces and interfacial forces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// Gravity [gx, gy], m/s².
    #[serde(default)]
    pub gravity: [f64; 2],
    /// The optional buoyancy term of Eq. 6.
    #[serde(default)]
    pub explicit_buoyancy: Option<ExplicitBuoyancy>,
    /// Surface-tension model, if any (`[physics.surface_tension]`, see `crate::surface`).
    #[serde(default)]
    pub surface_tension: Option<crate::surface::SurfaceTension>,
}

/// Health checks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Health {
    /// Allowed relative density band: a particle stops the run when
    /// ρ/ρ0 leaves [1 − band, 1 + band] (ρ0 of its phase). Dimensionless.
    #[serde(default = "default_band")]
    pub density_band: f64,
    /// Extra margin around the domain box before a particle counts as having left it, m.
    #[serde(default)]
    pub domain_margin: f64,
}

fn default_band() -> f64 {
    0.5
}

impl Default for Health {
    fn default() -> Self {
        Health {
            density_band: default_band(),
            domain_margin: 0.0,
        }
    }
}
