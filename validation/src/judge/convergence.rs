//! Convergence studies: a metric's values over resolutions, the observed order of
//! convergence of its error, and Roache's grid convergence index (GCI, safety factor 1.25).

use crate::metrics::{gci, observed_order};
use crate::results::{CaseResult, Check, CheckSpec, Expect, Status};
use std::collections::BTreeMap;

/// One metric over resolutions.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Study {
    /// Check id in the input results.
    pub check: String,
    /// Δx per resolution, m (coarse to fine).
    pub dx: Vec<f64>,
    /// Values.
    pub values: Vec<f64>,
    /// References.
    pub references: Vec<f64>,
    /// Relative errors |value − reference| / |reference|.
    pub errors: Vec<f64>,
    /// Observed order from the two finest.
    pub order: f64,
    /// GCI of the finest value.
    pub gci: f64,
}

/// Builds the derived result `name` from resolution results (coarse to fine): for each
/// check the inputs share with a non-zero reference, the observed order of its relative
/// error, checked against first order.
pub fn derive(name: &str, inputs: &[CaseResult]) -> CaseResult {
    let first = &inputs[0];
    let mut out = combined(name, inputs);
    if marked_broken(&mut out, inputs) {
        return out;
    }
    derive_studies(out, first, inputs)
}

/// Makes `out` an error result and returns true when some input diverged or failed to run
/// (no study can be made from it).
fn marked_broken(out: &mut CaseResult, inputs: &[CaseResult]) -> bool {
    if let Some(bad) = inputs
        .iter()
        .find(|r| r.status == Status::Diverged || r.status == Status::Error)
    {
        out.status = Status::Error;
        out.error = Some(
            format!(
                "input {} is {:?}: no convergence study",
                bad.case, bad.status
            )
            .to_lowercase(),
        );
        return true;
    }
    false
}

/// A result that stands for several runs: their particles (largest), steps and wall time
/// (summed), throughput (time-weighted), the first one's profile, kernel and commit, the
/// spacing they share (0 when they differ); no checks yet.
pub fn combined(name: &str, inputs: &[CaseResult]) -> CaseResult {
    let first = &inputs[0];
    CaseResult {
        case: name.to_string(),
        profile: first.profile.clone(),
        status: Status::Pass,
        particles: inputs.iter().map(|r| r.particles).max().unwrap_or(0),
        steps: inputs.iter().map(|r| r.steps).sum(),
        sim_time: first.sim_time,
        wall_seconds: inputs.iter().map(|r| r.wall_seconds).sum(),
        particle_steps_per_second: {
            let ps: f64 = inputs
                .iter()
                .map(|r| r.particle_steps_per_second * r.wall_seconds)
                .sum();
            ps / inputs.iter().map(|r| r.wall_seconds).sum::<f64>().max(1e-9)
        },
        force_passes_per_step: first.force_passes_per_step,
        neighbours_per_particle: first.neighbours_per_particle,
        neighbour_rebuilds: inputs.iter().map(|r| r.neighbour_rebuilds).sum(),
        stage_seconds: None,
        threads: first.threads,
        git_commit: first.git_commit.clone(),
        kernel: first.kernel.clone(),
        // The spacing its runs share (a sweep over a parameter), else 0 (runs at several).
        dx: if inputs.iter().all(|r| r.dx == first.dx) {
            first.dx
        } else {
            0.0
        },
        dt_governing: BTreeMap::new(),
        dt_range: [0.0, 0.0],
        checks: Vec::new(),
        divergence: None,
        error: None,
        extra: serde_json::Value::Null,
    }
}

