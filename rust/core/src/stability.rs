//! Frequencies versus follower force and the critical force (paper §4.1, Eq. 23).
//!
//! Undamped: q = q̄·e^(iωt) in M q̈ + K(P0) q = 0 gives the eigenvalues μ = ω² of M⁻¹K(P0).
//! The non-dimensional frequency is ω̄ = ω/ω1(0) = √μ/λ1². Instability of the lowest
//! `n_monitor` modes: **divergence** when a real μ crosses 0, **flutter** when two real μ meet and
//! leave the real axis as a complex pair.
//!
//! Damped (modal damping ratios ζ, C = diag(2ζᵢλᵢ²)): the first-order eigenproblem of
//! `[[0, I], [−M⁻¹K, −M⁻¹C]]`; unstable when an eigenvalue s of a monitored mode has Re s > 0.
//! Small damping can *lower* the critical force of a follower-loaded system (the destabilisation
//! paradox), so the damped value does not tend to the undamped one as ζ → 0.
//!
//! **Growth threshold.** The first-order system is solved in the scaled state z = (Ω q, q̇),
//! Ω = diag(ωᵢ(0)) = diag(λᵢ²), i.e. for the similar matrix
//! `A = [[0, Ω], [−M⁻¹K(P0)Ω⁻¹, −M⁻¹C]]` (same eigenvalues). At P0 = 0, ζ = 0 this A is
//! skew-symmetric (M = I, K0 = Ω²), so every eigenvalue has condition number 1, and its entries are
//! O(λ_N²) instead of O(λ_N⁴). The QR algorithm is backward stable: the computed eigenvalues are
//! exact for some A + E with ‖E‖_F ≤ p(n)·ε·‖A‖_F, p(n) a modest multiple of the dimension n = 2N
//! (Wilkinson; Golub & Van Loan §7.5.6), so a simple, well-conditioned eigenvalue is perturbed by at
//! most about 2N·ε·‖A‖_F. A real part below `growth_threshold = 2N·ε·‖A(P0)‖_F` is therefore
//! indistinguishable from zero and is not counted as growth; only Re s above it is. For ζ > 0 the
//! damped modes decay at ≈ ζᵢωᵢ, far above that level down to ζ ≈ 1e-10 (N = 8: ‖A‖_F ≈ 1.4e3,
//! threshold ≈ 5e-12), so the paradox limit ζ → 0⁺ is reached continuously; below, the damped
//! margin sinks into round-off and P0cr moves continuously towards the undamped value. With
//! every ζ = 0 exactly, s = ±i√μ and the undamped test on μ decides: the undamped P0cr.
//!
//! The search steps P0 upward with a step limited by the predicted distance to the nearest
//! event (each indicator — the squared normalised gap of two neighbouring frequencies, the lowest
//! μ, the damped margin −Re s — is linear in P0 near its event, so its linear extrapolation is a
//! reliable forecast), so a flutter window is not stepped over blindly; the bracket is then
//! refined to `rel_tol` by a safeguarded Illinois iteration on the event function, with the
//! stability predicate deciding the bracket.

use crate::error::{CoreError, CoreResult};
use crate::vehicle::{check_count, Vehicle, VehicleRitz, MAX_MODES};
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd;
use faer::{c64, Mat, Par};

/// The Ritz matrices the stability analysis reads (Eq. 12): any model that provides them — a
/// vehicle's [`VehicleRitz`] (the paper's beam among them) or modal matrices from elsewhere
/// ([`crate::vehicle::ModalMatrices`]) — has its frequencies and critical force computed here.
pub trait RitzMatrices {
    /// Number of modes N.
    fn n(&self) -> usize;
    /// Mass matrix M.
    fn mass_matrix(&self) -> &Mat<f64>;
    /// Elastic stiffness K0.
    fn elastic_stiffness(&self) -> &Mat<f64>;
    /// Geometric stiffness G of the axial load per unit thrust.
    fn geometric_stiffness(&self) -> &Mat<f64>;
    /// Follower-force matrix F.
    fn follower_matrix(&self) -> &Mat<f64>;
    /// Damping matrix for modal damping ratios ζ (plus any discrete dashpots).
    fn damping_matrix(&self, zeta: &[f64]) -> Mat<f64>;
    /// ω1(0), the reference of the non-dimensional frequency ω̄ = ω/ω1(0).
    fn omega1(&self) -> f64;
    /// The P0 = 0 frequencies ω̄ᵢ = λᵢ² of the modes.
    fn natural_frequencies(&self) -> Vec<f64>;
    /// Whether the damping matrix has terms beyond the modal ratios (dashpots), so that ζ = 0
    /// is still a damped system.
    fn has_discrete_damping(&self) -> bool {
        false
    }
}

