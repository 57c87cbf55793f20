//! Case files: TOML, versioned, SI units, unknown keys rejected.
//!
//! The format is documented key by key in `docs/case-format.md`. Loading happens in three
//! steps, each of which reports the file, the key path and the problem:
//! 1. TOML syntax (`toml`), with line and column;
//! 2. the schema (`serde`, `deny_unknown_fields`), with the key path from
//!    `serde_path_to_error`;
//! 3. semantic checks ([`Case::validate`]): ranges, references between sections, geometry.
//!
//! Overrides (`--set numerics.kernel=wendland_c2`) are applied to the TOML tree between steps
//! 1 and 2, so an overridden value is checked exactly like a written one.

use crate::error::CaseError;
use crate::kernel::KernelKind;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The case-file format version this solver reads.
pub const CASE_VERSION: u32 = 1;

/// Largest particle count a case may ask for before it is refused up front.
pub const MAX_PARTICLES: usize = 20_000_000;

/// Approximate memory per fluid particle, bytes (columns, scratch and neighbour lists).
pub const BYTES_PER_PARTICLE: usize = 600;

/// A complete case: geometry, phases, numerics, time and physics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Format version; must equal [`CASE_VERSION`].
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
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
        }
    }

    /// Area, m².
    pub fn area(&self) -> f64 {
        match self {
            Shape::Rectangle { min, max } => (max[0] - min[0]) * (max[1] - min[1]),
            Shape::Circle { radius, .. } => std::f64::consts::PI * radius * radius,
        }
    }
}

/// A block of particles of one phase: a shape with optional holes, filled on the global
/// lattice x = domain.min + (i + ½) Δx.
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
}

/// Hydrostatic initial state: the pressure of a column of `phase` whose free surface is at
/// height `surface`, integrated exactly through the phase's EOS (compressible column);
/// every particle gets the density its own phase's EOS gives at that pressure, and the mass
/// ρ Δx² of its lattice cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hydrostatic {
    /// Phase of the column (the liquid).
    pub phase: String,
    /// Height of the free surface, m (where p = p0 of that phase).
    pub surface: f64,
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
    /// Monaghan (1992) artificial viscosity α, dimensionless; 0 switches it off.
    #[serde(default)]
    pub artificial_viscosity: f64,
    /// Density diffusion δ of Molteni & Colagrossi (2009) with the hydrostatic correction of
    /// Fourtakas et al. (2019, Comput. Fluids 190:346), linearised; dimensionless, within a
    /// phase only; 0 switches it off.
    #[serde(default)]
    pub density_diffusion: f64,
    /// Pressure term of the momentum equation.
    #[serde(default)]
    pub pressure_form: PressureForm,
    /// Time integrator.
    #[serde(default)]
    pub integrator: Integrator,
    /// Verlet only: an Euler step every this many steps. The leapfrog chains amplify the
    /// diffusive terms (viscosity, density diffusion) between resets: on the hydrostatic tank
    /// with δ = 0.1 a reset every 40 steps (DualSPHysics' default) diverged and every 10 held.
    #[serde(default = "default_verlet_reset")]
    pub verlet_reset: u64,
}

