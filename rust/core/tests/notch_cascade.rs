//! The cascade of adaptive notches (docs/theory.md §6.4.2): several modes at once, never two
//! sections on one mode, exactly the single notch when it has one section.
use core::f64::consts::PI;
use flexlv_core::notch::{
    default_band, AdaptiveNotch, AdaptiveNotchCascade, AdaptiveNotchConfig, NotchCascadeConfig,
};
use flexlv_core::CoreError;

/// Two tones of unit amplitude plus a deterministic broadband hum of level `hum`.
fn two_tones(f1: f64, f2: f64, fs: f64, n: usize, hum: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            let h = (1.713 * i as f64).sin() + (2.468 * i as f64 + 1.0).sin();
            (2.0 * PI * f1 * t + 0.3).sin() + 0.8 * (2.0 * PI * f2 * t + 1.1).sin() + hum * h
        })
        .collect()
}

fn run<const N: usize>(c: &mut AdaptiveNotchCascade<N>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    c.process_block(x, &mut y).unwrap();
    y
}

/// A cascade of capacity N with sections started at `start` (width `bw`) run over two tones in
/// a hum of 0.05, `n` samples at `fs`: its output and its final centres.
fn locked<const N: usize>(
    fs: f64,
    tones: [f64; 2],
    start: &[f64],
    bw: f64,
    n: usize,
) -> (Vec<f64>, Vec<f64>) {
    let x = two_tones(tones[0], tones[1], fs, n, 0.05);
    let cfg = NotchCascadeConfig::<N>::new(fs, start, bw).unwrap();
    let mut c = AdaptiveNotchCascade::<N>::new(cfg).unwrap();
    let y = run(&mut c, &x);
    (y, freqs(&c))
}

fn freqs<const N: usize>(c: &AdaptiveNotchCascade<N>) -> Vec<f64> {
    let mut f = vec![0.0; c.len()];
    c.frequencies(&mut f).unwrap();
    f
}

/// Every true tone has exactly one section within `tol` (relative), and every section is on one.
fn assert_one_section_per_tone(f: &[f64], tones: &[f64], tol: f64) {
    for &t in tones {
        let on: Vec<_> = f.iter().filter(|&&fk| (fk - t).abs() < tol * t).collect();
        assert_eq!(on.len(), 1, "tone {t}: sections at {f:?}");
    }
}

#[test]
fn locks_each_section_on_its_own_mode_launcher_bending() {
    // a 70 m launcher's first two bending modes, sampled at 100 Hz, started 15 % off
    let fs = 100.0;
    let (_, f) = locked::<4>(fs, [1.05, 2.8], &[0.9, 3.2], 0.2, 60_000);
    assert!((f[0] - 1.05).abs() < 0.01 * 1.05, "{f:?}");
    assert!((f[1] - 2.8).abs() < 0.01 * 2.8, "{f:?}");
}

#[test]
fn locks_each_section_on_its_own_mode_at_1khz() {
    let fs = 1000.0;
    let (y, f) = locked::<4>(fs, [50.0, 120.0], &[40.0, 140.0], 10.0, 40_000);
    assert_one_section_per_tone(&f, &[50.0, 120.0], 0.01);
    // both tones removed: what is left is the (partly notched) hum
    let tail = y[35_000..].iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert!(tail < 0.15, "residual {tail}");
}

#[test]
fn sections_started_at_the_same_frequency_end_on_different_modes() {
    for (fs, tones, start, bw) in [
        (1000.0, [50.0, 120.0], 80.0, 10.0),
        (1000.0, [50.0, 120.0], 100.0, 10.0),
        (100.0, [1.05, 2.8], 1.8, 0.2),
    ] {
        let n = (600.0 * fs / tones[0]) as usize;
        let (_, f) = locked::<2>(fs, tones, &[start, start], bw, n);
        assert_one_section_per_tone(&f, &tones, 0.01);
    }
}

#[test]
fn centres_keep_the_minimum_separation_sample_by_sample() {
    // one tone only, three sections started on it: only one may sit on it
    let fs = 1000.0;
    let x: Vec<f64> = (0..20_000)
        .map(|i| (2.0 * PI * 70.0 * i as f64 / fs).sin() + 0.1 * (1.713 * i as f64).sin())
        .collect();
    let sep = 10.0;
    let cfg = NotchCascadeConfig::<3>::new(fs, &[70.0, 70.0, 70.0], sep).unwrap();
    let mut c = AdaptiveNotchCascade::new(cfg).unwrap();
    let mut on_tone = 0;
    for &v in &x {
        c.update(v);
        let f = freqs(&c);
        for j in 0..3 {
            for k in 0..j {
                assert!((f[j] - f[k]).abs() >= sep * (1.0 - 1e-9), "{f:?}");
            }
        }
    }
    for fk in freqs(&c) {
        if (fk - 70.0).abs() < 0.7 {
            on_tone += 1;
        }
    }
    assert_eq!(on_tone, 1, "{:?}", freqs(&c));
}

#[test]
fn one_section_is_the_adaptive_notch_bit_for_bit() {
    let fs = 1000.0;
    let x = two_tones(50.0, 120.0, fs, 5000, 0.3);
    let cfg = AdaptiveNotchConfig {
        f_min: 20.0,
        f_max: 300.0,
        ..AdaptiveNotchConfig::new(fs, 40.0, 10.0)
    };
    let mut single = AdaptiveNotch::new(cfg).unwrap();
    let mut c =
        AdaptiveNotchCascade::new(NotchCascadeConfig::<3>::from_sections(&[cfg], 10.0).unwrap())
            .unwrap();
    for &v in &x {
        assert_eq!(single.update(v).to_bits(), c.update(v).to_bits());
    }
    assert_eq!(single, c.sections()[0]);
}

