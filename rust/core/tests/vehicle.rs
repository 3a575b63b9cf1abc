//! The vehicle in SI against the paper's non-dimensional beam (its preset), limiting cases, and
//! the mode properties.
use flexlv_core::stability::{critical_force, CriticalOptions, Kind};
use flexlv_core::vehicle::{Joint, PointMass, Segment, Vehicle, VehicleRitz};

#[path = "common/paper.rs"]
mod paper;
use paper::springs as joint;

fn seg(length: f64, ei: f64, m: f64) -> Segment {
    Segment::bernoulli(length, ei, m)
}

/// The paper's vehicle in SI: L1 = l1·L, kr = `krb` EI/L, ks = `ksb` EI/L³.
fn paper(l1: f64, krb: f64, ksb: f64) -> Vehicle {
    paper::jointed(
        l1 * paper::L,
        krb,
        ksb,
        |l| seg(l, paper::EI, paper::M),
        &[],
    )
}

/// M, K0, G and F of `a` equal those of `b` to `tol` (relative to the larger diagonal entry,
/// at least 1) once each mode i of `a` is multiplied by `sign[i]`; `context` ends the messages.
fn assert_same_matrices(a: &VehicleRitz, b: &VehicleRitz, sign: &[f64], tol: f64, context: &str) {
    let n = sign.len();
    for i in 0..n {
        for j in 0..n {
            for (x, y, name) in [
                (&a.m, &b.m, "M"),
                (&a.k0, &b.k0, "K0"),
                (&a.g, &b.g, "G"),
                (&a.f, &b.f, "F"),
            ] {
                let scale = y[(i, i)].abs().max(y[(j, j)].abs()).max(1.0);
                assert!(
                    (sign[i] * sign[j] * x[(i, j)] - y[(i, j)]).abs() < tol * scale,
                    "{name}[{i},{j}] {} vs {}{context}",
                    x[(i, j)],
                    y[(i, j)]
                );
            }
        }
    }
}

