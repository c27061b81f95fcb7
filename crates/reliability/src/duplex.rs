//! The failure probability P_S,N of the duplex actuator system of seed 002:
//! a primary and a backup actuator, switched by FDI logic that monitors the
//! primary, over an N-frame window, failing when a bad surface position is
//! produced for N0 consecutive frames (seed 002, Definition 2).

use crate::error::ReliabilityError;
use crate::failure::{FailureTime, check_pmf};
use crate::fdi::{FdiPerformance, sum_over_window};
use fdcert_gauss::compensated_sum;
use serde::Serialize;

/// The terms of seed 002 eq. (14): the four mutually exclusive failure events.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ExactTerms {
    /// P\[M_N\]: the primary fails and the FDI misses it for N0 frames (eq. (9)).
    pub missed_detection: f64,
    /// P\[F_N\]: false alarm, then the backup fails within the window (eq. (10)).
    pub false_alarm: f64,
    /// P\[D_N\] + P\[E_N\]: detection or early false alarm, and the backup fails (eq. (13)).
    pub detected_or_early: f64,
}

impl ExactTerms {
    /// P_S,N, the sum of the three terms (eq. (8)).  The sum of three rounded
    /// probabilities can exceed 1 by an ulp when P_S,N is 1 to working
    /// precision; it is returned as 1 then, the nearer value to the truth.
    ///
    /// [ref: seed002 eq. (8)]
    pub fn p_system(&self) -> f64 {
        (self.missed_detection + self.false_alarm + self.detected_or_early).min(1.0)
    }
}

/// The terms of seed 002 eq. (16), which separate hardware from FDI.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RegroupedTerms {
    /// P[T1 <= N] P[T2 <= N]: both actuators fail, the floor no FDI can beat.
    pub both_fail: f64,
    /// P[T_S <= N | T1 = N+1] P[T1 = N+1] P[T2 <= N]: false alarm, backup fails.
    pub false_alarm_backup_fails: f64,
    /// Σ_k P[T_S >= k+N0 | T1 = k] P[T1 = k] P[T2 = N+1]: missed detection, backup healthy.
    pub missed_backup_healthy: f64,
}

impl RegroupedTerms {
    /// P_S,N, the sum of the three terms, at most 1 (see [`ExactTerms::p_system`]).
    ///
    /// [ref: seed002 eq. (8)]
    pub fn p_system(&self) -> f64 {
        (self.both_fail + self.false_alarm_backup_fails + self.missed_backup_healthy).min(1.0)
    }
}

fn same_horizon(primary: &FailureTime, backup: &FailureTime, fdi: &FdiPerformance) -> Result<u64, ReliabilityError> {
    let n = primary.horizon();
    for (what, found) in [("backup", backup.horizon()), ("fdi", fdi.horizon())] {
        if found != n {
            return Err(ReliabilityError::HorizonMismatch { what, expected: n, found });
        }
    }
    Ok(n)
}

/// P_S,N by the exact sum of seed 002 eq. (14), for any failure-time laws
/// and any FDI metrics; O(N) terms, summed with compensation.
///
/// # Errors
/// [`ReliabilityError::HorizonMismatch`] if the three inputs disagree on N.
///
/// # Accuracy
/// Each term to a few ulp relative (its summands are positive and computed
/// without cancellation; tests/reference.rs checks against mpmath at 30 digits).
///
/// [ref: seed002 eq. (14)]
pub fn exact_sum(
    primary: &FailureTime,
    backup: &FailureTime,
    fdi: &FdiPerformance,
) -> Result<ExactTerms, ReliabilityError> {
    let n = same_horizon(primary, backup, fdi)?;
    let q2_hat = backup.fails_within();
    Ok(ExactTerms {
        missed_detection: sum_over_window(n, |k| fdi.missed(k) * primary.pmf(k)),
        false_alarm: fdi.false_alarm() * primary.survives() * q2_hat,
        detected_or_early: sum_over_window(n, |k| fdi.detected(k) * primary.pmf(k)) * q2_hat,
    })
}

