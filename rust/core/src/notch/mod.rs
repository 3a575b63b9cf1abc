//! Lattice notch filter with FRLS frequency tracking (paper §3.2–3.3, Eq. 19–22; docs/theory.md §6.3–6.4).
//!
//! Real-time, `no_std`, allocation-free and panic-free. Coefficients are kept apart from state
//! (idsp style), so one estimated notch can filter several channels:
//!
//! * [`NotchCoefficients`] — the fixed notch (centre α, width β), equal to
//!   `scipy.signal.iirnotch(f0, Q = f0/BW, fs)`;
//! * [`NotchState`] — the delay line of one channel, [`NotchState::process`] runs the recurrence;
//! * [`AdaptiveNotch`] — a notch whose centre α is estimated per sample by filtered recursive least
//!   squares (FRLS) with a forgetting factor, configured by [`AdaptiveNotchConfig`].
//!
//! The transfer function (Eq. 19 with the gain (1 + β)/2 that the paper omits, docs/theory.md §7.2) is
//!
//! ```text
//!            1 + β   1 + 2α z⁻¹ + z⁻²
//!     H(z) = ───── · ─────────────────────── ,   α = −cos(ω₀T),  β = (1 − tan(Ω/2)) / (1 + tan(Ω/2)),
//!              2     1 + α(1+β) z⁻¹ + β z⁻²                        Ω = 2π·BW·T (−3 dB width).
//! ```
//!
//! It is the lattice/all-pass notch H = (1 + A(z))/2: unit gain at DC and Nyquist, zeros at
//! e^(±jω₀T), poles inside the unit circle for every |α| < 1 and |β| < 1.
//!
//! # Non-finite input policy (both filters)
//! A sample that is NaN or ±∞ — or finite but beyond ±[`INPUT_LIMIT`] (1e100) — is **rejected**:
//! it is returned unchanged as the output, the filter state (delay line, α, covariance, level) is
//! left exactly as it was, and the next sample is processed as if the rejected one had never
//! arrived. The filter therefore never manufactures a NaN and can never be poisoned; the caller
//! sees the bad sample it passed in. [`AdaptiveNotch::rejected`] counts such samples.
//! Accepted samples cannot overflow a fixed notch. Under time-varying α the direct form is not
//! stable for *arbitrary* switching, so as a last line of defence a delay line that exceeds
//! [`STATE_LIMIT`] (1e150) is restarted from zero ([`AdaptiveNotch::restarts`] counts them;
//! never seen in normal tracking).
//!
//! # Outliers (adaptive notch)
//! A *finite* sample far above the recent input level — its a-priori notch output beyond
//! `gate` (default [`DEFAULT_GATE`] = 8) times the level — is skipped exactly like a rejected
//! one and counted by [`AdaptiveNotch::outliers`]; see [`AdaptiveNotch`] for the recurrence.

// `!(a <= b)` is deliberate throughout: unlike `a > b` it is true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod adaptive;
mod cascade;
mod fixed;

pub use adaptive::{
    min_forgetting, AdaptiveNotch, AdaptiveNotchConfig, DEFAULT_GATE, GATE_WARMUP, OUTLIER_RUN,
};
pub use cascade::{
    default_band, default_min_separation, AdaptiveNotchCascade, NotchCascadeConfig, BAND_ABOVE,
    BAND_BELOW,
};
pub use fixed::{alpha_from_frequency, beta_from_bandwidth, NotchCoefficients, NotchState};
pub use fixed::{ALPHA_MARGIN, ALPHA_MAX, INPUT_LIMIT, STATE_LIMIT};

/// A block's output buffer: as long as its input.
fn check_block(input: &[f64], output: &[f64]) -> crate::CoreResult<()> {
    if input.len() == output.len() {
        Ok(())
    } else {
        Err(crate::CoreError::InvalidInput {
            name: "output",
            reason: "output must have the same length as input",
        })
    }
}
