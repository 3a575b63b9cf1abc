//! Ritz matrices of the general vehicle (paper Eq. 10–12 with the real axial load).
//!
//! With the mass-normalised exact modes of [`super::modes`] as admissible functions:
//!
//! ```text
//! M_ij  = Σ_p ∫ μ φi φj dx̄ + Σ_s (M̄s φi φj + J̄s φi′ φj′)                 (= δij)
//! K0_ij = Σ_p ∫ e φi″ φj″ dx̄ + Σ_joints (k̄r Δφi′ Δφj′ + k̄s Δφi Δφj)      (= ω̄i² δij)
//! G_ij  = Σ_p ∫ n(x̄) φi′ φj′ dx̄,  n(x̄) = (mass ahead of x̄)/(total mass)
//! F_ij  = φi(1)·φj′(1)                                                   (follower force)
//! ```
//!
//! On a Timoshenko piece (docs/theory.md §13, T.10–T.11) the mode is the pair (w, ψ): M gains
//! ∫ j·ψi·ψj, K0 is ∫ e·ψi′·ψj′ + γ·Qi·Qj (the shear strain energy, Q = s·(w′ − ψ)), G stays on the
//! centreline slope w′, F_ij = wi(1)·ψj(1), and a point mass's inertia and a joint's k̄r act on ψ.
//!
//! ```text
//! Cj_ij = Σ_joints (c̄r Δφi′ Δφj′ + c̄s Δφi Δφj)                           (joint dashpots)
//! ```
//!
//! The thrust P0 at the tail accelerates the whole vehicle, so the compression at x̄ is
//! P0·n(x̄), stepping up at each point mass; for a uniform vehicle n(x̄) = x̄, the paper's load.
//! Δ is the jump across a joint (fore station minus aft station); a rigid sense has no term.
//! M and K0 are computed by quadrature, not assumed.

use super::layout::{Link, Vehicle};
use super::modes::VehicleModes;
use super::quadrature::PieceRule;
use super::timoshenko::Member;
use crate::error::CoreResult;
use crate::stability::RitzMatrices;
use faer::Mat;

/// The Ritz model of a [`Vehicle`] with N modes.
#[derive(Debug, Clone)]
pub struct VehicleRitz {
    /// the admissible functions
    pub modes: VehicleModes,
    /// mass matrix M
    pub m: Mat<f64>,
    /// elastic stiffness K0
    pub k0: Mat<f64>,
    /// geometric stiffness G of the axial load per unit thrust
    pub g: Mat<f64>,
    /// follower-force matrix F
    pub f: Mat<f64>,
    /// joint dashpot damping matrix (non-dimensional time)
    pub c_joint: Mat<f64>,
}

impl VehicleRitz {
    /// Computes the modes and the matrices (Gauss–Legendre, 16 points per half wavelength of the
    /// highest mode on each piece; the basis by angle addition, see `super::quadrature`).
    pub fn new(vehicle: &Vehicle, n: usize) -> CoreResult<Self> {
        let modes = vehicle.modes(n)?;
        Ok(Self::from_modes(vehicle, modes))
    }

