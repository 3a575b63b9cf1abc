//! Mode shapes of the free–free jointed bipartite Bernoulli beam (paper Eq. 13–15, corrected).
//!
//! Non-dimensional: L = EI = m = 1. Segment 1 spans the nose to the joint, `0 ≤ x1 ≤ l1`;
//! segment 2 the joint to the tail, `0 ≤ x2 ≤ l2 = 1 − l1`. On each segment (paper Eq. 13)
//!
//! ```text
//! φ(s) = a·sin λs + b·cos λs + c·e^(−λs) + d·e^(−λ(ℓ−s)),   λ⁴ = ω²  (Eq. 14)
//! ```
//!
//! — the scaled basis replaces sinh, cosh (same span) so that the 8×8 characteristic matrix stays
//! O(1) for any λ and N = 1 … 100 modes all work. Every k-th derivative is stored divided by λᵏ.
//!
//! The joint conditions are the natural conditions of the energy of Eq. 7–8
//! (docs/theory.md §7.1; the paper's printed Eq. 15 has the wrong sign in the moment condition):
//!
//! ```text
//! y1''(0) = y1'''(0) = 0,  y2''(l2) = y2'''(l2) = 0,
//! y1''(l1) = y2''(0) = −kr·(y1'(l1) − y2'(0)),
//! y1'''(l1) = y2'''(0) = +ks·(y1(l1) − y2(0)).
//! ```
//!
//! Roots are never skipped or doubled: every root is isolated with the Wittrick–Williams count
//! ([`JointedBeam::count_below`], the number of natural frequencies below a trial λ from the
//! exact dynamic-stiffness matrix) and then polished by Brent's method on the determinant.
//! Multiple roots (e.g. l1 = ½ with crossing symmetric and antisymmetric families) are detected
//! by the count and get an M-orthonormal pair of shapes.

use crate::error::{CoreError, CoreResult};
use nalgebra::{SMatrix, SVector};
use std::f64::consts::PI;
use std::num::NonZeroUsize;
use std::sync::OnceLock;

type M8 = SMatrix<f64, 8, 8>;
type V8 = SVector<f64, 8>;
type M4 = SMatrix<f64, 4, 4>;

/// Most modes a [`ModeSet`] may hold.
pub const MAX_MODES: usize = 100;
/// Joint stiffness range accepted (non-dimensional kr·L/EI and ks·L³/EI).
pub const MAX_STIFFNESS: f64 = 1e12;
/// Smallest joint stiffness accepted.
pub const MIN_STIFFNESS: f64 = 1e-6;
/// Shortest segment accepted, as a fraction of the length: `MIN_L1 <= l1 <= 1 - MIN_L1`. Below
/// it the lowest elastic root of a soft joint falls under the search floor (see `FLOOR_NU`) and
/// could not be found; at 0.01 every joint in `[MIN_STIFFNESS, MAX_STIFFNESS]` works (tested).
pub const MIN_L1: f64 = 0.01;
/// Roots are searched above λ_floor = FLOOR_NU / min(l1, l2): below a member frequency parameter
/// ν = λℓ ≈ 1e-4 the two rigid-body eigenvalues (≈ −ν⁴/12 of the scaled dynamic stiffness)
/// drown in round-off and the count is no longer trustworthy. With kr, ks ≥ 1e-6 the lowest
/// elastic root is ≳ 0.04 ((4·ks)^(1/4)), well above the floor for 0.05 ≤ l1 ≤ 0.95; elsewhere
/// a root below the floor is reported as an error, never skipped.
const FLOOR_NU: f64 = 1e-3;

/// The non-dimensional jointed free–free beam: joint at `l1`, rotational spring `kr`, shear
/// spring `ks` (paper Eq. 6: kr̄ = kr·L/EI, ks̄ = ks·L³/EI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointedBeam {
    /// joint position from the nose, 0 < l1 < 1
    pub l1: f64,
    /// rotational joint stiffness
    pub kr: f64,
    /// shear (transverse) joint stiffness
    pub ks: f64,
}

/// Scaled basis functions of one segment and their scaled derivatives:
/// `[sin, cos, e^(−λs), e^(−λ(ℓ−s))]⁽ᵏ⁾ / λᵏ` at local coordinate `s`.
#[inline]
pub(crate) fn basis(lam: f64, len: f64, s: f64, k: usize) -> [f64; 4] {
    let (sn, cs) = (lam * s).sin_cos();
    let e0 = (-lam * s).exp();
    let e1 = (-lam * (len - s)).exp();
    match k {
        0 => [sn, cs, e0, e1],
        1 => [cs, -sn, -e0, e1],
        2 => [-sn, -cs, e0, e1],
        _ => [-cs, sn, -e0, e1],
    }
}

