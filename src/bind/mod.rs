//! One file per physics stage; each exposes `register(m)`.
pub mod closed_loop;
pub mod dispersions;
pub mod flight;
pub mod integrate;
pub mod notch;
pub mod pulsating;
pub mod structure;
pub mod vehicle;

use numpy::ndarray::Array2;
use numpy::Complex64;

/// A faer matrix as an ndarray (copied), for returning to numpy.
pub(crate) fn mat_to_array(m: &flexlv_core::faer::Mat<f64>) -> Array2<f64> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)])
}

/// faer's complex numbers as numpy's.
pub(crate) fn to_c(v: Vec<flexlv_core::faer::c64>) -> Vec<Complex64> {
    v.into_iter().map(|z| Complex64::new(z.re, z.im)).collect()
}
