//! The FDI performance a duplex analysis needs (seed 002, Sec. 2.2): the
//! N-step false alarm probability `P[T_S <= N | T_1 = N + 1]` and the missed
//! detection probabilities `P[T_S >= k + N0 | T_1 = k]`, k = 1..=N.

use crate::error::ReliabilityError;
use fdcert_gauss::compensated_sum;
use serde::Serialize;

/// Single-frame false alarm and detection probabilities of a test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SingleFrame {
    /// P_F = P[d(k) = 1 | θ1(k) = 0].
    pub p_f: f64,
    /// P_D = P[d(k) = 1 | θ1(k) = 1].
    pub p_d: f64,
}

/// The threshold test `|r| > H` on `r = n + θ f`, `n ~ N(0, σ²)`, in units of σ:
/// P_F and P_D of seed 002 eqs. (30)-(31), each computed directly with
/// tail-accurate kernels (relative error below 1e-13).
///
/// # Errors
/// `h_over_sigma` negative or NaN, `f_over_sigma` NaN or infinite.
///
/// # Examples
/// ```
/// // Seed 002, Sec. 5.4: at f/σ = 3.5 and H/σ = 5.03, P_F = 4.9e-7 and P_D = 0.06.
/// let sf = fdcert_reliability::threshold_test(5.03, 3.5).unwrap();
/// assert!((sf.p_f - 4.9e-7).abs() < 0.05e-7 && (sf.p_d - 0.063).abs() < 1e-3);
/// ```
///
/// [ref: seed002 eqs. (30)-(31)]
pub fn threshold_test(h_over_sigma: f64, f_over_sigma: f64) -> Result<SingleFrame, ReliabilityError> {
    if h_over_sigma.is_nan() || h_over_sigma < 0.0 {
        return Err(ReliabilityError::InvalidParameter {
            name: "h_over_sigma",
            value: h_over_sigma,
            expected: "a threshold >= 0",
        });
    }
    if !f_over_sigma.is_finite() {
        return Err(ReliabilityError::InvalidParameter {
            name: "f_over_sigma",
            value: f_over_sigma,
            expected: "finite",
        });
    }
    Ok(SingleFrame {
        p_f: fdcert_gauss::prob_outside(h_over_sigma, 0.0, 1.0),
        p_d: fdcert_gauss::prob_outside(h_over_sigma, f_over_sigma, 1.0),
    })
}

/// The two multi-step FDI metrics of seed 002, Sec. 2.2.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FdiPerformance {
    /// IID decisions with single-frame P_F and P_D (seed 002 eqs. (4)-(5)).
    Iid {
        /// Single-frame probabilities.
        single: SingleFrame,
        /// Frames of bad output the system tolerates, N0.
        n0: u64,
        /// Window length N.
        n: u64,
    },
    /// Metrics given as numbers, e.g. from a time-correlated residual analysis.
    Tabulated {
        /// P[T_S <= N | T_1 = N + 1].
        false_alarm: f64,
        /// `missed[k-1] = P[T_S >= k + N0 | T_1 = k]`, k = 1..=N.
        missed: Vec<f64>,
    },
}

impl FdiPerformance {
    /// IID decisions (seed 002 Sec. 4.1).
    ///
    /// # Errors
    /// P_F or P_D outside [0, 1], `n0 = 0` or `n = 0`.
    ///
    /// [ref: seed002 eqs. (4)-(5)]
    pub fn iid(single: SingleFrame, n0: u64, n: u64) -> Result<Self, ReliabilityError> {
        for (name, value) in [("p_f", single.p_f), ("p_d", single.p_d)] {
            if !(0.0..=1.0).contains(&value) {
                return Err(ReliabilityError::InvalidParameter { name, value, expected: "a probability in [0, 1]" });
            }
        }
        for (name, value) in [("n0", n0), ("n", n)] {
            if value == 0 {
                return Err(ReliabilityError::InvalidParameter { name, value: 0.0, expected: "at least 1 frame" });
            }
        }
        Ok(FdiPerformance::Iid { single, n0, n })
    }

    /// Tabulated metrics; the horizon N is `missed.len()`.
    ///
    /// # Errors
    /// An empty `missed`, or any value outside [0, 1].
    ///
    /// [ref: beyond]
    pub fn tabulated(false_alarm: f64, missed: Vec<f64>) -> Result<Self, ReliabilityError> {
        if !(0.0..=1.0).contains(&false_alarm) {
            return Err(ReliabilityError::InvalidParameter {
                name: "false_alarm",
                value: false_alarm,
                expected: "a probability in [0, 1]",
            });
        }
        if missed.is_empty() {
            return Err(ReliabilityError::InvalidParameter { name: "missed length", value: 0.0, expected: "N >= 1" });
        }
        for (index, &value) in missed.iter().enumerate() {
            if !(0.0..=1.0).contains(&value) {
                return Err(ReliabilityError::NotAProbability { what: "missed", index, value });
            }
        }
        Ok(FdiPerformance::Tabulated { false_alarm, missed })
    }

    /// The window length N.
    ///
    /// [ref: support]
    pub fn horizon(&self) -> u64 {
        match self {
            FdiPerformance::Iid { n, .. } => *n,
            FdiPerformance::Tabulated { missed, .. } => missed.len() as u64,
        }
    }

