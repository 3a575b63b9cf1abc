//! Exact dynamic stiffness of the vehicle's chain and the Wittrick–Williams count.
//!
//! At a trial λ (ω̄ = λ²) each piece has wavenumber β = r·λ. Its exact dynamic stiffness in the
//! piece DOFs (w, θ/β) at both ends, divided by β³, is K̂ = B·A⁻¹ (A: end displacements, B:
//! conjugate end forces of the scaled basis of [`super::basis`]); in the station DOFs (w, θ/λ),
//! divided by λ³, it is e·r³·R·K̂·R with R = diag(1, 1/r, 1, 1/r). A point mass adds −λ·M̄ on w
//! and −λ³·J̄ on θ/λ; a joint adds the springs κs = k̄s/λ³ and κr = k̄r/λ between its two
//! stations.
//!
//! **Scaled DOFs.** Each station's (w, θ/λ) is a combination of the assembled DOFs z, built nose
//! to tail by the recurrence
//!
//! ```text
//! long piece (ν ≥ 1) or short and soft (e/h³ ≤ STIFF):  u_b = own DOFs
//! short stiff piece (ν < 1, e/h³ > STIFF), h = λℓ:      w_b = w_a + h·(θ_a/λ) + h^(3/2)·ẑw,
//!                                                       θ_b/λ = θ_a/λ + h^(1/2)·ẑθ
//! stiff spring (κ > STIFF):                             u_aft = u_fore + κ^(−1/2)·d
//! soft spring:                                          u_aft = own DOF, κ·(u_fore − u_aft)²
//! rigid sense:                                          u_aft = u_fore (shared)
//! ```
//!
//! (a unit-triangular map z → stations, times the diagonal scales). A short stiff piece enters
//! in its fore DOFs and scaled relative DOFs ẑ by the power series of [`super::short_piece`]:
//! its rigid block is O(ν⁴) inertia computed directly, its relative block O(e) — so the piece's
//! stiffness e/h³ never meets the O(1) entries of its neighbours in a subtraction, and no entry
//! of the assembled matrix is larger than O(1)·max(e) however short the piece. A short soft
//! piece (e/h³ ≤ STIFF) is taken back to station DOFs from the series (≤ STIFF·ε). Likewise a
//! stiff spring is its difference DOF d scaled to a unit diagonal (the spring κ·(d/√κ)² = d²).
//! The congruence keeps the inertia (the count) and multiplies det by Π scale², which the root
//! function divides out, so it is the same function of λ whichever form a piece takes.
//!
//! The assembled matrix (lower-triangle entries, in groups of DOFs nose to tail) is eliminated
//! block by block along the vehicle on the reused buffers of a [`Workspace`]
//! ([`super::banded`], docs/theory.md §14: blocks (14.1), Schur complements (14.2), pivots
//! (14.4), singular pivot blocks carried (14.5)); by Sylvester's law (14.3) its number of
//! negative eigenvalues is Σ neg(Dₛ) over the pivots, and the Wittrick–Williams count of the
//! elastic natural frequencies below λ is
//!
//! ```text
//! J(λ) = Σ_pieces J0(β·ℓ) + Σ_s neg(Dₛ) − 2        (the two rigid-body modes at λ = 0)
//! ```
//!
//! with J0 the clamped–clamped count of a uniform member (0 on a short piece, ν < 4.73).
//!
//! The dense Bunch–Kaufman LBLᵀ of the whole matrix ([`Factorisation::DenseLblt`]) is kept as
//! the reference the block elimination is tested and benchmarked against.
//!
//! The root function is det(K)·Π det(A_p): det(K) = Π det(Dₛ) has poles at the clamped
//! frequencies of the pieces, which the factors det(A_p) cancel (on a short piece det A_p =
//! −4·e^(−ν)·(1 − cos ν·cosh ν) by its series). It is returned as a sign and a logarithm, so
//! that no vehicle overflows it. Because the relative DOFs keep the two rigid-body eigenvalues
//! exact at any λ (≈ −λ·M̄ against O(1) entries, not against O(1/ν³)), the count is trustworthy
//! down to the search floor whatever the pieces' lengths.

use super::banded::Banded;
use super::basis::{clamped_count, end_matrices};
use super::layout::{Link, Vehicle};
use super::short_piece;
use super::timoshenko::Member;
use crate::error::{CoreError, CoreResult};
use nalgebra::{Matrix2, Matrix4, Vector2};

