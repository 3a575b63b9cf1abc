//! The adaptive notch: FRLS estimate of the centre α with a forgetting factor (Eq. 20–22).

use core::f64::consts::PI;

use super::fixed::{alpha_from_frequency, beta_from_bandwidth, NotchCoefficients, NotchState};
use super::fixed::{INPUT_LIMIT, STATE_LIMIT};
use crate::error::{check_open, CoreError, CoreResult};

/// Configuration of an [`AdaptiveNotch`]. Build with [`AdaptiveNotchConfig::new`] and override
/// fields with struct-update syntax: `AdaptiveNotchConfig { forgetting: 0.999, ..AdaptiveNotchConfig::new(fs, f0, bw) }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveNotchConfig {
    /// Sample rate in Hz (> 0).
    pub fs: f64,
    /// Initial notch frequency in Hz (f_min ≤ f0 ≤ f_max, 0 < f0 < fs/2).
    pub f0: f64,
    /// −3 dB width of the notch in Hz (0 < bandwidth < fs/2); fixed, not estimated.
    pub bandwidth: f64,
    /// RLS forgetting factor λ, 0 < λ ≤ 1 (memory ≈ 1/(1−λ) samples). Default 0.995.
    pub forgetting: f64,
    /// Initial covariance P(0) of the α estimate (> 0). Default 1.
    pub p0: f64,
    /// Upper bound of the covariance (≥ p0). Stops covariance wind-up when the input is starved
    /// and makes the adaptation fade for small inputs: once P sits at `p_max`, each step moves α
    /// by about p_max·ψ·e, i.e. proportionally to the input level squared. With the default 1 the
    /// fade-out begins when ψ_rms² < (1 − λ), i.e. for an input tone of amplitude below ~1e-3
    /// (narrow notch): scale `p0` and `p_max` by 1/A² for signals of typical amplitude A.
    pub p_max: f64,
    /// Lower end of the tracking band in Hz (0 ≤ f_min ≤ f0). Default 0. α is clamped to the band.
    pub f_min: f64,
    /// Upper end of the tracking band in Hz (f0 ≤ f_max ≤ fs/2). Default fs/2.
    pub f_max: f64,
    /// Dead zone: while the exponentially weighted mean |x| (memory 1/(1−λ)) is below this level
    /// the estimator holds α and P (the notch keeps filtering with the held α). Default 0 (off).
    pub hold_level: f64,
}

impl AdaptiveNotchConfig {
    /// The defaults: λ = 0.995, p0 = p_max = 1, band [0, fs/2], no dead zone.
    pub fn new(fs: f64, f0: f64, bandwidth: f64) -> Self {
        Self {
            fs,
            f0,
            bandwidth,
            forgetting: 0.995,
            p0: 1.0,
            p_max: 1.0,
            f_min: 0.0,
            f_max: 0.5 * fs,
            hold_level: 0.0,
        }
    }

    fn validate(&self) -> CoreResult<()> {
        check_open("fs", self.fs, 0.0, f64::INFINITY, "0 < fs < inf")?;
        let nyquist = 0.5 * self.fs;
        check_open("f0", self.f0, 0.0, nyquist, "0 < f0 < fs/2")?;
        check_open(
            "bandwidth",
            self.bandwidth,
            0.0,
            nyquist,
            "0 < bandwidth < fs/2",
        )?;
        let lam = self.forgetting;
        if !(lam > 0.0 && lam <= 1.0) {
            return Err(CoreError::InvalidParameter {
                name: "forgetting",
                allowed: "0 < forgetting <= 1",
                value: lam,
            });
        }
        check_open("p0", self.p0, 0.0, f64::INFINITY, "0 < p0 < inf")?;
        if !(self.p_max >= self.p0 && self.p_max.is_finite()) {
            return Err(CoreError::InvalidParameter {
                name: "p_max",
                allowed: "p0 <= p_max < inf",
                value: self.p_max,
            });
        }
        if !(self.f_min >= 0.0 && self.f_min <= self.f0) {
            return Err(CoreError::InvalidParameter {
                name: "f_min",
                allowed: "0 <= f_min <= f0",
                value: self.f_min,
            });
        }
        if !(self.f_max >= self.f0 && self.f_max <= nyquist) {
            return Err(CoreError::InvalidParameter {
                name: "f_max",
                allowed: "f0 <= f_max <= fs/2",
                value: self.f_max,
            });
        }
        if !(self.hold_level >= 0.0 && self.hold_level.is_finite()) {
            return Err(CoreError::InvalidParameter {
                name: "hold_level",
                allowed: "0 <= hold_level < inf",
                value: self.hold_level,
            });
        }
        Ok(())
    }
}

