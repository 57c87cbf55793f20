//! The checks a case file declares (`[[checks]]`, schema in [`crate::probes::spec`]), judged
//! from the recorded series like the observers' checks. The reference curve of an
//! `rms_to_curve` check is read from its CSV file when the case is loaded (a missing or
//! malformed file is refused with its key before anything runs), or is an expression of t.

use crate::metrics::oscillation;
use crate::metrics::series::{interp, rms_at};
use crate::probes::spec::{CheckKind, DeclaredCheck};
use crate::results::{Check, CheckSpec, Expect, Series, ToleranceKind};
use solver::error::CaseError;
use std::path::Path;

/// A reference curve: samples (t, value) in increasing t, or an expression of t.
pub enum Curve {
    /// Samples: times, increasing, and values.
    Samples(Vec<f64>, Vec<f64>),
    /// An expression of t.
    Expression(solver::case::field::Curve),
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
    let (t, v) = s.into_iter().unzip();
    Ok(Curve::Samples(t, v))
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
                let (ts, vs): (Vec<f64>, Vec<f64>) = finite.iter().copied().unzip();
                interp(&ts, &vs, at).unwrap_or(f64::NAN)
            }
        }
        CheckKind::Final => finite[finite.len() - 1].1,
        CheckKind::Max => extreme(true).1,
        CheckKind::Min => extreme(false).1,
        CheckKind::TimeOfMax => extreme(true).0,
        CheckKind::TimeOfMin => extreme(false).0,
        CheckKind::RmsToCurve => rms_to(curve.expect("validated"), &finite, c.relative),
        CheckKind::Period => oscillation::fit(&finite).map_or(f64::NAN, |f| f.period),
        CheckKind::DampingRate => oscillation::fit(&finite).map_or(f64::NAN, |f| f.damping_rate),
    }
}

/// The RMS distance of the series `s` to the curve ([`rms_at`]): at the curve's samples
/// within the series' range, or, for an expression, at the series' own samples; with
/// `relative`, over the curve's RMS at the same points.
fn rms_to(curve: &Curve, s: &[(f64, f64)], relative: bool) -> f64 {
    let (t, v): (Vec<f64>, Vec<f64>) = s.iter().copied().unzip();
    let (d, r, _) = match curve {
        Curve::Samples(ct, cv) => rms_at(&t, &v, ct, |k| cv[k]),
        Curve::Expression(e) => rms_at(&t, &v, &t, |k| e.at(t[k])),
    };
    if relative {
        d / r
    } else {
        d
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
    fn rms_distance_to_a_sampled_curve_at_its_samples() {
        let c = Curve::Samples(vec![0.0, 1.0, 2.0], vec![0.0, 2.0, 0.0]);
        // The series at the curve's samples within its range (t = 0 and 1): 0 and 2 against
        // 0 and 2; t = 2 lies beyond the series.
        let series = [(0.0, 0.0), (0.5, 1.5), (1.0, 2.0)];
        assert_eq!(rms_to(&c, &series, false), 0.0);
        let off = [(0.0, 0.5), (1.0, 2.5)];
        assert!((rms_to(&c, &off, false) - 0.5).abs() < 1e-15);
        assert!((rms_to(&c, &off, true) - 0.5 / 2f64.sqrt()).abs() < 1e-15);
    }
}
