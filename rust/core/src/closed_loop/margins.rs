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
//! `L` is the structured transfer of the loop without notch ([`LoopTransfer`], checked against
//! that loop's state space) times the notch biquad, or the state space of the whole loop where
//! the structured form is not exact. Crossings are located on a logarithmic grid refined around
//! every mode, then bisected to a relative frequency tolerance of 1e-13. [`RigidMarginSearch`] gives the rigid margins alone
//! (the grid up to the rigid band) for several notch settings of one loop, sharing the loop's
//! response without notch.

// dense index loops over small matrices read as the equations they implement
#![allow(clippy::needless_range_loop)]

use faer::Mat;
use nalgebra::Complex;

use super::config::{LoopConfig, NotchMode};
use super::elastic::ElasticModel;
use super::open_loop::{open_loop, open_loop_transfer, FrequencyResponse, LoopTransfer, OpenLoop};
use super::plant::Airframe;
use crate::error::{check_open, CoreError, CoreResult};
use crate::notch::NotchCoefficients;
use crate::pitch::Biquad;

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
    /// the rigid margins (gain, phase, delay, the rigid band and the criteria)
    pub rigid: RigidMargins,
    /// one entry per elastic mode, in the order of the elastic model's frequencies
    pub modes: Vec<ModeMargin>,
}

/// Open-loop elastic poles `(frequency [Hz], damping ratio)` of `[[0, I], [−K, −C]]`, one per
/// mode (the upper half plane, sorted by frequency; a real pole pair gives frequency 0).
pub fn elastic_modes(elastic: &ElasticModel) -> CoreResult<Vec<(f64, f64)>> {
    structural_modes(elastic.n_modes(), elastic.stiffness(), elastic.damping())
}

/// Open-loop elastic poles `(re, im)` of `[[0, I], [−K, −C]]` (K, C row-major n×n), every one.
pub fn structural_poles(n: usize, k: &[f64], c: &[f64]) -> CoreResult<Vec<(f64, f64)>> {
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
    Ok(ev.iter().map(|e| (e.re, e.im)).collect())
}

/// The modes `(frequency [Hz], damping ratio)` of the `2n` structural poles `poles` (re, im), as
/// [`structural_modes`].
pub fn modes_of_poles(n: usize, poles: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut s = poles.to_vec();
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
    out
}

/// The poles `(frequency [Hz], damping ratio)` of `η̈ + C·η̇ + K·η = 0` (K, C row-major n×n), as
/// [`elastic_modes`].
pub fn structural_modes(n: usize, k: &[f64], c: &[f64]) -> CoreResult<Vec<(f64, f64)>> {
    Ok(modes_of_poles(n, &structural_poles(n, k, c)?))
}

fn wrap_pm(l: Complex<f64>) -> f64 {
    let deg = l.im.atan2(l.re).to_degrees();
    (deg).rem_euclid(360.0) - 180.0
}

fn gain_db(l: Complex<f64>) -> f64 {
    20.0 * l.norm().log10()
}

/// `(b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²)` at `z⁻¹ = zi`, in the order of operations of
/// [`LoopTransfer::at`].
#[inline]
fn biquad_at(bq: &Biquad, zi: Complex<f64>) -> Complex<f64> {
    let num = zi * (zi * bq.b[2] + bq.b[1]) + bq.b[0];
    let den = zi * (zi * bq.a[1] + bq.a[0]) + 1.0;
    num / den
}

/// How `L` is evaluated: the structured transfer of the loop without notch ([`LoopTransfer`],
/// checked against that loop's state space) times the notch's biquad, or the state space of the
/// whole loop where the structured form is not exact (see [`evaluator`]).
enum Evaluator<'a> {
    Structured {
        base: Base<'a>,
        notch: Option<Biquad>,
        period: f64,
    },
    StateSpace(FrequencyResponse),
}

/// The structured transfer without notch, owned or shared by a [`RigidMarginSearch`].
enum Base<'a> {
    Owned(Box<LoopTransfer>),
    Shared(&'a LoopTransfer),
}

