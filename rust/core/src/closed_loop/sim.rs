//! Time simulation of the loop, one control sample at a time.

use super::config::{
    ChannelChain, LoopConfig, NotchMode, MAX_ADAPTIVE_SECTIONS, MAX_FIXED_NOTCHES,
};
use super::defaults::MAX_SAMPLES;
use super::plant::{dot, Airframe, ContinuousPlant, DiscreteStep, DELTA};
use crate::error::{CoreError, CoreResult};
use crate::notch::{AdaptiveNotch, AdaptiveNotchCascade, NotchCoefficients, NotchState};
use crate::pitch::{Actuator, BiquadState};

/// The plant (or the onboard rigid model) with its exact steps and the actuator logic.
#[derive(Debug, Clone)]
struct PlantStepper {
    full: DiscreteStep,
    lin_sub: DiscreteStep,
    ramp_sub: DiscreteStep,
    substeps: usize,
    x: Vec<f64>,
    tmp: Vec<f64>,
    c_theta: Vec<f64>,
    c_rate: Vec<f64>,
    c_rigid: Vec<f64>,
    c_slope: Vec<f64>,
    c_defl: Vec<f64>,
    /// the five output rows above interleaved for one pass (`matvec::rows8`)
    c_out: Vec<f64>,
    second_order: bool,
}

impl PlantStepper {
    /// (θT, θ̇T, θ, θb, deflection) of the current state: the dot products with c_theta, c_rate,
    /// c_rigid, c_slope, c_defl in one pass, each the same sum as `dot`.
    #[inline]
    fn outputs(&self) -> [f64; 5] {
        let y = crate::matvec::rows8(&self.c_out, &self.x);
        [y[0], y[1], y[2], y[3], y[4]]
    }

    fn new(p: &ContinuousPlant, t: f64, substeps: usize) -> CoreResult<Self> {
        let h = t / substeps as f64;
        Ok(Self {
            full: p.zoh(t)?,
            lin_sub: p.zoh(h)?,
            ramp_sub: p.ramp(h)?,
            substeps,
            x: vec![0.0; p.dim()],
            tmp: vec![0.0; p.dim()],
            c_theta: p.c_theta.clone(),
            c_rate: p.c_rate.clone(),
            c_rigid: p.c_rigid.clone(),
            c_slope: p.c_slope.clone(),
            c_defl: p.c_defl.clone(),
            c_out: crate::matvec::interleave_rows(
                &[&p.c_theta, &p.c_rate, &p.c_rigid, &p.c_slope, &p.c_defl],
                p.dim(),
            ),
            second_order: p.actuator_states == 2,
        })
    }

    /// One control period with the command `u` (already clamped to the deflection limit).
    #[inline]
    fn advance(&mut self, u: f64, act: &Actuator) {
        if self.second_order {
            self.advance_second_order(u, act);
            return;
        }
        // First order: linear lag while |u − δ| ≤ R·τ (then it stays so for the whole period,
        // the lag's rate decays monotonically under a held command): one exact step. Otherwise
        // sub-steps, each either at the rate limit (δ̇ = ±R) or linear, decided at its start.
        let band = act.rate_limit * act.tau().unwrap_or(0.0);
        if (u - self.x[DELTA]).abs() <= band {
            self.full.apply(&self.x, u, &mut self.tmp);
            core::mem::swap(&mut self.x, &mut self.tmp);
            return;
        }
        let lim = act.deflection_limit;
        for _ in 0..self.substeps {
            let gap = u - self.x[DELTA];
            if gap.abs() > band {
                let r = act.rate_limit.copysign(gap);
                self.ramp_sub.apply(&self.x, r, &mut self.tmp);
            } else {
                self.lin_sub.apply(&self.x, u, &mut self.tmp);
            }
            core::mem::swap(&mut self.x, &mut self.tmp);
            self.x[DELTA] = self.x[DELTA].clamp(-lim, lim);
        }
    }

