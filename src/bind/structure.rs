//! Bindings of the structural stage on the one structural model, the vehicle: its modes
//! (`ModeSet`), its Ritz model with the precomputed dynamics (`RitzModel`), the one critical
//! result (`CriticalThrust`), the convergence studies and the batch of jointed beams
//! (`critical_force_many`, for the maps).
use super::fields::{py_getters, py_record};
use super::vehicle::PyVehicleStructure;
use super::{faer_matrix, to_c};
use crate::{CoreErrorPy, PyCoreResult};
use flexlv_core::stability::{
    self, check_damping, check_p0, Configuration, CriticalOptions, Dynamics, Kind, RitzMatrices,
    CODE_FAILED, DEFAULT_CONVERGENCE_RTOL, DEFAULT_N_MAX, DEFAULT_N_MONITOR, DEFAULT_P0_MAX,
    DEFAULT_REL_TOL, MAX_BATCH, MAX_CONVERGENCE_RTOL, MAX_DAMPING, MAX_REL_TOL,
    MIN_CONVERGENCE_RTOL, MIN_REL_TOL, OUTCOMES, P0_LIMIT,
};
use flexlv_core::vehicle::beam::{MAX_STIFFNESS, MIN_L1, MIN_STIFFNESS};
use flexlv_core::vehicle::roots::MAX_LAM;
use flexlv_core::vehicle::{check_count, check_position, CriticalThrust, Vehicle};
use flexlv_core::vehicle::{VehicleModes, VehicleRitz, MAX_MODES};
use flexlv_core::{Compact, CoreError};
use numpy::ndarray::Array2;
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;

/// The mass-normalised elastic modes of a vehicle (non-dimensional, x/L from the nose).
#[pyclass(name = "ModeSet", module = "flexlv._core", frozen)]
pub struct PyModeSet {
    pub inner: VehicleModes,
    pub vehicle: Arc<Vehicle>,
}

/// φᵢ⁽ᵈ⁾(x) for all modes at all x: shape (len(x), n).
fn shapes(set: &VehicleModes, x: &[f64], derivative: usize) -> PyCoreResult<Array2<f64>> {
    if derivative > 3 {
        return Err(CoreError::InvalidParameter {
            name: "derivative",
            allowed: "0 <= derivative <= 3",
            value: derivative as f64,
        }
        .into());
    }
    for &xi in x {
        check_position("x", xi)?;
    }
    Ok(Array2::from_shape_fn((x.len(), set.len()), |(k, i)| {
        set.value(i, x[k], derivative)
    }))
}

/// ψᵢ(x) for all modes at all x: shape (len(x), n).
fn rotations(set: &VehicleModes, x: &[f64]) -> PyCoreResult<Array2<f64>> {
    for &xi in x {
        check_position("x", xi)?;
    }
    Ok(Array2::from_shape_fn((x.len(), set.len()), |(k, i)| {
        set.rotation(i, x[k])
    }))
}

py_getters! {
    PyModeSet as "ModeSet" (self, py) {
        /// Roots lam_i (omega_bar_i = lam_i^2).
        lam: Bound<'py, PyArray1<f64>> = PyArray1::from_slice(py, &self.inner.lam);
        /// Per mode, the coefficients of every piece nose to tail, 4 each: shape (n, 4 * pieces).
        coefficients: Bound<'py, PyArray2<f64>> = {
            let c = &self.inner.coef;
            let p = c.first().map_or(0, Vec::len);
            Array2::from_shape_fn((c.len(), 4 * p), |(i, j)| c[i][j / 4][j % 4]).into_pyarray(py)
        };
        /// Positions x/L of the joints.
        joints: Bound<'py, PyArray1<f64>> = joint_positions(&self.vehicle).into_pyarray(py);
    }
    /// phi_i^(derivative)(x), shape (len(x), n); x/L from the nose in [0, 1].
    #[pyo3(signature = (x, derivative=0))]
    fn shape<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        derivative: usize,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = x.as_slice()?;
        Ok(shapes(&self.inner, x, derivative)?.into_pyarray(py))
    }
    /// The section rotation psi_i(x), shape (len(x), n); x/L from the nose in [0, 1]: phi_i' on
    /// a Bernoulli-Euler segment, the rotation field on a Timoshenko one.
    fn rotation<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = x.as_slice()?;
        Ok(rotations(&self.inner, x)?.into_pyarray(py))
    }
    fn __len__(&self) -> usize {
        self.inner.len()
    }
}

