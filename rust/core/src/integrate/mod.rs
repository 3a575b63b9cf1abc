//! Time integration of the modal equations of the jointed beam (paper §4.2, Eq. 11–12).
//!
//! The Ritz model with mass-normalised modes (M = I) is
//!
//! ```text
//!     q̈ + C q̇ + K q = b · F(t)                                  (Eq. 11, M = I)
//! ```
//!
//! with `K` = K(P0) = K0 − P0·G + P0·F the non-symmetric N×N stiffness (Eq. 12), `C` an optional
//! damping matrix (modal damping: C = diag(2 ζᵢ λᵢ²)), `b` the generalized force of a unit
//! transverse force (bᵢ = φᵢ(x_F), Eq. 12) and `F(t)` a scalar force history.
//!
//! Two fixed-step integrators, both driven one step at a time through [`Stepper`] (the closed
//! loop changes the force between steps) or over a whole uniform grid with [`Stepper::run`]:
//!
//! * [`Newmark`]: Newmark-β, by default the average-acceleration rule (γ = ½, β = ¼), which is
//!   unconditionally stable and conserves the energy ½q̇ᵀq̇ + ½qᵀKq of an unforced, undamped system with
//!   symmetric `K`. The effective matrix K + γ/(β dt)·C + 1/(β dt²)·I is LU-factored once.
//! * [`Rk4`]: the classical fixed-step fourth-order Runge–Kutta rule (MATLAB `ode4`) on the
//!   first-order form ż = [q̇; b F − K q − C q̇].
//!
//! Every step is allocation-free (the workspace is allocated at construction) and checked: a
//! non-finite force is an [`CoreError::InvalidParameter`], a state that stops being finite or
//! leaves the divergence bound is [`CoreError::Diverged`] with the time of the step — never a
//! silent NaN. After a divergence the stepper refuses to step until [`Stepper::set_state`].
//!
//! ```
//! use flexlv_core::integrate::{ModalSystem, Newmark, Stepper};
//! // one mode, ω = 2: q̈ + 4 q = F
//! let sys = ModalSystem::new(1, &[4.0], None, &[1.0]).unwrap();
//! let mut nm = Newmark::new(&sys, 1e-3, Default::default()).unwrap();
//! nm.set_state(0.0, &[1.0], &[0.0], 0.0).unwrap();
//! for _ in 0..1000 {
//!     nm.step(0.0, 0.0).unwrap();
//! }
//! assert!((nm.q()[0] - (2.0f64).cos()).abs() < 1e-5);
//! ```

mod newmark;
mod rk4;

pub use newmark::{Newmark, NewmarkParams};
pub use rk4::Rk4;

use crate::error::{check_range, CoreError, CoreResult};
use nalgebra::{DMatrix, DVector};

/// Largest number of modes accepted (the structural core goes to ~40; headroom for tests).
pub const MAX_MODES: usize = 200;

/// Default bound on |qᵢ| and |q̇ᵢ| beyond which a run is reported as diverged.
pub const DEFAULT_DIVERGENCE_BOUND: f64 = 1e100;

/// The damping term of the modal equations.
#[derive(Debug, Clone, PartialEq)]
pub enum Damping {
    /// No damping (C = 0).
    None,
    /// Diagonal C (modal damping, C = diag(2 ζᵢ ωᵢ)): the diagonal.
    Diagonal(DVector<f64>),
    /// A full N×N damping matrix.
    Full(DMatrix<f64>),
}

/// The linear modal system q̈ + C q̇ + K q = b·F(t) with M = I (mass-normalised modes).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalSystem {
    k: DMatrix<f64>,
    c: Damping,
    b: DVector<f64>,
    bound: f64,
}

impl ModalSystem {
    /// Build the system from row-major slices: `k` (n·n), optional `c` (n·n) and `b` (n).
    ///
    /// Errors: `n` outside 1..=[`MAX_MODES`], wrong lengths, non-finite entries.
    pub fn new(n: usize, k: &[f64], c: Option<&[f64]>, b: &[f64]) -> CoreResult<Self> {
        if n == 0 || n > MAX_MODES {
            return Err(CoreError::InvalidParameter {
                name: "n",
                allowed: "1 <= n <= 200",
                value: n as f64,
            });
        }
        let k = square_from_row_major("k", n, k)?;
        let c = match c {
            None => Damping::None,
            Some(c) => Damping::Full(square_from_row_major("c", n, c)?),
        };
        let b = vector_of("b", n, b)?;
        Ok(ModalSystem {
            k,
            c,
            b,
            bound: DEFAULT_DIVERGENCE_BOUND,
        })
    }