impl JointedBeam {
    /// Validates and builds the beam.
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] when `l1 ∉ [0.01, 0.99]` ([`MIN_L1`]) or
    /// `kr`, `ks ∉ [1e-6, 1e12]`, or any is not finite.
    pub fn new(l1: f64, kr: f64, ks: f64) -> CoreResult<Self> {
        crate::error::check_closed("l1", l1, MIN_L1, 1.0 - MIN_L1, "0.01 <= l1 <= 0.99")?;
        check_stiffness("kr", kr, "1e-6 <= kr <= 1e12")?;
        check_stiffness("ks", ks, "1e-6 <= ks <= 1e12")?;
        Ok(Self { l1, kr, ks })
    }

    /// Length of segment 2 (joint to tail).
    pub fn l2(&self) -> f64 {
        1.0 - self.l1
    }

    /// The 8×8 characteristic matrix at λ for the coefficients
    /// `[a1, b1, c1, d1, a2, b2, c2, d2]` (rows: the eight conditions above, each scaled to O(1)).
    pub fn characteristic_matrix(&self, lam: f64) -> SMatrix<f64, 8, 8> {
        let (l1, l2) = (self.l1, self.l2());
        let kappa_r = self.kr / lam;
        let kappa_s = self.ks / (lam * lam * lam);
        let mut a = M8::zeros();
        let set = |a: &mut M8, row: usize, col0: usize, v: [f64; 4], scale: f64| {
            for (j, vj) in v.iter().enumerate() {
                a[(row, col0 + j)] += scale * vj;
            }
        };
        // free nose: y1'' = y1''' = 0
        set(&mut a, 0, 0, basis(lam, l1, 0.0, 2), 1.0);
        set(&mut a, 1, 0, basis(lam, l1, 0.0, 3), 1.0);
        // free tail: y2'' = y2''' = 0
        set(&mut a, 2, 4, basis(lam, l2, l2, 2), 1.0);
        set(&mut a, 3, 4, basis(lam, l2, l2, 3), 1.0);
        // moment continuity y1''(l1) − y2''(0) = 0
        set(&mut a, 4, 0, basis(lam, l1, l1, 2), 1.0);
        set(&mut a, 4, 4, basis(lam, l2, 0.0, 2), -1.0);
        // rotational spring: y1''(l1) + kr (y1'(l1) − y2'(0)) = 0, scaled by 1/(1+κr)
        let sr = 1.0 / (1.0 + kappa_r);
        set(&mut a, 5, 0, basis(lam, l1, l1, 2), sr);
        set(&mut a, 5, 0, basis(lam, l1, l1, 1), sr * kappa_r);
        set(&mut a, 5, 4, basis(lam, l2, 0.0, 1), -sr * kappa_r);
        // shear continuity y1'''(l1) − y2'''(0) = 0
        set(&mut a, 6, 0, basis(lam, l1, l1, 3), 1.0);
        set(&mut a, 6, 4, basis(lam, l2, 0.0, 3), -1.0);
        // shear spring: y1'''(l1) − ks (y1(l1) − y2(0)) = 0, scaled by 1/(1+κs)
        let ss = 1.0 / (1.0 + kappa_s);
        set(&mut a, 7, 0, basis(lam, l1, l1, 3), ss);
        set(&mut a, 7, 0, basis(lam, l1, l1, 0), -ss * kappa_s);
        set(&mut a, 7, 4, basis(lam, l2, 0.0, 0), ss * kappa_s);
        a
    }

    /// Determinant of [`Self::characteristic_matrix`]; its zeros are the roots λᵢ.
    pub fn determinant(&self, lam: f64) -> f64 {
        self.characteristic_matrix(lam).determinant()
    }

    /// Wittrick–Williams count: the number of **elastic** natural frequencies with λᵢ < `lam`
    /// (the two rigid-body modes at λ = 0 are not counted).
    ///
    /// J(λ) = J0(member 1) + J0(member 2) + s{K(λ)}, where J0 counts the clamped–clamped
    /// frequencies of each member below λ and s{K} the negative eigenvalues of the assembled
    /// exact dynamic-stiffness matrix (8 DOFs: deflection and slope at the nose, both sides of
    /// the joint, and the tail; the joint springs couple the two joint nodes).
    pub fn count_below(&self, lam: f64) -> CoreResult<usize> {
        let (l1, l2) = (self.l1, self.l2());
        let mut k = M8::zeros();
        let k1 = member_dynamic_stiffness(lam, l1)?;
        let k2 = member_dynamic_stiffness(lam, l2)?;
        for i in 0..4 {
            for j in 0..4 {
                k[(i, j)] += k1[(i, j)];
                k[(i + 4, j + 4)] += k2[(i, j)];
            }
        }
        // DOFs scaled as (w, θ/λ) and the whole matrix divided by λ³: springs become κ.
        let kappa_s = self.ks / (lam * lam * lam);
        let kappa_r = self.kr / lam;
        let negative = spring_assembly_negative_count(k, [(2, 4, kappa_s), (3, 5, kappa_r)])?;
        let total = clamped_count(lam * l1) + clamped_count(lam * l2) + negative;
        // two rigid-body modes (λ = 0) are always below any λ > 0
        Ok(total.saturating_sub(2))
    }

    /// The first `n` elastic roots λ₁ ≤ λ₂ ≤ … (repeated according to multiplicity).
    ///
    /// # Errors
    /// `n ∉ [1, 100]` → [`CoreError::InvalidParameter`]; a failed isolation →
    /// [`CoreError::NoConvergence`].
    pub fn roots(&self, n: usize) -> CoreResult<Vec<f64>> {
        check_count(n)?;
        let lo = (FLOOR_NU / self.l1.min(self.l2())).max(FLOOR_NU);
        if self.count_below(lo)? != 0 {
            return Err(CoreError::NoConvergence {
                what: "root isolation (an elastic root lies below the search floor)",
            });
        }
        // The jointed beam is the uniform one with two constraints relaxed, so by interlacing
        // λn ≤ λn(uniform) < (n + 1)π. Grow the bound until the count proves it.
        let mut hi = (n as f64 + 1.5) * PI;
        let mut c_hi = self.count_below(hi)?;
        let mut grow = 0;
        while c_hi < n {
            hi *= 1.5;
            c_hi = self.count_below(hi)?;
            grow += 1;
            if grow > 20 {
                return Err(CoreError::NoConvergence {
                    what: "root bracketing",
                });
            }
        }
        let mut out = Vec::with_capacity(n + 2);
        // Fast path: sign changes of the determinant on a grid. If there are as many as the
        // count proves roots, every cell holds exactly one simple root (a cell with r roots
        // changes sign iff r is odd, so Σ[rᵢ odd] = Σ rᵢ forces every rᵢ ≤ 1).
        if !self.grid_isolate(lo, hi, c_hi, &mut out)? {
            out.clear();
            self.isolate(lo, 0, hi, c_hi, n, &mut out, 0)?;
        }
        out.truncate(n);
        if out.len() != n {
            return Err(CoreError::NoConvergence {
                what: "root isolation (count mismatch)",
            });
        }
        Ok(out)
    }

    /// Grid scan of the determinant (cell width π/8 in λ); `Ok(false)` when the sign changes do
    /// not account for all `total` roots below `hi` (then the caller isolates by counts).
    fn grid_isolate(&self, lo: f64, hi: f64, total: usize, out: &mut Vec<f64>) -> CoreResult<bool> {
        let cells = ((hi - lo) / (PI / 8.0)).ceil() as usize;
        let h = (hi - lo) / cells as f64;
        let mut a = lo;
        let mut fa = self.determinant(a);
        let mut brackets: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(total + 1);
        for j in 1..=cells {
            let b = if j == cells { hi } else { lo + j as f64 * h };
            let fb = self.determinant(b);
            if fa == 0.0 || fb == 0.0 {
                return Ok(false);
            }
            if fa.signum() != fb.signum() {
                brackets.push((a, b, fa, fb));
                if brackets.len() > total {
                    return Ok(false);
                }
            }
            a = b;
            fa = fb;
        }
        if brackets.len() != total {
            return Ok(false);
        }
        for (a, b, fa, fb) in brackets {
            out.push(brent(|x| self.determinant(x), a, b, fa, fb)?);
        }
        Ok(true)
    }

    /// Recursively splits `[a, b]` (with counts `ca`, `cb`) until each piece holds one root.
    #[allow(clippy::too_many_arguments)]
    fn isolate(
        &self,
        a: f64,
        ca: usize,
        b: f64,
        cb: usize,
        n: usize,
        out: &mut Vec<f64>,
        depth: usize,
    ) -> CoreResult<()> {
        if cb == ca || ca >= n {
            return Ok(());
        }
        if cb - ca == 1 {
            let (fa, fb) = (self.determinant(a), self.determinant(b));
            if fa == 0.0 {
                out.push(a);
                return Ok(());
            }
            if fb == 0.0 {
                out.push(b);
                return Ok(());
            }
            if fa.signum() != fb.signum() {
                out.push(brent(|x| self.determinant(x), a, b, fa, fb)?);
                return Ok(());
            }
        }
        if b - a <= 1e-13 * b || depth > 200 {
            // a multiple root (or one the determinant cannot resolve further)
            let m = 0.5 * (a + b);
            for _ in ca..cb {
                out.push(m);
            }
            return Ok(());
        }
        let mut m = 0.5 * (a + b);
        let mut cm = self.count_below(m);
        if cm.is_err() {
            // a clamped–clamped member frequency exactly at m: nudge
            m = a + 0.5001 * (b - a);
            cm = self.count_below(m);
        }
        let cm = cm?.clamp(ca, cb);
        self.isolate(a, ca, m, cm, n, out, depth + 1)?;
        self.isolate(m, cm, b, cb, n, out, depth + 1)
    }

    /// The first `n` mass-normalised elastic modes.
    pub fn modes(&self, n: usize) -> CoreResult<ModeSet> {
        let lam = self.roots(n)?;
        let mut coef: Vec<[f64; 8]> = Vec::with_capacity(n);
        let mut i = 0;
        while i < n {
            // group equal roots (multiplicity from the count)
            let mut j = i + 1;
            while j < n && (lam[j] - lam[i]).abs() <= 1e-11 * lam[i] {
                j += 1;
            }
            let mult = j - i;
            let a = self.characteristic_matrix(lam[i]);
            let svd = a
                .try_svd(false, true, 1e-15, 10_000)
                .ok_or(CoreError::NoConvergence {
                    what: "mode coefficient SVD",
                })?;
            let v_t = svd.v_t.ok_or(CoreError::NoConvergence {
                what: "mode coefficient SVD",
            })?;
            let mut order: Vec<usize> = (0..8).collect();
            order.sort_by(|&p, &q| svd.singular_values[p].total_cmp(&svd.singular_values[q]));
            let mut group: Vec<V8> = (0..mult).map(|r| v_t.row(order[r]).transpose()).collect();
            // M-orthonormalise (Gram–Schmidt in the mass inner product)
            let rules = [
                segment_rule(self.l1, lam[i]),
                segment_rule(self.l2(), lam[i]),
            ];
            for r in 0..mult {
                for s in 0..r {
                    let p = self.mass_inner(lam[i], &rules, &group[r], &group[s]);
                    let gs = group[s];
                    group[r] -= gs * p;
                }
                let nrm = self.mass_inner(lam[i], &rules, &group[r], &group[r]).sqrt();
                if !(nrm.is_finite() && nrm > 0.0) {
                    return Err(CoreError::NoConvergence {
                        what: "mode normalisation",
                    });
                }
                group[r] /= nrm;
            }
            for g in group {
                let mut c = [0.0; 8];
                c.copy_from_slice(g.as_slice());
                coef.push(c);
            }
            i = j;
        }
        let mut set = ModeSet {
            l1: self.l1,
            lam,
            coef,
        };
        set.fix_signs();
        Ok(set)
    }

    /// ∫ φ_u φ_v dx over both segments for coefficient vectors u, v at root λ, with the
    /// quadrature rules of the two segments.
    fn mass_inner(&self, lam: f64, rules: &[Vec<(f64, f64)>; 2], u: &V8, v: &V8) -> f64 {
        let mut acc = 0.0;
        for (seg, len) in [(0usize, self.l1), (1, self.l2())] {
            let off = 4 * seg;
            for &(s, w) in &rules[seg] {
                let b = basis(lam, len, s, 0);
                let fu: f64 = (0..4).map(|j| b[j] * u[off + j]).sum();
                let fv: f64 = (0..4).map(|j| b[j] * v[off + j]).sum();
                acc += w * fu * fv;
            }
        }
        acc
    }
}

