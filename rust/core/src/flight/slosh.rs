//! Propellant slosh as pendulums in the axial acceleration (docs/theory.md Eq. 9.14–9.15).
//!
//! Mass m hinged at x_h on a rod of length ℓ hanging aft: in the axial acceleration a the rod's
//! tension m·a acts on the lateral offset as a spring k = m·a/ℓ between the hinge and the mass
//! (uncoupled frequency ω = √(a/ℓ)); its axial part, a constant force on the hinge, adds
//! `K_θθ += m·a·l_h`, `K_θη = K_ηθ += −m·a·Φ(x_h)` (Eq. 9.15). Damping: a dashpot 2ζ·m·ω on the
//! same relative motion.

use super::{item_check, InputError};

/// Largest slosh mass, kg.
pub const MAX_SLOSH_MASS: f64 = 1e7;

/// One slosh mode: hinge at `x_hinge` (m from the nose), `mass` (kg), pendulum `length` (m,
/// the mass hangs aft of the hinge), damping ratio `damping`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SloshMode {
    /// hinge position, m from the nose
    pub x_hinge: f64,
    /// slosh mass, kg (added to the vehicle's mass)
    pub mass: f64,
    /// pendulum length ℓ, m
    pub length: f64,
    /// damping ratio ζ of the pendulum
    pub damping: f64,
}

impl SloshMode {
    /// Validates the fields of slosh mode `index` (the hinge against the vehicle in the plant).
    pub fn new(
        x_hinge: f64,
        mass: f64,
        length: f64,
        damping: f64,
        index: Option<usize>,
    ) -> Result<Self, InputError> {
        let check = item_check("slosh", index);
        check(
            "x_hinge",
            x_hinge,
            x_hinge >= 0.0,
            "0 <= x_hinge <= the vehicle length (m from the nose)",
        )?;
        check(
            "mass",
            mass,
            mass > 0.0 && mass <= MAX_SLOSH_MASS,
            "0 < mass <= 1e7 kg",
        )?;
        check(
            "length",
            length,
            length > 1e-6 && length <= 1e3,
            "1e-6 < length <= 1e3 m",
        )?;
        check(
            "damping",
            damping,
            (0.0..=10.0).contains(&damping),
            "0 <= damping <= 10",
        )?;
        Ok(Self {
            x_hinge,
            mass,
            length,
            damping,
        })
    }

    /// Uncoupled frequency √(a/ℓ), rad/s, in the axial acceleration `a` (m/s², ≥ 0).
    pub fn frequency(&self, a: f64) -> f64 {
        (a / self.length).sqrt()
    }

    /// Lateral spring of the pendulum m·a/ℓ, N/m (Eq. 9.14).
    pub fn stiffness(&self, a: f64) -> f64 {
        self.mass * a / self.length
    }

    /// Dashpot 2ζ·m·√(a/ℓ), N s/m.
    pub fn dashpot(&self, a: f64) -> f64 {
        2.0 * self.damping * self.mass * self.frequency(a)
    }
}