    /// Build the system from faer matrices (as the Ritz model stores them).
    pub fn from_faer(
        k: faer::MatRef<'_, f64>,
        c: Option<faer::MatRef<'_, f64>>,
        b: &[f64],
    ) -> CoreResult<Self> {
        let n = k.nrows();
        if k.ncols() != n {
            return Err(CoreError::InvalidInput {
                name: "k",
                reason: "must be a square matrix",
            });
        }
        let kv: Vec<f64> = (0..n * n).map(|p| k[(p / n, p % n)]).collect();
        let cv: Option<Vec<f64>> = match c {
            None => None,
            Some(c) => {
                if c.nrows() != n || c.ncols() != n {
                    return Err(CoreError::InvalidInput {
                        name: "c",
                        reason: "must be square with the size of k",
                    });
                }
                Some((0..n * n).map(|p| c[(p / n, p % n)]).collect())
            }
        };
        ModalSystem::new(n, &kv, cv.as_deref(), b)
    }

    /// Replace the damping by a diagonal one, C = diag(`c_diag`) (modal damping 2ζᵢωᵢ).
    pub fn with_diagonal_damping(mut self, c_diag: &[f64]) -> CoreResult<Self> {
        self.c = Damping::Diagonal(vector_of("c_diag", self.dim(), c_diag)?);
        Ok(self)
    }

    /// Modal damping C = diag(2 ζᵢ ωᵢ) from damping ratios `zeta` (each in [0, 10]) and
    /// undamped frequencies `omega` (each ≥ 0; ωᵢ = λᵢ² for the jointed beam at P0 = 0).
    pub fn with_modal_damping(self, zeta: &[f64], omega: &[f64]) -> CoreResult<Self> {
        let n = self.dim();
        let z = vector_of("zeta", n, zeta)?;
        let w = vector_of("omega", n, omega)?;
        if z.iter().any(|&x| !(0.0..=10.0).contains(&x)) {
            return Err(CoreError::InvalidInput {
                name: "zeta",
                reason: "damping ratios must lie in [0, 10]",
            });
        }
        if w.iter().any(|&x| x < 0.0) {
            return Err(CoreError::InvalidInput {
                name: "omega",
                reason: "frequencies must be >= 0",
            });
        }
        let c: Vec<f64> = z.iter().zip(w.iter()).map(|(z, w)| 2.0 * z * w).collect();
        self.with_diagonal_damping(&c)
    }

    /// Set the bound on |qᵢ|, |q̇ᵢ| beyond which a run counts as diverged (> 0, may be +inf to
    /// stop only on non-finite values).
    pub fn with_divergence_bound(mut self, bound: f64) -> CoreResult<Self> {
        if bound.is_nan() || bound <= 0.0 {
            return Err(CoreError::InvalidParameter {
                name: "divergence_bound",
                allowed: "divergence_bound > 0",
                value: bound,
            });
        }
        self.bound = bound;
        Ok(self)
    }

    /// Number of modes N.
    pub fn dim(&self) -> usize {
        self.b.len()
    }
    /// The stiffness K (N×N).
    pub fn stiffness(&self) -> &DMatrix<f64> {
        &self.k
    }
    /// The damping term.
    pub fn damping(&self) -> &Damping {
        &self.c
    }
    /// The force vector b.
    pub fn force_vector(&self) -> &DVector<f64> {
        &self.b
    }
    /// The divergence bound.
    pub fn divergence_bound(&self) -> f64 {
        self.bound
    }

    /// out ← b·f − K q − C v (the acceleration, M = I). Allocation-free.
    #[inline]
    pub(crate) fn acceleration(&self, q: &[f64], v: &[f64], f: f64, out: &mut [f64]) {
        for (o, b) in out.iter_mut().zip(self.b.iter()) {
            *o = b * f;
        }
        gemv_sub(self.k.as_slice(), q, out);
        self.sub_damping_force(v, out);
    }

    /// out ← out − C v. Allocation-free.
    #[inline]
    pub(crate) fn sub_damping_force(&self, v: &[f64], out: &mut [f64]) {
        match &self.c {
            Damping::None => {}
            Damping::Diagonal(d) => {
                for ((o, d), v) in out.iter_mut().zip(d.iter()).zip(v) {
                    *o -= d * v;
                }
            }
            Damping::Full(c) => gemv_sub(c.as_slice(), v, out),
        }
    }
}

/// out ← out − A x for a square A stored column-major (nalgebra's layout), as column axpys so
/// that the inner loop vectorises.
#[inline]
pub(crate) fn gemv_sub(a_cm: &[f64], x: &[f64], out: &mut [f64]) {
    let n = out.len();
    for (col, &xj) in a_cm.chunks_exact(n).zip(x) {
        for (o, a) in out.iter_mut().zip(col) {
            *o -= a * xj;
        }
    }
}

