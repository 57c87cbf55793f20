//! Operations on a sampled series (t, x): interpolation and the RMS distance to a reference.
//! One interpolation and one RMS serve every check (an oscillation's period and damping rate
//! are [`super::oscillation`]'s).

/// Linear interpolation of (xs, ys) at x, xs ascending: exact at a sample, None outside
/// `xs[0]..=xs[last]` (or for a non-finite x).
pub fn interp(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    if xs.is_empty() || x < xs[0] || x > xs[xs.len() - 1] || !x.is_finite() {
        return None;
    }
    let k = xs.partition_point(|&v| v < x);
    if xs[k] == x || k == 0 {
        return Some(ys[k]);
    }
    let (x0, x1, y0, y1) = (xs[k - 1], xs[k], ys[k - 1], ys[k]);
    Some(y0 + (y1 - y0) * (x - x0) / (x1 - x0))
}

/// The RMS distance between a series (t, v) and a reference at the points `at` that lie
/// within the series' time range, the series interpolated there ([`interp`]), the reference
/// `reference(k)` at point k: (the RMS of the difference, the RMS of the reference over the
/// same points, how many points); NaN with no point.
pub fn rms_at(
    t: &[f64],
    v: &[f64],
    at: &[f64],
    reference: impl Fn(usize) -> f64,
) -> (f64, f64, usize) {
    let (mut d2, mut r2, mut n) = (0.0, 0.0, 0usize);
    for (k, &x) in at.iter().enumerate() {
        if let Some(y) = interp(t, v, x) {
            let r = reference(k);
            d2 += (y - r) * (y - r);
            r2 += r * r;
            n += 1;
        }
    }
    if n == 0 {
        return (f64::NAN, f64::NAN, 0);
    }
    ((d2 / n as f64).sqrt(), (r2 / n as f64).sqrt(), n)
}

/// The RMS of `sim(x) − reference` at the reference's abscissae within the simulated range
/// ([`rms_at`]): (rms, points used).
pub fn rms_against(sim_x: &[f64], sim_y: &[f64], ref_x: &[f64], ref_y: &[f64]) -> (f64, usize) {
    let (d, _, n) = rms_at(sim_x, sim_y, ref_x, |k| ref_y[k]);
    (d, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_between_at_and_beyond_samples() {
        let (t, v) = ([0.0, 1.0, 2.0], [0.0, 2.0, 0.0]);
        assert_eq!(interp(&t, &v, 0.5), Some(1.0));
        assert_eq!(interp(&t, &v, 1.5), Some(1.0));
        assert_eq!(interp(&t, &v, 1.0), Some(2.0));
        assert_eq!(interp(&t, &v, 3.0), None);
        assert_eq!(interp(&t, &v, -0.1), None);
        let (t, v) = ([0.0, 0.1], [0.1, 0.3]);
        assert_eq!(interp(&t, &v, 0.1), Some(0.3), "exact at a sample");
    }

    #[test]
    fn rms_distance_at_the_reference_points_within_the_series() {
        let (t, v) = ([0.0, 1.0, 2.0], [0.0, 2.0, 0.0]);
        // Reference points 0.5 and 1.5 (inside) and 3 (outside): differences 1 - 0.5, 1 - 1.
        let (d, r, n) = rms_at(&t, &v, &[0.5, 1.5, 3.0], |k| [0.5, 1.0, 9.0][k]);
        assert_eq!(n, 2);
        assert!((d - (0.25f64 / 2.0).sqrt()).abs() < 1e-15, "{d}");
        assert!((r - (1.25f64 / 2.0).sqrt()).abs() < 1e-15, "{r}");
        assert_eq!(rms_against(&t, &v, &[5.0], &[1.0]).1, 0);
    }
}