    /// Second order (docs/theory.md Eq. 6.20): without finite limits one exact step. Otherwise
    /// sub-steps: at the rate limit with the acceleration pushing outward the actuator moves at
    /// δ̇ = ±R (ramp sub-step), else linearly; after each sub-step the rate is clamped to ±R and
    /// the deflection to ±δmax (at the stop the outward rate is zeroed). The limits are enforced
    /// at the sub-step boundaries (`rate_substeps` per sample).
    #[inline]
    fn advance_second_order(&mut self, u: f64, act: &Actuator) {
        let (rl, lim) = (act.rate_limit, act.deflection_limit);
        if rl.is_infinite() && lim.is_infinite() {
            self.full.apply(&self.x, u, &mut self.tmp);
            core::mem::swap(&mut self.x, &mut self.tmp);
            return;
        }
        let (w, z) = match act.dynamics {
            crate::pitch::ActuatorDynamics::SecondOrder {
                frequency_hz,
                damping,
            } => (2.0 * core::f64::consts::PI * frequency_hz, damping),
            crate::pitch::ActuatorDynamics::FirstOrder { .. } => (0.0, 0.0),
        };
        for _ in 0..self.substeps {
            let (d, v) = (self.x[DELTA], self.x[DELTA + 1]);
            let acc = w * w * (u - d) - 2.0 * z * w * v;
            if v.abs() >= rl && acc * v > 0.0 {
                let r = rl.copysign(v);
                self.x[DELTA + 1] = r;
                self.ramp_sub.apply(&self.x, r, &mut self.tmp);
            } else {
                self.lin_sub.apply(&self.x, u, &mut self.tmp);
            }
            core::mem::swap(&mut self.x, &mut self.tmp);
            self.x[DELTA + 1] = self.x[DELTA + 1].clamp(-rl, rl);
            if self.x[DELTA].abs() >= lim {
                self.x[DELTA] = self.x[DELTA].clamp(-lim, lim);
                if self.x[DELTA + 1] * self.x[DELTA] > 0.0 {
                    self.x[DELTA + 1] = 0.0;
                }
            }
        }
    }
}

/// Observer gain L (Ackermann) for the rigid block `[θ, q, x3]` of the one-sample model `step`
/// with the output θ: the error dynamics `Φr − L·C` get the real poles `exp(−2π·f·k·T)`,
/// k = 0.8, 1, 1.25, `f = observer_hz`.
fn observer_gain_for(
    step: &DiscreteStep,
    theta: usize,
    observer_hz: f64,
    period: f64,
) -> CoreResult<[f64; 3]> {
    use nalgebra::{Matrix3, Vector3};
    let n = step.n;
    let phi = Matrix3::from_fn(|i, j| step.phi[(theta + i) * n + theta + j]);
    let c = nalgebra::RowVector3::new(1.0, 0.0, 0.0);
    let obs = Matrix3::from_rows(&[c, c * phi, c * phi * phi]);
    let inv = obs.try_inverse().ok_or(CoreError::InvalidInput {
        name: "rigid coefficients",
        reason: "the rigid pitch is not observable from θ (observer for the estimator)",
    })?;
    let w = 2.0 * core::f64::consts::PI * observer_hz * period;
    let z = [(-0.8 * w).exp(), (-w).exp(), (-1.25 * w).exp()];
    let eye = Matrix3::identity();
    let p = (phi - eye * z[0]) * (phi - eye * z[1]) * (phi - eye * z[2]);
    let l = p * inv * Vector3::new(0.0, 0.0, 1.0);
    if l.iter().any(|v| !v.is_finite()) {
        return Err(CoreError::NoConvergence {
            what: "observer gain of the rigid model",
        });
    }
    Ok([l[0], l[1], l[2]])
}