    /// Builds the matrices from the modes of `vehicle`.
    pub fn from_modes(vehicle: &Vehicle, modes: VehicleModes) -> Self {
        let n = modes.len();
        let lam_max = modes.lam.iter().cloned().fold(0.0, f64::max);
        // the quadrature sums, lower triangles packed row by row (entry (i, j ≤ i) at
        // i(i+1)/2 + j), then moved into the matrices
        let packed = n * (n + 1) / 2;
        let (mut qm, mut qk, mut qg) = (vec![0.0; packed], vec![0.0; packed], vec![0.0; packed]);
        let mut v = vec![[0.0; 3]; n];
        let mut table = Vec::new();
        let mut values: Vec<Vec<[f64; 3]>> = vec![Vec::new(); n];
        for (ip, pc) in vehicle.pieces.iter().enumerate() {
            let slope_axial = pc.mu / vehicle.total_mass;
            if pc.is_timoshenko() {
                // (T.10): M on (w, ψ), K0 on ψ′ and the shear γ·Q, G on w′
                let mb = Member::of(pc);
                let rule = PieceRule::new(pc.len, mb.wavenumber(lam_max));
                for (s, w) in rule.nodes() {
                    let f: Vec<[f64; 5]> = (0..n)
                        .map(|i| mb.fields(modes.lam[i], &modes.coef[i][ip], s))
                        .collect();
                    let axial = pc.axial0 + slope_axial * s;
                    for (i, fi) in f.iter().enumerate() {
                        let row = i * (i + 1) / 2;
                        for (j, fj) in f[..=i].iter().enumerate() {
                            qm[row + j] += w * (pc.mu * fi[0] * fj[0] + pc.rot * fi[2] * fj[2]);
                            qk[row + j] += w * (pc.e * fi[3] * fj[3] + pc.gamma * fi[4] * fj[4]);
                            qg[row + j] += w * axial * fi[1] * fj[1];
                        }
                    }
                }
                continue;
            }
            let rule = PieceRule::new(pc.len, lam_max * pc.r);
            // (φ, φ′, φ″) of every mode at every node
            for (i, vals) in values.iter_mut().enumerate() {
                rule.values012(pc.r * modes.lam[i], &modes.coef[i][ip], &mut table, vals);
            }
            for (q, (s, w)) in rule.nodes().enumerate() {
                for (vi, vals) in v.iter_mut().zip(&values) {
                    *vi = vals[q];
                }
                let axial = pc.axial0 + slope_axial * s;
                let (wm, wk, wg) = (w * pc.mu, w * pc.e, w * axial);
                for (i, vi) in v.iter().enumerate() {
                    let row = i * (i + 1) / 2;
                    let (am, ak, ag) = (wm * vi[0], wk * vi[2], wg * vi[1]);
                    let (rm, rk, rg) = (
                        &mut qm[row..=row + i],
                        &mut qk[row..=row + i],
                        &mut qg[row..=row + i],
                    );
                    for (j, vj) in v[..=i].iter().enumerate() {
                        rm[j] += am * vj[0];
                        rk[j] += ak * vj[2];
                        rg[j] += ag * vj[1];
                    }
                }
            }
        }
        let lower = |q: &[f64]| {
            Mat::<f64>::from_fn(
                n,
                n,
                |i, j| if j <= i { q[i * (i + 1) / 2 + j] } else { 0.0 },
            )
        };
        let (mut m, mut k0, mut g) = (lower(&qm), lower(&qk), lower(&qg));
        let mut c_joint = Mat::<f64>::zeros(n, n);
        let st = &modes.stations;
        for (s, station) in vehicle.stations.iter().enumerate() {
            for i in 0..n {
                for j in 0..=i {
                    m[(i, j)] += station.mass * st[i][s][0] * st[j][s][0]
                        + station.inertia * st[i][s][1] * st[j][s][1];
                }
            }
        }
        for (s, link) in vehicle.links.iter().enumerate() {
            if let Link::Joint { ks, kr, cs, cr, .. } = *link {
                let dw: Vec<f64> = (0..n).map(|i| st[i][s][0] - st[i][s + 1][0]).collect();
                let dt: Vec<f64> = (0..n).map(|i| st[i][s][1] - st[i][s + 1][1]).collect();
                let term = |k: f64, d: &[f64], i: usize, j: usize| {
                    if k.is_finite() {
                        k * d[i] * d[j]
                    } else {
                        0.0
                    }
                };
                for i in 0..n {
                    for j in 0..=i {
                        k0[(i, j)] += term(kr, &dt, i, j) + term(ks, &dw, i, j);
                        c_joint[(i, j)] += cr * dt[i] * dt[j] + cs * dw[i] * dw[j];
                    }
                }
            }
        }
        for i in 0..n {
            for j in 0..i {
                m[(j, i)] = m[(i, j)];
                k0[(j, i)] = k0[(i, j)];
                g[(j, i)] = g[(i, j)];
                c_joint[(j, i)] = c_joint[(i, j)];
            }
        }
        let tip: Vec<f64> = (0..n).map(|i| modes.value(i, 1.0, 0)).collect();
        // the follower force normal to the tail section: its lateral part −P0·ψ(1) (T.11)
        let tip_slope: Vec<f64> = (0..n).map(|i| modes.rotation(i, 1.0)).collect();
        let f = Mat::<f64>::from_fn(n, n, |i, j| tip[i] * tip_slope[j]);
        Self {
            modes,
            m,
            k0,
            g,
            f,
            c_joint,
        }
    }

    /// K(P̄0) = K0 − P̄0·G + P̄0·F.
    pub fn stiffness(&self, p0: f64) -> Mat<f64> {
        let n = self.modes.len();
        Mat::<f64>::from_fn(n, n, |i, j| {
            self.k0[(i, j)] - p0 * self.g[(i, j)] + p0 * self.f[(i, j)]
        })
    }

    /// Generalised force of a unit transverse force at x̄: φᵢ(x̄).
    pub fn generalized_force(&self, x: f64) -> Vec<f64> {
        (0..self.modes.len())
            .map(|i| self.modes.value(i, x, 0))
            .collect()
    }
}

/// The four matrix accessors of [`RitzMatrices`] for a model that keeps M, K0, G and F as its
/// fields `m`, `k0`, `g`, `f` (the vehicle's Ritz model and the given matrices).
macro_rules! matrix_accessors {
    () => {
        fn mass_matrix(&self) -> &faer::Mat<f64> {
            &self.m
        }
        fn elastic_stiffness(&self) -> &faer::Mat<f64> {
            &self.k0
        }
        fn geometric_stiffness(&self) -> &faer::Mat<f64> {
            &self.g
        }
        fn follower_matrix(&self) -> &faer::Mat<f64> {
            &self.f
        }
    };
}
pub(crate) use matrix_accessors;

/// Whether a damping matrix has any non-zero entry (dashpots that make the search damped).
pub(crate) fn any_nonzero(a: &Mat<f64>) -> bool {
    a.col_iter().any(|c| c.iter().any(|&v| v != 0.0))
}

impl RitzMatrices for VehicleRitz {
    fn n(&self) -> usize {
        self.modes.len()
    }
    matrix_accessors!();
    /// C = diag(2ζᵢω̄ᵢ) + Cj (the joint dashpots).
    fn damping_matrix(&self, zeta: &[f64]) -> Mat<f64> {
        let n = self.modes.len();
        Mat::<f64>::from_fn(n, n, |i, j| {
            let modal = if i == j {
                2.0 * zeta[i] * self.modes.lam[i] * self.modes.lam[i]
            } else {
                0.0
            };
            modal + self.c_joint[(i, j)]
        })
    }
    fn omega1(&self) -> f64 {
        self.modes.lam[0] * self.modes.lam[0]
    }
    fn natural_frequencies(&self) -> Vec<f64> {
        self.modes.lam.iter().map(|l| l * l).collect()
    }
    fn has_discrete_damping(&self) -> bool {
        any_nonzero(&self.c_joint)
    }
}
