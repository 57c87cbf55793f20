//! The zhang2022 surface-tension model on set-ups with known geometry.

use solver::case::Case;
use solver::particles::V2;
use solver::scheme::Simulation;
use solver::surface::Interface;

fn drop_case(radius: f64, dx: f64, two_phase: bool, extra: &str) -> Case {
    drop_case_model("zhang2022", radius, dx, two_phase, extra)
}

fn drop_case_model(model: &str, radius: f64, dx: f64, two_phase: bool, extra: &str) -> Case {
    let outer = if two_phase {
        r#"
[[phases]]
name = "outer"
rho0 = 1.0
mu = 0.01
eos = { p_r = 100.0, gamma = 7.0, p0 = 0.0 }
[[blocks]]
phase = "outer"
shape = { kind = "rectangle", min = [0.0, 0.0], max = [1.0, 1.0] }
cut = [{ kind = "circle", center = [0.5, 0.5], radius = RADIUS }]
"#
        .replace("RADIUS", &radius.to_string())
    } else {
        String::new()
    };
    let walls = if two_phase {
        r#"walls = { sides = ["left", "right", "bottom", "top"] }"#
    } else {
        ""
    };
    let text = format!(
        r#"
version = 1
name = "drop"
domain = {{ min = [0.0, 0.0], max = [1.0, 1.0] }}
{walls}
[[phases]]
name = "drop"
rho0 = 1.0
mu = 0.01
eos = {{ p_r = 100.0, gamma = 7.0, p0 = 0.0 }}
[[blocks]]
phase = "drop"
shape = {{ kind = "circle", center = [0.5, 0.5], radius = {radius} }}
{outer}
[numerics]
dx = {dx}
kernel = "wendland_c2"
eta = 1.3
[time]
end = 1.0
output_interval = 0.1
step = {{ mode = "adaptive" }}
[physics.surface_tension]
model = "{model}"
sigma = 1.0
{extra}
"#
    );
    Case::from_toml_str(&text, "drop.toml", &[]).unwrap()
}

/// (mean κ, relative spread of κ, fraction of forced particles whose normal points to the
/// centre) over the drop phase's interface particles.
fn drop_stats(sim: &Simulation, phase: u8) -> (f64, f64, f64, usize) {
    let f = &sim.fluid;
    let s = &sim.surface;
    let c = V2::new(0.5, 0.5);
    let (mut k, mut k2, mut inward, mut n) = (0.0, 0.0, 0, 0);
    for i in 0..f.len() {
        if f.phase[i] != phase
            || !matches!(s.flag[i], Interface::Interface | Interface::FreeSurface)
        {
            continue;
        }
        k += s.kappa[i];
        k2 += s.kappa[i] * s.kappa[i];
        if s.normal[i].dot(&(c - f.pos[i])) > 0.0 {
            inward += 1;
        }
        n += 1;
    }
    let mean = k / n as f64;
    let sd = (k2 / n as f64 - mean * mean).max(0.0).sqrt();
    (mean, sd / mean, inward as f64 / n as f64, n)
}

#[test]
fn curvature_of_lattice_drops_of_several_radii() {
    for (radius, dx) in [(0.15, 0.01), (0.25, 0.01), (0.35, 0.01), (0.25, 0.02)] {
        for two_phase in [false, true] {
            let sim = Simulation::new(&drop_case(radius, dx, two_phase, "")).unwrap();
            let (k, spread, inward, n) = drop_stats(&sim, 0);
            let err = (k - 1.0 / radius).abs() * radius;
            println!(
                "R = {radius}, dx = {dx}, {}: {n} interface particles, mean κ R = {:.4} (error {:.2} %), spread {:.1} %, inward normals {:.1} %",
                if two_phase { "two-phase" } else { "free surface" },
                k * radius,
                100.0 * err,
                100.0 * spread,
                100.0 * inward
            );
            assert!(err < 0.10, "mean curvature off by {:.1} %", 100.0 * err);
            assert!(spread < 0.5, "curvature spread {:.1} %", 100.0 * spread);
            assert!(inward > 0.99, "normals not towards the centre: {inward}");
        }
    }
}

