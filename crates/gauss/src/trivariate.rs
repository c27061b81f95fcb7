//! Three consecutive samples of a stationary Gaussian residual: the
//! probability that the first two stay inside the band `|x| <= t` and the
//! third leaves it.  It is the per-frame quantity `1 - Q3/Q2` (times Q2)
//! behind the third-order member of the improving sequence of Sidak-type
//! bounds that seed 001 cites (Sec. IV-B, ref. [9]).
//!
//! # Method
//! Conditioning on the middle sample X2 = x leaves (X1, X3) bivariate normal
//! with common mean ρ1·x, variance s² = 1 - ρ1² and correlation
//! c = (ρ2 - ρ1²)/(1 - ρ1²).  Conditioning once more on X1 gives
//!
//! `P(|X1| <= t, |X2| <= t, |X3| > t) = ∫_{-t}^{t} φ(x) ∫ φ(u) P(|N(ρ1x + c s u, s²(1 - c²))| > t) du dx`,
//!
//! the inner integral over the u for which |ρ1x + s u| <= t.  Both integrands
//! are positive and the innermost probability comes from the tail-accurate
//! [`prob_outside`], so nothing cancels however small the answer is.  Both
//! integrals use the adaptive Gauss-Kronrod rule of [`crate::quad`] with
//! breakpoints where the inner probability turns on (where the conditional
//! mean reaches ±t) and at the peak of φ.

use crate::interval::prob_outside;
use crate::normal::norm_pdf;
use crate::quad::integrate;

/// Relative tolerance of the inner integral.
const INNER_TOL: f64 = 1e-13;
/// Relative tolerance of the outer integral.
const OUTER_TOL: f64 = 1e-12;
/// φ(u) is below 1e-300 beyond this.
const PDF_REACH: f64 = 37.5;

/// Adds `p` to the sorted break list if it lies strictly inside (lo, hi).
fn push_inside(pts: &mut Vec<f64>, p: f64, lo: f64, hi: f64) {
    if p > lo && p < hi {
        pts.push(p);
    }
}

/// `P(|Y1| <= t, |Y3| > t)` for Y1 ~ N(m, s²) and Y3 | Y1 ~ N(m + c (Y1 - m), s² (1 - c²)).
fn inner(t: f64, m: f64, s: f64, c: f64) -> f64 {
    let lo = ((-t - m) / s).max(-PDF_REACH);
    let hi = ((t - m) / s).min(PDF_REACH);
    if lo >= hi {
        return 0.0;
    }
    let sd3 = s * ((1.0 - c) * (1.0 + c)).max(0.0).sqrt();
    let mut pts = vec![lo];
    for p in [-8.0, -2.0, 0.0, 2.0, 8.0] {
        push_inside(&mut pts, p, lo, hi);
    }
    if c != 0.0 {
        // The conditional mean of Y3 reaches ±t here; the exit probability
        // turns on over a width of a few sd3/(c s) around these points.
        for edge in [t, -t] {
            let u = (edge - m) / (c * s);
            let w = sd3 / (c * s).abs();
            for j in [-2.0, 0.0, 2.0] {
                push_inside(&mut pts, u + j * w, lo, hi);
            }
        }
    }
    pts.push(hi);
    pts.sort_unstable_by(f64::total_cmp);
    pts.dedup();
    integrate(|u| norm_pdf(u) * prob_outside(t, m + c * s * u, sd3), &pts, INNER_TOL)
}

