//! Stoker's (1957) shallow-water dam-break solution over a wet bed.
//!
//! Reservoir depth h0 upstream of a gate at x = 0, tail water h1 downstream, gravity g;
//! x in m from the gate, t in s. c = (g h)^(1/2).
//! * undisturbed reservoir for x ≤ −c0 t;
//! * rarefaction fan for −c0 t < x ≤ (u2 − c2) t: h = (2 c0 − x/t)²/(9 g), u = ⅔ (c0 + x/t);
//! * plateau (h2, u2) up to the bore x = S t, from u2 + 2 c2 = 2 c0 and
//!   u2 = (h2 − h1) (g (h1 + h2)/(2 h1 h2))^(1/2); bore speed S = u2 h2/(h2 − h1);
//! * tail water h1 beyond the bore.
//!
//! With a finite reservoir of length L, the fan's head reaches the back wall at t_w = L/c0 and
//! reflects; the reflected head follows the C+ characteristic dx/dt = u + c = 4c0/3 + x/(3t)
//! through the fan, x_r(t) = A t^(1/3) + 2 c0 t with A = −3 L / t_w^(1/3). The
//! infinite-reservoir solution holds only downstream of x_r.

/// The solution for one set-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stoker {
    /// Reservoir depth, m.
    pub h0: f64,
    /// Tail-water depth, m.
    pub h1: f64,
    /// Gravity, m/s².
    pub g: f64,
    /// Plateau depth, m.
    pub h2: f64,
    /// Plateau velocity, m/s.
    pub u2: f64,
    /// Bore speed, m/s.
    pub s: f64,
}

impl Stoker {
    /// Solves the plateau state by bisection on h2 ∈ (h1, h0).
    pub fn new(h0: f64, h1: f64, g: f64) -> Stoker {
        assert!(h0 > h1 && h1 > 0.0);
        let c0 = (g * h0).sqrt();
        let f = |h2: f64| {
            let u2 = (h2 - h1) * (g * (h1 + h2) / (2.0 * h1 * h2)).sqrt();
            u2 + 2.0 * (g * h2).sqrt() - 2.0 * c0
        };
        let (mut a, mut b) = (h1 * (1.0 + 1e-12), h0);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if f(a) * f(m) <= 0.0 {
                b = m;
            } else {
                a = m;
            }
        }
        let h2 = 0.5 * (a + b);
        let u2 = (h2 - h1) * (g * (h1 + h2) / (2.0 * h1 * h2)).sqrt();
        Stoker {
            h0,
            h1,
            g,
            h2,
            u2,
            s: u2 * h2 / (h2 - h1),
        }
    }

    /// Reservoir wave speed c0, m/s.
    pub fn c0(&self) -> f64 {
        (self.g * self.h0).sqrt()
    }

    /// Depth at (x, t), m (x from the gate).
    pub fn depth(&self, x: f64, t: f64) -> f64 {
        let c0 = self.c0();
        let c2 = (self.g * self.h2).sqrt();
        if x <= -c0 * t {
            self.h0
        } else if x <= (self.u2 - c2) * t {
            (2.0 * c0 - x / t).powi(2) / (9.0 * self.g)
        } else if x <= self.s * t {
            self.h2
        } else {
            self.h1
        }
    }

    /// Bore position S t, m from the gate.
    pub fn bore(&self, t: f64) -> f64 {
        self.s * t
    }

    /// Upstream limit of validity for a reservoir of length `l`: the reflected rarefaction
    /// head x_r(t), or −l before the reflection.
    pub fn valid_from(&self, l: f64, t: f64) -> f64 {
        let c0 = self.c0();
        let tw = l / c0;
        if t <= tw {
            -l
        } else {
            -3.0 * l / tw.cbrt() * t.cbrt() + 2.0 * c0 * t
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the shared summary table (reference-data/dam-break-wet/).
    #[test]
    fn matches_the_reference_table() {
        let text = include_str!("../../../reference-data/dam-break-wet/stoker_wetbed_summary.csv");
        let mut rdr = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let mut n = 0;
        for rec in rdr.records() {
            let r = rec.unwrap();
            let v = |i: usize| r[i].parse::<f64>().ok();
            let (h0, h1, t) = (v(0).unwrap(), v(1).unwrap(), v(2).unwrap());
            let s = Stoker::new(h0, h1, 9.81);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-4 * b.abs().max(1e-3);
            assert!(close(s.h2, v(3).unwrap()), "h2 {} vs {}", s.h2, &r[3]);
            assert!(close(s.u2, v(4).unwrap()));
            assert!(close(s.c0(), v(5).unwrap()));
            assert!(close(s.s, v(6).unwrap()));
            assert!(close(s.bore(t), v(7).unwrap()));
            assert!(close(-s.c0() * t, v(8).unwrap()));
            let c2 = (9.81 * s.h2).sqrt();
            assert!(close((s.u2 - c2) * t, v(9).unwrap()));
            if let Some(xr) = v(10) {
                assert!(
                    close(s.valid_from(0.38, t), xr),
                    "x_r {} vs {xr}",
                    s.valid_from(0.38, t)
                );
            }
            n += 1;
        }
        assert_eq!(n, 8);
    }

    #[test]
    fn depth_is_continuous_across_the_fan() {
        let s = Stoker::new(0.15, 0.038, 9.81);
        let t = 0.3;
        let c2 = (9.81 * s.h2).sqrt();
        let xt = (s.u2 - c2) * t;
        assert!((s.depth(xt - 1e-9, t) - s.h2).abs() < 1e-6);
        assert!((s.depth(-s.c0() * t + 1e-9, t) - s.h0).abs() < 1e-6);
    }
}
