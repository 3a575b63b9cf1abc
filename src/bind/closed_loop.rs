//! Bindings of the pitch loop. The configuration crosses as the typed [`PyLoopConfig`]
//! (`_core.LoopConfig`, keyword-only: a missing or misspelt field is a `TypeError` naming it),
//! the results as typed frozen classes: [`PyLoopRun`], [`PyLoopEigen`], [`PyOpenLoop`],
//! [`PyMarginTable`]. The defaults live in the core (`_core.loop_defaults()`).

use flexlv_core::closed_loop::{
    analyse, default_forgetting, frequency_response, margins_batch_until,
    margins_sweep_given_until, margins_sweep_until, notch_target, open_loop, sample_count,
    simulate_until, vehicle_defaults, AdaptiveNotchConfig, Airframe, ChannelChain, ElasticModel,
    Layout, LoopConfig, MarginCriteria, NotchCentre, NotchMode, SweepPoint, VehicleSource,
    DEFAULT_CRITERIA, DEFAULT_LOOP, MAX_BATCH, MAX_SAMPLES,
};
use flexlv_core::notch::{default_band, NotchCascadeConfig};
use flexlv_core::pitch::{
    Actuator, ActuatorDynamics, Biquad, Controller, FlightCondition, RigidPitch,
};
use flexlv_core::CoreError;
use numpy::{
    Complex64, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, ToPyArray,
};
use pyo3::prelude::*;

use super::fields::py_getters;
use super::na_matrix;
use crate::{CoreErrorPy, PyCoreResult};

/// The structural filters of one channel (docs/theory.md Eq. 6.26): a roll-off (`rolloff_hz`
/// None: none), fixed notches `[(f0, bandwidth), ...]` in Hz, then — if `notch` — the loop's
/// notch (the configuration's `notch`). Their ranges are checked by the `LoopConfig` they go to.
#[pyclass(name = "ChannelChain", module = "flexlv._core", frozen, get_all)]
#[derive(Clone)]
pub struct PyChannelChain {
    rolloff_hz: Option<f64>,
    rolloff_damping: f64,
    notches: Vec<(f64, f64)>,
    notch: bool,
}

#[pymethods]
impl PyChannelChain {
    #[new]
    #[pyo3(signature = (*, rolloff_hz = None, rolloff_damping = DEFAULT_LOOP.rolloff_damping,
        notches = Vec::new(), notch = true))]
    fn new(
        rolloff_hz: Option<f64>,
        rolloff_damping: f64,
        notches: Vec<(f64, f64)>,
        notch: bool,
    ) -> PyCoreResult<Self> {
        flexlv_core::closed_loop::check_rolloff_damping(rolloff_damping)?;
        ChannelChain::new(None, &notches, notch)?;
        Ok(Self {
            rolloff_hz,
            rolloff_damping,
            notches,
            notch,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "ChannelChain(rolloff_hz={:?}, notches={:?}, notch={})",
            self.rolloff_hz, self.notches, self.notch
        )
    }
}

impl PyChannelChain {
    fn core(&self, fs: f64) -> Result<ChannelChain, CoreError> {
        let rolloff = match self.rolloff_hz {
            None => None,
            Some(fc) => Some(Biquad::lowpass(fc, self.rolloff_damping, fs)?),
        };
        ChannelChain::new(rolloff, &self.notches, self.notch)
    }
}

/// The loop configuration in SI units (see `flexlv.PitchLoop`). Built and validated once.
#[pyclass(name = "LoopConfig", module = "flexlv._core", frozen)]
#[derive(Clone)]
pub struct PyLoopConfig {
    #[pyo3(get)]
    fs: f64,
    #[pyo3(get)]
    a: Vec<f64>,
    #[pyo3(get)]
    b: Vec<f64>,
    #[pyo3(get)]
    tau: Option<f64>,
    #[pyo3(get)]
    actuator_frequency: Option<f64>,
    #[pyo3(get)]
    actuator_damping: Option<f64>,
    #[pyo3(get)]
    rate_limit: f64,
    #[pyo3(get)]
    deflection_limit: f64,
    #[pyo3(get)]
    kp: f64,
    #[pyo3(get)]
    kd: f64,
    #[pyo3(get)]
    ki: f64,
    #[pyo3(get)]
    force_per_rad: f64,
    #[pyo3(get)]
    rolloff_hz: Option<f64>,
    #[pyo3(get)]
    rolloff_damping: f64,
    #[pyo3(get)]
    delay_samples: usize,
    #[pyo3(get)]
    divergence_bound: f64,
    #[pyo3(get)]
    rate_substeps: usize,
    #[pyo3(get)]
    notch: Option<String>,
    #[pyo3(get)]
    notch_f0: Option<f64>,
    #[pyo3(get)]
    notch_bandwidth: f64,
    #[pyo3(get)]
    forgetting: f64,
    #[pyo3(get)]
    f_min: Option<f64>,
    #[pyo3(get)]
    f_max: Option<f64>,
    #[pyo3(get)]
    estimator_highpass_hz: Option<f64>,
    #[pyo3(get)]
    observer_hz: f64,
    #[pyo3(get)]
    hold_level: f64,
    #[pyo3(get)]
    notch_sections: Option<Vec<f64>>,
    #[pyo3(get)]
    min_separation: Option<f64>,
    #[pyo3(get)]
    attitude_chain: Option<PyChannelChain>,
    #[pyo3(get)]
    rate_chain: Option<PyChannelChain>,
    core: LoopConfig,
}

impl PyLoopConfig {
    /// The flat settings this configuration was built from (its notch apart).
    pub(crate) fn settings(&self) -> flexlv_core::closed_loop::LoopSettings {
        flexlv_core::closed_loop::LoopSettings {
            fs: self.fs,
            a: self.core.rigid.a,
            b: self.core.rigid.b,
            actuator: self.core.actuator.dynamics,
            rate_limit: self.rate_limit,
            deflection_limit: self.deflection_limit,
            kp: self.kp,
            kd: self.kd,
            ki: self.ki,
            force_per_rad: self.force_per_rad,
            rolloff_hz: self.rolloff_hz,
            rolloff_damping: self.rolloff_damping,
            delay_samples: self.delay_samples,
            divergence_bound: self.divergence_bound,
            rate_substeps: self.rate_substeps,
            notch_bandwidth: self.notch_bandwidth,
            forgetting: self.forgetting,
            estimator_highpass_hz: self.estimator_highpass_hz,
            observer_hz: self.observer_hz,
            hold_level: self.hold_level,
        }
    }
}

