//! Accuracy and robustness of the Newmark-β and RK4 steppers against exact modal solutions.

use flexlv_core::integrate::{ModalSystem, Newmark, NewmarkParams, Rk4, Stepper};
use flexlv_core::CoreError;
use nalgebra::{DMatrix, DVector};

/// splitmix64: deterministic test data.
struct Rng(u64);
impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    /// uniform in [-1, 1)
    fn sym(&mut self) -> f64 {
        2.0 * self.next_f64() - 1.0
    }
}

fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    (0..n * n).map(|p| m[(p / n, p % n)]).collect()
}

/// Exact solution of p'' + c p' + d p = β sin(Ω t), p(0) = p0, p'(0) = v0 (underdamped, d > c²/4).
fn oscillator(d: f64, c: f64, beta: f64, om: f64, p0: f64, v0: f64, t: f64) -> (f64, f64) {
    let den = (d - om * om).powi(2) + (c * om).powi(2);
    let a = beta * (d - om * om) / den;
    let bb = -beta * c * om / den;
    let s = 0.5 * c;
    let wd = (d - s * s).sqrt();
    let e = p0 - bb;
    let g = (v0 - a * om + s * e) / wd;
    let env = (-s * t).exp();
    let (sn, cs) = (wd * t).sin_cos();
    let p = env * (e * cs + g * sn) + a * (om * t).sin() + bb * (om * t).cos();
    let dp = env * (-s * (e * cs + g * sn) + wd * (-e * sn + g * cs)) + a * om * (om * t).cos()
        - bb * om * (om * t).sin();
    (p, dp)
}

/// A coupled, non-symmetric, damped system with a known solution: K = S D S⁻¹, C = S Cd S⁻¹,
/// b = S bd, q = S p with p the decoupled oscillators.
struct Exact {
    s: DMatrix<f64>,
    d: Vec<f64>,
    cd: Vec<f64>,
    bd: Vec<f64>,
    om: f64,
    p0: Vec<f64>,
    v0: Vec<f64>,
}

impl Exact {
    fn new(n: usize, seed: u64, damped: bool) -> Self {
        let mut r = Rng(seed);
        let s = DMatrix::from_fn(n, n, |i, j| {
            (if i == j { 1.0 } else { 0.0 }) + 0.3 * r.sym()
        });
        let d: Vec<f64> = (0..n).map(|i| (1.0 + 3.0 * i as f64).powi(2)).collect();
        let cd: Vec<f64> = d
            .iter()
            .map(|d| if damped { 0.1 * d.sqrt() } else { 0.0 })
            .collect();
        let bd = (0..n).map(|_| r.sym()).collect();
        let p0 = (0..n).map(|_| r.sym()).collect();
        let v0 = (0..n).map(|_| r.sym()).collect();
        Exact {
            s,
            d,
            cd,
            bd,
            om: 3.0,
            p0,
            v0,
        }
    }
    fn system(&self) -> ModalSystem {
        let n = self.d.len();
        let si = self.s.clone().try_inverse().unwrap();
        let k = &self.s * DMatrix::from_diagonal(&DVector::from_vec(self.d.clone())) * &si;
        let c = &self.s * DMatrix::from_diagonal(&DVector::from_vec(self.cd.clone())) * &si;
        let b = &self.s * DVector::from_vec(self.bd.clone());
        ModalSystem::new(n, &row_major(&k), Some(&row_major(&c)), b.as_slice()).unwrap()
    }
    fn force(&self, t: f64) -> f64 {
        (self.om * t).sin()
    }
    fn state(&self, t: f64) -> (DVector<f64>, DVector<f64>) {
        let n = self.d.len();
        let mut p = DVector::zeros(n);
        let mut dp = DVector::zeros(n);
        for i in 0..n {
            let (a, b) = oscillator(
                self.d[i], self.cd[i], self.bd[i], self.om, self.p0[i], self.v0[i], t,
            );
            p[i] = a;
            dp[i] = b;
        }
        (&self.s * p, &self.s * dp)
    }
}