/// Monitored frequencies by default (the paper's 4).
pub const DEFAULT_N_MONITOR: usize = 4;
/// Default search limit of the critical force, P0·L²/EI.
pub const DEFAULT_P0_MAX: f64 = 2000.0;
/// Largest |P0| (and `p0_max`) accepted, P0·L²/EI.
pub const P0_LIMIT: f64 = 1e7;
/// Default relative tolerance on P0cr.
pub const DEFAULT_REL_TOL: f64 = 1e-6;
/// Smallest `rel_tol` accepted (a few ulps of P0cr).
pub const MIN_REL_TOL: f64 = 1e-13;
/// Largest `rel_tol` accepted.
pub const MAX_REL_TOL: f64 = 1e-2;
/// Largest modal damping ratio accepted.
pub const MAX_DAMPING: f64 = 10.0;
/// Default agreement of successive N in [`converged_critical_force`].
pub const DEFAULT_CONVERGENCE_RTOL: f64 = 1e-4;
/// Smallest `rtol` of [`converged_critical_force`].
pub const MIN_CONVERGENCE_RTOL: f64 = 1e-10;
/// Largest `rtol` of [`converged_critical_force`].
pub const MAX_CONVERGENCE_RTOL: f64 = 0.1;
/// Default largest N of [`converged_critical_force`].
pub const DEFAULT_N_MAX: usize = 40;
/// Most configurations of one [`critical_force_many`] call (and of one stability map).
pub const MAX_BATCH: usize = 4_000_000;
/// Outcome code of a configuration whose solve failed (maps and batches only; see [`Kind::code`]).
pub const CODE_FAILED: i8 = -2;
/// Every outcome code with its name: flutter, divergence, none, and `"failed"` (maps only).
pub const OUTCOMES: [(i8, &str); 4] = [
    (0, "flutter"),
    (1, "divergence"),
    (-1, "none"),
    (CODE_FAILED, "failed"),
];

/// Reusable buffers for repeated real eigenvalue problems of one size.
///
/// The eigenvalues come from nalgebra's real Schur decomposition (Householder reduction to
/// Hessenberg form, implicit double-shift QR), about twice as fast as faer's `evd_real` for an
/// 8×8 matrix (1.5× at 16 and 32, on par at 64); both are backward stable, so the growth
/// threshold of the module documentation holds for either. The double-shift QR without exceptional shifts
/// can stall on rare matrices: its sweeps are bounded (30 per eigenvalue, as LAPACK's `dlahqr`),
/// and a matrix it does not finish goes to faer's `evd_real` (sequential, buffers kept here).
pub struct EigenWorkspace {
    a: Mat<f64>,
    re: Diag<f64>,
    im: Diag<f64>,
    buf: MemBuffer,
    out: Vec<c64>,
}

impl EigenWorkspace {
    /// Workspace for n×n matrices.
    pub fn new(n: usize) -> Self {
        let req = evd::evd_scratch::<f64>(
            n,
            evd::ComputeEigenvectors::No,
            evd::ComputeEigenvectors::No,
            Par::Seq,
            Default::default(),
        );
        Self {
            a: Mat::zeros(n, n),
            re: Diag::zeros(n),
            im: Diag::zeros(n),
            buf: MemBuffer::new(req),
            out: Vec::with_capacity(n),
        }
    }

    /// The matrix to fill before [`Self::solve`].
    pub fn matrix_mut(&mut self) -> &mut Mat<f64> {
        &mut self.a
    }

    /// Eigenvalues of the matrix (unsorted).
    pub fn solve(&mut self, what: &'static str) -> CoreResult<&[c64]> {
        if self.a.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
            return Err(CoreError::NoConvergence { what });
        }
        let n = self.a.nrows();
        self.out.clear();
        let m = nalgebra::DMatrix::<f64>::from_fn(n, n, |i, j| self.a[(i, j)]);
        if let Some(schur) = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 30 * n.max(10)) {
            let ev = schur.complex_eigenvalues();
            if ev.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
                self.out.extend(ev.iter().map(|z| c64::new(z.re, z.im)));
                return Ok(&self.out);
            }
        }
        evd::evd_real(
            self.a.as_ref(),
            self.re.as_mut(),
            self.im.as_mut(),
            None,
            None,
            Par::Seq,
            MemStack::new(&mut self.buf),
            Default::default(),
        )
        .map_err(|_| CoreError::NoConvergence { what })?;
        let (re, im) = (self.re.column_vector(), self.im.column_vector());
        for k in 0..re.nrows() {
            self.out.push(c64::new(re[k], im[k]));
        }
        Ok(&self.out)
    }
}

/// Kind of the first instability, or none up to the search limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// two frequencies meet and become complex (dynamic instability)
    Flutter,
    /// a frequency goes through zero (static instability)
    Divergence,
    /// no instability of the monitored modes up to `p0_max` (a result, not an error)
    None,
}

impl Kind {
    /// `"flutter"`, `"divergence"` or `"none"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Kind::Flutter => "flutter",
            Kind::Divergence => "divergence",
            Kind::None => "none",
        }
    }

    /// The outcome code stored in maps: 0 flutter, 1 divergence, −1 none (see [`OUTCOMES`]).
    pub fn code(&self) -> i8 {
        match self {
            Kind::Flutter => 0,
            Kind::Divergence => 1,
            Kind::None => -1,
        }
    }
}

