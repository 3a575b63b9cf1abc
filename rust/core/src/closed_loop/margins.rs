//! Stability margins of the sampled loop broken at the actuator command (see [`super::open_loop`]).
//!
//! With the open loop `L(e^{jωT})` and negative unit feedback:
//!
//! * **gain crossover** `|L| = 1`: phase margin `PM = ((arg L + 180°) mod 360°) − 180°` wrapped
//!   into [−180°, 180°) (python-control's convention), delay margin `PM/(2π f_c)` [s];
//! * **phase crossover** `Im L = 0, Re L < 0`: gain margin `GM = −20·log10|L|` [dB];
//! * the **rigid band** is `f < rigid_band_fraction · f₁` (f₁ the lowest elastic frequency at the
//!   P0); its upper gain margin is the smallest positive GM (the gain increase the loop tolerates),
//!   its lower gain margin the negative GM closest to 0 dB (the gain reduction an aerodynamically
//!   unstable airframe tolerates), its phase margin the PM of least magnitude;
//! * each **bending mode** owns the cell of the Nyquist band around its (aliased) frequency between
//!   the geometric means with its neighbours. In its cell: the peak gain and its phase; the GM of
//!   least magnitude over its phase crossovers and the PM of least magnitude over its gain
//!   crossovers (both signed; they pass through zero where the mode's locus passes through −1,
//!   i.e. where its closed-loop pole crosses the unit circle). A mode whose peak stays below 0 dB is
//!   **gain-stabilised** with the margin `−peak` [dB]; otherwise it is **phase-stabilised** with the
//!   margin PM [deg] (signed: its sign tells on which side of −180° the locus passes the critical
//!   gain, |PM| is the distance judged by the criterion). The criteria (defaults 6 dB / 30° rigid,
//!   6 dB / 30° bending) are configurable.
//!
//! Crossings are located on a logarithmic grid refined around every mode, then bisected to a
//! relative frequency tolerance of 1e-13.

// dense index loops over small matrices read as the equations they implement
#![allow(clippy::needless_range_loop)]

use faer::Mat;
use nalgebra::Complex;

use super::config::LoopConfig;
use super::elastic::ElasticModel;
use super::open_loop::{open_loop, open_loop_transfer, FrequencyResponse, LoopTransfer};
use super::plant::Airframe;
use crate::error::{check_open, CoreError, CoreResult};

/// The criteria a margin is judged by, and the rigid-band split.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarginCriteria {
    /// required rigid gain margin, upper and lower [dB]
    pub rigid_gain_db: f64,
    /// required rigid phase margin [deg]
    pub rigid_phase_deg: f64,
    /// a gain-stabilised bending mode needs its peak this far below 0 dB [dB]
    pub bending_gain_db: f64,
    /// a phase-stabilised bending mode needs this phase margin [deg]
    pub bending_phase_deg: f64,
    /// the rigid band ends at this fraction of the lowest elastic frequency
    pub rigid_band_fraction: f64,
}

/// The usual criteria: rigid 6 dB and 30°, bending gain-stabilised by 6 dB or phase-stabilised by
/// 30°, the rigid band below half the lowest elastic frequency.
pub const DEFAULT_CRITERIA: MarginCriteria = MarginCriteria {
    rigid_gain_db: 6.0,
    rigid_phase_deg: 30.0,
    bending_gain_db: 6.0,
    bending_phase_deg: 30.0,
    rigid_band_fraction: 0.5,
};

impl Default for MarginCriteria {
    fn default() -> Self {
        DEFAULT_CRITERIA
    }
}

impl MarginCriteria {
    /// Checks every field.
    pub fn validate(&self) -> CoreResult<()> {
        check_open(
            "rigid_gain_db",
            self.rigid_gain_db,
            -f64::MIN_POSITIVE,
            200.0,
            "0 <= rigid_gain_db < 200 dB",
        )?;
        check_open(
            "rigid_phase_deg",
            self.rigid_phase_deg,
            -f64::MIN_POSITIVE,
            180.0,
            "0 <= rigid_phase_deg < 180 deg",
        )?;
        check_open(
            "bending_gain_db",
            self.bending_gain_db,
            -f64::MIN_POSITIVE,
            200.0,
            "0 <= bending_gain_db < 200 dB",
        )?;
        check_open(
            "bending_phase_deg",
            self.bending_phase_deg,
            -f64::MIN_POSITIVE,
            180.0,
            "0 <= bending_phase_deg < 180 deg",
        )?;
        check_open(
            "rigid_band_fraction",
            self.rigid_band_fraction,
            0.0,
            1.0,
            "0 < rigid_band_fraction < 1",
        )?;
        Ok(())
    }
}

