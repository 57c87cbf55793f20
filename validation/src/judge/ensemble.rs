//! Ensembles: a case run N times from initial positions that differ by a seeded,
//! deterministic perturbation of order 10⁻⁶ Δx (member 0 unperturbed, so a single run is
//! bitwise as without an ensemble; the perturbation is `crate::runner::members`), and one
//! verdict per check from its members: pass or fail only where every member agrees, else
//! `inconclusive` with the spread shown. A verdict that flips with round-off-sized changes
//! of the initial state is no verdict.

use crate::results::{status_of, CaseResult, Check, Spread, Status};

/// Largest displacement of a perturbed member's particles in each direction, in Δx.
pub const AMPLITUDE: f64 = 1e-6;

/// The folder of member `k`'s outputs inside the case's folder (member 0 writes to the case
/// folder itself).
pub fn member_dir(k: u64) -> String {
    format!("ensemble/member-{k}")
}

/// One result from the members' results (member 0 first): member 0's, each check with the
/// members' values and the verdict they agree on, or `inconclusive`.
pub fn combine(members: &[CaseResult]) -> CaseResult {
    let mut out = members[0].clone();
    let n = members.len();
    for c in out.checks.iter_mut() {
        combine_check(c, members);
    }
    let ran = |r: &CaseResult| !matches!(r.status, Status::Diverged | Status::Error);
    let all_ran = members.iter().all(ran);
    let none_ran = !members.iter().any(ran);
    out.status = if all_ran {
        status_of(&out.checks)
    } else if none_ran {
        out.status
    } else {
        Status::Inconclusive
    };
    let statuses: Vec<&str> = members.iter().map(|r| r.status.name()).collect();
    let info = serde_json::json!({
        "members": n,
        "amplitude_dx": AMPLITUDE,
        "statuses": statuses,
    });
    match &mut out.extra {
        serde_json::Value::Object(m) => {
            m.insert("ensemble".into(), info);
        }
        other => *other = serde_json::json!({ "ensemble": info }),
    }
    out
}

/// How many members the result `r` combines: the `ensemble.members` that [`combine`] writes
/// into its `extra`, 1 for a single run.
pub fn members_in(r: &CaseResult) -> usize {
    r.extra
        .get("ensemble")
        .and_then(|e| e.get("members"))
        .and_then(|m| m.as_u64())
        .map_or(1, |m| m as usize)
}

/// The results of member `k` of each of `inputs` (ensembles written to `out`): member 0 is
/// the combined result itself (its values are member 0's), the others are read from
/// `OUT/<case>/ensemble/member-k/result.json`; none when one is missing or unreadable.
pub fn member_results(
    out: &std::path::Path,
    inputs: &[CaseResult],
    k: u64,
) -> Option<Vec<CaseResult>> {
    if k == 0 {
        return Some(inputs.to_vec());
    }
    inputs
        .iter()
        .map(|r| {
            let p = out.join(&r.case).join(member_dir(k)).join("result.json");
            serde_json::from_str(&std::fs::read_to_string(p).ok()?).ok()
        })
        .collect()
}

/// A result derived from other results (a sweep, a convergence study) when its inputs ran
/// as ensembles: `derive` applied to each member's inputs alike (member k of every input),
/// then combined as an ensemble's members are ([`combine`]), so a derived check too passes
/// or fails only where every member agrees. With single-run inputs, `derive` of them.
pub fn derive_over_members(
    out: &std::path::Path,
    inputs: &[CaseResult],
    derive: impl Fn(&[CaseResult]) -> CaseResult,
) -> CaseResult {
    let members = inputs.iter().map(members_in).min().unwrap_or(1) as u64;
    let per_member: Option<Vec<CaseResult>> = (0..members)
        .map(|k| member_results(out, inputs, k).map(|m| derive(&m)))
        .collect();
    match per_member {
        Some(results) if results.len() > 1 => combine(&results),
        _ => derive(inputs),
    }
}

