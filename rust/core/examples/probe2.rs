use flexlv_core::modes::JointedBeam;
use flexlv_core::ritz::RitzModel;
use flexlv_core::stability::*;
use std::time::Instant;
fn main() {
    let b = JointedBeam::new(0.2, 3000.0, 3000.0).unwrap();
    let reps = 200;
    let t = Instant::now();
    for _ in 0..reps {
        let _ = b.roots(8).unwrap();
    }
    println!(
        "roots: {:.1} us",
        t.elapsed().as_secs_f64() / reps as f64 * 1e6
    );
    let t = Instant::now();
    for _ in 0..reps {
        let _ = b.modes(8).unwrap();
    }
    println!(
        "modes: {:.1} us",
        t.elapsed().as_secs_f64() / reps as f64 * 1e6
    );
    let t = Instant::now();
    for _ in 0..reps {
        let _ = RitzModel::new(&b, 8).unwrap();
    }
    println!(
        "ritz: {:.1} us",
        t.elapsed().as_secs_f64() / reps as f64 * 1e6
    );
    let m = RitzModel::new(&b, 8).unwrap();
    let d = Dynamics::new(&m, None).unwrap();
    let t = Instant::now();
    for i in 0..reps {
        let _ = d.mu(100.0 + i as f64 * 0.001).unwrap();
    }
    println!(
        "eig8: {:.1} us",
        t.elapsed().as_secs_f64() / reps as f64 * 1e6
    );
    let t = Instant::now();
    for _ in 0..reps {
        let _ = b.count_below(20.0).unwrap();
    }
    println!(
        "count: {:.1} us",
        t.elapsed().as_secs_f64() / reps as f64 * 1e6
    );
    let t = Instant::now();
    for _ in 0..reps {
        let _ = b.determinant(20.0);
    }
    println!(
        "det: {:.2} us",
        t.elapsed().as_secs_f64() / reps as f64 * 1e6
    );
    let t = Instant::now();
    for _ in 0..reps {
        let _ = critical_force(&m, &CriticalOptions::default()).unwrap();
    }
    println!(
        "crit: {:.1} us",
        t.elapsed().as_secs_f64() / reps as f64 * 1e6
    );
}
