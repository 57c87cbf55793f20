//! A case file as the harness reads it: the solver's case, and the harness's own sections
//! beside it (`docs/case-format.md`, "The harness's sections"):
//!
//! * `[harness]`: the one line `list` shows, the observer that probes and judges the runs
//!   (none: the declared probes alone), the phase it measures, the levels the file itself
//!   runs at, the ensemble members per profile;
//! * `[profiles.quick]`, `[profiles.standard]`, `[profiles.paper]`: overrides for every run of
//!   the file in that profile;
//! * `[levels.<name>]`: a resolution level, its overrides (`set`, then per profile);
//! * `[[variants]]`: a name, a one-line reason and overrides, optionally built on another
//!   variant (`extends`) and run at some levels (`levels`) or on one level without its suffix
//!   (`on_level`);
//! * `[[derived]]`: results computed from other runs (convergence studies, sweeps);
//! * `[[probes]]`, `[[checks]]`: what to record and judge ([`crate::probes::spec`]).
//!
//! An override table's keys are `--set` paths (`"numerics.dx" = 0.01`,
//! `"blocks[1].shape.max[0]" = 1.5`), applied in sorted order, so a table's own key comes
//! before its subkeys. The harness takes these sections out of the parsed tree and gives the
//! rest to the solver ([`solver::case::Case::from_table`]).

use super::Profile;
use crate::probes::spec::{self, DeclaredCheck, Probe};
use serde::Deserialize;
use solver::case::Case;
use solver::error::CaseError;
use std::collections::BTreeMap;

/// The top-level keys the harness owns.
pub const HARNESS_KEYS: [&str; 7] = [
    "harness", "profiles", "levels", "variants", "derived", "probes", "checks",
];

/// Overrides: `--set` paths and the values they set.
pub type Overrides = toml::Table;

/// The harness's sections of a case file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sections {
    /// `[harness]`; a file without one is a plain case (the generic probes).
    #[serde(default)]
    pub harness: Option<Harness>,
    /// `[profiles.*]`.
    #[serde(default)]
    pub profiles: ByProfile,
    /// `[levels.*]`, by name.
    #[serde(default)]
    pub levels: BTreeMap<String, Level>,
    /// `[[variants]]`, in file order.
    #[serde(default)]
    pub variants: Vec<Variant>,
    /// `[[derived]]`.
    #[serde(default)]
    pub derived: Vec<DerivedSpec>,
    /// `[[probes]]`.
    #[serde(default)]
    pub probes: Vec<Probe>,
    /// `[[checks]]`.
    #[serde(default)]
    pub checks: Vec<DeclaredCheck>,
}

/// `[harness]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Harness {
    /// One line for `list`.
    pub summary: String,
    /// The observer that probes and judges the runs; none: the declared probes alone.
    #[serde(default)]
    pub observer: Option<ObserverKind>,
    /// The phase the observer measures (the drop, the bubble), by name.
    #[serde(default)]
    pub body: Option<String>,
    /// The levels the file itself runs at, `""` for the file as written (default `[""]`;
    /// `[]`: only its variants run).
    #[serde(default = "as_written")]
    pub levels: Vec<String>,
    /// Ensemble members per profile (default 1).
    #[serde(default)]
    pub members: Members,
}

fn as_written() -> Vec<String> {
    vec![String::new()]
}

/// The observers a case file can name (`crate::cases` builds them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObserverKind {
    /// Energy, momentum, the largest speed and the mean density; no checks.
    Generic,
    /// The wet-bed dam break against Stoker's solution.
    WetDamBreak,
    /// The dry-bed surge front against the experiments.
    DryDamBreak,
    /// Water at rest against hydrostatics.
    StillTank,
    /// A static drop: curvature, the Laplace jump, spurious speeds.
    Laplace,
    /// A square relaxing to a disk (the paper's square drop and bubble).
    Relaxation,
    /// A square relaxing to a disk with a consistent EOS: contour circularity, jump, integrity.
    Rounding,
    /// The paper's rising bubbles (cases A and B).
    Rising,
    /// Hysing et al.'s test case 1.
    Hysing,
}

