//! Floquet stability of the Ritz model under a pulsating thrust (docs/theory.md §11, Eq. P1–P7).
//!
//! ```text
//! M q̈ + C q̇ + [K0 − T(t)(G − F)] q = 0,   T(t) = T0 + T1·cos Ωt,  Ω = 2πf        (P1)
//! ż = (A0 + cos Ωt · B) z,   A0 = [[0, I], [−M⁻¹K(T0), −M⁻¹C]],
//!                            B  = [[0, 0], [T1·M⁻¹(G − F), 0]]                     (P2)
//! ```
//!
//! The monodromy matrix Φ (the state transition over one period 1/f) is integrated by the
//! fourth-order Magnus method on m equal steps h (Gauss points t₁,₂ = tₙ + (½ ∓ √3/6)h,
//! γ₁,₂ = cos Ωt₁,₂):
//!
//! ```text
//! Ωₙ = h·A0 + h/2·(γ₁ + γ₂)·B + √3/12·h²·(γ₂ − γ₁)·[B, A0],   zₙ₊₁ = exp(Ωₙ)·zₙ      (P6)
//! ```
//!
//! The exponential propagates A0 exactly for any h·ω_N, so the step follows the variation of
//! the coefficient, not the stiffest mode. The method is symmetric (error in h⁴, h⁶, …): two runs
//! with m and 2m steps give Φ = (16·Φ₂ₘ − Φₘ)/15 and the error estimate
//! ε = ‖Φ₂ₘ − Φₘ‖_F/(15‖Φ₂ₘ‖_F) (P7); m doubles from [`FIRST_STEPS`] until ε ≤ `tol`.
//! The multipliers are the eigenvalues of Φ; ρ = max|ρᵢ|, growth rate σ = f·ln ρ (P3).
//! The product is renormalised as it grows (its logarithmic scale kept), so that ln ρ stays
//! exact for violently unstable points.

use crate::error::{check_closed, CoreError, CoreResult};
use crate::parallel::Cancel;
use crate::stability::RitzMatrices;
use crate::stability::{check_p0, EigenWorkspace, P0_LIMIT};
use faer::c64;
use nalgebra::DMatrix;

/// Default tolerance ε on the monodromy matrix (Eq. P7).
pub const DEFAULT_TOL: f64 = 1e-10;
/// Smallest tolerance accepted.
pub const MIN_TOL: f64 = 1e-13;
/// Largest tolerance accepted.
pub const MAX_TOL: f64 = 1e-3;
/// Steps per period of the first Magnus run.
pub const FIRST_STEPS: usize = 16;
/// Most steps per period before the monodromy is reported as not converged.
pub const MAX_STEPS: usize = 1 << 14;
/// A point is stable when ln ρ ≤ this (docs/theory.md §11.3).
pub const STABLE_LN_RHO: f64 = 1e-6;
/// Largest pulsation frequency accepted, cycles per unit of t̄.
pub const MAX_FREQUENCY: f64 = 1e6;

/// Options of the monodromy integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloquetOptions {
    /// tolerance ε of Eq. P7
    pub tol: f64,
}

impl Default for FloquetOptions {
    fn default() -> Self {
        Self { tol: DEFAULT_TOL }
    }
}

impl FloquetOptions {
    /// Checks `tol` ([`MIN_TOL`] ≤ tol ≤ [`MAX_TOL`]).
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] naming `tol`.
    pub fn validate(&self) -> CoreResult<()> {
        check_closed("tol", self.tol, MIN_TOL, MAX_TOL, "1e-13 <= tol <= 1e-3").map(|_| ())
    }
}

/// The Floquet multipliers of one pulsating thrust.
#[derive(Debug, Clone, PartialEq)]
pub struct Floquet {
    /// the eigenvalues of the monodromy matrix (2N), sorted by decreasing modulus
    pub multipliers: Vec<c64>,
    /// ln ρ, ρ the spectral radius (kept exact when ρ itself would overflow)
    pub ln_rho: f64,
    /// the period 1/f (t̄)
    pub period: f64,
    /// Magnus steps per period of the finer run
    pub steps: usize,
    /// the error estimate ε of Eq. P7
    pub error: f64,
}

