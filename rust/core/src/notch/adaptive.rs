//! The adaptive notch: FRLS estimate of the centre α with a forgetting factor (Eq. 20–22).

use core::f64::consts::PI;

use super::fixed::{alpha_from_frequency, beta_from_bandwidth, NotchCoefficients, NotchState};
use super::fixed::{INPUT_LIMIT, STATE_LIMIT};
use crate::error::{check_open, CoreError, CoreResult};

/// Upper bound of the information R = 1/P (so P ≥ 1e-300 can always grow back).
const R_MAX: f64 = 1e300;

/// Default outlier gate on the normalised innovation |ẽ| = |e|/m̂ (see [`AdaptiveNotch`]).
///
/// The notch's gain is at most 1, so |e| stays within a few input levels m̂ for any tone or noise:
/// a sine peaks at π/2·m̂, a Gaussian exceeds 8·m̂ (6.4σ) with probability 1.6e-10.
pub const DEFAULT_GATE: f64 = 8.0;

/// After this many consecutive gated samples the input is taken as a new level, not an outlier:
/// the level m̂ restarts from the current sample and the sample is used (an abrupt onset or
/// amplitude step costs at most this many samples).
pub const OUTLIER_RUN: u32 = 8;

/// The gate needs history: it acts once the weight of the level, c(n−1) = 1 − λⁿ⁻¹, reaches this
/// (0.1/(1−λ) samples, 53 at λ = 0.998), so that m̂ is a mean over many samples.
pub const GATE_WARMUP: f64 = 0.1;

/// The smallest forgetting factor that can track a tone at `f0_hz` sampled at `fs_hz`,
/// 1 − f0/fs (docs/theory.md Eq. 6.4.1): the memory 1/(1−λ) spans one period of f0.
#[inline]
pub fn min_forgetting(f0_hz: f64, fs_hz: f64) -> f64 {
    1.0 - f0_hz / fs_hz
}

/// `v.clamp(lo, hi)` for values that are nearly always inside: a predicted branch instead of
/// min/max on the per-sample dependency chain (NaN goes the slow way and stays NaN).
#[inline(always)]
fn clamp_rare(v: f64, lo: f64, hi: f64) -> f64 {
    if v >= lo && v <= hi {
        v
    } else {
        clamp_slow(v, lo, hi)
    }
}

#[cold]
#[inline(never)]
fn clamp_slow(v: f64, lo: f64, hi: f64) -> f64 {
    v.clamp(lo, hi)
}

/// Configuration of an [`AdaptiveNotch`]. Build with [`AdaptiveNotchConfig::new`] and override
/// fields with struct-update syntax:
/// `AdaptiveNotchConfig { forgetting: 0.999, ..AdaptiveNotchConfig::new(fs, f0, bw) }`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveNotchConfig {
    /// Sample rate in Hz (> 0).
    pub fs: f64,
    /// Initial notch frequency in Hz (0 < f0 < fs/2, f_min ≤ f0 ≤ f_max).
    pub f0: f64,
    /// −3 dB width of the notch in Hz (0 < bandwidth < fs/2); fixed, not estimated.
    pub bandwidth: f64,
    /// RLS forgetting factor λ, [`min_forgetting`] = 1 − f0/fs ≤ λ < 1 (memory ≈ 1/(1−λ)
    /// samples, at least one period of f0: Eq. 6.4.1). Default 0.998.
    pub forgetting: f64,
    /// Initial covariance P(0) of the α estimate (> 0, dimensionless: the regression is
    /// normalised by the input level). Default 1e-4: converges in a few tens of samples without
    /// the wild first steps of a large P(0) (P(0) = 1 jumps to the band edge before settling).
    pub p0: f64,
    /// Upper bound of the covariance (≥ p0), against covariance wind-up. Default 1e-2. In steady
    /// tracking P ≈ (1−λ)/E[ψ̃²] ≲ 1e-3 (wide notch) and ~1e-7 (narrow), so the bound acts only
    /// when the normalised regressor starves.
    pub p_max: f64,
    /// Lower end of the tracking band in Hz (0 ≤ f_min ≤ f0). Default 0. α is clamped to the band.
    pub f_min: f64,
    /// Upper end of the tracking band in Hz (f0 ≤ f_max ≤ fs/2). Default fs/2.
    pub f_max: f64,
    /// Dead zone, in input units: the estimator updates only while the input level m̂ (the
    /// exponentially weighted mean |x|, memory 1/(1−λ)) exceeds `hold_level`; below it α and P are
    /// frozen and the notch keeps filtering with the held α. Default 0 (update whenever the
    /// input is not identically zero). Set it a few times above the sensor-noise level |x| when
    /// the notch is in a loop that can starve its own input (see [`AdaptiveNotch`]).
    pub hold_level: f64,
    /// Outlier gate on the normalised innovation, 1 < gate ≤ ∞. Default [`DEFAULT_GATE`] (8); ∞
    /// turns it off. A sample whose a-priori notch output exceeds `gate` times the input level
    /// m̂(n−1) is skipped as an outlier (see [`AdaptiveNotch`]).
    pub gate: f64,
}