/// Ensemble members per profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Members {
    /// The quick profile's.
    #[serde(default = "one")]
    pub quick: u64,
    /// The standard profile's.
    #[serde(default = "one")]
    pub standard: u64,
    /// The paper profile's.
    #[serde(default = "one")]
    pub paper: u64,
}

fn one() -> u64 {
    1
}

impl Default for Members {
    fn default() -> Self {
        Members {
            quick: 1,
            standard: 1,
            paper: 1,
        }
    }
}

impl Members {
    /// The members of `profile`.
    pub fn of(&self, profile: Profile) -> u64 {
        match profile {
            Profile::Quick => self.quick,
            Profile::Standard => self.standard,
            Profile::Paper => self.paper,
        }
    }
}

/// Overrides per profile.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ByProfile {
    /// The quick profile's.
    #[serde(default)]
    pub quick: Overrides,
    /// The standard profile's.
    #[serde(default)]
    pub standard: Overrides,
    /// The paper profile's.
    #[serde(default)]
    pub paper: Overrides,
}

impl ByProfile {
    /// The overrides of `profile`.
    pub fn of(&self, profile: Profile) -> &Overrides {
        match profile {
            Profile::Quick => &self.quick,
            Profile::Standard => &self.standard,
            Profile::Paper => &self.paper,
        }
    }
}

/// `[levels.<name>]`: a resolution level.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Level {
    /// What it is, for `list` (e.g. "Δx = 0.02 m").
    pub summary: String,
    /// The level whose overrides come first.
    #[serde(default)]
    pub extends: Option<String>,
    /// The suffix of the runs' names (default: the level's name).
    #[serde(default)]
    pub suffix: Option<String>,
    /// Overrides in every profile.
    #[serde(default)]
    pub set: Overrides,
    /// The quick profile's overrides, after `set`.
    #[serde(default)]
    pub quick: Overrides,
    /// The standard profile's, after `set`.
    #[serde(default)]
    pub standard: Overrides,
    /// The paper profile's, after `set`.
    #[serde(default)]
    pub paper: Overrides,
}

/// `[[variants]]`: the file with some keys changed.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variant {
    /// Its name, appended to the file's (`<file>-<name>`).
    pub name: String,
    /// Why it is run, in one line.
    pub reason: String,
    /// The variant whose overrides come first.
    #[serde(default)]
    pub extends: Option<String>,
    /// The levels it runs at, `""` for none (default `[""]`).
    #[serde(default)]
    pub levels: Option<Vec<String>>,
    /// The one level it runs on, without the level's suffix in its name.
    #[serde(default)]
    pub on_level: Option<String>,
    /// Overrides in every profile.
    #[serde(default)]
    pub set: Overrides,
    /// Ensemble members per profile (default: the variant it extends, else the file's).
    #[serde(default)]
    pub members: Option<Members>,
    /// The quick profile's overrides, after `set`.
    #[serde(default)]
    pub quick: Overrides,
    /// The standard profile's, after `set`.
    #[serde(default)]
    pub standard: Overrides,
    /// The paper profile's, after `set`.
    #[serde(default)]
    pub paper: Overrides,
}

/// The overrides of a level or a variant in `profile`: `set`, then the profile's own.
pub fn overrides_in<'a>(
    set: &'a Overrides,
    quick: &'a Overrides,
    standard: &'a Overrides,
    paper: &'a Overrides,
    profile: Profile,
) -> impl Iterator<Item = (&'a String, &'a toml::Value)> {
    let own = match profile {
        Profile::Quick => quick,
        Profile::Standard => standard,
        Profile::Paper => paper,
    };
    set.iter().chain(own.iter())
}

impl Level {
    /// Its overrides in `profile`.
    pub fn overrides(&self, p: Profile) -> impl Iterator<Item = (&String, &toml::Value)> {
        overrides_in(&self.set, &self.quick, &self.standard, &self.paper, p)
    }
}

impl Variant {
    /// Its own overrides in `profile` (without those of the variant it extends).
    pub fn overrides(&self, p: Profile) -> impl Iterator<Item = (&String, &toml::Value)> {
        overrides_in(&self.set, &self.quick, &self.standard, &self.paper, p)
    }
}