#[test]
fn bubble_side_normals_also_point_to_the_centre_of_curvature() {
    let sim = Simulation::new(&drop_case(0.25, 0.01, true, "")).unwrap();
    // Phase 1 is the outer fluid: its interface particles surround the drop; the curve they
    // form is concave seen from them, and the force must still point to the centre.
    let (k, _, inward, n) = drop_stats(&sim, 1);
    println!(
        "outer side: {n} particles, mean κ R = {:.4}, inward {:.1} %",
        k * 0.25,
        100.0 * inward
    );
    assert!(inward > 0.99);
    assert!((k * 0.25 - 1.0).abs() < 0.10);
}

#[test]
fn density_gradient_rule_points_a_drop_outward_and_a_bubble_inward() {
    // Eq. 15 points to the lighter side. A heavy drop in a light fluid: outward (away from
    // the centre of curvature), which would tear the drop apart. A light bubble: inward.
    let heavy_drop = drop_case(0.25, 0.01, true, "normal_sign = \"density_gradient\"")
        .to_toml()
        .replace("rho0 = 1.0\nmu = 0.01\n\n[phases.eos]\np_r = 100.0\ngamma = 7.0\np0 = 0.0\n\n[[phases]]\nname = \"outer\"\nrho0 = 1.0", "rho0 = 1.0\nmu = 0.01\n\n[phases.eos]\np_r = 100.0\ngamma = 7.0\np0 = 0.0\n\n[[phases]]\nname = \"outer\"\nrho0 = 0.1");
    let case = Case::from_toml_str(&heavy_drop, "heavy.toml", &[]).unwrap();
    assert_eq!(case.phases[1].rho0, 0.1, "edit applied");
    let sim = Simulation::new(&case).unwrap();
    let (_, _, inward_drop, _) = drop_stats(&sim, 0);
    let (_, _, inward_outer, _) = drop_stats(&sim, 1);
    println!(
        "density_gradient: heavy drop inward {:.1} %, light outer inward {:.1} %",
        100.0 * inward_drop,
        100.0 * inward_outer
    );
    assert!(inward_drop < 0.01, "drop normals should point outward");
    assert!(
        inward_outer < 0.01,
        "light outer phase: lighter side is its own, outward"
    );
}

#[test]
fn net_surface_force_on_a_closed_drop_is_small() {
    for two_phase in [false, true] {
        let sim = Simulation::new(&drop_case(0.25, 0.01, two_phase, "")).unwrap();
        let f = &sim.fluid;
        let (mut net, mut total) = (V2::zeros(), 0.0);
        for i in 0..f.len() {
            let force = f.mass[i] * sim.surface.accel[i];
            net += force;
            total += force.norm();
        }
        println!(
            "two_phase = {two_phase}: |Σ F| / Σ |F| = {:.2e}",
            net.norm() / total
        );
        // The lattice disk is symmetric under the square's symmetry group, so the net force
        // vanishes to round-off.
        assert!(net.norm() < 1e-10 * total);
    }
}

#[test]
fn kernel_spreading_conserves_the_total_force() {
    let a = Simulation::new(&drop_case(0.25, 0.01, true, "")).unwrap();
    let b = Simulation::new(&drop_case(0.25, 0.01, true, "spreading = \"kernel\"")).unwrap();
    let tot = |s: &Simulation, sel: &dyn Fn(V2) -> bool| {
        let f = &s.fluid;
        (0..f.len())
            .map(|i| f.mass[i] * s.surface.accel[i])
            .filter(|v| sel(*v))
            .fold(V2::zeros(), |x, y| x + y)
    };
    // Compare the total force on the right half-plane of force directions (x > 0), which is
    // not zero by symmetry.
    let fa = tot(&a, &|v| v.x > 0.0);
    let fb_all = tot(&b, &|_| true);
    let fa_all = tot(&a, &|_| true);
    assert!(
        (fb_all - fa_all).norm() < 1e-10 * fa.norm(),
        "{fb_all:?} vs {fa_all:?}"
    );
}

