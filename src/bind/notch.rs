//! Bindings of the notch stage: fixed lattice notch, the FRLS adaptive notch and the cascade.
//! Blocks of at least `DETACH_MIN` samples run with the GIL released.
//!
//! Thread sharing: every filter object is `frozen` and keeps its state behind a mutex, so a
//! filter shared between threads processes each call (a whole block) atomically, in some order.
//! The mutex is only ever taken and released inside one closure (never held while the GIL is
//! re-acquired), so a call waiting for it cannot deadlock with one that released the GIL.
use std::sync::{Mutex, MutexGuard};

use super::fields::py_getters;
use crate::PyCoreResult;
use flexlv_core::notch::{
    AdaptiveNotch, AdaptiveNotchCascade, AdaptiveNotchConfig, NotchCascadeConfig,
    NotchCoefficients, NotchState,
};
use flexlv_core::{CoreError, CoreResult};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;

/// Most sections of a cascade built from Python.
pub const MAX_SECTIONS: usize = 8;
type Cascade = AdaptiveNotchCascade<MAX_SECTIONS>;

/// The state of a filter; the core never panics while holding it, so a poisoned lock (a panic
/// elsewhere in the holding thread) still holds a consistent state.
fn locked<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// A 1-D float64 numpy array.
type Block<'py> = Bound<'py, PyArray1<f64>>;

/// Blocks at least this long are filtered with the GIL released.
const DETACH_MIN: usize = 4096;

fn contiguous<'a>(x: &'a PyReadonlyArray1<'_, f64>) -> CoreResult<&'a [f64]> {
    x.as_slice().map_err(|_| CoreError::InvalidInput {
        name: "x",
        reason: "x must be a contiguous 1-D float64 array",
    })
}

/// Run `f` on the locked state: directly when the block is short and the lock is free,
/// otherwise with the GIL released (a long block, or waiting for another thread's call).
fn with_state<T: Send, R: Send>(
    py: Python<'_>,
    state: &Mutex<T>,
    n: usize,
    f: impl Send + FnOnce(&mut T) -> R,
) -> R {
    if n < DETACH_MIN {
        match state.try_lock() {
            Ok(mut g) => return f(&mut g),
            Err(std::sync::TryLockError::Poisoned(e)) => return f(&mut e.into_inner()),
            Err(std::sync::TryLockError::WouldBlock) => {}
        }
    }
    py.detach(|| f(&mut locked(state)))
}

/// (b, a) of the lattice notch, equal to scipy.signal.iirnotch(f0, f0/bandwidth, fs).
#[pyfunction]
fn notch_coefficients(f0: f64, bandwidth: f64, fs: f64) -> PyCoreResult<([f64; 3], [f64; 3])> {
    Ok(ba(&NotchCoefficients::new(f0, bandwidth, fs)?))
}

/// The block calls of the adaptive notch and of the cascade.
trait BlockFilter: Send {
    /// notches in the filter (α values recorded per sample)
    fn sections(&self) -> usize;
    fn block(&mut self, x: &[f64], y: &mut [f64]) -> CoreResult<()>;
    fn block_recording(&mut self, x: &[f64], y: &mut [f64], alpha: &mut [f64]) -> CoreResult<()>;
}

impl BlockFilter for AdaptiveNotch {
    fn sections(&self) -> usize {
        1
    }
    fn block(&mut self, x: &[f64], y: &mut [f64]) -> CoreResult<()> {
        self.process_block(x, y)
    }
    fn block_recording(&mut self, x: &[f64], y: &mut [f64], alpha: &mut [f64]) -> CoreResult<()> {
        self.process_block_recording(x, y, alpha)
    }
}

impl BlockFilter for Cascade {
    fn sections(&self) -> usize {
        self.len()
    }
    fn block(&mut self, x: &[f64], y: &mut [f64]) -> CoreResult<()> {
        self.process_block(x, y)
    }
    fn block_recording(&mut self, x: &[f64], y: &mut [f64], alpha: &mut [f64]) -> CoreResult<()> {
        self.process_block_recording(x, y, alpha)
    }
}

