//! Aerodynamics from the flight condition (docs/theory.md Eq. 9.12–9.13): the normal force
//! N_α·α, N_α = q̄·S·CNα, at the centre of pressure with α = ψ(x_cp) − ż/V, and the drag
//! D = q̄·S·C_A along the body axis. q̄ = 0 (vacuum, lift-off) is valid, with V = 0 too.

use super::{item_check, InputError};

/// A flight condition's aerodynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aerodynamics {
    /// q̄, Pa
    pub dynamic_pressure: f64,
    /// V, m/s
    pub speed: f64,
    /// S, m²
    pub reference_area: f64,
    /// CNα, 1/rad
    pub cn_alpha: f64,
    /// centre of pressure, m from the nose
    pub x_cp: f64,
    /// axial force coefficient C_A (drag D = q̄·S·C_A)
    pub axial_coefficient: f64,
}

impl Aerodynamics {
    /// Validates: 0 <= q̄ <= 1e7 Pa, 0 <= V <= 1e5 m/s (V > 0 when q̄ > 0), 0 < S <= 1e4 m²,
    /// |CNα| <= 100 /rad, 0 <= C_A <= 100; x_cp against the vehicle in the plant.
    pub fn new(
        dynamic_pressure: f64,
        speed: f64,
        reference_area: f64,
        cn_alpha: f64,
        x_cp: f64,
        axial_coefficient: f64,
    ) -> Result<Self, InputError> {
        let check = item_check("aero", None);
        check(
            "dynamic_pressure",
            dynamic_pressure,
            (0.0..=1e7).contains(&dynamic_pressure),
            "0 <= dynamic_pressure <= 1e7 Pa",
        )?;
        check(
            "speed",
            speed,
            (0.0..=1e5).contains(&speed),
            "0 <= speed <= 1e5 m/s",
        )?;
        check(
            "speed",
            speed,
            dynamic_pressure == 0.0 || speed > 0.0,
            "speed > 0 when dynamic_pressure > 0",
        )?;
        check(
            "reference_area",
            reference_area,
            reference_area > 0.0 && reference_area <= 1e4,
            "0 < reference_area <= 1e4 m^2",
        )?;
        check(
            "cn_alpha",
            cn_alpha,
            cn_alpha.abs() <= 100.0,
            "|cn_alpha| <= 100 per rad",
        )?;
        check(
            "x_cp",
            x_cp,
            x_cp >= 0.0,
            "0 <= x_cp <= the vehicle length (m from the nose)",
        )?;
        check(
            "axial_coefficient",
            axial_coefficient,
            (0.0..=100.0).contains(&axial_coefficient),
            "0 <= axial_coefficient <= 100",
        )?;
        Ok(Self {
            dynamic_pressure,
            speed,
            reference_area,
            cn_alpha,
            x_cp,
            axial_coefficient,
        })
    }

    /// N_α = q̄·S·CNα, N/rad.
    pub fn normal_force_slope(&self) -> f64 {
        self.dynamic_pressure * self.reference_area * self.cn_alpha
    }

    /// D = q̄·S·C_A, N.
    pub fn drag(&self) -> f64 {
        self.dynamic_pressure * self.reference_area * self.axial_coefficient
    }
}