/// Every value of `r` within `tol` (relative) of the same entry of `want`.
fn assert_near(r: &[f64], want: &[f64], tol: f64) {
    assert_eq!(r.len(), want.len());
    for (x, y) in r.iter().zip(want) {
        assert!(rel(*x, *y) < tol, "{x} vs {y}");
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn the_si_vehicle_matches_the_non_dimensional_beam() {
    for &(l1, kr, ks) in &[
        (0.2, 3000.0, 3000.0),
        (0.6, 1.0, 100.0),
        (0.5, 1e-2, 1e8),
        (0.8, 200.0, 600.0),
    ] {
        let v = paper(l1, kr, ks);
        let b = Vehicle::jointed_beam(l1, kr, ks).unwrap();
        let rv = v.roots(12).unwrap();
        let rb = b.roots(12).unwrap();
        for (x, y) in rv.iter().zip(&rb) {
            assert!(rel(*x, *y) < 1e-12, "roots {x} vs {y} at ({l1},{kr},{ks})");
        }
        let mv = VehicleRitz::new(&v, 8).unwrap();
        let mb = VehicleRitz::new(&b, 8).unwrap();
        // the sign of a mode is a convention (ambiguous for a symmetric beam): align on the shapes
        let sgn: Vec<f64> = (0..8)
            .map(|i| {
                let dot: f64 = (0..=20)
                    .map(|k| {
                        mv.modes.value(i, k as f64 / 20.0, 0)
                            * mb.modes.value(i, k as f64 / 20.0, 0)
                    })
                    .sum();
                dot.signum()
            })
            .collect();
        let at = format!(" at ({l1},{kr},{ks})");
        assert_same_matrices(&mv, &mb, &sgn, 1e-9, &at);
        let cv = v.critical_thrust(&mv, 4, None, 2000.0, 1e-12).unwrap();
        let opts = CriticalOptions {
            rel_tol: 1e-12,
            ..CriticalOptions::default()
        };
        match critical_force(&mb, &opts) {
            Ok(cb) => {
                assert!(
                    rel(cv.p0_bar, cb.p0) < 1e-9,
                    "P0cr {} vs {}",
                    cv.p0_bar,
                    cb.p0
                );
                assert_eq!(cv.modes, cb.modes);
                assert!(rel(cv.thrust, cb.p0 * 8.1997e10 / 400.0) < 1e-9);
            }
            Err(_) => assert_eq!(cv.kind, Kind::None),
        }
    }
}

#[test]
fn equal_segments_with_a_rigid_joint_are_one_segment() {
    let (ei, m) = (2e10, 800.0);
    let one = Vehicle::new(&[seg(12.0, ei, m)], &[], &[]).unwrap();
    let two = Vehicle::new(
        &[seg(5.0, ei, m), seg(7.0, ei, m)],
        &[joint(f64::INFINITY, f64::INFINITY)],
        &[],
    )
    .unwrap();
    let uniform = [
        4.730040744862704,
        7.853204624095838,
        10.995607838001671,
        14.137165491257464,
    ];
    let (r1, r2) = (one.roots(4).unwrap(), two.roots(4).unwrap());
    assert_near(&r1, &uniform, 1e-13);
    assert_near(&r2, &uniform, 1e-13);
    // rigid in shear only, with a huge rotational spring: tends to the same
    let mixed = Vehicle::new(
        &[seg(5.0, ei, m), seg(7.0, ei, m)],
        &[joint(1e12 * ei / 12.0, f64::INFINITY)],
        &[],
    )
    .unwrap();
    let r3 = mixed.roots(4).unwrap();
    assert_near(&r3, &uniform, 1e-10);
}

fn random_vehicle(seed: u64) -> Vehicle {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / ((1u64 << 53) as f64)
    };
    let ns = 3 + (next() * 4.0) as usize;
    let segs: Vec<Segment> = (0..ns)
        .map(|_| {
            seg(
                10f64.powf(next() * 1.5),
                1e9 * 10f64.powf(next() * 3.0),
                100.0 * 10f64.powf(next() * 3.0),
            )
        })
        .collect();
    let l: f64 = segs.iter().map(|s| s.length).sum();
    let ei = segs[0].ei;
    let joints: Vec<Joint> = (0..ns - 1)
        .map(|_| {
            joint(
                ei / l * 10f64.powf(1.0 + next() * 4.0),
                ei / l.powi(3) * 10f64.powf(1.0 + next() * 4.0),
            )
        })
        .collect();
    let mtot: f64 = segs.iter().map(|s| s.length * s.mass_per_length).sum();
    let npm = (next() * 5.0) as usize;
    let pms: Vec<PointMass> = (0..npm)
        .map(|k| PointMass {
            x: l * (k as f64 + 0.1 + 0.8 * next()) / npm as f64,
            mass: mtot * 0.2 * next() + 1.0,
            inertia: mtot * l * l * 1e-3 * next(),
        })
        .collect();
    // a point mass too close to a segment end is refused: drop those
    let all = Vehicle::new(&segs, &joints, &[]).unwrap();
    let ok: Vec<PointMass> = pms
        .into_iter()
        .filter(|p| Vehicle::new(&segs, &joints, &[*p]).is_ok())
        .collect();
    let _ = all;
    Vehicle::new(&segs, &joints, &ok).unwrap()
}

#[test]
fn random_vehicles_have_orthonormal_modes_and_consistent_counts() {
    let (mut worst_m, mut worst_k) = (0.0f64, 0.0f64);
    for seed in 0..40 {
        let v = random_vehicle(seed);
        let r = VehicleRitz::new(&v, 8).unwrap();
        let lam = &r.modes.lam;
        for (i, li) in lam.iter().enumerate().take(8) {
            let w2 = li.powi(4);
            for (j, lj) in lam.iter().enumerate().take(8) {
                let e = if i == j { 1.0 } else { 0.0 };
                worst_m = worst_m.max((r.m[(i, j)] - e).abs());
                let ke = if i == j { w2 } else { 0.0 };
                let scale = w2.max(lj.powi(4));
                worst_k = worst_k.max((r.k0[(i, j)] - ke).abs() / scale);
            }
        }
        paper::assert_counted(&v, lam, 1e-7, &format!("seed {seed}"));
    }
    eprintln!(
        "random vehicles: max |M - I| = {worst_m:e}, max |K0 - diag w^2| / w^2 = {worst_k:e}"
    );
    assert!(worst_m < 1e-8, "max |M - I| = {worst_m:e}");
    assert!(worst_k < 1e-8, "max |K0 - diag| = {worst_k:e}");
}

#[test]
fn uniform_vehicle_axial_load_is_the_papers() {
    let v = paper(0.3, 10.0, 10.0);
    for &x in &[0.0, 0.1, 0.3, 0.55, 1.0] {
        assert!((v.axial_load(x) - x).abs() < 1e-15);
    }
    let w = Vehicle::new(
        &[seg(10.0, 1e10, 1000.0), seg(10.0, 1e10, 3000.0)],
        &[joint(1e9, 1e9)],
        &[PointMass {
            x: 5.0,
            mass: 4000.0,
            inertia: 0.0,
        }],
    )
    .unwrap();
    // total 10 000 + 30 000 + 4000 = 44 000 kg; just aft of x = 5 m: 5000 + 4000
    let m = 44_000.0;
    assert!((w.axial_load(0.25 - 1e-12) - 5000.0 / m).abs() < 1e-9);
    assert!((w.axial_load(0.25 + 1e-12) - 9000.0 / m).abs() < 1e-9);
    assert!((w.axial_load(0.75) - (14_000.0 + 15_000.0) / m).abs() < 1e-12);
}

#[test]
fn one_segment_any_mode_count_gives_the_uniform_roots() {
    let uniform = [
        4.730040744862704,
        7.853204624095838,
        10.995607838001671,
        14.137165491257464,
    ];
    for n in 1..=12 {
        let one = Vehicle::new(&[seg(12.0, 2e10, 800.0)], &[], &[]).unwrap();
        let r = one.roots(n).unwrap();
        for k in 0..n.min(4) {
            assert!(
                rel(r[k], uniform[k]) < 1e-12,
                "n = {n}: {} vs {}",
                r[k],
                uniform[k]
            );
        }
    }
}

const UNIFORM: [f64; 4] = [
    4.730040744862704,
    7.853204624095838,
    10.995607838001671,
    14.137165491257464,
];

/// A uniform beam cut into segments in length ratio 1e-3 (and ~1e-4) by rigid joints is the
/// one-segment beam: roots, Ritz matrices and critical thrust to ~1e-12 (the short piece costs
/// no digits; the scaled basis alone lost ~(ℓ'/ℓ)³·ε, 1e-8 at 1e-3).
#[test]
fn short_segments_with_rigid_joints_are_one_segment() {
    let (ei, m) = (2e10, 800.0);
    let rigid = joint(f64::INFINITY, f64::INFINITY);
    let one = Vehicle::new(&[seg(12.0, ei, m)], &[], &[]).unwrap();
    let r1 = VehicleRitz::new(&one, 8).unwrap();
    let c1 = one.critical_thrust(&r1, 4, None, 2000.0, 1e-13).unwrap();
    for segs in [
        vec![seg(6.0, ei, m), seg(0.006, ei, m), seg(5.994, ei, m)],
        vec![seg(0.006, ei, m), seg(11.994, ei, m)],
        vec![seg(6.0, ei, m), seg(7e-4, ei, m), seg(6.0 - 7e-4, ei, m)],
    ] {
        let v = Vehicle::new(&segs, &vec![rigid; segs.len() - 1], &[]).unwrap();
        let r = v.roots(8).unwrap();
        for k in 0..4 {
            assert!(rel(r[k], UNIFORM[k]) < 1e-12, "{} vs {}", r[k], UNIFORM[k]);
        }
        for (x, y) in r.iter().zip(&r1.modes.lam) {
            assert!(rel(*x, *y) < 1e-12, "{x} vs {y}");
        }
        let rv = VehicleRitz::new(&v, 8).unwrap();
        let sgn: Vec<f64> = (0..8)
            .map(|i| (rv.modes.value(i, 0.0, 0) * r1.modes.value(i, 0.0, 0)).signum())
            .collect();
        assert_same_matrices(&rv, &r1, &sgn, 1e-12, "");
        let c = v.critical_thrust(&rv, 4, None, 2000.0, 1e-13).unwrap();
        assert_eq!(c.kind, c1.kind);
        assert!(
            rel(c.p0_bar, c1.p0_bar) < 1e-12,
            "{} vs {}",
            c.p0_bar,
            c1.p0_bar
        );
    }
}

/// The shortest piece a point mass may cut: just above the limit a mass next to a joint works and
/// moves the frequencies by O(distance) from the mass at the joint (continuity, no lost digits);
/// just below it is refused naming `point_masses[i].x`.
#[test]
fn point_masses_may_cut_pieces_down_to_the_limit() {
    use flexlv_core::vehicle::layout::MIN_PIECE;
    let (ei, m) = (2e10, 800.0);
    let segs = [seg(5.0, ei, m), seg(7.0, 3.0 * ei, 2.0 * m)];
    let j = [joint(50.0 * ei / 12.0, 500.0 * ei / 1728.0)];
    let pm = |x: f64| PointMass {
        x,
        mass: 2000.0,
        inertia: 300.0,
    };
    let at = Vehicle::new(&segs, &j, &[pm(5.0)]).unwrap();
    let r0 = at.roots(8).unwrap();
    let mut slope = Vec::new();
    for d in [1e-4, 1e-5, 1.01 * MIN_PIECE] {
        let v = Vehicle::new(&segs, &j, &[pm(5.0 - d * 12.0)]).unwrap();
        let r = v.roots(8).unwrap();
        let dev = r
            .iter()
            .zip(&r0)
            .map(|(a, b)| rel(*a, *b))
            .fold(0.0, f64::max);
        slope.push(dev / d);
        let ritz = VehicleRitz::new(&v, 8).unwrap();
        for i in 0..8 {
            for k in 0..8 {
                let e = if i == k { 1.0 } else { 0.0 };
                assert!((ritz.m[(i, k)] - e).abs() < 1e-12, "M at d = {d}");
            }
        }
    }
    // the change is linear in the distance down to the limit (the slope converges like d): no
    // digits lost however short the piece
    assert!((slope[0] / slope[2] - 1.0).abs() < 1e-2, "slopes {slope:?}");
    assert!((slope[1] / slope[2] - 1.0).abs() < 1e-3, "slopes {slope:?}");
    for (x, what) in [
        (5.0 - 0.99 * MIN_PIECE * 12.0, "from the joint"),
        (5.0 + 0.99 * MIN_PIECE * 12.0, "aft of the joint"),
    ] {
        let e = Vehicle::new(&segs, &j, &[pm(2.0), pm(x)]).unwrap_err();
        assert_eq!(
            (e.list, e.index, e.field),
            ("point_masses", 1, "x"),
            "{what}"
        );
        assert!(e.to_string().contains("point_masses[1].x"), "{e}");
    }
    // two point masses just above and just below the limit apart
    let two = |d: f64| Vehicle::new(&segs, &j, &[pm(2.0), pm(2.0 + d * 12.0)]);
    assert!(two(1.01 * MIN_PIECE).is_ok());
    let e = two(0.99 * MIN_PIECE).unwrap_err();
    assert_eq!((e.list, e.index, e.field), ("point_masses", 1, "x"));
    // a mass exactly at a segment end stays allowed
    assert!(Vehicle::new(&segs, &j, &[pm(5.0), pm(12.0), pm(0.0)]).is_ok());
}

fn ratio_vehicle(lengths: &[f64], ei: &[f64], mu: &[f64], joints: &[(f64, f64)]) -> Vehicle {
    let segs: Vec<Segment> = (0..lengths.len())
        .map(|i| seg(lengths[i], 1e10 * ei[i], 500.0 * mu[i]))
        .collect();
    let l: f64 = lengths.iter().sum();
    let js: Vec<Joint> = joints
        .iter()
        .map(|&(kr, ks)| joint(kr * 1e10 / l, ks * 1e10 / l.powi(3)))
        .collect();
    Vehicle::new(&segs, &js, &[]).unwrap()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, ..Default::default() })]

    /// Random vehicles whose segment lengths (and EI, mass) differ by up to 1e3: M = I,
    /// K0 = diag ω², and the count steps by one exactly at every root (no root skipped or
    /// doubled), and the same vehicle with its longest segment cut in two by a rigid joint (a
    /// different chain) has the same roots.
    #[test]
    fn length_ratios_to_1e3_cost_no_digits(
        lexp in proptest::collection::vec(0.0f64..3.0, 3..6),
        eexp in proptest::collection::vec(-1.0f64..1.0, 6),
        mexp in proptest::collection::vec(-1.0f64..1.0, 6),
        kexp in proptest::collection::vec((1.0f64..5.0, 1.0f64..5.0), 5),
        cut in 0.2f64..0.8,
    ) {
        let ns = lexp.len();
        let lengths: Vec<f64> = lexp.iter().map(|e| 10f64.powf(-e)).collect();
        let ei: Vec<f64> = eexp[..ns].iter().map(|e| 10f64.powf(1.5 * e)).collect();
        let mu: Vec<f64> = mexp[..ns].iter().map(|e| 10f64.powf(1.5 * e)).collect();
        let js: Vec<(f64, f64)> = kexp[..ns - 1].iter().map(|&(a, b)| (10f64.powf(a), 10f64.powf(b))).collect();
        let v = ratio_vehicle(&lengths, &ei, &mu, &js);
        let r = VehicleRitz::new(&v, 8).unwrap();
        let lam = &r.modes.lam;
        let wmax = lam[7].powi(4);
        for (i, li) in lam.iter().enumerate() {
            for j in 0..8 {
                let e = if i == j { 1.0 } else { 0.0 };
                proptest::prop_assert!((r.m[(i, j)] - e).abs() < 1e-9, "M[{},{}] = {}", i, j, r.m[(i, j)]);
                let k = if i == j { li.powi(4) } else { 0.0 };
                proptest::prop_assert!((r.k0[(i, j)] - k).abs() < 1e-9 * wmax, "K0[{},{}]", i, j);
            }
        }
        for (k, &x) in lam.iter().enumerate() {
            proptest::prop_assert_eq!(v.count_below(x * (1.0 - 1e-9)).unwrap(), k);
            proptest::prop_assert_eq!(v.count_below(x * (1.0 + 1e-9)).unwrap(), k + 1);
        }
        // the longest segment cut in two by a rigid joint: the same roots
        let big = (0..ns).max_by(|&a, &b| lengths[a].total_cmp(&lengths[b])).unwrap();
        let mut l2 = lengths.clone();
        l2[big] = cut * lengths[big];
        l2.insert(big + 1, (1.0 - cut) * lengths[big]);
        let mut e2 = ei.clone();
        e2.insert(big + 1, ei[big]);
        let mut m2 = mu.clone();
        m2.insert(big + 1, mu[big]);
        let segs: Vec<Segment> = (0..l2.len()).map(|i| seg(l2[i], 1e10 * e2[i], 500.0 * m2[i])).collect();
        let l: f64 = lengths.iter().sum();
        let mut j2: Vec<Joint> = js.iter().map(|&(kr, ks)| joint(kr * 1e10 / l, ks * 1e10 / l.powi(3))).collect();
        j2.insert(big, joint(f64::INFINITY, f64::INFINITY));
        let w = Vehicle::new(&segs, &j2, &[]).unwrap();
        let rw = w.roots(8).unwrap();
        for (a, b) in rw.iter().zip(lam) {
            proptest::prop_assert!(rel(*a, *b) < 1e-11, "{} vs {}", a, b);
        }
    }
}
