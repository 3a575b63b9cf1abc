//! Block-tridiagonal symmetric-indefinite elimination of the dynamic stiffness, on buffers that
//! are reused from one trial λ to the next (docs/theory.md §14).
//!
//! The assembled DOFs z are numbered nose to tail in **groups** (station 0, then the DOFs each
//! link brings). A group couples only to the groups its link's fore station is made of, so the
//! groups merge into **blocks** z₀, z₁, … such that K couples each block only to its
//! neighbours (14.1). Block elimination (14.2)
//!
//! ```text
//! S₀ = K₀₀,   S_b = K_bb − K_b,b−1 · S_{b−1}⁻¹ · K_b,b−1ᵀ
//! ```
//!
//! is a congruence K = L·diag(S_b)·Lᵀ with L unit block-lower-bidiagonal, so by Sylvester's law
//! the number of negative eigenvalues of K is Σ neg(S_b) and det K = Π det S_b (14.3). Each
//! S_b is factorised by Bunch–Kaufman diagonal pivoting inside the block (1×1 and 2×2 pivots,
//! symmetric interchanges among the block's own DOFs): the 1×1 pivot d counts one negative
//! eigenvalue when d < 0, the 2×2 pivot E one when det E < 0 and two when det E > 0 and
//! E₁₁ < 0 (14.4). A pivot whose multipliers into the next block would exceed [`DEFER`] is not
//! taken: the DOFs left of the block are carried into the next one and eliminated with it
//! (14.5), which is the same congruence on a coarser partition and keeps the growth bounded
//! near the frequencies where a pivot block is singular (those of the nose part clamped at the
//! block's aft end). A zero pivot in the last block means det K = 0 to round-off (14.6): the
//! elimination reports it, and the caller redoes that λ by the dense factorisation.

/// Multipliers larger than this defer a pivot into the next block (14.5).
const DEFER: f64 = 1e3;

/// Bunch–Kaufman's α = (1 + √17)/8: the pivot test that bounds the element growth by 2.57 per
/// step.
const ALPHA: f64 = 0.640_388_203_202_208_4;

/// Inertia and determinant of the eliminated matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Inertia {
    /// number of negative eigenvalues
    pub(crate) neg: usize,
    /// log |det K|
    pub(crate) log_abs: f64,
    /// sign of det K
    pub(crate) sign: f64,
    /// the part of |det K| not yet in `log_abs`
    prod: f64,
}

impl Inertia {
    /// det K ← det K·d, the magnitude gathered in `log_abs` (the logarithm taken only when the
    /// running product leaves [1e-100, 1e100], so about once per factorisation).
    #[inline]
    fn mul(&mut self, d: f64) {
        self.sign *= d.signum();
        let a = d.abs();
        if (1e-100..=1e100).contains(&a) {
            self.prod *= a;
            if !(1e-100..=1e100).contains(&self.prod) {
                self.log_abs += self.prod.ln();
                self.prod = 1.0;
            }
        } else {
            self.log_abs += a.ln();
        }
    }

    /// Ends the product: `log_abs` is then log |det K|.
    fn finish(&mut self) {
        self.log_abs += self.prod.ln();
        self.prod = 1.0;
    }
}

/// A zero or non-finite pivot: λ is a root of K to round-off (14.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct SingularPivot;

/// The entries of one symmetric matrix in groups, and the buffers of its elimination.
#[derive(Debug, Default, Clone)]
pub(crate) struct Banded {
    /// lower-triangle entries (i ≥ j, duplicates summed)
    entries: Vec<(usize, usize, f64)>,
    /// first DOF of each group (the last group runs to `n`)
    groups: Vec<usize>,
    /// per DOF: the lowest DOF it couples to
    low: Vec<usize>,
    /// first DOF of each block, and `n` at the end
    starts: Vec<usize>,
    /// per DOF: its block
    block_of: Vec<usize>,
    /// per block: offset of its panel (rows of the block × columns of the previous block and
    /// itself) in `panels`
    panel_at: Vec<usize>,
    panels: Vec<f64>,
    /// the matrix of one elimination step (carried DOFs, then the new block), row-major
    work: Vec<f64>,
    /// the carried Schur complement between steps
    carry: Vec<f64>,
    /// global DOF of each row of `work` / `carry`
    ids: Vec<usize>,
    ids_next: Vec<usize>,
    /// most DOFs carried from one block into the next in the last elimination (diagnostics)
    pub(crate) deferred: usize,
}

impl Banded {
    /// Empties the matrix and sizes it to `n` DOFs (keeps the buffers).
    pub(crate) fn clear(&mut self, n: usize) {
        self.entries.clear();
        self.groups.clear();
        self.low.clear();
        self.low.extend(0..n);
    }

