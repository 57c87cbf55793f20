//! Each claim judged from the results across its ladder's rungs
//! ([`super::data::Ladder`]): every measure's reading on every rung (its check in the rung's
//! run), its verdict there (`inconclusive` where the rung's coarser level gives the other
//! judged verdict), the claim's verdict on each rung (the worst of its measures': fail, then
//! diverged, inconclusive, unresolved, not run, pass), its verdict on the harness's scheme
//! (each measure on the last rung that reads it) and one sentence that names the rung at which
//! the verdict changes.
//!
//! A sweep's measure (and one judged on named runs) is read at the rung with the sweep only
//! ([`Ladder::sweep_rung`]). A run that diverged gives the checks it made before (e.g. the
//! force at t = 0) and `diverged` for the rest.

use super::data::{claims, ClaimSpec, Ladder, MeasureSpec, Of};
use crate::results::{short, CaseResult, Check, Status};
use serde::{Deserialize, Serialize};

/// The value of a check in one run, or why there is none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reading {
    /// The run.
    pub case: String,
    /// Its particle spacing, m.
    pub dx: f64,
    /// The check's value (NaN when the run has no such check).
    #[serde(deserialize_with = "crate::results::nan_if_null")]
    pub value: f64,
    /// The check's verdict (pass, fail, unresolved, inconclusive), or the run's status when
    /// it has no such check (diverged, error, not run).
    pub verdict: String,
    /// An ensemble's smallest and largest value, when the run is one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread: Option<[f64; 2]>,
}

/// One measure of a claim, judged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasureRow {
    /// The check's id.
    pub check: String,
    /// Its reference and tolerance as text (from the first run that has the check).
    pub expected: String,
    /// Unit.
    pub unit: String,
    /// The reading on each rung (none where the measure is not read there).
    pub rungs: Vec<Option<Reading>>,
    /// The reading at each rung's coarser level, where the rung has one.
    pub coarser: Vec<Option<Reading>>,
    /// The verdict on each rung (none where the measure is not read there): pass, fail,
    /// unresolved, inconclusive (the coarser level disagrees), diverged or not run.
    pub rung_verdicts: Vec<Option<String>>,
    /// The last rung that reads it, whose verdict is [`MeasureRow::verdict`].
    pub judged_at: usize,
    /// The readings of the ladder's readings (parameters the paper does not state).
    pub readings: Vec<Option<Reading>>,
    /// The verdict on the last rung that reads it.
    pub verdict: String,
    /// Why, in one line.
    pub reason: String,
}

/// One claim, judged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimRow {
    /// Code (A1 …).
    pub code: String,
    /// Where the paper states it.
    pub place: String,
    /// The paper's statement.
    pub statement: String,
    /// The paper's words.
    pub quote: String,
    /// The paper's value(s).
    pub paper: String,
    /// The ladder it is judged on.
    pub ladder: String,
    /// The rungs' changes, rung 0 first.
    pub changes: Vec<String>,
    /// The readings' changes.
    pub reading_changes: Vec<String>,
    /// The claim's verdict on each rung.
    pub rung_verdicts: Vec<String>,
    /// Its verdict on the harness's scheme: the worst of its measures', each on the last rung
    /// that reads it.
    pub verdict: String,
    /// Where its verdict changes along the ladder, in one sentence.
    pub summary: String,
    /// Its measures.
    pub measures: Vec<MeasureRow>,
}

/// The claim's verdict on a rung none of its measures is read on.
pub const NOT_READ: &str = "not read";

/// The check `id` of `r`.
fn check_of<'a>(r: &'a CaseResult, id: &str) -> Option<&'a Check> {
    r.checks.iter().find(|k| k.id == id)
}