/// One piece's scaled dynamic stiffness in station DOFs and det(A).
pub(crate) struct PieceStiffness {
    pub(crate) a: Matrix2<f64>,
    pub(crate) b: Matrix2<f64>,
    pub(crate) c: Matrix2<f64>,
    /// log |det A| and its sign
    pub(crate) log_det_a: f64,
    pub(crate) sign_a: f64,
    /// A⁻¹ (piece DOFs → basis coefficients)
    pub(crate) a_inv: Matrix4<f64>,
}

/// Exact dynamic stiffness of a uniform piece at wavenumber β = r·λ (see the module docs).
pub(crate) fn piece_stiffness(beta: f64, len: f64, e: f64, r: f64) -> CoreResult<PieceStiffness> {
    let (am, bm) = end_matrices(beta, len);
    let lu = am.lu();
    let det = lu.determinant();
    let a_inv = lu.try_inverse().ok_or(CoreError::NoConvergence {
        what: "piece dynamic stiffness (trial frequency at a clamped-clamped frequency of a piece)",
    })?;
    let k = bm * a_inv;
    let s = [1.0, 1.0 / r, 1.0, 1.0 / r];
    let f = e * r * r * r;
    let kk = |i: usize, j: usize| f * s[i] * s[j] * 0.5 * (k[(i, j)] + k[(j, i)]);
    Ok(PieceStiffness {
        a: Matrix2::new(kk(0, 0), kk(0, 1), kk(1, 0), kk(1, 1)),
        b: Matrix2::new(kk(0, 2), kk(0, 3), kk(1, 2), kk(1, 3)),
        c: Matrix2::new(kk(2, 2), kk(2, 3), kk(3, 2), kk(3, 3)),
        log_det_a: det.abs().ln(),
        sign_a: det.signum(),
        a_inv,
    })
}

/// Springs stiffer than this (scaled κ) are carried as the difference DOF d = u_aft − u_fore,
/// scaled by 1/√κ, so that their κ never meets the O(1) entries in a subtraction.
const STIFF_SPRING: f64 = 1e2;

/// The result of one factorisation at λ.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Factor {
    /// Wittrick–Williams count of elastic frequencies below λ
    pub(crate) count: usize,
    /// sign of the root function det(K)·Π det(A_p)
    pub(crate) sign: f64,
    /// log |det(K)·Π det(A_p)|
    pub(crate) log_abs: f64,
}

/// A station DOF (w or θ/λ) as a linear combination of the assembled DOFs: a range of
/// (DOF, coefficient) pairs in [`Combos`].
pub(crate) type Combo = core::ops::Range<usize>;

/// The (DOF, coefficient) pairs of all station combinations, in one buffer.
#[derive(Debug, Default, Clone)]
pub(crate) struct Combos(Vec<(usize, f64)>);

impl Combos {
    /// A new combination Σ aₚ·(combination p) + Σ c·z_i (equal DOFs merged).
    fn sum(&mut self, parts: &[(f64, &Combo)], units: &[(usize, f64)]) -> Combo {
        let start = self.0.len();
        for &(a, r) in parts {
            for idx in r.clone() {
                let (i, c) = self.0[idx];
                self.add(start, i, a * c);
            }
        }
        for &(i, c) in units {
            self.add(start, i, c);
        }
        start..self.0.len()
    }

    fn add(&mut self, start: usize, i: usize, c: f64) {
        match self.0[start..].iter_mut().find(|e| e.0 == i) {
            Some(e) => e.1 += c,
            None => self.0.push((i, c)),
        }
    }

    /// The pairs of one combination.
    pub(crate) fn get(&self, c: &Combo) -> &[(usize, f64)] {
        &self.0[c.clone()]
    }
}

/// Adds the local block `kl` on the local DOFs `dofs` (each a combination of assembled DOFs):
/// K += Lᵀ·kl·L, as lower-triangle entries of the banded matrix.
fn scatter<const N: usize>(k: &mut Banded, combos: &Combos, dofs: [&Combo; N], kl: &[[f64; N]; N]) {
    for (a, da) in dofs.iter().enumerate() {
        for (b, db) in dofs.iter().enumerate() {
            let v = kl[a][b];
            if v == 0.0 {
                continue;
            }
            for &(i, ci) in combos.get(da) {
                for &(j, cj) in combos.get(db) {
                    if i >= j {
                        k.add(i, j, ci * v * cj);
                    }
                }
            }
        }
    }
}

/// Buffers of the assembly and the block-tridiagonal elimination at one λ, reused from one
/// trial λ to the next (no allocation once they have grown to the vehicle's size).
#[derive(Debug, Default, Clone)]
pub struct Workspace {
    combos: Combos,
    stations: Vec<[Combo; 2]>,
    relative: Vec<Option<[(usize, f64); 2]>>,
    band: Banded,
}

