//! What a rising-bubble run's series gives: peaks (after a 1-s moving average), density
//! drops, correlations with the bubble's height.

use super::{SMOOTH, TOP_GAP};
use crate::metrics::statistics::{moving_average, pearson};
use crate::results::Series;
use std::collections::BTreeMap;

/// What a run's series gives.
#[derive(Debug, Default)]
pub(super) struct Summary {
    pub(super) t_end: f64,
    pub(super) top_end: f64,
    pub(super) t_top: f64,
    pub(super) peak_gas: f64,
    pub(super) t_peak_gas: f64,
    pub(super) peak_liquid: f64,
    pub(super) t_peak_liquid: f64,
    pub(super) gas_density_drop: f64,
    pub(super) liquid_density_change: f64,
    pub(super) corr_fs: f64,
    pub(super) corr_kappa: f64,
    pub(super) corr_h: f64,
    pub(super) mean_gas_h: f64,
    pub(super) mean_gas_power: f64,
    pub(super) liquid_h_mean: f64,
    pub(super) liquid_h_spread: f64,
    pub(super) peak: BTreeMap<String, f64>,
    pub(super) t_peak: BTreeMap<String, f64>,
    pub(super) drop: BTreeMap<String, f64>,
    pub(super) merged_at: Option<f64>,
}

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

pub(super) fn drop_of(v: &[f64]) -> f64 {
    let top = v
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(f64::NAN, f64::max);
    match v.last() {
        Some(&last) if top > 0.0 => (top - last) / top,
        _ => f64::NAN,
    }
}

pub(super) fn summarise(s: &Series, lid: f64, pair: bool, merged_at: Option<f64>) -> Summary {
    let col = |n: &str| s.column(n).unwrap_or_default();
    let t = col("t");
    let mut m = Summary {
        t_end: t.last().copied().unwrap_or(0.0),
        merged_at,
        ..Summary::default()
    };
    let gy = col("gas_y");
    let top = col("gas_top");
    m.top_end = top.last().copied().unwrap_or(f64::NAN);
    m.t_top = t
        .iter()
        .zip(&top)
        .find(|(_, y)| **y >= lid - TOP_GAP)
        .map_or(f64::NAN, |(t, _)| *t);
    (m.peak_gas, m.t_peak_gas) = peak_of(&t, &col("gas_vy"), true);
    (m.peak_liquid, m.t_peak_liquid) = peak_of(&t, &col("liquid_vy"), false);
    m.gas_density_drop = drop_of(&col("gas_rho"));
    let lr = col("liquid_rho");
    m.liquid_density_change = lr
        .iter()
        .map(|r| ((r - lr[0]) / lr[0]).abs())
        .fold(0.0, f64::max);
    m.corr_fs = pearson(&col("gas_fs"), &gy);
    m.corr_kappa = pearson(&col("gas_kappa"), &gy);
    m.corr_h = pearson(&col("gas_h"), &gy);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    m.mean_gas_h = mean(&col("gas_h"));
    m.mean_gas_power = mean(&col("gas_power"));
    let lh = col("liquid_h");
    m.liquid_h_mean = mean(&lh);
    m.liquid_h_spread = (lh.iter().copied().fold(f64::MIN, f64::max)
        - lh.iter().copied().fold(f64::MAX, f64::min))
        / m.liquid_h_mean;
    if pair {
        for g in ["lb", "ub"] {
            let (p, tp) = peak_of(&t, &col(&format!("{g}_vy")), true);
            m.peak.insert(g.into(), p);
            m.t_peak.insert(g.into(), tp);
            m.drop.insert(g.into(), drop_of(&col(&format!("{g}_rho"))));
        }
    }
    m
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

    #[test]
    fn summary_of_a_synthetic_rise() {
        // A bubble rising at 0.5 m/s from y = 1 while its density falls linearly by 30 %, the
        // liquid moving down at a tenth of that; the top reaches lid − 0.25 at t = 12.5 s.
        let cols = [
            "t",
            "gas_vy",
            "gas_rho",
            "gas_fs",
            "gas_kappa",
            "gas_h",
            "gas_y",
            "gas_top",
            "liquid_vy",
            "liquid_rho",
            "liquid_h",
        ];
        let rows: Vec<Vec<f64>> = (0..=140)
            .map(|k| {
                let t = k as f64 * 0.1;
                let y = 1.0 + 0.5 * t;
                vec![
                    t,
                    0.5,
                    0.2 * (1.0 - 0.3 * t / 14.0),
                    10.0 - y,
                    1.0 + y,
                    0.1 + 0.01 * y,
                    y,
                    y + 0.5,
                    -0.05,
                    1.7,
                    0.15,
                ]
            })
            .collect();
        let s = Series {
            columns: cols.iter().map(|c| c.to_string()).collect(),
            rows,
        };
        let m = summarise(&s, 8.0, false, None);
        assert!((m.peak_gas - 0.5).abs() < 1e-12 && (m.peak_liquid + 0.05).abs() < 1e-12);
        assert!(
            (m.gas_density_drop - 0.3).abs() < 1e-9,
            "{}",
            m.gas_density_drop
        );
        assert!((m.t_top - 12.5).abs() < 0.051, "{}", m.t_top);
        assert!(m.corr_fs < -0.999 && m.corr_kappa > 0.999 && m.corr_h > 0.999);
        assert_eq!(m.liquid_density_change, 0.0);
        assert_eq!(m.liquid_h_spread, 0.0);
    }

    #[test]
    fn density_drop_is_from_the_largest_value() {
        assert!((drop_of(&[1.0, 1.2, 0.9, 0.6]) - 0.5).abs() < 1e-12);
    }
}
