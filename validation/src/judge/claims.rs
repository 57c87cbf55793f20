//! The paper's claims (A1-A4, B1-B2, S1-S2, D1; Zhang et al. 2022, Sections 3-4, as listed in
//! `docs/checks.md`), each judged from the checks of the runs that measure it: the value at
//! each resolution (the case's `-fine` level where it has one, the case, its `-coarse`
//! level), an ensemble's spread, the weakly
//! compressible variant's value, an equation-of-state figure where the claim follows from the
//! EOS, and one verdict with its reason.
//!
//! A measure's verdict is its check's in the finest run; it becomes `inconclusive` when the
//! next coarser level's verdict differs (the verdict is not resolution-stable) and `fail` when the
//! paper-parameter run did not reach its end. A claim's verdict is the worst of its measures'
//! (fail, then inconclusive, then unresolved, then pass).

use crate::results::short;
use crate::results::{CaseResult, Check, Status};
use serde::{Deserialize, Serialize};

/// One check of one run that bears on a claim.
#[derive(Debug, Clone, Copy)]
pub struct Measure {
    /// The paper-parameter run (its coarser level is `<case>-coarse` when registered).
    pub case: &'static str,
    /// The check's id in that run.
    pub check: &'static str,
    /// The weakly compressible variant that measures the same (the same case when the case's
    /// own EOS is weakly compressible).
    pub wc: Option<&'static str>,
    /// A key of the run's `extra` holding what the EOS alone predicts for this value.
    pub eos: Option<&'static str>,
}

/// A claim of the paper.
#[derive(Debug, Clone)]
pub struct Claim {
    /// Its code in `docs/checks.md` (A1 …).
    pub code: &'static str,
    /// What the paper states.
    pub statement: &'static str,
    /// The paper's value(s), as it gives them.
    pub paper: &'static str,
    /// The checks that measure it.
    pub measures: Vec<Measure>,
}

const fn m(case: &'static str, check: &'static str) -> Measure {
    Measure {
        case,
        check,
        wc: None,
        eos: None,
    }
}

const fn mw(case: &'static str, check: &'static str, wc: &'static str) -> Measure {
    Measure {
        case,
        check,
        wc: Some(wc),
        eos: None,
    }
}

