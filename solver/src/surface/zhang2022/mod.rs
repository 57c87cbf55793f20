//! The particle-scale surface-tension force of Zhang et al. 2022 (Energies 15:7132),
//! Eqs. 7 and 11-16, read as a recipe (`docs/model.md`, "Surface tension").
//!
//! 1. **Interface index (Eq. 11).** Particle i is an interface particle when a particle of
//!    another phase lies within c·h_i (`c`, default 1). With `free_surface = true`, a particle
//!    with no other phase near it is a free-surface particle when its position divergence
//!    ∇·r = −Σ_j V_j r_ij·∇_iW_ij falls below `free_surface_threshold` times the value of a
//!    full lattice (the void is then the other side).
//! 2. **Local curve (Eqs. 12-13, 16).** Through i and its interface neighbours of the same
//!    phase (`fit_points = "all_phases"`: of every phase) within r_fit = `fit_radius`·h_i, a
//!    weighted least-squares quadratic y = a0 + a1 s + a2 s² in a local frame (s along the
//!    principal direction of the points, y across it; weights (1 − (r/r_fit)²)²). At the
//!    particle: tangent ∝ (1, a1), curvature κ = 2|a2|/(1 + a1²)^(3/2), normal along
//!    d²g/ds², i.e. towards the centre of curvature. `curve = "circle"` fits a circle
//!    instead ([`Curve`]). Fewer than
//!    `min_fit_points` points, or a degenerate fit: flag [`Interface::NoFit`], no force.
//! 3. **Orientation (Eqs. 14-15).** `geometric`: n points to the centre of curvature.
//!    `density_gradient`: n is flipped to agree with ∇ρ_i = Σ_j (x_j − x_i)(ρ_i − ρ_j) (Eq. 15
//!    relabelled for particle i; as written it points to the lighter side); against void, the
//!    lighter side is −Σ_j V_j ∇_iW_ij.
//! 4. **Magnitude (Eq. 7).** f_S = 2 δ_S σ κ n, with 2δ_S read as the surface delta of one side
//!    of the interface: each side's band of interface particles (one or two layers, paper
//!    Figure 1) carries half of σκ per unit length on a two-phase interface, and all of it on
//!    a free surface. Per unit volume f_i = σ κ_i n_i / (n_sides ℓ_i), with ℓ_i the local
//!    thickness of the particle's band: ℓ_i = Σ_j V_j w(s_j) / ∫w ds over the band particles
//!    (w(s) = (1 − (s/2h)²)², ∫w ds = 32h/15). Then Σ over a strip of both bands of V_i f_i
//!    equals σκ times the strip's length: the Laplace jump σ/R in 2D.
//!    With `split = "mass"` each side's band carries ρ_i/(ρ_i + ρ_o) of σκ instead of half
//!    (ρ_o the density of the nearest particle of the other phase): f_i = σ κ_i n_i ρ_i /
//!    ((ρ_i + ρ_o) ℓ_i), the same acceleration on both sides ([`Split`]).
//! 5. **Spreading (Section 5).** `spreading = "kernel"` distributes each particle's force
//!    F_j = V_j f_j over its neighbours with weights V_i w_ij / Σ_k V_k w_kj (`split =
//!    "mass"`: m_i w_ij / Σ_k m_k w_kj, so each neighbour takes the same acceleration):
//!    conservative, Σ_i F̃_i = Σ_j F_j. `none` leaves the force on the interface particles.
//!
//! Units: σ N/m, κ 1/m, f_S/ρ m/s².

mod classify;
mod fit;
mod smooth;

use super::{Interface, SurfaceState};
use crate::kernel::Kernel;
use crate::neighbours::CellGrid;
use crate::particles::V2;
use serde::{Deserialize, Serialize};

/// How the sign of the normal is chosen (Eqs. 14-15 or the curve's own).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum NormalSign {
    /// Towards the centre of curvature of the fitted curve.
    #[default]
    Geometric,
    /// Along the density gradient of Eq. 15 (towards the lighter side), Eq. 14.
    DensityGradient,
}

