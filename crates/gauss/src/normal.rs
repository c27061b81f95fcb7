//! The standard normal distribution: density, distribution function, upper
//! tail and the log of the upper tail, accurate in relative terms far into
//! the tails (seed 000 eq. (10), seed 002 eqs. (4)-(5)).
//!
//! All of them rest on [`sf_dd`], the upper tail at an argument carried as an
//! unevaluated sum `hi + lo`, so that callers who form a standardised
//! argument `(eps - mean)/sd` can keep its rounding error out of the result.

use crate::dd::square_dd;
use crate::erf::{erf_small_ratio, erfcx_lanes, erfcx_rational};
use crate::error::GaussError;
use crate::exp::{exp_neg_dd, exp_neg_dd_f64};
use crate::lanes::{F, Real, scalar};
use pulp::Simd;
use std::f64::consts::FRAC_1_SQRT_2;

/// 1/sqrt(2 pi).
pub(crate) const FRAC_1_SQRT_2PI: f64 = 0.398_942_280_401_432_7;
/// Below this |x| the upper tail comes from erf's small-argument rational
/// (0.46875·√2, Cody's first break point in the normal scale).
pub(crate) const SMALL: f64 = 0.662_912_607_362_388_3;
/// Beyond this x the upper tail and the density are below the smallest
/// subnormal (exp(-x²/2) < 2^-1075).
pub(crate) const UNDERFLOW: f64 = 38.7;

/// 1 - Φ(hi + lo) in every lane, for `|lo| <= ulp(hi)`.  Relative error
/// about 4 ulp while the result is a normal f64 (hi below 37.5); NaN in,
/// NaN out.
#[inline(always)]
pub(crate) fn sf_dd_lanes<S: Simd, const K: usize>(hi: F<S, K>, lo: F<S, K>) -> F<S, K> {
    let y = hi.abs();
    let small = y.le(SMALL);
    let body = if small.any() {
        let t = hi * hi.lit(FRAC_1_SQRT_2);
        hi.lit(0.5) - hi.lit(0.5) * t * erf_small_ratio(t)
    } else {
        hi
    };
    if small.all() {
        return body;
    }
    let negative = hi.lt(0.0);
    let vanishes = y.gt(UNDERFLOW);
    let tail = if vanishes.all() {
        hi.lit(0.0)
    } else {
        let (s, t) = square_dd(y, negative.select(-lo, lo));
        let e = exp_neg_dd(hi.lit(0.5) * s, hi.lit(0.5) * t);
        vanishes.select(hi.lit(0.0), hi.lit(0.5) * e * erfcx_lanes(y * hi.lit(FRAC_1_SQRT_2)))
    };
    small.select(body, negative.select(hi.lit(1.0) - tail, tail))
}

/// [`sf_dd_lanes`] of one f64 pair.
#[inline(always)]
pub(crate) fn sf_dd(hi: f64, lo: f64) -> f64 {
    sf_dd_lanes(scalar(hi), scalar(lo)).value()
}

/// The standard normal density φ(x) = exp(-x²/2)/sqrt(2π).
///
/// # Accuracy
/// Relative error below 1e-15 wherever the result is a normal f64 (|x| up to
/// 37.6), the square being formed exactly.  NaN in, NaN out.
///
/// [ref: support]
pub fn norm_pdf(x: f64) -> f64 {
    let y = x.abs();
    if y > UNDERFLOW {
        return if y.is_nan() { y } else { 0.0 };
    }
    let (s, t) = square_dd(y, 0.0);
    FRAC_1_SQRT_2PI * exp_neg_dd_f64(0.5 * s, 0.5 * t)
}

/// The standard normal distribution function Φ(x) = P(Z <= x).
///
/// # Accuracy
/// Relative error below 1e-14 for every x whose result is a normal f64
/// (x above -37.5); see [`norm_sf`], of which it is the mirror image.
///
/// [ref: support]
pub fn norm_cdf(x: f64) -> f64 {
    sf_dd(-x, 0.0)
}

/// The standard normal upper tail 1 - Φ(x) = P(Z > x), computed directly.
///
/// # Accuracy
/// Relative error below 1e-14 (measured: a few ulp) for every x whose result is
/// a normal f64, i.e. x up to 37.5 (norm_sf(37.5) ≈ 4.6e-308); beyond that the
/// result is subnormal, exact to a few units of 2^-1074, and 0 past x ≈ 38.5.
/// Use [`ln_norm_sf`] there.  NaN in, NaN out.
///
/// # Examples
/// ```
/// let p = fdcert_gauss::norm_sf(8.0); // 6.22096057427178e-16
/// assert!((p / 6.220_960_574_271_785e-16 - 1.0).abs() < 1e-14);
/// ```
///
/// [ref: support]
pub fn norm_sf(x: f64) -> f64 {
    sf_dd(x, 0.0)
}