/// The margins of one bending mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeMargin {
    /// open-loop elastic frequency [Hz] (damped, from the structural poles at this P0)
    pub frequency_hz: f64,
    /// where the mode appears in the sampled loop [Hz] (aliased into [0, fs/2])
    pub alias_hz: f64,
    /// frequency of the peak open-loop gain in the mode's cell [Hz]
    pub peak_frequency_hz: f64,
    /// peak open-loop gain [dB]
    pub peak_gain_db: f64,
    /// open-loop phase at the peak [deg], in (−180°, 180°]
    pub peak_phase_deg: f64,
    /// signed GM of least magnitude over the cell's phase crossovers [dB] (+inf: none)
    pub gain_margin_db: f64,
    /// signed PM of least magnitude over the cell's gain crossovers [deg] (+inf: none)
    pub phase_margin_deg: f64,
    /// `true`: phase-stabilised (peak ≥ 0 dB), `false`: gain-stabilised
    pub phase_stabilised: bool,
    /// −peak [dB] if gain-stabilised, the signed PM [deg] if phase-stabilised (|PM| is judged)
    pub margin: f64,
    /// the margin meets its criterion
    pub meets_criterion: bool,
}

/// The margins of the loop at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopMargins {
    /// every closed-loop eigenvalue inside the unit circle
    pub stable: bool,
    /// max |z| of the closed loop
    pub spectral_radius: f64,
    /// upper rigid gain margin [dB] (+inf: no phase crossover with |L| < 1 in the rigid band)
    pub gain_margin_db: f64,
    /// its frequency [Hz] (NaN: none)
    pub gain_margin_hz: f64,
    /// lower rigid gain margin [dB], ≤ 0 (−inf: none)
    pub lower_gain_margin_db: f64,
    /// its frequency [Hz] (NaN: none)
    pub lower_gain_margin_hz: f64,
    /// rigid phase margin [deg] (NaN: no gain crossover in the rigid band)
    pub phase_margin_deg: f64,
    /// the rigid gain crossover [Hz] (NaN: none)
    pub crossover_hz: f64,
    /// delay margin PM/(2π f_c) [s] (0 if PM ≤ 0, NaN without a crossover)
    pub delay_margin_s: f64,
    /// upper end of the rigid band [Hz]
    pub rigid_band_hz: f64,
    /// the rigid margins meet the criteria
    pub rigid_meets_criteria: bool,
    /// one entry per elastic mode, in the order of the elastic model's frequencies
    pub modes: Vec<ModeMargin>,
}

/// Open-loop elastic poles `(frequency [Hz], damping ratio)` of `[[0, I], [−K, −C]]`, one per
/// mode (the upper half plane, sorted by frequency; a real pole pair gives frequency 0).
pub fn elastic_modes(elastic: &ElasticModel) -> CoreResult<Vec<(f64, f64)>> {
    structural_modes(elastic.n_modes(), elastic.stiffness(), elastic.damping())
}

/// The poles `(frequency [Hz], damping ratio)` of `η̈ + C·η̇ + K·η = 0` (K, C row-major n×n), as
/// [`elastic_modes`].
pub fn structural_modes(n: usize, k: &[f64], c: &[f64]) -> CoreResult<Vec<(f64, f64)>> {
    let a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| {
        if i < n {
            f64::from(u8::from(j == n + i))
        } else if j < n {
            -k[(i - n) * n + j]
        } else {
            -c[(i - n) * n + j - n]
        }
    });
    let ev = a.eigenvalues().map_err(|_| CoreError::NoConvergence {
        what: "open-loop elastic eigenvalues",
    })?;
    let mut s: Vec<(f64, f64)> = ev.iter().map(|e| (e.re, e.im)).collect();
    // one per conjugate pair: the upper half plane, then the real ones paired by magnitude
    s.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut out: Vec<(f64, f64)> = s
        .iter()
        .filter(|(_, im)| *im > 0.0)
        .map(|&(re, im)| {
            let w = re.hypot(im);
            (im / (2.0 * core::f64::consts::PI), -re / w)
        })
        .collect();
    let real = s.iter().filter(|(_, im)| *im == 0.0).count();
    for _ in 0..real / 2 {
        out.push((0.0, f64::NAN));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out.truncate(n);
    Ok(out)
}

fn wrap_pm(l: Complex<f64>) -> f64 {
    let deg = l.im.atan2(l.re).to_degrees();
    (deg).rem_euclid(360.0) - 180.0
}

fn gain_db(l: Complex<f64>) -> f64 {
    20.0 * l.norm().log10()
}

