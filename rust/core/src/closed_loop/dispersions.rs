//! Monte Carlo dispersions of the pitch loop, a chunk of samples in one call (docs/theory.md §6):
//! each sample's vehicle and loop built from its factors on the nominal ones, its Ritz model, the
//! elastic model, its poles (one eigen-solve: the bending frequency, the structural growth and
//! the modes the margins assess) and the paper's airframe at every thrust, one rigid margin
//! search per thrust shared by the notch options ([`RigidMarginSearch`]: the values of
//! [`super::margins`]), and per notch option the closed-loop eigenvalues, the rigid margins and
//! (adaptive notch) a run of the loop — no allocation of a recorded response, no call back into
//! the caller per sample.
//!
//! ```text
//! factors (k × d) ─► per sample: segments/joints/point masses, ζ, x_IMU, τ, k, kp, kd, ki, a, b
//!                     └► Vehicle ─► VehicleRitz ─► at each P0: ElasticModel ─► Airframe::paper
//!                           ├ none:     analyse, margins (no notch)
//!                           ├ fixed:    analyse, margins with the notch at the nominal f_b(P0)
//!                           └ adaptive: run t_end s from f_b(P0), then analyse, margins with
//!                                       the notch fixed at the last estimate
//! ```
//! A sample whose factors give no valid vehicle or loop is *failed* with the reason (never
//! clipped); so is one whose computation fails (no convergence). The reasons are returned once
//! each, the samples pointing at them by code (0: none).
//!
//! The call checks `stop` between samples and thrusts and returns the samples finished by then.

use crate::parallel::Cancel;

use super::config::{LoopConfig, NotchMode};
use super::defaults::vehicle_defaults;
use super::elastic::ElasticModel;
use super::margins::{modes_of_poles, structural_poles, MarginCriteria, RigidMarginSearch};
use super::plant::Airframe;
use super::sim::{sample_count, ClosedLoop};
use crate::error::{check_open, CoreError, CoreResult};
use crate::notch::AdaptiveNotchConfig;
use crate::pitch::{Actuator, ActuatorDynamics, Biquad, Controller, RigidPitch};
use crate::vehicle::{Vehicle, VehicleRitz};

/// The loop's settings by value, as a user gives them (SI units): every [`LoopConfig`] is built
/// from them by [`LoopSettings::config`], the notch given apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopSettings {
    /// control rate [Hz]
    pub fs: f64,
    /// rigid coefficients a1..a6 (Eq. 18)
    pub a: [f64; 6],
    /// rigid coefficients b1, b2 (Eq. 18)
    pub b: [f64; 2],
    /// the actuator's dynamics
    pub actuator: ActuatorDynamics,
    /// actuator rate limit [rad/s]
    pub rate_limit: f64,
    /// actuator deflection limit [rad]
    pub deflection_limit: f64,
    /// proportional gain
    pub kp: f64,
    /// derivative gain [s]
    pub kd: f64,
    /// integral gain [1/s]
    pub ki: f64,
    /// control force per radian [N/rad]
    pub force_per_rad: f64,
    /// roll-off corner [Hz] (`None`: no roll-off)
    pub rolloff_hz: Option<f64>,
    /// roll-off damping ratio
    pub rolloff_damping: f64,
    /// computational delay [samples]
    pub delay_samples: usize,
    /// divergence bound on |θb| [rad]
    pub divergence_bound: f64,
    /// sub-steps per sample while rate limited
    pub rate_substeps: usize,
    /// −3 dB width of the notch [Hz]
    pub notch_bandwidth: f64,
    /// FRLS forgetting factor
    pub forgetting: f64,
    /// high-pass corner of the estimator's input [Hz] (`None`: the raw residual)
    pub estimator_highpass_hz: Option<f64>,
    /// observer bandwidth [Hz]
    pub observer_hz: f64,
    /// FRLS hold level
    pub hold_level: f64,
}

/// The notch of one configuration built from [`LoopSettings`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NotchSetting {
    /// no notch
    Off,
    /// fixed at `f0` [Hz]
    Fixed {
        /// centre [Hz]
        f0: f64,
    },
    /// adaptive from `f0` [Hz], estimating in `[f_min, f_max]` [Hz] (`None`: the notch's own)
    Adaptive {
        /// initial centre [Hz]
        f0: f64,
        /// lower edge of the estimator band [Hz]
        f_min: Option<f64>,
        /// upper edge of the estimator band [Hz]
        f_max: Option<f64>,
    },
}