/// Every claim, in the order of `docs/checks.md`.
pub fn claims() -> Vec<Claim> {
    const A: &str = "rising-bubble-0.11";
    const A_WC: &str = "rising-bubble-0.11-wc";
    const A55: &str = "rising-bubble-0.55";
    const SA: &str = "rising-bubble-sweep";
    const B: &str = "bubble-pair-0.11";
    const B_WC: &str = "bubble-pair-0.11-wc";
    const B44: &str = "bubble-pair-0.44";
    const SB: &str = "bubble-pair-sweep";
    vec![
        Claim {
            code: "A1",
            statement: "the peak mean rise velocity of a bubble exceeds 0.3 m/s, falls as ρ_g/ρ_f rises, and is reached later; the bubble at 0.55 needs over three times the time of the one at 0.22",
            paper: "> 0.3 m/s, peaks at about t = 35-125 s",
            measures: vec![
                mw(A, "A1:peak_rise_velocity", A_WC),
                mw(A, "A1:time_of_peak", A_WC),
                m(SA, "A1:peak_velocity_falls"),
                m(SA, "A1:time_to_peak_grows"),
                m(SA, "A1:top_time_0.55_over_0.22"),
            ],
        },
        Claim {
            code: "A2",
            statement: "the liquid's mean vertical velocity is negative, its peak magnitude below 0.03 m/s, about a tenth of the bubble's, at about the same time",
            paper: "< 0, |peak| < 0.03 m/s, ratio ≈ 0.1",
            measures: vec![
                mw(A, "A2:fluid_velocity_negative", A_WC),
                mw(A, "A2:fluid_peak_speed", A_WC),
                mw(A, "A2:fluid_to_bubble_ratio", A_WC),
                mw(A, "A2:peak_time_lag", A_WC),
            ],
        },
        Claim {
            code: "A3",
            statement: "the bubble's mean density falls by more than 40 % as it rises; the liquid's mean density changes by less than about 0.8 %",
            paper: "40.7 % at 0.11, 45.8 % at 0.55; liquid < 0.8 %",
            measures: vec![
                Measure {
                    eos: Some("eos_density_drop"),
                    ..mw(A, "A3:bubble_density_reduction", A_WC)
                },
                Measure {
                    eos: Some("eos_density_drop"),
                    ..m(A55, "A3:bubble_density_reduction")
                },
                mw(A, "A3:fluid_density_change", A_WC),
                m(SA, "A3:density_reduction_grows"),
            ],
        },
        Claim {
            code: "A4",
            statement: "as the bubble rises its mean |f_S| falls and its mean curvature and mean h grow; h is larger and the STF power lower for larger ρ_g/ρ_f",
            paper: "trends only (figures not available)",
            measures: vec![
                mw(A, "A4:stf_falls_as_bubble_rises", A_WC),
                mw(A, "A4:curvature_grows_as_bubble_rises", A_WC),
                mw(A, "A4:h_grows_as_bubble_rises", A_WC),
                m(SA, "A4:h_larger_for_larger_ratio"),
                m(SA, "A4:power_lower_for_larger_ratio"),
            ],
        },
        Claim {
            code: "B1",
            statement: "the two bubbles merge; each bubble's mean density falls by about 37-38 %, 'lb' and 'ub' nearly alike",
            paper: "merge; 37-38 %",
            measures: vec![
                mw(B, "B1:merge", B_WC),
                Measure {
                    eos: Some("eos_density_drop_lb"),
                    ..mw(B, "B1:lb_density_reduction", B_WC)
                },
                Measure {
                    eos: Some("eos_density_drop_ub"),
                    ..mw(B, "B1:ub_density_reduction", B_WC)
                },
                mw(B, "B1:lb_ub_density_alike", B_WC),
            ],
        },
        Claim {
            code: "B2",
            statement: "peak rise velocities of 'lb' and 'ub'; the liquid's mean h almost independent of the ratio and of time",
            paper: "65.5 and 34.2 cm/s at 0.11; 33.6 and 31.3 cm/s at 0.44",
            measures: vec![
                mw(B, "B2:lb_peak_rise_velocity", B_WC),
                mw(B, "B2:ub_peak_rise_velocity", B_WC),
                m(B44, "B2:lb_peak_rise_velocity"),
                m(B44, "B2:ub_peak_rise_velocity"),
                mw(B, "B2:liquid_h_constant", B_WC),
                m(SB, "B2:peak_gap_shrinks"),
                m(SB, "B2:liquid_h_independent_of_ratio"),
            ],
        },
        Claim {
            code: "S1",
            statement: "a square drop becomes a nearly perfect disk; at t = 0 the surface-tension force acts only at the four corners",
            paper: "Fig. 3 (shapes only)",
            measures: vec![
                m("square-drop", "corner_force_share@t=0"),
                mw("square-drop", "circularity@end", "square-drop-in-fluid"),
            ],
        },
        Claim {
            code: "S2",
            statement: "a square bubble is nearly circular by t ≈ 2 s",
            paper: "Fig. 4 (shapes only)",
            measures: vec![
                m("square-bubble", "circularity@t=2"),
                mw("square-bubble", "circularity@end", "square-bubble-consistent"),
            ],
        },
        Claim {
            code: "D1",
            statement: "dam-break profiles at t = 0.28, 0.345 and 0.47 s agree 'more or less' with experiment and other SPH codes",
            paper: "Figs. 1-2 (profiles only)",
            measures: vec![
                mw("dam-break-wet", "bore_x@t=0.28", "dam-break-wet"),
                mw("dam-break-wet", "bore_x@t=0.345", "dam-break-wet"),
                mw("dam-break-wet", "bore_x@t=0.47", "dam-break-wet"),
                mw("dam-break-dry", "front_rms:Koshizuka & Oka 1996", "dam-break-dry"),
                m("dam-break-wet-wendland-c2", "bore_x@t=0.47"),
                m("dam-break-dry-wendland-c2", "front_rms:Koshizuka & Oka 1996"),
            ],
        },
    ]
}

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
    /// What the hydrostatics of the run's own EOS give for the value, where the claim
    /// follows from the EOS.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eos: Option<f64>,
}

/// One measure of a claim, judged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasureRow {
    /// The check's id.
    pub check: String,
    /// Its reference and tolerance as text.
    pub expected: String,
    /// Unit.
    pub unit: String,
    /// The finest run, then its coarser levels (finest first).
    pub levels: Vec<Reading>,
    /// The weakly compressible variant.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wc: Option<Reading>,
    /// pass, fail, unresolved, inconclusive or not run.
    pub verdict: String,
    /// Why, in one line.
    pub reason: String,
}

