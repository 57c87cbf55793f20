//! The kernel gradient correction (`numerics.kernel_correction = "bonet_lok1999"`): the
//! stage's matrix is the blend of the inverse of M_i = Σ_j V_j (x_j − x_i) ⊗ ∇_iW_ij, fluid
//! neighbours and wall particles summed by brute force, for every kernel, on a disordered
//! lattice by walls and a free surface; where the support is full Σ_j V_j (x_j − x_i) ⊗
//! L_i ∇_iW_ij = I, and on a free surface the gradient is left alone.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use solver::case::{Case, KernelCorrection};
use solver::kernel::KernelKind;
use solver::particles::V2;
use solver::scheme::Simulation;

/// A 0.5 m × 0.3 m block of water at rest in a closed 0.5 m × 0.5 m box (a free surface at
/// y = 0.3 m), with `kernel` and the correction on.
fn tank(kernel: &str) -> Case {
    let text = format!(
        r#"
version = 1
name = "kgc-tank"
domain = {{ min = [0.0, 0.0], max = [0.5, 0.5] }}
walls = {{ sides = ["left", "right", "bottom", "top"] }}
[[phases]]
name = "water"
rho0 = 1000.0
mu = 1e-3
eos = {{ p_r = 1e5, gamma = 7.0 }}
[[blocks]]
phase = "water"
shape = {{ kind = "rectangle", min = [0.0, 0.0], max = [0.5, 0.3] }}
[numerics]
dx = 0.025
kernel = "{kernel}"
eta = 1.5
kernel_correction = "bonet_lok1999"
[time]
end = 1.0
output_interval = 0.1
step = {{ mode = "adaptive" }}
"#
    );
    Case::from_toml_str(&text, "kgc-tank.toml", &[]).expect("valid case")
}

#[test]
fn the_correction_is_the_blended_inverse_of_the_brute_force_moment_matrix() {
    use solver::scheme::kernel_correction::{blended, FILL_FULL, FILL_NONE};
    for kernel in KernelKind::ALL {
        let case = tank(kernel.name());
        assert_eq!(
            case.numerics.kernel_correction,
            KernelCorrection::BonetLok1999
        );
        let mut sim = Simulation::new(&case).unwrap();
        let dx = case.numerics.dx;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for p in sim.fluid.pos.iter_mut() {
            *p += V2::new(rng.gen_range(-0.2..0.2), rng.gen_range(-0.2..0.2)) * dx;
        }
        sim.compute_derivatives();
        let full = sim.settings.full_lattice_divergence;
        let (f, w, d) = (&sim.fluid, &sim.walls, &sim.derived);
        assert_eq!(d.kernel_correction.len(), f.len());
        let (mut worst, mut worst_unit): (f64, f64) = (0.0, 0.0);
        let (mut corrected, mut surface) = (0, 0);
        for i in 0..f.len() {
            let (xi, h) = (f.pos[i], f.h[i]);
            let points = (0..f.len())
                .filter(|&j| j != i)
                .map(|j| (f.pos[j], d.volume[j]))
                .chain((0..w.len()).map(|k| (w.pos[k], w.volume[k])));
            // M = Σ V_j (x_j − x_i) ⊗ ∇_iW_ij, symmetric: [xx, xy, yy].
            let mut m = [0.0f64; 3];
            for (xj, vj) in points {
                let r = xi - xj;
                if r.norm() > 2.0 * h {
                    continue;
                }
                let g = r * kernel.grad_factor(r.norm(), h);
                m[0] -= vj * r.x * g.x;
                m[1] -= vj * r.x * g.y;
                m[2] -= vj * r.y * g.y;
            }
            let l = d.kernel_correction[i];
            let want = blended(m, full);
            for k in 0..3 {
                worst = worst.max((l[k] - want[k]).abs() / want[0].abs().max(1.0));
            }
            let tr = 0.5 * (m[0] + m[2]);
            let lambda = tr - (0.5 * (m[0] - m[2])).hypot(m[1]);
            let fill = lambda / (0.5 * full);
            if fill >= FILL_FULL {
                // M L = I.
                let ml = [
                    m[0] * l[0] + m[1] * l[1],
                    m[0] * l[1] + m[1] * l[2],
                    m[1] * l[1] + m[2] * l[2],
                ];
                worst_unit = worst_unit
                    .max((ml[0] - 1.0).abs())
                    .max(ml[1].abs())
                    .max((ml[2] - 1.0).abs());
                corrected += 1;
            } else if fill <= FILL_NONE {
                assert_eq!(l, [1.0, 0.0, 1.0], "{}: particle {i}", kernel.name());
                surface += 1;
            }
        }
        println!(
            "{}: {} particles, {corrected} fully corrected (|M L − I| ≤ {worst_unit:.1e}), {surface} left alone; stage vs brute force {worst:.1e}",
            kernel.name(),
            f.len()
        );
        assert!(
            worst < 1e-9,
            "{}: stage differs by {worst:e}",
            kernel.name()
        );
        assert!(
            worst_unit < 1e-9,
            "{}: |M L − I| = {worst_unit:e}",
            kernel.name()
        );
        assert!(
            2 * corrected > f.len(),
            "{}: {corrected} corrected",
            kernel.name()
        );
        assert!(surface > 0, "{}: no free-surface particle", kernel.name());
    }
}

/// On the lattice at rest, away from walls and the free surface, L is the inverse of the
/// kernel's own discrete gradient moment (half the full lattice's position divergence):
/// 1/0.760 of the unit for the paper's kernel (Eq. 9) at h = 1.5 Δx (0.779 in the continuum).
#[test]
fn inside_the_lattice_l_undoes_the_paper_kernels_gradient_moment() {
    let sim = Simulation::new(&tank("zhang2022")).unwrap();
    let (f, d) = (&sim.fluid, &sim.derived);
    let i = (0..f.len())
        .min_by(|&a, &b| {
            let da = (f.pos[a] - V2::new(0.25, 0.15)).norm();
            let db = (f.pos[b] - V2::new(0.25, 0.15)).norm();
            da.total_cmp(&db)
        })
        .unwrap();
    let l = d.kernel_correction[i];
    let moment = 0.5 * sim.settings.full_lattice_divergence;
    println!("L at {:?}: {l:?}; lattice moment {moment:.4}", f.pos[i]);
    assert!((moment - 0.76).abs() < 0.005, "moment {moment}");
    assert!((l[0] * moment - 1.0).abs() < 1e-9, "{l:?}");
    assert!((l[2] * moment - 1.0).abs() < 1e-9, "{l:?}");
    assert!(l[1].abs() < 1e-9, "{l:?}");
}
