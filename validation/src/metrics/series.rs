//! Operations on a sampled series (t, x): interpolation, the period and the damping rate of an
//! oscillation about its mean.

/// Linear interpolation of samples (t increasing) at `at`, held constant beyond the ends.
pub fn interpolate(s: impl Iterator<Item = (f64, f64)>, at: f64) -> f64 {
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

/// The mean of the values.
pub fn mean(s: &[(f64, f64)]) -> f64 {
    s.iter().map(|p| p.1).sum::<f64>() / s.len() as f64
}

/// Mean period from the upward crossings of the mean (linear between samples).
pub fn period(s: &[(f64, f64)]) -> f64 {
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
pub fn damping_rate(s: &[(f64, f64)]) -> f64 {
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
    }
}
