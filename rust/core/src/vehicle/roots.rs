//! The natural frequencies of the vehicle: the roots λᵢ (ω̄ᵢ = λᵢ²) of its exact dynamic
//! stiffness, none skipped or doubled.
//!
//! One factorisation at a trial λ ([`super::dynamic_stiffness`]) gives both the
//! Wittrick–Williams count J(λ) of the elastic roots below λ and the magnitude of the pole-free
//! root function f(λ) = det K·Π det A_p. The search spends as few of them as it can:
//!
//! 1. **Brackets from the count.** Trial points λ = j·π/Φ, j = 1, 2, … (Φ = Σ r·ℓ, the phase
//!    length of the pieces: the roots of a free–free beam lie near (j + ½)·π/Φ, so these points
//!    fall between them) up to the first with J ≥ n, growing by 1.5 beyond j = n + 1. An interval
//!    with more than one root inside (J steps by more than 1 across it), or with one but no sign
//!    change of f (round-off near the floor), is bisected on the count until each holds one
//!    root and f changes sign across it; a multiple root, which no bisection separates, is
//!    returned with its multiplicity once its interval is a few ulps wide.
//! 2. **Brent's method with the side from the count.** In an interval with J = k at the lower
//!    and k + 1 at the upper end, Brent's method (inverse quadratic interpolation, secant,
//!    bisection; Brent 1973, ch. 4), its first trial the middle, runs on g(λ) = ±|f(λ)|, the sign + where J(λ) ≤ k and −
//!    where J(λ) > k. Between two roots f keeps its sign, so g is ±f, as smooth as f, with its
//!    only zero at the root; and the bracket Brent keeps is always the one across which the
//!    count steps, even where round-off flips the sign of f next to the root. It stops when the
//!    bracket is 4 ulps wide — or, where the round-off of the factorisation hides the root
//!    itself, 1e-12 (relative) wide after four more steps: the root comes with its proof, J = k
//!    just below and k + 1 just above.
//!
//! At N = 8 the paper's vehicle takes about 8 factorisations per root (the grid included), a
//! third of what bisection on the count to one root per interval and Brent's method there took.

use super::check_count;
use super::dynamic_stiffness::{Factor, Factorisation, Workspace};
use super::layout::Vehicle;
use crate::error::{CoreError, CoreResult};
use std::f64::consts::PI;

/// A root below the floor cannot be trusted by the count (rigid-body eigenvalues ≈ round-off).
const FLOOR: f64 = 1e-3;

/// Largest trial root λ accepted by the public count and root function.
pub const MAX_LAM: f64 = 1e6;

/// A trial point closer than this to a clamped–clamped frequency of a piece (in the margin
/// 2e^(−ν) − cos ν·(1 + e^(−2ν)), which is ≈ ±(ν − ν_c) there) is moved off it.
const POLE_MARGIN: f64 = 1e-6;

/// Most bisections that may split one interval of several roots.
const MAX_SPLITS: usize = 200;

/// Most iterations of Brent's method for one root (it needs about 6; bisection alone, 60).
const MAX_BRENT: usize = 200;

/// A bracket this narrow (relative) ends Brent's method after at most [`MAX_FINE`] more steps,
/// 4 ulps wide or not: closer than that a root may lie in the round-off of the factorisation
/// (seen: ±6e-13 with point masses), where the count and f flip at random and more steps only
/// wander.
const FINE: f64 = 1e-12;

/// Steps of Brent's method allowed once the bracket is [`FINE`] (a clean root needs 2 or 3).
const MAX_FINE: usize = 4;

/// The factorisation of the search and its reused buffers.
struct Prober {
    method: Factorisation,
    ws: Workspace,
}

/// The count and the root function at one trial λ.
#[derive(Debug, Clone, Copy)]
struct Probe {
    lam: f64,
    count: usize,
    sign: f64,
    log_abs: f64,
}

impl Vehicle {
    /// Phase length Σ r·ℓ over the pieces (1 for a uniform vehicle): roots are ≈ π/Σrℓ apart.
    fn phase_length(&self) -> f64 {
        self.pieces.iter().map(|p| p.r * p.len).sum()
    }

