//! Classical fixed-step fourth-order Runge–Kutta (MATLAB `ode4`), paper §4.2.
//!
//! On the first-order form z = (q, q̇), ż = g(t, z) = (q̇, b F(t) − K q − C q̇), one step of
//! length h is
//!
//! ```text
//!     k₁ = g(tₙ, zₙ)
//!     k₂ = g(tₙ + h/2, zₙ + h/2 k₁)
//!     k₃ = g(tₙ + h/2, zₙ + h/2 k₂)
//!     k₄ = g(tₙ + h,   zₙ + h k₃)
//!     zₙ₊₁ = zₙ + h/6 (k₁ + 2k₂ + 2k₃ + k₄)
//! ```
//!
//! so F is sampled at the start, middle (twice) and end of the step. The rule is explicit: it is
//! stable only while h·|s| stays inside its stability region for every eigenvalue s of the
//! first-order system (|h ω| < 2√2 on the imaginary axis); beyond it the run diverges, which is
//! reported as [`crate::CoreError::Diverged`].

use super::{check_dt, check_force, check_time, load_state, within_bound, ModalSystem, Stepper};
use crate::error::{CoreError, CoreResult};

/// RK4 stepper (see the module docs).
#[derive(Debug, Clone)]
pub struct Rk4 {
    sys: ModalSystem,
    dt: f64,
    t0: f64,
    n_steps: u64,
    q: Vec<f64>,
    v: Vec<f64>,
    // stage workspace: trial state and the four slopes of q̇ (the slopes of q are the trial q̇)
    qt: Vec<f64>,
    vt: Vec<f64>,
    kq: Vec<f64>,
    kv: Vec<f64>,
    acc: Vec<f64>,
    diverged: bool,
}

impl Rk4 {
    /// A stepper with step `dt`, starting at rest at t = 0.
    ///
    /// Errors: `dt` not finite or ≤ 0.
    pub fn new(sys: &ModalSystem, dt: f64) -> CoreResult<Self> {
        let dt = check_dt(dt)?;
        let z = vec![0.0; sys.dim()];
        Ok(Rk4 {
            sys: sys.clone(),
            dt,
            t0: 0.0,
            n_steps: 0,
            q: z.clone(),
            v: z.clone(),
            qt: z.clone(),
            vt: z.clone(),
            kq: z.clone(),
            kv: z.clone(),
            acc: z,
            diverged: false,
        })
    }

    /// The system being integrated.
    pub fn system(&self) -> &ModalSystem {
        &self.sys
    }
}

/// qt = q + s·kq, vt = v + s·kv.
#[inline]
fn trial(qt: &mut [f64], vt: &mut [f64], q: &[f64], v: &[f64], kq: &[f64], kv: &[f64], s: f64) {
    for (qt, (q, kq)) in qt.iter_mut().zip(q.iter().zip(kq)) {
        *qt = q + s * kq;
    }
    for (vt, (v, kv)) in vt.iter_mut().zip(v.iter().zip(kv)) {
        *vt = v + s * kv;
    }
}

/// The next trial state from the current one (kq = vt, kv = acc): qt = q + s·vt, vt = v + s·acc.
#[inline]
fn trial_in_place(qt: &mut [f64], vt: &mut [f64], q: &[f64], v: &[f64], acc: &[f64], s: f64) {
    for ((qt, vt), ((q, v), a)) in qt
        .iter_mut()
        .zip(vt.iter_mut())
        .zip(q.iter().zip(v).zip(acc))
    {
        *qt = q + s * *vt;
        *vt = v + s * a;
    }
}

/// (kq, kv) += w·(vt, acc).
#[inline]
fn accumulate(kq: &mut [f64], kv: &mut [f64], vt: &[f64], acc: &[f64], w: f64) {
    for (k, x) in kq.iter_mut().zip(vt) {
        *k += w * x;
    }
    for (k, x) in kv.iter_mut().zip(acc) {
        *k += w * x;
    }
}

impl Stepper for Rk4 {
    fn dim(&self) -> usize {
        self.q.len()
    }
    fn dt(&self) -> f64 {
        self.dt
    }
    fn time(&self) -> f64 {
        self.t0 + self.n_steps as f64 * self.dt
    }
    fn q(&self) -> &[f64] {
        &self.q
    }
    fn qdot(&self) -> &[f64] {
        &self.v
    }
    fn steps(&self) -> u64 {
        self.n_steps
    }

    fn set_state(&mut self, t: f64, q: &[f64], qdot: &[f64], force: f64) -> CoreResult<()> {
        check_time(t)?;
        check_force(force)?;
        load_state(self.dim(), q, qdot, &mut self.q, &mut self.v)?;
        self.t0 = t;
        self.n_steps = 0;
        self.diverged = false;
        Ok(())
    }

    fn step_with_midpoint(&mut self, f_start: f64, f_mid: f64, f_end: f64) -> CoreResult<()> {
        if self.diverged {
            return Err(CoreError::Diverged { time: self.time() });
        }
        let f_start = check_force(f_start)?;
        let f_mid = check_force(f_mid)?;
        let f_end = check_force(f_end)?;
        let h = self.dt;
        // Stage 1: k₁ = (v, acc(q, v, F₀)); (kq, kv) accumulate k₁ + 2k₂ + 2k₃.
        self.sys
            .acceleration(&self.q, &self.v, f_start, &mut self.acc);
        self.kq.copy_from_slice(&self.v);
        self.kv.copy_from_slice(&self.acc);
        trial(
            &mut self.qt,
            &mut self.vt,
            &self.q,
            &self.v,
            &self.v,
            &self.acc,
            0.5 * h,
        );
        // Stages 2 and 3: k₂, k₃ = (vt, acc(qt, vt, F½)), each followed by the next trial state
        // (k of q is the trial q̇ vt itself: qt = q + s·vt is formed before vt is overwritten).
        for s in [0.5 * h, h] {
            self.sys
                .acceleration(&self.qt, &self.vt, f_mid, &mut self.acc);
            accumulate(&mut self.kq, &mut self.kv, &self.vt, &self.acc, 2.0);
            trial_in_place(&mut self.qt, &mut self.vt, &self.q, &self.v, &self.acc, s);
        }
        // Stage 4: k₄ = (vt, acc(qt, vt, F₁)); z += h/6 (k₁ + 2k₂ + 2k₃ + k₄).
        self.sys
            .acceleration(&self.qt, &self.vt, f_end, &mut self.acc);
        let w = h / 6.0;
        let ks = self
            .kq
            .iter()
            .zip(&self.vt)
            .zip(self.kv.iter().zip(&self.acc));
        for ((q, v), ((kq, k4q), (kv, k4v))) in self.q.iter_mut().zip(self.v.iter_mut()).zip(ks) {
            *q += w * (kq + k4q);
            *v += w * (kv + k4v);
        }
        self.n_steps += 1;
        if !within_bound(&self.q, &self.v, self.sys.divergence_bound()) {
            self.diverged = true;
            return Err(CoreError::Diverged { time: self.time() });
        }
        Ok(())
    }
}
