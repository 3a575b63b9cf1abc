//! The flight plant (docs/theory.md §9) against independent results: the tail-wags-dog zero
//! (Eq. 9.11), the slosh frequency √(a/ℓ), the aerodynamic divergence (Eq. 9.13) and the rigid
//! short period of the existing Eq. 18 model, the existing loop's plant as the paper's preset,
//! the nulling blend, and the named input errors.

use flexlv_core::closed_loop::plant::{Airframe, ContinuousPlant};
use flexlv_core::flight::{
    flight_plant, loop_airframe, nulling_weights, rigid_pitch, Actuator, Aerodynamics, Control,
    Engine, FlightError, FlightPlant, FlightSetup, RigidBody, Sensor, SensorKind, SloshMode,
};
use flexlv_core::nalgebra::{Complex, DMatrix, DVector};
use flexlv_core::pitch::{Actuator as PitchActuator, FlightCondition, RigidPitch};
use flexlv_core::vehicle::{Segment, Vehicle, VehicleRitz};

#[path = "common/paper.rs"]
mod paper;
use paper::paper;

fn uniform(length: f64, mass: f64) -> Vehicle {
    Vehicle::new(&[Segment::bernoulli(length, 5e10, mass / length)], &[], &[]).unwrap()
}

/// The plant's pole in the upper half plane whose modulus is nearest `w`.
fn pole_near(p: &FlightPlant, w: f64) -> Complex<f64> {
    p.poles()
        .into_iter()
        .filter(|z| z.im > 0.0)
        .min_by(|x, y| (x.norm() - w).abs().total_cmp(&(y.norm() - w).abs()))
        .unwrap()
}

fn attitude(x: f64) -> Sensor {
    Sensor::new(SensorKind::Attitude, x, 1.0, None).unwrap()
}

fn rate(x: f64) -> Sensor {
    Sensor::new(SensorKind::Rate, x, 1.0, None).unwrap()
}

fn setup<'a>(thrust: f64, control: Control, sensors: &'a [Sensor]) -> FlightSetup<'a> {
    FlightSetup {
        thrust,
        control,
        actuator: Actuator::Ideal,
        slosh: &[],
        aero: None,
        sensors,
        damping: &[],
    }
}

fn jw(w: f64) -> Complex<f64> {
    Complex::new(0.0, w)
}

#[test]
fn tail_wags_dog_zeros_at_the_formula() {
    // Eq. 9.11: rigid vehicle in vacuum; the actuator adds poles only, so the zeros of θ/u are
    // those of θ/δ
    let v = uniform(30.0, 30_000.0);
    let rb = RigidBody::of(&v);
    let (t, me, le, ie) = (4.0e5, 600.0, 0.8, 150.0);
    let engine = Engine::new(29.0, me, le, ie).unwrap();
    let s = [attitude(10.0)];
    let mut st = setup(t, Control::Engine(engine), &s);
    st.actuator = Actuator::SecondOrder {
        omega: 300.0,
        zeta: 0.7,
    };
    let p = flight_plant(&v, None, &st).unwrap();
    let lg = 29.0 - rb.x_cg;
    let ig = ie + me * le * le;
    let wz = (t * lg / (me * le * lg + ig)).sqrt();
    let at = |w: f64| p.transfer(jw(w)).unwrap()[0];
    let scale = at(0.5 * wz).norm();
    assert!(at(wz).norm() < 1e-9 * scale, "{} vs {scale}", at(wz).norm());
    // the sign of the (real) response flips across the zero: the engine's swing wins above it
    let (below, above) = (at(wz * 0.99), at(wz * 1.01));
    assert!(below.re * above.re < 0.0, "{below} {above}");
    // without the reaction there is no finite zero: |G| falls as 1/ω² through ωz
    let st0 = FlightSetup {
        control: Control::Engine(Engine::new(29.0, 0.0, 0.0, 0.0).unwrap()),
        ..st
    };
    let p0 = flight_plant(&v, None, &st0).unwrap();
    let g0 = p0.transfer(jw(wz)).unwrap()[0].norm();
    let expect = t * lg / (rb.inertia * wz * wz);
    let act = 300.0f64.powi(2) / Complex::new(300.0f64.powi(2) - wz * wz, 2.0 * 0.7 * 300.0 * wz);
    assert!((g0 - expect * act.norm()).abs() < 1e-9 * g0);
}