/// A set of mass-normalised elastic modes of one [`JointedBeam`].
#[derive(Debug, Clone, PartialEq)]
pub struct ModeSet {
    /// joint position (segment 1 is `0 ≤ x ≤ l1`)
    pub l1: f64,
    /// roots λᵢ (ωᵢ = λᵢ² at P0 = 0)
    pub lam: Vec<f64>,
    /// scaled-basis coefficients `[a1, b1, c1, d1, a2, b2, c2, d2]` of each mode
    pub coef: Vec<[f64; 8]>,
}

impl ModeSet {
    /// Number of modes.
    pub fn len(&self) -> usize {
        self.lam.len()
    }

    /// `true` when empty (never, for a set built by [`JointedBeam::modes`]).
    pub fn is_empty(&self) -> bool {
        self.lam.is_empty()
    }

    /// φᵢ⁽ᵈᵉʳⁱᵛ⁾(x) for mode `i` (0-based) at `x ∈ [0, 1]` from the nose; at the joint itself the
    /// nose-side segment is used. `deriv` = 0 … 3. No bounds checks beyond clamping `x`: use
    /// [`Self::checked_value`] for untrusted input.
    #[inline]
    pub fn value(&self, i: usize, x: f64, deriv: usize) -> f64 {
        let lam = self.lam[i];
        let c = &self.coef[i];
        let x = x.clamp(0.0, 1.0);
        let (len, s, off) = if x <= self.l1 {
            (self.l1, x, 0)
        } else {
            (1.0 - self.l1, x - self.l1, 4)
        };
        let b = basis(lam, len, s, deriv.min(3));
        let v = b[0] * c[off] + b[1] * c[off + 1] + b[2] * c[off + 2] + b[3] * c[off + 3];
        v * lam.powi(deriv.min(3) as i32)
    }

