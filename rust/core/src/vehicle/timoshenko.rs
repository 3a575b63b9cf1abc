//! The Timoshenko member: shear deformation and rotary inertia (docs/theory.md §13).
//!
//! On a piece the fields are the deflection w and the section rotation ψ; with the shear force
//! Q = s·(w′ − ψ) (s = κGA·L²/EI_ref = 1/γ) and the bending moment M = e·ψ′, the free vibration at
//! ω̄² = Ω = λ⁴ is (T.2)
//!
//! ```text
//! w′ = ψ + γ·Q,   ψ′ = M/e,   Q′ = −Ω·μ·w,   M′ = −Q − Ω·j·ψ            (y = (w, ψ, Q, M))
//! ```
//!
//! (j = ρI/(m_ref·L²)). With w, ψ ∝ e^(κs) the wave numbers solve (T.3)
//! κ⁴ + Ω(j/e + μγ)·κ² + (Ωμ/e)(Ωjγ − 1) = 0: κ² = −a² (always oscillatory) and κ² = Λ₊, positive
//! below the cut-off Ω_c = 1/(jγ) and negative above it. The basis of a long piece (T.5) is
//!
//! ```text
//! sin as, cos as                                 (ψ = c_a·cos as, −c_a·sin as, c_a = (a² − Ωμγ)/a)
//! f1 = (w, ψ) = (Λ₊·S, d·C),  f2 = (C, d·S)      (C = cosh √Λ₊s, S = sinh(√Λ₊s)/√Λ₊, d = Λ₊ + Ωμγ)
//! ```
//!
//! C and S entire in Λ₊ (cos and sin/√−Λ₊ above the cut-off, 1 and s at it), replaced by the
//! decaying exponentials e^(−bs), e^(−b(ℓ−s)) (b = √Λ₊) where bℓ > 1, with the determinant of
//! the change of basis carried in the root function (T.6). The member's dynamic stiffness is
//! K = B·A⁻¹ (A the end displacements (w, ψ) of the basis, B the end forces (−Q, −M, Q, M)).
//!
//! A **short** piece, Ω·t(ℓ) < 1/12 with t the Dunkerley bound (T.8) (ν < 1 for a Bernoulli
//! piece), is taken from its transfer matrix T = exp(𝔸ℓ) of (T.2), summed as a Taylor series (no
//! cancellation), K from the blocks of T (T.7); its pole-cancelling factor is det T₁₂·det Φ(0)
//! with the closed form det Φ(0) = c_a·d·e²·(a² + Λ₊)² (T.7), so the root function is the same
//! whichever form a piece takes.
//!
//! The clamped–clamped count J0 (T.9) splits the member into m equal short sub-members, each
//! below its first clamped–clamped frequency by the Dunkerley bound, and counts the negative
//! pivots of the block-tridiagonal dynamic stiffness of their m − 1 inner nodes (the
//! Wittrick–Williams theorem applied inside the member).

use super::layout::Piece;
use crate::error::{CoreError, CoreResult};
use nalgebra::{Matrix2, Matrix4, Vector4};

/// A piece's Ω·t(ℓ) below this is evaluated as short (by its transfer matrix); it is ν < 1 in the
/// Bernoulli limit, like [`super::short_piece::NU_SHORT`].
pub const SHORT: f64 = 1.0 / 12.0;

/// Terms of the Taylor series of the transfer matrix: with Ω·t(ℓ) < 1/12 the eigenvalues of 𝔸ℓ
/// are below 1.2 in modulus and the remainder below 1e-22.
const TAYLOR_TERMS: usize = 26;

/// A uniform Timoshenko piece (non-dimensional): length, e, μ, γ = 1/s, j.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Member {
    /// length ℓ
    pub len: f64,
    /// bending stiffness e
    pub e: f64,
    /// mass per length μ
    pub mu: f64,
    /// shear compliance γ (0: rigid in shear)
    pub gamma: f64,
    /// rotary inertia per length j
    pub rot: f64,
}

/// The wave numbers at one Ω (T.4).
#[derive(Debug, Clone, Copy)]
struct Waves {
    om: f64,
    a: f64,
    ca: f64,
    /// Λ₊, signed
    lp: f64,
    d: f64,
    /// a² + Λ₊ = 2√(h² + Ωμ/e)
    sum: f64,
}

/// The fields of a mode at one point: (w, w′, ψ, ψ′, Q).
pub type Fields = [f64; 5];

