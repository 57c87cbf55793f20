//! Smoothing kernels in two dimensions.
//!
//! Every kernel here has compact support `2h` (q = r/h ≤ 2) and is normalised so that
//! ∫ W dA = 1 over the plane. Units: `r` and `h` in metres, `W` in 1/m², `dW/dr` in 1/m³.
//!
//! | name in case files | reference | form |
//! |---|---|---|
//! | `zhang2022` | Zhang et al. 2022, Energies 15:7132, Eq. 9-10 | α_D (1/q + (3 − q)³), α_D = 5/(136 π h²) |
//! | `cubic_spline` | Monaghan 1992, Annu. Rev. Astron. Astrophys. 30:543 | M4 B-spline, σ = 10/(7 π h²) |
//! | `wendland_c2` | Wendland 1995; Dehnen & Aly 2012 | (1 − q/2)⁴ (2q + 1), σ = 7/(4 π h²) |
//!
//! # The paper's kernel (Eq. 9): its two defects, and how they are handled
//! * **Singularity at q → 0.** W ~ α_D/q and dW/dq ~ −α_D/q². The solver never needs W(0)
//!   (density comes from the continuity equation, Eq. 4, not from a summation), and a pair at
//!   exactly r = 0 has no direction, so its gradient is defined as zero. For 0 < q < [`Q_FLOOR`]
//!   both W and dW/dq are evaluated at `Q_FLOOR`: the repulsion stays finite (and very large)
//!   instead of overflowing. The floor is far below any spacing a run reaches (q ≈ 0.77 for the
//!   nearest neighbour at h/Δx = 1.3), so it never acts in a healthy run; it only keeps a
//!   collapsing pair from producing infinities before the health check can name it.
//! * **Jump at q = 2.** W(2) = 1.5 α_D and dW/dq(2) = −3.25 α_D: the kernel does not vanish at
//!   the edge of its support. It is implemented literally: W is cut to zero for q > 2, and
//!   `q = 2` exactly belongs to the support (as in Eq. 9, `0 < r ≤ 2h`). A neighbour that crosses
//!   the edge therefore switches a finite force on or off, which adds noise; the property tests
//!   record these edge values and the validation cases show what they do to the physics.
//!   ∫ W dA = 1 holds exactly with α_D = 5/(136 π h²), because (1/q)·q is integrable.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Support radius in units of h: every kernel here vanishes for q > 2.
pub const SUPPORT: f64 = 2.0;

/// Smallest q at which the singular `zhang2022` kernel is evaluated (see module doc).
pub const Q_FLOOR: f64 = 1.0e-3;

/// A radial smoothing kernel in 2D.
///
/// Implementations are zero-sized; the solver picks one through [`KernelKind`] once per step,
/// so the inner loops are monomorphic.
pub trait Kernel: Copy + Send + Sync + 'static {
    /// Kernel value W(r, h) in 1/m².
    fn w(r: f64, h: f64) -> f64;
    /// Radial derivative dW/dr (r, h) in 1/m³; the gradient is `dw_dr(r,h) * r_vec / r`.
    fn dw_dr(r: f64, h: f64) -> f64;
    /// `dw_dr(r, h) / r`, the factor that multiplies r_ij to give ∇_i W_ij; zero at r = 0.
    #[inline(always)]
    fn grad_factor(r: f64, h: f64) -> f64 {
        if r > 0.0 {
            Self::dw_dr(r, h) / r
        } else {
            0.0
        }
    }
    /// The constants of the kernel at smoothing length `h`, for [`Kernel::grad_factor_at`].
    #[inline(always)]
    fn scale(h: f64) -> Scale {
        Scale {
            h,
            inv_h: 1.0 / h,
            grad_norm: 0.0,
        }
    }
    /// `grad_factor(r, s.h)` from precomputed constants: the pair loops call it with the
    /// [`Scale`] of particle i, so that the common case (all h equal) divides nothing. It agrees
    /// with [`Kernel::grad_factor`] to rounding (the property tests bound the difference).
    #[inline(always)]
    fn grad_factor_at(r: f64, s: &Scale) -> f64 {
        Self::grad_factor(r, s.h)
    }
}