/// How the magnitude of Eq. 7, f_S = 2 δ_S σ κ n, is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Magnitude {
    /// Normalised so that the force across the interface per unit length is σκ (each side's
    /// band carries half on a two-phase interface): f_S/ρ = σκn/(n_sides ℓ ρ). The Laplace
    /// law holds (`laplace-drop-*`).
    #[default]
    Laplace,
    /// Literal: δ_S is the 0/1 interface indicator of Eq. 11 and f_S = 2σκn is added to
    /// dv/dt as it stands (the paper's Eq. 4). Dimensionally an acceleration only if σ is
    /// read per unit mass and length; kept to test what the paper's text gives.
    Literal,
}

/// How the force is distributed.
///
/// Decided by the static Laplace drop (R/Δx = 12.5, `laplace-drop-medium`, measured before
/// curvature smoothing was added): with `none` the curvature noise of single particles tore
/// the interface apart (speeds of 2 m/s at t = 1.8 s); with `kernel` the drop held with Δp
/// within 1.5 % of σ/R.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Spreading {
    /// On the interface particles only.
    None,
    /// Conservatively over each interface particle's neighbours (paper Section 5).
    #[default]
    Kernel,
}

/// How the force is shared between the two sides of an interface and spread.
///
/// The paper leaves it open. Across a density jump the share decides the accelerations:
/// with `volume` the light side's band accelerates ρ_heavy/ρ_light times as fast as the
/// heavy side's (nine times in the paper's case A).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Split {
    /// Each side's band carries half of σκ, and spreading weighs the neighbours by volume.
    #[default]
    Volume,
    /// Each side's band carries the share ρ_i/(ρ_i + ρ_o) of σκ (ρ_o the density of the
    /// nearest particle of the other phase), and spreading weighs the neighbours by mass: both
    /// sides then take the same acceleration σκ/(ℓ(ρ_i + ρ_o)), as the density-weighted
    /// delta of Brackbill, Kothe & Zemach (1992, J. Comput. Phys. 100:335) gives.
    Mass,
}

/// The local curve of step 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Curve {
    /// The paper's quadratic y = a0 + a1 s + a2 s² (Eq. 12), κ = 2|a2|/(1 + a1²)^(3/2).
    /// Through points on a circle of radius R spanning ±L its curvature reads high by about
    /// (L/R)²/7 (the arc's s⁴ term): 4 % at L = 5h, R/Δx = 12.5.
    #[default]
    Quadratic,
    /// A circle, fitted algebraically in the same frame: y = a0 + a1 s + a2 (s² + y²), i.e.
    /// a2(s² + y²) − a1 s − y + a0 = 0 (the Kåsa form with the y coefficient fixed, so a
    /// straight line is its limit a2 = 0); κ = 2|a2|/(1 + a1² − 4 a0 a2)^½, exact on an arc.
    Circle,
}

/// Which interface particles the local curve is fitted through (step 2).
///
/// The paper fits "the interface particles" around i. Through one side's band alone the
/// curve follows that band, one or two layers thick and offset from the interface by about
/// Δx/2, and its staircase biases κ on small drops.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FitPoints {
    /// The interface particles of i's own phase.
    #[default]
    OwnPhase,
    /// The interface particles of every phase: both bands together, whose points centre on
    /// the interface itself. The band thickness and the force stay per side; the curvature
    /// smoothing also averages over both bands.
    AllPhases,
}

fn one() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}
fn threshold() -> f64 {
    0.75
}
fn min_points() -> usize {
    4
}
fn fit_radius() -> f64 {
    5.0
}

