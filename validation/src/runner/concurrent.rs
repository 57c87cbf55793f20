//! Cases side by side: `workers` threads take cases from one queue, in the order given,
//! and run each in a rayon pool of `threads` threads of its own.
//!
//! The solver's sums are ordered by particle, never by thread (`scatter`), so a case gives
//! bitwise the same results in any pool; running cases side by side changes when they
//! finish, not what they compute.

use crate::results::CaseResult;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Runs `run_one` on every task, `workers` at a time, each in a pool of `threads` threads;
/// `done` sees each task and its result as it finishes. The results come back in the order
/// of `tasks`.
pub fn run<T, F, D>(
    tasks: &[T],
    workers: usize,
    threads: usize,
    run_one: F,
    done: D,
) -> Vec<CaseResult>
where
    T: Sync,
    F: Fn(&T) -> CaseResult + Sync,
    D: Fn(&T, &CaseResult) + Sync,
{
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<CaseResult>>> = Mutex::new(vec![None; tasks.len()]);
    std::thread::scope(|s| {
        for _ in 0..workers.clamp(1, tasks.len().max(1)) {
            s.spawn(|| {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads.max(1))
                    .build()
                    .expect("a case's thread pool can be built");
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(task) = tasks.get(k) else { break };
                    let r = pool.install(|| run_one(task));
                    done(task, &r);
                    results.lock().expect("no worker panicked")[k] = Some(r);
                }
            });
        }
    });
    results
        .into_inner()
        .expect("no worker panicked")
        .into_iter()
        .map(|r| r.expect("every case ran"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cases::Profile;

    /// Every name runs once, in a pool of the asked size, and the results come back in the
    /// order of the names whatever order the workers finish in.
    #[test]
    fn every_case_runs_once_in_its_own_pool_and_results_keep_their_order() {
        let names: Vec<String> = (0..7).map(|k| format!("case-{k}")).collect();
        let seen = Mutex::new(Vec::new());
        let results = run(
            &names,
            3,
            2,
            |name: &String| {
                let k: u64 = name[5..].parse().unwrap();
                std::thread::sleep(std::time::Duration::from_millis(10 * (7 - k)));
                let mut r = crate::runner::error_result(name, Profile::Quick, String::new());
                r.threads = rayon::current_num_threads();
                r
            },
            |_, r| seen.lock().unwrap().push(r.case.clone()),
        );
        let got: Vec<&str> = results.iter().map(|r| r.case.as_str()).collect();
        let want: Vec<&str> = names.iter().map(String::as_str).collect();
        assert_eq!(got, want);
        assert!(results.iter().all(|r| r.threads == 2));
        let mut seen = seen.into_inner().unwrap();
        seen.sort();
        assert_eq!(seen, want);
    }
}
