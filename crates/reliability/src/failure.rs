//! Failure-time distributions of one component over an N-frame window, in
//! the convention of seed 002 eq. (1): the failure time T takes the values
//! 1..=N, and T = N + 1 means "no failure within the window".

use crate::error::ReliabilityError;
use fdcert_gauss::compensated_sum;
use serde::Serialize;

/// Tolerance on the sum of a user pmf.
const PMF_SUM_TOL: f64 = 1e-12;

/// The distribution of a component's failure time T over 1..=N+1.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FailureTime {
    /// P[T = k] = (1-q)^(k-1) q for k <= N, (1-q)^N for k = N + 1 (seed 002 eq. (3)).
    Geometric {
        /// Per-frame failure probability.
        q: f64,
        /// Window length N in frames.
        n: u64,
    },
    /// Nakagawa and Osaki's discrete Weibull law, P\[T > k\] = (1-q)^(k^β), the
    /// alternative seed 002 names for ageing components; β = 1 is geometric.
    DiscreteWeibull {
        /// Failure probability of the first frame.
        q: f64,
        /// Shape: β > 1 for a rate that grows with age.
        beta: f64,
        /// Window length N in frames.
        n: u64,
    },
    /// Any pmf: `pmf[k-1] = P[T = k]` for k = 1..=N+1.
    Pmf {
        /// The N + 1 probabilities.
        pmf: Vec<f64>,
    },
}

fn probability(name: &'static str, value: f64) -> Result<f64, ReliabilityError> {
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(ReliabilityError::InvalidParameter { name, value, expected: "a probability in [0, 1]" })
    }
}

fn horizon(n: u64) -> Result<u64, ReliabilityError> {
    if n >= 1 {
        Ok(n)
    } else {
        Err(ReliabilityError::InvalidParameter { name: "n", value: 0.0, expected: "at least 1 frame" })
    }
}

impl FailureTime {
    /// Geometric failure time with per-frame probability `q` over `n` frames.
    ///
    /// # Errors
    /// `q` outside [0, 1] or `n = 0`.
    ///
    /// [ref: seed002 eq. (3)]
    pub fn geometric(q: f64, n: u64) -> Result<Self, ReliabilityError> {
        Ok(FailureTime::Geometric { q: probability("q", q)?, n: horizon(n)? })
    }

    /// The geometric law of an exponential lifetime with the given MTBF
    /// sampled every `dt_seconds`: q = 1 - exp(-dt/MTBF) (seed 002, Sec. 2.2).
    ///
    /// # Errors
    /// A non-positive or non-finite MTBF or sample time, or `n = 0`.
    ///
    /// # Examples
    /// ```
    /// // Seed 002, Sec. 5.1: MTBF 1000 h at 100 Hz gives q = 2.78e-9 per frame.
    /// let t = fdcert_reliability::FailureTime::from_mtbf(1000.0, 0.01, 360_000).unwrap();
    /// assert!((t.per_frame_q().unwrap() / 2.777_777_8e-9 - 1.0).abs() < 1e-7);
    /// ```
    ///
    /// [ref: seed002 eq. (3)]
    pub fn from_mtbf(mtbf_hours: f64, dt_seconds: f64, n: u64) -> Result<Self, ReliabilityError> {
        if !(mtbf_hours > 0.0 && mtbf_hours.is_finite()) {
            return Err(ReliabilityError::InvalidParameter {
                name: "mtbf_hours",
                value: mtbf_hours,
                expected: "positive and finite",
            });
        }
        if !(dt_seconds > 0.0 && dt_seconds.is_finite()) {
            return Err(ReliabilityError::InvalidParameter {
                name: "dt_seconds",
                value: dt_seconds,
                expected: "positive and finite",
            });
        }
        Self::geometric(-(-dt_seconds / (mtbf_hours * 3600.0)).exp_m1(), n)
    }

    /// Discrete Weibull failure time, P\[T > k\] = (1-q)^(k^β).
    ///
    /// # Errors
    /// `q` outside [0, 1], `beta` not positive and finite, or `n = 0`.
    ///
    /// [ref: seed002 Sec. 2.2]
    pub fn discrete_weibull(q: f64, beta: f64, n: u64) -> Result<Self, ReliabilityError> {
        if !(beta > 0.0 && beta.is_finite()) {
            return Err(ReliabilityError::InvalidParameter {
                name: "beta",
                value: beta,
                expected: "positive and finite",
            });
        }
        Ok(FailureTime::DiscreteWeibull { q: probability("q", q)?, beta, n: horizon(n)? })
    }

    /// A user pmf, `pmf[k-1] = P[T = k]` for k = 1..=N+1.
    ///
    /// # Errors
    /// Fewer than two entries, an entry outside [0, 1], or a sum that differs
    /// from 1 by more than 1e-12.
    ///
    /// [ref: beyond]
    pub fn from_pmf(pmf: Vec<f64>) -> Result<Self, ReliabilityError> {
        if pmf.len() < 2 {
            return Err(ReliabilityError::InvalidParameter {
                name: "pmf length",
                value: pmf.len() as f64,
                expected: "N + 1 >= 2 entries",
            });
        }
        check_pmf("pmf", &pmf)?;
        Ok(FailureTime::Pmf { pmf })
    }

    /// The window length N.
    ///
    /// [ref: support]
    pub fn horizon(&self) -> u64 {
        match self {
            FailureTime::Geometric { n, .. } | FailureTime::DiscreteWeibull { n, .. } => *n,
            FailureTime::Pmf { pmf } => pmf.len() as u64 - 1,
        }
    }

