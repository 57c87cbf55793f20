//! Typed errors: bad case files, impossible set-ups, and runs that diverged.

use std::fmt;

/// A case file that cannot be used: names the file, the key path and the problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("{file}: cannot read the file: {problem}")]
    Io {
        /// File name as given.
        file: String,
        /// What the operating system said.
        problem: String,
    },
    /// The text is not valid TOML.
    #[error("{file}:{line}:{column}: TOML syntax error: {problem}")]
    Syntax {
        /// File name as given.
        file: String,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What is wrong.
        problem: String,
    },
    /// A key is missing, unknown, of the wrong type or out of range.
    #[error("{file}: key `{key}`: {problem}")]
    Invalid {
        /// File name as given.
        file: String,
        /// Dotted key path, e.g. `numerics.dx` or `blocks[1].shape.radius`.
        key: String,
        /// What is wrong, with the offending value.
        problem: String,
    },
}

impl CaseError {
    /// Shorthand for [`CaseError::Invalid`].
    pub fn invalid(file: &str, key: impl Into<String>, problem: impl Into<String>) -> Self {
        CaseError::Invalid {
            file: file.to_string(),
            key: key.into(),
            problem: problem.into(),
        }
    }
}

/// Why a run stopped before its end time.
#[derive(Debug, Clone, PartialEq)]
pub enum DivergenceReason {
    /// A position, velocity or density became NaN or infinite.
    NotFinite {
        /// Which field.
        field: &'static str,
    },
    /// The density left the configured band around the phase's reference density.
    DensityOutOfBand {
        /// Density found, kg/m³.
        rho: f64,
        /// Allowed minimum, kg/m³.
        min: f64,
        /// Allowed maximum, kg/m³.
        max: f64,
    },
    /// The particle left the domain box.
    LeftDomain {
        /// Position found, m.
        x: f64,
        /// Position found, m.
        y: f64,
    },
    /// The wall guard moved more than `health.guard_rate` of the particles back inside per
    /// step over its window: the flow is blowing up against the walls.
    WallGuard {
        /// Particles moved back over the window.
        moved: usize,
        /// Steps in the window.
        steps: usize,
        /// The share of the particles per step.
        share: f64,
        /// The allowed share.
        limit: f64,
    },
    /// The adaptive step fell below the configured minimum.
    TimeStepCollapsed {
        /// Step proposed, s.
        dt: f64,
        /// Configured minimum, s.
        min: f64,
    },
}

impl fmt::Display for DivergenceReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DivergenceReason::NotFinite { field } => write!(f, "{field} is not finite"),
            DivergenceReason::DensityOutOfBand { rho, min, max } => {
                write!(f, "density {rho:.6e} kg/m³ outside [{min:.6e}, {max:.6e}]")
            }
            DivergenceReason::LeftDomain { x, y } => {
                write!(f, "left the domain at ({x:.6e}, {y:.6e}) m")
            }
            DivergenceReason::WallGuard {
                moved,
                steps,
                share,
                limit,
            } => write!(
                f,
                "the wall guard moved {moved} particles back inside over the last {steps} steps ({:.2} % of the particles per step, above {:.2} %): the flow is blowing up against the walls",
                100.0 * share,
                100.0 * limit
            ),
            DivergenceReason::TimeStepCollapsed { dt, min } => {
                write!(f, "time step {dt:.3e} s fell below the minimum {min:.3e} s")
            }
        }
    }
}

/// A run that blew up: the step, the time, the particle and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("run diverged at step {step}, t = {time:.6e} s, particle {particle}: {reason}")]
pub struct Diverged {
    /// Step number at which the check failed (the step just completed).
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
    /// Stable id of the offending particle (its index in the initial set-up).
    pub particle: u32,
    /// What went wrong.
    pub reason: DivergenceReason,
}

/// That `v` (at `key` of `file`) is a finite number: the checks every parameter's validation
/// shares.
pub fn finite(file: &str, key: &str, v: f64) -> Result<(), CaseError> {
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

/// That `v` (at `key`) is finite and above zero.
pub fn positive(file: &str, key: &str, v: f64) -> Result<(), CaseError> {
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

/// That `v` (at `key`) is finite and not negative.
pub fn non_negative(file: &str, key: &str, v: f64) -> Result<(), CaseError> {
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
