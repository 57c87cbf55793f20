//! Time-step limits.
//!
//! | limit | formula | reference |
//! |---|---|---|
//! | acoustic | C_cfl · min h / (max c + max \|v\|) | Monaghan 1992 |
//! | viscous | C_ν · f_w · min(ρ h² / μ), f_w = ½ with no-slip walls, else 1 | Morris, Fox & Zhu 1997 |
//! | body force | C_f · min (h / \|a\|)^(1/2) | Monaghan 1992 |
//! | capillary | 0.25 · min (ρ h³ / (2π σ))^(1/2) | Brackbill et al. 1992; Adami et al. 2010 |
//!
//! Every limit is computed every step, also when the step is fixed, so a run can say which
//! one governs and whether a fixed step respects them.

use crate::case::{StepControl, DEFAULT_CFL, DEFAULT_FORCE, DEFAULT_VISCOUS};

/// Coefficient of the capillary limit.
pub const CAPILLARY: f64 = 0.25;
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
pub struct StateExtremes {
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
    /// Nothing seen yet: every extreme infinite.
    pub const IDENTITY: StateExtremes = StateExtremes {
        acoustic: f64::INFINITY,
        viscous: f64::INFINITY,
        body_force: f64::INFINITY,
        capillary: f64::INFINITY,
    };

    /// The extremes of two sets of particles together.
    pub fn merge(a: StateExtremes, b: StateExtremes) -> StateExtremes {
        StateExtremes {
            acoustic: a.acoustic.min(b.acoustic),
            viscous: a.viscous.min(b.viscous),
            body_force: a.body_force.min(b.body_force),
            capillary: a.capillary.min(b.capillary),
        }
    }
}

/// What the limits read of one particle.
#[derive(Debug, Clone, Copy)]
pub struct ParticleState {
    /// Smoothing length, m.
    pub h: f64,
    /// Sound speed, m/s.
    pub c: f64,
    /// |v|, m/s.
    pub speed: f64,
    /// Density, kg/m³.
    pub rho: f64,
    /// Dynamic viscosity, Pa·s.
    pub mu: f64,
    /// |a|, m/s².
    pub accel: f64,
    /// Whether the particle carries a surface-tension force (interface or free surface).
    pub on_interface: bool,
}

impl StateExtremes {
    /// Takes one particle into the extremes (σ: the surface-tension coefficient, N/m; 2πσ
    /// passed as `two_pi_sigma`).
    #[inline(always)]
    pub fn add(&mut self, q: &ParticleState, sigma: f64, two_pi_sigma: f64) {
        let (h, r) = (q.h, q.rho);
        self.acoustic = self.acoustic.min(h / (q.c + q.speed));
        if q.mu > 0.0 {
            self.viscous = self.viscous.min(r * h * h / q.mu);
        }
        if q.accel > 0.0 {
            self.body_force = self.body_force.min((h / q.accel).sqrt());
        }
        if sigma > 0.0 && q.on_interface {
            self.capillary = self.capillary.min((r * h * h * h / two_pi_sigma).sqrt());
        }
    }
}

/// The limits and the step from the extremes of the current state. A fixed step reports
/// the limits with the default coefficients.
pub fn limits(step: &StepControl, ext: StateExtremes) -> DtLimits {
    let (cfl, visc, force, max_dt) = match step {
        StepControl::Adaptive {
            cfl,
            viscous,
            force,
            max_dt,
            ..
        } => (*cfl, *viscous, *force, *max_dt),
        StepControl::Fixed { .. } => (DEFAULT_CFL, DEFAULT_VISCOUS, DEFAULT_FORCE, None),
    };
    let mut l = DtLimits {
        acoustic: cfl * ext.acoustic,
        viscous: visc * ext.viscous,
        body_force: force * ext.body_force,
        capillary: CAPILLARY * ext.capillary,
        dt: 0.0,
        governing: Governing::Fixed,
    };
    match step {
        StepControl::Fixed { dt } => {
            l.dt = *dt;
            l.governing = Governing::Fixed;
        }
        StepControl::Adaptive { .. } => {
            let (dt, g) = l.smallest();
            l.dt = dt;
            l.governing = g;
            if let Some(m) = max_dt {
                if m < l.dt {
                    l.dt = m;
                    l.governing = Governing::MaxDt;
                }
            }
        }
    }
    l
}