impl LoopSettings {
    /// The validated core configuration with `notch` (each block checks its own range, naming
    /// the parameter).
    pub fn config(&self, notch: NotchSetting) -> CoreResult<LoopConfig> {
        let fs = self.fs;
        let rigid = RigidPitch::new(self.a, self.b)?;
        let actuator =
            Actuator::with_dynamics(self.actuator, self.rate_limit, self.deflection_limit)?;
        let controller = Controller::new(self.kp, self.kd, self.ki)?;
        check_open(
            "rolloff_damping",
            self.rolloff_damping,
            0.0,
            10.0,
            "0 < rolloff_damping < 10",
        )?;
        let rolloff = match self.rolloff_hz {
            None => None,
            Some(fc) => Some(Biquad::lowpass(fc, self.rolloff_damping, fs)?),
        };
        let notch = match notch {
            NotchSetting::Off => NotchMode::Off,
            NotchSetting::Fixed { f0 } => NotchMode::Fixed {
                f0,
                bandwidth: self.notch_bandwidth,
            },
            NotchSetting::Adaptive { f0, f_min, f_max } => {
                let base = AdaptiveNotchConfig::new(fs, f0, self.notch_bandwidth);
                NotchMode::Adaptive(AdaptiveNotchConfig {
                    forgetting: self.forgetting,
                    f_min: f_min.unwrap_or(base.f_min),
                    f_max: f_max.unwrap_or(base.f_max),
                    hold_level: self.hold_level,
                    ..base
                })
            }
        };
        let estimator_prefilter = match self.estimator_highpass_hz {
            None => None,
            Some(fc) => Some(Biquad::highpass(fc, core::f64::consts::FRAC_1_SQRT_2, fs)?),
        };
        let cfg = LoopConfig {
            fs,
            rigid,
            actuator,
            controller,
            force_per_rad: self.force_per_rad,
            rolloff,
            notch,
            channels: None,
            estimator_prefilter,
            observer_hz: self.observer_hz,
            delay_samples: self.delay_samples,
            divergence_bound: self.divergence_bound,
            rate_substeps: self.rate_substeps,
        };
        cfg.validate()?;
        Ok(cfg)
    }
}

/// What one factor column scales (`value = factor × nominal`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dispersed {
    /// `segments[i].length`
    SegmentLength(usize),
    /// `segments[i].ei`
    SegmentEi(usize),
    /// `segments[i].mass_per_length`
    SegmentMass(usize),
    /// `joints[i].kr`
    JointKr(usize),
    /// `joints[i].ks`
    JointKs(usize),
    /// `joints[i].cr`
    JointCr(usize),
    /// `joints[i].cs`
    JointCs(usize),
    /// `point_masses[i].x`
    PointMassX(usize),
    /// `point_masses[i].mass`
    PointMassMass(usize),
    /// `point_masses[i].inertia`
    PointMassInertia(usize),
    /// every modal damping ratio
    Damping,
    /// the IMU station
    XImu,
    /// the first-order actuator's time constant
    Tau,
    /// the control force per radian
    ForcePerRad,
    /// proportional gain
    Kp,
    /// derivative gain
    Kd,
    /// integral gain
    Ki,
    /// rigid coefficient a1..a6 (0..5) or b1, b2 (6, 7)
    Rigid(usize),
}

/// One notch option of a dispersion run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotchOption {
    /// no notch
    None,
    /// fixed at the nominal loop's bending frequency
    Fixed,
    /// adaptive from the nominal loop's bending frequency, judged at its final estimate
    Adaptive,
}

/// The nominal loop and the run's options (SI units).
#[derive(Debug, Clone)]
pub struct DispersionCase<'a> {
    /// the nominal vehicle
    pub vehicle: &'a Vehicle,
    /// elastic modes of the loop
    pub n_modes: usize,
    /// nominal modal damping ratios, one per mode
    pub damping: &'a [f64],
    /// nominal IMU station [m]
    pub x_imu: f64,
    /// control force station [m]
    pub x_force: f64,
    /// the nominal loop's settings (the estimator band follows each sample's vehicle)
    pub settings: LoopSettings,
    /// what each factor column scales (one or more quantities per column)
    pub columns: &'a [Vec<Dispersed>],
    /// thrusts [N]
    pub p0s: &'a [f64],
    /// notch options, in the order of the results
    pub notches: &'a [NotchOption],
    /// nominal loop's bending frequency at each thrust [Hz]: the fixed notch, the adaptive start
    pub nominal_frequency: &'a [f64],
    /// length of the adaptive run [s]
    pub t_end: f64,
    /// pitch reference step of the adaptive run [rad]
    pub reference: f64,
    /// margin criteria
    pub criteria: MarginCriteria,
}

