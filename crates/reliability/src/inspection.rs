//! The failure probability per flight hour as certification defines it for a
//! failure that can stay latent (AC 25.1309-1B, ARP 4761): the average over
//! an inspection interval of M flights.
//!
//! Hu & Seiler 2015 analyse one window that starts with both actuators
//! healthy.  Nothing monitors the backup, though: a backup that fails in a
//! flight without a switch stays failed, unnoticed, until the next
//! inspection, and every later flight starts with it failed.  This module
//! carries that state from flight to flight.
//!
//! # The chain
//! A flight starts in H (both actuators healthy) or L (the backup latently
//! failed); the inspection before flight 1 restores H.  The model, for
//! failure times that are geometric (memoryless, so a unit's age does not
//! matter) and a common-cause shock that fails both units (probability c per
//! flight):
//! - a primary failure is either missed (a system failure) or ends in a
//!   switch; a switch (detection or false alarm) that the flight survives has
//!   shown the backup working and announced the primary, which is repaired:
//!   the next flight starts in H;
//! - without a switch, a backup failure in the flight is latent: L;
//! - from L, a missed primary failure and every switch fail the system;
//! - a system failure is evident: both units are repaired, the next flight
//!   starts in H.
//!
//! With q̂1, q̂2 the units' failure probabilities within a flight, P̂_F the
//! flight's false alarm and P[M_N] = Σ_k M(k) P[T1 = k] its missed detection,
//! the transitions (each multiplied by 1 − c, and c added to both failures) are
//!
//! | from | fails (then H) | to H | to L |
//! |---|---|---|---|
//! | H | F_H = P_S,N = q̂1 q̂2 + P̂_F (1−q̂1) q̂2 + P[M_N] (1−q̂2) (eq. (16)) | (1−q̂2)(1−P[M_N]) | T = (1−q̂1)(1−P̂_F) q̂2 |
//! | L | F_L = 1 − (1−q̂1)(1−P̂_F) | 0 | S_L = (1−q̂1)(1−P̂_F) |
//!
//! The probability that flight j starts in L is l_1 = 0,
//! l_{j+1} = T + l_j (S_L − T), and flight j fails with probability
//! P_j = (1 − l_j) F_H + l_j F_L.  The expected number of failures in the
//! interval is E_M = Σ_{j=1..M} P_j, and as inspections renew the system,
//! E_M / (M T_f) is the number of occurrences per flight hour over the life
//! of the fleet: the *average probability per flight hour* of AC 25.1309-1B.
//! Flight 1 is Hu & Seiler's P_S,N.
//!
//! # Bounds stay bounds
//! Let V_j(s) be the expected failures of flights j..M from state s, so that
//! V_{M+1} = 0 and, with a = V_{j+1}(H), b = V_{j+1}(L),
//! V_j(H) = a + F_H + T (b − a) and V_j(L) = a + F_L + S_L (b − a).  By
//! induction 0 <= b − a <= 1: F_L >= F_H and S_L >= T give the left side, and
//! F_L + S_L = 1 the right.  Raising P̂_F by δ moves δ(1−c)(1−q̂1)q̂2 from
//! H → L to H → fail, which changes V_j(H) by that times 1 + a − b >= 0, and
//! δ(1−c)(1−q̂1) from L → L to L → fail, likewise; raising P[M_N] moves
//! probability from H → H to H → fail, a change of δ(1−c)(1−q̂2) >= 0.  Each
//! V_j is non-decreasing in V_{j+1}.  So E_M is non-decreasing in both
//! metrics, and upper bounds on them give an upper bound on E_M
//! (tests/inspection.rs checks this over random inputs).

use crate::error::ReliabilityError;
use crate::failure::FailureTime;
use crate::fdi::FdiPerformance;
use fdcert_gauss::CompensatedSum;
use serde::Serialize;

/// The longest inspection interval, in flights (the chain's rounding grows
/// with M; see [`latent_interval`]).
pub const MAX_INSPECTION_FLIGHTS: u64 = 10_000_000;

/// What one flight contributes to the inspection chain (module doc): five
/// probabilities and the complements of three of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    primary_fails: f64,
    backup_fails: f64,
    missed_detection: f64,
    false_alarm: f64,
    common_cause: f64,
    complements: Complements,
}

/// 1 − q̂1, 1 − q̂2 and 1 − P̂_F, each computed on its own where the inputs allow it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Complements {
    primary: f64,
    backup: f64,
    false_alarm: f64,
}

