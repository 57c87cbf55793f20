//! Runs one case: steps the simulation, samples probes at output times, writes snapshots,
//! the series and the result, and turns a blow-up into a `diverged` result.
//!
//! [`outputs`] writes the CSV files, [`resume`] the checkpoints, [`progress`] what a person
//! watching sees.

pub mod concurrent;
pub mod members;
pub mod outputs;
pub mod progress;
pub mod resume;
pub mod vtk;

pub use outputs::write_snapshot;
pub use resume::CHECKPOINT;

use crate::cases::Profile;
use crate::observers::Observer;
use crate::results::Series;
use crate::results::{write_atomic, CaseResult, Divergence, Status};
use outputs::write_series;
pub use progress::Display;
use progress::Progress;
use solver::case::Case;
use solver::particles::Fluid;
use solver::scheme::Simulation;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What to run.
pub struct Job<'a> {
    /// Result name (output folder).
    pub name: String,
    /// Profile.
    pub profile: Profile,
    /// The loaded case.
    pub case: Case,
    /// Case file name, for messages.
    pub file: String,
    /// Observer.
    pub observer: Box<dyn Observer + 'a>,
    /// Write a checkpoint every this many simulated seconds.
    pub checkpoint_every: Option<f64>,
    /// Continue from `checkpoint.bin` in the case folder if there is one.
    pub resume: bool,
    /// Write ParaView files (`vtk/particles_*.vtk`, `particles.pvd`) at every output time.
    pub vtk: bool,
    /// Ensemble member: 0 runs the case as it is, k ≥ 1 from positions perturbed by
    /// [`members::perturb`], writing to [`crate::judge::ensemble::member_dir`] in the case
    /// folder.
    pub member: u64,
}

/// The commit the binary was built from (`-dirty` when tracked files differed from it), or
/// "unknown" when it was built outside a git repository (`validation/build.rs`).
pub fn git_commit() -> String {
    env!("VALIDATION_GIT_COMMIT").to_string()
}

/// A result for a case that could not start.
pub fn error_result(name: &str, profile: Profile, message: String) -> CaseResult {
    CaseResult {
        threads: rayon::current_num_threads(),
        git_commit: git_commit(),
        error: Some(message),
        ..CaseResult::empty(name, profile.name(), Status::Error)
    }
}

/// The bookkeeping of a run between steps: what a checkpoint carries besides the solver's
/// state.
pub struct Record {
    /// Probe series so far.
    pub series: Series,
    /// Time of the next output (probe sample), s.
    pub next_out: f64,
    /// Index of the next snapshot time.
    pub snap_idx: usize,
    /// Steps each Δt limit governed.
    pub governing: BTreeMap<String, u64>,
    /// Smallest and largest Δt taken, s.
    pub dt_range: [f64; 2],
    /// Wall-clock seconds spent stepping.
    pub step_seconds: f64,
    /// The VTK files written (time, file).
    pub vtk_index: Vec<(f64, String)>,
}

impl Record {
    fn sample(&mut self, sim: &Simulation, obs: &mut dyn Observer) {
        let mut row = vec![sim.time];
        row.extend(obs.sample(sim));
        self.series.rows.push(row);
    }
}

/// How the stepping ended.
struct Outcome {
    divergence: Option<Divergence>,
    io_error: Option<String>,
}

/// A run in progress: the job's settings, its folder and what it has written.
struct Running<'a> {
    name: String,
    case: Case,
    dir: PathBuf,
    ckpt_path: PathBuf,
    observer: Box<dyn Observer + 'a>,
    checkpoint_every: Option<f64>,
    vtk: bool,
}

/// Runs a job and writes `out/<name>/{result.json, series.csv, case.toml, snapshot_*.csv}`.
pub fn run(job: Job, out: &Path, display: &Display) -> CaseResult {
    let start = Instant::now();
    let (profile, file, resume) = (job.profile, job.file.clone(), job.resume);
    let dir = match job.member {
        0 => out.join(&job.name),
        k => out
            .join(&job.name)
            .join(crate::judge::ensemble::member_dir(k)),
    };
    let member = job.member;
    if let Err(e) = std::fs::create_dir_all(&dir) {
        return error_result(
            &job.name,
            profile,
            format!("cannot create {}: {e}", dir.display()),
        );
    }
    let _ = write_atomic(&dir.join("case.toml"), job.case.to_toml().as_bytes());
    let mut r = Running {
        ckpt_path: dir.join(CHECKPOINT),
        dir,
        name: job.name,
        case: job.case,
        observer: job.observer,
        checkpoint_every: job.checkpoint_every,
        vtk: job.vtk,
    };
    let (mut sim, mut record, fresh) = match r.start(&file, resume, member, display) {
        Ok(x) => x,
        Err(message) => return error_result(&r.name, profile, message),
    };
    let outcome = r.step_to_end(&mut sim, &mut record, fresh, display);
    r.finish(&sim, &record, outcome, profile, start)
}

