//! N-frame false-alarm bounds for a threshold test on a stationary Gaussian
//! residual (seed 001, Section III-B).  Both are evaluated in log space, so
//! they keep their relative accuracy whether the bound is 1e-300 or within
//! 1e-12 of 1; the per-frame pieces come from the tail-accurate kernels.

use crate::bivariate::{box_escape, box_stay};
use crate::error::GaussError;
use crate::interval::{prob_inside, prob_outside};
use crate::trivariate::box3_escape;

/// `beta0` must be a positive, finite variance (the bounds' and the AR(1) truth's check).
pub(crate) fn require_variance(beta0: f64) -> Result<(), GaussError> {
    if beta0 > 0.0 && beta0.is_finite() {
        Ok(())
    } else {
        Err(GaussError::InvalidParameter { name: "beta0", value: beta0, expected: "a positive, finite variance" })
    }
}

/// The threshold T of |r| > T must be positive (+inf allowed).
pub(crate) fn require_threshold(threshold: f64) -> Result<(), GaussError> {
    if threshold > 0.0 {
        Ok(())
    } else {
        Err(GaussError::InvalidParameter { name: "threshold", value: threshold, expected: "positive" })
    }
}

/// The Sidak bound `1 - (1 - p1)^n` on the probability of at least one false
/// alarm in n frames, each with false-alarm probability p1 (seed 001 eq. (19)).
///
/// # Formula
/// `-expm1(n · ln1p(-p1))`.
///
/// # Errors
/// [`GaussError::InvalidParameter`] for `p1` outside [0, 1] (or NaN) and for `n = 0`.
///
/// # Accuracy
/// Relative error below 1e-13 (measured: 2 ulp) for every valid input, tiny or near 1.
///
/// # Examples
/// ```
/// // p1 = 1e-12 per frame over one hour at 100 Hz: 3.6e-7 per hour.
/// let b = fdcert_gauss::sidak_bound(1e-12, 360_000).unwrap();
/// assert!((b / 3.599_999_352e-7 - 1.0).abs() < 1e-9);
/// ```
///
/// [ref: seed001 eq. (19)]
pub fn sidak_bound(p1: f64, n: u64) -> Result<f64, GaussError> {
    if !(0.0..=1.0).contains(&p1) {
        return Err(GaussError::InvalidParameter { name: "p1", value: p1, expected: "a probability in [0, 1]" });
    }
    if n == 0 {
        return Err(GaussError::InvalidParameter { name: "n", value: 0.0, expected: "at least 1" });
    }
    Ok(-(n as f64 * (-p1).ln_1p()).exp_m1())
}