/// Positions x/L of the joints of a vehicle.
pub(crate) fn joint_positions(v: &Vehicle) -> Vec<f64> {
    let mut acc = 0.0;
    let mut out = Vec::with_capacity(v.joints.len());
    for s in &v.segments[..v.segments.len() - 1] {
        acc += s.length;
        out.push(acc / v.length);
    }
    out
}

/// The Ritz model of a vehicle (Eq. 12; non-dimensional, L = EI_ref = m_ref = 1) with its
/// precomputed undamped dynamics.
#[pyclass(name = "RitzModel", module = "flexlv._core", frozen)]
pub struct PyRitzModel {
    pub inner: VehicleRitz,
    pub vehicle: Arc<Vehicle>,
    dynamics: Dynamics,
}

impl PyRitzModel {
    /// The Ritz model of `vehicle` with `n_modes` modes (GIL released).
    pub(crate) fn build(
        py: Python<'_>,
        vehicle: Arc<Vehicle>,
        n_modes: usize,
    ) -> PyCoreResult<Self> {
        let v = vehicle.clone();
        let (inner, dynamics) = py.detach(move || {
            let inner = VehicleRitz::new(&v, n_modes)?;
            let dynamics = Dynamics::new(&inner, None)?;
            Ok::<_, CoreError>((inner, dynamics))
        })?;
        Ok(Self {
            inner,
            vehicle,
            dynamics,
        })
    }

    /// Modal ratios checked; damped also with ζ = 0 when a joint has a dashpot.
    fn zeta(&self, damping: Option<Vec<f64>>) -> PyCoreResult<Option<Vec<f64>>> {
        let n = self.inner.n();
        if let Some(z) = &damping {
            check_damping(z, n)?;
        }
        Ok(damping.or_else(|| self.vehicle.has_dashpots().then(|| vec![0.0; n])))
    }
}