/// One recorded control sample (values at t_n, before the plant advances).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// t_n [s]
    pub time: f64,
    /// actuator deflection δ(t_n) [rad]
    pub delta: f64,
    /// command computed at t_n, after the deflection clamp [rad]
    pub delta_cmd: f64,
    /// rigid pitch θ [rad]
    pub theta: f64,
    /// bending slope at the IMU θb [rad]
    pub theta_b: f64,
    /// sensed total pitch θT = θ − θb [rad]
    pub theta_t: f64,
    /// sensed total rate θ̇T [rad/s]
    pub rate_t: f64,
    /// bending deflection at the IMU [m]
    pub deflection: f64,
    /// notch centre in use [Hz] (NaN without a notch; the first section's with a cascade)
    pub notch_frequency: f64,
    /// the centre of every adaptive section in use [Hz], cascade order (the first
    /// `sections` entries; NaN beyond)
    pub notch_frequencies: [f64; MAX_ADAPTIVE_SECTIONS],
    /// estimator input: sensed pitch minus the rigid model's prediction [rad]
    pub residual: f64,
}

impl Sample {
    /// Every recorded value finite (the notch frequency and the residual may be NaN: absent).
    pub fn is_finite(&self) -> bool {
        [
            self.delta,
            self.delta_cmd,
            self.theta,
            self.theta_b,
            self.theta_t,
            self.rate_t,
            self.deflection,
        ]
        .iter()
        .all(|v| v.is_finite())
            && !self.notch_frequency.is_infinite()
            && !self.residual.is_infinite()
    }
}

/// The loop, advanced one control sample at a time by [`ClosedLoop::step`] (no allocation per
/// step).
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    cfg: LoopConfig,
    period: f64,
    n: u64,
    plant: PlantStepper,
    model: Option<PlantStepper>,
    observer_gain: [f64; 3],
    /// the channels' chains `[attitude, rate]` (Eq. 6.26)
    chains: [ChannelChain; 2],
    lp: [BiquadState; 2],
    prefilter: BiquadState,
    /// each channel's fixed notches: coefficients (set up once) and delay lines
    chain_coef: [[NotchCoefficients; MAX_FIXED_NOTCHES]; 2],
    chain_state: [[NotchState; MAX_FIXED_NOTCHES]; 2],
    /// delay lines of the loop's notch (one per adaptive section) on each channel
    notch_state: [[NotchState; MAX_ADAPTIVE_SECTIONS]; 2],
    fixed: Option<NotchCoefficients>,
    adaptive: Option<AdaptiveNotch>,
    cascade: Option<AdaptiveNotchCascade<MAX_ADAPTIVE_SECTIONS>>,
    integral: f64,
    u_prev: f64,
    /// index of the airframe's first state (after the actuator's)
    theta: usize,
    rigid_layout: bool,
}

impl ClosedLoop {
    /// Build the loop of `cfg` around `airframe` (see [`Airframe`]; [`Airframe::paper`] is the
    /// paper's). The adaptive notch's onboard model is the actuator with the rigid pitch
    /// `cfg.rigid` (Eq. 18), whatever the airframe.
    pub fn new(cfg: LoopConfig, airframe: &Airframe) -> CoreResult<Self> {
        cfg.validate()?;
        let period = 1.0 / cfg.fs;
        let p = ContinuousPlant::new(&cfg.actuator, airframe)?;
        let plant = PlantStepper::new(&p, period, cfg.rate_substeps)?;
        let mut observer_gain = [0.0; 3];
        let (mut fixed, mut adaptive, mut cascade, mut model) = (None, None, None, None);
        match cfg.notch {
            NotchMode::Off => {}
            NotchMode::Fixed { f0, bandwidth } => {
                fixed = Some(NotchCoefficients::new(f0, bandwidth, cfg.fs)?);
            }
            NotchMode::Adaptive(_) | NotchMode::Cascade(_) => {
                let rigid =
                    ContinuousPlant::new(&cfg.actuator, &Airframe::paper(&cfg.rigid, 0.0, None)?)?;
                let m = PlantStepper::new(&rigid, period, cfg.rate_substeps)?;
                let theta = rigid.actuator_states;
                observer_gain = observer_gain_for(&m.full, theta, cfg.observer_hz, period)?;
                model = Some(m);
                match cfg.notch {
                    NotchMode::Adaptive(a) => adaptive = Some(AdaptiveNotch::new(a)?),
                    NotchMode::Cascade(c) => cascade = Some(AdaptiveNotchCascade::new(c)?),
                    _ => {}
                }
            }
        }
        let chains = cfg.chains();
        // placeholder coefficients beyond each chain's length are never used
        let unit = NotchCoefficients::new(0.25 * cfg.fs, 0.1 * cfg.fs, cfg.fs)?;
        let mut chain_coef = [[unit; MAX_FIXED_NOTCHES]; 2];
        for (coef, ch) in chain_coef.iter_mut().zip(&chains) {
            for (c, &(f0, bw)) in coef.iter_mut().zip(ch.notches()) {
                *c = NotchCoefficients::new(f0, bw, cfg.fs)?;
            }
        }
        Ok(Self {
            cfg,
            period,
            n: 0,
            theta: p.actuator_states,
            plant,
            model,
            chains,
            lp: Default::default(),
            prefilter: BiquadState::default(),
            chain_coef,
            chain_state: Default::default(),
            notch_state: Default::default(),
            fixed,
            adaptive,
            cascade,
            integral: 0.0,
            u_prev: 0.0,
            observer_gain,
            rigid_layout: matches!(p.layout, super::plant::Layout::RigidElastic { .. }),
        })
    }

