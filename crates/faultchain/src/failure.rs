//! Failure-time laws of fail-permanent components.
//!
//! Convention (seed 000 Sec. III-A with docs/papers/seed000.md R4): the chain starts
//! nominal, θ_0 = 0, and a component's failure time τ is in {1, 2, …}; the
//! component is failed at step k when τ <= k, so P(failed by k) = P(τ <= k)
//! (for the geometric law 1 - (1 - q)^k).

use crate::error::FaultChainError;

/// The law of one component's failure time τ ∈ {1, 2, …} (or never).
#[derive(Debug, Clone, PartialEq)]
pub enum FailureLaw {
    /// P(τ = j) = (1 - q)^(j-1) q: a constant per-step failure probability q,
    /// q = 1 - exp(-λ dt) for an exponential failure time with rate λ.
    Geometric {
        /// Per-step failure probability.
        q: f64,
    },
    /// P(τ = j) = pmf[j - 1] for j = 1..=pmf.len(); the rest of the mass
    /// (1 - Σ pmf) is "later or never".
    Pmf {
        /// The probabilities of failing at steps 1, 2, ….
        pmf: Vec<f64>,
    },
}

impl FailureLaw {
    /// A geometric law, checked.
    ///
    /// # Errors
    /// [`FaultChainError::InvalidParameter`] unless 0 <= q < 1 (q = 1, a
    /// failure certain at step 1, is no fault chain: use a pmf).
    ///
    /// [ref: seed000 Sec. III-A]
    pub fn geometric(q: f64) -> Result<Self, FaultChainError> {
        if !(0.0..1.0).contains(&q) {
            return Err(FaultChainError::InvalidParameter { name: "q", value: q, expected: "a probability in [0, 1)" });
        }
        Ok(FailureLaw::Geometric { q })
    }

    /// The geometric law of an exponential failure time with mean `mttf` (same
    /// unit as `dt`): q = 1 - exp(-dt/mttf), formed with `exp_m1`.
    ///
    /// # Errors
    /// Non-positive or non-finite `mttf` or `dt`.
    ///
    /// [ref: seed000 Sec. III-A]
    pub fn from_mttf(mttf: f64, dt: f64) -> Result<Self, FaultChainError> {
        for (name, v) in [("mttf", mttf), ("dt", dt)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(FaultChainError::InvalidParameter { name, value: v, expected: "positive and finite" });
            }
        }
        Self::geometric(-(-dt / mttf).exp_m1())
    }

    /// A law from its pmf over steps 1, 2, ….
    ///
    /// # Errors
    /// A negative or non-finite entry, or a total above 1 (beyond rounding).
    ///
    /// [ref: beyond]
    pub fn pmf(pmf: Vec<f64>) -> Result<Self, FaultChainError> {
        let mut total = 0.0;
        for &p in &pmf {
            if !(p >= 0.0 && p.is_finite()) {
                return Err(FaultChainError::InvalidParameter {
                    name: "pmf entry",
                    value: p,
                    expected: ">= 0 and finite",
                });
            }
            total += p;
        }
        if total > 1.0 + 1e-12 {
            return Err(FaultChainError::InvalidParameter { name: "pmf total", value: total, expected: "at most 1" });
        }
        Ok(FailureLaw::Pmf { pmf })
    }

    /// Checks a law built directly from its variant (the constructors check already).
    ///
    /// # Errors
    /// As [`FailureLaw::geometric`] and [`FailureLaw::pmf`].
    ///
    /// [ref: support]
    pub fn check(&self) -> Result<(), FaultChainError> {
        match self {
            FailureLaw::Geometric { q } => Self::geometric(*q).map(|_| ()),
            FailureLaw::Pmf { pmf } => Self::pmf(pmf.clone()).map(|_| ()),
        }
    }

    /// P(τ = j) for j >= 1.
    ///
    /// [ref: support]
    pub fn at(&self, j: usize) -> f64 {
        match self {
            FailureLaw::Geometric { q } => {
                if j == 0 {
                    0.0
                } else {
                    ((j - 1) as f64 * (-q).ln_1p()).exp() * q
                }
            }
            FailureLaw::Pmf { pmf } => {
                if j == 0 {
                    0.0
                } else {
                    pmf.get(j - 1).copied().unwrap_or(0.0)
                }
            }
        }
    }

    /// P(τ > k), the probability the component is still healthy at step k,
    /// formed without cancellation (exp of k·ln1p(-q), or the tail mass).
    ///
    /// [ref: support]
    pub fn survival(&self, k: usize) -> f64 {
        match self {
            FailureLaw::Geometric { q } => (k as f64 * (-q).ln_1p()).exp(),
            FailureLaw::Pmf { pmf } => {
                let head: f64 = pmf.iter().take(k).sum();
                let tail: f64 = pmf.iter().skip(k).sum();
                // Whichever side is smaller is summed directly.
                if tail <= head { tail + (1.0 - pmf.iter().sum::<f64>()).max(0.0) } else { (1.0 - head).max(0.0) }
            }
        }
    }

    /// P(τ <= k), the probability the component has failed by step k.
    ///
    /// [ref: support]
    pub fn failed_by(&self, k: usize) -> f64 {
        match self {
            FailureLaw::Geometric { q } => -(k as f64 * (-q).ln_1p()).exp_m1(),
            FailureLaw::Pmf { pmf } => pmf.iter().take(k).sum(),
        }
    }

    /// The per-step probability, if the law is geometric (a homogeneous chain).
    ///
    /// [ref: support]
    pub fn per_step(&self) -> Option<f64> {
        match self {
            FailureLaw::Geometric { q } => Some(*q),
            FailureLaw::Pmf { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometric_pieces_add_up() {
        let law = FailureLaw::geometric(0.01).unwrap();
        let k = 50;
        let sum: f64 = (1..=k).map(|j| law.at(j)).sum();
        assert!((sum - law.failed_by(k)).abs() < 1e-15);
        assert!((law.failed_by(k) + law.survival(k) - 1.0).abs() < 1e-15);
        // Tiny q: failed_by keeps its relative accuracy.
        let tiny = FailureLaw::geometric(1.389e-7).unwrap();
        assert!((tiny.failed_by(3) / (3.0 * 1.389e-7) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn mttf_gives_the_papers_inconsistency() {
        // Seed 000 Sec. IV-C: 1000 h at dt = 0.05 s is q = 1.389e-8, not the printed 1.389e-7.
        let q = FailureLaw::from_mttf(1000.0 * 3600.0, 0.05).unwrap().per_step().unwrap();
        assert!((q / 1.389e-8 - 1.0).abs() < 1e-3, "{q}");
    }

    #[test]
    fn bad_laws_are_named() {
        assert!(matches!(FailureLaw::geometric(1.5), Err(FaultChainError::InvalidParameter { name: "q", .. })));
        assert!(matches!(
            FailureLaw::pmf(vec![0.7, 0.6]),
            Err(FaultChainError::InvalidParameter { name: "pmf total", .. })
        ));
        let law = FailureLaw::pmf(vec![0.1, 0.2]).unwrap();
        assert!((law.survival(1) - 0.9).abs() < 1e-15 && (law.survival(5) - 0.7).abs() < 1e-15);
    }
}
