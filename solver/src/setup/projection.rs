//! Initial pressure by projection (`[initial.projection]`): the pressure correction p′ that
//! removes the divergence of the first acceleration field.
//!
//! A weakly compressible start from a hydrostatic column is not the state an incompressible
//! flow starts from: where a bubble is lighter than the liquid, the first accelerations a
//! are not divergence-free, so ∂²ρ/∂t² = −ρ ∇·a ≠ 0 and the start sends sound waves through
//! the box, which ring on the bubble's rise. The incompressible start is the projection of
//! a onto divergence-free fields (Chorin 1968, Math. Comp. 22:745; in its variable-density
//! form, e.g. Bell & Marcus 1992, J. Comput. Phys. 101:334): the p′ with
//!
//!   ∇·((1/ρ) ∇p′) = ∇·a,   (1/ρ) ∂p′/∂n = 0 at the box's sides,   p′ = 0 where there is no fluid,
//!
//! after which a − ∇p′/ρ has no divergence. It is solved here on a cell-centred grid of
//! spacing `cell` × Δx fitted to the domain box (a MAC discretisation: face coefficients
//! 1/ρ_f with ρ_f the mean of the two cells, face accelerations (ρa)_f/ρ_f), with the
//! particles' volumes, densities and accelerations deposited to the cells by bilinear
//! weights and p′ read back by the same weights. A cell whose deposited volume fraction is
//! below ½ holds no fluid (p′ = 0 there: a free surface). Units: p′ in Pa, a in m/s².

use crate::particles::V2;

/// Volume fraction below which a cell holds no fluid.
const FLUID_FRACTION: f64 = 0.5;

/// The cell-centred grid over the domain box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Cells along x and y.
    pub n: [usize; 2],
    /// Lower-left corner of the box, m.
    pub origin: [f64; 2],
    /// Cell sizes along x and y, m (the box divided into whole cells).
    pub d: [f64; 2],
}

impl Grid {
    /// The grid of cells near `spacing` that tiles the box `min`..`max`.
    pub fn fitted(min: [f64; 2], max: [f64; 2], spacing: f64) -> Grid {
        let mut n = [1; 2];
        let mut d = [0.0; 2];
        for k in 0..2 {
            let len = max[k] - min[k];
            n[k] = ((len / spacing).round() as usize).max(1);
            d[k] = len / n[k] as f64;
        }
        Grid { n, origin: min, d }
    }

    fn len(&self) -> usize {
        self.n[0] * self.n[1]
    }

    fn index(&self, i: usize, j: usize) -> usize {
        j * self.n[0] + i
    }

    /// The four cells round `x` and their bilinear weights (weights past the edge folded
    /// onto the edge cells).
    fn stencil(&self, x: V2) -> [(usize, f64); 4] {
        let axis = |k: usize, v: f64| {
            let s = (v - self.origin[k]) / self.d[k] - 0.5;
            let i = s.floor();
            let t = s - i;
            let clamp = |i: f64| (i.max(0.0) as usize).min(self.n[k] - 1);
            [(clamp(i), 1.0 - t), (clamp(i + 1.0), t)]
        };
        let (ax, ay) = (axis(0, x.x), axis(1, x.y));
        let mut out = [(0, 0.0); 4];
        for (m, &(j, wy)) in ay.iter().enumerate() {
            for (l, &(i, wx)) in ax.iter().enumerate() {
                out[2 * m + l] = (self.index(i, j), wx * wy);
            }
        }
        out
    }
}

/// What the particles give each cell.
#[derive(Debug, Clone, Default)]
struct Cells {
    /// Volume-weighted mean density, kg/m³.
    rho: Vec<f64>,
    /// Volume-weighted mean force density ρa, N/m³.
    f: Vec<V2>,
    /// Whether the cell holds fluid.
    fluid: Vec<bool>,
}

fn deposit(grid: &Grid, pos: &[V2], vol: &[f64], rho: &[f64], acc: &[V2]) -> Cells {
    let n = grid.len();
    let (mut w, mut wr, mut wf) = (vec![0.0; n], vec![0.0; n], vec![V2::zeros(); n]);
    for i in 0..pos.len() {
        for (c, wt) in grid.stencil(pos[i]) {
            let wv = wt * vol[i];
            w[c] += wv;
            wr[c] += wv * rho[i];
            wf[c] += wv * rho[i] * acc[i];
        }
    }
    let area = grid.d[0] * grid.d[1];
    let fluid: Vec<bool> = w.iter().map(|&v| v / area >= FLUID_FRACTION).collect();
    let rho = (0..n)
        .map(|c| if w[c] > 0.0 { wr[c] / w[c] } else { 0.0 })
        .collect();
    let f = (0..n)
        .map(|c| {
            if w[c] > 0.0 {
                wf[c] / w[c]
            } else {
                V2::zeros()
            }
        })
        .collect();
    Cells { rho, f, fluid }
}

