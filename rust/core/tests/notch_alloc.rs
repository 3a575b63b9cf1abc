//! Zero heap allocations per sample: a counting global allocator around the real-time calls.
//! The count is per thread, so the test harness's own threads cannot interfere.
use flexlv_core::notch::{
    AdaptiveNotch, AdaptiveNotchCascade, AdaptiveNotchConfig, NotchCascadeConfig,
    NotchCoefficients, NotchState,
};

#[path = "common/counting.rs"]
mod counting;
use counting::allocations;

#[test]
fn no_allocation_per_sample() {
    let n = 100_000;
    let input: Vec<f64> = (0..n)
        .map(|i| (0.31 * i as f64).sin() + if i % 1000 == 5 { f64::NAN } else { 0.0 })
        .collect();
    let mut out = vec![0.0; n];
    let mut alpha = vec![0.0; n];
    let mut notch = AdaptiveNotch::new(AdaptiveNotchConfig::new(1000.0, 40.0, 10.0)).unwrap();
    let c = NotchCoefficients::new(50.0, 10.0, 1000.0).unwrap();
    let mut state = NotchState::default();
    let mut cascade = AdaptiveNotchCascade::new(
        NotchCascadeConfig::<4>::new(1000.0, &[40.0, 40.0, 140.0], 10.0).unwrap(),
    )
    .unwrap();
    let mut alpha3 = vec![0.0; 3 * n];
    let mut f3 = [0.0; 3];

    let before = allocations();
    let mut acc = 0.0;
    for &x in &input {
        acc += notch.update(x);
        acc += state.process(&notch.coefficients(), x);
        acc += state.process(&c, x);
    }
    notch.process_block(&input, &mut out).unwrap();
    notch
        .process_block_recording(&input, &mut out, &mut alpha)
        .unwrap();
    state.process_block(&c, &input, &mut out).unwrap();
    for &x in &input {
        acc += cascade.update(x);
    }
    cascade.process_block(&input, &mut out).unwrap();
    cascade
        .process_block_recording(&input, &mut out, &mut alpha3)
        .unwrap();
    cascade.frequencies(&mut f3).unwrap();
    cascade.retune(&[45.0, 60.0, 100.0]).unwrap();
    cascade.reset();
    acc += f3[0];
    notch.retune(45.0).unwrap();
    notch.reset();
    acc += notch.frequency();
    let after = allocations();

    assert!(acc.is_finite() || acc.is_nan());
    assert_eq!(after - before, 0, "heap allocations in the real-time path");
    // the counter itself works
    let v: Vec<u8> = Vec::with_capacity(10);
    assert!(allocations() > after);
    drop(v);
}