impl Floquet {
    /// ρ = max|ρᵢ|.
    pub fn spectral_radius(&self) -> f64 {
        self.ln_rho.exp()
    }
    /// ln ρ ≤ [`STABLE_LN_RHO`].
    pub fn stable(&self) -> bool {
        self.ln_rho <= STABLE_LN_RHO
    }
    /// σ = ln ρ / period (Eq. P3), per unit of t̄.
    pub fn growth_rate(&self) -> f64 {
        self.ln_rho / self.period
    }
}

/// The system (P2) of a model: M⁻¹K0, M⁻¹(G − F) and M⁻¹C precomputed.
#[derive(Debug, Clone)]
pub struct PulsatingSystem {
    n: usize,
    k0: DMatrix<f64>,
    d: DMatrix<f64>,
    c: Option<DMatrix<f64>>,
}

fn to_na(m: &faer::Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

fn check_amplitude(t1: f64) -> CoreResult<f64> {
    check_closed(
        "amplitude",
        t1,
        -P0_LIMIT,
        P0_LIMIT,
        "finite, -1e7 <= amplitude <= 1e7",
    )
}

fn check_frequency(f: f64) -> CoreResult<f64> {
    if f.is_finite() && f > 0.0 && f <= MAX_FREQUENCY {
        Ok(f)
    } else {
        Err(CoreError::InvalidParameter {
            name: "frequency",
            allowed: "0 < frequency <= 1e6 (cycles per unit of t_bar)",
            value: f,
        })
    }
}

impl PulsatingSystem {
    /// The system of `model`, damped with `model.damping_matrix(ζ)` when `damping` is given.
    ///
    /// # Errors
    /// [`CoreError::NoConvergence`] if the mass matrix cannot be solved.
    pub fn new<R: RitzMatrices + ?Sized>(model: &R, damping: Option<&[f64]>) -> CoreResult<Self> {
        let n = model.n();
        let m = to_na(model.mass_matrix());
        let lu = m.lu();
        let solve = |a: DMatrix<f64>| -> CoreResult<DMatrix<f64>> {
            lu.solve(&a)
                .filter(|x| x.iter().all(|v| v.is_finite()))
                .ok_or(CoreError::NoConvergence {
                    what: "mass matrix solve",
                })
        };
        let g = to_na(model.geometric_stiffness());
        let f = to_na(model.follower_matrix());
        Ok(Self {
            n,
            k0: solve(to_na(model.elastic_stiffness()))?,
            d: solve(g - f)?,
            c: match damping {
                Some(z) => Some(solve(to_na(&model.damping_matrix(z)))?),
                None => None,
            },
        })
    }

    /// Number of Ritz modes N (the state has 2N entries).
    pub fn n(&self) -> usize {
        self.n
    }

    /// M⁻¹K(T0) = M⁻¹K0 − T0·M⁻¹(G − F).
    pub fn stiffness(&self, thrust: f64) -> DMatrix<f64> {
        &self.k0 - &self.d * thrust
    }

    /// M⁻¹C (zeros if undamped).
    pub fn damping(&self) -> DMatrix<f64> {
        self.c
            .clone()
            .unwrap_or_else(|| DMatrix::zeros(self.n, self.n))
    }

    /// A0 of Eq. P2.
    pub fn state_matrix(&self, thrust: f64) -> DMatrix<f64> {
        let n = self.n;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let k = self.stiffness(thrust);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -k[(i, j)];
                if let Some(c) = &self.c {
                    a[(n + i, n + j)] = -c[(i, j)];
                }
            }
        }
        a
    }

    /// B of Eq. P2.
    pub fn pulsation_matrix(&self, amplitude: f64) -> DMatrix<f64> {
        let n = self.n;
        let mut b = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            for j in 0..n {
                b[(n + i, j)] = amplitude * self.d[(i, j)];
            }
        }
        b
    }

    /// The eigenvalues s of A0 (the static first-order problem at T0, Eq. P4).
    ///
    /// # Errors
    /// A bad thrust; a failed eigen-solve.
    pub fn static_eigenvalues(&self, thrust: f64) -> CoreResult<Vec<c64>> {
        check_p0(thrust)?;
        eigenvalues(
            &self.state_matrix(thrust),
            "eigenvalues of the static system",
        )
    }

    /// The eigenvalues μ = ω² of M⁻¹K(T0) (undamped frequencies at the mean thrust).
    ///
    /// # Errors
    /// A bad thrust; a failed eigen-solve.
    pub fn static_mu(&self, thrust: f64) -> CoreResult<Vec<c64>> {
        check_p0(thrust)?;
        let mut mu = eigenvalues(&self.stiffness(thrust), "eigenvalues of M^-1 K(T0)")?;
        mu.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        Ok(mu)
    }

    /// One Magnus run of `m` steps over the period: (Φ / e^scale, scale).
    #[allow(clippy::too_many_arguments)]
    fn magnus(
        &self,
        a0: &DMatrix<f64>,
        b: &DMatrix<f64>,
        comm: &DMatrix<f64>,
        omega: f64,
        period: f64,
        m: usize,
        cancel: &Cancel,
    ) -> CoreResult<(DMatrix<f64>, f64)> {
        let h = period / m as f64;
        let r3 = 3f64.sqrt();
        let (c1, c2) = (0.5 - r3 / 6.0, 0.5 + r3 / 6.0);
        let mut phi = DMatrix::<f64>::identity(2 * self.n, 2 * self.n);
        let mut scale = 0.0;
        for k in 0..m {
            cancel.check()?;
            let tn = k as f64 * h;
            let g1 = (omega * (tn + c1 * h)).cos();
            let g2 = (omega * (tn + c2 * h)).cos();
            let step = a0 * h + b * (0.5 * h * (g1 + g2)) + comm * (r3 / 12.0 * h * h * (g2 - g1));
            phi = step.exp() * phi;
            let norm = phi.norm();
            if norm > 1e100 {
                phi /= norm;
                scale += norm.ln();
            }
        }
        Ok((phi, scale))
    }

    /// The monodromy matrix of Eq. P7 as (Φ / e^scale, scale, steps, ε).
    ///
    /// # Errors
    /// Bad thrust, amplitude, frequency or tolerance (naming it); [`CoreError::NoConvergence`]
    /// when ε stays above `tol` up to [`MAX_STEPS`] steps per period.
    pub fn monodromy(
        &self,
        thrust: f64,
        amplitude: f64,
        frequency: f64,
        opts: &FloquetOptions,
    ) -> CoreResult<(DMatrix<f64>, f64, usize, f64)> {
        self.monodromy_until(thrust, amplitude, frequency, opts, Cancel::never())
    }

    /// [`Self::monodromy`] that stops when `cancel` is set (it looks at the flag at every
    /// Magnus step): [`CoreError::Interrupted`].
    pub fn monodromy_until(
        &self,
        thrust: f64,
        amplitude: f64,
        frequency: f64,
        opts: &FloquetOptions,
        cancel: &Cancel,
    ) -> CoreResult<(DMatrix<f64>, f64, usize, f64)> {
        check_p0(thrust)?;
        check_amplitude(amplitude)?;
        check_frequency(frequency)?;
        opts.validate()?;
        let a0 = self.state_matrix(thrust);
        let b = self.pulsation_matrix(amplitude);
        let comm = &b * &a0 - &a0 * &b;
        let omega = 2.0 * std::f64::consts::PI * frequency;
        let period = 1.0 / frequency;
        let mut m = FIRST_STEPS;
        let (mut coarse, mut s_coarse) = self.magnus(&a0, &b, &comm, omega, period, m, cancel)?;
        while 2 * m <= MAX_STEPS {
            let (fine, s_fine) = self.magnus(&a0, &b, &comm, omega, period, 2 * m, cancel)?;
            let coarse_in_fine = coarse * (s_coarse - s_fine).exp();
            let diff = &fine - &coarse_in_fine;
            let err = diff.norm() / (15.0 * fine.norm());
            if err.is_finite() && err <= opts.tol {
                let phi = &fine + diff / 15.0;
                return Ok((phi, s_fine, 2 * m, err));
            }
            m *= 2;
            (coarse, s_coarse) = (fine, s_fine);
        }
        Err(CoreError::NoConvergence {
            what: "monodromy matrix (more than 16384 Magnus steps per period)",
        })
    }

    /// The Floquet multipliers of T(t) = thrust + amplitude·cos(2π·frequency·t̄).
    ///
    /// # Errors
    /// As [`Self::monodromy`]; a failed eigen-solve.
    pub fn floquet(
        &self,
        thrust: f64,
        amplitude: f64,
        frequency: f64,
        opts: &FloquetOptions,
    ) -> CoreResult<Floquet> {
        self.floquet_until(thrust, amplitude, frequency, opts, Cancel::never())
    }

    /// [`Self::floquet`] that stops when `cancel` is set ([`Self::monodromy_until`]).
    pub fn floquet_until(
        &self,
        thrust: f64,
        amplitude: f64,
        frequency: f64,
        opts: &FloquetOptions,
        cancel: &Cancel,
    ) -> CoreResult<Floquet> {
        let (phi, scale, steps, error) =
            self.monodromy_until(thrust, amplitude, frequency, opts, cancel)?;
        let mut ev = eigenvalues(&phi, "eigenvalues of the monodromy matrix")?;
        ev.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
        let ln_rho = ev[0].norm().ln() + scale;
        let factor = scale.exp();
        Ok(Floquet {
            multipliers: ev.into_iter().map(|z| z * factor).collect(),
            ln_rho,
            period: 1.0 / frequency,
            steps,
            error,
        })
    }

    /// [`Self::floquet`] at each (amplitudes[k], frequencies[k]), in parallel on the process's
    /// pool ([`crate::parallel`]). Once `cancel` is set no point starts and the running ones
    /// stop: those are `Err(Interrupted)`, every finished one is kept.
    ///
    /// # Errors
    /// [`CoreError::InvalidInput`] if the two lengths differ; per point as [`Self::floquet`].
    pub fn floquet_many(
        &self,
        thrust: f64,
        amplitudes: &[f64],
        frequencies: &[f64],
        opts: &FloquetOptions,
        cancel: &Cancel,
    ) -> CoreResult<Vec<CoreResult<Floquet>>> {
        if amplitudes.len() != frequencies.len() {
            return Err(CoreError::InvalidInput {
                name: "frequencies",
                reason: "needs one frequency per amplitude",
            });
        }
        check_p0(thrust)?;
        opts.validate()?;
        let one =
            |&k: &usize| self.floquet_until(thrust, amplitudes[k], frequencies[k], opts, cancel);
        let points: Vec<usize> = (0..amplitudes.len()).collect();
        Ok(crate::parallel::map_results_until(&points, cancel, one))
    }
}

