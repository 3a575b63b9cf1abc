//! A cascade of adaptive notches tracking several modes at once (docs/theory.md §6.4.2,
//! Eq. 6.4.2–6.4.7).

use core::f64::consts::PI;

use super::adaptive::{AdaptiveNotch, AdaptiveNotchConfig};
use crate::error::{CoreError, CoreResult};

/// Default lower end of every section's tracking band, relative to the lowest initial centre:
/// f_min = `BAND_BELOW`·min f0 (an octave below, Eq. 6.4.7).
pub const BAND_BELOW: f64 = 0.5;
/// Default upper end of every section's tracking band, relative to the highest initial centre:
/// f_max = min(`BAND_ABOVE`·max f0, fs/2) (an octave above, Eq. 6.4.7).
pub const BAND_ABOVE: f64 = 2.0;

/// The default tracking band (f_min, f_max) in Hz of a cascade started at the centres `f0`
/// (Eq. 6.4.7): an octave below the lowest to an octave above the highest, at most fs/2.
/// Returns (0, fs/2) for an empty slice.
pub fn default_band(fs: f64, f0: &[f64]) -> (f64, f64) {
    let nyquist = 0.5 * fs;
    if f0.is_empty() {
        return (0.0, nyquist);
    }
    let lo = f0.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = f0.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    ((BAND_BELOW * lo).max(0.0), (BAND_ABOVE * hi).min(nyquist))
}

/// The default minimum separation in Hz of a cascade's centres (Eq. 6.4.7): the largest −3 dB
/// width of its sections (0 for no sections).
pub fn default_min_separation(sections: &[AdaptiveNotchConfig]) -> f64 {
    sections.iter().map(|s| s.bandwidth).fold(0.0, f64::max)
}

/// Configuration of an [`AdaptiveNotchCascade`] of up to `N` sections: one
/// [`AdaptiveNotchConfig`] per section (all at the same fs) and the minimum separation of the
/// centres. Always valid: the constructors check every field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotchCascadeConfig<const N: usize> {
    sections: [AdaptiveNotchConfig; N],
    len: usize,
    min_separation: f64,
}

impl<const N: usize> NotchCascadeConfig<N> {
    /// Sections started at the centres `f0` (Hz, 1 ≤ len ≤ N, any order, equal values allowed),
    /// each with the defaults of [`AdaptiveNotchConfig::new`] and the −3 dB width `bandwidth`,
    /// except the tracking band, [`default_band`] (an octave below the lowest to an octave above
    /// the highest centre); minimum separation = `bandwidth`, [`default_min_separation`] (Eq. 6.4.7).
    pub fn new(fs: f64, f0: &[f64], bandwidth: f64) -> CoreResult<Self> {
        if f0.is_empty() || f0.len() > N {
            return Err(CoreError::InvalidInput {
                name: "f0",
                reason: "a cascade needs 1 to N initial centres (N: its capacity)",
            });
        }
        let (f_min, f_max) = default_band(fs, f0);
        let mut sections = [AdaptiveNotchConfig::new(fs, f0[0], bandwidth); N];
        for (s, &f) in sections.iter_mut().zip(f0) {
            *s = AdaptiveNotchConfig {
                f_min,
                f_max,
                ..AdaptiveNotchConfig::new(fs, f, bandwidth)
            };
        }
        Self::from_sections(&sections[..f0.len()], bandwidth)
    }

    /// Sections configured one by one (1 ≤ len ≤ N, all at the same fs) and the minimum
    /// separation of their centres in Hz, 0 ≤ `min_separation` < fs/2 (0: deflation only).
    pub fn from_sections(
        sections: &[AdaptiveNotchConfig],
        min_separation: f64,
    ) -> CoreResult<Self> {
        if sections.is_empty() || sections.len() > N {
            return Err(CoreError::InvalidInput {
                name: "sections",
                reason: "a cascade needs 1 to N sections (N: its capacity)",
            });
        }
        for s in sections {
            AdaptiveNotch::new(*s)?;
            if s.fs != sections[0].fs {
                return Err(CoreError::InvalidParameter {
                    name: "fs",
                    allowed: "the same sample rate for every section of a cascade",
                    value: s.fs,
                });
            }
        }
        let nyquist = 0.5 * sections[0].fs;
        if !(min_separation >= 0.0 && min_separation < nyquist) {
            return Err(CoreError::InvalidParameter {
                name: "min_separation",
                allowed: "0 <= min_separation < fs/2",
                value: min_separation,
            });
        }
        let mut all = [sections[0]; N];
        all[..sections.len()].copy_from_slice(sections);
        Ok(Self {
            sections: all,
            len: sections.len(),
            min_separation,
        })
    }

    /// The configurations of the sections, in cascade order.
    #[inline]
    pub fn sections(&self) -> &[AdaptiveNotchConfig] {
        &self.sections[..self.len]
    }

    /// Minimum separation of the centres in Hz.
    #[inline]
    pub fn min_separation(&self) -> f64 {
        self.min_separation
    }

    /// Sample rate in Hz.
    #[inline]
    pub fn fs(&self) -> f64 {
        self.sections[0].fs
    }
}

