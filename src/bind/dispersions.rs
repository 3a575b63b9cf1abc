//! Binding of the dispersions' chunk: `_core.dispersions_batch` (one core call for a chunk of
//! Monte Carlo samples, the GIL released), its typed result `_core.DispersionBatch` and the
//! `_core.StopFlag` a caller sets to stop a running call between samples.

use flexlv_core::parallel::Cancel;
use std::sync::Arc;

use flexlv_core::closed_loop::{
    dispersions_batch, Dispersed, DispersionCase, NotchOption, DEFAULT_LOOP,
};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyReadonlyArray2};
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;

use super::closed_loop::{PyLoopConfig, PyMarginCriteria};
use super::fields::py_record;
use super::vehicle::PyVehicleStructure;
use crate::CoreErrorPy;

/// A flag shared with running core calls: `set()` makes them stop between samples.
#[pyclass(name = "StopFlag", module = "flexlv._core", frozen)]
pub struct PyStopFlag {
    inner: Arc<Cancel>,
}

#[pymethods]
impl PyStopFlag {
    #[new]
    fn new() -> Self {
        Self {
            inner: Arc::new(Cancel::new()),
        }
    }
    /// Ask every call holding this flag to stop.
    fn set(&self) {
        self.inner.cancel();
    }
    /// Whether the flag is set.
    #[getter]
    fn is_set(&self) -> bool {
        self.inner.is_cancelled()
    }
    fn __repr__(&self) -> String {
        format!("StopFlag(set={})", self.is_set())
    }
}

py_record! {
    /// The results of a chunk of samples (see `flexlv.dispersions`): arrays (sample, p0, notch),
    /// (sample, p0) or (sample,), and the distinct failure reasons the codes point at.
    pub struct PyDispersionBatch as "DispersionBatch" {
        stable: Py<PyArray3<bool>>,
        growth_rate: Py<PyArray3<f64>>,
        growth_frequency: Py<PyArray3<f64>>,
        notch_frequency: Py<PyArray3<f64>>,
        diverged: Py<PyArray3<bool>>,
        gain_margin_db: Py<PyArray3<f64>>,
        phase_margin_deg: Py<PyArray3<f64>>,
        delay_margin_s: Py<PyArray3<f64>>,
        bending_frequency: Py<PyArray2<f64>>,
        structural_growth: Py<PyArray2<f64>>,
        failed: Py<PyArray1<bool>>,
        /// 0: no failure; c > 0: `reasons[c - 1]`
        reason_code: Py<PyArray1<u32>>,
        reasons: Vec<String>,
    }
}

fn target(list: &str, index: usize, field: &str) -> PyResult<Dispersed> {
    Ok(match (list, field) {
        ("segments", "length") => Dispersed::SegmentLength(index),
        ("segments", "ei") => Dispersed::SegmentEi(index),
        ("segments", "mass_per_length") => Dispersed::SegmentMass(index),
        ("joints", "kr") => Dispersed::JointKr(index),
        ("joints", "ks") => Dispersed::JointKs(index),
        ("joints", "cr") => Dispersed::JointCr(index),
        ("joints", "cs") => Dispersed::JointCs(index),
        ("point_masses", "x") => Dispersed::PointMassX(index),
        ("point_masses", "mass") => Dispersed::PointMassMass(index),
        ("point_masses", "inertia") => Dispersed::PointMassInertia(index),
        ("loop", "damping") => Dispersed::Damping,
        ("loop", "x_imu") => Dispersed::XImu,
        ("loop", "tau") => Dispersed::Tau,
        ("loop", "force_per_rad") => Dispersed::ForcePerRad,
        ("loop", "kp") => Dispersed::Kp,
        ("loop", "kd") => Dispersed::Kd,
        ("loop", "ki") => Dispersed::Ki,
        ("rigid", _) => {
            let names = ["a1", "a2", "a3", "a4", "a5", "a6", "b1", "b2"];
            match names.iter().position(|n| *n == field) {
                Some(i) => Dispersed::Rigid(i),
                None => {
                    return Err(PyValueError::new_err(format!(
                        "columns: no rigid coefficient {field:?}; allowed: a1..a6, b1, b2"
                    )))
                }
            }
        }
        _ => {
            return Err(PyValueError::new_err(format!(
                "columns: ({list:?}, {index}, {field:?}) is not a dispersible quantity"
            )))
        }
    })
}