/// A kernel's constants at one smoothing length (see [`Kernel::scale`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    /// Smoothing length h, m.
    pub h: f64,
    /// 1/h, 1/m.
    pub inv_h: f64,
    /// The normalisation of `grad_factor` at h, kernel-specific (1/m⁴); zero where unused.
    pub grad_norm: f64,
}

/// The paper's "combined" kernel, Zhang et al. 2022, Eq. 9, with α_D of Eq. 10.
#[derive(Debug, Clone, Copy, Default)]
pub struct Zhang2022;

impl Kernel for Zhang2022 {
    #[inline(always)]
    fn w(r: f64, h: f64) -> f64 {
        let q = r / h;
        if q > SUPPORT {
            return 0.0;
        }
        let q = q.max(Q_FLOOR);
        let a = 5.0 / (136.0 * PI * h * h);
        let t = 3.0 - q;
        a * (1.0 / q + t * t * t)
    }
    #[inline(always)]
    fn dw_dr(r: f64, h: f64) -> f64 {
        let q = r / h;
        if q > SUPPORT {
            return 0.0;
        }
        let q = q.max(Q_FLOOR);
        let a = 5.0 / (136.0 * PI * h * h);
        let t = 3.0 - q;
        a * (-1.0 / (q * q) - 3.0 * t * t) / h
    }
}

/// Cubic B-spline (M4) kernel, Monaghan 1992, support 2h, σ = 10/(7π h²).
#[derive(Debug, Clone, Copy, Default)]
pub struct CubicSpline;

impl Kernel for CubicSpline {
    #[inline(always)]
    fn w(r: f64, h: f64) -> f64 {
        let q = r / h;
        let s = 10.0 / (7.0 * PI * h * h);
        if q < 1.0 {
            s * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        } else if q < 2.0 {
            let t = 2.0 - q;
            s * 0.25 * t * t * t
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn dw_dr(r: f64, h: f64) -> f64 {
        let q = r / h;
        let s = 10.0 / (7.0 * PI * h * h * h);
        if q < 1.0 {
            s * (-3.0 * q + 2.25 * q * q)
        } else if q < 2.0 {
            let t = 2.0 - q;
            -s * 0.75 * t * t
        } else {
            0.0
        }
    }
}

/// Wendland C2 kernel in 2D (Wendland 1995; normalisation of Dehnen & Aly 2012),
/// W = 7/(4π h²) (1 − q/2)⁴ (2q + 1), support 2h.
#[derive(Debug, Clone, Copy, Default)]
pub struct WendlandC2;

impl Kernel for WendlandC2 {
    #[inline(always)]
    fn w(r: f64, h: f64) -> f64 {
        let q = r / h;
        if q >= 2.0 {
            return 0.0;
        }
        let s = 7.0 / (4.0 * PI * h * h);
        let t = 1.0 - 0.5 * q;
        let t2 = t * t;
        s * t2 * t2 * (2.0 * q + 1.0)
    }
    #[inline(always)]
    fn dw_dr(r: f64, h: f64) -> f64 {
        let q = r / h;
        if q >= 2.0 {
            return 0.0;
        }
        let s = 7.0 / (4.0 * PI * h * h * h);
        let t = 1.0 - 0.5 * q;
        // d/dq [(1-q/2)^4 (2q+1)] = -5 q (1-q/2)^3
        s * (-5.0 * q * t * t * t)
    }
    #[inline(always)]
    fn grad_factor(r: f64, h: f64) -> f64 {
        // -5 q t³ / r = -5 t³ / h: finite at r = 0. One division (the pairs of unequal h
        // call this for each pair).
        let inv_h = 1.0 / h;
        let q = r * inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let inv_h2 = inv_h * inv_h;
        let t = 1.0 - 0.5 * q;
        (-35.0 / (4.0 * PI)) * (inv_h2 * inv_h2) * (t * t * t)
    }
    #[inline(always)]
    fn scale(h: f64) -> Scale {
        Scale {
            h,
            inv_h: 1.0 / h,
            grad_norm: -35.0 / (4.0 * PI * h * h * h * h),
        }
    }
    #[inline(always)]
    fn grad_factor_at(r: f64, s: &Scale) -> f64 {
        let q = r * s.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        s.grad_norm * t * t * t
    }
}

/// Kernel choice in a case file (`numerics.kernel`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    /// The paper's combined kernel, Eq. 9 ([`Zhang2022`]).
    Zhang2022,
    /// Cubic B-spline ([`CubicSpline`]).
    CubicSpline,
    /// Wendland C2 ([`WendlandC2`]).
    WendlandC2,
}

impl KernelKind {
    /// All kernels, for tests and sweeps.
    pub const ALL: [KernelKind; 3] = [
        KernelKind::Zhang2022,
        KernelKind::CubicSpline,
        KernelKind::WendlandC2,
    ];

