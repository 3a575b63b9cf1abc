//! The paper's vehicle in SI, for the tests and the benches: L1 = 4 m, L2 = 16 m (L = 20 m),
//! EI = 8.1997e10 N m², 1500 kg/m, kr = 3000 EI/L, ks = 3000 EI/L³; and the benches' 5-segment
//! vehicle with 4 joints and 6 point masses; the check that the root count certifies roots; the
//! paper's elastic model and pitch loop.
#![allow(dead_code)]
use flexlv_core::closed_loop::{ElasticModel, LoopConfig, NotchMode};
use flexlv_core::pitch::{Actuator, Biquad, Controller, RigidPitch};
use flexlv_core::vehicle::{Joint, PointMass, Segment, Vehicle, VehicleRitz};

/// Bending stiffness EI, N m².
pub const EI: f64 = 8.1997e10;
/// Mass per length, kg/m.
pub const M: f64 = 1500.0;
/// Length L, m.
pub const L: f64 = 20.0;

/// A joint of springs `kr` (N m/rad) and `ks` (N/m), without dashpots.
pub fn springs(kr: f64, ks: f64) -> Joint {
    Joint {
        kr,
        ks,
        cr: 0.0,
        cs: 0.0,
    }
}

/// Two segments made by `segment(length)`, the first `l1` m long, the joint's springs `krb`
/// EI/L and `ksb` EI/L³, and the point masses `masses`.
pub fn jointed(
    l1: f64,
    krb: f64,
    ksb: f64,
    segment: impl Fn(f64) -> Segment,
    masses: &[PointMass],
) -> Vehicle {
    Vehicle::new(
        &[segment(l1), segment(L - l1)],
        &[springs(krb * EI / L, ksb * EI / L.powi(3))],
        masses,
    )
    .unwrap()
}

/// The paper's vehicle (Bernoulli–Euler segments).
pub fn paper() -> Vehicle {
    jointed(4.0, 3000.0, 3000.0, |l| Segment::bernoulli(l, EI, M), &[])
}

/// The 5-segment vehicle of the benches (benches/bench_vehicle.py): 4 joints, 6 point masses;
/// its lowest root sits in ±6e-13 of round-off.
pub fn five_segment() -> Vehicle {
    let seg = |length, ei, mass_per_length| Segment::bernoulli(length, ei, mass_per_length);
    let pm = |x, mass, inertia| PointMass { x, mass, inertia };
    Vehicle::new(
        &[
            seg(3.0, 2e9, 300.0),
            seg(5.0, 6e9, 700.0),
            seg(6.0, 1.2e10, 1200.0),
            seg(8.0, 2.5e10, 2000.0),
            seg(6.0, 3e10, 2400.0),
        ],
        &[
            springs(5e8, 4e9),
            springs(9e8, 8e9),
            springs(2e9, 1.5e10),
            springs(4e9, 3e10),
        ],
        &[
            pm(0.8, 500.0, 40.0),
            pm(3.0, 300.0, 20.0),
            pm(8.0, 900.0, 90.0),
            pm(14.0, 1200.0, 150.0),
            pm(22.0, 1500.0, 200.0),
            pm(28.0, 3000.0, 600.0),
        ],
    )
    .unwrap()
}

/// Asserts that the Wittrick–Williams count certifies `roots` (ascending) of `v`: k roots below
/// `roots[k]·(1 − rel)`, k + 1 below `roots[k]·(1 + rel)`; `what` names the case in a failure.
pub fn assert_counted(v: &Vehicle, roots: &[f64], rel: f64, what: &str) {
    for (k, &x) in roots.iter().enumerate() {
        let below = v.count_below(x * (1.0 - rel)).unwrap();
        assert_eq!(below, k, "{what}: below root {k}");
        let above = v.count_below(x * (1.0 + rel)).unwrap();
        assert_eq!(above, k + 1, "{what}: above root {k}");
    }
}

/// The SI modal model of `v` (a vehicle of length [`L`]) under `p0_bar` EI/L² with `n` modes
/// (ζ = 0.005 each), IMU at 0.04 L, force at the tail.
pub fn elastic(v: &Vehicle, p0_bar: f64, n: usize) -> ElasticModel {
    let ritz = VehicleRitz::new(v, n).unwrap();
    v.elastic_model(
        &ritz,
        p0_bar * v.force_scale(),
        &vec![0.005; n],
        0.04 * L,
        L,
    )
    .unwrap()
}

/// The paper's pitch loop at 1 kHz without notch: PD for 5 rad/s at ζ = 0.7 on the default
/// rigid pitch, actuator τ = 5 ms (0.349 rad/s, 0.0873 rad), 2e5 N/rad, a 50 Hz roll-off, the
/// estimator's 20 Hz high-pass, a 2 Hz observer, one sample of delay.
pub fn paper_loop() -> LoopConfig {
    let rigid = RigidPitch::default();
    let fs = 1000.0;
    let q = std::f64::consts::FRAC_1_SQRT_2;
    LoopConfig {
        fs,
        rigid,
        actuator: Actuator::new(0.005, 0.349, 0.0873).unwrap(),
        controller: Controller::pd_for_bandwidth(&rigid, 5.0, 0.7).unwrap(),
        force_per_rad: 2.0e5,
        rolloff: Some(Biquad::lowpass(50.0, q, fs).unwrap()),
        notch: NotchMode::Off,
        channels: None,
        estimator_prefilter: Some(Biquad::highpass(20.0, q, fs).unwrap()),
        observer_hz: 2.0,
        delay_samples: 1,
        divergence_bound: 0.1,
        rate_substeps: 16,
    }
}
