//! The outline of a phase's body: the C = ½ iso-contour of a kernel-smoothed colour
//! function, traced by marching squares, and the circularity of Hysing et al. (2009) from
//! it.
//!
//! C(x) = Σ_{j ∈ body} V_j W(x − x_j, h) / max(1, Σ_j V_j W(x − x_j, h)) over every fluid
//! particle j (Shepard-normalised where the support is full, so C = ½ sits midway between
//! the body's outer particles and the other phase's; the plain sum at a free surface), with the Wendland C2 kernel at h = 2.5 Δx, Δx = (median V)^½, sampled on a
//! grid of spacing Δx/2 over the body's bounding box widened by 3h. Marching squares
//! (saddle cells resolved by the cell-centre value) gives line segments with linearly
//! interpolated ends; the perimeter is their total length (every loop: a body broken in
//! pieces has a long outline). Circularity = 2(π A)^½ / P with A the body's area from its
//! particle volumes, Σ V_j: 1 for a disk, 2√π/4 ≈ 0.886 for a square.
//!
//! Validated on synthetic particle sets (`contour_of_synthetic_shapes`): lattice-cut disk,
//! ellipse and a disk dimpled by a mode-5 wave at 30 Δx to the radius within 0.5 % of their
//! perimeters (measured 0.02 %, 0.07 %, 0.34 %); h = 2.5 Δx smooths the lattice's staircase
//! (at 1.3 Δx the disk's contour was 1.6 % too long) but rounds corners by about h, so a
//! square needs some 250 Δx to a side for 0.5 %. On the benchmark's own bubble at t = 3
//! (Hysing et al.'s three groups' outlines filled into the lattice of R/Δx = 20,
//! `contour_of_the_benchmark_bubble`) it reads the circularity 0.40-0.41 % high.

use solver::kernel::{Kernel, WendlandC2};
use solver::particles::V2;

/// What the contour gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outline {
    /// Length of the C = ½ contour, m.
    pub perimeter: f64,
    /// Σ V_j over the body's particles, m².
    pub area: f64,
    /// 2(π A)^½ / P.
    pub circularity: f64,
}