/// The results of a chunk of `k` samples, row-major (sample, thrust, notch) or (sample, thrust).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DispersionBatch {
    /// samples finished (`k` unless stopped)
    pub completed: usize,
    /// every closed-loop eigenvalue inside the unit circle and the run bounded (k·np·nn)
    pub stable: Vec<bool>,
    /// `fs·ln|z|` of the largest |z| [1/s] (k·np·nn)
    pub growth_rate: Vec<f64>,
    /// `fs·|arg z|/(2π)` of it [Hz] (k·np·nn)
    pub growth_frequency: Vec<f64>,
    /// notch centre analysed [Hz] (NaN without notch) (k·np·nn)
    pub notch_frequency: Vec<f64>,
    /// the adaptive run left the divergence bound (k·np·nn)
    pub diverged: Vec<bool>,
    /// upper rigid gain margin [dB] (k·np·nn)
    pub gain_margin_db: Vec<f64>,
    /// rigid phase margin [deg] (k·np·nn)
    pub phase_margin_deg: Vec<f64>,
    /// delay margin [s] (k·np·nn)
    pub delay_margin_s: Vec<f64>,
    /// lowest oscillating open-loop elastic frequency [Hz] (k·np)
    pub bending_frequency: Vec<f64>,
    /// largest real part of the open-loop elastic poles [1/s] (k·np)
    pub structural_growth: Vec<f64>,
    /// the sample failed (k)
    pub failed: Vec<bool>,
    /// 0, or 1 + the index of the sample's failure reason in `reasons` (k)
    pub reason_code: Vec<u32>,
    /// the distinct failure reasons
    pub reasons: Vec<String>,
}

/// Why a sample failed: its factors give no valid vehicle or loop, or its computation failed.
enum Failure {
    Unphysical(String),
    Numerical(CoreError),
}

impl Failure {
    fn message(&self) -> String {
        match self {
            Failure::Unphysical(m) => format!("unphysical draw: {m}"),
            Failure::Numerical(e) => {
                let kind = match e {
                    CoreError::NoConvergence { .. } => "ConvergenceError",
                    CoreError::Diverged { .. } => "DivergenceError",
                    _ => "ValueError",
                };
                format!("{kind}: {e}")
            }
        }
    }
}

fn unphysical(e: CoreError) -> Failure {
    Failure::Unphysical(e.to_string())
}

/// One dispersed sample, built.
struct Sample {
    vehicle: Vehicle,
    ritz: VehicleRitz,
    damping: Vec<f64>,
    x_imu: f64,
    settings: LoopSettings,
    /// the estimator band [Hz] that follows the sample's first bending frequency
    band: (f64, f64),
    /// the configuration without notch
    off: LoopConfig,
}

/// Open-loop elastic poles of `[[0, I], [−K, −C]]` (re, im).
fn elastic_poles(e: &ElasticModel) -> CoreResult<Vec<(f64, f64)>> {
    structural_poles(e.n_modes(), e.stiffness(), e.damping())
}

/// `(stable, σ, f)` of the eigenvalue of largest |z|: `σ = fs·ln|z|`, `f = fs·|arg z|/(2π)`.
fn worst(z: &[(f64, f64)], fs: f64) -> (bool, f64, f64) {
    let mut best = (0.0_f64, 0.0_f64);
    let mut r = -1.0_f64;
    for &(re, im) in z {
        let m = re.hypot(im);
        if m > r {
            r = m;
            best = (re, im);
        }
    }
    let s_re = fs * r.ln();
    let s_im = fs * best.1.atan2(best.0);
    (r < 1.0, s_re, s_im.abs() / (2.0 * core::f64::consts::PI))
}