fn derive_studies(mut out: CaseResult, first: &CaseResult, inputs: &[CaseResult]) -> CaseResult {
    let mut studies = Vec::new();
    for c in &first.checks {
        if c.reference == 0.0 {
            continue;
        }
        let mut dx = vec![];
        let mut values = vec![];
        let mut refs = vec![];
        for r in inputs {
            if let Some(k) = r.checks.iter().find(|k| k.id == c.id) {
                dx.push(r.dx);
                values.push(k.value);
                refs.push(k.reference);
            }
        }
        if dx.len() != inputs.len() {
            continue;
        }
        let errors: Vec<f64> = values
            .iter()
            .zip(&refs)
            .map(|(v, r)| ((v - r) / r).abs())
            .collect();
        let order = observed_order(&dx, &errors);
        let g = gci(&dx, &values, order.max(0.5));
        out.checks.push(Check::from(CheckSpec {
            id: format!("order:{}", c.id),
            metric: format!("observed order of convergence of the relative error of {} (GCI of the finest: {:.2} %)", c.id, 100.0 * g),
            at: None,
            value: order,
            expect: Expect::abs(1.0, 0.5),
            unit: "-".into(),
            source: format!("resolutions Δx = {:?} m", dx),
            basis: "assumed: first order expected of a quadratic fit to particles offset by up to Δx/2 from the interface".into(),
        }));
        studies.push(Study {
            check: c.id.clone(),
            dx,
            values,
            references: refs,
            errors,
            order,
            gci: g,
        });
    }
    out.status = crate::results::status_of(&out.checks);
    out.extra = serde_json::json!({ "studies": studies });
    out
}

/// The convergence study of a verification case from its levels (coarse to fine): for each
/// check every level has, its error (the value itself for a distance to a reference curve,
/// judged `at_most` 0; else |value − reference|/|reference|; a one-sided bound is skipped),
/// and the observed order of that error from the two finest levels, which must be at least
/// 0.5 for the error to count as falling with resolution.
pub fn derive_errors(name: &str, inputs: &[CaseResult]) -> CaseResult {
    let mut out = combined(name, inputs);
    if marked_broken(&mut out, inputs) {
        return out;
    }
    let mut studies = Vec::new();
    for c in &inputs[0].checks {
        let error_valued =
            c.reference == 0.0 && c.tolerance_kind == crate::results::ToleranceKind::AtMost;
        let two_sided = matches!(
            c.tolerance_kind,
            crate::results::ToleranceKind::Abs | crate::results::ToleranceKind::Rel
        );
        if !(error_valued || two_sided && c.reference != 0.0) {
            continue;
        }
        let found: Vec<(f64, f64, f64)> = inputs
            .iter()
            .filter_map(|r| {
                let k = r.checks.iter().find(|k| k.id == c.id)?;
                Some((r.dx, k.value, k.reference))
            })
            .collect();
        if found.len() != inputs.len() {
            continue;
        }
        let dx: Vec<f64> = found.iter().map(|f| f.0).collect();
        let values: Vec<f64> = found.iter().map(|f| f.1).collect();
        let refs: Vec<f64> = found.iter().map(|f| f.2).collect();
        let errors: Vec<f64> = found
            .iter()
            .map(|&(_, v, r)| if error_valued { v } else { ((v - r) / r).abs() })
            .collect();
        let order = observed_order(&dx, &errors);
        let shown: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
        out.checks.push(Check::from(CheckSpec {
            id: format!("order:{}", c.id),
            metric: format!(
                "observed order of the error of {} (errors {} at Δx = {:?} m)",
                c.id,
                shown.join(", "),
                dx
            ),
            at: None,
            value: order,
            expect: Expect::at_least(0.5, 0.0),
            unit: "-".into(),
            source: format!(
                "this study's {} levels; the reference of each: {}",
                inputs.len(),
                c.source
            ),
            basis: "the error must fall with resolution: below order 0.5 a halving of Δx gains less than 30 %".into(),
        }));
        studies.push(Study {
            check: c.id.clone(),
            dx,
            values,
            references: refs,
            errors,
            order,
            gci: f64::NAN,
        });
    }
    out.status = crate::results::status_of(&out.checks);
    out.extra = serde_json::json!({ "studies": studies });
    out
}
