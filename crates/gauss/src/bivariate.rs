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
//! on its log-derivative.
//!
//! The first two are integrated by a fixed rule, with no error estimate and
//! no refinement: 10-point Gauss–Legendre panels marched outward from the
//! mode, each as long as the log integrand may fall by a bounded amount
//! (from its slope and largest curvature on the panel), short across Q's
//! turn from 1 to its tail, and stopped where the rest is provably below
//! 1e-17 of the sum (`Conditional::integral_with`).  Its nodes are placed by
//! their exact offset from the panel's start and evaluated over SIMD lanes.
//! The third, whose integrand is not of that form, is adaptive Gauss-Kronrod
//! ([`crate::quad`]) with breakpoints at multiples of the local scale; since
//! the log integrand has curvature at least 1 everywhere (that of φ), it is
//! below e^-45 of its peak beyond 9.5 of the mode, which bounds the range.

use crate::dd::{square_dd, two_sum};
use crate::erf::{erfcx_lanes, erfcx_rational};
use crate::exp::exp_neg_dd;
use crate::genz::bvnu;
use crate::interval::prob_inside;
use crate::lanes::{F, Real, scalar};
use crate::normal::{FRAC_1_SQRT_2PI, SMALL, UNDERFLOW, norm_pdf, norm_sf, sf_dd_lanes};
use crate::quad::integrate;
use pulp::{Arch, Simd, WithSimd};
use std::f64::consts::FRAC_1_SQRT_2;

