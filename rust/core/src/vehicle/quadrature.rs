//! Gauss–Legendre quadrature over a piece, with the scaled basis tabulated by angle addition.
//!
//! The rule is the composite one of [`crate::modes::segment_rule`]: P = max(⌈β_max·ℓ/π⌉, 2)
//! panels of width h = ℓ/P, 16 points each (one panel per half wavelength of the highest mode).
//! At a node s = cₚ + u (cₚ the centre of panel p, u = ½h·tₖ the same offsets in every panel)
//!
//! ```text
//! sin βs = sin βcₚ·cos βu + cos βcₚ·sin βu,   cos βs = cos βcₚ·cos βu − sin βcₚ·sin βu,
//! e^(−βs) = e^(−βcₚ)·e^(−βu),                 e^(−β(ℓ−s)) = e^(−β(ℓ−cₚ))·e^(βu),
//! ```
//!
//! so a mode costs 16 + P evaluations of sin/cos and twice as many exponentials per piece
//! instead of 16·P of each. With β ≤ β_max, |βu| ≤ π/2 and the factors e^(±βu) stay in
//! [0.2, 4.9]: each tabulated value is within a few ulps of the direct one.

use crate::modes::gauss_legendre;
use std::f64::consts::PI;

/// The composite rule on one piece.
pub(crate) struct PieceRule {
    len: f64,
    /// panel centres cₚ
    centres: Vec<f64>,
    /// node offsets u = ½h·tₖ from the centre, and their weights ½h·wₖ
    offsets: Vec<(f64, f64)>,
}

impl PieceRule {
    /// The rule on a piece of length `len` for wavenumbers up to `beta_max`.
    pub(crate) fn new(len: f64, beta_max: f64) -> Self {
        let panels = ((beta_max * len / PI).ceil() as usize).max(2);
        let h = len / panels as f64;
        Self {
            len,
            centres: (0..panels).map(|p| (p as f64 + 0.5) * h).collect(),
            offsets: gauss_legendre()
                .iter()
                .map(|&(t, w)| (0.5 * h * t, 0.5 * h * w))
                .collect(),
        }
    }

    /// Number of nodes.
    pub(crate) fn len(&self) -> usize {
        self.centres.len() * self.offsets.len()
    }

    /// The nodes (s, weight), panel by panel.
    pub(crate) fn nodes(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.centres
            .iter()
            .flat_map(move |&c| self.offsets.iter().map(move |&(u, w)| (c + u, w)))
    }

    /// `[sin βs, cos βs, e^(−βs), e^(−β(ℓ−s))]` at every node, in the order of [`Self::nodes`],
    /// into `out` (cleared first).
    pub(crate) fn basis(&self, beta: f64, out: &mut Vec<[f64; 4]>) {
        out.clear();
        out.reserve(self.len());
        let per_offset: Vec<[f64; 4]> = self
            .offsets
            .iter()
            .map(|&(u, _)| {
                let (su, cu) = (beta * u).sin_cos();
                [su, cu, (-beta * u).exp(), (beta * u).exp()]
            })
            .collect();
        for &c in &self.centres {
            let (sc, cc) = (beta * c).sin_cos();
            let (e0, e1) = ((-beta * c).exp(), (-beta * (self.len - c)).exp());
            for o in &per_offset {
                out.push([
                    sc * o[1] + cc * o[0],
                    cc * o[1] - sc * o[0],
                    e0 * o[2],
                    e1 * o[3],
                ]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::{basis, segment_rule};

    #[test]
    fn nodes_and_basis_are_those_of_the_direct_rule() {
        for &(len, beta_max, beta) in &[(0.2, 26.1, 26.1), (0.8, 26.1, 4.7), (0.01, 300.0, 250.0)] {
            let rule = PieceRule::new(len, beta_max);
            let direct = segment_rule(len, beta_max);
            assert_eq!(rule.len(), direct.len());
            let mut table = Vec::new();
            rule.basis(beta, &mut table);
            for (((s, w), &(sd, wd)), b) in rule.nodes().zip(&direct).zip(&table) {
                assert!((s - sd).abs() <= 4.0 * f64::EPSILON * len, "{s} vs {sd}");
                assert!((w - wd).abs() <= 4.0 * f64::EPSILON * wd, "{w} vs {wd}");
                let d = basis(beta, len, sd, 0);
                for k in 0..4 {
                    assert!((b[k] - d[k]).abs() <= 1e-14, "{k}: {} vs {}", b[k], d[k]);
                }
            }
        }
    }
}
