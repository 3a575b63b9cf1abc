//! The sampled loop broken at the actuator command, and its frequency response.
//!
//! The state is the closed-loop state of [`super::analyse`]
//! `ξ = [x (plant), filter states of θT, filter states of θ̇T, ∫e (if ki > 0), δcmd(n−1) (if delay)]`,
//! each channel's filters its own chain (docs/theory.md Eq. 6.26, 6.28).
//! The input `u` is the command entering the computational delay (or, without delay, the held
//! actuator command); the output is the controller's command with the sign of a negative-feedback
//! loop, `y = −(kp·zθ + kd·zq + ki·∫e)`, so that closing the loop with `u = −y` (negative unit
//! feedback) gives the sampled loop of the simulation with the reference at zero:
//!
//! ```text
//! ξ⁺ = A·ξ + B·u,   y = C·ξ   (D = 0: the command acts from the next sample at the earliest)
//! A_cl = A − B·C     (the closed-loop matrix of the linear analysis)
//! ```
//!
//! The frequency response `L(e^{jωT}) = C (e^{jωT} I − A)⁻¹ B` is evaluated on the Hessenberg
//! form `A = Q H Qᵀ` (one O(n³) reduction, then O(n²) per frequency).

// dense index loops over small matrices read as the equations they implement
#![allow(clippy::needless_range_loop)]

use nalgebra::{Complex, DMatrix, DVector};

use super::config::LoopConfig;
use super::plant::{Airframe, ContinuousPlant, Layout};
use crate::error::CoreResult;
use crate::pitch::Biquad;

/// A SISO discrete state space (row-major A).
#[derive(Debug, Clone)]
pub(crate) struct Siso {
    pub(crate) n: usize,
    pub(crate) a: Vec<f64>,
    pub(crate) b: Vec<f64>,
    pub(crate) c: Vec<f64>,
    pub(crate) d: f64,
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

/// The discrete open loop `(A, B, C, D)` broken at the actuator command (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoop {
    /// state dimension
    pub dim: usize,
    /// A, row-major dim×dim
    pub a: Vec<f64>,
    /// B (dim)
    pub b: Vec<f64>,
    /// C (dim)
    pub c: Vec<f64>,
    /// D (always 0, kept for the realisation)
    pub d: f64,
    /// sample period T [s]
    pub dt: f64,
    /// number of plant states (actuator, rigid, elastic) at the start of ξ
    pub plant_states: usize,
}

impl OpenLoop {
    /// The closed-loop matrix `A − B·C` (negative unit feedback), row-major.
    pub fn closed_loop_matrix(&self) -> Vec<f64> {
        let n = self.dim;
        let mut m = self.a.clone();
        for i in 0..n {
            for j in 0..n {
                m[i * n + j] -= self.b[i] * self.c[j];
            }
        }
        m
    }

    /// An evaluator of the frequency response (Hessenberg reduction done once).
    pub fn response(&self) -> FrequencyResponse {
        let n = self.dim;
        let a = DMatrix::from_row_slice(n, n, &self.a);
        let (q, h) = a.hessenberg().unpack();
        let b = q.transpose() * DVector::from_column_slice(&self.b);
        let c = DVector::from_column_slice(&self.c).transpose() * &q;
        FrequencyResponse {
            n,
            h: (0..n * n).map(|ij| h[(ij / n, ij % n)]).collect(),
            b: b.iter().copied().collect(),
            c: c.iter().copied().collect(),
            d: self.d,
            dt: self.dt,
            work: vec![Complex::new(0.0, 0.0); n * n],
            rhs: vec![Complex::new(0.0, 0.0); n],
        }
    }
}

/// `L(e^{j2πfT})` of an [`OpenLoop`] on its Hessenberg form.
#[derive(Debug, Clone)]
pub struct FrequencyResponse {
    n: usize,
    h: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
    dt: f64,
    work: Vec<Complex<f64>>,
    rhs: Vec<Complex<f64>>,
}

