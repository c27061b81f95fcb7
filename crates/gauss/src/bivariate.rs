//! The standard bivariate normal: upper orthant and square-box probabilities
//! with relative accuracy in the far tails.  They are the per-frame
//! quantities behind the extended Sidak bound of seed 001 eq. (20), where
//! `1 - Q2/Q1 = P(|r_{k+1}| > T | |r_k| <= T)` is often below 1e-15.
//!
//! # Method
//! Each probability is written as one integral of a positive, log-concave
//! integrand (conditioning on X):
//!
//! * `P(X > h, Y > k) = ∫_h^∞ φ(x) Q((k - ρx)/s) dx`,
//! * `P(|X| <= t, Y > t) = ∫_{-t}^{t} φ(x) Q((t - ρx)/s) dx`,
//! * `P(|X| <= t, |Y| <= t) = ∫_{-t}^{t} φ(x) P(|N(ρx, s²)| <= t) dx`,
//!
//! with `s = sqrt(1 - ρ²)` and Q the upper normal tail.  No term is ever
//! subtracted from another, so there is no cancellation however small the
//! answer.  The integrand's mode is found by a safeguarded Newton iteration
//! on its log-derivative; since the log integrand has curvature at least 1
//! everywhere (that of φ), it is below e^-45 of its peak beyond 9.5 of the
//! mode, which bounds the range.  The rest is adaptive Gauss-Kronrod
//! ([`crate::quad`]) with breakpoints at multiples of the local scale.

use crate::dd::{square_dd, two_sum};
use crate::erf::erfcx_rational;
use crate::exp::exp_neg_dd_f64;
use crate::genz::bvnu;
use crate::interval::prob_inside;
use crate::normal::{FRAC_1_SQRT_2PI, SMALL, UNDERFLOW, norm_pdf, norm_sf};
use crate::quad::integrate;
use std::f64::consts::FRAC_1_SQRT_2;

/// sqrt(2/pi).
const SQRT_2_OVER_PI: f64 = 0.797_884_560_802_865_4;
/// Relative tolerance handed to the adaptive rule.  Its |Kronrod - Gauss|
/// estimate overstates the error of the Kronrod result by orders of
/// magnitude, so the delivered error is far smaller (tests/reference.rs).
const REL_TOL: f64 = 1e-12;
/// Beyond this distance from the mode the integrand is below e^-45 of its peak.
const REACH: f64 = 9.5;
/// Genz's method has an absolute error of about 1e-16 (measured: at most
/// 1.2e-16 on the reference cases), so its result is taken where it is at
/// least this large: a relative error below 1e-12 with a margin of 4.
const FAST_PATH_FLOOR: f64 = 1e-3;

/// The inverse Mills ratio φ(y)/Q(y).
#[inline]
fn inv_mills(y: f64) -> f64 {
    if y > SMALL { SQRT_2_OVER_PI / erfcx_rational(y * FRAC_1_SQRT_2) } else { norm_pdf(y) / norm_sf(y) }
}

/// `sqrt(1 - ρ²)` without cancellation near |ρ| = 1.
#[inline]
fn conditional_sd(rho: f64) -> f64 {
    ((1.0 - rho) * (1.0 + rho)).sqrt()
}

/// The integrand φ(x)·Q((k - ρx)/s) on [a, b] (b may be +inf), its mode and
/// the scale of its peak.
struct Conditional {
    k: f64,
    rho: f64,
    s: f64,
}

impl Conditional {
    /// g = (k − ρx)/s with k − ρx formed without cancellation near |ρ| = 1:
    /// there k and ρx nearly cancel, and the rounding of ρx (ε|x|, divided by
    /// a small s) would reach g.  With d = 1 ± ρ (exact for |ρ| >= 1/2),
    /// k − ρx = (k ± x) ∓ d·x, where k ± x is exact wherever it cancels
    /// (Sterbenz) and d·x is small.
    #[inline]
    fn argument(&self, x: f64) -> f64 {
        let numerator = if self.rho <= -0.5 {
            (self.k + x) - (1.0 + self.rho) * x
        } else if self.rho >= 0.5 {
            (self.k - x) + (1.0 - self.rho) * x
        } else {
            self.k - self.rho * x
        };
        numerator / self.s
    }

