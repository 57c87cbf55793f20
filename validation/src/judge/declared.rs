//! The checks a case file declares (`[[checks]]`, schema in [`crate::probes::spec`]), judged
//! from the recorded series like the observers' checks. The reference curve of an
//! `rms_to_curve` check is read from its CSV file when the case is loaded (a missing or
//! malformed file is refused with its key before anything runs), or is an expression of t.

use crate::metrics::series::{damping_rate, interpolate, period};
use crate::probes::spec::{CheckKind, DeclaredCheck};
use crate::results::{Check, CheckSpec, Expect, Series, ToleranceKind};
use solver::error::CaseError;
use std::path::Path;

/// A reference curve: samples (t, value) in increasing t, or an expression of t.
pub enum Curve {
    /// Samples (t, value), t increasing.
    Samples(Vec<(f64, f64)>),
    /// An expression of t.
    Expression(solver::case::field::Curve),
}

impl Curve {
    /// The time range it covers, s.
    pub fn range(&self) -> (f64, f64) {
        match self {
            Curve::Samples(s) => (s[0].0, s[s.len() - 1].0),
            Curve::Expression(_) => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// Its value at t.
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Curve::Samples(s) => interpolate(s.iter().copied(), t),
            Curve::Expression(e) => e.at(t),
        }
    }
}

/// Reads the CSV curve of `checks[i]`: a header row, then rows of numbers; the named
/// columns, or the first two; at least two rows, times increasing.
pub fn read_curve(
    file: &str,
    i: usize,
    dir: Option<&Path>,
    name: &str,
    columns: Option<&[String; 2]>,
) -> Result<Curve, CaseError> {
    let key = format!("checks[{i}].file");
    let bad = |problem: String| CaseError::invalid(file, key.clone(), problem);
    let Some(dir) = dir else {
        return Err(bad(
            "a case built into the harness cannot read a reference file; give a curve".into(),
        ));
    };
    let path = dir.join(name);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| bad(format!("cannot read {}: {e}", path.display())))?;
    let mut rd = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header: Vec<String> = rd
        .headers()
        .map_err(|e| bad(format!("{}: {e}", path.display())))?
        .iter()
        .map(str::to_string)
        .collect();
    let index = |c: &str| {
        header.iter().position(|h| h == c).ok_or_else(|| {
            bad(format!(
                "{} has no column {c:?}; it has {header:?}",
                path.display()
            ))
        })
    };
    let (kt, kv) = match columns {
        Some([a, b]) => (index(a)?, index(b)?),
        None if header.len() >= 2 => (0, 1),
        None => {
            return Err(bad(format!(
                "{} has fewer than two columns",
                path.display()
            )))
        }
    };
    let mut s = Vec::new();
    for (row, rec) in rd.records().enumerate() {
        let rec = rec.map_err(|e| bad(format!("{}: {e}", path.display())))?;
        let num = |k: usize| -> Result<f64, CaseError> {
            let v = rec.get(k).unwrap_or("");
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    bad(format!(
                        "{} row {}: {v:?} is not a finite number",
                        path.display(),
                        row + 2
                    ))
                })
        };
        s.push((num(kt)?, num(kv)?));
    }
    if s.len() < 2 {
        return Err(bad(format!("{} holds fewer than two rows", path.display())));
    }
    if s.windows(2).any(|w| w[1].0 <= w[0].0) {
        return Err(bad(format!("{}: the times must increase", path.display())));
    }
    Ok(Curve::Samples(s))
}

/// The declared checks of a case, with their reference curves read.
pub struct DeclaredChecks {
    checks: Vec<(DeclaredCheck, Option<Curve>)>,
}

impl DeclaredChecks {
    /// The checks (from the file `file`; CSV paths are relative to `dir`, and a case embedded
    /// in the binary, `dir` = None, cannot name one).
    pub fn new(
        checks: &[DeclaredCheck],
        file: &str,
        dir: Option<&Path>,
    ) -> Result<DeclaredChecks, CaseError> {
        let mut out = Vec::new();
        for (i, c) in checks.iter().enumerate() {
            let curve = match (&c.file, &c.curve) {
                (Some(f), _) => Some(read_curve(file, i, dir, f, c.columns.as_ref())?),
                (None, Some(e)) => Some(Curve::Expression(solver::case::field::Curve::parse(
                    file,
                    &format!("checks[{i}].curve"),
                    e,
                )?)),
                (None, None) => None,
            };
            out.push((c.clone(), curve));
        }
        Ok(DeclaredChecks { checks: out })
    }