/// A face between cell `a` and its neighbour `b` along axis `k` (b on the + side).
struct Face {
    a: usize,
    b: usize,
    k: usize,
}

fn faces(grid: &Grid) -> Vec<Face> {
    let mut out = Vec::new();
    for j in 0..grid.n[1] {
        for i in 0..grid.n[0] {
            let a = grid.index(i, j);
            if i + 1 < grid.n[0] {
                out.push(Face {
                    a,
                    b: grid.index(i + 1, j),
                    k: 0,
                });
            }
            if j + 1 < grid.n[1] {
                out.push(Face {
                    a,
                    b: grid.index(i, j + 1),
                    k: 1,
                });
            }
        }
    }
    out
}

/// The discrete problem: per face the coefficient β_f/d_k² and the face acceleration; the
/// cells' divergence of a.
struct Problem {
    faces: Vec<Face>,
    beta: Vec<f64>,
    fluid: Vec<bool>,
    div: Vec<f64>,
}

fn problem(grid: &Grid, cells: &Cells) -> Problem {
    let faces = faces(grid);
    let mut beta = vec![0.0; faces.len()];
    let mut div = vec![0.0; grid.len()];
    for (f, face) in faces.iter().enumerate() {
        let (fa, fb) = (cells.fluid[face.a], cells.fluid[face.b]);
        if !fa && !fb {
            continue;
        }
        let rho_f = match (fa, fb) {
            (true, true) => 0.5 * (cells.rho[face.a] + cells.rho[face.b]),
            (true, false) => cells.rho[face.a],
            _ => cells.rho[face.b],
        };
        let force = |c: usize| {
            if cells.fluid[c] {
                cells.f[c][face.k]
            } else {
                0.0
            }
        };
        let n_fluid = fa as u8 + fb as u8;
        let a_f = (force(face.a) + force(face.b)) / (n_fluid as f64 * rho_f);
        let d = grid.d[face.k];
        beta[f] = 1.0 / (rho_f * d * d);
        div[face.a] += a_f / d;
        div[face.b] -= a_f / d;
    }
    Problem {
        faces,
        beta,
        fluid: cells.fluid.clone(),
        div,
    }
}

impl Problem {
    /// A p = Σ_f β_f (p_c − p_nb) over a fluid cell's faces (p = 0 in cells without fluid),
    /// the negative of the discrete ∇·((1/ρ)∇p); zero in cells without fluid.
    fn apply(&self, p: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = 0.0);
        for (face, &b) in self.faces.iter().zip(&self.beta) {
            if b == 0.0 {
                continue;
            }
            let (pa, pb) = (self.value(p, face.a), self.value(p, face.b));
            out[face.a] += b * (pa - pb);
            out[face.b] += b * (pb - pa);
        }
        for (c, v) in out.iter_mut().enumerate() {
            if !self.fluid[c] {
                *v = 0.0;
            }
        }
    }

    fn value(&self, p: &[f64], c: usize) -> f64 {
        if self.fluid[c] {
            p[c]
        } else {
            0.0
        }
    }

    fn diagonal(&self) -> Vec<f64> {
        let mut d = vec![0.0; self.fluid.len()];
        for (face, &b) in self.faces.iter().zip(&self.beta) {
            d[face.a] += b;
            d[face.b] += b;
        }
        d
    }

    /// Whether every cell holds fluid: every side of the box is then a no-flux face and p′ is
    /// fixed only up to a constant.
    fn enclosed(&self) -> bool {
        self.fluid.iter().all(|&f| f)
    }

    /// RMS of the divergence over the fluid cells, 1/s².
    fn divergence_rms(&self) -> f64 {
        rms_over_fluid(&self.div, &self.fluid)
    }
}

/// RMS of `v` over the cells that hold fluid (0 where none does).
fn rms_over_fluid(v: &[f64], fluid: &[bool]) -> f64 {
    let (s, n) = v
        .iter()
        .zip(fluid)
        .filter(|(_, &f)| f)
        .fold((0.0, 0usize), |(s, n), (d, _)| (s + d * d, n + 1));
    if n == 0 {
        0.0
    } else {
        (s / n as f64).sqrt()
    }
}

