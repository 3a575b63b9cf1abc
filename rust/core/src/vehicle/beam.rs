//! The paper's jointed beam as a preset of the vehicle (docs/theory.md §1, paper Eq. 6).
//!
//! The free–free jointed bipartite beam of the paper is the non-dimensional vehicle
//! L = EI = m = 1: two uniform segments of lengths `l1` (nose to joint) and `1 − l1`, one joint
//! with a rotational spring `kr = kr_dim·L/EI` and a shear spring `ks = ks_dim·L³/EI`, no point
//! mass, no dashpot. Its references are EI_ref = m_ref = L = 1, so the vehicle's non-dimensional
//! results are the paper's: P̄0 = P0, ω̄ = λ², time in units of √(mL⁴/EI) = 1. Every root, mode,
//! Ritz matrix and critical force of the beam is the vehicle's ([`super::roots`],
//! [`super::modes`], [`super::ritz`], [`crate::stability`]).

use super::layout::{Joint, Segment, Vehicle, JOINT_STIFFNESS_RANGE};
use crate::error::{check_closed, CoreError, CoreResult};

/// Shortest segment of the beam, as a fraction of its length: `MIN_L1 <= l1 <= 1 - MIN_L1`.
pub const MIN_L1: f64 = 0.01;
/// Smallest joint stiffness of the beam (non-dimensional kr, ks): the vehicle's range.
pub const MIN_STIFFNESS: f64 = JOINT_STIFFNESS_RANGE.0;
/// Largest joint stiffness of the beam (non-dimensional kr, ks): the vehicle's range.
pub const MAX_STIFFNESS: f64 = JOINT_STIFFNESS_RANGE.1;

