//! The flight plant of a flexible launcher in the pitch plane (docs/theory.md §9): rigid drift
//! and attitude, the vehicle's bending modes under the thrust, a gimballed engine with its
//! inertial reaction (tail-wags-dog), propellant slosh pendulums, the aerodynamics of the flight
//! condition and blended attitude and rate sensors — every part optional.
//!
//! | physics | module | theory |
//! |---|---|---|
//! | gimballed engine, the paper's transverse force, the actuator | [`engine`] | Eq. 9.5–9.11, 9.17 |
//! | slosh pendulums in the axial acceleration | [`slosh`] | Eq. 9.14–9.15 |
//! | normal force from q̄, S, CNα at the centre of pressure | [`aero`] | Eq. 9.12–9.13 |
//! | attitude and rate sensors, blends, the nulling blend | [`sensors`] | Eq. 9.19–9.20 |
//! | the continuous state space A, B, C, D with named states | [`plant`] | Eq. 9.1–9.4, 9.16–9.18 |
//! | the plant as the pitch loop's airframe, the rigid pitch of the flight point | [`airframe`] | Eq. 9.21–9.24 |
//! | the sensor station, slosh frequencies and mode boundary that follow the vehicle | [`defaults`] | Eq. 9.25 |
//!
//! Sign conventions (those of the paper's loop): x from the nose, aft positive; θ and every
//! section rotation ψ nose up positive; a positive engine angle δ gives the vehicle the lateral
//! force +T·δ at the gimbal and pitches the nose down.

pub mod aero;
pub mod airframe;
pub mod defaults;
pub mod engine;
pub mod plant;
pub mod sensors;
pub mod slosh;

pub use aero::Aerodynamics;
pub use airframe::{loop_airframe, rigid_pitch};
pub use engine::{Actuator, Control, Engine};
pub use plant::{flight_plant, FlightPlant, FlightSetup, RigidBody};
pub use sensors::{nulling_weights, Sensor, SensorKind};
pub use slosh::SloshMode;

use crate::error::CoreError;
use std::fmt;

/// An input field out of its allowed range, named as the user wrote it: `engine.mass`,
/// `slosh[1].length`, `sensors[0].x`.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// the part: `"engine"`, `"slosh"`, `"aero"`, `"sensors"`, `"actuator"`, `"plant"`
    pub item: &'static str,
    /// position in a list of parts (slosh modes, sensors)
    pub index: Option<usize>,
    /// the field
    pub field: &'static str,
    /// the allowed range in words
    pub allowed: String,
    /// the offending value
    pub value: f64,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.index {
            Some(i) => write!(f, "{}[{}].{}", self.item, i, self.field)?,
            None => write!(f, "{}.{}", self.item, self.field)?,
        }
        write!(
            f,
            " = {} is out of range; allowed: {}",
            self.value, self.allowed
        )
    }
}

impl std::error::Error for InputError {}

/// Every failure of the flight stage: a named input out of range, or a core error.
#[derive(Debug, Clone, PartialEq)]
pub enum FlightError {
    /// a field of a part out of range
    Input(InputError),
    /// an error of the core (bad vehicle position, damping, non-convergence)
    Core(CoreError),
}

impl From<CoreError> for FlightError {
    fn from(e: CoreError) -> Self {
        FlightError::Core(e)
    }
}

impl From<InputError> for FlightError {
    fn from(e: InputError) -> Self {
        FlightError::Input(e)
    }
}

impl fmt::Display for FlightError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FlightError::Input(e) => e.fmt(f),
            FlightError::Core(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for FlightError {}

/// Result of the flight stage.
pub type FlightResult<T> = Result<T, FlightError>;

/// `Ok(v)` when `v` is finite and `ok(v)`, else the named error.
pub(crate) fn check(
    item: &'static str,
    index: Option<usize>,
    field: &'static str,
    v: f64,
    ok: bool,
    allowed: &str,
) -> Result<f64, InputError> {
    if v.is_finite() && ok {
        Ok(v)
    } else {
        Err(InputError {
            item,
            index,
            field,
            allowed: allowed.to_string(),
            value: v,
        })
    }
}

/// [`check`] for the fields of one input item (`item`, `index` in its list), the item given once.
pub(crate) fn item_check(
    item: &'static str,
    index: Option<usize>,
) -> impl Fn(&'static str, f64, bool, &str) -> Result<f64, InputError> {
    move |field, v, ok, allowed| check(item, index, field, v, ok, allowed)
}