/// The results of every sample of `factors` (k × len(columns)) at every thrust of `p0s` [N]
/// and notch option of `notches` ("none", "fixed", "adaptive"), in one core call: each
/// sample's vehicle (`vehicle` with its fields scaled), Ritz model of `n_modes`, elastic models
/// and loop (`config`'s settings scaled; its notch ignored, the estimator band following the
/// sample's first bending mode). `columns[j]`: the `(list, index, field)` quantities the factor
/// column j scales (`("segments", 1, "ei")`, `("loop", 0, "tau")`, `("rigid", 0, "a1")`).
/// `stop`: a `StopFlag` checked between samples (set: `KeyboardInterrupt`).
#[pyfunction]
#[pyo3(name = "dispersions_batch", signature = (config, vehicle, n_modes, damping, x_imu, x_force, columns, factors, p0s,
    notches, nominal_frequency, t_end, criteria, stop=None))]
#[allow(clippy::too_many_arguments)]
fn dispersions_batch_py(
    py: Python<'_>,
    config: &PyLoopConfig,
    vehicle: &PyVehicleStructure,
    n_modes: usize,
    damping: Vec<f64>,
    x_imu: f64,
    x_force: f64,
    columns: Vec<Vec<(String, usize, String)>>,
    factors: PyReadonlyArray2<'_, f64>,
    p0s: Vec<f64>,
    notches: Vec<String>,
    nominal_frequency: Vec<f64>,
    t_end: f64,
    criteria: &PyMarginCriteria,
    stop: Option<&PyStopFlag>,
) -> PyResult<PyDispersionBatch> {
    let cols: Vec<Vec<Dispersed>> = columns
        .iter()
        .map(|c| c.iter().map(|(l, i, f)| target(l, *i, f)).collect())
        .collect::<PyResult<_>>()?;
    let opts: Vec<NotchOption> = notches
        .iter()
        .map(|n| match n.as_str() {
            "none" => Ok(NotchOption::None),
            "fixed" => Ok(NotchOption::Fixed),
            "adaptive" => Ok(NotchOption::Adaptive),
            other => Err(PyValueError::new_err(format!(
                "notches: {other:?} is not a notch option; allowed: none, fixed, adaptive"
            ))),
        })
        .collect::<PyResult<_>>()?;
    let f = factors.as_array();
    if f.ncols() != cols.len() {
        return Err(PyValueError::new_err(format!(
            "factors has {} columns; allowed: one per entry of columns ({})",
            f.ncols(),
            cols.len()
        )));
    }
    let k = f.nrows();
    let flat: Vec<f64> = f.iter().copied().collect();
    let case = DispersionCase {
        vehicle: &vehicle.inner,
        n_modes,
        damping: &damping,
        x_imu,
        x_force,
        settings: config.settings(),
        columns: &cols,
        p0s: &p0s,
        notches: &opts,
        nominal_frequency: &nominal_frequency,
        t_end,
        reference: DEFAULT_LOOP.reference,
        criteria: criteria.core(),
    };
    let flag = stop.map_or_else(|| Arc::new(Cancel::new()), |s| s.inner.clone());
    let b = py
        .detach(|| dispersions_batch(&case, &flat, &flag))
        .map_err(CoreErrorPy)?;
    if b.completed < k {
        return Err(PyKeyboardInterrupt::new_err(format!(
            "dispersions: stopped after {} of {k} samples",
            b.completed
        )));
    }
    let (np, nn) = (p0s.len(), opts.len());
    let a3 =
        |v: Vec<f64>| Array3::from_shape_vec((k, np, nn), v).map(|a| a.into_pyarray(py).unbind());
    let b3 =
        |v: Vec<bool>| Array3::from_shape_vec((k, np, nn), v).map(|a| a.into_pyarray(py).unbind());
    let a2 = |v: Vec<f64>| Array2::from_shape_vec((k, np), v).map(|a| a.into_pyarray(py).unbind());
    let shape = |e: numpy::ndarray::ShapeError| PyValueError::new_err(e.to_string());
    Ok(PyDispersionBatch {
        stable: b3(b.stable).map_err(shape)?,
        growth_rate: a3(b.growth_rate).map_err(shape)?,
        growth_frequency: a3(b.growth_frequency).map_err(shape)?,
        notch_frequency: a3(b.notch_frequency).map_err(shape)?,
        diverged: b3(b.diverged).map_err(shape)?,
        gain_margin_db: a3(b.gain_margin_db).map_err(shape)?,
        phase_margin_deg: a3(b.phase_margin_deg).map_err(shape)?,
        delay_margin_s: a3(b.delay_margin_s).map_err(shape)?,
        bending_frequency: a2(b.bending_frequency).map_err(shape)?,
        structural_growth: a2(b.structural_growth).map_err(shape)?,
        failed: Array1::from_vec(b.failed).into_pyarray(py).unbind(),
        reason_code: Array1::from_vec(b.reason_code).into_pyarray(py).unbind(),
        reasons: b.reasons,
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyStopFlag>()?;
    m.add_class::<PyDispersionBatch>()?;
    m.add_function(wrap_pyfunction!(dispersions_batch_py, m)?)?;
    Ok(())
}
