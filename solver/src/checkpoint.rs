//! Checkpoints: the complete state of a simulation, so that a resumed run continues
//! bitwise identically to an uninterrupted one.
//!
//! Format (little endian): magic `ZSPHCKPT`, format version (u32), the case's TOML text (a
//! checkpoint is refused for any other case), time, step, last Δt, then the state columns
//! (id, phase, block, x, v, v_prev, ρ, m, h, ρ_prev). Derived quantities (pressure, rates,
//! strain rate, neighbour lists, wall pressures, surface state, sound speed) are not stored:
//! resuming recomputes them from the state exactly as the step that wrote the checkpoint did
//! (the cell sort of an already sorted store is the identity).
//! Runner state (probe series, observers) travels in an opaque `extra` blob.

use crate::case::Case;
use crate::particles::{Fluid, V2};
use crate::scheme::Simulation;

const MAGIC: &[u8; 8] = b"ZSPHCKPT";
/// Format version of checkpoints this solver writes and reads.
pub const CHECKPOINT_VERSION: u32 = 2;

/// Why a checkpoint cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckpointError {
    /// Not a checkpoint, or truncated.
    #[error("{0}: not a checkpoint of this solver (bad magic or truncated file)")]
    Corrupt(String),
    /// Written by another format version.
    #[error("{file}: checkpoint format version {found}, this solver reads version {expected}")]
    Version {
        /// File.
        file: String,
        /// Version in the file.
        found: u32,
        /// Version this solver reads.
        expected: u32,
    },
    /// Written for another case (or the same case with other settings).
    #[error("{0}: checkpoint belongs to another case or other settings; remove it or run without --resume")]
    OtherCase(String),
}

struct W(Vec<u8>);
impl W {
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.0.extend_from_slice(b);
    }
    fn f64s(&mut self, v: impl ExactSizeIterator<Item = f64>) {
        self.u64(v.len() as u64);
        for x in v {
            self.f64(x);
        }
    }
}

struct R<'a> {
    b: &'a [u8],
    at: usize,
}
impl<'a> R<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let s = self.b.get(self.at..self.at.checked_add(n)?)?;
        self.at += n;
        Some(s)
    }
    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }
    fn u64(&mut self) -> Option<u64> {
        Some(u64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
    fn f64(&mut self) -> Option<f64> {
        Some(f64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
    fn bytes(&mut self) -> Option<&'a [u8]> {
        let n = self.u64()? as usize;
        self.take(n)
    }
    fn f64s(&mut self, expect: usize) -> Option<Vec<f64>> {
        let n = self.u64()? as usize;
        if n != expect {
            return None;
        }
        (0..n).map(|_| self.f64()).collect()
    }
}

/// Serialises the simulation (and the caller's `extra` blob).
pub fn to_bytes(sim: &Simulation, extra: &[u8]) -> Vec<u8> {
    let mut w = W(Vec::new());
    w.0.extend_from_slice(MAGIC);
    w.u32(CHECKPOINT_VERSION);
    w.bytes(sim.case.to_toml().as_bytes());
    w.f64(sim.time);
    w.u64(sim.step);
    w.f64(sim.last_dt);
    let f = &sim.fluid;
    w.u64(f.len() as u64);
    w.f64s(f.id.iter().map(|&v| v as f64));
    w.f64s(f.phase.iter().map(|&v| v as f64));
    w.f64s(f.block.iter().map(|&v| v as f64));
    for col in [&f.pos, &f.vel, &f.vel_prev] {
        w.f64s(col.iter().map(|v| v.x));
        w.f64s(col.iter().map(|v| v.y));
    }
    for col in [&f.rho, &f.mass, &f.h, &f.rho_prev] {
        w.f64s(col.iter().cloned());
    }
    // The anchors of reused neighbour lists (none without a skin).
    let r = &sim.neighbours.reuse;
    let anchors = if r.valid { r.anchor.len() } else { 0 };
    w.u64(anchors as u64);
    w.f64s(r.anchor[..anchors].iter().map(|v| v.x));
    w.f64s(r.anchor[..anchors].iter().map(|v| v.y));
    w.f64s(r.anchor_h[..anchors].iter().cloned());
    w.bytes(extra);
    w.0
}

/// Restores a simulation of `case` from checkpoint bytes; returns it and the `extra` blob.
pub fn from_bytes(
    case: &Case,
    bytes: &[u8],
    file: &str,
) -> Result<(Simulation, Vec<u8>), CheckpointError> {
    let corrupt = || CheckpointError::Corrupt(file.to_string());
    let mut r = R { b: bytes, at: 0 };
    if r.take(8) != Some(MAGIC) {
        return Err(corrupt());
    }
    let version = r.u32().ok_or_else(corrupt)?;
    if version != CHECKPOINT_VERSION {
        return Err(CheckpointError::Version {
            file: file.into(),
            found: version,
            expected: CHECKPOINT_VERSION,
        });
    }
    let text = r.bytes().ok_or_else(corrupt)?;
    if text != case.to_toml().as_bytes() {
        return Err(CheckpointError::OtherCase(file.to_string()));
    }
    let mut sim = Simulation::unprojected(case, file)
        .map_err(|_| CheckpointError::OtherCase(file.to_string()))?;
    let time = r.f64().ok_or_else(corrupt)?;
    let step = r.u64().ok_or_else(corrupt)?;
    let last_dt = r.f64().ok_or_else(corrupt)?;
    let n = r.u64().ok_or_else(corrupt)? as usize;
    if n != sim.fluid.len() {
        return Err(CheckpointError::OtherCase(file.to_string()));
    }
    let col = |r: &mut R| r.f64s(n).ok_or_else(corrupt);
    let mut f = Fluid {
        id: col(&mut r)?.into_iter().map(|v| v as u32).collect(),
        phase: col(&mut r)?.into_iter().map(|v| v as u8).collect(),
        block: col(&mut r)?.into_iter().map(|v| v as u16).collect(),
        ..Fluid::default()
    };
    let v2 = |r: &mut R| -> Result<Vec<V2>, CheckpointError> {
        let x = col(r)?;
        let y = col(r)?;
        Ok(x.into_iter().zip(y).map(|(a, b)| V2::new(a, b)).collect())
    };
    f.pos = v2(&mut r)?;
    f.vel = v2(&mut r)?;
    f.vel_prev = v2(&mut r)?;
    f.rho = col(&mut r)?;
    f.mass = col(&mut r)?;
    f.h = col(&mut r)?;
    f.rho_prev = col(&mut r)?;
    let anchors = r.u64().ok_or_else(corrupt)? as usize;
    if anchors != 0 && anchors != n {
        return Err(corrupt());
    }
    let ax = r.f64s(anchors).ok_or_else(corrupt)?;
    let ay = r.f64s(anchors).ok_or_else(corrupt)?;
    let ah = r.f64s(anchors).ok_or_else(corrupt)?;
    let anchor: Vec<V2> = ax.into_iter().zip(ay).map(|(a, b)| V2::new(a, b)).collect();
    // Derived columns, filled by `refresh_after_restore` below.
    f.p = vec![0.0; n];
    f.drho = vec![0.0; n];
    f.acc = vec![V2::zeros(); n];
    f.strain = vec![[0.0; 3]; n];
    let extra = r.bytes().ok_or_else(corrupt)?.to_vec();
    sim.fluid = f;
    sim.time = time;
    sim.step = step;
    sim.last_dt = last_dt;
    crate::scheme::list_reuse::restore(&sim.settings, &mut sim.neighbours.reuse, anchor, ah);
    sim.refresh_after_restore();
    Ok((sim, extra))
}