fn default_verlet_reset() -> u64 {
    10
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

fn default_cfl() -> f64 {
    0.25
}
fn default_viscous() -> f64 {
    0.125
}
fn default_force() -> f64 {
    0.25
}
fn default_min_dt() -> f64 {
    1e-12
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

/// Splits one `KEY=VALUE` override (the form of `validation run --set`), trimming both
/// sides; the message names what is wrong.
pub fn parse_override(s: &str) -> Result<(String, String), String> {
    let (k, v) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}` is not KEY=VALUE (for example numerics.dx=0.01)"))?;
    if k.trim().is_empty() {
        return Err(format!("`{s}` has an empty key"));
    }
    Ok((k.trim().to_string(), v.trim().to_string()))
}

impl Case {
    /// Reads, parses and validates a case file.
    pub fn from_file(path: &Path) -> Result<Case, CaseError> {
        Self::from_file_with_overrides(path, &[])
    }

    /// Reads a case file and applies `key=value` overrides before validation.
    pub fn from_file_with_overrides(
        path: &Path,
        overrides: &[(String, String)],
    ) -> Result<Case, CaseError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| CaseError::Io {
            file: file.clone(),
            problem: e.to_string(),
        })?;
        Self::from_toml_str(&text, &file, overrides)
    }

    /// Parses and validates TOML text; `file` names the source in error messages.
    pub fn from_toml_str(
        text: &str,
        file: &str,
        overrides: &[(String, String)],
    ) -> Result<Case, CaseError> {
        let mut tree: toml::Table = text.parse::<toml::Table>().map_err(|e| {
            let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((1, 1));
            CaseError::Syntax {
                file: file.to_string(),
                line,
                column,
                problem: one_line(e.message()),
            }
        })?;
        for (key, value) in overrides {
            apply_override(&mut tree, key, value)
                .map_err(|problem| CaseError::invalid(file, key.clone(), problem))?;
        }
        let case: Case = serde_path_to_error::deserialize(toml::Value::Table(tree)).map_err(
            |e: serde_path_to_error::Error<toml::de::Error>| {
                let mut key = path_string(e.path());
                let mut problem = one_line(e.inner().message());
                // "missing field `x`" at path P: name the missing key itself, P.x.
                if let Some(rest) = problem.strip_prefix("missing field `") {
                    if let Some(name) = rest.strip_suffix('`') {
                        key = if key == "(top level)" {
                            name.to_string()
                        } else {
                            format!("{key}.{name}")
                        };
                        problem = "is required but missing".to_string();
                    }
                }
                CaseError::invalid(file, key, problem)
            },
        )?;
        case.validate(file)?;
        Ok(case)
    }

    /// Serialises the case back to TOML (for result folders and checkpoints).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).expect("a Case always serialises")
    }

    /// Index of the phase named `name`.
    pub fn phase_index(&self, name: &str) -> Option<usize> {
        self.phases.iter().position(|p| p.name == name)
    }

    /// Estimated number of fluid particles (lattice points in blocks), without building them.
    pub fn estimated_particles(&self) -> f64 {
        let dx2 = self.numerics.dx * self.numerics.dx;
        self.blocks
            .iter()
            .map(|b| {
                let cut: f64 = b.cut.iter().map(|c| c.area()).sum();
                ((b.shape.area() - cut).max(0.0)) / dx2
            })
            .sum()
    }

    /// Semantic checks; every error names the key.
    pub fn validate(&self, file: &str) -> Result<(), CaseError> {
        let bad = |key: &str, problem: String| Err(CaseError::invalid(file, key, problem));
        if self.version != CASE_VERSION {
            return bad(
                "version",
                format!(
                    "this solver reads case format version {CASE_VERSION}, the file says {}",
                    self.version
                ),
            );
        }
        if self.name.trim().is_empty() {
            return bad("name", "must not be empty".into());
        }
        for k in 0..2 {
            for (key, v) in [
                ("domain.min", self.domain.min[k]),
                ("domain.max", self.domain.max[k]),
            ] {
                if !v.is_finite() {
                    return bad(
                        &format!("{key}[{k}]"),
                        format!("must be a finite number, got {v}"),
                    );
                }
            }
            if self.domain.max[k] <= self.domain.min[k] {
                return bad(
                    &format!("domain.max[{k}]"),
                    format!(
                        "must be greater than domain.min[{k}] = {}, got {}",
                        self.domain.min[k], self.domain.max[k]
                    ),
                );
            }
        }
        let n = &self.numerics;
        positive(file, "numerics.dx", n.dx)?;
        positive(file, "numerics.eta", n.eta)?;
        if n.eta < 0.5 || n.eta > 4.0 {
            return bad(
                "numerics.eta",
                format!("must lie in [0.5, 4] (h/Δx), got {}", n.eta),
            );
        }
        non_negative(
            file,
            "numerics.artificial_viscosity",
            n.artificial_viscosity,
        )?;
        non_negative(file, "numerics.density_diffusion", n.density_diffusion)?;
        if n.verlet_reset == 0 {
            return bad("numerics.verlet_reset", "must be at least 1".into());
        }
        if let Some(l) = self.walls.layers {
            if l == 0 || l > 16 {
                return bad("walls.layers", format!("must lie in 1..=16, got {l}"));
            }
        }
        if self.phases.is_empty() {
            return bad("phases", "at least one phase is needed".into());
        }
        if self.phases.len() > 255 {
            return bad("phases", "at most 255 phases".into());
        }
        for (i, b) in self.blocks.iter().enumerate() {
            if self.phase_index(&b.phase).is_none() {
                let names: Vec<_> = self.phases.iter().map(|p| p.name.as_str()).collect();
                return bad(
                    &format!("blocks[{i}].phase"),
                    format!(
                        "no phase named `{}` (phases: {})",
                        b.phase,
                        names.join(", ")
                    ),
                );
            }
        }
        for (i, p) in self.phases.iter().enumerate() {
            let k = |s: &str| format!("phases[{i}].{s}");
            if p.name.trim().is_empty() {
                return bad(&k("name"), "must not be empty".into());
            }
            if self.phases[..i].iter().any(|q| q.name == p.name) {
                return bad(&k("name"), format!("phase name `{}` is used twice", p.name));
            }
            positive(file, &k("rho0"), p.rho0)?;
            non_negative(file, &k("mu"), p.mu)?;
            positive(file, &k("eos.p_r"), p.eos.p_r)?;
            positive(file, &k("eos.gamma"), p.eos.gamma)?;
            finite(file, &k("eos.p0"), p.eos.p0)?;
            if !self.blocks.iter().any(|b| b.phase == p.name) {
                return bad(
                    &k("name"),
                    format!("phase `{}` is used by no block", p.name),
                );
            }
        }
        if self.blocks.is_empty() {
            return bad("blocks", "at least one block is needed".into());
        }
        for (i, b) in self.blocks.iter().enumerate() {
            let k = |s: &str| format!("blocks[{i}].{s}");
            if self.phase_index(&b.phase).is_none() {
                let names: Vec<_> = self.phases.iter().map(|p| p.name.as_str()).collect();
                return bad(
                    &k("phase"),
                    format!(
                        "no phase named `{}` (phases: {})",
                        b.phase,
                        names.join(", ")
                    ),
                );
            }
            check_shape(file, &k("shape"), &b.shape)?;
            for (c, s) in b.cut.iter().enumerate() {
                check_shape(file, &k(&format!("cut[{c}]")), s)?;
            }
            for (c, v) in b.velocity.iter().enumerate() {
                finite(file, &k(&format!("velocity[{c}]")), *v)?;
            }
            if let Some(sf) = b.hydrostatic_surface {
                finite(file, &k("hydrostatic_surface"), sf)?;
                if self.initial.hydrostatic.is_none() {
                    return bad(
                        &k("hydrostatic_surface"),
                        "needs an [initial.hydrostatic] section naming the liquid".into(),
                    );
                }
            }
            let (lo, hi) = b.shape.bounds();
            let (dlo, dhi) = (self.domain.min, self.domain.max);
            let eps = 1e-9 * (dhi[0] - dlo[0]).max(dhi[1] - dlo[1]);
            if lo[0] < dlo[0] - eps
                || lo[1] < dlo[1] - eps
                || hi[0] > dhi[0] + eps
                || hi[1] > dhi[1] + eps
            {
                return bad(
                    &k("shape"),
                    format!(
                        "extends outside the domain [{}, {}] x [{}, {}]: bounds [{}, {}] x [{}, {}]",
                        dlo[0], dhi[0], dlo[1], dhi[1], lo[0], hi[0], lo[1], hi[1]
                    ),
                );
            }
        }
        let est = self.estimated_particles();
        if est > MAX_PARTICLES as f64 {
            return bad(
                "numerics.dx",
                format!(
                    "Δx = {} gives about {:.3e} particles, which would need about {:.1} GiB; the limit is {MAX_PARTICLES}",
                    n.dx,
                    est,
                    est * BYTES_PER_PARTICLE as f64 / (1u64 << 30) as f64
                ),
            );
        }
        let t = &self.time;
        positive(file, "time.end", t.end)?;
        positive(file, "time.output_interval", t.output_interval)?;
        match &t.step {
            StepControl::Fixed { dt } => {
                positive(file, "time.step.dt", *dt)?;
                if *dt > t.end {
                    return bad(
                        "time.step.dt",
                        format!("{dt} s is longer than time.end = {} s", t.end),
                    );
                }
            }
            StepControl::Adaptive {
                cfl,
                viscous,
                force,
                max_dt,
                min_dt,
            } => {
                positive(file, "time.step.cfl", *cfl)?;
                positive(file, "time.step.viscous", *viscous)?;
                positive(file, "time.step.force", *force)?;
                positive(file, "time.step.min_dt", *min_dt)?;
                if let Some(m) = max_dt {
                    positive(file, "time.step.max_dt", *m)?;
                }
                if *cfl > 1.0 {
                    return bad("time.step.cfl", format!("must be at most 1, got {cfl}"));
                }
            }
        }
        for (c, g) in self.physics.gravity.iter().enumerate() {
            finite(file, &format!("physics.gravity[{c}]"), *g)?;
        }
        if let Some(b) = &self.physics.explicit_buoyancy {
            if self.phase_index(&b.liquid).is_none() {
                return bad(
                    "physics.explicit_buoyancy.liquid",
                    format!("no phase named `{}`", b.liquid),
                );
            }
        }
        if let Some(st) = &self.physics.surface_tension {
            match st {
                crate::surface::SurfaceTension::Zhang2022(p) => {
                    let k = "physics.surface_tension";
                    non_negative(file, &format!("{k}.sigma"), p.sigma)?;
                    positive(file, &format!("{k}.c"), p.c)?;
                    positive(
                        file,
                        &format!("{k}.free_surface_threshold"),
                        p.free_surface_threshold,
                    )?;
                    if p.free_surface_threshold >= 1.0 {
                        return bad(
                            &format!("{k}.free_surface_threshold"),
                            format!("must be below 1, got {}", p.free_surface_threshold),
                        );
                    }
                    if p.min_fit_points < 3 {
                        return bad(
                            &format!("{k}.min_fit_points"),
                            format!(
                                "a quadratic needs at least 3 points, got {}",
                                p.min_fit_points
                            ),
                        );
                    }
                }
                crate::surface::SurfaceTension::Morris2000(crate::surface::csf::Params {
                    sigma,
                    threshold,
                })
                | crate::surface::SurfaceTension::Adami2010(crate::surface::csf::Params {
                    sigma,
                    threshold,
                }) => {
                    let k = "physics.surface_tension";
                    non_negative(file, &format!("{k}.sigma"), *sigma)?;
                    positive(file, &format!("{k}.threshold"), *threshold)?;
                    if self.numerics.kernel == crate::kernel::KernelKind::Zhang2022 {
                        return bad(
                            &format!("{k}.model"),
                            format!(
                                "`{}` needs a kernel that is finite at r = 0 (its colour and curvature sums include W(0)); the zhang2022 kernel is singular there: use wendland_c2 or cubic_spline",
                                st.name()
                            ),
                        );
                    }
                }
            }
        }
        if let Some(h) = &self.initial.hydrostatic {
            if self.phase_index(&h.phase).is_none() {
                return bad(
                    "initial.hydrostatic.phase",
                    format!("no phase named `{}`", h.phase),
                );
            }
            finite(file, "initial.hydrostatic.surface", h.surface)?;
        }
        positive(file, "health.density_band", self.health.density_band)?;
        non_negative(file, "health.domain_margin", self.health.domain_margin)?;
        Ok(())
    }
}

