//! The paper's vehicle in SI, for the tests and the benches: L1 = 4 m, L2 = 16 m (L = 20 m),
//! EI = 8.1997e10 N m², 1500 kg/m, kr = 3000 EI/L, ks = 3000 EI/L³.
#![allow(dead_code)]
use flexlv_core::vehicle::{Joint, PointMass, Segment, Vehicle};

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
