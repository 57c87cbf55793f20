//! Helpers shared by the integration tests (`mod common;` in each test file that uses them).

use solver::scheme::Simulation;

/// The bits of every fluid particle's position, velocity and density, in the particles'
/// order: two runs that went the same way give the same vector.
pub fn state_bits(s: &Simulation) -> Vec<u64> {
    let f = &s.fluid;
    f.pos
        .iter()
        .chain(&f.vel)
        .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
        .chain(f.rho.iter().map(|r| r.to_bits()))
        .collect()
}
