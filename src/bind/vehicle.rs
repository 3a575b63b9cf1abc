//! Bindings of the vehicle: `_core.VehicleStructure` (segments, joints, point masses; the
//! paper's jointed beam a preset), the SI modal model `_core.ModalModel` and the critical thrust
//! of modal data from elsewhere. Inputs arrive as typed objects (any object with the fields).
use super::fields::py_getters;
use super::structure::{PyCriticalThrust, PyModeSet, PyRitzModel};
use crate::{field_error, PyCoreResult};
use flexlv_core::stability::CriticalOptions;
use flexlv_core::vehicle::{check_position, Joint, PointMass, Segment, Vehicle};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;

/// A segment as it arrives from Python (`flexlv.Segment` or anything with these fields).
#[derive(FromPyObject)]
pub struct SegmentArg {
    length: f64,
    ei: f64,
    mass_per_length: f64,
    /// κGA, N (None: rigid in shear)
    #[pyo3(default)]
    shear_stiffness: Option<f64>,
    /// ρI, kg m
    #[pyo3(default)]
    rotary_inertia: f64,
}

/// A description the core takes as it is, as it arrives from Python (any object with the
/// fields), and its conversion: the field list written once.
macro_rules! py_arg {
    ($(#[$doc:meta])* $arg:ident => $core:ident { $($field:ident),* $(,)? }) => {
        $(#[$doc])*
        #[derive(FromPyObject)]
        pub struct $arg {
            $($field: f64,)*
        }
        impl From<&$arg> for $core {
            fn from(a: &$arg) -> Self {
                Self { $($field: a.$field,)* }
            }
        }
    };
}

py_arg!(
    /// A joint as it arrives from Python (`flexlv.Joint`).
    JointArg => Joint { kr, ks, cr, cs }
);
py_arg!(
    /// A point mass as it arrives from Python (`flexlv.PointMass`).
    PointMassArg => PointMass { x, mass, inertia }
);

/// The validated vehicle structure (SI description, non-dimensional chain).
#[pyclass(name = "VehicleStructure", module = "flexlv._core", frozen)]
pub struct PyVehicleStructure {
    pub inner: Arc<Vehicle>,
}

py_getters! {
    PyVehicleStructure as "VehicleStructure" (self, py) {
        /// Total length L, m.
        length: f64 = self.inner.length;
        /// Total mass, kg.
        mass: f64 = self.inner.mass();
        /// Reference bending stiffness EI_ref (length-weighted mean), N m^2.
        ei_ref: f64 = self.inner.ei_ref;
        /// Reference mass per length m_ref (length-weighted mean), kg/m.
        m_ref: f64 = self.inner.m_ref;
        /// tau = sqrt(m_ref L^4 / EI_ref), s.
        time_scale: f64 = self.inner.time_scale();
        /// EI_ref / L^2, N.
        force_scale: f64 = self.inner.force_scale();
        /// Positions of the stations (piece ends), x/L.
        stations: Bound<'py, PyArray1<f64>> = self
            .inner
            .stations
            .iter()
            .map(|s| s.x)
            .collect::<Vec<_>>()
            .into_pyarray(py);
        /// Positions x/L of the joints.
        joints: Bound<'py, PyArray1<f64>> =
            super::structure::joint_positions(&self.inner).into_pyarray(py);
    }
    #[new]
    fn new(
        segments: Vec<SegmentArg>,
        joints: Vec<JointArg>,
        point_masses: Vec<PointMassArg>,
    ) -> PyResult<Self> {
        let s: Vec<Segment> = segments
            .iter()
            .map(|a| Segment {
                length: a.length,
                ei: a.ei,
                mass_per_length: a.mass_per_length,
                shear_stiffness: a.shear_stiffness.unwrap_or(f64::INFINITY),
                rotary_inertia: a.rotary_inertia,
            })
            .collect();
        let j: Vec<Joint> = joints.iter().map(Joint::from).collect();
        let p: Vec<PointMass> = point_masses.iter().map(PointMass::from).collect();
        let v = Vehicle::new(&s, &j, &p).map_err(field_error)?;
        Ok(Self { inner: Arc::new(v) })
    }

    /// The paper's jointed beam: the non-dimensional vehicle L = EI = m = 1 with the joint at
    /// `l1` (rotational spring `kr`, shear spring `ks`).
    #[staticmethod]
    fn jointed_beam(l1: f64, kr: f64, ks: f64) -> PyCoreResult<Self> {
        Ok(Self {
            inner: Arc::new(Vehicle::jointed_beam(l1, kr, ks)?),
        })
    }

    /// Axial compression per unit thrust N(x)/P0 at x/L.
    fn axial_load<'py>(
        &self,
        py: Python<'py>,
        x: Vec<f64>,
    ) -> PyCoreResult<Bound<'py, PyArray1<f64>>> {
        let mut out = Vec::with_capacity(x.len());
        for v in x {
            check_position("x", v)?;
            out.push(self.inner.axial_load(v));
        }
        Ok(out.into_pyarray(py))
    }
    /// The first `n` elastic roots lam_i (omega_bar_i = lam_i^2).
    fn roots<'py>(&self, py: Python<'py>, n: usize) -> PyCoreResult<Bound<'py, PyArray1<f64>>> {
        let v = self.inner.clone();
        let r = py.detach(move || v.roots(n))?;
        Ok(r.into_pyarray(py))
    }
    /// Wittrick-Williams count of the elastic roots below `lam` (1e-3 <= lam <= 1e6).
    fn count_below(&self, lam: f64) -> PyCoreResult<usize> {
        Ok(self.inner.count_below(self.inner.check_lam(lam)?)?)
    }
    /// The pole-free root function of the exact dynamic stiffness at `lam` (zero at the roots).
    fn root_function(&self, lam: f64) -> PyCoreResult<f64> {
        Ok(self.inner.root_function(self.inner.check_lam(lam)?)?)
    }
    /// The first `n` mass-normalised elastic modes.
    fn modes(&self, py: Python<'_>, n: usize) -> PyCoreResult<PyModeSet> {
        let v = self.inner.clone();
        let m = py.detach(move || v.modes(n))?;
        Ok(PyModeSet {
            inner: m,
            vehicle: self.inner.clone(),
        })
    }
    /// The Ritz model with `n_modes` exact modes.
    fn ritz(&self, py: Python<'_>, n_modes: usize) -> PyCoreResult<PyRitzModel> {
        PyRitzModel::build(py, self.inner.clone(), n_modes)
    }
    /// Default search limit of the critical thrust, in units of EI_ref/L^2.
    #[staticmethod]
    fn default_p0_max() -> f64 {
        CriticalOptions::default().p0_max
    }
}

