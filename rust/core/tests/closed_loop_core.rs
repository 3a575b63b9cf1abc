//! The pitch loop in the core: exact discretisation, actuator limits, simulation vs linear
//! analysis, divergence reporting, bad parameters, no allocation per step.

use flexlv_core::closed_loop::plant::ContinuousPlant;
use flexlv_core::closed_loop::{
    analyse, simulate, AdaptiveNotchConfig, Airframe, ClosedLoop, ElasticModel, LoopConfig,
    NotchMode,
};
use flexlv_core::pitch::{Actuator, ActuatorDynamics, Controller, RigidPitch};
use flexlv_core::CoreError;

#[path = "common/counting.rs"]
mod counting;
use counting::{allocations, total};
#[path = "common/paper.rs"]
mod paper;

const FS: f64 = 1000.0;

/// The paper's vehicle in SI (L1 = 4 m, L2 = 16 m, EI = 8.1997e10 N m², 1500 kg/m,
/// kr = ks·L² = 3000 EI/L) under `p0` in units of EI/L², IMU at 0.04 L, force at the tail.
fn elastic(p0: f64, n: usize) -> ElasticModel {
    paper::elastic(&paper::paper(), p0, n)
}

/// The paper's loop with `notch`, the actuator's rate and deflection limits, a 0.5 Hz observer.
fn config(notch: NotchMode, rate: f64, defl: f64) -> LoopConfig {
    LoopConfig {
        actuator: Actuator::new(0.005, rate, defl).unwrap(),
        notch,
        observer_hz: 0.5,
        ..paper::paper_loop()
    }
}

/// The paper's airframe of `cfg` around `el` (rigid only for `None`).
fn af(cfg: &LoopConfig, el: Option<&ElasticModel>) -> Airframe {
    Airframe::paper(&cfg.rigid, cfg.force_per_rad, el).unwrap()
}

