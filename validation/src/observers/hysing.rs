//! The rising-bubble benchmark of Hysing et al. (2009, Int. J. Numer. Meth. Fluids 60:1259),
//! test case 1, against the three groups' finest levels (`reference-data/hysing-tc1/`):
//! circularity, centroid height y_c and rise velocity v_c over time, and the benchmark
//! quantities (minimum circularity and its time, maximum rise velocity and its time, y_c at
//! t = 3) as checks. Three resolutions make a convergence study (`hysing-tc1-convergence`).
//!
//! A weakly compressible run carries an acoustic ring on v_c: the closed box's fundamental
//! mode, period T_a = 2L/c0 (L the box's longer side, c0 the liquid's sound speed), which
//! the incompressible benchmark has not (the case file projects the initial pressure, which
//! takes most of the ring a start from the column gives). Beside the quantities read from
//! the raw series, the largest rise velocity and its time are also read from v_c averaged
//! over T_a ([`crate::metrics::window::period_mean`]), and the whole curves are compared with
//! the groups' mean (RMS over the run) against the groups' own spread.

use super::Observer;
use crate::judge::resolved::unresolved_unless_one_body;
use crate::metrics::plateau::span_within;
use crate::metrics::window::period_mean;
use crate::metrics::{interp, rms_against};
use crate::probes::body::{body, body_shape};
#[cfg(test)]
use crate::reference::hysing::group_curves;
use crate::reference::hysing::{curves, group_spread, reference};
use crate::results::{CaseResult, Check, CheckSpec, Expect, Series, Status};
use solver::case::Case;
use solver::scheme::Simulation;

/// The benchmark quantities: (check id, column of the summary file).
const QUANTITIES: [(&str, &str, &str); 5] = [
    ("c_min", "c_min", "-"),
    ("t_c_min", "t_c_min", "s"),
    ("v_max", "v_max1", "m/s"),
    ("t_v_max", "t_v_max1", "s"),
    ("yc_t3", "yc_interp_t3", "m"),
];

/// The acoustic period 2L/c0 of the case's box, s: L its longer side, c0 = (γ p_r/ρ0)^½ of
/// the phase `liquid` (else the first phase).
fn acoustic_period(case: &Case) -> f64 {
    let k = case.phase_index("liquid").unwrap_or(0);
    let ph = &case.phases[k];
    let c0 = (ph.eos.gamma * ph.eos.p_r / ph.rho0).sqrt();
    let (lo, hi) = (case.domain.min, case.domain.max);
    2.0 * (hi[0] - lo[0]).max(hi[1] - lo[1]) / c0
}

/// Observer: bubble circularity, centroid and rise velocity, with the groups' mean curves.
pub struct Hysing {
    gas: u8,
    reference: (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>),
    /// The box's acoustic period 2L/c0, s.
    period: f64,
}

impl Hysing {
    pub(crate) fn new(case: &Case) -> Self {
        Hysing {
            gas: case.phase_index("gas").unwrap_or(1) as u8,
            reference: curves(),
            period: acoustic_period(case),
        }
    }