impl FrequencyResponse {
    /// `L` at the frequency `f_hz` (re, im). Gaussian elimination with pivoting between the two
    /// rows a Hessenberg column touches: O(n²). A frequency at a pole on the unit circle gives
    /// non-finite values.
    pub fn at(&mut self, f_hz: f64) -> Complex<f64> {
        let n = self.n;
        if n == 0 {
            return Complex::new(self.d, 0.0);
        }
        let w = 2.0 * core::f64::consts::PI * f_hz * self.dt;
        let z = Complex::new(w.cos(), w.sin());
        let m = &mut self.work;
        for i in 0..n {
            for j in 0..n {
                let v = -self.h[i * n + j];
                m[i * n + j] = if i == j { z + v } else { Complex::new(v, 0.0) };
            }
            self.rhs[i] = Complex::new(self.b[i], 0.0);
        }
        let x = &mut self.rhs;
        for k in 0..n.saturating_sub(1) {
            // rows k and k+1 are the only ones with entries in column k
            if m[(k + 1) * n + k].norm_sqr() > m[k * n + k].norm_sqr() {
                for j in k..n {
                    m.swap(k * n + j, (k + 1) * n + j);
                }
                x.swap(k, k + 1);
            }
            let piv = m[k * n + k];
            if piv.norm_sqr() == 0.0 {
                continue;
            }
            let l = m[(k + 1) * n + k] / piv;
            if l.norm_sqr() != 0.0 {
                for j in k..n {
                    let v = m[k * n + j];
                    m[(k + 1) * n + j] -= l * v;
                }
                let v = x[k];
                x[k + 1] -= l * v;
            }
        }
        for k in (0..n).rev() {
            let mut s = x[k];
            for j in k + 1..n {
                s -= m[k * n + j] * x[j];
            }
            x[k] = s / m[k * n + k];
        }
        let mut y = Complex::new(self.d, 0.0);
        for (c, v) in self.c.iter().zip(x.iter()) {
            y += v * *c;
        }
        y
    }
}

/// The discrete open loop of `cfg` around `airframe` (see [`Airframe`]), broken at the
/// actuator command. Every section of every channel's chain is in it (docs/theory.md Eq. 6.26):
/// an adaptive notch or cascade frozen at its initial centres, `notch_frequency` (Hz) replacing
/// the first one's (for a fixed notch: its f0), each with its configured width.
pub fn open_loop(
    cfg: &LoopConfig,
    airframe: &Airframe,
    notch_frequency: Option<f64>,
) -> CoreResult<OpenLoop> {
    cfg.validate()?;
    let period = 1.0 / cfg.fs;
    let p = ContinuousPlant::new(&cfg.actuator, airframe)?;
    let step = p.zoh(period)?;
    let np = step.n;
    // each channel's chain as one state space (Eq. 6.26): the product of its sections
    let [bt, bq] = cfg.channel_biquads(notch_frequency)?;
    let series = |bqs: &[Biquad]| {
        bqs.iter()
            .fold(Siso::identity(), |c, f| c.then(&Siso::biquad(f)))
    };
    let chains = [series(&bt), series(&bq)];
    let (nt, nq) = (chains[0].n, chains[1].n);
    let g = cfg.controller;
    let has_int = g.ki != 0.0;
    let i_int = np + nt + nq;
    let i_del = i_int + usize::from(has_int);
    let dim = i_del + cfg.delay_samples;
    let mut a = vec![0.0; dim * dim];
    let mut b = vec![0.0; dim];
    // controller command u(n) = kp·zθ + kd·zq + ki·I as a row over ξ; z = C s + D y, y = c·x
    let (ct, cq) = (&chains[0], &chains[1]);
    let mut urow = vec![0.0; dim];
    for j in 0..np {
        urow[j] = if ct.d == cq.d {
            // one chain on both channels: the sum in the order of the paper's loop
            ct.d * (g.kp * p.c_theta[j] + g.kd * p.c_rate[j])
        } else {
            g.kp * ct.d * p.c_theta[j] + g.kd * cq.d * p.c_rate[j]
        };
    }
    for j in 0..nt {
        urow[np + j] = g.kp * ct.c[j];
    }
    for j in 0..nq {
        urow[np + nt + j] = g.kd * cq.c[j];
    }
    if has_int {
        urow[i_int] = g.ki;
    }
    // plant, driven by the delayed command or by the input itself
    for i in 0..np {
        for j in 0..np {
            a[i * dim + j] = step.phi[i * np + j];
        }
    }
    if cfg.delay_samples == 1 {
        for i in 0..np {
            a[i * dim + i_del] = step.gamma[i];
        }
        b[i_del] = 1.0;
    } else {
        b[..np].copy_from_slice(&step.gamma);
    }
    // filter chains: s⁺ = A s + B·(c·x)
    for (off, chain, cvec) in [(np, ct, &p.c_theta), (np + nt, cq, &p.c_rate)] {
        let nf = chain.n;
        for i in 0..nf {
            for j in 0..nf {
                a[(off + i) * dim + off + j] = chain.a[i * nf + j];
            }
            for j in 0..np {
                a[(off + i) * dim + j] = chain.b[i] * cvec[j];
            }
        }
    }
    // integrator I⁺ = I + T·zθ
    if has_int {
        let r = i_int * dim;
        a[r + i_int] = 1.0;
        for j in 0..np {
            a[r + j] += period * ct.d * p.c_theta[j];
        }
        for j in 0..nt {
            a[r + np + j] += period * ct.c[j];
        }
    }
    Ok(OpenLoop {
        dim,
        a,
        b,
        c: urow.iter().map(|v| -v).collect(),
        d: 0.0,
        dt: period,
        plant_states: np,
    })
}

