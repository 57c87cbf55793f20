//! Case files: TOML, versioned, SI units, unknown keys rejected.
//!
//! The format is documented key by key in `docs/case-format.md`. Loading happens in three
//! steps, each of which reports the file, the key path and the problem:
//! 1. TOML syntax (`toml`), with line and column;
//! 2. the schema (`serde`, `deny_unknown_fields`), with the key path from
//!    `serde_path_to_error`;
//! 3. semantic checks ([`Case::validate`], in `validate`): ranges, references between
//!    sections, geometry; each surface-tension model checks its own parameters.
//!
//! Overrides (`--set numerics.kernel=wendland_c2`, in `overrides`) are applied to the TOML
//! tree between steps 1 and 2, so an overridden value is checked exactly like a written one.
//! A caller that owns sections of the file beside the solver's (the harness's profiles,
//! variants, probes and checks) parses the text with [`parse_toml`], takes its sections out
//! of the tree and reads the rest with [`Case::from_table`].
//! The schema (every section and key) is in `schema`.

pub mod expr;
pub mod field;
mod numerics;
mod overrides;
pub mod regularisation;
mod schema;
mod validate;

pub use numerics::*;
pub use overrides::{apply_override, apply_override_value, parse_override, parse_value};
pub use schema::*;

use crate::error::CaseError;
use std::path::Path;

/// The case-file format version this solver reads.
pub const CASE_VERSION: u32 = 1;

/// Largest particle count a case may ask for before it is refused up front.
pub const MAX_PARTICLES: usize = 20_000_000;

/// Approximate memory per fluid particle, bytes (columns, scratch and neighbour lists).
pub const BYTES_PER_PARTICLE: usize = 600;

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
        let mut tree = parse_toml(text, file)?;
        for (key, value) in overrides {
            apply_override(&mut tree, key, value)
                .map_err(|problem| CaseError::invalid(file, key.clone(), problem))?;
        }
        Case::from_table(tree, file)
    }

    /// Reads the schema from a parsed TOML tree (overrides already applied) and validates it.
    pub fn from_table(tree: toml::Table, file: &str) -> Result<Case, CaseError> {
        let case: Case = deserialize(toml::Value::Table(tree), file)?;
        case.validate(file)?;
        Ok(case)
    }

    /// Serialises the case back to TOML (for result folders and checkpoints).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).expect("a Case always serialises")
    }

    /// Whether x and y are periodic (`boundaries.periodic`).
    pub fn periodic_axes(&self) -> [bool; 2] {
        let mut axes = [false; 2];
        for pair in &self.boundaries.periodic {
            axes[pair[0].axis()] = true;
        }
        axes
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
}

/// Parses TOML text into a tree; a syntax error names the file, line and column.
pub fn parse_toml(text: &str, file: &str) -> Result<toml::Table, CaseError> {
    text.parse::<toml::Table>().map_err(|e| {
        let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((1, 1));
        CaseError::Syntax {
            file: file.to_string(),
            line,
            column,
            problem: one_line(e.message()),
        }
    })
}

/// Reads `T` from a TOML value; an error names the file, the key path (from
/// `serde_path_to_error`, a missing key by its own path) and the problem. The harness reads
/// its own sections of a case file with it, so their messages read as the solver's.
pub fn deserialize<T: serde::de::DeserializeOwned>(
    value: toml::Value,
    file: &str,
) -> Result<T, CaseError> {
    serde_path_to_error::deserialize(value).map_err(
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
    )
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