/// Eigenvalues of a real square matrix by the core's bounded real Schur solve.
fn eigenvalues(a: &DMatrix<f64>, what: &'static str) -> CoreResult<Vec<c64>> {
    let n = a.nrows();
    let mut ws = EigenWorkspace::new(n);
    {
        let m = ws.matrix_mut();
        for j in 0..n {
            for i in 0..n {
                m[(i, j)] = a[(i, j)];
            }
        }
    }
    Ok(ws.solve(what)?.to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::{Vehicle, VehicleRitz as RitzModel};

    fn beam(n: usize) -> RitzModel {
        let b = Vehicle::jointed_beam(0.2, 3000.0, 3000.0).unwrap();
        RitzModel::new(&b, n).unwrap()
    }

    #[test]
    fn zero_amplitude_is_the_exponential_of_the_static_system() {
        let r = beam(6);
        for zeta in [None, Some(vec![0.02; 6])] {
            let s = PulsatingSystem::new(&r, zeta.as_deref()).unwrap();
            let t0 = 40.0;
            let f = 3.7;
            let fl = s.floquet(t0, 0.0, f, &FloquetOptions::default()).unwrap();
            let stat = s.static_eigenvalues(t0).unwrap();
            let max_re = stat.iter().map(|z| z.re).fold(f64::MIN, f64::max);
            assert!(
                (fl.ln_rho - max_re / f).abs() < 1e-9,
                "{} vs {}",
                fl.ln_rho,
                max_re / f
            );
            // every multiplier is exp(s/f) of a static eigenvalue
            for z in &fl.multipliers {
                let best = stat
                    .iter()
                    .map(|s| (z - (s / f).exp()).norm())
                    .fold(f64::MAX, f64::min);
                assert!(best < 1e-8, "{z:?}");
            }
            if zeta.is_none() {
                assert!(fl.stable() && fl.ln_rho.abs() < 1e-9);
            }
        }
    }

    #[test]
    fn principal_resonance_of_the_first_mode_is_unstable() {
        let r = beam(6);
        let s = PulsatingSystem::new(&r, None).unwrap();
        let t0 = 20.0;
        let w1 = s.static_mu(t0).unwrap()[0].re.sqrt();
        let f_tip = 2.0 * w1 / (2.0 * std::f64::consts::PI);
        let o = FloquetOptions::default();
        let on = s.floquet(t0, 10.0, f_tip, &o).unwrap();
        assert!(!on.stable(), "{on:?}");
        // the unstable multiplier is real and negative (period 2/f)
        let z = on.multipliers[0];
        assert!(z.re < 0.0 && z.im.abs() < 1e-6 * z.norm(), "{z:?}");
        let off = s.floquet(t0, 10.0, 0.7 * f_tip, &o).unwrap();
        assert!(off.stable(), "{off:?}");
    }

    #[test]
    fn a_cancelled_monodromy_stops_at_its_next_step() {
        let s = PulsatingSystem::new(&beam(4), None).unwrap();
        let o = FloquetOptions::default();
        let cancel = Cancel::new();
        let free = s.floquet_until(30.0, 25.0, 2.3, &o, &cancel).unwrap();
        assert_eq!(free.ln_rho, s.floquet(30.0, 25.0, 2.3, &o).unwrap().ln_rho);
        cancel.cancel();
        let stopped = s.floquet_until(30.0, 25.0, 2.3, &o, &cancel);
        assert_eq!(stopped.unwrap_err(), CoreError::Interrupted);
        let many = s
            .floquet_many(30.0, &[25.0, 10.0], &[2.3, 1.0], &o, &cancel)
            .unwrap();
        assert!(many.iter().all(|r| *r == Err(CoreError::Interrupted)));
    }

    #[test]
    fn error_estimate_is_honest() {
        // the extrapolated monodromy at the default tolerance against a much tighter one
        let r = beam(6);
        let s = PulsatingSystem::new(&r, Some(&[0.01; 6])).unwrap();
        let (a, sa, _, ea) = s
            .monodromy(30.0, 25.0, 2.3, &FloquetOptions::default())
            .unwrap();
        let (b, sb, _, _) = s
            .monodromy(30.0, 25.0, 2.3, &FloquetOptions { tol: 1e-13 })
            .unwrap();
        let d = (&a * sa.exp() - &b * sb.exp()).norm() / (b.norm() * sb.exp());
        assert!(d <= ea.max(1e-13) * 10.0, "difference {d} vs estimate {ea}");
    }

    #[test]
    fn bad_inputs_name_the_parameter() {
        let r = beam(4);
        let s = PulsatingSystem::new(&r, None).unwrap();
        let o = FloquetOptions::default();
        let name = |e: CoreError| match e {
            CoreError::InvalidParameter { name, .. } => name,
            _ => "",
        };
        assert_eq!(
            name(s.floquet(10.0, 1.0, 0.0, &o).unwrap_err()),
            "frequency"
        );
        assert_eq!(
            name(s.floquet(10.0, f64::NAN, 1.0, &o).unwrap_err()),
            "amplitude"
        );
        assert_eq!(
            name(s.floquet(f64::INFINITY, 1.0, 1.0, &o).unwrap_err()),
            "p0"
        );
        let bad = FloquetOptions { tol: 0.0 };
        assert_eq!(name(s.floquet(10.0, 1.0, 1.0, &bad).unwrap_err()), "tol");
        let e = s
            .floquet_many(10.0, &[1.0], &[1.0, 2.0], &o, Cancel::never())
            .unwrap_err();
        assert!(matches!(e, CoreError::InvalidInput { .. }));
    }
}
