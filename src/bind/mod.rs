//! One file per physics stage; each exposes `register(m)`.
pub mod closed_loop;
pub mod dispersions;
pub(crate) mod fields;
pub mod flight;
pub mod integrate;
pub mod notch;
pub mod pulsating;
pub mod structure;
pub mod vehicle;

use numpy::ndarray::Array2;
use numpy::{Complex64, IntoPyArray, PyArray2};

/// A faer matrix as an ndarray (copied), for returning to numpy.
pub(crate) fn mat_to_array(m: &flexlv_core::faer::Mat<f64>) -> Array2<f64> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)])
}

/// A faer matrix as a numpy array.
pub(crate) fn faer_matrix<'py>(
    py: Python<'py>,
    m: &flexlv_core::faer::Mat<f64>,
) -> Bound<'py, PyArray2<f64>> {
    mat_to_array(m).into_pyarray(py)
}

/// A nalgebra matrix as a numpy array.
pub(crate) fn na_matrix<'py>(
    py: Python<'py>,
    m: &flexlv_core::nalgebra::DMatrix<f64>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// faer's complex numbers as numpy's.
pub(crate) fn to_c(v: Vec<flexlv_core::faer::c64>) -> Vec<Complex64> {
    v.into_iter().map(|z| Complex64::new(z.re, z.im)).collect()
}

use std::sync::{Condvar, Mutex};
use std::time::Duration;

use flexlv_core::parallel::Cancel;
use pyo3::prelude::*;

/// How often a call waiting for its work looks at Python's signals.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Runs `work` on a thread of its own, the GIL released, while the calling thread looks at
/// Python's signals every [`SIGNAL_POLL`] (`PyErr_CheckSignals`: the handlers run on the main
/// thread only). When a handler raises (Ctrl-C: `KeyboardInterrupt`) the work's [`Cancel`] is
/// set, the work stops at its next look at the flag (it keeps what it finished), and the
/// exception comes back with the work's result. Without a signal the exception is `None` and
/// the result is the work's, bit for bit.
pub(crate) fn interruptible<R: Send>(
    py: Python<'_>,
    work: impl FnOnce(&Cancel) -> R + Send,
) -> (R, Option<PyErr>) {
    /// Marks the work finished however it ends (a panic included).
    struct Finished<'a>(&'a (Mutex<bool>, Condvar));
    impl Drop for Finished<'_> {
        fn drop(&mut self) {
            let (lock, cv) = self.0;
            *lock.lock().unwrap_or_else(|e| e.into_inner()) = true;
            cv.notify_all();
        }
    }
    let cancel = Cancel::new();
    let done = (Mutex::new(false), Condvar::new());
    std::thread::scope(|s| {
        let worker = s.spawn(|| {
            let _finished = Finished(&done);
            work(&cancel)
        });
        let mut raised = None;
        loop {
            let finished = py.detach(|| {
                let (lock, cv) = &done;
                let guard = lock.lock().unwrap_or_else(|e| e.into_inner());
                let (guard, _) = cv
                    .wait_timeout_while(guard, SIGNAL_POLL, |finished| !*finished)
                    .unwrap_or_else(|e| e.into_inner());
                *guard
            });
            if finished {
                break;
            }
            if raised.is_none() {
                if let Err(e) = py.check_signals() {
                    cancel.cancel();
                    raised = Some(e);
                }
            }
        }
        match worker.join() {
            Ok(r) => (r, raised),
            Err(panic) => std::panic::resume_unwind(panic),
        }
    })
}

/// `err` (a signal's exception) carrying what the interrupted work finished as its `partial`
/// attribute (`except KeyboardInterrupt as e: e.partial`).
pub(crate) fn with_partial<'py>(
    py: Python<'py>,
    err: PyErr,
    partial: impl IntoPyObject<'py>,
) -> PyErr {
    use pyo3::IntoPyObjectExt;
    if let Ok(p) = partial.into_bound_py_any(py) {
        let _ = err.value(py).setattr("partial", p);
    }
    err
}

/// The result of work run by [`interruptible`]: `Ok(value)`, or the signal's exception carrying
/// `value` as its `partial`.
pub(crate) fn finish_interruptible<'py, T: IntoPyObject<'py>>(
    py: Python<'py>,
    value: T,
    raised: Option<PyErr>,
) -> PyResult<T> {
    match raised {
        None => Ok(value),
        Some(e) => Err(with_partial(py, e, value)),
    }
}

/// [`interruptible`] for work that is all or nothing (a time run, a sweep returned as one
/// table): Ctrl-C raises its `KeyboardInterrupt` once the work stopped, a core error its
/// Python exception.
pub(crate) fn interruptible_all<R: Send>(
    py: Python<'_>,
    work: impl FnOnce(&Cancel) -> flexlv_core::CoreResult<R> + Send,
) -> PyResult<R> {
    match interruptible(py, work) {
        (_, Some(signal)) => Err(signal),
        (r, None) => Ok(r.map_err(crate::CoreErrorPy)?),
    }
}