#[pymethods]
impl PyLoopConfig {
    #[new]
    #[pyo3(signature = (*, fs, a, b, tau, rate_limit, deflection_limit, kp, kd, ki, force_per_rad,
        rolloff_hz, actuator_frequency = None, actuator_damping = None, rolloff_damping = DEFAULT_LOOP.rolloff_damping,
        delay_samples = DEFAULT_LOOP.delay_samples,
        divergence_bound = DEFAULT_LOOP.divergence_bound,
        rate_substeps = DEFAULT_LOOP.rate_substeps, notch = None, notch_f0 = None,
        notch_bandwidth = DEFAULT_LOOP.notch_bandwidth, forgetting = DEFAULT_LOOP.forgetting,
        f_min = None, f_max = None,
        estimator_highpass_hz = Some(DEFAULT_LOOP.estimator_highpass_hz),
        observer_hz = DEFAULT_LOOP.observer_hz, hold_level = DEFAULT_LOOP.hold_level,
        notch_sections = None, min_separation = None, attitude_chain = None, rate_chain = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        fs: f64,
        a: Vec<f64>,
        b: Vec<f64>,
        tau: Option<f64>,
        rate_limit: f64,
        deflection_limit: f64,
        kp: f64,
        kd: f64,
        ki: f64,
        force_per_rad: f64,
        rolloff_hz: Option<f64>,
        actuator_frequency: Option<f64>,
        actuator_damping: Option<f64>,
        rolloff_damping: f64,
        delay_samples: usize,
        divergence_bound: f64,
        rate_substeps: usize,
        notch: Option<String>,
        notch_f0: Option<f64>,
        notch_bandwidth: f64,
        forgetting: f64,
        f_min: Option<f64>,
        f_max: Option<f64>,
        estimator_highpass_hz: Option<f64>,
        observer_hz: f64,
        hold_level: f64,
        notch_sections: Option<Vec<f64>>,
        min_separation: Option<f64>,
        attitude_chain: Option<PyRef<'_, PyChannelChain>>,
        rate_chain: Option<PyRef<'_, PyChannelChain>>,
    ) -> PyResult<Self> {
        let attitude_chain = attitude_chain.map(|c| c.clone());
        let rate_chain = rate_chain.map(|c| c.clone());
        let e = |err: CoreError| -> PyErr { CoreErrorPy(err).into() };
        if a.len() != 6 || b.len() != 2 {
            return Err(e(CoreError::InvalidInput {
                name: "rigid coefficients",
                reason: "a needs 6 values (a1..a6) and b 2 (b1, b2)",
            }));
        }
        let rigid =
            RigidPitch::new([a[0], a[1], a[2], a[3], a[4], a[5]], [b[0], b[1]]).map_err(e)?;
        let dynamics =
            match (tau, actuator_frequency, actuator_damping) {
                (Some(tau), None, None) => ActuatorDynamics::FirstOrder { tau },
                (None, Some(frequency_hz), Some(damping)) => ActuatorDynamics::SecondOrder {
                    frequency_hz,
                    damping,
                },
                _ => return Err(pyo3::exceptions::PyTypeError::new_err(
                    "the actuator is first order (tau) or second order (actuator_frequency and \
                     actuator_damping), not both",
                )),
            };
        let actuator =
            Actuator::with_dynamics(dynamics, rate_limit, deflection_limit).map_err(e)?;
        let controller = Controller::new(kp, kd, ki).map_err(e)?;
        flexlv_core::closed_loop::check_rolloff_damping(rolloff_damping).map_err(e)?;
        let rolloff = match rolloff_hz {
            None => None,
            Some(fc) => Some(Biquad::lowpass(fc, rolloff_damping, fs).map_err(e)?),
        };
        let notch_mode = match (notch.as_deref(), &notch_sections) {
            (None, None) => NotchMode::Off,
            (None, Some(_)) | (Some("fixed"), Some(_)) => {
                return Err(pyo3::exceptions::PyValueError::new_err(
                    "notch_sections (the adaptive cascade's initial centres) need notch = 'adaptive'",
                ))
            }
            (Some("adaptive"), Some(f0s)) => {
                if notch_f0.is_some() {
                    return Err(pyo3::exceptions::PyValueError::new_err(
                        "give the adaptive cascade's centres as notch_sections or one centre as \
                         notch_f0, not both",
                    ));
                }
                if f0s.is_empty() || f0s.len() > flexlv_core::closed_loop::MAX_ADAPTIVE_SECTIONS {
                    return Err(e(CoreError::InvalidParameter {
                        name: "notch_sections",
                        allowed: "1 to 4 initial centres (Hz) of the adaptive cascade",
                        value: f0s.len() as f64,
                    }));
                }
                // every section with the loop's settings; the band (given, or the cascade's
                // default, Eq. 6.4.7) shared
                let (lo, hi) = default_band(fs, f0s);
                let mut sections = Vec::with_capacity(f0s.len());
                for &f0 in f0s {
                    let base = AdaptiveNotchConfig::new(fs, f0, notch_bandwidth);
                    sections.push(AdaptiveNotchConfig {
                        forgetting,
                        f_min: f_min.unwrap_or(lo),
                        f_max: f_max.unwrap_or(hi),
                        hold_level,
                        ..base
                    });
                }
                let sep = min_separation.unwrap_or(notch_bandwidth);
                NotchMode::Cascade(NotchCascadeConfig::from_sections(&sections, sep).map_err(e)?)
            }
            (Some(kind), None) => {
                let f0 = notch_f0.ok_or_else(|| {
                    pyo3::exceptions::PyValueError::new_err(format!(
                        "notch = {kind:?} needs notch_f0 (Hz, 0 < notch_f0 < fs/2)"
                    ))
                })?;
                match kind {
                    "fixed" => NotchMode::Fixed {
                        f0,
                        bandwidth: notch_bandwidth,
                    },
                    "adaptive" => {
                        let base = AdaptiveNotchConfig::new(fs, f0, notch_bandwidth);
                        NotchMode::Adaptive(AdaptiveNotchConfig {
                            forgetting,
                            f_min: f_min.unwrap_or(base.f_min),
                            f_max: f_max.unwrap_or(base.f_max),
                            hold_level,
                            ..base
                        })
                    }
                    other => {
                        return Err(pyo3::exceptions::PyValueError::new_err(format!(
                            "notch = {other:?} is out of range; allowed: 'adaptive', 'fixed' or None"
                        )))
                    }
                }
            }
            (Some(other), Some(_)) => {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "notch = {other:?} is out of range; allowed: 'adaptive', 'fixed' or None"
                )))
            }
        };
        let channels =
            match (&attitude_chain, &rate_chain) {
                (None, None) => None,
                (Some(a), Some(r)) => {
                    if rolloff_hz.is_some() {
                        return Err(pyo3::exceptions::PyValueError::new_err(
                        "with attitude_chain and rate_chain the roll-off belongs to each chain \
                         (rolloff_hz must be None)",
                    ));
                    }
                    Some([a.core(fs).map_err(e)?, r.core(fs).map_err(e)?])
                }
                _ => return Err(pyo3::exceptions::PyTypeError::new_err(
                    "attitude_chain and rate_chain go together (a ChannelChain each), or neither",
                )),
            };
        let estimator_prefilter = match estimator_highpass_hz {
            None => None,
            Some(fc) => Some(Biquad::highpass(fc, std::f64::consts::FRAC_1_SQRT_2, fs).map_err(e)?),
        };
        let core = LoopConfig {
            fs,
            rigid,
            actuator,
            controller,
            force_per_rad,
            rolloff,
            notch: notch_mode,
            estimator_prefilter,
            channels,
            observer_hz,
            delay_samples,
            divergence_bound,
            rate_substeps,
        };
        core.validate().map_err(e)?;
        Ok(Self {
            fs,
            a,
            b,
            tau,
            actuator_frequency,
            actuator_damping,
            rate_limit,
            deflection_limit,
            kp,
            kd,
            ki,
            force_per_rad,
            rolloff_hz,
            rolloff_damping,
            delay_samples,
            divergence_bound,
            rate_substeps,
            notch,
            notch_f0,
            notch_bandwidth,
            forgetting,
            f_min,
            f_max,
            estimator_highpass_hz,
            observer_hz,
            hold_level,
            notch_sections,
            min_separation,
            attitude_chain,
            rate_chain,
            core,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "LoopConfig(fs={}, kp={}, kd={}, ki={}, actuator={:?}, notch={:?})",
            self.fs, self.kp, self.kd, self.ki, self.core.actuator.dynamics, self.notch
        )
    }
}

