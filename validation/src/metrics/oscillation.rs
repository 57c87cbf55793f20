//! The period and damping rate of a sampled oscillation, by a least-squares fit of a damped
//! sinusoid x(t) = c + e^(−λ(t − t₀)) (a cos ω(t − t₀) + b sin ω(t − t₀)).
//!
//! For fixed (ω, λ) the model is linear in (c, a, b), solved exactly; (ω, λ) start from the
//! strongest line of the periodogram of x − mean (so a weaker second mode or noise does not
//! take the fit) and a grid of rates, and are refined by a Nelder-Mead search of the residual.
//! Counting crossings of the mean, by contrast, counts a second mode's crossings too and reads
//! a fraction of the period (the test below).

/// A fitted damped sinusoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedFit {
    /// Period 2π/ω, in the unit of t.
    pub period: f64,
    /// Decay rate λ of the amplitude, per unit of t.
    pub damping_rate: f64,
    /// Amplitude (a² + b²)^½ at the first sample.
    pub amplitude: f64,
    /// The centre c.
    pub centre: f64,
    /// RMS of the residual.
    pub residual: f64,
}

/// The best fit of the samples `s` = (t, x), t ascending; none with fewer than eight
/// samples, a span without a full period at the strongest line, or a flat signal.
pub fn fit(s: &[(f64, f64)]) -> Option<DampedFit> {
    if s.len() < 8 {
        return None;
    }
    let (t0, t1) = (s[0].0, s[s.len() - 1].0);
    let span = t1 - t0;
    let omega0 = strongest_line(s, span)?;
    let mut best = (f64::INFINITY, omega0, 0.0);
    for k in 0..=40 {
        let lambda = (k as f64 - 10.0) * 0.25 / span;
        let r = residual(s, omega0, lambda).0;
        if r < best.0 {
            best = (r, omega0, lambda);
        }
    }
    let [omega, lambda] = nelder_mead(
        |p: [f64; 2]| residual(s, p[0], p[1]).0,
        [best.1, best.2],
        [0.02 * omega0, 0.5 / span],
    );
    let (r, [c, a, b]) = residual(s, omega, lambda);
    let amplitude = (a * a + b * b).sqrt();
    (amplitude > 0.0 && omega > 0.0).then(|| DampedFit {
        period: 2.0 * std::f64::consts::PI / omega,
        damping_rate: lambda,
        amplitude,
        centre: c,
        residual: (r / s.len() as f64).sqrt(),
    })
}

/// The angular frequency of the largest periodogram power of x − mean, over frequencies with
/// at least one full period in the span up to the samples' mean Nyquist frequency.
fn strongest_line(s: &[(f64, f64)], span: f64) -> Option<f64> {
    let m = s.iter().map(|p| p.1).sum::<f64>() / s.len() as f64;
    let nyquist = 0.5 * (s.len() - 1) as f64 / span;
    let (f_lo, steps) = (1.0 / span, 4000);
    let df = (nyquist - f_lo) / steps as f64;
    let mut best = (0.0, None);
    for k in 0..=steps {
        let w = 2.0 * std::f64::consts::PI * (f_lo + k as f64 * df);
        let (mut re, mut im) = (0.0, 0.0);
        for &(t, x) in s {
            re += (x - m) * (w * t).cos();
            im += (x - m) * (w * t).sin();
        }
        let power = re * re + im * im;
        if power > best.0 {
            best = (power, Some(w));
        }
    }
    best.1
}

/// The sum of squared residuals of the best (c, a, b) for (ω, λ), and those coefficients.
fn residual(s: &[(f64, f64)], omega: f64, lambda: f64) -> (f64, [f64; 3]) {
    let t0 = s[0].0;
    let basis = |t: f64| {
        let (e, p) = ((-lambda * (t - t0)).exp(), omega * (t - t0));
        [1.0, e * p.cos(), e * p.sin()]
    };
    let (mut ata, mut atb) = ([[0.0; 3]; 3], [0.0; 3]);
    for &(t, x) in s {
        let f = basis(t);
        for i in 0..3 {
            atb[i] += f[i] * x;
            for j in 0..3 {
                ata[i][j] += f[i] * f[j];
            }
        }
    }
    let Some(coef) = solve3(ata, atb) else {
        return (f64::INFINITY, [0.0; 3]);
    };
    let r = s
        .iter()
        .map(|&(t, x)| {
            let f = basis(t);
            let y = coef[0] * f[0] + coef[1] * f[1] + coef[2] * f[2];
            (x - y) * (x - y)
        })
        .sum::<f64>();
    (if r.is_finite() { r } else { f64::INFINITY }, coef)
}

