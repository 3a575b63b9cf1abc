//! Typed errors of the core. Allocation-free so that the `no_std` filter can use them too.
//! The Python binding maps [`CoreError::InvalidParameter`] / [`CoreError::InvalidInput`] to
//! `ValueError` and the others to `flexlv.ConvergenceError` / `flexlv.DivergenceError`.

use core::fmt;

/// Every fallible core function returns this.
#[derive(Debug, Clone, PartialEq)]
pub enum CoreError {
    /// A scalar parameter outside its allowed range (or not finite).
    InvalidParameter {
        /// the parameter's public name, e.g. `"l1"`
        name: &'static str,
        /// the allowed range in words, e.g. `"0 < l1 < 1"`
        allowed: &'static str,
        /// the offending value
        value: f64,
    },
    /// A structured input that is wrong as a whole (shape, ordering, non-finite entries).
    InvalidInput {
        /// the parameter's public name
        name: &'static str,
        /// what is wrong and what is allowed
        reason: &'static str,
    },
    /// An iterative method did not converge (root finding, eigen-solver, bracketing).
    NoConvergence {
        /// what failed to converge
        what: &'static str,
    },
    /// A time integration grew without bound (over-critical load or unstable loop).
    Diverged {
        /// the time at which the state stopped being finite or exceeded the bound
        time: f64,
    },
}

/// Shorthand for `Result<T, CoreError>`.
pub type CoreResult<T> = Result<T, CoreError>;

impl fmt::Display for CoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CoreError::InvalidParameter {
                name,
                allowed,
                value,
            } => write!(f, "{name} = {value} is out of range; allowed: {allowed}"),
            CoreError::InvalidInput { name, reason } => write!(f, "invalid {name}: {reason}"),
            CoreError::NoConvergence { what } => write!(f, "{what} did not converge"),
            CoreError::Diverged { time } => write!(f, "the response diverged at t = {time}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for CoreError {}

/// Check `lo < value < hi` (open interval) and finiteness.
pub fn check_open(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    allowed: &'static str,
) -> CoreResult<f64> {
    if value.is_finite() && value > lo && value < hi {
        Ok(value)
    } else {
        Err(CoreError::InvalidParameter {
            name,
            allowed,
            value,
        })
    }
}

/// Check `lo <= value <= hi` (closed interval) and finiteness.
pub fn check_closed(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    allowed: &'static str,
) -> CoreResult<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(CoreError::InvalidParameter {
            name,
            allowed,
            value,
        })
    }
}