    /// Set the airframe's state at t = 0 (one value per airframe state; the actuator starts at
    /// rest). The onboard rigid model starts at the rigid attitude and rate of that state.
    pub fn set_initial(&mut self, airframe_state: &[f64]) -> CoreResult<()> {
        let na = self.theta;
        if airframe_state.len() != self.plant.x.len() - na {
            return Err(CoreError::InvalidInput {
                name: "initial",
                reason: "the initial state needs one value per airframe state",
            });
        }
        if airframe_state.iter().any(|v| v.is_nan() || v.abs() > 1e6) {
            return Err(CoreError::InvalidInput {
                name: "initial",
                reason: "initial state must be finite, every value |x| <= 1e6",
            });
        }
        self.plant.x[na..].copy_from_slice(airframe_state);
        let theta = dot(&self.plant.c_rigid, &self.plant.x);
        let rate = if self.rigid_layout {
            airframe_state[1]
        } else {
            dot(&self.plant.c_rate, &self.plant.x)
        };
        if let Some(m) = &mut self.model {
            let t = m.x.len() - 3;
            m.x[t] = theta;
            m.x[t + 1] = rate;
        }
        Ok(())
    }

    /// The configuration.
    pub fn config(&self) -> &LoopConfig {
        &self.cfg
    }

    /// Current plant state `[actuator states, airframe states]`.
    pub fn state(&self) -> &[f64] {
        &self.plant.x
    }