/// The solution of the 3 × 3 system `m x = b` by Cramer's rule; none when `m` is singular
/// to round-off.
fn solve3(m: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(m);
    let scale = m
        .iter()
        .flatten()
        .map(|x| x.abs())
        .fold(0.0, f64::max)
        .powi(3);
    if d.abs() <= 1e-12 * scale || !d.is_finite() {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut mk = m;
        for i in 0..3 {
            mk[i][k] = b[i];
        }
        *xk = det(mk) / d;
    }
    Some(x)
}

/// Nelder-Mead minimisation of `f` in two dimensions from `x0` with initial steps `step`.
fn nelder_mead(f: impl Fn([f64; 2]) -> f64, x0: [f64; 2], step: [f64; 2]) -> [f64; 2] {
    let mut p = [x0, [x0[0] + step[0], x0[1]], [x0[0], x0[1] + step[1]]];
    let mut v = p.map(&f);
    let at =
        |a: [f64; 2], b: [f64; 2], k: f64| [a[0] + k * (b[0] - a[0]), a[1] + k * (b[1] - a[1])];
    for _ in 0..400 {
        let mut order = [0, 1, 2];
        order.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        (p, v) = (order.map(|i| p[i]), order.map(|i| v[i]));
        let centroid = at(p[0], p[1], 0.5);
        let reflected = at(p[2], centroid, 2.0);
        let fr = f(reflected);
        if fr < v[0] {
            let expanded = at(p[2], centroid, 3.0);
            let fe = f(expanded);
            (p[2], v[2]) = if fe < fr {
                (expanded, fe)
            } else {
                (reflected, fr)
            };
        } else if fr < v[1] {
            (p[2], v[2]) = (reflected, fr);
        } else {
            let contracted = at(p[2], centroid, 0.5);
            let fc = f(contracted);
            if fc < v[2] {
                (p[2], v[2]) = (contracted, fc);
            } else {
                for k in 1..3 {
                    p[k] = at(p[0], p[k], 0.5);
                    v[k] = f(p[k]);
                }
            }
        }
    }
    let k = (0..3).min_by(|&i, &j| v[i].total_cmp(&v[j])).unwrap_or(0);
    p[k]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// 1 + 0.3 e^(−0.2 t) cos(2πt/0.7), and optionally a second mode and deterministic noise.
    fn signal(second: f64, noise: f64) -> Vec<(f64, f64)> {
        (0..1000)
            .map(|k| {
                let t = k as f64 * 0.01;
                let wobble = ((k * 7919) % 1000) as f64 / 1000.0 - 0.5;
                let x = 1.0
                    + 0.3 * (-0.2 * t).exp() * (2.0 * PI * t / 0.7).cos()
                    + second * (2.0 * PI * t / 0.23 + 1.0).cos()
                    + noise * wobble;
                (t, x)
            })
            .collect()
    }

    #[test]
    fn a_damped_cosine_is_fitted_exactly() {
        let f = fit(&signal(0.0, 0.0)).unwrap();
        assert!((f.period - 0.7).abs() < 1e-6, "{f:?}");
        assert!((f.damping_rate - 0.2).abs() < 1e-5, "{f:?}");
        assert!(
            (f.amplitude - 0.3).abs() < 1e-5 && (f.centre - 1.0).abs() < 1e-6,
            "{f:?}"
        );
    }

    #[test]
    fn a_second_mode_and_noise_do_not_take_the_fit() {
        let s = signal(0.05, 0.06);
        let f = fit(&s).unwrap();
        assert!((f.period - 0.7).abs() < 0.007, "{f:?}");
        assert!((f.damping_rate - 0.2).abs() < 0.02, "{f:?}");
        // Upward crossings of the mean count the second mode's too: a fraction of the period.
        let m = s.iter().map(|p| p.1).sum::<f64>() / s.len() as f64;
        let ups = s.windows(2).filter(|w| w[0].1 < m && w[1].1 >= m).count();
        let by_crossings = (s[s.len() - 1].0 - s[0].0) / ups as f64;
        assert!(by_crossings < 0.8 * 0.7, "crossings read {by_crossings}");
    }

    #[test]
    fn too_few_samples_or_a_flat_signal_give_no_fit() {
        assert!(fit(&signal(0.0, 0.0)[..5]).is_none());
        let flat: Vec<(f64, f64)> = (0..50).map(|k| (k as f64, 1.0)).collect();
        assert!(fit(&flat).is_none());
    }
}
