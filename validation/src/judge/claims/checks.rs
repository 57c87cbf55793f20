//! The checks the claims file asks of a run: for each measure of the run's case file, the
//! value the run measured (by the observer's name for it) against the measure's expectation at
//! the run's density ratio.

use super::data::{claims, Of, Reference};
use crate::results::{Check, CheckSpec, Expect};
use std::collections::BTreeMap;

/// What a run measured, by name: the names the claims file's `value` gives.
#[derive(Debug, Clone, Default)]
pub struct Measured {
    values: BTreeMap<String, (f64, Option<f64>)>,
}

impl Measured {
    /// Records `value` under `name`.
    pub fn set(&mut self, name: &str, value: f64) {
        self.values.insert(name.to_string(), (value, None));
    }

    /// Records `value` under `name`, at the simulated time `at`, s.
    pub fn set_at(&mut self, name: &str, value: f64, at: f64) {
        self.values.insert(name.to_string(), (value, Some(at)));
    }

    /// The value of `name` (NaN where the run did not measure it).
    pub fn get(&self, name: &str) -> f64 {
        self.values.get(name).map_or(f64::NAN, |v| v.0)
    }

    /// Whether the run measures `name`.
    pub fn has(&self, name: &str) -> bool {
        self.values.contains_key(name)
    }

    /// The names and values, for a result's `extra`.
    pub fn to_json(&self) -> serde_json::Value {
        self.values
            .iter()
            .map(|(k, (v, _))| (k.clone(), serde_json::json!(v)))
            .collect::<serde_json::Map<_, _>>()
            .into()
    }
}

/// A claim's check, and whether it needs the body to be one body.
#[derive(Debug, Clone)]
pub struct ClaimCheck {
    /// The check.
    pub check: Check,
    /// Whether it needs the body to be one body with a sharp interface.
    pub needs_body: bool,
    /// The name of the value it reads.
    pub value: String,
}

/// The checks the claims file asks of a run of the case file `file` (its `name`) made by
/// `of`, at the density ratio `ratio` (none for a case without one), from what it measured.
/// A measure with no expectation at this ratio is not checked here.
pub fn checks(file: &str, of: Of, ratio: Option<f64>, m: &Measured) -> Vec<ClaimCheck> {
    claims()
        .measures_of(file, of)
        .filter_map(|(claim, spec)| {
            let name = spec.value.as_ref()?;
            let e = spec.expectation(ratio)?;
            let reference = match &e.reference {
                Reference::Number(x) => *x,
                Reference::Value(v) => m.get(v),
            };
            let at = m.values.get(name).and_then(|v| v.1);
            let check = Check::from(CheckSpec {
                id: spec.check.clone(),
                metric: spec.metric.clone(),
                at,
                value: m.get(name),
                expect: Expect::of_kind(e.kind, reference, e.tolerance),
                unit: spec.unit.clone(),
                source: format!("Zhang et al. 2022, {} (claim {})", claim.place, claim.code),
                basis: spec.basis.clone(),
            });
            Some(ClaimCheck {
                check,
                needs_body: spec.needs_body,
                value: name.clone(),
            })
        })
        .collect()
}

/// The names of the values the claims file asks of the runs of `file` made by `of`.
pub fn asked(file: &str, of: Of) -> Vec<String> {
    claims()
        .measures_of(file, of)
        .filter_map(|(_, spec)| spec.value.clone())
        .collect()
}
