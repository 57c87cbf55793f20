//! Steps 2-4 of the model: the local curve through a particle's same-phase interface
//! neighbours (Eqs. 12-13, 16), its curvature and normal, the orientation (Eqs. 14-15), the
//! band thickness and the force per unit mass (Eq. 7 normalised, see the module doc).

use super::{weight, Curve, FitPoints, Inputs, Magnitude, NormalSign, Params, Scratch, Split};
use crate::neighbours::periodic::Periodic;
use crate::neighbours::CellGrid;
use crate::particles::{Fluid, V2};
use crate::surface::{Interface, SurfaceState};
use rayon::prelude::*;

/// Puts the interface and free-surface particles on a grid of their own (cells of the fit
/// radius times the largest h), for the wider fit stencil; `scratch.sorted` lists them in
/// the grid's order. False when there are none.
pub fn sort_members(
    params: &Params,
    fluid: &Fluid,
    periodic: Periodic,
    flags: &[Interface],
    scratch: &mut Scratch,
) -> bool {
    let (pos, h) = (&fluid.pos, &fluid.h);
    scratch.members.clear();
    scratch.members.extend((0..fluid.len() as u32).filter(|&i| {
        matches!(
            flags[i as usize],
            Interface::Interface | Interface::FreeSurface
        )
    }));
    scratch.member_pos.clear();
    scratch
        .member_pos
        .extend(scratch.members.iter().map(|&i| pos[i as usize]));
    if scratch.members.is_empty() {
        return false;
    }
    let hmax = scratch
        .members
        .iter()
        .map(|&i| h[i as usize])
        .fold(0.0, f64::max);
    let (lo, hi) = scratch.member_pos.iter().fold(
        (V2::repeat(f64::INFINITY), V2::repeat(f64::NEG_INFINITY)),
        |(a, b), p| (a.inf(p), b.sup(p)),
    );
    let reach = params.fit_radius * hmax;
    let (mut lo, mut hi) = (lo - V2::repeat(reach), hi + V2::repeat(reach));
    // Along a periodic axis the grid is the periodic length, and wraps round.
    let axes = [periodic.on(0), periodic.on(1)];
    for k in 0..2 {
        if axes[k] {
            lo[k] = periodic.lo()[k];
            hi[k] = lo[k] + periodic.length(k);
        }
    }
    scratch.grid.reshape_periodic(lo, hi, reach, axes);
    scratch
        .grid
        .sort(&scratch.member_pos, &mut scratch.keys, &mut scratch.perm);
    scratch.sorted.clear();
    scratch
        .sorted
        .extend(scratch.perm.iter().map(|&k| scratch.members[k as usize]));
    // The stencils read the members' positions and phases in the grid's order: from
    // contiguous columns rather than by particle index.
    scratch.sorted_pos.clear();
    scratch
        .sorted_pos
        .extend(scratch.sorted.iter().map(|&j| pos[j as usize]));
    scratch.sorted_phase.clear();
    scratch
        .sorted_phase
        .extend(scratch.sorted.iter().map(|&j| fluid.phase[j as usize]));
    true
}

/// What the fit gives a particle.
#[derive(Debug, Clone, Copy)]
pub struct Fitted {
    kappa: f64,
    normal: V2,
    band: f64,
    accel: V2,
}

/// r² below which a member is in the stencil of a particle with fit radius `rfit`: a little
/// above r_fit² (by far more than the roundings of r², √ and r_fit²), so that the fit
/// (r² < r_fit²) and the curvature smoothing (r < r_fit) each take their own test on the
/// same candidates.
#[inline(always)]
pub(super) fn stencil_bound(rfit: f64) -> f64 {
    rfit * rfit * (1.0 + 1e-12)
}

/// Lists the stencil of each member (in the order of `scratch.members`) into
/// `scratch.stencils`: the members j ≠ i the fit goes through (of i's phase, or of every
/// phase) within [`stencil_bound`] of i, in the grid's order. The fit and the smoothing
/// read it instead of searching the grid each.
pub fn stencils(params: &Params, fluid: &Fluid, periodic: Periodic, scratch: &mut Scratch) {
    let members = Members {
        grid: &scratch.grid,
        sorted: &scratch.sorted,
        sorted_pos: &scratch.sorted_pos,
        sorted_phase: &scratch.sorted_phase,
        periodic,
        all_phases: params.fit_points == FitPoints::AllPhases,
    };
    let list = &scratch.members;
    let (pos, h, phase) = (&fluid.pos, &fluid.h, &fluid.phase);
    scratch.stencils.build(list.len(), |k, out| {
        let i = list[k] as usize;
        let bound = stencil_bound(params.fit_radius * h[i]);
        members.visit(i, pos[i], phase[i], bound, |j| out.push(j));
    });
}