/// Max-norm error of q over [0, t_end] on the grid of step dt.
fn grid_error<S: Stepper>(st: &mut S, ex: &Exact, t_end: f64) -> f64 {
    let (q0, v0) = ex.state(0.0);
    st.set_state(0.0, q0.as_slice(), v0.as_slice(), ex.force(0.0))
        .unwrap();
    let dt = st.dt();
    let n_steps = (t_end / dt).round() as usize;
    let mut err: f64 = 0.0;
    for j in 0..n_steps {
        let t = j as f64 * dt;
        st.step_with_midpoint(ex.force(t), ex.force(t + 0.5 * dt), ex.force(t + dt))
            .unwrap();
        let (q, _) = ex.state(t + dt);
        let e = (DVector::from_column_slice(st.q()) - q).amax();
        err = err.max(e);
    }
    err
}

/// The grid errors up to t̄ = 2 of the steppers `make(dt)` for the steps `dts` fall by a factor
/// within `ratio` from each step to the next (`method` names them in the message).
fn assert_error_ratios<S: Stepper>(
    ex: &Exact,
    dts: [f64; 3],
    make: impl Fn(f64) -> S,
    ratio: std::ops::Range<f64>,
    method: &str,
) {
    let errs: Vec<f64> = dts
        .iter()
        .map(|&dt| grid_error(&mut make(dt), ex, 2.0))
        .collect();
    for w in errs.windows(2) {
        assert!(ratio.contains(&(w[0] / w[1])), "{method} ratios {errs:?}");
    }
}

#[test]
fn rk4_converges_at_fourth_order() {
    let ex = Exact::new(4, 11, true);
    let sys = ex.system();
    let rk4 = |dt| Rk4::new(&sys, dt).unwrap();
    assert_error_ratios(&ex, [0.02, 0.01, 0.005], rk4, 14.0..18.0, "RK4");
}

#[test]
fn newmark_converges_at_second_order() {
    let ex = Exact::new(4, 12, true);
    let sys = ex.system();
    let newmark = |dt| Newmark::new(&sys, dt, NewmarkParams::default()).unwrap();
    assert_error_ratios(&ex, [0.004, 0.002, 0.001], newmark, 3.7..4.3, "Newmark");
}

#[test]
fn undamped_coupled_exact_solution_both_methods() {
    let ex = Exact::new(6, 5, false);
    let sys = ex.system();
    let e_rk = grid_error(&mut Rk4::new(&sys, 1e-3).unwrap(), &ex, 1.0);
    let e_nm = grid_error(
        &mut Newmark::new(&sys, 1e-4, NewmarkParams::default()).unwrap(),
        &ex,
        1.0,
    );
    // Leading phase errors on the fastest mode (ω = 16, unit amplitude, t = 1):
    // RK4 ω t (hω)⁴/120 ≈ 8.7e-9, trapezoidal Newmark ω t (hω)²/12 ≈ 3.4e-6.
    assert!(e_rk < 2e-8, "rk4 {e_rk}");
    assert!(e_nm < 1e-5, "newmark {e_nm}");
}

fn energy(k: &DMatrix<f64>, q: &[f64], v: &[f64]) -> f64 {
    let q = DVector::from_column_slice(q);
    let v = DVector::from_column_slice(v);
    0.5 * v.dot(&v) + 0.5 * q.dot(&(k * &q))
}

