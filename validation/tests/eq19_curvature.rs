//! Eq. 19's κ̄ = (1/N_g) Σ κ_j averages over every particle of the bubble (κ = 0 off the
//! interface): on the paper's round bubble of known curvature 1/R at t = 0 the rising
//! observer's `gas_kappa19` is the interface mean `gas_kappa` times the interface's share of
//! the gas, well below 1/R, where the interface mean is near it.

use solver::scheme::Simulation;
use solver::surface::Interface;
use validation::cases::{find, Profile};

#[test]
fn the_eq_19_curvature_averages_over_all_the_bubbles_particles() {
    let r = find("rising-bubble-0.11").unwrap();
    let sets = [("numerics.dx".to_string(), "0.05".to_string())];
    let loaded = r.load(Profile::Quick, &sets).unwrap();
    let mut observer = r.observe(&loaded).unwrap();
    let sim = Simulation::new(&loaded.case).unwrap();
    let row = observer.sample(&sim);
    let column = |name: &str| {
        let k = observer.columns().iter().position(|c| c == name).unwrap();
        row[k]
    };
    let (interface_mean, eq19) = (column("gas_kappa"), column("gas_kappa19"));
    let gas = loaded.case.phase_index("gas").unwrap() as u8;
    let f = &sim.fluid;
    let of_gas: Vec<usize> = (0..f.len()).filter(|&i| f.phase[i] == gas).collect();
    let on_interface = of_gas
        .iter()
        .filter(|&&i| {
            matches!(
                sim.surface.flag[i],
                Interface::Interface | Interface::FreeSurface
            )
        })
        .count() as f64;
    let share = on_interface / of_gas.len() as f64;
    let radius = 0.5;
    assert!(
        (interface_mean * radius - 1.0).abs() < 0.15,
        "κ over the interface {interface_mean} against 1/R = {}",
        1.0 / radius
    );
    assert!((eq19 - interface_mean * share).abs() < 1e-9 * interface_mean.abs());
    assert!(
        eq19 < 0.6 * interface_mean,
        "κ̄ of Eq. 19 {eq19}, interface share {share}"
    );
}