    /// Every check, judged from `series`.
    pub fn judge_all(&self, series: &Series) -> Vec<Check> {
        self.checks
            .iter()
            .map(|(c, curve)| judge(c, curve.as_ref(), series))
            .collect()
    }
}

fn judge(c: &DeclaredCheck, curve: Option<&Curve>, series: &Series) -> Check {
    let t = series.column("t").unwrap_or_default();
    let x = series.column(&c.probe).unwrap_or_default();
    let value = measure(c, curve, &t, &x);
    let expect = match c.kind {
        CheckKind::RmsToCurve => Expect::of_kind(ToleranceKind::AtMost, 0.0, c.tolerance),
        _ => Expect::of_kind(
            c.tolerance_kind.expect("validated"),
            c.reference.expect("validated"),
            c.tolerance,
        ),
    };
    let kind = kind_name(c.kind);
    let id = c.id.clone().unwrap_or_else(|| match c.at {
        Some(at) => format!("{}:{kind}@t={at}", c.probe),
        None => format!("{}:{kind}", c.probe),
    });
    let metric = match c.kind {
        CheckKind::RmsToCurve if c.relative => {
            format!(
                "RMS distance of {} to its reference curve, relative",
                c.probe
            )
        }
        CheckKind::RmsToCurve => format!("RMS distance of {} to its reference curve", c.probe),
        _ => format!("{} of {}", kind.replace('_', " "), c.probe),
    };
    CheckSpec {
        id,
        metric,
        at: c.at,
        value,
        expect,
        unit: c.unit.clone(),
        source: c.source.clone(),
        basis: c.basis.clone(),
    }
    .into()
}

/// The value a check judges, from the series (t, x); NaN where it cannot be formed.
fn measure(c: &DeclaredCheck, curve: Option<&Curve>, t: &[f64], x: &[f64]) -> f64 {
    let finite: Vec<(f64, f64)> = t
        .iter()
        .zip(x)
        .filter(|(_, v)| v.is_finite())
        .filter(|(t, _)| c.window.is_none_or(|[t0, t1]| **t >= t0 && **t <= t1))
        .map(|(&a, &b)| (a, b))
        .collect();
    if finite.is_empty() {
        return f64::NAN;
    }
    let extreme = |max: bool| {
        finite
            .iter()
            .copied()
            .reduce(|a, b| {
                if (b.1 > a.1) == max && b.1 != a.1 {
                    b
                } else {
                    a
                }
            })
            .expect("non-empty")
    };
    match c.kind {
        CheckKind::ValueAt => {
            let at = c.at.expect("validated");
            let (t0, t1) = (finite[0].0, finite[finite.len() - 1].0);
            if at < t0 || at > t1 {
                f64::NAN
            } else {
                interpolate(finite.iter().copied(), at)
            }
        }
        CheckKind::Final => finite[finite.len() - 1].1,
        CheckKind::Max => extreme(true).1,
        CheckKind::Min => extreme(false).1,
        CheckKind::TimeOfMax => extreme(true).0,
        CheckKind::TimeOfMin => extreme(false).0,
        CheckKind::RmsToCurve => rms_to(curve.expect("validated"), &finite, c.relative),
        CheckKind::Period => period(&finite),
        CheckKind::DampingRate => damping_rate(&finite),
    }
}

fn rms_to(curve: &Curve, s: &[(f64, f64)], relative: bool) -> f64 {
    let (t0, t1) = curve.range();
    let (mut d2, mut r2, mut n) = (0.0, 0.0, 0usize);
    for &(t, v) in s.iter().filter(|(t, _)| *t >= t0 && *t <= t1) {
        let r = curve.at(t);
        d2 += (v - r) * (v - r);
        r2 += r * r;
        n += 1;
    }
    if n == 0 {
        return f64::NAN;
    }
    let rms = (d2 / n as f64).sqrt();
    if relative {
        rms / (r2 / n as f64).sqrt()
    } else {
        rms
    }
}

/// The kind's name as the case file writes it.
fn kind_name(k: CheckKind) -> String {
    serde_json::to_value(k)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_distance_to_a_sampled_curve() {
        let c = Curve::Samples(vec![(0.0, 0.0), (1.0, 2.0), (2.0, 0.0)]);
        let series = [(0.0, 0.0), (0.5, 1.5), (1.0, 2.0)];
        // differences 0, 0.5, 0: RMS = (0.25/3)^½
        assert!((rms_to(&c, &series, false) - (0.25f64 / 3.0).sqrt()).abs() < 1e-15);
    }
}