#[test]
fn without_separation_it_is_the_notches_in_series() {
    let fs = 1000.0;
    let x = two_tones(50.0, 120.0, fs, 5000, 0.3);
    let a = AdaptiveNotchConfig::new(fs, 40.0, 10.0);
    let b = AdaptiveNotchConfig::new(fs, 140.0, 10.0);
    let (mut n1, mut n2) = (
        AdaptiveNotch::new(a).unwrap(),
        AdaptiveNotch::new(b).unwrap(),
    );
    let mut c =
        AdaptiveNotchCascade::new(NotchCascadeConfig::<2>::from_sections(&[a, b], 0.0).unwrap())
            .unwrap();
    for &v in &x {
        assert_eq!(n2.update(n1.update(v)).to_bits(), c.update(v).to_bits());
    }
}

#[test]
fn block_recording_equals_sample_by_sample_and_reset_restarts() {
    let fs = 1000.0;
    let x = two_tones(50.0, 120.0, fs, 3000, 0.1);
    let cfg = NotchCascadeConfig::<2>::new(fs, &[45.0, 45.0], 10.0).unwrap();
    let mut a = AdaptiveNotchCascade::new(cfg).unwrap();
    let mut b = a;
    let mut y = vec![0.0; x.len()];
    let mut alpha = vec![0.0; 2 * x.len()];
    a.process_block_recording(&x, &mut y, &mut alpha).unwrap();
    for (i, &v) in x.iter().enumerate() {
        assert_eq!(b.update(v).to_bits(), y[i].to_bits());
        for k in 0..2 {
            assert_eq!(b.sections()[k].coefficients().alpha(), alpha[2 * i + k]);
        }
    }
    a.reset();
    assert_eq!(a, AdaptiveNotchCascade::new(cfg).unwrap());
    assert!(a
        .process_block_recording(&x, &mut y, &mut alpha[1..])
        .is_err());
}

#[test]
fn retune_moves_every_section_or_nothing() {
    let cfg = NotchCascadeConfig::<2>::new(1000.0, &[40.0, 140.0], 10.0).unwrap();
    let mut c = AdaptiveNotchCascade::new(cfg).unwrap();
    c.retune(&[60.0, 100.0]).unwrap();
    let f = freqs(&c);
    assert!(
        (f[0] - 60.0).abs() < 1e-9 && (f[1] - 100.0).abs() < 1e-9,
        "{f:?}"
    );
    let before = c;
    // 1000 Hz is outside the second section's band (an octave above 140 Hz)
    assert!(matches!(
        c.retune(&[50.0, 400.0]),
        Err(CoreError::InvalidParameter { name: "f0", .. })
    ));
    assert_eq!(c, before);
    assert!(c.retune(&[50.0]).is_err());
}

#[test]
fn default_band_is_relative_to_the_initial_centres() {
    assert_eq!(default_band(1000.0, &[40.0, 140.0]), (20.0, 280.0));
    assert_eq!(default_band(1000.0, &[300.0]), (150.0, 500.0));
    assert_eq!(default_band(100.0, &[2.8, 1.05]), (0.525, 5.6));
    let cfg = NotchCascadeConfig::<2>::new(100.0, &[1.05, 2.8], 0.2).unwrap();
    for s in cfg.sections() {
        assert_eq!((s.f_min, s.f_max), (0.525, 5.6));
    }
    assert_eq!(cfg.min_separation(), 0.2);
}

#[test]
fn configuration_errors_name_the_parameter() {
    let e = |r: Result<NotchCascadeConfig<2>, CoreError>| match r {
        Err(CoreError::InvalidParameter { name, .. })
        | Err(CoreError::InvalidInput { name, .. }) => name,
        Ok(_) => "accepted",
        Err(_) => "other",
    };
    assert_eq!(e(NotchCascadeConfig::new(1000.0, &[], 10.0)), "f0");
    assert_eq!(
        e(NotchCascadeConfig::new(1000.0, &[1.0, 2.0, 3.0], 10.0)),
        "f0"
    );
    assert_eq!(
        e(NotchCascadeConfig::new(1000.0, &[40.0, 600.0], 10.0)),
        "f0"
    );
    assert_eq!(
        e(NotchCascadeConfig::new(1000.0, &[40.0, 60.0], -1.0)),
        "bandwidth"
    );
    let a = AdaptiveNotchConfig::new(1000.0, 40.0, 10.0);
    let b = AdaptiveNotchConfig::new(500.0, 40.0, 10.0);
    assert_eq!(e(NotchCascadeConfig::from_sections(&[a, b], 10.0)), "fs");
    for sep in [-1.0, 500.0, f64::NAN, f64::INFINITY] {
        assert_eq!(
            e(NotchCascadeConfig::from_sections(&[a, a], sep)),
            "min_separation"
        );
    }
    assert_eq!(
        e(NotchCascadeConfig::from_sections(&[a, a], 0.0)),
        "accepted"
    );
}

#[test]
fn non_finite_samples_pass_every_section_and_are_counted() {
    let cfg = NotchCascadeConfig::<2>::new(1000.0, &[40.0, 140.0], 10.0).unwrap();
    let mut c = AdaptiveNotchCascade::new(cfg).unwrap();
    let mut clean = c;
    let x = two_tones(50.0, 120.0, 1000.0, 2000, 0.1);
    for (i, &v) in x.iter().enumerate() {
        if i % 100 == 7 {
            assert!(c.update(f64::NAN).is_nan());
        }
        assert_eq!(c.update(v).to_bits(), clean.update(v).to_bits());
    }
    for s in c.sections() {
        assert_eq!(s.rejected(), 20);
    }
}