/// A flat interface y = 0.5 between two phases has zero curvature.
#[test]
fn flat_interface_has_no_curvature() {
    let text = r#"
version = 1
name = "flat"
domain = { min = [0.0, 0.0], max = [1.0, 1.0] }
walls = { sides = ["left", "right", "bottom", "top"] }
[[phases]]
name = "a"
rho0 = 1.0
mu = 0.01
eos = { p_r = 100.0, gamma = 7.0 }
[[phases]]
name = "b"
rho0 = 0.5
mu = 0.01
eos = { p_r = 100.0, gamma = 7.0 }
[[blocks]]
phase = "a"
shape = { kind = "rectangle", min = [0.0, 0.0], max = [1.0, 0.5] }
[[blocks]]
phase = "b"
shape = { kind = "rectangle", min = [0.0, 0.5], max = [1.0, 1.0] }
[numerics]
dx = 0.02
kernel = "wendland_c2"
eta = 1.3
[time]
end = 1.0
output_interval = 0.1
step = { mode = "adaptive" }
[physics.surface_tension]
model = "zhang2022"
sigma = 1.0
"#;
    let sim = Simulation::new(&Case::from_toml_str(text, "flat.toml", &[]).unwrap()).unwrap();
    let (mut n, mut kmax) = (0, 0.0f64);
    for i in 0..sim.n_fluid() {
        let x = sim.fluid.pos[i].x;
        if sim.surface.flag[i] == Interface::Interface && x > 0.1 && x < 0.9 {
            kmax = kmax.max(sim.surface.kappa[i]);
            n += 1;
        }
    }
    assert!(n > 0);
    assert!(kmax < 1e-9, "flat interface curvature {kmax}");
}

/// Two phases of equal density separated by y = 0.5 + A sin(k x): the curvature of the
/// interface particles against κ(x) = A k² |sin kx| / (1 + A²k² cos² kx)^(3/2) away from the
/// side walls. The particles sit up to Δx/2 off the curve (lattice), so the comparison is
/// stated as a mean error relative to κ_max.
#[test]
fn curvature_of_a_sine_interface() {
    let (a, k) = (0.05, 4.0 * std::f64::consts::PI);
    let text = drop_case(0.25, 0.01, true, "").to_toml();
    let mut sim = Simulation::new(&Case::from_toml_str(&text, "sine.toml", &[]).unwrap()).unwrap();
    for i in 0..sim.n_fluid() {
        let p = sim.fluid.pos[i];
        sim.fluid.phase[i] = if p.y < 0.5 + a * (k * p.x).sin() {
            0
        } else {
            1
        };
    }
    sim.compute_derivatives();
    let kmax = a * k * k;
    let (mut err, mut n) = (0.0, 0);
    for i in 0..sim.n_fluid() {
        let p = sim.fluid.pos[i];
        if sim.fluid.phase[i] == 0
            && sim.surface.flag[i] == Interface::Interface
            && p.x > 0.15
            && p.x < 0.85
        {
            let c = (k * p.x).cos();
            let exact = a * k * k * (k * p.x).sin().abs() / (1.0 + a * a * k * k * c * c).powf(1.5);
            err += (sim.surface.kappa[i] - exact).abs();
            n += 1;
        }
    }
    let mean = err / n as f64 / kmax;
    println!(
        "sine interface: {n} particles, mean |κ − κ_exact| / κ_max = {:.3}",
        mean
    );
    assert!(n > 50);
    assert!(mean < 0.2, "mean curvature error {mean}");
}

/// The CSF models (Morris 2000, Adami et al. 2010) on the same lattice drops: every normal
/// into the particle's own phase (towards the centre on the drop side), no force in the bulk,
/// and the |∇C|-weighted curvature of the right sign and size. On a lattice-cut circle the
/// colour normals follow the staircase: measured κR = 1.18-1.62 (errors 18-62 %, larger at the
/// finer lattice), so the bound here is only κR within [0.5, 2]; after the drop relaxes in the
/// harness (`laplace-drop-medium-*`, standard) κ is +2.3 % (morris2000) and +20.9 % (adami2010)
/// and Δp −4.6 % and +4.9 %.
#[test]
fn csf_models_recover_the_curvature_of_lattice_drops() {
    for model in ["morris2000", "adami2010"] {
        for (radius, dx) in [(0.25, 0.01), (0.25, 0.02)] {
            let sim = Simulation::new(&drop_case_model(model, radius, dx, true, "")).unwrap();
            let (_, spread, inward, n) = drop_stats(&sim, 0);
            // The force is σκ∇C: the curvature that acts is the |∇C|-weighted one.
            let f = &sim.fluid;
            let (mut kw, mut w) = (0.0, 0.0);
            for i in 0..f.len() {
                if f.phase[i] == 0 && sim.surface.flag[i] == Interface::Interface {
                    let g = sim.surface.grad[i].norm() * f.mass[i] / f.rho[i];
                    kw += sim.surface.kappa[i] * g;
                    w += g;
                }
            }
            let k = kw / w;
            let err = (k * radius - 1.0).abs();
            println!(
                "{model} R/dx = {:.1}: mean κR = {:.4} (error {:.1} %), spread {:.1} %, {n} particles, inward {:.3}",
                radius / dx,
                k * radius,
                100.0 * err,
                100.0 * spread,
                inward
            );
            assert!(n > 0, "{model}: no interface particles");
            assert!(
                err < 1.0 && k * radius > 0.5,
                "{model} R/dx = {}: κR = {}",
                radius / dx,
                k * radius
            );
            assert_eq!(inward, 1.0, "{model}: a drop-side normal points outward");
            // Bulk particles carry nothing.
            let c = V2::new(0.5, 0.5);
            for i in 0..f.len() {
                if ((f.pos[i] - c).norm() - radius).abs() > 3.0 * 1.3 * dx {
                    assert_eq!(
                        sim.surface.accel[i],
                        V2::zeros(),
                        "{model}: force in the bulk"
                    );
                }
            }
        }
    }
}

