//! `bench`: whole steps of a case timed, printed as one JSON object.

use super::args::BenchArgs;
use super::output::emit;
use std::path::Path;
use std::process::ExitCode;
use validation::cases::{self, Profile};

pub fn bench(a: BenchArgs) -> ExitCode {
    let load = |sets: &[(String, String)]| -> Result<solver::case::Case, String> {
        match cases::find(&a.case) {
            Some(reg) => reg.load(Profile::Standard, sets),
            None => cases::load_path(Path::new(&a.case), Profile::Standard, sets)
                .map(|(loaded, _)| loaded),
        }
        .map(|loaded| loaded.case)
        .map_err(|e| e.to_string())
    };
    let mut case = match load(&a.sets) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(n) = a.particles {
        let est = case.estimated_particles().max(1.0);
        let dx = case.numerics.dx * (est / n as f64).sqrt();
        let mut sets = a.sets.clone();
        sets.push(("numerics.dx".into(), format!("{dx:e}")));
        // A rescaled Δx needs its own stable step: a fixed one would break the acoustic limit.
        sets.push((
            "time.step".into(),
            "{ mode = \"adaptive\", cfl = 0.25 }".into(),
        ));
        case = match load(&sets) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
    }
    let mut sim = match solver::scheme::Simulation::new(&case) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    // The steps run on a worker of the pool, as a harness run does (`runner::concurrent`):
    // from outside it, every parallel section would wake a worker and wait for it.
    let run = |sim: &mut solver::scheme::Simulation, steps: u64| -> Result<f64, String> {
        rayon::scope(|_| {
            let t0 = std::time::Instant::now();
            for _ in 0..steps {
                sim.step().map_err(|e| e.to_string())?;
            }
            Ok(t0.elapsed().as_secs_f64())
        })
    };
    if let Err(e) = run(&mut sim, 10) {
        eprintln!("error: warm-up: {e}");
        return ExitCode::from(2);
    }
    sim.reset_stage_seconds();
    let rebuilds_before = sim.neighbour_rebuilds();
    let seconds = match run(&mut sim, a.steps) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let n = sim.n_fluid();
    let out = serde_json::json!({
        "case": a.case,
        "particles": n,
        "steps": a.steps,
        "seconds": seconds,
        "particle_steps_per_second": n as f64 * a.steps as f64 / seconds,
        "threads": rayon::current_num_threads(),
        "neighbours_per_particle": sim.mean_neighbours(),
        "force_passes_per_step": sim.force_passes_per_step(),
        "kernel": case.numerics.kernel.name(),
        "dx": case.numerics.dx,
        "stage_seconds": sim.stage_seconds(),
        "neighbour_rebuilds": sim.neighbour_rebuilds() - rebuilds_before,
    });
    emit(&format!("{out}\n"));
    ExitCode::SUCCESS
}