    /// φ(x)·Q(g), g = (k - ρx)/s.  Where Q(g) = exp(-g²/2)·erfcx(g/√2)/2,
    /// the two Gaussian factors share one exponential of (x² + g²)/2, formed
    /// exactly as an unevaluated sum.
    #[inline]
    fn value(&self, x: f64) -> f64 {
        let g = self.argument(x);
        if g <= SMALL || x.abs() > UNDERFLOW || g > UNDERFLOW {
            return norm_pdf(x) * norm_sf(g);
        }
        let (sx, tx) = square_dd(x, 0.0);
        let (sg, tg) = square_dd(g, 0.0);
        let (s, e) = two_sum(sx, sg);
        FRAC_1_SQRT_2PI * 0.5 * exp_neg_dd_f64(0.5 * s, 0.5 * (e + tx + tg)) * erfcx_rational(g * FRAC_1_SQRT_2)
    }

    /// First derivative of the log integrand and minus its second.
    #[inline]
    fn log_slope_curvature(&self, x: f64) -> (f64, f64) {
        let g = self.argument(x);
        let m = inv_mills(g);
        let r = self.rho / self.s;
        (-x + r * m, 1.0 + r * r * m * (m - g))
    }

    /// The mode on [a, b], the scale of the peak there, and how far the
    /// integrand reaches on each side.
    fn peak(&self, a: f64, b: f64) -> Peak {
        let (da, ca) = self.log_slope_curvature(a);
        if da <= 0.0 {
            return Peak::at_end(a, ca, -da, false);
        }
        if b.is_finite() {
            let (db, cb) = self.log_slope_curvature(b);
            if db >= 0.0 {
                return Peak::at_end(b, cb, db, true);
            }
        }
        // f' < 0 beyond `hi`: for ρ > 0 because the inverse Mills ratio falls
        // as x grows, for ρ <= 0 because the second term is never positive.
        let mut lo = a;
        let mut hi = if b.is_finite() {
            b
        } else if self.rho > 0.0 {
            a.max(0.0).max(self.rho / self.s * inv_mills((self.k - self.rho * a) / self.s)) + 1.0
        } else {
            a.max(0.0) + 1.0
        };
        let centre = if self.k > 0.0 { self.rho * self.k } else { 0.0 };
        let mut x = centre.clamp(lo, hi);
        let mut scale = 1.0;
        for _ in 0..100 {
            let (d, c) = self.log_slope_curvature(x);
            scale = 1.0 / c.sqrt();
            if d > 0.0 {
                lo = x;
            } else {
                hi = x;
            }
            let mut next = x + d / c;
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            let step = (next - x).abs();
            x = next;
            if step < 1e-3 * scale || hi - lo < 1e-3 * scale {
                break;
            }
        }
        Peak { at: x, scale, reach_left: REACH, reach_right: REACH }
    }

    /// ∫_a^b of the integrand.
    fn integral(&self, a: f64, b: f64) -> f64 {
        let peak = self.peak(a, b);
        // Q(g(x)) turns from ~1 to a Gaussian decay where g = 0, over a width
        // of a few s/|ρ|: a feature the peak's scale need not see.  Breaks at
        // 2 and 8 widths either side, so that no panel of the adaptive rule
        // holds the feature's tail unseen between its nodes (with |ρ| near 1
        // the width is ~1e-3 and a panel ~1 long: 2.5e-8 was lost so).
        let step = self.k / self.rho;
        let width = self.s / self.rho.abs();
        let extra = [step - 8.0 * width, step - 2.0 * width, step, step + 2.0 * width, step + 8.0 * width];
        let (pts, n) = peak.breakpoints(a, b, &extra);
        integrate(|x| self.value(x), &pts[..n], REL_TOL)
    }
}

/// Where a log-concave integrand peaks, how wide the peak is, and how far
/// from it the integrand stays above e^-45 of the peak.
struct Peak {
    at: f64,
    scale: f64,
    reach_left: f64,
    reach_right: f64,
}

impl Peak {
    /// A peak at an end of the interval, where the log integrand falls with
    /// slope `slope` (>= 0) and curvature `curvature` into the interval.
    /// With curvature >= 1 everywhere, the log integrand at distance u is
    /// below `-slope·u - u²/2`, which reaches -45 at `sqrt(slope² + 90) - slope`.
    fn at_end(at: f64, curvature: f64, slope: f64, right_end: bool) -> Peak {
        let scale = (1.0 / curvature.sqrt()).min(1.0 / slope);
        let reach = (slope * slope + 2.0 * 45.0).sqrt() - slope;
        let (reach_left, reach_right) = if right_end { (reach, 0.0) } else { (0.0, reach) };
        Peak { at, scale, reach_left, reach_right }
    }