impl Vehicle {
    /// The paper's jointed beam: the non-dimensional vehicle L = EI = m = 1 with the joint at
    /// `l1` from the nose, rotational spring `kr` and shear spring `ks` (see the module docs).
    ///
    /// # Errors
    /// [`CoreError::InvalidParameter`] when `l1 ∉ [0.01, 0.99]` ([`MIN_L1`]) or
    /// `kr`, `ks ∉ [1e-6, 1e12]`, or any is not finite.
    pub fn jointed_beam(l1: f64, kr: f64, ks: f64) -> CoreResult<Self> {
        check_closed("l1", l1, MIN_L1, 1.0 - MIN_L1, "0.01 <= l1 <= 0.99")?;
        check_closed("kr", kr, MIN_STIFFNESS, MAX_STIFFNESS, "1e-6 <= kr <= 1e12")?;
        check_closed("ks", ks, MIN_STIFFNESS, MAX_STIFFNESS, "1e-6 <= ks <= 1e12")?;
        let seg = |length| Segment {
            length,
            ei: 1.0,
            mass_per_length: 1.0,
            shear_stiffness: f64::INFINITY,
            rotary_inertia: 0.0,
        };
        let joint = Joint {
            kr,
            ks,
            cr: 0.0,
            cs: 0.0,
        };
        // L = l1 + (1 − l1) is exactly 1: |fl(1 − l1) − (1 − l1)| ≤ 2⁻⁵⁴ rounds back to 1
        Vehicle::new(&[seg(l1), seg(1.0 - l1)], &[joint], &[]).map_err(|_| {
            CoreError::InvalidInput {
                name: "jointed beam",
                reason: "not a valid two-segment vehicle",
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::RitzMatrices;
    use crate::vehicle::VehicleRitz;

    const UNIFORM: [f64; 4] = [4.730040745, 7.853204624, 10.995607838, 14.137165491];

    #[test]
    fn the_references_are_the_beams() {
        let b = Vehicle::jointed_beam(0.2, 3000.0, 3000.0).unwrap();
        assert_eq!((b.length, b.ei_ref, b.m_ref), (1.0, 1.0, 1.0));
        assert_eq!((b.time_scale(), b.force_scale()), (1.0, 1.0));
        assert_eq!(b.stations.len(), 4); // nose, both sides of the joint, tail
    }

    #[test]
    fn stiff_joint_gives_uniform_roots() {
        let b = Vehicle::jointed_beam(0.3, 1e10, 1e10).unwrap();
        let r = b.roots(4).unwrap();
        for (x, y) in r.iter().zip(UNIFORM) {
            assert!((x - y).abs() / y < 1e-7, "{x} vs {y}");
        }
    }

    #[test]
    fn count_is_consistent_with_roots() {
        let b = Vehicle::jointed_beam(0.2, 3000.0, 3000.0).unwrap();
        let r = b.roots(12).unwrap();
        for (k, &x) in r.iter().enumerate() {
            assert_eq!(b.count_below(x * (1.0 - 1e-6)).unwrap(), k);
            assert_eq!(b.count_below(x * (1.0 + 1e-6)).unwrap(), k + 1);
        }
    }

    #[test]
    fn a_grid_point_on_a_segments_clamped_frequency_does_not_fake_a_root() {
        // the grid j·π meets the clamped–clamped frequencies ≈ (k + ½)π/ℓ of a segment when
        // j·ℓ is a half-integer: l1 = 0.1 at j = 5, 15, …; l1 = 0.5 at every odd j (formerly a
        // root reported at 15π exactly, below which the count proved none)
        for (l1, kr, ks) in [
            (0.1, 0.01, 0.01),
            (0.1, 3.0, 40.0),
            (0.5, 1e8, 1e8),
            (0.5, 3.0, 40.0),
        ] {
            let b = Vehicle::jointed_beam(l1, kr, ks).unwrap();
            let r = b.roots(40).unwrap();
            for (k, &x) in r.iter().enumerate() {
                if k + 1 < r.len() && r[k + 1] - x < 1e-6 * x {
                    continue; // a double root: counted below
                }
                assert!(
                    b.count_below(x * (1.0 + 1e-6)).unwrap() > k,
                    "({l1}, {kr}, {ks}) root {k} = {x}"
                );
                assert!(
                    b.count_below(x * (1.0 - 1e-6)).unwrap() <= k,
                    "({l1}, {kr}, {ks}) root {k} = {x}"
                );
            }
        }
    }

    #[test]
    fn symmetric_soft_joint_double_roots_are_not_lost() {
        // l1 = 1/2 with very soft springs: nearly decoupled identical halves.
        let b = Vehicle::jointed_beam(0.5, 1e-2, 1e-2).unwrap();
        let r = b.roots(10).unwrap();
        for w in r.windows(2) {
            assert!(w[1] >= w[0]);
        }
        assert!(b.count_below(r[9] * 1.0001).unwrap() >= 10);
    }

    #[test]
    fn the_ends_of_the_ranges_are_accepted_and_beyond_them_refused() {
        for (l1, k) in [(MIN_L1, MIN_STIFFNESS), (1.0 - MIN_L1, MAX_STIFFNESS)] {
            assert!(Vehicle::jointed_beam(l1, k, k).is_ok(), "{l1} {k}");
        }
        assert!(Vehicle::jointed_beam(0.0, 1.0, 1.0).is_err());
        assert!(Vehicle::jointed_beam(1.0, 1.0, 1.0).is_err());
        assert!(Vehicle::jointed_beam(f64::NAN, 1.0, 1.0).is_err());
        assert!(Vehicle::jointed_beam(0.5, 0.0, 1.0).is_err());
        assert!(Vehicle::jointed_beam(0.5, 1.0, f64::INFINITY).is_err());
        let e = Vehicle::jointed_beam(0.5, 1.0, 2e12).unwrap_err();
        assert_eq!(
            e.to_string(),
            "ks = 2e+12 is out of range; allowed: 1e-6 <= ks <= 1e12"
        );
        let b = Vehicle::jointed_beam(0.5, 1.0, 1.0).unwrap();
        assert!(b.roots(0).is_err());
        assert!(b.roots(crate::vehicle::MAX_MODES + 1).is_err());
    }

    #[test]
    #[allow(clippy::needless_range_loop)] // (i, j) index M, K0 and the frequencies alike
    fn mass_is_identity_and_k0_is_diagonal() {
        for &(l1, kr, ks) in &[(0.2, 3000.0, 3000.0), (0.6, 1.0, 100.0), (0.5, 1e-2, 1e8)] {
            let b = Vehicle::jointed_beam(l1, kr, ks).unwrap();
            let r = VehicleRitz::new(&b, 12).unwrap();
            let w = r.natural_frequencies();
            for i in 0..12 {
                let l4 = w[i] * w[i];
                for j in 0..12 {
                    let e = if i == j { 1.0 } else { 0.0 };
                    assert!((r.m[(i, j)] - e).abs() < 1e-10, "M {i} {j} {}", r.m[(i, j)]);
                    let ke = if i == j { l4 } else { 0.0 };
                    let scale = l4.max(w[j] * w[j]);
                    assert!(
                        (r.k0[(i, j)] - ke).abs() < 1e-9 * scale,
                        "K0 {i} {j} {} vs {ke} ({l1},{kr},{ks})",
                        r.k0[(i, j)]
                    );
                }
            }
        }
    }

    #[test]
    fn the_axial_load_is_the_papers() {
        // P(x)/P0 = x for the uniform beam (paper Eq. 9)
        let b = Vehicle::jointed_beam(0.3, 50.0, 70.0).unwrap();
        for x in [0.0, 0.1, 0.3, 0.55, 1.0] {
            assert!((b.axial_load(x) - x).abs() < 1e-15, "{x}");
        }
    }
}
