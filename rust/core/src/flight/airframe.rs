//! The flight plant as the pitch loop's airframe, and the rigid pitch of the flight point
//! (docs/theory.md §9.7, Eq. 9.21–9.24).
//!
//! The loop ([`crate::closed_loop`]) puts its own actuator (with its rate and deflection limits)
//! in front of any airframe driven by the effector angle δ. The flight plant of Eq. 9.16 is
//! driven by δ and, through the engine's reaction, by δ̈; with the generalized coordinates q and
//! the ideal actuator (δ the input) it is the airframe
//!
//! ```text
//! xa = [q, q̇],   ẋa = [0 I; −M⁻¹K −M⁻¹C]·xa + [0; M⁻¹B_q]·δ + [0; M⁻¹E_q]·δ̈      Eq. 9.21
//! θT = [r̄_att, 0]·xa,   θ̇T = [0, r̄_rate]·xa                                         Eq. 9.19
//! θ = e_θ·xa,   θb = θ − θT,   deflection = [h̄_att,η, 0]·xa                          monitors
//! ```
//! (r̄, h̄ the blended rotation and lateral rows of each sensor kind). The loop's second-order
//! actuator supplies δ̈ = ω²(u − δ) − 2ζω·δ̇ (Eq. 9.22, in [`crate::closed_loop::plant`]). The
//! structural modes the margins assess are the bending poles of the elastic block of K and C
//! (Eq. 9.23): the vehicle's modes under the thrust at the flight point, then one per slosh
//! pendulum at its frequency √(a/ℓ) with its damping ratio (Eq. 9.23, in the order given; none in
//! vacuum without axial acceleration, a = 0).
//!
//! The rigid pitch of the flight point (Eq. 18 in α and q, Eq. 9.24) designs the controller and
//! drives the adaptive notch's onboard model:
//!
//! ```text
//! a1 = a3 = −(N_α + T − D)/(m V),  a2 = −a6,  a6 = N_α (x_G − x_cp)/I_v,  a4 = 0,  a5 = 1
//! b1 = T l_g / I_v   (engine; k (x_f − x_G)/I_v for the transverse force)
//! b2 = −T/(m V)      (−k/(m V));   V = 0 or vacuum: a3 = a6 = b2 = 0 (lift-off, Eq. 6.23)
//! ```

use super::engine::{Actuator, Control};
use super::plant::{coordinates, FlightSetup};
use super::{FlightError, FlightResult};
use crate::closed_loop::{structural_modes, Airframe};
use crate::error::CoreError;
use crate::pitch::RigidPitch;
use crate::vehicle::{Vehicle, VehicleRitz};
use nalgebra::{DMatrix, DVector};

fn refuse(name: &'static str, reason: &'static str) -> FlightError {
    CoreError::InvalidInput { name, reason }.into()
}