/// What the run `case` says about the check `id`; none when the run is not in the results.
fn reading(results: &[CaseResult], case: &str, id: &str) -> Option<Reading> {
    let r = results.iter().find(|r| r.case == case)?;
    let (value, verdict, spread) = match check_of(r, id) {
        Some(k) => (
            k.value,
            k.verdict().to_string(),
            k.ensemble.as_ref().map(|s| [s.min, s.max]),
        ),
        None => {
            let why = match (r.status, &r.divergence) {
                (Status::Diverged, Some(d)) => format!("diverged at t = {} s", short(d.time)),
                (Status::Error, _) => "error".to_string(),
                _ => "not checked".to_string(),
            };
            (f64::NAN, why, None)
        }
    };
    Some(Reading {
        case: case.to_string(),
        dx: r.dx,
        value,
        verdict,
        spread,
    })
}

/// The verdict a reading gives a claim: its check's, `diverged` for a run that stopped before
/// it, `not run` without a reading.
fn verdict_of(r: Option<&Reading>) -> String {
    match r {
        None => "not run".into(),
        Some(r) if r.verdict.starts_with("diverged") => "diverged".into(),
        Some(r) if r.verdict == "error" => "diverged".into(),
        Some(r) if r.verdict == "not checked" => "not run".into(),
        Some(r) => r.verdict.clone(),
    }
}

/// The worst of some verdicts: fail, diverged, inconclusive, unresolved, not run, pass.
fn worst<'a>(verdicts: impl Iterator<Item = &'a str>) -> String {
    let rank = |v: &str| match v {
        "fail" => 0,
        "diverged" => 1,
        "inconclusive" => 2,
        "unresolved" => 3,
        "not run" => 4,
        _ => 5,
    };
    verdicts
        .min_by_key(|v| rank(v))
        .unwrap_or("not run")
        .to_string()
}

/// The run a measure reads on rung `k` of `ladder`, and its coarser level there.
fn runs_at(m: &MeasureSpec, ladder: &Ladder, k: usize) -> Option<(String, Option<String>)> {
    let at_sweep = k == ladder.sweep_rung();
    if !m.runs.is_empty() {
        return at_sweep.then(|| (m.runs[0].clone(), m.runs.get(1).cloned()));
    }
    let r = &ladder.rungs[k];
    match m.of {
        Of::Run => Some((r.run.clone(), r.coarser.clone())),
        Of::Sweep => at_sweep
            .then(|| r.sweep.clone())
            .flatten()
            .map(|s| (s, r.sweep_coarser.clone())),
        Of::AgainstA => None,
    }
}

/// A measure judged across the ladder.
fn measure_row(results: &[CaseResult], m: &MeasureSpec, ladder: &Ladder) -> MeasureRow {
    let n = ladder.rungs.len();
    let runs: Vec<_> = (0..n).map(|k| runs_at(m, ladder, k)).collect();
    let rungs: Vec<Option<Reading>> = runs
        .iter()
        .map(|r| {
            r.as_ref()
                .and_then(|(run, _)| reading(results, run, &m.check))
        })
        .collect();
    let coarser: Vec<Option<Reading>> = runs
        .iter()
        .map(|r| {
            let c = r.as_ref().and_then(|(_, c)| c.as_ref())?;
            reading(results, c, &m.check)
        })
        .collect();
    let judged: Vec<Option<(String, String)>> = (0..n)
        .map(|k| {
            runs[k].as_ref()?;
            Some(judge(rungs[k].as_ref(), coarser[k].as_ref()))
        })
        .collect();
    let judged_at = (0..n).rev().find(|&k| judged[k].is_some()).unwrap_or(n - 1);
    let readings: Vec<Option<Reading>> = if m.of == Of::Run && m.runs.is_empty() {
        ladder
            .readings
            .iter()
            .map(|r| reading(results, &r.run, &m.check))
            .collect()
    } else {
        vec![None; ladder.readings.len()]
    };
    let spec = rungs.iter().chain(&coarser).flatten().find_map(|r| {
        results
            .iter()
            .find(|x| x.case == r.case)
            .and_then(|x| check_of(x, &m.check))
    });
    let (verdict, reason) = judged[judged_at]
        .clone()
        .unwrap_or_else(|| judge(None, None));
    MeasureRow {
        check: m.check.clone(),
        expected: spec.map_or("–".into(), expected),
        unit: spec.map_or(m.unit.clone(), |k| k.unit.clone()),
        rung_verdicts: judged.into_iter().map(|j| j.map(|(v, _)| v)).collect(),
        rungs,
        coarser,
        judged_at,
        readings,
        verdict,
        reason,
    }
}

