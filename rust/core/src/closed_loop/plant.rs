//! The continuous plant between two samples (actuator + rigid pitch + elastic modes) and its exact
//! discretisation.
//!
//! State `x = [δ, θ, q, x3, η₁…η_N, η̇₁…η̇_N]` (see [`crate::pitch::RigidPitch`] for θ, q, x3):
//! ```text
//! δ̇ = (u − δ)/τ                                   actuator, command u held over the sample
//! [θ̇, q̇, ẋ3] = A_r·[θ, q, x3] + B_r·δ              Eq. 18
//! η̈ = −K·η − C·η̇ + b·k·δ                          Eq. 11, F0 = k·δ at the tail
//! θT = θ − sᵀη,   θ̇T = q − sᵀη̇                    Eq. 16–17 at the IMU
//! ```
//! Between samples the input is constant (zero-order hold), so the state after one period T is
//! exactly `x⁺ = Φx + Γu` with `[Φ Γ; 0 1] = exp([A B; 0 0]·T)` (nalgebra's Padé scaling and
//! squaring). This is exact for any stiffness of the high modes, and is what python-control's
//! `c2d(..., "zoh")` computes. While the actuator is rate limited, δ̇ = ±R is constant instead:
//! the same exponential with the actuator row replaced by δ̇ = r, on sub-steps.

use nalgebra::DMatrix;

use super::elastic::ElasticModel;
use crate::error::{CoreError, CoreResult};
use crate::pitch::RigidPitch;

/// Index of δ in the plant state.
pub const DELTA: usize = 0;
/// Index of θ (rigid pitch).
pub const THETA: usize = 1;
/// Index of q = θ̇ (rigid pitch rate).
pub const RATE: usize = 2;
/// Index of the first modal coordinate η₁.
pub const ETA: usize = 4;

/// Magnitudes below this are flushed to zero after every step. Decaying high modes would
/// otherwise reach the subnormal range after tens of seconds, where arithmetic is ~100× slower;
/// 1e-150 is ~140 orders of magnitude below any physical state, so the flush changes nothing.
pub const FLUSH_BELOW: f64 = 1e-150;

/// `x⁺ = Φx + Γu`. Φ is stored column-major so that the product is a sum of independent
/// column updates (vectorisable, no serial dependency between rows).
#[derive(Debug, Clone, PartialEq)]
pub struct DiscreteStep {
    /// state dimension
    pub n: usize,
    /// Φ, n×n row-major (for inspection)
    pub phi: Vec<f64>,
    /// Φ column-major
    phi_cols: Vec<f64>,
    /// Γ, n
    pub gamma: Vec<f64>,
}

impl DiscreteStep {
    /// `out = Φx + Γu`, entries below [`FLUSH_BELOW`] set to zero.
    #[inline]
    pub fn apply(&self, x: &[f64], u: f64, out: &mut [f64]) {
        let n = self.n;
        for (o, g) in out.iter_mut().zip(&self.gamma) {
            *o = g * u;
        }
        for (col, &xj) in self.phi_cols.chunks_exact(n).zip(x) {
            if xj != 0.0 {
                for (o, a) in out.iter_mut().zip(col) {
                    *o += a * xj;
                }
            }
        }
        for o in out.iter_mut() {
            if o.abs() < FLUSH_BELOW {
                *o = 0.0;
            }
        }
    }

    fn from_exponential(a: &DMatrix<f64>, b: &[f64], t: f64) -> CoreResult<Self> {
        let n = a.nrows();
        let mut m = DMatrix::<f64>::zeros(n + 1, n + 1);
        for i in 0..n {
            for j in 0..n {
                m[(i, j)] = a[(i, j)] * t;
            }
            m[(i, n)] = b[i] * t;
        }
        if m.iter().any(|v| !v.is_finite()) {
            return Err(CoreError::InvalidInput {
                name: "plant",
                reason: "non-finite plant matrix",
            });
        }
        let e = m.exp();
        if e.iter().any(|v| !v.is_finite()) {
            return Err(CoreError::NoConvergence {
                what: "matrix exponential of the plant",
            });
        }
        let mut phi = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                phi.push(e[(i, j)]);
            }
        }
        let gamma = (0..n).map(|i| e[(i, n)]).collect();
        let mut phi_cols = Vec::with_capacity(n * n);
        for j in 0..n {
            for i in 0..n {
                phi_cols.push(e[(i, j)]);
            }
        }
        Ok(Self {
            n,
            phi,
            phi_cols,
            gamma,
        })
    }
}

