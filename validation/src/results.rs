//! The results contract: `OUT/<case>/result.json`, `OUT/summary.json`.

use serde::{Deserialize, Serialize};
use std::path::Path;

/// Reads a number that serde_json wrote as `null` because it was NaN or infinite.
pub(crate) fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// How a tolerance is applied: one type for the registered checks and the ones a case file
/// declares ([`crate::probes::spec`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ToleranceKind {
    /// |value − reference| ≤ tolerance.
    Abs,
    /// |value − reference| ≤ tolerance · |reference|.
    Rel,
    /// value ≥ reference − tolerance (a one-sided claim such as "more than 0.3 m/s").
    AtLeast,
    /// value ≤ reference + tolerance (a one-sided claim such as "less than 0.03 m/s").
    AtMost,
}

/// Probes over time, as a table with `t` first.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Column names, `t` first.
    pub columns: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

impl Series {
    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }
}

/// One metric compared with its reference.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Check {
    /// Stable identifier, e.g. `bore_x@t=0.28`.
    pub id: String,
    /// What is measured.
    pub metric: String,
    /// Simulated time the value refers to, s (none for whole-run metrics).
    pub at: Option<f64>,
    /// Measured value.
    #[serde(deserialize_with = "nan_if_null")]
    pub value: f64,
    /// Reference value.
    #[serde(deserialize_with = "nan_if_null")]
    pub reference: f64,
    /// Tolerance.
    #[serde(deserialize_with = "nan_if_null")]
    pub tolerance: f64,
    /// Absolute or relative.
    pub tolerance_kind: ToleranceKind,
    /// Unit of value and reference ("-" if dimensionless).
    pub unit: String,
    /// Where the reference comes from (citation or file).
    pub source: String,
    /// Why the tolerance is what it is.
    pub basis: String,
    /// Whether the value lies within the tolerance of the reference.
    pub pass: bool,
    /// Why the check could not be judged: the run does not resolve what it measures (e.g. the
    /// bubble broke up). Then `pass` is false and the check counts neither as passed nor as
    /// failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unresolved: Option<String>,
    /// The values of an ensemble's members (member 0, the unperturbed run, first), when the
    /// case ran as one ([`crate::judge::ensemble`]); `value` and `pass` are member 0's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ensemble: Option<Spread>,
    /// Why the check is inconclusive: the ensemble's members disagree on its verdict. Then
    /// `pass` is false and the check counts neither as passed nor as failed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inconclusive: Option<String>,
}

/// An ensemble's values of one check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Each member's value, member 0 first (NaN where the member has no such check).
    #[serde(deserialize_with = "nan_vec_if_null")]
    pub values: Vec<f64>,
    /// Mean of the finite values.
    #[serde(deserialize_with = "nan_if_null")]
    pub mean: f64,
    /// Smallest value.
    #[serde(deserialize_with = "nan_if_null")]
    pub min: f64,
    /// Largest value.
    #[serde(deserialize_with = "nan_if_null")]
    pub max: f64,
    /// Members whose check passed.
    pub passed: usize,
}

/// Reads numbers that serde_json wrote as `null` because they were NaN.
fn nan_vec_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    Ok(Vec::<Option<f64>>::deserialize(d)?
        .into_iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect())
}

impl Check {
    /// Marks the check unresolved, for `why`.
    pub fn mark_unresolved(&mut self, why: &str) {
        self.unresolved = Some(why.to_string());
        self.pass = false;
    }

    /// Whether the check was judged and failed.
    pub fn failed(&self) -> bool {
        !self.pass && self.unresolved.is_none() && self.inconclusive.is_none()
    }

    /// The verdict's name: pass, fail, unresolved or inconclusive.
    pub fn verdict(&self) -> &'static str {
        if self.unresolved.is_some() {
            "unresolved"
        } else if self.inconclusive.is_some() {
            "inconclusive"
        } else if self.pass {
            "pass"
        } else {
            "fail"
        }
    }
}

/// The status of a case that ran to its end, from its checks: fail when any failed, else
/// inconclusive when an ensemble's members disagreed on any, else unresolved when any could
/// not be judged, else pass.
pub fn status_of(checks: &[Check]) -> Status {
    if checks.iter().any(Check::failed) {
        Status::Fail
    } else if checks.iter().any(|c| c.inconclusive.is_some()) {
        Status::Inconclusive
    } else if checks.iter().any(|c| c.unresolved.is_some()) {
        Status::Unresolved
    } else {
        Status::Pass
    }
}

/// What a check's value must satisfy: a reference and a tolerance applied as its kind says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Expect {
    /// Reference value.
    pub reference: f64,
    /// Tolerance.
    pub tolerance: f64,
    /// How the tolerance is applied.
    pub kind: ToleranceKind,
}