impl Flight {
    /// Validates the five probabilities: q̂1 = P[T1 <= N] and q̂2 = P[T2 <= N]
    /// (a unit fails within the flight), P\[M_N\] = Σ_k M(k) P\[T1 = k\] (the
    /// primary fails and is missed, eq. (9)), P̂_F = P[T_S <= N | T1 = N + 1]
    /// (a false alarm in a flight without a primary failure), and the
    /// probability of a common-cause shock within the flight (0 without one).
    /// The complements 1 − q̂ and 1 − P̂_F are formed by subtraction (an ulp
    /// absolute); [`Flight::from_window`] computes them directly.  P\[M_N\]
    /// cannot exceed q̂1; a value above it by rounding only (1e-12 relative)
    /// is taken as q̂1.
    ///
    /// # Errors
    /// A value outside \[0, 1\] (named), or P\[M_N\] above q̂1.
    ///
    /// [ref: beyond]
    pub fn new(
        primary_fails: f64,
        backup_fails: f64,
        missed_detection: f64,
        false_alarm: f64,
        common_cause: f64,
    ) -> Result<Self, ReliabilityError> {
        for (name, value) in [
            ("primary_fails", primary_fails),
            ("backup_fails", backup_fails),
            ("missed_detection", missed_detection),
            ("false_alarm", false_alarm),
            ("common_cause", common_cause),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return Err(ReliabilityError::InvalidParameter { name, value, expected: "a probability in [0, 1]" });
            }
        }
        if missed_detection > primary_fails * (1.0 + 1e-12) {
            return Err(ReliabilityError::InvalidParameter {
                name: "missed_detection",
                value: missed_detection,
                expected: "at most primary_fails (a missed failure is a failure)",
            });
        }
        Ok(Flight {
            primary_fails,
            backup_fails,
            missed_detection: missed_detection.min(primary_fails),
            false_alarm,
            common_cause,
            complements: Complements {
                primary: 1.0 - primary_fails,
                backup: 1.0 - backup_fails,
                false_alarm: 1.0 - false_alarm,
            },
        })
    }

    /// The flight of a window analysis without a shock: q̂1, q̂2 and their
    /// complements from the laws, P̂_F and its complement from the FDI
    /// metrics, P\[M_N\] by [`crate::closed_form`] for IID decisions (O(log N))
    /// and by [`crate::exact_sum`] otherwise (O(N)).
    ///
    /// # Errors
    /// A law that is not geometric (the chain needs memoryless failure
    /// times: an ageing unit's law depends on the flights behind it), or
    /// inputs with different N.
    ///
    /// [ref: beyond]
    pub fn from_window(
        primary: &FailureTime,
        backup: &FailureTime,
        fdi: &FdiPerformance,
    ) -> Result<Self, ReliabilityError> {
        let q = |what, law: &FailureTime| law.per_frame_q().ok_or(ReliabilityError::NotMemoryless { what });
        let (q1, q2) = (q("primary", primary)?, q("backup", backup)?);
        let missed = match fdi {
            FdiPerformance::Iid { single, n0, n } if primary.horizon() == *n && backup.horizon() == *n => {
                crate::closed_form(q1, q2, single.p_f, single.p_d, *n0, *n)?.missed_detection
            }
            _ => crate::exact_sum(primary, backup, fdi)?.missed_detection,
        };
        let flight = Flight::new(primary.fails_within(), backup.fails_within(), missed, fdi.false_alarm(), 0.0)?;
        Ok(Flight {
            complements: Complements {
                primary: primary.survives(),
                backup: backup.survives(),
                false_alarm: fdi.no_false_alarm(),
            },
            ..flight
        })
    }

    /// The same flight with a common-cause shock of probability `common_cause` per flight.
    ///
    /// # Errors
    /// A value outside [0, 1].
    ///
    /// [ref: beyond]
    pub fn with_common_cause(&self, common_cause: f64) -> Result<Self, ReliabilityError> {
        Flight::new(self.primary_fails, self.backup_fails, self.missed_detection, self.false_alarm, common_cause)
            .map(|f| Flight { complements: self.complements, ..f })
    }

    /// The same flight with both FDI metrics raised by the relative amount
    /// `by` (P\[M_N\] held to q̂1, P̂_F to 1): by the monotonicity in the module
    /// doc, the chain at these values bounds the chain at any metrics within
    /// `by` of the given ones.
    ///
    /// [ref: beyond]
    pub fn with_metrics_raised(&self, by: f64) -> Flight {
        let false_alarm = (self.false_alarm * (1.0 + by)).min(1.0);
        Flight {
            missed_detection: (self.missed_detection * (1.0 + by)).min(self.primary_fails),
            false_alarm,
            complements: Complements {
                false_alarm: (self.complements.false_alarm - (false_alarm - self.false_alarm)).max(0.0),
                ..self.complements
            },
            ..*self
        }
    }

    /// q̂1 = P[T1 <= N].
    ///
    /// [ref: support]
    pub fn primary_fails(&self) -> f64 {
        self.primary_fails
    }

    /// q̂2 = P[T2 <= N].
    ///
    /// [ref: support]
    pub fn backup_fails(&self) -> f64 {
        self.backup_fails
    }

    /// P\[M_N\].
    ///
    /// [ref: support]
    pub fn missed_detection(&self) -> f64 {
        self.missed_detection
    }

    /// P̂_F.
    ///
    /// [ref: support]
    pub fn false_alarm(&self) -> f64 {
        self.false_alarm
    }

    /// P[C <= N] of the common-cause shock.
    ///
    /// [ref: support]
    pub fn common_cause(&self) -> f64 {
        self.common_cause
    }

    /// The transitions of the module doc's table, shock included.
    fn transitions(&self) -> Transitions {
        let (q1, q2, m, pf, c) =
            (self.primary_fails, self.backup_fails, self.missed_detection, self.false_alarm, self.common_cause);
        let Complements { primary: q1c, backup: q2c, false_alarm: pfc } = self.complements;
        let survive = 1.0 - c;
        let quiet = q1c * pfc; // neither a primary failure nor a false alarm
        Transitions {
            // Eq. (16), every term positive.
            fails_healthy: c + survive * (q1 * q2 + pf * q1c * q2 + m * q2c),
            turns_latent: survive * quiet * q2,
            // 1 − (1−q̂1)(1−P̂_F), as a sum of positive terms.
            fails_latent: c + survive * (q1 + q1c * pf),
            // S_L − T = (1−c)(1−q̂1)(1−P̂_F)(1−q̂2).
            latent_excess: survive * quiet * q2c,
        }
    }
}