    /// P̂_F = P[T_S <= N | T_1 = N + 1] = 1 - (1 - P_F)^N for IID decisions
    /// (seed 002 eqs. (4), (19)), computed as -expm1(N ln1p(-P_F)).
    ///
    /// [ref: seed002 eq. (4); seed002 eq. (19)]
    pub fn false_alarm(&self) -> f64 {
        match self {
            // 0 − expm1: +0 rather than −0 when nothing can happen.
            FdiPerformance::Iid { single, n, .. } => 0.0 - (*n as f64 * (-single.p_f).ln_1p()).exp_m1(),
            FdiPerformance::Tabulated { false_alarm, .. } => *false_alarm,
        }
    }

    /// 1 − P̂_F = P[T_S > N | T_1 = N + 1], computed directly for IID
    /// decisions as exp(N ln1p(-P_F)) (full relative accuracy when P̂_F is near 1).
    ///
    /// [ref: seed002 eq. (4)]
    pub fn no_false_alarm(&self) -> f64 {
        match self {
            FdiPerformance::Iid { single, n, .. } => (*n as f64 * (-single.p_f).ln_1p()).exp(),
            FdiPerformance::Tabulated { false_alarm, .. } => 1.0 - false_alarm,
        }
    }

    /// ln of the IID missed-detection probability (1-P_F)^(k-1) (1-P_D)^N0.
    fn ln_missed_iid(single: &SingleFrame, n0: u64, k: u64) -> f64 {
        let before = if k > 1 { (k - 1) as f64 * (-single.p_f).ln_1p() } else { 0.0 }; // 0·ln(0) = 0
        before + n0 as f64 * (-single.p_d).ln_1p()
    }

    /// P[T_S >= k + N0 | T_1 = k] for k = 1..=N (seed 002 eq. (5) for IID decisions).
    ///
    /// [ref: seed002 eq. (5)]
    pub fn missed(&self, k: u64) -> f64 {
        match self {
            FdiPerformance::Iid { single, n0, .. } => Self::ln_missed_iid(single, *n0, k).exp(),
            FdiPerformance::Tabulated { missed, .. } => missed[k as usize - 1],
        }
    }

    /// P[T_S < k + N0 | T_1 = k] = 1 - missed(k) (seed 002 eq. (15)), computed
    /// directly as -expm1(…) for IID decisions.
    ///
    /// [ref: seed002 eq. (15)]
    pub fn detected(&self, k: u64) -> f64 {
        match self {
            FdiPerformance::Iid { single, n0, .. } => 0.0 - Self::ln_missed_iid(single, *n0, k).exp_m1(),
            FdiPerformance::Tabulated { missed, .. } => 1.0 - missed[k as usize - 1],
        }
    }

    /// P̂_D = 1 - P[T_S >= 1 + N0 | T_1 = 1] (seed 002 eq. (20)).
    ///
    /// [ref: seed002 eq. (20)]
    pub fn detection(&self) -> f64 {
        self.detected(1)
    }

    /// The largest relative deviation of missed(k) from missed(1) over
    /// k = 1..=N: the validity measure of the approximation (17).  For IID
    /// decisions it is P̂_F, the bound of seed 002 eq. (26).
    ///
    /// [ref: seed002 eq. (26)]
    pub fn approximation_deviation(&self) -> f64 {
        match self {
            FdiPerformance::Iid { .. } => self.false_alarm(),
            FdiPerformance::Tabulated { missed, .. } => {
                let first = missed[0];
                if first == 0.0 {
                    return if missed.iter().all(|&m| m == 0.0) { 0.0 } else { f64::INFINITY };
                }
                missed.iter().map(|&m| ((m - first) / first).abs()).fold(0.0, f64::max)
            }
        }
    }
}

/// The sum over k = 1..=N of `f(k)`, compensated.
pub(crate) fn sum_over_window(n: u64, f: impl Fn(u64) -> f64) -> f64 {
    compensated_sum((1..=n).map(f))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iid_metrics_match_the_definitions() {
        let fdi = FdiPerformance::iid(SingleFrame { p_f: 1e-3, p_d: 0.2 }, 4, 50).unwrap();
        assert!((fdi.false_alarm() - (1.0 - 0.999f64.powi(50))).abs() < 1e-15);
        assert!((fdi.missed(3) - 0.999f64.powi(2) * 0.8f64.powi(4)).abs() < 1e-15);
        assert!((fdi.missed(3) + fdi.detected(3) - 1.0).abs() < 1e-15);
        assert!((fdi.detection() - (1.0 - 0.8f64.powi(4))).abs() < 1e-15);
    }

    #[test]
    fn tiny_false_alarm_keeps_its_digits() {
        // 1 - (1 - 1e-20)^100 = 1e-18: the naive powi form returns 0.
        let fdi = FdiPerformance::iid(SingleFrame { p_f: 1e-20, p_d: 0.5 }, 1, 100).unwrap();
        assert!((fdi.false_alarm() / 1e-18 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bad_inputs_are_named() {
        assert!(matches!(
            threshold_test(-1.0, 1.0),
            Err(ReliabilityError::InvalidParameter { name: "h_over_sigma", .. })
        ));
        assert!(matches!(
            FdiPerformance::iid(SingleFrame { p_f: 2.0, p_d: 0.5 }, 1, 1),
            Err(ReliabilityError::InvalidParameter { name: "p_f", .. })
        ));
        assert!(matches!(
            FdiPerformance::tabulated(0.1, vec![0.5, 1.5]),
            Err(ReliabilityError::NotAProbability { what: "missed", index: 1, .. })
        ));
    }
}