/// Fits every interface and free-surface particle: κ, n, ℓ and f_S/ρ in `state`; κ = NaN
/// where there are too few points or the fit is degenerate. The members are fitted in
/// parallel (each into `scratch.fitted`), then written to their rows.
pub fn fit(params: &Params, inp: &Inputs, scratch: &mut Scratch, state: &mut SurfaceState) {
    let flags = &state.flag;
    let periodic = inp.fluid_lists.periodic();
    let (lighter, other_rho) = (&scratch.lighter, &scratch.other_rho);
    let stencils = &scratch.stencils;
    scratch.fitted.clear();
    scratch.fitted.resize(scratch.members.len(), None);
    scratch
        .fitted
        .par_iter_mut()
        .zip(scratch.members.par_iter())
        .enumerate()
        .with_min_len(8)
        .for_each(|(k, (out, &i))| {
            let i = i as usize;
            let sides = Sides {
                light: lighter[i],
                other_rho: other_rho[i],
            };
            let stencil = Stencil {
                fluid: inp.fluid,
                periodic,
                members: stencils.get(k),
            };
            *out = fit_one(params, &stencil, inp.volume, &sides, flags[i], i);
        });
    for (f, &i) in scratch.fitted.iter().zip(&scratch.members) {
        let i = i as usize;
        match f {
            Some(f) => {
                state.kappa[i] = f.kappa;
                state.normal[i] = f.normal;
                state.band[i] = f.band;
                state.accel[i] = f.accel;
            }
            None => state.kappa[i] = f64::NAN,
        }
    }
}

/// The interface particles on their grid.
struct Members<'a> {
    grid: &'a CellGrid,
    periodic: Periodic,
    sorted: &'a [u32],
    /// Their positions, in the grid's order.
    sorted_pos: &'a [V2],
    /// Their phases, in the grid's order.
    sorted_phase: &'a [u8],
    /// Whether the fit goes through the other phases' interface particles too.
    all_phases: bool,
}

impl Members<'_> {
    /// Calls `f(j)` for the members j ≠ i (at `xi`, of phase `phi`) that the fit goes
    /// through with |x_j − x_i|² < `bound`, in the grid's order.
    fn visit(&self, i: usize, xi: V2, phi: u8, bound: f64, mut f: impl FnMut(u32)) {
        let (per, all) = (self.periodic, self.all_phases);
        self.grid.for_each_candidate_range(xi, |range| {
            let (xs, phs) = (
                &self.sorted_pos[range.clone()],
                &self.sorted_phase[range.clone()],
            );
            for ((&xj, &phj), &j) in xs.iter().zip(phs).zip(&self.sorted[range]) {
                if (phj == phi || all)
                    && per.image(xj - xi).norm_squared() < bound
                    && j as usize != i
                {
                    f(j);
                }
            }
        });
    }
}

/// A member's stencil ([`stencils`]) with what the fit reads of it.
struct Stencil<'a> {
    fluid: &'a Fluid,
    periodic: Periodic,
    members: &'a [u32],
}

/// A point of a particle's fit: the member j, x_j − x_i, whether j is of i's phase, and the
/// fit weight (1 − (r/r_fit)²)².
#[derive(Debug, Clone, Copy)]
struct Point {
    j: usize,
    d: V2,
    same: bool,
    w: f64,
}

thread_local! {
    /// Each worker's list of the fit points of the particle it is fitting: gathered once,
    /// read by the three passes of the fit (grown in the first steps, then reused).
    static POINTS: std::cell::RefCell<Vec<Point>> = std::cell::RefCell::new(Vec::with_capacity(256));
}

/// What particle i's fit reads of the other side: the lighter side's direction and the
/// density of the nearest particle of another phase.
struct Sides {
    light: V2,
    other_rho: f64,
}

/// The fit of particle i (flag `fl`, the other side `sides`) through its stencil, or None.
fn fit_one(
    params: &Params,
    stencil: &Stencil,
    vol: &[f64],
    sides: &Sides,
    fl: Interface,
    i: usize,
) -> Option<Fitted> {
    let Fluid { pos, h, phase, .. } = stencil.fluid;
    let (xi, phi, per) = (pos[i], phase[i], stencil.periodic);
    let rfit = params.fit_radius * h[i];
    let rfit2 = rfit * rfit;
    POINTS.with_borrow_mut(|points| {
        points.clear();
        for &j in stencil.members {
            let j = j as usize;
            let d = per.image(pos[j] - xi);
            if d.norm_squared() < rfit2 {
                // The fit weight (1 − (r/r_fit)²)².
                let w = weight(d.norm() / rfit);
                let same = phase[j] == phi;
                points.push(Point { j, d, same, w });
            }
        }
        fit_points(params, stencil.fluid, vol, sides, fl, i, points)
    })
}