    /// The first `n` elastic roots λ₁ ≤ … ≤ λₙ (ω̄ᵢ = λᵢ², repeated by multiplicity).
    ///
    /// # Errors
    /// `n ∉ [1, 100]` → [`CoreError::InvalidParameter`]; a root below the search floor or a
    /// failed isolation → [`CoreError::NoConvergence`].
    pub fn roots(&self, n: usize) -> CoreResult<Vec<f64>> {
        #[cfg(test)]
        if tests::DENSE.with(|d| d.get()) {
            return self.roots_by(n, Factorisation::DenseLblt);
        }
        self.roots_by(n, Factorisation::BlockTridiagonal)
    }

    /// [`Self::roots`] with the factorisation `method` ([`Factorisation::DenseLblt`] is the
    /// reference the default block elimination is checked and benchmarked against).
    ///
    /// # Errors
    /// As [`Self::roots`].
    pub fn roots_by(&self, n: usize, method: Factorisation) -> CoreResult<Vec<f64>> {
        check_count(n)?;
        let pr = &mut Prober {
            method,
            ws: Workspace::new(),
        };
        let min_phase = self
            .pieces
            .iter()
            .map(|p| p.r * p.len)
            .fold(f64::INFINITY, f64::min);
        // short pieces and stiff springs are carried in relative DOFs (see
        // `super::dynamic_stiffness`), so the rigid-body eigenvalues and the count stay exact at
        // any λ ≥ FLOOR, however short a piece. The grid starts from the first of
        // FLOOR·(min rℓ)^(−3/4) (a good start for pieces of ordinary length) and FLOOR·10ᵏ that
        // lies below the first root.
        let guess = FLOOR * min_phase.powf(-0.75).max(1.0);
        let mut first = self.probe(pr, guess)?;
        if first.count != 0 {
            first = self.probe(pr, FLOOR)?;
            if first.count != 0 {
                return Err(CoreError::NoConvergence {
                    what: "root isolation (an elastic root lies below the search floor)",
                });
            }
            while first.lam * 10.0 < guess {
                let p = self.probe(pr, first.lam * 10.0)?;
                if p.count != 0 {
                    break;
                }
                first = p;
            }
        }
        // 1. the grid, counts made monotone (a glitch of round-off never un-counts a root)
        let step = PI / self.phase_length();
        let mut pts = Vec::with_capacity(2 * n + 8);
        pts.push(first);
        let mut j = 1usize;
        let mut grow = 0;
        while pts.last().map_or(0, |p| p.count) < n {
            let prev = *pts.last().expect("nonempty");
            let lam = if j <= n + 1 {
                (j as f64 * step).max(prev.lam * (1.0 + 1e-6))
            } else {
                grow += 1;
                if grow > 60 {
                    return Err(CoreError::NoConvergence {
                        what: "root bracketing",
                    });
                }
                prev.lam * 1.5
            };
            j += 1;
            if lam <= prev.lam {
                continue;
            }
            let mut p = self.probe_off_poles(pr, lam)?;
            p.count = p.count.max(prev.count);
            pts.push(p);
        }
        // 2. one root per interval, then Brent in each
        let mut out = Vec::with_capacity(n + 4);
        let mut splits = 0;
        while out.len() < n {
            let k = out.len();
            let ib = pts.partition_point(|p| p.count <= k);
            let (a, b) = (pts[ib - 1], pts[ib]);
            if b.count - a.count == 1 && a.sign != b.sign {
                out.push(self.polish(pr, k, a, b)?);
                splits = 0;
                continue;
            }
            // several roots, or a count step without a sign change (round-off near the floor):
            // bisect on the count alone
            let m = 0.5 * (a.lam + b.lam);
            if b.lam - a.lam <= 4e-15 * b.lam || splits >= MAX_SPLITS {
                // a multiple root (or one the count cannot resolve further)
                for _ in k..b.count {
                    out.push(m);
                }
                splits = 0;
                continue;
            }
            let mut p = self.probe_off_poles(pr, m)?;
            p.count = p.count.clamp(a.count, b.count);
            pts.insert(ib, p);
            splits += 1;
        }
        out.truncate(n);
        Ok(out)
    }

    /// Validates a trial root for [`Self::count_below`] and [`Self::root_function`] called from
    /// outside: finite, `1e-3 <= lam <= 1e6` (the search floor, below which the count drowns in
    /// round-off, and [`MAX_LAM`]).
    pub fn check_lam(&self, lam: f64) -> CoreResult<f64> {
        crate::error::check_closed("lam", lam, FLOOR, MAX_LAM, "1e-3 <= lam <= 1e6")
    }