py_getters! {
    PyRitzModel as "RitzModel" (self, py) {
        /// Number of modes N.
        n: usize = self.inner.n();
        /// The modes (admissible functions).
        modes: PyModeSet = PyModeSet {
            inner: self.inner.modes.clone(),
            vehicle: self.vehicle.clone(),
        };
        /// omega_1(0) = lam_1^2.
        omega1: f64 = self.inner.omega1();
        mass: Bound<'py, PyArray2<f64>> = faer_matrix(py, &self.inner.m);
        k0: Bound<'py, PyArray2<f64>> = faer_matrix(py, &self.inner.k0);
        g: Bound<'py, PyArray2<f64>> = faer_matrix(py, &self.inner.g);
        f: Bound<'py, PyArray2<f64>> = faer_matrix(py, &self.inner.f);
        /// Joint dashpot damping matrix (non-dimensional time).
        c_joint: Bound<'py, PyArray2<f64>> = faer_matrix(py, &self.inner.c_joint);
    }
    #[new]
    fn new(py: Python<'_>, structure: &PyVehicleStructure, n_modes: usize) -> PyCoreResult<Self> {
        Self::build(py, structure.inner.clone(), n_modes)
    }
    /// K(P0) = K0 - P0 G + P0 F (P0 in units of EI_ref/L^2).
    fn stiffness<'py>(&self, py: Python<'py>, p0: f64) -> PyCoreResult<Bound<'py, PyArray2<f64>>> {
        check_p0(p0)?;
        Ok(faer_matrix(py, &self.inner.stiffness(p0)))
    }
    /// C = diag(2 zeta_i lam_i^2) + C_joint.
    fn damping_matrix<'py>(
        &self,
        py: Python<'py>,
        damping: Vec<f64>,
    ) -> PyCoreResult<Bound<'py, PyArray2<f64>>> {
        check_damping(&damping, self.inner.n())?;
        Ok(faer_matrix(py, &RitzMatrices::damping_matrix(&self.inner, &damping)))
    }
    /// mu = omega_bar^2 eigenvalues of M^-1 K(P0), sorted by real part.
    fn mu<'py>(&self, py: Python<'py>, p0: f64) -> PyCoreResult<Bound<'py, PyArray1<Complex64>>> {
        check_p0(p0)?;
        Ok(PyArray1::from_vec(py, to_c(self.dynamics.mu(p0)?)))
    }
    /// omega_bar = omega / omega_1(0), sorted by real part.
    fn frequencies<'py>(
        &self,
        py: Python<'py>,
        p0: f64,
    ) -> PyCoreResult<Bound<'py, PyArray1<Complex64>>> {
        check_p0(p0)?;
        Ok(PyArray1::from_vec(py, to_c(self.dynamics.frequencies(p0)?)))
    }
    /// omega_bar for every P0 of `p0s`: shape (len(p0s), n).
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        p0s: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
        let p = p0s.as_slice()?.to_vec();
        for &v in &p {
            check_p0(v).map_err(CoreErrorPy)?;
        }
        let n = self.inner.n();
        let d = &self.dynamics;
        let rows = py
            .detach(|| {
                p.iter()
                    .map(|&x| d.frequencies(x))
                    .collect::<Result<Vec<_>, _>>()
            })
            .map_err(CoreErrorPy)?;
        let out = Array2::from_shape_fn((p.len(), n), |(k, i)| {
            Complex64::new(rows[k][i].re, rows[k][i].im)
        });
        Ok(out.into_pyarray(py))
    }
    /// First-order eigenvalues s at P0 (damped with `damping` and the joint dashpots).
    #[pyo3(signature = (p0, damping=None))]
    fn state_eigenvalues<'py>(
        &self,
        py: Python<'py>,
        p0: f64,
        damping: Option<Vec<f64>>,
    ) -> PyCoreResult<Bound<'py, PyArray1<Complex64>>> {
        check_p0(p0)?;
        let z = self.zeta(damping)?;
        let ev = match &z {
            None => self.dynamics.state_eigenvalues(p0)?,
            Some(z) => Dynamics::new(&self.inner, Some(z))?.state_eigenvalues(p0)?,
        };
        Ok(PyArray1::from_vec(py, to_c(ev)))
    }
    /// The critical thrust of the lowest `n_monitor` modes (damped when `damping` is given or a
    /// joint has a dashpot); `p0_max` in units of EI_ref/L^2.
    #[pyo3(signature = (n_monitor=DEFAULT_N_MONITOR, damping=None, p0_max=DEFAULT_P0_MAX, rel_tol=DEFAULT_REL_TOL))]
    fn critical_force(
        &self,
        py: Python<'_>,
        n_monitor: usize,
        damping: Option<Vec<f64>>,
        p0_max: f64,
        rel_tol: f64,
    ) -> PyCoreResult<PyCriticalThrust> {
        if let Some(z) = &damping {
            check_damping(z, self.inner.n())?;
        }
        let c = py.detach(|| {
            self.vehicle
                .critical_thrust(&self.inner, n_monitor, damping, p0_max, rel_tol)
        })?;
        Ok(c.into())
    }
    /// The SI modal model under thrust `p0` (N), sensor at `x_imu`, force at `x_force` (m).
    fn elastic_model(
        &self,
        p0: f64,
        damping: Vec<f64>,
        x_imu: f64,
        x_force: f64,
    ) -> PyCoreResult<super::vehicle::PyModalModel> {
        let m = self
            .vehicle
            .elastic_model(&self.inner, p0, &damping, x_imu, x_force)?;
        Ok(super::vehicle::PyModalModel { inner: m })
    }
}