/// The member's exact dynamic stiffness at λ.
pub(crate) struct MemberStiffness {
    /// in the station DOFs (w_a, ψ_a/λ, w_b, ψ_b/λ), divided by λ³
    pub(crate) k: [[f64; 4]; 4],
    /// log |pole-cancelling factor| and its sign
    pub(crate) log_det_a: f64,
    pub(crate) sign_a: f64,
    /// end DOFs (w_a, ψ_a, w_b, ψ_b) → mode coefficients
    pub(crate) to_coef: Matrix4<f64>,
}

impl Member {
    /// The member of a piece.
    pub fn of(pc: &Piece) -> Self {
        Self {
            len: pc.len,
            e: pc.e,
            mu: pc.mu,
            gamma: pc.gamma,
            rot: pc.rot,
        }
    }

    /// Dunkerley's bound t(h) ≥ Σ 1/Ωᵢ of a clamped–clamped member of length h (T.8).
    fn trace_bound(&self, h: f64) -> f64 {
        let h2 = h * h;
        self.mu * h2 * h2 / (12.0 * self.e) + 0.5 * (self.mu * self.gamma + self.rot / self.e) * h2
    }

    /// True when the piece is evaluated by its transfer matrix at λ.
    pub fn is_short(&self, lam: f64) -> bool {
        lam.powi(4) * self.trace_bound(self.len) < SHORT
    }

    fn waves(&self, lam: f64) -> Waves {
        let om = lam.powi(4);
        let (e, mu, g, j) = (self.e, self.mu, self.gamma, self.rot);
        let y = om * mu / e;
        let h = 0.5 * om * (j / e - mu * g);
        let root = (h * h + y).sqrt();
        // u = a² − Ωμγ = h + root, d = Λ₊ + Ωμγ = root − h, u·d = y (each without cancellation)
        let (u, d) = if h >= 0.0 {
            (h + root, y / (h + root))
        } else {
            (y / (root - h), root - h)
        };
        let a2 = u + om * mu * g;
        let a = a2.sqrt();
        let lp = d - om * mu * g;
        // Λ₊ = (Ωμ/e)(1 − Ωjγ)/a² where the difference d − Ωμγ cancels
        let lp = if lp.abs() < 0.5 * d {
            y * (1.0 - om * j * g) / a2
        } else {
            lp
        };
        Waves {
            om,
            a,
            ca: u / a,
            lp,
            d,
            sum: 2.0 * root,
        }
    }

    /// True when the second pair is the decaying exponentials (Λ₊ > 0, √Λ₊·ℓ > 1).
    fn exponential(&self, w: &Waves) -> bool {
        w.lp > 0.0 && w.lp.sqrt() * self.len > 1.0
    }

    /// (w, w′, ψ, ψ′, ψ″) of the four basis functions (T.5) at s.
    fn basis(&self, w: &Waves, s: f64) -> [[f64; 5]; 4] {
        let (sn, cs) = (w.a * s).sin_cos();
        let (a, ca, a2) = (w.a, w.ca, w.a * w.a);
        let f0 = [sn, a * cs, ca * cs, -ca * a * sn, -a2 * ca * cs];
        let f1 = [cs, -a * sn, -ca * sn, -ca * a * cs, a2 * ca * sn];
        let (lp, d) = (w.lp, w.d);
        if self.exponential(w) {
            let b = lp.sqrt();
            let e0 = (-b * s).exp();
            let e1 = (-b * (self.len - s)).exp();
            let g0 = [e0, -b * e0, -d / b * e0, d * e0, -lp * d / b * e0];
            let g1 = [e1, b * e1, d / b * e1, d * e1, lp * d / b * e1];
            [f0, f1, g0, g1]
        } else {
            let (c, sh) = cosh_sinh(lp, s);
            let g0 = [lp * sh, lp * c, d * c, d * lp * sh, lp * d * c];
            let g1 = [c, lp * sh, d * sh, d * c, lp * d * sh];
            [f0, f1, g0, g1]
        }
    }

    /// The state matrix 𝔸 of (T.2) at Ω.
    fn state_matrix(&self, om: f64) -> Matrix4<f64> {
        Matrix4::new(
            0.0,
            1.0,
            self.gamma,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0 / self.e,
            -om * self.mu,
            0.0,
            0.0,
            0.0,
            0.0,
            -om * self.rot,
            -1.0,
            0.0,
        )
    }