impl DispersionCase<'_> {
    fn check(&self, factors: &[f64]) -> CoreResult<usize> {
        let d = self.columns.len();
        if d == 0 || !factors.len().is_multiple_of(d) {
            return Err(CoreError::InvalidInput {
                name: "factors",
                reason: "one row of one factor per column per sample",
            });
        }
        if self.nominal_frequency.len() != self.p0s.len() {
            return Err(CoreError::InvalidInput {
                name: "nominal_frequency",
                reason: "one nominal bending frequency per thrust",
            });
        }
        if self.p0s.is_empty() || self.notches.is_empty() {
            return Err(CoreError::InvalidInput {
                name: "p0s/notches",
                reason: "at least one thrust and one notch option",
            });
        }
        let (ns, nj, np) = (
            self.vehicle.segments.len(),
            self.vehicle.joints.len(),
            self.vehicle.point_masses.len(),
        );
        for t in self.columns.iter().flatten() {
            let ok = match *t {
                Dispersed::SegmentLength(i)
                | Dispersed::SegmentEi(i)
                | Dispersed::SegmentMass(i) => i < ns,
                Dispersed::JointKr(i)
                | Dispersed::JointKs(i)
                | Dispersed::JointCr(i)
                | Dispersed::JointCs(i) => i < nj,
                Dispersed::PointMassX(i)
                | Dispersed::PointMassMass(i)
                | Dispersed::PointMassInertia(i) => i < np,
                Dispersed::Rigid(i) => i < 8,
                Dispersed::Tau => {
                    matches!(self.settings.actuator, ActuatorDynamics::FirstOrder { .. })
                }
                _ => true,
            };
            if !ok {
                return Err(CoreError::InvalidInput {
                    name: "columns",
                    reason: "a dispersed quantity that the vehicle or loop does not have",
                });
            }
        }
        sample_count(self.t_end, self.settings.fs)?;
        self.criteria.validate()?;
        Ok(factors.len() / d)
    }

    /// The sample of one row of factors, built and checked as the loop checks its parts.
    fn build(&self, row: &[f64]) -> Result<Sample, Failure> {
        let v = self.vehicle;
        let (mut seg, mut joints, mut pms) =
            (v.segments.clone(), v.joints.clone(), v.point_masses.clone());
        let mut damping = self.damping.to_vec();
        let mut x_imu = self.x_imu;
        let mut s = self.settings;
        for (f, col) in row.iter().zip(self.columns) {
            for t in col {
                match *t {
                    Dispersed::SegmentLength(i) => seg[i].length *= f,
                    Dispersed::SegmentEi(i) => seg[i].ei *= f,
                    Dispersed::SegmentMass(i) => seg[i].mass_per_length *= f,
                    Dispersed::JointKr(i) => joints[i].kr *= f,
                    Dispersed::JointKs(i) => joints[i].ks *= f,
                    Dispersed::JointCr(i) => joints[i].cr *= f,
                    Dispersed::JointCs(i) => joints[i].cs *= f,
                    Dispersed::PointMassX(i) => pms[i].x *= f,
                    Dispersed::PointMassMass(i) => pms[i].mass *= f,
                    Dispersed::PointMassInertia(i) => pms[i].inertia *= f,
                    Dispersed::Damping => damping.iter_mut().for_each(|z| *z *= f),
                    Dispersed::XImu => x_imu *= f,
                    Dispersed::Tau => {
                        if let ActuatorDynamics::FirstOrder { tau } = &mut s.actuator {
                            *tau *= f;
                        }
                    }
                    Dispersed::ForcePerRad => s.force_per_rad *= f,
                    Dispersed::Kp => s.kp *= f,
                    Dispersed::Kd => s.kd *= f,
                    Dispersed::Ki => s.ki *= f,
                    Dispersed::Rigid(i) if i < 6 => s.a[i] *= f,
                    Dispersed::Rigid(i) => s.b[i - 6] *= f,
                }
            }
        }
        if let Some(bad) = damping
            .iter()
            .find(|z| !(z.is_finite() && (0.0..=10.0).contains(*z)))
        {
            return Err(Failure::Unphysical(format!(
                "damping = {} is out of range; allowed: 0 <= damping <= 10",
                crate::error::Compact(*bad)
            )));
        }
        let vehicle =
            Vehicle::new(&seg, &joints, &pms).map_err(|e| Failure::Unphysical(e.to_string()))?;
        let ritz = VehicleRitz::new(&vehicle, self.n_modes).map_err(|e| match e {
            CoreError::InvalidParameter { .. } | CoreError::InvalidInput { .. } => unphysical(e),
            other => Failure::Numerical(other),
        })?;
        let e0 = vehicle
            .elastic_model(&ritz, 0.0, &damping, x_imu, self.x_force)
            .map_err(unphysical)?;
        // the first bending frequency at zero thrust: |s| of the pole of least positive
        // frequency; the estimator band follows it (the core's vehicle defaults)
        let poles = elastic_poles(&e0).map_err(Failure::Numerical)?;
        let first = poles
            .iter()
            .filter(|p| p.1 >= 0.0)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(f64::NAN, |p| p.0.hypot(p.1));
        let vd = vehicle_defaults(first / (2.0 * core::f64::consts::PI)).map_err(unphysical)?;
        s.estimator_highpass_hz = Some(vd.estimator_highpass_hz);
        let band = (vd.estimator_band_low, vd.estimator_band_high);
        let off = s.config(NotchSetting::Off).map_err(unphysical)?;
        // the loop's own check of its adaptive notch, at fs/4
        s.config(adaptive(&s, band, 0.25 * s.fs))
            .map_err(unphysical)?;
        Ok(Sample {
            vehicle,
            ritz,
            damping,
            x_imu,
            settings: s,
            band,
            off,
        })
    }

    /// The results of one built sample at every thrust and notch option, into `out` at `i`.
    fn evaluate(
        &self,
        smp: &Sample,
        stop: &Cancel,
        out: &mut DispersionBatch,
        i: usize,
    ) -> Result<bool, Failure> {
        let (np, nn) = (self.p0s.len(), self.notches.len());
        let s = &smp.settings;
        let fs = s.fs;
        let n_steps = sample_count(self.t_end, fs).map_err(Failure::Numerical)?;
        for (a, (&p0, &f_nom)) in self.p0s.iter().zip(self.nominal_frequency).enumerate() {
            if stop.is_cancelled() {
                return Ok(false);
            }
            let num = Failure::Numerical;
            let e = smp
                .vehicle
                .elastic_model(&smp.ritz, p0, &smp.damping, smp.x_imu, self.x_force)
                .map_err(num)?;
            let poles = elastic_poles(&e).map_err(num)?;
            let osc = poles
                .iter()
                .filter(|p| p.1 > 0.0)
                .map(|p| p.1)
                .fold(f64::INFINITY, f64::min);
            out.bending_frequency[i * np + a] = if osc.is_finite() {
                osc / (2.0 * core::f64::consts::PI)
            } else {
                f64::NAN
            };
            out.structural_growth[i * np + a] =
                poles.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
            let mut airframe =
                Airframe::paper(&smp.off.rigid, s.force_per_rad, Some(&e)).map_err(num)?;
            // the modes the margins assess, from the poles above (those `Airframe::modes` would
            // compute from the same matrix), and one margin search for the three options
            airframe.modes = modes_of_poles(e.n_modes(), &poles);
            let search =
                RigidMarginSearch::new(&smp.off, &airframe, &self.criteria).map_err(num)?;
            for (b, notch) in self.notches.iter().enumerate() {
                let (cfg, centre, diverged) = match notch {
                    NotchOption::None => (smp.off, None, false),
                    NotchOption::Fixed => (
                        s.config(NotchSetting::Fixed { f0: f_nom }).map_err(num)?,
                        Some(f_nom),
                        false,
                    ),
                    NotchOption::Adaptive => {
                        let cfg = s.config(adaptive(s, smp.band, f_nom)).map_err(num)?;
                        let (f, diverged) =
                            run_adaptive(cfg, &airframe, n_steps, self.reference).map_err(num)?;
                        let f = if f.is_finite() { f } else { f_nom };
                        (
                            s.config(NotchSetting::Fixed { f0: f }).map_err(num)?,
                            Some(f),
                            diverged,
                        )
                    }
                };
                // the margins' own closed-loop eigenvalues: those of `analyse` (one matrix)
                let (m, z) = search.evaluate(&cfg, centre).map_err(num)?;
                let (stable, g, gf) = worst(&z, fs);
                let q = (i * np + a) * nn + b;
                out.stable[q] = stable && !diverged;
                out.growth_rate[q] = g;
                out.growth_frequency[q] = gf;
                out.notch_frequency[q] = centre.unwrap_or(f64::NAN);
                out.diverged[q] = diverged;
                out.gain_margin_db[q] = m.gain_margin_db;
                out.phase_margin_deg[q] = m.phase_margin_deg;
                out.delay_margin_s[q] = m.delay_margin_s;
            }
        }
        Ok(true)
    }
}