/// The continuous plant `ẋ = A x + B u`, outputs θT, θ̇T.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuousPlant {
    /// A (n×n)
    pub a: DMatrix<f64>,
    /// B (n), input: actuator command
    pub b: Vec<f64>,
    /// θT = c_theta·x
    pub c_theta: Vec<f64>,
    /// θ̇T = c_rate·x
    pub c_rate: Vec<f64>,
    /// θb = c_slope·x
    pub c_slope: Vec<f64>,
    /// IMU deflection = c_defl·x
    pub c_defl: Vec<f64>,
    /// number of elastic modes (0: rigid only)
    pub n_modes: usize,
}

impl ContinuousPlant {
    /// Assemble; `elastic = None` gives the rigid-only plant (4 states).
    pub fn new(
        rigid: &RigidPitch,
        tau: f64,
        force_per_rad: f64,
        elastic: Option<&ElasticModel>,
    ) -> Self {
        let nm = elastic.map_or(0, |e| e.n_modes());
        let n = ETA + 2 * nm;
        let mut a = DMatrix::<f64>::zeros(n, n);
        let mut b = vec![0.0; n];
        a[(DELTA, DELTA)] = -1.0 / tau;
        b[DELTA] = 1.0 / tau;
        let (ar, br) = rigid.state_space();
        for i in 0..3 {
            for j in 0..3 {
                a[(THETA + i, THETA + j)] = ar[i][j];
            }
            a[(THETA + i, DELTA)] = br[i];
        }
        let mut c_theta = vec![0.0; n];
        let mut c_rate = vec![0.0; n];
        let mut c_slope = vec![0.0; n];
        let mut c_defl = vec![0.0; n];
        c_theta[THETA] = 1.0;
        c_rate[RATE] = 1.0;
        if let Some(e) = elastic {
            let (k, c, f) = (e.stiffness(), e.damping(), e.force_vector());
            let (s, d) = (e.slope_vector(), e.deflection_vector());
            let v = ETA + nm;
            for i in 0..nm {
                a[(ETA + i, v + i)] = 1.0;
                for j in 0..nm {
                    a[(v + i, ETA + j)] = -k[i * nm + j];
                    a[(v + i, v + j)] = -c[i * nm + j];
                }
                a[(v + i, DELTA)] = f[i] * force_per_rad;
                c_theta[ETA + i] = -s[i];
                c_rate[v + i] = -s[i];
                c_slope[ETA + i] = s[i];
                c_defl[ETA + i] = d[i];
            }
        }
        Self {
            a,
            b,
            c_theta,
            c_rate,
            c_slope,
            c_defl,
            n_modes: nm,
        }
    }

    /// State dimension.
    pub fn dim(&self) -> usize {
        self.b.len()
    }

    /// Exact zero-order-hold step of length `t` with the linear actuator.
    pub fn zoh(&self, t: f64) -> CoreResult<DiscreteStep> {
        DiscreteStep::from_exponential(&self.a, &self.b, t)
    }

    /// Exact step of length `t` while the actuator moves at the constant rate r (the input):
    /// the actuator row becomes δ̇ = r.
    pub fn ramp(&self, t: f64) -> CoreResult<DiscreteStep> {
        let mut a = self.a.clone();
        for j in 0..a.ncols() {
            a[(DELTA, j)] = 0.0;
        }
        let mut b = vec![0.0; self.dim()];
        b[DELTA] = 1.0;
        DiscreteStep::from_exponential(&a, &b, t)
    }
}

#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
