//! `flexlv._core`: the thin PyO3 binding over `flexlv-core`.
//!
//! All core errors are mapped to Python exceptions here, in one place (`From<CoreErrorPy> for
//! PyErr`): bad input → `ValueError`, non-convergence → `flexlv.ConvergenceError`, a diverging
//! integration → `flexlv.DivergenceError`, work stopped on request (Ctrl-C) → `KeyboardInterrupt`. Every stage registers its functions and classes from
//! its own file under `src/bind/`.

use flexlv_core::CoreError;
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

mod bind;

create_exception!(
    _core,
    ConvergenceError,
    PyRuntimeError,
    "An iterative computation in the flexlv core did not converge."
);
create_exception!(
    _core,
    DivergenceError,
    PyRuntimeError,
    "A simulation diverged (over-critical load or unstable loop)."
);

/// Wrapper so that `?` turns a core error into the right Python exception.
pub struct CoreErrorPy(pub CoreError);

impl From<CoreError> for CoreErrorPy {
    fn from(e: CoreError) -> Self {
        CoreErrorPy(e)
    }
}

impl From<CoreErrorPy> for PyErr {
    fn from(e: CoreErrorPy) -> PyErr {
        let msg = e.0.to_string();
        match e.0 {
            CoreError::InvalidParameter { .. } | CoreError::InvalidInput { .. } => {
                PyValueError::new_err(msg)
            }
            CoreError::NoConvergence { .. } => ConvergenceError::new_err(msg),
            CoreError::Diverged { .. } => DivergenceError::new_err(msg),
            CoreError::Interrupted => PyKeyboardInterrupt::new_err(msg),
        }
    }
}

/// A field of a vehicle description out of range (`segments[2].ei = -1 …`): a `ValueError`.
pub fn field_error(e: flexlv_core::vehicle::FieldError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Result type of binding functions.
pub type PyCoreResult<T> = Result<T, CoreErrorPy>;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ConvergenceError", m.py().get_type::<ConvergenceError>())?;
    m.add("DivergenceError", m.py().get_type::<DivergenceError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    bind::structure::register(m)?;
    bind::notch::register(m)?;
    bind::integrate::register(m)?;
    bind::closed_loop::register(m)?;
    bind::dispersions::register(m)?;
    bind::vehicle::register(m)?;
    bind::flight::register(m)?;
    bind::pulsating::register(m)?;
    Ok(())
}