/// sqrt(2/pi).
const SQRT_2_OVER_PI: f64 = 0.797_884_560_802_865_4;
/// Relative tolerance handed to the adaptive rule of [`box_stay`].  Its
/// |Kronrod - Gauss| estimate overstates the error of the Kronrod result by
/// orders of magnitude, so the delivered error is far smaller
/// (tests/reference.rs).
const REL_TOL: f64 = 1e-12;
/// The 10-point Gauss–Legendre rule on [-1, 1], negative half: (node, weight)
/// (testdata/gen/quadrature.py).
const GL10: [(f64, f64); 5] = [
    (-0.973_906_528_517_171_7, 0.066_671_344_308_688_14),
    (-0.865_063_366_688_984_5, 0.149_451_349_150_580_6),
    (-0.679_409_568_299_024_4, 0.219_086_362_515_982_04),
    (-0.433_395_394_129_247_2, 0.269_266_719_309_996_35),
    (-0.148_874_338_981_631_22, 0.295_524_224_714_752_87),
];
/// How far the log integrand may fall across the first panel of a side; each
/// later panel may fall this much plus the fall already behind it.
const FIRST_DROP: f64 = 3.0;
/// Across Q's turn from 1 to its Gaussian tail, −9 < g < 6, a panel spans at
/// most this many widths s/|ρ| (2 in g).  Q(g) = 1 − Φ(g) is a smooth tail
/// only for g < −9, where Φ(g) < 1e-19: at g = −6, Φ = 1e-9 still varies
/// over a fraction of a width, and one long panel from there lost 7e-12.
const KNEE_PANEL: f64 = 2.0;
const KNEE_FROM: f64 = -9.0;
const KNEE_TO: f64 = 6.0;
/// A side needs far fewer panels (the bench's tail inputs take about four per
/// call: 46 integrand values, 11 per panel); the cap only stops a loop that a
/// NaN could otherwise keep going.
const MAX_PANELS: usize = 200;
/// √(π/2) = ∫_0^∞ exp(−v²/2) dv.
const SQRT_HALF_PI: f64 = 1.253_314_137_315_500_3;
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
    /// k − ρx, formed without cancellation near |ρ| = 1: there k and ρx
    /// nearly cancel, and the rounding of ρx (ε|x|, divided by a small s)
    /// would reach g.  With d = 1 ± ρ (exact for |ρ| >= 1/2),
    /// k − ρx = (k ± x) ∓ d·x, where k ± x is exact wherever it cancels
    /// (Sterbenz) and d·x is small.
    #[inline]
    fn numerator(&self, x: f64) -> f64 {
        if self.rho <= -0.5 {
            (self.k + x) - (1.0 + self.rho) * x
        } else if self.rho >= 0.5 {
            (self.k - x) + (1.0 - self.rho) * x
        } else {
            self.k - self.rho * x
        }
    }

    /// g = (k − ρx)/s, the argument of Q.
    #[inline]
    fn argument(&self, x: f64) -> f64 {
        self.numerator(x) / self.s
    }

    /// φ(x)·Q(g) in every lane, at x = `anchor + u`, given `numerator = k − ρ·anchor`.
    ///
    /// The node is never rounded to a double: x is carried as the exact sum
    /// anchor + u and g as (numerator − ρu)/s.  Rounding x to the ulp of the
    /// anchor (2e-15 at 17) would move an integrand of log-slope 1e3 … 2e4
    /// (ρ near −1, g of 20 or more) by 2e-12 … 4e-11 relative.  Where
    /// Q(g) = exp(-g²/2)·erfcx(g/√2)/2, the two Gaussian factors share one
    /// exponential of (x² + g²)/2, formed exactly as an unevaluated sum;
    /// elsewhere (g <= 0.66, or Q(g) below the subnormals) φ(x)·Q(g).
    #[inline(always)]
    fn value_lanes<S: Simd, const K: usize>(&self, anchor: f64, numerator: f64, u: F<S, K>) -> F<S, K> {
        let (xh, xl) = two_sum(u.lit(anchor), u);
        let g = (u.lit(numerator) - u.lit(self.rho) * u) / u.lit(self.s);
        let (sx, tx) = square_dd(xh, xl);
        let joint = g.gt(SMALL).and(g.le(UNDERFLOW));
        let product = if joint.any() {
            let (sg, tg) = square_dd(g, g.lit(0.0));
            let (s, e) = two_sum(sx, sg);
            let half = u.lit(0.5);
            u.lit(FRAC_1_SQRT_2PI * 0.5)
                * exp_neg_dd(half * s, half * (e + tx + tg))
                * erfcx_lanes(g * u.lit(FRAC_1_SQRT_2))
        } else {
            g
        };
        if joint.all() {
            return product;
        }
        let half = u.lit(0.5);
        let apart = u.lit(FRAC_1_SQRT_2PI) * exp_neg_dd(half * sx, half * tx) * sf_dd_lanes(g, g.lit(0.0));
        joint.select(product, apart)
    }

    /// φ(x)·Q((k − ρx)/s).
    #[inline]
    fn value(&self, x: f64) -> f64 {
        self.value_lanes(x, self.numerator(x), scalar(0.0)).value()
    }

    /// First derivative of the log integrand and minus its second (the
    /// curvature, in [1, 1 + ρ²/s²] and monotone in x, because the inverse
    /// Mills ratio m has 0 < m' < 1 and m'' > 0).
    #[inline]
    fn log_slope_curvature(&self, x: f64) -> (f64, f64) {
        let g = self.argument(x);
        let m = inv_mills(g);
        let r = self.rho / self.s;
        (-x + r * m, 1.0 + r * r * m * (m - g))
    }

    /// The mode of the integrand on [a, b] (an end if it is monotone there).
    fn mode(&self, a: f64, b: f64) -> f64 {
        if self.log_slope_curvature(a).0 <= 0.0 {
            return a;
        }
        if b.is_finite() && self.log_slope_curvature(b).0 >= 0.0 {
            return b;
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
        for _ in 0..100 {
            let (d, c) = self.log_slope_curvature(x);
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
            if step * c.sqrt() < 1e-3 || (hi - lo) * c.sqrt() < 1e-3 {
                break;
            }
        }
        x
    }

    /// ∫ of the integrand over one panel [from, to] (either order) by the
    /// 10-point Gauss–Legendre rule, each node placed by its offset from
    /// `from`; the nodes are evaluated over SIMD lanes, and summed in one
    /// fixed order whatever the lane count.
    #[inline(always)]
    fn panel<S: Simd>(&self, simd: S, from: f64, to: f64) -> f64 {
        let numerator = self.numerator(from);
        let half = 0.5 * (to - from);
        let mut offsets = [0.0; 16];
        for (pair, &(t, _)) in offsets.chunks_exact_mut(2).zip(&GL10) {
            pair[0] = half * (1.0 + t);
            pair[1] = half * (1.0 - t);
        }
        let mut values = [0.0; 16];
        let registers = (2 * GL10.len()).div_ceil(S::F64_LANES);
        let (nodes, out) = (S::as_simd_f64s(&offsets).0, S::as_mut_simd_f64s(&mut values).0);
        for (u, v) in nodes[..registers].iter().zip(out.iter_mut()) {
            *v = self.value_lanes(from, numerator, F(simd, [*u])).1[0];
        }
        let mut sum = 0.0;
        for (pair, &(_, w)) in values.chunks_exact(2).zip(&GL10) {
            sum += w * (pair[0] + pair[1]);
        }
        sum * half.abs()
    }

    /// ∫_a^b of the integrand (b may be +inf) by a fixed rule: panels marched
    /// outward from the mode, each as long as the log integrand may fall by
    /// `FIRST_DROP` plus the fall already behind it, by the quadratic model
    /// with the panel's largest curvature (at one of its ends, the curvature
    /// being monotone) — so each holds a smooth piece whose log falls by a
    /// bounded amount: the 10-point rule's relative error is 1.5e-14 on
    /// exp(−3t²) over [0, 1], the first panel from an interior mode, and 1e-15
    /// on exp(−Dt) for D <= 6, a later panel, whose weight in the sum is at
    /// most e^-3 — and no longer than two widths s/|ρ| across Q's turn from 1
    /// to its Gaussian tail ([`KNEE_FROM`]), where the curvature changes by a
    /// factor of up to 1 + ρ²/s² within a few widths.  A side ends at the interval's end, or
    /// where the rest is provably below 1e-17 of the sum: beyond a point x
    /// where the log integrand falls at rate λ, concavity and curvature >= 1
    /// give f(x + v) <= f(x)·exp(−λv − v²/2), so the rest is at most
    /// f(x)·min(1/λ, √(π/2)).
    #[inline(always)]
    fn integral_with<S: Simd>(&self, simd: S, a: f64, b: f64) -> f64 {
        let mode = self.mode(a, b);
        let top = self.value(mode);
        let knee = KNEE_PANEL * self.s / self.rho.abs();
        let mut sum = 0.0;
        for dir in [1.0, -1.0] {
            let end = if dir > 0.0 { b } else { a };
            if (end - mode) * dir <= 0.0 {
                continue;
            }
            let mut x = mode;
            let (mut slope, mut curvature) = self.log_slope_curvature(x);
            let mut fallen = 0.0;
            for _ in 0..MAX_PANELS {
                let fall = (-slope * dir).max(0.0);
                let drop = FIRST_DROP + fallen;
                let length = |c: f64| 2.0 * drop / ((fall * fall + 2.0 * c * drop).sqrt() + fall);
                let mut len = length(curvature);
                if (x + dir * len - end) * dir < 0.0 {
                    let far = self.log_slope_curvature(x + dir * len).1;
                    if far > curvature {
                        len = length(far);
                    }
                }
                if len > knee {
                    let (g0, g1) = (self.argument(x), self.argument(x + dir * len));
                    if g0.min(g1) < KNEE_TO && g0.max(g1) > KNEE_FROM {
                        len = knee;
                    }
                }
                let next = if (x + dir * len - end) * dir >= 0.0 { end } else { x + dir * len };
                sum += self.panel(simd, x, next);
                if next == end {
                    break;
                }
                let edge = self.value(next);
                (slope, curvature) = self.log_slope_curvature(next);
                let rest = edge * (1.0 / (-slope * dir).max(0.0)).min(SQRT_HALF_PI);
                if rest.is_nan() || rest <= 1e-17 * sum {
                    break;
                }
                fallen = (top / edge).ln().max(0.0);
                x = next;
            }
        }
        sum
    }

    /// [`Self::integral_with`] at the widest SIMD level the processor has.
    fn integral(&self, a: f64, b: f64) -> f64 {
        Arch::new().dispatch(Integral { of: self, a, b })
    }
}

