//! Natural frequencies and mass-normalised elastic modes of the vehicle (exact, per piece).
//!
//! On each piece the mode is the exact solution of e·φ⁗ = ω̄²·μ·φ in the scaled basis of
//! [`crate::modes`] with wavenumber β = r·λ (so no piece overflows however long or stiff):
//! `φ(s) = a·sin βs + b·cos βs + c·e^(−βs) + d·e^(−β(ℓ−s))`. The roots λᵢ (ω̄ᵢ = λᵢ²) are those of
//! [`super::roots`] (bracketed by the Wittrick–Williams count, so none is skipped or doubled, and
//! polished by Brent's method on the pole-free root function). The station DOFs
//! follow from the null vector of the dynamic stiffness, the piece coefficients from them. Each
//! mode is normalised in the full mass ∫μφ² + Σ M̄·w² + J̄·θ² (point masses included); distinct
//! exact modes are orthogonal in it, and to both rigid-body modes.

use super::dynamic_stiffness::{NullVector, PieceStiffness};
use super::layout::{Link, Vehicle};
use super::quadrature::PieceRule;
use super::short_piece;
use super::timoshenko::Member;
use crate::error::{CoreError, CoreResult};
use nalgebra::Vector4;

/// The elastic modes of one [`Vehicle`].
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleModes {
    /// roots λᵢ (ω̄ᵢ = λᵢ² at P0 = 0)
    pub lam: Vec<f64>,
    /// per mode, per piece: scaled-basis coefficients `[a, b, c, d]`, or on a piece short at the
    /// mode's root (ν = r·λ·ℓ < [`short_piece::NU_SHORT`]) its fore-end state
    /// `[φ, φ′, φ″, φ‴]` in ξ = s/ℓ units (evaluated by the power series of [`short_piece`])
    pub coef: Vec<Vec<[f64; 4]>>,
    /// per mode, per station: `[w, θ]`
    pub stations: Vec<Vec<[f64; 2]>>,
    /// piece geometry: (x̄0, ℓ, r)
    geometry: Vec<(f64, f64, f64)>,
    /// per piece: the Timoshenko member, or None (Bernoulli–Euler); on a Timoshenko piece
    /// `coef` holds the basis coefficients of [`super::timoshenko`] or, where the piece is
    /// short at the mode's root, its fore-end state (w, ψ, Q, M)
    members: Vec<Option<Member>>,
}

impl VehicleModes {
    /// Number of modes.
    pub fn len(&self) -> usize {
        self.lam.len()
    }

    /// `true` when empty.
    pub fn is_empty(&self) -> bool {
        self.lam.is_empty()
    }

    /// φᵢ⁽ᵈ⁾(x̄), `d` = 0…3, at `x̄ ∈ [0, 1]` (clamped); at a station the fore piece is used.
    pub fn value(&self, i: usize, x: f64, d: usize) -> f64 {
        let (p, s) = self.locate(x);
        self.piece_value(i, p, s, d)
    }

    /// The piece of `x̄ ∈ [0, 1]` (clamped; at a station the fore piece) and the local
    /// coordinate on it.
    fn locate(&self, x: f64) -> (usize, f64) {
        let x = x.clamp(0.0, 1.0);
        let p = self
            .geometry
            .partition_point(|g| g.0 + g.1 < x)
            .min(self.geometry.len() - 1);
        let (x0, len, _) = self.geometry[p];
        (p, (x - x0).clamp(0.0, len))
    }

    /// φᵢ⁽ᵈ⁾ on piece `p` at local coordinate `s` (the deflection w and its derivatives).
    #[inline]
    pub fn piece_value(&self, i: usize, p: usize, s: f64, d: usize) -> f64 {
        let (_, len, r) = self.geometry[p];
        match &self.members[p] {
            Some(m) => m.derivative(self.lam[i], &self.coef[i][p], s, d.min(3)),
            None => short_piece::value(r * self.lam[i], len, &self.coef[i][p], s, d),
        }
    }

    /// The section rotation ψᵢ(x̄) of mode i: φᵢ′ on a Bernoulli–Euler piece, the field ψ on a
    /// Timoshenko one (docs/theory.md §13); at a station the fore piece is used.
    pub fn rotation(&self, i: usize, x: f64) -> f64 {
        let (p, s) = self.locate(x);
        match &self.members[p] {
            Some(m) => m.fields(self.lam[i], &self.coef[i][p], s)[2],
            None => self.piece_value(i, p, s, 1),
        }
    }
}

/// A mode as piece coefficients and station (w, θ).
type Shape = (Vec<[f64; 4]>, Vec<[f64; 2]>);

/// Roots closer than this (relative) are re-orthogonalised in the mass.
const CLOSE: f64 = 1e-3;

fn mult_ok(group: &[NullVector]) -> bool {
    !group.is_empty()
}