    /// The per-frame q of a geometric law, `None` for the others.
    ///
    /// [ref: support]
    pub fn per_frame_q(&self) -> Option<f64> {
        match self {
            FailureTime::Geometric { q, .. } => Some(*q),
            _ => None,
        }
    }

    /// ln P[T > k] for the parametric laws (k <= N).
    fn ln_survival(&self, k: u64) -> f64 {
        if k == 0 {
            return 0.0; // also when q = 1, where k·ln(1-q) would be 0·(-inf)
        }
        match self {
            FailureTime::Geometric { q, .. } => k as f64 * (-q).ln_1p(),
            // q = 0 never fails: 0, not k^β·(-0), which is NaN once k^β overflows.
            FailureTime::DiscreteWeibull { q, .. } if *q == 0.0 => 0.0,
            FailureTime::DiscreteWeibull { q, beta, .. } => (k as f64).powf(*beta) * (-q).ln_1p(),
            FailureTime::Pmf { .. } => unreachable!("pmf laws are tabulated"),
        }
    }

    /// P[T = k] for k in 1..=N+1 (0 elsewhere), relative accuracy a few ulp.
    ///
    /// [ref: support]
    pub fn pmf(&self, k: u64) -> f64 {
        let n = self.horizon();
        if k == 0 || k > n + 1 {
            return 0.0;
        }
        if k == n + 1 {
            return self.survives();
        }
        match self {
            FailureTime::Geometric { q, .. } => q * self.ln_survival(k - 1).exp(),
            FailureTime::DiscreteWeibull { q, beta, .. } => {
                // S(k-1) - S(k) = S(k-1) (1 - (1-q)^(k^β - (k-1)^β)), without cancellation.
                let survived = self.ln_survival(k - 1).exp();
                if survived == 0.0 || *q == 0.0 {
                    // Nothing left to fail, or nothing ever fails (and with a huge β,
                    // k^β - (k-1)^β would be inf - inf, and inf·0 would be NaN).
                    return 0.0;
                }
                let step = (k as f64).powf(*beta) - ((k - 1) as f64).powf(*beta);
                survived * -(step * (-q).ln_1p()).exp_m1()
            }
            FailureTime::Pmf { pmf } => pmf[k as usize - 1],
        }
    }

    /// q̂ = P[T <= N], the failure probability over the window (seed 002 eq. (18)),
    /// computed directly (never as 1 - P[T = N+1]).
    ///
    /// [ref: seed002 eq. (18)]
    pub fn fails_within(&self) -> f64 {
        match self {
            FailureTime::Pmf { pmf } => compensated_sum(pmf[..pmf.len() - 1].iter().copied()),
            // 0 - expm1, not -expm1: a law that never fails gives +0, not -0.
            _ => 0.0 - self.ln_survival(self.horizon()).exp_m1(),
        }
    }

    /// P[T = N + 1], the probability of no failure within the window.
    ///
    /// [ref: support]
    pub fn survives(&self) -> f64 {
        match self {
            FailureTime::Pmf { pmf } => pmf[pmf.len() - 1],
            _ => self.ln_survival(self.horizon()).exp(),
        }
    }
}

/// Checks that `p` is a pmf: entries in [0, 1] summing to 1 within 1e-12.
pub(crate) fn check_pmf(what: &'static str, p: &[f64]) -> Result<(), ReliabilityError> {
    for (index, &value) in p.iter().enumerate() {
        if !(0.0..=1.0).contains(&value) {
            return Err(ReliabilityError::NotAProbability { what, index, value });
        }
    }
    let sum = compensated_sum(p.iter().copied());
    if (sum - 1.0).abs() > PMF_SUM_TOL {
        return Err(ReliabilityError::NotNormalized { what, sum });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometric_pmf_sums_to_one() {
        let t = FailureTime::geometric(0.01, 500).unwrap();
        let total = compensated_sum((1..=501).map(|k| t.pmf(k)));
        assert!((total - 1.0).abs() < 1e-14, "{total}");
        assert!((t.fails_within() + t.survives() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn weibull_with_unit_shape_is_geometric() {
        let w = FailureTime::discrete_weibull(0.003, 1.0, 100).unwrap();
        let g = FailureTime::geometric(0.003, 100).unwrap();
        for k in [1, 2, 50, 100, 101] {
            assert!((w.pmf(k) / g.pmf(k) - 1.0).abs() < 1e-13, "k = {k}");
        }
        let w2 = FailureTime::discrete_weibull(0.003, 2.0, 100).unwrap();
        let total = compensated_sum((1..=101).map(|k| w2.pmf(k)));
        assert!((total - 1.0).abs() < 1e-14);
    }

    #[test]
    fn bad_inputs_are_named() {
        assert!(matches!(FailureTime::geometric(1.5, 3), Err(ReliabilityError::InvalidParameter { name: "q", .. })));
        assert!(matches!(FailureTime::geometric(0.1, 0), Err(ReliabilityError::InvalidParameter { name: "n", .. })));
        assert!(matches!(
            FailureTime::from_mtbf(-1.0, 0.01, 3),
            Err(ReliabilityError::InvalidParameter { name: "mtbf_hours", .. })
        ));
        assert!(matches!(
            FailureTime::from_pmf(vec![0.5, 0.6]),
            Err(ReliabilityError::NotNormalized { what: "pmf", .. })
        ));
        assert!(matches!(
            FailureTime::from_pmf(vec![-0.5, 1.5]),
            Err(ReliabilityError::NotAProbability { what: "pmf", index: 0, .. })
        ));
        assert!(matches!(FailureTime::from_pmf(vec![f64::NAN, 1.0]), Err(ReliabilityError::NotAProbability { .. })));
    }
}