    /// The pole-free root function f(λ) = det K(λ)·Π det A_p of the module docs (its zeros are the
    /// roots λᵢ; its magnitude is bounded to the range of `f64`).
    pub fn root_function(&self, lam: f64) -> CoreResult<f64> {
        let pr = &mut Prober {
            method: Factorisation::BlockTridiagonal,
            ws: Workspace::new(),
        };
        let p = self.probe(pr, lam)?;
        Ok(p.sign * p.log_abs.clamp(-700.0, 700.0).exp())
    }

    /// [`Self::probe`] at λ or, where λ is within [`POLE_MARGIN`] of a clamped–clamped frequency
    /// of a piece (a pole of its dynamic stiffness, where the count is decided by round-off), at
    /// λ moved up by a few parts in 1e6 (for trial points whose place does not matter: the grid,
    /// the bisections and the bracket of Brent's method, which keeps the λ actually probed).
    /// On the grid j·π/Φ of a uniform vehicle this happens whenever j·ℓ/L is a half-integer, e.g.
    /// λ = 15π for the beam with l1 = 0.1 (ν = 13.5π on the aft segment).
    fn probe_off_poles(&self, pr: &mut Prober, lam: f64) -> CoreResult<Probe> {
        let mut l = lam;
        for _ in 0..8 {
            let near = self.pieces.iter().any(|p| {
                let nu = p.r * l * p.len;
                !p.is_timoshenko()
                    && !super::short_piece::is_short(nu)
                    && super::basis::clamped_margin(nu).abs() < POLE_MARGIN
            });
            if !near {
                break;
            }
            l *= 1.0 + 4.0 * POLE_MARGIN;
        }
        self.probe(pr, l)
    }

    /// The count and root function at λ, nudging off a singular pivot.
    fn probe(&self, pr: &mut Prober, lam: f64) -> CoreResult<Probe> {
        #[cfg(test)]
        tests::PROBES.with(|c| c.set(c.get() + 1));
        let (lam, f): (f64, Factor) = match self.factor_by(lam, pr.method, &mut pr.ws) {
            Ok(f) => (lam, f),
            Err(_) => {
                let l = lam * (1.0 + 1e-12);

                (l, self.factor_by(l, pr.method, &mut pr.ws)?)
            }
        };
        Ok(Probe {
            lam,
            count: f.count,
            sign: f.sign,
            log_abs: f.log_abs,
        })
    }

    /// The root where the count steps from `k` to `k + 1`, between `a` (count k) and `b`
    /// (count k + 1): Brent's method on g = ±|f| with the side from the count (module docs).
    fn polish(&self, pr: &mut Prober, k: usize, a: Probe, b: Probe) -> CoreResult<f64> {
        // |f| relative to its size at the ends, bounded so that it neither overflows nor is 0
        let c0 = 0.5 * (a.log_abs + b.log_abs);
        let value = |p: &Probe| {
            let mag = (p.log_abs - c0).clamp(-700.0, 700.0).exp();
            if p.count <= k {
                mag
            } else {
                -mag
            }
        };
        // first trial: the middle (near the asymptotic root (j + ½)·π/Φ of a free–free beam)
        let mid = self.probe_off_poles(pr, 0.5 * (a.lam + b.lam))?;
        let g = |x: f64| -> CoreResult<f64> { Ok(value(&self.probe(pr, x)?)) };
        let (a, b) = if mid.count <= k { (mid, b) } else { (a, mid) };
        brent_bracketed(g, a.lam, b.lam, value(&a), value(&b))
    }
}