/// The loop's airframe of the flight plant of `vehicle` (`ritz = None`: rigid) with the parts of
/// `setup` (its actuator is ignored: the loop's goes in front), Eq. 9.21. The sensors must hold
/// at least one attitude and one rate sensor (the loop feeds back both).
pub fn loop_airframe(
    vehicle: &Vehicle,
    ritz: Option<&VehicleRitz>,
    setup: &FlightSetup<'_>,
) -> FlightResult<Airframe> {
    let ideal = FlightSetup {
        actuator: Actuator::Ideal,
        ..*setup
    };
    let co = coordinates(vehicle, ritz, &ideal)?;
    let (nq, nm) = (co.nq, co.nm);
    let row = |kind: &str| co.sensors.iter().find(|(k, _, _)| *k == kind);
    let (Some(att), Some(rate)) = (row("attitude"), row("rate")) else {
        return Err(refuse(
            "sensors",
            "the loop needs at least one attitude and one rate sensor",
        ));
    };
    let a = co.state_matrix(0);
    let n = 2 * nq;
    let (mut b, mut e) = (DVector::<f64>::zeros(n), DVector::<f64>::zeros(n));
    for i in 0..nq {
        b[nq + i] = co.bq[i] / co.mass[i];
        e[nq + i] = co.eq[i] / co.mass[i];
    }
    let mut rows = DMatrix::<f64>::zeros(5, n);
    for j in 0..nq {
        rows[(0, j)] = att.1[j]; // θT
        rows[(1, nq + j)] = rate.1[j]; // θ̇T
    }
    rows[(2, 1)] = 1.0; // θ
    for j in 0..nq {
        rows[(3, j)] = rows[(2, j)] - rows[(0, j)]; // θb = θ − θT
    }
    for j in 2..2 + nm {
        rows[(4, j)] = att.2[j]; // bending deflection at the attitude sensors
    }
    // slosh relative to the drift (Eq. 9.21): ξ_k = ξ̃_k + z, then the drift z is ignorable
    let mut sm = DMatrix::<f64>::identity(n, n);
    let mut si = DMatrix::<f64>::identity(n, n);
    for k in 2 + nm..nq {
        for off in [0, nq] {
            sm[(off + k, off)] = 1.0;
            si[(off + k, off)] = -1.0;
        }
    }
    let a = &si * &a * &sm;
    let (b, e) = (&si * &b, &si * &e);
    let rows = &rows * &sm;
    // leave out the states nothing depends on (the drift z; in vacuum or at lift-off also its
    // rate): they are results of the motion, not part of the loop
    // (zero to the round-off of the change of coordinates: 1e-12 of the row's largest entry)
    let row_scale: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| a[(i, j)].abs()).fold(0.0, f64::max))
        .collect();
    let mut keep: Vec<usize> = (0..n).collect();
    loop {
        let idle = keep.iter().position(|&j| {
            keep.iter()
                .all(|&i| a[(i, j)].abs() <= 1e-12 * row_scale[i])
                && (0..5).all(|r| rows[(r, j)] == 0.0)
        });
        match idle {
            Some(p) => {
                keep.remove(p);
            }
            None => break,
        }
    }
    let m = keep.len();
    let av: Vec<f64> = (0..m * m).map(|q| a[(keep[q / m], keep[q % m])]).collect();
    let pick = |v: &DVector<f64>| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let row = |r: usize| keep.iter().map(|&j| rows[(r, j)]).collect::<Vec<f64>>();
    // the bending modes under the thrust: the elastic block of K and C (unit modal masses)
    let k_e: Vec<f64> = (0..nm * nm)
        .map(|q| co.kq[(2 + q / nm, 2 + q % nm)])
        .collect();
    let c_e: Vec<f64> = (0..nm * nm)
        .map(|q| co.cq[(2 + q / nm, 2 + q % nm)])
        .collect();
    let mut modes = if nm > 0 {
        structural_modes(nm, &k_e, &c_e)?
    } else {
        Vec::new()
    };
    // the slosh pendulums in the axial acceleration (Eq. 9.23): assessed like the bending modes
    if co.acc > 0.0 {
        modes.extend(setup.slosh.iter().map(|s| {
            (
                s.frequency(co.acc) / (2.0 * std::f64::consts::PI),
                s.damping,
            )
        }));
    }
    Ok(Airframe::new(
        m,
        &av,
        pick(&b),
        row(0),
        row(1),
        row(2),
        row(3),
        row(4),
        modes,
    )?
    .with_acceleration_input(pick(&e))?)
}

/// The rigid pitch (Eq. 18 coefficients) of the flight point of `setup` for `vehicle`, Eq. 9.24.
pub fn rigid_pitch(vehicle: &Vehicle, setup: &FlightSetup<'_>) -> FlightResult<RigidPitch> {
    let ideal = FlightSetup {
        actuator: Actuator::Ideal,
        slosh: setup.slosh,
        damping: &[],
        ..*setup
    };
    let c = coordinates(vehicle, None, &ideal)?;
    let (m, iv, xg) = (c.total_mass, c.rb.inertia, c.rb.x_cg);
    let t = setup.thrust;
    let (force, arm) = match setup.control {
        Control::Engine(e) => (t, e.x_gimbal - xg),
        Control::TransverseForce { x, force_per_rad } => (force_per_rad, x - xg),
    };
    let b1 = force * arm / iv;
    if b1 == 0.0 || !b1.is_finite() {
        return Err(refuse(
            "thrust",
            "the control moment is zero (a gimballed engine needs thrust > 0 N, a transverse \
             force an arm from the centre of mass): the loop cannot act on the pitch",
        ));
    }
    let (mut a3, mut a6, mut b2) = (0.0, 0.0, 0.0);
    if let Some(ae) = &setup.aero {
        if ae.speed > 0.0 {
            let n_alpha = ae.normal_force_slope();
            let thrust_normal = match setup.control {
                Control::Engine(_) => t - ae.drag(),
                Control::TransverseForce { .. } => 0.0,
            };
            a3 = -(n_alpha + thrust_normal) / (m * ae.speed);
            a6 = n_alpha * (xg - ae.x_cp) / iv;
            b2 = -force / (m * ae.speed);
        }
    }
    Ok(RigidPitch::new([a3, -a6, a3, 0.0, 1.0, a6], [b1, b2])?)
}