/// The critical follower force and what happens there.
#[derive(Debug, Clone, PartialEq)]
pub struct Critical {
    /// P0cr (non-dimensional, P0·L²/EI); `+inf` for [`Kind::None`]
    pub p0: f64,
    /// flutter, divergence, or none up to `p0_max`
    pub kind: Kind,
    /// the modes involved (1-based, in order of frequency just below P0cr); for divergence
    /// both entries are the diverging mode; (0, 0) for none
    pub modes: (usize, usize),
    /// ω̄ = ω/ω1(0) at P0cr (0 for divergence and none)
    pub frequency: f64,
    /// number of Ritz modes used
    pub n_modes: usize,
    /// the searched range was 0 ≤ P0 ≤ `p0_max`
    pub p0_max: f64,
    /// whether modal damping was included (first-order eigenproblem)
    pub damped: bool,
}

impl Critical {
    fn none(n_modes: usize, p0_max: f64, damped: bool) -> Self {
        Self {
            p0: f64::INFINITY,
            kind: Kind::None,
            modes: (0, 0),
            frequency: 0.0,
            n_modes,
            p0_max,
            damped,
        }
    }
}

/// Options of [`critical_force`].
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalOptions {
    /// how many of the lowest frequencies are monitored (paper: 4)
    pub n_monitor: usize,
    /// modal damping ratios ζᵢ (one per Ritz mode), or `None` for the undamped system
    pub damping: Option<Vec<f64>>,
    /// search limit: no instability below it is the outcome [`Kind::None`]
    pub p0_max: f64,
    /// relative tolerance on P0cr
    pub rel_tol: f64,
}

impl Default for CriticalOptions {
    fn default() -> Self {
        Self {
            n_monitor: DEFAULT_N_MONITOR,
            damping: None,
            p0_max: DEFAULT_P0_MAX,
            rel_tol: DEFAULT_REL_TOL,
        }
    }
}

impl CriticalOptions {
    /// Checks the options for a model of `n` Ritz modes.
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] / [`CoreError::InvalidInput`] naming the option.
    pub fn validate(&self, n: usize) -> CoreResult<()> {
        if self.n_monitor < 1 || self.n_monitor > n {
            return Err(CoreError::InvalidParameter {
                name: "n_monitor",
                allowed: "1 <= n_monitor <= n_modes",
                value: self.n_monitor as f64,
            });
        }
        if !(self.p0_max.is_finite() && self.p0_max > 0.0 && self.p0_max <= P0_LIMIT) {
            return Err(CoreError::InvalidParameter {
                name: "p0_max",
                allowed: "0 < p0_max <= 1e7",
                value: self.p0_max,
            });
        }
        if !(self.rel_tol.is_finite() && self.rel_tol >= MIN_REL_TOL && self.rel_tol <= MAX_REL_TOL)
        {
            return Err(CoreError::InvalidParameter {
                name: "rel_tol",
                allowed: "1e-13 <= rel_tol <= 1e-2",
                value: self.rel_tol,
            });
        }
        if let Some(z) = &self.damping {
            check_damping(z, n)?;
        }
        Ok(())
    }
}

/// Validates modal damping ratios: one per Ritz mode, each finite with 0 ≤ ζ ≤ 10.
pub fn check_damping(zeta: &[f64], n: usize) -> CoreResult<()> {
    if zeta.len() != n {
        return Err(CoreError::InvalidInput {
            name: "damping",
            reason: "needs one damping ratio per Ritz mode",
        });
    }
    check_ratios(zeta)
}

/// The modal damping ratios of `n` modes from one ratio for all or one per mode (the one
/// normaliser of damping input), each checked (0 ≤ ζ ≤ 10, finite).
pub fn damping_ratios(zeta: &[f64], n: usize) -> CoreResult<Vec<f64>> {
    check_ratios(zeta)?;
    match zeta.len() {
        1 => Ok(vec![zeta[0]; n]),
        m if m == n => Ok(zeta.to_vec()),
        _ => Err(CoreError::InvalidInput {
            name: "damping",
            reason: "needs one damping ratio, or one per Ritz mode",
        }),
    }
}

fn check_ratios(zeta: &[f64]) -> CoreResult<()> {
    for &v in zeta {
        if !(v.is_finite() && (0.0..=MAX_DAMPING).contains(&v)) {
            return Err(CoreError::InvalidParameter {
                name: "damping",
                allowed: "0 <= zeta <= 10 for every mode",
                value: v,
            });
        }
    }
    Ok(())
}

/// Validates a follower force value, `|P0| ≤ 1e7` and finite.
pub fn check_p0(p0: f64) -> CoreResult<f64> {
    crate::error::check_closed("p0", p0, -P0_LIMIT, P0_LIMIT, "finite, -1e7 <= p0 <= 1e7")
}

/// M⁻¹K0, M⁻¹G, M⁻¹F precomputed, so that M⁻¹K(P0) costs N² per evaluation.
#[derive(Debug, Clone)]
pub struct Dynamics {
    a0: Mat<f64>,
    ag: Mat<f64>,
    af: Mat<f64>,
    ac: Option<Mat<f64>>,
    omega1: f64,
    /// ωᵢ(0) = λᵢ², the scaling of the first-order state (see the module documentation)
    omega: Vec<f64>,
}