    /// The transfer matrix exp(𝔸·s) (Taylor series, Horner), y(s) = T·y(0).
    fn transfer(&self, om: f64, s: f64) -> Matrix4<f64> {
        let a = self.state_matrix(om) * s;
        let id = Matrix4::<f64>::identity();
        let mut t = id;
        for k in (1..=TAYLOR_TERMS).rev() {
            t = id + a * t / k as f64;
        }
        t
    }

    /// The exact dynamic stiffness at λ (T.6, T.7).
    pub(crate) fn stiffness(&self, lam: f64) -> CoreResult<MemberStiffness> {
        let fail = CoreError::NoConvergence {
            what: "Timoshenko member dynamic stiffness (trial frequency at a clamped-clamped frequency of a piece)",
        };
        let w = self.waves(lam);
        let (k, log_det_a, sign_a, to_coef) = if self.is_short(lam) {
            let t = self.transfer(w.om, self.len);
            let t11 = t.fixed_view::<2, 2>(0, 0).into_owned();
            let t12 = t.fixed_view::<2, 2>(0, 2).into_owned();
            let t21 = t.fixed_view::<2, 2>(2, 0).into_owned();
            let t22 = t.fixed_view::<2, 2>(2, 2).into_owned();
            let det12 = t12.determinant();
            let inv: Matrix2<f64> = t12.try_inverse().ok_or(fail.clone())?;
            let kaa = inv * t11;
            let kab = -inv;
            let kba = t21 - t22 * inv * t11;
            let kbb = t22 * inv;
            let k = Matrix4::from_fn(|i, j| match (i < 2, j < 2) {
                (true, true) => kaa[(i, j)],
                (true, false) => kab[(i, j - 2)],
                (false, true) => kba[(i - 2, j)],
                (false, false) => kbb[(i - 2, j - 2)],
            });
            // y0 = (d0, f0), f0 = T12⁻¹·(d1 − T11·d0)
            let mut to = Matrix4::<f64>::zeros();
            to[(0, 0)] = 1.0;
            to[(1, 1)] = 1.0;
            for i in 0..2 {
                for j in 0..2 {
                    to[(2 + i, j)] = -kaa[(i, j)];
                    to[(2 + i, 2 + j)] = inv[(i, j)];
                }
            }
            let phi0 = w.ca * w.d * self.e * self.e * w.sum * w.sum;
            (k, det12.abs().ln() + phi0.ln(), det12.signum(), to)
        } else {
            let (am, bm) = self.end_matrices(&w);
            let lu = am.lu();
            let det = lu.determinant();
            let a_inv = lu.try_inverse().ok_or(fail)?;
            let (mut log, mut sign) = (det.abs().ln(), det.signum());
            if self.exponential(&w) {
                // the exponentials from (f1, f2): det = −b·e^(bℓ)/2 (T.6)
                let b = w.lp.sqrt();
                log += b * self.len + (0.5 * b).ln();
                sign = -sign;
            }
            (bm * a_inv, log, sign, a_inv)
        };
        if !k.iter().all(|v| v.is_finite()) {
            return Err(CoreError::NoConvergence {
                what: "Timoshenko member dynamic stiffness (not finite)",
            });
        }
        let dsc = [1.0, lam, 1.0, lam];
        let l3 = lam * lam * lam;
        let kk = core::array::from_fn(|i| {
            core::array::from_fn(|j| dsc[i] * dsc[j] * 0.5 * (k[(i, j)] + k[(j, i)]) / l3)
        });
        Ok(MemberStiffness {
            k: kk,
            log_det_a,
            sign_a,
            to_coef,
        })
    }

    /// A (end displacements (w, ψ) at 0 and ℓ) and B (end forces (−Q, −M) at 0, (Q, M) at ℓ).
    fn end_matrices(&self, w: &Waves) -> (Matrix4<f64>, Matrix4<f64>) {
        let b0 = self.basis(w, 0.0);
        let b1 = self.basis(w, self.len);
        let q = |f: &[f64; 5]| -self.e * f[4] - w.om * self.rot * f[2];
        let m = |f: &[f64; 5]| self.e * f[3];
        let am = Matrix4::from_fn(|i, k| match i {
            0 => b0[k][0],
            1 => b0[k][2],
            2 => b1[k][0],
            _ => b1[k][2],
        });
        let bm = Matrix4::from_fn(|i, k| match i {
            0 => -q(&b0[k]),
            1 => -m(&b0[k]),
            2 => q(&b1[k]),
            _ => m(&b1[k]),
        });
        (am, bm)
    }

