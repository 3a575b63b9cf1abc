//! The default pitch loop and its bounds, written once (Python reads them through the binding).

/// The default loop, chosen from the linear analysis of the paper's vehicle (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopDefaults {
    /// control (sample) rate [Hz]
    pub fs: f64,
    /// rigid closed-loop natural frequency ωn [rad/s] of the PD design
    pub bandwidth: f64,
    /// rigid closed-loop damping ratio of the PD design
    pub bandwidth_damping: f64,
    /// integral gain [1/s]
    pub ki: f64,
    /// actuator time constant [s]
    pub tau: f64,
    /// damping ratio of a second-order actuator
    pub actuator_damping: f64,
    /// actuator rate limit [rad/s] (20°/s)
    pub rate_limit: f64,
    /// actuator deflection limit [rad] (5°)
    pub deflection_limit: f64,
    /// roll-off low-pass corner [Hz]
    pub rolloff_hz: f64,
    /// roll-off damping ratio (Butterworth)
    pub rolloff_damping: f64,
    /// computational delay [samples]
    pub delay_samples: usize,
    /// −3 dB width of the notch [Hz]
    pub notch_bandwidth: f64,
    /// FRLS forgetting factor of the adaptive notch
    pub forgetting: f64,
    /// the adaptive notch starts this factor above the dominant bending frequency
    pub notch_start_factor: f64,
    /// high-pass corner [Hz] of the estimator's input (removes the quasi-static deflection)
    pub estimator_highpass_hz: f64,
    /// lower edge of the FRLS frequency band [Hz]
    pub estimator_band_low: f64,
    /// upper edge of the FRLS frequency band [Hz] (at most 0.45·fs)
    pub estimator_band_high: f64,
    /// bandwidth [Hz] of the observer keeping the onboard rigid model on the sensed pitch
    pub observer_hz: f64,
    /// signal level below which the FRLS estimate is held
    pub hold_level: f64,
    /// control force per radian of deflection, F0 = k·δp [N/rad]
    pub force_per_rad: f64,
    /// modal damping ratio ζ of every elastic mode
    pub damping: f64,
    /// |θb| [rad] at which a run stops and reports divergence
    pub divergence_bound: f64,
    /// sub-steps per sample while the actuator is rate limited
    pub rate_substeps: usize,
    /// elastic modes of the loop's structural model
    pub n_modes: usize,
    /// pitch reference step of a run [rad] (0.2°, inside the actuator limits)
    pub reference: f64,
    /// simulated time of a run [s]
    pub t_end: f64,
}

/// The defaults.
pub const DEFAULT_LOOP: LoopDefaults = LoopDefaults {
    fs: 1000.0,
    bandwidth: 5.0,
    bandwidth_damping: 0.7,
    ki: 0.0,
    tau: 0.005,
    actuator_damping: 0.7,
    rate_limit: 20.0 * core::f64::consts::PI / 180.0,
    deflection_limit: 5.0 * core::f64::consts::PI / 180.0,
    rolloff_hz: 50.0,
    rolloff_damping: core::f64::consts::FRAC_1_SQRT_2,
    delay_samples: 1,
    notch_bandwidth: 8.0,
    forgetting: 0.995,
    notch_start_factor: 1.3,
    estimator_highpass_hz: 20.0,
    estimator_band_low: 20.0,
    estimator_band_high: 400.0,
    observer_hz: 0.5,
    hold_level: 1e-10,
    force_per_rad: 2.0e5,
    damping: 0.005,
    divergence_bound: 0.1,
    rate_substeps: 16,
    n_modes: 8,
    reference: 0.2 * core::f64::consts::PI / 180.0,
    t_end: 4.0,
};

/// Most control samples one run may record (ten f64 signals per sample: 160 MB at the bound).
pub const MAX_SAMPLES: usize = 2_000_000;

/// Most P0 values one margin or linear-analysis call takes.
pub const MAX_BATCH: usize = 100_000;

