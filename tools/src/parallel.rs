//! Flights on several threads (`cyb-mpc-sweep`, `cyb-nn`): each item once, results in the items'
//! order.

use std::sync::Mutex;

/// `f` of every item, on `jobs` threads (at least one), in the items' order.
pub fn par_map<T: Sync, R: Send>(items: &[T], jobs: usize, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let next = Mutex::new(0usize);
    let results: Mutex<Vec<Option<R>>> = Mutex::new((0..items.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..jobs.max(1) {
            scope.spawn(|| {
                loop {
                    let i = {
                        let mut n = next.lock().unwrap_or_else(|e| e.into_inner());
                        let i = *n;
                        *n += 1;
                        i
                    };
                    let Some(item) = items.get(i) else { break };
                    let r = f(item);
                    results.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(r);
                }
            });
        }
    });
    // Every index below the length was taken by exactly one thread, and each thread stores before
    // taking the next, so every slot is filled once the scope has joined.
    results.into_inner().unwrap_or_else(|e| e.into_inner()).into_iter().flatten().collect()
}
