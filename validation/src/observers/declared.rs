//! The probes and checks a case file declares (`[[probes]]`, `[[checks]]`): sampled at every
//! output time beside the observer's own probes ([`crate::probes::declared`]) and judged like
//! its checks ([`crate::judge::declared`]).

use super::Observer;
use crate::judge::declared::DeclaredChecks;
use crate::probes::declared::DeclaredProbes;
use crate::probes::spec::{DeclaredCheck, Probe};
use crate::results::{Check, Series};
use solver::case::Case;
use solver::error::CaseError;
use solver::scheme::Simulation;
use std::path::Path;

/// The declared probes and checks of a case, with the reference curves read.
pub struct Declared {
    probes: DeclaredProbes,
    checks: DeclaredChecks,
}

impl Declared {
    /// The probes and checks `case` declares (from the file `file`, validated against the
    /// case; CSV paths are relative to `dir`, and a case embedded in the binary, `dir` = None,
    /// cannot name one).
    pub fn new(
        case: &Case,
        probes: &[Probe],
        checks: &[DeclaredCheck],
        file: &str,
        dir: Option<&Path>,
    ) -> Result<Declared, CaseError> {
        Ok(Declared {
            probes: DeclaredProbes::new(case, probes),
            checks: DeclaredChecks::new(checks, file, dir)?,
        })
    }

    /// Whether the case declares nothing.
    pub fn is_empty(&self) -> bool {
        self.probes.is_empty()
    }
}

impl Observer for Declared {
    fn columns(&self) -> Vec<String> {
        self.probes.columns()
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        self.probes.sample(sim)
    }

    fn checks(&self, series: &Series) -> Vec<Check> {
        self.checks.judge_all(series)
    }
}

/// An observer followed by the declared probes and checks of the case.
pub struct WithDeclared {
    inner: Box<dyn Observer>,
    declared: Declared,
}

impl WithDeclared {
    /// `inner`, then `declared` (`inner` alone when nothing is declared).
    pub fn boxed(inner: Box<dyn Observer>, declared: Declared) -> Box<dyn Observer> {
        // Checks need declared probes (the case validation sees to it).
        if declared.is_empty() {
            return inner;
        }
        Box::new(WithDeclared { inner, declared })
    }
}

impl Observer for WithDeclared {
    fn columns(&self) -> Vec<String> {
        let mut c = self.inner.columns();
        c.extend(self.declared.columns());
        c
    }
    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let mut v = self.inner.sample(sim);
        v.extend(self.declared.sample(sim));
        v
    }
    fn snapshot_times(&self) -> Vec<f64> {
        self.inner.snapshot_times()
    }
    fn at_time(&mut self, target: f64, sim: &Simulation) {
        self.inner.at_time(target, sim)
    }
    fn checks(&self, series: &Series) -> Vec<Check> {
        let mut c = self.inner.checks(series);
        c.extend(self.declared.checks(series));
        c
    }
    fn checks_before_divergence(&self, series: &Series) -> Vec<Check> {
        self.inner.checks_before_divergence(series)
    }
    fn extra(&self, series: &Series) -> serde_json::Value {
        self.inner.extra(series)
    }
    fn save_state(&self) -> serde_json::Value {
        self.inner.save_state()
    }
    fn load_state(&mut self, state: &serde_json::Value) {
        self.inner.load_state(state)
    }
    fn finished(&self) -> bool {
        self.inner.finished()
    }
}
