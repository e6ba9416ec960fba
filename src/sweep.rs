//! Many runs on a pool of threads, each result handed over in input order as soon as it
//! and every run before it are done: what `tursiops sweep`, the Python package's `sweep`
//! and a Rust program's own parameter studies share.
//!
//! ```
//! use tursiops::spec::SimulationSpec;
//! use tursiops::{Pattern, Record};
//! let specs: Vec<_> = [10.0, 20.0]
//!     .iter()
//!     .map(|&h| {
//!         let mut s = SimulationSpec::default();
//!         s.gait.pattern = Some(Pattern::HeadOffset);
//!         s.gait.head_offset_deg = Some(h);
//!         s.duration_s = 20.0;
//!         s.load()
//!     })
//!     .collect::<Result<_, _>>()?;
//! let mut yaw = Vec::new();
//! tursiops::sweep::sweep(&specs, 2, Record::default(), |_, outcome| {
//!     yaw.push(outcome.as_ref().map(|o| o.result.metrics.yaw_rate_rad_s).ok());
//!     Ok::<(), ()>(())
//! })
//! .ok();
//! assert!(yaw[1] > yaw[0]); // more head offset, a faster turn
//! # Ok::<(), tursiops::Error>(())
//! ```

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

use crate::spec::{LoadedSpec, Outcome};
use crate::{Error, Record};

/// Runs `work(i)` for `i` in `0..n` on `threads` workers (at least one) and hands each
/// result to `emit` in index order, as soon as it and all before it are done. Workers
/// take the next index when they finish one, so results arrive nearly in order and few
/// wait. An error from `emit` stops the workers after their current item and is
/// returned.
///
/// # Errors
/// The first error `emit` returns.
pub fn ordered<T, W, E, F>(n: usize, threads: usize, work: W, mut emit: F) -> Result<(), E>
where
    T: Send,
    W: Fn(usize) -> T + Sync,
    F: FnMut(usize, T) -> Result<(), E>,
{
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    std::thread::scope(|s| {
        let (tx, rx) = mpsc::channel::<(usize, T)>();
        for _ in 0..threads.max(1) {
            let tx = tx.clone();
            let (next, stop, work) = (&next, &stop, &work);
            s.spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= n || tx.send((i, work(i))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        let mut pending: BTreeMap<usize, T> = BTreeMap::new();
        let mut want = 0;
        for (i, r) in rx {
            pending.insert(i, r);
            while let Some(r) = pending.remove(&want) {
                if let Err(e) = emit(want, r) {
                    stop.store(true, Ordering::Relaxed);
                    return Err(e);
                }
                want += 1;
            }
        }
        Ok(())
    })
}

/// Runs every spec ([`LoadedSpec::run`], recording `record`) on `threads` workers and
/// hands each outcome to `done` in input order; a run that fails is handed over as its
/// error and the others go on. Trajectories are dropped once `done` has seen them, so
/// memory does not grow with the number of runs.
///
/// # Errors
/// The first error `done` returns, which stops the workers after their current runs.
pub fn sweep<E>(
    specs: &[LoadedSpec],
    threads: usize,
    record: Record,
    done: impl FnMut(usize, Result<Outcome, Error>) -> Result<(), E>,
) -> Result<(), E> {
    ordered(specs.len(), threads, |i| specs[i].run(record), done)
}
