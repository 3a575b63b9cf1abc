//! The per-step matrix–vector products of the time-domain kernels, at a size known to the
//! compiler.
//!
//! The Newmark step (Eq. 5.1) and the exact plant step of the loop are both
//!
//! ```text
//!     out(i) ← out(i) + Σⱼ A(i, j)·x(j)      (j = 0, 1, …, in this order)
//! ```
//!
//! with A stored column-major and `out` holding the forcing term on entry. For the dimensions of
//! these models (up to [`FIXED_MAX`] states: 16 modes in Newmark, 8 modes and the actuator and
//! rigid states in the loop) the product is dispatched once per call to a copy compiled for that
//! dimension: the accumulator stays in registers over the columns and the inner loop is
//! unrolled and vectorised. Larger dimensions take the same loop with run-time lengths. Every
//! path adds the same products in the same order, so all give the same numbers, bit for bit.

/// The largest dimension with a copy compiled for its size.
pub(crate) const FIXED_MAX: usize = 32;

/// `out ← out + A·x` for A (`out.len()` rows, `x.len()` columns) column-major in `a_cols`
/// (see the module docs). Lengths: `a_cols.len() == out.len() * x.len()`, `out.len() == x.len()`
/// (square A) — checked in debug builds; a mismatch in release builds uses fewer columns.
#[inline]
pub(crate) fn add_colmajor(a_cols: &[f64], x: &[f64], out: &mut [f64]) {
    debug_assert_eq!(out.len(), x.len());
    debug_assert_eq!(a_cols.len(), out.len() * x.len());
    if out.len() > FIXED_MAX {
        return add_dynamic(a_cols, x, out);
    }
    macro_rules! sizes {
        ($($m:literal)*) => {
            match out.len() {
                $($m => add_fixed::<$m>(a_cols, x, out),)*
                _ => add_dynamic(a_cols, x, out),
            }
        };
    }
    sizes!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32);
}

/// The same product with run-time lengths (any dimension).
#[inline]
pub(crate) fn add_dynamic(a_cols: &[f64], x: &[f64], out: &mut [f64]) {
    let m = out.len();
    for (col, &xj) in a_cols.chunks_exact(m).zip(x) {
        for (o, a) in out.iter_mut().zip(col) {
            *o += a * xj;
        }
    }
}

#[inline]
fn add_fixed<const M: usize>(a_cols: &[f64], x: &[f64], out: &mut [f64]) {
    let (Ok(acc_in), true) = (<&mut [f64; M]>::try_from(out), x.len() >= M) else {
        unreachable!("dispatched on out.len() == M");
    };
    let mut acc = *acc_in;
    for (col, &xj) in a_cols.chunks_exact(M).zip(&x[..M]) {
        let col: &[f64; M] = col.try_into().expect("chunks of M");
        for i in 0..M {
            acc[i] += col[i] * xj;
        }
    }
    *acc_in = acc;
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

    #[test]
    fn fixed_sizes_match_the_dynamic_loop_bit_for_bit() {
        for m in 1..=FIXED_MAX + 3 {
            let a = pseudo(m * m, m as u64);
            let x = pseudo(m, 7 + m as u64);
            let init = pseudo(m, 99 + m as u64);
            let (mut o1, mut o2) = (init.clone(), init.clone());
            add_colmajor(&a, &x, &mut o1);
            add_dynamic(&a, &x, &mut o2);
            assert_eq!(o1, o2, "m = {m}");
            let d: f64 = a[..m].iter().zip(&x).map(|(p, q)| p * q).sum();
            assert_eq!(dot(&a[..m], &x).to_bits(), d.to_bits(), "m = {m}");
        }
        let z: f64 = [-0.0f64].iter().map(|p| p * 1.0).sum();
        assert_eq!(dot(&[-0.0], &[1.0]).to_bits(), z.to_bits());
    }
}
