//! Probabilities that a normal variable lies outside or inside a symmetric
//! interval: the threshold-decision terms of seed 000 eq. (10) and seed 002
//! eqs. (30)-(31).  Each is computed on its own, never as one minus the other.

use crate::dd::{div_dd, square_dd, two_sum};
use crate::erf::{erf, exp_neg_dd};
use crate::error::GaussError;
use crate::normal::{FRAC_1_SQRT_2PI, sf_dd};
use std::f64::consts::FRAC_1_SQRT_2;

/// `(a + b)/sd` as an unevaluated sum; the low part is kept only where it can
/// matter (|quotient| < 64, beyond which the tail is 0 or 1 anyway).
#[inline(always)]
fn standardize(a: f64, b: f64, sd: f64) -> (f64, f64) {
    let (d, e) = two_sum(a, b);
    let (q, r) = div_dd(d, e, sd);
    if q.abs() < 64.0 && r.is_finite() { (q, r) } else { (d / sd, 0.0) }
}

/// The degenerate cases shared by both functions: `Some(outside)` when the
/// answer does not need the normal law.
#[inline(always)]
fn degenerate_outside(eps: f64, mean: f64, sd: f64) -> Option<f64> {
    if eps.is_nan() || mean.is_nan() || sd.is_nan() || sd < 0.0 {
        return Some(f64::NAN);
    }
    if eps < 0.0 {
        return Some(1.0);
    }
    if sd == 0.0 {
        return Some(if mean.abs() > eps { 1.0 } else { 0.0 });
    }
    None
}

/// P(|Z| > eps) for Z ~ N(mean, sd²): the probability that a threshold test
/// `|r| > eps` fires (seed 000 eq. (10), seed 002 eq. (30)).
///
/// # Formula
/// `Q((eps - mean)/sd) + Q((eps + mean)/sd)` with Q the upper normal tail;
/// both terms are positive, and each standardised argument is carried to twice
/// the working precision so that its rounding does not reach the result.
///
/// # Domain
/// `eps >= 0`, `sd >= 0`.  `eps < 0` gives 1 (every value is outside an empty
/// interval), `sd = 0` the point-mass answer, `sd < 0` or any NaN gives NaN.
///
/// # Accuracy
/// Relative error below 1e-13 (measured: below 2e-15) whenever the result is a
/// normal f64, including results near 1e-300 and results within 1e-16 of 1
/// (tests/reference.rs, against mpmath at 45 digits).
///
/// # Examples
/// ```
/// // A 5-sigma threshold on a zero-mean residual: 5.733e-7.
/// let p = fdcert_gauss::prob_outside(5.0, 0.0, 1.0);
/// assert!((p / 5.733_031_437_583_878e-7 - 1.0).abs() < 1e-14);
/// ```
#[inline]
pub fn prob_outside(eps: f64, mean: f64, sd: f64) -> f64 {
    if let Some(p) = degenerate_outside(eps, mean, sd) {
        return p;
    }
    let m = mean.abs();
    let (b, bl) = standardize(eps, -m, sd);
    // The far tail Q((eps + m)/sd) is below exp(-2 eps m/sd²) times the near
    // one; past e^-38 < 2^-54 adding it cannot change the rounded sum.
    if 2.0 * eps * m / (sd * sd) > 38.0 {
        return sf_dd(b, bl);
    }
    let (c, cl) = standardize(eps, m, sd);
    sf_dd(b, bl) + sf_dd(c, cl)
}

/// Gauss-Legendre nodes and weights on [0, 1] (16 points; the mirror nodes
/// 1 - x share the weights), from testdata/gen/quadrature.py.
const GL16: [(f64, f64); 8] = [
    (0.005_299_532_504_175_033, 0.013_576_229_705_877_048),
    (0.027_712_488_463_383_71, 0.031_126_761_969_323_947),
    (0.067_184_398_806_084_12, 0.047_579_255_841_246_39),
    (0.122_297_795_822_498_49, 0.062_314_485_627_766_94),
    (0.191_061_877_798_678_11, 0.074_797_994_408_288_37),
    (0.270_991_611_171_386_3, 0.084_578_259_697_501_27),
    (0.359_198_224_610_370_54, 0.091_301_707_522_461_79),
    (0.452_493_745_081_181_3, 0.094_725_305_227_534_25),
];

/// ∫₀ʷ exp(-lo·u - u²/2) du for `lo·w + w²/2 <= 0.7`: a 16-point
/// Gauss-Legendre rule, whose error for this entire, slowly varying integrand
/// is far below 1e-17 relative.
#[inline]
fn narrow_integral(lo: f64, w: f64) -> f64 {
    let mut sum = 0.0;
    for &(x, wt) in &GL16 {
        for u in [x * w, (1.0 - x) * w] {
            sum += wt * (-(lo * u + 0.5 * u * u)).exp();
        }
    }
    sum * w
}

