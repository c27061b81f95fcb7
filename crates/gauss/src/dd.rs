//! Error-free transformations (Dekker, Knuth) for the few places where a
//! rounded argument would cost relative accuracy in a far tail.
//!
//! The relative error of `exp(-a²/2)` is `a²·δ` for a relative error `δ` in
//! `a`; at `a = 38` that is 1444 ulp.  The tail kernels therefore carry their
//! argument as an unevaluated sum `hi + lo` and square it exactly.  Everything
//! here is plain multiplication and addition (no FMA), so the results are the
//! same bit for bit on every IEEE-754 machine; each is written once for one
//! f64 and for SIMD lanes ([`Real`]).

use crate::lanes::Real;

/// `a + b = s + e` exactly (Knuth's two-sum).
#[inline(always)]
pub(crate) fn two_sum<T: Real>(a: T, b: T) -> (T, T) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

/// Veltkamp split of `a` into two halves of 26 bits each.
#[inline(always)]
fn split<T: Real>(a: T) -> (T, T) {
    const SPLITTER: f64 = 134_217_729.0; // 2^27 + 1
    let t = a.lit(SPLITTER) * a;
    let hi = t - (t - a);
    (hi, a - hi)
}

/// `a · b = p + e` exactly (Dekker's two-product), for `|a·b| < 2^996`.
#[inline(always)]
pub(crate) fn two_prod<T: Real>(a: T, b: T) -> (T, T) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
    (p, e)
}

/// `(hi + lo) / d` as an unevaluated sum, to about 2^-104 relative, given
/// `inv_d`, the rounded 1/d: the quotient's head is `hi·inv_d` (within about
/// one ulp), its remainder `hi − q·d` is formed exactly, and only that small
/// correction carries the reciprocal's rounding.  No division.
#[inline(always)]
pub(crate) fn div_dd<T: Real>(hi: T, lo: T, d: T, inv_d: T) -> (T, T) {
    let q = hi * inv_d;
    let (p, e) = two_prod(q, d);
    let r = ((hi - p) - e) + lo;
    (q, r * inv_d)
}

/// `(hi + lo)²` as an unevaluated sum `(s, t)` with `|t| <= ulp(s)`.
#[inline(always)]
pub(crate) fn square_dd<T: Real>(hi: T, lo: T) -> (T, T) {
    let (p, e) = two_prod(hi, hi);
    (p, e + hi.lit(2.0) * hi * lo)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_prod_is_exact_on_a_known_case() {
        // (1 + 2^-30)^2 = 1 + 2^-29 + 2^-60: the last term is lost by a plain product.
        let a = 1.0 + 2f64.powi(-30);
        let (p, e) = two_prod(a, a);
        assert_eq!(p, 1.0 + 2f64.powi(-29));
        assert_eq!(e, 2f64.powi(-60));
    }

    #[test]
    fn div_dd_recovers_a_third() {
        // 1/3 = q + r with q the double nearest 1/3 and r = (1/3 - q) = 2^-54/3.
        let (q, r) = div_dd(1.0, 0.0, 3.0, 1.0 / 3.0);
        assert_eq!(q, 1.0 / 3.0);
        assert!((r - 2f64.powi(-54) / 3.0).abs() < 1e-32, "{r:e}");
        // A head that is not the rounded quotient is corrected by the tail.
        let (q, r) = div_dd(7.0, 0.0, 49.0, 1.0 / 49.0 + 2f64.powi(-58));
        assert_ne!(q, 1.0 / 7.0);
        let (p, e) = two_prod(q, 49.0);
        let residual = ((p - 7.0) + e) + r * 49.0; // 49·(q + r) − 7
        assert!(residual.abs() < 1e-30, "{residual:e}");
    }

    #[test]
    fn two_sum_is_exact() {
        let (s, e) = two_sum(1.0, 1e-20);
        assert_eq!(s, 1.0);
        assert_eq!(e, 1e-20);
    }
}