impl Dynamics {
    /// Precomputes from the model (and the damping ratios, if any).
    pub fn new<R: RitzMatrices + ?Sized>(model: &R, damping: Option<&[f64]>) -> CoreResult<Self> {
        let lu = model.mass_matrix().partial_piv_lu();
        let solve = |b: &Mat<f64>| -> Mat<f64> {
            use faer::linalg::solvers::Solve;
            lu.solve(b)
        };
        let a0 = solve(model.elastic_stiffness());
        let ag = solve(model.geometric_stiffness());
        let af = solve(model.follower_matrix());
        let ac = damping.map(|z| solve(&model.damping_matrix(z)));
        for m in [&a0, &ag, &af] {
            if m.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
                return Err(CoreError::NoConvergence {
                    what: "mass matrix solve",
                });
            }
        }
        Ok(Self {
            a0,
            ag,
            af,
            ac,
            omega1: model.omega1(),
            omega: model.natural_frequencies(),
        })
    }

    fn n(&self) -> usize {
        self.a0.nrows()
    }

    /// Entry (i, j) of M⁻¹K(P0) = M⁻¹K0 − P0·M⁻¹G + P0·M⁻¹F.
    #[inline]
    fn entry(&self, i: usize, j: usize, p0: f64) -> f64 {
        self.a0[(i, j)] - p0 * self.ag[(i, j)] + p0 * self.af[(i, j)]
    }

    /// M⁻¹K(P0).
    pub fn system_matrix(&self, p0: f64) -> Mat<f64> {
        let n = self.n();
        Mat::<f64>::from_fn(n, n, |i, j| self.entry(i, j, p0))
    }

    /// μ = ω² (undamped), sorted by real part then imaginary part.
    pub fn mu(&self, p0: f64) -> CoreResult<Vec<c64>> {
        self.mu_with(p0, &mut EigenWorkspace::new(self.n()))
    }

    /// [`Self::mu`] with a caller-held workspace (no allocation beyond the result).
    pub fn mu_with(&self, p0: f64, ws: &mut EigenWorkspace) -> CoreResult<Vec<c64>> {
        let n = self.n();
        {
            let a = ws.matrix_mut();
            for j in 0..n {
                for i in 0..n {
                    a[(i, j)] = self.entry(i, j, p0);
                }
            }
        }
        let mut ev = ws.solve("eigenvalues of M^-1 K(P0)")?.to_vec();
        sort_complex(&mut ev);
        Ok(ev)
    }

    /// Eigenvalues s of the first-order system `[[0, I], [−M⁻¹K, −M⁻¹C]]` (C = 0 if undamped).
    pub fn state_eigenvalues(&self, p0: f64) -> CoreResult<Vec<c64>> {
        self.state_eigenvalues_with(p0, &mut EigenWorkspace::new(2 * self.n()))
    }

    /// [`Self::state_eigenvalues`] with a caller-held 2N workspace.
    pub fn state_eigenvalues_with(&self, p0: f64, ws: &mut EigenWorkspace) -> CoreResult<Vec<c64>> {
        Ok(self.state_eigenvalues_threshold(p0, ws)?.0)
    }

    /// The eigenvalues and the growth threshold 2N·ε·‖A‖_F of the scaled first-order matrix
    /// `A = [[0, Ω], [−M⁻¹K(P0)Ω⁻¹, −M⁻¹C]]` (similar to `[[0, I], [−M⁻¹K, −M⁻¹C]]` by
    /// diag(Ω, I); see the module documentation for why this bounds the round-off in Re s).
    pub fn state_eigenvalues_threshold(
        &self,
        p0: f64,
        ws: &mut EigenWorkspace,
    ) -> CoreResult<(Vec<c64>, f64)> {
        let n = self.n();
        let w = &self.omega;
        let mut norm2 = 0.0;
        {
            let s = ws.matrix_mut();
            for j in 0..2 * n {
                for i in 0..2 * n {
                    let v = match (i < n, j < n) {
                        (true, true) => 0.0,
                        (true, false) => {
                            if i == j - n {
                                w[i]
                            } else {
                                0.0
                            }
                        }
                        (false, true) => -self.entry(i - n, j, p0) / w[j],
                        (false, false) => self.ac.as_ref().map_or(0.0, |c| -c[(i - n, j - n)]),
                    };
                    norm2 += v * v;
                    s[(i, j)] = v;
                }
            }
        }
        let threshold = (2 * n) as f64 * f64::EPSILON * norm2.sqrt();
        let ev = ws.solve("eigenvalues of the first-order system")?.to_vec();
        Ok((ev, threshold))
    }

    /// ω̄ = √μ / ω1(0), sorted by real part (Eq. 23).
    pub fn frequencies(&self, p0: f64) -> CoreResult<Vec<c64>> {
        let mut w: Vec<c64> = self
            .mu(p0)?
            .into_iter()
            .map(|m| m.sqrt() / self.omega1)
            .collect();
        sort_complex(&mut w);
        Ok(w)
    }
}

fn sort_complex(v: &mut [c64]) {
    v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
}

