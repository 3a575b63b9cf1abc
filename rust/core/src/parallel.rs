//! The one pool policy of every parallel entry point (maps, margins, dispersions): a rayon thread
//! pool per process, built lazily on first use.
//!
//! A pool's worker threads do not survive `fork()`: a child started by `fork` after its parent
//! used a pool inherits the pool's bookkeeping but none of its threads, and work handed to it
//! waits forever. rayon's global pool cannot be rebuilt, so no entry point of the core uses it.
//! The pool here is tied to the id of the process that built it; a process that finds the pool
//! of another process (its parent's, inherited by `fork`) builds its own. The inherited pool is
//! leaked, never joined: its threads are not there to join.
//!
//! faer's parallelism is never set process-wide. The small dense problems of one operating point
//! (eigenvalues of a closed loop of a few dozen states) run on the calling thread, below faer's
//! parallel thresholds; handing each to a pool thread would cost a thread wake-up per call. The
//! parallel loops over many operating points or configurations run on this process's pool
//! ([`map`]), where anything faer spreads lands on the same pool.
//!
//! Stopping. A long call takes a [`Cancel`] flag that its caller sets to stop it (the binding
//! sets it on Ctrl-C). The loops over many items ([`map_until`]) look at it before each item:
//! an item not started when it is set is `None`, every finished one is kept. A long single
//! computation (a time integration, a monodromy matrix) looks at it between its steps and
//! returns [`crate::CoreError::Interrupted`]. The flag is only read, never cleared, here.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use rayon::ThreadPool;

/// The pool and the id of the process that built it.
static POOL: Mutex<Option<(u32, Arc<ThreadPool>)>> = Mutex::new(None);

/// The pool of this process, built on first use (`None` if no pool can be built: the caller then
/// runs sequentially).
pub fn process_pool() -> Option<Arc<ThreadPool>> {
    let pid = std::process::id();
    let mut guard = POOL.lock().unwrap_or_else(|e| e.into_inner());
    match guard.as_ref() {
        Some((owner, pool)) if *owner == pid => Some(pool.clone()),
        _ => {
            if let Some(old) = guard.take() {
                // the parent's pool, inherited by fork: its threads do not exist here
                std::mem::forget(old);
            }
            let pool = Arc::new(rayon::ThreadPoolBuilder::new().build().ok()?);
            *guard = Some((pid, pool.clone()));
            Some(pool)
        }
    }
}

/// Runs `f` on this process's pool (sequentially on the calling thread if there is none): every
/// rayon call inside `f`, faer's included, uses the process's pool, never rayon's global one.
pub fn install<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    match process_pool() {
        Some(pool) => pool.install(f),
        None => f(),
    }
}

/// `items.map(f)` in parallel on this process's pool, in the order of `items`.
pub fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    use rayon::prelude::*;
    install(|| items.par_iter().map(&f).collect())
}

/// A request to stop long work, set by the caller (from any thread), read by the work.
#[derive(Debug, Default)]
pub struct Cancel(AtomicBool);

impl Cancel {
    /// A flag not set.
    pub const fn new() -> Self {
        Cancel(AtomicBool::new(false))
    }

    /// A flag that is never set (for callers that do not stop their work).
    pub fn never() -> &'static Cancel {
        static NEVER: Cancel = Cancel::new();
        &NEVER
    }

    /// Ask the work to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether the work was asked to stop.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// `Err(Interrupted)` once the work was asked to stop.
    pub fn check(&self) -> crate::CoreResult<()> {
        if self.is_cancelled() {
            Err(crate::CoreError::Interrupted)
        } else {
            Ok(())
        }
    }
}

/// [`map`] that stops early when `cancel` is set: each item looks at the flag before it starts,
/// so the call returns within one item's duration once the flag is set; an item not started by
/// then is `None`, every finished one is kept.
pub fn map_until<T: Sync, R: Send>(
    items: &[T],
    cancel: &Cancel,
    f: impl Fn(&T) -> R + Sync + Send,
) -> Vec<Option<R>> {
    map(items, |x| (!cancel.is_cancelled()).then(|| f(x)))
}

/// [`map_until`] over per-item results: an item not started is `Err(Interrupted)`.
pub fn map_results_until<T: Sync, R: Send>(
    items: &[T],
    cancel: &Cancel,
    f: impl Fn(&T) -> crate::CoreResult<R> + Sync + Send,
) -> Vec<crate::CoreResult<R>> {
    map_until(items, cancel, f)
        .into_iter()
        .map(|r| r.unwrap_or(Err(crate::CoreError::Interrupted)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_pool_per_process_reused() {
        let a = process_pool().unwrap();
        let b = process_pool().unwrap();
        assert!(Arc::ptr_eq(&a, &b));
    }

    #[test]
    fn map_keeps_the_order() {
        let v: Vec<usize> = (0..1000).collect();
        let out = map(&v, |x| x * 2);
        assert_eq!(out, v.iter().map(|x| x * 2).collect::<Vec<_>>());
    }

    #[test]
    fn map_until_keeps_what_finished_and_skips_the_rest() {
        let cancel = Cancel::new();
        let v: Vec<usize> = (0..200).collect();
        // the 10th item to finish asks to stop: the rest not started by then are skipped
        let started = std::sync::atomic::AtomicUsize::new(0);
        let out = map_until(&v, &cancel, |x| {
            if started.fetch_add(1, Ordering::Relaxed) == 9 {
                cancel.cancel();
            }
            x * 2
        });
        let kept: Vec<_> = out
            .iter()
            .enumerate()
            .filter_map(|(i, r)| r.map(|y| (i, y)))
            .collect();
        assert!(kept.len() >= 10 && kept.len() < v.len(), "{}", kept.len());
        assert!(kept.iter().all(|&(i, y)| y == 2 * i));
        // nothing starts once the flag is set
        assert!(map_until(&v, &cancel, |x| *x).iter().all(Option::is_none));
        let r = map_results_until(&v[..3], &cancel, |x| Ok(*x));
        assert!(r.iter().all(|e| *e == Err(crate::CoreError::Interrupted)));
        assert!(!Cancel::never().is_cancelled());
    }

    #[test]
    fn install_runs_inside_the_process_pool() {
        let pool = process_pool().unwrap();
        let n = install(rayon::current_num_threads);
        assert_eq!(n, pool.current_num_threads());
        // not the global pool's index space: a worker of ours reports an index
        assert!(install(rayon::current_thread_index).is_some());
    }
}
