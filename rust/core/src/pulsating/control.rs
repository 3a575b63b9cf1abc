//! The direction-controlled follower thrust (docs/theory.md §10, Eq. C1–C2).
//!
//! A gimbal turns the thrust from the tail normal by δ = −g·ψ(x_s), ψ the elastic rotation at
//! the sensor x_s. The transverse thrust component is then −P0·(y′(1) − g·y′(x_s)), so the
//! follower matrix of the Ritz model becomes
//!
//! ```text
//! F_c = F − g·F_s,   (F_s)_ij = φi(1)·φj′(x_s)     (test function i with the tail deflection)
//! ```
//!
//! Sign convention: as [`crate::stability`], K(P0) = K0 − P0·G + P0·F_c. g = 0 is the follower;
//! g = 1 with the sensor at the tail gives F_c = 0, the thrust on the undeformed axis
//! (conservative, K symmetric).

use crate::error::{check_closed, CoreError, CoreResult};
use crate::parallel::Cancel;
use crate::stability::RitzMatrices;
use crate::stability::{critical_force, Critical, CriticalOptions};
use faer::Mat;

/// Largest |gain| accepted.
pub const MAX_GAIN: f64 = 100.0;

/// The control law δ = −gain·ψ(sensor): `sensor` is the position x̄_s (0 nose, 1 tail).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectionControl {
    /// the gain g (dimensionless, rad of gimbal per rad of elastic rotation)
    pub gain: f64,
    /// the sensor position x̄_s
    pub sensor: f64,
}

impl DirectionControl {
    /// Checks the gain (finite, |g| ≤ [`MAX_GAIN`]) and the sensor position (0 ≤ x̄_s ≤ 1).
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] naming `gain` or `sensor_x`.
    pub fn new(gain: f64, sensor: f64) -> CoreResult<Self> {
        check_gain(gain)?;
        check_closed("sensor_x", sensor, 0.0, 1.0, "0 <= sensor_x <= 1 (x/L)")?;
        Ok(Self { gain, sensor })
    }
}

/// A model whose follower matrix is replaced by F − g·F_s (Eq. C2); everything else is the
/// wrapped model's.
#[derive(Debug, Clone)]
pub struct ControlledFollower<'a, R: RitzMatrices + ?Sized> {
    inner: &'a R,
    f: Mat<f64>,
}

/// F − gain·tip·slopeᵀ, the follower matrix of Eq. C2 from the tail deflections `tip` = φ(1)
/// and the sensor slopes `slope` = φ′(x_s).
fn controlled_matrix(f: &Mat<f64>, gain: f64, tip: &[f64], slope: &[f64]) -> Mat<f64> {
    Mat::from_fn(f.nrows(), f.ncols(), |i, j| {
        f[(i, j)] - gain * tip[i] * slope[j]
    })
}

/// A gain: finite, |g| ≤ [`MAX_GAIN`].
fn check_gain(gain: f64) -> CoreResult<f64> {
    check_closed(
        "gain",
        gain,
        -MAX_GAIN,
        MAX_GAIN,
        "finite, -100 <= gain <= 100",
    )
}

fn check_vectors(n: usize, tip: &[f64], slope: &[f64]) -> CoreResult<()> {
    for (name, v) in [("tip", tip), ("sensor_slope", slope)] {
        if v.len() != n || v.iter().any(|x| !x.is_finite()) {
            return Err(CoreError::InvalidInput {
                name,
                reason: "needs one finite mode value per Ritz mode",
            });
        }
    }
    Ok(())
}

impl<'a, R: RitzMatrices + ?Sized> ControlledFollower<'a, R> {
    /// The model under `gain` with the tail deflections `tip` (φᵢ(1)) and the sensor slopes
    /// `slope` (φᵢ′(x_s)) of its modes.
    ///
    /// # Errors
    /// [`CoreError::InvalidInput`] if `tip` or `slope` is not one finite value per mode;
    /// [`CoreError::InvalidParameter`] for a gain out of range.
    pub fn new(inner: &'a R, gain: f64, tip: &[f64], slope: &[f64]) -> CoreResult<Self> {
        check_gain(gain)?;
        check_vectors(inner.n(), tip, slope)?;
        Ok(Self {
            inner,
            f: controlled_matrix(inner.follower_matrix(), gain, tip, slope),
        })
    }
}

impl<R: RitzMatrices + ?Sized> RitzMatrices for ControlledFollower<'_, R> {
    fn n(&self) -> usize {
        self.inner.n()
    }
    fn mass_matrix(&self) -> &Mat<f64> {
        self.inner.mass_matrix()
    }
    fn elastic_stiffness(&self) -> &Mat<f64> {
        self.inner.elastic_stiffness()
    }
    fn geometric_stiffness(&self) -> &Mat<f64> {
        self.inner.geometric_stiffness()
    }
    /// F − g·F_s (Eq. C2).
    fn follower_matrix(&self) -> &Mat<f64> {
        &self.f
    }
    fn damping_matrix(&self, zeta: &[f64]) -> Mat<f64> {
        self.inner.damping_matrix(zeta)
    }
    fn omega1(&self) -> f64 {
        self.inner.omega1()
    }
    fn natural_frequencies(&self) -> Vec<f64> {
        self.inner.natural_frequencies()
    }
    fn has_discrete_damping(&self) -> bool {
        self.inner.has_discrete_damping()
    }
}