fn check_shape(file: &str, key: &str, s: &Shape) -> Result<(), CaseError> {
    match s {
        Shape::Rectangle { min, max } => {
            for k in 0..2 {
                finite(file, &format!("{key}.min[{k}]"), min[k])?;
                finite(file, &format!("{key}.max[{k}]"), max[k])?;
                if max[k] <= min[k] {
                    return Err(CaseError::invalid(
                        file,
                        format!("{key}.max[{k}]"),
                        format!("must be greater than min[{k}] = {}, got {}", min[k], max[k]),
                    ));
                }
            }
        }
        Shape::Circle { center, radius } => {
            finite(file, &format!("{key}.center[0]"), center[0])?;
            finite(file, &format!("{key}.center[1]"), center[1])?;
            positive(file, &format!("{key}.radius"), *radius)?;
        }
    }
    Ok(())
}

fn finite(file: &str, key: &str, v: f64) -> Result<(), CaseError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(CaseError::invalid(
            file,
            key,
            format!("must be a finite number, got {v}"),
        ))
    }
}

fn positive(file: &str, key: &str, v: f64) -> Result<(), CaseError> {
    finite(file, key, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(CaseError::invalid(
            file,
            key,
            format!("must be greater than zero, got {v}"),
        ))
    }
}

fn non_negative(file: &str, key: &str, v: f64) -> Result<(), CaseError> {
    finite(file, key, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(CaseError::invalid(
            file,
            key,
            format!("must not be negative, got {v}"),
        ))
    }
}

