//! Bindings of the thrust beyond the constant follower: `_core.ThrustModel` — a Ritz model given
//! by its matrices, optionally under direction control — with its controlled critical thrust,
//! the (gain, sensor) map, the Floquet multipliers of a pulsating thrust and the time response.
//! Everything non-dimensional (L = EI_ref = m_ref = 1) except the critical thrusts, which come
//! back as `_core.CriticalThrust` in SI like the vehicle's.
use super::fields::py_getters;
use super::structure::options;
use super::{na_matrix, to_c};
use crate::bind::structure::PyCriticalThrust;
use crate::PyCoreResult;
use flexlv_core::faer::Mat;
use flexlv_core::pulsating::control::{critical_force_map, ControlledFollower, MAX_GAIN};
use flexlv_core::pulsating::floquet::{
    DEFAULT_TOL, FIRST_STEPS, MAX_FREQUENCY, MAX_STEPS, MAX_TOL, MIN_TOL, STABLE_LN_RHO,
};
use flexlv_core::pulsating::{
    FloquetOptions, GivenMatrices, PulsatingMethod, PulsatingSystem, ResponseSpec,
};
use flexlv_core::stability::{critical_force, Critical, RitzMatrices, CODE_FAILED};
use flexlv_core::vehicle::CriticalThrust;
use flexlv_core::{CoreError, CoreResult};
use numpy::ndarray::{Array1, Array2};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

fn flat(a: &PyReadonlyArray2<'_, f64>) -> Vec<f64> {
    a.as_array().iter().copied().collect()
}

/// The control law as arrays: gain, tail deflections φ(1), sensor slopes φ′(x_s).
/// `fill(k, value)` for every result `k` that is a value; the reasons of all, "" for a value.
fn each_result<T>(results: Vec<CoreResult<T>>, mut fill: impl FnMut(usize, T)) -> Vec<String> {
    let mut reasons = Vec::with_capacity(results.len());
    for (k, r) in results.into_iter().enumerate() {
        match r {
            Ok(v) => {
                fill(k, v);
                reasons.push(String::new());
            }
            Err(e) => reasons.push(e.to_string()),
        }
    }
    reasons
}

type ControlArg = (f64, Vec<f64>, Vec<f64>);

/// A Ritz model given by its matrices (M, K0, G, F, the thrust-free frequencies, one damping
/// matrix), under direction control `control = (gain, tip, sensor_slope)` if given.
#[pyclass(name = "ThrustModel", module = "flexlv._core", frozen)]
pub struct PyThrustModel {
    given: GivenMatrices,
    control: Option<ControlArg>,
    system: PulsatingSystem,
}

impl PyThrustModel {
    fn controlled(&self) -> PyCoreResult<ControlledFollower<'_, GivenMatrices>> {
        let (g, tip, slope) = match &self.control {
            Some((g, t, s)) => (*g, t.clone(), s.clone()),
            None => (0.0, vec![0.0; self.given.n()], vec![0.0; self.given.n()]),
        };
        Ok(ControlledFollower::new(&self.given, g, &tip, &slope)?)
    }
}

/// A core result in SI (as `Vehicle::critical_thrust` converts it).
fn si(c: Critical, force_scale: f64, w1: f64) -> CriticalThrust {
    let damped = c.damped;
    CriticalThrust::scaled(&c, force_scale, w1, damped)
}