/// P_S,N by the regrouped form of seed 002 eq. (16); O(N).
///
/// # Errors
/// [`ReliabilityError::HorizonMismatch`] if the three inputs disagree on N.
///
/// [ref: seed002 eq. (16)]
pub fn regrouped(
    primary: &FailureTime,
    backup: &FailureTime,
    fdi: &FdiPerformance,
) -> Result<RegroupedTerms, ReliabilityError> {
    let n = same_horizon(primary, backup, fdi)?;
    let q2_hat = backup.fails_within();
    Ok(RegroupedTerms {
        both_fail: primary.fails_within() * q2_hat,
        false_alarm_backup_fails: fdi.false_alarm() * primary.survives() * q2_hat,
        missed_backup_healthy: sum_over_window(n, |k| fdi.missed(k) * primary.pmf(k)) * backup.survives(),
    })
}

/// Σ_{j<L} y^j and Σ_{j<L} y^j (1 - x^j) for `y = e^{-a}`, `x = e^{-c}`,
/// built by doubling from blocks whose every term is positive, so that both
/// sums keep their relative accuracy (about log2(L) ulp) however close x is
/// to 1.  The closed form (S(y) - S(xy)) of the second sum cancels.
#[derive(Clone, Copy)]
struct GeometricBlock {
    len: u64,
    plain: f64,
    weighted: f64,
}

impl GeometricBlock {
    const ONE: GeometricBlock = GeometricBlock { len: 1, plain: 1.0, weighted: 0.0 };

    /// `self` followed by `next`.
    fn then(self, next: GeometricBlock, a: f64, c: f64) -> GeometricBlock {
        let l = self.len as f64;
        let y_l = (-l * a).exp();
        let x_l = (-l * c).exp();
        let one_minus_x_l = -(-l * c).exp_m1();
        GeometricBlock {
            len: self.len + next.len,
            plain: self.plain + y_l * next.plain,
            weighted: self.weighted + y_l * (one_minus_x_l * next.plain + x_l * next.weighted),
        }
    }

    fn of_length(len: u64, a: f64, c: f64) -> GeometricBlock {
        let mut acc: Option<GeometricBlock> = None;
        let mut power = GeometricBlock::ONE;
        let mut rest = len;
        while rest > 0 {
            if rest & 1 == 1 {
                acc = Some(match acc {
                    None => power,
                    Some(b) => b.then(power, a, c),
                });
            }
            rest >>= 1;
            if rest > 0 {
                power = power.then(power, a, c);
            }
        }
        acc.unwrap_or(GeometricBlock { len: 0, plain: 0.0, weighted: 0.0 })
    }
}