    /// Name as written in case files.
    pub fn name(self) -> &'static str {
        match self {
            KernelKind::Zhang2022 => "zhang2022",
            KernelKind::CubicSpline => "cubic_spline",
            KernelKind::WendlandC2 => "wendland_c2",
        }
    }

    /// W(r, h), dispatched at run time (for probes and tests; the solver's loops are generic).
    pub fn w(self, r: f64, h: f64) -> f64 {
        match self {
            KernelKind::Zhang2022 => Zhang2022::w(r, h),
            KernelKind::CubicSpline => CubicSpline::w(r, h),
            KernelKind::WendlandC2 => WendlandC2::w(r, h),
        }
    }

    /// dW/dr (r, h), dispatched at run time.
    pub fn dw_dr(self, r: f64, h: f64) -> f64 {
        match self {
            KernelKind::Zhang2022 => Zhang2022::dw_dr(r, h),
            KernelKind::CubicSpline => CubicSpline::dw_dr(r, h),
            KernelKind::WendlandC2 => WendlandC2::dw_dr(r, h),
        }
    }

    /// `dW/dr / r`, dispatched at run time.
    pub fn grad_factor(self, r: f64, h: f64) -> f64 {
        match self {
            KernelKind::Zhang2022 => Zhang2022::grad_factor(r, h),
            KernelKind::CubicSpline => CubicSpline::grad_factor(r, h),
            KernelKind::WendlandC2 => WendlandC2::grad_factor(r, h),
        }
    }
}

