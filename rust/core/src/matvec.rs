//! The per-step matrix–vector products of the time-domain kernels, at a size known to the
//! compiler.
//!
//! The Newmark step (Eq. 5.1), the exact plant step of the loop and the loop's sensed outputs
//! are all
//!
//! ```text
//!     out(i) ← post( init(i) + Σⱼ A(i, j)·x(j) )      (j = 0, 1, …, in this order)
//! ```
//!
//! with A stored column-major, `init` the forcing term (Γu, or s₀F₀ + s₁F₁) and `post` the
//! flush of tiny values. For the dimensions of these models (up to [`FIXED_MAX`] states: 16 modes
//! in Newmark, 8 modes with the actuator and rigid states in the loop) the product is dispatched
//! once per call to a copy compiled for that dimension: the accumulator stays in registers over
//! the columns and the inner loop is unrolled and vectorised. Larger dimensions take the same
//! loop with run-time lengths. Every path adds the same products in the same order, so all give
//! the same numbers, bit for bit.

/// The largest dimension with a copy compiled for its size.
pub(crate) const FIXED_MAX: usize = 32;

/// Rows of [`rows8`]: up to eight outputs c_k·x read off one state in one pass.
pub(crate) const ROWS: usize = 8;

/// `out(i) = post(init(i) + Σⱼ A(i, j)·x(j))` for a square A (`x.len()` = `out.len()` = m) stored
/// column-major in `a_cols` (m·m values); see the module docs.
#[inline]
pub(crate) fn affine(
    a_cols: &[f64],
    x: &[f64],
    init: impl Fn(usize) -> f64,
    post: impl Fn(f64) -> f64,
    out: &mut [f64],
) {
    let m = out.len();
    assert!(x.len() == m && a_cols.len() == m * m, "square A, x and out");
    if m > FIXED_MAX {
        return affine_dynamic(a_cols, x, init, post, out);
    }
    macro_rules! sizes {
        ($($m:literal)*) => {
            match m {
                $($m => affine_fixed::<$m>(a_cols, x, init, post, out),)*
                _ => affine_dynamic(a_cols, x, init, post, out),
            }
        };
    }
    sizes!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32);
}

/// The same product with run-time lengths (any dimension).
#[inline]
pub(crate) fn affine_dynamic(
    a_cols: &[f64],
    x: &[f64],
    init: impl Fn(usize) -> f64,
    post: impl Fn(f64) -> f64,
    out: &mut [f64],
) {
    let m = out.len();
    for (i, o) in out.iter_mut().enumerate() {
        *o = init(i);
    }
    for (col, &xj) in a_cols.chunks_exact(m).zip(x) {
        for (o, a) in out.iter_mut().zip(col) {
            *o += a * xj;
        }
    }
    for o in out.iter_mut() {
        *o = post(*o);
    }
}

#[inline(always)]
fn affine_fixed<const M: usize>(
    a_cols: &[f64],
    x: &[f64],
    init: impl Fn(usize) -> f64,
    post: impl Fn(f64) -> f64,
    out: &mut [f64],
) {
    let (Ok(res), Some(x)) = (<&mut [f64; M]>::try_from(out), x.get(..M)) else {
        unreachable!("dispatched on out.len() == x.len() == M");
    };
    let mut acc = [0.0; M];
    for (i, a) in acc.iter_mut().enumerate() {
        *a = init(i);
    }
    for (col, &xj) in a_cols.chunks_exact(M).zip(x) {
        let col: &[f64; M] = col.try_into().expect("chunks of M");
        for i in 0..M {
            acc[i] += col[i] * xj;
        }
    }
    for i in 0..M {
        res[i] = post(acc[i]);
    }
}

/// Up to [`ROWS`] dot products c_k·x in one pass: `c_cols` holds, for each j, the eight values
/// c_0(j), …, c_7(j) (column-major ROWS × `x.len()`, unused rows zero). Each sum runs from j = 0
/// up starting at the neutral element of `iter().sum()`, so s_k is bit for bit
/// `c_k.iter().zip(x).map(|(c, x)| c * x).sum()`.
#[inline]
pub(crate) fn rows8(c_cols: &[f64], x: &[f64]) -> [f64; ROWS] {
    assert!(c_cols.len() == ROWS * x.len(), "ROWS values per state");
    let mut acc = [core::iter::empty::<f64>().sum::<f64>(); ROWS];
    for (col, &xj) in c_cols.chunks_exact(ROWS).zip(x) {
        let col: &[f64; ROWS] = col.try_into().expect("chunks of ROWS");
        for k in 0..ROWS {
            acc[k] += col[k] * xj;
        }
    }
    acc
}