#[test]
fn newmark_conserves_energy_for_symmetric_undamped_systems() {
    for seed in 0..10u64 {
        let mut r = Rng(100 + seed);
        let n = 1 + (seed as usize * 7) % 12;
        // K = Qᵀ diag(ω²) Q with a random orthogonal Q (QR of a random matrix) and a beam-like
        // spread of frequencies (ω from ~20 to ~900).
        let a = DMatrix::from_fn(n, n, |_, _| r.sym());
        let qm = a.qr().q();
        let w2 = DVector::from_fn(n, |i, _| (22.4 * (1.0 + i as f64).powi(2)).powi(2));
        let mut k = qm.transpose() * DMatrix::from_diagonal(&w2) * &qm;
        k = 0.5 * (&k + k.transpose());
        let b = vec![0.0; n];
        let sys = ModalSystem::new(n, &row_major(&k), None, &b).unwrap();
        let q0: Vec<f64> = (0..n).map(|_| r.sym()).collect();
        let v0: Vec<f64> = (0..n).map(|_| 100.0 * r.sym()).collect();
        let dt = 1e-3 * (0.5 + r.next_f64());
        let mut nm = Newmark::new(&sys, dt, NewmarkParams::default()).unwrap();
        nm.set_state(0.0, &q0, &v0, 0.0).unwrap();
        let e0 = energy(&k, &q0, &v0);
        let mut drift: f64 = 0.0;
        for _ in 0..10_000 {
            nm.step(0.0, 0.0).unwrap();
            drift = drift.max((energy(&k, nm.q(), nm.qdot()) - e0).abs() / e0);
        }
        assert!(drift <= 1e-10, "seed {seed}: n = {n}, drift {drift:e}");
    }
}

#[test]
fn damped_constant_force_settles_to_the_static_solution() {
    // Non-symmetric K (follower-like coupling) with modal damping.
    let k = [100.0, 30.0, -10.0, 400.0];
    let b = [1.0, -0.5];
    let sys = ModalSystem::new(2, &k, None, &b)
        .unwrap()
        .with_modal_damping(&[0.2, 0.2], &[10.0, 20.0])
        .unwrap();
    let km = DMatrix::from_row_slice(2, 2, &k);
    let exact = km.lu().solve(&DVector::from_column_slice(&b)).unwrap() * 2.5;
    let mut nm = Newmark::new(&sys, 1e-3, NewmarkParams::default()).unwrap();
    let mut rk = Rk4::new(&sys, 1e-3).unwrap();
    for st in [&mut nm as &mut dyn Stepper, &mut rk as &mut dyn Stepper] {
        for _ in 0..20_000 {
            st.step(2.5, 2.5).unwrap();
        }
        let q = DVector::from_column_slice(st.q());
        assert!((q - &exact).amax() < 1e-10 * exact.amax());
    }
}

#[test]
fn a_force_jump_at_a_step_boundary_is_a_zero_order_hold() {
    // q̈ + ω² q = F, F = 0 before t = 0 and 1 after: q = (1 − cos ωt)/ω².
    let w: f64 = 5.0;
    let sys = ModalSystem::new(1, &[w * w], None, &[1.0]).unwrap();
    let dt = 1e-3;
    let mut nm = Newmark::new(&sys, dt, NewmarkParams::default()).unwrap();
    let mut ramp = nm.clone();
    nm.set_state(0.0, &[0.0], &[0.0], 0.0).unwrap();
    ramp.set_state(0.0, &[0.0], &[0.0], 0.0).unwrap();
    let (mut e_hold, mut e_ramp) = (0.0f64, 0.0f64);
    for j in 0..2000 {
        let t = (j + 1) as f64 * dt;
        let exact = (1.0 - (w * t).cos()) / (w * w);
        nm.step(1.0, 1.0).unwrap();
        ramp.step(if j == 0 { 0.0 } else { 1.0 }, 1.0).unwrap();
        e_hold = e_hold.max((nm.q()[0] - exact).abs());
        e_ramp = e_ramp.max((ramp.q()[0] - exact).abs());
    }
    // the trapezoidal rule's phase error ω t (ω dt)²/12 on an amplitude 1/ω² (t = 2)
    let phase = w * 2.0 * (w * dt).powi(2) / 12.0;
    assert!(e_hold < 1.5 * phase / (w * w), "hold {e_hold}");
    // the ramp over the first step is a different load: its error is O(dt), not O(dt²)
    assert!(e_ramp > 50.0 * e_hold, "ramp {e_ramp} hold {e_hold}");
}