/// `a` when it holds `len` finite entries, otherwise the error naming `name` (`reason`: the
/// expected length).
fn finite_entries<'a>(
    name: &'static str,
    len: usize,
    a: &'a [f64],
    reason: &'static str,
) -> CoreResult<&'a [f64]> {
    if a.len() != len {
        return Err(CoreError::InvalidInput { name, reason });
    }
    if a.iter().any(|x| !x.is_finite()) {
        return Err(CoreError::InvalidInput {
            name,
            reason: "entries must be finite",
        });
    }
    Ok(a)
}

fn square_from_row_major(name: &'static str, n: usize, a: &[f64]) -> CoreResult<DMatrix<f64>> {
    let a = finite_entries(name, n * n, a, "must hold n*n entries (row-major)")?;
    Ok(DMatrix::from_row_slice(n, n, a))
}

fn vector_of(name: &'static str, n: usize, a: &[f64]) -> CoreResult<DVector<f64>> {
    let a = finite_entries(name, n, a, "must hold n entries (one per mode)")?;
    Ok(DVector::from_column_slice(a))
}

/// Check a time: finite.
pub(crate) fn check_time(t: f64) -> CoreResult<f64> {
    check_range("t", t, true, "a finite time")
}

/// Check a time step: finite and > 0.
pub(crate) fn check_dt(dt: f64) -> CoreResult<f64> {
    check_range("dt", dt, dt > 0.0, "0 < dt < inf")
}

/// Check a force sample: finite.
#[inline]
pub(crate) fn check_force(f: f64) -> CoreResult<f64> {
    check_range("force", f, true, "a finite value")
}

/// true when every entry of q and v is within the bound (false on NaN).
#[inline]
pub(crate) fn within_bound(q: &[f64], v: &[f64], bound: f64) -> bool {
    q.iter().chain(v.iter()).all(|x| x.abs() <= bound)
}

/// Validate and copy an initial state.
pub(crate) fn load_state(
    n: usize,
    q: &[f64],
    v: &[f64],
    qs: &mut [f64],
    vs: &mut [f64],
) -> CoreResult<()> {
    if q.len() != n {
        return Err(CoreError::InvalidInput {
            name: "q0",
            reason: "must hold one value per mode",
        });
    }
    if v.len() != n {
        return Err(CoreError::InvalidInput {
            name: "qdot0",
            reason: "must hold one value per mode",
        });
    }
    if q.iter().chain(v.iter()).any(|x| !x.is_finite()) {
        return Err(CoreError::InvalidInput {
            name: "initial state",
            reason: "q0 and qdot0 must be finite",
        });
    }
    qs.copy_from_slice(q);
    vs.copy_from_slice(v);
    Ok(())
}

/// How a whole-grid run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// Number of steps completed (rows 0..=steps of the output are filled).
    pub steps: usize,
    /// `Some(t)` when the state left the divergence bound (or stopped being finite) in the step
    /// ending at `t`; the run stopped there.
    pub diverged_at: Option<f64>,
}

/// A fixed-step integrator of a [`ModalSystem`], driven one step at a time.
///
/// The force over a step is given by its samples: `step(f_start, f_end)` treats it as linear
/// between the two samples (`f_start == f_end` for a zero-order hold), `step_with_midpoint`
/// also passes F at the middle of the step (RK4 uses it; Newmark only needs the ends).
pub trait Stepper {
    /// Number of modes.
    fn dim(&self) -> usize;
    /// The fixed time step.
    fn dt(&self) -> f64;
    /// Current time.
    fn time(&self) -> f64;
    /// Current modal coordinates q.
    fn q(&self) -> &[f64];
    /// Current modal velocities q̇.
    fn qdot(&self) -> &[f64];
    /// Number of steps taken since the last [`Stepper::set_state`].
    fn steps(&self) -> u64;

    /// Reset the state: time `t`, coordinates `q`, velocities `qdot`, and the force acting at
    /// `t` (Newmark needs it for the initial acceleration). Clears a previous divergence.
    fn set_state(&mut self, t: f64, q: &[f64], qdot: &[f64], force: f64) -> CoreResult<()>;

    /// Advance by one step with the force varying linearly from `f_start` (just after the
    /// current time) to `f_end` (at the end of the step).
    fn step(&mut self, f_start: f64, f_end: f64) -> CoreResult<()> {
        self.step_with_midpoint(f_start, 0.5 * (f_start + f_end), f_end)
    }

    /// Advance by one step given the force at the start, middle and end of the step.
    fn step_with_midpoint(&mut self, f_start: f64, f_mid: f64, f_end: f64) -> CoreResult<()>;

