//! The sweeps over the density ratio (the trends of claims A1, A3, A4, A5 in case A and B2, B5,
//! B6 in case B) and case B against case A (B4), from the runs' measures: the values the
//! claims file asks of a sweep are read from the value's name,
//! * `trend:NAME:grows` / `trend:NAME:falls`: Spearman's rank correlation of the runs' NAME
//!   with ρ_g/ρ_f (negated for `falls`);
//! * `ratio:NAME:A:B`: NAME at the ratio A over NAME at the ratio B;
//! * `spread:NAME`: (largest − smallest)/mean of NAME over the runs.

use crate::judge::claims::checks::{asked, checks as claim_checks, Measured};
use crate::judge::claims::data::Of;
use crate::metrics::statistics::spearman;
use crate::results::{CaseResult, Check, Status};

/// A run's measure `name` (from its `extra.measures`), NaN without one.
fn measure(r: &CaseResult, name: &str) -> f64 {
    r.extra["measures"][name].as_f64().unwrap_or(f64::NAN)
}

/// The value the sweep name `name` gives over `inputs` at `ratios`.
fn sweep_value(name: &str, inputs: &[CaseResult], ratios: &[f64]) -> f64 {
    let parts: Vec<&str> = name.split(':').collect();
    let of = |q: &str| inputs.iter().map(|r| measure(r, q)).collect::<Vec<f64>>();
    let at = |q: &str, r: &str| {
        let r: f64 = r.parse().unwrap_or(f64::NAN);
        ratios
            .iter()
            .position(|x| (x - r).abs() < 1e-9)
            .map_or(f64::NAN, |k| measure(&inputs[k], q))
    };
    match parts.as_slice() {
        ["trend", q, "grows"] => spearman(ratios, &of(q)),
        ["trend", q, "falls"] => -spearman(ratios, &of(q)),
        ["ratio", q, a, b] => at(q, a) / at(q, b),
        ["spread", q] => {
            let v = of(q);
            let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
            let (hi, lo) = (
                v.iter().copied().fold(f64::MIN, f64::max),
                v.iter().copied().fold(f64::MAX, f64::min),
            );
            (hi - lo) / mean
        }
        _ => f64::NAN,
    }
}

/// The case-A sweep over the density ratios.
pub fn sweep_a(name: &str, inputs: &[CaseResult]) -> CaseResult {
    sweep(name, inputs, "rising-bubble")
}

/// The case-B sweep.
pub fn sweep_b(name: &str, inputs: &[CaseResult]) -> CaseResult {
    sweep(name, inputs, "bubble-pair")
}

/// A sweep result over `inputs` (one run per ratio) of the case file `file`: an error if a run
/// did not reach its end, else the checks the claims file asks of the sweep, with the runs'
/// ratios and measures for the report.
fn sweep(name: &str, inputs: &[CaseResult], file: &str) -> CaseResult {
    let mut out = crate::judge::convergence::combined(name, inputs);
    if let Some(bad) = unfinished(inputs) {
        out.status = Status::Error;
        out.error = Some(format!("input {bad} did not run to its end: no sweep"));
        return out;
    }
    let ratios: Vec<f64> = inputs
        .iter()
        .map(|r| r.extra["ratio"].as_f64().unwrap_or(f64::NAN))
        .collect();
    let mut m = Measured::default();
    for v in asked(file, Of::Sweep) {
        m.set(&v, sweep_value(&v, inputs, &ratios));
    }
    finish(&mut out, claim_checks(file, Of::Sweep, None, &m));
    out.extra = serde_json::json!({
        "ratios": ratios,
        "inputs": inputs.iter().map(|r| r.case.clone()).collect::<Vec<_>>(),
        "measures": m.to_json(),
        "runs": inputs.iter().map(|r| r.extra.clone()).collect::<Vec<_>>(),
    });
    out
}

/// Case B against case A at one ratio (`inputs`: case A's run, then case B's): the gas's
/// density reduction to the end point and the time to it, B over A.
pub fn b_against_a(name: &str, inputs: &[CaseResult]) -> CaseResult {
    let mut out = crate::judge::convergence::combined(name, inputs);
    if let Some(bad) = unfinished(inputs) {
        out.status = Status::Error;
        out.error = Some(format!("input {bad} did not run to its end"));
        return out;
    }
    let (a, b) = (&inputs[0], &inputs[1]);
    let over = |q: &str| measure(b, q) / measure(a, q);
    let mut m = Measured::default();
    m.set("drop_b_over_a", over("gas_density_drop_to_end_point"));
    m.set("end_time_b_over_a", over("t_end_point"));
    finish(
        &mut out,
        claim_checks("bubble-pair", Of::AgainstA, None, &m),
    );
    out.extra = serde_json::json!({ "measures": m.to_json() });
    out
}

/// The first input that did not run to its end.
fn unfinished(inputs: &[CaseResult]) -> Option<&str> {
    inputs
        .iter()
        .find(|r| r.status == Status::Diverged || r.status == Status::Error)
        .map(|r| r.case.as_str())
}

/// The checks of a derived result, and its status from them.
fn finish(out: &mut CaseResult, checks: Vec<crate::judge::claims::checks::ClaimCheck>) {
    out.checks = checks.into_iter().map(|c| c.check).collect::<Vec<Check>>();
    out.status = crate::results::status_of(&out.checks);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(ratio: f64, peak: f64, t_peak: f64) -> CaseResult {
        let mut r = CaseResult::empty("r", "quick", Status::Pass);
        r.extra = serde_json::json!({ "ratio": ratio, "measures": { "peak_gas_vy": peak, "t_peak_gas": t_peak } });
        r
    }

    #[test]
    fn sweep_values_are_read_from_their_names() {
        let inputs = [
            run(0.11, 0.9, 35.0),
            run(0.33, 0.7, 80.0),
            run(0.55, 0.5, 125.0),
        ];
        let ratios = [0.11, 0.33, 0.55];
        let v = |n: &str| sweep_value(n, &inputs, &ratios);
        assert!((v("trend:peak_gas_vy:falls") - 1.0).abs() < 1e-12);
        assert!((v("trend:t_peak_gas:grows") - 1.0).abs() < 1e-12);
        assert!((v("ratio:t_peak_gas:0.55:0.11") - 125.0 / 35.0).abs() < 1e-12);
        assert!((v("spread:peak_gas_vy") - 0.4 / 0.7).abs() < 1e-12);
        assert!(v("ratio:t_peak_gas:0.44:0.11").is_nan());
        assert!(v("nonsense").is_nan());
    }
}