impl Workspace {
    /// Empty buffers (they grow on the first factorisation).
    pub fn new() -> Self {
        Self::default()
    }
}

/// Which elimination factorises the dynamic stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Factorisation {
    /// block-tridiagonal elimination on reused buffers (docs/theory.md §14), the default
    #[default]
    BlockTridiagonal,
    /// dense Bunch–Kaufman LBLᵀ of the whole matrix (faer): the reference the block
    /// elimination is checked and benchmarked against
    DenseLblt,
}

/// What the assembly returns besides the matrix.
struct AsmInfo {
    n: usize,
    j0: usize,
    log_det_a: f64,
    sign_a: f64,
}

/// The assembled dynamic stiffness at λ in the DOFs z of the module docs: every station's
/// (w, θ/λ) is a combination of them, a short piece's relative DOFs are two of them.
pub(crate) struct Assembled {
    pub(crate) k: faer::Mat<f64>,
    /// the combinations' pairs
    pub(crate) combos: Combos,
    /// per station: (w, θ/λ) as combinations of the DOFs
    pub(crate) stations: Vec<[Combo; 2]>,
    /// per piece short at λ: its relative DOFs (δw, δθ/λ) as (DOF, scale) pairs
    pub(crate) relative: Vec<Option<[(usize, f64); 2]>>,
    pub(crate) j0: usize,
    /// log |Π det A_p| − 2·Σ log(DOF scales), so that det(K_z)·Π det A_p is the root function
    pub(crate) log_det_a: f64,
    pub(crate) sign_a: f64,
}

impl Vehicle {
    /// Number of DOFs of the assembled dynamic stiffness: 2 per station, a rigid sense of a joint
    /// sharing its DOF.
    pub(crate) fn dof_count(&self) -> usize {
        2 + self
            .links
            .iter()
            .map(|l| match *l {
                Link::Piece(_) => 2,
                Link::Joint { ks, kr, .. } => {
                    usize::from(ks != f64::INFINITY) + usize::from(kr != f64::INFINITY)
                }
            })
            .sum::<usize>()
    }