/// The excluded interval of α around a centre α_j: the α of (θ_j − γ, θ_j + γ), θ = arccos(−α)
/// (Eq. 6.4.4); an end beyond DC or Nyquist is infinite.
#[inline]
fn zone(alpha: f64, cos_g: f64, sin_g: f64) -> (f64, f64) {
    let s = libm::sqrt((1.0 - alpha * alpha).max(0.0));
    let lo = if alpha > -cos_g {
        alpha * cos_g - s * sin_g
    } else {
        f64::NEG_INFINITY
    };
    let hi = if alpha < cos_g {
        alpha * cos_g + s * sin_g
    } else {
        f64::INFINITY
    };
    (lo, hi)
}

/// The centre applied for the estimate `a` (Eq. 6.4.5): `a` itself outside every zone; else the
/// nearer end of the union of the zones that contains it, or the farther end if the nearer is
/// outside the band [lo, hi], or `keep` if both are.
#[inline]
fn project(a: f64, zones: &[(f64, f64)], band: (f64, f64), keep: f64) -> f64 {
    let (mut lo, mut hi) = (a, a);
    // grow the open interval (lo, hi) by every zone that overlaps it; each zone joins at most
    // once, so this ends after at most zones.len() + 1 passes
    let mut grown = true;
    while grown {
        grown = false;
        for &(zl, zh) in zones {
            if zl < hi && zh > lo && (zl < lo || zh > hi) {
                lo = lo.min(zl);
                hi = hi.max(zh);
                grown = true;
            }
        }
    }
    if lo == a && hi == a {
        return a;
    }
    let (near, far) = if a - lo < hi - a { (lo, hi) } else { (hi, lo) };
    let inside = |v: f64| v >= band.0 && v <= band.1;
    if inside(near) {
        near
    } else if inside(far) {
        far
    } else {
        keep
    }
}

/// A cascade of up to `N` adaptive notches (capacity `N`, `len()` of them in use; fixed size,
/// `no_std`, allocation-free), each tracking its own mode (docs/theory.md §6.4.2).
///
/// Per accepted sample n, sections k = 1 … len in order (Eq. 6.4.2–6.4.5):
/// ```text
/// x₁(n) = x(n),  x_{k+1}(n) = y_k(n)              deflation: section k estimates on, and
///                                                  filters, the output of sections 1 … k−1
/// α̃_k(n) = clamp(α̃_k(n−1) − ψ̃_k·ẽ_k / R_k(n), band_k)
///                                                  the FRLS step of AdaptiveNotch on x_k, from
///                                                  the section's own estimate α̃_k
/// Z_j = (α(θ_j − γ), α(θ_j + γ)),  θ_j = arccos(−α_j(n)),  γ = 2π·min_separation/fs
///                                                  zones around the centres already applied
/// α_k(n) = α̃_k(n) outside every Z_j (j < k); else the nearer end of the union of zones
///          containing it (the farther if the nearer is outside band_k; α_k(n−1) if both are)
/// y_k(n) = (1+β_k)/2 · (d_k(n) + α_k(n)·φ_k(n))    the section notched with the applied α_k
/// ```
/// * Sign convention as in [`AdaptiveNotch`]: α = −cos(ω₀T), the centres are applied in α, the
///   zones are symmetric in the angle θ = ω₀T (a separation in Hz).
/// * No two sections on one mode: section k never sees the modes the earlier sections remove
///   (a notched mode leaves a hole in x_k, which repels its estimate), and its applied centre
///   stays at least `min_separation` from every earlier section's centre whenever its band
///   leaves room. The estimate α̃_k moves freely through a zone, so a section can pass an
///   earlier one on its way to its own mode (its centre jumps across the zone).
/// * Stable for every accepted setting: every applied α_k lies in its band, so |α_k| ≤
///   ALPHA_MAX and |β_k| < 1.
/// * One section is exactly an [`AdaptiveNotch`], bit for bit.
/// * Non-finite input follows the module policy: every section passes it through and counts it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveNotchCascade<const N: usize> {
    cfg: NotchCascadeConfig<N>,
    sections: [AdaptiveNotch; N],
    /// α̃_k, the estimates before the separation rule
    estimate: [f64; N],
    /// cos γ, sin γ of the separation angle
    cos_g: f64,
    sin_g: f64,
}

impl<const N: usize> AdaptiveNotchCascade<N> {
    /// The sections of `cfg`, each at its f0, the centres placed by the separation rule in
    /// cascade order (two equal f0: the second starts at f0 + min_separation, or below if that
    /// leaves its band).
    pub fn new(cfg: NotchCascadeConfig<N>) -> CoreResult<Self> {
        let first = AdaptiveNotch::new(cfg.sections[0])?;
        let mut sections = [first; N];
        for (s, c) in sections.iter_mut().zip(cfg.sections()) {
            *s = AdaptiveNotch::new(*c)?;
        }
        let g = 2.0 * PI * cfg.min_separation / cfg.fs();
        let mut me = Self {
            cfg,
            sections,
            estimate: [0.0; N],
            cos_g: libm::cos(g),
            sin_g: libm::sin(g),
        };
        me.place();
        Ok(me)
    }