impl Running<'_> {
    /// The simulation and its record: restored from the checkpoint when asked and there is
    /// one (then `fresh` is false), else new.
    fn start(
        &mut self,
        file: &str,
        resume: bool,
        member: u64,
        display: &Display,
    ) -> Result<(Simulation, Record, bool), String> {
        let mut columns = vec!["t".to_string()];
        columns.extend(self.observer.columns());
        if resume && self.ckpt_path.is_file() {
            let (sim, record) =
                resume::restore(&self.case, &self.ckpt_path, columns, self.observer.as_mut())?;
            if !display.is_quiet() {
                display.println(&format!(
                    "  {}: resumed from {} at t = {:.6} s, step {}\n",
                    self.name,
                    self.ckpt_path.display(),
                    sim.time,
                    sim.step
                ));
            }
            return Ok((sim, record, false));
        }
        let mut sim = Simulation::new_named(&self.case, file).map_err(|e| e.to_string())?;
        members::perturb(&mut sim, member);
        if !sim.projection_divergence.is_empty() && !display.is_quiet() {
            let d: Vec<String> = sim
                .projection_divergence
                .iter()
                .map(|v| format!("{v:.3e}"))
                .collect();
            display.println(&format!(
                "  {}: initial projection, RMS grid divergence of a before each pass and after the last: {} 1/s²\n",
                self.name,
                d.join(" → ")
            ));
        }
        let mut record = Record {
            series: Series {
                columns,
                rows: Vec::new(),
            },
            next_out: self.case.time.output_interval,
            snap_idx: 0,
            governing: BTreeMap::new(),
            dt_range: [f64::INFINITY, 0.0],
            step_seconds: 0.0,
            vtk_index: Vec::new(),
        };
        record.sample(&sim, self.observer.as_mut());
        Ok((sim, record, true))
    }

    /// Writes ParaView files of the current state when asked; an error as text.
    fn write_vtk(&self, sim: &Simulation, record: &mut Record) -> Option<String> {
        if !self.vtk {
            return None;
        }
        let k = record.vtk_index.len();
        crate::runner::vtk::write(&self.dir, sim, &self.name, k, &mut record.vtk_index).err()
    }

    /// Steps to the end time (or until the observer has what it needs, or a blow-up),
    /// sampling, writing snapshots and checkpoints on the way.
    fn step_to_end(
        &mut self,
        sim: &mut Simulation,
        record: &mut Record,
        fresh: bool,
        display: &Display,
    ) -> Outcome {
        let mut snap_times = self.observer.snapshot_times();
        snap_times.sort_by(f64::total_cmp);
        let interval = self.case.time.output_interval;
        let end = self.case.time.end;
        let mut next_ckpt = self
            .checkpoint_every
            .map(|e| (sim.time / e).floor() * e + e);
        let mut last_good: (f64, Fluid) = (sim.time, sim.fluid.clone());
        let mut progress = Progress::new(&self.name, end, display);
        let n = sim.n_fluid() as f64;
        let mut out = Outcome {
            divergence: None,
            io_error: None,
        };
        if fresh {
            let _ = std::fs::remove_file(&self.ckpt_path);
            let _ = write_snapshot(&self.dir.join("snapshot_t0.csv"), &sim.fluid);
            if let Some(e) = self.write_vtk(sim, record) {
                out.io_error = Some(e);
            }
        }
        let mut stopped_early = false;
        while sim.time < end && !stopped_early {
            let t0 = Instant::now();
            let r = sim.step();
            record.step_seconds += t0.elapsed().as_secs_f64();
            match r {
                Ok(info) => {
                    *record
                        .governing
                        .entry(info.limits.governing.name().to_string())
                        .or_default() += 1;
                    record.dt_range[0] = record.dt_range[0].min(info.limits.dt);
                    record.dt_range[1] = record.dt_range[1].max(info.limits.dt);
                }
                Err(d) => {
                    out.divergence = Some(self.diverged(sim, &last_good, d));
                    break;
                }
            }
            if sim.time >= record.next_out - 1e-12 * interval {
                record.sample(sim, self.observer.as_mut());
                last_good = (sim.time, sim.fluid.clone());
                while record.next_out <= sim.time + 1e-12 * interval {
                    record.next_out += interval;
                }
                let pss = n * sim.step as f64 / record.step_seconds.max(1e-9);
                progress.update(sim.time, sim.step, pss);
                if let Some(e) = self.write_vtk(sim, record) {
                    out.io_error = Some(e);
                }
                stopped_early = self.observer.finished();
            }
            while record.snap_idx < snap_times.len()
                && sim.time >= snap_times[record.snap_idx] - 1e-12
            {
                let at = snap_times[record.snap_idx];
                self.observer.at_time(at, sim);
                let file = format!("snapshot_t{at:.4}.csv");
                if let Err(e) = write_snapshot(&self.dir.join(file), &sim.fluid) {
                    out.io_error = Some(e.to_string());
                }
                record.snap_idx += 1;
            }
            if let (Some(every), Some(at)) = (self.checkpoint_every, next_ckpt) {
                if sim.time >= at && sim.time < end {
                    let bytes = resume::checkpoint(sim, record, self.observer.as_ref());
                    if let Err(e) = write_atomic(&self.ckpt_path, &bytes) {
                        out.io_error = Some(format!("{}: {e}", self.ckpt_path.display()));
                    }
                    next_ckpt =
                        Some(at + every * ((sim.time - at) / every).floor().max(0.0) + every);
                }
            }
        }
        progress.finish();
        out
    }

    /// Writes the last good state and the state at the blow-up; the divergence record.
    fn diverged(
        &self,
        sim: &Simulation,
        last_good: &(f64, Fluid),
        d: solver::error::Diverged,
    ) -> Divergence {
        let (t, f) = last_good;
        let file = format!("snapshot_last_good_t{t:.4}.csv");
        let _ = write_snapshot(&self.dir.join(&file), f);
        let _ = write_snapshot(&self.dir.join("snapshot_at_divergence.csv"), &sim.fluid);
        Divergence {
            step: d.step,
            time: d.time,
            particle: d.particle,
            reason: d.reason.to_string(),
            last_good_snapshot: Some(file),
        }
    }

    /// The final snapshot, the series, the checks and `result.json`.
    fn finish(
        &mut self,
        sim: &Simulation,
        record: &Record,
        outcome: Outcome,
        profile: Profile,
        start: Instant,
    ) -> CaseResult {
        let Outcome {
            divergence,
            mut io_error,
        } = outcome;
        if divergence.is_none() {
            let _ = write_snapshot(&self.dir.join("snapshot_final.csv"), &sim.fluid);
        }
        if let Err(e) = write_series(&self.dir.join("series.csv"), &record.series) {
            io_error = Some(e.to_string());
        }
        let checks = if divergence.is_none() {
            self.observer.checks(&record.series)
        } else {
            self.observer.checks_before_divergence(&record.series)
        };
        let status = if divergence.is_some() {
            Status::Diverged
        } else if io_error.is_some() {
            Status::Error
        } else {
            crate::results::status_of(&checks)
        };
        let n = sim.n_fluid() as f64;
        let dt_range = record.dt_range;
        let result = CaseResult {
            case: self.name.clone(),
            profile: profile.name().to_string(),
            status,
            particles: sim.n_fluid(),
            steps: sim.step,
            sim_time: sim.time,
            wall_seconds: start.elapsed().as_secs_f64(),
            particle_steps_per_second: n * sim.step as f64 / record.step_seconds.max(1e-9),
            force_passes_per_step: sim.force_passes_per_step(),
            neighbours_per_particle: sim.mean_neighbours(),
            neighbour_rebuilds: sim.neighbour_rebuilds(),
            stage_seconds: Some(sim.stage_seconds()),
            threads: rayon::current_num_threads(),
            git_commit: git_commit(),
            kernel: self.case.numerics.kernel.name().to_string(),
            dx: self.case.numerics.dx,
            dt_governing: record.governing.clone(),
            dt_range: if dt_range[0].is_finite() {
                dt_range
            } else {
                [0.0, 0.0]
            },
            checks,
            divergence,
            error: io_error,
            extra: self.observer.extra(&record.series),
        };
        if let Ok(text) = serde_json::to_string_pretty(&result) {
            let _ = write_atomic(&self.dir.join("result.json"), text.as_bytes());
        }
        result
    }
}
