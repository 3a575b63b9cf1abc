//! Timoshenko segments on the vehicle (docs/theory.md §13): the exact modes against the
//! quadrature of their own Ritz matrices, the Bernoulli–Euler limit, and the trends.
use flexlv_core::stability::RitzMatrices;
use flexlv_core::vehicle::{PointMass, Segment, Vehicle, VehicleRitz};

#[path = "common/paper.rs"]
mod paper;

fn seg(length: f64, ei: f64, m: f64, kga: f64, rho_i: f64) -> Segment {
    Segment {
        shear_stiffness: kga,
        rotary_inertia: rho_i,
        ..Segment::bernoulli(length, ei, m)
    }
}

/// The paper's vehicle (L = 20 m) with shear stiffness κGA and rotary inertia ρI on both segments.
fn paper(kga: f64, rho_i: f64, masses: &[PointMass]) -> Vehicle {
    let (ei, m) = (paper::EI, paper::M);
    paper::jointed(4.0, 3000.0, 3000.0, |l| seg(l, ei, m, kga, rho_i), masses)
}

/// Shear parameter EI/(κGA·L²) = 0.01 and radius of gyration 0.1·L: a thick vehicle.
fn thick() -> (f64, f64) {
    let (ei, m, l) = (8.1997e10, 1500.0, 20.0);
    (ei / (0.01 * l * l), m * (0.1 * l).powi(2))
}

/// The modes from the root search are orthonormal in the mass M (with ρI and the point
/// masses' inertia on ψ) and diagonalise K0 (bending, shear, joints) to ω̄ᵢ²: both computed by
/// quadrature, independently of the search — above the cut-off too.
#[test]
fn modes_are_orthonormal_and_diagonalise_k0() {
    let (kga, rho_i) = thick();
    let pm = [
        PointMass {
            x: 7.3,
            mass: 5000.0,
            inertia: 2e4,
        },
        PointMass {
            x: 20.0,
            mass: 3000.0,
            inertia: 1e4,
        },
    ];
    let v = paper(kga, rho_i, &pm);
    let r = VehicleRitz::new(&v, 14).unwrap();
    let w = r.natural_frequencies();
    // cut-off ω̄_c² = s/j = (κGA L²/EI_ref)/(ρI/(m L²))
    let cutoff = (kga * 400.0 / 8.1997e10) / (rho_i / (1500.0 * 400.0));
    assert!(
        w[13] > cutoff.sqrt(),
        "{} vs cut-off {}",
        w[13],
        cutoff.sqrt()
    );
    for i in 0..14 {
        for j in 0..14 {
            let m = r.m[(i, j)];
            let k = r.k0[(i, j)];
            let (me, ke) = if i == j {
                (1.0, w[i] * w[i])
            } else {
                (0.0, 0.0)
            };
            assert!((m - me).abs() < 1e-9, "M[{i},{j}] = {m}");
            assert!(
                (k - ke).abs() < 1e-9 * w[i.max(j)].powi(2),
                "K0[{i},{j}] = {k} vs {ke}"
            );
        }
    }
}

/// κGA → ∞, ρI → 0 on the Timoshenko path gives today's Bernoulli–Euler roots and matrices.
#[test]
fn bernoulli_limit() {
    let b = paper(f64::INFINITY, 0.0, &[]);
    let rb = VehicleRitz::new(&b, 8).unwrap();
    let (ei, m, l) = (8.1997e10, 1500.0, 20.0);
    let t = paper(1e14 * ei / (l * l), 1e-16 * m * l * l, &[]);
    let rt = VehicleRitz::new(&t, 8).unwrap();
    for (x, y) in rt.modes.lam.iter().zip(&rb.modes.lam) {
        assert!((x - y).abs() < 1e-11 * y, "{x} vs {y}");
    }
    for i in 0..8 {
        let s = (rt.modes.value(i, 0.0, 0) * rb.modes.value(i, 0.0, 0)).signum();
        for j in 0..8 {
            let sj = (rt.modes.value(j, 0.0, 0) * rb.modes.value(j, 0.0, 0)).signum();
            for (a, c, name) in [(&rt.g, &rb.g, "G"), (&rt.f, &rb.f, "F")] {
                assert!(
                    (s * sj * a[(i, j)] - c[(i, j)]).abs() < 1e-7 * (1.0 + c[(i, j)].abs()),
                    "{name}[{i},{j}]: {} vs {}",
                    a[(i, j)],
                    c[(i, j)]
                );
            }
        }
    }
    let pt = t.critical_thrust(&rt, 8, None, 500.0, 1e-10).unwrap();
    let pb = b.critical_thrust(&rb, 8, None, 500.0, 1e-10).unwrap();
    assert!(
        (pt.p0_bar - pb.p0_bar).abs() < 1e-7 * pb.p0_bar,
        "{} vs {}",
        pt.p0_bar,
        pb.p0_bar
    );
}

/// Shear deformation and rotary inertia each lower every frequency (Rayleigh: more
/// compliance, more inertia), and the Rayleigh beam (ρI only, rigid in shear) lies between.
#[test]
fn shear_and_rotary_inertia_lower_the_frequencies() {
    let (kga, rho_i) = thick();
    let base = paper(f64::INFINITY, 0.0, &[]).roots(10).unwrap();
    let shear = paper(kga, 0.0, &[]).roots(10).unwrap();
    let rayleigh = paper(f64::INFINITY, rho_i, &[]).roots(10).unwrap();
    let both = paper(kga, rho_i, &[]).roots(10).unwrap();
    for i in 0..10 {
        assert!(shear[i] < base[i] && rayleigh[i] < base[i], "mode {i}");
        assert!(both[i] < shear[i] && both[i] < rayleigh[i], "mode {i}");
    }
    // the effect grows with the mode number (shorter waves feel the shear more)
    assert!(base[9] / both[9] > base[0] / both[0]);
}

/// A point mass very close to the nose cuts a short Timoshenko piece (transfer-matrix form):
/// the frequencies move continuously, linearly in the distance, as it approaches the end.
#[test]
fn a_mass_near_the_nose_moves_the_frequencies_continuously() {
    let (kga, rho_i) = thick();
    let at = |x: f64| {
        paper(
            kga,
            rho_i,
            &[PointMass {
                x,
                mass: 2000.0,
                inertia: 500.0,
            }],
        )
        .roots(8)
        .unwrap()
    };
    let exact = at(0.0);
    for d in [1e-2, 1e-3, 1e-4] {
        let r = at(d * 20.0);
        for i in 0..8 {
            let rel = (r[i] - exact[i]).abs() / exact[i];
            assert!(rel < 50.0 * d, "d {d}, mode {i}: {rel}");
        }
    }
}