/// The stability state at one P0.
struct Status {
    unstable: Option<(Kind, (usize, usize))>,
    /// indicators, positive while stable, each ≈ linear in P0 near its event (NaN: below the
    /// round-off level, not used for forecasting)
    indicators: Vec<f64>,
    /// the growth threshold of the damped test (0 for the undamped one)
    threshold: f64,
}

impl Dynamics {
    fn status_undamped(
        &self,
        p0: f64,
        n_mon: usize,
        ws: &mut EigenWorkspace,
    ) -> CoreResult<(Status, Vec<c64>)> {
        let mu = self.mu_with(p0, ws)?;
        let n = mu.len();
        let scale = mu
            .iter()
            .take(n_mon.min(n))
            .map(|m| m.norm())
            .fold(self.omega1 * self.omega1, f64::max);
        let is_complex = |m: &c64| m.im.abs() > 1e-10 * scale;
        let mut unstable = None;
        for k in 0..n_mon {
            if is_complex(&mu[k]) {
                // conjugate partner is adjacent (sorted by real part then imaginary part)
                let (a, b) = if k + 1 < n && (mu[k + 1] - mu[k].conj()).norm() < 1e-6 * scale {
                    (k, k + 1)
                } else {
                    (k.saturating_sub(1), k)
                };
                unstable = Some((Kind::Flutter, (a + 1, b + 1)));
                break;
            }
            if mu[k].re < 0.0 {
                unstable = Some((Kind::Divergence, (k + 1, k + 1)));
                break;
            }
        }
        let mut indicators = Vec::with_capacity(n_mon + 1);
        indicators.push(mu[0].re / (self.omega1 * self.omega1));
        for k in 0..n_mon.min(n - 1) {
            let d = (mu[k + 1] - mu[k]) / (mu[k + 1].norm() + mu[k].norm());
            indicators.push((d * d).re);
        }
        Ok((
            Status {
                unstable,
                indicators,
                threshold: 0.0,
            },
            mu,
        ))
    }

    /// Monitored damped eigenvalues: one per mode (Im s ≥ 0), the `n_mon` lowest by |s|.
    fn monitored_damped(
        &self,
        p0: f64,
        n_mon: usize,
        ws: &mut EigenWorkspace,
    ) -> CoreResult<(Vec<c64>, f64)> {
        let (all, threshold) = self.state_eigenvalues_threshold(p0, ws)?;
        let mut s: Vec<c64> = all.into_iter().filter(|z| z.im >= 0.0).collect();
        s.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        s.truncate(n_mon);
        Ok((s, threshold))
    }

    fn status_damped(
        &self,
        p0: f64,
        n_mon: usize,
        ws: &mut EigenWorkspace,
    ) -> CoreResult<(Status, Vec<c64>)> {
        let (s, threshold) = self.monitored_damped(p0, n_mon, ws)?;
        let w1 = self.omega1;
        let mut unstable = None;
        let mut worst = f64::NEG_INFINITY;
        for (k, z) in s.iter().enumerate() {
            // growth only above the round-off level of the eigen-solve (module documentation)
            if z.re > threshold && z.re > worst {
                worst = z.re;
                let kind = if z.im.abs() <= 1e-9 * w1 {
                    Kind::Divergence
                } else {
                    Kind::Flutter
                };
                let partner = nearest_in_frequency(&s, k);
                let pair = if kind == Kind::Divergence {
                    (k + 1, k + 1)
                } else {
                    (k.min(partner) + 1, k.max(partner) + 1)
                };
                unstable = Some((kind, pair));
            }
        }
        // decay margins; within a few thresholds of zero they are round-off, not a trend
        let mut indicators: Vec<f64> = s
            .iter()
            .map(|z| {
                if -z.re > 4.0 * threshold {
                    -z.re / w1
                } else {
                    f64::NAN
                }
            })
            .collect();
        for k in 0..s.len().saturating_sub(1) {
            let d = (s[k + 1].im - s[k].im) / (s[k + 1].norm() + s[k].norm());
            indicators.push(d * d);
        }
        Ok((
            Status {
                unstable,
                indicators,
                threshold,
            },
            s,
        ))
    }
}

fn nearest_in_frequency(s: &[c64], k: usize) -> usize {
    let mut best = if k == 0 { 1.min(s.len() - 1) } else { k - 1 };
    for j in 0..s.len() {
        if j != k && (s[j].im - s[k].im).abs() < (s[best].im - s[k].im).abs() {
            best = j;
        }
    }
    best
}