impl Vehicle {
    /// The first `n` mass-normalised elastic modes.
    pub fn modes(&self, n: usize) -> CoreResult<VehicleModes> {
        let lam = self.roots(n)?;
        let mut coef: Vec<Vec<[f64; 4]>> = Vec::with_capacity(n);
        let mut stations: Vec<Vec<[f64; 2]>> = Vec::with_capacity(n);
        let mut i = 0;
        while i < n {
            let mut j = i + 1;
            while j < n && (lam[j] - lam[i]).abs() <= 1e-10 * lam[i] {
                j += 1;
            }
            let mut group = self.null_vectors(lam[i], j - i)?;
            // close (not equal) roots: the null vector at λi carries round-off of the
            // neighbouring modes ∝ ε/gap; remove their mass components at the station level
            // (the shape is then rebuilt exactly at λi from the corrected stations)
            if mult_ok(&group) {
                for u in group.iter_mut() {
                    for k in (0..coef.len()).rev() {
                        if lam[i] - lam[k] > CLOSE * lam[i] {
                            break;
                        }
                        let (c, w) = self.shape_from_stations(lam[i], u)?;
                        let p =
                            self.mass_inner2(lam[i], (&c, &w), lam[k], (&coef[k], &stations[k]));
                        for (s, us) in u.u.iter_mut().enumerate() {
                            let wk: &[f64; 2] = &stations[k][s];
                            us[0] -= p * wk[0];
                            us[1] -= p * wk[1] / lam[i];
                        }
                        for (ip, rel) in u.relative.iter_mut().enumerate() {
                            if let Some(rel) = rel {
                                let rk = self.relative_dofs(lam[k], &coef[k][ip], ip);
                                rel[0] -= p * rk[0];
                                rel[1] -= p * rk[1] / lam[i];
                            }
                        }
                    }
                }
            }
            // mode shapes, M-orthonormalised within the group
            let mut shapes: Vec<Shape> = Vec::new();
            for u in group {
                let (mut c, mut w) = self.shape_from_stations(lam[i], &u)?;
                for (cp, wp) in &shapes {
                    let p = self.mass_inner(lam[i], (&c, &w), (cp, wp));
                    for (x, y) in c.iter_mut().zip(cp) {
                        for k in 0..4 {
                            x[k] -= p * y[k];
                        }
                    }
                    for (x, y) in w.iter_mut().zip(wp) {
                        x[0] -= p * y[0];
                        x[1] -= p * y[1];
                    }
                }
                let nrm = self.mass_inner(lam[i], (&c, &w), (&c, &w)).sqrt();
                if !(nrm.is_finite() && nrm > 0.0) {
                    return Err(CoreError::NoConvergence {
                        what: "mode normalisation",
                    });
                }
                c.iter_mut()
                    .for_each(|x| x.iter_mut().for_each(|v| *v /= nrm));
                w.iter_mut()
                    .for_each(|x| x.iter_mut().for_each(|v| *v /= nrm));
                shapes.push((c, w));
            }
            for (c, w) in shapes {
                coef.push(c);
                stations.push(w);
            }
            i = j;
        }
        let mut set = VehicleModes {
            lam,
            coef,
            stations,
            geometry: self.pieces.iter().map(|p| (p.x0, p.len, p.r)).collect(),
            members: self.members(),
        };
        // sign: the larger in magnitude of φ(0), φ(1) is positive
        for i in 0..set.len() {
            let (a, b) = (set.value(i, 0.0, 0), set.value(i, 1.0, 0));
            if (if a.abs() >= b.abs() { a } else { b }) < 0.0 {
                set.coef[i]
                    .iter_mut()
                    .for_each(|x| x.iter_mut().for_each(|v| *v = -*v));
                set.stations[i]
                    .iter_mut()
                    .for_each(|x| x.iter_mut().for_each(|v| *v = -*v));
            }
        }
        Ok(set)
    }

    /// Per piece, its Timoshenko member (None: Bernoulli–Euler).
    pub(crate) fn members(&self) -> Vec<Option<Member>> {
        self.pieces
            .iter()
            .map(|p| p.is_timoshenko().then(|| Member::of(p)))
            .collect()
    }

    /// Relative DOFs (δw, δθ) = (φ(ℓ) − φ(0) − ℓ·φ′(0), φ′(ℓ) − φ′(0)) on piece `ip` of a shape
    /// at root λ with piece coefficients `c` (exact from the fore-end state on a short piece).
    fn relative_dofs(&self, lam: f64, c: &[f64; 4], ip: usize) -> [f64; 2] {
        let pc = &self.pieces[ip];
        let (beta, len) = (pc.r * lam, pc.len);
        let nu = beta * len;
        if short_piece::is_short(nu) {
            let r = short_piece::relative_from_state(nu, c);
            [r[0], r[1] / len]
        } else {
            let v = |s: f64, d: usize| short_piece::value(beta, len, c, s, d);
            [
                v(len, 0) - v(0.0, 0) - len * v(0.0, 1),
                v(len, 1) - v(0.0, 1),
            ]
        }
    }

