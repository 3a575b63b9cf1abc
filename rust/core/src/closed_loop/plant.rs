//! The continuous plant between two samples — actuator followed by an airframe — and its exact
//! discretisation (docs/theory.md Eq. 6.20–6.22).
//!
//! The loop takes ANY continuous single-input airframe ([`Airframe`]): `ẋa = A·xa + B·δ` from
//! the effector angle δ, with the blended attitude and rate the sensors deliver as output rows.
//! [`Airframe::paper`] assembles the paper's (rigid pitch of Eq. 18 plus the elastic modes driven
//! by the tail force `F0 = k·δ`); a richer plant (gimballed engine, slosh, aerodynamics, several
//! sensors) is another `Airframe` and plugs in without touching the simulation, the linear
//! analysis or the margins. The actuator ([`Actuator`]) is put in front:
//! ```text
//! first order:   δ̇ = (u − δ)/τ                     x = [δ, xa]
//! second order:  δ̈ = ω²(u − δ) − 2ζω·δ̇            x = [δ, δ̇, xa]
//! ẋa = A·xa + B·δ,   θT = c_attitude·xa,   θ̇T = c_rate·xa
//! ```
//! The paper's airframe, state `xa = [θ, q, x3, η₁…η_N, η̇₁…η̇_N]` (see [`RigidPitch`]):
//! ```text
//! [θ̇, q̇, ẋ3] = A_r·[θ, q, x3] + B_r·δ              Eq. 18
//! η̈ = −K·η − C·η̇ + b·k·δ                          Eq. 11, F0 = k·δ at the tail
//! θT = θ − sᵀη,   θ̇T = q − sᵀη̇                    Eq. 16–17 at the IMU
//! ```
//! Between samples the input is constant (zero-order hold), so the state after one period T is
//! exactly `x⁺ = Φx + Γu` with `[Φ Γ; 0 1] = exp([A B; 0 0]·T)` (nalgebra's Padé scaling and
//! squaring). This is exact for any stiffness of the high modes, and is what python-control's
//! `c2d(..., "zoh")` computes. While the actuator is rate limited, δ̇ = ±R is constant instead:
//! the same exponential with the actuator rows replaced by δ̇ = r (and δ̈ = 0), on sub-steps.

use nalgebra::DMatrix;

use super::elastic::ElasticModel;
use crate::error::{CoreError, CoreResult};
use crate::pitch::{Actuator, ActuatorDynamics, RigidPitch};

/// Index of δ in the plant state.
pub const DELTA: usize = 0;

/// Magnitudes below this are flushed to zero after every step. Decaying high modes would
/// otherwise reach the subnormal range after tens of seconds, where arithmetic is ~100× slower;
/// 1e-150 is ~140 orders of magnitude below any physical state, so the flush changes nothing.
pub const FLUSH_BELOW: f64 = 1e-150;

/// Most airframe states the loop takes (the closed-loop eigenproblem stays small).
pub const MAX_AIRFRAME_STATES: usize = 400;

/// Largest magnitude of an entry of the one-sample transition `[Φ Γ]`: beyond it the closed
/// loop's eigen-solve (whose balancing and Householder norms square entries' sums) loses the
/// spectrum to overflow — at 1.6e308 it returns every eigenvalue as 0 — so such a thrust is
/// refused rather than reported with a growth rate of −∞.
pub const TRANSITION_LIMIT: f64 = 1e300;

/// How an airframe's state is laid out, for the structured frequency response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Layout {
    /// `[θ, q, x3, η…, η̇…]`: the rigid block drives nothing but is driven by δ, the elastic block
    /// likewise (the paper's airframe; [`super::open_loop_transfer`] uses it).
    RigidElastic {
        /// number of elastic modes
        n_modes: usize,
    },
    /// Any other airframe (the frequency response is evaluated on the state space).
    General,
}