/// Gives `c` (member 0's check) the members' spread and their joint verdict.
fn combine_check(c: &mut Check, members: &[CaseResult]) {
    let n = members.len();
    let theirs: Vec<Option<&Check>> = members
        .iter()
        .map(|m| m.checks.iter().find(|k| k.id == c.id))
        .collect();
    let values: Vec<f64> = theirs
        .iter()
        .map(|k| k.map_or(f64::NAN, |k| k.value))
        .collect();
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let (min, max) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let passed = theirs.iter().filter(|k| k.is_some_and(|k| k.pass)).count();
    c.ensemble = Some(Spread {
        mean: finite.iter().sum::<f64>() / finite.len().max(1) as f64,
        min: if finite.is_empty() { f64::NAN } else { min },
        max: if finite.is_empty() { f64::NAN } else { max },
        values,
        passed,
    });
    if c.unresolved.is_some() {
        return;
    }
    if let Some(why) = theirs.iter().flatten().find_map(|k| k.unresolved.clone()) {
        c.mark_unresolved(&format!("in a member of the ensemble: {why}"));
        return;
    }
    let failed = theirs.iter().filter(|k| k.is_some_and(|k| !k.pass)).count();
    if passed == n || failed == n {
        c.pass = passed == n;
    } else {
        c.pass = false;
        let missing = n - passed - failed;
        let absent = if missing > 0 {
            format!(", {missing} without it (the run did not reach its end)")
        } else {
            String::new()
        };
        c.inconclusive = Some(format!(
            "the ensemble's members disagree: {passed} of {n} pass{absent}, values {} to {}",
            crate::results::num(min),
            crate::results::num(max)
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(values: &[(f64, bool)]) -> CaseResult {
        let mut r = CaseResult::empty("c", "quick", Status::Error);
        r.checks = values
            .iter()
            .enumerate()
            .map(|(k, &(v, pass))| {
                let mut c = Check::from(crate::results::CheckSpec {
                    id: format!("k{k}"),
                    metric: String::new(),
                    at: None,
                    value: v,
                    expect: crate::results::Expect::abs(0.0, 1.0),
                    unit: "-".into(),
                    source: String::new(),
                    basis: String::new(),
                });
                c.pass = pass;
                c
            })
            .collect();
        r.status = status_of(&r.checks);
        r
    }

    /// Members that agree keep the verdict; members that disagree make the check (and the
    /// case) inconclusive, counted neither as pass nor as fail; the spread is member 0 first.
    #[test]
    fn agreeing_members_keep_the_verdict_and_disagreeing_ones_are_inconclusive() {
        let members = [
            result(&[(0.5, true), (2.0, false), (0.9, true)]),
            result(&[(0.6, true), (2.1, false), (1.1, false)]),
            result(&[(0.4, true), (2.2, false), (0.8, true)]),
        ];
        let r = combine(&members);
        let v: Vec<&str> = r.checks.iter().map(Check::verdict).collect();
        assert_eq!(v, ["pass", "fail", "inconclusive"]);
        assert_eq!(r.status, Status::Fail);
        let s = r.checks[2].ensemble.as_ref().unwrap();
        assert_eq!(s.values, vec![0.9, 1.1, 0.8]);
        assert_eq!((s.min, s.max, s.passed), (0.8, 1.1, 2));
        assert!(!r.checks[2].failed());
        let only_disagreeing = combine(&[result(&[(0.9, true)]), result(&[(1.1, false)])]);
        assert_eq!(only_disagreeing.status, Status::Inconclusive);
    }

    /// A result derived from ensembles is derived from each member's inputs alike and its
    /// checks combined: the derived check is inconclusive where the members' derived values
    /// disagree, and a member whose input is missing makes it fall back to member 0 alone.
    #[test]
    fn a_derived_result_is_judged_by_every_member() {
        let out = std::env::temp_dir().join(format!("ensemble-derive-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        // Input "c" ran as three members whose one check reads 0.5, 1.5, 0.7.
        let members = [
            result(&[(0.5, true)]),
            result(&[(1.5, false)]),
            result(&[(0.7, true)]),
        ];
        let combined = combine(&members);
        for (k, m) in members.iter().enumerate().skip(1) {
            let dir = out.join("c").join(member_dir(k as u64));
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(dir.join("result.json"), serde_json::to_string(m).unwrap()).unwrap();
        }
        assert_eq!(members_in(&combined), 3);
        // The derived check: twice the input's value, passing below 2.
        let derive = |inputs: &[CaseResult]| {
            let v = 2.0 * inputs[0].checks[0].value;
            result(&[(v, v < 2.0)])
        };
        let d = derive_over_members(&out, std::slice::from_ref(&combined), derive);
        let k = &d.checks[0];
        assert_eq!(k.verdict(), "inconclusive");
        assert_eq!(k.ensemble.as_ref().unwrap().values, vec![1.0, 3.0, 1.4]);
        // Without member 2's file the members cannot be paired: member 0 alone.
        std::fs::remove_file(out.join("c").join(member_dir(2)).join("result.json")).unwrap();
        let d = derive_over_members(&out, std::slice::from_ref(&combined), derive);
        assert_eq!(
            (d.checks[0].verdict(), d.checks[0].ensemble.is_none()),
            ("pass", true)
        );
        let _ = std::fs::remove_dir_all(&out);
    }
}