    /// Piece coefficients and station (w, θ) of the mode with null vector `nv`: on a long piece
    /// the basis coefficients A⁻¹·(end DOFs); on a short piece the fore-end state y = M·z from
    /// its fore-end DOFs and exact relative DOFs ((SR.3) of [`short_piece`]).
    fn shape_from_stations(&self, lam: f64, nv: &NullVector) -> CoreResult<Shape> {
        let u = &nv.u;
        let mut coef = vec![[0.0; 4]; self.pieces.len()];
        for (s, link) in self.links.iter().enumerate() {
            if let Link::Piece(ip) = *link {
                let pc = &self.pieces[ip];
                let nu = pc.r * lam * pc.len;
                if pc.is_timoshenko() {
                    // end DOFs (w, ψ) from the stations' (w, ψ/λ)
                    let m = Member::of(pc).stiffness(lam)?;
                    let d = Vector4::new(u[s][0], u[s][1] * lam, u[s + 1][0], u[s + 1][1] * lam);
                    let c = m.to_coef * d;
                    coef[ip] = [c[0], c[1], c[2], c[3]];
                    continue;
                }
                if short_piece::is_short(nu) {
                    // z in ξ units: (w_a, h·θ_a/λ, δw, h·δθ/λ), h = λℓ; the relative DOFs exact
                    // where the piece is stiff (carried by the null vector), else from the stations
                    let h = lam * pc.len;
                    let rel = nv.relative[ip].unwrap_or_else(|| {
                        let (a, b) = (u[s], u[s + 1]);
                        nalgebra::Vector2::new(b[0] - a[0] - h * a[1], b[1] - a[1])
                    });
                    let z = [u[s][0], h * u[s][1], rel[0], h * rel[1]];
                    let m = short_piece::state_from_relative(nu);
                    coef[ip] = core::array::from_fn(|i| (0..4).map(|j| m[i][j] * z[j]).sum());
                    continue;
                }
                let k: PieceStiffness =
                    super::dynamic_stiffness::piece_stiffness(pc.r * lam, pc.len, pc.e, pc.r)?;
                // piece DOFs (w, θ/β) = (w, (θ/λ)/r)
                let d = Vector4::new(u[s][0], u[s][1] / pc.r, u[s + 1][0], u[s + 1][1] / pc.r);
                let c = k.a_inv * d;
                coef[ip] = [c[0], c[1], c[2], c[3]];
            }
        }
        let w = u.iter().map(|v| [v[0], v[1] * lam]).collect();
        Ok((coef, w))
    }

    /// Full mass inner product of two shapes at root λ.
    fn mass_inner(
        &self,
        lam: f64,
        a: (&[[f64; 4]], &[[f64; 2]]),
        b: (&[[f64; 4]], &[[f64; 2]]),
    ) -> f64 {
        self.mass_inner2(lam, a, lam, b)
    }

    /// Full mass inner product of a shape at root λa and one at root λb.
    fn mass_inner2(
        &self,
        lam_a: f64,
        a: (&[[f64; 4]], &[[f64; 2]]),
        lam_b: f64,
        b: (&[[f64; 4]], &[[f64; 2]]),
    ) -> f64 {
        let mut acc = 0.0;
        let (mut table, mut va, mut vb) = (Vec::new(), Vec::new(), Vec::new());
        for (ip, pc) in self.pieces.iter().enumerate() {
            if pc.is_timoshenko() {
                // ∫ μ·wa·wb + j·ψa·ψb
                let m = Member::of(pc);
                let rule = PieceRule::new(pc.len, m.wavenumber(lam_a).max(m.wavenumber(lam_b)));
                for (s, w) in rule.nodes() {
                    let fa = m.fields(lam_a, &a.0[ip], s);
                    let fb = m.fields(lam_b, &b.0[ip], s);
                    acc += w * (pc.mu * fa[0] * fb[0] + pc.rot * fa[2] * fb[2]);
                }
                continue;
            }
            let (ba, bb) = (pc.r * lam_a, pc.r * lam_b);
            let rule = PieceRule::new(pc.len, ba.max(bb));
            rule.values012(ba, &a.0[ip], &mut table, &mut va);
            // the norm of one shape (a = b) evaluates it once
            let vb = if ba == bb && a.0[ip] == b.0[ip] {
                &va
            } else {
                rule.values012(bb, &b.0[ip], &mut table, &mut vb);
                &vb
            };
            for (((_, w), fa), fb) in rule.nodes().zip(&va).zip(vb) {
                let (fa, fb) = (fa[0], fb[0]);
                acc += w * pc.mu * fa * fb;
            }
        }
        for (s, st) in self.stations.iter().enumerate() {
            acc += st.mass * a.1[s][0] * b.1[s][0] + st.inertia * a.1[s][1] * b.1[s][1];
        }
        acc
    }
}
