//! Newmark-β for q̈ + C q̇ + K q = b·F(t), M = I (paper §4.2).
//!
//! With aₙ = q̈ₙ and the constants
//! a₀ = 1/(β dt²), a₁ = γ/(β dt), a₂ = 1/(β dt), a₃ = 1/(2β) − 1, a₄ = γ/β − 1,
//! a₅ = dt/2·(γ/β − 2), one step solves (Bathe, *Finite Element Procedures*, Table 9.3)
//!
//! ```text
//!     (K + a₀ I + a₁ C) qₙ₊₁ = b Fₙ₊₁ + (a₀ qₙ + a₂ q̇ₙ + a₃ aₙ) + C (a₁ qₙ + a₄ q̇ₙ + a₅ aₙ)
//!     aₙ₊₁ = a₀ (qₙ₊₁ − qₙ) − a₂ q̇ₙ − a₃ aₙ
//!     q̇ₙ₊₁ = q̇ₙ + dt ((1 − γ) aₙ + γ aₙ₊₁)
//! ```
//!
//! The effective matrix K_eff = K + a₀ I + a₁ C is LU-factored (nalgebra, partial pivoting) once,
//! at construction; K may be non-symmetric (follower force). Since aₙ = b Fₙ − K qₙ − C q̇ₙ holds
//! after every step (the rule enforces equilibrium at tₙ₊₁) and on [`Stepper::set_state`], one
//! step is an affine map of zₙ = (qₙ, q̇ₙ) (docs/theory.md §5, Eq. 5.1):
//!
//! ```text
//!     zₙ₊₁ = S zₙ + s₀ Fₙ + s₁ Fₙ₊₁
//! ```
//!
//! S (2N × 2N) and s₀, s₁ are the step above applied, through the LU factors, to the unit
//! states and forces at construction. Each step is then one dense matrix–vector product on flat
//! column-major storage, with no dependent triangular substitutions, compiled for the size of z
//! up to 2N = 32 (`matvec`: the accumulator in registers, the same sums in the same order). A force jump at
//! tₙ (zero-order hold) is the aₙ of Fₙ, as in the recurrence. The default γ = ½, β = ¼ (average
//! acceleration, the trapezoidal rule) is unconditionally stable and second-order accurate.

use super::{
    check_dt, check_force, check_time, load_state, within_bound, Damping, ModalSystem, Stepper,
};
use crate::error::{CoreError, CoreResult};
use nalgebra::DVector;

/// The Newmark parameters γ and β.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkParams {
    /// γ ∈ [½, 1] (½: no numerical damping).
    pub gamma: f64,
    /// β ∈ (0, ½] (¼ with γ = ½: average acceleration).
    pub beta: f64,
}

impl Default for NewmarkParams {
    /// Average acceleration: γ = ½, β = ¼.
    fn default() -> Self {
        NewmarkParams {
            gamma: 0.5,
            beta: 0.25,
        }
    }
}

/// Newmark-β stepper (see the module docs for the recurrence).
#[derive(Debug, Clone)]
pub struct Newmark {
    sys: ModalSystem,
    /// [S | s₀ | s₁], 2N rows, 2N + 2 columns, column-major (Eq. 5.1)
    step_matrix: Vec<f64>,
    dt: f64,
    t0: f64,
    n_steps: u64,
    /// zₙ = (qₙ, q̇ₙ)
    z: Vec<f64>,
    /// zₙ₊₁ while it is formed
    next: Vec<f64>,
    diverged: bool,
}