/// One claim, judged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimRow {
    /// Code (A1 …).
    pub code: String,
    /// The paper's statement.
    pub statement: String,
    /// The paper's value(s).
    pub paper: String,
    /// The claim's verdict: the worst of its measures'.
    pub verdict: String,
    /// Its measures.
    pub measures: Vec<MeasureRow>,
}

/// The check `id` of `r`.
fn check_of<'a>(r: &'a CaseResult, id: &str) -> Option<&'a Check> {
    r.checks.iter().find(|k| k.id == id)
}

/// What a run says about a check (and, with `eos`, the key of its `extra` that holds the
/// EOS figure).
fn reading(results: &[CaseResult], case: &str, id: &str, eos: Option<&str>) -> Option<Reading> {
    let r = results.iter().find(|r| r.case == case)?;
    let eos = eos.and_then(|key| r.extra.get(key)?.as_f64());
    let (value, verdict, spread) = match check_of(r, id) {
        Some(k) => (
            k.value,
            k.verdict().to_string(),
            k.ensemble.as_ref().map(|s| [s.min, s.max]),
        ),
        None => {
            let why = match (r.status, &r.divergence) {
                (Status::Diverged, Some(d)) => format!("diverged at t = {:.4} s", d.time),
                (Status::Error, _) => "error".to_string(),
                _ => "no such check".to_string(),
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
        eos,
    })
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

/// Where a reading was taken: "at Δx = 0.1 m" (a derived result whose runs share one spacing
/// carries it, [`crate::judge::convergence::combined`]), or for a result derived from runs of several
/// spacings "over the runs" (`coarse`: "over the coarser runs").
fn at(dx: f64, coarse: bool) -> String {
    match (dx > 0.0, coarse) {
        (true, _) => format!("at Δx = {} m", short(dx)),
        (false, false) => "over the runs".to_string(),
        (false, true) => "over the coarser runs".to_string(),
    }
}

/// A measure's verdict and reason from its readings (the weakly compressible reading is
/// left out of the reason when it is the same run).
fn judge(levels: &[Reading], wc: Option<&Reading>) -> (String, String) {
    let Some(main) = levels.first() else {
        return ("not run".into(), "the run is not in this report".into());
    };
    let (mut verdict, mut reason) = if judged(&main.verdict) {
        (
            main.verdict.clone(),
            format!("{} {}", verb(&main.verdict), at(main.dx, false)),
        )
    } else if main.verdict.starts_with("diverged") || main.verdict == "error" {
        (
            "fail".to_string(),
            format!(
                "the paper-parameter run {} {}",
                main.verdict,
                at(main.dx, false)
            ),
        )
    } else {
        (
            main.verdict.clone(),
            format!("{} {}", main.verdict, at(main.dx, false)),
        )
    };
    if let Some(c) = levels.get(1) {
        if judged(&verdict) && judged(&c.verdict) && c.verdict != verdict {
            reason = format!(
                "{} {} but {} {}: not resolution-stable",
                verb(&main.verdict),
                at(main.dx, false),
                verb(&c.verdict),
                at(c.dx, true)
            );
            verdict = "inconclusive".into();
        } else {
            reason.push_str(&format!("; {}: {}", at(c.dx, true), c.verdict));
        }
    }
    // Levels coarser still are shown, not judged on.
    for c in levels.iter().skip(2) {
        reason.push_str(&format!("; {}: {}", at(c.dx, true), c.verdict));
    }
    if let Some(w) = wc.filter(|w| w.case != main.case) {
        let same = w.verdict == main.verdict;
        reason.push_str(&format!(
            "; weakly compressible: {}{}",
            w.verdict,
            if same { " (agrees)" } else { " (differs)" }
        ));
    }
    (verdict, reason)
}

/// The reference and tolerance of a check as text.
fn expected(k: &Check) -> String {
    use crate::results::ToleranceKind as T;
    let n = short;
    match k.tolerance_kind {
        T::Abs => format!("{} ± {}", n(k.reference), n(k.tolerance)),
        T::Rel => format!("{} ± {} %", n(k.reference), n(100.0 * k.tolerance)),
        T::AtLeast => format!("≥ {}", n(k.reference - k.tolerance)),
        T::AtMost => format!("≤ {}", n(k.reference + k.tolerance)),
    }
}

/// A measure, judged from the results.
fn measure_row(results: &[CaseResult], ms: &Measure) -> MeasureRow {
    let names = [
        format!("{}-fine", ms.case),
        ms.case.to_string(),
        format!("{}-coarse", ms.case),
    ];
    let levels: Vec<Reading> = names
        .iter()
        .filter_map(|c| reading(results, c, ms.check, ms.eos))
        .collect();
    let wc = ms.wc.and_then(|c| reading(results, c, ms.check, ms.eos));
    let spec = names
        .iter()
        .map(String::as_str)
        .chain(ms.wc)
        .filter_map(|c| results.iter().find(|r| r.case == c))
        .find_map(|r| check_of(r, ms.check));
    let (verdict, reason) = judge(&levels, wc.as_ref());
    MeasureRow {
        check: ms.check.to_string(),
        expected: spec.map_or("–".into(), expected),
        unit: spec.map_or(String::new(), |k| k.unit.clone()),
        levels,
        wc,
        verdict,
        reason,
    }
}

/// The worst of some verdicts: fail, inconclusive, unresolved, not run, pass.
fn worst<'a>(verdicts: impl Iterator<Item = &'a str>) -> String {
    let rank = |v: &str| match v {
        "fail" => 0,
        "inconclusive" => 1,
        "unresolved" => 2,
        "not run" => 3,
        _ => 4,
    };
    verdicts
        .min_by_key(|v| rank(v))
        .unwrap_or("not run")
        .to_string()
}

/// Every claim judged from `results`; claims none of whose runs are in the results are left
/// out.
pub fn table(results: &[CaseResult]) -> Vec<ClaimRow> {
    claims()
        .iter()
        .map(|c| {
            let measures: Vec<MeasureRow> =
                c.measures.iter().map(|m| measure_row(results, m)).collect();
            ClaimRow {
                code: c.code.into(),
                statement: c.statement.into(),
                paper: c.paper.into(),
                verdict: worst(measures.iter().map(|m| m.verdict.as_str())),
                measures,
            }
        })
        .filter(|c| c.measures.iter().any(|m| !m.levels.is_empty()))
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
            eos: None,
        }
    }

    #[test]
    fn a_verdict_that_changes_with_resolution_is_inconclusive() {
        let (v, why) = judge(&[reading(0.05, "pass"), reading(0.1, "fail")], None);
        assert_eq!(v, "inconclusive");
        assert!(why.contains("not resolution-stable"), "{why}");
        let (v, _) = judge(&[reading(0.05, "fail"), reading(0.1, "fail")], None);
        assert_eq!(v, "fail");
    }

    #[test]
    fn the_finest_level_is_judged_against_the_next_and_a_third_is_shown() {
        let levels = [
            reading(0.05, "fail"),
            reading(0.1, "fail"),
            reading(0.2, "pass"),
        ];
        let (v, why) = judge(&levels, None);
        assert_eq!(v, "fail", "{why}");
        assert!(
            why.contains("at Δx = 0.1 m: fail") && why.contains("at Δx = 0.2 m: pass"),
            "{why}"
        );
        let (v, _) = judge(&[levels[2].clone(), levels[0].clone()], None);
        assert_eq!(v, "inconclusive");
    }

    #[test]
    fn a_diverged_paper_run_fails_its_claim_and_the_variant_is_named() {
        let variant = Reading {
            case: "c-wc".into(),
            ..reading(0.025, "pass")
        };
        let (v, why) = judge(
            &[reading(0.025, "diverged at t = 0.0264 s")],
            Some(&variant),
        );
        assert_eq!(v, "fail");
        assert!(why.contains("diverged") && why.contains("weakly compressible: pass (differs)"));
    }

    #[test]
    fn an_unresolved_check_stays_unresolved_and_the_claim_takes_the_worst() {
        let (v, _) = judge(&[reading(0.1, "unresolved"), reading(0.2, "pass")], None);
        assert_eq!(v, "unresolved");
        assert_eq!(worst(["pass", "unresolved"].into_iter()), "unresolved");
        assert_eq!(worst(["inconclusive", "fail"].into_iter()), "fail");
        assert_eq!(worst(["pass"].into_iter()), "pass");
    }
}
