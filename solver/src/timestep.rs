//! Time-step limits.
//!
//! | limit | formula | reference |
//! |---|---|---|
//! | acoustic | C_cfl · min h / (max c + max \|v\|) | Monaghan 1992 |
//! | viscous | C_ν · min(ρ h² / μ) | Morris, Fox & Zhu 1997 |
//! | body force | C_f · min (h / \|a\|)^(1/2) | Monaghan 1992 |
//! | capillary | 0.25 · min (ρ h³ / (2π σ))^(1/2) | Brackbill et al. 1992; Adami et al. 2010 |
//!
//! Every limit is computed every step, also when the step is fixed, so a run can say which
//! one governs and whether a fixed step respects them.

use serde::{Deserialize, Serialize};

/// Which limit set the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Governing {
    /// The step is fixed by the case file.
    Fixed,
    /// Acoustic (CFL) limit.
    Acoustic,
    /// Viscous diffusion limit.
    Viscous,
    /// Body-force (acceleration) limit.
    BodyForce,
    /// Capillary-wave limit.
    Capillary,
    /// The case's `max_dt`.
    MaxDt,
}

impl Governing {
    /// Name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            Governing::Fixed => "fixed",
            Governing::Acoustic => "acoustic",
            Governing::Viscous => "viscous",
            Governing::BodyForce => "body_force",
            Governing::Capillary => "capillary",
            Governing::MaxDt => "max_dt",
        }
    }
}

/// The limits at one step, s (infinite where a limit does not apply).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DtLimits {
    /// Acoustic limit, s.
    pub acoustic: f64,
    /// Viscous limit, s.
    pub viscous: f64,
    /// Body-force limit, s.
    pub body_force: f64,
    /// Capillary limit, s.
    pub capillary: f64,
    /// The step taken, s.
    pub dt: f64,
    /// What set it.
    pub governing: Governing,
}

impl Default for DtLimits {
    fn default() -> Self {
        DtLimits {
            acoustic: f64::INFINITY,
            viscous: f64::INFINITY,
            body_force: f64::INFINITY,
            capillary: f64::INFINITY,
            dt: 0.0,
            governing: Governing::Fixed,
        }
    }
}

impl DtLimits {
    /// The smallest limit and its name (ignores `dt`/`governing`).
    pub fn smallest(&self) -> (f64, Governing) {
        let mut best = (self.acoustic, Governing::Acoustic);
        for (v, g) in [
            (self.viscous, Governing::Viscous),
            (self.body_force, Governing::BodyForce),
            (self.capillary, Governing::Capillary),
        ] {
            if v < best.0 {
                best = (v, g);
            }
        }
        best
    }
}

/// Reductions over particles from which the limits follow.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StateExtremes {
    /// min over particles of h / (c + |v|).
    pub acoustic: f64,
    /// min over particles of ρ h² / μ.
    pub viscous: f64,
    /// min over particles of (h / |a|)^(1/2).
    pub body_force: f64,
    /// min over interface particles of (ρ h³ / (2π σ))^(1/2).
    pub capillary: f64,
}

impl StateExtremes {
    pub(crate) const IDENTITY: StateExtremes = StateExtremes {
        acoustic: f64::INFINITY,
        viscous: f64::INFINITY,
        body_force: f64::INFINITY,
        capillary: f64::INFINITY,
    };

    pub(crate) fn merge(a: StateExtremes, b: StateExtremes) -> StateExtremes {
        StateExtremes {
            acoustic: a.acoustic.min(b.acoustic),
            viscous: a.viscous.min(b.viscous),
            body_force: a.body_force.min(b.body_force),
            capillary: a.capillary.min(b.capillary),
        }
    }
}
