//! Configuration of the pitch loop.

use crate::error::{check_closed, check_open, CoreError, CoreResult};
use crate::notch::{AdaptiveNotchConfig, NotchCascadeConfig, NotchCoefficients};
use crate::pitch::{Actuator, Biquad, Controller, RigidPitch};

/// The roll-off's damping ratio, checked `0 < rolloff_damping < 10` (the loop's and each
/// channel's roll-off alike).
pub fn check_rolloff_damping(zeta: f64) -> CoreResult<f64> {
    check_open(
        "rolloff_damping",
        zeta,
        0.0,
        10.0,
        "0 < rolloff_damping < 10",
    )
}

/// Most fixed notches one channel's chain may hold.
pub const MAX_FIXED_NOTCHES: usize = 8;
/// Most sections of the loop's adaptive cascade.
pub const MAX_ADAPTIVE_SECTIONS: usize = 4;

/// Which notch sits in the feedback path (both channels, θT and θ̇T, after the roll-off filter;
/// with [`LoopConfig::channels`] after each channel's fixed notches, on the channels that take
/// it).
// the cascade's sections are stored inline (fixed size, `Copy`, no allocation): the loop's
// configuration is copied by value
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NotchMode {
    /// No notch.
    Off,
    /// A fixed notch at `f0` Hz, −3 dB width `bandwidth` Hz.
    Fixed {
        /// centre [Hz]
        f0: f64,
        /// −3 dB width [Hz]
        bandwidth: f64,
    },
    /// The adaptive notch: FRLS on the sensed pitch minus the rigid model's prediction (§3.3)
    /// retunes the notch every sample.
    Adaptive(AdaptiveNotchConfig),
    /// A cascade of adaptive sections driven by the same estimator input, each tracking its own
    /// mode ([`crate::notch::AdaptiveNotchCascade`], docs/theory.md Eq. 6.4.2–6.4.7); its
    /// sections filter the channels in cascade order (Eq. 6.27).
    Cascade(NotchCascadeConfig<MAX_ADAPTIVE_SECTIONS>),
}

impl NotchMode {
    /// The notch sections frozen for the linear analysis, as (centre, width) in Hz, at most
    /// [`MAX_ADAPTIVE_SECTIONS`]: the fixed notch, the adaptive notch or every cascade section
    /// at its initial centre; `notch_frequency` replaces the first section's centre.
    pub fn frozen(
        &self,
        notch_frequency: Option<f64>,
    ) -> ([(f64, f64); MAX_ADAPTIVE_SECTIONS], usize) {
        let mut out = [(0.0, 0.0); MAX_ADAPTIVE_SECTIONS];
        let n = match *self {
            NotchMode::Off => 0,
            NotchMode::Fixed { f0, bandwidth } => {
                out[0] = (f0, bandwidth);
                1
            }
            NotchMode::Adaptive(a) => {
                out[0] = (a.f0, a.bandwidth);
                1
            }
            NotchMode::Cascade(c) => {
                for (o, s) in out.iter_mut().zip(c.sections()) {
                    *o = (s.f0, s.bandwidth);
                }
                c.sections().len()
            }
        };
        if let (Some(f), true) = (notch_frequency, n > 0) {
            out[0].0 = f;
        }
        (out, n)
    }

    /// `true` for the adaptive notch and the cascade (the loop runs the estimator).
    pub fn is_adaptive(&self) -> bool {
        matches!(self, NotchMode::Adaptive(_) | NotchMode::Cascade(_))
    }
}

/// The structural filters of one channel (docs/theory.md Eq. 6.26), in order: the roll-off, the
/// fixed notches, then — if `notch` — the loop's [`NotchMode`] (the one estimator's notch or
/// cascade is shared by the channels that take it). Fixed size, `Copy`.
///
/// Per sample n, channel c (y_θ = θT, y_q = θ̇T), each section with its own delay line
/// ([`crate::pitch::BiquadState`], [`crate::notch::NotchState`]; Eq. 6.27):
/// ```text
/// w₀ = R_c(y_c(n))                        roll-off (transposed direct form II), or y_c(n)
/// w_i = H(w_{i−1}; α_i, β_i), i = 1…m_c    fixed notches, α = −cos(2π f₀/fs) (sign convention
///                                          of crate::notch), β from the −3 dB width
/// z_c(n) = H(…H(w_m; α_1(n), β_1)…; α_K(n), β_K)   the loop's K sections if `notch`,
///                                          α_k(n) from this sample's estimator update
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelChain {
    /// roll-off low-pass, `None` for none
    pub rolloff: Option<Biquad>,
    notches: [(f64, f64); MAX_FIXED_NOTCHES],
    len: usize,
    /// whether the loop's notch ([`LoopConfig::notch`]) filters this channel, last
    pub notch: bool,
}