/// The loop's defaults and bounds (one source: `flexlv_core::closed_loop::DEFAULT_LOOP`).
#[pyclass(name = "LoopDefaults", module = "flexlv._core", frozen, get_all)]
pub struct PyLoopDefaults {
    fs: f64,
    bandwidth: f64,
    bandwidth_damping: f64,
    ki: f64,
    tau: f64,
    actuator_damping: f64,
    rate_limit: f64,
    deflection_limit: f64,
    rolloff_hz: f64,
    rolloff_damping: f64,
    delay_samples: usize,
    notch_bandwidth: f64,
    forgetting: f64,
    notch_start_factor: f64,
    estimator_highpass_hz: f64,
    estimator_band_low: f64,
    estimator_band_high: f64,
    observer_hz: f64,
    hold_level: f64,
    force_per_rad: f64,
    damping: f64,
    divergence_bound: f64,
    rate_substeps: usize,
    n_modes: usize,
    reference: f64,
    t_end: f64,
    max_samples: usize,
    max_batch: usize,
}

/// The loop's defaults.
#[pyfunction]
fn loop_defaults() -> PyLoopDefaults {
    let d = DEFAULT_LOOP;
    PyLoopDefaults {
        fs: d.fs,
        bandwidth: d.bandwidth,
        bandwidth_damping: d.bandwidth_damping,
        ki: d.ki,
        tau: d.tau,
        actuator_damping: d.actuator_damping,
        rate_limit: d.rate_limit,
        deflection_limit: d.deflection_limit,
        rolloff_hz: d.rolloff_hz,
        rolloff_damping: d.rolloff_damping,
        delay_samples: d.delay_samples,
        notch_bandwidth: d.notch_bandwidth,
        forgetting: d.forgetting,
        notch_start_factor: d.notch_start_factor,
        estimator_highpass_hz: d.estimator_highpass_hz,
        estimator_band_low: d.estimator_band_low,
        estimator_band_high: d.estimator_band_high,
        observer_hz: d.observer_hz,
        hold_level: d.hold_level,
        force_per_rad: d.force_per_rad,
        damping: d.damping,
        divergence_bound: d.divergence_bound,
        rate_substeps: d.rate_substeps,
        n_modes: d.n_modes,
        reference: d.reference,
        t_end: d.t_end,
        max_samples: MAX_SAMPLES,
        max_batch: MAX_BATCH,
    }
}

/// The defaults that follow the vehicle (one source: `flexlv_core::closed_loop::vehicle_defaults`).
#[pyclass(name = "VehicleLoopDefaults", module = "flexlv._core", frozen, get_all)]
pub struct PyVehicleLoopDefaults {
    fs: f64,
    bandwidth: f64,
    rolloff_hz: f64,
    notch_bandwidth: f64,
    estimator_band_low: f64,
    estimator_band_high: f64,
    estimator_highpass_hz: f64,
}

/// The loop's defaults for a vehicle whose first bending frequency at zero thrust is
/// `first_mode_hz` [Hz].
#[pyfunction]
fn loop_vehicle_defaults(first_mode_hz: f64) -> PyCoreResult<PyVehicleLoopDefaults> {
    let v = vehicle_defaults(first_mode_hz)?;
    Ok(PyVehicleLoopDefaults {
        fs: v.fs,
        bandwidth: v.bandwidth,
        rolloff_hz: v.rolloff_hz,
        notch_bandwidth: v.notch_bandwidth,
        estimator_band_low: v.estimator_band_low,
        estimator_band_high: v.estimator_band_high,
        estimator_highpass_hz: v.estimator_highpass_hz,
    })
}

