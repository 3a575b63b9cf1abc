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
//! at construction; K may be non-symmetric (follower force). Each step applies the stored factors
//! P K_eff = L U by a permutation and two column-oriented triangular substitutions on flat
//! column-major storage (the same operations as `nalgebra::LU::solve_mut`, without its generic
//! dimension machinery, which dominates the cost at N = 8). The default γ = ½, β = ¼ (average
//! acceleration, the trapezoidal rule) is unconditionally stable and second-order accurate.

use super::{check_dt, check_force, load_state, within_bound, Damping, ModalSystem, Stepper};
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
    /// L (strictly lower, unit diagonal implied) and U (upper) of P·K_eff = L·U, column-major
    lu: Vec<f64>,
    /// 1 / Uᵢᵢ
    inv_diag: Vec<f64>,
    /// row i of P·x is x[perm[i]]
    perm: Vec<usize>,
    dt: f64,
    gamma: f64,
    c: [f64; 6],
    t0: f64,
    n_steps: u64,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    /// force that `a` was computed with
    force: f64,
    rhs: Vec<f64>,
    tmp: Vec<f64>,
    diverged: bool,
}

impl Newmark {
    /// Factor K + γ/(β dt)·C + 1/(β dt²)·I for the step `dt`. The state starts at rest at t = 0
    /// with zero force; use [`Stepper::set_state`] to change it.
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
        let (l, u) = (lu.l(), lu.u());
        let mut packed = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                packed[j * n + i] = if i > j { l[(i, j)] } else { u[(i, j)] };
            }
        }
        let inv_diag = (0..n).map(|i| 1.0 / u[(i, i)]).collect();
        let mut idx = DVector::from_fn(n, |i, _| i as f64);
        lu.p().permute_rows(&mut idx);
        let perm = idx.iter().map(|&x| x as usize).collect();
        let z = vec![0.0; n];
        Ok(Newmark {
            sys: sys.clone(),
            lu: packed,
            inv_diag,
            perm,
            dt,
            gamma,
            c,
            t0: 0.0,
            n_steps: 0,
            q: z.clone(),
            v: z.clone(),
            a: z.clone(),
            force: 0.0,
            rhs: z.clone(),
            tmp: z,
            diverged: false,
        })
    }

    /// Current acceleration q̈ (consistent with the last force).
    pub fn qddot(&self) -> &[f64] {
        &self.a
    }

    /// The system being integrated.
    pub fn system(&self) -> &ModalSystem {
        &self.sys
    }

    /// tmp ← K_eff⁻¹ rhs from P K_eff = L U: tmp = P rhs, L y = tmp, U x = y (in place).
    /// K_eff was checked non-singular at construction.
    #[inline]
    fn solve_rhs_into_tmp(&mut self) {
        let n = self.tmp.len();
        let x = &mut self.tmp;
        for (xi, &p) in x.iter_mut().zip(&self.perm) {
            *xi = self.rhs[p];
        }
        for j in 0..n {
            let xj = x[j];
            let col = &self.lu[j * n + j + 1..(j + 1) * n];
            for (xi, l) in x[j + 1..].iter_mut().zip(col) {
                *xi -= l * xj;
            }
        }
        for j in (0..n).rev() {
            x[j] *= self.inv_diag[j];
            let xj = x[j];
            let col = &self.lu[j * n..j * n + j];
            for (xi, u) in x[..j].iter_mut().zip(col) {
                *xi -= u * xj;
            }
        }
    }
}

impl Stepper for Newmark {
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
        if !t.is_finite() {
            return Err(CoreError::InvalidParameter {
                name: "t",
                allowed: "a finite time",
                value: t,
            });
        }
        let force = check_force(force)?;
        load_state(self.dim(), q, qdot, &mut self.q, &mut self.v)?;
        self.sys.acceleration(&self.q, &self.v, force, &mut self.a);
        self.force = force;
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
        let [a0, a1, a2, a3, a4, a5] = self.c;
        // A force jump at tₙ (zero-order hold): aₙ = b Fₙ − K qₙ − C q̇ₙ is linear in F.
        if f_start != self.force {
            let df = f_start - self.force;
            for (a, b) in self.a.iter_mut().zip(self.sys.force_vector().iter()) {
                *a += df * b;
            }
        }
        let b = self.sys.force_vector().as_slice();
        let (q, v, a) = (&self.q, &self.v, &self.a);
        let qva = || q.iter().zip(v).zip(a).map(|((q, v), a)| (*q, *v, *a));
        for (r, (&bi, (qi, vi, ai))) in self.rhs.iter_mut().zip(b.iter().zip(qva())) {
            *r = bi * f_end + a0 * qi + a2 * vi + a3 * ai;
        }
        match self.sys.damping() {
            Damping::None => {}
            Damping::Diagonal(d) => {
                for (r, (&di, (qi, vi, ai))) in self.rhs.iter_mut().zip(d.iter().zip(qva())) {
                    *r += di * (a1 * qi + a4 * vi + a5 * ai);
                }
            }
            Damping::Full(cm) => {
                for (t, (qi, vi, ai)) in self.tmp.iter_mut().zip(qva()) {
                    *t = a1 * qi + a4 * vi + a5 * ai;
                }
                // rhs += C·tmp
                for (col, &tj) in cm.as_slice().chunks_exact(self.tmp.len()).zip(&self.tmp) {
                    for (r, c) in self.rhs.iter_mut().zip(col) {
                        *r += c * tj;
                    }
                }
            }
        }
        self.solve_rhs_into_tmp();
        let (g, dt) = (self.gamma, self.dt);
        let state = self
            .q
            .iter_mut()
            .zip(self.v.iter_mut())
            .zip(self.a.iter_mut());
        for (&q1, ((qi, vi), ai)) in self.tmp.iter().zip(state) {
            let acc1 = a0 * (q1 - *qi) - a2 * *vi - a3 * *ai;
            *vi += dt * ((1.0 - g) * *ai + g * acc1);
            *ai = acc1;
            *qi = q1;
        }
        self.force = f_end;
        self.n_steps += 1;
        if !within_bound(&self.q, &self.v, self.sys.divergence_bound()) {
            self.diverged = true;
            return Err(CoreError::Diverged { time: self.time() });
        }
        Ok(())
    }
}