/// Whether a verdict is a judged one (pass or fail).
fn judged(v: &str) -> bool {
    v == "pass" || v == "fail"
}

/// "passes" or "fails".
fn verb(verdict: &str) -> &'static str {
    if verdict == "pass" {
        "passes"
    } else {
        "fails"
    }
}

/// Where a reading was taken: "at Δx = 0.1 m", or "over the runs" for a result derived from
/// runs of several spacings.
fn at(r: &Reading) -> String {
    if r.dx > 0.0 {
        format!("at Δx = {} m", short(r.dx))
    } else {
        "over the runs".to_string()
    }
}

/// The last rung's verdict and why: its check's, `inconclusive` where the coarser level's
/// judged verdict differs.
fn judge(finest: Option<&Reading>, coarser: Option<&Reading>) -> (String, String) {
    let Some(f) = finest else {
        return ("not run".into(), "the run is not in this report".into());
    };
    let v = verdict_of(Some(f));
    let mut reason = if judged(&v) {
        format!("{} {}", verb(&v), at(f))
    } else {
        format!("{} {}", f.verdict, at(f))
    };
    let mut verdict = v.clone();
    if let Some(c) = coarser {
        if judged(&v) && judged(&c.verdict) && c.verdict != v {
            reason = format!(
                "{} {} but {} {}: not resolution-stable",
                verb(&v),
                at(f),
                verb(&c.verdict),
                at(c)
            );
            verdict = "inconclusive".into();
        } else {
            reason.push_str(&format!("; {}: {}", at(c), c.verdict));
        }
    }
    (verdict, reason)
}

/// The reference and tolerance of a check as text.
fn expected(k: &Check) -> String {
    use crate::results::ToleranceKind as T;
    match k.tolerance_kind {
        T::Abs => format!("{} ± {}", short(k.reference), short(k.tolerance)),
        T::Rel => format!("{} ± {} %", short(k.reference), short(100.0 * k.tolerance)),
        T::AtLeast => format!("≥ {}", short(k.reference - k.tolerance)),
        T::AtMost => format!("≤ {}", short(k.reference + k.tolerance)),
    }
}

/// The sentence that names where a claim's verdict changes along the rungs: e.g. "diverges
/// on rungs 0-1; fails from rung 2 (the pressure term of Hu & Adams (2006))"; rungs none of
/// its measures is read on are left out.
pub fn ladder_summary(verdicts: &[String], changes: &[String]) -> String {
    let word = |v: &str| match v {
        "pass" => "holds",
        "fail" => "fails",
        "diverged" => "diverges",
        "inconclusive" => "is inconclusive",
        "unresolved" => "is unresolved",
        _ => "is not run",
    };
    let mut parts = Vec::new();
    let mut k = 0;
    while k < verdicts.len() {
        let mut e = k;
        while e + 1 < verdicts.len() && verdicts[e + 1] == verdicts[k] {
            e += 1;
        }
        let span = match (k, e) {
            (0, e) if e + 1 == verdicts.len() => "on every rung".to_string(),
            (k, e) if k == e => format!("on rung {k}"),
            (0, e) => format!("on rungs 0-{e}"),
            (k, e) if e + 1 == verdicts.len() => format!("from rung {k}"),
            (k, e) => format!("on rungs {k}-{e}"),
        };
        let why = if k > 0 {
            format!(" ({})", changes.get(k).map_or("", |c| c.as_str()))
        } else {
            String::new()
        };
        if verdicts[k] != NOT_READ {
            parts.push(format!("{} {span}{why}", word(&verdicts[k])));
        }
        k = e + 1;
    }
    parts.join("; ")
}