    /// The clamped–clamped count J0 at λ: the member's natural frequencies with both ends
    /// clamped below λ (T.9).
    pub(crate) fn clamped_count(&self, lam: f64) -> CoreResult<usize> {
        let om = lam.powi(4);
        // largest h with Ω·t(h) < 1/12: t is a quadratic in h²
        let a4 = om * self.mu / (12.0 * self.e);
        let a2 = 0.5 * om * (self.mu * self.gamma + self.rot / self.e);
        let hh = 2.0 * SHORT / (a2 + (a2 * a2 + 4.0 * a4 * SHORT).sqrt());
        let m = (self.len / hh.sqrt()).floor() as usize + 1;
        if m <= 1 {
            return Ok(0);
        }
        let sub = Member {
            len: self.len / m as f64,
            ..*self
        };
        debug_assert!(sub.is_short(lam));
        let k = sub.stiffness(lam)?.k;
        let blk =
            |r: usize, c: usize| Matrix2::new(k[r][c], k[r][c + 1], k[r + 1][c], k[r + 1][c + 1]);
        let (kaa, kab, kbb) = (blk(0, 0), blk(0, 2), blk(2, 2));
        let diag = kaa + kbb;
        let mut s = diag;
        let mut neg = 0usize;
        for node in 0..m - 1 {
            if node > 0 {
                let inv = s.try_inverse().ok_or(CoreError::NoConvergence {
                    what: "Timoshenko clamped-clamped count (singular pivot)",
                })?;
                s = diag - kab.transpose() * inv * kab;
            }
            let det = s.determinant();
            if !det.is_finite() || det == 0.0 {
                return Err(CoreError::NoConvergence {
                    what: "Timoshenko clamped-clamped count (singular pivot)",
                });
            }
            neg += if det < 0.0 {
                1
            } else if s[(0, 0)] < 0.0 {
                2
            } else {
                0
            };
        }
        Ok(neg)
    }

    /// The largest wave number at λ (a ≥ |√Λ₊|): the quadrature's phase rate.
    pub fn wavenumber(&self, lam: f64) -> f64 {
        self.waves(lam).a
    }

    /// The w-derivative w⁽ᵈ⁾ (d = 0…3) and ψ at s from the fields (T.2): w″ = ψ′ − γΩμw,
    /// w‴ = ψ″ − γΩμw′ with ψ″ = −(Q + Ωjψ)/e.
    pub fn derivative(&self, lam: f64, c: &[f64; 4], s: f64, d: usize) -> f64 {
        let f = self.fields(lam, c, s);
        let om = lam.powi(4);
        match d {
            0 => f[0],
            1 => f[1],
            2 => f[3] - self.gamma * om * self.mu * f[0],
            _ => -(f[4] + om * self.rot * f[2]) / self.e - self.gamma * om * self.mu * f[1],
        }
    }

    /// The fields (w, w′, ψ, ψ′, Q) at s of the mode with coefficients `c` at λ: on a short
    /// piece `c` is the fore-end state (w, ψ, Q, M); otherwise the basis coefficients.
    pub fn fields(&self, lam: f64, c: &[f64; 4], s: f64) -> Fields {
        let w = self.waves(lam);
        if self.is_short(lam) {
            let y = self.transfer(w.om, s) * Vector4::new(c[0], c[1], c[2], c[3]);
            [y[0], y[1] + self.gamma * y[2], y[1], y[3] / self.e, y[2]]
        } else {
            let b = self.basis(&w, s);
            let mut f = [0.0; 5];
            for (ck, bk) in c.iter().zip(&b) {
                for (fi, bi) in f.iter_mut().zip(bk) {
                    *fi += ck * bi;
                }
            }
            // Q = −e·ψ″ − Ω·j·ψ
            f[4] = -self.e * f[4] - w.om * self.rot * f[2];
            f
        }
    }
}