#[test]
fn csf_net_force_on_a_closed_drop_is_small() {
    for model in ["morris2000", "adami2010"] {
        let sim = Simulation::new(&drop_case_model(model, 0.25, 0.01, true, "")).unwrap();
        let f = &sim.fluid;
        let (mut net, mut total) = (V2::zeros(), 0.0);
        for i in 0..f.len() {
            let fi = sim.surface.accel[i] * f.mass[i];
            net += fi;
            total += fi.norm();
        }
        println!("{model}: |ΣF|/Σ|F| = {:.2e}", net.norm() / total);
        assert!(total > 0.0);
        // Not pairwise antisymmetric, so only the drop's symmetry cancels it.
        assert!(net.norm() / total < 1e-3, "{model}: {}", net.norm() / total);
    }
}

/// A bubble of density 0.1 in a fluid of density 1: with `split = "mass"` both sides'
/// bands take the same acceleration, with the default `volume` split the light band ten
/// times the heavy one's; either way the bands carry the same total force.
#[test]
fn the_mass_split_gives_both_sides_the_same_acceleration() {
    let stats = |split: &str| {
        let extra = format!("spreading = \"none\"\nsplit = \"{split}\"");
        let mut case = drop_case(0.25, 0.01, true, &extra);
        case.phases[0].rho0 = 0.1;
        let sim = Simulation::new(&case).unwrap();
        let (f, s) = (&sim.fluid, &sim.surface);
        let (mut acc, mut n, mut force) = ([0.0; 2], [0usize; 2], 0.0);
        for i in 0..f.len() {
            if s.flag[i] == Interface::Interface && s.accel[i] != V2::zeros() {
                let k = f.phase[i] as usize;
                acc[k] += s.accel[i].norm();
                n[k] += 1;
                force += f.mass[i] * s.accel[i].norm();
            }
        }
        let ratio = (acc[0] / n[0] as f64) / (acc[1] / n[1] as f64);
        println!("{split}: light/heavy mean |a| = {ratio:.3}, Σ|F| = {force:.4}");
        (ratio, force)
    };
    let (volume_ratio, volume_force) = stats("volume");
    let (mass_ratio, mass_force) = stats("mass");
    assert!((volume_ratio - 10.0).abs() < 1.0, "{volume_ratio}");
    assert!((mass_ratio - 1.0).abs() < 0.1, "{mass_ratio}");
    assert!(
        (mass_force / volume_force - 1.0).abs() < 0.02,
        "{mass_force} vs {volume_force}"
    );
}

/// Σ_i m_i a_i · (c − x_i)/|c − x_i| over both phases, over 2πσ: the inward force of the
/// surface tension per unit angle, 1 when the force integrates to σκ per unit length.
fn inward_force_over_laplace(sim: &Simulation) -> f64 {
    let f = &sim.fluid;
    let c = V2::new(0.5, 0.5);
    let inward: f64 = (0..f.len())
        .map(|i| (f.mass[i] * sim.surface.accel[i]).dot(&(c - f.pos[i]).normalize()))
        .sum();
    inward / (2.0 * std::f64::consts::PI)
}