/// The critical follower force of `model` (see the module documentation).
///
/// No instability of the monitored modes up to `p0_max` is the outcome [`Kind::None`]
/// (`p0 = +inf`, the searched range in `p0_max`).
///
/// # Errors
/// Bad options → [`CoreError::InvalidParameter`]; a failed eigen-solve or refinement →
/// [`CoreError::NoConvergence`].
pub fn critical_force<R: RitzMatrices + ?Sized>(
    model: &R,
    opts: &CriticalOptions,
) -> CoreResult<Critical> {
    let n = model.n();
    opts.validate(n)?;
    // With every ζ = 0 the first-order eigenvalues are exactly s = ±i√μ: the undamped test
    // (on μ, free of the round-off in Re s) decides, and the result is the undamped one.
    let with_damping = opts.damping.is_some();
    let damping = opts
        .damping
        .as_deref()
        .filter(|z| z.iter().any(|&v| v > 0.0) || model.has_discrete_damping());
    let dyn_ = Dynamics::new(model, damping)?;
    let damped = damping.is_some();
    let n_mon = opts.n_monitor;
    let mut ws = EigenWorkspace::new(if damped { 2 * n } else { n });
    let mut status = |p: f64| -> CoreResult<(Status, Vec<c64>)> {
        if damped {
            dyn_.status_damped(p, n_mon, &mut ws)
        } else {
            dyn_.status_undamped(p, n_mon, &mut ws)
        }
    };

    // 1. scan upward with a forecast-limited step
    // the status at the ends of the bracket is kept, not computed again (the same P0 gives the
    // same eigenvalues)
    let (s0, ev0) = status(0.0)?;
    if s0.unstable.is_some() {
        return Err(CoreError::NoConvergence {
            what: "critical force search (already unstable at P0 = 0)",
        });
    }
    let mut p_prev = 0.0;
    let mut ind_prev = s0.indicators.clone();
    let mut p_stable = 0.0;
    let mut at_stable = (s0, ev0);
    let mut h = 2.0_f64;
    let p_unstable;
    let at_unstable;
    loop {
        let h_max = 5.0 + 0.2 * p_prev;
        let h_min = 1e-3 * (1.0 + p_prev);
        h = h.clamp(h_min, h_max);
        let p = (p_prev + h).min(opts.p0_max);
        let (st, ev) = status(p)?;
        if st.unstable.is_some() {
            p_unstable = p;
            at_unstable = (st, ev);
            break;
        }
        // forecast the nearest event from the change of each indicator
        let mut dist = f64::INFINITY;
        for (now, before) in st.indicators.iter().zip(ind_prev.iter()) {
            let slope = (now - before) / (p - p_prev);
            if slope < 0.0 && *now > 0.0 {
                dist = dist.min(now / -slope);
            }
        }
        p_stable = p;
        ind_prev = st.indicators.clone();
        at_stable = (st, ev);
        if p >= opts.p0_max {
            return Ok(Critical::none(n, opts.p0_max, with_damping));
        }
        h = (0.7 * dist).min(2.0 * h);
        p_prev = p;
    }

    // 2. refine the bracket [p_stable, p_unstable]
    let (mut a, mut b) = (p_stable, p_unstable);
    let (mut at_a, mut at_b) = (at_stable, at_unstable);
    let (kind, pair) = at_b.0.unstable.expect("unstable at b");
    let event = |st: &Status, ev: &[c64]| -> f64 {
        match (damped, kind) {
            (false, Kind::Flutter) => {
                let (i, j) = (pair.0 - 1, pair.1 - 1);
                let d = (ev[j] - ev[i]) / (ev[j].norm() + ev[i].norm());
                (d * d).re
            }
            (false, _) => ev[pair.0 - 1].re,
            (true, _) => st.threshold - ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max),
        }
    };
    let (mut fa, mut fb) = (event(&at_a.0, &at_a.1), event(&at_b.0, &at_b.1));
    let mut side = 0i32;
    let mut iter = 0;
    while b - a > opts.rel_tol * b {
        iter += 1;
        if iter > 200 {
            return Err(CoreError::NoConvergence {
                what: "critical force refinement",
            });
        }
        let width = b - a;
        let mut x = if fa.is_finite() && fb.is_finite() && fa > 0.0 && fb < 0.0 && iter % 4 != 0 {
            a + fa * (b - a) / (fa - fb)
        } else {
            0.5 * (a + b)
        };
        // keep the proposal strictly inside, at least a tolerance away from the ends
        let guard = 0.25 * opts.rel_tol * b;
        x = x.clamp(a + guard, b - guard);
        let (st, ev) = status(x)?;
        let fx = event(&st, &ev);
        if st.unstable.is_some() {
            b = x;
            at_b = (st, ev);
            fb = if fx < 0.0 { fx } else { -f64::MIN_POSITIVE };
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = x;
            at_a = (st, ev);
            fa = if fx > 0.0 { fx } else { f64::MIN_POSITIVE };
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
        if b - a > 0.75 * width && iter % 4 == 3 {
            side = 0;
        }
    }

    // 3. classify just above P0cr and read the frequency where the pair meets
    let (st_b, ev_b) = &at_b;
    let (kind, pair) = st_b.unstable.unwrap_or((kind, pair));
    let frequency = match kind {
        Kind::Divergence | Kind::None => 0.0,
        Kind::Flutter => {
            if damped {
                let i = pair.0 - 1;
                let j = pair.1 - 1;
                0.5 * (ev_b[i].im + ev_b[j].im) / dyn_.omega1
            } else {
                let ev_a = &at_a.1;
                let i = pair.0 - 1;
                let j = pair.1 - 1;
                let mu_meet = 0.25 * (ev_a[i].re + ev_a[j].re + ev_b[i].re + ev_b[j].re);
                mu_meet.max(0.0).sqrt() / dyn_.omega1
            }
        }
    };
    Ok(Critical {
        p0: 0.5 * (a + b),
        kind,
        modes: pair,
        frequency,
        n_modes: n,
        p0_max: opts.p0_max,
        damped: with_damping,
    })
}