    /// One control sample with the pitch reference `theta_ref` at t_n: sense, filter, estimate,
    /// control, then advance the plant to t_(n+1). Returns the sample at t_n.
    #[inline]
    pub fn step(&mut self, theta_ref: f64) -> Sample {
        let [theta_t, rate_t, theta, theta_b, deflection] = self.plant.outputs();
        let x = &self.plant.x;
        // each channel: roll-off, then its fixed notches (Eq. 6.26)
        let mut z = [theta_t, rate_t];
        for (ch, zc) in z.iter_mut().enumerate() {
            let chain = &self.chains[ch];
            if let Some(f) = &chain.rolloff {
                *zc = self.lp[ch].process(f, *zc);
            }
            let n = chain.notches().len();
            for (st, c) in self.chain_state[ch][..n]
                .iter_mut()
                .zip(&self.chain_coef[ch][..n])
            {
                *zc = st.process(c, *zc);
            }
        }
        let mut residual = f64::NAN;
        let mut notch_frequency = f64::NAN;
        let mut notch_frequencies = [f64::NAN; MAX_ADAPTIVE_SECTIONS];
        // then the loop's notch on the channels that take it
        let takes = [self.chains[0].notch, self.chains[1].notch];
        if let Some(model) = &self.model {
            residual = theta_t - model.x[model.x.len() - 3];
            let input = match &self.cfg.estimator_prefilter {
                Some(f) => self.prefilter.process(f, residual),
                None => residual,
            };
            // tiny inputs flushed to zero (subnormal protection, see plant::FLUSH_BELOW)
            let input = if input.abs() < super::plant::FLUSH_BELOW {
                0.0
            } else {
                input
            };
            if let Some(est) = &mut self.adaptive {
                est.update(input);
                let c = est.coefficients();
                notch_frequency = est.frequency();
                notch_frequencies[0] = notch_frequency;
                for (ch, zc) in z.iter_mut().enumerate() {
                    if takes[ch] {
                        *zc = self.notch_state[ch][0].process(&c, *zc);
                    }
                }
            } else if let Some(est) = &mut self.cascade {
                // Eq. 6.4.2–6.4.5 on the estimator input; its applied sections filter the
                // channels in cascade order (Eq. 6.27)
                est.update(input);
                for (k, sec) in est.sections().iter().enumerate() {
                    let c = sec.coefficients();
                    notch_frequencies[k] = sec.frequency();
                    for (ch, zc) in z.iter_mut().enumerate() {
                        if takes[ch] {
                            *zc = self.notch_state[ch][k].process(&c, *zc);
                        }
                    }
                }
                notch_frequency = notch_frequencies[0];
            }
        } else if let Some(c) = &self.fixed {
            notch_frequency = c.frequency(self.cfg.fs);
            notch_frequencies[0] = notch_frequency;
            for (ch, zc) in z.iter_mut().enumerate() {
                if takes[ch] {
                    *zc = self.notch_state[ch][0].process(c, *zc);
                }
            }
        }
        let [zt, zr] = z;
        let g = &self.cfg.controller;
        let e = zt - theta_ref;
        let lim = self.cfg.actuator.deflection_limit;
        let u = (g.kp * e + g.kd * zr + g.ki * self.integral).clamp(-lim, lim);
        self.integral += self.period * e;
        let applied = if self.cfg.delay_samples == 1 {
            core::mem::replace(&mut self.u_prev, u)
        } else {
            u
        };
        let sample = Sample {
            time: self.n as f64 * self.period,
            delta: x[DELTA],
            delta_cmd: u,
            theta,
            theta_b,
            theta_t,
            rate_t,
            deflection,
            notch_frequency,
            notch_frequencies,
            residual,
        };
        self.plant.advance(applied, &self.cfg.actuator);
        if let Some(m) = &mut self.model {
            m.advance(applied, &self.cfg.actuator);
            // x̂(n+1) = Φx̂(n) + Γu(n) + L·(θT(n) − θ̂(n)): the predictor observer
            if residual.is_finite() {
                for (i, l) in self.observer_gain.iter().enumerate() {
                    let t = m.x.len() - 3;
                    m.x[t + i] += l * residual;
                }
            }
        }
        self.n += 1;
        sample
    }

    /// The sensed and plant values at the current time without running the controller (the
    /// command is NaN): the last entry of a run that diverged.
    pub fn peek(&self) -> Sample {
        let x = &self.plant.x;
        let f = self.notch_frequencies();
        Sample {
            time: self.time(),
            delta: x[DELTA],
            delta_cmd: f64::NAN,
            theta: dot(&self.plant.c_rigid, x),
            theta_b: dot(&self.plant.c_slope, x),
            theta_t: dot(&self.plant.c_theta, x),
            rate_t: dot(&self.plant.c_rate, x),
            deflection: dot(&self.plant.c_defl, x),
            notch_frequency: f[0],
            notch_frequencies: f,
            residual: f64::NAN,
        }
    }

    /// Number of notch sections whose centres a sample records: the cascade's sections, 1 for
    /// one notch, 0 without.
    pub fn sections(&self) -> usize {
        match (&self.cascade, &self.adaptive, &self.fixed) {
            (Some(c), _, _) => c.len(),
            (None, Some(_), _) | (None, None, Some(_)) => 1,
            _ => 0,
        }
    }

