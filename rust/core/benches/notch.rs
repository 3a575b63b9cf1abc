//! criterion benches of the `notch` stage: ns per sample of the fixed notch and of the FRLS
//! adaptive update, one sample at a time (through `black_box`, as a control loop calls it) and
//! over a 4096-sample block. Run: `cargo bench -p flexlv-core --bench notch`.
use std::hint::black_box;

mod common;
use common::ThreadCpuTime;

use criterion::measurement::Measurement;
use criterion::{criterion_group, BatchSize, BenchmarkGroup, Criterion, Throughput};
use flexlv_core::notch::{
    AdaptiveNotch, AdaptiveNotchCascade, AdaptiveNotchConfig, NotchCascadeConfig,
    NotchCoefficients, NotchState,
};

const FS: f64 = 1000.0;
const BLOCK: usize = 4096;

fn signal(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64;
            (2.0 * core::f64::consts::PI * 50.0 * t / FS).sin() + 0.3 * (1.713 * t).sin()
        })
        .collect()
}

/// The fixed and the adaptive notch over the block `x`, in the group `g`.
fn fixed_and_adaptive_blocks<M: Measurement>(
    g: &mut BenchmarkGroup<'_, M>,
    x: &[f64],
    out: &mut [f64],
    state: &mut NotchState,
    notch: &mut AdaptiveNotch,
) {
    let coeffs = NotchCoefficients::new(50.0, 10.0, FS).unwrap();
    g.bench_function("fixed", |b| {
        b.iter(|| state.process_block(&coeffs, black_box(x), out).unwrap())
    });
    g.bench_function("adaptive", |b| {
        b.iter(|| notch.process_block(black_box(x), out).unwrap())
    });
}

