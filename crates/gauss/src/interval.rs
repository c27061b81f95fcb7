//! Probabilities that a normal variable lies outside or inside a symmetric
//! interval: the threshold-decision terms of seed 000 eq. (10) and seed 002
//! eqs. (30)-(31).  Each is computed on its own, never as one minus the other.

use crate::dd::{div_dd, square_dd, two_sum};
use crate::erf::erf_nonnegative_lanes;
use crate::error::GaussError;
use crate::exp::{exp_neg_dd, exp_nonpositive};
use crate::lanes::{F, Real, scalar};
use crate::normal::{FRAC_1_SQRT_2PI, sf_dd_lanes};
use pulp::{Arch, Simd, WithSimd};
use std::f64::consts::FRAC_1_SQRT_2;

/// A standard deviation and its reciprocal (rounded), the divisor of every
/// standardised argument.
#[derive(Clone, Copy)]
struct Scale<S: Simd, const K: usize> {
    sd: F<S, K>,
    inv: F<S, K>,
}

impl<S: Simd, const K: usize> Scale<S, K> {
    #[inline(always)]
    fn new(sd: F<S, K>) -> Self {
        Scale { sd, inv: sd.lit(1.0) / sd }
    }
}

/// `(a + b)/sd` as an unevaluated sum; the low part is kept only where it can
/// matter (|quotient| < 64, beyond which the tail is 0 or 1 anyway), and
/// where the reciprocal cannot serve (sd = ∞ or so small that 1/sd
/// overflows) the quotient is a plain division.
#[inline(always)]
fn standardize<S: Simd, const K: usize>(a: F<S, K>, b: F<S, K>, sd: Scale<S, K>) -> (F<S, K>, F<S, K>) {
    let (d, e) = two_sum(a, b);
    let (q, r) = div_dd(d, e, sd.sd, sd.inv);
    let keep = q.abs().lt(64.0).and(r.is_finite());
    if keep.all() {
        return (q, r);
    }
    (keep.select(q, d / sd.sd), keep.select(r, r.lit(0.0)))
}

/// The cases that do not need the normal law: `Some(outside)`.  Past it,
/// `eps >= 0`, `sd > 0` and neither is NaN, which the lane kernels assume.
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

/// Whether one threshold and one deviation leave every mean to the lane
/// kernels (NaN means are theirs too: NaN out).
#[inline(always)]
fn regular(eps: f64, sd: f64) -> bool {
    eps >= 0.0 && sd > 0.0
}