    /// Assembles the dynamic stiffness at λ (see the module docs).
    fn assemble_into(&self, lam: f64, ws: &mut Workspace) -> CoreResult<AsmInfo> {
        let n = self.dof_count();
        let Workspace {
            combos: cb,
            stations,
            relative,
            band: k,
        } = ws;
        cb.0.clear();
        stations.clear();
        relative.clear();
        relative.resize(self.pieces.len(), None);
        k.clear(n);
        k.group(0);
        let s0 = [cb.sum(&[], &[(0, 1.0)]), cb.sum(&[], &[(1, 1.0)])];
        stations.push(s0);
        let mut next = 2;
        let mut j0 = 0;
        let mut log_det_a = 0.0;
        let mut sign_a = 1.0;
        for (si, link) in self.links.iter().enumerate() {
            let [fw, ft] = stations[si].clone();
            k.group(next);
            let aft: [Combo; 2] = match *link {
                Link::Piece(ip) => {
                    let pc = &self.pieces[ip];
                    let beta = pc.r * lam;
                    let nu = beta * pc.len;
                    let h = lam * pc.len;
                    if pc.is_timoshenko() {
                        // (T.6, T.7, T.9) in the station DOFs (w, ψ/λ)
                        let mb = Member::of(pc);
                        if !mb.is_short(lam) {
                            j0 += mb.clamped_count(lam)?;
                        }
                        let m = mb.stiffness(lam)?;
                        log_det_a += m.log_det_a;
                        sign_a *= m.sign_a;
                        let w = cb.sum(&[], &[(next, 1.0)]);
                        let t = cb.sum(&[], &[(next + 1, 1.0)]);
                        next += 2;
                        scatter(k, cb, [&fw, &ft, &w, &t], &m.k);
                        [w, t]
                    } else if short_piece::is_short(nu) && pc.e / (h * h * h) > STIFF_SPRING {
                        // (SR.4) in (w_a, θ_a/λ, ẑw, ẑθ): e/h³·D·K_ξ·D
                        let (kx, _) = short_piece::stiffness_xi(nu);
                        let (sw, st) = (h * h.sqrt(), h.sqrt());
                        let d = [1.0, h, h * st, h * st];
                        let f = pc.e / (h * h * h);
                        let kl: [[f64; 4]; 4] = core::array::from_fn(|i| {
                            core::array::from_fn(|j| f * d[i] * kx[i][j] * d[j])
                        });
                        // kl is in the scaled ẑ; the stations carry δw = sw·ẑw, δθ/λ = st·ẑθ
                        let zw = cb.sum(&[], &[(next, 1.0)]);
                        let zt = cb.sum(&[], &[(next + 1, 1.0)]);
                        scatter(k, cb, [&fw, &ft, &zw, &zt], &kl);
                        relative[ip] = Some([(next, sw), (next + 1, st)]);
                        // log |det A| − 2·log(sw·st), sign −1 (no clamped frequency below ν = 1)
                        log_det_a += short_piece::log_det_a_scaled(nu, pc.r);
                        sign_a = -sign_a;
                        // w_b = w_a + h·θ_a/λ + δw, θ_b/λ = θ_a/λ + δθ/λ
                        let w = cb.sum(&[(1.0, &fw), (h, &ft)], &[(next, sw)]);
                        let t = cb.sum(&[(1.0, &ft)], &[(next + 1, st)]);
                        next += 2;
                        [w, t]
                    } else if short_piece::is_short(nu) {
                        // short but not stiff (e/h³ ≤ STIFF_SPRING): the series stiffness taken
                        // back to station DOFs costs at most ~STIFF_SPRING·ε
                        let kq = short_piece::stiffness_ends(nu);
                        let d = [1.0, h, 1.0, h];
                        let f = pc.e / (h * h * h);
                        let kl: [[f64; 4]; 4] = core::array::from_fn(|i| {
                            core::array::from_fn(|j| f * d[i] * kq[i][j] * d[j])
                        });
                        let w = cb.sum(&[], &[(next, 1.0)]);
                        let t = cb.sum(&[], &[(next + 1, 1.0)]);
                        next += 2;
                        scatter(k, cb, [&fw, &ft, &w, &t], &kl);
                        log_det_a += short_piece::log_det_a(nu).0;
                        sign_a = -sign_a;
                        [w, t]
                    } else {
                        j0 += clamped_count(nu);
                        let m = piece_stiffness(beta, pc.len, pc.e, pc.r)?;
                        log_det_a += m.log_det_a;
                        sign_a *= m.sign_a;
                        let w = cb.sum(&[], &[(next, 1.0)]);
                        let t = cb.sum(&[], &[(next + 1, 1.0)]);
                        next += 2;
                        let kl: [[f64; 4]; 4] = core::array::from_fn(|i| {
                            core::array::from_fn(|j| match (i < 2, j < 2) {
                                (true, true) => m.a[(i, j)],
                                (true, false) => m.b[(i, j - 2)],
                                (false, true) => m.b[(j, i - 2)],
                                (false, false) => m.c[(i - 2, j - 2)],
                            })
                        });
                        scatter(k, cb, [&fw, &ft, &w, &t], &kl);
                        [w, t]
                    }
                }
                Link::Joint { ks, kr, .. } => {
                    let mut out = [fw.clone(), ft.clone()];
                    for (c, (kk, pow)) in [(ks, 3), (kr, 1)].into_iter().enumerate() {
                        if kk == f64::INFINITY {
                            continue; // rigid: the aft station shares the fore one's DOF
                        }
                        let fore = out[c].clone();
                        let kap = kk / lam.powi(pow);
                        let q = next;
                        next += 1;
                        out[c] = if kap > STIFF_SPRING {
                            // u_aft = u_fore + d/√κ: the spring is κ·(d/√κ)² = d²
                            let s = 1.0 / kap.sqrt();
                            k.add(q, q, 1.0);
                            log_det_a -= 2.0 * s.ln();
                            cb.sum(&[(1.0, &fore)], &[(q, s)])
                        } else {
                            let u = cb.sum(&[], &[(q, 1.0)]);
                            scatter(k, cb, [&fore, &u], &[[kap, -kap], [-kap, kap]]);
                            u
                        };
                    }
                    out
                }
            };
            stations.push(aft);
        }
        debug_assert_eq!(next, n);
        for (st, c) in self.stations.iter().zip(stations.iter()) {
            if st.mass != 0.0 || st.inertia != 0.0 {
                let kl = [[-lam * st.mass, 0.0], [0.0, -lam * lam * lam * st.inertia]];
                scatter(k, cb, [&c[0], &c[1]], &kl);
            }
        }
        Ok(AsmInfo {
            n,
            j0,
            log_det_a,
            sign_a,
        })
    }