/// P0cr for increasing numbers of modes `ns` (each a fresh Ritz model of `vehicle`); damping,
/// if any, one ratio for all modes or one per mode of the largest N (then the first N of them).
pub fn convergence(
    vehicle: &Vehicle,
    ns: &[usize],
    opts: &CriticalOptions,
) -> CoreResult<Vec<Critical>> {
    convergence_until(vehicle, ns, opts, crate::parallel::Cancel::never())
}

/// [`convergence`] that stops when `cancel` is set: it looks at the flag before each mode
/// count, and is then [`CoreError::Interrupted`].
pub fn convergence_until(
    vehicle: &Vehicle,
    ns: &[usize],
    opts: &CriticalOptions,
    cancel: &crate::parallel::Cancel,
) -> CoreResult<Vec<Critical>> {
    if ns.is_empty() || ns.len() > MAX_MODES {
        return Err(CoreError::InvalidInput {
            name: "n_modes",
            reason: "needs 1 to 100 mode counts",
        });
    }
    ns.iter()
        .map(|&n| {
            cancel.check()?;
            let model = VehicleRitz::new(vehicle, n)?;
            let mut o = opts.clone();
            if let Some(z) = &opts.damping {
                let z = if z.len() > n { &z[..n] } else { &z[..] };
                o.damping = Some(damping_ratios(z, n)?);
            } else if vehicle.has_dashpots() {
                o.damping = Some(vec![0.0; n]);
            }
            critical_force(&model, &o)
        })
        .collect()
}

/// A converged P0cr: N = 8, 12, 16, … until two successive values agree to `rtol`
/// (at most `n_max` modes). Returns the sequence; its last entry is the converged value.
pub fn converged_critical_force(
    vehicle: &Vehicle,
    opts: &CriticalOptions,
    rtol: f64,
    n_max: usize,
) -> CoreResult<Vec<Critical>> {
    converged_critical_force_until(vehicle, opts, rtol, n_max, crate::parallel::Cancel::never())
}

/// [`converged_critical_force`] that stops when `cancel` is set ([`convergence_until`]).
pub fn converged_critical_force_until(
    vehicle: &Vehicle,
    opts: &CriticalOptions,
    rtol: f64,
    n_max: usize,
    cancel: &crate::parallel::Cancel,
) -> CoreResult<Vec<Critical>> {
    crate::error::check_closed(
        "rtol",
        rtol,
        MIN_CONVERGENCE_RTOL,
        MAX_CONVERGENCE_RTOL,
        "1e-10 <= rtol <= 0.1",
    )?;
    check_count(n_max)?;
    let mut out: Vec<Critical> = Vec::new();
    let mut n = 8usize.max(opts.n_monitor + 1).min(n_max);
    loop {
        let c = convergence_until(vehicle, &[n], opts, cancel)?.remove(0);
        let done = out.last().is_some_and(|p| {
            p.kind == c.kind && (c.kind == Kind::None || (p.p0 - c.p0).abs() <= rtol * c.p0)
        });
        out.push(c);
        if done || n >= n_max {
            return Ok(out);
        }
        n = (n + 4).min(n_max);
    }
}

/// One configuration of a design-space sweep: the paper's jointed beam
/// ([`Vehicle::jointed_beam`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    /// joint position
    pub l1: f64,
    /// rotational joint stiffness
    pub kr: f64,
    /// shear joint stiffness
    pub ks: f64,
}

