//! What a rising-bubble run's series gives, by the names the claims file reads
//! (`validation/claims.toml`): peaks after a 1-s moving average, density drops to the paper's
//! end point, correlations with the bubble's height, the bubble's area and shape.
//!
//! The end point is the paper's: "when the bubble goes from the height of z = 1 m to above
//! 7 m" (§4.1.2), the first sample with the gas's centroid one diameter below the lid (7 m in
//! case A's 8 m bed, 9 m in case B's 10 m one); the density drops are taken from the largest
//! mean density before it to the mean density there.

use super::{DIAMETER, SMOOTH, TOP_GAP};
use crate::judge::claims::checks::Measured;
use crate::metrics::statistics::{moving_average, pearson};
use crate::results::Series;

/// The largest (or smallest) value of the 1-s moving average of `v` and its time.
pub(super) fn peak_of(t: &[f64], v: &[f64], largest: bool) -> (f64, f64) {
    let s = moving_average(t, v, SMOOTH);
    let mut best = (f64::NAN, f64::NAN);
    for (k, &x) in s.iter().enumerate() {
        if !x.is_finite() {
            continue;
        }
        let better = best.0.is_nan() || if largest { x > best.0 } else { x < best.0 };
        if better {
            best = (x, t[k]);
        }
    }
    best
}

/// (largest − at `end`) / largest of `v` over its samples up to `end` (included); NaN
/// without one.
pub(super) fn drop_to(v: &[f64], end: Option<usize>) -> f64 {
    let Some(end) = end.filter(|&e| e < v.len()) else {
        return f64::NAN;
    };
    let top = v[..=end]
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::NAN, f64::max);
    if top > 0.0 {
        (top - v[end]) / top
    } else {
        f64::NAN
    }
}

/// The run's measures (`lid` the lid's height, `pair` for case B, `merged_at` when its
/// bubbles first touched).
pub(super) fn summarise(s: &Series, lid: f64, pair: bool, merged_at: Option<f64>) -> Measured {
    let col = |n: &str| s.column(n).unwrap_or_default();
    let t = col("t");
    let mut m = Measured::default();
    let t_end = t.last().copied().unwrap_or(0.0);
    m.set("t_end", t_end);
    let (gy, top) = (col("gas_y"), col("gas_top"));
    m.set("top_end", top.last().copied().unwrap_or(f64::NAN));
    let first = |pred: &dyn Fn(usize) -> bool| (0..t.len()).find(|&k| pred(k));
    let t_top = first(&|k| top[k] >= lid - TOP_GAP).map_or(f64::NAN, |k| t[k]);
    m.set("t_top", t_top);
    let end = first(&|k| gy[k] >= lid - DIAMETER);
    m.set("t_end_point", end.map_or(f64::NAN, |k| t[k]));
    velocities(&mut m, &t, s);
    densities(&mut m, &t, s, end);
    trends(&mut m, s);
    shape(&mut m, &t, s, end);
    if pair {
        pair_measures(&mut m, &t, s, end, merged_at);
    }
    m
}

/// The bubble's and the liquid's peak mean vertical velocities (A1, A2).
fn velocities(m: &mut Measured, t: &[f64], s: &Series) {
    let col = |n: &str| s.column(n).unwrap_or_default();
    let (pg, tg) = peak_of(t, &col("gas_vy"), true);
    let lv = col("liquid_vy");
    let (pl, tl) = peak_of(t, &lv, false);
    m.set_at("peak_gas_vy", pg, tg);
    m.set("t_peak_gas", tg);
    m.set_at("peak_liquid_speed", pl.abs(), tl);
    m.set("liquid_to_gas_peak", pl.abs() / pg);
    m.set("peak_time_lag", (tl - tg).abs() / tg);
    // "Always negative": the 1-s mean after the first second (the start, from rest, is zero).
    let smooth = moving_average(t, &lv, SMOOTH);
    let after: Vec<f64> = (0..t.len())
        .filter(|&k| t[k] >= SMOOTH && smooth[k].is_finite())
        .map(|k| smooth[k])
        .collect();
    let negative = after.iter().filter(|&&v| v < 0.0).count();
    m.set(
        "share_liquid_vy_negative",
        if after.is_empty() {
            f64::NAN
        } else {
            negative as f64 / after.len() as f64
        },
    );
}