    /// [`Self::value`] with validation of `i`, `x` and `deriv`.
    pub fn checked_value(&self, i: usize, x: f64, deriv: usize) -> CoreResult<f64> {
        if i >= self.len() {
            return Err(CoreError::InvalidInput {
                name: "mode",
                reason: "mode index out of range",
            });
        }
        check_position("x", x)?;
        if deriv > 3 {
            return Err(CoreError::InvalidParameter {
                name: "derivative",
                allowed: "0 <= derivative <= 3",
                value: deriv as f64,
            });
        }
        Ok(self.value(i, x, deriv))
    }

    /// Value of mode `i` on segment `seg` (0 nose side, 1 tail side) at local `s`.
    #[inline]
    pub(crate) fn segment_value(&self, i: usize, seg: usize, s: f64, deriv: usize) -> f64 {
        let lam = self.lam[i];
        let c = &self.coef[i];
        let (len, off) = if seg == 0 {
            (self.l1, 0)
        } else {
            (1.0 - self.l1, 4)
        };
        let b = basis(lam, len, s, deriv);
        (b[0] * c[off] + b[1] * c[off + 1] + b[2] * c[off + 2] + b[3] * c[off + 3])
            * lam.powi(deriv as i32)
    }

    /// (φ, φ′, φ″) of mode `i` on segment `seg` at local `s`, sharing one evaluation of the
    /// basis (used by the Ritz quadrature).
    #[inline]
    pub(crate) fn segment_values012(&self, i: usize, seg: usize, s: f64) -> [f64; 3] {
        let lam = self.lam[i];
        let c = &self.coef[i];
        let (len, off) = if seg == 0 {
            (self.l1, 0)
        } else {
            (1.0 - self.l1, 4)
        };
        let (sn, cs) = (lam * s).sin_cos();
        let e0 = (-lam * s).exp();
        let e1 = (-lam * (len - s)).exp();
        let (a, b, cc, d) = (c[off], c[off + 1], c[off + 2], c[off + 3]);
        let v0 = a * sn + b * cs + cc * e0 + d * e1;
        let v1 = a * cs - b * sn - cc * e0 + d * e1;
        let v2 = -a * sn - b * cs + cc * e0 + d * e1;
        [v0, v1 * lam, v2 * lam * lam]
    }