/// Solves A p = b by Jacobi-preconditioned conjugate gradients to a relative residual of
/// 1e-12 (b and the iterates kept mean-free when the problem is enclosed, where A is
/// singular with the constants as its null space).
fn solve(pr: &Problem, b: &[f64]) -> Vec<f64> {
    let n = b.len();
    let fluid: Vec<usize> = (0..n).filter(|&c| pr.fluid[c]).collect();
    let mean_free = |v: &mut [f64]| {
        if pr.enclosed() && !fluid.is_empty() {
            let m = fluid.iter().map(|&c| v[c]).sum::<f64>() / fluid.len() as f64;
            fluid.iter().for_each(|&c| v[c] -= m);
        }
    };
    let diag = pr.diagonal();
    let precond = |r: &[f64], z: &mut [f64]| {
        for c in 0..n {
            z[c] = if pr.fluid[c] && diag[c] > 0.0 {
                r[c] / diag[c]
            } else {
                0.0
            };
        }
    };
    let dot = |a: &[f64], b: &[f64]| fluid.iter().map(|&c| a[c] * b[c]).sum::<f64>();
    let mut r: Vec<f64> = (0..n)
        .map(|c| if pr.fluid[c] { b[c] } else { 0.0 })
        .collect();
    mean_free(&mut r);
    let mut x = vec![0.0; n];
    let norm_b = dot(&r, &r).sqrt();
    if norm_b == 0.0 {
        return x;
    }
    let (mut z, mut ap) = (vec![0.0; n], vec![0.0; n]);
    precond(&r, &mut z);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    for _ in 0..10 * n.max(10) {
        pr.apply(&p, &mut ap);
        let alpha = rz / dot(&p, &ap);
        for c in 0..n {
            x[c] += alpha * p[c];
            r[c] -= alpha * ap[c];
        }
        if dot(&r, &r).sqrt() <= 1e-12 * norm_b {
            break;
        }
        precond(&r, &mut z);
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        for c in 0..n {
            p[c] = z[c] + beta * p[c];
        }
    }
    mean_free(&mut x);
    x
}

/// The projection's pressure correction at each particle.
#[derive(Debug, Clone, PartialEq)]
pub struct Correction {
    /// p′ at each particle, Pa (mean-free over the fluid cells when `enclosed`).
    pub p: Vec<f64>,
    /// Fluid in every cell (every side of the box a no-flux face): p′ is fixed only up to a
    /// constant.
    pub enclosed: bool,
    /// RMS over the fluid cells of the grid divergence of a, 1/s².
    pub divergence_rms: f64,
    /// The same of a − ∇p′/ρ on the grid (the solve's residual), 1/s².
    pub residual_rms: f64,
}

/// The correction p′ that makes the deposited acceleration field divergence-free.
/// `vol`: each particle's volume m/ρ, m²; `acc`: its acceleration, m/s².
pub fn correction(grid: &Grid, pos: &[V2], vol: &[f64], rho: &[f64], acc: &[V2]) -> Correction {
    let cells = deposit(grid, pos, vol, rho, acc);
    let pr = problem(grid, &cells);
    let b: Vec<f64> = pr.div.iter().map(|d| -d).collect();
    let pc = solve(&pr, &b);
    let mut ap = vec![0.0; pc.len()];
    pr.apply(&pc, &mut ap);
    // The divergence left on the grid: ∇·a − ∇·((1/ρ)∇p′) = div + A p′.
    let residual: Vec<f64> = pr.div.iter().zip(&ap).map(|(d, a)| d + a).collect();
    let p = pos
        .iter()
        .map(|&x| {
            grid.stencil(x)
                .iter()
                .map(|&(c, w)| w * pr.value(&pc, c))
                .sum()
        })
        .collect();
    Correction {
        p,
        enclosed: pr.enclosed(),
        divergence_rms: pr.divergence_rms(),
        residual_rms: rms_over_fluid(&residual, &pr.fluid),
    }
}