/// The default forgetting factor of the adaptive notch for an estimator band from
/// `band_low_hz` at the control rate `fs_hz` (Eq. 6.25).
#[pyfunction]
fn loop_default_forgetting(band_low_hz: f64, fs_hz: f64) -> f64 {
    default_forgetting(band_low_hz, fs_hz)
}

/// The criteria margins are judged by (defaults: `DEFAULT_CRITERIA` of the core).
#[pyclass(name = "MarginCriteria", module = "flexlv._core", frozen, get_all)]
#[derive(Clone)]
pub struct PyMarginCriteria {
    rigid_gain_db: f64,
    rigid_phase_deg: f64,
    bending_gain_db: f64,
    bending_phase_deg: f64,
    rigid_band_fraction: f64,
}

impl PyMarginCriteria {
    pub(crate) fn core(&self) -> MarginCriteria {
        MarginCriteria {
            rigid_gain_db: self.rigid_gain_db,
            rigid_phase_deg: self.rigid_phase_deg,
            bending_gain_db: self.bending_gain_db,
            bending_phase_deg: self.bending_phase_deg,
            rigid_band_fraction: self.rigid_band_fraction,
        }
    }
}

#[pymethods]
impl PyMarginCriteria {
    #[new]
    #[pyo3(signature = (*, rigid_gain_db = DEFAULT_CRITERIA.rigid_gain_db,
        rigid_phase_deg = DEFAULT_CRITERIA.rigid_phase_deg,
        bending_gain_db = DEFAULT_CRITERIA.bending_gain_db,
        bending_phase_deg = DEFAULT_CRITERIA.bending_phase_deg,
        rigid_band_fraction = DEFAULT_CRITERIA.rigid_band_fraction))]
    fn new(
        rigid_gain_db: f64,
        rigid_phase_deg: f64,
        bending_gain_db: f64,
        bending_phase_deg: f64,
        rigid_band_fraction: f64,
    ) -> PyCoreResult<Self> {
        let c = Self {
            rigid_gain_db,
            rigid_phase_deg,
            bending_gain_db,
            bending_phase_deg,
            rigid_band_fraction,
        };
        c.core().validate()?;
        Ok(c)
    }

    fn __repr__(&self) -> String {
        format!(
            "MarginCriteria(rigid_gain_db={}, rigid_phase_deg={}, bending_gain_db={}, \
             bending_phase_deg={}, rigid_band_fraction={})",
            self.rigid_gain_db,
            self.rigid_phase_deg,
            self.bending_gain_db,
            self.bending_phase_deg,
            self.rigid_band_fraction
        )
    }
}

type ElasticArgs<'py> = (
    PyReadonlyArray2<'py, f64>,
    PyReadonlyArray2<'py, f64>,
    PyReadonlyArray1<'py, f64>,
    PyReadonlyArray1<'py, f64>,
    PyReadonlyArray1<'py, f64>,
);

fn elastic_from(args: &ElasticArgs<'_>) -> PyResult<ElasticModel> {
    let (k, c, b, s, d) = args;
    let n = b.as_array().len();
    let (k, c) = (k.as_array(), c.as_array());
    if k.shape() != [n, n] || c.shape() != [n, n] {
        return Err(CoreErrorPy(CoreError::InvalidInput {
            name: "stiffness/damping",
            reason: "K and C must be n x n with n = len(b)",
        })
        .into());
    }
    Ok(ElasticModel::new(
        n,
        k.iter().copied().collect(),
        c.iter().copied().collect(),
        b.as_array().to_vec(),
        s.as_array().to_vec(),
        d.as_array().to_vec(),
    )
    .map_err(CoreErrorPy)?)
}

/// A continuous single-input airframe (`flexlv_core::closed_loop::Airframe`): `ẋ = A x + B δ`
/// from the effector angle δ [rad], the blended sensed attitude and rate as rows over the state,
/// the monitors (rigid attitude, bending slope and deflection at the attitude sensor) and the
/// structural modes `(frequency Hz, damping ratio)` the margins assess.
#[pyclass(name = "Airframe", module = "flexlv._core", frozen)]
#[derive(Clone)]
pub struct PyAirframe {
    pub(crate) core: Airframe,
}

py_getters! {
    PyAirframe as "Airframe" (self, py) {
        n_states: usize = self.core.dim();
        a: Bound<'py, PyArray2<f64>> = na_matrix(py, &self.core.a);
        b: Bound<'py, PyArray1<f64>> = self.core.b.to_pyarray(py);
        c_attitude: Bound<'py, PyArray1<f64>> = self.core.c_attitude.to_pyarray(py);
        c_rate: Bound<'py, PyArray1<f64>> = self.core.c_rate.to_pyarray(py);
        c_theta: Bound<'py, PyArray1<f64>> = self.core.c_theta.to_pyarray(py);
        c_slope: Bound<'py, PyArray1<f64>> = self.core.c_slope.to_pyarray(py);
        c_deflection: Bound<'py, PyArray1<f64>> = self.core.c_deflection.to_pyarray(py);
        /// `(frequency Hz, damping ratio)` of every structural mode
        modes: PyCoreResult<Vec<(f64, f64)>> = Ok(self.core.modes()?);
        /// `"rigid_elastic"` (the paper's layout `[θ, q, x3, η…, η̇…]`) or `"general"`
        layout: &'static str = match self.core.layout {
            Layout::RigidElastic { .. } => "rigid_elastic",
            Layout::General => "general",
        };
    }
    #[new]
    #[pyo3(signature = (a, b, c_attitude, c_rate, *, c_theta=None, c_slope=None,
        c_deflection=None, modes=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        a: PyReadonlyArray2<'_, f64>,
        b: Vec<f64>,
        c_attitude: Vec<f64>,
        c_rate: Vec<f64>,
        c_theta: Option<Vec<f64>>,
        c_slope: Option<Vec<f64>>,
        c_deflection: Option<Vec<f64>>,
        modes: Option<Vec<(f64, f64)>>,
    ) -> PyCoreResult<Self> {
        let a = a.as_array();
        let n = b.len();
        if a.shape() != [n, n] {
            return Err(CoreError::InvalidInput {
                name: "a",
                reason: "the airframe's A must be n x n with n = len(b)",
            }
            .into());
        }
        let av: Vec<f64> = a.iter().copied().collect();
        Ok(Self {
            core: Airframe::new(
                n,
                &av,
                b,
                c_attitude,
                c_rate,
                c_theta.unwrap_or_default(),
                c_slope.unwrap_or_default(),
                c_deflection.unwrap_or_default(),
                modes.unwrap_or_default(),
            )?,
        })
    }

    /// The paper's airframe: rigid pitch of Eq. 18 (`a`, `b`) and, if given, the elastic model
    /// driven by the tail force `force_per_rad·δ`, sensed at the IMU.
    #[staticmethod]
    #[pyo3(signature = (a, b, force_per_rad, elastic=None))]
    fn paper(
        a: [f64; 6],
        b: [f64; 2],
        force_per_rad: f64,
        elastic: Option<ElasticArgs<'_>>,
    ) -> PyResult<Self> {
        let rigid = RigidPitch::new(a, b).map_err(CoreErrorPy)?;
        let el = elastic.as_ref().map(elastic_from).transpose()?;
        Ok(Self {
            core: Airframe::paper(&rigid, force_per_rad, el.as_ref()).map_err(CoreErrorPy)?,
        })
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Airframe({} states, {} modes, layout={})",
            self.core.dim(),
            self.core.modes().map_or(0, |m| m.len()),
            self.layout(py)
        )
    }
}

