//! The probes and checks a case file declares (`[[probes]]`, `[[checks]]`; schema in
//! [`crate::probes::spec`]): sampled at every output time beside the case's own probes and
//! judged like the registered cases' checks. Reference curves from CSV files are read when
//! the case is loaded, so a missing or malformed file is refused with its key before
//! anything runs.

use super::file::Loaded;
use super::{Observer, Series};
use crate::probes::spec::{Axis, CheckKind, DeclaredCheck, End, Probe, ProbeKind, Quantity};
use crate::results::{Check, CheckSpec, Expect, ToleranceKind};
use solver::error::CaseError;
use solver::particles::V2;
use solver::scheme::Simulation;
use std::path::Path;

/// A reference curve: samples (t, value) in increasing t, or an expression of t.
enum Curve {
    Samples(Vec<(f64, f64)>),
    Expression(solver::case::field::Curve),
}

impl Curve {
    /// The time range it covers, s.
    fn range(&self) -> (f64, f64) {
        match self {
            Curve::Samples(s) => (s[0].0, s[s.len() - 1].0),
            Curve::Expression(_) => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    fn at(&self, t: f64) -> f64 {
        match self {
            Curve::Samples(s) => interpolate(s.iter().copied(), t),
            Curve::Expression(e) => e.at(t),
        }
    }
}

/// The declared probes and checks of a case, with the reference curves read.
pub struct Declared {
    probes: Vec<Probe>,
    checks: Vec<(DeclaredCheck, Option<Curve>)>,
    /// Per probe: the block indices its label selects (empty when it has none).
    label_blocks: Vec<Vec<u16>>,
    /// Per probe: the phase index it selects.
    phase: Vec<Option<u8>>,
}

impl Declared {
    /// The declared probes and checks of a loaded case (from the file `file`; CSV paths are
    /// relative to `dir`, and a case embedded in the binary, `dir` = None, cannot name one).
    pub fn new(loaded: &Loaded, file: &str, dir: Option<&Path>) -> Result<Declared, CaseError> {
        let (case, probes) = (&loaded.case, &loaded.sections.probes);
        let mut checks = Vec::new();
        for (i, c) in loaded.sections.checks.iter().enumerate() {
            let curve = match (&c.file, &c.curve) {
                (Some(f), _) => Some(read_curve(file, i, dir, f, c.columns.as_ref())?),
                (None, Some(e)) => Some(Curve::Expression(solver::case::field::Curve::parse(
                    file,
                    &format!("checks[{i}].curve"),
                    e,
                )?)),
                (None, None) => None,
            };
            checks.push((c.clone(), curve));
        }
        let label_blocks = probes
            .iter()
            .map(|p| match &p.label {
                Some(l) => (0..case.blocks.len() as u16)
                    .filter(|&b| case.blocks[b as usize].label.as_deref() == Some(l))
                    .collect(),
                None => Vec::new(),
            })
            .collect();
        let phase = probes
            .iter()
            .map(|p| {
                p.phase
                    .as_ref()
                    .and_then(|ph| case.phase_index(ph))
                    .map(|k| k as u8)
            })
            .collect();
        Ok(Declared {
            probes: probes.clone(),
            checks,
            label_blocks,
            phase,
        })
    }

    /// Whether the case declares nothing.
    pub fn is_empty(&self) -> bool {
        self.probes.is_empty()
    }

    /// Whether fluid particle i belongs to probe k's particles.
    fn selects(&self, k: usize, sim: &Simulation, i: usize) -> bool {
        let f = &sim.fluid;
        if let Some(ph) = self.phase[k] {
            return f.phase[i] == ph;
        }
        if self.probes[k].label.is_some() {
            return self.label_blocks[k].contains(&f.block[i]);
        }
        true
    }

    fn sample_probe(&self, k: usize, sim: &Simulation, out: &mut Vec<f64>) {
        let p = &self.probes[k];
        let f = &sim.fluid;
        let sel: Vec<usize> = (0..f.len()).filter(|&i| self.selects(k, sim, i)).collect();
        let vol = |i: usize| f.mass[i] / f.rho[i];
        let weighted = |x: &dyn Fn(usize) -> V2| {
            let (mut s, mut v) = (V2::zeros(), 0.0);
            for &i in &sel {
                s += vol(i) * x(i);
                v += vol(i);
            }
            s / v
        };
        match p.kind {
            ProbeKind::Centroid => {
                let c = weighted(&|i| f.pos[i]);
                out.extend([c.x, c.y]);
            }
            ProbeKind::MeanVelocity => {
                let c = weighted(&|i| f.vel[i]);
                out.extend([c.x, c.y]);
            }
            ProbeKind::Area => out.push(sel.iter().map(|&i| vol(i)).sum()),
            ProbeKind::Circularity => {
                let mut member = vec![false; f.len()];
                for &i in &sel {
                    member[i] = true;
                }
                let vols: Vec<f64> = (0..f.len()).map(vol).collect();
                out.push(crate::metrics::contour::outline(&f.pos, &vols, &member).circularity);
            }
            ProbeKind::Field => out.push(field(
                sim,
                p.quantity.expect("validated"),
                V2::from(p.point.expect("validated")),
            )),
            ProbeKind::MaxSpeed => out.push(
                sel.iter()
                    .map(|&i| f.vel[i].norm())
                    .fold(f64::NAN, f64::max),
            ),
            ProbeKind::KineticEnergy => out.push(
                sel.iter()
                    .map(|&i| 0.5 * f.mass[i] * f.vel[i].norm_squared())
                    .sum(),
            ),
            ProbeKind::Deformation => {
                let c = weighted(&|i| f.pos[i]);
                let (mut ixx, mut iyy) = (0.0, 0.0);
                for &i in &sel {
                    let d = f.pos[i] - c;
                    ixx += vol(i) * d.x * d.x;
                    iyy += vol(i) * d.y * d.y;
                }
                out.push((ixx - iyy) / (ixx + iyy));
            }
            ProbeKind::Front => {
                let a = match p.axis.expect("validated") {
                    Axis::X => 0,
                    Axis::Y => 1,
                };
                let xs = sel.iter().map(|&i| f.pos[i][a]);
                out.push(match p.end.unwrap_or_default() {
                    End::Max => xs.fold(f64::NAN, f64::max),
                    End::Min => xs.fold(f64::NAN, f64::min),
                });
            }
        }
    }

    fn judge(&self, c: &DeclaredCheck, curve: Option<&Curve>, series: &Series) -> Check {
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
}

impl Observer for Declared {
    fn columns(&self) -> Vec<String> {
        self.probes.iter().flat_map(Probe::columns).collect()
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let mut out = Vec::new();
        for k in 0..self.probes.len() {
            self.sample_probe(k, sim, &mut out);
        }
        out
    }

    fn checks(&self, series: &Series) -> Vec<Check> {
        self.checks
            .iter()
            .map(|(c, curve)| self.judge(c, curve.as_ref(), series))
            .collect()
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

/// A quantity at `x`: Σ_j V_j f_j W_j / Σ_j V_j W_j over the fluid, with the case's kernel
/// at each particle's h and the minimum image on periodic axes; NaN where no particle
/// reaches.
fn field(sim: &Simulation, q: Quantity, x: V2) -> f64 {
    let f = &sim.fluid;
    let per = sim.settings.periodic;
    let value = |i: usize| match q {
        Quantity::U => f.vel[i].x,
        Quantity::V => f.vel[i].y,
        Quantity::Speed => f.vel[i].norm(),
        Quantity::P => f.p[i],
        Quantity::Rho => f.rho[i],
    };
    solver::with_kernel!(sim.kernel(), K => {
        use solver::kernel::Kernel;
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..f.len() {
            let r = per.image(x - f.pos[i]).norm();
            if r > 2.0 * f.h[i] {
                continue;
            }
            let w = f.mass[i] / f.rho[i] * K::w(r, f.h[i]);
            num += w * value(i);
            den += w;
        }
        if den > 0.0 { num / den } else { f64::NAN }
    })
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

/// Linear interpolation of samples (t increasing) at `at`, held constant beyond the ends.
fn interpolate(s: impl Iterator<Item = (f64, f64)>, at: f64) -> f64 {
    let mut prev: Option<(f64, f64)> = None;
    for (t, v) in s {
        if t >= at {
            return match prev {
                Some((t0, v0)) if t > t0 => v0 + (v - v0) * (at - t0) / (t - t0),
                _ => v,
            };
        }
        prev = Some((t, v));
    }
    prev.map_or(f64::NAN, |p| p.1)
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

fn mean(s: &[(f64, f64)]) -> f64 {
    s.iter().map(|p| p.1).sum::<f64>() / s.len() as f64
}

/// Mean period from the upward crossings of the mean (linear between samples).
pub(crate) fn period(s: &[(f64, f64)]) -> f64 {
    let m = mean(s);
    let crossings: Vec<f64> = s
        .windows(2)
        .filter(|w| w[0].1 - m < 0.0 && w[1].1 - m >= 0.0)
        .map(|w| {
            let (a, b) = (w[0].1 - m, w[1].1 - m);
            w[0].0 + (w[1].0 - w[0].0) * (-a) / (b - a)
        })
        .collect();
    if crossings.len() < 2 {
        return f64::NAN;
    }
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

/// −slope of the least-squares line through (t, ln |x − mean|) at the largest |x − mean| of
/// each complete half-cycle (between two consecutive crossings of the mean), at least two.
pub(crate) fn damping_rate(s: &[(f64, f64)]) -> f64 {
    let m = mean(s);
    let crossings: Vec<usize> = (1..s.len())
        .filter(|&k| (s[k - 1].1 - m < 0.0) != (s[k].1 - m < 0.0))
        .collect();
    let pts: Vec<(f64, f64)> = crossings
        .windows(2)
        .filter_map(|w| {
            let peak = s[w[0]..w[1]]
                .iter()
                .max_by(|a, b| (a.1 - m).abs().total_cmp(&(b.1 - m).abs()))?;
            let a = (peak.1 - m).abs();
            (a > 0.0).then(|| (peak.0, a.ln()))
        })
        .collect();
    if pts.len() < 2 {
        return f64::NAN;
    }
    let n = pts.len() as f64;
    let (st, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mt, my) = (st / n, sy / n);
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for &(t, y) in &pts {
        sxy += (t - mt) * (y - my);
        sxx += (t - mt) * (t - mt);
    }
    -(sxy / sxx)
}

/// The kind's name as the case file writes it.
fn kind_name(k: CheckKind) -> String {
    serde_json::to_value(k)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// Reads the CSV curve of `checks[i]`: a header row, then rows of numbers; the named
/// columns, or the first two; at least two rows, times increasing.
fn read_curve(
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

#[cfg(test)]
mod tests {
    use super::*;

    fn wave(lambda: f64, period: f64) -> Vec<(f64, f64)> {
        (0..2000)
            .map(|k| {
                let t = k as f64 * 0.005;
                (
                    t,
                    1.0 + 0.3
                        * (-lambda * t).exp()
                        * (2.0 * std::f64::consts::PI * t / period).cos(),
                )
            })
            .collect()
    }

    #[test]
    fn period_and_damping_of_a_damped_cosine() {
        let s = wave(0.2, 0.7);
        assert!((period(&s) - 0.7).abs() < 2e-3, "{}", period(&s));
        // The mean of a decaying wave is not its centre: the fit is close, not exact.
        assert!(
            (damping_rate(&s) - 0.2).abs() < 0.02,
            "{}",
            damping_rate(&s)
        );
        let flat: Vec<(f64, f64)> = (0..10).map(|k| (k as f64, 1.0)).collect();
        assert!(period(&flat).is_nan());
    }

    #[test]
    fn interpolation_between_and_beyond_samples() {
        let s = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0)];
        assert_eq!(interpolate(s.iter().copied(), 0.5), 1.0);
        assert_eq!(interpolate(s.iter().copied(), 1.5), 1.0);
        assert_eq!(interpolate(s.iter().copied(), 3.0), 0.0);
        let c = Curve::Samples(s.to_vec());
        let series = [(0.0, 0.0), (0.5, 1.5), (1.0, 2.0)];
        // differences 0, 0.5, 0: RMS = (0.25/3)^½
        assert!((rms_to(&c, &series, false) - (0.25f64 / 3.0).sqrt()).abs() < 1e-15);
    }
}
