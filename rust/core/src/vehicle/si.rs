//! The vehicle in SI units: its modal model for the pitch loop and its critical thrust.
//!
//! With Ω = 1/τ = √(EI_ref/(m_ref·L⁴)) the non-dimensional Ritz model (M = I) becomes
//!
//! ```text
//! K = Ω²·K̄(P0/(EI_ref/L²)),  C = Ω·(diag(2ζᵢω̄ᵢ) + C̄j),  b = φ(x̄F)/(m_ref·L²),
//! slope = φ′(x̄IMU),  deflection = L·φ(x̄IMU)
//! ```
//!
//! for q̈ + C·q̇ + K·q = b·F(t) in physical time, θ = slope·q, y = deflection·q.

use super::layout::Vehicle;
use super::ritz::VehicleRitz;
use crate::closed_loop::ElasticModel;
use crate::error::{CoreError, CoreResult};
use crate::stability::{check_damping, critical_force, CriticalOptions, Kind, RitzMatrices};

/// The critical thrust of a vehicle (the one critical result: SI and non-dimensional).
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalThrust {
    /// the critical thrust, N (∞ for [`Kind::None`])
    pub thrust: f64,
    /// the same in units of EI_ref/L² (the paper's P̄0)
    pub p0_bar: f64,
    /// flutter, divergence or none (the core's outcome codes)
    pub kind: Kind,
    /// the modes involved, 1-based (0, 0 for none)
    pub modes: (usize, usize),
    /// frequency where the pair meets, rad/s (0 for divergence and none)
    pub frequency_rad_s: f64,
    /// the same over ω1(0), the paper's ω̄ (Eq. 23)
    pub frequency_bar: f64,
    /// number of Ritz modes used
    pub n_modes: usize,
    /// whether damping (modal ratios or joint dashpots) entered
    pub damped: bool,
    /// the searched limit, N
    pub thrust_max: f64,
    /// the searched limit in units of EI_ref/L²
    pub p0_bar_max: f64,
}

impl CriticalThrust {
    /// The result of the search `c` on a model whose thrust unit is `force_scale` (N) and whose
    /// ω1(0) is `omega1` (rad/s).
    pub fn scaled(
        c: &crate::stability::Critical,
        force_scale: f64,
        omega1: f64,
        damped: bool,
    ) -> Self {
        let bar = if c.frequency.is_finite() {
            c.frequency
        } else {
            0.0
        };
        Self {
            thrust: c.p0 * force_scale,
            p0_bar: c.p0,
            kind: c.kind,
            modes: c.modes,
            frequency_rad_s: bar * omega1,
            frequency_bar: bar,
            n_modes: c.n_modes,
            damped,
            thrust_max: c.p0_max * force_scale,
            p0_bar_max: c.p0_max,
        }
    }
}

impl Vehicle {
    /// Validates a position in m on the vehicle and returns x̄.
    pub fn position(&self, name: &'static str, x: f64) -> CoreResult<f64> {
        if x.is_finite() && (0.0..=self.length).contains(&x) {
            Ok(x / self.length)
        } else {
            Err(CoreError::InvalidParameter {
                name,
                allowed: "0 <= x <= the vehicle length (m from the nose)",
                value: x,
            })
        }
    }

