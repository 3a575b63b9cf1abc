//! criterion benches of the `integrate` stage: one step of Newmark-β and RK4 at N = 8 and N = 32
//! (a beam-like non-symmetric K, undamped and with modal damping). Throughput is in steps/s.
//!
//! Group `integrate_step` measures wall time; `integrate_step_cpu` measures the same N = 8 work in
//! thread CPU time (`CLOCK_THREAD_CPUTIME_ID`), which a machine shared with other jobs inflates
//! far less.
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use flexlv_core::integrate::{ModalSystem, Newmark, NewmarkParams, Rk4, Stepper};
use std::hint::black_box;

mod common;
use common::ThreadCpuTime;

fn system(n: usize, damped: bool) -> ModalSystem {
    let k: Vec<f64> = (0..n * n)
        .map(|p| {
            let (i, j) = (p / n, p % n);
            let w = 22.4 * (1.0 + i as f64).powi(2);
            if i == j {
                w * w
            } else {
                50.0 * (i as f64 - j as f64)
            }
        })
        .collect();
    let b: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { 2.0 } else { -2.0 })
        .collect();
    let sys = ModalSystem::new(n, &k, None, &b).unwrap();
    if damped {
        let omega: Vec<f64> = (0..n).map(|i| 22.4 * (1.0 + i as f64).powi(2)).collect();
        sys.with_modal_damping(&vec![0.01; n], &omega).unwrap()
    } else {
        sys
    }
}

const STEPS: u64 = 1000;

/// [`STEPS`] steps under a slowly varying force; the first coordinate after them.
fn run_steps(s: &mut impl Stepper) -> f64 {
    for j in 0..STEPS {
        let f = (j as f64 * 1e-3).sin();
        s.step(black_box(f), black_box(f)).unwrap();
    }
    black_box(s.q()[0])
}

fn bench_steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("integrate_step");
    g.throughput(Throughput::Elements(STEPS));
    for n in [8usize, 32] {
        for damped in [false, true] {
            let sys = system(n, damped);
            let label = format!("n{n}{}", if damped { "_damped" } else { "" });
            let mut nm = Newmark::new(&sys, 1e-4, NewmarkParams::default()).unwrap();
            nm.set_state(0.0, &vec![1e-3; n], &vec![0.0; n], 0.0)
                .unwrap();
            g.bench_function(BenchmarkId::new("newmark", &label), |bch| {
                bch.iter(|| run_steps(&mut nm))
            });
            let mut rk = Rk4::new(&sys, 1e-5).unwrap();
            rk.set_state(0.0, &vec![1e-3; n], &vec![0.0; n], 0.0)
                .unwrap();
            g.bench_function(BenchmarkId::new("rk4", &label), |bch| {
                bch.iter(|| run_steps(&mut rk))
            });
        }
    }
    g.finish();
}

fn bench_steps_cpu(c: &mut Criterion<ThreadCpuTime>) {
    let mut g = c.benchmark_group("integrate_step_cpu");
    g.throughput(Throughput::Elements(STEPS));
    let sys = system(8, false);
    let mut nm = Newmark::new(&sys, 1e-4, NewmarkParams::default()).unwrap();
    nm.set_state(0.0, &[1e-3; 8], &[0.0; 8], 0.0).unwrap();
    g.bench_function("newmark/n8", |bch| bch.iter(|| run_steps(&mut nm)));
    // the whole-grid run as the binding calls it: 1000 steps, q written per step
    let forces: Vec<f64> = (0..=STEPS).map(|j| (j as f64 * 1e-3).sin()).collect();
    let mut q_out = vec![0.0; (STEPS as usize + 1) * 8];
    g.bench_function("newmark/n8_run", |bch| {
        bch.iter(|| {
            nm.set_state(0.0, &[1e-3; 8], &[0.0; 8], 0.0).unwrap();
            black_box(nm.run(black_box(&forces), None, &mut q_out, None).unwrap())
        })
    });
    let mut rk = Rk4::new(&sys, 1e-5).unwrap();
    rk.set_state(0.0, &[1e-3; 8], &[0.0; 8], 0.0).unwrap();
    g.bench_function("rk4/n8", |bch| bch.iter(|| run_steps(&mut rk)));
    g.finish();
}

criterion_group!(benches, bench_steps);
common::cpu_group!(benches_cpu, bench_steps_cpu);
criterion_main!(benches, benches_cpu);