/// `P(|X1| <= t, |X2| <= t, |X3| > t)` for three consecutive samples of a
/// zero-mean, unit-variance stationary Gaussian sequence with lag-one
/// correlation `rho1` and lag-two correlation `rho2`: two frames inside the
/// band, then an alarm.  With `t = T/√β0`, `rho1 = β1/β0`, `rho2 = β2/β0` it
/// is `Q2 - Q3` of the third-order bound.
///
/// # Domain
/// `t > 0`; the 3×3 Toeplitz correlation matrix must be positive semidefinite,
/// `|rho1| < 1` and `(1 - rho2)(1 + rho2 - 2 rho1²) >= 0`; otherwise NaN.
/// t = inf gives 0.
///
/// # Accuracy
/// Relative error below 1e-10 (measured: below 1e-12) against mpmath for
/// 1 <= t <= 10 and |rho1| <= 0.999, wherever the value is at least 1e-300
/// (tests/reference.rs).
///
/// # Examples
/// ```
/// // Independent samples: P(inside)² P(outside).
/// let (t, q) = (2.5, fdcert_gauss::prob_inside(2.5, 0.0, 1.0));
/// let p = fdcert_gauss::box3_escape(t, 0.0, 0.0);
/// assert!((p / (q * q * fdcert_gauss::prob_outside(t, 0.0, 1.0)) - 1.0).abs() < 1e-12);
/// ```
///
/// [ref: seed001 Sec. IV-B]
pub fn box3_escape(t: f64, rho1: f64, rho2: f64) -> f64 {
    if t.is_nan() || rho1.is_nan() || rho2.is_nan() || rho1.abs() >= 1.0 || rho2.abs() > 1.0 {
        return f64::NAN;
    }
    let det_factor = (1.0 - rho2) * (1.0 + rho2 - 2.0 * rho1 * rho1);
    if det_factor < 0.0 {
        return f64::NAN;
    }
    if t <= 0.0 {
        return 0.0;
    }
    if t == f64::INFINITY {
        return 0.0;
    }
    let s2 = (1.0 - rho1) * (1.0 + rho1);
    let s = s2.sqrt();
    let c = ((rho2 - rho1 * rho1) / s2).clamp(-1.0, 1.0);
    // The integrand is even in x (the joint law is symmetric under a sign flip).
    let mut pts = vec![0.0];
    let a = rho1.abs().max(1e-300);
    for j in [16.0, 8.0, 4.0, 2.0, 1.0, 0.5] {
        push_inside(&mut pts, (t - j * s) / a, 0.0, t);
    }
    for p in [2.0, 8.0] {
        push_inside(&mut pts, p, 0.0, t);
    }
    pts.push(t);
    pts.sort_unstable_by(f64::total_cmp);
    pts.dedup();
    2.0 * integrate(|x| norm_pdf(x) * inner(t, rho1 * x, s, c), &pts, OUTER_TOL)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bivariate::box_escape;
    use crate::interval::prob_inside;

    #[test]
    fn domain() {
        assert!(box3_escape(f64::NAN, 0.0, 0.0).is_nan());
        assert!(box3_escape(1.0, 1.0, 0.0).is_nan());
        // ρ1 = 0.9 forces ρ2 >= 2·0.81 - 1 = 0.62.
        assert!(box3_escape(1.0, 0.9, 0.5).is_nan());
        assert_eq!(box3_escape(0.0, 0.5, 0.25), 0.0);
        assert_eq!(box3_escape(f64::INFINITY, 0.5, 0.25), 0.0);
    }

    #[test]
    fn markov_case_factorises() {
        // AR(1): ρ2 = ρ1², so X1 and X3 are independent given X2 and
        // P = ∫ φ(x) P(|N(ρx, s²)| <= t) P(|N(ρx, s²)| > t) dx.
        let (t, rho) = (3.0f64, 0.8f64);
        let s = (1.0 - rho * rho).sqrt();
        let direct = integrate(
            |x| norm_pdf(x) * prob_inside(t, rho * x, s) * prob_outside(t, rho * x, s),
            &[-t, -2.0, 0.0, 2.0, t],
            1e-14,
        );
        let p = box3_escape(t, rho, rho * rho);
        assert!((p / direct - 1.0).abs() < 1e-12, "{p} vs {direct}");
    }

    #[test]
    fn no_memory_beyond_one_lag_when_the_third_repeats_the_first() {
        // ρ2 = 1 means X3 = X1: the event |X1| <= t, |X3| > t is empty.
        assert_eq!(box3_escape(2.0, 0.3, 1.0), 0.0);
        // ρ1 = 0 and ρ2 = 0: the first two are inside independently of the exit.
        let t = 4.0;
        let q = prob_inside(t, 0.0, 1.0);
        let p = box3_escape(t, 0.0, 0.0);
        assert!((p / (q * q * prob_outside(t, 0.0, 1.0)) - 1.0).abs() < 1e-12);
        // Sanity against the bivariate kernel: ρ2 = ρ1 = 0 is also q·box_escape(t, 0).
        assert!((p / (q * box_escape(t, 0.0)) - 1.0).abs() < 1e-12);
    }
}
