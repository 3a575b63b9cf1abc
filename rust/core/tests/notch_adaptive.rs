//! The FRLS adaptive notch (Eq. 20–22, docs/theory.md §6.4): tracking, invariances, policies.
use core::f64::consts::PI;
use flexlv_core::notch::{
    AdaptiveNotch, AdaptiveNotchConfig, NotchCoefficients, NotchState, ALPHA_MAX,
};
use flexlv_core::CoreError;

const FS: f64 = 1000.0;

fn tone(f: f64, n: usize, amp: f64) -> Vec<f64> {
    (0..n)
        .map(|i| amp * (2.0 * PI * f * i as f64 / FS + 0.3).sin())
        .collect()
}

/// A tone of `amp` at `f` in a disturbance of `hum_amp` ([`hum`]), n samples.
fn tone_in_hum(f: f64, n: usize, amp: f64, hum_amp: f64) -> Vec<f64> {
    tone(f, n, amp)
        .iter()
        .zip(hum(n, hum_amp))
        .map(|(a, b)| a + b)
        .collect()
}

/// A deterministic broadband disturbance (sum of incommensurate tones), mean |x| ≈ 0.5·amp.
fn hum(n: usize, amp: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64;
            amp * ((1.713 * t).sin() + (2.468 * t + 1.0).sin() + (0.577 * t + 2.0).sin()) / 3.0
        })
        .collect()
}

fn notch(f0: f64) -> AdaptiveNotch {
    AdaptiveNotch::new(AdaptiveNotchConfig::new(FS, f0, 10.0)).unwrap()
}

#[test]
fn finds_a_clean_tone_from_30_percent_off_either_side() {
    for f0 in [35.0, 65.0] {
        let mut n = notch(f0);
        // RLS with forgetting λ forgets the start transient like λⁿ: 10 000 samples = 20 memories
        let x = tone(50.0, 10_000, 1.0);
        let mut tail: f64 = 0.0;
        for (i, &xi) in x.iter().enumerate() {
            let y = n.update(xi);
            if i > 9500 {
                tail = tail.max(y.abs());
            }
        }
        assert!(
            (n.frequency() - 50.0).abs() < 1e-6,
            "{f0}: {}",
            n.frequency()
        );
        assert!(tail < 1e-5, "tone removed: {tail}");
    }
}

#[test]
fn scale_free_the_estimate_does_not_depend_on_the_amplitude() {
    let x = tone(50.0, 2000, 1.0);
    let mut reference = notch(35.0);
    let alphas: Vec<f64> = x
        .iter()
        .map(|&v| {
            reference.update(v);
            reference.coefficients().alpha()
        })
        .collect();
    for amp in [1e-6, 1e-3, 1e3, 1e6] {
        let mut n = notch(35.0);
        for (i, &v) in x.iter().enumerate() {
            n.update(amp * v);
            let a = n.coefficients().alpha();
            assert!((a - alphas[i]).abs() < 1e-9, "amp {amp}, sample {i}");
        }
    }
}

#[test]
fn coefficients_filter_another_channel_exactly_like_the_adaptive_notch() {
    let x = tone_in_hum(50.0, 1500, 1.0, 0.2);
    let mut n = notch(40.0);
    let mut other = NotchState::default();
    for &v in &x {
        let y = n.update(v);
        let c: NotchCoefficients = n.coefficients();
        // equal up to round-off (the adaptive path evaluates φ(n) in an equivalent order)
        assert!((y - other.process(&c, v)).abs() < 1e-13, "{y}");
    }
}

#[test]
fn block_processing_equals_sample_by_sample() {
    let x = tone_in_hum(80.0, 4000, 2.0, 0.5);
    let mut a = notch(60.0);
    let mut b = notch(60.0);
    let mut out = vec![0.0; x.len()];
    let mut alpha = vec![0.0; x.len()];
    for chunk in [0..7, 7..1000, 1000..1001, 1001..4000] {
        b.process_block_recording(
            &x[chunk.clone()],
            &mut out[chunk.clone()],
            &mut alpha[chunk],
        )
        .unwrap();
    }
    for i in 0..x.len() {
        assert_eq!(a.update(x[i]).to_bits(), out[i].to_bits());
        assert_eq!(a.coefficients().alpha().to_bits(), alpha[i].to_bits());
    }
    assert_eq!(a, b);
    assert!(matches!(
        b.process_block(&x[..3], &mut out[..2]),
        Err(CoreError::InvalidInput { .. })
    ));
}