    /// The current centre of every notch section [Hz] (NaN beyond [`Self::sections`]).
    pub fn notch_frequencies(&self) -> [f64; MAX_ADAPTIVE_SECTIONS] {
        let mut f = [f64::NAN; MAX_ADAPTIVE_SECTIONS];
        if let Some(c) = &self.cascade {
            for (fk, s) in f.iter_mut().zip(c.sections()) {
                *fk = s.frequency();
            }
        } else if let Some(a) = &self.adaptive {
            f[0] = a.frequency();
        } else if let Some(c) = &self.fixed {
            f[0] = c.frequency(self.cfg.fs);
        }
        f
    }

    /// `true` while every plant state is finite and |θb| ≤ the divergence bound.
    pub fn is_bounded(&self) -> bool {
        let x = &self.plant.x;
        x.iter().all(|v| v.is_finite())
            && dot(&self.plant.c_slope, x).abs() <= self.cfg.divergence_bound
    }

    /// Time of the next sample.
    pub fn time(&self) -> f64 {
        self.n as f64 * self.period
    }
}

/// A simulated run: named arrays, one entry per control sample.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoopResponse {
    /// t_n [s]
    pub time: Vec<f64>,
    /// actuator deflection [rad]
    pub delta: Vec<f64>,
    /// actuator command [rad]
    pub delta_cmd: Vec<f64>,
    /// rigid pitch θ [rad]
    pub theta: Vec<f64>,
    /// bending slope at the IMU θb [rad]
    pub theta_b: Vec<f64>,
    /// sensed θT [rad]
    pub theta_t: Vec<f64>,
    /// sensed θ̇T [rad/s]
    pub rate_t: Vec<f64>,
    /// IMU bending deflection [m]
    pub deflection: Vec<f64>,
    /// notch centre in use [Hz] (NaN without notch; the first section's with a cascade)
    pub notch_frequency: Vec<f64>,
    /// number of notch sections recorded in `notch_frequencies` (0 without notch)
    pub sections: usize,
    /// the centre of every section [Hz], sample-major: `notch_frequencies[i·sections + k]` is
    /// section k at sample i
    pub notch_frequencies: Vec<f64>,
    /// estimator input [rad] (NaN unless adaptive)
    pub residual: Vec<f64>,
    /// `Some(t)` if the run stopped at t because the state left the divergence bound
    pub diverged_at: Option<f64>,
}

impl LoopResponse {
    fn with_capacity(n: usize, sections: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            sections,
            notch_frequencies: Vec::with_capacity(n * sections),
            time: v(),
            delta: v(),
            delta_cmd: v(),
            theta: v(),
            theta_b: v(),
            theta_t: v(),
            rate_t: v(),
            deflection: v(),
            notch_frequency: v(),
            residual: v(),
            diverged_at: None,
        }
    }

    fn push(&mut self, s: &Sample) {
        self.time.push(s.time);
        self.delta.push(s.delta);
        self.delta_cmd.push(s.delta_cmd);
        self.theta.push(s.theta);
        self.theta_b.push(s.theta_b);
        self.theta_t.push(s.theta_t);
        self.rate_t.push(s.rate_t);
        self.deflection.push(s.deflection);
        self.notch_frequency.push(s.notch_frequency);
        self.notch_frequencies
            .extend_from_slice(&s.notch_frequencies[..self.sections]);
        self.residual.push(s.residual);
    }
}

/// Run `n_samples` control samples from the state already set in `lp` with the pitch reference
/// `reference` (one value per sample, or empty for zero). A run that leaves the divergence bound
/// stops there and reports it in [`LoopResponse::diverged_at`] (the time of the first state
/// outside the bound); the samples kept are the ones inside it, all finite.
pub fn run(lp: &mut ClosedLoop, n_samples: usize, reference: &[f64]) -> CoreResult<LoopResponse> {
    run_until(lp, n_samples, reference, crate::parallel::Cancel::never())
}

