//! criterion benches of the pitch loop: one control sample of the full loop (8 modes, adaptive
//! notch, linear actuator), one second of simulated flight at 1 kHz, and the linear analysis.
use criterion::{criterion_group, criterion_main, Criterion};
use flexlv_core::closed_loop::{
    analyse, AdaptiveNotchConfig, Airframe, ClosedLoop, ElasticModel, LoopConfig, NotchMode,
};
use std::hint::black_box;

mod common;
#[path = "../tests/common/paper.rs"]
mod paper;
use common::ThreadCpuTime;

fn setup() -> (LoopConfig, ElasticModel) {
    // the paper's vehicle in SI at P0 = 102 EI/L², its loop with the adaptive notch
    let el = paper::elastic(&paper::paper(), 102.0, 8);
    let base = paper::paper_loop();
    let cfg = LoopConfig {
        notch: NotchMode::Adaptive(AdaptiveNotchConfig {
            f_min: 20.0,
            f_max: 400.0,
            ..AdaptiveNotchConfig::new(base.fs, 57.0, 8.0)
        }),
        ..base
    };
    (cfg, el)
}

fn bench(c: &mut Criterion) {
    let (cfg, el) = setup();
    let af = Airframe::paper(&cfg.rigid, cfg.force_per_rad, Some(&el)).unwrap();
    let mut lp = ClosedLoop::new(cfg, &af).unwrap();
    c.bench_function("loop step (8 modes, adaptive notch)", |b| {
        b.iter(|| black_box(lp.step(black_box(0.0035))))
    });
    c.bench_function("loop 1 s at 1 kHz (8 modes, adaptive)", |b| {
        b.iter(|| {
            let mut lp = ClosedLoop::new(cfg, &af).unwrap();
            for _ in 0..1000 {
                black_box(lp.step(0.0035));
            }
        })
    });
    c.bench_function("linear analysis (8 modes, notch)", |b| {
        b.iter(|| black_box(analyse(&cfg, &af, Some(44.0)).unwrap()))
    });
}

/// The same control sample in thread CPU time (a loaded, shared machine inflates it far less).
fn bench_cpu(c: &mut Criterion<ThreadCpuTime>) {
    let (cfg, el) = setup();
    let af = Airframe::paper(&cfg.rigid, cfg.force_per_rad, Some(&el)).unwrap();
    let mut lp = ClosedLoop::new(cfg, &af).unwrap();
    c.bench_function("loop step cpu (8 modes, adaptive notch)", |b| {
        b.iter(|| black_box(lp.step(black_box(0.0035))))
    });
}

criterion_group!(benches, bench);
common::cpu_group!(benches_cpu, bench_cpu);
criterion_main!(benches, benches_cpu);