/// Brent's method (the ALGOL 60 procedure `zero` of Brent 1973, ch. 4, with t = 0): the zero of
/// `f` in `[a, b]` where `f(a)` and `f(b)` have opposite signs, to a bracket of 4 ulps, or of
/// [`FINE`] (relative) when the last [`MAX_FINE`] steps inside that did not get it to 4 ulps.
fn brent_bracketed(
    mut f: impl FnMut(f64) -> CoreResult<f64>,
    a0: f64,
    b0: f64,
    fa0: f64,
    fb0: f64,
) -> CoreResult<f64> {
    let (mut a, mut b, mut fa, mut fb) = (a0, b0, fa0, fb0);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    let mut fine = 0;
    for _ in 0..MAX_BRENT {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs();
        let m = 0.5 * (c - b);
        if (c - b).abs() <= FINE * b.abs() {
            fine += 1;
        }
        if m.abs() <= tol || fb == 0.0 || fine > MAX_FINE {
            return Ok(b);
        }
        if e.abs() < tol || fa.abs() <= fb.abs() {
            d = m;
            e = m;
        } else {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < 3.0 * m * q - (tol * q).abs() && p < (0.5 * e * q).abs() {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
    }
    Err(CoreError::NoConvergence {
        what: "Brent root polishing",
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    thread_local! {
        /// factorisations made by [`Vehicle::probe`] on this thread
        pub(super) static PROBES: Cell<usize> = const { Cell::new(0) };
        /// [`Vehicle::roots`] by the dense reference on this thread
        pub(super) static DENSE: Cell<bool> = const { Cell::new(false) };
    }

    use crate::test_vehicles::{assert_counted, five_segment, paper};

    #[test]
    fn paper_roots_are_certified_by_the_count_in_few_factorisations() {
        let v = paper();
        for n in [8usize, 32] {
            PROBES.with(|c| c.set(0));
            let r = v.roots(n).unwrap();
            let used = PROBES.with(|c| c.get());
            // grid (n + 2) and about 7 per root; the former search took about 27 per root
            assert!(used <= 9 * n + 4, "N = {n}: {used} factorisations");
            assert_counted(&v, &r, 1e-13, &format!("N = {n}"));
        }
    }

    #[test]
    fn roots_hidden_in_round_off_end_at_a_narrow_certified_bracket() {
        // the 5-segment vehicle of the benches: its lowest root sits in ±6e-13 of round-off
        let v = five_segment();
        PROBES.with(|c| c.set(0));
        let r = v.roots(8).unwrap();
        let used = PROBES.with(|c| c.get());
        assert!(used <= 100, "{used} factorisations");
        assert_counted(&v, &r, 2e-12, "five segments");
    }

    #[test]
    fn brent_finds_a_known_zero_to_a_few_ulps() {
        // x = cos x: 0.7390851332151607 (the Dottie number)
        let f = |x: f64| -> CoreResult<f64> { Ok(x.cos() - x) };
        let z = brent_bracketed(f, 0.0, 1.0, 1.0, 1f64.cos() - 1.0).unwrap();
        assert!(
            (z - 0.739_085_133_215_160_6).abs() <= 4.0 * f64::EPSILON,
            "{z}"
        );
        // a zero at an end of a flat-then-steep function still converges
        let g = |x: f64| -> CoreResult<f64> { Ok((x - 0.1).powi(3) * 1e6) };
        let z = brent_bracketed(g, 0.0, 4.0, -1e3, 3.9f64.powi(3) * 1e6).unwrap();
        assert!((z - 0.1).abs() < 1e-5, "{z}");
    }

    /// The paper's critical thrust and the modes behind it (N = 8 and 32, the jointed beam and
    /// the SI vehicle) are those of the dense LBLᵀ reference: P0cr to 1e-9 relative.
    #[test]
    fn the_papers_critical_thrust_is_the_dense_references() {
        use crate::stability::{critical_force, CriticalOptions};
        use crate::vehicle::VehicleRitz;
        let beam = Vehicle::jointed_beam(0.2, 3000.0, 3000.0).unwrap();
        for n in [8usize, 32] {
            let crit = |dense: bool| {
                DENSE.with(|d| d.set(dense));
                let m = VehicleRitz::new(&beam, n).unwrap();
                let c = critical_force(&m, &CriticalOptions::default()).unwrap();
                DENSE.with(|d| d.set(false));
                c
            };
            let (a, b) = (crit(false), crit(true));
            assert!(
                (a.p0 - b.p0).abs() <= 1e-9 * b.p0,
                "N = {n}: {a:?} vs {b:?}"
            );
            assert_eq!((a.kind, a.modes), (b.kind, b.modes));
            let v = paper();
            let (ra, rb) = (
                v.roots(n).unwrap(),
                v.roots_by(n, Factorisation::DenseLblt).unwrap(),
            );
            for (x, y) in ra.iter().zip(&rb) {
                assert!((x - y).abs() <= 1e-12 * y, "N = {n}: {x} vs {y}");
            }
        }
    }
}
