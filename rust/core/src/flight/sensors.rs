//! Attitude and rate sensors and their blends (docs/theory.md Eq. 9.19–9.20).
//!
//! A sensor at x reads the section rotation ψ(x) = θ − Φ′(x)·η (attitude) or its rate.
//! Sensors of one kind are blended as `Σ w·ψ(x) / Σ w`, so the blend reads the rigid attitude
//! with unit gain whatever the weights (which may be negative). The nulling blend is the
//! least-norm `w` with `Σ w = 1`, `Σ w·Φ′ᵢ(x) = 0` (Eq. 9.20).

use super::{item_check, InputError};
use crate::error::{CoreError, CoreResult};

/// What a sensor measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensorKind {
    /// the section's attitude ψ(x), rad
    Attitude,
    /// its rate ψ̇(x), rad/s
    Rate,
}

impl SensorKind {
    /// The output's name: `"attitude"` or `"rate"`.
    pub fn name(&self) -> &'static str {
        match self {
            SensorKind::Attitude => "attitude",
            SensorKind::Rate => "rate",
        }
    }

    /// From its name.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "attitude" => Some(SensorKind::Attitude),
            "rate" => Some(SensorKind::Rate),
            _ => None,
        }
    }
}

/// Largest |weight| of a sensor in a blend.
pub const MAX_WEIGHT: f64 = 1e6;

/// A sensor of `kind` at `x` (m from the nose) with blend `weight`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensor {
    /// attitude or rate
    pub kind: SensorKind,
    /// station, m from the nose
    pub x: f64,
    /// weight in its kind's blend
    pub weight: f64,
}

impl Sensor {
    /// Validates: x >= 0 (against the vehicle in the plant), |weight| <= 1e6.
    pub fn new(
        kind: SensorKind,
        x: f64,
        weight: f64,
        index: Option<usize>,
    ) -> Result<Self, InputError> {
        let check = item_check("sensors", index);
        check(
            "x",
            x,
            x >= 0.0,
            "0 <= x <= the vehicle length (m from the nose)",
        )?;
        check(
            "weight",
            weight,
            weight.abs() <= MAX_WEIGHT,
            "finite, |weight| <= 1e6",
        )?;
        Ok(Self { kind, x, weight })
    }
}

/// The least-norm weights with `Σ w = 1` and `Σ w·slope = 0` (Eq. 9.20) for the mode slopes
/// `slopes[s]` = Φ′ᵢ(x_s) at each sensor. Needs two sensors whose slopes differ.
pub fn nulling_weights(slopes: &[f64]) -> CoreResult<Vec<f64>> {
    let n = slopes.len();
    if n < 2 || slopes.iter().any(|s| !s.is_finite()) {
        return Err(CoreError::InvalidInput {
            name: "sensors",
            reason: "the nulling blend needs at least two sensors of one kind (finite mode slopes)",
        });
    }
    // A Aᵀ = [[n, Σs], [Σs, Σs²]]; w = Aᵀ (A Aᵀ)⁻¹ [1, 0]
    let (s1, s2) = slopes
        .iter()
        .fold((0.0, 0.0), |(a, b), s| (a + s, b + s * s));
    let nf = n as f64;
    let det = nf * s2 - s1 * s1;
    if det <= 1e-12 * nf * s2.max(f64::MIN_POSITIVE) {
        return Err(CoreError::InvalidInput {
            name: "sensors",
            reason: "the mode has the same slope at every sensor: no blend of them nulls it",
        });
    }
    let (c0, c1) = (s2 / det, -s1 / det);
    Ok(slopes.iter().map(|s| c0 + c1 * s).collect())
}