#[test]
fn slosh_pole_at_the_pendulum_frequency() {
    // 10 kg on a 30 t vehicle: the coupled pole within 0.2 % of √(a/ℓ)
    let v = uniform(30.0, 30_000.0);
    let slosh = [SloshMode::new(12.0, 10.0, 0.6, 0.0, None).unwrap()];
    let s = [attitude(10.0), rate(10.0)];
    let t = 4.5e5;
    let st = FlightSetup {
        slosh: &slosh,
        ..setup(
            t,
            Control::Engine(Engine::new(30.0, 0.0, 0.0, 0.0).unwrap()),
            &s,
        )
    };
    let p = flight_plant(&v, None, &st).unwrap();
    let a = t / (30_000.0 + 10.0);
    assert!((p.axial_acceleration - a).abs() < 1e-12 * a);
    let w = (a / 0.6).sqrt();
    let pole = pole_near(&p, w);
    assert!((pole.norm() - w).abs() < 2e-3 * w, "{pole} vs {w}");
    assert!(pole.re.abs() < 1e-9 * w, "undamped pendulum: {pole}");
    // with damping the pole moves into the left half plane at about ζ·ω
    let slosh = [SloshMode::new(12.0, 10.0, 0.6, 0.05, None).unwrap()];
    let p = flight_plant(
        &v,
        None,
        &FlightSetup {
            slosh: &slosh,
            ..st
        },
    )
    .unwrap();
    let pole = pole_near(&p, w);
    assert!((-pole.re / pole.norm() - 0.05).abs() < 2e-3, "{pole}");
}

#[test]
fn aerodynamic_divergence_at_the_formula_and_as_eq18() {
    let v = uniform(30.0, 30_000.0);
    let rb = RigidBody::of(&v);
    let (q, s_ref, cn, x_cp) = (3.0e4, 3.0, 2.5, 8.0);
    let s = [attitude(10.0)];
    let expect = (q * s_ref * cn * (rb.x_cg - x_cp) / rb.inertia).sqrt();
    // high speed, with the engine's thrust on the drift: Eq. 9.13
    let aero = Aerodynamics::new(q, 1e5, s_ref, cn, x_cp, 0.3).unwrap();
    let st = FlightSetup {
        aero: Some(aero),
        ..setup(
            5e5,
            Control::Engine(Engine::new(30.0, 0.0, 0.0, 0.0).unwrap()),
            &s,
        )
    };
    let p = flight_plant(&v, None, &st).unwrap();
    let top = p.poles().into_iter().map(|z| z.re).fold(f64::MIN, f64::max);
    assert!((top - expect).abs() < 1e-3 * expect, "{top} vs {expect}");
    // at a finite speed the rigid short period equals the existing Eq. 18 model of the same
    // flight condition (pitch damping 0; the paper's control force, no thrust on the drift)
    let speed = 400.0;
    let fc = FlightCondition {
        mass_per_length: 1000.0,
        length: 30.0,
        speed,
        dynamic_pressure: q,
        reference_area: s_ref,
        cn_alpha: cn,
        cp_ahead_of_cg: rb.x_cg - x_cp,
        pitch_damping: 0.0,
        control_force_per_rad: 1e5,
        control_arm: 15.0,
    };
    let eq18 = RigidPitch::from_flight(&fc).unwrap().short_period_roots();
    let st = FlightSetup {
        aero: Some(Aerodynamics::new(q, speed, s_ref, cn, x_cp, 0.0).unwrap()),
        ..setup(
            5e5,
            Control::TransverseForce {
                x: 30.0,
                force_per_rad: 1e5,
            },
            &s,
        )
    };
    let p = flight_plant(&v, None, &st).unwrap();
    let mut re: Vec<f64> = p.poles().into_iter().map(|z| z.re).collect();
    re.sort_by(f64::total_cmp);
    let mut e18 = [eq18[0].0, eq18[1].0];
    e18.sort_by(f64::total_cmp);
    assert!(
        (re[re.len() - 1] - e18[1]).abs() < 1e-9 * e18[1],
        "{re:?} {e18:?}"
    );
    assert!((re[0] - e18[0]).abs() < 1e-9 * e18[1], "{re:?} {e18:?}");
}

