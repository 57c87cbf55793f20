use solver::case::Case;
use solver::sim::Simulation;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let sets: Vec<(String, String)> = std::env::args()
        .skip(2)
        .map(|a| {
            let (k, v) = a.split_once('=').unwrap();
            (k.to_string(), v.to_string())
        })
        .collect();
    let case = Case::from_file_with_overrides(std::path::Path::new(&path), &sets).unwrap();
    let mut sim = Simulation::new(&case).unwrap();
    let mut next = 0.0;
    while sim.time < case.time.end {
        if sim.time >= next {
            let f = &sim.fluid;
            let (mut vmax, mut imax) = (0.0, 0);
            for i in 0..f.len() {
                let v = f.vel[i].norm();
                if v > vmax {
                    vmax = v;
                    imax = i;
                }
            }
            let rmin = f.rho.iter().cloned().fold(f64::MAX, f64::min);
            let rmax = f.rho.iter().cloned().fold(f64::MIN, f64::max);
            println!("t={:.4} step={} dt={:.2e} ({}) KE={:.3e} vmax={:.3e} at id {} pos {:?} rho [{:.2},{:.2}]", sim.time, sim.step, sim.last_limits.dt, sim.last_limits.governing.name(), f.kinetic_energy(), vmax, f.id[imax], f.pos[imax].as_slice(), rmin, rmax);
            next += case.time.output_interval;
        }
        if let Err(e) = sim.step() {
            println!("{e}");
            break;
        }
        if sim.time >= case.time.end {
            rows(&sim);
        }
    }
}
#[allow(dead_code)]
fn rows(sim: &Simulation) {
    let f = &sim.fluid;
    let dx = sim.case.numerics.dx;
    let top = f.pos.iter().map(|p| p.y).fold(f64::MIN, f64::max) + 0.5 * dx;
    let mut rows: std::collections::BTreeMap<i64, (f64, f64, usize)> = Default::default();
    for i in 0..f.len() {
        let x = f.pos[i];
        if x.x < 0.04 || x.x > 0.36 {
            continue;
        }
        let e = rows.entry((x.y / dx).round() as i64).or_default();
        e.0 += f.p[i];
        e.1 += 1000.0 * 9.81 * (top - x.y);
        e.2 += 1;
    }
    for (k, (p, r, n)) in rows {
        println!(
            "row {k}: n={n} p={:.1} ref={:.1} err={:.2}%",
            p / n as f64,
            r / n as f64,
            100.0 * (p - r) / r
        );
    }
}