/// RMS grid divergence of the deposited acceleration field, 1/s² (what [`correction`]
/// removes).
pub fn divergence_rms(grid: &Grid, pos: &[V2], vol: &[f64], rho: &[f64], acc: &[V2]) -> f64 {
    problem(grid, &deposit(grid, pos, vol, rho, acc)).divergence_rms()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Particles at the centres of a fine lattice filling the unit box, density 1 below
    /// y = 0.5 and 0.1 above, with the accelerations `acc(x)`.
    fn box_particles(n: usize, acc: impl Fn(V2) -> V2) -> (Vec<V2>, Vec<f64>, Vec<f64>, Vec<V2>) {
        let d = 1.0 / n as f64;
        let mut out = (vec![], vec![], vec![], vec![]);
        for j in 0..n {
            for i in 0..n {
                let x = V2::new((i as f64 + 0.5) * d, (j as f64 + 0.5) * d);
                out.0.push(x);
                out.1.push(d * d);
                out.2.push(if x.y < 0.5 { 1.0 } else { 0.1 });
                out.3.push(acc(x));
            }
        }
        out
    }

    #[test]
    fn a_gradient_field_is_projected_out_entirely() {
        // a = ∇φ/ρ for φ = cos(πx) cos(πy): a pure gradient with zero normal part at the
        // walls, so the corrected field a − ∇p′/ρ should be (nearly) divergence-free.
        let pi = std::f64::consts::PI;
        let grad = |x: V2| {
            V2::new(
                -pi * (pi * x.x).sin() * (pi * x.y).cos(),
                -pi * (pi * x.x).cos() * (pi * x.y).sin(),
            )
        };
        let (pos, vol, rho, _) = box_particles(64, |_| V2::zeros());
        let acc: Vec<V2> = pos.iter().zip(&rho).map(|(&x, &r)| grad(x) / r).collect();
        let grid = Grid::fitted([0.0; 2], [1.0; 2], 2.0 / 64.0);
        let c = correction(&grid, &pos, &vol, &rho, &acc);
        assert!(c.enclosed);
        assert!(c.divergence_rms > 1.0);
        // p′ recovers φ up to its mean (φ has zero mean over the box) within the grid's error.
        let err = pos
            .iter()
            .zip(&c.p)
            .map(|(&x, &p)| (p - (pi * x.x).cos() * (pi * x.y).cos()).abs())
            .fold(0.0, f64::max);
        assert!(err < 0.02, "largest error of p′ {err}");
        assert!(c.residual_rms < 1e-9 * c.divergence_rms);
        let mean = c.p.iter().sum::<f64>() / c.p.len() as f64;
        assert!(mean.abs() < 1e-9, "mean of p′ {mean}");
    }

    #[test]
    fn a_pool_at_rest_without_pressure_projects_to_its_hydrostatic_column() {
        // Fluid below y = 0.5 only, every particle accelerated by gravity alone: the
        // projection must supply the column ρ g (H − y), with p′ = 0 at the first empty
        // cell's centre (H = 0.5 + d/2).
        let (g, n) = (9.81, 64);
        let (pos, vol, rho, acc) = box_particles(n, |_| V2::new(0.0, -g));
        let keep: Vec<usize> = (0..pos.len()).filter(|&i| pos[i].y < 0.5).collect();
        let pick = |v: &Vec<f64>| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let pos: Vec<V2> = keep.iter().map(|&i| pos[i]).collect();
        let acc: Vec<V2> = keep.iter().map(|&i| acc[i]).collect();
        let (vol, rho) = (pick(&vol), pick(&rho));
        let grid = Grid::fitted([0.0; 2], [1.0; 2], 4.0 / n as f64);
        let c = correction(&grid, &pos, &vol, &rho, &acc);
        assert!(!c.enclosed);
        assert!(c.residual_rms < 1e-9 * c.divergence_rms);
        // The column is linear through the cell centres, so the bilinear read-back is
        // exact, clamped below the first centre.
        let top = 0.5 + 0.5 * grid.d[1];
        for (x, p) in pos.iter().zip(&c.p) {
            let exact = rho[0] * g * (top - x.y.max(0.5 * grid.d[1]));
            assert!(
                (p - exact).abs() < 1e-6 * rho[0] * g,
                "p′ {p} against {exact} at y = {}",
                x.y
            );
        }
    }

    #[test]
    fn a_divergence_free_field_needs_no_correction() {
        // a = curl of ψ = sin²(πx) sin²(πy): divergence-free with zero normal part at the
        // walls; its deposit on the grid keeps a small discrete divergence only.
        let pi = std::f64::consts::PI;
        let (s, c) = (|t: f64| (pi * t).sin(), |t: f64| (pi * t).cos());
        let field = |x: V2| {
            V2::new(
                2.0 * pi * s(x.x).powi(2) * s(x.y) * c(x.y),
                -2.0 * pi * s(x.y).powi(2) * s(x.x) * c(x.x),
            )
        };
        let (pos, vol, _, acc) = box_particles(64, field);
        let rho = vec![1.0; pos.len()];
        let grid = Grid::fitted([0.0; 2], [1.0; 2], 2.0 / 64.0);
        let cf = correction(&grid, &pos, &vol, &rho, &acc);
        let largest = cf.p.iter().fold(0.0f64, |m, p| m.max(p.abs()));
        // A pressure of the field's own scale would be |a| L ρ ~ 2π.
        assert!(largest < 0.02, "largest p′ {largest}");
    }
}
