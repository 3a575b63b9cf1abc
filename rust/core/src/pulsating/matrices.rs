//! Ritz matrices given as arrays: the model of any vehicle (read through its public matrices)
//! as a [`RitzMatrices`], so that the control and pulsating analyses run on it.

use crate::error::{CoreError, CoreResult};
use crate::stability::RitzMatrices;
use faer::Mat;

/// M, K0, G, F, the thrust-free frequencies and one damping matrix, as given.
///
/// The damping matrix is the one the model computed for the damping ratios the caller will
/// pass ([`RitzMatrices::damping_matrix`] returns it whatever the ratios): the rule that makes
/// C from ζ stays with the model that owns it.
#[derive(Debug, Clone)]
pub struct GivenMatrices {
    m: Mat<f64>,
    k0: Mat<f64>,
    g: Mat<f64>,
    f: Mat<f64>,
    c: Mat<f64>,
    omega: Vec<f64>,
    discrete_damping: bool,
}

fn square(name: &'static str, a: &[f64], n: usize) -> CoreResult<Mat<f64>> {
    if a.len() != n * n || a.iter().any(|v| !v.is_finite()) {
        return Err(CoreError::InvalidInput {
            name,
            reason: "must be a finite n x n matrix (n = number of modes)",
        });
    }
    Ok(Mat::from_fn(n, n, |i, j| a[i * n + j]))
}

impl GivenMatrices {
    /// From row-major n×n arrays and the thrust-free frequencies ω̄ᵢ (> 0, ascending); `c` is
    /// the damping matrix (zeros if `None`), `discrete_damping` whether it has terms beyond the
    /// modal ratios (joint dashpots).
    ///
    /// # Errors
    /// [`CoreError::InvalidInput`] naming the array that is not a finite n×n matrix, or
    /// frequencies that are not finite, positive and ascending.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        m: &[f64],
        k0: &[f64],
        g: &[f64],
        f: &[f64],
        omega: &[f64],
        c: Option<&[f64]>,
        discrete_damping: bool,
    ) -> CoreResult<Self> {
        let n = omega.len();
        if n == 0 || n > crate::vehicle::MAX_MODES {
            return Err(CoreError::InvalidParameter {
                name: "n_modes",
                allowed: "1 <= n_modes <= 100",
                value: n as f64,
            });
        }
        if omega.iter().any(|w| !(w.is_finite() && *w > 0.0))
            || omega.windows(2).any(|w| w[1] < w[0])
        {
            return Err(CoreError::InvalidInput {
                name: "frequencies",
                reason: "thrust-free frequencies must be finite, > 0 and ascending",
            });
        }
        let c = match c {
            Some(c) => square("damping_matrix", c, n)?,
            None => Mat::zeros(n, n),
        };
        Ok(Self {
            m: square("mass", m, n)?,
            k0: square("k0", k0, n)?,
            g: square("geometric_stiffness", g, n)?,
            f: square("follower", f, n)?,
            c,
            omega: omega.to_vec(),
            discrete_damping,
        })
    }
}

impl RitzMatrices for GivenMatrices {
    fn n(&self) -> usize {
        self.omega.len()
    }
    crate::vehicle::ritz::matrix_accessors!();
    /// The given damping matrix (the ratios are in it already).
    fn damping_matrix(&self, _zeta: &[f64]) -> Mat<f64> {
        self.c.clone()
    }
    fn omega1(&self) -> f64 {
        self.omega[0]
    }
    fn natural_frequencies(&self) -> Vec<f64> {
        self.omega.clone()
    }
    fn has_discrete_damping(&self) -> bool {
        self.discrete_damping
    }
}