/// Calls `$body` with the type alias `$K` bound to the kernel type of `$kind`.
#[macro_export]
macro_rules! with_kernel {
    ($kind:expr, $K:ident => $body:expr) => {
        match $kind {
            $crate::kernel::KernelKind::Zhang2022 => {
                type $K = $crate::kernel::Zhang2022;
                $body
            }
            $crate::kernel::KernelKind::CubicSpline => {
                type $K = $crate::kernel::CubicSpline;
                $body
            }
            $crate::kernel::KernelKind::WendlandC2 => {
                type $K = $crate::kernel::WendlandC2;
                $body
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ W dA in polar coordinates, composite Gauss-Legendre (5 points) on n panels in q.
    /// Panel edges are placed at the kernels' breakpoints (q = 1, 2) so each panel is smooth;
    /// the singular zhang2022 integrand W·r is finite (α_D (1 + q (3-q)³) h) and smooth.
    fn integral(kind: KernelKind, h: f64) -> f64 {
        let gx = [
            -0.906_179_845_938_664,
            -0.538_469_310_105_683,
            0.0,
            0.538_469_310_105_683,
            0.906_179_845_938_664,
        ];
        let gw = [
            0.236_926_885_056_189,
            0.478_628_670_499_366,
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
        ];
        let n = 400;
        let mut sum = 0.0;
        for k in 0..n {
            let a = 2.0 * h * k as f64 / n as f64;
            let b = 2.0 * h * (k + 1) as f64 / n as f64;
            for (x, w) in gx.iter().zip(gw) {
                let r = 0.5 * (a + b) + 0.5 * (b - a) * x;
                // For zhang2022 use the exact integrand, without the Q_FLOOR clamp.
                let wr = match kind {
                    KernelKind::Zhang2022 => {
                        let q = r / h;
                        5.0 / (136.0 * PI * h * h) * (1.0 / q + (3.0 - q).powi(3)) * r
                    }
                    _ => kind.w(r, h) * r,
                };
                sum += 0.5 * (b - a) * w * wr;
            }
        }
        2.0 * PI * sum
    }

    #[test]
    fn every_kernel_is_normalised() {
        for kind in KernelKind::ALL {
            for h in [0.01, 0.37, 1.0, 2.5] {
                let i = integral(kind, h);
                assert!(
                    (i - 1.0).abs() < 1e-6,
                    "{}: ∫W dA = {i} at h = {h}",
                    kind.name()
                );
            }
        }
    }

    #[test]
    fn gradient_matches_numerical_derivative() {
        for kind in KernelKind::ALL {
            let h = 0.3;
            // Stay clear of q = 0, the breakpoint q = 1 of the spline and the edge q = 2.
            for k in 1..200 {
                let q = 0.05 + 1.9 * k as f64 / 200.0;
                if (q - 1.0).abs() < 1e-3 || q > 1.99 {
                    continue;
                }
                let r = q * h;
                let e = 1e-6 * h;
                let num = (kind.w(r + e, h) - kind.w(r - e, h)) / (2.0 * e);
                let ana = kind.dw_dr(r, h);
                let scale = ana.abs().max(kind.w(h, h) / h);
                assert!(
                    (num - ana).abs() < 1e-6 * scale,
                    "{} at q = {q}: numerical {num}, analytic {ana}",
                    kind.name()
                );
                let gf = kind.grad_factor(r, h);
                assert!((gf * r - ana).abs() < 1e-12 * scale);
            }
        }
    }

    #[test]
    fn gradient_sums_to_zero_over_a_full_lattice() {
        for kind in KernelKind::ALL {
            let dx = 0.1;
            let h = 1.3 * dx;
            let (mut sx, mut sy, mut mag) = (0.0, 0.0, 0.0);
            for i in -5i32..=5 {
                for j in -5i32..=5 {
                    if i == 0 && j == 0 {
                        continue;
                    }
                    let (x, y) = (i as f64 * dx, j as f64 * dx);
                    let r = (x * x + y * y).sqrt();
                    let f = kind.grad_factor(r, h);
                    sx += f * x;
                    sy += f * y;
                    mag += (f * r).abs();
                }
            }
            assert!(
                sx.abs() < 1e-12 * mag && sy.abs() < 1e-12 * mag,
                "{}",
                kind.name()
            );
        }
    }

    #[test]
    fn grad_factor_at_agrees_with_grad_factor() {
        for kind in KernelKind::ALL {
            for h in [0.0013, 0.37, 2.5] {
                crate::with_kernel!(kind, K => {
                    let s = K::scale(h);
                    // Relative to the value, and to the kernel's scale near q = 2, where
                    // (1 − q/2)³ magnifies the rounding of q.
                    let scale = K::grad_factor(h, h).abs();
                    for k in 0..=2200 {
                        let r = h * k as f64 * 1e-3;
                        let (a, b) = (K::grad_factor(r, h), K::grad_factor_at(r, &s));
                        assert!(
                            (a - b).abs() <= 1e-13 * (a.abs() + scale),
                            "{kind:?} h {h} r {r}: {a} vs {b}"
                        );
                    }
                });
            }
        }
    }

    #[test]
    fn zero_beyond_the_support() {
        for kind in KernelKind::ALL {
            for h in [0.01, 1.0] {
                for r in [2.0 * h * (1.0 + 1e-12), 2.1 * h, 5.0 * h, 1e9] {
                    assert_eq!(kind.w(r, h), 0.0, "{}", kind.name());
                    assert_eq!(kind.dw_dr(r, h), 0.0, "{}", kind.name());
                    assert_eq!(kind.grad_factor(r, h), 0.0, "{}", kind.name());
                }
            }
        }
    }

    #[test]
    fn standard_kernels_vanish_smoothly_at_the_edge_but_zhang2022_jumps() {
        let h = 1.0;
        for kind in [KernelKind::CubicSpline, KernelKind::WendlandC2] {
            assert!(kind.w(2.0 * h - 1e-9, h) < 1e-20);
            assert!(kind.dw_dr(2.0 * h - 1e-9, h).abs() < 1e-12);
        }
        // Documented defect of Eq. 9: W(2) = 1.5 α_D and dW/dq(2) = -3.25 α_D.
        let a = 5.0 / (136.0 * PI);
        assert!((KernelKind::Zhang2022.w(2.0, h) - 1.5 * a).abs() < 1e-15);
        assert!((KernelKind::Zhang2022.dw_dr(2.0, h) + 3.25 * a).abs() < 1e-15);
    }

    /// First moment −∫ x ∂W/∂x dA, which an SPH gradient needs to equal 1. By parts it is
    /// 1 − π (2h)² W(2h)/… : exactly 1 for kernels that vanish at the edge, and
    /// 1 − 4π h² · 1.5 α_D = 1 − 30/136 for zhang2022.
    fn first_moment(kind: KernelKind, h: f64) -> f64 {
        // −∫ x² (dW/dr)/r dA = −π ∫ r² dW/dr dr (polar), midpoint rule on a fine grid.
        let n = 200_000;
        let dr = 2.0 * h / n as f64;
        let mut s = 0.0;
        for k in 0..n {
            let r = (k as f64 + 0.5) * dr;
            s += r * r * kind.dw_dr(r, h) * dr;
        }
        -PI * s
    }

    #[test]
    fn first_moment_is_one_except_for_zhang2022() {
        for kind in KernelKind::ALL
            .into_iter()
            .filter(|k| *k != KernelKind::Zhang2022)
        {
            assert!(
                (first_moment(kind, 0.7) - 1.0).abs() < 1e-6,
                "{}",
                kind.name()
            );
        }
        let m = first_moment(KernelKind::Zhang2022, 0.7);
        assert!(
            (m - (1.0 - 30.0 / 136.0)).abs() < 1e-4,
            "zhang2022 moment {m}"
        );
    }

    /// The discrete first moment −Σ_j V x_j ∂W/∂x on a square lattice (spacing 1, h = η),
    /// the factor by which an SPH pressure gradient is off on a perfect lattice. These are
    /// the values `docs/model.md` quotes.
    fn lattice_moment(kind: KernelKind, eta: f64) -> f64 {
        let mut m = 0.0;
        for i in -6i32..=6 {
            for j in -6i32..=6 {
                if i == 0 && j == 0 {
                    continue;
                }
                let r = ((i * i + j * j) as f64).sqrt();
                m -= (i * i) as f64 * kind.grad_factor(r, eta);
            }
        }
        m
    }

    #[test]
    fn lattice_first_moments_quoted_in_the_docs() {
        for (kind, eta, quoted) in [
            (KernelKind::Zhang2022, 1.3, 0.751),
            (KernelKind::WendlandC2, 1.3, 0.974),
            (KernelKind::WendlandC2, 1.5, 0.997),
        ] {
            let m = lattice_moment(kind, eta);
            assert!(
                (m - quoted).abs() < 5e-4,
                "{} at h/dx = {eta}: {m}",
                kind.name()
            );
        }
    }

    #[test]
    fn zhang2022_is_finite_near_zero_and_gradient_zero_at_zero() {
        let h = 0.1;
        for r in [0.0, 1e-30, 1e-12, 1e-6] {
            assert!(KernelKind::Zhang2022.w(r, h).is_finite());
            assert!(KernelKind::Zhang2022.dw_dr(r, h).is_finite());
        }
        assert_eq!(KernelKind::Zhang2022.grad_factor(0.0, h), 0.0);
        // Below the floor the value is held at the floor.
        assert_eq!(
            KernelKind::Zhang2022.w(1e-9 * h, h),
            KernelKind::Zhang2022.w(Q_FLOOR * h, h)
        );
    }

    #[test]
    fn kernels_are_positive_and_decreasing_inside_support() {
        for kind in KernelKind::ALL {
            let h = 1.0;
            let mut prev = f64::INFINITY;
            for k in 1..200 {
                let r = 2.0 * k as f64 / 200.0 - 1e-9;
                let w = kind.w(r, h);
                assert!(w > 0.0 && w <= prev, "{} at r = {r}", kind.name());
                prev = w;
            }
        }
    }
}