/// Parameters of the model (`[physics.surface_tension]` with `model = "zhang2022"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Surface-tension coefficient σ, N/m.
    pub sigma: f64,
    /// Coefficient c of the interface index, Eq. 11 (dimensionless).
    #[serde(default = "one")]
    pub c: f64,
    /// Orientation rule.
    #[serde(default)]
    pub normal_sign: NormalSign,
    /// Detect free-surface particles (single-phase drops).
    #[serde(default = "yes")]
    pub free_surface: bool,
    /// Fraction of the full-lattice position divergence below which a particle is on a free
    /// surface (dimensionless).
    #[serde(default = "threshold")]
    pub free_surface_threshold: f64,
    /// Fewest points (the particle included) for a curve fit.
    #[serde(default = "min_points")]
    pub min_fit_points: usize,
    /// Radius of the curve fit, in units of the particle's h: the interface particles of the
    /// same phase within this distance are fitted. A lattice-cut interface is a staircase
    /// with steps of Δx/2; the fit must span several steps to see the curve, not the stairs.
    /// Measured on lattice drops (solver/tests/surface_tension.rs): at 2h the mean curvature
    /// was off by 158 %, at 4h by 3.5 % with a 29 % spread, at 5h by 0.3-7.8 % (R/Δx = 12.5
    /// to 35) with a 10-44 % spread.
    #[serde(default = "fit_radius")]
    pub fit_radius: f64,
    /// Which interface particles the curve goes through.
    #[serde(default)]
    pub fit_points: FitPoints,
    /// The local curve.
    #[serde(default)]
    pub curve: Curve,
    /// Force distribution.
    #[serde(default)]
    pub spreading: Spreading,
    /// Reading of Eq. 7's magnitude.
    #[serde(default)]
    pub magnitude: Magnitude,
    /// Share of the force between the sides of an interface, and the spreading's weights.
    #[serde(default)]
    pub split: Split,
    /// Average each particle's curvature over the fitted interface particles of its stencil
    /// (weights (1 − (r/R_fit)²)²) before the force is formed ("regression or smoothing",
    /// Section 2.2).
    #[serde(default = "yes")]
    pub smooth_curvature: bool,
    /// Whether each interface's net force is removed ([`super::momentum`]).
    #[serde(default)]
    pub momentum: super::momentum::Momentum,
}

impl Params {
    /// Checks the parameters; `key` is the section's path in the case file.
    pub fn validate(&self, file: &str, key: &str) -> Result<(), crate::error::CaseError> {
        use crate::error::{non_negative, positive};
        non_negative(file, &format!("{key}.sigma"), self.sigma)?;
        positive(file, &format!("{key}.c"), self.c)?;
        let k = format!("{key}.free_surface_threshold");
        positive(file, &k, self.free_surface_threshold)?;
        if self.free_surface_threshold >= 1.0 {
            return Err(crate::error::CaseError::invalid(
                file,
                k,
                format!("must be below 1, got {}", self.free_surface_threshold),
            ));
        }
        if self.min_fit_points < 3 {
            return Err(crate::error::CaseError::invalid(
                file,
                format!("{key}.min_fit_points"),
                format!(
                    "a quadratic needs at least 3 points, got {}",
                    self.min_fit_points
                ),
            ));
        }
        Ok(())
    }
}

/// The weight (1 − q²)² for |q| < 1 and 0 beyond, from q²: the one weight of the model
/// (curve fit, band thickness, curvature smoothing and spreading).
#[inline(always)]
pub(crate) fn weight_sq(q2: f64) -> f64 {
    let t = (1.0 - q2).max(0.0);
    t * t
}

/// [`weight_sq`] at q.
#[inline(always)]
pub(crate) fn weight(q: f64) -> f64 {
    weight_sq(q * q)
}

/// Position divergence −Σ_j V_j r_ij·∇_iW_ij of a particle in a full square lattice of
/// spacing dx with h = η dx (2 in the continuum for a kernel that vanishes at its edge).
pub fn full_lattice_divergence<K: Kernel>(dx: f64, eta: f64) -> f64 {
    let h = eta * dx;
    let n = (2.0 * eta).ceil() as i64 + 1;
    let mut s = 0.0;
    for i in -n..=n {
        for j in -n..=n {
            if i == 0 && j == 0 {
                continue;
            }
            let r = ((i * i + j * j) as f64).sqrt() * dx;
            if r <= 2.0 * h {
                s -= dx * dx * K::grad_factor(r, h) * r * r;
            }
        }
    }
    s
}