    /// Starts a new group at DOF `first` (groups are numbered in increasing DOF order).
    pub(crate) fn group(&mut self, first: usize) {
        if self.groups.last() != Some(&first) {
            self.groups.push(first);
        }
    }

    /// K[i][j] += v and K[j][i] += v for i > j (v once on the diagonal): call with i ≥ j only.
    #[inline]
    pub(crate) fn add(&mut self, i: usize, j: usize, v: f64) {
        debug_assert!(i >= j);
        self.entries.push((i, j, v));
        if j < self.low[i] {
            self.low[i] = j;
        }
    }

    /// The lower-triangle entries (i ≥ j), duplicates not summed.
    pub(crate) fn entries(&self) -> &[(usize, usize, f64)] {
        &self.entries
    }

    /// Partitions the groups into blocks coupled only to their neighbours (14.1) and scatters the
    /// entries into the blocks' panels.
    fn partition(&mut self, n: usize) {
        debug_assert_eq!(self.low.len(), n);
        // blocks as a stack of starts; a group reaching below the previous block merges
        self.starts.clear();
        for (g, &g0) in self.groups.iter().enumerate() {
            let g1 = self.groups.get(g + 1).copied().unwrap_or(n);
            if g1 <= g0 {
                continue;
            }
            let lo = self.low[g0..g1].iter().copied().min().unwrap_or(g0);
            self.starts.push(g0);
            // the new block is the last; it may couple only to the one before it
            while self.starts.len() >= 2 && lo < self.starts[self.starts.len() - 2] {
                self.starts.pop();
            }
        }
        self.starts.push(n);
        let nb = self.starts.len() - 1;
        self.block_of.clear();
        self.block_of.resize(n, 0);
        self.panel_at.clear();
        let mut at = 0;
        for b in 0..nb {
            let (s0, s1) = (self.starts[b], self.starts[b + 1]);
            self.block_of[s0..s1].fill(b);
            self.panel_at.push(at);
            let prev = if b > 0 { s0 - self.starts[b - 1] } else { 0 };
            at += (s1 - s0) * (prev + s1 - s0);
        }
        self.panels.clear();
        self.panels.resize(at, 0.0);
        for &(i, j, v) in &self.entries {
            let (bi, bj) = (self.block_of[i], self.block_of[j]);
            debug_assert!(
                bi == bj || bi == bj + 1,
                "entry ({i}, {j}) outside the band"
            );
            let s0 = self.starts[bi];
            let c0 = if bi > 0 { self.starts[bi - 1] } else { s0 };
            let width = self.starts[bi + 1] - c0;
            let p = self.panel_at[bi];
            self.panels[p + (i - s0) * width + (j - c0)] += v;
            if bi == bj && i != j {
                self.panels[p + (j - s0) * width + (i - c0)] += v;
            }
        }
    }

    /// Eliminates the matrix of `n` DOFs block by block (14.2–14.5): its inertia and
    /// determinant.
    pub(crate) fn factor(&mut self, n: usize) -> Result<Inertia, SingularPivot> {
        self.partition(n);
        let nb = self.starts.len() - 1;
        let mut acc = Inertia {
            neg: 0,
            log_abs: 0.0,
            sign: 1.0,
            prod: 1.0,
        };
        self.deferred = 0;
        let mut p = 0; // carried DOFs
        self.ids.clear();
        self.carry.clear();
        for b in 0..nb {
            let (s0, s1) = (self.starts[b], self.starts[b + 1]);
            let q = s1 - s0;
            let m = p + q;
            self.work.clear();
            self.work.resize(m * m, 0.0);
            // carried Schur complement
            for r in 0..p {
                for c in 0..p {
                    self.work[r * m + c] = self.carry[r * p + c];
                }
            }
            // the new block's panel: its coupling to the previous block and itself
            let c0 = if b > 0 { self.starts[b - 1] } else { s0 };
            let width = s1 - c0;
            let pan = self.panel_at[b];
            for r in 0..q {
                let row = &self.panels[pan + r * width..pan + (r + 1) * width];
                for (c, &id) in self.ids.iter().enumerate() {
                    if id >= c0 {
                        let v = row[id - c0];
                        self.work[(p + r) * m + c] = v;
                        self.work[c * m + p + r] = v;
                    }
                }
                for c in 0..q {
                    self.work[(p + r) * m + p + c] = row[s0 - c0 + c];
                }
            }
            self.ids.extend(s0..s1);
            let last = b + 1 == nb;
            let done = eliminate(
                &mut self.work,
                m,
                if last { m } else { p },
                !last,
                &mut self.ids,
                &mut acc,
            )?;
            if !last && p - done > 0 {
                self.deferred = self.deferred.max(p - done);
            }
            // the rest is carried
            let rest = m - done;
            self.carry.clear();
            self.carry.reserve(rest * rest);
            for r in done..m {
                self.carry
                    .extend_from_slice(&self.work[r * m + done..r * m + m]);
            }
            self.ids_next.clear();
            self.ids_next.extend_from_slice(&self.ids[done..]);
            core::mem::swap(&mut self.ids, &mut self.ids_next);
            p = rest;
        }
        debug_assert_eq!(p, 0);
        acc.finish();
        Ok(acc)
    }
}

