//! Operating points of the loop along a thrust sweep, built in the core in one call: the elastic
//! model at each thrust, the paper's airframe around it, the notch centre, then the margins — in
//! parallel on the process's pool ([`crate::parallel`]).

use super::config::{LoopConfig, NotchMode};
use super::elastic::ElasticModel;
use super::linear::analyse;
use super::margins::{margins, LoopMargins, MarginCriteria};
use super::plant::Airframe;
use crate::error::{CoreError, CoreResult};
use crate::vehicle::{Vehicle, VehicleRitz};

/// Where the elastic model at a thrust comes from.
pub trait ElasticSource: Sync {
    /// The SI modal model under the thrust `p0` [N].
    fn elastic_at(&self, p0: f64) -> CoreResult<ElasticModel>;
}

/// A vehicle's Ritz model with the loop's damping and stations ([`Vehicle::elastic_model`]).
#[derive(Debug, Clone, Copy)]
pub struct VehicleSource<'a> {
    /// the vehicle
    pub vehicle: &'a Vehicle,
    /// its Ritz model
    pub ritz: &'a VehicleRitz,
    /// modal damping ratios, one per mode
    pub zeta: &'a [f64],
    /// attitude sensor station [m from the nose]
    pub x_imu: f64,
    /// control force station [m from the nose]
    pub x_force: f64,
}

impl ElasticSource for VehicleSource<'_> {
    fn elastic_at(&self, p0: f64) -> CoreResult<ElasticModel> {
        self.vehicle
            .elastic_model(self.ritz, p0, self.zeta, self.x_imu, self.x_force)
    }
}

/// Where the notch of an operating point sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NotchCentre {
    /// no notch
    Off,
    /// at this frequency [Hz] at every thrust
    At(f64),
    /// at the dominant bending frequency of the loop without notch ([`notch_target`])
    Dominant,
}

/// The frequency [Hz] a default notch goes to on `airframe`: the damped frequency of the least
/// stable closed-loop eigenvalue of the loop without notch whose natural frequency is at least
/// `min_frequency` Hz (the mode the loop drives, on which the adaptive notch settles); if no such
/// mode oscillates, the lowest structural frequency of the airframe, else fs/4. At most 0.45·fs
/// (inside the notch's range).
pub fn notch_target(cfg: &LoopConfig, airframe: &Airframe, min_frequency: f64) -> CoreResult<f64> {
    let mut plain = *cfg;
    plain.notch = NotchMode::Off;
    let la = analyse(&plain, airframe, None)?;
    let f = match la.worst(min_frequency) {
        Some((_, f)) if f.is_finite() && f > 0.0 => f,
        _ => airframe
            .modes
            .iter()
            .map(|(f, _)| *f)
            .filter(|f| *f > 0.0)
            .fold(f64::NAN, f64::min),
    };
    let f = if f.is_finite() { f } else { 0.25 * cfg.fs };
    Ok(f.min(0.45 * cfg.fs))
}

/// One operating point of a sweep: its margins and the notch centre used (`None`: no notch).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// the margins
    pub margins: LoopMargins,
    /// the notch centre [Hz]
    pub notch_frequency: Option<f64>,
}

/// The margins at every thrust of `p0s` [N], the elastic models built from `source` in the core
/// (the paper's airframe around each, [`Airframe::paper`]), in parallel; it stops when `cancel`
/// is set: no thrust starts after it, and the sweep is [`CoreError::Interrupted`]. `cfg`'s notch
/// gives the notch width (its centre is `notch`'s); `min_frequency` [Hz] separates the rigid
/// from the bending eigenvalues for [`NotchCentre::Dominant`].
pub fn margins_sweep_until(
    cfg: &LoopConfig,
    source: &dyn ElasticSource,
    p0s: &[f64],
    notch: NotchCentre,
    min_frequency: f64,
    criteria: &MarginCriteria,
    cancel: &crate::parallel::Cancel,
) -> CoreResult<Vec<SweepPoint>> {
    cfg.validate()?;
    criteria.validate()?;
    if p0s.len() > super::defaults::MAX_BATCH {
        return Err(CoreError::InvalidParameter {
            name: "p0s",
            allowed: "at most 100000 values per call",
            value: p0s.len() as f64,
        });
    }
    if notch != NotchCentre::Off && matches!(cfg.notch, NotchMode::Off) {
        return Err(CoreError::InvalidInput {
            name: "notch",
            reason: "a notch centre needs a configuration with a notch (its width)",
        });
    }
    let one = |p0: &f64| -> CoreResult<SweepPoint> {
        let e = source.elastic_at(*p0)?;
        let airframe = Airframe::paper(&cfg.rigid, cfg.force_per_rad, Some(&e))?;
        let nf = match notch {
            NotchCentre::Off => None,
            NotchCentre::At(f) => Some(f),
            NotchCentre::Dominant => Some(notch_target(cfg, &airframe, min_frequency)?),
        };
        let mut c = *cfg;
        if nf.is_none() {
            c.notch = NotchMode::Off;
        }
        Ok(SweepPoint {
            margins: margins(&c, &airframe, nf, criteria)?,
            notch_frequency: nf,
        })
    };
    crate::parallel::map_results_until(p0s, cancel, one)
        .into_iter()
        .collect()
}

/// [`margins_sweep_until`] with one given elastic model per thrust (models from outside the
/// core).
pub fn margins_sweep_given_until(
    cfg: &LoopConfig,
    models: &[ElasticModel],
    notch: NotchCentre,
    min_frequency: f64,
    criteria: &MarginCriteria,
    cancel: &crate::parallel::Cancel,
) -> CoreResult<Vec<SweepPoint>> {
    // the "thrust" handed to the source is the model's index
    struct Indexed<'a>(&'a [ElasticModel]);
    impl ElasticSource for Indexed<'_> {
        fn elastic_at(&self, i: f64) -> CoreResult<ElasticModel> {
            Ok(self.0[i as usize].clone())
        }
    }
    let idx: Vec<f64> = (0..models.len()).map(|i| i as f64).collect();
    margins_sweep_until(
        cfg,
        &Indexed(models),
        &idx,
        notch,
        min_frequency,
        criteria,
        cancel,
    )
}