    /// Assembles the dynamic stiffness at λ (see the module docs) as a dense matrix, with the
    /// station combinations (for the null vectors and the dense reference).
    pub(crate) fn assemble(&self, lam: f64) -> CoreResult<Assembled> {
        let mut ws = Workspace::new();
        let info = self.assemble_into(lam, &mut ws)?;
        let n = info.n;
        let mut k = faer::Mat::<f64>::zeros(n, n);
        for &(i, j, v) in ws.band.entries() {
            k[(i, j)] += v;
            if i != j {
                k[(j, i)] += v;
            }
        }
        Ok(Assembled {
            k,
            combos: ws.combos,
            stations: ws.stations,
            relative: ws.relative,
            j0: info.j0,
            log_det_a: info.log_det_a,
            sign_a: info.sign_a,
        })
    }

    /// Factorises the dynamic stiffness at λ by the block-tridiagonal elimination of
    /// [`super::banded`] (docs/theory.md §14: the count by (14.3)–(14.4), the root function by
    /// the product of the pivots' determinants (14.3)), on the buffers of `ws`; at a zero pivot
    /// of the last block (14.6) by the dense reference.
    pub(crate) fn factor_with(&self, lam: f64, ws: &mut Workspace) -> CoreResult<Factor> {
        let info = self.assemble_into(lam, ws)?;
        let Ok(inertia) = ws.band.factor(info.n) else {
            // a zero pivot in the last block (14.6): det K = 0 to round-off, where the sign the
            // round-off gives the last pivot decides the count; the dense LBLᵀ, whose
            // interchanges range over the whole matrix, decides it as before (or fails, and the
            // search moves λ)
            return self.factor_dense(lam);
        };
        Ok(Factor {
            count: (info.j0 + inertia.neg).saturating_sub(2),
            sign: info.sign_a * inertia.sign,
            log_abs: info.log_det_a + inertia.log_abs,
        })
    }

    /// [`Self::factor_with`] or [`Self::factor_dense`], as `method` says.
    pub(crate) fn factor_by(
        &self,
        lam: f64,
        method: Factorisation,
        ws: &mut Workspace,
    ) -> CoreResult<Factor> {
        match method {
            Factorisation::BlockTridiagonal => self.factor_with(lam, ws),
            Factorisation::DenseLblt => self.factor_dense(lam),
        }
    }

    /// [`Self::factor_with`] on fresh buffers.
    pub(crate) fn factor(&self, lam: f64) -> CoreResult<Factor> {
        self.factor_with(lam, &mut Workspace::new())
    }

    /// The dense reference: Bunch–Kaufman LBLᵀ of the whole assembled matrix (faer), inertia by
    /// Sylvester's law.
    pub(crate) fn factor_dense(&self, lam: f64) -> CoreResult<Factor> {
        use faer::dyn_stack::{MemBuffer, MemStack};
        use faer::linalg::cholesky::lblt::factor as bk;
        let fail = CoreError::NoConvergence {
            what: "Wittrick-Williams count (trial frequency at a singular pivot)",
        };
        let asm = self.assemble(lam)?;
        let n = asm.k.nrows();
        let mut a = asm.k;
        let mut sub = faer::diag::Diag::<f64>::zeros(n);
        let mut perm = vec![0usize; n];
        let mut perm_inv = vec![0usize; n];
        let params: faer::Spec<bk::LbltParams, f64> = Default::default();
        let mut buf = MemBuffer::new(bk::cholesky_in_place_scratch::<usize, f64>(
            n,
            faer::Par::Seq,
            params,
        ));
        bk::cholesky_in_place(
            a.as_mut(),
            sub.as_mut(),
            &mut perm,
            &mut perm_inv,
            faer::Par::Seq,
            MemStack::new(&mut buf),
            params,
        );
        let sub = sub.column_vector();
        let mut neg = 0usize;
        let mut log_abs = asm.log_det_a;
        let mut sign = asm.sign_a;
        let mut i = 0;
        while i < n {
            if i + 1 < n && sub[i] != 0.0 {
                let (p, q, r) = (a[(i, i)], sub[i], a[(i + 1, i + 1)]);
                let det = p * r - q * q;
                if !det.is_finite() || det == 0.0 {
                    return Err(fail);
                }
                neg += if det < 0.0 {
                    1
                } else if p < 0.0 {
                    2
                } else {
                    0
                };
                log_abs += det.abs().ln();
                sign *= det.signum();
                i += 2;
            } else {
                let d = a[(i, i)];
                if !d.is_finite() || d == 0.0 {
                    return Err(fail);
                }
                neg += usize::from(d < 0.0);
                log_abs += d.abs().ln();
                sign *= d.signum();
                i += 1;
            }
        }
        Ok(Factor {
            count: (asm.j0 + neg).saturating_sub(2),
            sign,
            log_abs,
        })
    }