    /// Sign convention: the larger in magnitude of φ(0) and φ(1) is positive.
    fn fix_signs(&mut self) {
        for i in 0..self.len() {
            let a = self.value(i, 0.0, 0);
            let b = self.value(i, 1.0, 0);
            let s = if a.abs() >= b.abs() { a } else { b };
            if s < 0.0 {
                for c in self.coef[i].iter_mut() {
                    *c = -*c;
                }
            }
        }
    }
}

/// Validates a position on the beam, `0 ≤ x ≤ 1`.
pub fn check_position(name: &'static str, x: f64) -> CoreResult<f64> {
    crate::error::check_closed(
        name,
        x,
        0.0,
        1.0,
        "0 <= x <= 1 (from the nose, beam length 1)",
    )
}

/// Largest trial root λ accepted by the public count and determinant.
pub const MAX_LAM: f64 = 1e6;

impl JointedBeam {
    /// Validates a trial root for [`Self::count_below`] and [`Self::determinant`] called from
    /// outside: finite, above the floor below which the count drowns in round-off (see
    /// `FLOOR_NU`), and at most [`MAX_LAM`].
    pub fn check_lam(&self, lam: f64) -> CoreResult<f64> {
        let floor = FLOOR_NU / self.l1.min(self.l2());
        if lam.is_finite() && lam >= floor && lam <= MAX_LAM {
            Ok(lam)
        } else {
            Err(CoreError::InvalidParameter {
                name: "lam",
                allowed: "1e-3 / min(l1, 1 - l1) <= lam <= 1e6",
                value: lam,
            })
        }
    }
}

