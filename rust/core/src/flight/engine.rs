//! The gimballed engine (docs/theory.md Eq. 9.5–9.11), the paper's transverse force, and the
//! actuator between the command and the engine angle (Eq. 9.17).
//!
//! The thrust T acts at the gimbal along the engine's axis; the engine angle δ is measured from
//! the section, positive when it gives the vehicle the lateral force +T·δ (Eq. 9.5). The engine's
//! mass and inertia, locked at δ = 0, are part of the vehicle's distribution; the engine adds
//! only the reaction of its rotation relative to the section, the generalized force E·δ̈ with
//! `E = m_e·l_e·h(x_g) − I_G·r(x_g)`, `I_G = I_e + m_e·l_e²` (Eq. 9.10).

use super::{item_check, InputError};

/// Largest engine mass, kg, and inertia, kg m² (a sanity bound far above any engine).
pub const MAX_ENGINE_MASS: f64 = 1e7;
/// Largest |cg offset| of the engine, m.
pub const MAX_CG_OFFSET: f64 = 100.0;

/// A gimballed engine: gimbal at `x_gimbal` (m from the nose), `mass` (kg), its centre of mass
/// `cg_offset` aft of the gimbal along its axis (m), `inertia` about its centre of mass (kg m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Engine {
    /// gimbal position, m from the nose
    pub x_gimbal: f64,
    /// engine mass m_e, kg (part of the vehicle's distribution)
    pub mass: f64,
    /// l_e: gimbal → engine centre of mass, aft positive, m
    pub cg_offset: f64,
    /// I_e about the engine's centre of mass, kg m²
    pub inertia: f64,
}

impl Engine {
    /// Validates the fields (the gimbal position against the vehicle in the plant).
    pub fn new(x_gimbal: f64, mass: f64, cg_offset: f64, inertia: f64) -> Result<Self, InputError> {
        let check = item_check("engine", None);
        check(
            "x_gimbal",
            x_gimbal,
            x_gimbal >= 0.0,
            "0 <= x_gimbal <= the vehicle length (m from the nose)",
        )?;
        check(
            "mass",
            mass,
            (0.0..=MAX_ENGINE_MASS).contains(&mass),
            "0 <= mass <= 1e7 kg",
        )?;
        check(
            "cg_offset",
            cg_offset,
            cg_offset.abs() <= MAX_CG_OFFSET,
            "|cg_offset| <= 100 m (aft of the gimbal positive)",
        )?;
        check(
            "inertia",
            inertia,
            (0.0..=MAX_ENGINE_MASS * MAX_CG_OFFSET * MAX_CG_OFFSET).contains(&inertia),
            "0 <= inertia <= 1e11 kg m^2",
        )?;
        Ok(Self {
            x_gimbal,
            mass,
            cg_offset,
            inertia,
        })
    }

    /// I_G = I_e + m_e·l_e², the inertia about the gimbal (Eq. 9.10), kg m².
    pub fn inertia_about_gimbal(&self) -> f64 {
        self.inertia + self.mass * self.cg_offset * self.cg_offset
    }

    /// Whether the engine's rotation has an inertial reaction (m_e·l_e ≠ 0 or I_G ≠ 0).
    pub fn has_reaction(&self) -> bool {
        self.mass * self.cg_offset != 0.0 || self.inertia_about_gimbal() != 0.0
    }
}

/// What turns the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// a gimballed engine carrying the whole thrust (Eq. 9.5–9.10)
    Engine(Engine),
    /// the paper's idealisation: a transverse force `force_per_rad·δ` at `x` (m from the nose),
    /// no thrust terms on the rigid body, the follower thrust at the tail (§9.2)
    TransverseForce {
        /// point of application, m from the nose
        x: f64,
        /// k, N/rad
        force_per_rad: f64,
    },
}

/// The actuator from the command u to the engine angle δ (Eq. 9.17).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Actuator {
    /// δ = u (no state; only without an engine reaction)
    Ideal,
    /// δ̇ = (u − δ)/τ (one state; only without an engine reaction)
    FirstOrder {
        /// time constant τ, s
        tau: f64,
    },
    /// δ̈ = ω²(u − δ) − 2ζω·δ̇ (two states)
    SecondOrder {
        /// natural frequency ω, rad/s
        omega: f64,
        /// damping ratio ζ
        zeta: f64,
    },
}

impl Actuator {
    /// Validates the parameters by the pitch loop's actuator ranges (one rule for both:
    /// [`crate::pitch::Actuator::with_dynamics`]): τ and the natural frequency ω/2π in Hz and
    /// the damping ζ of the loop's first- and second-order actuators.
    pub fn validate(&self) -> Result<(), InputError> {
        let inf = f64::INFINITY;
        let checked = match *self {
            Actuator::Ideal => return Ok(()),
            Actuator::FirstOrder { tau } => crate::pitch::Actuator::new(tau, inf, inf),
            Actuator::SecondOrder { omega, zeta } => crate::pitch::Actuator::second_order(
                omega / (2.0 * core::f64::consts::PI),
                zeta,
                inf,
                inf,
            ),
        };
        match checked {
            Ok(_) => Ok(()),
            Err(crate::error::CoreError::InvalidParameter {
                name,
                allowed,
                value,
            }) => Err(InputError {
                item: "actuator",
                index: None,
                field: name,
                allowed: allowed.to_string(),
                value,
            }),
            Err(e) => Err(InputError {
                item: "actuator",
                index: None,
                field: "dynamics",
                allowed: e.to_string(),
                value: f64::NAN,
            }),
        }
    }

    /// Number of actuator states (0, 1 or 2).
    pub fn n_states(&self) -> usize {
        match self {
            Actuator::Ideal => 0,
            Actuator::FirstOrder { .. } => 1,
            Actuator::SecondOrder { .. } => 2,
        }
    }
}