/// Bunch–Kaufman elimination of the first `piv` DOFs of the symmetric m×m matrix `a` (full,
/// row-major), interchanging only among them (14.4); the trailing rows receive the Schur
/// complement. With `defer`, stops before a pivot whose multipliers into the trailing rows exceed
/// [`DEFER`] (14.5). Returns the number eliminated; their inertia and determinant go into `acc`.
fn eliminate(
    a: &mut [f64],
    m: usize,
    piv: usize,
    defer: bool,
    ids: &mut [usize],
    acc: &mut Inertia,
) -> Result<usize, SingularPivot> {
    let at = |i: usize, j: usize| i * m + j;
    let mut k = 0;
    while k < piv {
        // Bunch–Kaufman's choice among the pivotable DOFs k..piv
        let akk = a[at(k, k)].abs();
        let (mut r, mut colmax) = (k, 0.0f64);
        for i in k + 1..piv {
            let v = a[at(i, k)].abs();
            if v > colmax {
                colmax = v;
                r = i;
            }
        }
        let two = if akk >= ALPHA * colmax || colmax == 0.0 {
            false
        } else {
            let mut rowmax = 0.0f64;
            for j in k..piv {
                if j != r {
                    rowmax = rowmax.max(a[at(r, j)].abs());
                }
            }
            if akk * rowmax >= ALPHA * colmax * colmax {
                false
            } else if a[at(r, r)].abs() >= ALPHA * rowmax {
                swap(a, m, ids, k, r);
                false
            } else {
                swap(a, m, ids, k + 1, r);
                true
            }
        };
        if !two {
            let d = a[at(k, k)];
            if !d.is_finite() || d == 0.0 {
                if defer {
                    return Ok(k);
                }
                return Err(SingularPivot);
            }
            if defer {
                let mult = (piv..m).map(|i| a[at(i, k)].abs()).fold(0.0, f64::max) / d.abs();
                if mult > DEFER {
                    return Ok(k);
                }
            }
            acc.neg += usize::from(d < 0.0);
            acc.mul(d);
            for i in k + 1..m {
                let l = a[at(i, k)] / d;
                if l == 0.0 {
                    continue;
                }
                for j in k + 1..=i {
                    a[at(i, j)] -= l * a[at(j, k)];
                }
            }
            symmetrise(a, m, k + 1);
            k += 1;
        } else {
            let (p, q, s) = (a[at(k, k)], a[at(k + 1, k)], a[at(k + 1, k + 1)]);
            let det = p * s - q * q;
            if !det.is_finite() || det == 0.0 {
                if defer {
                    return Ok(k);
                }
                return Err(SingularPivot);
            }
            // E⁻¹ = [s, −q; −q, p]/det
            let (e11, e12, e22) = (s / det, -q / det, p / det);
            if defer {
                let mult = (piv..m)
                    .map(|i| {
                        let (x, y) = (a[at(i, k)], a[at(i, k + 1)]);
                        (x * e11 + y * e12).abs().max((x * e12 + y * e22).abs())
                    })
                    .fold(0.0, f64::max);
                if mult > DEFER {
                    return Ok(k);
                }
            }
            acc.neg += if det < 0.0 {
                1
            } else if p < 0.0 {
                2
            } else {
                0
            };
            acc.mul(det);
            for i in k + 2..m {
                let (x, y) = (a[at(i, k)], a[at(i, k + 1)]);
                let (l1, l2) = (x * e11 + y * e12, x * e12 + y * e22);
                if l1 == 0.0 && l2 == 0.0 {
                    continue;
                }
                for j in k + 2..=i {
                    a[at(i, j)] -= l1 * a[at(j, k)] + l2 * a[at(j, k + 1)];
                }
            }
            symmetrise(a, m, k + 2);
            k += 2;
        }
    }
    Ok(k)
}