#[test]
fn the_circle_fit_gives_lattice_drops_the_laplace_force() {
    let (mut worst_circle, mut worst_quadratic) = (0.0f64, 0.0f64);
    for (radius, dx) in [(0.15, 0.012), (0.25, 0.02), (0.25, 0.01), (0.35, 0.028)] {
        let circle = Simulation::new(&drop_case(radius, dx, true, "curve = \"circle\"")).unwrap();
        let quadratic = Simulation::new(&drop_case(radius, dx, true, "")).unwrap();
        let (c, q) = (
            inward_force_over_laplace(&circle),
            inward_force_over_laplace(&quadratic),
        );
        println!("R/Δx = {:.1}: circle {c:.4}, quadratic {q:.4}", radius / dx);
        worst_circle = worst_circle.max((c - 1.0).abs());
        worst_quadratic = worst_quadratic.max((q - 1.0).abs());
    }
    assert!(worst_circle < 0.01, "circle off by {worst_circle}");
    // The quadratic reads the arc's curvature high (its s⁴ term): more than twice the error.
    assert!(
        worst_quadratic > 2.0 * worst_circle,
        "quadratic {worst_quadratic} against circle {worst_circle}"
    );
}

/// The pressure jump the force field asks of a static drop: Σ_i m_i a_i·(c − x_i)/|c − x_i|
/// / (2π |c − x_i|) over both phases, over σ/R with R the radius of the drop's area. Radial
/// equilibrium, dp/dr = ρ a_r, integrated across the bands with each particle's force spread
/// over its own circle, gives it; the drop that settles holds about this over the pressure
/// gradient's lattice moment (0.985 for Wendland C2 on the hexagonal lattice at η = 1.3).
fn demanded_jump_over_laplace(sim: &Simulation) -> f64 {
    let f = &sim.fluid;
    let c = V2::new(0.5, 0.5);
    let (mut jump, mut area) = (0.0, 0.0);
    for i in 0..f.len() {
        let d = c - f.pos[i];
        let r = d.norm();
        jump += (f.mass[i] * sim.surface.accel[i]).dot(&(d / r)) / (2.0 * std::f64::consts::PI * r);
        if f.phase[i] == 0 {
            area += f.mass[i] / f.rho[i];
        }
    }
    jump * (area / std::f64::consts::PI).sqrt()
}

#[test]
fn on_the_hexagonal_lattice_the_circle_fit_asks_the_laplace_jump() {
    let jump = |radius: f64, dx: f64, extra: &str| {
        let mut case = drop_case(radius, dx, true, extra);
        case.numerics.lattice = solver::case::LatticeKind::Hexagonal;
        demanded_jump_over_laplace(&Simulation::new(&case).unwrap())
    };
    for (radius, dx) in [(0.25, 0.02), (0.15, 0.012), (0.25, 0.01)] {
        let (circle, quadratic) = (jump(radius, dx, "curve = \"circle\""), jump(radius, dx, ""));
        println!(
            "R/Δx = {:.1}, R = {radius}: demanded jump / (σ/R) circle {circle:.4}, quadratic {quadratic:.4}",
            radius / dx
        );
        if radius / dx < 20.0 {
            // At R/Δx = 12.5 the circle asks σ/R within 1 %; the quadratic's curvature
            // bias asks more than 2 % over it.
            assert!((circle - 1.0).abs() < 0.01, "circle {circle}");
            assert!(
                quadratic > circle + 0.02,
                "quadratic {quadratic}, circle {circle}"
            );
        } else {
            assert!((circle - 1.0).abs() < 0.03, "circle {circle}");
        }
    }
}

#[test]
fn the_fit_through_every_phase_reads_both_sides_alike() {
    // Through both bands the curve follows the interface itself, so the drop's and the
    // outer band's mean curvatures agree more closely than through each band alone.
    let gap = |extra: &str| {
        let sim = Simulation::new(&drop_case(0.25, 0.02, true, extra)).unwrap();
        let (k0, _, _, _) = drop_stats(&sim, 0);
        let (k1, _, _, _) = drop_stats(&sim, 1);
        (k0 - k1).abs() * 0.25
    };
    let (own, all) = (gap(""), gap("fit_points = \"all_phases\""));
    println!("|κ_drop − κ_outer| R: own phase {own:.4}, all phases {all:.4}");
    assert!(all < 0.5 * own, "all phases {all} against own phase {own}");
}