    /// The modal model in SI units under thrust `p0` (N) with modal damping ratios `zeta`
    /// (one per mode) and the joint dashpots, sensor at `x_imu` and force at `x_force` (m).
    pub fn elastic_model(
        &self,
        ritz: &VehicleRitz,
        p0: f64,
        zeta: &[f64],
        x_imu: f64,
        x_force: f64,
    ) -> CoreResult<ElasticModel> {
        let n = ritz.modes.len();
        check_damping(zeta, n)?;
        if !p0.is_finite() {
            return Err(CoreError::InvalidParameter {
                name: "p0",
                allowed: "finite thrust in N",
                value: p0,
            });
        }
        let xi = self.position("x_imu", x_imu)?;
        let xf = self.position("x_force", x_force)?;
        let omega = 1.0 / self.time_scale();
        let kbar = ritz.stiffness(p0 / self.force_scale());
        let cbar = ritz.damping_matrix(zeta);
        let k: Vec<f64> = (0..n * n)
            .map(|q| kbar[(q / n, q % n)] * omega * omega)
            .collect();
        let c: Vec<f64> = (0..n * n).map(|q| cbar[(q / n, q % n)] * omega).collect();
        let scale_b = 1.0 / (self.m_ref * self.length * self.length);
        let b = (0..n)
            .map(|i| ritz.modes.value(i, xf, 0) * scale_b)
            .collect();
        // the rate gyro measures the section rotation ψ (φ′ on a Bernoulli–Euler piece)
        let slope = (0..n).map(|i| ritz.modes.rotation(i, xi)).collect();
        let deflection = (0..n)
            .map(|i| ritz.modes.value(i, xi, 0) * self.length)
            .collect();
        ElasticModel::new(n, k, c, b, slope, deflection)
    }

    /// The result of the search `c` (e.g. one of [`crate::stability::convergence`]) on a Ritz
    /// model of this vehicle whose ω1(0) is `omega1_bar` (non-dimensional), in SI.
    pub fn critical_thrust_of(
        &self,
        c: &crate::stability::Critical,
        omega1_bar: f64,
    ) -> CriticalThrust {
        CriticalThrust::scaled(
            c,
            self.force_scale(),
            omega1_bar / self.time_scale(),
            c.damped,
        )
    }

    /// The critical thrust of the lowest `n_monitor` modes of `ritz`. Damped (first-order
    /// eigenproblem) when `zeta` is given or a joint has a dashpot (then ζ = 0 if not given).
    /// `p0_max` is the searched limit in units of EI_ref/L², `rel_tol` the relative tolerance.
    pub fn critical_thrust(
        &self,
        ritz: &VehicleRitz,
        n_monitor: usize,
        zeta: Option<Vec<f64>>,
        p0_max: f64,
        rel_tol: f64,
    ) -> CoreResult<CriticalThrust> {
        let n = ritz.modes.len();
        let damped = zeta.is_some() || self.has_dashpots();
        let damping = if damped {
            Some(zeta.unwrap_or_else(|| vec![0.0; n]))
        } else {
            None
        };
        let opts = CriticalOptions {
            n_monitor,
            damping,
            p0_max,
            rel_tol,
        };
        let c = critical_force(ritz, &opts)?;
        Ok(CriticalThrust::scaled(
            &c,
            self.force_scale(),
            ritz.omega1() / self.time_scale(),
            damped,
        ))
    }
}

/// Largest natural frequency of modal data from elsewhere, rad/s (ω² and the thrust reference
/// stay far from overflow; 1e9 rad/s is beyond any structural mode).
pub const MAX_MODAL_FREQUENCY: f64 = 1e9;

/// Modal matrices from elsewhere (a finite-element code, test data) in SI units, scaled for the
/// stability analysis: K̄0 = K0/ω1², Ḡ, F̄ = (G, F)·P_ref/ω1², C̄ = C/ω1 with the thrust reference
/// P_ref = ω1² / max|F − G| (so that P̄0 = P0/P_ref is O(1) near the critical thrust).
#[derive(Debug, Clone)]
pub struct ModalMatrices {
    m: faer::Mat<f64>,
    k0: faer::Mat<f64>,
    g: faer::Mat<f64>,
    f: faer::Mat<f64>,
    c: faer::Mat<f64>,
    omega: Vec<f64>,
    /// thrust reference P_ref, N
    pub p_ref: f64,
    /// ω1, rad/s
    pub omega1: f64,
}

