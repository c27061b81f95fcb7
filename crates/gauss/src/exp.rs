//! `exp(x)` for `x <= 0`, the Gaussian factor of every tail kernel, written
//! for SIMD lanes ([`crate::lanes`]) so that the tails vectorise.
//!
//! The classic reduction: `x = n·ln 2 + r` with n the integer nearest
//! x/ln 2 and |r| ≲ ln 2 / 2, ln 2 split Cody–Waite style into a head whose
//! products with n are exact and a tail; `exp(r)` by its Taylor polynomial
//! of degree 13 (truncation below 4e-18 relative), evaluated by Estrin's
//! scheme; then the scaling by 2^n, in two steps where the result is
//! subnormal so that it is rounded once.

// Taylor coefficients and ln 2 pieces keep their full digits.
#![allow(clippy::excessive_precision)]

use crate::lanes::{F, ROUNDING_SHIFTER, Real, estrin, scalar};
use pulp::Simd;
use std::f64::consts::LOG2_E;

/// ln 2 to 32 significant bits (its product with any |n| < 2^21 is exact) …
const LN2_HI: f64 = 6.931_471_803_691_238_164_9e-1;
/// … and the rest.
const LN2_LO: f64 = 1.908_214_929_270_587_8e-10;
/// Below this exp(x) < 2^-1075 rounds to 0.
const UNDERFLOW: f64 = -745.2;
/// 1/k! for k = 0..=13.
const TAYLOR: [f64; 14] = [
    1.0,
    1.0,
    0.5,
    0.166_666_666_666_666_66,
    0.041_666_666_666_666_664,
    0.008_333_333_333_333_333,
    0.001_388_888_888_888_889,
    0.000_198_412_698_412_698_4,
    2.480_158_730_158_73e-5,
    2.755_731_922_398_589_3e-6,
    2.755_731_922_398_589e-7,
    2.505_210_838_544_172e-8,
    2.087_675_698_786_81e-9,
    1.605_904_383_682_161_3e-10,
];

/// `exp(x)` in every lane, for `x <= 0`.
///
/// # Accuracy
/// Within 2 ulp (4.4e-16 relative) of libm's `f64::exp` where the result is a
/// normal f64 (x above −708.39), a few units of 2^-1074 where it is
/// subnormal, exactly 0 below −745.2 and for −∞ (`tests` of this module).  Lanes
/// with x > 0 or NaN return unspecified values; callers blend them away.
#[inline(always)]
pub(crate) fn exp_nonpositive<S: Simd, const K: usize>(x: F<S, K>) -> F<S, K> {
    let n = (x * x.lit(LOG2_E) + x.lit(ROUNDING_SHIFTER)) - x.lit(ROUNDING_SHIFTER);
    let r = (x - n * x.lit(LN2_HI)) - n * x.lit(LN2_LO);
    let p = estrin(r, &TAYLOR);
    // 2^n directly down to 2^-1000; below, 2^(n+600) and one rounding by 2^-600.
    let deep = n.lt(-1000.0);
    let scaled = p * deep.select(n + n.lit(600.0), n).exp2_integer();
    let v = deep.select(scaled * x.lit(2f64.powi(-600)), scaled);
    x.lt(UNDERFLOW).select(x.lit(0.0), v)
}

/// `exp(-(s + t))` for an exactly represented square `s + t` with `|t| <=
/// ulp(s)`: `exp(-s)·(1 - t)`, the neglected term `t²/2` being below 1e-26.
#[inline(always)]
pub(crate) fn exp_neg_dd<S: Simd, const K: usize>(s: F<S, K>, t: F<S, K>) -> F<S, K> {
    exp_nonpositive(-s) * (t.lit(1.0) - t)
}

/// [`exp_neg_dd`] of one f64 pair.
#[inline(always)]
pub(crate) fn exp_neg_dd_f64(s: f64, t: f64) -> f64 {
    exp_neg_dd(scalar(s), scalar(t)).value()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs() / f64::EPSILON
    }

    #[test]
    fn agrees_with_libm_over_the_range() {
        let mut worst = 0.0f64;
        for i in 0..=200_000 {
            let x = -708.0 * i as f64 / 200_000.0;
            worst = worst.max(ulps(exp_nonpositive(scalar(x)).value(), x.exp()));
        }
        for i in 0..=10_000 {
            let x = -1e-3 * i as f64 / 10_000.0;
            worst = worst.max(ulps(exp_nonpositive(scalar(x)).value(), x.exp()));
        }
        // Measured: 1.94 (relative difference 4.3e-16), libm's own error included.
        assert!(worst <= 2.0, "{worst} ulp");
    }

    #[test]
    fn subnormal_and_underflowing_results() {
        for i in 0..=1000 {
            let x = -708.5 - 36.6 * i as f64 / 1000.0;
            let (ours, libm) = (exp_nonpositive(scalar(x)).value(), x.exp());
            assert!((ours - libm).abs() <= 4.0 * 5e-324, "{x}: {ours:e} {libm:e}");
        }
        assert_eq!(exp_nonpositive(scalar(-746.0)).value(), 0.0);
        assert_eq!(exp_nonpositive(scalar(f64::NEG_INFINITY)).value(), 0.0);
        assert_eq!(exp_nonpositive(scalar(0.0)).value(), 1.0);
        assert_eq!(exp_nonpositive(scalar(-0.0)).value(), 1.0);
    }
}