/// The fit of particle i through its fit points (i itself excluded from `points`).
fn fit_points(
    params: &Params,
    fluid: &Fluid,
    vol: &[f64],
    sides: &Sides,
    fl: Interface,
    i: usize,
    points: &[Point],
) -> Option<Fitted> {
    let light = sides.light;
    let Fluid { rho, h, .. } = fluid;
    let hi = h[i];
    if 1 + points.len() < params.min_fit_points {
        return None;
    }
    // Principal direction of the points around i (i included), weighted.
    let (mut sw, mut c) = (1.0, V2::zeros());
    for p in points {
        sw += p.w;
        c += p.w * p.d;
    }
    let c = c / sw;
    let (mut cxx, mut cxy, mut cyy) = (c.x * c.x, c.x * c.y, c.y * c.y);
    for p in points {
        let e = p.d - c;
        cxx += p.w * e.x * e.x;
        cxy += p.w * e.x * e.y;
        cyy += p.w * e.y * e.y;
    }
    let theta = 0.5 * (2.0 * cxy).atan2(cxx - cyy);
    let t = V2::new(theta.cos(), theta.sin());
    let n0 = V2::new(-t.y, t.x);
    // Weighted least squares y = a0 + a1 s + a2 q, q = s² (quadratic) or s² + y² (circle)
    // (normal equations, 3x3), and the band thickness from a strip of half-length 2h along
    // the tangent.
    let mut m = [[0.0f64; 3]; 3];
    let mut b = [0.0f64; 3];
    let mut add = |s: f64, y: f64, w: f64| {
        let p3 = basis(params.curve, s, y);
        for r in 0..3 {
            for q in 0..3 {
                m[r][q] += w * p3[r] * p3[q];
            }
            b[r] += w * p3[r] * y;
        }
    };
    add(0.0, 0.0, 1.0);
    let strip = 2.0 * hi;
    let mut ell = vol[i] * weight(0.0);
    for p in points {
        let (s, y) = (p.d.dot(&t), p.d.dot(&n0));
        add(s, y, p.w);
        if p.same && y.abs() < strip {
            ell += vol[p.j] * weight(s / strip);
        }
    }
    // ∫ (1 − (s/L)²)² ds over [−L, L] = 16 L/15.
    let ell = ell / (16.0 * strip / 15.0);
    let a = solve3(m, b, hi)?;
    let (a1, a2) = (a[1], a[2]);
    let g = (1.0 + a1 * a1).sqrt();
    let k = curvature(params.curve, a, g)?;
    let nl = (-a1 * t + n0) / g; // unit normal on the +y side
    let mut nn = if a2 >= 0.0 { nl } else { -nl };
    if params.normal_sign == NormalSign::DensityGradient && light.dot(&nn) < 0.0 {
        nn = -nn;
    }
    let two_sided = fl == Interface::Interface;
    let sigma = params.sigma;
    // ρ_i over the side's share of σκ: 2ρ_i for half, ρ_i + ρ_o for the density's share.
    let rho_share = match (two_sided, params.split) {
        (false, _) => rho[i],
        (true, Split::Volume) => 2.0 * rho[i],
        (true, Split::Mass) => rho[i] + sides.other_rho,
    };
    Some(Fitted {
        kappa: k,
        normal: nn,
        band: ell,
        accel: match params.magnitude {
            Magnitude::Laplace => sigma * k * nn / (ell * rho_share),
            Magnitude::Literal => 2.0 * sigma * k * nn,
        },
    })
}

/// The fit's basis at a point (s, y) of the local frame: y = a0 + a1 s + a2 q with q = s²
/// (quadratic) or s² + y² (circle).
#[inline(always)]
fn basis(curve: Curve, s: f64, y: f64) -> [f64; 3] {
    match curve {
        Curve::Quadratic => [1.0, s, s * s],
        Curve::Circle => [1.0, s, s * s + y * y],
    }
}

/// The curvature at s = 0 of the fitted curve with coefficients `a`, g = (1 + a1²)^½:
/// 2|a2|/g³ (quadratic) or 2|a2|/(g² − 4 a0 a2)^½ (circle; None when no real circle).
fn curvature(curve: Curve, a: [f64; 3], g: f64) -> Option<f64> {
    match curve {
        Curve::Quadratic => Some(2.0 * a[2].abs() / (g * g * g)),
        Curve::Circle => {
            let r2 = g * g - 4.0 * a[0] * a[2];
            (r2 > 0.0).then(|| 2.0 * a[2].abs() / r2.sqrt())
        }
    }
}