/// One simulated run: one entry per control sample, every value finite (a diverged run stops at
/// its last sample inside the bound). `notch_frequency` and `residual` are NaN where the loop has
/// no notch / no estimator.
#[pyclass(name = "LoopRun", module = "flexlv._core", frozen, get_all)]
pub struct PyLoopRun {
    time: Py<PyArray1<f64>>,
    delta: Py<PyArray1<f64>>,
    delta_cmd: Py<PyArray1<f64>>,
    theta: Py<PyArray1<f64>>,
    theta_b: Py<PyArray1<f64>>,
    theta_t: Py<PyArray1<f64>>,
    rate_t: Py<PyArray1<f64>>,
    deflection: Py<PyArray1<f64>>,
    notch_frequency: Py<PyArray1<f64>>,
    /// the centre of every notch section [Hz], one row per sample (0 columns without notch)
    notch_frequencies: Py<PyArray2<f64>>,
    residual: Py<PyArray1<f64>>,
    diverged_at: Option<f64>,
}

/// The number of control samples of a run of `t_end` s (validated against `MAX_SAMPLES`).
#[pyfunction]
fn loop_sample_count(t_end: f64, fs: f64) -> PyCoreResult<usize> {
    Ok(sample_count(t_end, fs)?)
}

/// Simulate the loop.
#[pyfunction]
#[pyo3(signature = (config, airframe, t_end, reference=None, initial=None))]
fn loop_simulate<'py>(
    py: Python<'py>,
    config: &PyLoopConfig,
    airframe: &PyAirframe,
    t_end: f64,
    reference: Option<PyReadonlyArray1<'py, f64>>,
    initial: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<PyLoopRun> {
    let cfg = config.core;
    let reference: Vec<f64> = reference.map(|r| r.as_array().to_vec()).unwrap_or_default();
    let init: Option<Vec<f64>> = initial.map(|x| x.as_array().to_vec());
    let af = &airframe.core;
    let resp = super::interruptible_all(py, |cancel| {
        simulate_until(cfg, af, t_end, &reference, init.as_deref(), cancel)
    })?;
    let arr = |v: Vec<f64>| PyArray1::from_vec(py, v).unbind();
    let n = resp.time.len();
    Ok(PyLoopRun {
        time: arr(resp.time),
        delta: arr(resp.delta),
        delta_cmd: arr(resp.delta_cmd),
        theta: arr(resp.theta),
        theta_b: arr(resp.theta_b),
        theta_t: arr(resp.theta_t),
        rate_t: arr(resp.rate_t),
        deflection: arr(resp.deflection),
        notch_frequency: arr(resp.notch_frequency),
        notch_frequencies: numpy::ndarray::Array2::from_shape_vec(
            (n, resp.sections),
            resp.notch_frequencies,
        )
        .map_err(|_| {
            pyo3::exceptions::PyRuntimeError::new_err("notch_frequencies: inconsistent length")
        })?
        .to_pyarray(py)
        .unbind(),
        residual: arr(resp.residual),
        diverged_at: resp.diverged_at,
    })
}

/// Closed-loop eigen-analysis of one configuration.
#[pyclass(name = "LoopEigen", module = "flexlv._core", frozen, get_all)]
pub struct PyLoopEigen {
    /// discrete eigenvalues z
    z: Py<PyArray1<Complex64>>,
    /// growth rates fs·ln|z| [1/s]
    growth: Py<PyArray1<f64>>,
    /// frequencies fs·|arg z|/(2π) [Hz]
    frequency: Py<PyArray1<f64>>,
    /// the closed-loop matrix
    matrix: Py<PyArray2<f64>>,
}

#[pyfunction]
#[pyo3(signature = (config, airframe, notch_frequency=None))]
fn loop_analyse<'py>(
    py: Python<'py>,
    config: &PyLoopConfig,
    airframe: &PyAirframe,
    notch_frequency: Option<f64>,
) -> PyResult<PyLoopEigen> {
    let cfg = config.core;
    let af = &airframe.core;
    let la = py
        .detach(|| analyse(&cfg, af, notch_frequency))
        .map_err(CoreErrorPy)?;
    let z: Vec<Complex64> = la.z.iter().map(|(r, i)| Complex64::new(*r, *i)).collect();
    let m: Bound<'py, PyArray2<f64>> =
        PyArray1::from_vec(py, la.matrix).reshape([la.dim, la.dim])?;
    Ok(PyLoopEigen {
        z: PyArray1::from_vec(py, z).unbind(),
        growth: PyArray1::from_vec(py, la.growth).unbind(),
        frequency: PyArray1::from_vec(py, la.frequency).unbind(),
        matrix: m.unbind(),
    })
}