/// Classical RK4 on ẋ = A x + B u with `m` sub-steps: an independent integrator.
fn rk4(p: &ContinuousPlant, x: &[f64], u: f64, t: f64, m: usize) -> Vec<f64> {
    let n = p.dim();
    let f = |x: &[f64]| -> Vec<f64> {
        (0..n)
            .map(|i| (0..n).map(|j| p.a[(i, j)] * x[j]).sum::<f64>() + p.b[i] * u)
            .collect()
    };
    let h = t / m as f64;
    let mut x = x.to_vec();
    for _ in 0..m {
        let k1 = f(&x);
        let x2: Vec<f64> = x.iter().zip(&k1).map(|(a, k)| a + 0.5 * h * k).collect();
        let k2 = f(&x2);
        let x3: Vec<f64> = x.iter().zip(&k2).map(|(a, k)| a + 0.5 * h * k).collect();
        let k3 = f(&x3);
        let x4: Vec<f64> = x.iter().zip(&k3).map(|(a, k)| a + h * k).collect();
        let k4 = f(&x4);
        for i in 0..n {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    x
}

#[test]
fn zoh_step_is_exact_against_fine_rk4() {
    let el = elastic(60.0, 3);
    let act = Actuator::new(0.005, f64::INFINITY, f64::INFINITY).unwrap();
    let p = ContinuousPlant::new(
        &act,
        &Airframe::paper(&RigidPitch::default(), 2.0e5, Some(&el)).unwrap(),
    )
    .unwrap();
    let step = p.zoh(1e-3).unwrap();
    let mut x0 = vec![0.0; p.dim()];
    x0[0] = 0.01;
    x0[1] = 0.02;
    x0[4] = 1e-6;
    x0[8] = 1e-4;
    let mut exact = vec![0.0; p.dim()];
    step.apply(&x0, 0.03, &mut exact);
    let reference = rk4(&p, &x0, 0.03, 1e-3, 4000);
    for (a, b) in exact.iter().zip(&reference) {
        assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} vs {b}");
    }
    // the ramp step: δ moves by exactly r·T
    let ramp = p.ramp(1e-3).unwrap();
    ramp.apply(&x0, 0.5, &mut exact);
    assert!((exact[0] - (0.01 + 0.5e-3)).abs() < 1e-15);
}

#[test]
fn actuator_respects_rate_and_deflection_limits() {
    let rate = 0.2;
    let defl = 0.01;
    let cfg = LoopConfig {
        controller: Controller::new(50.0, 0.0, 0.0).unwrap(),
        ..config(NotchMode::Off, rate, defl)
    };
    // a large reference: the command saturates at −defl, δ ramps at the rate limit
    let reference = vec![0.1; 400];
    let r = simulate(cfg, &af(&cfg, None), 0.4, &reference, None).unwrap();
    for w in r.delta.windows(2) {
        assert!((w[1] - w[0]).abs() * FS <= rate * (1.0 + 1e-9));
    }
    assert!(r.delta.iter().all(|d| d.abs() <= defl + 1e-15));
    assert!(r.delta_cmd.iter().all(|d| d.abs() <= defl + 1e-15));
    // during the ramp the deflection grows by exactly R·T per sample
    let ramping = (r.delta[20] - r.delta[10]) / (10.0 / FS);
    assert!((ramping.abs() - rate).abs() < 1e-9, "{ramping}");
    assert!((r.delta[399] + defl).abs() < 1e-6);
}

#[test]
fn simulation_follows_the_linear_analysis() {
    // linear regime (no limits), fixed notch: the plant trajectory of the simulation equals the
    // first block of A_cl^k ξ0 (filters start at rest, so their realisations do not matter)
    let el = elastic(102.0, 8);
    let cfg = config(
        NotchMode::Fixed {
            f0: 44.0,
            bandwidth: 8.0,
        },
        f64::INFINITY,
        f64::INFINITY,
    );
    let la = analyse(&cfg, &af(&cfg, Some(&el)), None).unwrap();
    let dim = la.dim;
    let mut lp = ClosedLoop::new(cfg, &af(&cfg, Some(&el))).unwrap();
    let eta: Vec<f64> = (0..8).map(|i| 1e-6 / (1.0 + i as f64)).collect();
    let mut x0 = vec![0.0; 3 + 16];
    x0[0] = 0.01;
    x0[3..11].copy_from_slice(&eta);
    lp.set_initial(&x0).unwrap();
    let np = lp.state().len();
    let mut xi = vec![0.0; dim];
    xi[..np].copy_from_slice(lp.state());
    for k in 0..2000 {
        lp.step(0.0);
        let next: Vec<f64> = (0..dim)
            .map(|i| (0..dim).map(|j| la.matrix[i * dim + j] * xi[j]).sum())
            .collect();
        xi = next;
        if k % 97 == 0 {
            for (a, b) in lp.state().iter().zip(&xi[..np]) {
                assert!(
                    (a - b).abs() <= 1e-9 * (1e-6 + b.abs()),
                    "step {k}: {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn no_notch_loop_is_unstable_near_pcr_and_the_notch_stabilises_it() {
    let el = elastic(102.0, 8);
    let c = config(NotchMode::Off, 1.0, 1.0);
    let off = analyse(&c, &af(&c, Some(&el)), None).unwrap();
    let (g_off, f_off) = off.worst(30.0).unwrap();
    assert!(g_off > 0.5 && (f_off - 44.0).abs() < 1.0, "{g_off} {f_off}");
    let fixed = NotchMode::Fixed {
        f0: f_off,
        bandwidth: 8.0,
    };
    let c = config(fixed, 1.0, 1.0);
    let on = analyse(&c, &af(&c, Some(&el)), None).unwrap();
    assert!(on.spectral_radius() < 1.0);
}

#[test]
fn overcritical_run_reports_divergence() {
    let el = elastic(109.3, 8);
    let reference = vec![0.0035; 3000];
    let c = config(NotchMode::Off, 0.349, 0.0873);
    let r = simulate(c, &af(&c, Some(&el)), 3.0, &reference, None).unwrap();
    let t = r.diverged_at.expect("over-critical run must diverge");
    assert!(t < 3.0);
    // the run stops at its last sample inside the bound: every output finite, the last |θb|
    // within the bound, the reported time one sample after it
    let last = *r.theta_b.last().unwrap();
    assert!(last.abs() <= 0.1 && last.abs() > 0.01, "{last}");
    for v in [
        &r.time,
        &r.delta,
        &r.delta_cmd,
        &r.theta,
        &r.theta_b,
        &r.theta_t,
        &r.rate_t,
    ] {
        assert!(v.iter().all(|x| x.is_finite()));
    }
    assert!((t - r.time.last().unwrap() - 1.0 / FS).abs() < 1e-12);
}

fn name(e: CoreError) -> &'static str {
    match e {
        CoreError::InvalidParameter { name, .. } | CoreError::InvalidInput { name, .. } => name,
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_parameters_are_typed_errors() {
    assert_eq!(name(Actuator::new(-0.01, 1.0, 1.0).unwrap_err()), "tau");
    assert_eq!(
        name(Actuator::new(0.01, 0.0, 1.0).unwrap_err()),
        "rate_limit"
    );
    assert_eq!(
        name(Actuator::new(0.01, 1.0, 0.0).unwrap_err()),
        "deflection_limit"
    );
    let base = config(NotchMode::Off, 1.0, 1.0);
    let (mut fs0, mut delayed) = (base, base);
    fs0.fs = 0.0;
    delayed.delay_samples = 3;
    for (cfg, expected) in [(fs0, "fs"), (delayed, "delay_samples")] {
        assert_eq!(
            name(ClosedLoop::new(cfg, &af(&cfg, None)).unwrap_err()),
            expected
        );
    }
    let mut cfg = base;
    cfg.actuator.dynamics = ActuatorDynamics::FirstOrder { tau: -1.0 };
    assert_eq!(
        name(analyse(&cfg, &af(&cfg, None), None).unwrap_err()),
        "tau"
    );
    let cfg = config(NotchMode::Off, 1.0, 1.0);
    assert_eq!(
        name(simulate(cfg, &af(&cfg, None), 0.0, &[], None).unwrap_err()),
        "t_end"
    );
    assert_eq!(
        name(simulate(cfg, &af(&cfg, None), 1.0, &[f64::NAN; 1000], None).unwrap_err()),
        "reference"
    );
    assert!(ElasticModel::new(
        2,
        vec![0.0; 3],
        vec![0.0; 4],
        vec![0.0; 2],
        vec![0.0; 2],
        vec![0.0; 2]
    )
    .is_err());
    assert!(ElasticModel::new(
        1,
        vec![f64::NAN],
        vec![0.0],
        vec![0.0],
        vec![0.0],
        vec![0.0]
    )
    .is_err());
}

#[test]
fn a_loop_step_does_not_allocate() {
    let el = elastic(102.0, 8);
    let adaptive = NotchMode::Adaptive(AdaptiveNotchConfig {
        f_min: 20.0,
        f_max: 400.0,
        ..AdaptiveNotchConfig::new(FS, 57.0, 8.0)
    });
    let c = config(adaptive, 0.349, 0.0873);
    let airframe = af(&c, Some(&el));
    let mut lp = ClosedLoop::new(c, &airframe).unwrap();
    lp.step(0.0035);
    let before = allocations();
    let mut acc = 0.0;
    for _ in 0..5000 {
        acc += lp.step(0.0035).delta; // includes rate-limited steps at the start
    }
    assert_eq!(allocations(), before);
    assert!(total() > 0); // the allocator is live
    assert!(acc.is_finite());
}

/// The structured (modal) open-loop transfer equals the state-space evaluation, with and without
/// a notch, with and without the delay and the integrator.
#[test]
fn structured_transfer_equals_the_state_space() {
    use flexlv_core::closed_loop::{open_loop, open_loop_transfer};
    for (notch, delay, ki) in [
        (NotchMode::Off, 1, 0.0),
        (
            NotchMode::Fixed {
                f0: 38.0,
                bandwidth: 8.0,
            },
            1,
            0.3,
        ),
        (NotchMode::Off, 0, 0.0),
    ] {
        let mut cfg = config(notch, f64::INFINITY, f64::INFINITY);
        cfg.delay_samples = delay;
        cfg.controller.ki = ki;
        let el = elastic(95.0, 8);
        let a = af(&cfg, Some(&el));
        let ol = open_loop(&cfg, &a, None).unwrap();
        let mut ss = ol.response();
        let lt = open_loop_transfer(&cfg, &a, None, &mut ss)
            .unwrap()
            .expect("the modal form is exact for this plant");
        // the bending band (both forms lose ~1e-8 to the non-normal elastic block at a peak). The
        // round-off arises in the plant, before the notch multiplies it: inside the notch the
        // scale of the error is the loop without the notch, not the attenuated loop.
        let mut cfg_off = cfg;
        cfg_off.notch = NotchMode::Off;
        let mut unnotched = open_loop(&cfg_off, &a, None).unwrap().response();
        for f in [7.0, 37.5, 36.0, 120.0, 333.0, 499.0] {
            let (a, b) = (lt.at(f), ss.at(f));
            let scale = b.norm().max(unnotched.at(f).norm());
            assert!((a - b).norm() <= 1e-7 * scale, "f = {f}: {a} vs {b}");
        }
        // the rigid band: the state space loses ~1e-7 to the poles clustered at z = 1
        for f in [0.01, 0.3, 1.0] {
            let (a, b) = (lt.at(f), ss.at(f));
            assert!((a - b).norm() <= 1e-6 * b.norm(), "f = {f}: {a} vs {b}");
        }
    }
}

#[test]
fn a_general_airframe_gives_the_paper_loop() {
    use flexlv_core::closed_loop::{margins, Layout, MarginCriteria};
    let cfg = config(
        NotchMode::Fixed {
            f0: 40.0,
            bandwidth: 8.0,
        },
        f64::INFINITY,
        f64::INFINITY,
    );
    let el = elastic(80.0, 8);
    let paper = af(&cfg, Some(&el));
    let n = paper.dim();
    let a: Vec<f64> = (0..n * n).map(|q| paper.a[(q / n, q % n)]).collect();
    let general = Airframe::new(
        n,
        &a,
        paper.b.clone(),
        paper.c_attitude.clone(),
        paper.c_rate.clone(),
        paper.c_theta.clone(),
        paper.c_slope.clone(),
        paper.c_deflection.clone(),
        paper.modes().unwrap(),
    )
    .unwrap();
    assert_eq!(general.layout, Layout::General);
    // the same closed loop, whichever way the airframe was given
    let (x, y) = (
        analyse(&cfg, &paper, None).unwrap(),
        analyse(&cfg, &general, None).unwrap(),
    );
    assert_eq!(x.matrix, y.matrix);
    let crit = MarginCriteria::default();
    let (mp, mg) = (
        margins(&cfg, &paper, None, &crit).unwrap(),
        margins(&cfg, &general, None, &crit).unwrap(),
    );
    // the structured transfer (paper) and the state space (general) agree to ~1e-7
    let close = |a: f64, b: f64| a == b || (a - b).abs() < 1e-5;
    let (rp, rg) = (mp.rigid, mg.rigid);
    assert!(close(rp.phase_margin_deg, rg.phase_margin_deg));
    assert!(close(rp.gain_margin_db, rg.gain_margin_db), "{mp:?} {mg:?}");
    assert!(close(rp.lower_gain_margin_db, rg.lower_gain_margin_db));
    for (a, b) in mp.modes.iter().zip(&mg.modes) {
        assert!(close(a.peak_gain_db, b.peak_gain_db));
    }
    // the simulation runs on it too, identically
    let reference = vec![0.0035; 500];
    let r1 = simulate(cfg, &paper, 0.5, &reference, None).unwrap();
    let r2 = simulate(cfg, &general, 0.5, &reference, None).unwrap();
    assert_eq!(r1.theta_t, r2.theta_t);
    // a wrong shape names itself
    let bad = Airframe::new(
        n,
        &a[1..],
        paper.b.clone(),
        paper.c_attitude.clone(),
        paper.c_rate.clone(),
        vec![],
        vec![],
        vec![],
        vec![],
    );
    assert!(matches!(
        bad,
        Err(CoreError::InvalidInput { name: "a", .. })
    ));
}

#[test]
fn second_order_actuator_is_exact_and_respects_its_limits() {
    let act = Actuator::second_order(20.0, 0.6, f64::INFINITY, f64::INFINITY).unwrap();
    let rigid = RigidPitch::default();
    let p = ContinuousPlant::new(&act, &Airframe::paper(&rigid, 2.0e5, None).unwrap()).unwrap();
    assert_eq!(p.dim(), 5);
    let step = p.zoh(1e-3).unwrap();
    let x0 = [0.01, -0.2, 0.003, 0.001, 0.0];
    let mut exact = vec![0.0; 5];
    step.apply(&x0, 0.02, &mut exact);
    let reference = rk4(&p, &x0, 0.02, 1e-3, 4000);
    for (a, b) in exact.iter().zip(&reference) {
        assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} vs {b}");
    }
    // its step response settles on the command with the damping of a 2nd-order system
    let (rate, defl) = (0.2, 0.01);
    let cfg = LoopConfig {
        actuator: Actuator::second_order(20.0, 0.6, rate, defl).unwrap(),
        controller: Controller::new(50.0, 0.0, 0.0).unwrap(),
        ..config(NotchMode::Off, rate, defl)
    };
    let reference = vec![0.1; 400];
    let r = simulate(cfg, &af(&cfg, None), 0.4, &reference, None).unwrap();
    // the limits hold at the sub-step boundaries (16 per sample): within a sub-step's overshoot
    for w in r.delta.windows(2) {
        assert!(
            (w[1] - w[0]).abs() * FS <= rate * 1.02,
            "rate {}",
            (w[1] - w[0]) * FS
        );
    }
    assert!(r.delta.iter().all(|d| d.abs() <= defl + 1e-15));
    // it reaches the stop (the command saturates) at the rate limit
    assert!(r.delta.iter().any(|d| (d.abs() - defl).abs() < 1e-12));
    assert!(name(Actuator::second_order(0.0, 0.6, 1.0, 1.0).unwrap_err()) == "frequency");
    assert!(name(Actuator::second_order(10.0, 0.0, 1.0, 1.0).unwrap_err()) == "damping");
}

/// Filter chains per channel (docs/theory.md Eq. 6.26–6.27): the paper's chain given per
/// channel is the paper's loop bit for bit, a one-section cascade is the adaptive notch bit for
/// bit, and a step with a two-section cascade and fixed notches on both channels does not
/// allocate.
#[test]
fn channel_chains_and_the_cascade_in_the_loop() {
    use flexlv_core::closed_loop::ChannelChain;
    use flexlv_core::notch::NotchCascadeConfig;
    let el = elastic(102.0, 8);
    let single = AdaptiveNotchConfig {
        f_min: 20.0,
        f_max: 400.0,
        ..AdaptiveNotchConfig::new(FS, 57.0, 8.0)
    };
    let paper = config(NotchMode::Adaptive(single), 1.0, 1.0);
    let airframe = af(&paper, Some(&el));
    let run = |c: LoopConfig| simulate(c, &airframe, 0.5, &[], None).unwrap();
    let reference = run(paper);
    // the same chain given per channel
    let chain = ChannelChain::new(paper.rolloff, &[], true).unwrap();
    let per_channel = LoopConfig {
        rolloff: None,
        channels: Some([chain; 2]),
        ..paper
    };
    let r = run(per_channel);
    assert_eq!(r.theta_t, reference.theta_t);
    assert_eq!(r.notch_frequency, reference.notch_frequency);
    // a cascade of one section
    let one = NotchCascadeConfig::from_sections(&[single], 8.0).unwrap();
    let r = run(LoopConfig {
        notch: NotchMode::Cascade(one),
        ..paper
    });
    assert_eq!(r.theta_t, reference.theta_t);
    assert_eq!(r.notch_frequencies, reference.notch_frequency);
    assert_eq!(r.sections, 1);
    // two sections and two fixed notches per channel: no allocation per step
    let two = NotchCascadeConfig::from_sections(
        &[
            single,
            AdaptiveNotchConfig {
                f0: 150.0,
                ..single
            },
        ],
        8.0,
    )
    .unwrap();
    let fixed = ChannelChain::new(paper.rolloff, &[(120.0, 10.0), (230.0, 5.0)], true).unwrap();
    let rate = ChannelChain::new(None, &[(90.0, 10.0)], false).unwrap();
    let c = LoopConfig {
        rolloff: None,
        notch: NotchMode::Cascade(two),
        channels: Some([fixed, rate]),
        ..paper
    };
    let mut lp = ClosedLoop::new(c, &airframe).unwrap();
    assert_eq!(lp.sections(), 2);
    lp.step(0.0035);
    let before = allocations();
    let mut acc = 0.0;
    for _ in 0..2000 {
        let s = lp.step(0.0035);
        acc += s.delta + s.notch_frequencies[1];
    }
    assert_eq!(allocations(), before);
    assert!(acc.is_finite());
    // a roll-off both shared and per channel is refused
    let both = LoopConfig {
        channels: Some([fixed, rate]),
        ..paper
    };
    assert!(both.validate().is_err());
    // a fixed notch beyond Nyquist in a chain is refused, naming it
    let bad = ChannelChain::new(None, &[(600.0, 10.0)], true).unwrap();
    let c = LoopConfig {
        rolloff: None,
        channels: Some([bad, rate]),
        ..paper
    };
    assert!(c.validate().is_err());
    assert!(ChannelChain::new(None, &[(10.0, 1.0); 9], true).is_err());
}