    /// Sorted break points inside `[max(a, at - reach_left), min(b, at +
    /// reach_right)]`: the ends, the peak, two and eight scales either side
    /// of it, and the `extra` ones.
    fn breakpoints(&self, a: f64, b: f64, extra: &[f64]) -> ([f64; 16], usize) {
        let lo = a.max(self.at - self.reach_left);
        let hi = b.min(self.at + self.reach_right);
        let mut pts = [0.0; 16];
        let mut n = 0;
        let mut push = |p: f64| {
            if p > lo && p < hi && n < 14 {
                pts[n] = p;
                n += 1;
            }
        };
        push(self.at);
        for m in [2.0, 8.0] {
            push(self.at - m * self.scale);
            push(self.at + m * self.scale);
        }
        for &p in extra {
            push(p);
        }
        pts[n] = lo;
        pts[n + 1] = hi;
        n += 2;
        pts[..n].sort_unstable_by(f64::total_cmp);
        (pts, n)
    }
}

/// P(X > h, Y > k) for the standard bivariate normal with correlation ρ.
///
/// # Formula
/// Where the answer is at least 1e-3, Genz's (2004) Drezner-Wesolowsky
/// rule, whose absolute error of ~1e-16 is then small in relative terms;
/// below, `∫_h^∞ φ(x) Q((k - ρx)/sqrt(1-ρ²)) dx`, integrated over the
/// variable with the larger threshold (see the module docs).  Exact limits: ρ = 0 gives
/// `Q(h)Q(k)`; ρ = 1 gives `Q(max(h, k))`; ρ = -1 gives
/// `P(h < X < -k)` (0 if h >= -k); an infinite h or k the marginal or 0.
///
/// # Domain
/// Any h, k; |ρ| <= 1.  NaN in, or |ρ| > 1, gives NaN.
///
/// # Accuracy
/// Relative error below 1e-12 wherever the true value is at least 1e-300,
/// for |h|, |k| <= 38 and |ρ| <= 0.999999 (tests/reference.rs, against two
/// independent mpmath integrations at 45 digits).
///
/// # Examples
/// ```
/// // P(X > 0, Y > 0) = 1/4 + asin(ρ)/(2π).
/// let p = fdcert_gauss::bvn_upper(0.0, 0.0, 0.5);
/// assert!((p - (0.25 + 0.5f64.asin() / std::f64::consts::TAU)).abs() < 1e-15);
/// ```
pub fn bvn_upper(h: f64, k: f64, rho: f64) -> f64 {
    if h.is_nan() || k.is_nan() || rho.is_nan() || rho.abs() > 1.0 {
        return f64::NAN;
    }
    let (h, k) = if h >= k { (h, k) } else { (k, h) };
    if h == f64::INFINITY {
        return 0.0;
    }
    if k == f64::NEG_INFINITY {
        return norm_sf(h);
    }
    if rho == 0.0 {
        return norm_sf(h) * norm_sf(k);
    }
    if rho == 1.0 {
        return norm_sf(h);
    }
    if rho == -1.0 {
        // P(h < X < -k): an interval of half-width w about c.
        return if h >= -k { 0.0 } else { prob_inside(0.5 * (-k - h), 0.5 * (h - k), 1.0) };
    }
    let fast = bvnu(h, k, rho);
    if fast >= FAST_PATH_FLOOR {
        return fast.clamp(0.0, 1.0);
    }
    Conditional { k, rho, s: conditional_sd(rho) }.integral(h, f64::INFINITY).min(1.0)
}

/// P(|X| <= t, |Y| > t): the chance that a residual inside the threshold band
/// at one frame leaves it at the next, for a stationary Gaussian residual
/// standardised to unit variance with lag-one correlation ρ.
/// `box_escape(T/√β0, β1/β0)/Q1` is `1 - Q2/Q1` of seed 001 eq. (20).
///
/// # Formula
/// `2 ∫_{-t}^{t} φ(x) Q((t - |ρ|x)/sqrt(1-ρ²)) dx`; the value depends on |ρ| only.
/// Where it is at least 4e-3, `2 (P(X > -t, Y > t) - P(X > t, Y > t))` from
/// Genz's rule instead (two absolute errors of ~1e-16, no worse than 1e-13
/// relative there).
/// Exact limits: 0 for t <= 0, t = inf, or |ρ| = 1.
///
/// # Accuracy
/// Relative error below 1e-12 wherever the value is at least 1e-300, for
/// 0 < t <= 38 and |ρ| <= 0.999999 (tests/reference.rs).
///
/// # Examples
/// ```
/// let e = fdcert_gauss::box_escape(2.0, 0.0);
/// let (inside, outside) = (fdcert_gauss::prob_inside(2.0, 0.0, 1.0), fdcert_gauss::prob_outside(2.0, 0.0, 1.0));
/// assert!((e / (inside * outside) - 1.0).abs() < 1e-13);
/// ```
pub fn box_escape(t: f64, rho: f64) -> f64 {
    if t.is_nan() || rho.is_nan() || rho.abs() > 1.0 {
        return f64::NAN;
    }
    let rho = rho.abs();
    if t <= 0.0 || t == f64::INFINITY || rho == 1.0 {
        return 0.0;
    }
    let fast = 2.0 * (bvnu(-t, t, rho) - bvnu(t, t, rho));
    if fast >= 4.0 * FAST_PATH_FLOOR {
        return fast.clamp(0.0, 1.0);
    }
    (2.0 * Conditional { k: t, rho, s: conditional_sd(rho) }.integral(-t, t)).min(1.0)
}