/// The filtered block `xs` and, with `record`, the α of every section after each sample
/// (sample-major), with the number of sections.
type Filtered = (Vec<f64>, Option<Vec<f64>>, usize);
fn filter_block<F: BlockFilter>(
    py: Python<'_>,
    state: &Mutex<F>,
    xs: &[f64],
    record: bool,
) -> CoreResult<Filtered> {
    with_state(py, state, xs.len(), |f| {
        let mut y = vec![0.0; xs.len()];
        let n = f.sections();
        if record {
            let mut a = vec![0.0; xs.len() * n];
            f.block_recording(xs, &mut y, &mut a)?;
            Ok((y, Some(a), n))
        } else {
            f.block(xs, &mut y)?;
            Ok((y, None, n))
        }
    })
}

/// (b, a) of a notch.
fn ba(c: &NotchCoefficients) -> ([f64; 3], [f64; 3]) {
    (c.b(), c.a())
}

/// Fixed lattice notch with its state (the delay line carries over between blocks).
#[pyclass(name = "NotchFilter", module = "flexlv._core", frozen)]
pub struct PyNotchFilter {
    coeffs: NotchCoefficients,
    state: Mutex<NotchState>,
}

py_getters! {
    PyNotchFilter as "NotchFilter" (self, py) {
        alpha: f64 = self.coeffs.alpha();
        beta: f64 = self.coeffs.beta();
        b: [f64; 3] = self.coeffs.b();
        a: [f64; 3] = self.coeffs.a();
    }
    #[new]
    fn new(f0: f64, bandwidth: f64, fs: f64) -> PyCoreResult<Self> {
        Ok(Self {
            coeffs: NotchCoefficients::new(f0, bandwidth, fs)?,
            state: Mutex::new(NotchState::default()),
        })
    }
    /// Filter a block; non-finite samples pass through unchanged and leave the state untouched.
    fn process<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyCoreResult<Block<'py>> {
        let xs = contiguous(&x)?;
        let c = self.coeffs;
        let y = with_state(py, &self.state, xs.len(), |state| {
            let mut y = vec![0.0; xs.len()];
            state.process_block(&c, xs, &mut y).map(|_| y)
        })?;
        Ok(PyArray1::from_vec(py, y))
    }
    fn reset(&self, py: Python<'_>) {
        with_state(py, &self.state, 0, |s| s.reset());
    }
}

/// FRLS adaptive notch (the state carries over between blocks).
#[pyclass(name = "AdaptiveNotchCore", module = "flexlv._core", frozen)]
pub struct PyAdaptiveNotch {
    inner: Mutex<AdaptiveNotch>,
}

impl PyAdaptiveNotch {
    fn get<R: Send>(&self, py: Python<'_>, f: impl Send + FnOnce(&mut AdaptiveNotch) -> R) -> R {
        with_state(py, &self.inner, 0, f)
    }
}

py_getters! {
    PyAdaptiveNotch as "AdaptiveNotchCore" (self, py) {
        frequency: f64 = self.get(py, |n| n.frequency());
        alpha: f64 = self.get(py, |n| n.coefficients().alpha());
        beta: f64 = self.get(py, |n| n.coefficients().beta());
        /// (b, a) of the current notch.
        coefficients: ([f64; 3], [f64; 3]) = self.get(py, |n| ba(&n.coefficients()));
        covariance: f64 = self.get(py, |n| n.covariance());
        level: f64 = self.get(py, |n| n.level());
        holding: bool = self.get(py, |n| n.holding());
        rejected: u64 = self.get(py, |n| n.rejected());
        outliers: u64 = self.get(py, |n| n.outliers());
        restarts: u64 = self.get(py, |n| n.restarts());
    }
    #[new]
    #[pyo3(signature = (fs, f0, bandwidth, forgetting, p0, p_max, f_min, f_max, hold_level, gate))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        fs: f64,
        f0: f64,
        bandwidth: f64,
        forgetting: f64,
        p0: f64,
        p_max: f64,
        f_min: Option<f64>,
        f_max: Option<f64>,
        hold_level: f64,
        gate: f64,
    ) -> PyCoreResult<Self> {
        let d = AdaptiveNotchConfig::new(fs, f0, bandwidth);
        let cfg = AdaptiveNotchConfig {
            forgetting,
            p0,
            p_max,
            f_min: f_min.unwrap_or(d.f_min),
            f_max: f_max.unwrap_or(d.f_max),
            hold_level,
            gate,
            ..d
        };
        Ok(Self {
            inner: Mutex::new(AdaptiveNotch::new(cfg)?),
        })
    }

    /// Filter a block, one FRLS step per sample; with `record` also α after each sample.
    #[pyo3(signature = (x, record=false))]
    fn process<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        record: bool,
    ) -> PyCoreResult<(Block<'py>, Option<Block<'py>>)> {
        let xs = contiguous(&x)?;
        let (y, alpha, _) = filter_block(py, &self.inner, xs, record)?;
        Ok((
            PyArray1::from_vec(py, y),
            alpha.map(|a| PyArray1::from_vec(py, a)),
        ))
    }

    /// One sample (the real-time call).
    fn update(&self, py: Python<'_>, x: f64) -> f64 {
        self.get(py, |n| n.update(x))
    }
    fn reset(&self, py: Python<'_>) {
        self.get(py, |n| n.reset());
    }
    fn retune(&self, py: Python<'_>, f0: f64) -> PyCoreResult<()> {
        Ok(self.get(py, |n| n.retune(f0))?)
    }
}

