//! Bindings of the flight plant (docs/theory.md §9): the parts' validation
//! (`check_engine`, `check_slosh`, `check_aero`, `check_sensor`: the ranges live
//! in the core), `flight_plant` returning `_core.FlightPlant` (A, B, C, D, named states and
//! outputs) and `nulling_weights`. Parts arrive as typed objects (any object with the fields).
use super::closed_loop::PyAirframe;
use super::fields::py_getters;
use super::na_matrix;
use super::structure::PyRitzModel;
use super::vehicle::PyVehicleStructure;
use flexlv_core::flight::defaults as core_defaults;
use flexlv_core::flight::{
    flight_plant as core_plant, loop_airframe, nulling_weights as core_nulling, rigid_pitch,
    Actuator, Aerodynamics, Control, Engine, FlightError, FlightPlant, FlightSetup, InputError,
    Sensor, SensorKind, SloshMode,
};
use flexlv_core::vehicle::Vehicle;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;

fn input_err(e: InputError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn flight_err(e: FlightError) -> PyErr {
    match e {
        FlightError::Input(e) => input_err(e),
        FlightError::Core(e) => crate::CoreErrorPy(e).into(),
    }
}

/// An engine as it arrives from Python (`flexlv.Engine`).
#[derive(FromPyObject)]
pub struct EngineArg {
    x_gimbal: f64,
    mass: f64,
    cg_offset: f64,
    inertia: f64,
}

/// The paper's transverse force (`flexlv.flight.TransverseForce`).
#[derive(FromPyObject)]
pub struct TransverseForceArg {
    x: f64,
    force_per_rad: f64,
}

/// A slosh mode (`flexlv.SloshMode`).
#[derive(FromPyObject)]
pub struct SloshArg {
    x_hinge: f64,
    mass: f64,
    length: f64,
    damping: f64,
}

/// Aerodynamics (`flexlv.Aerodynamics`).
#[derive(FromPyObject)]
pub struct AeroArg {
    dynamic_pressure: f64,
    speed: f64,
    reference_area: f64,
    cn_alpha: f64,
    x_cp: f64,
    axial_coefficient: f64,
}

/// A sensor (`flexlv.Sensor`).
#[derive(FromPyObject)]
pub struct SensorArg {
    kind: String,
    x: f64,
    weight: f64,
}

/// An actuator as `flexlv.flight.plant` hands it over: kind "ideal" | "first_order" | "second_order".
#[derive(FromPyObject)]
pub struct ActuatorArg {
    kind: String,
    tau: f64,
    omega: f64,
    zeta: f64,
}

fn engine(a: &EngineArg) -> PyResult<Engine> {
    Engine::new(a.x_gimbal, a.mass, a.cg_offset, a.inertia).map_err(input_err)
}

fn slosh(a: &SloshArg, index: Option<usize>) -> PyResult<SloshMode> {
    SloshMode::new(a.x_hinge, a.mass, a.length, a.damping, index).map_err(input_err)
}

fn aero(a: &AeroArg) -> PyResult<Aerodynamics> {
    Aerodynamics::new(
        a.dynamic_pressure,
        a.speed,
        a.reference_area,
        a.cn_alpha,
        a.x_cp,
        a.axial_coefficient,
    )
    .map_err(input_err)
}

fn sensor(a: &SensorArg, index: Option<usize>) -> PyResult<Sensor> {
    let kind = SensorKind::from_name(&a.kind).ok_or_else(|| {
        PyValueError::new_err(format!(
            "sensor kind = {:?} is not allowed; allowed: \"attitude\" or \"rate\"",
            a.kind
        ))
    })?;
    Sensor::new(kind, a.x, a.weight, index).map_err(input_err)
}

fn actuator(a: &ActuatorArg) -> PyResult<Actuator> {
    let act = match a.kind.as_str() {
        "ideal" => Actuator::Ideal,
        "first_order" => Actuator::FirstOrder { tau: a.tau },
        "second_order" => Actuator::SecondOrder {
            omega: a.omega,
            zeta: a.zeta,
        },
        k => {
            return Err(PyValueError::new_err(format!(
                "actuator kind = {k:?} is not allowed; allowed: \"ideal\", \"first_order\", \"second_order\""
            )))
        }
    };
    act.validate().map_err(input_err)?;
    Ok(act)
}

/// The `check_*` functions: each validates one part's fields (a ValueError names the field;
/// the ranges are the core's), by the conversion the plant uses.
macro_rules! part_checks {
    ($($(#[$doc:meta])* $name:ident($arg:ident: $ty:ty) => $convert:expr;)*) => {
        $(
            $(#[$doc])*
            #[pyfunction]
            fn $name($arg: $ty) -> PyResult<()> {
                $convert.map(|_| ())
            }
        )*
        fn register_checks(m: &Bound<'_, PyModule>) -> PyResult<()> {
            $(m.add_function(wrap_pyfunction!($name, m)?)?;)*
            Ok(())
        }
    };
}

part_checks! {
    /// Validates an engine's fields (raises ValueError naming the field).
    check_engine(engine_: EngineArg) => engine(&engine_);
    /// Validates a slosh mode's fields.
    check_slosh(slosh_: SloshArg) => slosh(&slosh_, None);
    /// Validates an aerodynamics' fields.
    check_aero(aero_: AeroArg) => aero(&aero_);
    /// Validates a sensor's fields.
    check_sensor(sensor_: SensorArg) => sensor(&sensor_, None);
}

/// The continuous flight plant (docs/theory.md Eq. 9.18–9.19).
#[pyclass(name = "FlightPlant", module = "flexlv._core", frozen)]
pub struct PyFlightPlant {
    inner: FlightPlant,
}

py_getters! {
    PyFlightPlant as "FlightPlant" (self, py) {
        /// A, n×n.
        a: Bound<'py, PyArray2<f64>> = na_matrix(py, &self.inner.a);
        /// B, n (one input).
        b: Bound<'py, PyArray1<f64>> = self.inner.b.clone().into_pyarray(py);
        /// C, one row per output.
        c: Bound<'py, PyArray2<f64>> = na_matrix(py, &self.inner.c);
        /// D, one per output.
        d: Bound<'py, PyArray1<f64>> = self.inner.d.clone().into_pyarray(py);
        /// State names.
        states: Vec<String> = self.inner.states.clone();
        /// Output names ("attitude", "rate").
        outputs: Vec<String> = self.inner.outputs.iter().map(|s| s.to_string()).collect();
        /// The input's name.
        input: &'static str = flexlv_core::flight::plant::INPUT_NAME;
        /// a = (T − D)/m, m/s².
        axial_acceleration: f64 = self.inner.axial_acceleration;
        /// m_v + Σ m_k, kg.
        total_mass: f64 = self.inner.total_mass;
        /// The structure's centre of mass, m from the nose.
        x_cg: f64 = self.inner.rigid.x_cg;
        /// The structure's pitch inertia about its centre of mass, kg m².
        inertia: f64 = self.inner.rigid.inertia;
        /// The structure's mass, kg.
        structure_mass: f64 = self.inner.rigid.mass;
        /// Number of actuator, elastic and slosh states / coordinates.
        counts: (usize, usize, usize) =
            (self.inner.n_actuator, self.inner.n_modes, self.inner.n_slosh);
    }
}

/// The parts converted and checked (the ranges are the core's).
struct Parts {
    control: Control,
    slosh: Vec<SloshMode>,
    aero: Option<Aerodynamics>,
    sensors: Vec<Sensor>,
}

fn parts(
    engine_: Option<EngineArg>,
    transverse_force: Option<TransverseForceArg>,
    slosh_: Vec<SloshArg>,
    aero_: Option<AeroArg>,
    sensors: Vec<SensorArg>,
) -> PyResult<Parts> {
    let control = match (engine_, transverse_force) {
        (Some(e), None) => Control::Engine(engine(&e)?),
        (None, Some(t)) => Control::TransverseForce {
            x: t.x,
            force_per_rad: t.force_per_rad,
        },
        _ => {
            return Err(PyValueError::new_err(
                "flight_plant: give exactly one of engine and transverse_force",
            ))
        }
    };
    let slosh = slosh_
        .iter()
        .enumerate()
        .map(|(k, s)| slosh(s, Some(k)))
        .collect::<PyResult<_>>()?;
    let aero = aero_.as_ref().map(aero).transpose()?;
    let sensors = sensors
        .iter()
        .enumerate()
        .map(|(k, s)| sensor(s, Some(k)))
        .collect::<PyResult<_>>()?;
    Ok(Parts {
        control,
        slosh,
        aero,
        sensors,
    })
}

impl Parts {
    fn setup<'a>(&'a self, thrust: f64, actuator: Actuator, damping: &'a [f64]) -> FlightSetup<'a> {
        FlightSetup {
            thrust,
            control: self.control,
            actuator,
            slosh: &self.slosh,
            aero: self.aero,
            sensors: &self.sensors,
            damping,
        }
    }
}

fn vehicle_of(structure: &PyVehicleStructure, ritz: Option<&PyRitzModel>) -> Arc<Vehicle> {
    match ritz {
        Some(r) => r.vehicle.clone(),
        None => structure.inner.clone(),
    }
}

/// The flight plant of `structure` (rigid, `ritz = None`) or of `ritz` (its vehicle's Ritz
/// model), with the thrust `thrust` (N), `engine` or `transverse_force` (exactly one),
/// `actuator`, `slosh`, `aero` (None: vacuum), `sensors` and modal `damping` (one per mode).
#[pyfunction]
#[pyo3(signature = (structure, ritz, thrust, engine_, transverse_force, actuator_, slosh_, aero_, sensors, damping))]
#[allow(clippy::too_many_arguments)]
fn flight_plant(
    py: Python<'_>,
    structure: &PyVehicleStructure,
    ritz: Option<&PyRitzModel>,
    thrust: f64,
    engine_: Option<EngineArg>,
    transverse_force: Option<TransverseForceArg>,
    actuator_: ActuatorArg,
    slosh_: Vec<SloshArg>,
    aero_: Option<AeroArg>,
    sensors: Vec<SensorArg>,
    damping: Vec<f64>,
) -> PyResult<PyFlightPlant> {
    let act = actuator(&actuator_)?;
    let pa = parts(engine_, transverse_force, slosh_, aero_, sensors)?;
    let vehicle = vehicle_of(structure, ritz);
    let setup = pa.setup(thrust, act, &damping);
    let r = ritz.map(|r| &r.inner);
    let p = py
        .detach(|| core_plant(&vehicle, r, &setup))
        .map_err(flight_err)?;
    Ok(PyFlightPlant { inner: p })
}

/// The flight plant as the pitch loop's airframe (docs/theory.md Eq. 9.21): driven by the
/// engine angle δ and its acceleration δ̈, sensed by the blended attitude and rate (at least one
/// sensor of each kind), the bending modes under the thrust and then the slosh pendulums at
/// √(a/ℓ) as the modes the margins assess (Eq. 9.23).
#[pyfunction]
#[pyo3(signature = (structure, ritz, thrust, engine_, transverse_force, slosh_, aero_, sensors, damping))]
#[allow(clippy::too_many_arguments)]
fn flight_airframe(
    py: Python<'_>,
    structure: &PyVehicleStructure,
    ritz: Option<&PyRitzModel>,
    thrust: f64,
    engine_: Option<EngineArg>,
    transverse_force: Option<TransverseForceArg>,
    slosh_: Vec<SloshArg>,
    aero_: Option<AeroArg>,
    sensors: Vec<SensorArg>,
    damping: Vec<f64>,
) -> PyResult<PyAirframe> {
    let pa = parts(engine_, transverse_force, slosh_, aero_, sensors)?;
    let vehicle = vehicle_of(structure, ritz);
    let setup = pa.setup(thrust, Actuator::Ideal, &damping);
    let r = ritz.map(|r| &r.inner);
    let core = py
        .detach(|| loop_airframe(&vehicle, r, &setup))
        .map_err(flight_err)?;
    Ok(PyAirframe { core })
}

/// The rigid pitch of the flight point (docs/theory.md Eq. 9.24): the Eq. 18 coefficients
/// `(a1..a6, b1, b2)` of the rigid vehicle with its thrust, control and aerodynamics.
#[pyfunction]
#[pyo3(signature = (structure, thrust, engine_, transverse_force, slosh_, aero_, sensors))]
fn flight_rigid_pitch(
    structure: &PyVehicleStructure,
    thrust: f64,
    engine_: Option<EngineArg>,
    transverse_force: Option<TransverseForceArg>,
    slosh_: Vec<SloshArg>,
    aero_: Option<AeroArg>,
    sensors: Vec<SensorArg>,
) -> PyResult<([f64; 6], [f64; 2])> {
    let pa = parts(engine_, transverse_force, slosh_, aero_, sensors)?;
    let setup = pa.setup(thrust, Actuator::Ideal, &[]);
    let r = rigid_pitch(&structure.inner, &setup).map_err(flight_err)?;
    Ok((r.a, r.b))
}

/// The least-norm weights with sum 1 that null a mode whose slopes at the sensors are
/// `slopes` (docs/theory.md Eq. 9.20).
#[pyfunction]
fn nulling_weights<'py>(py: Python<'py>, slopes: Vec<f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let w = core_nulling(&slopes).map_err(|e| PyErr::from(crate::CoreErrorPy(e)))?;
    Ok(w.into_pyarray(py))
}

/// The default sensor station, m from the nose (docs/theory.md Eq. 9.25): `x_imu` if given,
/// else just aft of the nose segment (0.2 L for one segment).
#[pyfunction]
#[pyo3(signature = (structure, x_imu))]
fn flight_sensor_station(structure: &PyVehicleStructure, x_imu: Option<f64>) -> f64 {
    core_defaults::sensor_station(&structure.inner, x_imu)
}

/// The uncoupled slosh frequencies, Hz, at `thrust` (N) with the aerodynamics' drag
/// (docs/theory.md Eq. 9.14).
#[pyfunction]
#[pyo3(signature = (structure, thrust, slosh_, aero_))]
fn flight_slosh_frequencies(
    structure: &PyVehicleStructure,
    thrust: f64,
    slosh_: Vec<SloshArg>,
    aero_: Option<AeroArg>,
) -> PyResult<Vec<f64>> {
    let sl = slosh_
        .iter()
        .enumerate()
        .map(|(k, s)| slosh(s, Some(k)))
        .collect::<PyResult<Vec<_>>>()?;
    let drag = aero_
        .as_ref()
        .map(aero)
        .transpose()?
        .map_or(0.0, |a| a.drag());
    Ok(core_defaults::slosh_frequencies_hz(
        &structure.inner,
        thrust,
        drag,
        &sl,
    ))
}

/// The boundary, Hz, between the rigid and slosh poles and the bending modes
/// (docs/theory.md Eq. 9.25), from the slosh frequencies and the first bending frequency.
#[pyfunction]
fn flight_mode_boundary(slosh_hz: Vec<f64>, first_mode_hz: f64) -> f64 {
    core_defaults::mode_boundary_hz(&slosh_hz, first_mode_hz)
}

/// Registers the flight stage.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFlightPlant>()?;
    m.add_function(wrap_pyfunction!(flight_plant, m)?)?;
    m.add_function(wrap_pyfunction!(flight_airframe, m)?)?;
    m.add_function(wrap_pyfunction!(flight_rigid_pitch, m)?)?;
    m.add_function(wrap_pyfunction!(nulling_weights, m)?)?;
    m.add_function(wrap_pyfunction!(flight_sensor_station, m)?)?;
    m.add_function(wrap_pyfunction!(flight_slosh_frequencies, m)?)?;
    m.add_function(wrap_pyfunction!(flight_mode_boundary, m)?)?;
    register_checks(m)
}
