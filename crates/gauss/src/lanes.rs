//! Arithmetic written once for one `f64` and for a register of SIMD lanes.
//!
//! The tail kernels are written against [`Real`] (plain `+ − × ÷` and
//! constants) and, where they branch, against [`F`]`<S, K>`, K registers of
//! the `pulp` SIMD level `S`, whose branches are masks and blends.  A scalar
//! call runs the same code with `S = pulp::Scalar` and K = 1 (one lane), a
//! slice call with the widest level the processor has (AVX2 on x86-64, NEON
//! on aarch64, picked at run time).  Only correctly rounded IEEE operations are
//! used — no fused multiply-add, no approximate reciprocal — so every level
//! returns the same bits for the same input.

use pulp::Simd;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// What the error-free transformations and the polynomial evaluations need:
/// correctly rounded arithmetic and constants of the operand's own kind.
pub(crate) trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// The constant `c`, in every lane.
    fn lit(self, c: f64) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn lit(self, c: f64) -> f64 {
        c
    }
}

/// 1.5·2^52: adding it to a float below 2^51 in magnitude rounds it to an
/// integer, held in the sum's low mantissa bits.
pub(crate) const ROUNDING_SHIFTER: f64 = 6_755_399_441_055_744.0;

/// The polynomial Σ c[i]·x^i by Estrin's scheme: pairs `c[2i] + c[2i+1]·x`,
/// then pairs of those with x², x⁴, …  Its dependency chain is about
/// log2(N) multiply-adds long instead of Horner's N, which is what limits a
/// SIMD tail kernel; for the nonnegative coefficients and arguments it is
/// used with, no term cancels and the result is as accurate as Horner's.
#[inline(always)]
pub(crate) fn estrin<T: Real, const N: usize>(x: T, c: &[f64; N]) -> T {
    let mut terms = [x; N];
    let mut n = N.div_ceil(2);
    for (i, t) in terms.iter_mut().enumerate().take(n) {
        *t = if 2 * i + 1 < N { x.lit(c[2 * i]) + x.lit(c[2 * i + 1]) * x } else { x.lit(c[2 * i]) };
    }
    let mut power = x * x;
    while n > 1 {
        let half = n.div_ceil(2);
        for i in 0..half {
            terms[i] = if 2 * i + 1 < n { terms[2 * i] + terms[2 * i + 1] * power } else { terms[2 * i] };
        }
        n = half;
        power = power * power;
    }
    terms[0]
}

/// Lanewise comparison of `F` lanes with a constant.
macro_rules! compare {
    ($x:expr, $c:expr, $op:ident) => {{
        let x = $x;
        let (s, c) = (x.0, x.0.splat_f64s($c));
        let mut r = [s.equal_f64s(c, c); K];
        for (m, &v) in r.iter_mut().zip(&x.1) {
            *m = s.$op(v, c);
        }
        M(s, r)
    }};
}

/// The f64 lanes of `K` registers of SIMD level `S`, operated on together:
/// K independent dependency chains keep the floating-point units busy where
/// one register's chain (exp, rationals) would leave them waiting.
#[derive(Clone, Copy)]
pub(crate) struct F<S: Simd, const K: usize>(pub S, pub [S::f64s; K]);

/// A lane mask of `K` registers of SIMD level `S` (the result of a comparison).
#[derive(Clone, Copy)]
pub(crate) struct M<S: Simd, const K: usize>(S, [S::m64s; K]);

impl<S: Simd, const K: usize> F<S, K> {
    #[inline(always)]
    pub(crate) fn splat(s: S, x: f64) -> Self {
        F(s, [s.splat_f64s(x); K])
    }

    #[inline(always)]
    pub(crate) fn abs(self) -> Self {
        let mut r = self.1;
        for x in &mut r {
            *x = self.0.abs_f64s(*x);
        }
        F(self.0, r)
    }

    #[inline(always)]
    pub(crate) fn lt(self, c: f64) -> M<S, K> {
        compare!(self, c, less_than_f64s)
    }

    #[inline(always)]
    pub(crate) fn le(self, c: f64) -> M<S, K> {
        compare!(self, c, less_than_or_equal_f64s)
    }

    #[inline(always)]
    pub(crate) fn gt(self, c: f64) -> M<S, K> {
        compare!(self, c, greater_than_f64s)
    }

    #[inline(always)]
    pub(crate) fn ge(self, c: f64) -> M<S, K> {
        compare!(self, c, greater_than_or_equal_f64s)
    }

    /// Lanes that are NaN.
    #[inline(always)]
    pub(crate) fn is_nan(self) -> M<S, K> {
        let s = self.0;
        let mut r = [s.equal_f64s(self.1[0], self.1[0]); K];
        for (m, &x) in r.iter_mut().zip(&self.1) {
            *m = s.not_m64s(s.equal_f64s(x, x));
        }
        M(s, r)
    }