    /// The largest period-mean rise velocity and its time, and the RMS of the period-mean v_c
    /// and of the circularity about the groups' mean curves.
    fn curve_checks(&self, t: &[f64], circ: &[f64], vc: &[f64]) -> Vec<Check> {
        let tp = self.period;
        let vm = period_mean(t, vc, tp);
        let k = (0..vm.len())
            .filter(|&k| vm[k].is_finite())
            .max_by(|&a, &b| vm[a].total_cmp(&vm[b]));
        let (v, tv) = k.map_or((f64::NAN, f64::NAN), |k| (vm[k], t[k]));
        let (rt, rc, _, rv) = &self.reference;
        let t_end = t.last().copied().unwrap_or(0.0).min(3.0);
        let (lo, hi) = (0.5 * tp, t_end - 0.5 * tp);
        // The reference times inside [lo, hi] where the series (and its window) is defined.
        let within = |series: &[f64], from: f64, r: &[f64]| -> (Vec<f64>, Vec<f64>) {
            rt.iter()
                .zip(r)
                .filter(|(x, _)| **x >= from && **x <= hi)
                .filter(|(x, _)| interp(t, series, **x).is_some_and(f64::is_finite))
                .map(|(x, y)| (*x, *y))
                .unzip()
        };
        let (rt_v, rv_in) = within(&vm, lo, rv);
        let (rms_v, _) = rms_against(t, &vm, &rt_v, &rv_in);
        let (rt_c, rc_in) = within(circ, lo.max(0.1), rc);
        let (rms_c, _) = rms_against(t, circ, &rt_c, &rc_in);
        let source =
            "Hysing et al. 2009 test case 1: mean of TP2D (level 7), FreeLIFE (3), MooNMD (4)";
        let spread =
            "half the range of the three groups' values: the spread between published codes";
        let curve_basis = "the largest RMS of one group's curve about the three groups' mean over the same times: the spread between published codes";
        let (r_v, s_v) = reference("v_max1");
        let (r_t, s_t) = reference("t_v_max1");
        let window = format!("v_c averaged over the box's acoustic period 2L/c0 = {tp:.3} s");
        let rms_metric = |what: &str| {
            format!("RMS of {what} about the groups' mean curve, {lo:.2} ≤ t ≤ {hi:.2} s")
        };
        vec![
            Check::from(CheckSpec {
                id: "v_max_period_mean".into(),
                metric: format!("maximum rise velocity, {window}"),
                at: None,
                value: v,
                expect: Expect::abs(r_v, s_v),
                unit: "m/s".into(),
                source: source.into(),
                basis: spread.into(),
            }),
            Check::from(CheckSpec {
                id: "t_v_max_period_mean".into(),
                metric: format!("time of the maximum rise velocity, {window}"),
                at: None,
                value: tv,
                expect: Expect::abs(r_t, s_t),
                unit: "s".into(),
                source: source.into(),
                basis: spread.into(),
            }),
            Check::from(CheckSpec {
                id: "vc_rms_to_benchmark".into(),
                metric: rms_metric(&window),
                at: None,
                value: rms_v,
                expect: Expect::at_most(0.0, group_spread("_vc", rt, rv, lo, hi)),
                unit: "m/s".into(),
                source: source.into(),
                basis: curve_basis.into(),
            }),
            Check::from(CheckSpec {
                id: "circularity_rms_to_benchmark".into(),
                metric: rms_metric("the circularity (after t = 0.1 s)"),
                at: None,
                value: rms_c,
                expect: Expect::at_most(0.0, group_spread("_circularity", rt, rc, lo.max(0.1), hi)),
                unit: "-".into(),
                source: source.into(),
                basis: curve_basis.into(),
            }),
        ]
    }
}

impl Observer for Hysing {
    fn columns(&self) -> Vec<String> {
        [
            "circularity",
            "yc",
            "vc",
            "integrity",
            "mixing",
            "reference_circularity",
            "reference_yc",
            "reference_vc",
        ]
        .map(String::from)
        .to_vec()
    }

    fn sample(&mut self, sim: &Simulation) -> Vec<f64> {
        let g = body(sim, self.gas);
        let shape = body_shape(sim, self.gas);
        let (t, rc, ry, rv) = &self.reference;
        let at = |r: &[f64]| interp(t, r, sim.time).unwrap_or(f64::NAN);
        vec![
            shape.outline.circularity,
            g.centre.y,
            g.vy,
            shape.integrity,
            shape.mixing,
            at(rc),
            at(ry),
            at(rv),
        ]
    }

