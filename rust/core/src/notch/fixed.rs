//! The fixed lattice notch: coefficients and the per-channel state (Eq. 19 with the gain of docs/theory.md §7.2).

use core::f64::consts::PI;

use crate::error::{check_closed, check_open, CoreError, CoreResult};

/// Safety margin of the centre parameter: every notch keeps |α| ≤ [`ALPHA_MAX`] = 1 − 1e-6.
///
/// At |α| = 1 one pole of 1/B(z) reaches the unit circle (B = (1 ± z⁻¹)(1 ± βz⁻¹)); the margin keeps
/// the pole radius below 1 − 1e-6·(1+β)/(1−β). In frequency it excludes the bands within
/// fs·√(2·1e-6)/(2π) ≈ 2.25e-4·fs of DC and of Nyquist (0.225 Hz at fs = 1 kHz).
pub const ALPHA_MARGIN: f64 = 1e-6;
/// Largest allowed |α|, `1 − ALPHA_MARGIN`.
pub const ALPHA_MAX: f64 = 1.0 - ALPHA_MARGIN;

/// Samples with |x| above this (and NaN/±∞) are rejected (module-level policy). No physical
/// signal comes near it; it guarantees that the recurrence of a fixed notch cannot overflow.
pub const INPUT_LIMIT: f64 = 1e100;
/// If the delay line of a notch driven with *time-varying* coefficients ever exceeds this, it is
/// restarted from zero (α kept). A fixed notch never gets there from inputs below [`INPUT_LIMIT`];
/// only an adversarial sequence of α jumps (the direct form is not stable under arbitrary
/// switching) could, and without the restart the state would first saturate and then overflow.
pub const STATE_LIMIT: f64 = 1e150;

/// α = −cos(2π f/fs), clamped to [−ALPHA_MAX, ALPHA_MAX] (places the zeros at e^(±j2πf/fs)).
#[inline]
pub fn alpha_from_frequency(f_hz: f64, fs_hz: f64) -> f64 {
    (-libm::cos(2.0 * PI * f_hz / fs_hz)).clamp(-ALPHA_MAX, ALPHA_MAX)
}

/// β = (1 − tan(Ω/2)) / (1 + tan(Ω/2)) for the −3 dB width Ω = 2π·BW/fs.
#[inline]
pub fn beta_from_bandwidth(bandwidth_hz: f64, fs_hz: f64) -> f64 {
    let t = libm::tan(PI * bandwidth_hz / fs_hz);
    (1.0 - t) / (1.0 + t)
}

/// Coefficients of the lattice notch H(z) = (1+β)/2 · (1 + 2αz⁻¹ + z⁻²)/(1 + α(1+β)z⁻¹ + βz⁻²).
///
/// Invariants: |α| ≤ [`ALPHA_MAX`], |β| < 1, so the poles are inside the unit circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotchCoefficients {
    alpha: f64,
    beta: f64,
    /// 1 + β
    one_plus_beta: f64,
    /// α(1 + β), the first denominator coefficient
    a1: f64,
    /// (1 + β)/2, the gain that makes H(1) = H(−1) = 1
    gain: f64,
}

impl NotchCoefficients {
    /// Notch at `f0_hz` with −3 dB width `bandwidth_hz` for the sample rate `fs_hz`.
    ///
    /// Requires fs > 0, 0 < f0 < fs/2 and 0 < bandwidth < fs/2 (all finite). α = −cos(2πf0/fs)
    /// is clamped to |α| ≤ [`ALPHA_MAX`] (only matters within 2.25e-4·fs of DC or Nyquist).
    pub fn new(f0_hz: f64, bandwidth_hz: f64, fs_hz: f64) -> CoreResult<Self> {
        check_open("fs", fs_hz, 0.0, f64::INFINITY, "0 < fs < inf")?;
        let nyquist = 0.5 * fs_hz;
        check_open("f0", f0_hz, 0.0, nyquist, "0 < f0 < fs/2")?;
        check_open(
            "bandwidth",
            bandwidth_hz,
            0.0,
            nyquist,
            "0 < bandwidth < fs/2",
        )?;
        let beta = beta_from_bandwidth(bandwidth_hz, fs_hz);
        if !(beta.abs() < 1.0) {
            // tan(π·BW/fs) rounded to 0 or overflowed: the notch would sit on the unit circle.
            return Err(CoreError::InvalidParameter {
                name: "bandwidth",
                allowed: "0 < bandwidth < fs/2 with |beta| < 1 after rounding",
                value: bandwidth_hz,
            });
        }
        Ok(Self::from_parts(alpha_from_frequency(f0_hz, fs_hz), beta))
    }

    /// Coefficients from the lattice parameters directly: |α| ≤ [`ALPHA_MAX`], −1 < β < 1.
    pub fn from_alpha_beta(alpha: f64, beta: f64) -> CoreResult<Self> {
        check_closed(
            "alpha",
            alpha,
            -ALPHA_MAX,
            ALPHA_MAX,
            "|alpha| <= 1 - 1e-6 (ALPHA_MAX)",
        )?;
        check_open("beta", beta, -1.0, 1.0, "-1 < beta < 1")?;
        Ok(Self::from_parts(alpha, beta))
    }

