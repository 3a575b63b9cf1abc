//! TEMPORARY: a verbatim copy of helper "notch"'s work-in-progress `crate::notch` (issue 4), so
//! that the closed loop builds before that stage lands on main. It is deleted, and the loop
//! switches to `crate::notch`, as soon as it does; nothing else may use it.
#![allow(dead_code)]
mod adaptive;
mod fixed;

pub use adaptive::{AdaptiveNotch, AdaptiveNotchConfig};
pub use fixed::{NotchCoefficients, NotchState};
