//! The sweeps over the density ratio: the trends of claims A1, A3, A4 (case A) and B2
//! (case B), from the runs' results.

use super::*;
use crate::metrics::statistics::spearman;

fn field(r: &CaseResult, k: &str) -> f64 {
    r.extra[k].as_f64().unwrap_or(f64::NAN)
}

/// Check that a quantity rises (`sign` = 1) or falls (−1) with the density ratio: Spearman's
/// rank correlation at least that of a sequence with one adjacent swap, 1 − 12/(n(n² − 1))
/// (0.9 with five ratios, 0.8 with four).
fn trend(id: &str, what: &str, ratios: &[f64], v: &[f64], sign: f64, source: &str) -> Check {
    let n = ratios.len() as f64;
    let bound = 1.0 - 12.0 / (n * (n * n - 1.0));
    Check::from(CheckSpec {
        id: id.into(),
        metric: format!("Spearman rank correlation of {what} with ρ_g/ρ_f (values {v:.3?})"),
        at: None,
        value: sign * spearman(ratios, v),
        expect: Expect::at_least(bound, 0.0),
        unit: "-".into(),
        source: source.into(),
        basis: "monotone trend claimed by the paper's text (no values); assumed: at most one adjacent swap among the ratios".into(),
    })
}

/// The case-A sweep over the density ratios: the trends of claims A1, A3 and A4.
pub fn sweep_a(name: &str, inputs: &[CaseResult]) -> CaseResult {
    sweep(name, inputs, |ratios| {
        let get = |k: &str| inputs.iter().map(|r| field(r, k)).collect::<Vec<f64>>();
        let (peak, tpeak, ttop, drop, h, power) = (
            get("peak_gas"),
            get("t_peak_gas"),
            get("t_top"),
            get("gas_density_drop"),
            get("mean_gas_h"),
            get("mean_gas_power"),
        );
        let top_at = |r: f64| {
            ratios
                .iter()
                .position(|x| (x - r).abs() < 1e-9)
                .map_or(f64::NAN, |k| ttop[k])
        };
        vec![
        trend("A1:peak_velocity_falls", "the bubble's peak rise velocity", ratios, &peak, -1.0,
            "paper Sec. 4.1.2: 'as the density ratio increases, the maximum rising speed of the bubble gently decreases'"),
        trend("A1:time_to_peak_grows", "the time of that peak", ratios, &tpeak, 1.0,
            "paper Sec. 4.1.2: 'the time to achieve the maximum rising speed [is] lengthened too'"),
        Check::from(CheckSpec {
            id: "A1:top_time_0.55_over_0.22".into(),
            metric: "time for the highest gas particle to come within 0.25 m of the lid at ratio 0.55 / at 0.22".into(),
            at: None,
            value: top_at(0.55) / top_at(0.22),
            expect: Expect::at_least(3.0, 0.0),
            unit: "-".into(),
            source: "paper Sec. 4.1.1: the bubble at 0.55 'almost needs more than three times of the time' of the one at 0.22".into(),
            basis: ONE_SIDED.into(),
        }),
        trend("A3:density_reduction_grows", "the bubble's density reduction", ratios, &drop, 1.0,
            "paper Sec. 4.1.3: 'when the density ratio becomes larger, the amount of reduction ... becomes slightly larger (from 40.7 % to 45.8 %)'"),
        trend("A4:h_larger_for_larger_ratio", "the bubble's run-mean h", ratios, &h, 1.0,
            "paper Sec. 4.1.4: 'h̄ becomes larger when ρ_g/ρ_f is larger'"),
        trend("A4:power_lower_for_larger_ratio", "the bubble's run-mean STF power", ratios, &power, -1.0,
            "paper Sec. 5: larger density differences give 'larger power of STF'"),
    ]
    })
}

/// The case-B sweep: the trends of claim B2.
pub fn sweep_b(name: &str, inputs: &[CaseResult]) -> CaseResult {
    sweep(name, inputs, |ratios| {
        let peaks = |g: &str| {
            inputs
                .iter()
                .map(|r| r.extra["peaks"][g].as_f64().unwrap_or(f64::NAN))
                .collect::<Vec<f64>>()
        };
        let (lb, ub) = (peaks("lb"), peaks("ub"));
        let diff: Vec<f64> = lb.iter().zip(&ub).map(|(a, b)| a - b).collect();
        let lh: Vec<f64> = inputs.iter().map(|r| field(r, "liquid_h_mean")).collect();
        let lh_mean = lh.iter().sum::<f64>() / lh.len() as f64;
        let lh_spread = (lh.iter().copied().fold(f64::MIN, f64::max)
            - lh.iter().copied().fold(f64::MAX, f64::min))
            / lh_mean;
        vec![
        trend("B2:peak_gap_shrinks", "peak('lb') − peak('ub')", ratios, &diff, -1.0,
            "paper Sec. 4.2: 65.5 vs 34.2 cm/s at 0.11, 'almost the same' (33.6 and 31.3 cm/s) at the largest ratio"),
        Check::from(CheckSpec {
            id: "B2:liquid_h_independent_of_ratio".into(),
            metric: format!("(largest − smallest) / mean of the liquid's run-mean h over the ratios (values {lh:.5?})"),
            at: None,
            value: lh_spread,
            expect: Expect::abs(0.0, 0.01),
            unit: "-".into(),
            source: "paper Sec. 4.2: the fluid's h̄ 'is almost independent of ρ_g/ρ_f'".into(),
            basis: TEXT.into(),
        }),
    ]
    })
}

/// A sweep result over `inputs` (one run per ratio): an error if a run did not reach its
/// end, else the checks `checks(ratios)` builds, with the runs' extras for the report.
fn sweep(name: &str, inputs: &[CaseResult], checks: impl Fn(&[f64]) -> Vec<Check>) -> CaseResult {
    let mut out = crate::judge::convergence::combined(name, inputs);
    if let Some(bad) = inputs
        .iter()
        .find(|r| r.status == Status::Diverged || r.status == Status::Error)
    {
        out.status = Status::Error;
        out.error = Some(format!(
            "input {} did not run to its end: no sweep",
            bad.case
        ));
        return out;
    }
    let ratios: Vec<f64> = inputs.iter().map(|r| field(r, "ratio")).collect();
    out.checks = checks(&ratios);
    out.status = crate::results::status_of(&out.checks);
    out.extra = serde_json::json!({
        "ratios": ratios,
        "inputs": inputs.iter().map(|r| r.case.clone()).collect::<Vec<_>>(),
        "runs": inputs.iter().map(|r| r.extra.clone()).collect::<Vec<_>>(),
    });
    out
}