/// [`prob_outside`] in every lane, for `eps >= 0`, `sd > 0`.
#[inline(always)]
fn outside_lanes<S: Simd, const K: usize>(eps: F<S, K>, mean: F<S, K>, sd: Scale<S, K>) -> F<S, K> {
    let m = mean.abs();
    let (b, bl) = standardize(eps, -m, sd);
    // The far tail Q((eps + m)/sd) is below exp(-2 eps m/sd²) times the near
    // one; past e^-38 < 2^-54 adding it cannot change the rounded sum.
    let far_negligible = (eps.lit(2.0) * eps * m * (sd.inv * sd.inv)).gt(38.0);
    let near = sf_dd_lanes(b, bl);
    let p = if far_negligible.all() {
        near
    } else {
        let (c, cl) = standardize(eps, m, sd);
        near + far_negligible.select(eps.lit(0.0), sf_dd_lanes(c, cl))
    };
    mean.is_nan().select(mean, p)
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

/// ∫₀ʷ exp(-lo·u - u²/2) du for `0 <= lo`, `lo·w + w²/2 <= 0.7`: a 16-point
/// Gauss-Legendre rule, whose error for this entire, slowly varying integrand
/// is far below 1e-17 relative.
#[inline(always)]
fn narrow_integral<S: Simd, const K: usize>(lo: F<S, K>, w: F<S, K>) -> F<S, K> {
    let mut sum = w.lit(0.0);
    for &(x, wt) in &GL16 {
        for u in [w.lit(x) * w, w.lit(1.0 - x) * w] {
            sum = sum + w.lit(wt) * exp_nonpositive(-(lo * u + w.lit(0.5) * u * u));
        }
    }
    sum * w
}

/// [`prob_inside`] in every lane, for `eps >= 0`, `sd > 0`; each branch is
/// evaluated only if some lane takes it.
#[inline(always)]
fn inside_lanes<S: Simd, const K: usize>(eps: F<S, K>, mean: F<S, K>, sd: Scale<S, K>) -> F<S, K> {
    let zero = eps.lit(0.0);
    let m = mean.abs();
    let (b, _) = standardize(eps, -m, sd);
    let straddles = b.gt(0.0);
    let body = if straddles.any() {
        let (a, _) = standardize(-eps, -m, sd);
        let c = eps.lit(FRAC_1_SQRT_2);
        eps.lit(0.5) * (erf_nonnegative_lanes(b * c) + erf_nonnegative_lanes(-a * c))
    } else {
        zero
    };
    let p = if straddles.all() {
        body
    } else {
        // The interval lies in the tail: Q(lo) - Q(hi), or the integral where that would cancel.
        let (lo, lo_l) = standardize(m, -eps, sd);
        // Below Q(40) ≈ 3.7e-350: zero in double precision (and lo² may overflow).
        let vanishes = lo.ge(40.0);
        let w = eps.lit(2.0) * eps * sd.inv;
        let narrow = (lo * w + eps.lit(0.5) * w * w).lt(0.7);
        let live = straddles.not().and(vanishes.not());
        let thin = if live.and(narrow).any() {
            let (s, t) = square_dd(lo, lo_l);
            eps.lit(FRAC_1_SQRT_2PI) * exp_neg_dd(eps.lit(0.5) * s, eps.lit(0.5) * t) * narrow_integral(lo, w)
        } else {
            zero
        };
        let wide = if live.and(narrow.not()).any() {
            let (hi, hi_l) = standardize(m, eps, sd);
            sf_dd_lanes(lo, lo_l) - sf_dd_lanes(hi, hi_l)
        } else {
            zero
        };
        straddles.select(body, vanishes.select(zero, narrow.select(thin, wide)))
    };
    mean.is_nan().select(mean, p)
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
/// (tests/reference.rs, against mpmath at 45 digits).  The same bits as
/// [`prob_outside_batch`] on every processor.
///
/// # Examples
/// ```
/// // A 5-sigma threshold on a zero-mean residual: 5.733e-7.
/// let p = fdcert_gauss::prob_outside(5.0, 0.0, 1.0);
/// assert!((p / 5.733_031_437_583_878e-7 - 1.0).abs() < 1e-14);
/// ```
///
/// [ref: seed000 eq. (10); seed002 eq. (30)]
#[inline]
pub fn prob_outside(eps: f64, mean: f64, sd: f64) -> f64 {
    match degenerate_outside(eps, mean, sd) {
        Some(p) => p,
        None => outside_lanes(scalar(eps), scalar(mean), Scale::new(scalar(sd))).value(),
    }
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
/// near 1e-16 (tests/reference.rs).  The same bits as [`prob_inside_batch`].
///
/// # Examples
/// ```
/// // Most of the mass is inside ±8 sigma; the complement is 1.2e-15.
/// let stay = fdcert_gauss::prob_inside(8.0, 0.0, 1.0);
/// let fire = fdcert_gauss::prob_outside(8.0, 0.0, 1.0);
/// assert!((stay + fire - 1.0).abs() < 1e-16);
/// ```
///
/// [ref: seed000 eq. (10); seed002 eq. (31)]
#[inline]
pub fn prob_inside(eps: f64, mean: f64, sd: f64) -> f64 {
    match degenerate_outside(eps, mean, sd) {
        Some(p) => 1.0 - p,
        None => inside_lanes(scalar(eps), scalar(mean), Scale::new(scalar(sd))).value(),
    }
}

fn check_lengths(what: &'static str, means: &[f64], other: &[f64]) -> Result<(), GaussError> {
    if means.len() == other.len() {
        Ok(())
    } else {
        Err(GaussError::LengthMismatch { what, expected: means.len(), found: other.len() })
    }
}

/// Which probability a slice kernel computes (a const parameter, so that a
/// kernel holds only the code of its own side).
const OUTSIDE: u8 = 0;
const INSIDE: u8 = 1;
/// Outside, and inside as in [`both_sides`].
const BOTH: u8 = 2;

/// Registers evaluated together (see [`F`]): two independent chains.
const PACK: usize = 2;

/// Terms per block of the slice kernels (a multiple of PACK × every lane count).
const BLOCK: usize = 64;

/// The `SIDE` probabilities at means `shift + x[i]`, `x.len() <= BLOCK`, in
/// PACK registers at a time; the last pack is padded with zero means (whose
/// results are not read), so the kernel has one call site.
#[inline(always)]
fn run_block<S: Simd, const SIDE: u8>(s: S, eps: f64, sd: f64, shift: f64, x: &[f64]) -> ([f64; BLOCK], [f64; BLOCK]) {
    let mut means = [0.0; BLOCK];
    for (m, &v) in means.iter_mut().zip(x) {
        *m = shift + v;
    }
    let (mut a, mut b) = ([0.0; BLOCK], [0.0; BLOCK]);
    let registers = x.len().div_ceil(S::F64_LANES * PACK) * PACK;
    let (eps, sd) = (F::splat(s, eps), Scale::new(F::splat(s, sd)));
    let (mh, ah, bh) = (S::as_simd_f64s(&means).0, S::as_mut_simd_f64s(&mut a).0, S::as_mut_simd_f64s(&mut b).0);
    for ((mc, ac), bc) in
        mh[..registers].chunks_exact(PACK).zip(ah.chunks_exact_mut(PACK)).zip(bh.chunks_exact_mut(PACK))
    {
        let m = F(s, <[S::f64s; PACK]>::try_from(mc).expect("chunks of PACK"));
        match SIDE {
            OUTSIDE => ac.copy_from_slice(&outside_lanes(eps, m, sd).1),
            INSIDE => ac.copy_from_slice(&inside_lanes(eps, m, sd).1),
            _ => {
                let (ra, rb) = both_sides(eps, m, sd);
                ac.copy_from_slice(&ra);
                bc.copy_from_slice(&rb);
            }
        }
    }
    (a, b)
}

/// `out[i]` = the `SIDE` probability at `means[i]`, over SIMD registers.
struct Batch<'a, const SIDE: u8> {
    eps: f64,
    sd: f64,
    means: &'a [f64],
    out: &'a mut [f64],
}

impl<const SIDE: u8> WithSimd for Batch<'_, SIDE> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) {
        for (m, o) in self.means.chunks(BLOCK).zip(self.out.chunks_mut(BLOCK)) {
            o.copy_from_slice(&run_block::<S, SIDE>(s, self.eps, self.sd, 0.0, m).0[..m.len()]);
        }
    }
}

