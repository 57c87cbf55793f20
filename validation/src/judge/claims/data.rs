//! The paper's claims as data (`validation/claims.toml`, embedded): the ladders of each case
//! the paper runs, and each claim with its measures (`docs/checks.md`, "The paper's claims").

use crate::results::ToleranceKind;
use serde::Deserialize;
use solver::error::CaseError;
use std::sync::OnceLock;

/// The claims file's text.
const TEXT: &str = include_str!("../../../claims.toml");
/// Its name in messages.
const FILE: &str = "validation/claims.toml";

/// The whole file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claims {
    /// Each case's ladder.
    pub ladders: Vec<Ladder>,
    /// The claims, in the paper's order.
    pub claims: Vec<ClaimSpec>,
}

/// The paper's scheme as written and then one named change at a time.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ladder {
    /// Its name, which a measure's `on` gives.
    pub name: String,
    /// The case file whose observer makes the measures' checks (its `name`).
    pub file: String,
    /// Other case files with runs on the ladder, whose observers make the same checks.
    #[serde(default)]
    pub other_files: Vec<String>,
    /// What it runs, in one line.
    pub what: String,
    /// The rungs, the paper's scheme first.
    pub rungs: Vec<Rung>,
    /// Runs beside the ladder that test a parameter the paper does not state.
    #[serde(default)]
    pub readings: Vec<Rung>,
}

/// One rung: a run and the change it makes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rung {
    /// The registered run.
    pub run: String,
    /// The same at twice the spacing, for the resolution's verdict.
    #[serde(default)]
    pub coarser: Option<String>,
    /// What it changes from the rung before (or, for rung 0, what it is).
    pub change: String,
    /// The sweep over the density ratio at this rung, where the case has one: the rung at
    /// which the sweeps' measures, and those judged on named runs, are read.
    #[serde(default)]
    pub sweep: Option<String>,
    /// The same at the coarser level.
    #[serde(default)]
    pub sweep_coarser: Option<String>,
}

/// A claim of the paper.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClaimSpec {
    /// Its code (A1 …).
    pub code: String,
    /// Where the paper states it: section, figure, table, equation.
    #[serde(rename = "where")]
    pub place: String,
    /// What it states, in one sentence.
    pub statement: String,
    /// The paper's words.
    pub quote: String,
    /// The paper's values, as it gives them.
    pub paper: String,
    /// The checks that measure it.
    pub measures: Vec<MeasureSpec>,
}

/// What makes a measure's check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Of {
    /// Each run of the ladder's case file.
    #[default]
    Run,
    /// The ladder's sweep over the density ratio.
    Sweep,
    /// Case B against case A.
    AgainstA,
}

/// One check that measures a claim.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasureSpec {
    /// The check's id.
    pub check: String,
    /// The ladder it is judged on.
    pub on: String,
    /// What makes it.
    #[serde(default)]
    pub of: Of,
    /// The runs it is judged on instead of the ladder's rungs, finest first.
    #[serde(default)]
    pub runs: Vec<String>,
    /// What the run measures, by the observer's name for it; none: the observer's own check.
    #[serde(default)]
    pub value: Option<String>,
    /// What is measured, in words.
    pub metric: String,
    /// Unit of the value.
    #[serde(default = "dash")]
    pub unit: String,
    /// The reference and tolerance at every ratio.
    #[serde(default)]
    pub expect: Option<Expectation>,
    /// The reference and tolerance at one ratio (the others are not checked).
    #[serde(default)]
    pub by_ratio: Vec<RatioExpectation>,
    /// Why the tolerance is what it is.
    #[serde(default)]
    pub basis: String,
    /// Whether the measure needs the body to be one body with a sharp interface.
    #[serde(default = "yes")]
    pub needs_body: bool,
}

fn dash() -> String {
    "-".into()
}

fn yes() -> bool {
    true
}

/// A reference: a number, or a value the run measures (e.g. `t_end`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Reference {
    /// A number.
    Number(f64),
    /// The run's value of that name.
    Value(String),
}

/// A reference, a tolerance and how it is applied.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expectation {
    /// How the tolerance is applied.
    pub kind: ToleranceKind,
    /// The reference.
    pub reference: Reference,
    /// The tolerance (0 by default: a one-sided bound).
    #[serde(default)]
    pub tolerance: f64,
}

