//! Statistics of probe series: a centred moving average and the Pearson and Spearman
//! correlations.

/// Centred moving average over a window of `w` seconds (`t` ascending, as a series is): the
/// window is a contiguous run of samples, found with two pointers; NaN throughout when `v`
/// is shorter than `t` (a column the series does not have).
pub fn moving_average(t: &[f64], v: &[f64], w: f64) -> Vec<f64> {
    let (mut lo, mut hi) = (0, 0);
    (0..t.len())
        .map(|i| {
            while lo < i && (t[lo] - t[i]).abs() > 0.5 * w {
                lo += 1;
            }
            hi = hi.max(i);
            while hi < t.len() && (t[hi] - t[i]).abs() <= 0.5 * w {
                hi += 1;
            }
            let (mut s, mut n) = (0.0, 0.0);
            for x in v.get(lo..hi).unwrap_or_default() {
                if x.is_finite() {
                    s += x;
                    n += 1.0;
                }
            }
            if n > 0.0 {
                s / n
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// Pearson correlation of the finite pairs; NaN with fewer than three.
pub fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let pairs: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .collect();
    let n = pairs.len() as f64;
    if n < 3.0 {
        return f64::NAN;
    }
    let (mx, my) = (
        pairs.iter().map(|p| p.0).sum::<f64>() / n,
        pairs.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in &pairs {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    sxy / (sxx * syy).sqrt()
}

/// Spearman rank correlation (no ties expected); NaN with fewer than three finite pairs.
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    let rank = |v: &[f64]| {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut r = vec![0.0; v.len()];
        for (k, &i) in idx.iter().enumerate() {
            r[i] = k as f64;
        }
        r
    };
    if x.iter().chain(y).any(|v| !v.is_finite()) {
        return f64::NAN;
    }
    pearson(&rank(x), &rank(y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_correlation_of_monotone_and_swapped_sequences() {
        let x = [0.11, 0.22, 0.33, 0.44, 0.55];
        assert!((spearman(&x, &[5.0, 4.0, 3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
        assert!((spearman(&x, &[1.0, 2.0, 4.0, 3.0, 5.0]) - 0.9).abs() < 1e-12);
        assert!(spearman(&x, &[1.0, f64::NAN, 3.0, 4.0, 5.0]).is_nan());
    }

    #[test]
    fn moving_average_removes_alternating_noise() {
        let t: Vec<f64> = (0..21).map(|k| k as f64 * 0.1).collect();
        let v: Vec<f64> = (0..21)
            .map(|k| if k % 2 == 0 { 1.5 } else { 0.5 })
            .collect();
        let m = moving_average(&t, &v, 1.05);
        // Away from the ends the window holds 11 samples: its centre's parity five times, the
        // other six.
        for (k, x) in m.iter().enumerate().skip(5).take(11) {
            let want = if k % 2 == 0 { 10.5 / 11.0 } else { 11.5 / 11.0 };
            assert!((x - want).abs() < 1e-12, "{k}: {x}");
        }
    }
}