/// The discrete open loop broken at the actuator command: `ξ⁺ = Aξ + Bu, y = Cξ + Du`;
/// negative unit feedback `u = −y` closes the loop of the simulation.
#[pyclass(name = "OpenLoop", module = "flexlv._core", frozen, get_all)]
pub struct PyOpenLoop {
    a: Py<PyArray2<f64>>,
    b: Py<PyArray2<f64>>,
    c: Py<PyArray2<f64>>,
    d: Py<PyArray2<f64>>,
    dt: f64,
    plant_states: usize,
}

#[pyfunction]
#[pyo3(signature = (config, airframe, notch_frequency=None))]
fn loop_open_loop<'py>(
    py: Python<'py>,
    config: &PyLoopConfig,
    airframe: &PyAirframe,
    notch_frequency: Option<f64>,
) -> PyResult<PyOpenLoop> {
    let ol = open_loop(&config.core, &airframe.core, notch_frequency).map_err(CoreErrorPy)?;
    let n = ol.dim;
    let a: Bound<'py, PyArray2<f64>> = PyArray1::from_vec(py, ol.a).reshape([n, n])?;
    let b: Bound<'py, PyArray2<f64>> = PyArray1::from_vec(py, ol.b).reshape([n, 1])?;
    let c: Bound<'py, PyArray2<f64>> = PyArray1::from_vec(py, ol.c).reshape([1, n])?;
    let d: Bound<'py, PyArray2<f64>> = PyArray1::from_vec(py, vec![ol.d]).reshape([1, 1])?;
    Ok(PyOpenLoop {
        a: a.unbind(),
        b: b.unbind(),
        c: c.unbind(),
        d: d.unbind(),
        dt: ol.dt,
        plant_states: ol.plant_states,
    })
}

/// The open-loop frequency response at `frequencies` [Hz].
#[pyfunction]
#[pyo3(signature = (config, airframe, notch_frequency, frequencies))]
fn loop_frequency_response<'py>(
    py: Python<'py>,
    config: &PyLoopConfig,
    airframe: &PyAirframe,
    notch_frequency: Option<f64>,
    frequencies: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
    let f = frequencies.as_array().to_vec();
    let cfg = config.core;
    let af = &airframe.core;
    let l = py
        .detach(|| frequency_response(&cfg, af, notch_frequency, &f))
        .map_err(CoreErrorPy)?;
    let v: Vec<Complex64> = l.iter().map(|c| Complex64::new(c.re, c.im)).collect();
    Ok(v.to_pyarray(py))
}

/// Margins at many P0 values: per-P0 arrays (length m) and per-mode arrays (m × n_modes).
#[pyclass(name = "MarginTable", module = "flexlv._core", frozen, get_all)]
pub struct PyMarginTable {
    stable: Py<PyArray1<bool>>,
    spectral_radius: Py<PyArray1<f64>>,
    gain_margin_db: Py<PyArray1<f64>>,
    gain_margin_hz: Py<PyArray1<f64>>,
    lower_gain_margin_db: Py<PyArray1<f64>>,
    lower_gain_margin_hz: Py<PyArray1<f64>>,
    phase_margin_deg: Py<PyArray1<f64>>,
    crossover_hz: Py<PyArray1<f64>>,
    delay_margin_s: Py<PyArray1<f64>>,
    rigid_band_hz: Py<PyArray1<f64>>,
    rigid_meets_criteria: Py<PyArray1<bool>>,
    mode_frequency_hz: Py<PyArray2<f64>>,
    mode_alias_hz: Py<PyArray2<f64>>,
    peak_frequency_hz: Py<PyArray2<f64>>,
    peak_gain_db: Py<PyArray2<f64>>,
    peak_phase_deg: Py<PyArray2<f64>>,
    mode_gain_margin_db: Py<PyArray2<f64>>,
    mode_phase_margin_deg: Py<PyArray2<f64>>,
    phase_stabilised: Py<PyArray2<bool>>,
    mode_margin: Py<PyArray2<f64>>,
    mode_meets_criterion: Py<PyArray2<bool>>,
}

/// Margins at many operating points (one airframe and notch centre each).
#[pyfunction]
#[pyo3(signature = (config, airframes, notch_frequency, criteria))]
fn loop_margins(
    py: Python<'_>,
    config: &PyLoopConfig,
    airframes: Vec<PyRef<'_, PyAirframe>>,
    notch_frequency: Vec<Option<f64>>,
    criteria: &PyMarginCriteria,
) -> PyResult<PyMarginTable> {
    let afs: Vec<Airframe> = airframes.iter().map(|a| a.core.clone()).collect();
    let cfg = config.core;
    let crit = criteria.core();
    let res = super::interruptible_all(py, |cancel| {
        margins_batch_until(&cfg, &afs, &notch_frequency, &crit, cancel)
    })?;
    margin_table(py, &res)
}

fn centre(notch_frequency: Option<f64>, dominant: bool) -> NotchCentre {
    match (notch_frequency, dominant) {
        (Some(f), _) => NotchCentre::At(f),
        (None, true) => NotchCentre::Dominant,
        (None, false) => NotchCentre::Off,
    }
}

fn sweep_result(
    py: Python<'_>,
    pts: Vec<SweepPoint>,
) -> PyResult<(PyMarginTable, Py<PyArray1<f64>>)> {
    let nf: Vec<f64> = pts
        .iter()
        .map(|p| p.notch_frequency.unwrap_or(f64::NAN))
        .collect();
    let res: Vec<_> = pts.into_iter().map(|p| p.margins).collect();
    Ok((margin_table(py, &res)?, PyArray1::from_vec(py, nf).unbind()))
}

/// Margins along a thrust sweep of a vehicle in one call: the elastic models (`ritz` with the
/// modal `damping`, stations `x_imu`, `x_force` in m) built in the core at every thrust `p0s`
/// [N], the paper's airframe around each, the notch at `notch_frequency` [Hz] or, with
/// `dominant`, at the dominant bending frequency (`min_frequency` [Hz] separates the rigid from
/// the bending eigenvalues). Returns the table and the notch centre per thrust (NaN: none).
#[pyfunction]
#[pyo3(signature = (config, ritz, damping, x_imu, x_force, p0s, notch_frequency, dominant,
    min_frequency, criteria))]