    /// The number of elastic natural frequencies ω̄ᵢ = λᵢ² with λᵢ < `lam`.
    pub fn count_below(&self, lam: f64) -> CoreResult<usize> {
        if !(lam.is_finite() && lam > 0.0) {
            return Err(CoreError::InvalidParameter {
                name: "lam",
                allowed: "finite, lam > 0",
                value: lam,
            });
        }
        Ok(self.factor(lam)?.count)
    }

    /// `mult` orthonormal null vectors of the dynamic stiffness at the root λ (in the assembled
    /// DOFs), returned as station vectors (w, θ/λ) with the short pieces' relative DOFs: inverse
    /// iteration for a simple root (checked by its residual), the SVD otherwise.
    pub(crate) fn null_vectors(&self, lam: f64, mult: usize) -> CoreResult<Vec<NullVector>> {
        let fail = CoreError::NoConvergence {
            what: "mode shape (null vector of the dynamic stiffness)",
        };
        let asm = self.assemble(lam)?;
        let n = asm.k.nrows();
        let k = nalgebra::DMatrix::<f64>::from_fn(n, n, |i, j| asm.k[(i, j)]);
        let mut found: Vec<nalgebra::DVector<f64>> = Vec::new();
        if mult == 1 {
            let lu = k.clone().lu();
            let mut x = nalgebra::DVector::<f64>::from_fn(n, |i, _| 1.0 + 0.1 * (i as f64).sin());
            let mut ok = true;
            for _ in 0..3 {
                match lu.solve(&x) {
                    Some(y) if y.iter().all(|v| v.is_finite()) && y.amax() > 0.0 => {
                        x = &y / y.amax();
                    }
                    _ => {
                        ok = false;
                        break;
                    }
                }
            }
            let scale = k.abs().row_sum().max();
            if ok && (&k * &x).amax() <= 1e-9 * scale {
                found.push(x);
            }
        }
        if found.is_empty() {
            let svd = k.try_svd(false, true, 1e-15, 10_000).ok_or(fail.clone())?;
            let v_t = svd.v_t.ok_or(fail)?;
            let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
            order.sort_by(|&p, &q| svd.singular_values[p].total_cmp(&svd.singular_values[q]));
            for &r in &order[..mult] {
                found.push(v_t.row(r).transpose());
            }
        }
        // station DOFs from their combinations, and the short pieces' relative DOFs
        Ok(found
            .into_iter()
            .map(|y| {
                let dot = |c: &Combo| {
                    asm.combos
                        .get(c)
                        .iter()
                        .map(|&(i, a)| a * y[i])
                        .sum::<f64>()
                };
                let u: Vec<Vector2<f64>> = asm
                    .stations
                    .iter()
                    .map(|c| Vector2::new(dot(&c[0]), dot(&c[1])))
                    .collect();
                let relative = asm
                    .relative
                    .iter()
                    .map(|r| r.map(|[(iw, sw), (it, st)]| Vector2::new(sw * y[iw], st * y[it])))
                    .collect();
                NullVector { u, relative }
            })
            .collect())
    }
}

/// A null vector of the dynamic stiffness at a root: station DOFs (w, θ/λ), and on every piece
/// short at λ its relative DOFs (δw, δθ/λ) of [`short_piece`] (carried exactly, not as a
/// difference of station DOFs).
#[derive(Debug, Clone)]
pub(crate) struct NullVector {
    pub(crate) u: Vec<Vector2<f64>>,
    pub(crate) relative: Vec<Option<Vector2<f64>>>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::{Joint, PointMass, Segment};

    /// Where the scaled basis is still well conditioned (ν = βℓ ≥ 0.3 on every piece), the
    /// series forms of the short pieces (rigid-plus-relative DOFs where stiff, station DOFs
    /// otherwise) give the same count and root function as the scaled basis.
    #[test]
    fn short_piece_forms_equal_the_station_form_where_both_are_accurate() {
        let sg = |l: f64, ei: f64, m: f64| Segment {
            length: l,
            ei,
            mass_per_length: m,
            shear_stiffness: f64::INFINITY,
            rotary_inertia: 0.0,
        };
        let v = Vehicle::new(
            &[sg(0.1, 10.0, 100.0), sg(0.3, 1.0, 1.0), sg(0.6, 2.0, 1.0)],
            &[
                Joint {
                    kr: 3000.0,
                    ks: 30.0,
                    cr: 0.0,
                    cs: 0.0,
                },
                Joint {
                    kr: f64::INFINITY,
                    ks: 3e3,
                    cr: 0.0,
                    cs: 0.0,
                },
            ],
            &[PointMass {
                x: 0.6,
                mass: 0.2,
                inertia: 1e-3,
            }],
        )
        .unwrap();
        let mut relative = 0;
        for lam in [2.5, 3.0, 3.5, 4.0, 4.4, 4.6, 4.9] {
            relative += v
                .assemble(lam)
                .unwrap()
                .relative
                .iter()
                .filter(|r| r.is_some())
                .count();
            let a = v.factor(lam).unwrap();
            short_piece::DISABLE.with(|d| d.set(true));
            let b = v.factor(lam).unwrap();
            short_piece::DISABLE.with(|d| d.set(false));
            assert_eq!(a.count, b.count, "count at {lam}");
            assert_eq!(a.sign, b.sign, "sign at {lam}");
            assert!(
                (a.log_abs - b.log_abs).abs() < 1e-11,
                "{a:?} vs {b:?} at {lam}"
            );
        }
        assert!(
            relative > 0,
            "the rigid-plus-relative form was not exercised"
        );
    }