impl Newmark {
    /// Factor K + γ/(β dt)·C + 1/(β dt²)·I for the step `dt` and form the step matrix. The
    /// state starts at rest at t = 0 with zero force; use [`Stepper::set_state`] to change it.
    ///
    /// Errors: `dt` not finite or ≤ 0, γ or β out of range, a singular effective matrix.
    pub fn new(sys: &ModalSystem, dt: f64, params: NewmarkParams) -> CoreResult<Self> {
        let dt = check_dt(dt)?;
        let NewmarkParams { gamma, beta } = params;
        if !(0.5..=1.0).contains(&gamma) {
            return Err(CoreError::InvalidParameter {
                name: "gamma",
                allowed: "0.5 <= gamma <= 1",
                value: gamma,
            });
        }
        if !(beta > 0.0 && beta <= 0.5) {
            return Err(CoreError::InvalidParameter {
                name: "beta",
                allowed: "0 < beta <= 0.5",
                value: beta,
            });
        }
        let c = [
            1.0 / (beta * dt * dt),
            gamma / (beta * dt),
            1.0 / (beta * dt),
            0.5 / beta - 1.0,
            gamma / beta - 1.0,
            0.5 * dt * (gamma / beta - 2.0),
        ];
        let n = sys.dim();
        let mut keff = sys.stiffness().clone();
        for i in 0..n {
            keff[(i, i)] += c[0];
        }
        match sys.damping() {
            Damping::None => {}
            Damping::Diagonal(d) => {
                for i in 0..n {
                    keff[(i, i)] += c[1] * d[i];
                }
            }
            Damping::Full(cm) => keff += cm * c[1],
        }
        if keff.iter().any(|x| !x.is_finite()) {
            return Err(CoreError::InvalidParameter {
                name: "dt",
                allowed: "a step for which K + gamma/(beta dt) C + I/(beta dt^2) is finite",
                value: dt,
            });
        }
        let lu = keff.lu();
        let u_diag = lu.u().diagonal();
        let umax = u_diag.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let umin = u_diag.iter().fold(f64::INFINITY, |m, x| m.min(x.abs()));
        if !lu.is_invertible() || umin.is_nan() || umin <= 1e-14 * umax {
            return Err(CoreError::InvalidParameter {
                name: "dt",
                allowed: "a step for which K + gamma/(beta dt) C + I/(beta dt^2) is non-singular",
                value: dt,
            });
        }
        // Column j of [S | s₀ | s₁] is the step of the recurrence from the j-th unit input.
        let m = 2 * n;
        let mut step_matrix = vec![0.0; m * (m + 2)];
        let mut acc = vec![0.0; n];
        for (j, col) in step_matrix.chunks_exact_mut(m).enumerate() {
            let (mut q, mut v) = (vec![0.0; n], vec![0.0; n]);
            let (mut f0, mut f1) = (0.0, 0.0);
            match j {
                j if j < n => q[j] = 1.0,
                j if j < m => v[j - n] = 1.0,
                j if j == m => f0 = 1.0,
                _ => f1 = 1.0,
            }
            sys.acceleration(&q, &v, f0, &mut acc);
            let (q_av, c_av): (DVector<f64>, DVector<f64>) = (
                DVector::from_fn(n, |i, _| c[0] * q[i] + c[2] * v[i] + c[3] * acc[i]),
                DVector::from_fn(n, |i, _| c[1] * q[i] + c[4] * v[i] + c[5] * acc[i]),
            );
            let damp = match sys.damping() {
                Damping::None => DVector::zeros(n),
                Damping::Diagonal(d) => d.component_mul(&c_av),
                Damping::Full(cm) => cm * &c_av,
            };
            let rhs = sys.force_vector() * f1 + q_av + damp;
            let q1 = lu.solve(&rhs).ok_or(CoreError::InvalidParameter {
                name: "dt",
                allowed: "a step for which K + gamma/(beta dt) C + I/(beta dt^2) is non-singular",
                value: dt,
            })?;
            for i in 0..n {
                let a1 = c[0] * (q1[i] - q[i]) - c[2] * v[i] - c[3] * acc[i];
                col[i] = q1[i];
                col[n + i] = v[i] + dt * ((1.0 - gamma) * acc[i] + gamma * a1);
            }
        }
        if step_matrix.iter().any(|x| !x.is_finite()) {
            return Err(CoreError::InvalidParameter {
                name: "dt",
                allowed: "a step for which the Newmark step matrix is finite",
                value: dt,
            });
        }
        Ok(Newmark {
            sys: sys.clone(),
            step_matrix,
            dt,
            t0: 0.0,
            n_steps: 0,
            z: vec![0.0; m],
            next: vec![0.0; m],
            diverged: false,
        })
    }

    /// Current acceleration q̈ = b F − K q − C q̇ for the force `force` at the current time,
    /// written into `out` (length N).
    pub fn qddot(&self, force: f64, out: &mut [f64]) -> CoreResult<()> {
        let n = self.dim();
        if out.len() != n {
            return Err(CoreError::InvalidInput {
                name: "out",
                reason: "must hold one value per mode",
            });
        }
        self.sys
            .acceleration(&self.z[..n], &self.z[n..], force, out);
        Ok(())
    }

    /// The system being integrated.
    pub fn system(&self) -> &ModalSystem {
        &self.sys
    }
}

impl Stepper for Newmark {
    fn dim(&self) -> usize {
        self.z.len() / 2
    }
    fn dt(&self) -> f64 {
        self.dt
    }
    fn time(&self) -> f64 {
        self.t0 + self.n_steps as f64 * self.dt
    }
    fn q(&self) -> &[f64] {
        &self.z[..self.z.len() / 2]
    }
    fn qdot(&self) -> &[f64] {
        &self.z[self.z.len() / 2..]
    }
    fn steps(&self) -> u64 {
        self.n_steps
    }

    fn set_state(&mut self, t: f64, q: &[f64], qdot: &[f64], force: f64) -> CoreResult<()> {
        check_time(t)?;
        check_force(force)?;
        let n = self.dim();
        let (q_buf, v_buf) = self.next.split_at_mut(n);
        load_state(n, q, qdot, q_buf, v_buf)?;
        self.z.copy_from_slice(&self.next);
        self.t0 = t;
        self.n_steps = 0;
        self.diverged = false;
        Ok(())
    }

    /// One Newmark step; `f_mid` is not used (the rule only samples the ends of the step).
    fn step_with_midpoint(&mut self, f_start: f64, _f_mid: f64, f_end: f64) -> CoreResult<()> {
        if self.diverged {
            return Err(CoreError::Diverged { time: self.time() });
        }
        let f_start = check_force(f_start)?;
        let f_end = check_force(f_end)?;
        let m = self.z.len();
        // zₙ₊₁ = s₀ Fₙ + s₁ Fₙ₊₁ + Σⱼ S[:, j] zₙ[j]  (Eq. 5.1), as column axpys at the size of z
        let (s, forcing) = self.step_matrix.split_at(m * m);
        let (s0, s1) = forcing.split_at(m);
        crate::matvec::affine(
            s,
            &self.z,
            |i| s0[i] * f_start + s1[i] * f_end,
            |v| v,
            &mut self.next,
        );
        core::mem::swap(&mut self.z, &mut self.next);
        self.n_steps += 1;
        let (q, v) = self.z.split_at(m / 2);
        if !within_bound(q, v, self.sys.divergence_bound()) {
            self.diverged = true;
            return Err(CoreError::Diverged { time: self.time() });
        }
        Ok(())
    }
}