#[test]
fn newmark_and_rk4_agree_on_a_nonsymmetric_system() {
    let ex = Exact::new(8, 21, true);
    let sys = ex.system();
    let dt = 5e-4;
    let n_steps = 4000;
    let forces: Vec<f64> = (0..=n_steps).map(|j| ex.force(j as f64 * dt)).collect();
    let mids: Vec<f64> = (0..n_steps)
        .map(|j| ex.force((j as f64 + 0.5) * dt))
        .collect();
    let (q0, v0) = ex.state(0.0);
    let mut outs = Vec::new();
    let mut nm = Newmark::new(&sys, dt, NewmarkParams::default()).unwrap();
    let mut rk = Rk4::new(&sys, dt).unwrap();
    for st in [&mut nm as &mut dyn Stepper, &mut rk as &mut dyn Stepper] {
        st.set_state(0.0, q0.as_slice(), v0.as_slice(), forces[0])
            .unwrap();
        let mut q = vec![0.0; (n_steps + 1) * 8];
        let out = st.run(&forces, Some(&mids), &mut q, None).unwrap();
        assert_eq!(out.steps, n_steps);
        assert_eq!(out.diverged_at, None);
        assert!((st.time() - n_steps as f64 * dt).abs() < 1e-12);
        outs.push(q);
    }
    let scale = outs[1].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = outs[0]
        .iter()
        .zip(&outs[1])
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(diff < 1e-3 * scale, "diff {diff} scale {scale}");
}

#[test]
fn run_equals_step_by_step() {
    let ex = Exact::new(3, 3, true);
    let sys = ex.system();
    let dt = 1e-3;
    let forces: Vec<f64> = (0..=100).map(|j| ex.force(j as f64 * dt)).collect();
    let mut a = Newmark::new(&sys, dt, NewmarkParams::default()).unwrap();
    let mut b = a.clone();
    let mut q = vec![0.0; 101 * 3];
    let mut v = vec![0.0; 101 * 3];
    a.run(&forces, None, &mut q, Some(&mut v)).unwrap();
    for j in 0..100 {
        b.step(forces[j], forces[j + 1]).unwrap();
        assert_eq!(&q[(j + 1) * 3..(j + 2) * 3], b.q());
        assert_eq!(&v[(j + 1) * 3..(j + 2) * 3], b.qdot());
    }
}

#[test]
fn divergence_is_reported_with_its_time_never_as_nan() {
    // q̈ = q: q = cosh t from q(0) = 1; leaves the bound 1e6 near t = ln(2e6) ≈ 14.5.
    let sys = ModalSystem::new(1, &[-1.0], None, &[0.0])
        .unwrap()
        .with_divergence_bound(1e6)
        .unwrap();
    let dt = 1e-3;
    let forces = vec![0.0; 20_001];
    for mut st in [
        Box::new(Newmark::new(&sys, dt, NewmarkParams::default()).unwrap()) as Box<dyn Stepper>,
        Box::new(Rk4::new(&sys, dt).unwrap()),
    ] {
        st.set_state(0.0, &[1.0], &[0.0], 0.0).unwrap();
        let mut q = vec![0.0; 20_001];
        let out = st.run(&forces, None, &mut q, None).unwrap();
        let t = out.diverged_at.expect("must diverge");
        assert!((t - (2e6f64).ln()).abs() < 0.01, "t = {t}");
        assert!(q[..=out.steps].iter().all(|x| x.is_finite()));
        // a diverged stepper refuses to go on ...
        assert!(matches!(st.step(0.0, 0.0), Err(CoreError::Diverged { .. })));
        // ... until it is reset
        st.set_state(0.0, &[1.0], &[0.0], 0.0).unwrap();
        assert!(st.step(0.0, 0.0).is_ok());
    }
    // RK4 beyond its stability limit, no bound: stops on a non-finite state, reports the time.
    let sys = ModalSystem::new(1, &[1e6], None, &[0.0])
        .unwrap()
        .with_divergence_bound(f64::INFINITY)
        .unwrap();
    let mut rk = Rk4::new(&sys, 0.01).unwrap(); // h·ω = 10 > 2√2
    rk.set_state(0.0, &[1.0], &[0.0], 0.0).unwrap();
    let mut err = None;
    for _ in 0..100_000 {
        if let Err(e) = rk.step(0.0, 0.0) {
            err = Some(e);
            break;
        }
        assert!(rk.q()[0].is_finite());
    }
    assert!(matches!(err, Some(CoreError::Diverged { time }) if time > 0.0));
}