#[allow(clippy::too_many_arguments)]
fn loop_margins_sweep(
    py: Python<'_>,
    config: &PyLoopConfig,
    ritz: &super::structure::PyRitzModel,
    damping: Vec<f64>,
    x_imu: f64,
    x_force: f64,
    p0s: Vec<f64>,
    notch_frequency: Option<f64>,
    dominant: bool,
    min_frequency: f64,
    criteria: &PyMarginCriteria,
) -> PyResult<(PyMarginTable, Py<PyArray1<f64>>)> {
    let (vehicle, model) = (&*ritz.vehicle, &ritz.inner);
    let source = VehicleSource {
        vehicle,
        ritz: model,
        zeta: &damping,
        x_imu,
        x_force,
    };
    let cfg = config.core;
    let crit = criteria.core();
    let nc = centre(notch_frequency, dominant);
    let pts = super::interruptible_all(py, |cancel| {
        margins_sweep_until(&cfg, &source, &p0s, nc, min_frequency, &crit, cancel)
    })?;
    sweep_result(py, pts)
}

/// [`loop_margins_sweep`] with one given elastic model per operating point (models from outside
/// the core, e.g. a user's finite-element data).
#[pyfunction]
#[pyo3(signature = (config, elastic, notch_frequency, dominant, min_frequency, criteria))]
fn loop_margins_given<'py>(
    py: Python<'py>,
    config: &PyLoopConfig,
    elastic: Vec<ElasticArgs<'py>>,
    notch_frequency: Option<f64>,
    dominant: bool,
    min_frequency: f64,
    criteria: &PyMarginCriteria,
) -> PyResult<(PyMarginTable, Py<PyArray1<f64>>)> {
    let els: Vec<ElasticModel> = elastic.iter().map(elastic_from).collect::<PyResult<_>>()?;
    let cfg = config.core;
    let crit = criteria.core();
    let nc = centre(notch_frequency, dominant);
    let pts = super::interruptible_all(py, |cancel| {
        margins_sweep_given_until(&cfg, &els, nc, min_frequency, &crit, cancel)
    })?;
    sweep_result(py, pts)
}

/// `(A, B, C, actuator states)` of a continuous plant as numpy arrays.
type StateSpaceArrays<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    usize,
);

/// The continuous plant of `config` around `airframe` (actuator in front, docs/theory.md
/// Eq. 6.20–6.21): `(A n×n, B n×1, C 2×n)` from the actuator command to the sensed attitude and
/// rate, and the number of actuator states at the start of the state.
#[pyfunction]
fn loop_continuous_plant<'py>(
    py: Python<'py>,
    config: &PyLoopConfig,
    airframe: &PyAirframe,
) -> PyResult<StateSpaceArrays<'py>> {
    let p = flexlv_core::closed_loop::plant::ContinuousPlant::new(
        &config.core.actuator,
        &airframe.core,
    )
    .map_err(CoreErrorPy)?;
    let n = p.dim();
    let mut c = p.c_theta.clone();
    c.extend_from_slice(&p.c_rate);
    Ok((
        na_matrix(py, &p.a),
        PyArray1::from_vec(py, p.b.clone()).reshape([n, 1])?,
        PyArray1::from_vec(py, c).reshape([2, n])?,
        p.actuator_states,
    ))
}

/// Where a default notch goes on `airframe` (Hz): the dominant bending frequency of the loop
/// without notch (`min_frequency` [Hz] separates the rigid from the bending eigenvalues), at
/// most 0.45·fs.
#[pyfunction]
fn loop_notch_target(
    py: Python<'_>,
    config: &PyLoopConfig,
    airframe: &PyAirframe,
    min_frequency: f64,
) -> PyCoreResult<f64> {
    let cfg = config.core;
    let af = &airframe.core;
    Ok(py.detach(|| notch_target(&cfg, af, min_frequency))?)
}

fn margin_table(
    py: Python<'_>,
    res: &[flexlv_core::closed_loop::LoopMargins],
) -> PyResult<PyMarginTable> {
    let nm = res.first().map_or(0, |r| r.modes.len());
    if res.iter().any(|r| r.modes.len() != nm) {
        return Err(CoreErrorPy(CoreError::InvalidInput {
            name: "airframe",
            reason: "every operating point of one call needs the same number of modes",
        })
        .into());
    }
    let m = res.len();
    let v1 = |f: &dyn Fn(&flexlv_core::closed_loop::LoopMargins) -> f64| {
        PyArray1::from_vec(py, res.iter().map(f).collect()).unbind()
    };
    let b1 = |f: &dyn Fn(&flexlv_core::closed_loop::LoopMargins) -> bool| {
        PyArray1::from_vec(py, res.iter().map(f).collect()).unbind()
    };
    let v2 =
        |f: &dyn Fn(&flexlv_core::closed_loop::ModeMargin) -> f64| -> PyResult<Py<PyArray2<f64>>> {
            let v: Vec<f64> = res.iter().flat_map(|r| r.modes.iter().map(f)).collect();
            let a: Bound<'_, PyArray2<f64>> = PyArray1::from_vec(py, v).reshape([m, nm])?;
            Ok(a.unbind())
        };
    let b2 = |f: &dyn Fn(&flexlv_core::closed_loop::ModeMargin) -> bool| -> PyResult<Py<PyArray2<bool>>> {
        let v: Vec<bool> = res.iter().flat_map(|r| r.modes.iter().map(f)).collect();
        let a: Bound<'_, PyArray2<bool>> = PyArray1::from_vec(py, v).reshape([m, nm])?;
        Ok(a.unbind())
    };
    Ok(PyMarginTable {
        stable: b1(&|r| r.stable),
        spectral_radius: v1(&|r| r.spectral_radius),
        gain_margin_db: v1(&|r| r.rigid.gain_margin_db),
        gain_margin_hz: v1(&|r| r.rigid.gain_margin_hz),
        lower_gain_margin_db: v1(&|r| r.rigid.lower_gain_margin_db),
        lower_gain_margin_hz: v1(&|r| r.rigid.lower_gain_margin_hz),
        phase_margin_deg: v1(&|r| r.rigid.phase_margin_deg),
        crossover_hz: v1(&|r| r.rigid.crossover_hz),
        delay_margin_s: v1(&|r| r.rigid.delay_margin_s),
        rigid_band_hz: v1(&|r| r.rigid.rigid_band_hz),
        rigid_meets_criteria: b1(&|r| r.rigid.rigid_meets_criteria),
        mode_frequency_hz: v2(&|x| x.frequency_hz)?,
        mode_alias_hz: v2(&|x| x.alias_hz)?,
        peak_frequency_hz: v2(&|x| x.peak_frequency_hz)?,
        peak_gain_db: v2(&|x| x.peak_gain_db)?,
        peak_phase_deg: v2(&|x| x.peak_phase_deg)?,
        mode_gain_margin_db: v2(&|x| x.gain_margin_db)?,
        mode_phase_margin_deg: v2(&|x| x.phase_margin_deg)?,
        phase_stabilised: b2(&|x| x.phase_stabilised)?,
        mode_margin: v2(&|x| x.margin)?,
        mode_meets_criterion: b2(&|x| x.meets_criterion)?,
    })
}