fn batch<const SIDE: u8>(eps: f64, means: &[f64], sd: f64, out: &mut [f64]) -> Result<(), GaussError> {
    check_lengths("out", means, out)?;
    if regular(eps, sd) {
        Arch::new().dispatch(Batch::<SIDE> { eps, sd, means, out });
    } else {
        let f = if SIDE == INSIDE { prob_inside } else { prob_outside };
        for (o, &m) in out.iter_mut().zip(means) {
            *o = f(eps, m, sd);
        }
    }
    Ok(())
}

/// [`prob_outside`] for many means that share one threshold and one standard
/// deviation, the inner loop of seed 000's mode-sequence sums: `out[i] =
/// P(|Z_i| > eps)`, `Z_i ~ N(means[i], sd²)`.
///
/// Runs over SIMD registers (AVX2 on x86-64, NEON on aarch64, chosen at run
/// time); the results are bit-identical to the scalar function on every
/// processor.
///
/// # Errors
/// [`GaussError::LengthMismatch`] if `out` and `means` differ in length.
///
/// [ref: seed000 eq. (10); seed002 eq. (30)]
pub fn prob_outside_batch(eps: f64, means: &[f64], sd: f64, out: &mut [f64]) -> Result<(), GaussError> {
    batch::<OUTSIDE>(eps, means, sd, out)
}

/// [`prob_inside`] for many means: `out[i] = P(|Z_i| <= eps)`, over SIMD
/// registers, bit-identical to the scalar function.
///
/// # Errors
/// [`GaussError::LengthMismatch`] if `out` and `means` differ in length.
///
/// [ref: seed000 eq. (10); seed002 eq. (31)]
pub fn prob_inside_batch(eps: f64, means: &[f64], sd: f64, out: &mut [f64]) -> Result<(), GaussError> {
    batch::<INSIDE>(eps, means, sd, out)
}

/// The two weighted sums of [`threshold_sums`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThresholdSums {
    /// Σ_j w_j·P(|Z_j| > ε).
    pub outside: f64,
    /// Σ_j w_j·P(|Z_j| <= ε).
    pub inside: f64,
}