    /// A random vehicle of the seeded loop: 1–5 segments (some Timoshenko), joints soft, stiff or
    /// rigid in a sense, point masses anywhere (some next to a joint or a segment end).
    fn random_vehicle(rnd: &mut impl FnMut() -> f64) -> Vehicle {
        let ns = 1 + (rnd() * 5.0) as usize;
        let segs: Vec<Segment> = (0..ns)
            .map(|_| {
                let timo = rnd() < 0.25;
                Segment {
                    length: 1.0 + 9.0 * rnd(),
                    ei: 1e9 * (1.0 + 20.0 * rnd()),
                    mass_per_length: 300.0 + 2000.0 * rnd(),
                    shear_stiffness: if timo {
                        1e10 * (0.5 + rnd())
                    } else {
                        f64::INFINITY
                    },
                    rotary_inertia: if timo { 50.0 * rnd() } else { 0.0 },
                }
            })
            .collect();
        let spring = |rnd: &mut dyn FnMut() -> f64, scale: f64| {
            let u = rnd();
            if u < 0.15 {
                f64::INFINITY
            } else {
                scale * 10f64.powf(-1.0 + 6.0 * rnd())
            }
        };
        let joints: Vec<Joint> = (1..ns)
            .map(|_| Joint {
                kr: spring(rnd, 1e9),
                ks: spring(rnd, 1e9),
                cr: 0.0,
                cs: 0.0,
            })
            .collect();
        let length: f64 = segs.iter().map(|s| s.length).sum();
        let mut ends = vec![0.0];
        for s in &segs {
            ends.push(ends.last().unwrap() + s.length);
        }
        let mut xs: Vec<f64> = Vec::new();
        for _ in 0..(rnd() * 7.0) as usize {
            let x = if rnd() < 0.3 {
                // next to a joint or an end (2e-6·L away), or exactly on it
                let e = ends[(rnd() * ends.len() as f64) as usize % ends.len()];
                let d = if rnd() < 0.5 { 0.0 } else { 2e-6 * length };
                (e + if rnd() < 0.5 { d } else { -d }).clamp(0.0, length)
            } else {
                length * rnd()
            };
            if xs.iter().all(|&y| (y - x).abs() > 1e-3 * length) {
                xs.push(x);
            }
        }
        let pms: Vec<PointMass> = xs
            .iter()
            .map(|&x| PointMass {
                x,
                mass: 200.0 + 3000.0 * rnd(),
                inertia: 100.0 * rnd(),
            })
            .collect();
        Vehicle::new(&segs, &joints, &pms).unwrap()
    }