/// The output rows `rows` (at most [`ROWS`], each of length n) interleaved for [`rows8`].
pub(crate) fn interleave_rows(rows: &[&[f64]], n: usize) -> Vec<f64> {
    assert!(rows.len() <= ROWS && rows.iter().all(|r| r.len() == n));
    let mut c = vec![0.0; ROWS * n];
    for (k, r) in rows.iter().enumerate() {
        for (j, v) in r.iter().enumerate() {
            c[j * ROWS + k] = *v;
        }
    }
    c
}

/// Σᵢ a(i)·b(i) over the shorter length, summed from i = 0 up (the order of `iter().sum()`),
/// at a fixed size when both have the same length ≤ [`FIXED_MAX`].
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    macro_rules! sizes {
        ($($m:literal)*) => {
            match if a.len() == b.len() { a.len() } else { 0 } {
                $($m => dot_fixed::<$m>(a, b),)*
                _ => a.iter().zip(b).map(|(x, y)| x * y).sum(),
            }
        };
    }
    sizes!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32)
}

#[inline]
fn dot_fixed<const M: usize>(a: &[f64], b: &[f64]) -> f64 {
    let (Ok(a), Some(b)) = (<&[f64; M]>::try_from(a), b.get(..M)) else {
        unreachable!("dispatched on a.len() == M");
    };
    // the neutral element of iter().sum() (its sign decides the sign of an all-zero sum)
    let mut s: f64 = core::iter::empty::<f64>().sum();
    for i in 0..M {
        s += a[i] * b[i];
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pseudo(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e3
            })
            .collect()
    }

    /// The loops these kernels replaced, written out: Γu then the column axpys, then the flush.
    fn reference(a: &[f64], x: &[f64], g: &[f64], u: f64, out: &mut [f64]) {
        let m = out.len();
        for (o, gi) in out.iter_mut().zip(g) {
            *o = gi * u;
        }
        for (col, &xj) in a.chunks_exact(m).zip(x) {
            if xj != 0.0 {
                for (o, a) in out.iter_mut().zip(col) {
                    *o += a * xj;
                }
            }
        }
        for o in out.iter_mut() {
            if o.abs() < 1e-150 {
                *o = 0.0;
            }
        }
    }

    #[test]
    fn fixed_sizes_match_the_loops_they_replace_bit_for_bit() {
        for m in 1..=FIXED_MAX + 3 {
            let a = pseudo(m * m, m as u64);
            let mut x = pseudo(m, 7 + m as u64);
            x[m / 2] = 0.0; // a zero state: the old loop skipped its column
            let g = pseudo(m, 99 + m as u64);
            let flush = |v: f64| if v.abs() < 1e-150 { 0.0 } else { v };
            let (mut o1, mut o2, mut o3) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
            affine(&a, &x, |i| g[i] * 0.37, flush, &mut o1);
            affine_dynamic(&a, &x, |i| g[i] * 0.37, flush, &mut o2);
            reference(&a, &x, &g, 0.37, &mut o3);
            assert_eq!(o1, o3, "m = {m}");
            assert_eq!(o2, o3, "m = {m}");
            let d: f64 = a[..m].iter().zip(&x).map(|(p, q)| p * q).sum();
            assert_eq!(dot(&a[..m], &x).to_bits(), d.to_bits(), "m = {m}");
            let rows: Vec<&[f64]> = (0..5).map(|k| &a[k * m % (m * m)..][..m]).collect();
            let s = rows8(&interleave_rows(&rows, m), &x);
            for (k, r) in rows.iter().enumerate() {
                let d: f64 = r.iter().zip(&x).map(|(p, q)| p * q).sum();
                assert_eq!(s[k].to_bits(), d.to_bits(), "m = {m}, row {k}");
            }
        }
        let z: f64 = [-0.0f64].iter().map(|p| p * 1.0).sum();
        assert_eq!(dot(&[-0.0], &[1.0]).to_bits(), z.to_bits());
    }
}