    fn checks(&self, s: &Series) -> Vec<Check> {
        let col = |n: &str| s.column(n).unwrap_or_default();
        let (t, circ, yc, vc) = (col("t"), col("circularity"), col("yc"), col("vc"));
        let argext = |v: &[f64], min: bool| {
            let mut best = 0;
            for k in 0..v.len() {
                let better = if min { v[k] < v[best] } else { v[k] > v[best] };
                if v[k].is_finite() && (better || !v[best].is_finite()) {
                    best = k;
                }
            }
            best
        };
        let circ_late = after_start(&t, &circ);
        let kc = argext(&circ_late, true);
        let kv = argext(&vc, false);
        let values = [
            circ_late.get(kc).copied().unwrap_or(f64::NAN),
            t.get(kc).copied().unwrap_or(f64::NAN),
            vc.get(kv).copied().unwrap_or(f64::NAN),
            t.get(kv).copied().unwrap_or(f64::NAN),
            if t.last().copied().unwrap_or(0.0) >= 3.0 - 1e-9 {
                interp(&t, &yc, 3.0).unwrap_or(f64::NAN)
            } else {
                f64::NAN
            },
        ];
        let (rt, rc, _, rv) = &self.reference;
        let rc_late = after_start(rt, rc);
        let t_c_min = flatness(
            "time of the minimum circularity",
            "c_min",
            (&t, &circ_late, kc),
            (rt, &rc_late, argext(&rc_late, true)),
        );
        let t_v_max = flatness(
            "time of the maximum rise velocity",
            "v_max",
            (&t, &vc, kv),
            (rt, rv, argext(rv, false)),
        );
        let mut checks: Vec<Check> = QUANTITIES
            .iter()
            .zip(values)
            .map(|((id, column, unit), v)| {
                let (r, spread) = reference(column);
                Check::from(CheckSpec {
                    id: id.to_string(),
                    metric: match *id {
                        "c_min" => "minimum circularity (after t = 0.1 s)".into(),
                        "t_c_min" => t_c_min.clone(),
                        "v_max" => "maximum rise velocity (volume-weighted mean v_y of the bubble)".into(),
                        "t_v_max" => t_v_max.clone(),
                        _ => "bubble centroid height at t = 3".into(),
                    },
                    at: None,
                    value: v,
                    expect: Expect::abs(r, spread),
                    unit: unit.to_string(),
                    source: "Hysing et al. 2009 test case 1: mean of TP2D (level 7), FreeLIFE (3), MooNMD (4)".into(),
                    basis: "half the range of the three groups' values: the spread between published codes".into(),
                })
            })
            .collect();
        checks.extend(self.curve_checks(&t, &circ, &vc));
        unresolved_unless_one_body(&mut checks, s, "bubble", |_| true);
        checks
    }
}

/// The circularity with the samples before t = 0.1 s set to NaN: until then it is that of
/// the lattice-cut circle, not a flow value.
fn after_start(t: &[f64], c: &[f64]) -> Vec<f64> {
    t.iter()
        .zip(c)
        .map(|(t, c)| if *t < 0.1 { f64::NAN } else { *c })
        .collect()
}

/// The metric of a time check, `base` followed by how flat the extremum is: the span of
/// times over which the run's curve (`run`: times, values, index of the extremum) and the
/// benchmark's mean curve (`bench`) stay within the tolerance of the value check `check`
/// (`c_min` or `v_max`, its tolerance and unit those of [`QUANTITIES`] and [`reference`])
/// of their extremum ([`span_within`]).
fn flatness(
    base: &str,
    check: &str,
    run: (&[f64], &[f64], usize),
    bench: (&[f64], &[f64], usize),
) -> String {
    let (curve, extremum) = match check {
        "c_min" => ("circularity", "its minimum"),
        _ => ("rise velocity", "its maximum"),
    };
    let (_, column, unit) = QUANTITIES
        .iter()
        .find(|(id, _, _)| *id == check)
        .expect("a value check");
    let tol = reference(column).1;
    let unit = if *unit == "-" {
        String::new()
    } else {
        format!(" {unit}")
    };
    match (
        span_within(run.0, run.1, run.2, tol),
        span_within(bench.0, bench.1, bench.2, tol),
    ) {
        (Some((lo, hi)), Some((blo, bhi))) => format!(
            "{base}; the run's {curve} stays within {check}'s tolerance ({tol:.2e}{unit}) of {extremum} \
             from {lo:.2} to {hi:.2} s, the benchmark's mean curve from {blo:.2} to {bhi:.2} s"
        ),
        _ => base.into(),
    }
}