/// `[[derived]]`: a result computed from other runs.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DerivedSpec {
    /// Its name (the output folder).
    pub name: String,
    /// One line for `list`.
    pub summary: String,
    /// How it is computed.
    pub kind: DerivedKind,
    /// The runs it reads, in the order the kind expects (coarse to fine; by density ratio).
    pub inputs: Vec<String>,
}

/// How a derived result is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DerivedKind {
    /// Relative changes of the checks over resolutions: observed order and GCI
    /// (`crate::judge::convergence::derive`).
    Convergence,
    /// The checks' errors against their references and their observed orders
    /// (`crate::judge::convergence::derive_errors`).
    Errors,
    /// Hysing's three levels: orders, GCI, and the finest run against the benchmark.
    Hysing,
    /// Case A over the density ratio.
    SweepA,
    /// Case B over the density ratio.
    SweepB,
    /// Case B against case A at one ratio (inputs: case A's run, then case B's).
    BAgainstA,
}

/// A case file split into the solver's tree and the harness's sections.
pub struct Split {
    /// Every key the solver reads.
    pub solver: toml::Table,
    /// The harness's sections.
    pub sections: Sections,
}

/// Parses `text` (named `file` in messages), applies `overrides` in order to the whole tree
/// (so a `--set` may change a declared check as well as a solver key), and splits it.
pub fn split(
    text: &str,
    file: &str,
    overrides: &[(String, toml::Value)],
) -> Result<Split, CaseError> {
    let mut tree = solver::case::parse_toml(text, file)?;
    for (key, value) in overrides {
        solver::case::apply_override_value(&mut tree, key, value.clone())
            .map_err(|problem| CaseError::invalid(file, key.clone(), problem))?;
    }
    let mut own = toml::Table::new();
    for key in HARNESS_KEYS {
        if let Some(v) = tree.remove(key) {
            own.insert(key.to_string(), v);
        }
    }
    let sections = solver::case::deserialize(toml::Value::Table(own), file)?;
    Ok(Split {
        solver: tree,
        sections,
    })
}

/// A loaded case: the solver's case and the file's declared probes and checks, validated
/// against it.
pub struct Loaded {
    /// The case.
    pub case: Case,
    /// The harness's sections (probes, checks and the rest).
    pub sections: Sections,
}

impl Loaded {
    /// The probes and checks the file declares, with their reference curves read (CSV paths
    /// relative to `dir`; none for a file embedded in the binary).
    pub fn declared(
        &self,
        file: &str,
        dir: Option<&std::path::Path>,
    ) -> Result<crate::observers::declared::Declared, CaseError> {
        let s = &self.sections;
        crate::observers::declared::Declared::new(&self.case, &s.probes, &s.checks, file, dir)
    }
}

/// Loads `text` with `overrides`: the solver's case, then the declared probes and checks
/// checked against it.
pub fn load(
    text: &str,
    file: &str,
    overrides: &[(String, toml::Value)],
) -> Result<Loaded, CaseError> {
    let Split { solver, sections } = split(text, file, overrides)?;
    let case = Case::from_table(solver, file).map_err(with_harness_keys)?;
    spec::validate(&case, &sections.probes, &sections.checks, file)?;
    Ok(Loaded { case, sections })
}

/// An unknown top-level key, as the solver words it, with the harness's sections named
/// beside the solver's keys.
fn with_harness_keys(e: CaseError) -> CaseError {
    match e {
        CaseError::Invalid { file, key, problem }
            if !key.contains(['.', '[']) && problem.starts_with("unknown field") =>
        {
            let own: Vec<String> = HARNESS_KEYS.iter().map(|k| format!("`{k}`")).collect();
            CaseError::Invalid {
                file,
                key,
                problem: format!("{problem}, or a section of the harness: {}", own.join(", ")),
            }
        }
        e => e,
    }
}

/// `--set KEY=VALUE` pairs as TOML values ([`solver::case::parse_value`]).
pub fn parsed(sets: &[(String, String)]) -> Vec<(String, toml::Value)> {
    sets.iter()
        .map(|(k, v)| (k.clone(), solver::case::parse_value(v)))
        .collect()
}