/// The inverse of [`norm_sf`], Q⁻¹(p): the point beyond which a standard
/// normal has probability p.  For p < 1/2 the smallest positive double x with
/// `norm_sf(x) <= p` (bisection on [0, 40] run until its two ends are
/// adjacent doubles; the upper end is returned, so skipping the tail beyond x
/// costs at most p), 0 at p = 1/2, and −Q⁻¹(1 − p) above (1 − p is exact there).
///
/// # Accuracy
/// Exact for the computed [`norm_sf`] (the first double past its crossing
/// of p), so |x − Q⁻¹(p)| is an ulp plus the tail's own error (below 1e-14
/// relative) divided by the density: below 1e-13 |x| + 1e-15 for p in
/// [1e-300, 1 − 1e-16] (tests/reference.rs against mpmath).  For a
/// subnormal p (below about 1e-308) it returns the first double where the
/// computed tail falls to p.
///
/// # Errors
/// [`GaussError::InvalidParameter`] unless 0 < p < 1.
///
/// # Examples
/// ```
/// // The 99.7 % two-sided interval: P(|Z| > z) = 0.003 at z = 2.9677...
/// let z = fdcert_gauss::norm_isf(0.0015).unwrap();
/// assert!((z - 2.967_737_925_341_783).abs() < 1e-13);
/// ```
///
/// [ref: support]
pub fn norm_isf(p: f64) -> Result<f64, GaussError> {
    if !(p > 0.0 && p < 1.0) {
        return Err(GaussError::InvalidParameter { name: "p", value: p, expected: "in (0, 1)" });
    }
    if p == 0.5 {
        return Ok(0.0);
    }
    if p > 0.5 {
        // 1 − p is exact for p in [1/2, 1] (Sterbenz), and the tail of -x is the accurate side.
        return norm_isf(1.0 - p).map(|x| -x);
    }
    let (mut lo, mut hi) = (0.0f64, 40.0f64);
    // 128 halvings take a width of 40 below the spacing of doubles near any crossing; once the ends
    // are adjacent the midpoint is one of them and the loop stops.
    for _ in 0..128 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if norm_sf(mid) > p { lo = mid } else { hi = mid }
    }
    Ok(hi)
}

/// ln(1 - Φ(x)), finite for every finite x, accurate where the tail itself
/// underflows.
///
/// # Formula
/// For x > 0.66: -x²/2 + ln(erfcx(x/√2)/2) with x² formed exactly; for x < -0.66:
/// ln1p(-Φ(x)).
///
/// # Accuracy
/// Relative error below 1e-14 for all finite x (tested up to 1e5 and down to -40);
/// ln_norm_sf(+inf) = -inf, ln_norm_sf(-inf) = 0, NaN in, NaN out.
///
/// # Examples
/// ```
/// // P(Z > 100) = exp(-5005.5242…): far below the smallest double.
/// let l = fdcert_gauss::ln_norm_sf(100.0);
/// assert!((l / -5_005.524_208_694_205 - 1.0).abs() < 1e-14);
/// ```
///
/// [ref: support]
pub fn ln_norm_sf(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    if x < -SMALL {
        return (-sf_dd(-x, 0.0)).ln_1p();
    }
    if x <= SMALL {
        return sf_dd(x, 0.0).ln();
    }
    if x == f64::INFINITY {
        return f64::NEG_INFINITY;
    }
    let log_rational = (0.5 * erfcx_rational(x * FRAC_1_SQRT_2)).ln();
    if x > 1e100 {
        return -0.5 * x * x + log_rational;
    }
    let (s, t) = square_dd(x, 0.0);
    -0.5 * s + (log_rational - 0.5 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn special_values() {
        assert_eq!(norm_cdf(0.0), 0.5);
        assert_eq!(norm_sf(0.0), 0.5);
        assert_eq!(norm_sf(f64::INFINITY), 0.0);
        assert_eq!(norm_sf(f64::NEG_INFINITY), 1.0);
        assert_eq!(norm_cdf(f64::INFINITY), 1.0);
        assert_eq!(norm_pdf(f64::INFINITY), 0.0);
        assert!(norm_sf(f64::NAN).is_nan());
        assert!(norm_pdf(f64::NAN).is_nan());
        assert!(ln_norm_sf(f64::NAN).is_nan());
        assert_eq!(ln_norm_sf(f64::INFINITY), f64::NEG_INFINITY);
        assert_eq!(ln_norm_sf(f64::NEG_INFINITY), 0.0);
        assert_eq!(ln_norm_sf(1e300), f64::NEG_INFINITY);
    }

    #[test]
    fn ln_sf_is_continuous_at_the_break_points() {
        for &b in &[SMALL, -SMALL] {
            let below = ln_norm_sf(b - 1e-12);
            let above = ln_norm_sf(b + 1e-12);
            assert!((below - above).abs() < 1e-11, "{b}: {below} {above}");
        }
    }
}