fn one_line(s: &str) -> String {
    s.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn path_string(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut s = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => s.push_str(&format!("[{index}]")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(key);
            }
            Segment::Unknown => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push('?');
            }
        }
    }
    if s.is_empty() {
        "(top level)".to_string()
    } else {
        s
    }
}

/// Sets `key` (dotted path, `[i]` for array elements) in the TOML tree to `value`, parsed as a
/// TOML value when it parses (numbers, booleans, arrays, inline tables), else as a string.
/// The key's parent must exist; the key itself may be new (then the schema decides).
pub fn apply_override(tree: &mut toml::Table, key: &str, value: &str) -> Result<(), String> {
    let parsed: toml::Value = match format!("v = {value}").parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").expect("key v was just written"),
        Err(_) => toml::Value::String(value.to_string()),
    };
    let segments = parse_key(key)?;
    let (last, parents) = segments.split_last().ok_or("empty key")?;
    set_in_table(tree, parents, last, parsed, key)
}

#[derive(Debug, Clone)]
enum Seg {
    Key(String),
    Index(usize),
}

fn parse_key(key: &str) -> Result<Vec<Seg>, String> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if name.is_empty() {
            return Err(format!(
                "`{key}` is not a key path (write e.g. numerics.dx or blocks[0].phase)"
            ));
        }
        out.push(Seg::Key(name.to_string()));
        while !rest.is_empty() {
            let close = rest
                .find(']')
                .ok_or_else(|| format!("unclosed `[` in `{key}`"))?;
            let idx: usize = rest[1..close]
                .parse()
                .map_err(|_| format!("`{}` is not an array index in `{key}`", &rest[1..close]))?;
            out.push(Seg::Index(idx));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return Err(format!("`{key}` is not a key path"));
            }
        }
    }
    Ok(out)
}