/// The adaptive notch's settings at `f0` [Hz] with the estimator band `band` [Hz] of the sample
/// (widened to hold `f0`; the upper edge at most 0.45·fs).
fn adaptive(s: &LoopSettings, band: (f64, f64), f0: f64) -> NotchSetting {
    NotchSetting::Adaptive {
        f0,
        f_min: Some(band.0.min(f0)),
        f_max: Some(band.1.min(0.45 * s.fs).max(f0)),
    }
}

/// Runs the loop `n` samples from rest under a reference step, recording nothing: the last
/// finite notch centre [Hz] (NaN if none) and whether the run left the divergence bound (as
/// [`super::sim::run`]: a non-finite sample is not kept).
fn run_adaptive(
    cfg: LoopConfig,
    airframe: &Airframe,
    n: usize,
    reference: f64,
) -> CoreResult<(f64, bool)> {
    let mut lp = ClosedLoop::new(cfg, airframe)?;
    let mut last = f64::NAN;
    for _ in 0..n {
        let smp = lp.step(reference);
        if !smp.is_finite() {
            return Ok((last, true));
        }
        if smp.notch_frequency.is_finite() {
            last = smp.notch_frequency;
        }
        if !lp.is_bounded() {
            return Ok((last, true));
        }
    }
    Ok((last, false))
}