    /// Start every estimate at its section's current α and apply the separation rule in order.
    fn place(&mut self) {
        let mut zones = [(0.0, 0.0); N];
        for k in 0..self.cfg.len {
            let s = &mut self.sections[k];
            let a = s.coefficients().alpha();
            self.estimate[k] = a;
            if self.cfg.min_separation > 0.0 {
                s.set_alpha(project(a, &zones[..k], s.alpha_band(), a));
            }
            zones[k] = zone(s.coefficients().alpha(), self.cos_g, self.sin_g);
        }
    }

    /// One sample through every section (see the type's recurrence); returns the output of the
    /// last section.
    #[inline]
    pub fn update(&mut self, x: f64) -> f64 {
        if !(self.cfg.min_separation > 0.0) {
            return self.update_deflation_only(x);
        }
        let mut zones = [(0.0, 0.0); N];
        let mut y = x;
        for k in 0..self.cfg.len {
            let s = &mut self.sections[k];
            let band = s.alpha_band();
            let keep = s.coefficients().alpha();
            let zk = &zones[..k];
            let (out, est, stepped) = s.step(y, self.estimate[k], |a| project(a, zk, band, keep));
            if !stepped {
                // sample skipped by this section: its centre still obeys the earlier ones
                s.set_alpha(project(est, zk, band, keep));
            }
            self.estimate[k] = est;
            zones[k] = zone(s.coefficients().alpha(), self.cos_g, self.sin_g);
            y = out;
        }
        y
    }

    /// min_separation = 0: the sections in series, each an [`AdaptiveNotch`].
    #[inline]
    fn update_deflation_only(&mut self, x: f64) -> f64 {
        let mut y = x;
        for s in &mut self.sections[..self.cfg.len] {
            y = s.update(y);
        }
        y
    }

    /// Run [`update`](Self::update) over a block. Lengths must match.
    pub fn process_block(&mut self, input: &[f64], output: &mut [f64]) -> CoreResult<()> {
        super::check_block(input, output)?;
        for (y, &x) in output.iter_mut().zip(input) {
            *y = self.update(x);
        }
        Ok(())
    }

    /// As [`process_block`](Self::process_block), also writing the applied α of every section
    /// after each sample into `alpha`, sample-major: `alpha[i·len + k]` is section k after
    /// sample i (`alpha.len() == input.len()·len()`).
    pub fn process_block_recording(
        &mut self,
        input: &[f64],
        output: &mut [f64],
        alpha: &mut [f64],
    ) -> CoreResult<()> {
        let n = self.cfg.len;
        if input.len() != output.len() || Some(alpha.len()) != input.len().checked_mul(n) {
            return Err(CoreError::InvalidInput {
                name: "output",
                reason: "output must have the length of input and alpha len() times it",
            });
        }
        for ((y, a), &x) in output.iter_mut().zip(alpha.chunks_exact_mut(n)).zip(input) {
            *y = self.update(x);
            for (ak, s) in a.iter_mut().zip(&self.sections[..n]) {
                *ak = s.coefficients().alpha();
            }
        }
        Ok(())
    }

    /// Number of sections in use.
    #[inline]
    pub fn len(&self) -> usize {
        self.cfg.len
    }

    /// Always false: a cascade has at least one section.
    #[inline]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The sections in cascade order (frequency, coefficients, covariance, level, counters).
    #[inline]
    pub fn sections(&self) -> &[AdaptiveNotch] {
        &self.sections[..self.cfg.len]
    }

    /// The estimate α̃ of every section before the separation rule (Eq. 6.4.3).
    #[inline]
    pub fn estimates(&self) -> &[f64] {
        &self.estimate[..self.cfg.len]
    }

    /// Write the current centre of every section in Hz into `f` (`f.len() == len()`).
    pub fn frequencies(&self, f: &mut [f64]) -> CoreResult<()> {
        if f.len() != self.cfg.len {
            return Err(CoreError::InvalidInput {
                name: "f",
                reason: "one frequency per section",
            });
        }
        for (fk, s) in f.iter_mut().zip(self.sections()) {
            *fk = s.frequency();
        }
        Ok(())
    }

    /// The configuration this cascade was built with.
    #[inline]
    pub fn config(&self) -> &NotchCascadeConfig<N> {
        &self.cfg
    }

    /// Back to the state right after construction.
    pub fn reset(&mut self) {
        for s in &mut self.sections[..self.cfg.len] {
            s.reset();
        }
        self.place();
    }

    /// Move the sections to the centres `f0` (Hz, one per section, each in its band) and restart
    /// their estimators there, as [`AdaptiveNotch::retune`]; the separation rule places them.
    /// On error nothing changes.
    pub fn retune(&mut self, f0: &[f64]) -> CoreResult<()> {
        if f0.len() != self.cfg.len {
            return Err(CoreError::InvalidInput {
                name: "f0",
                reason: "one centre per section",
            });
        }
        let mut next = self.sections;
        for (s, &f) in next.iter_mut().zip(f0) {
            s.retune(f)?;
        }
        self.sections = next;
        self.place();
        Ok(())
    }
}