/// Copies the lower triangle of the trailing block from `from` onto its upper triangle.
#[inline]
fn symmetrise(a: &mut [f64], m: usize, from: usize) {
    for i in from..m {
        for j in from..i {
            a[j * m + i] = a[i * m + j];
        }
    }
}

/// Symmetric interchange of rows and columns `i` and `j` (only the part from min(i, j) on is
/// still in use).
fn swap(a: &mut [f64], m: usize, ids: &mut [usize], i: usize, j: usize) {
    if i == j {
        return;
    }
    for c in 0..m {
        a.swap(i * m + c, j * m + c);
    }
    for r in 0..m {
        a.swap(r * m + i, r * m + j);
    }
    ids.swap(i, j);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dense inertia by the symmetric eigenvalues (nalgebra), the oracle of these tests.
    fn dense_inertia(n: usize, entries: &[(usize, usize, f64)]) -> (usize, f64) {
        let mut k = nalgebra::DMatrix::<f64>::zeros(n, n);
        for &(i, j, v) in entries {
            k[(i, j)] += v;
            if i != j {
                k[(j, i)] += v;
            }
        }
        let ev = k.clone().symmetric_eigenvalues();
        (ev.iter().filter(|&&x| x < 0.0).count(), k.determinant())
    }

    fn tridiagonal(diag: &[f64], off: &[f64]) -> Banded {
        let mut b = Banded::default();
        b.clear(diag.len());
        for (i, &d) in diag.iter().enumerate() {
            b.group(i);
            b.add(i, i, d);
            if i > 0 {
                b.add(i, i - 1, off[i - 1]);
            }
        }
        b
    }

    #[test]
    fn inertia_and_determinant_equal_the_dense_ones_on_random_block_matrices() {
        // a seeded loop: groups of 1..3 DOFs, couplings reaching one or two groups back
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            let mut b = Banded::default();
            let ng = 2 + (rnd() * 6.0) as usize;
            let mut starts = vec![0usize];
            for _ in 0..ng {
                let s = *starts.last().unwrap() + 1 + (rnd() * 3.0) as usize;
                starts.push(s);
            }
            let n = *starts.last().unwrap();
            b.clear(n);
            for g in 0..ng {
                b.group(starts[g]);
                let back = if g >= 2 && rnd() < 0.2 { 2 } else { 1 };
                let lo = starts[g.saturating_sub(back)];
                for i in starts[g]..starts[g + 1] {
                    for j in lo..=i {
                        // some exact zeros on the diagonal, as at a rigid-body DOF
                        let v = if i == j && rnd() < 0.2 {
                            0.0
                        } else {
                            2.0 * rnd() - 1.0
                        };
                        b.add(i, j, v);
                    }
                }
            }
            let (neg, det) = dense_inertia(n, b.entries());
            let entries = b.entries().to_vec();
            match b.factor(n) {
                Ok(f) => {
                    assert_eq!(f.neg, neg, "{entries:?}");
                    assert!(
                        (f.sign * f.log_abs.exp() - det).abs() <= 1e-9 * det.abs().max(1.0),
                        "{f:?} vs {det}"
                    );
                }
                Err(SingularPivot) => assert!(det.abs() < 1e-12, "{det}"),
            }
        }
    }

    /// A zero pivot inside the chain (the nose part clamped has a frequency at λ) is carried into
    /// the next block, and the count is the exact one (14.5); a zero pivot at the end is a
    /// singular K (14.6).
    #[test]
    fn a_singular_pivot_block_inside_is_carried_and_one_at_the_end_is_reported() {
        // [[0, 1, 0], [1, 2, 1], [0, 1, −3]]: d₀ = 0 exactly
        let mut b = tridiagonal(&[0.0, 2.0, -3.0], &[1.0, 1.0]);
        let (neg, det) = dense_inertia(3, b.entries());
        let f = b.factor(3).unwrap();
        assert_eq!(f.neg, neg);
        assert!((f.sign * f.log_abs.exp() - det).abs() < 1e-14);
        assert_eq!(b.deferred, 1);
        // a nearly singular pivot (1e-14) is carried too, and gives the same inertia and det
        let mut b = tridiagonal(&[1e-14, 2.0, -3.0], &[1.0, 1.0]);
        let f = b.factor(3).unwrap();
        assert_eq!(f.neg, neg);
        assert!((f.sign * f.log_abs.exp() - det).abs() < 1e-13);
        // singular K: [[1, 1], [1, 1]]
        let mut b = tridiagonal(&[1.0, 1.0], &[1.0]);
        assert_eq!(b.factor(2), Err(SingularPivot));
    }
}