/// A continuous single-input airframe: `ẋa = A·xa + B·δ`, sensed attitude and rate as rows over
/// `xa` (docs/theory.md Eq. 6.21). SI units, angles in rad.
#[derive(Debug, Clone, PartialEq)]
pub struct Airframe {
    /// A (n×n)
    pub a: DMatrix<f64>,
    /// B (n): the effect of the effector angle δ [rad]
    pub b: Vec<f64>,
    /// blended sensed attitude θT = c_attitude·xa [rad]
    pub c_attitude: Vec<f64>,
    /// blended sensed rate θ̇T = c_rate·xa [rad/s]
    pub c_rate: Vec<f64>,
    /// monitor: the rigid attitude θ = c_theta·xa [rad] (recorded, not fed back)
    pub c_theta: Vec<f64>,
    /// monitor: the bending slope at the attitude sensor θb = c_slope·xa [rad]; a run stops when
    /// |θb| leaves the divergence bound
    pub c_slope: Vec<f64>,
    /// monitor: the bending deflection at the attitude sensor = c_deflection·xa [m]
    pub c_deflection: Vec<f64>,
    /// the structural modes `(frequency [Hz], damping ratio)` the margins assess, one per mode
    /// (empty for the paper's airframe: [`Airframe::modes`] computes them from its elastic model)
    pub modes: Vec<(f64, f64)>,
    /// the paper's elastic model (its modes are computed when the margins ask for them)
    pub elastic: Option<ElasticModel>,
    /// state layout
    pub layout: Layout,
    /// E (n, or empty for none): the effect of the effector's angular acceleration δ̈, as the
    /// inertial reaction of a gimballed engine (`ẋa = A·xa + B·δ + E·δ̈`, docs/theory.md
    /// Eq. 9.21); it needs a second-order actuator, whose δ̈ is a function of its state
    pub b_accel: Vec<f64>,
}

fn bad(name: &'static str, reason: &'static str) -> CoreError {
    CoreError::InvalidInput { name, reason }
}