/// Validates a mode count, `1 ≤ n ≤ MAX_MODES`.
pub fn check_count(n: usize) -> CoreResult<usize> {
    if (1..=MAX_MODES).contains(&n) {
        Ok(n)
    } else {
        Err(CoreError::InvalidParameter {
            name: "n_modes",
            allowed: "1 <= n_modes <= 100",
            value: n as f64,
        })
    }
}

fn check_stiffness(name: &'static str, v: f64, allowed: &'static str) -> CoreResult<f64> {
    if v.is_finite() && (MIN_STIFFNESS..=MAX_STIFFNESS).contains(&v) {
        Ok(v)
    } else {
        Err(CoreError::InvalidParameter {
            name,
            allowed,
            value: v,
        })
    }
}

/// Springs stiffer than this (scaled κ) are condensed first in the inertia count.
const STIFF_SPRING: f64 = 1e2;

/// Negative eigenvalue count of `members + springs`, each spring `(p, q, κ)` adding
/// κ·(u_p − u_q)². A stiff spring's κ would swamp the O(1) entries (round-off ε·κ in every
/// eigenvalue), so its DOF pair is rewritten as mean m = (u_p + u_q)/2 and difference
/// d = u_p − u_q (a congruence: inertia unchanged) and d is condensed first — Haynsworth:
/// In(K) = In(K_dd) + In(K_rr − K_rd K_dd⁻¹ K_dr), with K_dd ≈ κ positive definite.
fn spring_assembly_negative_count(
    members: M8,
    springs: [(usize, usize, f64); 2],
) -> CoreResult<usize> {
    let mut t = M8::identity();
    let mut k = members;
    let mut stiff: Vec<usize> = Vec::with_capacity(2);
    for &(p, q, kap) in &springs {
        if kap > STIFF_SPRING {
            // u_p = m + d/2, u_q = m − d/2 with m stored at p and d at q
            t[(p, p)] = 1.0;
            t[(p, q)] = 0.5;
            t[(q, p)] = 1.0;
            t[(q, q)] = -0.5;
            stiff.push(q);
        } else {
            k[(p, p)] += kap;
            k[(q, q)] += kap;
            k[(p, q)] -= kap;
            k[(q, p)] -= kap;
        }
    }
    let mut kt = t.transpose() * k * t;
    for &(_, q, kap) in &springs {
        if kap > STIFF_SPRING {
            kt[(q, q)] += kap;
        }
    }
    let kt = (kt + kt.transpose()) * 0.5;
    let fail = CoreError::NoConvergence {
        what: "Wittrick-Williams dynamic-stiffness eigenvalues",
    };
    if stiff.is_empty() {
        let eig = kt.try_symmetric_eigen(1e-15, 10_000).ok_or(fail)?;
        return Ok(eig.eigenvalues.iter().filter(|&&e| e < 0.0).count());
    }
    let rest: Vec<usize> = (0..8).filter(|i| !stiff.contains(i)).collect();
    let kdd = nalgebra::DMatrix::from_fn(stiff.len(), stiff.len(), |i, j| kt[(stiff[i], stiff[j])]);
    let krd = nalgebra::DMatrix::from_fn(rest.len(), stiff.len(), |i, j| kt[(rest[i], stiff[j])]);
    let krr = nalgebra::DMatrix::from_fn(rest.len(), rest.len(), |i, j| kt[(rest[i], rest[j])]);
    let kdd_inv = kdd.clone().try_inverse().ok_or(fail.clone())?;
    let schur = &krr - &krd * kdd_inv * krd.transpose();
    let schur = (&schur + schur.transpose()) * 0.5;
    let n_dd = kdd
        .try_symmetric_eigen(1e-15, 10_000)
        .ok_or(fail.clone())?
        .eigenvalues
        .iter()
        .filter(|&&e| e < 0.0)
        .count();
    let n_rr = schur
        .try_symmetric_eigen(1e-15, 10_000)
        .ok_or(fail)?
        .eigenvalues
        .iter()
        .filter(|&&e| e < 0.0)
        .count();
    Ok(n_dd + n_rr)
}