/// Solves the 3x3 system by Cramer's rule; None when it is singular relative to its scale
/// (lengths scaled by h).
fn solve3(m: [[f64; 3]; 3], b: [f64; 3], h: f64) -> Option<[f64; 3]> {
    // Scale s by h so the matrix entries are O(1): columns/rows 1 and 2 carry h and h².
    let sc = [1.0, h, h * h];
    let mut a = [[0.0; 3]; 3];
    let mut bb = [0.0; 3];
    for r in 0..3 {
        for q in 0..3 {
            a[r][q] = m[r][q] / (sc[r] * sc[q]);
        }
        bb[r] = b[r] / sc[r];
    }
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(&a);
    let scale = a[0][0] * a[1][1] * a[2][2];
    if d.is_nan() || d.abs() <= 1e-8 * scale.abs() || scale == 0.0 {
        return None;
    }
    let mut x = [0.0; 3];
    for k in 0..3 {
        let mut ak = a;
        for r in 0..3 {
            ak[r][k] = bb[r];
        }
        x[k] = det(&ak) / d / sc[k];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fits points of an arc of radius `r` spanning ±`half` (angle), weighted like the model
    /// (weights (1 − (d/L)²)² with L the span's chord half-length), and returns κ r.
    fn arc_kappa_r(curve: Curve, r: f64, half: f64, n: usize) -> f64 {
        let l = r * half.sin() * 1.0001;
        let mut m = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for k in 0..=2 * n {
            let th = -half + half * k as f64 / n as f64;
            // The arc through the origin, centre at (0, r): y towards the centre.
            let (s, y) = (r * th.sin(), r * (1.0 - th.cos()));
            let w = weight((s * s + y * y).sqrt() / l);
            let p = basis(curve, s, y);
            for i in 0..3 {
                for j in 0..3 {
                    m[i][j] += w * p[i] * p[j];
                }
                b[i] += w * p[i] * y;
            }
        }
        let a = solve3(m, b, 0.1 * l).unwrap();
        curvature(curve, a, (1.0 + a[1] * a[1]).sqrt()).unwrap() * r
    }

    #[test]
    fn the_circle_fit_is_exact_on_an_arc_and_the_quadratic_reads_high() {
        // A span of ±L = ±0.52 R: the 5h stencil at R/Δx = 12.5, h = 1.3 Δx.
        let half = (0.52f64).asin();
        let circle = arc_kappa_r(Curve::Circle, 0.25, half, 12);
        let quadratic = arc_kappa_r(Curve::Quadratic, 0.25, half, 12);
        assert!((circle - 1.0).abs() < 1e-9, "circle κR = {circle}");
        // The quadratic's bias is of order (L/R)²/7 (module doc): 0.52²/7 = 3.9 %.
        assert!(
            quadratic > 1.02 && quadratic < 1.06,
            "quadratic κR = {quadratic}"
        );
        // On a narrower span the bias falls as (L/R)².
        let narrow = arc_kappa_r(Curve::Quadratic, 0.25, (0.26f64).asin(), 12);
        let ratio = (narrow - 1.0) / (quadratic - 1.0);
        assert!(ratio > 0.2 && ratio < 0.3, "bias ratio {ratio}");
    }

    #[test]
    fn the_circle_fit_of_a_straight_line_has_no_curvature() {
        let mut m = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for k in -6..=6 {
            let s = 0.01 * k as f64;
            let y = 0.002 + 0.3 * s;
            let p = basis(Curve::Circle, s, y);
            for i in 0..3 {
                for j in 0..3 {
                    m[i][j] += p[i] * p[j];
                }
                b[i] += p[i] * y;
            }
        }
        let a = solve3(m, b, 0.013).unwrap();
        let k = curvature(Curve::Circle, a, (1.0 + a[1] * a[1]).sqrt()).unwrap();
        assert!(k.abs() < 1e-8, "κ = {k}");
    }

    #[test]
    fn solve3_recovers_a_parabola() {
        let (a0, a1, a2) = (0.01, -0.3, 2.5);
        let mut m = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for k in -3..=3 {
            let s = k as f64 * 0.01;
            let y = a0 + a1 * s + a2 * s * s;
            let p = [1.0, s, s * s];
            for r in 0..3 {
                for q in 0..3 {
                    m[r][q] += p[r] * p[q];
                }
                b[r] += p[r] * y;
            }
        }
        let x = solve3(m, b, 0.013).unwrap();
        assert!((x[0] - a0).abs() < 1e-12 && (x[1] - a1).abs() < 1e-10 && (x[2] - a2).abs() < 1e-7);
    }
}