/// The density drops to the end point and the liquid's density change (A3).
fn densities(m: &mut Measured, t: &[f64], s: &Series, end: Option<usize>) {
    let col = |n: &str| s.column(n).unwrap_or_default();
    let gr = col("gas_rho");
    let at = end.map_or(f64::NAN, |k| t[k]);
    m.set_at("gas_density_drop_to_end_point", drop_to(&gr, end), at);
    let lr = col("liquid_rho");
    let change = lr
        .iter()
        .map(|r| ((r - lr[0]) / lr[0]).abs())
        .fold(0.0, f64::max);
    m.set("liquid_density_change", change);
}

/// The trends with the bubble's height and the run means the sweeps read (A4, A5, A6, B6).
fn trends(m: &mut Measured, s: &Series) {
    let col = |n: &str| s.column(n).unwrap_or_default();
    let gy = col("gas_y");
    m.set("corr_gas_fs_height", pearson(&col("gas_fsv"), &gy));
    m.set("corr_gas_kappa_height", pearson(&col("gas_kappa19"), &gy));
    m.set("corr_gas_h_height", pearson(&col("gas_h"), &gy));
    m.set("corr_liquid_rho_height", pearson(&col("liquid_rho"), &gy));
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    m.set("mean_gas_h", mean(&col("gas_h")));
    m.set("mean_gas_power", mean(&col("gas_power")));
    m.set("mean_gas_fs", mean(&col("gas_fsv")));
    let lh = col("liquid_h");
    let lh_mean = mean(&lh);
    m.set("liquid_h_mean", lh_mean);
    let (hi, lo) = (
        lh.iter().copied().fold(f64::MIN, f64::max),
        lh.iter().copied().fold(f64::MAX, f64::min),
    );
    m.set("liquid_h_spread", (hi - lo) / lh_mean);
}

/// The bubble's area and shape: compressed at first, cap-like at its peak, larger near the
/// top, its tail folded (A7).
fn shape(m: &mut Measured, t: &[f64], s: &Series, end: Option<usize>) {
    let col = |n: &str| s.column(n).unwrap_or_default();
    let (area, circ, def) = (col("gas_area"), col("circularity"), col("deformation"));
    let t_peak = m.get("t_peak_gas");
    let k_peak = t.iter().position(|&x| x >= t_peak);
    let min_before = |v: &[f64], upto: Option<usize>| {
        let n = upto.map_or(v.len(), |k| (k + 1).min(v.len()));
        v[..n]
            .iter()
            .copied()
            .filter(|x| x.is_finite())
            .fold(f64::NAN, f64::min)
    };
    let a0 = area.first().copied().unwrap_or(f64::NAN);
    let a_min = min_before(&area, k_peak);
    m.set("gas_area_min_over_initial", a_min / a0);
    m.set(
        "gas_deformation_at_peak",
        k_peak.and_then(|k| def.get(k).copied()).unwrap_or(f64::NAN),
    );
    let a_end = end.and_then(|k| area.get(k).copied()).unwrap_or(f64::NAN);
    m.set("gas_area_end_over_min", a_end / min_before(&area, end));
    // After the first tenth of a second: the start's lattice square is not the bubble's shape.
    let from = t.iter().position(|&x| x >= 0.1).unwrap_or(t.len());
    let upto = end.map_or(circ.len(), |k| (k + 1).min(circ.len()));
    let c_min = circ[from.min(upto)..upto]
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::NAN, f64::min);
    m.set("gas_circularity_min", c_min);
}

