//! The fluid particles of a case's blocks: filled on the global lattice, each with the mass
//! of its lattice cell and its initial pressure, density and velocity.

use super::lattice::Lattice;
use super::walls::build_walls;
use crate::case::Case;
use crate::eos::Tait;
use crate::error::CaseError;
use crate::particles::{Fluid, WallParticles, V2};

/// Fluid and wall particles of a case, in set-up order (ids 0..n).
pub fn build(case: &Case, file: &str) -> Result<(Fluid, WallParticles), CaseError> {
    let dx = case.numerics.dx;
    let lattice = Lattice::of(case);
    let g = V2::from(case.physics.gravity);
    let hydro = case.initial.hydrostatic.as_ref().map(|hs| {
        let k = case.phase_index(&hs.phase).expect("validated");
        (Tait::from_phase(&case.phases[k]), hs.surface)
    });
    let gmag = g.norm();
    let up = if gmag > 0.0 {
        -g / gmag
    } else {
        V2::new(0.0, 1.0)
    };
    let mut fluid = Fluid::default();
    for (bi, b) in case.blocks.iter().enumerate() {
        let ph = case.phase_index(&b.phase).expect("validated");
        let velocity_field = b.velocity_field.as_ref().map(|[u, v]| {
            let parse = |t: &str| crate::case::field::Field::parse(file, "", t).expect("validated");
            (parse(u), parse(v))
        });
        let eos = Tait::from_phase(&case.phases[ph]);
        let pressure_field = b
            .pressure_field
            .as_ref()
            .map(|t| crate::case::field::Field::parse(file, "", t).expect("validated"));
        let (blo, bhi) = b.shape.bounds();
        let (i0, i1, j0, j1) = lattice.index_bounds(blo, bhi);
        let mut count = 0usize;
        for j in j0..=j1 {
            for i in i0..=i1 {
                let [x, y] = lattice.point(i, j);
                if x >= case.domain.max[0] || y >= case.domain.max[1] {
                    continue;
                }
                if !claims(case, bi, x, y) {
                    continue;
                }
                if let Some(other) = (0..bi).find(|&o| claims(case, o, x, y)) {
                    return Err(CaseError::invalid(
                        file,
                        format!("blocks[{bi}].shape"),
                        format!(
                            "overlaps blocks[{other}] at the lattice point ({x:.6}, {y:.6}); cut one out of the other"
                        ),
                    ));
                }
                let rho = match (&hydro, &pressure_field) {
                    (_, Some(pf)) => {
                        let p = pf.at(x, y);
                        let rho = eos.density(p);
                        if !(p.is_finite() && rho.is_finite() && rho > 0.0) {
                            return Err(CaseError::invalid(
                                file,
                                format!("blocks[{bi}].pressure_field"),
                                format!("gives p = {p} Pa (ρ = {rho}) at the lattice point ({x:.6}, {y:.6})"),
                            ));
                        }
                        rho
                    }
                    (Some((col, surface)), None) => {
                        let surface = b.hydrostatic_surface.unwrap_or(*surface);
                        let depth = (surface - V2::new(x, y).dot(&up)).max(0.0);
                        eos.density(col.hydrostatic_pressure(gmag, depth))
                    }
                    (None, None) => eos.rho0,
                };
                let h = case.numerics.eta * dx;
                fluid.id.push(fluid.pos.len() as u32);
                fluid.phase.push(ph as u8);
                fluid.block.push(bi as u16);
                fluid.pos.push(V2::new(x, y));
                let vel = match &velocity_field {
                    Some((u, v)) => V2::new(u.at(x, y), v.at(x, y)),
                    None => V2::from(b.velocity),
                };
                if !(vel.x.is_finite() && vel.y.is_finite()) {
                    return Err(CaseError::invalid(
                        file,
                        format!("blocks[{bi}].velocity_field"),
                        format!(
                            "gives ({}, {}) at the lattice point ({x:.6}, {y:.6})",
                            vel.x, vel.y
                        ),
                    ));
                }
                fluid.vel.push(vel);
                fluid.rho.push(rho);
                fluid.mass.push(rho * lattice.a * lattice.b);
                fluid.p.push(eos.pressure(rho));
                fluid.h.push(h);
                fluid.acc.push(V2::zeros());
                fluid.drho.push(0.0);
                fluid.strain.push([0.0; 3]);
                fluid.vel_prev.push(vel);
                fluid.rho_prev.push(rho);
                count += 1;
            }
        }
        if count == 0 {
            return Err(CaseError::invalid(
                file,
                format!("blocks[{bi}].shape"),
                format!("holds no lattice point at Δx = {dx}: the block is empty"),
            ));
        }
    }
    let walls = build_walls(case);
    Ok((fluid, walls))
}

fn claims(case: &Case, bi: usize, x: f64, y: f64) -> bool {
    let b = &case.blocks[bi];
    b.shape.contains(x, y) && !b.cut.iter().any(|c| c.contains(x, y))
}