/// The same `L(e^{jωT})` from the loop's structure, O(n) per frequency:
///
/// ```text
/// L(z) = −z^(−d)·[(kp + ki·T/(z − 1))·F_θ(z)·G_θ(z) + kd·F_q(z)·G_q(z)],   d = delay_samples
/// ```
/// (docs/theory.md Eq. 6.28) with `F_θ`, `F_q` each channel's product of its roll-off and notch
/// biquads (Eq. 6.26) and `G_θ`, `G_q` the ZOH plant from
/// the held command to θT, θ̇T. The plant `Φ` is block lower-triangular (the actuator drives the
/// rigid and the elastic blocks, which do not drive each other), so `(zI − Φ)⁻¹Γ` is solved by
/// block substitution: the actuator scalar, the rigid 3×3 block directly (its poles cluster at
/// z = 1, where a modal form would be ill-conditioned) and the elastic block in modal form
/// (`Φe = V Λ V⁻¹`, well separated lightly damped poles). [`open_loop_transfer`] checks the
/// result against the Hessenberg evaluation of the full state space.
#[derive(Debug, Clone)]
pub struct LoopTransfer {
    phi_d: f64,
    gamma_d: f64,
    phi_r: [[f64; 3]; 3],
    phi_rd: [f64; 3],
    gamma_r: [f64; 3],
    ct_r: [f64; 3],
    cq_r: [f64; 3],
    poles: Vec<Complex<f64>>,
    // residues of the elastic block for the inputs Γe (g) and φeδ (d), outputs θT (t), θ̇T (q)
    r_tg: Vec<Complex<f64>>,
    r_td: Vec<Complex<f64>>,
    r_qg: Vec<Complex<f64>>,
    r_qd: Vec<Complex<f64>>,
    filters_t: Vec<Biquad>,
    filters_q: Vec<Biquad>,
    kp: f64,
    kd: f64,
    ki: f64,
    period: f64,
    delay: bool,
}

fn solve3(m: [[Complex<f64>; 3]; 3], b: [Complex<f64>; 3]) -> [Complex<f64>; 3] {
    // Cramer's rule on the 3×3 (well conditioned: zI − Φr with z on the unit circle, f > 0)
    let det = |m: &[[Complex<f64>; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    let mut x = [Complex::new(0.0, 0.0); 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut mk = m;
        for i in 0..3 {
            mk[i][k] = b[i];
        }
        *xk = det(&mk) / d;
    }
    x
}

impl LoopTransfer {
    /// `L` at the frequency `f_hz`.
    #[inline]
    pub fn at(&self, f_hz: f64) -> Complex<f64> {
        let w = 2.0 * core::f64::consts::PI * f_hz * self.period;
        let z = Complex::new(w.cos(), w.sin());
        let zi = z.conj();
        let xd = (z - self.phi_d).inv() * self.gamma_d;
        let mut m = [[Complex::new(0.0, 0.0); 3]; 3];
        let mut rhs = [Complex::new(0.0, 0.0); 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = Complex::new(-self.phi_r[i][j], 0.0);
            }
            m[i][i] += z;
            rhs[i] = xd * self.phi_rd[i] + self.gamma_r[i];
        }
        let xr = solve3(m, rhs);
        let (mut gt, mut gq) = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0));
        for i in 0..3 {
            gt += xr[i] * self.ct_r[i];
            gq += xr[i] * self.cq_r[i];
        }
        for k in 0..self.poles.len() {
            let inv = (z - self.poles[k]).inv();
            gt += (self.r_tg[k] + self.r_td[k] * xd) * inv;
            gq += (self.r_qg[k] + self.r_qd[k] * xd) * inv;
        }
        // the product of each channel's sections (Eq. 6.26)
        let product = |bqs: &[Biquad]| {
            let mut f = Complex::new(1.0, 0.0);
            for bq in bqs {
                let num = zi * (zi * bq.b[2] + bq.b[1]) + bq.b[0];
                let den = zi * (zi * bq.a[1] + bq.a[0]) + 1.0;
                f *= num / den;
            }
            f
        };
        let (ft, fq) = (product(&self.filters_t), product(&self.filters_q));
        let mut prop = Complex::new(self.kp, 0.0);
        if self.ki != 0.0 {
            prop += (z - 1.0).inv() * (self.ki * self.period);
        }
        // Eq. 6.28: each channel through its own chain
        let c = if self.filters_t == self.filters_q {
            ft * (prop * gt + gq * self.kd)
        } else {
            ft * prop * gt + fq * gq * self.kd
        };
        if self.delay {
            -c * zi
        } else {
            -c
        }
    }
}