/// Lattice notch whose centre α is tracked by filtered RLS (paper Eq. 20–22, DESIGN.md §3).
///
/// Per sample n, with the unscaled notch output w = A(z)/B(z)·x written linear in α,
/// ```text
/// d(n) = x(n) + x(n−2) − β·w(n−2)            φ(n) = 2x(n−1) − (1+β)·w(n−1)
/// e(n) = d(n) + α(n−1)·φ(n)                  a-priori notch output (the error to minimise)
/// ψ(n) = φ(n) − α(n−1)(1+β)·ψ(n−1) − β·ψ(n−2)  regressor filtered by 1/B(z) (Eq. 20) = ∂e/∂α
/// m(n) = λ·m(n−1) + (1−λ)·|x(n)|              input level (dead zone)
/// if m(n) ≥ hold_level:                        scalar RLS, forgetting λ (Eq. 22)
///     D = λ + P·ψ²,   k = P·ψ/D,   P ← min(P/D, p_max)
///     α(n) = clamp(α(n−1) − k·e(n), α(f_min), α(f_max))
/// w(n) = d(n) + α(n)·φ(n)                       a-posteriori output, stored in the delay line
/// y(n) = (1+β)/2 · w(n)                         returned
/// ```
/// The sign: e = d + α·φ grows with α along ψ, so the Gauss–Newton step is α − k·e (descent on
/// e²). The filtered regressor ψ is the exact derivative of the notch output with respect to α
/// (the recursive-prediction-error gradient); the unfiltered φ would be the pseudo-linear one.
/// The minimum of E[e²] is unbiased in white noise: the noise gain of the lattice notch,
/// (1+β)/2, does not depend on α.
///
/// Robustness: α is clamped to the tracking band (hence |α| ≤ ALPHA_MAX, poles inside the unit
/// circle); P ≤ p_max prevents covariance wind-up while the notch starves its own input, and the
/// optional dead zone (`hold_level`) freezes α and P outright while the input is small — in a
/// closed loop the notch removes the very signal it estimates from, so the estimate holds until
/// the signal returns. P is also kept ≥ the smallest normal f64 so that it can always grow back.
/// Non-finite samples follow the module policy (rejected, state untouched).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveNotch {
    cfg: AdaptiveNotchConfig,
    coeffs: NotchCoefficients,
    state: NotchState,
    alpha_lo: f64,
    alpha_hi: f64,
    /// covariance P of α
    p: f64,
    /// ψ(n−1), ψ(n−2)
    psi1: f64,
    psi2: f64,
    /// input level m(n)
    level: f64,
    rejected: u64,
    restarts: u64,
}

impl AdaptiveNotch {
    /// Validate the configuration and start at f0 with covariance p0 and an empty delay line.
    pub fn new(cfg: AdaptiveNotchConfig) -> CoreResult<Self> {
        cfg.validate()?;
        let beta = beta_from_bandwidth(cfg.bandwidth, cfg.fs);
        // validates β (rounding) exactly as the fixed notch does
        NotchCoefficients::new(cfg.f0, cfg.bandwidth, cfg.fs)?;
        let alpha_lo = alpha_from_frequency(cfg.f_min, cfg.fs);
        let alpha_hi = alpha_from_frequency(cfg.f_max, cfg.fs);
        let alpha = alpha_from_frequency(cfg.f0, cfg.fs).clamp(alpha_lo, alpha_hi);
        Ok(Self {
            cfg,
            coeffs: NotchCoefficients::from_parts(alpha, beta),
            state: NotchState::default(),
            alpha_lo,
            alpha_hi,
            p: cfg.p0,
            psi1: 0.0,
            psi2: 0.0,
            level: 0.0,
            rejected: 0,
            restarts: 0,
        })
    }

    /// One FRLS step on `x`; returns x notched with the updated α (see the type's recurrence).
    #[inline]
    pub fn update(&mut self, x: f64) -> f64 {
        if !(libm::fabs(x) <= INPUT_LIMIT) {
            // module policy: NaN, ±∞ and |x| > INPUT_LIMIT are rejected, state untouched
            self.rejected += 1;
            return x;
        }
        let c = self.coeffs;
        let lam = self.cfg.forgetting;
        let (x1, x2, w1, w2) = self.state.delays();
        let (d, phi) = c.split(x, x1, x2, w1, w2);
        let alpha = c.alpha();
        let e = d + alpha * phi;
        let psi = phi - alpha * c.one_plus_beta() * self.psi1 - c.beta() * self.psi2;
        if !(libm::fabs(e) <= STATE_LIMIT && libm::fabs(psi) <= STATE_LIMIT) {
            return self.restart(x);
        }
        let level = lam * self.level + (1.0 - lam) * libm::fabs(x);
        let (mut alpha_new, mut p_new) = (alpha, self.p);
        if level >= self.cfg.hold_level {
            let pp = self.p * psi;
            let inv = 1.0 / (lam + pp * psi);
            let a = alpha - pp * inv * e;
            // `a` is not finite only if P·ψ² overflowed (ψ near STATE_LIMIT): skip that step
            if a.is_finite() {
                alpha_new = a.clamp(self.alpha_lo, self.alpha_hi);
                p_new = (self.p * inv).clamp(f64::MIN_POSITIVE, self.cfg.p_max);
            }
        }
        let w = d + alpha_new * phi;
        self.state.push(x, w);
        self.psi2 = self.psi1;
        self.psi1 = psi;
        self.level = level;
        self.p = p_new;
        self.coeffs = c.with_alpha(alpha_new);
        c.gain() * w
    }