/// P(|X| <= t, |Y| <= t): both of two consecutive standardised residuals
/// inside the band; `Q2` of seed 001 eq. (20) at `t = T/√β0, ρ = β1/β0`.
///
/// # Formula
/// `2 ∫_0^t φ(x) P(|N(|ρ|x, 1-ρ²)| <= t) dx` (the integrand is even), with the
/// inner probability from [`prob_inside`]; where the value is at least 4e-3,
/// `P(|X| <= t) - box_escape(t, ρ)` from Genz's rule instead.  Exact limits: 0 for t <= 0;
/// `P(|X| <= t)` for |ρ| = 1; 1 for t = inf.
///
/// # Accuracy
/// Relative error below 1e-12 wherever the value is at least 1e-300, for
/// 0 < t <= 38 and |ρ| <= 0.999999; `box_stay + box_escape = prob_inside(t, 0, 1)`
/// to rounding (tests/properties.rs).
///
/// # Examples
/// ```
/// let q2 = fdcert_gauss::box_stay(2.0, 0.0);
/// let q1 = fdcert_gauss::prob_inside(2.0, 0.0, 1.0);
/// assert!((q2 / (q1 * q1) - 1.0).abs() < 1e-13);
/// ```
pub fn box_stay(t: f64, rho: f64) -> f64 {
    if t.is_nan() || rho.is_nan() || rho.abs() > 1.0 {
        return f64::NAN;
    }
    let rho = rho.abs();
    if t <= 0.0 {
        return 0.0;
    }
    if t == f64::INFINITY {
        return 1.0;
    }
    if rho == 1.0 {
        return prob_inside(t, 0.0, 1.0);
    }
    let fast = prob_inside(t, 0.0, 1.0) - 2.0 * (bvnu(-t, t, rho) - bvnu(t, t, rho));
    if fast >= 4.0 * FAST_PATH_FLOOR {
        return fast.clamp(0.0, 1.0);
    }
    let s = conditional_sd(rho);
    // The inner probability falls from ~1 to ~0 where ρx crosses t, over a
    // width of a few s/ρ: break there too.
    let mut edges = [0.0; 3];
    for (e, j) in edges.iter_mut().zip([0.0, 2.0, 8.0]) {
        *e = (t - j * s) / rho;
    }
    let peak = Peak { at: 0.0, scale: 1.0f64.min(t), reach_left: 0.0, reach_right: REACH };
    let (pts, n) = peak.breakpoints(0.0, t, &edges);
    (2.0 * integrate(|x| norm_pdf(x) * prob_inside(t, rho * x, s), &pts[..n], REL_TOL)).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_and_nan() {
        assert!(bvn_upper(f64::NAN, 0.0, 0.0).is_nan());
        assert!(bvn_upper(0.0, 0.0, 1.5).is_nan());
        assert_eq!(bvn_upper(1.0, 2.0, 1.0), norm_sf(2.0));
        assert_eq!(bvn_upper(1.0, 2.0, -1.0), 0.0);
        assert_eq!(bvn_upper(f64::INFINITY, 0.0, 0.3), 0.0);
        assert_eq!(bvn_upper(f64::NEG_INFINITY, 1.5, 0.3), norm_sf(1.5));
        assert_eq!(box_escape(0.0, 0.5), 0.0);
        assert_eq!(box_escape(2.0, 1.0), 0.0);
        assert_eq!(box_stay(2.0, -1.0), prob_inside(2.0, 0.0, 1.0));
        assert_eq!(box_stay(f64::INFINITY, 0.3), 1.0);
        assert!(box_stay(1.0, f64::NAN).is_nan());
    }

    #[test]
    fn rho_minus_one_is_the_interval_probability() {
        // X > -1 and -X > -1: P(-1 < X < 1).
        let p = bvn_upper(-1.0, -1.0, -1.0);
        assert!((p - prob_inside(1.0, 0.0, 1.0)).abs() < 1e-16);
        let q = bvn_upper(-1.0, -1.0, -0.999_999_999);
        assert!((q / p - 1.0).abs() < 1e-4, "{q} vs {p}");
    }
}