/// The structured transfer of the loop (see [`LoopTransfer`]), verified against the state space
/// `check` at four frequencies of the bending band; `None` if they differ by more than 1e-7 or
/// the plant is not a first-order actuator before a rigid-plus-elastic airframe ([`Layout`])
/// (then the caller evaluates the state space).
pub fn open_loop_transfer(
    cfg: &LoopConfig,
    airframe: &Airframe,
    notch_frequency: Option<f64>,
    check: &mut FrequencyResponse,
) -> CoreResult<Option<LoopTransfer>> {
    use super::plant::DELTA;
    use faer::linalg::solvers::Solve;
    use faer::{c64, Mat};
    const THETA: usize = 1;
    const ETA: usize = 4;
    if cfg.actuator.states() != 1 || !matches!(airframe.layout, Layout::RigidElastic { .. }) {
        return Ok(None);
    }
    let period = 1.0 / cfg.fs;
    let p = ContinuousPlant::new(&cfg.actuator, airframe)?;
    let step = p.zoh(period)?;
    let n = step.n;
    let ph = |i: usize, j: usize| step.phi[i * n + j];
    let ne = n - ETA;
    let mut phi_r = [[0.0; 3]; 3];
    let mut phi_rd = [0.0; 3];
    let mut gamma_r = [0.0; 3];
    let mut ct_r = [0.0; 3];
    let mut cq_r = [0.0; 3];
    for i in 0..3 {
        for j in 0..3 {
            phi_r[i][j] = ph(THETA + i, THETA + j);
        }
        phi_rd[i] = ph(THETA + i, DELTA);
        gamma_r[i] = step.gamma[THETA + i];
        ct_r[i] = p.c_theta[THETA + i];
        cq_r[i] = p.c_rate[THETA + i];
    }
    let (mut poles, mut r_tg, mut r_td, mut r_qg, mut r_qd) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    if ne > 0 {
        let phi_e = Mat::<f64>::from_fn(ne, ne, |i, j| ph(ETA + i, ETA + j));
        let Ok(evd) = phi_e.eigen() else {
            return Ok(None);
        };
        let (u, s) = (evd.U(), evd.S());
        let mut rhs = Mat::<c64>::zeros(ne, 2);
        for i in 0..ne {
            rhs[(i, 0)] = c64::new(step.gamma[ETA + i], 0.0);
            rhs[(i, 1)] = c64::new(ph(ETA + i, DELTA), 0.0);
        }
        let w = u.partial_piv_lu().solve(&rhs);
        let cx = |a: c64| Complex::new(a.re, a.im);
        for k in 0..ne {
            let (mut ct, mut cq) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
            for i in 0..ne {
                ct += u[(i, k)] * p.c_theta[ETA + i];
                cq += u[(i, k)] * p.c_rate[ETA + i];
            }
            poles.push(cx(s[k]));
            r_tg.push(cx(ct * w[(k, 0)]));
            r_td.push(cx(ct * w[(k, 1)]));
            r_qg.push(cx(cq * w[(k, 0)]));
            r_qd.push(cx(cq * w[(k, 1)]));
        }
    }
    let [filters_t, filters_q] = cfg.channel_biquads(notch_frequency)?;
    let g = cfg.controller;
    let lt = LoopTransfer {
        phi_d: ph(DELTA, DELTA),
        gamma_d: step.gamma[DELTA],
        phi_r,
        phi_rd,
        gamma_r,
        ct_r,
        cq_r,
        poles,
        r_tg,
        r_td,
        r_qg,
        r_qd,
        filters_t,
        filters_q,
        kp: g.kp,
        kd: g.kd,
        ki: g.ki,
        period,
        delay: cfg.delay_samples == 1,
    };
    let nyq = 0.5 * cfg.fs;
    // in the bending band, where the state space is well conditioned (near z = 1 the rigid poles
    // cost it ~1e-7; the structured form is exact there to round-off)
    for frac in [0.04, 0.13, 0.41, 0.87] {
        let f = frac * nyq;
        let (a, b) = (lt.at(f), check.at(f));
        let close = (a - b).norm() <= 1e-7 * b.norm().max(1e-300);
        if !close {
            return Ok(None);
        }
    }
    Ok(Some(lt))
}