/// P_S,N in closed form for geometric failures (per-frame `q1`, `q2`) and
/// IID FDI decisions (seed 002 eqs. (22)-(24)), in O(log N).
///
/// Eq. (24), `(q̂1 - P[M_N]) q̂2`, cancels when detection is poor (P\[M_N\] ≈ q̂1);
/// it is evaluated instead from its definition (13) as
/// `q̂2 Σ_k q1 (1-q1)^(k-1) [P̂_D + (1 - P̂_D)(1 - (1-P_F)^(k-1))]`, every term
/// positive, with the geometric sums formed by doubling.
///
/// # Errors
/// Probabilities outside [0, 1], `n0 = 0` or `n = 0`.
///
/// # Accuracy
/// Relative error below 1e-13 in every term for N up to 1e9 (tested against
/// [`exact_sum`] and mpmath).
///
/// # Examples
/// ```
/// use fdcert_reliability::{closed_form, threshold_test};
/// // Seed 002, Sec. 5.4: f/σ = 3.5, H/σ = 5.03, MTBF 1000 h at 100 Hz, N0 = 20, one hour.
/// let q = -(-0.01f64 / 3.6e6).exp_m1();
/// let sf = threshold_test(5.03, 3.5).unwrap();
/// let terms = closed_form(q, q, sf.p_f, sf.p_d, 20, 360_000).unwrap();
/// assert!((terms.p_system() - 4.1e-4).abs() < 0.05e-4);
/// ```
///
/// [ref: seed002 eqs. (22)-(24)]
pub fn closed_form(q1: f64, q2: f64, p_f: f64, p_d: f64, n0: u64, n: u64) -> Result<ExactTerms, ReliabilityError> {
    let primary = FailureTime::geometric(q1, n)?;
    let backup = FailureTime::geometric(q2, n)?;
    let fdi = FdiPerformance::iid(crate::fdi::SingleFrame { p_f, p_d }, n0, n)?;
    let (q1_hat, q2_hat) = (primary.fails_within(), backup.fails_within());
    let a = -(-q1).ln_1p();
    let c = -(-p_f).ln_1p();
    let beta = fdi.missed(1); // (1 - P_D)^N0 = 1 - P̂_D
    // Eq. (22): q1 β (1 - x^N)/(1 - x), x = (1-P_F)(1-q1), 1 - x = P_F + q1 - P_F q1.
    let one_minus_x = p_f + q1 - p_f * q1;
    let ratio = if one_minus_x == 0.0 { n as f64 } else { -(-(n as f64) * (a + c)).exp_m1() / one_minus_x };
    let missed_detection = q1 * beta * ratio;
    // Eq. (23).
    let false_alarm = fdi.false_alarm() * primary.survives() * q2_hat;
    // Eq. (24) through (13), without cancellation.
    let block = GeometricBlock::of_length(n, a, c);
    let detected_or_early = q2_hat * (fdi.detection() * q1_hat + beta * q1 * block.weighted);
    Ok(ExactTerms {
        missed_detection: probability(missed_detection),
        false_alarm: probability(false_alarm),
        detected_or_early: probability(detected_or_early),
    })
}

/// A computed probability held to [0, 1] (rounding can overshoot by an ulp,
/// e.g. q1 = 1) and +0 rather than −0 (−0 is a valid input probability).
fn probability(p: f64) -> f64 {
    p.clamp(0.0, 1.0) + 0.0
}

/// The approximation of seed 002 eqs. (21)/(27), valid when P̂_F << 1:
/// `q̂1 q̂2 + P̂_F q̂2 (1 - q̂1) + (1 - P̂_D) q̂1 (1 - q̂2)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Approximation {
    /// The approximate P_S,N.
    pub p_system: f64,
    /// A bound on the relative error of the approximation (17) of the missed
    /// detection metric over the window, the validity bound of eq. (26): P̂_F
    /// for IID decisions (the largest deviation of the tabulated metric
    /// otherwise).  The third term of (21) is wrong by at most this fraction.
    /// It is a bound, not a measured error.
    pub missed_term_error_bound: f64,
}

/// Evaluates the approximation (21) from the inputs of [`exact_sum`].
///
/// # Errors
/// [`ReliabilityError::HorizonMismatch`] if the inputs disagree on N.
///
/// [ref: seed002 eq. (21); seed002 eq. (27)]
pub fn approximate(
    primary: &FailureTime,
    backup: &FailureTime,
    fdi: &FdiPerformance,
) -> Result<Approximation, ReliabilityError> {
    same_horizon(primary, backup, fdi)?;
    let (q1, q2) = (primary.fails_within(), backup.fails_within());
    let p_system = q1 * q2 + fdi.false_alarm() * q2 * (1.0 - q1) + fdi.missed(1) * q1 * (1.0 - q2);
    Ok(Approximation { p_system, missed_term_error_bound: fdi.approximation_deviation() })
}

