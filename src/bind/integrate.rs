//! Bindings of the time-integration stage: Newmark-β and RK4 on q̈ + Cq̇ + Kq = bF.
//!
//! `integrate_modal` runs a whole uniform grid with the GIL released; `ModalStepper` exposes the
//! one-step-at-a-time API (force changed between steps).
use super::fields::{py_getters, py_record};
use crate::{CoreErrorPy, PyCoreResult};
use flexlv_core::integrate::{ModalSystem, Newmark, NewmarkParams, Outcome, Rk4, Stepper};
use flexlv_core::CoreError;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

/// Either integrator behind one type (a pyclass must be `Send`, so no trait object).
enum AnyStepper {
    Newmark(Newmark),
    Rk4(Rk4),
}

impl AnyStepper {
    fn get(&mut self) -> &mut dyn Stepper {
        match self {
            AnyStepper::Newmark(s) => s,
            AnyStepper::Rk4(s) => s,
        }
    }
    fn get_ref(&self) -> &dyn Stepper {
        match self {
            AnyStepper::Newmark(s) => s,
            AnyStepper::Rk4(s) => s,
        }
    }
    fn method(&self) -> &'static str {
        match self {
            AnyStepper::Newmark(_) => "newmark",
            AnyStepper::Rk4(_) => "rk4",
        }
    }
}

fn square_row_major(name: &'static str, a: &PyReadonlyArray2<'_, f64>) -> PyCoreResult<Vec<f64>> {
    let v = a.as_array();
    let (r, c) = v.dim();
    if r != c || r == 0 {
        return Err(CoreError::InvalidInput {
            name,
            reason: "must be a non-empty square matrix",
        }
        .into());
    }
    Ok(v.iter().copied().collect())
}

fn build_system(
    k: &PyReadonlyArray2<'_, f64>,
    b: &PyReadonlyArray1<'_, f64>,
    c: Option<&PyReadonlyArray2<'_, f64>>,
    c_diag: Option<&PyReadonlyArray1<'_, f64>>,
    divergence_bound: f64,
) -> PyCoreResult<ModalSystem> {
    let kv = square_row_major("k", k)?;
    let n = k.as_array().dim().0;
    let bv: Vec<f64> = b.as_array().iter().copied().collect();
    let cv = match c {
        Some(c) => {
            if c.as_array().dim() != (n, n) {
                return Err(CoreError::InvalidInput {
                    name: "c",
                    reason: "must be square with the shape of k",
                }
                .into());
            }
            Some(square_row_major("c", c)?)
        }
        None => None,
    };
    let mut sys = ModalSystem::new(n, &kv, cv.as_deref(), &bv)?;
    if let Some(d) = c_diag {
        if c.is_some() {
            return Err(CoreError::InvalidInput {
                name: "c_diag",
                reason: "give either c or c_diag, not both",
            }
            .into());
        }
        let dv: Vec<f64> = d.as_array().iter().copied().collect();
        sys = sys.with_diagonal_damping(&dv)?;
    }
    Ok(sys.with_divergence_bound(divergence_bound)?)
}

fn make_stepper(method: &str, sys: &ModalSystem, dt: f64) -> PyCoreResult<AnyStepper> {
    match method {
        "newmark" => Ok(AnyStepper::Newmark(Newmark::new(
            sys,
            dt,
            NewmarkParams::default(),
        )?)),
        "rk4" => Ok(AnyStepper::Rk4(Rk4::new(sys, dt)?)),
        _ => Err(CoreError::InvalidInput {
            name: "method",
            reason: "must be \"newmark\" or \"rk4\"",
        }
        .into()),
    }
}

fn vec_or_zeros(a: Option<&PyReadonlyArray1<'_, f64>>, n: usize) -> Vec<f64> {
    match a {
        Some(a) => a.as_array().iter().copied().collect(),
        None => vec![0.0; n],
    }
}