/// Scratch reused between steps.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    lighter: Vec<V2>,
    /// Density of the nearest particle of another phase (interface particles), kg/m³.
    other_rho: Vec<f64>,
    spread_norm: Vec<f64>,
    /// Whether a particle is forced or next to a forced one (spreading).
    near: Vec<bool>,
    force: Vec<V2>,
    /// Indices of the interface particles, then sorted by the fit grid.
    members: Vec<u32>,
    member_pos: Vec<V2>,
    sorted: Vec<u32>,
    /// The members' positions and phases in the order of `sorted`.
    sorted_pos: Vec<V2>,
    sorted_phase: Vec<u8>,
    /// Each member's stencil, in the order of `members` ([`fit::stencils`]).
    stencils: crate::neighbours::ChunkedLists,
    /// Each member's fit, in the order of `members`.
    fitted: Vec<Option<fit::Fitted>>,
    /// A value per member, in the order of `members`: the smoothed κ (1/m), then the
    /// spreading's normalisation S_j (m² or kg/m).
    member_values: Vec<f64>,
    /// The particles that receive spread force (forced, or next to a forced one), ascending.
    near_list: Vec<u32>,
    /// Their spread acceleration, in the order of `near_list`, m/s².
    near_accel: Vec<V2>,
    keys: Vec<u32>,
    perm: Vec<u32>,
    grid: CellGrid,
}

/// What the model reads.
pub use crate::neighbours::Neighbourhood as Inputs;

/// Runs the model: fills `state` for the current particle order (steps 1-5 of the module
/// doc).
pub fn compute<K: Kernel>(
    params: &Params,
    inp: &Inputs,
    state: &mut SurfaceState,
    scratch: &mut Scratch,
) {
    let n = inp.fluid.len();
    assert!(
        !inp.fluid_lists.later_only(),
        "the surface model needs whole neighbour lists"
    );
    state.reset(n);
    scratch.lighter.clear();
    scratch.lighter.resize(n, V2::zeros());
    scratch.other_rho.clear();
    scratch.other_rho.resize(n, 0.0);
    let (flag, light, across) = (
        &mut state.flag,
        &mut scratch.lighter,
        &mut scratch.other_rho,
    );
    classify::classify::<K>(params, inp, flag, light, across);
    let periodic = inp.fluid_lists.periodic();
    if !fit::sort_members(params, inp.fluid, periodic, &state.flag, scratch) {
        return;
    }
    fit::stencils(params, inp.fluid, periodic, scratch);
    fit::fit(params, inp, scratch, state);
    if params.smooth_curvature {
        let members = smooth::Members {
            list: &scratch.members,
            stencils: &scratch.stencils,
        };
        smooth::smooth_curvature(
            params,
            inp.fluid,
            periodic,
            &members,
            state,
            &mut scratch.member_values,
        );
    }
    // Only a member's fit can fail.
    for &i in &scratch.members {
        let i = i as usize;
        if state.kappa[i].is_nan() {
            state.flag[i] = Interface::NoFit;
            state.kappa[i] = 0.0;
        }
    }
    if params.spreading == Spreading::Kernel {
        let weights = match params.split {
            Split::Volume => inp.volume,
            Split::Mass => &inp.fluid.mass[..],
        };
        smooth::spread(inp.fluid, weights, inp.fluid_lists, state, scratch);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_band_weight_integrates_as_stated() {
        let l = 0.7;
        let n = 100_000;
        let ds = 2.0 * l / n as f64;
        let s: f64 = (0..n)
            .map(|k| weight((-l + (k as f64 + 0.5) * ds) / l) * ds)
            .sum();
        assert!((s - 16.0 * l / 15.0).abs() < 1e-9);
    }

    #[test]
    fn the_weight_from_q_equals_the_weight_from_q_squared() {
        for k in 0..=2000 {
            let q = -1.2 + 2.4 * k as f64 / 2000.0;
            let direct = if q.abs() >= 1.0 {
                0.0
            } else {
                (1.0 - q * q) * (1.0 - q * q)
            };
            assert_eq!(weight(q).to_bits(), direct.to_bits(), "q = {q}");
        }
    }
}