impl ModalMatrices {
    /// From natural frequencies `omega` (rad/s, ascending, > 0), a damping matrix `c` (n×n
    /// row-major, 1/s; modal ratios included by the caller), the geometric stiffness `g` and the
    /// follower matrix `f` per newton of thrust (n×n row-major, 1/(kg·m)), for unit modal masses.
    pub fn new(omega: &[f64], c: &[f64], g: &[f64], f: &[f64]) -> CoreResult<Self> {
        let n = omega.len();
        if n == 0 || n > super::MAX_MODES {
            return Err(CoreError::InvalidParameter {
                name: "n_modes",
                allowed: "1 <= n_modes <= 100",
                value: n as f64,
            });
        }
        if omega
            .iter()
            .any(|w| !(w.is_finite() && *w > 0.0 && *w <= MAX_MODAL_FREQUENCY))
            || omega.windows(2).any(|w| w[1] < w[0])
        {
            return Err(CoreError::InvalidInput {
                name: "frequencies",
                reason: "natural frequencies must be > 0, at most 1e9 and ascending (rad/s)",
            });
        }
        for (name, a) in [
            ("damping_matrix", c),
            ("geometric_stiffness", g),
            ("follower", f),
        ] {
            if a.len() != n * n || a.iter().any(|v| !v.is_finite()) {
                return Err(CoreError::InvalidInput {
                    name,
                    reason: "must be a finite n x n matrix (n = number of modes)",
                });
            }
        }
        let w1 = omega[0];
        let scale = (0..n * n).map(|q| (f[q] - g[q]).abs()).fold(0.0, f64::max);
        if scale.is_nan() || scale <= 0.0 {
            return Err(CoreError::InvalidInput {
                name: "geometric_stiffness",
                reason: "the thrust terms F - G are all zero",
            });
        }
        let p_ref = w1 * w1 / scale;
        let s = p_ref / (w1 * w1);
        let at = |a: &[f64], i: usize, j: usize| a[i * n + j];
        Ok(Self {
            m: faer::Mat::<f64>::identity(n, n),
            k0: faer::Mat::<f64>::from_fn(
                n,
                n,
                |i, j| {
                    if i == j {
                        (omega[i] / w1).powi(2)
                    } else {
                        0.0
                    }
                },
            ),
            g: faer::Mat::<f64>::from_fn(n, n, |i, j| at(g, i, j) * s),
            f: faer::Mat::<f64>::from_fn(n, n, |i, j| at(f, i, j) * s),
            c: faer::Mat::<f64>::from_fn(n, n, |i, j| at(c, i, j) / w1),
            omega: omega.iter().map(|w| w / w1).collect(),
            p_ref,
            omega1: w1,
        })
    }

    /// The critical thrust of the lowest `n_monitor` modes, damped with the damping matrix when
    /// `damped`; `p0_max` in N.
    pub fn critical_thrust(
        &self,
        n_monitor: usize,
        damped: bool,
        p0_max: f64,
        rel_tol: f64,
    ) -> CoreResult<CriticalThrust> {
        let n = self.omega.len();
        let opts = CriticalOptions {
            n_monitor,
            damping: if damped { Some(vec![0.0; n]) } else { None },
            p0_max: p0_max / self.p_ref,
            rel_tol,
        };
        let c = critical_force(self, &opts)?;
        Ok(CriticalThrust::scaled(&c, self.p_ref, self.omega1, damped))
    }
}

impl RitzMatrices for ModalMatrices {
    fn n(&self) -> usize {
        self.omega.len()
    }
    super::ritz::matrix_accessors!();
    /// The given damping matrix (the modal ratios of the argument are not used: they are in it).
    fn damping_matrix(&self, _zeta: &[f64]) -> faer::Mat<f64> {
        self.c.clone()
    }
    fn omega1(&self) -> f64 {
        1.0
    }
    fn natural_frequencies(&self) -> Vec<f64> {
        self.omega.clone()
    }
    fn has_discrete_damping(&self) -> bool {
        super::ritz::any_nonzero(&self.c)
    }
}