/// P(|Z| <= eps) for Z ~ N(mean, sd²): the probability that a threshold test
/// stays silent (seed 000 eq. (10), seed 002 eq. (31)).
///
/// # Formula
/// With m = |mean|: if m < eps, `(erf(b/√2) + erf(-a/√2))/2` with
/// `a = (-eps - m)/sd < 0 < b = (eps - m)/sd` (two positive terms); otherwise
/// the interval lies in the tail, and the result is `Q(lo) - Q(hi)` with
/// `lo = (m - eps)/sd`, or, when that difference would cancel
/// (`lo·w + w²/2 < 0.7`, `w = 2 eps/sd`), `φ(lo)·∫₀ʷ exp(-lo·u - u²/2) du`.
///
/// # Domain
/// As [`prob_outside`]: `eps < 0` gives 0, `sd = 0` the point-mass answer,
/// `sd < 0` or NaN gives NaN.
///
/// # Accuracy
/// Relative error below 1e-13 (measured: below 3e-15) whenever the result is a
/// normal f64, including when it is near 1e-300 and when `prob_outside` is
/// near 1e-16 (tests/reference.rs).
///
/// # Examples
/// ```
/// // Most of the mass is inside ±8 sigma; the complement is 1.2e-15.
/// let stay = fdcert_gauss::prob_inside(8.0, 0.0, 1.0);
/// let fire = fdcert_gauss::prob_outside(8.0, 0.0, 1.0);
/// assert!((stay + fire - 1.0).abs() < 1e-16);
/// ```
#[inline]
pub fn prob_inside(eps: f64, mean: f64, sd: f64) -> f64 {
    if let Some(p) = degenerate_outside(eps, mean, sd) {
        return if p.is_nan() { p } else { 1.0 - p };
    }
    let m = mean.abs();
    let (b, _) = standardize(eps, -m, sd);
    if b > 0.0 {
        let (a, _) = standardize(-eps, -m, sd);
        return 0.5 * (erf(b * FRAC_1_SQRT_2) + erf(-a * FRAC_1_SQRT_2));
    }
    let (lo, lo_l) = standardize(m, -eps, sd);
    if lo >= 40.0 {
        // Below Q(40) ≈ 3.7e-350: zero in double precision (and lo² may overflow).
        return 0.0;
    }
    let w = 2.0 * eps / sd;
    if lo * w + 0.5 * w * w < 0.7 {
        let (s, t) = square_dd(lo, lo_l);
        return FRAC_1_SQRT_2PI * exp_neg_dd(0.5 * s, 0.5 * t) * narrow_integral(lo, w);
    }
    let (hi, hi_l) = standardize(m, eps, sd);
    sf_dd(lo, lo_l) - sf_dd(hi, hi_l)
}

fn check_lengths(means: &[f64], out: &[f64]) -> Result<(), GaussError> {
    if means.len() == out.len() {
        Ok(())
    } else {
        Err(GaussError::LengthMismatch { what: "out", expected: means.len(), found: out.len() })
    }
}

/// [`prob_outside`] for many means that share one threshold and one standard
/// deviation, the inner loop of seed 000's mode-sequence sums: `out[i] =
/// P(|Z_i| > eps)`, `Z_i ~ N(means[i], sd²)`.
///
/// The loop body has no calls but `exp`, so the compiler keeps it in
/// registers; results are bit-identical to the scalar function.
///
/// # Errors
/// [`GaussError::LengthMismatch`] if `out` and `means` differ in length.
pub fn prob_outside_batch(eps: f64, means: &[f64], sd: f64, out: &mut [f64]) -> Result<(), GaussError> {
    check_lengths(means, out)?;
    for (o, &m) in out.iter_mut().zip(means) {
        *o = prob_outside(eps, m, sd);
    }
    Ok(())
}

/// [`prob_inside`] for many means: `out[i] = P(|Z_i| <= eps)`, bit-identical
/// to the scalar function.
///
/// # Errors
/// [`GaussError::LengthMismatch`] if `out` and `means` differ in length.
pub fn prob_inside_batch(eps: f64, means: &[f64], sd: f64, out: &mut [f64]) -> Result<(), GaussError> {
    check_lengths(means, out)?;
    for (o, &m) in out.iter_mut().zip(means) {
        *o = prob_inside(eps, m, sd);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_cases() {
        assert_eq!(prob_outside(-1.0, 0.0, 1.0), 1.0);
        assert_eq!(prob_inside(-1.0, 0.0, 1.0), 0.0);
        assert_eq!(prob_outside(1.0, 2.0, 0.0), 1.0);
        assert_eq!(prob_inside(1.0, 0.5, 0.0), 1.0);
        assert!(prob_outside(1.0, 0.0, -1.0).is_nan());
        assert!(prob_inside(f64::NAN, 0.0, 1.0).is_nan());
        assert_eq!(prob_outside(f64::INFINITY, 3.0, 1.0), 0.0);
        assert_eq!(prob_inside(f64::INFINITY, 3.0, 1.0), 1.0);
        assert_eq!(prob_inside(1.0, 0.0, f64::INFINITY), 0.0);
        assert_eq!(prob_outside(1.0, 0.0, f64::INFINITY), 1.0);
        assert_eq!(prob_outside(1.0, 1e308, 1e-308), 1.0);
    }

    #[test]
    fn batch_matches_scalar_bit_for_bit() {
        let means: Vec<f64> = (0..200).map(|i| -20.0 + 0.2 * i as f64).collect();
        let mut out = vec![0.0; means.len()];
        prob_outside_batch(3.5, &means, 0.7, &mut out).unwrap();
        for (m, o) in means.iter().zip(&out) {
            assert_eq!(o.to_bits(), prob_outside(3.5, *m, 0.7).to_bits());
        }
        prob_inside_batch(3.5, &means, 0.7, &mut out).unwrap();
        for (m, o) in means.iter().zip(&out) {
            assert_eq!(o.to_bits(), prob_inside(3.5, *m, 0.7).to_bits());
        }
        let err = prob_outside_batch(1.0, &means, 1.0, &mut out[..3]).unwrap_err();
        assert_eq!(err, GaussError::LengthMismatch { what: "out", expected: 200, found: 3 });
    }
}