impl Expect {
    /// |value − reference| ≤ tolerance.
    pub fn abs(reference: f64, tolerance: f64) -> Expect {
        Self::of_kind(ToleranceKind::Abs, reference, tolerance)
    }
    /// |value − reference| ≤ tolerance · |reference|.
    pub fn rel(reference: f64, tolerance: f64) -> Expect {
        Self::of_kind(ToleranceKind::Rel, reference, tolerance)
    }
    /// value ≥ reference − tolerance.
    pub fn at_least(reference: f64, tolerance: f64) -> Expect {
        Self::of_kind(ToleranceKind::AtLeast, reference, tolerance)
    }
    /// value ≤ reference + tolerance.
    pub fn at_most(reference: f64, tolerance: f64) -> Expect {
        Self::of_kind(ToleranceKind::AtMost, reference, tolerance)
    }
    /// Any kind.
    pub fn of_kind(kind: ToleranceKind, reference: f64, tolerance: f64) -> Expect {
        Expect {
            reference,
            tolerance,
            kind,
        }
    }
    /// Whether `value` satisfies it (NaN never does).
    pub fn holds(&self, value: f64) -> bool {
        let (r, t) = (self.reference, self.tolerance);
        let err = (value - r).abs();
        match self.kind {
            ToleranceKind::Abs => err <= t,
            ToleranceKind::Rel => err <= t * r.abs(),
            ToleranceKind::AtLeast => value >= r - t,
            ToleranceKind::AtMost => value <= r + t,
        }
    }
}

/// A check as a case writes it, by named fields; `Check::from` gives the [`Check`] with its
/// verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckSpec {
    /// Stable identifier.
    pub id: String,
    /// What is measured.
    pub metric: String,
    /// Simulated time the value refers to, s.
    pub at: Option<f64>,
    /// Measured value.
    pub value: f64,
    /// What it must satisfy.
    pub expect: Expect,
    /// Unit of value and reference.
    pub unit: String,
    /// Where the reference comes from.
    pub source: String,
    /// Why the tolerance is what it is.
    pub basis: String,
}

impl From<CheckSpec> for Check {
    /// The check, its `pass` following from the numbers (NaN never passes).
    fn from(c: CheckSpec) -> Check {
        let e = c.expect;
        Check {
            pass: e.holds(c.value),
            id: c.id,
            metric: c.metric,
            at: c.at,
            value: c.value,
            reference: e.reference,
            tolerance: e.tolerance,
            tolerance_kind: e.kind,
            unit: c.unit,
            source: c.source,
            basis: c.basis,
            unresolved: None,
            ensemble: None,
            inconclusive: None,
        }
    }
}

/// Outcome of a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Ran to the end and every check passed.
    Pass,
    /// Ran to the end and at least one check failed.
    Fail,
    /// Ran to the end, no check failed, but at least one could not be judged because the run
    /// does not resolve what it measures.
    Unresolved,
    /// An ensemble whose members disagree: on a check's verdict (and no check failed in all
    /// of them), or on whether the run reached its end.
    Inconclusive,
    /// Stopped by a health check.
    Diverged,
    /// Could not start (bad case file, set-up error, I/O).
    Error,
}

impl Status {
    /// Its name as results and reports write it.
    pub fn name(self) -> &'static str {
        match self {
            Status::Pass => "pass",
            Status::Fail => "fail",
            Status::Unresolved => "unresolved",
            Status::Inconclusive => "inconclusive",
            Status::Diverged => "diverged",
            Status::Error => "error",
        }
    }
}

/// Where and why a run blew up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Divergence {
    /// Step number.
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
    /// Particle id.
    pub particle: u32,
    /// Reason.
    pub reason: String,
    /// File of the last good snapshot, relative to the case folder.
    pub last_good_snapshot: Option<String>,
}

/// One case's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// Registered case name (or the file stem of a custom case).
    pub case: String,
    /// Profile.
    pub profile: String,
    /// Outcome.
    pub status: Status,
    /// Fluid particles.
    pub particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time reached, s.
    #[serde(deserialize_with = "nan_if_null")]
    pub sim_time: f64,
    /// Wall-clock time of the whole case, s.
    #[serde(deserialize_with = "nan_if_null")]
    pub wall_seconds: f64,
    /// Particle-steps per second of stepping (output excluded).
    #[serde(deserialize_with = "nan_if_null")]
    pub particle_steps_per_second: f64,
    /// Neighbour passes over the fluid per step.
    pub force_passes_per_step: usize,
    /// Mean fluid neighbours per particle at the end.
    #[serde(deserialize_with = "nan_if_null")]
    pub neighbours_per_particle: f64,
    /// Neighbour searches made while the lists were reused between evaluations (0 when a
    /// search runs at every evaluation), counted since the run started or resumed.
    #[serde(default)]
    pub neighbour_rebuilds: u64,
    /// Wall-clock seconds of each stage of the scheme since the run started or resumed
    /// (absent for derived results).
    #[serde(default)]
    pub stage_seconds: Option<solver::scheme::StageSeconds>,
    /// Rayon threads.
    pub threads: usize,
    /// Commit of the code that ran.
    pub git_commit: String,
    /// Kernel used.
    pub kernel: String,
    /// Lattice spacing Δx, m (0 for derived results).
    #[serde(default)]
    pub dx: f64,
    /// How many steps each Δt limit governed (name → steps).
    pub dt_governing: std::collections::BTreeMap<String, u64>,
    /// Smallest and largest Δt taken, s.
    pub dt_range: [f64; 2],
    /// The checks.
    pub checks: Vec<Check>,
    /// Divergence details when `status` is diverged.
    pub divergence: Option<Divergence>,
    /// Error message when `status` is error.
    pub error: Option<String>,
    /// Case-specific data for the report (profiles, curves).
    #[serde(default)]
    pub extra: serde_json::Value,
}

