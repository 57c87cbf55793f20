//! Metrics extracted from particle sets. Each is unit-tested on synthetic particles with a
//! known answer.

/// Linear interpolation of (xs, ys) at x; xs ascending; None outside [xs[0], xs[last]].
pub fn interp(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    if xs.is_empty() || x < xs[0] || x > xs[xs.len() - 1] || !x.is_finite() {
        return None;
    }
    let k = xs.partition_point(|&v| v < x);
    if k == 0 {
        return Some(ys[0]);
    }
    let (x0, x1, y0, y1) = (xs[k - 1], xs[k], ys[k - 1], ys[k]);
    if x1 == x0 {
        return Some(y1);
    }
    Some(y0 + (y1 - y0) * (x - x0) / (x1 - x0))
}

/// Root-mean-square of `sim(x) − reference` at the reference abscissae that lie inside the
/// simulated range; returns (rms, points used).
pub fn rms_against(sim_x: &[f64], sim_y: &[f64], ref_x: &[f64], ref_y: &[f64]) -> (f64, usize) {
    let mut s = 0.0;
    let mut n = 0;
    for (&x, &y) in ref_x.iter().zip(ref_y) {
        if let Some(v) = interp(sim_x, sim_y, x) {
            s += (v - y) * (v - y);
            n += 1;
        }
    }
    if n == 0 {
        (f64::NAN, 0)
    } else {
        ((s / n as f64).sqrt(), n)
    }
}

/// Depth profile of a free-surface flow over a flat bed: in bins of `width` from `x0` to
/// `x1`, the depth is the particle volume in the bin per unit width, Σ V_i / width. Robust
/// to spray (a lone particle adds its own volume only). Returns (bin centres, depths).
pub fn depth_profile(
    xs: &[f64],
    volumes: &[f64],
    x0: f64,
    x1: f64,
    width: f64,
) -> (Vec<f64>, Vec<f64>) {
    let n = ((x1 - x0) / width).ceil().max(1.0) as usize;
    let mut h = vec![0.0; n];
    for (&x, &v) in xs.iter().zip(volumes) {
        if x >= x0 && x < x1 {
            let k = (((x - x0) / width) as usize).min(n - 1);
            h[k] += v / width;
        }
    }
    let centres = (0..n).map(|k| x0 + (k as f64 + 0.5) * width).collect();
    (centres, h)
}

/// Position of a bore: scanning from downstream (large x) upstream, the first crossing of
/// `level` by the depth profile, linearly interpolated between bin centres.
pub fn bore_position(centres: &[f64], depth: &[f64], level: f64) -> Option<f64> {
    for k in (1..depth.len()).rev() {
        if depth[k - 1] >= level && depth[k] < level {
            let t = (depth[k - 1] - level) / (depth[k - 1] - depth[k]);
            return Some(centres[k - 1] + t * (centres[k] - centres[k - 1]));
        }
    }
    None
}

/// Leading edge of a surge on the bed: the largest x among particles lower than `y_max`,
/// plus half a spacing (the particle's own extent).
pub fn surge_front(xs: &[f64], ys: &[f64], y_max: f64, dx: f64) -> f64 {
    xs.iter()
        .zip(ys)
        .filter(|(_, &y)| y < y_max)
        .map(|(&x, _)| x)
        .fold(f64::NEG_INFINITY, f64::max)
        + 0.5 * dx
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interp_and_rms() {
        let xs = [0.0, 1.0, 2.0];
        let ys = [0.0, 2.0, 2.0];
        assert_eq!(interp(&xs, &ys, 0.5), Some(1.0));
        assert_eq!(interp(&xs, &ys, 2.0), Some(2.0));
        assert_eq!(interp(&xs, &ys, 2.1), None);
        let (r, n) = rms_against(&xs, &ys, &[0.5, 1.5, 3.0], &[2.0, 2.0, 0.0]);
        assert_eq!(n, 2);
        assert!((r - (0.5f64).sqrt()).abs() < 1e-12);
    }

    /// A lattice of particles filling a step profile: depth 0.15 for x < 0.4, 0.04 beyond,
    /// spacing 0.005, volume dx². The profile and the bore follow.
    #[test]
    fn depth_profile_and_bore_of_a_known_step() {
        let dx = 0.005;
        let (mut xs, mut vs) = (vec![], vec![]);
        for i in 0..200 {
            let x = (i as f64 + 0.5) * dx;
            let depth = if x < 0.4 { 0.15 } else { 0.04 };
            let rows = (depth / dx).round() as usize;
            for _ in 0..rows {
                xs.push(x);
                vs.push(dx * dx);
            }
        }
        let (c, h) = depth_profile(&xs, &vs, 0.0, 1.0, 2.0 * dx);
        assert!((h[5] - 0.15).abs() < 1e-12 && (h[90] - 0.04).abs() < 1e-12);
        let b = bore_position(&c, &h, 0.095).unwrap();
        assert!((b - 0.4).abs() <= 2.0 * dx, "bore at {b}");
        assert_eq!(bore_position(&c, &h, 0.5), None);
    }

    #[test]
    fn surge_front_ignores_particles_above_the_band() {
        let xs = [0.1, 0.5, 0.9];
        let ys = [0.001, 0.002, 0.3];
        assert!((surge_front(&xs, &ys, 0.01, 0.01) - 0.505).abs() < 1e-12);
    }
}
