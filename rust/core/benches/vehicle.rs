//! criterion benches of the general vehicle, from scratch at N = 8: roots, modes, the Ritz model
//! and the critical thrust, for the paper's two-segment vehicle (L1 = 4 m, L2 = 16 m,
//! k̄r = k̄s = 3000) beside its jointed-beam path, and for a 5-segment vehicle with 4 joints and
//! 6 point masses.
use criterion::{criterion_group, criterion_main, Criterion};
use flexlv_core::stability::{critical_force, CriticalOptions};
use flexlv_core::vehicle::{Factorisation, Vehicle, VehicleRitz};
use std::hint::black_box;

#[path = "../tests/common/paper.rs"]
mod vehicles;
use vehicles::{five_segment, paper};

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
