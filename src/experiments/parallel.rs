//! Runs independent jobs (seeds, configurations) on a few threads.

use crate::Result;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// `f` over `items` on `workers` threads of rayon's global pool, the pool burn's CPU backends
/// run their kernels' parallel parts on; results in the items' order, or the first error.
///
/// As the pool's own threads, a job's parallel kernels run on its thread, or on another that
/// has no job left. Jobs on threads of their own handed their kernels to the pool from outside,
/// four busy threads on two cores: the platformer's two ILPO step-1 trainings side by side took
/// 15-20% longer. At most the pool's size of jobs run at once (`RAYON_NUM_THREADS`, by default
/// one per core).
pub fn parallel_map<T: Sync, R: Send>(
    items: &[T],
    workers: usize,
    f: impl Fn(&T) -> Result<R> + Sync,
) -> Result<Vec<R>> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<R>>>> =
        Mutex::new((0..items.len()).map(|_| None).collect());
    rayon::scope(|scope| {
        for _ in 0..workers.clamp(1, items.len().max(1)) {
            scope.spawn(|_| {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(item) = items.get(i) else { break };
                    let result = f(item);
                    results.lock().expect("no worker panicked")[i] = Some(result);
                }
            });
        }
    });
    results
        .into_inner()
        .expect("no worker panicked")
        .into_iter()
        .map(|r| r.expect("every item ran"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_order_and_reports_errors() {
        let squares = parallel_map(&[1, 2, 3, 4, 5], 2, |&x| Ok(x * x)).unwrap();
        assert_eq!(squares, vec![1, 4, 9, 16, 25]);
        let failed = parallel_map(&[1, 2, 3], 2, |&x| {
            if x == 2 {
                Err(crate::Error::Config("two".into()))
            } else {
                Ok(x)
            }
        });
        assert!(failed.is_err());
    }

    #[test]
    fn jobs_may_run_parallel_maps_of_their_own() {
        let sums = parallel_map(&[1, 2, 3], 2, |&x| {
            let inner = parallel_map(&[x, 10 * x], 2, |&y| Ok(y + 1))?;
            Ok(inner.iter().sum::<i32>())
        })
        .unwrap();
        assert_eq!(sums, vec![13, 24, 35]);
    }
}