/// `C(sI − A)⁻¹B` of the existing loop's plant.
fn existing_transfer(p: &ContinuousPlant, s: Complex<f64>) -> [Complex<f64>; 2] {
    let n = p.dim();
    let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
        (if i == j { s } else { Complex::new(0.0, 0.0) }) - Complex::new(p.a[(i, j)], 0.0)
    });
    let x = m
        .lu()
        .solve(&DVector::from_fn(n, |i, _| Complex::new(p.b[i], 0.0)))
        .unwrap();
    let dot = |c: &[f64]| (0..n).fold(Complex::new(0.0, 0.0), |a, j| a + x[j] * c[j]);
    [dot(&p.c_theta), dot(&p.c_rate)]
}

#[test]
fn the_papers_preset_is_the_existing_loop_plant() {
    // no engine, slosh or aero, the transverse force k·δ at the tail, first-order actuator:
    // the flight plant's attitude and rate are the existing plant's θT and θ̇T (Eq. 16–18 in
    // vacuum, b1 = k·l/I), at any thrust below the critical one
    let v = paper();
    let ritz = VehicleRitz::new(&v, 8).unwrap();
    let rb = RigidBody::of(&v);
    let (k, tau, x_imu) = (2.0e5, 0.005, 0.8);
    let zeta = [0.005; 8];
    for thrust in [0.0, 2.0e6, 2.0e7] {
        let s = [attitude(x_imu), rate(x_imu)];
        let st = FlightSetup {
            actuator: Actuator::FirstOrder { tau },
            damping: &zeta,
            ..setup(
                thrust,
                Control::TransverseForce {
                    x: 20.0,
                    force_per_rad: k,
                },
                &s,
            )
        };
        let p = flight_plant(&v, Some(&ritz), &st).unwrap();
        assert_eq!(p.outputs, ["attitude", "rate"]);
        let b1 = k * (20.0 - rb.x_cg) / rb.inertia;
        let rigid = RigidPitch::new([0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [b1, 0.0]).unwrap();
        let el = v.elastic_model(&ritz, thrust, &zeta, x_imu, 20.0).unwrap();
        let old = ContinuousPlant::new(
            &PitchActuator::new(tau, f64::INFINITY, f64::INFINITY).unwrap(),
            &Airframe::paper(&rigid, k, Some(&el)).unwrap(),
        )
        .unwrap();
        for w in [0.3, 3.0, 30.0, 300.0, 411.0, 1500.0, 6000.0] {
            let new = p.transfer(jw(w)).unwrap();
            let ref_ = existing_transfer(&old, jw(w));
            for (a, b) in new.iter().zip(&ref_) {
                assert!(
                    (a - b).norm() < 1e-9 * b.norm(),
                    "T = {thrust}, w = {w}: {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn nulling_blend_removes_the_mode_from_the_output() {
    // without thrust the plant's modes are the vehicle's: the blend that nulls mode 1's slope
    // leaves mode 1 no residue in the blended attitude; the engine's reaction drives the modes
    let v = paper();
    let ritz = VehicleRitz::new(&v, 6).unwrap();
    let (x1, x2) = (2.0, 9.0);
    let slope = |x: f64| ritz.modes.value(0, x / 20.0, 1);
    let w = nulling_weights(&[slope(x1), slope(x2)]).unwrap();
    assert!((w[0] + w[1] - 1.0).abs() < 1e-14);
    let zeta = [0.01; 6];
    let engine = Engine::new(19.0, 300.0, 0.5, 40.0).unwrap();
    let residue = |sensors: &[Sensor]| -> f64 {
        let st = FlightSetup {
            actuator: Actuator::SecondOrder {
                omega: 2000.0,
                zeta: 0.7,
            },
            damping: &zeta,
            ..setup(0.0, Control::Engine(engine), sensors)
        };
        let p = flight_plant(&v, Some(&ritz), &st).unwrap();
        let w1 = ritz.modes.lam[0].powi(2) / v.time_scale();
        let pole = p
            .poles()
            .into_iter()
            .filter(|z| z.im > 0.0)
            .min_by(|a, b| (a.im - w1).abs().total_cmp(&(b.im - w1).abs()))
            .unwrap();
        let eps = pole * 1e-7;
        (p.transfer(pole + eps).unwrap()[0] * eps).norm()
    };
    let blended = [
        Sensor::new(SensorKind::Attitude, x1, w[0], Some(0)).unwrap(),
        Sensor::new(SensorKind::Attitude, x2, w[1], Some(1)).unwrap(),
    ];
    let (r1, r2, rb) = (
        residue(&[attitude(x1)]),
        residue(&[attitude(x2)]),
        residue(&blended),
    );
    assert!(r1 > 0.0 && r2 > 0.0);
    assert!(rb < 1e-6 * r1.min(r2), "{rb} vs {r1}, {r2}");
    assert!(nulling_weights(&[0.3, 0.3]).is_err());
    assert!(nulling_weights(&[0.3]).is_err());
}

#[test]
fn inputs_out_of_range_are_named() {
    let v = uniform(30.0, 30_000.0);
    let msg = |e: FlightError| e.to_string();
    assert!(Engine::new(10.0, -1.0, 0.0, 0.0)
        .unwrap_err()
        .to_string()
        .starts_with("engine.mass = -1"));
    assert!(SloshMode::new(1.0, 5.0, 0.0, 0.0, Some(2))
        .unwrap_err()
        .to_string()
        .starts_with("slosh[2].length = 0"));
    assert!(Aerodynamics::new(1e4, 0.0, 1.0, 2.0, 5.0, 0.0)
        .unwrap_err()
        .to_string()
        .contains("speed > 0 when dynamic_pressure > 0"));
    let s = [attitude(40.0)];
    let e = flight_plant(
        &v,
        None,
        &setup(
            1e5,
            Control::Engine(Engine::new(30.0, 0.0, 0.0, 0.0).unwrap()),
            &s,
        ),
    )
    .unwrap_err();
    assert!(msg(e).starts_with("sensors[0].x = 40"));
    let s = [attitude(4.0)];
    let heavy = Control::Engine(Engine::new(30.0, 500.0, 1.0, 0.0).unwrap());
    let e = flight_plant(&v, None, &setup(1e5, heavy, &s)).unwrap_err();
    assert!(msg(e).contains("second-order actuator"));
    let e = flight_plant(&v, None, &setup(-1.0, heavy, &s)).unwrap_err();
    assert!(msg(e).starts_with("plant.thrust = -1"));
    let s = [
        Sensor::new(SensorKind::Rate, 4.0, 1.0, None).unwrap(),
        Sensor::new(SensorKind::Rate, 5.0, -1.0, None).unwrap(),
    ];
    let light = Control::Engine(Engine::new(30.0, 0.0, 0.0, 0.0).unwrap());
    let e = flight_plant(&v, None, &setup(1e5, light, &s)).unwrap_err();
    assert!(msg(e).contains("must not sum to zero"));
}

fn second_order_loop_actuator(frequency_hz: f64, damping: f64) -> PitchActuator {
    PitchActuator::with_dynamics(
        flexlv_core::pitch::ActuatorDynamics::SecondOrder {
            frequency_hz,
            damping,
        },
        f64::INFINITY,
        f64::INFINITY,
    )
    .unwrap()
}

#[test]
fn the_loop_airframe_behind_the_loop_actuator_is_the_flight_plant() {
    // Eq. 9.21-9.22: the loop's second-order actuator in front of the airframe (which takes δ
    // and δ̈) gives the flight plant with the same actuator, matrix for matrix
    let v = paper();
    let ritz = VehicleRitz::new(&v, 4).unwrap();
    let s = [attitude(3.0), rate(3.0), rate(6.0)];
    let (f, z) = (8.0, 0.6);
    let mut st = setup(
        3.0e5,
        Control::Engine(Engine::new(19.5, 200.0, 0.4, 80.0).unwrap()),
        &s,
    );
    st.actuator = Actuator::SecondOrder {
        omega: 2.0 * std::f64::consts::PI * f,
        zeta: z,
    };
    st.damping = &[0.01, 0.01, 0.02, 0.02];
    let sl = [SloshMode::new(8.0, 500.0, 0.5, 0.02, None).unwrap()];
    st.slosh = &sl;
    let fp = flight_plant(&v, Some(&ritz), &st).unwrap();
    let af = loop_airframe(&v, Some(&ritz), &st).unwrap();
    let p = ContinuousPlant::new(&second_order_loop_actuator(f, z), &af).unwrap();
    // in vacuum the drift z and its rate drive nothing (the slosh mass taken relative to the
    // drift): left out of the loop's airframe
    assert_eq!(p.dim(), fp.dim() - 2);
    let n = p.dim();
    for w in [0.05, 0.7, 3.0, 20.0, 150.0, 900.0] {
        let sj = jw(w);
        let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
            let d = if i == j { sj } else { Complex::new(0.0, 0.0) };
            d - Complex::new(p.a[(i, j)], 0.0)
        });
        let rhs = DVector::<Complex<f64>>::from_fn(n, |i, _| Complex::new(p.b[i], 0.0));
        let x = m.lu().solve(&rhs).unwrap();
        let out = |c: &[f64]| (0..n).fold(Complex::new(0.0, 0.0), |acc, j| acc + x[j] * c[j]);
        let want = fp.transfer(sj).unwrap();
        for (got, want) in [(out(&p.c_theta), want[0]), (out(&p.c_rate), want[1])] {
            assert!(
                (got - want).norm() <= 1e-8 * want.norm(),
                "w = {w}: {got} vs {want}"
            );
        }
    }
    // the monitors: θ − θT is the bending slope the attitude sensor sees
    // the modes assessed: the 4 bending modes under the thrust, then the slosh pendulum at
    // √(a/ℓ) with its damping (Eq. 9.23)
    assert_eq!(af.modes.len(), 5);
    assert!(af.modes[..4].windows(2).all(|w| w[0].0 <= w[1].0));
    let f_slosh = (fp.axial_acceleration / 0.5).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((af.modes[4].0 - f_slosh).abs() <= 1e-12 * f_slosh);
    assert_eq!(af.modes[4].1, 0.02);
    // the engine's reaction needs δ̈: a first-order actuator is refused, naming the actuator
    let first = PitchActuator::with_dynamics(
        flexlv_core::pitch::ActuatorDynamics::FirstOrder { tau: 0.01 },
        1.0,
        1.0,
    )
    .unwrap();
    let err = ContinuousPlant::new(&first, &af).unwrap_err().to_string();
    assert!(
        err.contains("actuator") && err.contains("second-order"),
        "{err}"
    );
    // the loop needs both kinds of sensor
    let only = [attitude(3.0)];
    let st1 = FlightSetup {
        sensors: &only,
        ..st
    };
    let err = loop_airframe(&v, Some(&ritz), &st1)
        .unwrap_err()
        .to_string();
    assert!(err.contains("rate sensor"), "{err}");
}

#[test]
fn the_rigid_pitch_of_the_flight_point() {
    // Eq. 9.24: at lift-off only the thrust moment T·l_g/I_v; at speed the short period of the
    // aerodynamics, its unstable root the divergence of Eq. 9.13 as the speed grows
    let v = paper();
    let rb = RigidBody::of(&v);
    let s = [attitude(3.0), rate(3.0)];
    let st = setup(
        3.0e5,
        Control::Engine(Engine::new(19.5, 0.0, 0.0, 0.0).unwrap()),
        &s,
    );
    let r = rigid_pitch(&v, &st).unwrap();
    assert!((r.b[0] - 3.0e5 * (19.5 - rb.x_cg) / rb.inertia).abs() < 1e-12 * r.b[0]);
    assert_eq!(r.a, [0.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    assert_eq!(r.b[1], 0.0);
    let zero = FlightSetup { thrust: 0.0, ..st };
    assert!(rigid_pitch(&v, &zero)
        .unwrap_err()
        .to_string()
        .contains("thrust"));
    let aero = Aerodynamics::new(2e4, 1.0e5, 1.5, 3.0, 4.0, 0.0).unwrap();
    let sa = FlightSetup {
        aero: Some(aero),
        ..st
    };
    let r = rigid_pitch(&v, &sa).unwrap();
    let n_alpha = 2e4 * 1.5 * 3.0;
    let a6 = n_alpha * (rb.x_cg - 4.0) / rb.inertia;
    assert!((r.a[5] - a6).abs() < 1e-12 * a6);
    // a3 -> 0 at high speed: the roots of s² − a3 s − a6 tend to ±√a6 (Eq. 9.13)
    let a3 = r.a[2];
    let root = 0.5 * (a3 + (a3 * a3 + 4.0 * a6).sqrt());
    assert!(
        (root / a6.sqrt() - 1.0).abs() < 1e-3,
        "{root} {}",
        a6.sqrt()
    );
}