/// The results of every sample of `factors` (row-major, one row of `case.columns.len()` factors
/// per sample), one after another on the calling thread; `stop` is checked between samples and
/// thrusts (the samples finished by then are returned, `completed` saying how many).
///
/// # Errors
/// Inconsistent inputs (factor rows, per-thrust arrays, a quantity the vehicle does not have,
/// `t_end`, the criteria). A sample's own failure is a result, not an error.
pub fn dispersions_batch(
    case: &DispersionCase<'_>,
    factors: &[f64],
    stop: &Cancel,
) -> CoreResult<DispersionBatch> {
    let k = case.check(factors)?;
    let d = case.columns.len();
    let (np, nn) = (case.p0s.len(), case.notches.len());
    let m3 = k * np * nn;
    let mut out = DispersionBatch {
        completed: 0,
        stable: vec![false; m3],
        growth_rate: vec![f64::NAN; m3],
        growth_frequency: vec![f64::NAN; m3],
        notch_frequency: vec![f64::NAN; m3],
        diverged: vec![false; m3],
        gain_margin_db: vec![f64::NAN; m3],
        phase_margin_deg: vec![f64::NAN; m3],
        delay_margin_s: vec![f64::NAN; m3],
        bending_frequency: vec![f64::NAN; k * np],
        structural_growth: vec![f64::NAN; k * np],
        failed: vec![false; k],
        reason_code: vec![0; k],
        reasons: Vec::new(),
    };
    for i in 0..k {
        if stop.is_cancelled() {
            return Ok(out);
        }
        let row = &factors[i * d..(i + 1) * d];
        let result = case
            .build(row)
            .and_then(|smp| case.evaluate(&smp, stop, &mut out, i));
        match result {
            Ok(true) => {}
            Ok(false) => return Ok(out),
            Err(f) => {
                // a failed sample: NaN/False everywhere, and its reason
                for q in i * np * nn..(i + 1) * np * nn {
                    out.stable[q] = false;
                    out.diverged[q] = false;
                    out.growth_rate[q] = f64::NAN;
                    out.growth_frequency[q] = f64::NAN;
                    out.notch_frequency[q] = f64::NAN;
                    out.gain_margin_db[q] = f64::NAN;
                    out.phase_margin_deg[q] = f64::NAN;
                    out.delay_margin_s[q] = f64::NAN;
                }
                for q in i * np..(i + 1) * np {
                    out.bending_frequency[q] = f64::NAN;
                    out.structural_growth[q] = f64::NAN;
                }
                out.failed[i] = true;
                let msg = f.message();
                let code = match out.reasons.iter().position(|r| *r == msg) {
                    Some(j) => j,
                    None => {
                        out.reasons.push(msg);
                        out.reasons.len() - 1
                    }
                };
                out.reason_code[i] = code as u32 + 1;
            }
        }
        out.completed = i + 1;
    }
    Ok(out)
}
