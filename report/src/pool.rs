//! A tiny work pool: independent jobs on as many threads as the machine has, results in job order
//! (so the output never depends on the scheduling).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Run `job(0..n)` on up to `available_parallelism` threads; the results come back in index order.
pub fn run_parallel<T: Send>(n: usize, job: impl Fn(usize) -> T + Sync) -> Vec<T> {
    run_parallel_on(std::thread::available_parallelism().map_or(1, |w| w.get()), n, job)
}

/// Run `job(0..n)` on up to `threads` threads (at least one); the results come back in index order.
pub fn run_parallel_on<T: Send>(threads: usize, n: usize, job: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let slots: Vec<Mutex<Option<T>>> = (0..n).map(|_| Mutex::new(None)).collect();
    let next = AtomicUsize::new(0);
    let workers = threads.max(1).min(n);
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= n {
                    break;
                }
                let value = job(i);
                *slots[i].lock().expect("a slot is locked only to store its result") = Some(value);
            });
        }
    });
    slots.into_iter().map(|s| s.into_inner().expect("not poisoned").expect("every job ran")).collect()
}