impl Base<'_> {
    #[inline]
    fn at(&self, f: f64) -> Complex<f64> {
        match self {
            Base::Owned(t) => t.at(f),
            Base::Shared(t) => t.at(f),
        }
    }
}

impl Evaluator<'_> {
    #[inline]
    fn at(&mut self, f: f64) -> Complex<f64> {
        match self {
            Evaluator::Structured {
                base,
                notch,
                period,
            } => match notch {
                None => base.at(f),
                Some(n) => base.at(f) * notch_factor(n, f, *period),
            },
            Evaluator::StateSpace(r) => r.at(f),
        }
    }
}

/// The notch biquad's response at `f` [Hz] (sample period `period` [s]).
#[inline]
fn notch_factor(notch: &Biquad, f: f64, period: f64) -> Complex<f64> {
    let w = 2.0 * core::f64::consts::PI * f * period;
    biquad_at(notch, Complex::new(w.cos(), -w.sin()))
}

/// Bisection of a sign change of `g` on [a, b] (g(a)·g(b) < 0).
fn bisect(
    fr: &mut Evaluator<'_>,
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

/// The closed-loop eigenvalues z (re, im) of the open loop `ol` closed by negative unit feedback.
fn closed_loop_eigenvalues(ol: &OpenLoop) -> CoreResult<Vec<(f64, f64)>> {
    let n = ol.dim;
    let m = ol.closed_loop_matrix();
    let mat = Mat::<f64>::from_fn(n, n, |i, j| m[i * n + j]);
    let ev = mat.eigenvalues().map_err(|_| CoreError::NoConvergence {
        what: "closed-loop eigenvalues",
    })?;
    Ok(ev.iter().map(|e| (e.re, e.im)).collect())
}

/// `|f − fs·round(f/fs)|`: where a mode at `f` appears in the sampled loop [Hz].
fn alias(f: f64, fs: f64) -> f64 {
    let r = f - fs * (f / fs).round();
    r.abs()
}

/// The upper end of the rigid band [Hz]: `rigid_band_fraction · f₁` (at most 0.999·fs/2).
fn rigid_band_of(fs: f64, modes: &[(f64, f64)], criteria: &MarginCriteria) -> f64 {
    let nyq = 0.5 * fs;
    let f1 = modes
        .iter()
        .map(|(f, _)| *f)
        .filter(|f| *f > 0.0)
        .fold(f64::INFINITY, f64::min);
    if f1.is_finite() {
        (criteria.rigid_band_fraction * f1).min(nyq * 0.999)
    } else {
        nyq * 0.999
    }
}

/// The grid of the crossing search: log-spaced rigid (501 points) and elastic (1201) bands,
/// refined around every mode's alias (49 points each), sorted, without repeats. `rigid_only`:
/// the same grid up to and including its first point at or above `rigid_band` (every interval
/// in which a rigid crossing can lie, so that the rigid margins are those of the whole grid).
fn margin_grid(fs: f64, modes: &[(f64, f64)], rigid_band: f64, rigid_only: bool) -> Vec<f64> {
    let nyq = 0.5 * fs;
    let f_lo = 1e-6 * fs;
    let f_hi = nyq * (1.0 - 1e-9);
    let mut grid: Vec<f64> = Vec::with_capacity(if rigid_only { 1000 } else { 3000 });
    let log_span = |a: f64, b: f64, k: usize, upto: usize, out: &mut Vec<f64>| {
        let (la, lb) = (a.ln(), b.ln());
        for i in 0..=k.min(upto) {
            out.push((la + (lb - la) * i as f64 / k as f64).exp());
        }
    };
    log_span(f_lo, rigid_band, 500, 500, &mut grid);
    // the elastic band's first two points: the only ones that may be the first at or above
    // `rigid_band` (its first is `rigid_band` to round-off)
    log_span(
        rigid_band,
        f_hi,
        1200,
        if rigid_only { 1 } else { 1200 },
        &mut grid,
    );
    for &(f, z) in modes {
        if f > 0.0 {
            let fa = alias(f, fs);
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
    if rigid_only {
        if let Some(k) = grid.iter().position(|&f| f >= rigid_band) {
            grid.truncate(k + 1);
        }
    }
    grid
}

/// The gain (|L| = 1) and phase (Im L = 0, Re L < 0) crossings between neighbours of `grid`
/// (`vals` = L on it), bisected on `fr`.
fn crossings(
    fr: &mut Evaluator<'_>,
    grid: &[f64],
    vals: &[Complex<f64>],
) -> (Vec<Crossing>, Vec<Crossing>) {
    let mut gain_x = Vec::new();
    let mut phase_x = Vec::new();
    for i in 1..grid.len() {
        let (l0, l1) = (vals[i - 1], vals[i]);
        if !(l0.re.is_finite() && l0.im.is_finite() && l1.re.is_finite() && l1.im.is_finite()) {
            continue;
        }
        let (g0, g1) = (l0.norm_sqr() - 1.0, l1.norm_sqr() - 1.0);
        if (g0 < 0.0) != (g1 < 0.0) {
            let (f, l) = bisect(fr, grid[i - 1], grid[i], |l| l.norm_sqr() - 1.0);
            gain_x.push(Crossing { f, l });
        }
        if (l0.im < 0.0) != (l1.im < 0.0) && (l0.re < 0.0 || l1.re < 0.0) {
            let (f, l) = bisect(fr, grid[i - 1], grid[i], |l| l.im);
            if l.re < 0.0 {
                phase_x.push(Crossing { f, l });
            }
        }
    }
    (gain_x, phase_x)
}

/// The rigid margins of the loop at one configuration (see the module docs): what a dispersion
/// sample keeps, and [`LoopMargins::rigid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidMargins {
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
}

fn rigid_margins_of(
    gain_x: &[Crossing],
    phase_x: &[Crossing],
    rigid_band: f64,
    criteria: &MarginCriteria,
) -> RigidMargins {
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
    RigidMargins {
        gain_margin_db: gm_up,
        gain_margin_hz: f_up,
        lower_gain_margin_db: gm_lo,
        lower_gain_margin_hz: f_lo_gm,
        phase_margin_deg: pm,
        crossover_hz: fc,
        delay_margin_s,
        rigid_band_hz: rigid_band,
        rigid_meets_criteria: pm >= criteria.rigid_phase_deg
            && gm_up >= criteria.rigid_gain_db
            && gm_lo <= -criteria.rigid_gain_db,
    }
}

/// The notch of `cfg` frozen at `notch_frequency` (see [`open_loop`]): `(f0, bandwidth)`.
/// Only for a loop whose notch is one section shared by both channels ([`single_notch`]).
fn notch_of(cfg: &LoopConfig, notch_frequency: Option<f64>) -> Option<(f64, f64)> {
    match cfg.notch {
        NotchMode::Off | NotchMode::Cascade(_) => None,
        NotchMode::Fixed { f0, bandwidth } => Some((notch_frequency.unwrap_or(f0), bandwidth)),
        NotchMode::Adaptive(a) => Some((notch_frequency.unwrap_or(a.f0), a.bandwidth)),
    }
}

/// `true` when the loop's notch is at most one section filtering both channels alike, so that
/// `L = L₀·N` with `L₀` the loop without it: no cascade, and with per-channel chains the notch
/// on both channels or on neither.
fn single_notch(cfg: &LoopConfig) -> bool {
    let shared = match &cfg.channels {
        None => true,
        Some([a, q]) => a.notch == q.notch,
    };
    shared && !matches!(cfg.notch, NotchMode::Cascade(_))
}

/// The notch biquad of `cfg` frozen at `notch_frequency` (`None`: no notch), as the open loop
/// builds it.
fn notch_biquad(cfg: &LoopConfig, notch_frequency: Option<f64>) -> CoreResult<Option<Biquad>> {
    let on_channels = match &cfg.channels {
        None => true,
        Some([a, _]) => a.notch,
    };
    match notch_of(cfg, notch_frequency).filter(|_| on_channels) {
        None => Ok(None),
        Some((f0, bw)) => {
            let c = NotchCoefficients::new(f0, bw, cfg.fs)?;
            Ok(Some(Biquad::from_ba(c.b(), c.a())))
        }
    }
}

/// `cfg` without its notch.
fn without_notch(cfg: &LoopConfig) -> LoopConfig {
    LoopConfig {
        notch: NotchMode::Off,
        ..*cfg
    }
}

/// The structured transfer of `cfg` without notch around `airframe`, checked against the state
/// space of that loop by [`open_loop_transfer`] (`None`: not exact there).
fn base_transfer(cfg: &LoopConfig, airframe: &Airframe) -> CoreResult<Option<LoopTransfer>> {
    let off = without_notch(cfg);
    let mut check = open_loop(&off, airframe, None)?.response();
    open_loop_transfer(&off, airframe, None, &mut check)
}

/// The evaluator of `L` for `cfg` around `airframe` with the notch frozen at `notch_frequency`
/// (`ol` its open loop): the structured transfer of the loop without notch times the notch
/// biquad (`L = L₀·N`: the loop's filters multiply, [`LoopTransfer`]) where the structured form
/// is exact — checked on the loop without notch, whose response has no notch zero to spoil a
/// relative comparison — else the state space of `ol`.
fn evaluator(
    cfg: &LoopConfig,
    airframe: &Airframe,
    notch_frequency: Option<f64>,
    ol: &OpenLoop,
) -> CoreResult<Evaluator<'static>> {
    if !single_notch(cfg) {
        return Ok(Evaluator::StateSpace(ol.response()));
    }
    let notch = notch_biquad(cfg, notch_frequency)?;
    Ok(match base_transfer(cfg, airframe)? {
        Some(t) => Evaluator::Structured {
            base: Base::Owned(Box::new(t)),
            notch,
            period: 1.0 / cfg.fs,
        },
        None => Evaluator::StateSpace(ol.response()),
    })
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
    let z = closed_loop_eigenvalues(&ol)?;
    let spectral_radius = z.iter().map(|e| e.0.hypot(e.1)).fold(0.0, f64::max);
    let fs = cfg.fs;
    let nyq = 0.5 * fs;
    let modes = airframe.modes()?;
    let rigid_band = rigid_band_of(fs, &modes, criteria);
    let grid = margin_grid(fs, &modes, rigid_band, false);
    let mut fr = evaluator(cfg, airframe, notch_frequency, &ol)?;
    let vals: Vec<Complex<f64>> = grid.iter().map(|&f| fr.at(f)).collect();
    let (gain_x, phase_x) = crossings(&mut fr, &grid, &vals);
    let rigid = rigid_margins_of(&gain_x, &phase_x, rigid_band, criteria);
    // bending cells
    let mut order: Vec<(usize, f64)> = modes
        .iter()
        .enumerate()
        .filter(|(_, (f, _))| *f > 0.0 && alias(*f, fs) > rigid_band)
        .map(|(i, (f, _))| (i, alias(*f, fs)))
        .collect();
    order.sort_by(|a, b| a.1.total_cmp(&b.1));
    let nan_mode = |f: f64| ModeMargin {
        frequency_hz: f,
        alias_hz: if f > 0.0 { alias(f, fs) } else { f64::NAN },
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
    let m = LoopMargins {
        stable: spectral_radius < 1.0,
        spectral_radius,
        rigid,
        modes: out_modes,
    };
    Ok((m, z))
}

/// The rigid margins ([`RigidMargins`]) and closed-loop eigenvalues of one loop at one airframe
/// for several notch settings, the work they share done once (the dispersions' search).
///
/// The rigid margins need the crossings below the rigid band only: the search evaluates the
/// margins' grid up to its first point at or above the band (≈ 500 of ≈ 2100 frequencies) and
/// bisects the same intervals as [`margins`], so the rigid values are those of [`margins`]. The
/// loop's response without notch, `L₀`, is evaluated once on that grid (the structured
/// [`LoopTransfer`] of the configuration without notch, checked against its state space as
/// [`margins`] checks it); a configuration that differs from it only by a notch biquad `N` has
/// `L = L₀·N` (the filters of [`LoopTransfer`] multiply), so its search costs a product per grid
/// point and its bisections. The closed-loop eigenvalues are each configuration's own
/// ([`open_loop`], one eigen-solve). A configuration that differs otherwise, or a loop without the
/// structured form, is searched on its own evaluator, as [`margins`] does.
pub struct RigidMarginSearch<'a> {
    off: LoopConfig,
    airframe: &'a Airframe,
    criteria: MarginCriteria,
    rigid_band: f64,
    grid: Vec<f64>,
    base: Option<(LoopTransfer, Vec<Complex<f64>>)>,
}

impl<'a> RigidMarginSearch<'a> {
    /// The search around `airframe` for configurations like `off` (`off.notch` is ignored: the
    /// shared response is that of `off` without notch).
    ///
    /// # Errors
    /// The criteria, the configuration, or the airframe's modes (see [`margins`]).
    pub fn new(
        off: &LoopConfig,
        airframe: &'a Airframe,
        criteria: &MarginCriteria,
    ) -> CoreResult<Self> {
        criteria.validate()?;
        let off = without_notch(off);
        let modes = airframe.modes()?;
        let rigid_band = rigid_band_of(off.fs, &modes, criteria);
        let grid = margin_grid(off.fs, &modes, rigid_band, true);
        let base = base_transfer(&off, airframe)?.map(|t| {
            let vals = grid.iter().map(|&f| t.at(f)).collect();
            (t, vals)
        });
        Ok(Self {
            off,
            airframe,
            criteria: *criteria,
            rigid_band,
            grid,
            base,
        })
    }

    /// The rigid margins and closed-loop eigenvalues z (re, im) of `cfg`, the notch frozen at
    /// `notch_frequency` (as [`margins_and_eigenvalues`]).
    ///
    /// # Errors
    /// As [`margins_and_eigenvalues`].
    pub fn evaluate(
        &self,
        cfg: &LoopConfig,
        notch_frequency: Option<f64>,
    ) -> CoreResult<(RigidMargins, Vec<(f64, f64)>)> {
        let ol = open_loop(cfg, self.airframe, notch_frequency)?;
        let z = closed_loop_eigenvalues(&ol)?;
        let (gain_x, phase_x) = match &self.base {
            Some((base, vals)) if single_notch(cfg) && without_notch(cfg) == self.off => {
                let notch = notch_biquad(cfg, notch_frequency)?;
                let period = 1.0 / cfg.fs;
                let mut fr = Evaluator::Structured {
                    base: Base::Shared(base),
                    notch,
                    period,
                };
                match notch {
                    None => crossings(&mut fr, &self.grid, vals),
                    Some(n) => {
                        // the products `Evaluator::at` forms, on the values of L₀ kept
                        let v: Vec<Complex<f64>> = self
                            .grid
                            .iter()
                            .zip(vals)
                            .map(|(&f, l)| l * notch_factor(&n, f, period))
                            .collect();
                        crossings(&mut fr, &self.grid, &v)
                    }
                }
            }
            _ => {
                let mut fr = evaluator(cfg, self.airframe, notch_frequency, &ol)?;
                let vals: Vec<Complex<f64>> = self.grid.iter().map(|&f| fr.at(f)).collect();
                crossings(&mut fr, &self.grid, &vals)
            }
        };
        let rigid = rigid_margins_of(&gain_x, &phase_x, self.rigid_band, &self.criteria);
        Ok((rigid, z))
    }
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
/// loop without notch times the notch, or the state space when the structured form is not
/// exact; see [`margins`]).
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
    let mut fr = evaluator(cfg, airframe, notch_frequency, &ol)?;
    Ok(f_hz.iter().map(|&f| fr.at(f)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_loop::AdaptiveNotchConfig;
    use crate::pitch::Controller;
    use crate::test_vehicles;
    use crate::vehicle::Segment;

    /// The paper's loop (no estimator pre-filter) around its vehicle at `p0_bar` EI/L²
    /// (`kr_factor` on the joint).
    fn paper(p0_bar: f64, kr_factor: f64) -> (LoopConfig, Airframe) {
        let segment = |l| Segment::bernoulli(l, test_vehicles::EI, test_vehicles::M);
        let v = test_vehicles::jointed(4.0, kr_factor * 3000.0, 3000.0, segment, &[]);
        let e = test_vehicles::elastic(&v, p0_bar, 8);
        let cfg = LoopConfig {
            estimator_prefilter: None,
            ..test_vehicles::paper_loop()
        };
        let af = Airframe::paper(&cfg.rigid, cfg.force_per_rad, Some(&e)).unwrap();
        (cfg, af)
    }

    /// The shared rigid search against the whole margin computation of each configuration: the
    /// same evaluations and bisections, so the same values to the bit.
    #[test]
    fn rigid_search_is_the_rigid_part_of_the_margins() {
        for (p0_bar, kr) in [(0.0, 1.0), (60.0, 0.6), (102.0, 1.0), (110.0, 1.4)] {
            let (off, af) = paper(p0_bar, kr);
            let search = RigidMarginSearch::new(&off, &af, &DEFAULT_CRITERIA).unwrap();
            let f1 = af.modes().unwrap()[0].0;
            let fixed = LoopConfig {
                notch: NotchMode::Fixed {
                    f0: f1,
                    bandwidth: 8.0,
                },
                ..off
            };
            let adaptive = LoopConfig {
                notch: NotchMode::Adaptive(AdaptiveNotchConfig::new(off.fs, 1.3 * f1, 8.0)),
                ..off
            };
            let other_gain = LoopConfig {
                controller: Controller::new(0.8 * off.controller.kp, off.controller.kd, 0.0)
                    .unwrap(),
                ..fixed
            };
            for (cfg, nf) in [
                (off, None),
                (fixed, None),
                (fixed, Some(0.9 * f1)),
                (adaptive, Some(1.1 * f1)),
                (other_gain, None),
            ] {
                let (r, z) = search.evaluate(&cfg, nf).unwrap();
                let (m, z_ref) = margins_and_eigenvalues(&cfg, &af, nf, &DEFAULT_CRITERIA).unwrap();
                assert_eq!(z, z_ref);
                let pairs = [
                    (r.gain_margin_db, m.rigid.gain_margin_db),
                    (r.gain_margin_hz, m.rigid.gain_margin_hz),
                    (r.lower_gain_margin_db, m.rigid.lower_gain_margin_db),
                    (r.lower_gain_margin_hz, m.rigid.lower_gain_margin_hz),
                    (r.phase_margin_deg, m.rigid.phase_margin_deg),
                    (r.crossover_hz, m.rigid.crossover_hz),
                    (r.delay_margin_s, m.rigid.delay_margin_s),
                    (r.rigid_band_hz, m.rigid.rigid_band_hz),
                ];
                for (k, (a, b)) in pairs.iter().enumerate() {
                    assert!(
                        (a.is_nan() && b.is_nan()) || a == b,
                        "P0 {p0_bar}, kr {kr}, {:?}: field {k}: {a} vs {b}",
                        cfg.notch
                    );
                }
                assert!(
                    m.rigid.phase_margin_deg.is_finite(),
                    "a crossover to compare"
                );
                assert_eq!(r.rigid_meets_criteria, m.rigid.rigid_meets_criteria);
            }
        }
    }
}