impl ChannelChain {
    /// A chain of the roll-off, the fixed notches `notches` (centre, −3 dB width in Hz, at most
    /// [`MAX_FIXED_NOTCHES`]) and, if `notch`, the loop's notch. The notches' ranges are checked
    /// against the loop's rate by [`LoopConfig::validate`].
    pub fn new(rolloff: Option<Biquad>, notches: &[(f64, f64)], notch: bool) -> CoreResult<Self> {
        if notches.len() > MAX_FIXED_NOTCHES {
            return Err(CoreError::InvalidParameter {
                name: "notches",
                allowed: "at most 8 fixed notches per channel",
                value: notches.len() as f64,
            });
        }
        let mut all = [(0.0, 0.0); MAX_FIXED_NOTCHES];
        all[..notches.len()].copy_from_slice(notches);
        Ok(Self {
            rolloff,
            notches: all,
            len: notches.len(),
            notch,
        })
    }

    /// The fixed notches (centre, width) in Hz, in order.
    #[inline]
    pub fn notches(&self) -> &[(f64, f64)] {
        &self.notches[..self.len]
    }

    /// The chain's biquads for the linear analysis (docs/theory.md Eq. 6.26): the roll-off, the
    /// fixed notches, then the loop's notch sections `frozen` if the chain takes the notch.
    pub fn biquads(&self, fs: f64, frozen: &[(f64, f64)]) -> CoreResult<Vec<Biquad>> {
        let mut out = Vec::with_capacity(1 + self.len + frozen.len());
        out.extend(self.rolloff);
        let take: &[(f64, f64)] = if self.notch { frozen } else { &[] };
        for &(f0, bw) in self.notches().iter().chain(take) {
            if !f0.is_finite() {
                return Err(CoreError::InvalidParameter {
                    name: "notch_frequency",
                    allowed: "finite, 0 < notch_frequency < fs/2",
                    value: f0,
                });
            }
            let c = NotchCoefficients::new(f0, bw, fs)?;
            out.push(Biquad::from_ba(c.b(), c.a()));
        }
        Ok(out)
    }
}

/// The whole loop except the elastic model (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopConfig {
    /// control (sample) rate [Hz]
    pub fs: f64,
    /// rigid pitch dynamics (Eq. 18)
    pub rigid: RigidPitch,
    /// actuator
    pub actuator: Actuator,
    /// controller gains
    pub controller: Controller,
    /// control force per radian, F0 = k·δp [N/rad] (drives the elastic model at the tail)
    pub force_per_rad: f64,
    /// roll-off (structural low-pass) filter on both channels, `None` for none
    pub rolloff: Option<Biquad>,
    /// notch in the feedback path
    pub notch: NotchMode,
    /// the filters of each channel, `[attitude θT, rate θ̇T]` (docs/theory.md Eq. 6.26); `None`:
    /// both channels run `rolloff` then `notch` (the loop of the paper). With `Some`, `rolloff`
    /// must be `None` (each chain has its own) and a fixed `notch` is one of the chains' fixed
    /// notches instead (see [`LoopConfig::chains`]).
    pub channels: Option<[ChannelChain; 2]>,
    /// filter applied to the estimator input (sensed pitch minus the rigid prediction) before the
    /// FRLS update: removes the quasi-static elastic deflection that follows the actuator in the
    /// rigid-body band (`None`: the raw residual)
    pub estimator_prefilter: Option<Biquad>,
    /// bandwidth [Hz] of the correction that keeps the onboard rigid model on the sensed pitch
    /// (a Luenberger observer; the open-loop model of the unstable airframe would drift away
    /// from the vehicle on round-off alone); well below the bending band
    pub observer_hz: f64,
    /// computational delay in samples (0: δcmd(n) acts from t_n; 1: from t_(n+1))
    pub delay_samples: usize,
    /// |θb| above this [rad] (or any non-finite state) stops the run and reports divergence
    pub divergence_bound: f64,
    /// sub-steps per sample used while the actuator is rate limited (≥ 1)
    pub rate_substeps: usize,
}

impl LoopConfig {
    /// The chains of the two channels `[attitude, rate]` as they run (docs/theory.md Eq. 6.26):
    /// [`LoopConfig::channels`], or without it `rolloff` then `notch` on both channels.
    pub fn chains(&self) -> [ChannelChain; 2] {
        match self.channels {
            Some(c) => c,
            None => {
                let one = ChannelChain {
                    rolloff: self.rolloff,
                    notches: [(0.0, 0.0); MAX_FIXED_NOTCHES],
                    len: 0,
                    notch: !matches!(self.notch, NotchMode::Off),
                };
                [one; 2]
            }
        }
    }