#[test]
fn bad_input_is_a_typed_error() {
    let sys = ModalSystem::new(2, &[1.0, 0.0, 0.0, 4.0], None, &[1.0, 1.0]).unwrap();
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Newmark::new(&sys, dt, NewmarkParams::default()),
            Err(CoreError::InvalidParameter { name: "dt", .. })
        ));
        assert!(matches!(
            Rk4::new(&sys, dt),
            Err(CoreError::InvalidParameter { name: "dt", .. })
        ));
    }
    for (gamma, beta) in [(0.4, 0.25), (0.5, 0.0), (0.5, 0.6), (f64::NAN, 0.25)] {
        assert!(Newmark::new(&sys, 0.1, NewmarkParams { gamma, beta }).is_err());
    }
    let mut nm = Newmark::new(&sys, 0.01, NewmarkParams::default()).unwrap();
    let mut rk = Rk4::new(&sys, 0.01).unwrap();
    for st in [&mut nm as &mut dyn Stepper, &mut rk as &mut dyn Stepper] {
        assert!(matches!(
            st.step(f64::NAN, 0.0),
            Err(CoreError::InvalidParameter { name: "force", .. })
        ));
        assert!(st.step(0.0, f64::INFINITY).is_err());
        assert!(st.step_with_midpoint(0.0, f64::NAN, 0.0).is_err() || st.dim() == 2);
        assert!(st.set_state(0.0, &[1.0], &[0.0, 0.0], 0.0).is_err());
        assert!(st.set_state(0.0, &[1.0, 0.0], &[0.0], 0.0).is_err());
        assert!(st
            .set_state(0.0, &[f64::NAN, 0.0], &[0.0, 0.0], 0.0)
            .is_err());
        assert!(st
            .set_state(f64::NAN, &[0.0, 0.0], &[0.0, 0.0], 0.0)
            .is_err());
        assert!(st
            .set_state(0.0, &[0.0, 0.0], &[0.0, 0.0], f64::NAN)
            .is_err());
        let mut q = vec![0.0; 6];
        assert!(st.run(&[], None, &mut q, None).is_err());
        assert!(st.run(&[0.0, 0.0], None, &mut q, None).is_err()); // q_out too long
        assert!(st
            .run(&[0.0, 0.0, 0.0], Some(&[0.0]), &mut q, None)
            .is_err());
        assert!(st.run(&[0.0, f64::NAN, 0.0], None, &mut q, None).is_err());
        let mut v = vec![0.0; 2];
        assert!(st
            .run(&[0.0, 0.0, 0.0], None, &mut q, Some(&mut v))
            .is_err());
        assert!(st.run(&[0.0, 0.0, 0.0], None, &mut q, None).is_ok());
    }
    // an effective matrix that is singular for this dt: K = −4/dt² I (β = ¼)
    let dt = 0.1;
    let s = ModalSystem::new(1, &[-4.0 / (dt * dt)], None, &[1.0]).unwrap();
    assert!(Newmark::new(&s, dt, NewmarkParams::default()).is_err());
}