py_record! {
    /// The first instability of the monitored modes, or none up to the searched limit: the
    /// thrust in N and in units of EI_ref/L^2, the modes, the frequency in rad/s and over
    /// omega_1(0). The fields of `flexlv.CriticalThrust`, which is built from it.
    pub struct PyCriticalThrust as "CriticalThrust" {
        thrust: f64,
        p0_bar: f64,
        kind: &'static str,
        modes: (usize, usize),
        frequency_rad_s: f64,
        frequency_bar: f64,
        n_modes: usize,
        damped: bool,
        thrust_max: f64,
        p0_bar_max: f64,
    }
    fn __repr__(&self) -> String {
        format!(
            "CriticalThrust(thrust={} N, p0_bar={}, kind='{}', modes={:?})",
            Compact(self.thrust),
            Compact(self.p0_bar),
            self.kind,
            self.modes
        )
    }
}

impl From<CriticalThrust> for PyCriticalThrust {
    fn from(c: CriticalThrust) -> Self {
        Self {
            thrust: c.thrust,
            p0_bar: c.p0_bar,
            kind: c.kind.as_str(),
            modes: c.modes,
            frequency_rad_s: c.frequency_rad_s,
            frequency_bar: c.frequency_bar,
            n_modes: c.n_modes,
            damped: c.damped,
            thrust_max: c.thrust_max,
            p0_bar_max: c.p0_bar_max,
        }
    }
}

/// Result of `critical_force_many`: one entry per configuration (immutable arrays).
#[pyclass(name = "CriticalForceBatch", module = "flexlv._core", frozen)]
pub struct PyCriticalForceBatch {
    p0: Vec<f64>,
    kind: Vec<i8>,
    mode_a: Vec<i16>,
    mode_b: Vec<i16>,
    frequency: Vec<f64>,
    error: Vec<String>,
}

fn readonly<'py, T: numpy::Element>(py: Python<'py>, v: &[T]) -> PyResult<Bound<'py, PyArray1<T>>> {
    let a = PyArray1::from_slice(py, v);
    a.readwrite().make_nonwriteable();
    Ok(a)
}

py_getters! {
    PyCriticalForceBatch as "CriticalForceBatch" (self, py) {
        /// P0cr (inf for "none" and "failed").
        p0: PyResult<Bound<'py, PyArray1<f64>>> = readonly(py, &self.p0);
        /// Outcome codes (see `OUTCOMES`): 0 flutter, 1 divergence, -1 none, -2 failed.
        kind: PyResult<Bound<'py, PyArray1<i8>>> = readonly(py, &self.kind);
        /// First mode involved (1-based; 0 for none and failed).
        mode_a: PyResult<Bound<'py, PyArray1<i16>>> = readonly(py, &self.mode_a);
        /// Second mode involved (1-based; 0 for none and failed).
        mode_b: PyResult<Bound<'py, PyArray1<i16>>> = readonly(py, &self.mode_b);
        /// omega / omega_1(0) at P0cr (0 for divergence, none and failed).
        frequency: PyResult<Bound<'py, PyArray1<f64>>> = readonly(py, &self.frequency);
        /// The reason of each failed configuration, "" elsewhere.
        error: Vec<String> = self.error.clone();
    }
    fn __len__(&self) -> usize {
        self.p0.len()
    }
}

/// The options of a critical search.
pub(crate) fn options(
    n_monitor: usize,
    damping: Option<Vec<f64>>,
    p0_max: f64,
    rel_tol: f64,
) -> CriticalOptions {
    CriticalOptions {
        n_monitor,
        damping,
        p0_max,
        rel_tol,
    }
}

/// The search results `cs` of `vehicle` in SI (ω1(0) from the roots of each N).
/// The critical searches `search` on the structure's vehicle (interruptible), in SI.
fn searched_in_si(
    py: Python<'_>,
    structure: &PyVehicleStructure,
    search: impl FnOnce(
            &Vehicle,
            &flexlv_core::parallel::Cancel,
        ) -> flexlv_core::CoreResult<Vec<stability::Critical>>
        + Send,
) -> PyResult<Vec<PyCriticalThrust>> {
    let v = structure.inner.clone();
    let cs = super::interruptible_all(py, |cancel| search(&v, cancel))?;
    let lam1 = py.detach(|| v.roots(1)).map_err(CoreErrorPy)?[0];
    Ok(cs
        .iter()
        .map(|c| v.critical_thrust_of(c, lam1 * lam1).into())
        .collect())
}

