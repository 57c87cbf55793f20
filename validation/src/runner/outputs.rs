//! What a run writes besides its result: particle snapshots and the probe series, as CSV
//! with numbers in their shortest round-trip form (equal text means equal bits).

use crate::results::write_atomic;
use crate::results::Series;
use solver::particles::Fluid;
use std::path::Path;

/// Writes the fluid state as CSV (id, phase, block, x, y, u, v, rho, p, h, mass), in id
/// order.
pub fn write_snapshot(path: &Path, f: &Fluid) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(Vec::with_capacity(f.len() * 120));
    w.write_record([
        "id", "phase", "block", "x", "y", "u", "v", "rho", "p", "h", "mass",
    ])?;
    let mut order: Vec<usize> = (0..f.len()).collect();
    order.sort_by_key(|&i| f.id[i]);
    for i in order {
        w.write_record(&[
            f.id[i].to_string(),
            f.phase[i].to_string(),
            f.block[i].to_string(),
            format!("{}", f.pos[i].x),
            format!("{}", f.pos[i].y),
            format!("{}", f.vel[i].x),
            format!("{}", f.vel[i].y),
            format!("{}", f.rho[i]),
            format!("{}", f.p[i]),
            format!("{}", f.h[i]),
            format!("{}", f.mass[i]),
        ])?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| std::io::Error::other(e.to_string()))?;
    write_atomic(path, &bytes)
}

/// Writes the probe series as CSV, `t` first.
pub fn write_series(path: &Path, s: &Series) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&s.columns)?;
    for r in &s.rows {
        w.write_record(r.iter().map(|v| format!("{v}")))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| std::io::Error::other(e.to_string()))?;
    write_atomic(path, &bytes)
}