    /// The biquads of the two channels `[attitude, rate]` in the linear analysis (Eq. 6.26,
    /// 6.28): every section of every chain, the adaptive sections frozen at their initial
    /// centres (`notch_frequency` replaces the first one's).
    pub fn channel_biquads(&self, notch_frequency: Option<f64>) -> CoreResult<[Vec<Biquad>; 2]> {
        let (frozen, n) = self.notch.frozen(notch_frequency);
        let [a, r] = self.chains();
        Ok([
            a.biquads(self.fs, &frozen[..n])?,
            r.biquads(self.fs, &frozen[..n])?,
        ])
    }

    /// Checks every parameter (the blocks validate themselves on construction).
    pub fn validate(&self) -> CoreResult<()> {
        check_closed("fs", self.fs, 1.0, 1e6, "1 <= fs <= 1e6 Hz")?;
        check_closed(
            "force_per_rad",
            self.force_per_rad,
            0.0,
            1e12,
            "0 <= force_per_rad <= 1e12 N/rad",
        )?;
        check_open(
            "observer_hz",
            self.observer_hz,
            0.0,
            0.05 * self.fs,
            "0 < observer_hz < fs/20",
        )?;
        if self.delay_samples > 1 {
            return Err(CoreError::InvalidParameter {
                name: "delay_samples",
                allowed: "0 or 1",
                value: self.delay_samples as f64,
            });
        }
        check_open(
            "divergence_bound",
            self.divergence_bound,
            0.0,
            f64::INFINITY,
            "0 < divergence_bound < inf",
        )?;
        if self.rate_substeps == 0 || self.rate_substeps > 1000 {
            return Err(CoreError::InvalidParameter {
                name: "rate_substeps",
                allowed: "1 <= rate_substeps <= 1000",
                value: self.rate_substeps as f64,
            });
        }
        // re-validate the blocks (their fields are public)
        RigidPitch::new(self.rigid.a, self.rigid.b)?;
        Actuator::with_dynamics(
            self.actuator.dynamics,
            self.actuator.rate_limit,
            self.actuator.deflection_limit,
        )?;
        Controller::new(self.controller.kp, self.controller.kd, self.controller.ki)?;
        for (name, f) in [
            ("rolloff", &self.rolloff),
            ("estimator_prefilter", &self.estimator_prefilter),
        ] {
            if let Some(f) = f {
                if f.b.iter().chain(f.a.iter()).any(|v| !v.is_finite()) {
                    return Err(CoreError::InvalidInput {
                        name,
                        reason: "filter coefficients must be finite",
                    });
                }
            }
        }
        if let Some(ch) = &self.channels {
            if self.rolloff.is_some() {
                return Err(CoreError::InvalidInput {
                    name: "rolloff",
                    reason: "with per-channel chains the roll-off belongs to each channel's chain",
                });
            }
            for c in ch {
                if let Some(f) = &c.rolloff {
                    if f.b.iter().chain(f.a.iter()).any(|v| !v.is_finite()) {
                        return Err(CoreError::InvalidInput {
                            name: "rolloff",
                            reason: "filter coefficients must be finite",
                        });
                    }
                }
                for &(f0, bw) in c.notches() {
                    NotchCoefficients::new(f0, bw, self.fs)?;
                }
            }
        }
        match self.notch {
            NotchMode::Off => {}
            NotchMode::Fixed { f0, bandwidth } => {
                crate::notch::NotchCoefficients::new(f0, bandwidth, self.fs)?;
            }
            NotchMode::Adaptive(cfg) => {
                if (cfg.fs - self.fs).abs() > 1e-9 * self.fs {
                    return Err(CoreError::InvalidParameter {
                        name: "notch fs",
                        allowed: "the adaptive notch must run at the control rate fs",
                        value: cfg.fs,
                    });
                }
                crate::notch::AdaptiveNotch::new(cfg)?;
            }
            NotchMode::Cascade(cfg) => {
                if (cfg.fs() - self.fs).abs() > 1e-9 * self.fs {
                    return Err(CoreError::InvalidParameter {
                        name: "notch fs",
                        allowed: "the adaptive cascade must run at the control rate fs",
                        value: cfg.fs(),
                    });
                }
                crate::notch::AdaptiveNotchCascade::new(cfg)?;
            }
        }
        Ok(())
    }
}