impl CaseResult {
    /// A result of `case` in `profile` with `status` and nothing measured (no particles, no
    /// steps, no checks), for a case that could not start and for tests.
    pub fn empty(case: &str, profile: &str, status: Status) -> CaseResult {
        CaseResult {
            case: case.to_string(),
            profile: profile.to_string(),
            status,
            particles: 0,
            steps: 0,
            sim_time: 0.0,
            wall_seconds: 0.0,
            particle_steps_per_second: 0.0,
            force_passes_per_step: 0,
            neighbours_per_particle: 0.0,
            neighbour_rebuilds: 0,
            stage_seconds: None,
            threads: 1,
            git_commit: String::new(),
            kernel: String::new(),
            dx: 0.0,
            dt_governing: std::collections::BTreeMap::new(),
            dt_range: [0.0, 0.0],
            checks: Vec::new(),
            divergence: None,
            error: None,
            extra: serde_json::Value::Null,
        }
    }

    /// Whether the run reached its end with nothing to judge: `pass` because it declares no
    /// checks, not because any held.
    pub fn judged_nothing(&self) -> bool {
        self.status == Status::Pass && self.checks.is_empty()
    }
}

/// All cases of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Profile(s) present.
    pub profile: String,
    /// Commit.
    pub git_commit: String,
    /// Cases, in registry order.
    pub cases: Vec<CaseResult>,
}

/// Writes `bytes` to `path` through a temporary file and a rename, so a reader never sees a
/// half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        path.file_name().and_then(|s| s.to_str()).unwrap_or("out"),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path)
}

/// Reads every `*/result.json` under `dir`.
pub fn read_results(dir: &Path) -> std::io::Result<Vec<CaseResult>> {
    let mut out = Vec::new();
    let mut entries: Vec<_> = std::fs::read_dir(dir)?.filter_map(|e| e.ok()).collect();
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let p = e.path().join("result.json");
        if p.is_file() {
            let text = std::fs::read_to_string(&p)?;
            let r: CaseResult = serde_json::from_str(&text).map_err(|err| {
                std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!("{}: {err}", p.display()),
                )
            })?;
            out.push(r);
        }
    }
    Ok(out)
}

/// Number formatting for tables: 4 significant digits.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// A number as short text: [`num`] with trailing zeros dropped (0.1, not 0.1000).
pub fn short(v: f64) -> String {
    let t = num(v);
    if t.contains('.') && !t.contains('e') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_survives_a_round_trip_through_json() {
        let c = Check::from(CheckSpec {
            id: "x".into(),
            metric: "m".into(),
            at: None,
            value: f64::NAN,
            expect: Expect::abs(1.0, 0.1),
            unit: "-".into(),
            source: "s".into(),
            basis: "b".into(),
        });
        let back: Check = serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
        assert!(back.value.is_nan() && !back.pass);
    }

    #[test]
    fn pass_follows_from_the_numbers() {
        let c = |v: f64, k| {
            Check::from(CheckSpec {
                id: "x".into(),
                metric: "m".into(),
                at: None,
                value: v,
                expect: Expect::of_kind(k, 10.0, 0.1),
                unit: "m".into(),
                source: "s".into(),
                basis: "b".into(),
            })
            .pass
        };
        assert!(!c(10.9, ToleranceKind::Abs));
        assert!(c(10.05, ToleranceKind::Abs));
        assert!(c(10.9, ToleranceKind::Rel));
        assert!(!c(11.1, ToleranceKind::Rel));
        assert!(!c(f64::NAN, ToleranceKind::Rel));
        assert!(c(9.95, ToleranceKind::AtLeast) && !c(9.85, ToleranceKind::AtLeast));
        assert!(c(10.05, ToleranceKind::AtMost) && !c(10.15, ToleranceKind::AtMost));
        assert!(!c(f64::NAN, ToleranceKind::AtLeast) && !c(f64::NAN, ToleranceKind::AtMost));
    }
}