/// P0cr for increasing N (see `RitzModel.critical_force`); damping one ratio for all modes.
#[pyfunction]
#[pyo3(signature = (structure, ns, n_monitor=DEFAULT_N_MONITOR, damping=None, p0_max=DEFAULT_P0_MAX, rel_tol=DEFAULT_REL_TOL))]
fn convergence(
    py: Python<'_>,
    structure: &PyVehicleStructure,
    ns: Vec<usize>,
    n_monitor: usize,
    damping: Option<f64>,
    p0_max: f64,
    rel_tol: f64,
) -> PyResult<Vec<PyCriticalThrust>> {
    let o = options(n_monitor, damping.map(|z| vec![z]), p0_max, rel_tol);
    searched_in_si(py, structure, |v, cancel| {
        stability::convergence_until(v, &ns, &o, cancel)
    })
}

/// Converged P0cr: N = 8, 12, … until successive values agree to `rtol`.
#[pyfunction]
#[pyo3(signature = (structure, n_monitor=DEFAULT_N_MONITOR, damping=None, rtol=DEFAULT_CONVERGENCE_RTOL, n_max=DEFAULT_N_MAX, p0_max=DEFAULT_P0_MAX, rel_tol=DEFAULT_REL_TOL))]
#[allow(clippy::too_many_arguments)]
fn converged_critical_force(
    py: Python<'_>,
    structure: &PyVehicleStructure,
    n_monitor: usize,
    damping: Option<f64>,
    rtol: f64,
    n_max: usize,
    p0_max: f64,
    rel_tol: f64,
) -> PyResult<Vec<PyCriticalThrust>> {
    let o = options(n_monitor, damping.map(|z| vec![z]), p0_max, rel_tol);
    searched_in_si(py, structure, |v, cancel| {
        stability::converged_critical_force_until(v, &o, rtol, n_max, cancel)
    })
}

/// P0cr of many jointed beams in parallel (rayon, GIL released; safe in forked children).
///
/// A configuration whose solve fails is the outcome "failed" (code -2) with its reason in
/// `error`; stable up to `p0_max` is "none" (code -1, p0 = inf). Ctrl-C stops it within one
/// configuration's time: `KeyboardInterrupt` whose `partial` is the batch, the configurations
/// not started "failed" with the reason "not computed: interrupted (Ctrl-C)".
#[pyfunction]
#[pyo3(signature = (l1, kr, ks, n_modes=8, n_monitor=DEFAULT_N_MONITOR, p0_max=DEFAULT_P0_MAX, rel_tol=DEFAULT_REL_TOL))]
#[allow(clippy::too_many_arguments)]
fn critical_force_many<'py>(
    py: Python<'py>,
    l1: PyReadonlyArray1<'py, f64>,
    kr: PyReadonlyArray1<'py, f64>,
    ks: PyReadonlyArray1<'py, f64>,
    n_modes: usize,
    n_monitor: usize,
    p0_max: f64,
    rel_tol: f64,
) -> PyResult<PyCriticalForceBatch> {
    let (l1, kr, ks) = (l1.as_slice()?, kr.as_slice()?, ks.as_slice()?);
    if l1.len() != kr.len() || l1.len() != ks.len() {
        return Err(CoreErrorPy(CoreError::InvalidInput {
            name: "l1, kr, ks",
            reason: "the three point arrays must have the same length",
        })
        .into());
    }
    if l1.len() > MAX_BATCH {
        return Err(PyValueError::new_err(format!(
            "l1, kr, ks: {} configurations; allowed: at most {MAX_BATCH} per call",
            l1.len()
        )));
    }
    check_count(n_modes).map_err(CoreErrorPy)?;
    let o = options(n_monitor, None, p0_max, rel_tol);
    let configs: Vec<Configuration> = (0..l1.len())
        .map(|i| Configuration {
            l1: l1[i],
            kr: kr[i],
            ks: ks[i],
        })
        .collect();
    // validate every point and the options before any work starts
    for c in &configs {
        Vehicle::jointed_beam(c.l1, c.kr, c.ks).map_err(CoreErrorPy)?;
    }
    o.validate(n_modes).map_err(CoreErrorPy)?;
    let (res, raised) = super::interruptible(py, |cancel| {
        stability::critical_force_many(&configs, n_modes, &o, cancel)
    });
    let n = res.len();
    let mut out = PyCriticalForceBatch {
        p0: Vec::with_capacity(n),
        kind: Vec::with_capacity(n),
        mode_a: Vec::with_capacity(n),
        mode_b: Vec::with_capacity(n),
        frequency: Vec::with_capacity(n),
        error: Vec::with_capacity(n),
    };
    for r in res {
        match r {
            Ok(c) => {
                out.p0.push(c.p0);
                out.kind.push(c.kind.code());
                out.mode_a.push(c.modes.0 as i16);
                out.mode_b.push(c.modes.1 as i16);
                out.frequency.push(c.frequency);
                out.error.push(String::new());
            }
            Err(e) => {
                out.p0.push(f64::INFINITY);
                out.kind.push(CODE_FAILED);
                out.mode_a.push(0);
                out.mode_b.push(0);
                out.frequency.push(0.0);
                out.error.push(e.to_string());
            }
        }
    }
    super::finish_interruptible(py, out, raised)
}