/// The extended Sidak bound `1 - (Q2/Q1)^(n-2) Q2` of seed 001 eq. (20) on the
/// n-frame false-alarm probability of the test `|r_k| > threshold`, for a
/// zero-mean stationary Gaussian residual with variance `beta0` and lag-one
/// covariance `beta1`.
///
/// `Q1 = P(|r_k| <= T)` and `Q2 = P(|r_k| <= T, |r_{k+1}| <= T)`.  Note that
/// `beta0` is a variance (seed 001 writes eqs. (7)-(10) as if it were a
/// standard deviation; see docs/papers/seed001.md R1).
///
/// # Formula
/// With `t = T/√β0`, `ρ = β1/β0`, `e = 1 - Q2/Q1 = box_escape(t, ρ)/Q1` and
/// `1 - Q2 = P(|X| > t) + box_escape(t, ρ)`, both computed directly:
/// `bound = -expm1((n-2)·ln1p(-e) + ln1p(-(1 - Q2)))`.  This never forms
/// `Q2/Q1` in double precision, whose rounding alone (about 1e-16) would be
/// the whole answer after raising it to the power 3.6e5.
///
/// # Errors
/// [`GaussError::InvalidParameter`] for `beta0` not positive and finite,
/// `|beta1| >= beta0`, `threshold` not positive (NaN included; +inf is
/// allowed and gives 0), and `n < 2`.
///
/// # Accuracy
/// Relative error below 1e-10 (measured: below 1e-13) for results from
/// 1e-300 to 1 - 1e-12, for `t <= 38` and `|ρ| <= 0.999999`
/// (tests/reference.rs).
///
/// # Examples
/// ```
/// // Positive correlation makes the extended bound tighter than Sidak's.
/// let p1 = fdcert_gauss::prob_outside(3.0, 0.0, 1.0);
/// let plain = fdcert_gauss::sidak_bound(p1, 100).unwrap();
/// let ext = fdcert_gauss::extended_sidak_bound(1.0, 0.9, 3.0, 100).unwrap();
/// assert!(ext < plain);
/// ```
///
/// [ref: seed001 eq. (20)]
pub fn extended_sidak_bound(beta0: f64, beta1: f64, threshold: f64, n: u64) -> Result<f64, GaussError> {
    require_variance(beta0)?;
    if beta1.is_nan() || beta1.abs() >= beta0 {
        return Err(GaussError::InvalidParameter {
            name: "beta1",
            value: beta1,
            expected: "a lag-one covariance with |beta1| < beta0",
        });
    }
    require_threshold(threshold)?;
    if n < 2 {
        return Err(GaussError::InvalidParameter { name: "n", value: n as f64, expected: "at least 2" });
    }
    let t = threshold / beta0.sqrt();
    let rho = beta1 / beta0;
    let q1 = prob_inside(t, 0.0, 1.0);
    if q1 == 0.0 {
        // T/√β0 so small that P(|r| <= T) underflows: an alarm at the first frame is certain.
        return Ok(1.0);
    }
    let escape = box_escape(t, rho);
    let e = escape / q1;
    let ln_ratio = if e < 0.5 { (-e).ln_1p() } else { (box_stay(t, rho) / q1).ln() };
    let not_q2 = prob_outside(t, 0.0, 1.0) + escape;
    let ln_q2 = if not_q2 < 0.5 { (-not_q2).ln_1p() } else { box_stay(t, rho).ln() };
    Ok(bound_from_logs(n - 2, ln_ratio, ln_q2))
}

/// The third-order bound `1 - (Q3/Q2)^(n-3) Q3` of the improving sequence seed
/// 001 cites (Sec. IV-B, ref. \[9\]; eq. (20) is the second-order member), with
/// `Q3 = P(|r_k| <= T, |r_{k+1}| <= T, |r_{k+2}| <= T)`.  It needs the
/// lag-two covariance `beta2` as well.
///
/// # Formula
/// With `t = T/√β0`, `ρ1 = β1/β0`, `ρ2 = β2/β0`, `e = 1 - Q3/Q2 =
/// box3_escape(t, ρ1, ρ2)/Q2` and `1 - Q3 = (1 - Q2) + box3_escape`, all
/// computed directly: `bound = -expm1((n-3)·ln1p(-e) + ln1p(-(1 - Q3)))`.
///
/// # Errors
/// As [`extended_sidak_bound`], and for `beta2` that makes the 3×3 Toeplitz
/// covariance indefinite (`(β0 - β2)(β0 + β2 - 2β1²/β0) < 0`), `|beta2| > beta0`, or `n < 3`.
///
/// # Accuracy
/// Relative error below 1e-10 for results from 1e-300 to 1 - 1e-12, for
/// 1 <= t <= 10 and |ρ1| <= 0.999 (tests/reference.rs).
///
/// # Examples
/// ```
/// // An AR(1) residual (β2 = β1²/β0): the third-order bound is tighter than eq. (20).
/// let second = fdcert_gauss::extended_sidak_bound(1.0, 0.9, 4.0, 1000).unwrap();
/// let third = fdcert_gauss::third_order_sidak_bound(1.0, 0.9, 0.81, 4.0, 1000).unwrap();
/// assert!(third <= second);
/// ```
///
/// [ref: seed001 Sec. IV-B]
pub fn third_order_sidak_bound(beta0: f64, beta1: f64, beta2: f64, threshold: f64, n: u64) -> Result<f64, GaussError> {
    // The checks of the second-order bound, then the lag-two covariance.
    extended_sidak_bound(beta0, beta1, threshold, 2)?;
    let (rho1, rho2) = (beta1 / beta0, beta2 / beta0);
    if beta2.is_nan() || rho2.abs() > 1.0 || (1.0 - rho2) * (1.0 + rho2 - 2.0 * rho1 * rho1) < 0.0 {
        return Err(GaussError::InvalidParameter {
            name: "beta2",
            value: beta2,
            expected: "a lag-two covariance that keeps the 3x3 Toeplitz covariance positive semidefinite",
        });
    }
    if n < 3 {
        return Err(GaussError::InvalidParameter { name: "n", value: n as f64, expected: "at least 3" });
    }
    let t = threshold / beta0.sqrt();
    if t == f64::INFINITY {
        return Ok(0.0);
    }
    let q2 = box_stay(t, rho1);
    if q2 == 0.0 {
        // P(two frames inside) underflows: an alarm within the first two frames is certain.
        return Ok(1.0);
    }
    let escape3 = box3_escape(t, rho1, rho2);
    // Q3 = Q2 − P(two inside, third out) >= 0; where the two round to within an ulp of each
    // other Q3 is below Q2's rounding and may come out negative: it is taken as 0, which can
    // only raise the bound.
    let q3 = (q2 - escape3).max(0.0);
    let e = escape3 / q2;
    let ln_ratio = if e < 0.5 { (-e).ln_1p() } else { (q3 / q2).ln() };
    let not_q3 = prob_outside(t, 0.0, 1.0) + box_escape(t, rho1) + escape3;
    let ln_q3 = if not_q3 < 0.5 { (-not_q3).ln_1p() } else { q3.ln() };
    Ok(bound_from_logs(n - 3, ln_ratio, ln_q3))
}