/// P0cr of many configurations in parallel (rayon; faer runs sequentially inside).
/// Each entry is computed exactly as a single [`critical_force`] call would. Safe in a forked
/// child process (the process's pool, [`crate::parallel`]). Once `cancel` is set no further
/// configuration starts: those are `Err(Interrupted)`, every finished one is kept.
pub fn critical_force_many(
    configs: &[Configuration],
    n_modes: usize,
    opts: &CriticalOptions,
    cancel: &crate::parallel::Cancel,
) -> Vec<CoreResult<Critical>> {
    let one = |c: &Configuration| -> CoreResult<Critical> {
        let beam = Vehicle::jointed_beam(c.l1, c.kr, c.ks)?;
        let model = VehicleRitz::new(&beam, n_modes)?;
        critical_force(&model, opts)
    };
    crate::parallel::map_results_until(configs, cancel, one)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn crit(l1: f64, kr: f64, ks: f64, n: usize) -> Critical {
        let b = Vehicle::jointed_beam(l1, kr, ks).unwrap();
        let m = VehicleRitz::new(&b, n).unwrap();
        critical_force(&m, &CriticalOptions::default()).unwrap()
    }

    #[test]
    fn uniform_beam_flutters_at_beal_value() {
        let c = crit(0.5, 1e10, 1e10, 8);
        assert_eq!(c.kind, Kind::Flutter);
        assert_eq!(c.modes, (1, 2));
        assert!((c.p0 - 109.72).abs() < 0.05, "{c:?}");
        let w = c.frequency * 4.730040745f64.powi(2);
        assert!((w - 23.07).abs() < 0.1, "ω = {w}");
    }

    fn crit_damped(n: usize, zeta: f64) -> Critical {
        let b = Vehicle::jointed_beam(0.2, 3000.0, 3000.0).unwrap();
        let m = VehicleRitz::new(&b, n).unwrap();
        let o = CriticalOptions {
            damping: Some(vec![zeta; n]),
            ..Default::default()
        };
        critical_force(&m, &o).unwrap()
    }

    #[test]
    fn zero_damping_equals_undamped() {
        for n in [8usize, 12, 24] {
            let und = crit(0.2, 3000.0, 3000.0, n);
            let z0 = crit_damped(n, 0.0);
            assert_eq!(und.p0, z0.p0, "N = {n}");
            assert_eq!((und.kind, und.modes), (z0.kind, z0.modes));
            assert!(z0.damped && !und.damped);
        }
    }

    #[test]
    fn vanishing_damping_reaches_the_paradox_limit_continuously() {
        // uniform ζ, N = 8: the destabilisation-paradox limit ζ → 0⁺ is ≈ 103.03
        for z in [1e-10, 1e-8, 1e-6, 1e-4] {
            let c = crit_damped(8, z);
            assert!((c.p0 - 103.0327).abs() < 0.02, "ζ = {z}: {c:?}");
            assert_eq!((c.kind, c.modes), (Kind::Flutter, (1, 2)));
        }
        // a log grid of ζ over [1e-12, 1e-2]: no jump between neighbours, always between the
        // paradox limit and the undamped value
        let und = crit(0.2, 3000.0, 3000.0, 8).p0;
        let mut prev: Option<f64> = None;
        for k in 0..=20 {
            let z = 10f64.powf(-12.0 + 0.5 * k as f64);
            let p = crit_damped(8, z).p0;
            assert!((103.0..=und + 1e-9).contains(&p), "ζ = {z}: {p}");
            if let Some(q) = prev {
                assert!((p - q).abs() < 0.02 * q, "jump at ζ = {z}: {q} -> {p}");
            }
            prev = Some(p);
        }
    }

    #[test]
    fn tiny_damping_at_large_n_is_not_round_off() {
        // formerly 5.0 ("flutter 3-4") and 0.305: round-off in Re s counted as growth
        let c12 = crit_damped(12, 0.0);
        assert!((c12.p0 - 109.3248).abs() < 1e-3, "{c12:?}");
        let c24 = crit_damped(24, 1e-12);
        assert!((103.0..=109.32).contains(&c24.p0), "{c24:?}");
        assert_eq!(c24.modes, (1, 2));
    }

    #[test]
    fn a_cancelled_batch_keeps_what_finished_and_marks_the_rest() {
        let configs: Vec<Configuration> = (0..6)
            .map(|i| Configuration {
                l1: 0.2 + 0.1 * i as f64,
                kr: 3000.0,
                ks: 3000.0,
            })
            .collect();
        let o = CriticalOptions::default();
        let cancel = crate::parallel::Cancel::new();
        let all = critical_force_many(&configs, 8, &o, &cancel);
        assert!(all.iter().all(Result::is_ok));
        assert_eq!(all[0].as_ref().unwrap(), &crit(0.2, 3000.0, 3000.0, 8));
        cancel.cancel();
        let none = critical_force_many(&configs, 8, &o, &cancel);
        assert!(none.iter().all(|r| *r == Err(CoreError::Interrupted)));
    }

    #[test]
    fn stable_up_to_p0_max_is_the_outcome_none() {
        let b = Vehicle::jointed_beam(0.2, 3000.0, 3000.0).unwrap();
        let m = VehicleRitz::new(&b, 8).unwrap();
        for damping in [None, Some(vec![0.01; 8])] {
            let o = CriticalOptions {
                p0_max: 50.0,
                damping,
                ..Default::default()
            };
            let c = critical_force(&m, &o).unwrap();
            assert_eq!(c.kind, Kind::None);
            assert_eq!(c.kind.code(), -1);
            assert!(c.p0.is_infinite() && c.p0 > 0.0);
            assert_eq!((c.p0_max, c.modes, c.frequency), (50.0, (0, 0), 0.0));
        }
    }

    #[test]
    fn outcome_codes_are_distinct_and_named() {
        for k in [Kind::Flutter, Kind::Divergence, Kind::None] {
            assert!(OUTCOMES.contains(&(k.code(), k.as_str())));
        }
        let mut codes: Vec<i8> = OUTCOMES.iter().map(|o| o.0).collect();
        codes.dedup();
        assert_eq!(codes.len(), 4);
    }

    #[test]
    fn paper_case_flutters_near_109_3() {
        let c = crit(0.2, 3000.0, 3000.0, 8);
        assert_eq!(c.kind, Kind::Flutter);
        assert_eq!(c.modes, (1, 2));
        assert!((c.p0 - 109.3).abs() < 0.3, "{c:?}");
    }
}
