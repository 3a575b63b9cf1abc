//! The per-step work of both integrators allocates nothing: a counting global allocator
//! (per thread, so other test threads cannot interfere) sees zero allocations while stepping.

use flexlv_core::integrate::{ModalSystem, Newmark, NewmarkParams, Rk4, Stepper};
#[path = "common/counting.rs"]
mod counting;
use counting::allocations;

fn systems(n: usize) -> Vec<ModalSystem> {
    let k: Vec<f64> = (0..n * n)
        .map(|p| {
            let (i, j) = (p / n, p % n);
            if i == j {
                (1.0 + i as f64).powi(4) * 100.0
            } else {
                0.3 * (i as f64 - j as f64)
            }
        })
        .collect();
    let c: Vec<f64> = (0..n * n)
        .map(|p| if p / n == p % n { 0.1 } else { 0.01 })
        .collect();
    let b: Vec<f64> = (0..n).map(|i| 1.0 / (1.0 + i as f64)).collect();
    let zeta = vec![0.02; n];
    let omega: Vec<f64> = (0..n).map(|i| 10.0 * (1.0 + i as f64).powi(2)).collect();
    vec![
        ModalSystem::new(n, &k, None, &b).unwrap(),
        ModalSystem::new(n, &k, Some(&c), &b).unwrap(),
        ModalSystem::new(n, &k, None, &b)
            .unwrap()
            .with_modal_damping(&zeta, &omega)
            .unwrap(),
    ]
}

#[test]
fn stepping_and_running_allocate_nothing() {
    for n in [1, 8, 40] {
        for sys in systems(n) {
            let mut nm = Newmark::new(&sys, 1e-4, NewmarkParams::default()).unwrap();
            let mut rk = Rk4::new(&sys, 1e-5).unwrap();
            let q0 = vec![0.01; n];
            let v0 = vec![0.0; n];
            let forces: Vec<f64> = (0..=1000).map(|j| (j as f64 * 1e-3).sin()).collect();
            let mids: Vec<f64> = (0..1000).map(|j| (j as f64 * 1e-3 + 5e-4).sin()).collect();
            let mut q_out = vec![0.0; 1001 * n];
            let mut v_out = vec![0.0; 1001 * n];
            for st in [&mut nm as &mut dyn Stepper, &mut rk as &mut dyn Stepper] {
                let before = allocations();
                st.set_state(0.0, &q0, &v0, 0.0).unwrap();
                for j in 0..1000 {
                    let f = j as f64 * 1e-3;
                    st.step(f, f + 1e-3).unwrap();
                    st.step_with_midpoint(f, f, f).unwrap();
                }
                assert!(st.step(f64::NAN, 0.0).is_err());
                st.run(&forces, Some(&mids), &mut q_out, Some(&mut v_out))
                    .unwrap();
                st.run(&forces, None, &mut q_out, None).unwrap();
                let _ = (st.q()[0], st.qdot()[0], st.time());
                assert_eq!(allocations() - before, 0, "n = {n}");
            }
        }
    }
    // the counter works: constructing a stepper allocates
    let before = allocations();
    let _ = Newmark::new(&systems(2)[0], 1e-3, NewmarkParams::default()).unwrap();
    assert!(allocations() > before);
}