/// 1 − exp(m·ln_ratio + ln_q) in [0, 1], with m·ln_ratio = 0 for m = 0 even
/// when ln_ratio = −∞ (the ratio underflowed: 0·∞ would be NaN).
fn bound_from_logs(m: u64, ln_ratio: f64, ln_q: f64) -> f64 {
    let repeated = if m == 0 { 0.0 } else { m as f64 * ln_ratio };
    // `+ 0.0`: a zero exponent gives −expm1(0) = −0 (clamp keeps it), printed as "-0"; the bound is 0.
    (-(repeated + ln_q).exp_m1()).clamp(0.0, 1.0) + 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_arguments_name_the_parameter() {
        let bad = |r: Result<f64, GaussError>, name: &str| match r {
            Err(GaussError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
            other => panic!("expected an error for {name}, got {other:?}"),
        };
        bad(sidak_bound(-0.1, 3), "p1");
        bad(sidak_bound(f64::NAN, 3), "p1");
        bad(sidak_bound(0.1, 0), "n");
        bad(extended_sidak_bound(0.0, 0.0, 1.0, 10), "beta0");
        bad(extended_sidak_bound(f64::INFINITY, 0.0, 1.0, 10), "beta0");
        bad(extended_sidak_bound(1.0, 1.0, 1.0, 10), "beta1");
        bad(extended_sidak_bound(1.0, f64::NAN, 1.0, 10), "beta1");
        bad(extended_sidak_bound(1.0, 0.5, 0.0, 10), "threshold");
        bad(extended_sidak_bound(1.0, 0.5, 1.0, 1), "n");
        // A threshold no frame reaches: the bound is +0, not −0 (which printed as "-0").
        for b in [extended_sidak_bound(1.0, 0.5, 1e300, 10).unwrap(), sidak_bound(0.0, 10).unwrap()] {
            assert!(b == 0.0 && b.is_sign_positive(), "{b:?}");
        }
        let msg = extended_sidak_bound(1.0, 0.5, -2.0, 10).unwrap_err().to_string();
        assert!(msg.contains("threshold = -2"), "{msg}");
    }

    #[test]
    fn limits() {
        assert_eq!(sidak_bound(0.0, 10).unwrap(), 0.0);
        assert_eq!(sidak_bound(1.0, 10).unwrap(), 1.0);
        assert_eq!(extended_sidak_bound(1.0, 0.5, f64::INFINITY, 10).unwrap(), 0.0);
        // With no correlation and n = 2 the bound is 1 - Q1².
        let q1 = prob_inside(1.5, 0.0, 1.0);
        let b = extended_sidak_bound(1.0, 0.0, 1.5, 2).unwrap();
        assert!((b / (1.0 - q1 * q1) - 1.0).abs() < 1e-13);
    }
}