py_getters! {
    PyThrustModel as "ThrustModel" (self, py) {
        n: usize = self.given.n();
        /// The follower matrix in use, F − gain·F_s.
        follower: PyCoreResult<Bound<'py, PyArray2<f64>>> = {
            let c = self.controlled()?;
            let f: &Mat<f64> = c.follower_matrix();
            Ok(super::faer_matrix(py, f))
        };
    }
    #[new]
    #[pyo3(signature = (mass, k0, g, f, omega, damping_matrix=None, discrete_damping=false, control=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        mass: PyReadonlyArray2<'_, f64>,
        k0: PyReadonlyArray2<'_, f64>,
        g: PyReadonlyArray2<'_, f64>,
        f: PyReadonlyArray2<'_, f64>,
        omega: Vec<f64>,
        damping_matrix: Option<PyReadonlyArray2<'_, f64>>,
        discrete_damping: bool,
        control: Option<ControlArg>,
    ) -> PyCoreResult<Self> {
        let c = damping_matrix.as_ref().map(flat);
        let given = GivenMatrices::new(
            &flat(&mass),
            &flat(&k0),
            &flat(&g),
            &flat(&f),
            &omega,
            c.as_deref(),
            discrete_damping,
        )?;
        let n = given.n();
        let damped = damping_matrix.is_some();
        let zeta = vec![0.0; n];
        let system = match &control {
            Some((gain, tip, slope)) => {
                let cf = ControlledFollower::new(&given, *gain, tip, slope)?;
                PulsatingSystem::new(&cf, damped.then_some(&zeta[..]))?
            }
            None => PulsatingSystem::new(&given, damped.then_some(&zeta[..]))?,
        };
        Ok(Self {
            given,
            control,
            system,
        })
    }
    /// The critical thrust (SI: `force_scale` N per unit P0_bar, `omega1` rad/s per unit of
    /// the non-dimensional frequency ratio), damped with the given damping matrix when
    /// `damping` (the ratios it was made from) is given.
    #[pyo3(signature = (n_monitor, damping, p0_max, rel_tol, force_scale, omega1))]
    #[allow(clippy::too_many_arguments)]
    fn critical_thrust(
        &self,
        py: Python<'_>,
        n_monitor: usize,
        damping: Option<Vec<f64>>,
        p0_max: f64,
        rel_tol: f64,
        force_scale: f64,
        omega1: f64,
    ) -> PyCoreResult<PyCriticalThrust> {
        let c = self.controlled()?;
        let o = options(n_monitor, damping, p0_max, rel_tol);
        let r = py.detach(|| critical_force(&c, &o))?;
        Ok(si(r, force_scale, omega1).into())
    }
    /// The critical thrust over gains × sensor positions (rows of `slopes`: φ′(x_s)), in
    /// parallel: (thrust N, kind code, mode a, mode b, frequency rad/s, error), each (G, S).
    #[pyo3(signature = (tip, gains, slopes, n_monitor, damping, p0_max, rel_tol, force_scale, omega1))]
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn critical_map<'py>(
        &self,
        py: Python<'py>,
        tip: Vec<f64>,
        gains: Vec<f64>,
        slopes: PyReadonlyArray2<'py, f64>,
        n_monitor: usize,
        damping: Option<Vec<f64>>,
        p0_max: f64,
        rel_tol: f64,
        force_scale: f64,
        omega1: f64,
    ) -> PyResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<i8>>,
        Bound<'py, PyArray2<i64>>,
        Bound<'py, PyArray2<i64>>,
        Bound<'py, PyArray2<f64>>,
        Vec<String>,
    )> {
        let s: Vec<Vec<f64>> = slopes
            .as_array()
            .rows()
            .into_iter()
            .map(|r| r.to_vec())
            .collect();
        let o = options(n_monitor, damping, p0_max, rel_tol);
        let given = &self.given;
        let (out, raised) = super::interruptible(py, |cancel| {
            critical_force_map(given, &tip, &gains, &s, &o, cancel)
        });
        let out = out.map_err(crate::CoreErrorPy)?;
        let shape = (gains.len(), s.len());
        let mut thrust = Array2::from_elem(shape, f64::NAN);
        let mut code = Array2::from_elem(shape, CODE_FAILED);
        let mut ma = Array2::from_elem(shape, 0i64);
        let mut mb = Array2::from_elem(shape, 0i64);
        let mut freq = Array2::from_elem(shape, f64::NAN);
        let errors = each_result(out, |k, c| {
            let ix = (k / shape.1, k % shape.1);
            let c = si(c, force_scale, omega1);
            thrust[ix] = c.thrust;
            code[ix] = c.kind.code();
            ma[ix] = c.modes.0 as i64;
            mb[ix] = c.modes.1 as i64;
            freq[ix] = c.frequency_rad_s;
        });
        let out = (
            thrust.into_pyarray(py),
            code.into_pyarray(py),
            ma.into_pyarray(py),
            mb.into_pyarray(py),
            freq.into_pyarray(py),
            errors,
        );
        super::finish_interruptible(py, out, raised)
    }
    /// (M⁻¹K(T0), M⁻¹(G − F_c), M⁻¹C) at the mean thrust `thrust` (P0_bar).
    #[allow(clippy::type_complexity)]
    fn system_matrices<'py>(
        &self,
        py: Python<'py>,
        thrust: f64,
    ) -> PyCoreResult<(
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
    )> {
        flexlv_core::stability::check_p0(thrust)?;
        let k = self.system.stiffness(thrust);
        let d = self.system.stiffness(0.0) - self.system.stiffness(1.0);
        Ok((
            na_matrix(py, &k),
            na_matrix(py, &d),
            na_matrix(py, &self.system.damping()),
        ))
    }
    /// Eigenvalues s of the static first-order system at `thrust` (Eq. P4).
    fn static_eigenvalues<'py>(
        &self,
        py: Python<'py>,
        thrust: f64,
    ) -> PyCoreResult<Bound<'py, PyArray1<Complex64>>> {
        Ok(to_c(self.system.static_eigenvalues(thrust)?).into_pyarray(py))
    }
    /// μ = ω² of M⁻¹K(T0), sorted by real part.
    fn static_mu<'py>(
        &self,
        py: Python<'py>,
        thrust: f64,
    ) -> PyCoreResult<Bound<'py, PyArray1<Complex64>>> {
        Ok(to_c(self.system.static_mu(thrust)?).into_pyarray(py))
    }
    /// Floquet multipliers (by decreasing modulus), ln ρ, steps per period, error estimate.
    #[pyo3(signature = (thrust, amplitude, frequency, tol=DEFAULT_TOL))]
    fn floquet<'py>(
        &self,
        py: Python<'py>,
        thrust: f64,
        amplitude: f64,
        frequency: f64,
        tol: f64,
    ) -> PyResult<(Bound<'py, PyArray1<Complex64>>, f64, usize, f64)> {
        let o = FloquetOptions { tol };
        let sys = &self.system;
        let r = super::interruptible_all(py, |cancel| {
            sys.floquet_until(thrust, amplitude, frequency, &o, cancel)
        })?;
        Ok((
            to_c(r.multipliers).into_pyarray(py),
            r.ln_rho,
            r.steps,
            r.error,
        ))
    }
    /// [`floquet`] at each (amplitudes[k], frequencies[k]) in parallel: multipliers (K, 2N),
    /// ln ρ, steps, error (K each; NaN / 0 where the point failed) and the failures' reasons.
    #[pyo3(signature = (thrust, amplitudes, frequencies, tol=DEFAULT_TOL))]
    #[allow(clippy::type_complexity)]
    fn floquet_many<'py>(
        &self,
        py: Python<'py>,
        thrust: f64,
        amplitudes: PyReadonlyArray1<'py, f64>,
        frequencies: PyReadonlyArray1<'py, f64>,
        tol: f64,
    ) -> PyResult<(
        Bound<'py, PyArray2<Complex64>>,
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray1<i64>>,
        Bound<'py, PyArray1<f64>>,
        Vec<String>,
    )> {
        let a = amplitudes.as_array().to_vec();
        let f = frequencies.as_array().to_vec();
        let o = FloquetOptions { tol };
        let sys = &self.system;
        let (out, raised) =
            super::interruptible(py, |cancel| sys.floquet_many(thrust, &a, &f, &o, cancel));
        let out = out.map_err(crate::CoreErrorPy)?;
        let (k, m) = (out.len(), 2 * sys.n());
        let nan = Complex64::new(f64::NAN, f64::NAN);
        let mut mult = Array2::from_elem((k, m), nan);
        let mut ln_rho = Array1::from_elem(k, f64::NAN);
        let mut steps = Array1::from_elem(k, 0i64);
        let mut error = Array1::from_elem(k, f64::NAN);
        let reasons = each_result(out, |i, fl| {
            for (j, z) in fl.multipliers.iter().enumerate() {
                mult[(i, j)] = Complex64::new(z.re, z.im);
            }
            ln_rho[i] = fl.ln_rho;
            steps[i] = fl.steps as i64;
            error[i] = fl.error;
        });
        let out = (
            mult.into_pyarray(py),
            ln_rho.into_pyarray(py),
            steps.into_pyarray(py),
            error.into_pyarray(py),
            reasons,
        );
        super::finish_interruptible(py, out, raised)
    }
    /// The response from (q0, qdot0) at t0: (t, q (samples, N), qdot, diverged_at or None).
    #[pyo3(signature = (thrust, amplitude, frequency, q0, qdot0, t0, dt, n_steps, stride, method, divergence_bound))]
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn response<'py>(
        &self,
        py: Python<'py>,
        thrust: f64,
        amplitude: f64,
        frequency: f64,
        q0: Vec<f64>,
        qdot0: Vec<f64>,
        t0: f64,
        dt: f64,
        n_steps: usize,
        stride: usize,
        method: &str,
        divergence_bound: f64,
    ) -> PyCoreResult<(
        Bound<'py, PyArray1<f64>>,
        Bound<'py, PyArray2<f64>>,
        Bound<'py, PyArray2<f64>>,
        Option<f64>,
    )> {
        let m = match method {
            "newmark" => PulsatingMethod::Newmark,
            "rk4" => PulsatingMethod::Rk4,
            _ => {
                return Err(CoreError::InvalidInput {
                    name: "method",
                    reason: "must be 'newmark' or 'rk4'",
                }
                .into())
            }
        };
        let spec = ResponseSpec {
            thrust,
            amplitude,
            frequency,
            q0,
            v0: qdot0,
            dt,
            t0,
            n_steps,
            stride,
            bound: divergence_bound,
        };
        let sys = &self.system;
        let r = py.detach(|| sys.response(&spec, m))?;
        let n = sys.n();
        let k = r.t.len();
        let q = Array2::from_shape_vec((k, n), r.q).expect("samples x modes");
        let v = Array2::from_shape_vec((k, n), r.v).expect("samples x modes");
        Ok((
            r.t.into_pyarray(py),
            q.into_pyarray(py),
            v.into_pyarray(py),
            r.diverged_at,
        ))
    }
}

/// Registers the thrust model and its constants.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyThrustModel>()?;
    m.add("MAX_GAIN", MAX_GAIN)?;
    m.add("FLOQUET_DEFAULT_TOL", DEFAULT_TOL)?;
    m.add("FLOQUET_MIN_TOL", MIN_TOL)?;
    m.add("FLOQUET_MAX_TOL", MAX_TOL)?;
    m.add("FLOQUET_FIRST_STEPS", FIRST_STEPS)?;
    m.add("FLOQUET_MAX_STEPS", MAX_STEPS)?;
    m.add("FLOQUET_MAX_FREQUENCY", MAX_FREQUENCY)?;
    m.add("STABLE_LN_RHO", STABLE_LN_RHO)?;
    Ok(())
}