/// A joint pmf of the two failure times for the correlated case of seed 002's
/// appendix: `joint[(j-1)(N+1) + (k-1)] = P[T1 = j, T2 = k]`, j, k = 1..=N+1.
#[derive(Debug, Clone, PartialEq)]
pub struct JointFailureTimes {
    n: u64,
    joint: Vec<f64>,
}

impl JointFailureTimes {
    /// Validates the (N+1)² table.
    ///
    /// # Errors
    /// A length that is not a square of at least 4, entries outside [0, 1],
    /// or a sum that differs from 1 by more than 1e-12.
    ///
    /// [ref: support]
    pub fn new(joint: Vec<f64>) -> Result<Self, ReliabilityError> {
        let side = (joint.len() as f64).sqrt().round() as usize;
        if side < 2 || side * side != joint.len() {
            return Err(ReliabilityError::InvalidParameter {
                name: "joint length",
                value: joint.len() as f64,
                expected: "(N+1)² with N >= 1",
            });
        }
        check_pmf("joint", &joint)?;
        Ok(JointFailureTimes { n: side as u64 - 1, joint })
    }

    /// Independent failure times: the outer product of two marginals.
    ///
    /// [ref: support]
    pub fn independent(primary: &FailureTime, backup: &FailureTime) -> Result<Self, ReliabilityError> {
        let n = primary.horizon();
        if backup.horizon() != n {
            return Err(ReliabilityError::HorizonMismatch { what: "backup", expected: n, found: backup.horizon() });
        }
        let joint = (1..=n + 1).flat_map(|j| (1..=n + 1).map(move |k| primary.pmf(j) * backup.pmf(k))).collect();
        Ok(JointFailureTimes { n, joint })
    }

    fn at(&self, j: u64, k: u64) -> f64 {
        self.joint[((j - 1) * (self.n + 1) + (k - 1)) as usize]
    }

    /// P[T1 = j, T2 <= N].
    fn primary_and_backup_fails(&self, j: u64) -> f64 {
        compensated_sum((1..=self.n).map(|k| self.at(j, k)))
    }

    /// P[T1 = j].
    fn primary(&self, j: u64) -> f64 {
        compensated_sum((1..=self.n + 1).map(|k| self.at(j, k)))
    }
}

/// P_S,N for correlated failure times, seed 002 eq. (A1), term by term as (14).
///
/// # Errors
/// [`ReliabilityError::HorizonMismatch`] if the FDI metrics have another N.
///
/// [ref: seed002 eq. (A1)]
pub fn correlated_exact(joint: &JointFailureTimes, fdi: &FdiPerformance) -> Result<ExactTerms, ReliabilityError> {
    let n = joint.n;
    if fdi.horizon() != n {
        return Err(ReliabilityError::HorizonMismatch { what: "fdi", expected: n, found: fdi.horizon() });
    }
    Ok(ExactTerms {
        missed_detection: sum_over_window(n, |k| fdi.missed(k) * joint.primary(k)),
        false_alarm: fdi.false_alarm() * joint.primary_and_backup_fails(n + 1),
        detected_or_early: sum_over_window(n, |k| fdi.detected(k) * joint.primary_and_backup_fails(k)),
    })
}

/// P_S,N for correlated failure times, seed 002 eq. (A2), term by term as (16).
///
/// # Errors
/// [`ReliabilityError::HorizonMismatch`] if the FDI metrics have another N.
///
/// [ref: seed002 eq. (A2)]
pub fn correlated_regrouped(
    joint: &JointFailureTimes,
    fdi: &FdiPerformance,
) -> Result<RegroupedTerms, ReliabilityError> {
    let n = joint.n;
    if fdi.horizon() != n {
        return Err(ReliabilityError::HorizonMismatch { what: "fdi", expected: n, found: fdi.horizon() });
    }
    Ok(RegroupedTerms {
        both_fail: sum_over_window(n, |j| joint.primary_and_backup_fails(j)),
        false_alarm_backup_fails: fdi.false_alarm() * joint.primary_and_backup_fails(n + 1),
        missed_backup_healthy: sum_over_window(n, |k| fdi.missed(k) * joint.at(k, n + 1)),
    })
}

