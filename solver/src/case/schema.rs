//! The case-file schema: every section and key, with its unit and default
//! (`docs/case-format.md` lists them for users).

use super::numerics::{Numerics, StepControl};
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
            guard: true,
            velocity: std::collections::BTreeMap::new(),
        }
    }
}

/// Boundaries of the domain box other than walls.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Boundaries {
    /// Pairs of opposite sides that are periodic (`[["left", "right"]]`, `[["bottom",
    /// "top"]]` or both; see `crate::neighbours::periodic`): the box's length along the pair must be a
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
    /// (the `boundary::guard` module); it acts only on a particle the walls did not stop. On
    /// by default; a run that needs it for more than `health.guard_rate` of its particles
    /// per step is stopped as blowing up against the walls.
    #[serde(default = "default_true")]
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
    /// (`crate::setup::projection`), if set.
    #[serde(default)]
    pub projection: Option<Projection>,
}

/// The initial pressure's projection (`crate::setup::projection`): a pressure correction p′ solved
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
    /// The largest share of the fluid particles the wall guard may move back per step,
    /// averaged over the last 100 steps, before the run is stopped as blowing up against the
    /// walls (`boundary::guard::Rate`). Dimensionless. The default, 5 %, is five times the
    /// largest rate of the harshest flow the walls are tested with (a jet at Mach 0.4 on a
    /// free-slip wall, symplectic: 1.03 %; `solver/tests/walls.rs`).
    #[serde(default = "default_guard_rate")]
    pub guard_rate: f64,
}

fn default_guard_rate() -> f64 {
    0.05
}

fn default_band() -> f64 {
    0.5
}

impl Default for Health {
    fn default() -> Self {
        Health {
            density_band: default_band(),
            domain_margin: 0.0,
            guard_rate: default_guard_rate(),
        }
    }
}