/// The convergence study over the three levels: per quantity, the values, the observed order
/// and Roache's GCI (from [`crate::judge::convergence::derive`]), and the finest value checked with a
/// tolerance that adds the measured discretisation error (GCI) to the groups' spread.
pub fn convergence(name: &str, inputs: &[CaseResult]) -> CaseResult {
    let mut out = crate::judge::convergence::derive(name, inputs);
    if out.status == Status::Error {
        return out;
    }
    let studies = out.extra["studies"].clone();
    let Some(fine) = inputs.last() else {
        return out;
    };
    for (id, column, unit) in QUANTITIES {
        let Some(c) = fine.checks.iter().find(|c| c.id == id) else {
            continue;
        };
        let gci = studies
            .as_array()
            .and_then(|a| a.iter().find(|s| s["check"] == id))
            .and_then(|s| s["gci"].as_f64())
            .unwrap_or(f64::NAN);
        let (r, spread) = reference(column);
        out.checks.push(Check::from(CheckSpec {
            id: format!("finest:{id}"),
            metric: format!("{} at the finest resolution (Δx = {} m), GCI {:.2} %", c.metric, fine.dx, 100.0 * gci),
            at: None,
            value: c.value,
            expect: Expect::abs(r, spread + gci * c.value.abs()),
            unit: unit.into(),
            source: "Hysing et al. 2009 test case 1: mean of the three groups' finest levels".into(),
            basis: "half the range of the three groups plus this solver's discretisation error (Roache's GCI of the finest run, from this convergence study)".into(),
        }));
    }
    out.status = crate::results::status_of(&out.checks);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_match_the_benchmark_paper() {
        // Hysing et al. 2009, Table IV (finest levels): c_min 0.9013, v_max 0.2417, y_c(3) 1.081.
        let (c, dc) = reference("c_min");
        assert!((c - 0.9012).abs() < 2e-4 && dc > 0.0 && dc < 1e-3);
        let (v, _) = reference("v_max1");
        assert!((v - 0.2418).abs() < 5e-4);
        let (y, _) = reference("yc_interp_t3");
        assert!((y - 1.081).abs() < 2e-3);
        let (t, c, yc, vc) = curves();
        assert_eq!(t.len(), 301);
        assert!((c[0] - 1.0).abs() < 1e-12 && (yc[0] - 0.5).abs() < 1e-12 && vc[0] == 0.0);
        assert_eq!(group_curves("_vc").len(), 3);
    }

    /// The benchmark's mean v_c stays within v_max's tolerance (2.2e-4 m/s) of its maximum
    /// from 0.89 to 0.96 s; a run whose curve is the benchmark's shifted by 0.05 s reads the
    /// same span shifted.
    #[test]
    fn a_time_check_names_how_flat_both_extremes_are() {
        let (t, _, _, v) = curves();
        let kv = (0..v.len()).max_by(|&a, &b| v[a].total_cmp(&v[b])).unwrap();
        let tol = reference("v_max1").1;
        let (lo, hi) = span_within(&t, &v, kv, tol).unwrap();
        assert!(
            (lo - 0.89).abs() < 1e-9 && (hi - 0.96).abs() < 1e-9,
            "{lo} {hi}"
        );
        let shifted: Vec<f64> = t.iter().map(|t| t + 0.05).collect();
        let text = flatness(
            "time of the maximum rise velocity",
            "v_max",
            (&shifted, &v, kv),
            (&t, &v, kv),
        );
        let expect = format!(
            "from {:.2} to {:.2} s, the benchmark's mean curve from {lo:.2} to {hi:.2} s",
            lo + 0.05,
            hi + 0.05
        );
        assert!(text.ends_with(&expect), "{text}");
        assert!(text.starts_with("time of the maximum rise velocity; the run's rise velocity"));
        assert!(text.contains(&format!("({tol:.2e} m/s)")), "{text}");
    }

    #[test]
    fn the_acoustic_period_is_that_of_the_box_and_the_liquid() {
        // c0 = (7 × 57142.857 Pa / 1000 kg/m³)^½ = 20 m/s across the 2 m height: 0.2 s.
        let text = r#"
version = 1
name = "box"
domain = { min = [0.0, 0.0], max = [1.0, 2.0] }
walls = { sides = ["left", "right", "bottom", "top"] }
[[phases]]
name = "liquid"
rho0 = 1000.0
mu = 10.0
eos = { p_r = 57142.857142857145, gamma = 7.0, p0 = 1000.0 }
[[blocks]]
phase = "liquid"
shape = { kind = "rectangle", min = [0.0, 0.0], max = [1.0, 2.0] }
[numerics]
dx = 0.05
kernel = "wendland_c2"
eta = 1.5
[time]
end = 1.0
output_interval = 0.1
step = { mode = "adaptive" }
"#;
        let case = Case::from_toml_str(text, "box.toml", &[]).unwrap();
        assert!((acoustic_period(&case) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn the_groups_spread_about_their_mean_is_small_and_positive() {
        let (t, c, _, v) = curves();
        let sv = group_spread("_vc", &t, &v, 0.1, 2.9);
        let sc = group_spread("_circularity", &t, &c, 0.1, 2.9);
        // FreeLIFE's curves are the farthest from the mean: 3.0e-4 m/s and 3.3e-4.
        assert!(sv > 1e-4 && sv < 1e-3, "{sv}");
        assert!(sc > 1e-4 && sc < 1e-3, "{sc}");
    }
}