/// Cascade of FRLS adaptive notches, one section per initial centre (docs/theory.md §6.4.2).
#[pyclass(name = "AdaptiveNotchCascadeCore", module = "flexlv._core", frozen)]
pub struct PyAdaptiveNotchCascade {
    inner: Mutex<Cascade>,
}

impl PyAdaptiveNotchCascade {
    fn get<R: Send>(&self, py: Python<'_>, f: impl Send + FnOnce(&mut Cascade) -> R) -> R {
        with_state(py, &self.inner, 0, f)
    }
    fn each<R: Send>(&self, py: Python<'_>, f: impl Send + Fn(&AdaptiveNotch) -> R) -> Vec<R> {
        self.get(py, |c| c.sections().iter().map(f).collect())
    }
}

/// Per-section values: one for all, or exactly one per section.
fn per_section(name: &'static str, v: &[f64], n: usize) -> CoreResult<Vec<f64>> {
    match v.len() {
        1 => Ok(vec![v[0]; n]),
        m if m == n => Ok(v.to_vec()),
        _ => Err(CoreError::InvalidInput {
            name,
            reason: "one value for every section or one per section (as many as f0)",
        }),
    }
}

py_getters! {
    PyAdaptiveNotchCascade as "AdaptiveNotchCascadeCore" (self, py) {
        sections: usize = self.get(py, |c| c.len());
        min_separation: f64 = self.get(py, |c| c.config().min_separation());
        /// (f_min, f_max) of every section.
        band: Vec<(f64, f64)> = self.get(py, |c| {
            c.config().sections().iter().map(|s| (s.f_min, s.f_max)).collect()
        });
        frequency: Vec<f64> = self.each(py, |s| s.frequency());
        alpha: Vec<f64> = self.each(py, |s| s.coefficients().alpha());
        /// The estimates before the separation rule (Eq. 6.4.3).
        estimate: Vec<f64> = self.get(py, |c| c.estimates().to_vec());
        beta: Vec<f64> = self.each(py, |s| s.coefficients().beta());
        /// (b, a) of every section's current notch.
        coefficients: Vec<([f64; 3], [f64; 3])> = self.each(py, |s| ba(&s.coefficients()));
        covariance: Vec<f64> = self.each(py, |s| s.covariance());
        level: Vec<f64> = self.each(py, |s| s.level());
        holding: Vec<bool> = self.each(py, |s| s.holding());
        rejected: Vec<u64> = self.each(py, |s| s.rejected());
        outliers: Vec<u64> = self.each(py, |s| s.outliers());
        restarts: Vec<u64> = self.each(py, |s| s.restarts());
    }
    /// Sections at the centres `f0`; every other per-section setting is one value for all or
    /// one per section; `f_min`/`f_max` None: the core's default band (an octave around the
    /// centres, Eq. 6.4.7); `min_separation` None: the largest width.
    #[new]
    #[pyo3(signature = (fs, f0, bandwidth, forgetting, p0, p_max, f_min, f_max, hold_level, gate, min_separation))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        fs: f64,
        f0: Vec<f64>,
        bandwidth: Vec<f64>,
        forgetting: Vec<f64>,
        p0: f64,
        p_max: f64,
        f_min: Option<Vec<f64>>,
        f_max: Option<Vec<f64>>,
        hold_level: f64,
        gate: f64,
        min_separation: Option<f64>,
    ) -> PyCoreResult<Self> {
        let n = f0.len();
        if n == 0 || n > MAX_SECTIONS {
            return Err(CoreError::InvalidInput {
                name: "f0",
                reason: "a cascade needs 1 to 8 initial centres",
            }
            .into());
        }
        let (lo, hi) = flexlv_core::notch::default_band(fs, &f0);
        let bandwidth = per_section("bandwidth", &bandwidth, n)?;
        let forgetting = per_section("forgetting", &forgetting, n)?;
        let f_min = per_section("f_min", f_min.as_deref().unwrap_or(&[lo]), n)?;
        let f_max = per_section("f_max", f_max.as_deref().unwrap_or(&[hi]), n)?;
        let sections: Vec<AdaptiveNotchConfig> = (0..n)
            .map(|k| AdaptiveNotchConfig {
                forgetting: forgetting[k],
                p0,
                p_max,
                f_min: f_min[k],
                f_max: f_max[k],
                hold_level,
                gate,
                ..AdaptiveNotchConfig::new(fs, f0[k], bandwidth[k])
            })
            .collect();
        let sep =
            min_separation.unwrap_or_else(|| flexlv_core::notch::default_min_separation(&sections));
        let cfg = NotchCascadeConfig::<MAX_SECTIONS>::from_sections(&sections, sep)?;
        Ok(Self {
            inner: Mutex::new(Cascade::new(cfg)?),
        })
    }

    /// Filter a block; with `record` also the applied α of every section after each sample,
    /// shape (len(x), sections).
    #[pyo3(signature = (x, record=false))]
    fn process<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        record: bool,
    ) -> PyCoreResult<(Block<'py>, Option<Bound<'py, PyArray2<f64>>>)> {
        let xs = contiguous(&x)?;
        let (y, alpha, n) = filter_block(py, &self.inner, xs, record)?;
        let alpha =
            match alpha {
                Some(a) => Some(PyArray1::from_vec(py, a).reshape([xs.len(), n]).map_err(
                    |_| CoreError::InvalidInput {
                        name: "x",
                        reason: "the recording could not be shaped (samples, sections)",
                    },
                )?),
                None => None,
            };
        Ok((PyArray1::from_vec(py, y), alpha))
    }

    /// One sample through every section (the real-time call).
    fn update(&self, py: Python<'_>, x: f64) -> f64 {
        self.get(py, |c| c.update(x))
    }
    fn reset(&self, py: Python<'_>) {
        self.get(py, |c| c.reset());
    }
    fn retune(&self, py: Python<'_>, f0: Vec<f64>) -> PyCoreResult<()> {
        Ok(self.get(py, |c| c.retune(&f0))?)
    }
}

/// The defaults of the adaptive notch that do not depend on fs, f0 or bandwidth, and the
/// cascade's capacity and default-band factors.
#[pyfunction]
fn adaptive_notch_defaults() -> (f64, f64, f64, f64, f64, u32, usize, f64, f64) {
    let d = AdaptiveNotchConfig::new(1.0, 0.25, 0.1);
    (
        d.forgetting,
        d.p0,
        d.p_max,
        d.hold_level,
        d.gate,
        flexlv_core::notch::OUTLIER_RUN,
        MAX_SECTIONS,
        flexlv_core::notch::BAND_BELOW,
        flexlv_core::notch::BAND_ABOVE,
    )
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(notch_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(adaptive_notch_defaults, m)?)?;
    m.add_class::<PyNotchFilter>()?;
    m.add_class::<PyAdaptiveNotch>()?;
    m.add_class::<PyAdaptiveNotchCascade>()?;
    Ok(())
}