    /// Run over a uniform grid from the current state: `forces[j]` is F at `time() + j·dt`
    /// (`forces.len() = n_steps + 1`), `midpoints[j]` (optional, `n_steps` values) F at the
    /// middle of step j, else the force is linear between samples. Row j of `q_out` (and of
    /// `qdot_out` if given), row-major `(n_steps + 1) × N`, receives the state at step j; row 0 is
    /// the current state. The force acting now is taken to be `forces[0]`.
    ///
    /// A divergence ends the run early and is reported in the [`Outcome`] (the rows after it are
    /// left untouched); bad input is an `Err`. Allocation-free.
    fn run(
        &mut self,
        forces: &[f64],
        midpoints: Option<&[f64]>,
        q_out: &mut [f64],
        mut qdot_out: Option<&mut [f64]>,
    ) -> CoreResult<Outcome> {
        let n = self.dim();
        if forces.is_empty() {
            return Err(CoreError::InvalidInput {
                name: "forces",
                reason: "needs at least one sample (the force at the start)",
            });
        }
        let n_steps = forces.len() - 1;
        if let Some(m) = midpoints {
            if m.len() != n_steps {
                return Err(CoreError::InvalidInput {
                    name: "midpoints",
                    reason: "must hold one value per step (len(forces) - 1)",
                });
            }
            if m.iter().any(|x| !x.is_finite()) {
                return Err(CoreError::InvalidInput {
                    name: "midpoints",
                    reason: "force values must be finite",
                });
            }
        }
        if forces.iter().any(|x| !x.is_finite()) {
            return Err(CoreError::InvalidInput {
                name: "forces",
                reason: "force values must be finite",
            });
        }
        if q_out.len() != (n_steps + 1) * n {
            return Err(CoreError::InvalidInput {
                name: "q_out",
                reason: "must hold (len(forces)) * n values",
            });
        }
        if let Some(v) = qdot_out.as_deref() {
            if v.len() != (n_steps + 1) * n {
                return Err(CoreError::InvalidInput {
                    name: "qdot_out",
                    reason: "must hold (len(forces)) * n values",
                });
            }
        }
        q_out[..n].copy_from_slice(self.q());
        if let Some(v) = qdot_out.as_deref_mut() {
            v[..n].copy_from_slice(self.qdot());
        }
        for j in 0..n_steps {
            let (f0, f1) = (forces[j], forces[j + 1]);
            let r = match midpoints {
                Some(m) => self.step_with_midpoint(f0, m[j], f1),
                None => self.step(f0, f1),
            };
            match r {
                Ok(()) => {}
                Err(CoreError::Diverged { time }) => {
                    return Ok(Outcome {
                        steps: j,
                        diverged_at: Some(time),
                    })
                }
                Err(e) => return Err(e),
            }
            let row = (j + 1) * n..(j + 2) * n;
            q_out[row.clone()].copy_from_slice(self.q());
            if let Some(v) = qdot_out.as_deref_mut() {
                v[row].copy_from_slice(self.qdot());
            }
        }
        Ok(Outcome {
            steps: n_steps,
            diverged_at: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn system_rejects_bad_shapes_and_values() {
        assert!(ModalSystem::new(0, &[], None, &[]).is_err());
        assert!(ModalSystem::new(2, &[1.0, 0.0, 0.0], None, &[1.0, 0.0]).is_err());
        assert!(ModalSystem::new(1, &[f64::NAN], None, &[1.0]).is_err());
        assert!(ModalSystem::new(1, &[1.0], Some(&[1.0, 2.0]), &[1.0]).is_err());
        assert!(ModalSystem::new(1, &[1.0], None, &[1.0, 2.0]).is_err());
        let s = ModalSystem::new(1, &[1.0], None, &[1.0]).unwrap();
        assert!(s.clone().with_modal_damping(&[-0.1], &[1.0]).is_err());
        assert!(s.clone().with_modal_damping(&[0.1], &[-1.0]).is_err());
        assert!(s.clone().with_divergence_bound(0.0).is_err());
        assert!(s.clone().with_divergence_bound(f64::NAN).is_err());
        assert!(s.with_divergence_bound(f64::INFINITY).is_ok());
    }

    #[test]
    fn from_faer_matches_row_major() {
        let k = faer::Mat::<f64>::from_fn(2, 2, |i, j| (1 + 2 * i + j) as f64);
        let a = ModalSystem::from_faer(k.as_ref(), None, &[1.0, 2.0]).unwrap();
        let b = ModalSystem::new(2, &[1.0, 2.0, 3.0, 4.0], None, &[1.0, 2.0]).unwrap();
        assert_eq!(a, b);
    }
}