/// The modal model in SI units (arrays for `flexlv.ElasticModel`).
#[pyclass(name = "ModalModel", module = "flexlv._core", frozen)]
pub struct PyModalModel {
    pub inner: flexlv_core::closed_loop::ElasticModel,
}

fn square<'py>(py: Python<'py>, n: usize, v: &[f64]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    Ok(Array2::from_shape_vec((n, n), v.to_vec())
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .into_pyarray(py))
}

py_getters! {
    PyModalModel as "ModalModel" (self, py) {
        k: PyResult<Bound<'py, PyArray2<f64>>> =
            square(py, self.inner.n_modes(), self.inner.stiffness());
        c: PyResult<Bound<'py, PyArray2<f64>>> =
            square(py, self.inner.n_modes(), self.inner.damping());
        b: Bound<'py, PyArray1<f64>> = self.inner.force_vector().to_vec().into_pyarray(py);
        slope: Bound<'py, PyArray1<f64>> = self.inner.slope_vector().to_vec().into_pyarray(py);
        deflection: Bound<'py, PyArray1<f64>> =
            self.inner.deflection_vector().to_vec().into_pyarray(py);
    }
}

/// Registers the vehicle classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("VEHICLE_MIN_PIECE", flexlv_core::vehicle::layout::MIN_PIECE)?;
    m.add(
        "MAX_MODAL_FREQUENCY",
        flexlv_core::vehicle::si::MAX_MODAL_FREQUENCY,
    )?;
    m.add_class::<PyVehicleStructure>()?;
    m.add_class::<PyModalModel>()?;
    m.add_function(wrap_pyfunction!(modal_critical_thrust, m)?)?;
    Ok(())
}

/// The critical thrust of modal data from elsewhere (SI): natural frequencies `omega` (rad/s),
/// damping matrix `c` (1/s), geometric stiffness `g` and follower matrix `f` per newton of
/// thrust (unit modal masses); `p0_max` in N.
#[pyfunction]
#[pyo3(signature = (omega, c, g, f, n_monitor, damped, p0_max, rel_tol=1e-6))]
#[allow(clippy::too_many_arguments)]
fn modal_critical_thrust(
    py: Python<'_>,
    omega: Vec<f64>,
    c: Vec<f64>,
    g: Vec<f64>,
    f: Vec<f64>,
    n_monitor: usize,
    damped: bool,
    p0_max: f64,
    rel_tol: f64,
) -> PyCoreResult<PyCriticalThrust> {
    let m = flexlv_core::vehicle::ModalMatrices::new(&omega, &c, &g, &f)?;
    let r = py.detach(|| m.critical_thrust(n_monitor, damped, p0_max, rel_tol))?;
    Ok(r.into())
}
