//! Neumaier's compensated summation, for sums of many terms of very
//! different sizes: the error-bound and enumeration sums of faultchain and
//! reliability, where millions of terms below half an ulp of the running
//! sum would each be rounded away (or up) in a plain sum.

/// A running sum with Neumaier's correction term.
///
/// # Accuracy
/// The result is within about one ulp of the exact sum of the terms plus
/// n·ε² times the sum of their magnitudes (n terms), whatever their order;
/// a plain sum's error grows as n·ε times that.
///
/// # Examples
/// ```
/// use fdcert_gauss::CompensatedSum;
/// // 1e6 terms of 1e-17 onto 1: each is below half an ulp of 1, so a plain sum stays 1.
/// let mut s = CompensatedSum::default();
/// s.add(1.0);
/// (0..1_000_000).for_each(|_| s.add(1e-17));
/// assert!((s.value() - (1.0 + 1e-11)).abs() < 1e-16);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CompensatedSum {
    sum: f64,
    correction: f64,
}

impl CompensatedSum {
    /// Adds one term.
    ///
    /// [ref: support]
    #[inline]
    pub fn add(&mut self, term: f64) {
        let s = self.sum + term;
        self.correction += if self.sum.abs() >= term.abs() { (self.sum - s) + term } else { (term - s) + self.sum };
        self.sum = s;
    }

    /// The sum so far.
    ///
    /// [ref: support]
    #[inline]
    pub fn value(&self) -> f64 {
        self.sum + self.correction
    }
}

/// The compensated sum of `terms` ([`CompensatedSum`]).
///
/// # Examples
/// ```
/// let s = fdcert_gauss::compensated_sum([1e16, 1.0, -1e16].into_iter());
/// assert_eq!(s, 1.0);
/// ```
///
/// [ref: support]
pub fn compensated_sum(terms: impl Iterator<Item = f64>) -> f64 {
    let mut s = CompensatedSum::default();
    terms.for_each(|t| s.add(t));
    s.value()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiny_terms_are_kept_where_a_plain_sum_loses_them() {
        let terms = || std::iter::once(5e-5).chain(std::iter::repeat_n(2.7e-21, 8_000_000));
        let exact = 5e-5 + 8e6 * 2.7e-21; // 5.0000000000000021600e-5
        let plain: f64 = terms().sum();
        assert!((compensated_sum(terms()) / exact - 1.0).abs() < 2e-16);
        assert!((plain / exact - 1.0).abs() > 1e-11, "the plain sum {plain:e} should have lost the terms");
    }

    #[test]
    fn cancellation() {
        assert_eq!(compensated_sum([1.0, 1e100, 1.0, -1e100].into_iter()), 2.0);
        assert_eq!(compensated_sum(std::iter::empty()), 0.0);
    }
}
