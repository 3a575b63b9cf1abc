//! Defaults of the flight point that follow the vehicle (docs/theory.md Eq. 9.25): where the
//! sensors sit when no station is given, the axial acceleration that sets the slosh
//! frequencies, and the boundary that tells the rigid and slosh poles from the bending modes.
//!
//! Each rule is written here once; the loop, the ascent and the Python defaults read it.

use super::plant::RigidBody;
use super::slosh::SloshMode;
use crate::vehicle::Vehicle;

/// Fraction of the vehicle's length aft of the nose segment where the default sensors sit
/// (the equipment bay below a fairing), Eq. 9.25.
pub const STATION_OFFSET: f64 = 0.01;

/// Station of the default sensors of a one-segment vehicle, as a fraction of its length.
pub const SINGLE_SEGMENT_STATION: f64 = 0.2;

/// The default sensor station, m from the nose (Eq. 9.25): `x_imu` if the vehicle was given
/// one, else just aft of the nose segment, `l₁ + 0.01 L`, or `0.2 L` for one segment.
pub fn sensor_station(vehicle: &Vehicle, x_imu: Option<f64>) -> f64 {
    if let Some(x) = x_imu {
        return x;
    }
    match vehicle.segments.as_slice() {
        [_] | [] => SINGLE_SEGMENT_STATION * vehicle.length,
        [first, ..] => first.length + STATION_OFFSET * vehicle.length,
    }
}

/// The axial acceleration `a = (T − D)/m`, m/s², of the vehicle with its slosh masses
/// (Eq. 9.14): `rigid_mass` the structure's mass (kg), `thrust` and `drag` in N.
pub fn axial_acceleration(rigid_mass: f64, thrust: f64, drag: f64, slosh: &[SloshMode]) -> f64 {
    (thrust - drag) / total_mass(rigid_mass, slosh)
}

/// The vehicle's mass with its slosh masses, kg: the slosh mass is added to the structure's.
pub fn total_mass(rigid_mass: f64, slosh: &[SloshMode]) -> f64 {
    rigid_mass + slosh.iter().map(|s| s.mass).sum::<f64>()
}

/// The uncoupled slosh frequencies `√(a/ℓ)/2π`, Hz, at `thrust` (Eq. 9.14); an axial
/// acceleration below zero (drag above thrust) leaves the pendulums without restoring force
/// and gives 0 Hz.
pub fn slosh_frequencies_hz(
    vehicle: &Vehicle,
    thrust: f64,
    drag: f64,
    slosh: &[SloshMode],
) -> Vec<f64> {
    let a = axial_acceleration(RigidBody::of(vehicle).mass, thrust, drag, slosh).max(0.0);
    slosh
        .iter()
        .map(|s| s.frequency(a) / (2.0 * core::f64::consts::PI))
        .collect()
}

/// The boundary, Hz, between the rigid and slosh poles and the bending modes (Eq. 9.25):
/// `max(f₁/2, √(f_sl·f₁))` with `f_sl` the highest slosh frequency below the first bending
/// frequency `f₁`; `f₁/2` when no slosh frequency lies below it.
pub fn mode_boundary_hz(slosh_hz: &[f64], first_mode_hz: f64) -> f64 {
    let lo = 0.5 * first_mode_hz;
    slosh_hz
        .iter()
        .copied()
        .filter(|&f| f < first_mode_hz)
        .fold(None, |m: Option<f64>, f| Some(m.map_or(f, |m| m.max(f))))
        .map_or(lo, |f_sl| lo.max((f_sl * first_mode_hz).sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_boundary_is_half_the_first_mode_without_slosh_below_it() {
        assert_eq!(mode_boundary_hz(&[], 2.0), 1.0);
        assert_eq!(mode_boundary_hz(&[3.0], 2.0), 1.0);
        // a slosh frequency close below f1 raises the boundary to the geometric mean
        let b = mode_boundary_hz(&[0.2, 1.6], 2.0);
        assert!((b - (1.6f64 * 2.0).sqrt()).abs() < 1e-15);
        // a low slosh frequency leaves f1/2
        assert_eq!(mode_boundary_hz(&[0.1], 2.0), 1.0);
    }
}
