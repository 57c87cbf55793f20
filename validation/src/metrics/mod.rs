//! Metrics extracted from particle sets. Each is unit-tested on synthetic particles with a
//! known answer.

pub mod cluster;
pub mod contour;
pub mod mixing;
pub mod oscillation;
pub mod plateau;
pub mod series;
pub mod statistics;
pub mod window;

pub use series::{interp, rms_against};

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

/// The radial profile of a closed boundary given by unordered points around a centre: how far
/// its points lie from it, and how much that varies. (A body's circularity is its contour's,
/// [`contour`].)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialProfile {
    /// Standard deviation of the boundary points' distance to the centre over its mean.
    pub radial_deviation: f64,
    /// Mean distance of the boundary points to the centre, m.
    pub mean_radius: f64,
}

/// The radial profile of a body whose boundary particles are `pts` (spacing `dx`).
///
/// The boundary is the outermost point in each angular bin around `centre` (bins about one
/// spacing of arc wide), so a band of interface particles two or three layers thick counts
/// as one boundary, not as a zig-zag.
pub fn radial_profile(pts: &[[f64; 2]], centre: [f64; 2], dx: f64) -> RadialProfile {
    let polar: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| {
            let (x, y) = (p[0] - centre[0], p[1] - centre[1]);
            (y.atan2(x), (x * x + y * y).sqrt())
        })
        .collect();
    let nan = RadialProfile {
        radial_deviation: f64::NAN,
        mean_radius: f64::NAN,
    };
    if polar.len() < 3 {
        return nan;
    }
    let mean_all = polar.iter().map(|p| p.1).sum::<f64>() / polar.len() as f64;
    let nbins = ((std::f64::consts::TAU * mean_all / dx).round() as usize).clamp(3, polar.len());
    let mut best: Vec<Option<f64>> = vec![None; nbins];
    for p in &polar {
        let k = (((p.0 + std::f64::consts::PI) / std::f64::consts::TAU * nbins as f64) as usize)
            .min(nbins - 1);
        if best[k].is_none_or(|b| p.1 > b) {
            best[k] = Some(p.1);
        }
    }
    let outer: Vec<f64> = best.into_iter().flatten().collect();
    if outer.len() < 3 {
        return nan;
    }
    let n = outer.len() as f64;
    let mean = outer.iter().sum::<f64>() / n;
    let var = outer.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / n;
    RadialProfile {
        radial_deviation: var.sqrt() / mean,
        mean_radius: mean,
    }
}

/// Observed order of convergence from errors at spacings h1 > h2 > h3 (or any two):
/// p = ln(e_a/e_b)/ln(h_a/h_b) for the two finest, and Roache's grid convergence index of the
/// finest, GCI = 1.25 |(f2 − f1)/f1| / (r^p − 1) with f the values (not errors).
pub fn observed_order(h: &[f64], errors: &[f64]) -> f64 {
    let n = h.len();
    if n < 2 {
        return f64::NAN;
    }
    (errors[n - 2] / errors[n - 1]).ln() / (h[n - 2] / h[n - 1]).ln()
}

/// Roache's GCI (safety factor 1.25) of the finest of values f at spacings h (coarse to fine),
/// with order p.
pub fn gci(h: &[f64], f: &[f64], p: f64) -> f64 {
    let n = h.len();
    if n < 2 {
        return f64::NAN;
    }
    let r = h[n - 2] / h[n - 1];
    1.25 * ((f[n - 2] - f[n - 1]) / f[n - 1]).abs() / (r.powf(p) - 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radial_profile_of_a_circle_a_band_and_a_square() {
        let c = [0.5, 0.5];
        let circle: Vec<[f64; 2]> = (0..400)
            .map(|k| {
                let t = k as f64 / 400.0 * std::f64::consts::TAU;
                [0.5 + 0.3 * t.cos(), 0.5 + 0.3 * t.sin()]
            })
            .collect();
        let r = radial_profile(&circle, c, 0.005);
        assert!(r.radial_deviation < 1e-12);
        assert!((r.mean_radius - 0.3).abs() < 1e-12);
        // A band two layers thick around the circle reads as its outer circle.
        let mut band = circle.clone();
        band.extend((0..400).map(|k| {
            let t = (k as f64 + 0.5) / 400.0 * std::f64::consts::TAU;
            [0.5 + 0.295 * t.cos(), 0.5 + 0.295 * t.sin()]
        }));
        let r = radial_profile(&band, c, 0.005);
        assert!((r.mean_radius - 0.3).abs() < 1e-12, "{}", r.mean_radius);
        let mut square = vec![];
        for k in 0..100 {
            let s = k as f64 / 100.0;
            square.extend([[s, 0.0], [1.0, s], [1.0 - s, 1.0], [0.0, 1.0 - s]]);
        }
        assert!(radial_profile(&square, c, 0.01).radial_deviation > 0.05);
    }

    #[test]
    fn order_of_convergence_and_gci() {
        // e = C h²: order 2.
        let h = [0.04, 0.02, 0.01];
        let e: Vec<f64> = h.iter().map(|x| 3.0 * x * x).collect();
        assert!((observed_order(&h, &e) - 2.0).abs() < 1e-12);
        let f: Vec<f64> = e.iter().map(|x| 1.0 + x).collect();
        let g = gci(&h, &f, 2.0);
        assert!((g - 1.25 * (3.0 * (4e-4 - 1e-4)) / (1.0 + 3e-4) / 3.0).abs() < 1e-12);
    }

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