    /// Unchecked constructor: the caller guarantees the invariants.
    #[inline]
    pub(crate) fn from_parts(alpha: f64, beta: f64) -> Self {
        let one_plus_beta = 1.0 + beta;
        Self {
            alpha,
            beta,
            one_plus_beta,
            a1: alpha * one_plus_beta,
            gain: 0.5 * one_plus_beta,
        }
    }

    /// Same width, new centre α (caller guarantees |α| ≤ ALPHA_MAX).
    #[inline]
    pub(crate) fn with_alpha(self, alpha: f64) -> Self {
        Self {
            alpha,
            a1: alpha * self.one_plus_beta,
            ..self
        }
    }

    /// Centre parameter α = −cos(ω₀T).
    #[inline]
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Width parameter β (pole radius √β for a narrow notch).
    #[inline]
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// The gain (1 + β)/2 that gives unit gain at DC and Nyquist.
    #[inline]
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// Centre frequency in Hz, arccos(−α)/(2πT).
    #[inline]
    pub fn frequency(&self, fs_hz: f64) -> f64 {
        libm::acos(-self.alpha) * fs_hz / (2.0 * PI)
    }

    /// −3 dB width in Hz, inverse of [`beta_from_bandwidth`].
    #[inline]
    pub fn bandwidth(&self, fs_hz: f64) -> f64 {
        let t = (1.0 - self.beta) / (1.0 + self.beta);
        libm::atan(t) * fs_hz / PI
    }

    /// Numerator b = (1+β)/2 · [1, 2α, 1] (scipy's `b`).
    pub fn b(&self) -> [f64; 3] {
        [self.gain, self.gain * 2.0 * self.alpha, self.gain]
    }

    /// Denominator a = [1, α(1+β), β] (scipy's `a`).
    pub fn a(&self) -> [f64; 3] {
        [1.0, self.a1, self.beta]
    }

    #[inline(always)]
    pub(crate) fn one_plus_beta(&self) -> f64 {
        self.one_plus_beta
    }
}

/// The delay line restarted from zero with the sample `x` (the [`STATE_LIMIT`] guard). Out of
/// line and pure, so that the per-sample path keeps a plain predicted branch.
#[cold]
#[inline(never)]
pub(crate) fn restarted(x: f64) -> NotchState {
    NotchState {
        x1: x,
        x2: 0.0,
        w1: x,
        w2: 0.0,
    }
}

/// Delay line of one notch channel (direct form I on the unscaled output w = A/B·x).
///
/// Recurrence, per sample (the product with w(n−1) last, for a short dependency chain):
/// ```text
/// w(n) = [x(n) + x(n−2) + 2α·x(n−1) − β·w(n−2)] − α(1+β)·w(n−1)
/// y(n) = (1+β)/2 · w(n)
/// ```
/// The coefficients may change between samples (they do in the adaptive notch); the state stays
/// meaningful because it holds past inputs and past unscaled outputs only.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NotchState {
    x1: f64,
    x2: f64,
    w1: f64,
    w2: f64,
}

impl NotchState {
    /// Filter one sample. A sample that is NaN, ±∞ or beyond ±[`INPUT_LIMIT`] is returned
    /// unchanged and leaves the state untouched (module-level policy).
    #[inline]
    pub fn process(&mut self, c: &NotchCoefficients, x: f64) -> f64 {
        if !(x.abs() <= INPUT_LIMIT) {
            return x;
        }
        let w = ((x + self.x2) + 2.0 * c.alpha * self.x1 - c.beta * self.w2) - c.a1 * self.w1;
        if w.abs() <= STATE_LIMIT {
            self.push(x, w);
            c.gain * w
        } else {
            *self = restarted(x);
            c.gain * x
        }
    }

    /// Filter a block: `output[i]` = process(input[i]). Lengths must match.
    pub fn process_block(
        &mut self,
        c: &NotchCoefficients,
        input: &[f64],
        output: &mut [f64],
    ) -> CoreResult<()> {
        super::check_block(input, output)?;
        // a local copy keeps the delay line in registers across the loop
        let mut s = *self;
        for (y, &x) in output.iter_mut().zip(input) {
            *y = s.process(c, x);
        }
        *self = s;
        Ok(())
    }

    /// Zero the delay line.
    #[inline]
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// (x(n−1), x(n−2), w(n−1), w(n−2)).
    #[inline]
    pub(crate) fn delays(&self) -> (f64, f64, f64, f64) {
        (self.x1, self.x2, self.w1, self.w2)
    }

    /// Push a sample and its unscaled output (caller checked both are finite).
    #[inline(always)]
    pub(crate) fn push(&mut self, x: f64, w: f64) {
        self.x2 = self.x1;
        self.x1 = x;
        self.w2 = self.w1;
        self.w1 = w;
    }
}