/// Case B's bubbles: the merge, each bubble's density drop, peaks and smoothing length (B1,
/// B2, B6).
fn pair_measures(m: &mut Measured, t: &[f64], s: &Series, end: Option<usize>, merged: Option<f64>) {
    let col = |n: &str| s.column(n).unwrap_or_default();
    m.set("merged_at", merged.unwrap_or(f64::NAN));
    let mut drops = Vec::new();
    let mut peaks = Vec::new();
    let mut hs = Vec::new();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    for g in ["lb", "ub"] {
        let d = drop_to(&col(&format!("{g}_rho")), end);
        m.set(&format!("{g}_density_drop_to_end_point"), d);
        let (p, tp) = peak_of(t, &col(&format!("{g}_vy")), true);
        m.set_at(&format!("peak_{g}_vy"), p, tp);
        let h = col(&format!("{g}_h"));
        m.set(
            &format!("corr_{g}_h_height"),
            pearson(&h, &col(&format!("{g}_y"))),
        );
        drops.push(d);
        peaks.push(p);
        hs.push(mean(&h));
    }
    m.set("lb_ub_drop_difference", (drops[0] - drops[1]).abs());
    m.set("lb_over_ub_peak", peaks[0] / peaks[1]);
    m.set("peak_gap", peaks[0] - peaks[1]);
    m.set(
        "lb_ub_h_difference",
        (hs[0] - hs[1]).abs() / (0.5 * (hs[0] + hs[1])),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moving_average_and_peak() {
        let t: Vec<f64> = (0..101).map(|k| k as f64 * 0.1).collect();
        // A bump at t = 6 with alternating noise that a 1-s average removes.
        let v: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(k, &t)| (-(t - 6.0f64).powi(2)).exp() + if k % 2 == 0 { 0.5 } else { -0.5 })
            .collect();
        let (p, tp) = peak_of(&t, &v, true);
        assert!((tp - 6.0).abs() < 0.11, "peak at {tp}");
        assert!(p > 0.7 && p < 1.1, "peak {p}");
    }

    /// A bubble rising from y = 1 at 0.5 m/s (reached over its first 3 s) while its density
    /// falls linearly by 30 % over 14 s, the liquid moving down at a tenth of that, in an 8 m
    /// bed: its centroid passes 7 m at t = 12 s, where the drop is 0.3 · 12/14.
    fn rise() -> Series {
        let cols = [
            "t",
            "gas_vy",
            "gas_rho",
            "gas_fsv",
            "gas_kappa19",
            "gas_h",
            "gas_y",
            "gas_top",
            "gas_area",
            "circularity",
            "deformation",
            "liquid_vy",
            "liquid_rho",
            "liquid_h",
            "gas_power",
        ];
        let rows: Vec<Vec<f64>> = (0..=140)
            .map(|k| {
                let t = k as f64 * 0.1;
                let y = 1.0 + 0.5 * t;
                vec![
                    t,
                    0.5 * (t / 3.0).min(1.0),
                    0.2 * (1.0 - 0.3 * t / 14.0),
                    10.0 - y,
                    1.0 + y,
                    0.1 + 0.01 * y,
                    y,
                    y + 0.5,
                    1.0 - 0.01 * t + 0.002 * t * t,
                    0.9,
                    0.1,
                    -0.05,
                    1.7 - 0.001 * y,
                    0.15,
                    1.0,
                ]
            })
            .collect();
        Series {
            columns: cols.iter().map(|c| c.to_string()).collect(),
            rows,
        }
    }

    #[test]
    fn the_density_drop_is_taken_at_the_paper_s_end_point() {
        let m = summarise(&rise(), 8.0, false, None);
        assert!((m.get("peak_gas_vy") - 0.5).abs() < 1e-12);
        assert!((m.get("peak_liquid_speed") - 0.05).abs() < 1e-12);
        assert!((m.get("t_end_point") - 12.0).abs() < 1e-9);
        let expect = 0.3 * 12.0 / 14.0;
        let d = m.get("gas_density_drop_to_end_point");
        assert!((d - expect).abs() < 1e-9, "{d} against {expect}");
        assert!((m.get("t_top") - 12.5).abs() < 0.051);
        assert_eq!(m.get("share_liquid_vy_negative"), 1.0);
        assert!(m.get("corr_gas_fs_height") < -0.999);
        assert!(m.get("corr_gas_kappa_height") > 0.999);
        assert!(m.get("corr_gas_h_height") > 0.999);
        assert!(m.get("corr_liquid_rho_height") < -0.999);
        assert_eq!(m.get("liquid_h_spread"), 0.0);
        // The area falls to its least at t = 2.5 s, before the peak (first reached at 3.5 s),
        // and grows again past its start by the end point.
        assert!(m.get("gas_area_min_over_initial") < 1.0);
        assert!(m.get("gas_area_end_over_min") > 1.0);
    }

    #[test]
    fn the_density_drop_is_from_the_largest_value_before_the_end_point() {
        let v = [1.0, 1.2, 0.9, 0.6, 0.3];
        assert!((drop_to(&v, Some(3)) - 0.5).abs() < 1e-12);
        assert!(drop_to(&v, None).is_nan());
    }

    #[test]
    fn every_value_the_claims_ask_of_a_run_is_measured() {
        use crate::judge::claims::{checks::asked, data::Of};
        let a = summarise(&rise(), 8.0, false, None);
        for name in asked("rising-bubble", Of::Run) {
            assert!(a.has(&name), "case A does not measure {name}");
        }
        let b = summarise(&rise(), 10.0, true, Some(3.0));
        for name in asked("bubble-pair", Of::Run) {
            assert!(b.has(&name), "case B does not measure {name}");
        }
    }
}