    /// The block-tridiagonal elimination gives the dense LBLᵀ's count at random λ, its sign and
    /// log |f| from half the first root on, and the same roots (N = 12), on random vehicles (a
    /// seeded loop). Below half the first root the two rigid-body eigenvalues ≈ −λ·M̄ sink
    /// toward the round-off of the pieces' static stiffness, and neither elimination determines
    /// the sign or size of det K there (only the count, which they share). The roots agree to
    /// 1e-10: measured 4e-11 at worst, on vehicles with a Timoshenko segment and stiff joints,
    /// where the round-off of either factorisation is that wide at the root.
    #[test]
    fn block_elimination_equals_the_dense_lblt_on_random_vehicles() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut ws = Workspace::new();
        let (mut deferred, mut worst, mut worst_log) = (0, 0.0f64, 0.0f64);
        for case in 0..100 {
            let v = random_vehicle(&mut rnd);
            let n = 12;
            let d = v.roots_by(n, Factorisation::DenseLblt).unwrap();
            for _ in 0..20 {
                let lam = 10f64.powf(-2.0 + 4.0 * rnd());
                let (a, b) = match (v.factor_with(lam, &mut ws), v.factor_dense(lam)) {
                    (Ok(a), Ok(b)) => (a, b),
                    (a, b) => panic!("case {case} at {lam}: {a:?} vs {b:?}"),
                };
                deferred += ws.band.deferred;
                assert_eq!(a.count, b.count, "case {case} at {lam}: {v:?}");
                if lam < 0.5 * d[0] {
                    continue;
                }
                assert_eq!(a.sign, b.sign, "case {case} at {lam}");
                let dl = (a.log_abs - b.log_abs).abs();
                worst_log = worst_log.max(dl / b.log_abs.abs().max(1.0));
                assert!(
                    dl <= 1e-9 * b.log_abs.abs().max(1.0),
                    "case {case} at {lam}: {a:?} vs {b:?}"
                );
            }
            let r = v.roots_by(n, Factorisation::BlockTridiagonal).unwrap();
            for (x, y) in r.iter().zip(&d) {
                worst = worst.max((x - y).abs() / y);
                assert!((x - y).abs() <= 1e-10 * y, "case {case}: {r:?} vs {d:?}");
            }
        }
        eprintln!(
            "carried pivots: {deferred}, worst log |f| difference {worst_log:e}, worst root difference {worst:e}"
        );
    }

    /// At the frequency where the nose piece clamped at its aft end resonates, the first pivot
    /// block (the nose station) is singular: its pivots are carried into the next block (14.5)
    /// and the count, sign and log |f| are the dense ones there and on either side.
    #[test]
    fn a_singular_first_pivot_block_is_carried_and_the_count_is_exact() {
        let v = Vehicle::jointed_beam(0.2, 3000.0, 3000.0).unwrap();
        let det0 = |lam: f64| {
            let k = v.assemble(lam).unwrap().k;
            k[(0, 0)] * k[(1, 1)] - k[(0, 1)] * k[(1, 0)]
        };
        // the cantilever root of the nose piece (ℓ = 0.2): β·ℓ = 1.8751…, λ ≈ 9.38
        let (mut lo, mut hi) = (9.0, 9.8);
        assert!(det0(lo).signum() != det0(hi).signum());
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if m <= lo || m >= hi {
                break;
            }
            if det0(m).signum() == det0(lo).signum() {
                lo = m;
            } else {
                hi = m;
            }
        }
        assert!((lo * 0.2 - 1.875_104_068_7).abs() < 1e-8, "{lo}");
        let mut ws = Workspace::new();
        for lam in [lo, hi, lo * (1.0 - 1e-9), hi * (1.0 + 1e-9)] {
            let a = v.factor_with(lam, &mut ws).unwrap();
            assert!(ws.band.deferred >= 1 || lam != lo, "not carried at {lam}");
            let b = v.factor_dense(lam).unwrap();
            assert_eq!((a.count, a.sign), (b.count, b.sign), "at {lam}");
            assert!((a.log_abs - b.log_abs).abs() < 1e-9, "{a:?} vs {b:?}");
        }
    }

    /// A grid point within round-off of a pair of close roots (the symmetric beam with a soft
    /// joint at λ = 13π, where each half is at a free–free frequency) makes the last pivot of
    /// the block elimination exactly 0; the dense factorisation decides that λ (14.6), and the
    /// forty roots come out.
    #[test]
    fn an_exact_zero_last_pivot_falls_back_to_the_dense_factorisation() {
        let v = Vehicle::jointed_beam(0.5, 0.01, 0.01).unwrap();
        let lam = 4.084_070_508_094_918_5e1;
        let mut ws = Workspace::new();
        v.assemble_into(lam, &mut ws).unwrap();
        assert_eq!(
            ws.band.factor(v.dof_count()),
            Err(super::super::banded::SingularPivot)
        );
        let a = v.factor_with(lam, &mut ws).unwrap();
        let b = v.factor_dense(lam).unwrap();
        assert_eq!((a.count, a.sign, a.log_abs), (b.count, b.sign, b.log_abs));
        // the roots come in pairs about 1e-9 apart (relative), closer than either factorisation
        // resolves them: each is certified by the dense count 1e-6 away instead
        let r = v.roots(40).unwrap();
        for (k, &x) in r.iter().enumerate() {
            let first = r.iter().position(|&y| (y - x).abs() <= 1e-7 * x).unwrap();
            assert_eq!(
                v.factor_dense(x * (1.0 - 1e-6)).unwrap().count,
                first,
                "{k}"
            );
            assert!(v.factor_dense(x * (1.0 + 1e-6)).unwrap().count > k, "{k}");
        }
    }
}
