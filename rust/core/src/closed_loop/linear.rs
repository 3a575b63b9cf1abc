//! Linear analysis of the sampled loop: the discrete closed-loop matrix and its eigenvalues.
//!
//! The loop is linear while the actuator is inside its limits, and the adaptive notch is a fixed
//! notch once its estimate has settled. The closed-loop state is
//! `ξ = [x (plant, exact ZOH), filter states of θT, filter states of θ̇T, ∫e (if ki > 0),
//! δcmd(n−1) (if delay)]`, the filters of each channel being its chain (the roll-off, the fixed
//! notches and the loop's notch sections, docs/theory.md Eq. 6.26), all in the transposed direct
//! form II of the simulation. One sample of the loop is `ξ⁺ = A_cl·ξ`, so
//! the loop is stable iff every eigenvalue z of A_cl lies inside the unit circle. Each z maps to
//! the continuous-time growth rate `σ = fs·ln|z|` [1/s] and frequency `f = fs·arg z/(2π)` [Hz]
//! (aliased into [0, fs/2]).

use faer::Mat;

use super::config::LoopConfig;
use super::open_loop::open_loop;
use super::plant::Airframe;
use crate::error::{CoreError, CoreResult};

/// Closed-loop eigen-analysis of one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearAnalysis {
    /// discrete eigenvalues z (re, im)
    pub z: Vec<(f64, f64)>,
    /// growth rates σ = fs·ln|z| [1/s], same order as `z`
    pub growth: Vec<f64>,
    /// frequencies f = fs·|arg z|/(2π) [Hz], same order as `z`
    pub frequency: Vec<f64>,
    /// the closed-loop matrix, row-major
    pub matrix: Vec<f64>,
    /// its dimension
    pub dim: usize,
}

impl LinearAnalysis {
    /// Largest growth rate among the eigenvalues whose natural frequency |s|/(2π) is ≥ `min_hz`
    /// (`None` if none): `(σ, f)`. The natural frequency, not the damped one, so that a real
    /// (divergent) bending pair far above the critical force is still counted.
    pub fn worst(&self, min_hz: f64) -> Option<(f64, f64)> {
        let two_pi = 2.0 * core::f64::consts::PI;
        self.growth
            .iter()
            .zip(&self.frequency)
            .filter(|(g, f)| g.hypot(two_pi * **f) / two_pi >= min_hz)
            .map(|(g, f)| (*g, *f))
            .fold(None, |acc, (g, f)| match acc {
                Some((ga, _)) if ga >= g => acc,
                _ => Some((g, f)),
            })
    }

    /// Spectral radius max|z|.
    pub fn spectral_radius(&self) -> f64 {
        self.z.iter().map(|(r, i)| r.hypot(*i)).fold(0.0, f64::max)
    }
}

/// The discrete closed-loop matrix and its eigenvalues. An adaptive notch or cascade is frozen at
/// its initial centres, `notch_frequency` (Hz) replacing the first section's (for a fixed notch:
/// its f0), each with its configured width (see [`super::open_loop`]).
pub fn analyse(
    cfg: &LoopConfig,
    airframe: &Airframe,
    notch_frequency: Option<f64>,
) -> CoreResult<LinearAnalysis> {
    let ol = open_loop(cfg, airframe, notch_frequency)?;
    let dim = ol.dim;
    let m = ol.closed_loop_matrix();
    let mat = Mat::<f64>::from_fn(dim, dim, |i, j| m[i * dim + j]);
    let ev = mat.eigenvalues().map_err(|_| CoreError::NoConvergence {
        what: "closed-loop eigenvalues",
    })?;
    let mut z = Vec::with_capacity(dim);
    let mut growth = Vec::with_capacity(dim);
    let mut frequency = Vec::with_capacity(dim);
    for e in ev {
        let (re, im) = (e.re, e.im);
        z.push((re, im));
        growth.push(cfg.fs * re.hypot(im).ln());
        frequency.push(cfg.fs * im.atan2(re).abs() / (2.0 * core::f64::consts::PI));
    }
    Ok(LinearAnalysis {
        z,
        growth,
        frequency,
        matrix: m,
        dim,
    })
}