/// The fast structured evaluation, or the state space when the modal form is not exact.
enum Evaluator {
    Modal(Box<LoopTransfer>),
    StateSpace(FrequencyResponse),
}

impl Evaluator {
    #[inline]
    fn at(&mut self, f: f64) -> Complex<f64> {
        match self {
            Evaluator::Modal(t) => t.at(f),
            Evaluator::StateSpace(r) => r.at(f),
        }
    }
}

/// Bisection of a sign change of `g` on [a, b] (g(a)·g(b) < 0).
fn bisect(
    fr: &mut Evaluator,
    mut a: f64,
    mut b: f64,
    g: impl Fn(Complex<f64>) -> f64,
) -> (f64, Complex<f64>) {
    let mut ga = g(fr.at(a));
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if (b - a) <= 1e-13 * m {
            break;
        }
        let gm = g(fr.at(m));
        if (gm < 0.0) == (ga < 0.0) {
            a = m;
            ga = gm;
        } else {
            b = m;
        }
    }
    let m = 0.5 * (a + b);
    (m, fr.at(m))
}

/// A located crossing.
#[derive(Debug, Clone, Copy)]
struct Crossing {
    f: f64,
    l: Complex<f64>,
}

/// Margins at one configuration: `cfg` around `airframe` (its `modes` are the bending modes
/// assessed), the notch frozen at `notch_frequency` (see [`open_loop`]).
pub fn margins(
    cfg: &LoopConfig,
    airframe: &Airframe,
    notch_frequency: Option<f64>,
    criteria: &MarginCriteria,
) -> CoreResult<LoopMargins> {
    margins_and_eigenvalues(cfg, airframe, notch_frequency, criteria).map(|(m, _)| m)
}