/// Eq. 18 coefficients `(a[6], b[2])` of a flight condition (every field required, SI units).
#[pyfunction]
#[pyo3(signature = (*, mass_per_length, length, speed, dynamic_pressure, reference_area,
    cn_alpha, cp_ahead_of_cg, pitch_damping, control_force_per_rad, control_arm))]
#[allow(clippy::too_many_arguments)]
fn rigid_from_flight(
    mass_per_length: f64,
    length: f64,
    speed: f64,
    dynamic_pressure: f64,
    reference_area: f64,
    cn_alpha: f64,
    cp_ahead_of_cg: f64,
    pitch_damping: f64,
    control_force_per_rad: f64,
    control_arm: f64,
) -> PyCoreResult<(Vec<f64>, Vec<f64>)> {
    let fc = FlightCondition {
        mass_per_length,
        length,
        speed,
        dynamic_pressure,
        reference_area,
        cn_alpha,
        cp_ahead_of_cg,
        pitch_damping,
        control_force_per_rad,
        control_arm,
    };
    let r = RigidPitch::from_flight(&fc)?;
    Ok((r.a.to_vec(), r.b.to_vec()))
}

/// The defaults of [`FlightCondition`] (the paper's vehicle near max-q).
#[pyfunction]
fn flight_condition_defaults() -> Vec<(&'static str, f64)> {
    let f = FlightCondition::default();
    vec![
        ("mass_per_length", f.mass_per_length),
        ("length", f.length),
        ("speed", f.speed),
        ("dynamic_pressure", f.dynamic_pressure),
        ("reference_area", f.reference_area),
        ("cn_alpha", f.cn_alpha),
        ("cp_ahead_of_cg", f.cp_ahead_of_cg),
        ("pitch_damping", f.pitch_damping),
        ("control_force_per_rad", f.control_force_per_rad),
        ("control_arm", f.control_arm),
    ]
}

/// PD gains `(kp, kd)` for the rigid closed-loop bandwidth ωn [rad/s] and damping ζ.
#[pyfunction]
fn pd_gains(
    a: [f64; 6],
    b: [f64; 2],
    bandwidth: f64,
    bandwidth_damping: f64,
) -> PyCoreResult<(f64, f64)> {
    let r = RigidPitch::new(a, b)?;
    let c = Controller::pd_for_bandwidth(&r, bandwidth, bandwidth_damping)?;
    Ok((c.kp, c.kd))
}

/// `(A 3×3, B 3)` of the Eq. 18 realisation, state [θ, q, x3].
#[pyfunction]
fn rigid_state_space(a: [f64; 6], b: [f64; 2]) -> PyCoreResult<(Vec<Vec<f64>>, Vec<f64>)> {
    let r = RigidPitch::new(a, b)?;
    let (am, bm) = r.state_space();
    Ok((am.iter().map(|row| row.to_vec()).collect(), bm.to_vec()))
}

/// `(b[3], a[3])` of the second-order low-pass roll-off filter (or the high-pass).
#[pyfunction]
#[pyo3(signature = (fc, zeta, fs, highpass=false))]
fn lowpass_coefficients(
    fc: f64,
    zeta: f64,
    fs: f64,
    highpass: bool,
) -> PyCoreResult<(Vec<f64>, Vec<f64>)> {
    let f = if highpass {
        Biquad::highpass(fc, zeta, fs)?
    } else {
        Biquad::lowpass(fc, zeta, fs)?
    };
    Ok((f.b.to_vec(), vec![1.0, f.a[0], f.a[1]]))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyLoopConfig>()?;
    m.add_class::<PyChannelChain>()?;
    m.add_class::<PyLoopDefaults>()?;
    m.add_class::<PyMarginCriteria>()?;
    m.add_class::<PyLoopRun>()?;
    m.add_class::<PyLoopEigen>()?;
    m.add_class::<PyOpenLoop>()?;
    m.add_class::<PyMarginTable>()?;
    m.add_class::<PyAirframe>()?;
    m.add_class::<PyVehicleLoopDefaults>()?;
    m.add_function(wrap_pyfunction!(loop_vehicle_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(loop_default_forgetting, m)?)?;
    m.add_function(wrap_pyfunction!(loop_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(loop_sample_count, m)?)?;
    m.add_function(wrap_pyfunction!(loop_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(loop_analyse, m)?)?;
    m.add_function(wrap_pyfunction!(loop_open_loop, m)?)?;
    m.add_function(wrap_pyfunction!(loop_frequency_response, m)?)?;
    m.add_function(wrap_pyfunction!(loop_margins, m)?)?;
    m.add_function(wrap_pyfunction!(loop_margins_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(loop_margins_given, m)?)?;
    m.add_function(wrap_pyfunction!(loop_notch_target, m)?)?;
    m.add_function(wrap_pyfunction!(loop_continuous_plant, m)?)?;
    m.add_function(wrap_pyfunction!(rigid_from_flight, m)?)?;
    m.add_function(wrap_pyfunction!(flight_condition_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(pd_gains, m)?)?;
    m.add_function(wrap_pyfunction!(rigid_state_space, m)?)?;
    m.add_function(wrap_pyfunction!(lowpass_coefficients, m)?)?;
    Ok(())
}