/// Outside and inside in every lane, inside as `1 − outside` where outside
/// is at most 1/2 (no cancellation there) and directly elsewhere.
#[inline(always)]
fn both_sides<S: Simd, const K: usize>(eps: F<S, K>, mean: F<S, K>, sd: Scale<S, K>) -> ([S::f64s; K], [S::f64s; K]) {
    let out = outside_lanes(eps, mean, sd);
    let small = out.le(0.5);
    let inside =
        if small.all() { eps.lit(1.0) - out } else { small.select(eps.lit(1.0) - out, inside_lanes(eps, mean, sd)) };
    (out.1, inside.1)
}

/// The weighted sums over SIMD registers, added in a fixed order.
struct WeightedSums<'a> {
    eps: f64,
    sd: f64,
    shift: f64,
    scale: f64,
    offsets: &'a [f64],
    weights: &'a [f64],
}

impl WithSimd for WeightedSums<'_> {
    type Output = ThresholdSums;

    #[inline(always)]
    fn with_simd<S: Simd>(self, s: S) -> ThresholdSums {
        let (mut acc_out, mut acc_in) = ([0.0f64; 4], [0.0f64; 4]);
        for (g, w) in self.offsets.chunks(BLOCK).zip(self.weights.chunks(BLOCK)) {
            let n = g.len();
            let (outs, ins) = run_block::<S, BOTH>(s, self.eps, self.sd, self.shift, g);
            // Term j goes to accumulator j mod 4, whatever the lane count.
            for ((o4, i4), w4) in outs[..n].chunks(4).zip(ins[..n].chunks(4)).zip(w.chunks(4)) {
                for r in 0..w4.len() {
                    let wj = self.scale * w4[r];
                    acc_out[r] += wj * o4[r];
                    acc_in[r] += wj * i4[r];
                }
            }
        }
        ThresholdSums {
            outside: (acc_out[0] + acc_out[1]) + (acc_out[2] + acc_out[3]),
            inside: (acc_in[0] + acc_in[1]) + (acc_in[2] + acc_in[3]),
        }
    }
}

/// Σ_j scale·w_j·P(|Z_j| > ε) and Σ_j scale·w_j·P(|Z_j| <= ε) for
/// Z_j ~ N(shift + offsets\[j\], sd²): one threshold's share of seed 000's
/// mode-sequence sums (eqs. (10)-(11)) over one fault component's failure
/// times, with `offsets` its responses, `weights` their probabilities and
/// `shift`, `scale` what the other components contribute.
///
/// Each term is [`prob_outside`] at mean `shift + offsets[j]`, and for the
/// inside sum `1 − outside` where `outside <= 1/2` and [`prob_inside`]
/// otherwise, so no term cancels; the weight is `scale·w_j`, rounded.  The
/// terms run over SIMD registers and are added into four partial sums (term j
/// into sum j mod 4) combined as `(s0 + s1) + (s2 + s3)`: the same bits on
/// every processor.
///
/// # Domain and accuracy
/// As [`prob_outside`] for each term; the sums carry the rounding of
/// ordinary summation (at most about n·2^-53 relative for n nonnegative terms).
///
/// # Errors
/// [`GaussError::LengthMismatch`] if `weights` and `offsets` differ in length.
///
/// # Examples
/// ```
/// // Two equally likely failure times whose responses are 0 and 4 sigma.
/// let s = fdcert_gauss::threshold_sums(3.0, 0.0, &[0.0, 4.0], &[0.5, 0.5], 1.0, 1.0).unwrap();
/// let direct = 0.5 * fdcert_gauss::prob_outside(3.0, 0.0, 1.0) + 0.5 * fdcert_gauss::prob_outside(3.0, 4.0, 1.0);
/// assert!((s.outside - direct).abs() < 1e-16);
/// assert!((s.outside + s.inside - 1.0).abs() < 1e-15);
/// ```
///
/// [ref: seed000 eqs. (10)-(11)]
pub fn threshold_sums(
    eps: f64,
    shift: f64,
    offsets: &[f64],
    weights: &[f64],
    scale: f64,
    sd: f64,
) -> Result<ThresholdSums, GaussError> {
    check_lengths("weights", offsets, weights)?;
    let op = WeightedSums { eps, sd, shift, scale, offsets, weights };
    if regular(eps, sd) {
        return Ok(Arch::new().dispatch(op));
    }
    // One threshold and deviation for all terms: the point-mass or NaN answers.
    let (mut outside, mut inside) = (0.0, 0.0);
    for (&g, &w) in offsets.iter().zip(weights) {
        outside += scale * w * prob_outside(eps, shift + g, sd);
        inside += scale * w * prob_inside(eps, shift + g, sd);
    }
    Ok(ThresholdSums { outside, inside })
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
