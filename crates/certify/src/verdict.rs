//! Whether a computed failure probability per hour meets a requirement, given
//! what kind of number it is and its error band.  As model checkers do
//! (PRISM prints "value (± error)"), no verdict is given when the requirement
//! lies inside the band, and an estimate never shows that a requirement is met.

use crate::metrics::{Kind, Metric};
use serde::Serialize;

/// The outcome of comparing P_S,N per hour with the requirement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "verdict", rename_all = "kebab-case")]
pub enum Verdict {
    /// The value (exact) or the bound, raised by its error, is at most the
    /// requirement; `factor` = requirement / value.
    Meets {
        /// How many times smaller than the requirement.
        factor: f64,
    },
    /// An exact value, lowered by its error, exceeds the requirement.
    Fails {
        /// value / requirement.
        factor: f64,
    },
    /// The requirement lies inside the value's error band.
    Undecided,
    /// An upper bound above the requirement: the truth may still meet it.
    NotShown {
        /// bound / requirement.
        factor: f64,
    },
    /// An estimate: it cannot show a requirement met; `factor` = requirement / estimate.
    EstimateOnly {
        /// requirement / estimate.
        factor: f64,
    },
}

impl Verdict {
    /// The verdict for `per_hour` (a P_S,N per hour with its kind and relative
    /// error) against `requirement`.
    ///
    /// [ref: beyond]
    pub fn of(per_hour: &Metric, requirement: f64) -> Verdict {
        let v = per_hour.value;
        let e = if per_hour.rel_error.is_nan() { 0.0 } else { per_hour.rel_error };
        match per_hour.kind {
            Kind::Estimate => Verdict::EstimateOnly { factor: requirement / v },
            Kind::Exact if v * (1.0 - e) > requirement => Verdict::Fails { factor: v / requirement },
            Kind::UpperBound if v * (1.0 + e) > requirement => {
                if v * (1.0 - e) > requirement {
                    Verdict::NotShown { factor: v / requirement }
                } else {
                    Verdict::Undecided
                }
            }
            _ if v * (1.0 + e) <= requirement => Verdict::Meets { factor: requirement / v },
            _ => Verdict::Undecided,
        }
    }

    /// True only for [`Verdict::Meets`].
    ///
    /// [ref: support]
    pub fn meets(&self) -> bool {
        matches!(self, Verdict::Meets { .. })
    }

    /// One line for a table.
    ///
    /// [ref: support]
    pub fn describe(&self) -> String {
        // Three decimals, with an exponent for a factor too large to print in full.
        let shown = |f: f64| if f < 1e6 { format!("{f:.3}") } else { format!("{f:.3e}") };
        match *self {
            Verdict::Meets { factor } => format!("meets the requirement (a factor {} below it)", shown(factor)),
            Verdict::Fails { factor } => format!("fails the requirement (a factor {} above it)", shown(factor)),
            Verdict::Undecided => "no verdict: the requirement lies inside the number's error band".into(),
            Verdict::NotShown { factor } => format!(
                "not shown: the upper bound is a factor {} above the requirement (the truth may meet it)",
                shown(factor)
            ),
            Verdict::EstimateOnly { factor } => format!(
                "no verdict from an estimate (it is a factor {} below the requirement, but an estimate is not a bound)",
                shown(factor)
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(value: f64, kind: Kind, rel_error: f64) -> Metric {
        Metric { value, kind, method: String::new(), rel_error }
    }

    #[test]
    fn verdicts_respect_kind_and_band() {
        assert!(Verdict::of(&m(1e-7, Kind::Exact, 1e-10), 1e-6).meets());
        assert!(matches!(Verdict::of(&m(2e-6, Kind::Exact, 1e-10), 1e-6), Verdict::Fails { .. }));
        assert_eq!(Verdict::of(&m(1e-6, Kind::Exact, 1e-10), 1e-6), Verdict::Undecided);
        assert!(Verdict::of(&m(1e-7, Kind::UpperBound, 1e-10), 1e-6).meets());
        assert!(matches!(Verdict::of(&m(2e-6, Kind::UpperBound, 1e-10), 1e-6), Verdict::NotShown { .. }));
        assert!(matches!(Verdict::of(&m(1e-9, Kind::Estimate, f64::NAN), 1e-6), Verdict::EstimateOnly { .. }));
        assert!(!Verdict::of(&m(1e-9, Kind::Estimate, f64::NAN), 1e-6).meets());
    }
}
