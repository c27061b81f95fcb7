//! The error function and its complement, after W. J. Cody, "Rational
//! Chebyshev approximations for the error function", Math. Comp. 23 (1969)
//! 631-637, in the form of his SPECFUN routine CALERF (1990): three rational
//! approximations on |x| <= 0.46875, 0.46875 < |x| <= 4 and |x| > 4, whose
//! own relative error is below 1e-17.  Seed 000 cites Cody 1969 for its
//! normal tail terms.
//!
//! Two changes from CALERF, both for accuracy: the factor `exp(-x²)` is
//! evaluated from the exact square `x² = s + t` (see [`crate::dd`]) as
//! `exp(-s)·(1 - t)` ([`crate::exp`]) instead of CALERF's split at multiples
//! of 1/16, and the scaled rational part is exposed inside the crate, also in
//! SIMD lanes, so that the normal-tail kernels can supply an argument carried
//! to twice the working precision.

// The coefficient tables keep CALERF's published digits.
#![allow(clippy::excessive_precision)]

use crate::dd::square_dd;
use crate::exp::exp_neg_dd;
use crate::lanes::{F, Real, estrin, scalar};
use pulp::Simd;

const THRESH: f64 = 0.46875;
/// 1/sqrt(pi).
const SQRPI: f64 = 5.641_895_835_477_562_869_5e-1;

const A: [f64; 5] = [
    3.161_123_743_870_565_6e0,
    1.138_641_541_510_501_6e2,
    3.774_852_376_853_020_2e2,
    3.209_377_589_138_469_5e3,
    1.857_777_061_846_031_5e-1,
];
const B: [f64; 4] =
    [2.360_129_095_234_412_1e1, 2.440_246_379_344_441_7e2, 1.282_616_526_077_372_3e3, 2.844_236_833_439_170_6e3];
const C: [f64; 9] = [
    5.641_884_969_886_700_9e-1,
    8.883_149_794_388_376e0,
    6.611_919_063_714_163e1,
    2.986_351_381_974_001_3e2,
    8.819_522_212_417_691e2,
    1.712_047_612_634_070_6e3,
    2.051_078_377_826_071_5e3,
    1.230_339_354_797_997_2e3,
    2.153_115_354_744_038_5e-8,
];
const D: [f64; 8] = [
    1.574_492_611_070_983_5e1,
    1.176_939_508_913_125e2,
    5.371_811_018_620_098_6e2,
    1.621_389_574_566_690_2e3,
    3.290_799_235_733_459_6e3,
    4.362_619_090_143_247e3,
    3.439_367_674_143_721_6e3,
    1.230_339_354_803_749_4e3,
];
const P: [f64; 6] = [
    3.053_266_349_612_323_4e-1,
    3.603_448_999_498_044_4e-1,
    1.257_817_261_112_292_5e-1,
    1.608_378_514_874_227_7e-2,
    6.587_491_615_298_378e-4,
    1.631_538_713_730_209_8e-2,
];
const Q: [f64; 5] = [
    2.568_520_192_289_822_4e0,
    1.872_952_849_923_467_3e0,
    5.279_051_029_514_284e-1,
    6.051_834_131_244_132e-2,
    2.335_204_976_268_691_8e-3,
];

/// CALERF's rationals with their coefficients in ascending powers (its loops
/// evaluate the leading coefficient first): erf(x)/x = A↑(x²)/B↑(x²) near 0,
/// …
const A_UP: [f64; 5] = [A[3], A[2], A[1], A[0], A[4]];
const B_UP: [f64; 5] = [B[3], B[2], B[1], B[0], 1.0];
/// … erfc(y)·exp(y²) = C↑(y)/D↑(y) on (0.46875, 4] …
const C_UP: [f64; 9] = [C[7], C[6], C[5], C[4], C[3], C[2], C[1], C[0], C[8]];
const D_UP: [f64; 9] = [D[7], D[6], D[5], D[4], D[3], D[2], D[1], D[0], 1.0];
/// … and (1/√π − z·P↑(z)/Q↑(z))/y with z = 1/y² beyond 4.
const P_UP: [f64; 6] = [P[4], P[3], P[2], P[1], P[0], P[5]];
const Q_UP: [f64; 6] = [Q[4], Q[3], Q[2], Q[1], Q[0], 1.0];

/// erf(x)/x on |x| <= 0.46875 (CALERF's first approximation, in x²).
#[inline(always)]
pub(crate) fn erf_small_ratio<T: Real>(x: T) -> T {
    let y2 = x * x;
    estrin(y2, &A_UP) / estrin(y2, &B_UP)
}

/// `erfc(y)·exp(y²)` for `0.46875 < y <= 4` (CALERF's second approximation).
#[inline(always)]
fn erfcx_near<T: Real>(y: T) -> T {
    estrin(y, &C_UP) / estrin(y, &D_UP)
}