impl Airframe {
    /// A general airframe from its matrices (row-major `a`, n×n); the monitors and modes may be
    /// empty (then zero rows, no modes assessed).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        n: usize,
        a: &[f64],
        b: Vec<f64>,
        c_attitude: Vec<f64>,
        c_rate: Vec<f64>,
        c_theta: Vec<f64>,
        c_slope: Vec<f64>,
        c_deflection: Vec<f64>,
        modes: Vec<(f64, f64)>,
    ) -> CoreResult<Self> {
        if n == 0 || n > MAX_AIRFRAME_STATES {
            return Err(CoreError::InvalidParameter {
                name: "airframe states",
                allowed: "1 <= states <= 400",
                value: n as f64,
            });
        }
        if a.len() != n * n {
            return Err(bad("a", "the airframe's A must be n x n"));
        }
        if b.len() != n || c_attitude.len() != n || c_rate.len() != n {
            return Err(bad(
                "b/c_attitude/c_rate",
                "B and the attitude and rate rows need one value per airframe state",
            ));
        }
        let fill = |v: Vec<f64>, name: &'static str| -> CoreResult<Vec<f64>> {
            match v.len() {
                0 => Ok(vec![0.0; n]),
                l if l == n => Ok(v),
                _ => Err(bad(
                    name,
                    "a monitor row needs one value per airframe state",
                )),
            }
        };
        let c_theta = fill(c_theta, "c_theta")?;
        let c_slope = fill(c_slope, "c_slope")?;
        let c_deflection = fill(c_deflection, "c_deflection")?;
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(a)
            && finite(&b)
            && finite(&c_attitude)
            && finite(&c_rate)
            && finite(&c_theta)
            && finite(&c_slope)
            && finite(&c_deflection))
        {
            return Err(bad("airframe", "every matrix and row entry must be finite"));
        }
        if modes
            .iter()
            .any(|(f, z)| !(f.is_finite() && *f >= 0.0) || z.is_infinite())
        {
            return Err(bad("modes", "mode frequencies must be finite and >= 0 Hz"));
        }
        Ok(Self {
            a: DMatrix::from_row_slice(n, n, a),
            b,
            c_attitude,
            c_rate,
            c_theta,
            c_slope,
            c_deflection,
            modes,
            elastic: None,
            layout: Layout::General,
            b_accel: Vec::new(),
        })
    }

    /// The airframe with the acceleration input `E` (one value per airframe state): `ẋa = A·xa
    /// + B·δ + E·δ̈` (docs/theory.md Eq. 9.21).
    pub fn with_acceleration_input(mut self, e: Vec<f64>) -> CoreResult<Self> {
        if e.len() != self.dim() {
            return Err(bad(
                "b_accel",
                "the acceleration input needs one value per airframe state",
            ));
        }
        if e.iter().any(|v| !v.is_finite()) {
            return Err(bad("b_accel", "every entry must be finite"));
        }
        self.b_accel = if e.iter().all(|v| *v == 0.0) {
            Vec::new()
        } else {
            e
        };
        Ok(self)
    }

    /// The structural modes `(frequency [Hz], damping ratio)` the margins assess: the given ones,
    /// or those of the paper's elastic model ([`super::elastic_modes`]).
    pub fn modes(&self) -> CoreResult<Vec<(f64, f64)>> {
        match &self.elastic {
            Some(e) if self.modes.is_empty() => super::margins::elastic_modes(e),
            _ => Ok(self.modes.clone()),
        }
    }

    /// The paper's airframe: rigid pitch (Eq. 18) and, if given, the elastic modes driven by the
    /// tail force `k·δ`, sensed at the IMU (Eq. 16–17). `elastic = None`: the rigid airframe.
    pub fn paper(
        rigid: &RigidPitch,
        force_per_rad: f64,
        elastic: Option<&ElasticModel>,
    ) -> CoreResult<Self> {
        let nm = elastic.map_or(0, |e| e.n_modes());
        let n = 3 + 2 * nm;
        let mut a = DMatrix::<f64>::zeros(n, n);
        let mut b = vec![0.0; n];
        let (ar, br) = rigid.state_space();
        for i in 0..3 {
            for j in 0..3 {
                a[(i, j)] = ar[i][j];
            }
            b[i] = br[i];
        }
        let mut c_attitude = vec![0.0; n];
        let mut c_rate = vec![0.0; n];
        let mut c_theta = vec![0.0; n];
        let mut c_slope = vec![0.0; n];
        let mut c_deflection = vec![0.0; n];
        c_attitude[0] = 1.0;
        c_rate[1] = 1.0;
        c_theta[0] = 1.0;
        if let Some(e) = elastic {
            let (k, c, f) = (e.stiffness(), e.damping(), e.force_vector());
            let (s, d) = (e.slope_vector(), e.deflection_vector());
            let (eta, v) = (3, 3 + nm);
            for i in 0..nm {
                a[(eta + i, v + i)] = 1.0;
                for j in 0..nm {
                    a[(v + i, eta + j)] = -k[i * nm + j];
                    a[(v + i, v + j)] = -c[i * nm + j];
                }
                b[v + i] = f[i] * force_per_rad;
                c_attitude[eta + i] = -s[i];
                c_rate[v + i] = -s[i];
                c_slope[eta + i] = s[i];
                c_deflection[eta + i] = d[i];
            }
        }
        Ok(Self {
            a,
            b,
            c_attitude,
            c_rate,
            c_theta,
            c_slope,
            c_deflection,
            modes: Vec::new(),
            elastic: elastic.cloned(),
            layout: Layout::RigidElastic { n_modes: nm },
            b_accel: Vec::new(),
        })
    }

    /// State dimension.
    pub fn dim(&self) -> usize {
        self.b.len()
    }
}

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
        // Γu, then Φ's columns in order (a zero xⱼ adds exact zeros, Φ being finite: the same
        // numbers as skipping it, up to the sign of a zero), then the flush
        crate::matvec::affine(
            &self.phi_cols[..n * n],
            &x[..n],
            |i| self.gamma[i] * u,
            |v| if v.abs() < FLUSH_BELOW { 0.0 } else { v },
            &mut out[..n],
        );
    }

    /// The sampled plant `Φ = e^{A·t}`, `Γ = ∫₀ᵗ e^{A·s} ds·b` from one exponential of the
    /// augmented matrix; every entry of it at most [`TRANSITION_LIMIT`] in magnitude, else the
    /// exponential is reported as not converged (the thrust grows the elastic model beyond what
    /// the loop's eigen-solve and simulation can carry in one sample).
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
        if e.iter()
            .any(|v| !v.is_finite() || v.abs() > TRANSITION_LIMIT)
        {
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

/// The continuous plant `ẋ = A x + B u` (actuator followed by the airframe), outputs θT, θ̇T
/// and the monitors as rows over the whole state.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuousPlant {
    /// A (n×n)
    pub a: DMatrix<f64>,
    /// B (n), input: actuator command
    pub b: Vec<f64>,
    /// θT = c_theta·x (the blended sensed attitude)
    pub c_theta: Vec<f64>,
    /// θ̇T = c_rate·x (the blended sensed rate)
    pub c_rate: Vec<f64>,
    /// rigid attitude θ = c_rigid·x (monitor)
    pub c_rigid: Vec<f64>,
    /// θb = c_slope·x
    pub c_slope: Vec<f64>,
    /// sensor deflection = c_defl·x
    pub c_defl: Vec<f64>,
    /// actuator states at the start of x (1 or 2); the airframe starts at this index
    pub actuator_states: usize,
    /// the airframe's layout
    pub layout: Layout,
    /// the acceleration input's part of `a` and `b` (Eq. 9.22): `(E over the whole state, ω²,
    /// 2ζω)`, removed again for the rate-limited ramp (δ̈ = 0 there)
    accel: Option<(Vec<f64>, f64, f64)>,
}

