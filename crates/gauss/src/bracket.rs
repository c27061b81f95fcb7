//! A probability an engineer decides on, as the interval that holds it.

/// Relative allowance for the rounding of the sums a bracket's ends come
/// from: every metric of fdcert's sums is within about 1e-13 relative of its
/// exact value at the computed moments, so the ends move out by this much
/// of the value.
pub const BRACKET_ROUNDING: f64 = 1e-12;

/// A rigorous bracket `[lower, upper]` on a probability: the true value lies
/// in it.  Both ends are in [0, 1] and `lower <= upper`; a bracket of
/// `[0, 1]` says nothing ("not judged").
///
/// ```
/// use fdcert_gauss::Bracket;
/// // P^TP = 0.30 ± 0.02, with P(H_1) = 0.4: P^D = P^TP / P(H_1) in [0.7, 0.8].
/// let tp = Bracket::around(0.30, 0.02).within(0.4);
/// let d = tp.divided_by(0.4, 0.4);
/// assert!((d.lower() - 0.7).abs() < 1e-11 && (d.upper() - 0.8).abs() < 1e-11);
/// assert!(d.contains(0.75) && !d.contains(0.81));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    lower: f64,
    upper: f64,
}

impl Bracket {
    /// The probabilities within `half_width` of `value`, the ends moved out
    /// by [`BRACKET_ROUNDING`] of the value and cut to [0, 1].  A NaN value
    /// or half width gives `[0, 1]`: nothing is known.
    ///
    /// [ref: support]
    pub fn around(value: f64, half_width: f64) -> Bracket {
        if !(value.is_finite() && half_width.is_finite()) {
            return Bracket { lower: 0.0, upper: 1.0 };
        }
        let slack = half_width.abs() + BRACKET_ROUNDING * value.abs();
        Bracket { lower: (value - slack).clamp(0.0, 1.0), upper: (value + slack).clamp(0.0, 1.0) }
    }

    /// The bracket `[lower, upper]` of two bounds on a probability, each cut
    /// to [0, 1]; a NaN end says nothing on its side (0 below, 1 above), and
    /// a lower end above the upper one (rounding of two independent bounds)
    /// is lowered to it.
    ///
    /// [ref: support]
    pub fn new(lower: f64, upper: f64) -> Bracket {
        let upper = if upper.is_nan() { 1.0 } else { upper.clamp(0.0, 1.0) };
        let lower = if lower.is_nan() { 0.0 } else { lower.clamp(0.0, 1.0).min(upper) };
        Bracket { lower, upper }
    }

    /// The bracket cut to `[0, total]`: a joint probability P(A, H) can be
    /// at most P(H) = `total`.
    ///
    /// [ref: support]
    pub fn within(self, total: f64) -> Bracket {
        let total = total.clamp(0.0, 1.0);
        Bracket { lower: self.lower.min(total), upper: self.upper.min(total) }
    }

    /// The conditional probability P(A | H) = P(A, H) / P(H) of this joint
    /// bracket, for P(H) known to lie in `[low, high]`, cut to [0, 1].  With
    /// `low <= 0` (or NaN ends) the upper end is 1.
    ///
    /// [ref: support]
    pub fn divided_by(self, low: f64, high: f64) -> Bracket {
        let upper = if low > 0.0 { (self.upper / low).min(1.0) } else { 1.0 };
        let lower = if high > 0.0 { (self.lower / high).min(upper) } else { 0.0 };
        Bracket { lower, upper }
    }

    /// The lower end.
    ///
    /// [ref: support]
    pub fn lower(self) -> f64 {
        self.lower
    }

    /// The upper end.
    ///
    /// [ref: support]
    pub fn upper(self) -> f64 {
        self.upper
    }

    /// Whether `p` lies in the bracket.
    ///
    /// [ref: support]
    pub fn contains(self, p: f64) -> bool {
        self.lower <= p && p <= self.upper
    }
}