/// Number of clamped–clamped frequencies of a uniform member below ν = λℓ (roots of
/// cos ν cosh ν = 1, ν > 0): J0 = i − (1 − (−1)ⁱ·sgn(1 − cos ν cosh ν))/2 with i = ⌊ν/π⌋.
pub(crate) fn clamped_count(nu: f64) -> usize {
    let i = (nu / PI).floor() as i64;
    // sgn(1 − cos ν cosh ν) computed without overflow: sgn(2e^(−ν) − cos ν (1 + e^(−2ν)))
    let e = (-nu).exp();
    let g = 2.0 * e - nu.cos() * (1.0 + e * e);
    let sg = if g >= 0.0 { 1 } else { -1 };
    let parity = if i % 2 == 0 { 1 } else { -1 };
    (i - (1 - parity * sg) / 2).max(0) as usize
}

/// The end matrices of the scaled basis on a uniform member of length `len` at wavenumber `lam`:
/// A, the end displacements (φ(0), φ′(0), φ(ℓ), φ′(ℓ)), and B, the conjugate end forces
/// (φ‴(0), −φ″(0), −φ‴(ℓ), φ″(ℓ)), one row each. The dynamic stiffness is B·A⁻¹.
pub(crate) fn end_matrices(lam: f64, len: f64) -> (M4, M4) {
    let rows_a = [
        basis(lam, len, 0.0, 0),
        basis(lam, len, 0.0, 1),
        basis(lam, len, len, 0),
        basis(lam, len, len, 1),
    ];
    let rows_b = [
        basis(lam, len, 0.0, 3),
        basis(lam, len, 0.0, 2).map(|v| -v),
        basis(lam, len, len, 3).map(|v| -v),
        basis(lam, len, len, 2),
    ];
    (
        M4::from_fn(|i, j| rows_a[i][j]),
        M4::from_fn(|i, j| rows_b[i][j]),
    )
}

/// Exact dynamic stiffness of a free uniform member of length `len` at λ, in scaled DOFs
/// (w(0), θ(0)/λ, w(ℓ), θ(ℓ)/λ), divided by λ³: K = B·A⁻¹ with A the end displacements and B
/// the conjugate end forces (φ‴(0), −φ″(0), −φ‴(ℓ), φ″(ℓ)) of the basis.
fn member_dynamic_stiffness(lam: f64, len: f64) -> CoreResult<M4> {
    let (a, b) = end_matrices(lam, len);
    let inv = a.try_inverse().ok_or(CoreError::NoConvergence {
        what: "member dynamic stiffness (trial λ at a clamped-clamped frequency)",
    })?;
    Ok(b * inv)
}

/// Brent's method on a bracketed sign change.
pub(crate) fn brent(
    f: impl Fn(f64) -> f64,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
) -> CoreResult<f64> {
    if fa.abs() < fb.abs() {
        std::mem::swap(&mut a, &mut b);
        std::mem::swap(&mut fa, &mut fb);
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut mflag = true;
    for _ in 0..200 {
        if fb == 0.0 || (b - a).abs() <= 4.0 * f64::EPSILON * b.abs() {
            return Ok(b);
        }
        let mut s = if fa != fc && fb != fc {
            a * fb * fc / ((fa - fb) * (fa - fc))
                + b * fa * fc / ((fb - fa) * (fb - fc))
                + c * fa * fb / ((fc - fa) * (fc - fb))
        } else {
            b - fb * (b - a) / (fb - fa)
        };
        let q = (3.0 * a + b) / 4.0;
        let cond1 = !((s > q.min(b)) && (s < q.max(b)));
        let cond2 = mflag && (s - b).abs() >= (b - c).abs() / 2.0;
        let cond3 = !mflag && (s - b).abs() >= (c - d).abs() / 2.0;
        let tol = 2.0 * f64::EPSILON * b.abs();
        let cond4 = mflag && (b - c).abs() < tol;
        let cond5 = !mflag && (c - d).abs() < tol;
        if cond1 || cond2 || cond3 || cond4 || cond5 {
            s = 0.5 * (a + b);
            mflag = true;
        } else {
            mflag = false;
        }
        let fs = f(s);
        d = c;
        c = b;
        fc = fb;
        if fa.signum() * fs.signum() < 0.0 {
            b = s;
            fb = fs;
        } else {
            a = s;
            fa = fs;
        }
        if fa.abs() < fb.abs() {
            std::mem::swap(&mut a, &mut b);
            std::mem::swap(&mut fa, &mut fb);
        }
    }
    Err(CoreError::NoConvergence {
        what: "Brent root polishing",
    })
}

const GL_POINTS: usize = 16;

pub(crate) fn gauss_legendre() -> &'static [(f64, f64)] {
    static RULE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    RULE.get_or_init(|| {
        let n = NonZeroUsize::new(GL_POINTS).expect("nonzero");
        gauss_quad::GaussLegendre::new(n)
            .as_node_weight_pairs()
            .to_vec()
    })
}