/// The outline of the particles with `member[j]` among all particles at `pos` with
/// volumes `vol`.
pub fn outline(pos: &[V2], vol: &[f64], member: &[bool]) -> Outline {
    let area: f64 = vol
        .iter()
        .zip(member)
        .filter(|(_, &m)| m)
        .map(|(v, _)| v)
        .sum();
    let nan = Outline {
        perimeter: f64::NAN,
        area,
        circularity: f64::NAN,
    };
    let mut vs: Vec<f64> = vol.to_vec();
    if vs.is_empty() || !member.iter().any(|&m| m) {
        return nan;
    }
    vs.sort_by(f64::total_cmp);
    let dx = vs[vs.len() / 2].sqrt();
    let h = 2.5 * dx;
    let reach = 2.0 * h;
    let (mut lo, mut hi) = (V2::repeat(f64::INFINITY), V2::repeat(f64::NEG_INFINITY));
    for (p, _) in pos.iter().zip(member).filter(|(_, &m)| m) {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    lo -= V2::repeat(3.0 * h);
    hi += V2::repeat(3.0 * h);
    let s = 0.5 * dx;
    let nx = ((hi.x - lo.x) / s).ceil() as usize + 1;
    let ny = ((hi.y - lo.y) / s).ceil() as usize + 1;
    // Particles on a coarse grid of cells `reach` wide, for the sums at the grid points.
    let cells = Bins::new(pos, lo, reach, (hi - lo) / reach);
    let mut c = vec![0.0f64; nx * ny];
    for iy in 0..ny {
        for ix in 0..nx {
            let x = lo + V2::new(ix as f64 * s, iy as f64 * s);
            let (mut inside, mut all) = (0.0, 0.0);
            cells.visit(x, |j| {
                let r = (x - pos[j]).norm();
                if r < reach {
                    let w = vol[j] * WendlandC2::w(r, h);
                    all += w;
                    if member[j] {
                        inside += w;
                    }
                }
            });
            // Normalised where the support is full (the fluids on both sides of an
            // interface), the plain sum where it is not (a free surface: void outside).
            c[iy * nx + ix] = inside / all.max(1.0);
        }
    }
    let perimeter = marching_squares_length(&c, nx, ny, s, 0.5);
    Outline {
        perimeter,
        area,
        circularity: 2.0 * (std::f64::consts::PI * area).sqrt() / perimeter,
    }
}

/// Total length of the `level` iso-contour of the field `c` (row-major, nx × ny samples
/// spaced `s`).
pub fn marching_squares_length(c: &[f64], nx: usize, ny: usize, s: f64, level: f64) -> f64 {
    let mut total = 0.0;
    // Where the contour crosses the edge from corner a (value va, at pa) to corner b.
    let cross = |va: f64, vb: f64, pa: V2, pb: V2| pa + (pb - pa) * ((level - va) / (vb - va));
    for iy in 0..ny.saturating_sub(1) {
        for ix in 0..nx.saturating_sub(1) {
            let v = [
                c[iy * nx + ix],
                c[iy * nx + ix + 1],
                c[(iy + 1) * nx + ix + 1],
                c[(iy + 1) * nx + ix],
            ];
            let p = [
                V2::new(0.0, 0.0),
                V2::new(s, 0.0),
                V2::new(s, s),
                V2::new(0.0, s),
            ];
            let above: Vec<bool> = v.iter().map(|&x| x >= level).collect();
            // Points on the edges k = (k, k+1) the contour crosses, in edge order.
            let mut pts: Vec<(usize, V2)> = Vec::with_capacity(4);
            for k in 0..4 {
                let l = (k + 1) % 4;
                if above[k] != above[l] {
                    pts.push((k, cross(v[k], v[l], p[k], p[l])));
                }
            }
            match pts.len() {
                2 => total += (pts[0].1 - pts[1].1).norm(),
                4 => {
                    // Saddle: the centre value decides which corners connect.
                    let centre = 0.25 * (v[0] + v[1] + v[2] + v[3]);
                    let (a, b) = if (centre >= level) == above[0] {
                        // Corner 0's region joins the centre: separate corners 1 and 3.
                        ((0, 1), (2, 3))
                    } else {
                        ((3, 0), (1, 2))
                    };
                    let seg = |e0: usize, e1: usize| {
                        let find = |e: usize| pts.iter().find(|(k, _)| *k == e).unwrap().1;
                        (find(e0) - find(e1)).norm()
                    };
                    total += seg(a.0, a.1) + seg(b.0, b.1);
                }
                _ => {}
            }
        }
    }
    total
}

/// Particle indices binned on a uniform grid.
struct Bins {
    lo: V2,
    cell: f64,
    nx: usize,
    ny: usize,
    start: Vec<usize>,
    items: Vec<usize>,
}

impl Bins {
    fn new(pos: &[V2], lo: V2, cell: f64, extent: V2) -> Bins {
        let nx = extent.x.ceil().max(1.0) as usize + 1;
        let ny = extent.y.ceil().max(1.0) as usize + 1;
        let key = |p: &V2| -> Option<usize> {
            let fx = ((p.x - lo.x) / cell).floor();
            let fy = ((p.y - lo.y) / cell).floor();
            if fx < 0.0 || fy < 0.0 || fx >= nx as f64 || fy >= ny as f64 {
                None
            } else {
                Some(fy as usize * nx + fx as usize)
            }
        };
        let mut count = vec![0usize; nx * ny + 1];
        for p in pos {
            if let Some(k) = key(p) {
                count[k + 1] += 1;
            }
        }
        for k in 0..nx * ny {
            count[k + 1] += count[k];
        }
        let mut fill = count.clone();
        let mut items = vec![0usize; count[nx * ny]];
        for (j, p) in pos.iter().enumerate() {
            if let Some(k) = key(p) {
                items[fill[k]] = j;
                fill[k] += 1;
            }
        }
        Bins {
            lo,
            cell,
            nx,
            ny,
            start: count,
            items,
        }
    }

    /// Calls `f` with every particle in the 3x3 cells around `x`.
    fn visit(&self, x: V2, mut f: impl FnMut(usize)) {
        let cx = ((x.x - self.lo.x) / self.cell).floor() as i64;
        let cy = ((x.y - self.lo.y) / self.cell).floor() as i64;
        for dy in -1..=1 {
            for dx in -1..=1 {
                let (ix, iy) = (cx + dx, cy + dy);
                if ix < 0 || iy < 0 || ix >= self.nx as i64 || iy >= self.ny as i64 {
                    continue;
                }
                let k = iy as usize * self.nx + ix as usize;
                for &j in &self.items[self.start[k]..self.start[k + 1]] {
                    f(j);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lattice points (spacing dx, cell centres) inside `shape` among those of a box
    /// [0, 1]², with volumes dx².
    fn lattice(dx: f64, shape: impl Fn(f64, f64) -> bool) -> (Vec<V2>, Vec<f64>, Vec<bool>) {
        lattice_in(dx, 1.0, 1.0, shape)
    }

    /// [`lattice`] in the box [0, width] × [0, height].
    fn lattice_in(
        dx: f64,
        width: f64,
        height: f64,
        shape: impl Fn(f64, f64) -> bool,
    ) -> (Vec<V2>, Vec<f64>, Vec<bool>) {
        let (nx, ny) = (
            (width / dx).round() as usize,
            (height / dx).round() as usize,
        );
        let (mut pos, mut member) = (Vec::new(), Vec::new());
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                pos.push(V2::new(x, y));
                member.push(shape(x, y));
            }
        }
        let vol = vec![dx * dx; pos.len()];
        (pos, vol, member)
    }

    /// Perimeter of a closed curve r(θ) about (0.5, 0.5), by fine polygon.
    fn polar_perimeter(r: impl Fn(f64) -> f64) -> f64 {
        let n = 200_000;
        let pt = |k: usize| {
            let t = k as f64 / n as f64 * std::f64::consts::TAU;
            V2::new(r(t) * t.cos(), r(t) * t.sin())
        };
        (0..n).map(|k| (pt(k + 1) - pt(k)).norm()).sum()
    }

    #[test]
    fn contour_of_synthetic_shapes() {
        let dx = 0.01;
        let pi = std::f64::consts::PI;
        // Disk of radius 0.3.
        let (p, v, m) = lattice(dx, |x, y| (x - 0.5).hypot(y - 0.5) < 0.3);
        let o = outline(&p, &v, &m);
        println!(
            "disk: P = {:.5} (2πR = {:.5}), c = {:.5}",
            o.perimeter,
            2.0 * pi * 0.3,
            o.circularity
        );
        assert!((o.perimeter / (2.0 * pi * 0.3) - 1.0).abs() < 0.005);
        assert!((o.circularity - 1.0).abs() < 0.005);
        // The same disk alone (a free surface: no particles outside).
        let keep: Vec<usize> = (0..p.len()).filter(|&k| m[k]).collect();
        let (pf, vf): (Vec<V2>, Vec<f64>) = keep.iter().map(|&k| (p[k], v[k])).unzip();
        let o = outline(&pf, &vf, &vec![true; pf.len()]);
        println!(
            "free disk: P = {:.5}, c = {:.5}",
            o.perimeter, o.circularity
        );
        assert!((o.perimeter / (2.0 * pi * 0.3) - 1.0).abs() < 0.005);
        // Ellipse with semi-axes 0.35 and 0.2 (perimeter by Ramanujan's second formula).
        let (a, b) = (0.35, 0.2);
        let (p, v, m) = lattice(dx, |x, y| {
            ((x - 0.5) / a).powi(2) + ((y - 0.5) / b).powi(2) < 1.0
        });
        let hh = ((a - b) / (a + b)).powi(2);
        let exact = pi * (a + b) * (1.0 + 3.0 * hh / (10.0 + (4.0 - 3.0 * hh).sqrt()));
        let o = outline(&p, &v, &m);
        let exact_c = 2.0 * pi * (a * b).sqrt() / exact;
        println!(
            "ellipse: P = {:.5} (exact {exact:.5}), c = {:.5} (exact {exact_c:.5})",
            o.perimeter, o.circularity
        );
        assert!((o.perimeter / exact - 1.0).abs() < 0.005);
        assert!((o.circularity / exact_c - 1.0).abs() < 0.005);
        // A dimpled disk r = 0.25 (1 + 0.1 cos 5θ).
        let rd = |t: f64| 0.25 * (1.0 + 0.1 * (5.0 * t).cos());
        let (p, v, m) = lattice(dx, |x, y| {
            let (u, w) = (x - 0.5, y - 0.5);
            u.hypot(w) < rd(w.atan2(u))
        });
        let exact = polar_perimeter(rd);
        let o = outline(&p, &v, &m);
        println!("dimpled: P = {:.5} (exact {exact:.5})", o.perimeter);
        assert!((o.perimeter / exact - 1.0).abs() < 0.005);
        // Square of side 0.5: the contour rounds its corners over about h = 2.5 Δx, which
        // shortens it by about (8 − 2π) h: 2.2 % at a side of 50 Δx, so the square is
        // resolved with 250 Δx to a side.
        let (p, v, m) = lattice(0.002, |x, y| {
            (x - 0.5).abs() < 0.25 && (y - 0.5).abs() < 0.25
        });
        let o = outline(&p, &v, &m);
        println!(
            "square: P = {:.5} (exact 2.0), c = {:.5} (exact {:.5})",
            o.perimeter,
            o.circularity,
            pi.sqrt() / 2.0
        );
        assert!((o.perimeter / 2.0 - 1.0).abs() < 0.005);
        assert!((o.circularity / (pi.sqrt() / 2.0) - 1.0).abs() < 0.005);
    }

    /// Segments of an outline file of the benchmark (`x,y` rows, two per segment).
    fn segments(csv: &str) -> Vec<[V2; 2]> {
        let pts: Vec<V2> = csv
            .lines()
            .skip(1)
            .map(|l| {
                let (x, y) = l.split_once(',').expect("x,y");
                V2::new(x.parse().expect("x"), y.parse().expect("y"))
            })
            .collect();
        pts.chunks_exact(2).map(|p| [p[0], p[1]]).collect()
    }

    /// Whether (x, y) is inside the closed outline made of `segs` (ray casting: the segments
    /// need no order or orientation).
    fn inside(segs: &[[V2; 2]], x: f64, y: f64) -> bool {
        let mut odd = false;
        for [a, b] in segs {
            if (a.y > y) != (b.y > y) && a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y) > x {
                odd = !odd;
            }
        }
        odd
    }

    /// The benchmark's own bubble at t = 3 (Hysing et al. 2009, test case 1, each group's
    /// finest outline), filled into the lattice of the fine level (Δx = 0.0125 m, R/Δx =
    /// 20, cell centres of the 1 × 2 box): the contour reads its circularity within the
    /// 0.5 % the metric is validated to above (measured against each group's own c(3):
    /// +0.41 % for TP2D and MooNMD, +0.40 % for FreeLIFE, reading high as the contour rounds
    /// the skirt's ends; on the medium level's lattice, Δx = 0.025 m, +0.81 / +0.35 /
    /// +0.81 %, printed, not asserted).
    #[test]
    fn contour_of_the_benchmark_bubble() {
        // Each group's c(3): the last sample of the resampled curves the Hysing checks read.
        use crate::reference::hysing::columns;
        let last = |pick: &str| *columns(|h| h == pick)[0].last().expect("samples");
        assert_eq!(last("t"), 3.0, "the curves end at t = 3");
        let c_at_3 = |group: &str| last(&format!("{group}_circularity"));
        let groups = [
            (
                "tp2d",
                include_str!("../../../reference-data/hysing-tc1/tc1_tp2d_c1g1l7_shape_t3.csv"),
            ),
            (
                "freelife",
                include_str!("../../../reference-data/hysing-tc1/tc1_freelife_c1g2l3_shape_t3.csv"),
            ),
            (
                "moonmd",
                include_str!("../../../reference-data/hysing-tc1/tc1_moonmd_c1g3l4_shape_t3.csv"),
            ),
        ];
        for (group, csv) in groups {
            let (segs, c3) = (segments(csv), c_at_3(group));
            for dx in [0.025, 0.0125] {
                let (pos, vol, member) = lattice_in(dx, 1.0, 2.0, |x, y| inside(&segs, x, y));
                let o = outline(&pos, &vol, &member);
                let err = o.circularity / c3 - 1.0;
                println!(
                    "{group} at dx {dx}: c = {:.5} against c(3) = {c3} ({:+.2} %)",
                    o.circularity,
                    100.0 * err
                );
                if dx == 0.0125 {
                    assert!(err.abs() < 0.005, "{group}: {:+.3} %", 100.0 * err);
                }
            }
        }
    }

    #[test]
    fn marching_squares_of_a_linear_field_is_a_straight_line() {
        // c = x over [0, 1]², sampled at spacing 0.1: the ½ contour is the line x = ½, length 1.
        let (n, s) = (11, 0.1);
        let c: Vec<f64> = (0..n * n).map(|k| (k % n) as f64 * s).collect();
        let l = marching_squares_length(&c, n, n, s, 0.5);
        assert!((l - 1.0).abs() < 1e-12, "{l}");
    }
}