/// (C, S) = (cosh √Λ·s, sinh(√Λ·s)/√Λ), entire in Λ (cos and sin/√−Λ for Λ < 0).
fn cosh_sinh(l: f64, s: f64) -> (f64, f64) {
    let x = l * s * s;
    if x.abs() < 1e-8 {
        (1.0 + 0.5 * x, s * (1.0 + x / 6.0))
    } else if l > 0.0 {
        let b = l.sqrt();
        ((b * s).cosh(), (b * s).sinh() / b)
    } else {
        let b = (-l).sqrt();
        ((b * s).cos(), (b * s).sin() / b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::basis::{clamped_count as bernoulli_count, end_matrices};

    fn member(len: f64, gamma: f64, rot: f64) -> Member {
        Member {
            len,
            e: 1.3,
            mu: 0.8,
            gamma,
            rot,
        }
    }

    /// The basis solves (T.2): w′ − ψ = γ·Q with Q = −eψ″ − Ωjψ, and Q′ = −Ωμw (finite
    /// differences), on both sides of the cut-off.
    #[test]
    fn the_basis_solves_the_field_equations() {
        let m = member(0.7, 2e-3, 1e-3);
        // cut-off Ω_c = 1/(jγ) = 5e5: λ_c ≈ 26.6
        for lam in [3.0, 12.0, 26.0, 27.0, 40.0] {
            let w = m.waves(lam);
            for s in [0.1, 0.35, 0.6] {
                let b = m.basis(&w, s);
                let h = 1e-6;
                let (bp, bm) = (m.basis(&w, s + h), m.basis(&w, s - h));
                for k in 0..4 {
                    let q = |f: &[f64; 5]| -m.e * f[4] - w.om * m.rot * f[2];
                    let scale = b[k].iter().map(|v| v.abs()).fold(0.0, f64::max).max(1.0);
                    let lhs = b[k][1] - b[k][2] - m.gamma * q(&b[k]);
                    assert!(lhs.abs() < 1e-10 * scale, "λ {lam} k {k}: {lhs}");
                    let dq = (q(&bp[k]) - q(&bm[k])) / (2.0 * h);
                    let rhs = -w.om * m.mu * b[k][0];
                    assert!(
                        (dq - rhs).abs() < 1e-6 * scale * w.om,
                        "λ {lam} k {k}: {dq} vs {rhs}"
                    );
                    let dpsi = (bp[k][2] - bm[k][2]) / (2.0 * h);
                    assert!((dpsi - b[k][3]).abs() < 1e-6 * scale, "ψ′ λ {lam} k {k}");
                }
            }
        }
    }

    /// Where both are accurate (Ω·t(ℓ) near 1/12) the transfer-matrix form and the basis form
    /// give the same stiffness and the same pole-cancelling factor.
    #[test]
    fn short_and_long_forms_agree_at_the_switch() {
        for (gamma, rot) in [(0.0, 0.0), (1e-3, 0.0), (0.0, 2e-3), (0.05, 0.01)] {
            let m = member(0.6, gamma, rot);
            // λ with Ω·t = SHORT·(1 ∓ small): evaluate both forms at the same λ
            let mut lo = 0.1;
            let mut hi = 100.0;
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if m.is_short(mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let lam = lo * (1.0 - 1e-9);
            assert!(m.is_short(lam));
            let short = m.stiffness(lam).unwrap();
            // the long form at the same λ: the basis directly
            let w = m.waves(lam);
            let (am, bm) = m.end_matrices(&w);
            let kl = bm * am.try_inverse().unwrap();
            let dsc = [1.0, lam, 1.0, lam];
            let norm = short
                .k
                .iter()
                .flatten()
                .map(|v| v.abs())
                .fold(0.0, f64::max);
            for i in 0..4 {
                for j in 0..4 {
                    let v = dsc[i] * dsc[j] * 0.5 * (kl[(i, j)] + kl[(j, i)]) / lam.powi(3);
                    assert!(
                        (v - short.k[i][j]).abs() < 1e-9 * norm,
                        "γ {gamma} j {rot} ({i},{j}): {v} vs {}",
                        short.k[i][j]
                    );
                }
            }
            let det = am.determinant();
            assert_eq!(det.signum(), short.sign_a);
            assert!((det.abs().ln() - short.log_det_a).abs() < 1e-8);
        }
    }

    /// With γ = j = 0 the member is the Bernoulli–Euler one: the same stiffness as the scaled
    /// basis and the same clamped–clamped count.
    #[test]
    fn bernoulli_limit_is_the_bernoulli_member() {
        let m = member(0.9, 0.0, 0.0);
        let r = (m.mu / m.e).powf(0.25);
        for lam in [2.0, 5.5, 9.0, 17.0, 31.0] {
            let t = m.stiffness(lam).unwrap();
            let beta = r * lam;
            let (am, bm) = end_matrices(beta, m.len);
            let kb = bm * am.try_inverse().unwrap();
            let s = [1.0, 1.0 / r, 1.0, 1.0 / r];
            let f = m.e * r * r * r;
            for i in 0..4 {
                for j in 0..4 {
                    let v = f * s[i] * s[j] * 0.5 * (kb[(i, j)] + kb[(j, i)]);
                    assert!(
                        (v - t.k[i][j]).abs() < 1e-9 * (1.0 + v.abs()),
                        "λ {lam} ({i},{j}): {v} vs {}",
                        t.k[i][j]
                    );
                }
            }
            assert_eq!(
                m.clamped_count(lam).unwrap(),
                bernoulli_count(beta * m.len),
                "λ {lam}"
            );
        }
    }

    /// J0 counts the zeros of det A below λ (the clamped–clamped frequencies, found here by a
    /// fine scan of the sign of det A in the basis form), across the cut-off.
    #[test]
    fn clamped_count_counts_the_zeros_of_det_a() {
        let m = member(1.0, 4e-3, 2e-3);
        // cut-off Ω_c = 1.25e5, λ_c ≈ 18.8
        let sign = |lam: f64| {
            let s = m.stiffness(lam).unwrap();
            s.sign_a
        };
        let mut zeros = 0;
        let mut prev = sign(0.5);
        let mut lam: f64 = 0.5;
        while lam < 30.0 {
            let next = lam + 2e-3;
            let sg = sign(next);
            if sg != prev {
                zeros += 1;
            }
            prev = sg;
            lam = next;
            if (lam * 100.0).round() as i64 % 100 == 0 {
                assert_eq!(m.clamped_count(lam).unwrap(), zeros, "λ {lam}");
            }
        }
        assert!(
            zeros >= 5,
            "{zeros} clamped-clamped frequencies below λ = 30"
        );
    }

    /// The pinned–pinned count J0 + neg(K_ψψ) against the closed-form spectrum of the simply
    /// supported Timoshenko member (both branches of Ω per half-wave number k = nπ/ℓ, and the mode w = 0, ψ = const at the
    /// cut-off, (T.12)),
    /// below and above the cut-off, and its first root located by bisection on the count.
    #[test]
    fn pinned_pinned_count_is_the_closed_form_spectrum() {
        let m = member(1.0, 3e-3, 2e-3);
        let (e, mu, g, j) = (m.e, m.mu, m.gamma, m.rot);
        // n = 0: w = 0, ψ = const, a mode at the cut-off Ω_c = 1/(jγ) itself
        let mut closed: Vec<f64> = vec![1.0 / (j * g)];
        for n in 1..40 {
            let k2 = (n as f64 * std::f64::consts::PI / m.len).powi(2);
            // (μγj/e)·Ω² − (μ/e + k²(j/e + μγ))·Ω + k⁴ = 0
            let (qa, qb, qc) = (mu * g * j / e, mu / e + k2 * (j / e + mu * g), k2 * k2);
            let disc = (qb * qb - 4.0 * qa * qc).sqrt();
            let lo = 2.0 * qc / (qb + disc);
            closed.push(lo);
            closed.push((qb + disc) / (2.0 * qa));
        }
        let count = |lam: f64| {
            let s = m.stiffness(lam).unwrap().k;
            let kpp = Matrix2::new(s[1][1], s[1][3], s[3][1], s[3][3]);
            let det = kpp.determinant();
            let neg = if det < 0.0 {
                1
            } else if kpp[(0, 0)] < 0.0 {
                2
            } else {
                0
            };
            let j0 = if m.is_short(lam) {
                0
            } else {
                m.clamped_count(lam).unwrap()
            };
            j0 + neg
        };
        for lam in [1.0f64, 3.3, 5.0, 8.0, 12.5, 17.0, 21.0, 24.0, 29.0] {
            let om = lam.powi(4);
            let expect = closed.iter().filter(|&&w| w < om).count();
            assert_eq!(count(lam), expect, "λ {lam}");
        }
        // the first root to 1e-12 by bisection on the count
        let (mut lo, mut hi) = (0.5, 8.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if count(mid) >= 1 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let first = closed
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min)
            .powf(0.25);
        assert!((lo - first).abs() < 1e-12 * first, "{lo} vs {first}");
        // the cut-off lies inside the range probed: Ω_c = 1/(jγ)
        assert!((1.0 / (j * g)).powf(0.25) < 29.0);
    }
}