/// [`margins`] and the discrete closed-loop eigenvalues z (re, im) it computed on the way (the
/// same as [`super::analyse`]'s, from the same matrix), for callers that need both.
pub fn margins_and_eigenvalues(
    cfg: &LoopConfig,
    airframe: &Airframe,
    notch_frequency: Option<f64>,
    criteria: &MarginCriteria,
) -> CoreResult<(LoopMargins, Vec<(f64, f64)>)> {
    criteria.validate()?;
    let ol = open_loop(cfg, airframe, notch_frequency)?;
    let n = ol.dim;
    let m = ol.closed_loop_matrix();
    let mat = Mat::<f64>::from_fn(n, n, |i, j| m[i * n + j]);
    let ev = mat.eigenvalues().map_err(|_| CoreError::NoConvergence {
        what: "closed-loop eigenvalues",
    })?;
    let spectral_radius = ev.iter().map(|e| e.re.hypot(e.im)).fold(0.0, f64::max);
    let fs = cfg.fs;
    let nyq = 0.5 * fs;
    let modes = airframe.modes()?;
    let alias = |f: f64| {
        let r = f - fs * (f / fs).round();
        r.abs()
    };
    let f1 = modes
        .iter()
        .map(|(f, _)| *f)
        .filter(|f| *f > 0.0)
        .fold(f64::INFINITY, f64::min);
    let rigid_band = if f1.is_finite() {
        (criteria.rigid_band_fraction * f1).min(nyq * 0.999)
    } else {
        nyq * 0.999
    };
    // grid: log-spaced rigid and elastic bands, refined around every mode's alias
    let f_lo = 1e-6 * fs;
    let f_hi = nyq * (1.0 - 1e-9);
    let mut grid: Vec<f64> = Vec::with_capacity(3000);
    let log_span = |a: f64, b: f64, k: usize, out: &mut Vec<f64>| {
        let (la, lb) = (a.ln(), b.ln());
        for i in 0..=k {
            out.push((la + (lb - la) * i as f64 / k as f64).exp());
        }
    };
    log_span(f_lo, rigid_band, 500, &mut grid);
    log_span(rigid_band, f_hi, 1200, &mut grid);
    for &(f, z) in &modes {
        if f > 0.0 {
            let fa = alias(f);
            let half = (12.0 * z.max(2e-4) * f).min(0.3 * fa);
            for i in 0..=48 {
                let v = fa - half + 2.0 * half * i as f64 / 48.0;
                if v > f_lo && v < f_hi {
                    grid.push(v);
                }
            }
        }
    }
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let mut check = ol.response();
    let mut fr = match open_loop_transfer(cfg, airframe, notch_frequency, &mut check)? {
        Some(t) => Evaluator::Modal(Box::new(t)),
        None => Evaluator::StateSpace(check),
    };
    let vals: Vec<Complex<f64>> = grid.iter().map(|&f| fr.at(f)).collect();
    let mut gain_x = Vec::new();
    let mut phase_x = Vec::new();
    for i in 1..grid.len() {
        let (l0, l1) = (vals[i - 1], vals[i]);
        if !(l0.re.is_finite() && l0.im.is_finite() && l1.re.is_finite() && l1.im.is_finite()) {
            continue;
        }
        let (g0, g1) = (l0.norm_sqr() - 1.0, l1.norm_sqr() - 1.0);
        if (g0 < 0.0) != (g1 < 0.0) {
            let (f, l) = bisect(&mut fr, grid[i - 1], grid[i], |l| l.norm_sqr() - 1.0);
            gain_x.push(Crossing { f, l });
        }
        if (l0.im < 0.0) != (l1.im < 0.0) && (l0.re < 0.0 || l1.re < 0.0) {
            let (f, l) = bisect(&mut fr, grid[i - 1], grid[i], |l| l.im);
            if l.re < 0.0 {
                phase_x.push(Crossing { f, l });
            }
        }
    }
    // rigid band
    let mut pm = f64::NAN;
    let mut fc = f64::NAN;
    for c in gain_x.iter().filter(|c| c.f < rigid_band) {
        let v = wrap_pm(c.l);
        if pm.is_nan() || v.abs() < pm.abs() {
            pm = v;
            fc = c.f;
        }
    }
    let (mut gm_up, mut f_up) = (f64::INFINITY, f64::NAN);
    let (mut gm_lo, mut f_lo_gm) = (f64::NEG_INFINITY, f64::NAN);
    for c in phase_x.iter().filter(|c| c.f < rigid_band) {
        let v = -gain_db(c.l);
        if v >= 0.0 && v < gm_up {
            gm_up = v;
            f_up = c.f;
        }
        if v < 0.0 && v > gm_lo {
            gm_lo = v;
            f_lo_gm = c.f;
        }
    }
    let delay_margin_s = if pm.is_nan() {
        f64::NAN
    } else {
        (pm.max(0.0)).to_radians() / (2.0 * core::f64::consts::PI * fc)
    };
    let rigid_meets_criteria = pm >= criteria.rigid_phase_deg
        && gm_up >= criteria.rigid_gain_db
        && gm_lo <= -criteria.rigid_gain_db;
    // bending cells
    let mut order: Vec<(usize, f64)> = modes
        .iter()
        .enumerate()
        .filter(|(_, (f, _))| *f > 0.0 && alias(*f) > rigid_band)
        .map(|(i, (f, _))| (i, alias(*f)))
        .collect();
    order.sort_by(|a, b| a.1.total_cmp(&b.1));
    let nan_mode = |f: f64| ModeMargin {
        frequency_hz: f,
        alias_hz: if f > 0.0 { alias(f) } else { f64::NAN },
        peak_frequency_hz: f64::NAN,
        peak_gain_db: f64::NAN,
        peak_phase_deg: f64::NAN,
        gain_margin_db: f64::NAN,
        phase_margin_deg: f64::NAN,
        phase_stabilised: false,
        margin: f64::NAN,
        meets_criterion: false,
    };
    let mut out_modes: Vec<ModeMargin> = modes.iter().map(|(f, _)| nan_mode(*f)).collect();
    for (k, &(idx, fa)) in order.iter().enumerate() {
        let lo = if k == 0 {
            rigid_band
        } else {
            (order[k - 1].1 * fa).sqrt()
        };
        let hi = if k + 1 == order.len() {
            nyq
        } else {
            (order[k + 1].1 * fa).sqrt()
        };
        // peak on the grid, refined by golden section between its neighbours
        let mut best = usize::MAX;
        for (i, &f) in grid.iter().enumerate() {
            if f >= lo
                && f < hi
                && vals[i].norm().is_finite()
                && (best == usize::MAX || vals[i].norm() > vals[best].norm())
            {
                best = i;
            }
        }
        if best == usize::MAX {
            continue;
        }
        let (mut a, mut b) = (
            grid[best.saturating_sub(1)].max(lo),
            grid[(best + 1).min(grid.len() - 1)].min(hi),
        );
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..60 {
            if b - a <= 1e-12 * b {
                break;
            }
            let x1 = b - phi * (b - a);
            let x2 = a + phi * (b - a);
            if fr.at(x1).norm() > fr.at(x2).norm() {
                b = x2;
            } else {
                a = x1;
            }
        }
        let fp = 0.5 * (a + b);
        let mut lp = fr.at(fp);
        let mut fpk = fp;
        if vals[best].norm() > lp.norm() {
            lp = vals[best];
            fpk = grid[best];
        }
        let peak_gain_db = gain_db(lp);
        let peak_phase_deg = lp.im.atan2(lp.re).to_degrees();
        let mut gm = f64::INFINITY;
        for c in phase_x.iter().filter(|c| c.f >= lo && c.f < hi) {
            let v = -gain_db(c.l);
            if v.abs() < gm.abs() {
                gm = v;
            }
        }
        let mut pmm = f64::INFINITY;
        for c in gain_x.iter().filter(|c| c.f >= lo && c.f < hi) {
            let v = wrap_pm(c.l);
            if v.abs() < pmm.abs() {
                pmm = v;
            }
        }
        let phase_stabilised = peak_gain_db >= 0.0;
        let (margin, meets) = if phase_stabilised {
            (pmm, pmm >= criteria.bending_phase_deg)
        } else {
            (-peak_gain_db, -peak_gain_db >= criteria.bending_gain_db)
        };
        out_modes[idx] = ModeMargin {
            frequency_hz: modes[idx].0,
            alias_hz: fa,
            peak_frequency_hz: fpk,
            peak_gain_db,
            peak_phase_deg,
            gain_margin_db: gm,
            phase_margin_deg: pmm,
            phase_stabilised,
            margin,
            meets_criterion: meets,
        };
    }
    let z = ev.iter().map(|e| (e.re, e.im)).collect();
    let m = LoopMargins {
        stable: spectral_radius < 1.0,
        spectral_radius,
        gain_margin_db: gm_up,
        gain_margin_hz: f_up,
        lower_gain_margin_db: gm_lo,
        lower_gain_margin_hz: f_lo_gm,
        phase_margin_deg: pm,
        crossover_hz: fc,
        delay_margin_s,
        rigid_band_hz: rigid_band,
        rigid_meets_criteria,
        modes: out_modes,
    };
    Ok((m, z))
}