/// The critical force of `model` under each (gain, sensor) pair: `gains` (length G) and the
/// sensor slopes `slopes` (S rows of φ′(x_s), one per sensor position), row-major over (gain,
/// sensor), computed in parallel on the process's pool ([`crate::parallel`]), each entry exactly
/// as one [`critical_force`] call. Once `cancel` is set no further entry starts: those are
/// `Err(Interrupted)`, every finished one is kept.
///
/// # Errors
/// The outer error for bad vectors; a per-point error for a gain out of range or a failed solve.
pub fn critical_force_map<R: RitzMatrices + Sync + ?Sized>(
    model: &R,
    tip: &[f64],
    gains: &[f64],
    slopes: &[Vec<f64>],
    opts: &CriticalOptions,
    cancel: &Cancel,
) -> CoreResult<Vec<CoreResult<Critical>>> {
    for s in slopes {
        check_vectors(model.n(), tip, s)?;
    }
    opts.validate(model.n())?;
    let ns = slopes.len();
    let one = |&k: &usize| -> CoreResult<Critical> {
        let c = ControlledFollower::new(model, gains[k / ns], tip, &slopes[k % ns])?;
        critical_force(&c, opts)
    };
    let points: Vec<usize> = (0..gains.len() * ns).collect();
    Ok(crate::parallel::map_results_until(&points, cancel, one))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::Kind;
    use crate::vehicle::{Vehicle, VehicleRitz as RitzModel};

    fn beam() -> RitzModel {
        let b = Vehicle::jointed_beam(0.5, 1e8, 1e8).unwrap();
        RitzModel::new(&b, 8).unwrap()
    }

    fn tip_slope(r: &RitzModel, xs: f64) -> (Vec<f64>, Vec<f64>) {
        let n = r.n();
        let tip = (0..n).map(|i| r.modes.value(i, 1.0, 0)).collect();
        let slope = (0..n).map(|i| r.modes.value(i, xs, 1)).collect();
        (tip, slope)
    }

    #[test]
    fn zero_gain_is_the_follower_exactly() {
        let r = beam();
        let (tip, slope) = tip_slope(&r, 0.3);
        let c = ControlledFollower::new(&r, 0.0, &tip, &slope).unwrap();
        let o = CriticalOptions::default();
        assert_eq!(
            critical_force(&c, &o).unwrap(),
            critical_force(&r, &o).unwrap()
        );
    }

    #[test]
    fn unit_gain_at_the_tail_removes_the_follower_term() {
        let r = beam();
        let (tip, slope) = tip_slope(&r, 1.0);
        let c = ControlledFollower::new(&r, 1.0, &tip, &slope).unwrap();
        let f = c.follower_matrix();
        let scale = (0..8).map(|i| r.f[(i, i)].abs()).fold(0.0, f64::max);
        assert!(scale > 1.0);
        for i in 0..8 {
            for j in 0..8 {
                assert!(
                    f[(i, j)].abs() <= 1e-12 * scale,
                    "F_c[{i},{j}] = {}",
                    f[(i, j)]
                );
            }
        }
        // conservative: the uniform beam no longer flutters (it flutters at 109.7 without control)
        let o = CriticalOptions::default();
        let k = critical_force(&c, &o).unwrap();
        assert_ne!(k.kind, Kind::Flutter, "{k:?}");
    }

    #[test]
    fn map_entries_equal_single_calls() {
        let r = beam();
        let (tip, s1) = tip_slope(&r, 0.2);
        let (_, s2) = tip_slope(&r, 0.9);
        let gains = [0.0, 0.5, 1.0];
        let o = CriticalOptions::default();
        let m = critical_force_map(
            &r,
            &tip,
            &gains,
            &[s1.clone(), s2.clone()],
            &o,
            Cancel::never(),
        )
        .unwrap();
        assert_eq!(m.len(), 6);
        for (k, got) in m.iter().enumerate() {
            let s = if k % 2 == 0 { &s1 } else { &s2 };
            let c = ControlledFollower::new(&r, gains[k / 2], &tip, s).unwrap();
            assert_eq!(got.as_ref().unwrap(), &critical_force(&c, &o).unwrap());
        }
    }

    #[test]
    fn bad_inputs_name_the_parameter() {
        let r = beam();
        let (tip, slope) = tip_slope(&r, 0.3);
        let e = ControlledFollower::new(&r, f64::NAN, &tip, &slope).unwrap_err();
        assert!(matches!(
            e,
            CoreError::InvalidParameter { name: "gain", .. }
        ));
        let e = ControlledFollower::new(&r, 1.0, &tip[..3], &slope).unwrap_err();
        assert!(matches!(e, CoreError::InvalidInput { name: "tip", .. }));
        let e = DirectionControl::new(0.5, 1.5).unwrap_err();
        assert!(matches!(
            e,
            CoreError::InvalidParameter {
                name: "sensor_x",
                ..
            }
        ));
    }
}
