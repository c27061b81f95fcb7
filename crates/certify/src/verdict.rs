//! Whether a computed failure probability per hour meets a requirement, from
//! the bracket [lower, upper] that holds it.  As model checkers do (PRISM
//! prints "value (± error)"), no verdict is given when the requirement lies
//! inside the bracket; a requirement is shown met only by an upper end that
//! is a bound (an estimate never shows it), and shown failed only by a lower
//! end (a rigorous lower bound or an exact value lowered by its error).

use crate::metrics::{Kind, Metric};
use serde::Serialize;

/// The outcome of comparing P_S,N per hour with the requirement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "verdict", rename_all = "kebab-case")]
pub enum Verdict {
    /// The upper end (an exact value or a bound, raised by its error) is at
    /// most the requirement; `factor` = requirement / value.
    Meets {
        /// How many times smaller than the requirement.
        factor: f64,
    },
    /// The lower end exceeds the requirement; `factor` = lower / requirement.
    Fails {
        /// How many times above the requirement the lower end is.
        factor: f64,
    },
    /// The requirement lies inside the bracket.
    Undecided {
        /// The bracket's lower end.
        lower: f64,
        /// The bracket's upper end.
        upper: f64,
    },
    /// An estimate whose lower end does not exceed the requirement: it cannot
    /// show it met; `factor` = requirement / estimate.
    EstimateOnly {
        /// requirement / estimate.
        factor: f64,
    },
}

impl Verdict {
    /// The verdict for `per_hour` (a P_S,N per hour with its kind, error and
    /// lower end) against `requirement`.
    ///
    /// [ref: beyond]
    pub fn of(per_hour: &Metric, requirement: f64) -> Verdict {
        let b = per_hour.bracket();
        if b.lower() > requirement {
            Verdict::Fails { factor: b.lower() / requirement }
        } else if per_hour.kind == Kind::Estimate {
            Verdict::EstimateOnly { factor: requirement / per_hour.value }
        } else if b.upper() <= requirement {
            Verdict::Meets { factor: requirement / per_hour.value }
        } else {
            Verdict::Undecided { lower: b.lower(), upper: b.upper() }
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
            Verdict::Fails { factor } => {
                format!("fails the requirement (its lower bound is a factor {} above it)", shown(factor))
            }
            Verdict::Undecided { lower, upper } => {
                format!("undecided: the requirement lies inside the bracket [{lower:.4e}, {upper:.4e}]")
            }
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

    fn m(value: f64, kind: Kind, rel_error: f64, lower: f64) -> Metric {
        Metric { value, kind, method: String::new(), rel_error, lower }
    }

    #[test]
    fn verdicts_follow_the_bracket() {
        let exact = |v: f64| m(v, Kind::Exact, 1e-10, v * (1.0 - 1e-10));
        assert!(Verdict::of(&exact(1e-7), 1e-6).meets());
        assert!(matches!(Verdict::of(&exact(2e-6), 1e-6), Verdict::Fails { .. }));
        assert!(matches!(Verdict::of(&exact(1e-6), 1e-6), Verdict::Undecided { .. }));
        assert!(Verdict::of(&m(1e-7, Kind::UpperBound, 1e-10, 0.0), 1e-6).meets());
        // An upper bound above the requirement fails it only through its lower end.
        assert!(matches!(Verdict::of(&m(2e-6, Kind::UpperBound, 1e-10, 5e-7), 1e-6), Verdict::Undecided { .. }));
        let fails = Verdict::of(&m(2e-6, Kind::UpperBound, 1e-10, 1.5e-6), 1e-6);
        assert!(matches!(fails, Verdict::Fails { factor } if (factor - 1.5).abs() < 1e-12));
        assert!(matches!(Verdict::of(&m(1e-9, Kind::Estimate, f64::NAN, 0.0), 1e-6), Verdict::EstimateOnly { .. }));
        assert!(!Verdict::of(&m(1e-9, Kind::Estimate, f64::NAN, 0.0), 1e-6).meets());
        // An estimate's lower end is still a bound: above the requirement, it fails.
        assert!(matches!(Verdict::of(&m(3e-6, Kind::Estimate, f64::NAN, 2e-6), 1e-6), Verdict::Fails { .. }));
    }
}