    /// Last line of defence (see [`STATE_LIMIT`]): clear the delay lines, keep α, restart P at p0.
    #[cold]
    #[inline(never)]
    fn restart(&mut self, x: f64) -> f64 {
        self.restarts += 1;
        self.state.reset();
        self.psi1 = 0.0;
        self.psi2 = 0.0;
        self.p = self.cfg.p0;
        self.level = (1.0 - self.cfg.forgetting) * libm::fabs(x);
        self.state.push(x, x);
        self.coeffs.gain() * x
    }

    /// Run [`update`](Self::update) over a block. Lengths must match.
    pub fn process_block(&mut self, input: &[f64], output: &mut [f64]) -> CoreResult<()> {
        if input.len() != output.len() {
            return Err(CoreError::InvalidInput {
                name: "output",
                reason: "output must have the same length as input",
            });
        }
        for (y, &x) in output.iter_mut().zip(input) {
            *y = self.update(x);
        }
        Ok(())
    }

    /// As [`process_block`](Self::process_block), also writing α after each sample into `alpha`
    /// (convert with f = arccos(−α)·fs/2π). All three lengths must match.
    pub fn process_block_recording(
        &mut self,
        input: &[f64],
        output: &mut [f64],
        alpha: &mut [f64],
    ) -> CoreResult<()> {
        if input.len() != output.len() || input.len() != alpha.len() {
            return Err(CoreError::InvalidInput {
                name: "output",
                reason: "output and alpha must have the same length as input",
            });
        }
        for ((y, a), &x) in output.iter_mut().zip(alpha.iter_mut()).zip(input) {
            *y = self.update(x);
            *a = self.coeffs.alpha();
        }
        Ok(())
    }

    /// The current notch (to filter other channels with their own [`NotchState`]).
    #[inline]
    pub fn coefficients(&self) -> NotchCoefficients {
        self.coeffs
    }

    /// Current frequency estimate in Hz, f̂ = arccos(−α)/(2πT).
    #[inline]
    pub fn frequency(&self) -> f64 {
        libm::acos(-self.coeffs.alpha()) * self.cfg.fs / (2.0 * PI)
    }

    /// Current covariance P of the α estimate.
    #[inline]
    pub fn covariance(&self) -> f64 {
        self.p
    }

    /// Current input level m(n) (exponentially weighted mean |x|) compared with `hold_level`.
    #[inline]
    pub fn level(&self) -> f64 {
        self.level
    }

    /// Whether the dead zone currently holds the estimate (level below `hold_level`).
    #[inline]
    pub fn holding(&self) -> bool {
        self.level < self.cfg.hold_level
    }

    /// Number of samples rejected since construction or the last reset (NaN, ±∞, |x| > 1e100).
    #[inline]
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// Number of delay-line restarts since construction or the last reset (see [`STATE_LIMIT`]).
    #[inline]
    pub fn restarts(&self) -> u64 {
        self.restarts
    }

    /// The configuration this notch was built with.
    #[inline]
    pub fn config(&self) -> &AdaptiveNotchConfig {
        &self.cfg
    }

    /// Back to the state right after construction (α at f0, P = p0, empty delay lines).
    pub fn reset(&mut self) {
        let alpha =
            alpha_from_frequency(self.cfg.f0, self.cfg.fs).clamp(self.alpha_lo, self.alpha_hi);
        self.coeffs = self.coeffs.with_alpha(alpha);
        self.state.reset();
        self.p = self.cfg.p0;
        self.psi1 = 0.0;
        self.psi2 = 0.0;
        self.level = 0.0;
        self.rejected = 0;
        self.restarts = 0;
    }

    /// Move the notch to `f0` Hz (f_min ≤ f0 ≤ f_max) and restart the estimator there (P = p0);
    /// the delay lines and the input level are kept, so the output has no restart transient.
    pub fn retune(&mut self, f0: f64) -> CoreResult<()> {
        check_open("f0", f0, 0.0, 0.5 * self.cfg.fs, "0 < f0 < fs/2")?;
        if !(f0 >= self.cfg.f_min && f0 <= self.cfg.f_max) {
            return Err(CoreError::InvalidParameter {
                name: "f0",
                allowed: "f_min <= f0 <= f_max",
                value: f0,
            });
        }
        let alpha = alpha_from_frequency(f0, self.cfg.fs).clamp(self.alpha_lo, self.alpha_hi);
        self.coeffs = self.coeffs.with_alpha(alpha);
        self.p = self.cfg.p0;
        Ok(())
    }
}