/// Integrate q̈ + Cq̇ + Kq = b·F(t) on a uniform grid (GIL released).
///
/// `forces` holds F at t0 + j·dt (j = 0..m), `midpoints` (optional, m values) F at the middle of
/// each step; otherwise F is linear between samples. Returns `(q, qdot, steps, diverged_at)`,
/// q and qdot of shape (m + 1, n) with rows `0..=steps` filled (qdot is None unless
/// `with_velocity`); `diverged_at` is the time at which the state left `divergence_bound`.
#[pyfunction]
#[pyo3(signature = (method, k, b, dt, forces, midpoints=None, c=None, c_diag=None, q0=None,
    qdot0=None, t0=0.0, divergence_bound=1e100, with_velocity=true))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn integrate_modal<'py>(
    py: Python<'py>,
    method: &str,
    k: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray1<'py, f64>,
    dt: f64,
    forces: PyReadonlyArray1<'py, f64>,
    midpoints: Option<PyReadonlyArray1<'py, f64>>,
    c: Option<PyReadonlyArray2<'py, f64>>,
    c_diag: Option<PyReadonlyArray1<'py, f64>>,
    q0: Option<PyReadonlyArray1<'py, f64>>,
    qdot0: Option<PyReadonlyArray1<'py, f64>>,
    t0: f64,
    divergence_bound: f64,
    with_velocity: bool,
) -> PyResult<PyModalTrajectory> {
    let sys = build_system(&k, &b, c.as_ref(), c_diag.as_ref(), divergence_bound)?;
    let n = sys.dim();
    let mut st = make_stepper(method, &sys, dt)?;
    let f: Vec<f64> = forces.as_array().iter().copied().collect();
    if f.is_empty() {
        return Err(CoreErrorPy(CoreError::InvalidInput {
            name: "forces",
            reason: "needs at least one sample",
        })
        .into());
    }
    let mid: Option<Vec<f64>> = midpoints.map(|m| m.as_array().iter().copied().collect());
    let q0 = vec_or_zeros(q0.as_ref(), n);
    let v0 = vec_or_zeros(qdot0.as_ref(), n);
    let rows = f.len();
    let (q, v, out) = py
        .detach(|| {
            st.get().set_state(t0, &q0, &v0, f[0])?;
            let mut q = vec![0.0; rows * n];
            let mut v = if with_velocity {
                vec![0.0; rows * n]
            } else {
                Vec::new()
            };
            let out: Outcome = st.get().run(
                &f,
                mid.as_deref(),
                &mut q,
                if with_velocity { Some(&mut v) } else { None },
            )?;
            Ok::<_, CoreError>((q, v, out))
        })
        .map_err(CoreErrorPy)?;
    let to_arr = |x: Vec<f64>| Array2::from_shape_vec((rows, n), x).expect("rows * n values");
    let qa = to_arr(q).into_pyarray(py).unbind();
    let va = if with_velocity {
        Some(to_arr(v).into_pyarray(py).unbind())
    } else {
        None
    };
    Ok(PyModalTrajectory {
        q: qa,
        qdot: va,
        steps: out.steps,
        diverged_at: out.diverged_at,
    })
}

py_record! {
    /// The result of `integrate_modal`: rows 0..=steps of `q` (and `qdot`) are filled;
    /// `diverged_at` is the (non-dimensional) time the state left the divergence bound, or None.
    pub struct PyModalTrajectory as "ModalTrajectory" {
        /// modal coordinates, (m + 1, n)
        q: Py<PyArray2<f64>>,
        /// their rates, (m + 1, n), or None without velocity
        qdot: Option<Py<PyArray2<f64>>>,
        /// the number of steps taken
        steps: usize,
        /// when the run left the divergence bound, or None
        diverged_at: Option<f64>,
    }
}

/// One integrator of q̈ + Cq̇ + Kq = b·F(t), advanced one step at a time.
#[pyclass(name = "ModalStepper", module = "flexlv._core")]
pub struct PyModalStepper {
    inner: AnyStepper,
}

py_getters! {
    PyModalStepper as "ModalStepper" (self, py) {
        q: Bound<'py, PyArray1<f64>> = PyArray1::from_slice(py, self.inner.get_ref().q());
        qdot: Bound<'py, PyArray1<f64>> = PyArray1::from_slice(py, self.inner.get_ref().qdot());
        time: f64 = self.inner.get_ref().time();
        dt: f64 = self.inner.get_ref().dt();
        steps: u64 = self.inner.get_ref().steps();
        n: usize = self.inner.get_ref().dim();
        method: &'static str = self.inner.method();
    }
    #[new]
    #[pyo3(signature = (method, k, b, dt, c=None, c_diag=None, divergence_bound=1e100))]
    fn new(
        method: &str,
        k: PyReadonlyArray2<'_, f64>,
        b: PyReadonlyArray1<'_, f64>,
        dt: f64,
        c: Option<PyReadonlyArray2<'_, f64>>,
        c_diag: Option<PyReadonlyArray1<'_, f64>>,
        divergence_bound: f64,
    ) -> PyCoreResult<Self> {
        let sys = build_system(&k, &b, c.as_ref(), c_diag.as_ref(), divergence_bound)?;
        Ok(Self {
            inner: make_stepper(method, &sys, dt)?,
        })
    }
    /// Reset to time `t`, coordinates `q`, velocities `qdot`, with `force` acting at `t`.
    #[pyo3(signature = (t, q, qdot, force=0.0))]
    fn set_state(&mut self, t: f64, q: Vec<f64>, qdot: Vec<f64>, force: f64) -> PyCoreResult<()> {
        Ok(self.inner.get().set_state(t, &q, &qdot, force)?)
    }
    /// One step; F linear from `f_start` to `f_end` unless `f_mid` is given.
    #[pyo3(signature = (f_start, f_end, f_mid=None))]
    fn step(&mut self, f_start: f64, f_end: f64, f_mid: Option<f64>) -> PyCoreResult<()> {
        let s = self.inner.get();
        match f_mid {
            Some(m) => s.step_with_midpoint(f_start, m, f_end)?,
            None => s.step(f_start, f_end)?,
        }
        Ok(())
    }
    fn __repr__(&self) -> String {
        let s = self.inner.get_ref();
        format!(
            "ModalStepper(method={:?}, n={}, dt={:e}, t={}, steps={})",
            self.inner.method(),
            s.dim(),
            s.dt(),
            s.time(),
            s.steps()
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(integrate_modal, m)?)?;
    m.add_class::<PyModalStepper>()?;
    m.add_class::<PyModalTrajectory>()?;
    Ok(())
}
