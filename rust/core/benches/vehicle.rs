//! criterion benches of the general vehicle, from scratch at N = 8: roots, modes, the Ritz model
//! and the critical thrust, for the paper's two-segment vehicle (L1 = 4 m, L2 = 16 m,
//! k̄r = k̄s = 3000) beside its jointed-beam path, and for a 5-segment vehicle with 4 joints and
//! 6 point masses.
use criterion::{criterion_group, criterion_main, Criterion};
use flexlv_core::stability::{critical_force, CriticalOptions};
use flexlv_core::vehicle::{Factorisation, Joint, PointMass, Segment, Vehicle, VehicleRitz};
use std::hint::black_box;

fn seg(length: f64, ei: f64, mass_per_length: f64) -> Segment {
    Segment {
        length,
        ei,
        mass_per_length,
        shear_stiffness: f64::INFINITY,
        rotary_inertia: 0.0,
    }
}

fn joint(kr: f64, ks: f64) -> Joint {
    Joint {
        kr,
        ks,
        cr: 0.0,
        cs: 0.0,
    }
}

fn pm(x: f64, mass: f64, inertia: f64) -> PointMass {
    PointMass { x, mass, inertia }
}

/// The paper's vehicle in SI (as `flexlv.Vehicle.paper_example()`).
fn paper() -> Vehicle {
    let (ei, m, l) = (8.1997e10, 1500.0, 20.0);
    Vehicle::new(
        &[seg(4.0, ei, m), seg(16.0, ei, m)],
        &[joint(3000.0 * ei / l, 3000.0 * ei / l.powi(3))],
        &[],
    )
    .unwrap()
}

/// The 5-segment vehicle of benches/bench_vehicle.py.
fn five_segment() -> Vehicle {
    Vehicle::new(
        &[
            seg(3.0, 2e9, 300.0),
            seg(5.0, 6e9, 700.0),
            seg(6.0, 1.2e10, 1200.0),
            seg(8.0, 2.5e10, 2000.0),
            seg(6.0, 3e10, 2400.0),
        ],
        &[
            joint(5e8, 4e9),
            joint(9e8, 8e9),
            joint(2e9, 1.5e10),
            joint(4e9, 3e10),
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

fn vehicle(c: &mut Criterion) {
    let n = 8;
    let mut g = c.benchmark_group("vehicle");
    for (name, v) in [("paper", paper()), ("five_segment", five_segment())] {
        g.bench_function(format!("{name}/roots"), |b| {
            b.iter(|| black_box(v.roots(n).unwrap()))
        });
        g.bench_function(format!("{name}/modes"), |b| {
            b.iter(|| black_box(v.modes(n).unwrap()))
        });
        g.bench_function(format!("{name}/ritz"), |b| {
            b.iter(|| black_box(VehicleRitz::new(&v, n).unwrap()))
        });
        let r = VehicleRitz::new(&v, n).unwrap();
        g.bench_function(format!("{name}/critical_thrust"), |b| {
            b.iter(|| black_box(v.critical_thrust(&r, 4, None, 2000.0, 1e-6).unwrap()))
        });
        g.bench_function(format!("{name}/from_scratch"), |b| {
            b.iter(|| {
                let r = VehicleRitz::new(&v, n).unwrap();
                black_box(v.critical_thrust(&r, 4, None, 2000.0, 1e-6).unwrap())
            })
        });
    }
    let beam = Vehicle::jointed_beam(0.2, 3000.0, 3000.0).unwrap();
    let opts = CriticalOptions::default();
    g.bench_function("paper_beam/roots", |b| {
        b.iter(|| black_box(beam.roots(n).unwrap()))
    });
    g.bench_function("paper_beam/from_scratch", |b| {
        b.iter(|| {
            let m = VehicleRitz::new(&beam, n).unwrap();
            black_box(critical_force(&m, &opts).unwrap())
        })
    });
    g.finish();
}

/// The roots by the block-tridiagonal elimination beside the dense LBLᵀ reference, at the same
/// load: the paper's vehicle and the 5-segment one at N = 8, the paper's at N = 32.
fn factorisation(c: &mut Criterion) {
    let mut g = c.benchmark_group("factorisation");
    for (name, v, n) in [
        ("paper", paper(), 8usize),
        ("five_segment", five_segment(), 8),
        ("paper_n32", paper(), 32),
    ] {
        for (method, label) in [
            (Factorisation::BlockTridiagonal, "block"),
            (Factorisation::DenseLblt, "dense"),
        ] {
            g.bench_function(format!("{name}/roots_{label}"), |b| {
                b.iter(|| black_box(v.roots_by(n, method).unwrap()))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, vehicle, factorisation);
criterion_main!(benches);