/// A claim judged from the results.
fn claim_row(results: &[CaseResult], c: &ClaimSpec) -> Option<ClaimRow> {
    let all = claims();
    let ladder = all.ladder(&c.measures.first()?.on)?;
    let measures: Vec<MeasureRow> = c
        .measures
        .iter()
        .map(|m| measure_row(results, m, all.ladder(&m.on).unwrap_or(ladder)))
        .collect();
    let n = ladder.rungs.len();
    let rung_verdicts: Vec<String> = (0..n)
        .map(|k| {
            let read: Vec<&str> = measures
                .iter()
                .filter_map(|m| m.rung_verdicts.get(k).and_then(|v| v.as_deref()))
                .collect();
            if read.is_empty() {
                NOT_READ.to_string()
            } else {
                worst(read.into_iter())
            }
        })
        .collect();
    let changes: Vec<String> = ladder.rungs.iter().map(|r| r.change.clone()).collect();
    let verdict = worst(measures.iter().map(|m| m.verdict.as_str()));
    Some(ClaimRow {
        code: c.code.clone(),
        place: c.place.clone(),
        statement: c.statement.clone(),
        quote: c.quote.clone(),
        paper: c.paper.clone(),
        ladder: ladder.name.clone(),
        summary: ladder_summary(&rung_verdicts, &changes),
        changes,
        reading_changes: ladder.readings.iter().map(|r| r.change.clone()).collect(),
        rung_verdicts,
        verdict,
        measures,
    })
}

/// Every claim judged from `results`; claims none of whose runs are in the results are left
/// out.
pub fn table(results: &[CaseResult]) -> Vec<ClaimRow> {
    claims()
        .claims
        .iter()
        .filter_map(|c| claim_row(results, c))
        .filter(|c| {
            c.measures
                .iter()
                .any(|m| m.rungs.iter().chain(&m.coarser).any(Option::is_some))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(dx: f64, verdict: &str) -> Reading {
        Reading {
            case: "c".into(),
            dx,
            value: 1.0,
            verdict: verdict.into(),
            spread: None,
        }
    }

    #[test]
    fn a_verdict_that_changes_with_resolution_is_inconclusive() {
        let (v, why) = judge(Some(&reading(0.05, "pass")), Some(&reading(0.1, "fail")));
        assert_eq!(v, "inconclusive");
        assert!(why.contains("not resolution-stable"), "{why}");
        let (v, why) = judge(Some(&reading(0.05, "fail")), Some(&reading(0.1, "fail")));
        assert_eq!(v, "fail");
        assert!(why.contains("at Δx = 0.1 m: fail"), "{why}");
    }

    #[test]
    fn a_diverged_run_is_its_own_verdict_and_the_claim_takes_the_worst() {
        let (v, _) = judge(Some(&reading(0.05, "diverged at t = 0.003 s")), None);
        assert_eq!(v, "diverged");
        assert_eq!(worst(["pass", "unresolved"].into_iter()), "unresolved");
        assert_eq!(worst(["diverged", "fail"].into_iter()), "fail");
        assert_eq!(worst(["pass", "diverged"].into_iter()), "diverged");
        assert_eq!(worst(["pass"].into_iter()), "pass");
    }

    #[test]
    fn the_summary_names_the_rung_where_the_verdict_changes() {
        let v = |s: &[&str]| s.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        let changes = v(&["the paper", "adaptive Δt", "Hu & Adams", "α = 1.0"]);
        assert_eq!(
            ladder_summary(&v(&["diverged", "diverged", "pass", "fail"]), &changes),
            "diverges on rungs 0-1; holds on rung 2 (Hu & Adams); fails on rung 3 (α = 1.0)"
        );
        assert_eq!(
            ladder_summary(&v(&["fail", "fail", "fail", "fail"]), &changes),
            "fails on every rung"
        );
        assert_eq!(
            ladder_summary(&v(&[NOT_READ, NOT_READ, "pass", NOT_READ]), &changes),
            "holds on rung 2 (Hu & Adams)"
        );
    }
}