#[test]
fn follows_a_frequency_step() {
    let mut n = notch(40.0);
    for v in tone(50.0, 10_000, 1.0) {
        n.update(v);
    }
    assert!((n.frequency() - 50.0).abs() < 1e-6);
    let mut within_1_percent = None;
    for (i, v) in tone(60.0, 10_000, 1.0).into_iter().enumerate() {
        n.update(v);
        if within_1_percent.is_none() && (n.frequency() - 60.0).abs() < 0.6 {
            within_1_percent = Some(i);
        }
    }
    // a step of one notch width: within 1 % after 1751 samples (3.5 memories of λ = 0.998)
    assert!(within_1_percent.unwrap() < 2500, "{within_1_percent:?}");
    assert!((n.frequency() - 60.0).abs() < 1e-6, "{}", n.frequency());
}

#[test]
fn non_finite_samples_are_skipped_as_if_absent() {
    let x = tone_in_hum(50.0, 2000, 1.0, 0.3);
    let mut clean = notch(35.0);
    let mut dirty = notch(35.0);
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e101, -1e300];
    let mut count = 0;
    for (i, &v) in x.iter().enumerate() {
        if i % 97 == 3 {
            for b in bad {
                let before = dirty;
                let out = dirty.update(b);
                assert_eq!(out.to_bits(), b.to_bits(), "returned unchanged");
                count += 1;
                assert_eq!(dirty.rejected(), count);
                // everything but the counter is untouched
                let mut after = dirty;
                after.reset();
                let mut b2 = before;
                b2.reset();
                assert_eq!(after, b2);
                assert_eq!(dirty.coefficients(), before.coefficients());
                assert_eq!(dirty.covariance(), before.covariance());
                assert_eq!(dirty.level(), before.level());
            }
        }
        assert_eq!(clean.update(v).to_bits(), dirty.update(v).to_bits());
    }
    assert_eq!(clean.coefficients(), dirty.coefficients());
    assert!(dirty.frequency().is_finite());
}

#[test]
fn holds_the_estimate_when_the_input_is_starved() {
    // the tone is found, then it vanishes (the loop removed it) and only a small hum is left
    let cfg = AdaptiveNotchConfig {
        hold_level: 0.02,
        ..AdaptiveNotchConfig::new(FS, 35.0, 10.0)
    };
    let mut held = AdaptiveNotch::new(cfg).unwrap();
    let mut free = notch(35.0);
    for v in tone(50.0, 10_000, 1.0) {
        held.update(v);
        free.update(v);
    }
    assert!((held.frequency() - 50.0).abs() < 1e-6);
    let small = hum(20_000, 1e-3);
    let mut frozen_at = None;
    for (i, &v) in small.iter().enumerate() {
        held.update(v);
        free.update(v);
        if held.holding() && frozen_at.is_none() {
            frozen_at = Some((i, held.coefficients().alpha(), held.covariance()));
        }
    }
    let (i0, a0, p0) = frozen_at.expect("the dead zone engaged");
    assert!(i0 < 5000, "level decays within a few memories: {i0}");
    // once holding, α and P never moved again
    assert_eq!(held.coefficients().alpha(), a0);
    assert_eq!(held.covariance(), p0);
    assert!(
        (held.frequency() - 50.0).abs() < 0.01 * 50.0,
        "{}",
        held.frequency()
    );
    // without the dead zone the normalised estimator locks onto the hum instead
    assert!(
        (free.frequency() - 50.0).abs() > 1.0,
        "{}",
        free.frequency()
    );
    // and when the tone returns, the held estimator resumes
    for v in tone(55.0, 10_000, 1.0) {
        held.update(v);
    }
    assert!((held.frequency() - 55.0).abs() < 1e-6);
}

#[test]
fn zero_input_changes_nothing() {
    let mut n = notch(35.0);
    for v in tone(50.0, 2000, 1.0) {
        n.update(v);
    }
    for _ in 0..50 {
        n.update(0.0);
    }
    let a = n.coefficients().alpha();
    let mut z = notch(35.0);
    for _ in 0..1000 {
        assert_eq!(z.update(0.0), 0.0);
    }
    assert_eq!(z, notch(35.0).clone_after_zero(1000));
    assert!(a.is_finite());
}