/// Samples looked at between two looks at the cancel flag of [`run_until`].
const CANCEL_STRIDE: usize = 1024;

/// [`run`] that stops when `cancel` is set ([`CoreError::Interrupted`]; it looks at the flag
/// every [`CANCEL_STRIDE`] samples).
pub fn run_until(
    lp: &mut ClosedLoop,
    n_samples: usize,
    reference: &[f64],
    cancel: &crate::parallel::Cancel,
) -> CoreResult<LoopResponse> {
    if !reference.is_empty() && reference.len() != n_samples {
        return Err(CoreError::InvalidInput {
            name: "reference",
            reason: "one reference value per sample (or none)",
        });
    }
    if reference.iter().any(|v| !v.is_finite()) {
        return Err(CoreError::InvalidInput {
            name: "reference",
            reason: "reference values must be finite",
        });
    }
    if n_samples == 0 || n_samples > MAX_SAMPLES {
        return Err(CoreError::InvalidParameter {
            name: "n_samples",
            allowed: "1 <= n_samples <= 2e6 (MAX_SAMPLES)",
            value: n_samples as f64,
        });
    }
    let mut out = LoopResponse::with_capacity(n_samples, lp.sections());
    for i in 0..n_samples {
        if i % CANCEL_STRIDE == 0 {
            cancel.check()?;
        }
        let r = if reference.is_empty() {
            0.0
        } else {
            reference[i]
        };
        let s = lp.step(r);
        if !s.is_finite() {
            // a state so large that the controller's arithmetic overflows: divergence, and the
            // sample is not kept (every kept sample is finite)
            out.diverged_at = Some(s.time);
            break;
        }
        out.push(&s);
        if !lp.is_bounded() {
            out.diverged_at = Some(lp.time());
            break;
        }
    }
    Ok(out)
}

/// The number of control samples of a run of `t_end` seconds at `fs`: `max(1, round(t_end·fs))`,
/// at most [`MAX_SAMPLES`].
pub fn sample_count(t_end: f64, fs: f64) -> CoreResult<usize> {
    crate::error::check_closed("fs", fs, 1.0, 1e6, "1 <= fs <= 1e6 Hz")?;
    crate::error::check_open(
        "t_end",
        t_end,
        0.0,
        MAX_SAMPLES as f64 / fs + 0.5 / fs,
        "0 < t_end <= 2e6 samples / fs (MAX_SAMPLES control samples per run)",
    )?;
    let n = (t_end * fs).round().max(1.0) as usize;
    if n > MAX_SAMPLES {
        return Err(CoreError::InvalidParameter {
            name: "t_end",
            allowed: "0 < t_end <= 2e6 samples / fs (MAX_SAMPLES control samples per run)",
            value: t_end,
        });
    }
    Ok(n)
}

/// Build the loop around `airframe`, set the airframe's initial state (`None`: at rest) and run
/// `t_end` seconds (`round(t_end·fs)` samples).
pub fn simulate(
    cfg: LoopConfig,
    airframe: &Airframe,
    t_end: f64,
    reference: &[f64],
    initial: Option<&[f64]>,
) -> CoreResult<LoopResponse> {
    simulate_until(
        cfg,
        airframe,
        t_end,
        reference,
        initial,
        crate::parallel::Cancel::never(),
    )
}

/// [`simulate`] that stops when `cancel` is set ([`run_until`]).
pub fn simulate_until(
    cfg: LoopConfig,
    airframe: &Airframe,
    t_end: f64,
    reference: &[f64],
    initial: Option<&[f64]>,
    cancel: &crate::parallel::Cancel,
) -> CoreResult<LoopResponse> {
    let n = sample_count(t_end, cfg.fs)?;
    let mut lp = ClosedLoop::new(cfg, airframe)?;
    if let Some(x0) = initial {
        lp.set_initial(x0)?;
    }
    run_until(&mut lp, n, reference, cancel)
}