/// An expectation at one density ratio ρ_g/ρ_f.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RatioExpectation {
    /// The ratio.
    pub ratio: f64,
    /// How the tolerance is applied.
    pub kind: ToleranceKind,
    /// The reference.
    pub reference: f64,
    /// The tolerance.
    #[serde(default)]
    pub tolerance: f64,
}

impl Ladder {
    /// The rung at which the sweeps' measures and those judged on named runs are read: the
    /// one with the sweep, else the last.
    pub fn sweep_rung(&self) -> usize {
        self.rungs
            .iter()
            .position(|r| r.sweep.is_some())
            .unwrap_or(self.rungs.len().saturating_sub(1))
    }

    /// Whether runs of the case file `file` are on the ladder.
    pub fn has_file(&self, file: &str) -> bool {
        self.file == file || self.other_files.iter().any(|f| f == file)
    }
}

impl MeasureSpec {
    /// Its expectation at the density ratio `ratio` (none for a case without one): the ratio's
    /// own where it has one, else the general one, else none (not checked there).
    pub fn expectation(&self, ratio: Option<f64>) -> Option<Expectation> {
        let own = ratio.and_then(|r| self.by_ratio.iter().find(|e| (e.ratio - r).abs() < 1e-9));
        match own {
            Some(e) => Some(Expectation {
                kind: e.kind,
                reference: Reference::Number(e.reference),
                tolerance: e.tolerance,
            }),
            None => self.expect.clone(),
        }
    }
}

impl Claims {
    /// The ladder named `name`.
    pub fn ladder(&self, name: &str) -> Option<&Ladder> {
        self.ladders.iter().find(|l| l.name == name)
    }

    /// Every measure the observer of the case file `file` makes for `of`, with its claim.
    pub fn measures_of<'a>(
        &'a self,
        file: &'a str,
        of: Of,
    ) -> impl Iterator<Item = (&'a ClaimSpec, &'a MeasureSpec)> + 'a {
        self.claims.iter().flat_map(move |c| {
            c.measures
                .iter()
                .filter(move |m| m.of == of && self.ladder(&m.on).is_some_and(|l| l.has_file(file)))
                .map(move |m| (c, m))
        })
    }

    /// The checks every measure names: a measure needs a ladder, and a value where it gives
    /// an expectation.
    fn validate(&self) -> Result<(), CaseError> {
        for (i, c) in self.claims.iter().enumerate() {
            for (k, m) in c.measures.iter().enumerate() {
                let key = |s: &str| format!("claims[{i}].measures[{k}].{s}");
                if self.ladder(&m.on).is_none() {
                    return Err(CaseError::invalid(
                        FILE,
                        key("on"),
                        format!("no ladder named {:?}", m.on),
                    ));
                }
                let expects = m.expect.is_some() || !m.by_ratio.is_empty();
                if expects != m.value.is_some() {
                    return Err(CaseError::invalid(
                        FILE,
                        key("value"),
                        "a measure gives a value and an expectation, or neither (the observer's own check)",
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The claims file, read and checked once.
pub fn claims() -> &'static Claims {
    static CLAIMS: OnceLock<Claims> = OnceLock::new();
    CLAIMS.get_or_init(|| {
        let parse = || -> Result<Claims, CaseError> {
            let tree = solver::case::parse_toml(TEXT, FILE)?;
            let c: Claims = solver::case::deserialize(toml::Value::Table(tree), FILE)?;
            c.validate()?;
            Ok(c)
        };
        parse().unwrap_or_else(|e| panic!("the claims file does not read: {e}"))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_claims_file_reads_and_every_measure_names_a_ladder() {
        let c = claims();
        assert!(c.claims.len() >= 15);
        for l in &c.ladders {
            assert!(!l.rungs.is_empty(), "{}", l.name);
        }
        // A3 at 0.11 and 0.55 from the ratio's own expectation, none at 0.33.
        let (_, a3) = c
            .measures_of("rising-bubble", Of::Run)
            .find(|(_, m)| m.check == "A3:bubble_density_reduction")
            .unwrap();
        let at = |r| a3.expectation(Some(r)).map(|e| e.reference);
        assert_eq!(at(0.11), Some(Reference::Number(0.407)));
        assert_eq!(at(0.55), Some(Reference::Number(0.458)));
        assert_eq!(at(0.33), None);
    }
}