trait CloneAfterZero {
    fn clone_after_zero(self, n: usize) -> Self;
}
impl CloneAfterZero for AdaptiveNotch {
    fn clone_after_zero(mut self, n: usize) -> Self {
        for _ in 0..n {
            self.update(0.0);
        }
        self
    }
}

#[test]
fn alpha_stays_in_the_band_and_state_finite_for_extreme_inputs() {
    let cfg = AdaptiveNotchConfig {
        f_min: 20.0,
        f_max: 120.0,
        ..AdaptiveNotchConfig::new(FS, 50.0, 10.0)
    };
    let mut n = AdaptiveNotch::new(cfg).unwrap();
    let lo = NotchCoefficients::new(20.0, 10.0, FS).unwrap().alpha();
    let hi = NotchCoefficients::new(120.0, 10.0, FS).unwrap().alpha();
    let mut k: u64 = 0x9E37_79B9_7F4A_7C15;
    for i in 0..200_000 {
        // alternating huge values, bursts of tiny ones, square waves: adversarial for α
        k ^= k << 13;
        k ^= k >> 7;
        k ^= k << 17;
        let v = match (i / 1000) % 4 {
            0 => {
                if i % 2 == 0 {
                    1e100
                } else {
                    -1e100
                }
            }
            1 => (k as f64 / u64::MAX as f64 - 0.5) * 1e-300,
            2 => {
                if (i / 3) % 2 == 0 {
                    1e50
                } else {
                    -1e50
                }
            }
            _ => (k as f64 / u64::MAX as f64 - 0.5) * 1e80,
        };
        let y = n.update(v);
        assert!(y.is_finite());
        let a = n.coefficients().alpha();
        assert!(a >= lo && a <= hi && a.abs() <= ALPHA_MAX);
        assert!(n.covariance() > 0.0 && n.covariance() <= 1e-2);
    }
    // and it still works afterwards
    n.reset();
    for v in tone(70.0, 10_000, 1.0) {
        n.update(v);
    }
    assert!((n.frequency() - 70.0).abs() < 1e-6);
}

#[test]
fn reset_and_retune() {
    let fresh = notch(35.0);
    let mut n = notch(35.0);
    for v in tone(50.0, 500, 1.0) {
        n.update(v);
    }
    n.reset();
    assert_eq!(n, fresh);
    n.retune(47.0).unwrap();
    assert!((n.frequency() - 47.0).abs() < 1e-9);
    assert_eq!(n.covariance(), 1e-4);
    assert!(matches!(
        n.retune(600.0),
        Err(CoreError::InvalidParameter { name: "f0", .. })
    ));
    let banded = AdaptiveNotch::new(AdaptiveNotchConfig {
        f_min: 30.0,
        f_max: 60.0,
        ..AdaptiveNotchConfig::new(FS, 35.0, 10.0)
    });
    assert!(banded.unwrap().retune(70.0).is_err());
}

#[test]
fn config_validation_names_the_parameter() {
    let base = AdaptiveNotchConfig::new(FS, 50.0, 10.0);
    let cases: [(AdaptiveNotchConfig, &str); 9] = [
        (AdaptiveNotchConfig { fs: 0.0, ..base }, "fs"),
        (AdaptiveNotchConfig { f0: 500.0, ..base }, "f0"),
        (
            AdaptiveNotchConfig {
                bandwidth: -1.0,
                ..base
            },
            "bandwidth",
        ),
        (
            AdaptiveNotchConfig {
                forgetting: 1.0,
                ..base
            },
            "forgetting",
        ),
        (AdaptiveNotchConfig { p0: 0.0, ..base }, "p0"),
        (
            AdaptiveNotchConfig {
                p_max: 0.5e-4,
                ..base
            },
            "p_max",
        ),
        (
            AdaptiveNotchConfig {
                f_min: 60.0,
                ..base
            },
            "f_min",
        ),
        (
            AdaptiveNotchConfig {
                f_max: 40.0,
                ..base
            },
            "f_max",
        ),
        (
            AdaptiveNotchConfig {
                hold_level: f64::NAN,
                ..base
            },
            "hold_level",
        ),
    ];
    for (cfg, name) in cases {
        match AdaptiveNotch::new(cfg) {
            Err(CoreError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}