/// [`margins`] for many airframes (one per operating point) and notch frequencies, in parallel
/// on the process's pool ([`crate::parallel`]: safe in a child started by `fork`).
pub fn margins_batch(
    cfg: &LoopConfig,
    airframes: &[Airframe],
    notch_frequency: &[Option<f64>],
    criteria: &MarginCriteria,
) -> CoreResult<Vec<LoopMargins>> {
    let never = crate::parallel::Cancel::never();
    margins_batch_until(cfg, airframes, notch_frequency, criteria, never)
}

/// [`margins_batch`] that stops when `cancel` is set: no operating point starts after it, and
/// the batch is [`CoreError::Interrupted`].
pub fn margins_batch_until(
    cfg: &LoopConfig,
    airframes: &[Airframe],
    notch_frequency: &[Option<f64>],
    criteria: &MarginCriteria,
    cancel: &crate::parallel::Cancel,
) -> CoreResult<Vec<LoopMargins>> {
    if notch_frequency.len() != airframes.len() {
        return Err(CoreError::InvalidInput {
            name: "notch_frequency",
            reason: "one notch frequency (or None) per airframe",
        });
    }
    if airframes.len() > super::defaults::MAX_BATCH {
        return Err(CoreError::InvalidParameter {
            name: "p0s",
            allowed: "at most 100000 values per call",
            value: airframes.len() as f64,
        });
    }
    let jobs: Vec<(&Airframe, Option<f64>)> = airframes
        .iter()
        .zip(notch_frequency.iter().copied())
        .collect();
    crate::parallel::map_results_until(&jobs, cancel, |(a, nf)| margins(cfg, a, *nf, criteria))
        .into_iter()
        .collect()
}

/// The open-loop frequency response at the frequencies `f_hz` [Hz] (the structured evaluation of
/// [`open_loop_transfer`], or the state space when that check fails).
pub fn frequency_response(
    cfg: &LoopConfig,
    airframe: &Airframe,
    notch_frequency: Option<f64>,
    f_hz: &[f64],
) -> CoreResult<Vec<Complex<f64>>> {
    if f_hz.iter().any(|f| !(f.is_finite() && *f >= 0.0)) {
        return Err(CoreError::InvalidInput {
            name: "frequencies",
            reason: "frequencies must be finite and >= 0 Hz",
        });
    }
    let ol = open_loop(cfg, airframe, notch_frequency)?;
    let mut check = ol.response();
    let mut fr = match open_loop_transfer(cfg, airframe, notch_frequency, &mut check)? {
        Some(t) => Evaluator::Modal(Box::new(t)),
        None => Evaluator::StateSpace(check),
    };
    Ok(f_hz.iter().map(|&f| fr.at(f)).collect())
}