/// The paper's jointed beam (validated): the vehicle preset, as a `VehicleStructure`.
#[pyfunction]
#[pyo3(name = "JointedBeam")]
fn jointed_beam(l1: f64, kr: f64, ks: f64) -> PyCoreResult<PyVehicleStructure> {
    Ok(PyVehicleStructure {
        inner: Arc::new(Vehicle::jointed_beam(l1, kr, ks)?),
    })
}

/// The structural rules of the core, for Python to read instead of retyping them.
fn add_constants(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("MAX_MODES", MAX_MODES)?;
    m.add("MAX_LAM", MAX_LAM)?;
    m.add("MIN_L1", MIN_L1)?;
    m.add("MIN_STIFFNESS", MIN_STIFFNESS)?;
    m.add("MAX_STIFFNESS", MAX_STIFFNESS)?;
    m.add("DEFAULT_N_MONITOR", DEFAULT_N_MONITOR)?;
    m.add("DEFAULT_P0_MAX", DEFAULT_P0_MAX)?;
    m.add("P0_LIMIT", P0_LIMIT)?;
    m.add("DEFAULT_REL_TOL", DEFAULT_REL_TOL)?;
    m.add("MIN_REL_TOL", MIN_REL_TOL)?;
    m.add("MAX_REL_TOL", MAX_REL_TOL)?;
    m.add("MAX_DAMPING", MAX_DAMPING)?;
    m.add("DEFAULT_CONVERGENCE_RTOL", DEFAULT_CONVERGENCE_RTOL)?;
    m.add("MIN_CONVERGENCE_RTOL", MIN_CONVERGENCE_RTOL)?;
    m.add("MAX_CONVERGENCE_RTOL", MAX_CONVERGENCE_RTOL)?;
    m.add("DEFAULT_N_MAX", DEFAULT_N_MAX)?;
    m.add("MAX_BATCH", MAX_BATCH)?;
    m.add("CODE_FLUTTER", Kind::Flutter.code())?;
    m.add("CODE_DIVERGENCE", Kind::Divergence.code())?;
    m.add("CODE_NONE", Kind::None.code())?;
    m.add("CODE_FAILED", CODE_FAILED)?;
    m.add("OUTCOMES", OUTCOMES.to_vec())?;
    Ok(())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyModeSet>()?;
    m.add_class::<PyRitzModel>()?;
    m.add_class::<PyCriticalThrust>()?;
    m.add_class::<PyCriticalForceBatch>()?;
    add_constants(m)?;
    m.add_function(wrap_pyfunction!(jointed_beam, m)?)?;
    m.add_function(wrap_pyfunction!(convergence, m)?)?;
    m.add_function(wrap_pyfunction!(converged_critical_force, m)?)?;
    m.add_function(wrap_pyfunction!(critical_force_many, m)?)?;
    Ok(())
}
