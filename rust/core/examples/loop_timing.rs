use flexlv_core::closed_loop::{
    AdaptiveNotchConfig, ClosedLoop, ElasticModel, LoopConfig, NotchMode,
};
use flexlv_core::modes::JointedBeam;
use flexlv_core::pitch::{Actuator, Biquad, Controller, RigidPitch};
use flexlv_core::ritz::RitzModel;
use std::time::Instant;
fn main() {
    let beam = JointedBeam::new(0.2, 3000.0, 3000.0).unwrap();
    let ritz = RitzModel::new(&beam, 8).unwrap();
    let el = ElasticModel::from_ritz(&ritz, 102.0, &[0.005], 0.04, 1.0, 8.1997e10, 20.0, 1500.0)
        .unwrap();
    let rigid = RigidPitch::default();
    let fs = 1000.0;
    for mode in 0..3 {
        let notch = match mode {
            0 => NotchMode::Off,
            1 => NotchMode::Fixed {
                f0: 44.0,
                bandwidth: 8.0,
            },
            _ => NotchMode::Adaptive(AdaptiveNotchConfig {
                f_min: 20.0,
                f_max: 400.0,
                ..AdaptiveNotchConfig::new(fs, 57.0, 8.0)
            }),
        };
        let cfg = LoopConfig {
            fs,
            rigid,
            actuator: Actuator::new(0.005, 0.349, 0.0873).unwrap(),
            controller: Controller::pd_for_bandwidth(&rigid, 5.0, 0.7).unwrap(),
            force_per_rad: 2.0e5,
            rolloff: Some(Biquad::lowpass(50.0, std::f64::consts::FRAC_1_SQRT_2, fs).unwrap()),
            notch,
            estimator_prefilter: Some(
                Biquad::highpass(20.0, std::f64::consts::FRAC_1_SQRT_2, fs).unwrap(),
            ),
            observer_hz: 2.0,
            delay_samples: 1,
            divergence_bound: 0.1,
            rate_substeps: 16,
        };
        let mut lp = ClosedLoop::new(cfg, Some(&el)).unwrap();
        let mut acc = 0.0;
        for chunk in 0..10 {
            let t0 = Instant::now();
            for _ in 0..10000 {
                acc += lp.step(0.0035).delta;
            }
            let dt = t0.elapsed().as_secs_f64();
            if chunk % 3 == 0 {
                println!(
                    "mode {mode} chunk {chunk}: {:.3} us/step  x={:?}",
                    dt / 1e4 * 1e6,
                    &lp.state()[..3]
                );
            }
        }
        println!("{acc}");
    }
}
