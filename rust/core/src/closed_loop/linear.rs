//! Linear analysis of the sampled loop: the discrete closed-loop matrix and its eigenvalues.
//!
//! The loop is linear while the actuator is inside its limits, and the adaptive notch is a fixed
//! notch once its estimate has settled. The closed-loop state is
//! `ξ = [x (plant, exact ZOH), filter states of θT, filter states of θ̇T, ∫e (if ki > 0),
//! δcmd(n−1) (if delay)]`, the filters being the roll-off biquad followed by the notch, both in
//! the transposed direct form II of the simulation. One sample of the loop is `ξ⁺ = A_cl·ξ`, so
//! the loop is stable iff every eigenvalue z of A_cl lies inside the unit circle. Each z maps to
//! the continuous-time growth rate `σ = fs·ln|z|` [1/s] and frequency `f = fs·arg z/(2π)` [Hz]
//! (aliased into [0, fs/2]).

use faer::Mat;

use super::config::{LoopConfig, NotchMode};
use super::elastic::ElasticModel;
use super::plant::ContinuousPlant;
use crate::error::{CoreError, CoreResult};
use crate::notch::NotchCoefficients;
use crate::pitch::Biquad;

/// A SISO discrete state space (row-major A).
#[derive(Debug, Clone)]
struct Siso {
    n: usize,
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
}

impl Siso {
    fn identity() -> Self {
        Self {
            n: 0,
            a: vec![],
            b: vec![],
            c: vec![],
            d: 1.0,
        }
    }

    fn biquad(f: &Biquad) -> Self {
        let (a, b, c, d) = f.state_space();
        Self {
            n: 2,
            a: vec![a[0][0], a[0][1], a[1][0], a[1][1]],
            b: b.to_vec(),
            c: c.to_vec(),
            d,
        }
    }

    /// `self` followed by `next`.
    fn then(&self, next: &Siso) -> Siso {
        let (n1, n2) = (self.n, next.n);
        let n = n1 + n2;
        let mut a = vec![0.0; n * n];
        for i in 0..n1 {
            for j in 0..n1 {
                a[i * n + j] = self.a[i * n1 + j];
            }
        }
        for i in 0..n2 {
            for j in 0..n1 {
                a[(n1 + i) * n + j] = next.b[i] * self.c[j];
            }
            for j in 0..n2 {
                a[(n1 + i) * n + n1 + j] = next.a[i * n2 + j];
            }
        }
        let mut b: Vec<f64> = self.b.clone();
        b.extend(next.b.iter().map(|v| v * self.d));
        let mut c: Vec<f64> = self.c.iter().map(|v| v * next.d).collect();
        c.extend_from_slice(&next.c);
        Siso {
            n,
            a,
            b,
            c,
            d: self.d * next.d,
        }
    }
}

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
    /// Largest growth rate among the eigenvalues with frequency ≥ `min_hz` (`None` if none):
    /// `(σ, f)`.
    pub fn worst(&self, min_hz: f64) -> Option<(f64, f64)> {
        self.growth
            .iter()
            .zip(&self.frequency)
            .filter(|(_, f)| **f >= min_hz)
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

/// The discrete closed-loop matrix and its eigenvalues. For [`NotchMode::Adaptive`] the notch is
/// fixed at `notch_frequency` (Hz; default: the configuration's initial f0) with the configured
/// width; for [`NotchMode::Fixed`] `notch_frequency` overrides f0 if given.
pub fn analyse(
    cfg: &LoopConfig,
    elastic: Option<&ElasticModel>,
    notch_frequency: Option<f64>,
) -> CoreResult<LinearAnalysis> {
    cfg.validate()?;
    let period = 1.0 / cfg.fs;
    let p = ContinuousPlant::new(&cfg.rigid, cfg.actuator.tau, cfg.force_per_rad, elastic);
    let step = p.zoh(period)?;
    let np = step.n;
    let mut chain = Siso::identity();
    if let Some(f) = &cfg.rolloff {
        chain = chain.then(&Siso::biquad(f));
    }
    let notch = match cfg.notch {
        NotchMode::Off => None,
        NotchMode::Fixed { f0, bandwidth } => Some((notch_frequency.unwrap_or(f0), bandwidth)),
        NotchMode::Adaptive(a) => Some((notch_frequency.unwrap_or(a.f0), a.bandwidth)),
    };
    if let Some((f0, bw)) = notch {
        let c = NotchCoefficients::new(f0, bw, cfg.fs)?;
        chain = chain.then(&Siso::biquad(&Biquad::from_ba(c.b(), c.a())));
    }
    let nf = chain.n;
    let g = cfg.controller;
    let has_int = g.ki != 0.0;
    let i_int = np + 2 * nf;
    let i_del = i_int + usize::from(has_int);
    let dim = i_del + cfg.delay_samples;
    let mut m = vec![0.0; dim * dim];
    // u(n) = kp·zθ + kd·zq + ki·I as a row over ξ; z = C s + D y, y = c·x
    let mut urow = vec![0.0; dim];
    for j in 0..np {
        urow[j] = chain.d * (g.kp * p.c_theta[j] + g.kd * p.c_rate[j]);
    }
    for j in 0..nf {
        urow[np + j] = g.kp * chain.c[j];
        urow[np + nf + j] = g.kd * chain.c[j];
    }
    if has_int {
        urow[i_int] = g.ki;
    }
    // plant
    for i in 0..np {
        for j in 0..np {
            m[i * dim + j] = step.phi[i * np + j];
        }
    }
    if cfg.delay_samples == 1 {
        for i in 0..np {
            m[i * dim + i_del] = step.gamma[i];
        }
        m[i_del * dim..(i_del + 1) * dim].copy_from_slice(&urow);
    } else {
        for i in 0..np {
            for j in 0..dim {
                m[i * dim + j] += step.gamma[i] * urow[j];
            }
        }
    }
    // filter chains: s⁺ = A s + B·(c·x)
    for (ch, cvec) in [(0usize, &p.c_theta), (1usize, &p.c_rate)] {
        let off = np + ch * nf;
        for i in 0..nf {
            for j in 0..nf {
                m[(off + i) * dim + off + j] = chain.a[i * nf + j];
            }
            for j in 0..np {
                m[(off + i) * dim + j] = chain.b[i] * cvec[j];
            }
        }
    }
    // integrator I⁺ = I + T·zθ
    if has_int {
        let r = i_int * dim;
        m[r + i_int] = 1.0;
        for j in 0..np {
            m[r + j] += period * chain.d * p.c_theta[j];
        }
        for j in 0..nf {
            m[r + np + j] += period * chain.c[j];
        }
    }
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