fn benches(c: &mut Criterion) {
    let x = signal(BLOCK);
    let coeffs = NotchCoefficients::new(50.0, 10.0, FS).unwrap();
    let cfg = AdaptiveNotchConfig::new(FS, 40.0, 10.0);

    let mut g = c.benchmark_group("notch_sample");
    g.throughput(Throughput::Elements(1));
    let mut state = NotchState::default();
    let mut i = 0usize;
    g.bench_function("fixed", |b| {
        b.iter(|| {
            i = (i + 1) & (BLOCK - 1);
            black_box(state.process(black_box(&coeffs), black_box(x[i])))
        })
    });
    let mut notch = AdaptiveNotch::new(cfg).unwrap();
    g.bench_function("adaptive", |b| {
        b.iter(|| {
            i = (i + 1) & (BLOCK - 1);
            black_box(notch.update(black_box(x[i])))
        })
    });
    let x2 = signal2(BLOCK);
    let mut cascade = AdaptiveNotchCascade::new(cascade_cfg()).unwrap();
    g.bench_function("cascade2", |b| {
        b.iter(|| {
            i = (i + 1) & (BLOCK - 1);
            black_box(cascade.update(black_box(x2[i])))
        })
    });
    g.finish();

    let mut g = c.benchmark_group("notch_block4096");
    g.throughput(Throughput::Elements(BLOCK as u64));
    let mut out = vec![0.0; BLOCK];
    let mut alpha = vec![0.0; BLOCK];
    fixed_and_adaptive_blocks(&mut g, &x, &mut out, &mut state, &mut notch);
    g.bench_function("cascade2", |b| {
        b.iter(|| cascade.process_block(black_box(&x2), &mut out).unwrap())
    });
    g.bench_function("adaptive_recording", |b| {
        b.iter(|| {
            notch
                .process_block_recording(black_box(&x), &mut out, &mut alpha)
                .unwrap()
        })
    });
    // from a fresh estimator each time (start transient included)
    g.bench_function("adaptive_fresh", |b| {
        b.iter_batched_ref(
            || AdaptiveNotch::new(cfg).unwrap(),
            |n| n.process_block(black_box(&x), &mut out).unwrap(),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

/// [`signal`] with a second mode at 120 Hz, for the cascade.
fn signal2(n: usize) -> Vec<f64> {
    signal(n)
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.8 * (2.0 * core::f64::consts::PI * 120.0 * i as f64 / FS).sin())
        .collect()
}

/// Two sections tracking the 50 and 120 Hz tones of [`signal2`].
fn cascade_cfg() -> NotchCascadeConfig<4> {
    NotchCascadeConfig::new(FS, &[40.0, 140.0], 10.0).unwrap()
}

/// Best of many 4096-sample blocks: on a shared, loaded machine the fastest block is the one
/// that ran on an otherwise idle core (criterion's estimates include the time-slicing).
fn best_of_blocks() {
    let x = signal(BLOCK);
    let mut out = vec![0.0; BLOCK];
    let coeffs = NotchCoefficients::new(50.0, 10.0, FS).unwrap();
    let mut state = NotchState::default();
    let mut notch = AdaptiveNotch::new(AdaptiveNotchConfig::new(FS, 40.0, 10.0)).unwrap();
    let x2 = signal2(BLOCK);
    let mut cascade = AdaptiveNotchCascade::new(cascade_cfg()).unwrap();
    let (mut fixed, mut adaptive, mut cascade2) = (f64::MAX, f64::MAX, f64::MAX);
    for _ in 0..2000 {
        let t = std::time::Instant::now();
        state
            .process_block(&coeffs, black_box(&x), &mut out)
            .unwrap();
        fixed = fixed.min(t.elapsed().as_secs_f64());
        let t = std::time::Instant::now();
        notch.process_block(black_box(&x), &mut out).unwrap();
        adaptive = adaptive.min(t.elapsed().as_secs_f64());
        let t = std::time::Instant::now();
        cascade.process_block(black_box(&x2), &mut out).unwrap();
        cascade2 = cascade2.min(t.elapsed().as_secs_f64());
        black_box(&out);
    }
    let ns = |t: f64| t * 1e9 / BLOCK as f64;
    println!(
        "notch best of 2000 blocks of {BLOCK}: fixed {:.2} ns/sample, adaptive {:.2} ns/sample, \
         cascade of 2 {:.2} ns/sample",
        ns(fixed),
        ns(adaptive),
        ns(cascade2)
    );
}

/// The latency floor of one dependent operation on this core: chains of `CHAIN` dependent f64
/// additions, multiplications and divisions (and fused multiply-adds where the CPU has them).
/// A recurrence cannot run faster than (its dependent operations) × (their latency): the
/// per-sample floor of the notches in docs/benchmarks.md is read off these numbers.
const CHAIN: usize = 1024;

fn latency_floor(c: &mut Criterion) {
    let mut g = c.benchmark_group("latency_floor");
    g.throughput(Throughput::Elements(CHAIN as u64));
    g.bench_function("add", |b| {
        b.iter(|| {
            let (mut v, d) = (black_box(1.0f64), black_box(1e-300));
            for _ in 0..CHAIN {
                v += d;
            }
            v
        })
    });
    g.bench_function("mul", |b| {
        b.iter(|| {
            let (mut v, m) = (black_box(1.0f64), black_box(1.0 + 1e-16));
            for _ in 0..CHAIN {
                v *= m;
            }
            v
        })
    });
    g.bench_function("div", |b| {
        b.iter(|| {
            let (mut v, m) = (black_box(1.0f64), black_box(1.0 + 1e-16));
            for _ in 0..CHAIN {
                v /= m;
            }
            v
        })
    });
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("fma") {
        #[target_feature(enable = "fma")]
        fn fma_chain(v: f64, m: f64, a: f64) -> f64 {
            let mut v = v;
            for _ in 0..CHAIN {
                v = v.mul_add(m, a);
            }
            v
        }
        g.bench_function("fma", |b| {
            // SAFETY: the CPU has FMA (checked above)
            b.iter(|| unsafe {
                fma_chain(black_box(1.0), black_box(1.0 + 1e-16), black_box(1e-300))
            })
        });
    }
    g.finish();
}

/// The 4096-sample blocks in thread CPU time (a loaded, shared machine inflates it far less).
fn blocks_cpu(c: &mut Criterion<ThreadCpuTime>) {
    let x = signal(BLOCK);
    let mut out = vec![0.0; BLOCK];
    let mut state = NotchState::default();
    let mut notch = AdaptiveNotch::new(AdaptiveNotchConfig::new(FS, 40.0, 10.0)).unwrap();
    let mut g = c.benchmark_group("notch_block4096_cpu");
    g.throughput(Throughput::Elements(BLOCK as u64));
    fixed_and_adaptive_blocks(&mut g, &x, &mut out, &mut state, &mut notch);
    g.finish();
}

criterion_group!(notch_benches, benches, latency_floor);
common::cpu_group!(notch_benches_cpu, blocks_cpu);

fn main() {
    notch_benches();
    notch_benches_cpu();
    best_of_blocks();
    Criterion::default().configure_from_args().final_summary();
}