fn set_in_table(
    tree: &mut toml::Table,
    parents: &[Seg],
    last: &Seg,
    value: toml::Value,
    key: &str,
) -> Result<(), String> {
    let mut cur: &mut toml::Value = match parents.first() {
        None => {
            return match last {
                Seg::Key(k) => {
                    tree.insert(k.clone(), value);
                    Ok(())
                }
                Seg::Index(_) => Err(format!("`{key}` is not a key path")),
            }
        }
        Some(Seg::Key(k)) => tree
            .get_mut(k)
            .ok_or_else(|| format!("no section `{k}` in the case to override"))?,
        Some(Seg::Index(_)) => return Err(format!("`{key}` is not a key path")),
    };
    let mut walked = match &parents[0] {
        Seg::Key(k) => k.clone(),
        Seg::Index(_) => unreachable!(),
    };
    for seg in &parents[1..] {
        cur = match seg {
            Seg::Key(k) => {
                walked.push('.');
                walked.push_str(k);
                cur.get_mut(k.as_str())
                    .ok_or_else(|| format!("no key `{walked}` in the case to override"))?
            }
            Seg::Index(i) => {
                walked.push_str(&format!("[{i}]"));
                let arr = cur
                    .as_array_mut()
                    .ok_or_else(|| format!("`{walked}` indexes something that is not an array"))?;
                let len = arr.len();
                arr.get_mut(*i).ok_or_else(|| {
                    format!("index {i} is out of range (the array has {len} elements)")
                })?
            }
        };
    }
    match last {
        Seg::Key(k) => {
            let t = cur
                .as_table_mut()
                .ok_or_else(|| format!("`{walked}` is not a table, so it has no key `{k}`"))?;
            t.insert(k.clone(), value);
        }
        Seg::Index(i) => {
            let arr = cur
                .as_array_mut()
                .ok_or_else(|| format!("`{walked}` is not an array"))?;
            let len = arr.len();
            let slot = arr.get_mut(*i).ok_or_else(|| {
                format!("index {i} is out of range (the array has {len} elements)")
            })?;
            *slot = value;
        }
    }
    Ok(())
}