impl AdaptiveNotchConfig {
    /// The defaults: λ = 0.998, p0 = 1e-4, p_max = 1e-2, band [0, fs/2], no dead zone,
    /// outlier gate 8.
    pub fn new(fs: f64, f0: f64, bandwidth: f64) -> Self {
        Self {
            fs,
            f0,
            bandwidth,
            forgetting: 0.998,
            p0: 1e-4,
            p_max: 1e-2,
            f_min: 0.0,
            f_max: 0.5 * fs,
            hold_level: 0.0,
            gate: DEFAULT_GATE,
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
        // Eq. 6.4.1: a memory 1/(1−λ) shorter than one period of f0 cannot track (docs/theory.md)
        if !(self.forgetting >= min_forgetting(self.f0, self.fs) && self.forgetting < 1.0) {
            return Err(CoreError::InvalidParameter {
                name: "forgetting",
                allowed: "1 - f0/fs <= forgetting < 1 (a memory 1/(1 - forgetting) of at least one period of f0)",
                value: self.forgetting,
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
        if !(self.gate > 1.0) {
            return Err(CoreError::InvalidParameter {
                name: "gate",
                allowed: "1 < gate <= inf (inf: no outlier gate)",
                value: self.gate,
            });
        }
        Ok(())
    }
}

/// Lattice notch whose centre α is tracked by filtered RLS (paper Eq. 20–22; docs/theory.md §6.4).
///
/// Per accepted sample n, with the unscaled notch output w = A(z)/B(z)·x written linear in α:
/// ```text
/// d(n) = x(n) + x(n−2) − β·w(n−2)             φ(n) = 2x(n−1) − (1+β)·w(n−1)
/// e(n) = d(n) + α(n−1)·φ(n)                   a-priori notch output: the error to minimise
/// gate: if |e(n)| > gate·m̂(n−1), c(n−1) ≥ GATE_WARMUP and fewer than OUTLIER_RUN samples in a
///       row were gated: outlier — y(n) = x(n), outliers += 1, nothing below runs (state untouched)
///       after OUTLIER_RUN gated samples in a row: s(n−1) = c(n−1) = 0 (new level), go on
/// ψ(n) = φ(n) − α(n−1)(1+β)·ψ(n−1) − β·ψ(n−2)  φ filtered by 1/B(z) (Eq. 20): ψ = ∂e/∂α
/// s(n) = λ·s(n−1) + (1−λ)·|x(n)|,  c(n) = λ·c(n−1) + (1−λ),  m̂(n) = s(n)/c(n)
///                                             input level (bias-corrected mean |x|)
/// if m̂(n) > hold_level:                        scalar RLS on ψ̃ = ψ/m̂, ẽ = e/m̂ (Eq. 22),
///     R(n) = clamp(λ·R(n−1) + ψ̃², 1/p_max, 1e300)        information form, R = 1/P
///     α(n) = clamp(α(n−1) − ψ̃·ẽ / R(n), α(f_min), α(f_max))
/// w(n) = d(n) + α(n)·φ(n)                       a-posteriori output, stored in the delay line
/// y(n) = (1+β)/2 · w(n)                         returned
/// ```
/// This is the usual covariance form k = Pψ̃/(λ + Pψ̃²), α ← α − k·ẽ, P ← P/(λ + Pψ̃²), rewritten
/// for P = 1/R (since 1/P(n) = λ/P(n−1) + ψ̃²), which keeps the division off the recursion of P.
/// For speed the products with α(n−1) are taken last: φ(n) = K − α(n−1)·M with
/// K = 2x(n−1) − (1+β)·d(n−1), M = (1+β)·φ(n−1) (since w(n−1) = d(n−1) + α(n−1)·φ(n−1)), and
/// ψ(n) = F − α(n−1)·G with F = K − β·ψ(n−2), G = M + (1+β)·ψ(n−1). With q = 1/m̂² and
/// e = d + αK − α²M, the step is then a ratio of polynomials in α = α(n−1) whose coefficients
/// are known before α(n−1) is (docs/theory.md Eq. 6.4.8):
/// ```text
/// R(n) = r0 + r1·α + r2·α²,            r0 = λR(n−1) + qF², r1 = −2qFG, r2 = qG²
/// α(n) = (n0 + n1·α + n2·α² + n3·α³) / R(n),
///        n0 = −qFd, n1 = r0 − q(FK − Gd), n2 = r1 + q(FM + GK), n3 = r2 − qGM
/// ```
/// evaluated by Estrin's scheme: the chain α(n−1) → α(n) is two fused multiply-adds and one
/// division (≈ 8 + 13.5 cycles on a Zen 3 core), the same numbers up to round-off. When R is
/// clamped (or in a cascade whose estimate is off the applied centre) the direct form is used.
///
/// * Sign: e = d + α·φ grows with α along ψ, so the Gauss–Newton step is α − k·e (descent on
///   e²). The filtered ψ is the exact derivative of the notch output with respect to α (the
///   recursive-prediction-error gradient); the paper's FRLS (Eq. 20–21) filters the input by
///   1/B and regresses on the zero section, which drops the α-dependence of the poles.
/// * Unbiased: the noise gain of the lattice notch, (1+β)/2, does not depend on α, so the
///   minimum of E[e²] sits at the tone for white noise.
/// * Scale-free: normalising the regression by the input level makes P dimensionless, so the
///   defaults track a tone of any amplitude alike (an RLS without it converges at a speed set by
///   P(0)·amplitude²).
/// * Bounded: α is clamped to the tracking band (hence |α| ≤ ALPHA_MAX: poles inside the unit
///   circle); P ≤ p_max stops covariance wind-up; P ≥ 1e-300 lets it always recover.
/// * Holding when starved: in a closed loop the notch removes the very signal it estimates from;
///   once the bending decays only sensor noise is left and a normalised estimator would wander in
///   it. The dead zone (`hold_level`, in input units) freezes α and P while the input level is
///   at or below it, so the estimate holds until the signal returns. Only the user knows the
///   noise level, hence the default 0 (off).
/// * Robust to outliers: a finite spike (say 1e20, below the non-finite threshold) would enter the
///   level m̂ and the delay line; with m̂ inflated by 1e20·(1−λ) the normalised regressor ψ̃
///   starves and α freezes for ln(1e17)/(1−λ) samples (20 s at λ = 0.998, 1 kHz). The gate on
///   the normalised innovation ẽ = e/m̂(n−1) (the quantity the RLS step uses) skips such a
///   sample exactly as a rejected one — returned unchanged, state untouched, counted by
///   [`outliers`](Self::outliers) — so tracking goes on as if the spike had not arrived. A run of
///   [`OUTLIER_RUN`] gated samples is a new level (an onset or an amplitude step), not an outlier:
///   the level restarts from the current sample and the sample is used. Without enough history
///   (c(n−1) < [`GATE_WARMUP`], the first 0.1/(1−λ) samples after a reset or a new level) nothing
///   is gated.
/// * Non-finite input follows the module policy (rejected, state untouched, counted).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveNotch {
    cfg: AdaptiveNotchConfig,
    coeffs: NotchCoefficients,
    state: NotchState,
    alpha_lo: f64,
    alpha_hi: f64,
    /// information R = 1/P of the (normalised) α estimate
    r: f64,
    /// 1/p_max
    r_min: f64,
    /// ψ(n−1), ψ(n−2)
    psi1: f64,
    psi2: f64,
    /// d(n−1), φ(n−1)
    d1: f64,
    phi1: f64,
    /// s(n): exponentially weighted sum of |x|
    level_sum: f64,
    /// c(n) = 1 − λⁿ: its weight
    level_norm: f64,
    /// the outlier gate on |e|/m̂(n−1) (∞ when off)
    gate: f64,
    /// consecutive gated samples
    gated_run: u32,
    rejected: u64,
    outliers: u64,
    restarts: u64,
}

impl AdaptiveNotch {
    /// Validate the configuration and start at f0 with covariance p0 and an empty delay line.
    pub fn new(cfg: AdaptiveNotchConfig) -> CoreResult<Self> {
        cfg.validate()?;
        // validates β (rounding) exactly as the fixed notch does
        NotchCoefficients::new(cfg.f0, cfg.bandwidth, cfg.fs)?;
        let beta = beta_from_bandwidth(cfg.bandwidth, cfg.fs);
        let alpha_lo = alpha_from_frequency(cfg.f_min, cfg.fs);
        let alpha_hi = alpha_from_frequency(cfg.f_max, cfg.fs);
        let mut notch = Self {
            cfg,
            coeffs: NotchCoefficients::from_parts(0.0, beta),
            state: NotchState::default(),
            alpha_lo,
            alpha_hi,
            r: 1.0 / cfg.p0,
            r_min: 1.0 / cfg.p_max,
            psi1: 0.0,
            psi2: 0.0,
            d1: 0.0,
            phi1: 0.0,
            level_sum: 0.0,
            level_norm: 0.0,
            gate: cfg.gate,
            gated_run: 0,
            rejected: 0,
            outliers: 0,
            restarts: 0,
        };
        notch.reset();
        Ok(notch)
    }

    /// One FRLS step on `x`; returns x notched with the updated α (see the type's recurrence).
    #[inline(always)]
    pub fn update(&mut self, x: f64) -> f64 {
        let alpha = self.coeffs.alpha();
        self.step(x, alpha, |a| a).0
    }

    /// The recurrence of the type, generalised for the cascade (docs/theory.md §6.4.2, Eq. 6.4.3): the RLS
    /// step starts from the estimate `base` (for a single notch its own α(n−1)) and the centre
    /// applied is `project` of the band-clamped estimate. Returns the output, the new estimate,
    /// and `false` when the sample was rejected, gated or restarted (α and the estimate kept).
    #[inline(always)]
    pub(crate) fn step(
        &mut self,
        x: f64,
        base: f64,
        project: impl FnOnce(f64) -> f64,
    ) -> (f64, f64, bool) {
        let ax = x.abs();
        if !(ax <= INPUT_LIMIT) {
            // module policy: NaN, ±∞ and |x| > INPUT_LIMIT are rejected, state untouched
            self.rejected += 1;
            return (x, base, false);
        }
        let c = self.coeffs;
        let (lam, beta, ob) = (self.cfg.forgetting, c.beta(), c.one_plus_beta());
        let alpha = c.alpha();
        let (x1, x2, _, w2) = self.state.delays();
        // Terms free of α(n−1) first, so that the chain α(n−1) → α(n) stays short:
        // φ = K − α·M and ψ = F − α·G with K, M, F, G known before α(n−1) is.
        let d = x + x2 - beta * w2;
        let k = 2.0 * x1 - ob * self.d1;
        let m = ob * self.phi1;
        let f = k - beta * self.psi2;
        let g = m + ob * self.psi1;
        let phi = k - alpha * m;
        let e = d + alpha * phi;
        let psi = f - alpha * g;
        // gate: |e| > gate·m̂(n−1) = gate·s/c, without the division, once c has warmed up
        let (mut s_prev, mut c_prev) = (self.level_sum, self.level_norm);
        if c_prev >= GATE_WARMUP && e.abs() * c_prev > self.gate * s_prev {
            if self.gated_run < OUTLIER_RUN {
                return (self.outlier(x), base, false);
            }
            // a run of outliers is a new level: restart m̂ from this sample and use it
            s_prev = 0.0;
            c_prev = 0.0;
        }
        self.gated_run = 0;
        if !(e.abs() <= STATE_LIMIT && psi.abs() <= STATE_LIMIT) {
            return (self.restart(x), base, false);
        }
        let s = lam * s_prev + (1.0 - lam) * ax;
        let cn = lam * c_prev + (1.0 - lam);
        let (mut estimate, mut r_new) = (base, self.r);
        // m̂ = s/c > hold_level, without the division
        if s > self.cfg.hold_level * cn {
            let inv_level = cn / s;
            let q = inv_level * inv_level; // 1/m̂²
            let (qf, qg) = (q * f, q * g);
            // R(n) = λR(n−1) + ψ·ψ/m̂² with ψ = F − αG, as r0 + r1·α + r2·α² (Estrin)
            let r0 = lam * self.r + qf * f;
            let r1 = -2.0 * (qf * g);
            let r2 = qg * g;
            let alpha2 = alpha * alpha;
            let r_raw = (r0 + r1 * alpha) + alpha2 * r2;
            let (a, r) = if base == alpha && r_raw >= self.r_min && r_raw <= R_MAX {
                // α − ψ̃ẽ/R = (αR − qψe)/R with e = d + αK − α²M: a cubic in α over R, its
                // coefficients known before α(n−1) is (see the type's doc)
                let n0 = -(qf * d);
                let n1 = r0 - (qf * k - qg * d);
                let n2 = r1 + (qf * m + qg * k);
                let n3 = r2 - qg * m;
                (
                    ((n0 + n1 * alpha) + alpha2 * (n2 + n3 * alpha)) / r_raw,
                    r_raw,
                )
            } else {
                // R clamped, or the cascade's estimate off the applied centre
                let psi_q = qf - alpha * qg; // ψ/m̂²
                let r = clamp_rare(lam * self.r + psi * psi_q, self.r_min, R_MAX);
                (base - psi_q * e / r, r)
            };
            // not finite only if 1/m̂² or ψ̃² overflowed (extreme inputs): skip that step
            if a.is_finite() {
                estimate = clamp_rare(a, self.alpha_lo, self.alpha_hi);
                r_new = r;
            }
        }
        let alpha_new = project(estimate);
        let w = d + alpha_new * phi;
        self.state.push(x, w);
        self.psi2 = self.psi1;
        self.psi1 = psi;
        self.d1 = d;
        self.phi1 = phi;
        self.level_sum = s;
        self.level_norm = cn;
        self.r = r_new;
        self.coeffs = c.with_alpha(alpha_new);
        (c.gain() * w, estimate, true)
    }

    /// Move the applied centre without touching the estimator (the cascade's separation rule).
    #[inline]
    pub(crate) fn set_alpha(&mut self, alpha: f64) {
        self.coeffs = self.coeffs.with_alpha(alpha);
    }

    /// α of the band edges (f_min, f_max).
    #[inline]
    pub(crate) fn alpha_band(&self) -> (f64, f64) {
        (self.alpha_lo, self.alpha_hi)
    }

    /// A gated sample: returned unchanged, counted, the state untouched.
    #[cold]
    fn outlier(&mut self, x: f64) -> f64 {
        self.gated_run += 1;
        self.outliers += 1;
        x
    }

    /// Last line of defence (see [`STATE_LIMIT`]): clear the delay lines, keep α, restart P at p0.
    /// (Inlined on purpose: an out-of-line call taking `&mut self` would pin the whole state to
    /// memory in the block loop.)
    #[cold]
    fn restart(&mut self, x: f64) -> f64 {
        self.restarts += 1;
        self.state.reset();
        self.psi1 = 0.0;
        self.psi2 = 0.0;
        self.phi1 = 0.0;
        self.d1 = x;
        self.r = 1.0 / self.cfg.p0;
        self.state.push(x, x);
        self.coeffs.gain() * x
    }

    /// Run [`update`](Self::update) over a block. Lengths must match.
    pub fn process_block(&mut self, input: &[f64], output: &mut [f64]) -> CoreResult<()> {
        super::check_block(input, output)?;
        // a local copy keeps the state in registers across the loop
        let mut me = *self;
        for (y, &x) in output.iter_mut().zip(input) {
            *y = me.update(x);
        }
        *self = me;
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
        let mut me = *self;
        for ((y, a), &x) in output.iter_mut().zip(alpha.iter_mut()).zip(input) {
            *y = me.update(x);
            *a = me.coeffs.alpha();
        }
        *self = me;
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

    /// Current covariance P of the α estimate (normalised by the input level, dimensionless).
    #[inline]
    pub fn covariance(&self) -> f64 {
        1.0 / self.r
    }

    /// Current input level m̂ (bias-corrected exponentially weighted mean |x|; 0 before any
    /// sample), the quantity compared with `hold_level`.
    #[inline]
    pub fn level(&self) -> f64 {
        if self.level_norm > 0.0 {
            self.level_sum / self.level_norm
        } else {
            0.0
        }
    }

    /// Whether the dead zone currently holds the estimate (level ≤ `hold_level`).
    #[inline]
    pub fn holding(&self) -> bool {
        !(self.level_sum > self.cfg.hold_level * self.level_norm)
    }

    /// Number of samples rejected since construction or the last reset (NaN, ±∞, |x| > 1e100).
    #[inline]
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// Number of finite samples skipped by the outlier gate since construction or the last reset
    /// (see the type's recurrence; the non-finite ones are counted by [`rejected`](Self::rejected)).
    #[inline]
    pub fn outliers(&self) -> u64 {
        self.outliers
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

    /// Back to the state right after construction (α at f0, P = p0, empty delay lines, no level).
    pub fn reset(&mut self) {
        let alpha =
            alpha_from_frequency(self.cfg.f0, self.cfg.fs).clamp(self.alpha_lo, self.alpha_hi);
        self.coeffs = self.coeffs.with_alpha(alpha);
        self.state.reset();
        self.r = 1.0 / self.cfg.p0;
        self.psi1 = 0.0;
        self.psi2 = 0.0;
        self.d1 = 0.0;
        self.phi1 = 0.0;
        self.level_sum = 0.0;
        self.level_norm = 0.0;
        self.gated_run = 0;
        self.rejected = 0;
        self.outliers = 0;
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
        self.r = 1.0 / self.cfg.p0;
        Ok(())
    }
}