/// ∫_a^b of a conditional integrand, for [`Arch::dispatch`].
struct Integral<'a> {
    of: &'a Conditional,
    a: f64,
    b: f64,
}

impl WithSimd for Integral<'_> {
    type Output = f64;

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) -> f64 {
        self.of.integral_with(simd, self.a, self.b)
    }
}

/// Where a log-concave integrand peaks, how wide the peak is, and how far
/// from it the integrand stays above e^-45 of the peak (for [`box_stay`]'s
/// adaptive integral).
struct Peak {
    at: f64,
    scale: f64,
    reach_left: f64,
    reach_right: f64,
}

impl Peak {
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
///
/// [ref: support]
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
    // P(X > h, Y > k) <= Q(h): below the floor, Genz's rule need not be tried.
    if norm_sf(h) >= FAST_PATH_FLOOR {
        let fast = bvnu(h, k, rho);
        if fast >= FAST_PATH_FLOOR {
            return fast.clamp(0.0, 1.0);
        }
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
///
/// [ref: seed001 eq. (20)]
pub fn box_escape(t: f64, rho: f64) -> f64 {
    if t.is_nan() || rho.is_nan() || rho.abs() > 1.0 {
        return f64::NAN;
    }
    let rho = rho.abs();
    if t <= 0.0 || t == f64::INFINITY || rho == 1.0 {
        return 0.0;
    }
    // The value is at most 2·P(Y > t): below the floor, Genz's rule need not be tried.
    if 2.0 * norm_sf(t) >= 4.0 * FAST_PATH_FLOOR {
        let fast = 2.0 * (bvnu(-t, t, rho) - bvnu(t, t, rho));
        if fast >= 4.0 * FAST_PATH_FLOOR {
            return fast.clamp(0.0, 1.0);
        }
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
///
/// [ref: seed001 eq. (20)]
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
    fn every_simd_level_gives_the_scalar_bits() {
        // Ends, interior modes, Q's turn near the mode, steep lower limits.
        let cases =
            [(5.0, 4.0, 0.5), (7.7, 7.7, 0.99), (37.0, 37.0, 0.999999), (17.75, -17.06, -0.99963), (9.0, 2.0, -0.9)];
        for (h, k, rho) in cases {
            let c = Conditional { k, rho, s: conditional_sd(rho) };
            let scalar = c.integral_with(pulp::Scalar::new(), h, f64::INFINITY);
            assert_eq!(c.integral(h, f64::INFINITY).to_bits(), scalar.to_bits(), "h = {h}, k = {k}, rho = {rho}");
            assert!(scalar > 0.0);
        }
        for (t, rho) in [(5.0, 0.9), (9.0, 0.999), (30.0, 0.5), (1.0, 0.999999)] {
            let c = Conditional { k: t, rho, s: conditional_sd(rho) };
            let scalar = c.integral_with(pulp::Scalar::new(), -t, t);
            assert_eq!(c.integral(-t, t).to_bits(), scalar.to_bits(), "t = {t}, rho = {rho}");
        }
    }

    #[test]
    fn a_panel_integrates_polynomials_of_degree_19_exactly() {
        // The rule as a panel applies it: offsets (1 ± t)/2 on [0, 1].
        for j in 0..=19 {
            let mut sum = 0.0;
            for &(t, w) in &GL10 {
                let (a, b): (f64, f64) = (0.5 * (1.0 + t), 0.5 * (1.0 - t));
                sum += 0.5 * w * (a.powi(j) + b.powi(j));
            }
            assert!((sum - 1.0 / f64::from(j + 1)).abs() < 1e-15, "degree {j}: {sum}");
        }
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
