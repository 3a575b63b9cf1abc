//! Typed errors of the core. Allocation-free so that the `no_std` filter can use them too.
//! The Python binding maps [`CoreError::InvalidParameter`] / [`CoreError::InvalidInput`] to
//! `ValueError` and the others to `flexlv.ConvergenceError` / `flexlv.DivergenceError`.

use core::fmt;

/// Every fallible core function returns this.
#[derive(Debug, Clone, PartialEq)]
pub enum CoreError {
    /// A scalar parameter outside its allowed range (or not finite).
    InvalidParameter {
        /// the parameter's public name, e.g. `"l1"`
        name: &'static str,
        /// the allowed range in words, e.g. `"0 < l1 < 1"`
        allowed: &'static str,
        /// the offending value
        value: f64,
    },
    /// A structured input that is wrong as a whole (shape, ordering, non-finite entries).
    InvalidInput {
        /// the parameter's public name
        name: &'static str,
        /// what is wrong and what is allowed
        reason: &'static str,
    },
    /// An iterative method did not converge (root finding, eigen-solver, bracketing).
    NoConvergence {
        /// what failed to converge
        what: &'static str,
    },
    /// A time integration grew without bound (over-critical load or unstable loop).
    Diverged {
        /// the time at which the state stopped being finite or exceeded the bound
        time: f64,
    },
    /// The caller asked the work to stop (Ctrl-C) before this part of it was done
    /// ([`crate::parallel::Cancel`]).
    Interrupted,
}

/// Shorthand for `Result<T, CoreError>`.
pub type CoreResult<T> = Result<T, CoreError>;

impl fmt::Display for CoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CoreError::InvalidParameter {
                name,
                allowed,
                value,
            } => write!(
                f,
                "{name} = {} is out of range; allowed: {allowed}",
                Compact(*value)
            ),
            CoreError::InvalidInput { name, reason } => write!(f, "invalid {name}: {reason}"),
            CoreError::NoConvergence { what } => write!(f, "{what} did not converge"),
            CoreError::Diverged { time } => write!(f, "the response diverged at t = {time}"),
            CoreError::Interrupted => f.write_str("not computed: interrupted (Ctrl-C)"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for CoreError {}

/// `value` when finite and `inside`, otherwise the error naming `name`, its range and the value.
pub(crate) fn check_range(
    name: &'static str,
    value: f64,
    inside: bool,
    allowed: &'static str,
) -> CoreResult<f64> {
    if value.is_finite() && inside {
        Ok(value)
    } else {
        Err(CoreError::InvalidParameter {
            name,
            allowed,
            value,
        })
    }
}

/// A public check of `value` in an interval from `lo` to `hi`, `$inside` deciding the ends.
macro_rules! interval_check {
    ($(#[$doc:meta])* $check:ident: $inside:expr) => {
        $(#[$doc])*
        pub fn $check(
            name: &'static str,
            value: f64,
            lo: f64,
            hi: f64,
            allowed: &'static str,
        ) -> CoreResult<f64> {
            let inside: fn(f64, f64, f64) -> bool = $inside;
            check_range(name, value, inside(value, lo, hi), allowed)
        }
    };
}

interval_check!(
    /// Check `lo < value < hi` (open interval) and finiteness.
    check_open: |v, lo, hi| v > lo && v < hi
);
interval_check!(
    /// Check `lo <= value <= hi` (closed interval) and finiteness.
    check_closed: |v, lo, hi| v >= lo && v <= hi
);

/// A value quoted compactly in a message, as C's `%.6g` (and Python's `f"{v:.6g}"`): six
/// significant digits, trailing zeros dropped, an exponent outside 1e-4 ≤ |v| < 1e6 —
/// `1e-300`, `4.1`, `3e+09`, never 300 digits. Allocation-free (the `no_std` filter uses it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compact(pub f64);

/// A fixed buffer that `core::fmt` can write into.
struct Buf {
    bytes: [u8; 40],
    len: usize,
}

impl fmt::Write for Buf {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let b = s.as_bytes();
        let end = self.len + b.len();
        if end > self.bytes.len() {
            return Err(fmt::Error);
        }
        self.bytes[self.len..end].copy_from_slice(b);
        self.len = end;
        Ok(())
    }
}

impl fmt::Display for Compact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use fmt::Write;
        let v = self.0;
        if v.is_nan() {
            return f.write_str("nan");
        }
        if v.is_infinite() {
            return f.write_str(if v > 0.0 { "inf" } else { "-inf" });
        }
        if v == 0.0 {
            return f.write_str(if v.is_sign_negative() { "-0" } else { "0" });
        }
        // six significant digits in scientific form: "-d.ddddde-x"
        let mut sci = Buf {
            bytes: [0; 40],
            len: 0,
        };
        write!(sci, "{:.5e}", v.abs())?;
        let s = core::str::from_utf8(&sci.bytes[..sci.len]).map_err(|_| fmt::Error)?;
        let (mant, exp) = s.split_once('e').ok_or(fmt::Error)?;
        let exp: i32 = exp.parse().map_err(|_| fmt::Error)?;
        let digits: [u8; 6] = {
            let m = mant.as_bytes();
            [m[0], m[2], m[3], m[4], m[5], m[6]]
        };
        let keep = 6 - digits.iter().rev().take_while(|&&d| d == b'0').count();
        let keep = keep.max(1);
        if v < 0.0 {
            f.write_char('-')?;
        }
        let put = |f: &mut fmt::Formatter<'_>, d: &[u8]| -> fmt::Result {
            for &c in d {
                f.write_char(c as char)?;
            }
            Ok(())
        };
        if (-4..6).contains(&exp) {
            if exp < 0 {
                f.write_str("0.")?;
                for _ in 0..(-exp - 1) {
                    f.write_char('0')?;
                }
                put(f, &digits[..keep])
            } else {
                let int_digits = (exp + 1) as usize;
                let shown = digits
                    .iter()
                    .chain(core::iter::repeat(&b'0'))
                    .take(int_digits);
                for (k, &d) in shown.enumerate() {
                    f.write_char(if k < 6 { d as char } else { '0' })?;
                }
                if keep > int_digits {
                    f.write_char('.')?;
                    put(f, &digits[int_digits..keep])?;
                }
                Ok(())
            }
        } else {
            put(f, &digits[..1])?;
            if keep > 1 {
                f.write_char('.')?;
                put(f, &digits[1..keep])?;
            }
            write!(f, "e{}{:02}", if exp < 0 { '-' } else { '+' }, exp.abs())
        }
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    #[test]
    fn values_are_quoted_as_python_quotes_them_with_6g() {
        // f"{v:.6g}" in Python for each
        for (v, s) in [
            (1e-300, "1e-300"),
            (4.1000000000000005, "4.1"),
            (3e9, "3e+09"),
            (1e-5, "1e-05"),
            (1e-4, "0.0001"),
            (123456.7, "123457"),
            (1234567.0, "1.23457e+06"),
            (109.2012345, "109.201"),
            (0.5, "0.5"),
            (-2.0, "-2"),
            (100.0, "100"),
            (999999.5, "1e+06"),
            (0.0, "0"),
            (f64::INFINITY, "inf"),
            (f64::NAN, "nan"),
        ] {
            assert_eq!(Compact(v).to_string(), s, "{v:e}");
        }
    }

    #[test]
    fn a_range_error_quotes_its_value_compactly() {
        let e = CoreError::InvalidParameter {
            name: "length",
            allowed: "x > 0",
            value: 1e-300,
        };
        assert_eq!(
            e.to_string(),
            "length = 1e-300 is out of range; allowed: x > 0"
        );
    }
}
