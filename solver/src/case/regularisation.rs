//! The parameters of the regularising displacements, `[numerics.shifting]` and
//! `[numerics.transport_velocity]` (the stages are `crate::scheme::regularisation`). Both move
//! particles by a capped displacement kept off free surfaces, so they share the keys of that
//! treatment and their defaults: `max_step` 0.1 h per step and `free_surface_threshold` 0.75 of
//! a full lattice's position divergence.

use crate::error::CaseError;
use serde::{Deserialize, Serialize};

/// Largest displacement per step, in units of the particle's h (both methods).
fn default_max_step() -> f64 {
    0.1
}

/// Fraction of the full-lattice position divergence below which a particle is on a free
/// surface (both methods).
fn default_free_surface_threshold() -> f64 {
    0.75
}

/// Checks the keys both methods share; `key` is the section's path.
fn validate_displacement(
    file: &str,
    key: &str,
    max_step: f64,
    free_surface_threshold: f64,
) -> Result<(), CaseError> {
    use crate::error::positive;
    positive(file, &format!("{key}.max_step"), max_step)?;
    positive(
        file,
        &format!("{key}.free_surface_threshold"),
        free_surface_threshold,
    )
}

/// The shifting law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ShiftingModel {
    /// Lind et al. 2012 in the form of Sun et al. 2017 (δ⁺-SPH, their Eq. 20).
    #[default]
    Sun2017,
}

fn default_r() -> f64 {
    0.2
}
fn default_n() -> i32 {
    4
}

/// Particle shifting (`[numerics.shifting]`; the stage is
/// `crate::scheme::regularisation::shifting`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shifting {
    /// The law.
    #[serde(default)]
    pub model: ShiftingModel,
    /// Velocity scale U of the flow, m/s (Ma = U/c0 in Sun et al.'s coefficient): the largest
    /// flow speed expected, or for a flow at rest the speed scale whose disorder is to be
    /// removed (e.g. the capillary velocity).
    pub velocity_scale: f64,
    /// R of the anti-clumping term, dimensionless.
    #[serde(default = "default_r")]
    pub tensile_r: f64,
    /// n of the anti-clumping term.
    #[serde(default = "default_n")]
    pub tensile_n: i32,
    /// Largest shift per step, in units of the particle's h.
    #[serde(default = "default_max_step")]
    pub max_step: f64,
    /// Fraction of the full-lattice position divergence below which a particle is on a free
    /// surface.
    #[serde(default = "default_free_surface_threshold")]
    pub free_surface_threshold: f64,
    /// Whether a particle next to another phase shifts only along the interface.
    #[serde(default = "default_interface")]
    pub interface: bool,
}

fn default_interface() -> bool {
    true
}

impl Shifting {
    /// Checks the parameters; `key` is the section's path in the case file.
    pub fn validate(&self, file: &str, key: &str) -> Result<(), CaseError> {
        use crate::error::non_negative;
        non_negative(file, &format!("{key}.velocity_scale"), self.velocity_scale)?;
        non_negative(file, &format!("{key}.tensile_r"), self.tensile_r)?;
        validate_displacement(file, key, self.max_step, self.free_surface_threshold)?;
        if !(1..=16).contains(&self.tensile_n) {
            return Err(CaseError::invalid(
                file,
                format!("{key}.tensile_n"),
                format!("must lie in 1..=16, got {}", self.tensile_n),
            ));
        }
        Ok(())
    }
}

fn default_factor() -> f64 {
    1.0
}
fn default_true() -> bool {
    true
}

/// The transport-velocity formulation (`[numerics.transport_velocity]`; the stage is
/// `crate::scheme::regularisation::transport_velocity`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransportVelocity {
    /// p_b of phase k in units of ρ0,k c², c the largest c0 of the phases; dimensionless.
    #[serde(default = "default_factor")]
    pub background_factor: f64,
    /// Names of the phases advected with ṽ; every phase when empty.
    #[serde(default)]
    pub phases: Vec<String>,
    /// Whether the momentum equation carries the extra stress A.
    #[serde(default = "default_true")]
    pub extra_stress: bool,
    /// Whether a particle next to another phase moves only along the interface.
    #[serde(default)]
    pub interface: bool,
    /// Whether the continuity equation carries the convective term (ṽ − v)·∇ρ.
    #[serde(default = "default_true")]
    pub density_correction: bool,
    /// Largest displacement ½Δt² |â| per step, in units of the particle's h.
    #[serde(default = "default_max_step")]
    pub max_step: f64,
    /// Fraction of the full-lattice position divergence below which a particle is on a free
    /// surface.
    #[serde(default = "default_free_surface_threshold")]
    pub free_surface_threshold: f64,
}

impl TransportVelocity {
    /// Checks the parameters against the case's phase names; `key` is the section's path.
    pub fn validate(&self, file: &str, key: &str, phase_names: &[&str]) -> Result<(), CaseError> {
        use crate::error::positive;
        positive(
            file,
            &format!("{key}.background_factor"),
            self.background_factor,
        )?;
        validate_displacement(file, key, self.max_step, self.free_surface_threshold)?;
        if let Some(p) = self
            .phases
            .iter()
            .find(|p| !phase_names.contains(&p.as_str()))
        {
            return Err(CaseError::invalid(
                file,
                format!("{key}.phases"),
                format!("no phase named '{p}' (phases: {})", phase_names.join(", ")),
            ));
        }
        Ok(())
    }
}