/// Composite Gauss–Legendre rule on `[0, len]` fine enough for modes up to root `lam_max`:
/// one 16-point panel per half wavelength (and at least 2 panels, for the boundary layers
/// e^(−λs)). Returns (local coordinate, weight) pairs.
pub(crate) fn segment_rule(len: f64, lam_max: f64) -> Vec<(f64, f64)> {
    let panels = ((lam_max * len / PI).ceil() as usize).max(2);
    let h = len / panels as f64;
    let rule = gauss_legendre();
    let mut out = Vec::with_capacity(panels * rule.len());
    for p in 0..panels {
        let a = p as f64 * h;
        for &(t, w) in rule {
            out.push((a + 0.5 * h * (t + 1.0), 0.5 * h * w));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const UNIFORM: [f64; 4] = [4.730040745, 7.853204624, 10.995607838, 14.137165491];

    #[test]
    fn clamped_count_matches_known_roots() {
        assert_eq!(clamped_count(3.0), 0);
        assert_eq!(clamped_count(4.0), 0);
        assert_eq!(clamped_count(5.0), 1);
        assert_eq!(clamped_count(7.9), 2);
        assert_eq!(clamped_count(11.0), 3);
        assert_eq!(clamped_count(10.9), 2);
        assert_eq!(clamped_count(300.0), 94); // 95.5π = 300.02 > 300
    }

    #[test]
    fn stiff_joint_gives_uniform_roots() {
        let b = JointedBeam::new(0.3, 1e10, 1e10).unwrap();
        let r = b.roots(4).unwrap();
        for (x, y) in r.iter().zip(UNIFORM) {
            assert!((x - y).abs() / y < 1e-7, "{x} vs {y}");
        }
    }

    #[test]
    fn count_is_consistent_with_roots() {
        let b = JointedBeam::new(0.2, 3000.0, 3000.0).unwrap();
        let r = b.roots(12).unwrap();
        for (k, &x) in r.iter().enumerate() {
            assert_eq!(b.count_below(x * (1.0 - 1e-6)).unwrap(), k);
            assert_eq!(b.count_below(x * (1.0 + 1e-6)).unwrap(), k + 1);
        }
    }

    #[test]
    fn symmetric_soft_joint_double_roots_are_not_lost() {
        // l1 = 1/2 with very soft springs: nearly decoupled identical halves.
        let b = JointedBeam::new(0.5, 1e-2, 1e-2).unwrap();
        let r = b.roots(10).unwrap();
        for w in r.windows(2) {
            assert!(w[1] >= w[0]);
        }
        assert!(b.count_below(r[9] * 1.0001).unwrap() >= 10);
    }

    #[test]
    fn bad_input_is_rejected() {
        assert!(JointedBeam::new(0.0, 1.0, 1.0).is_err());
        assert!(JointedBeam::new(1.0, 1.0, 1.0).is_err());
        assert!(JointedBeam::new(f64::NAN, 1.0, 1.0).is_err());
        assert!(JointedBeam::new(0.5, 0.0, 1.0).is_err());
        assert!(JointedBeam::new(0.5, 1.0, f64::INFINITY).is_err());
        let b = JointedBeam::new(0.5, 1.0, 1.0).unwrap();
        assert!(b.roots(0).is_err());
        assert!(b.roots(MAX_MODES + 1).is_err());
    }
}