    /// Lanes that are finite (`x − x` is 0 exactly for finite x, NaN otherwise).
    #[inline(always)]
    pub(crate) fn is_finite(self) -> M<S, K> {
        #[allow(clippy::eq_op)] // x − x is the finiteness test
        let difference = self - self;
        compare!(difference, 0.0, equal_f64s)
    }

    /// The integer-valued lanes `n` in [-1022, 1023] as the powers 2^n, exactly.
    #[inline(always)]
    pub(crate) fn exp2_integer(self) -> Self {
        // n + 1023 + 1.5·2^52 holds n + 1023 in its low mantissa bits; shifted to
        // the exponent field (× 2^52 as an integer) it is the bit pattern of 2^n.
        let s = self.0;
        let mut r = (self + self.lit(1023.0 + ROUNDING_SHIFTER)).1;
        for x in &mut r {
            let exponent = s.sub_u64s(s.transmute_u64s_f64s(*x), s.splat_u64s(ROUNDING_SHIFTER.to_bits()));
            *x = s.transmute_f64s_u64s(s.mul_u64s(exponent, s.splat_u64s(1 << 52)));
        }
        F(s, r)
    }
}

impl<S: Simd, const K: usize> M<S, K> {
    /// Whether any lane is set.
    #[inline(always)]
    pub(crate) fn any(self) -> bool {
        let s = self.0;
        let mut m = self.1[0];
        for &x in &self.1[1..] {
            m = s.or_m64s(m, x);
        }
        s.first_true_m64s(m) < S::F64_LANES
    }

    /// Whether every lane is set.
    #[inline(always)]
    pub(crate) fn all(self) -> bool {
        !self.not().any()
    }

    #[inline(always)]
    pub(crate) fn not(self) -> Self {
        let mut r = self.1;
        for m in &mut r {
            *m = self.0.not_m64s(*m);
        }
        M(self.0, r)
    }

    #[inline(always)]
    pub(crate) fn and(self, other: Self) -> Self {
        let mut r = self.1;
        for (m, &o) in r.iter_mut().zip(&other.1) {
            *m = self.0.and_m64s(*m, o);
        }
        M(self.0, r)
    }

    /// `if_true` in the set lanes, `if_false` in the others.
    #[inline(always)]
    pub(crate) fn select(self, if_true: F<S, K>, if_false: F<S, K>) -> F<S, K> {
        let mut r = if_false.1;
        for ((x, &t), &m) in r.iter_mut().zip(&if_true.1).zip(&self.1) {
            *x = self.0.select_f64s(m, t, *x);
        }
        F(self.0, r)
    }
}

impl<S: Simd, const K: usize> Real for F<S, K> {
    #[inline(always)]
    fn lit(self, c: f64) -> Self {
        F::splat(self.0, c)
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:ident) => {
        impl<S: Simd, const K: usize> $trait for F<S, K> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, rhs: Self) -> Self {
                let mut r = self.1;
                for (x, &y) in r.iter_mut().zip(&rhs.1) {
                    *x = self.0.$op(*x, y);
                }
                F(self.0, r)
            }
        }
    };
}
lane_op!(Add, add, add_f64s);
lane_op!(Sub, sub, sub_f64s);
lane_op!(Mul, mul, mul_f64s);
lane_op!(Div, div, div_f64s);

impl<S: Simd, const K: usize> Neg for F<S, K> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut r = self.1;
        for x in &mut r {
            *x = self.0.neg_f64s(*x);
        }
        F(self.0, r)
    }
}

/// One f64 as a lane of `pulp::Scalar`, and back: how the scalar functions
/// run the lane code.
#[inline(always)]
pub(crate) fn scalar(x: f64) -> F<pulp::Scalar, 1> {
    F(pulp::Scalar, [x])
}

impl F<pulp::Scalar, 1> {
    /// The one lane's value.
    #[inline(always)]
    pub(crate) fn value(self) -> f64 {
        self.1[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp2_integer_is_exact_over_the_normal_range() {
        for n in -1022..=1023 {
            assert_eq!(scalar(n as f64).exp2_integer().value(), 2f64.powi(n), "2^{n}");
        }
    }

    #[test]
    fn estrin_evaluates_the_polynomial() {
        let c = [1.0, -2.0, 0.5, 3.0, 0.25];
        for x in [0.0, 1.0, -1.5, 2.0, 1e-3] {
            let horner = c.iter().rev().fold(0.0, |acc, &k| acc * x + k);
            assert!((estrin(x, &c) - horner).abs() <= 1e-14 * horner.abs().max(1.0), "{x}");
        }
        assert_eq!(estrin(3.0, &[2.0]), 2.0);
        assert_eq!(estrin(3.0, &[2.0, 1.0]), 5.0);
    }

    #[test]
    fn masks() {
        let x = scalar(f64::NAN);
        assert!(x.is_nan().any() && !x.is_finite().any());
        assert!(scalar(f64::INFINITY).is_finite().not().all());
        assert!(scalar(-2.0).lt(0.0).and(scalar(-2.0).ge(-2.0)).all());
    }
}