impl ContinuousPlant {
    /// The actuator in front of the airframe (docs/theory.md Eq. 6.20–6.21); an airframe with an
    /// acceleration input takes the second-order actuator's δ̈ = ω²(u − δ) − 2ζω·δ̇ (Eq. 9.22)
    /// and refuses the first order (its δ̈ would need the command's derivative).
    pub fn new(actuator: &Actuator, airframe: &Airframe) -> CoreResult<Self> {
        let na = actuator.states();
        let nf = airframe.dim();
        let n = na + nf;
        let mut a = DMatrix::<f64>::zeros(n, n);
        let mut b = vec![0.0; n];
        let mut accel = None;
        match actuator.dynamics {
            ActuatorDynamics::FirstOrder { tau } => {
                a[(DELTA, DELTA)] = -1.0 / tau;
                b[DELTA] = 1.0 / tau;
            }
            ActuatorDynamics::SecondOrder {
                frequency_hz,
                damping,
            } => {
                let w = 2.0 * core::f64::consts::PI * frequency_hz;
                a[(0, 1)] = 1.0;
                a[(1, 0)] = -w * w;
                a[(1, 1)] = -2.0 * damping * w;
                b[1] = w * w;
                if !airframe.b_accel.is_empty() {
                    let mut e = vec![0.0; na];
                    e.extend_from_slice(&airframe.b_accel);
                    accel = Some((e, w * w, 2.0 * damping * w));
                }
            }
        }
        if !airframe.b_accel.is_empty() && accel.is_none() {
            return Err(bad(
                "actuator",
                "the airframe takes the effector's angular acceleration (an engine with mass or \
                 inertia, tail-wags-dog): it needs a second-order actuator",
            ));
        }
        for i in 0..nf {
            for j in 0..nf {
                a[(na + i, na + j)] = airframe.a[(i, j)];
            }
            a[(na + i, DELTA)] = airframe.b[i];
        }
        if let Some((e, w2, zw)) = &accel {
            for i in na..n {
                a[(i, DELTA)] -= w2 * e[i];
                a[(i, DELTA + 1)] -= zw * e[i];
                b[i] += w2 * e[i];
            }
        }
        let pad = |r: &[f64]| {
            let mut v = vec![0.0; na];
            v.extend_from_slice(r);
            v
        };
        Ok(Self {
            a,
            b,
            c_theta: pad(&airframe.c_attitude),
            c_rate: pad(&airframe.c_rate),
            c_rigid: pad(&airframe.c_theta),
            c_slope: pad(&airframe.c_slope),
            c_defl: pad(&airframe.c_deflection),
            actuator_states: na,
            layout: airframe.layout,
            accel,
        })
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
    /// δ̇ = r (and, second order, δ̈ = 0 with the rate state held at r by the caller).
    pub fn ramp(&self, t: f64) -> CoreResult<DiscreteStep> {
        let mut a = self.a.clone();
        for i in 0..self.actuator_states {
            for j in 0..a.ncols() {
                a[(i, j)] = 0.0;
            }
        }
        if let Some((e, w2, zw)) = &self.accel {
            // at the rate limit δ̈ = 0: the reaction of Eq. 9.22 is off
            for (i, ei) in e.iter().enumerate() {
                a[(i, DELTA)] += w2 * ei;
                a[(i, DELTA + 1)] += zw * ei;
            }
        }
        let mut b = vec![0.0; self.dim()];
        b[DELTA] = 1.0;
        DiscreteStep::from_exponential(&a, &b, t)
    }
}

#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    crate::matvec::dot(a, b)
}
