//! Checkpoints of a run: the solver's state ([`solver::checkpoint`]) with the runner's
//! bookkeeping (probe series, next output, snapshot index, Δt statistics, the observer's
//! state, the VTK index) in its extra blob, so a resumed run writes what an uninterrupted
//! one would, bit for bit.

use super::Record;
use crate::observers::Observer;
use crate::results::Series;
use solver::case::Case;
use solver::scheme::Simulation;
use std::collections::BTreeMap;
use std::path::Path;

/// File name of a case's checkpoint.
pub const CHECKPOINT: &str = "checkpoint.bin";

/// The runner's part of a checkpoint, floats as their bits.
#[derive(serde::Serialize, serde::Deserialize)]
struct RunnerState {
    rows: Vec<Vec<u64>>,
    next_out: u64,
    snap_idx: usize,
    governing: BTreeMap<String, u64>,
    dt_range: [u64; 2],
    step_seconds: f64,
    observer: serde_json::Value,
    #[serde(default)]
    vtk_index: Vec<(f64, String)>,
}

/// Restores a run of `case` from the checkpoint at `path`: the simulation, and the record
/// with its series' columns taken from `columns` (the observer's state is loaded into
/// `observer`). An unreadable or foreign checkpoint is an error message.
pub fn restore(
    case: &Case,
    path: &Path,
    columns: Vec<String>,
    observer: &mut dyn Observer,
) -> Result<(Simulation, Record), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let (sim, extra) = solver::checkpoint::from_bytes(case, &bytes, &path.display().to_string())
        .map_err(|e| e.to_string())?;
    let st: RunnerState = serde_json::from_slice(&extra)
        .map_err(|e| format!("{}: runner state unreadable: {e}", path.display()))?;
    observer.load_state(&st.observer);
    let record = Record {
        series: Series {
            columns,
            rows: st
                .rows
                .iter()
                .map(|r| r.iter().map(|b| f64::from_bits(*b)).collect())
                .collect(),
        },
        next_out: f64::from_bits(st.next_out),
        snap_idx: st.snap_idx,
        governing: st.governing,
        dt_range: [
            f64::from_bits(st.dt_range[0]),
            f64::from_bits(st.dt_range[1]),
        ],
        step_seconds: st.step_seconds,
        vtk_index: st.vtk_index,
    };
    Ok((sim, record))
}

/// The checkpoint of a run now, as bytes.
pub fn checkpoint(sim: &Simulation, record: &Record, observer: &dyn Observer) -> Vec<u8> {
    let state = RunnerState {
        rows: record
            .series
            .rows
            .iter()
            .map(|r| r.iter().map(|v| v.to_bits()).collect())
            .collect(),
        next_out: record.next_out.to_bits(),
        snap_idx: record.snap_idx,
        governing: record.governing.clone(),
        dt_range: [record.dt_range[0].to_bits(), record.dt_range[1].to_bits()],
        step_seconds: record.step_seconds,
        observer: observer.save_state(),
        vtk_index: record.vtk_index.clone(),
    };
    let extra = serde_json::to_vec(&state).unwrap_or_default();
    solver::checkpoint::to_bytes(sim, &extra)
}
