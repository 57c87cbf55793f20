//! How well a series fixes the time of its extremum: the span of times around the extremum
//! over which the series stays within a tolerance of it. Where a value check has tolerance ε,
//! every time in that span is as good a "time of the extremum" as the sample that won; a span
//! wider than the time check's own tolerance says that the time is set by differences the
//! value check cannot see.

/// The contiguous span [t_lo, t_hi] of samples around index `k` whose values lie within
/// `tol` of `v[k]` (a non-finite sample ends the span); `None` when `k` is out of range or
/// `v[k]` is not finite. Units: those of `t`.
pub fn span_within(t: &[f64], v: &[f64], k: usize, tol: f64) -> Option<(f64, f64)> {
    let n = t.len().min(v.len());
    if k >= n || !v[k].is_finite() {
        return None;
    }
    let near = |j: usize| v[j].is_finite() && (v[j] - v[k]).abs() <= tol;
    let mut lo = k;
    while lo > 0 && near(lo - 1) {
        lo -= 1;
    }
    let mut hi = k;
    while hi + 1 < n && near(hi + 1) {
        hi += 1;
    }
    Some((t[lo], t[hi]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On v = 1 − a (t − t0)² sampled every dt, the span within ε of the maximum is
    /// t0 ± (ε/a)^½ to within one sample.
    #[test]
    fn the_span_of_a_parabola_is_its_analytic_width() {
        let (a, t0, dt, eps) = (0.12, 0.93, 0.01, 2e-4);
        let t: Vec<f64> = (0..300).map(|k| k as f64 * dt).collect();
        let v: Vec<f64> = t.iter().map(|t| 1.0 - a * (t - t0) * (t - t0)).collect();
        let k = (0..v.len()).max_by(|&i, &j| v[i].total_cmp(&v[j])).unwrap();
        let (lo, hi) = span_within(&t, &v, k, eps).unwrap();
        let half = (eps / a).sqrt();
        assert!((lo - (t0 - half)).abs() <= dt, "{lo}");
        assert!((hi - (t0 + half)).abs() <= dt, "{hi}");
    }

    /// The span stops at the first sample outside the tolerance and at a gap.
    #[test]
    fn the_span_is_contiguous_and_stops_at_gaps() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let v = [1.0, 0.995, 0.5, 1.0, 0.995, f64::NAN, 1.0];
        assert_eq!(span_within(&t, &v, 3, 0.01), Some((3.0, 4.0)));
        assert_eq!(span_within(&t, &v, 0, 0.01), Some((0.0, 1.0)));
        assert_eq!(span_within(&t, &v, 5, 0.01), None);
        assert_eq!(span_within(&t, &v, 9, 0.01), None);
    }
}