/// `erfc(y)·exp(y²)` for `y > 4` (CALERF's third approximation,
/// `(1/√π − z·P(z)/Q(z))/y` with z = 1/y², as `(Q/√π − z·P)/(Q·y)`: one
/// division; z·P is below 1/8 of Q/√π, so nothing cancels).
#[inline(always)]
fn erfcx_far<T: Real>(y: T) -> T {
    let iy = y.lit(1.0) / y;
    let z = iy * iy;
    let (n, d) = (z * estrin(z, &P_UP), estrin(z, &Q_UP));
    (z.lit(SQRPI) * d - n) / (d * y)
}

/// `erfc(y)·exp(y²)` for `y > 0.46875` in every lane; each approximation is
/// evaluated only if some lane needs it.  The result is between 0 and 1 and
/// varies slowly, so a rounding of `y` moves it by about one ulp only.
#[inline(always)]
pub(crate) fn erfcx_lanes<S: Simd, const K: usize>(y: F<S, K>) -> F<S, K> {
    let near = y.le(4.0);
    let inner = if near.any() { erfcx_near(y) } else { y };
    if near.all() {
        return inner;
    }
    near.select(inner, erfcx_far(y))
}

/// [`erfcx_lanes`] of one f64.
#[inline(always)]
pub(crate) fn erfcx_rational(y: f64) -> f64 {
    erfcx_lanes(scalar(y)).value()
}

/// `erfc(y)` for `y > 0.46875`, in every lane.
#[inline(always)]
fn erfc_tail_lanes<S: Simd, const K: usize>(y: F<S, K>) -> F<S, K> {
    // Beyond 27.3 below 2^-1075; the blend also keeps inf out of the square.
    let vanishes = y.gt(27.3);
    if vanishes.all() {
        return y.lit(0.0);
    }
    let (s, t) = square_dd(y, y.lit(0.0));
    vanishes.select(y.lit(0.0), exp_neg_dd(s, t) * erfcx_lanes(y))
}

/// erf(x) for `x >= 0` in every lane (with erf(+0) = +0); NaN in, NaN out.
#[inline(always)]
pub(crate) fn erf_nonnegative_lanes<S: Simd, const K: usize>(x: F<S, K>) -> F<S, K> {
    let small = x.le(THRESH);
    let near_zero = if small.any() { x * erf_small_ratio(x) } else { x };
    if small.all() {
        return near_zero;
    }
    small.select(near_zero, x.lit(1.0) - erfc_tail_lanes(x))
}

/// The error function erf(x) = 2/sqrt(pi) ∫₀ˣ exp(-t²) dt.
///
/// # Accuracy
/// Relative error below 1e-15 for every finite x (tested against mpmath at
/// 45 digits, `tests/reference.rs`); odd, and exactly ±1 beyond |x| ≈ 5.9.
/// NaN in, NaN out.
///
/// # Examples
/// ```
/// let e = fdcert_gauss::erf(0.5);
/// assert!((e - 0.520_499_877_813_046_5).abs() < 1e-16);
/// ```
///
/// [ref: support]
pub fn erf(x: f64) -> f64 {
    // Odd: erf(-x) = -erf(x) exactly in both branches, and erf(-0) = -0.
    erf_nonnegative_lanes(scalar(x.abs())).value().copysign(x)
}

/// The complementary error function erfc(x) = 1 - erf(x), computed directly.
///
/// # Accuracy
/// Relative error below 1e-15 wherever the result is a normal f64 (x below
/// about 26.54); beyond it the result is subnormal and then 0, correct to a
/// few units of the smallest subnormal.  NaN in, NaN out; erfc(-inf) = 2.
///
/// # Examples
/// ```
/// // erfc(10) = 2.088487583762545e-45, far below what 1 - erf(10) can show.
/// let v = fdcert_gauss::erfc(10.0);
/// assert!((v / 2.088_487_583_762_544_6e-45 - 1.0).abs() < 1e-15);
/// ```
///
/// [ref: support]
pub fn erfc(x: f64) -> f64 {
    let y = x.abs();
    if y <= THRESH {
        return 1.0 - x * erf_small_ratio(x);
    }
    let r = erfc_tail_lanes(scalar(y)).value();
    if x < 0.0 { 2.0 - r } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_and_infinities() {
        assert!(erf(f64::NAN).is_nan());
        assert!(erfc(f64::NAN).is_nan());
        assert_eq!(erf(f64::INFINITY), 1.0);
        assert_eq!(erf(f64::NEG_INFINITY), -1.0);
        assert_eq!(erfc(f64::INFINITY), 0.0);
        assert_eq!(erfc(f64::NEG_INFINITY), 2.0);
    }

    #[test]
    fn erf_is_odd_and_signed_zero_is_kept() {
        for &x in &[1e-300, 0.3, 0.46875, 1.7, 4.5, 7.0] {
            assert_eq!(erf(-x), -erf(x));
        }
        assert!(erf(-0.0).is_sign_negative());
    }
}