/// The chain's per-flight transition probabilities.
struct Transitions {
    fails_healthy: f64,
    turns_latent: f64,
    fails_latent: f64,
    latent_excess: f64,
}

/// The inspection interval's outcome.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IntervalTerms {
    /// M, flights between inspections.
    pub flights: u64,
    /// E_M: the expected number of system failures in the M flights.
    pub expected_failures: f64,
    /// E_M / M: the average per flight (divide by the flight's hours for the
    /// average probability per flight hour).
    pub average_per_flight: f64,
    /// Flight 1, which starts with both units healthy: Hu & Seiler's P_S,N.
    pub first_flight: f64,
    /// P_M, the failure probability of the last flight before the
    /// inspection: the worst flight of the interval.
    pub last_flight: f64,
    /// l_M: the backup is latently failed at the start of flight M.
    pub latent_at_last: f64,
}

/// The inspection chain of the module doc over `flights` flights.
///
/// # Errors
/// `flights` = 0 or above [`MAX_INSPECTION_FLIGHTS`].
///
/// # Accuracy
/// Each P_j is a sum of products of non-negative numbers formed from the
/// inputs without cancellation (the complements 1 − q̂, 1 − P̂_F and 1 − l_j
/// to an ulp absolute); l_j carries at most 2j roundings, and the sum over
/// flights is compensated.  So E_M is within (2M + 8)·2⁻⁵³ relative of the
/// chain's value at the given inputs (2.3e-14 for M = 100); tests/inspection.rs
/// checks against the chain's closed form in mpmath at 60 digits and against
/// a frame-by-frame enumeration that does not use the per-flight decomposition.
///
/// # Examples
/// ```
/// use fdcert_reliability::{Flight, latent_interval};
/// // Hu & Seiler's example per one-hour flight at H/σ = 5.03 (`fdcert duplex
/// // --threshold 5.03`): q̂ = 9.995e-4, P̂_F = 0.16186, P[M_N] = 2.4930e-4.
/// let flight = Flight::new(9.995e-4, 9.995e-4, 2.4930e-4, 0.16186, 0.0).unwrap();
/// let interval = latent_interval(&flight, 100).unwrap();
/// assert!((interval.first_flight / 4.1167e-4 - 1.0).abs() < 1e-4);
/// // A latent backup turns every false alarm into a system failure:
/// // over 100 flights the average is 2.9 times the first flight's.
/// assert!((interval.average_per_flight / interval.first_flight - 2.894).abs() < 1e-3);
/// ```
///
/// [ref: beyond]
pub fn latent_interval(flight: &Flight, flights: u64) -> Result<IntervalTerms, ReliabilityError> {
    if flights == 0 || flights > MAX_INSPECTION_FLIGHTS {
        return Err(ReliabilityError::InvalidParameter {
            name: "flights",
            value: flights as f64,
            expected: "an inspection interval of 1 to 1e7 flights",
        });
    }
    let t = flight.transitions();
    let mut latent = 0.0;
    let mut total = CompensatedSum::default();
    let mut last = (0.0, 0.0);
    for _ in 0..flights {
        let fails = (1.0 - latent) * t.fails_healthy + latent * t.fails_latent;
        total.add(fails);
        last = (fails, latent);
        latent = t.turns_latent + latent * t.latent_excess;
    }
    let expected_failures = total.value();
    Ok(IntervalTerms {
        flights,
        expected_failures,
        average_per_flight: expected_failures / flights as f64,
        first_flight: t.fails_healthy,
        last_flight: last.0,
        latent_at_last: last.1,
    })
}