/// The single-actuator benchmark of seed 002 Sec. 5.1: q̂ = 1 - (1-q)^N.
///
/// [ref: seed002 Sec. 5.1]
pub fn single_actuator(q: f64, n: u64) -> Result<f64, ReliabilityError> {
    Ok(FailureTime::geometric(q, n)?.fails_within())
}

/// The triplex benchmark of seed 002 Sec. 5.1, two of three actuators failed:
/// 3(1 - q̂)q̂² + q̂³, evaluated as q̂²(3 - 2q̂).
///
/// [ref: seed002 Sec. 5.1]
pub fn triplex(q: f64, n: u64) -> Result<f64, ReliabilityError> {
    let q_hat = single_actuator(q, n)?;
    Ok(q_hat * q_hat * (3.0 - 2.0 * q_hat))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fdi::SingleFrame;

    fn setting(n: u64) -> (FailureTime, FailureTime, FdiPerformance) {
        (
            FailureTime::geometric(2e-3, n).unwrap(),
            FailureTime::geometric(5e-3, n).unwrap(),
            FdiPerformance::iid(SingleFrame { p_f: 1e-3, p_d: 0.3 }, 3, n).unwrap(),
        )
    }

    #[test]
    fn the_three_forms_agree() {
        let (p, b, f) = setting(400);
        let exact = exact_sum(&p, &b, &f).unwrap();
        let regrouped = regrouped(&p, &b, &f).unwrap();
        let closed = closed_form(2e-3, 5e-3, 1e-3, 0.3, 3, 400).unwrap();
        for (x, y) in [
            (exact.missed_detection, closed.missed_detection),
            (exact.false_alarm, closed.false_alarm),
            (exact.detected_or_early, closed.detected_or_early),
            (exact.p_system(), regrouped.p_system()),
        ] {
            assert!((x / y - 1.0).abs() < 1e-13, "{x:e} vs {y:e}");
        }
    }

    #[test]
    fn doubling_matches_direct_sums() {
        let (a, c) = (1e-3, 2e-4);
        for len in [1u64, 2, 3, 7, 64, 1000, 1023] {
            let b = GeometricBlock::of_length(len, a, c);
            let plain = compensated_sum((0..len).map(|j| (-(j as f64) * a).exp()));
            let weighted = compensated_sum((0..len).map(|j| (-(j as f64) * a).exp() * -(-(j as f64) * c).exp_m1()));
            assert!((b.plain / plain - 1.0).abs() < 1e-14, "len {len}");
            if len > 1 {
                assert!((b.weighted / weighted - 1.0).abs() < 1e-13, "len {len}");
            }
        }
    }

    #[test]
    fn independent_joint_reproduces_the_independent_case() {
        let (p, b, f) = setting(30);
        let joint = JointFailureTimes::independent(&p, &b).unwrap();
        let (e, c) = (exact_sum(&p, &b, &f).unwrap(), correlated_exact(&joint, &f).unwrap());
        let (r, cr) = (regrouped(&p, &b, &f).unwrap(), correlated_regrouped(&joint, &f).unwrap());
        assert!((e.p_system() / c.p_system() - 1.0).abs() < 1e-13);
        assert!((r.both_fail / cr.both_fail - 1.0).abs() < 1e-13);
        assert!((c.p_system() / cr.p_system() - 1.0).abs() < 1e-13);
    }

    #[test]
    fn horizons_must_match() {
        let (p, _, f) = setting(10);
        let b = FailureTime::geometric(1e-3, 11).unwrap();
        assert_eq!(
            exact_sum(&p, &b, &f).unwrap_err(),
            ReliabilityError::HorizonMismatch { what: "backup", expected: 10, found: 11 }
        );
    }
}