/// The defaults of the loop that follow the vehicle (docs/theory.md §6.7): every rate, band and
/// bandwidth is a multiple of the vehicle's first bending frequency f₁ (at zero thrust), capped by
/// the paper's values, so the paper's loop keeps its numbers and a large launcher gets a loop
/// around its own modes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleDefaults {
    /// control rate [Hz]: `max(fs₀, 10·f₁)` (at least ten samples per period of the first mode)
    pub fs: f64,
    /// rigid closed-loop bandwidth [rad/s] of the PD design: `min(ωn₀, 2π·f₁/30)` (well below
    /// the first bending mode, so that a roll-off at f₁ costs the rigid loop little phase)
    pub bandwidth: f64,
    /// roll-off corner [Hz]: `min(50 Hz, f₁)` (the bending modes above the first are gain
    /// stabilised; the first is notched)
    pub rolloff_hz: f64,
    /// −3 dB width of the notch [Hz]: `min(8 Hz, 0.3·f₁)`
    pub notch_bandwidth: f64,
    /// lower edge of the estimator band [Hz]: `min(20 Hz, f₁/3)` (below the first mode as it
    /// falls under thrust)
    pub estimator_band_low: f64,
    /// upper edge [Hz]: `min(400 Hz, 0.45·fs, 10·f₁)`
    pub estimator_band_high: f64,
    /// high-pass corner of the estimator's input [Hz]: the band's lower edge
    pub estimator_highpass_hz: f64,
    /// FRLS forgetting factor of the adaptive notch: `max(λ₀, 1 − f_low/fs)` with f_low the
    /// estimator band's lower edge, so that the memory 1/(1 − λ) spans a period of every
    /// frequency the estimator may track (Eq. 6.4.1)
    pub forgetting: f64,
}

/// Ratio of the control rate to the first bending frequency below which the rate is raised.
pub const FS_PER_FIRST_MODE: f64 = 10.0;

/// The defaults of [`VehicleDefaults`] for a vehicle whose first bending frequency at zero thrust
/// is `first_mode_hz` [Hz].
pub fn vehicle_defaults(first_mode_hz: f64) -> crate::error::CoreResult<VehicleDefaults> {
    crate::error::check_closed(
        "first bending frequency",
        first_mode_hz,
        1e-3,
        1e5,
        "1e-3 <= first bending frequency <= 1e5 Hz",
    )?;
    let d = DEFAULT_LOOP;
    let f1 = first_mode_hz;
    let fs = d.fs.max(FS_PER_FIRST_MODE * f1);
    let low = d.estimator_band_low.min(f1 / 3.0);
    Ok(VehicleDefaults {
        fs,
        bandwidth: d.bandwidth.min(2.0 * core::f64::consts::PI * f1 / 30.0),
        rolloff_hz: d.rolloff_hz.min(f1),
        notch_bandwidth: d.notch_bandwidth.min(0.3 * f1),
        estimator_band_low: low,
        estimator_band_high: d.estimator_band_high.min(0.45 * fs).min(10.0 * f1),
        estimator_highpass_hz: low,
        forgetting: default_forgetting(low, fs),
    })
}

/// The default FRLS forgetting factor for an estimator band whose lower edge is `band_low_hz`
/// at the control rate `fs_hz` (docs/theory.md Eq. 6.25): `max(λ₀, 1 − f_lo/fs)`, the memory
/// spanning a period of the lowest frequency the estimator may track (Eq. 6.4.1).
pub fn default_forgetting(band_low_hz: f64, fs_hz: f64) -> f64 {
    DEFAULT_LOOP
        .forgetting
        .max(crate::notch::min_forgetting(band_low_hz, fs_hz))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_vehicle_keeps_the_paper_loop() {
        // the paper's vehicle: first bending mode 65.56 Hz at zero thrust
        let v = vehicle_defaults(65.5556).unwrap();
        assert_eq!(v.fs, DEFAULT_LOOP.fs);
        assert_eq!(v.bandwidth, DEFAULT_LOOP.bandwidth);
        assert_eq!(v.rolloff_hz, DEFAULT_LOOP.rolloff_hz);
        assert_eq!(v.notch_bandwidth, DEFAULT_LOOP.notch_bandwidth);
        assert_eq!(v.estimator_band_low, DEFAULT_LOOP.estimator_band_low);
        assert_eq!(v.estimator_band_high, DEFAULT_LOOP.estimator_band_high);
        assert_eq!(v.estimator_highpass_hz, DEFAULT_LOOP.estimator_highpass_hz);
        assert_eq!(v.forgetting, DEFAULT_LOOP.forgetting);
    }

    #[test]
    fn a_large_launcher_gets_a_loop_around_its_modes() {
        let v = vehicle_defaults(1.05).unwrap();
        assert_eq!(v.fs, DEFAULT_LOOP.fs);
        assert!((v.bandwidth - 2.0 * core::f64::consts::PI * 0.035).abs() < 1e-12);
        assert!((v.rolloff_hz - 1.05).abs() < 1e-12);
        assert!((v.notch_bandwidth - 0.315).abs() < 1e-12);
        assert!((v.estimator_band_low - 0.35).abs() < 1e-12);
        assert!((v.estimator_band_high - 10.5).abs() < 1e-12);
        // the memory spans a period of the band's lower edge: 1 − 0.35/1000
        assert!((v.forgetting - (1.0 - 0.35 / 1000.0)).abs() < 1e-15);
        // a small stiff vehicle raises the rate
        assert_eq!(vehicle_defaults(300.0).unwrap().fs, 3000.0);
        assert!(vehicle_defaults(f64::NAN).is_err());
    }
}
