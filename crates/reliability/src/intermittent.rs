//! P_S,N of the duplex when an actuator's failure is intermittent (Hu and
//! Seiler, Sec. 6: what the A380 duplex needs).  A failed actuator is bad at
//! its failure frame, then goes dormant (working, for now) with probability
//! `p_off` per frame and turns bad again with `p_on`.  The paper's events
//! (14) assume a failed actuator stays bad; with intermittency the system
//! state at each frame is finite, so P_S,N is the absorption probability of
//! a Markov chain, propagated frame by frame:
//!
//! - each actuator is healthy (H), failed and bad (A) or failed and dormant
//!   (D); it fails at frame k with the hazard P[T = k] / P[T >= k] (k <= N),
//!   into A;
//! - while the primary is selected, the test switches at frame k with
//!   probability P_D if the primary is bad at k and P_F otherwise (a dormant
//!   fault is invisible to the residual), and the switch is permanent;
//! - frame k is bad if the selected actuator is bad (Definition 2); N0 bad
//!   frames in a row that start at or before N fail the system.  Frames run to
//!   N + N0 − 1 so that such runs may end after the window, as in eq. (14).
//!
//! With both faults permanent the chain is eq. (14) for IID decisions, which
//! the tests check.

use crate::error::ReliabilityError;
use crate::failure::FailureTime;
use crate::fdi::SingleFrame;
use fdcert_gauss::CompensatedSum;
use serde::Serialize;

/// How a failed actuator's badness evolves after its failure frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Intermittency {
    /// P(dormant at k+1 | bad at k).
    pub p_off: f64,
    /// P(bad at k+1 | dormant at k).
    pub p_on: f64,
}

impl Intermittency {
    /// A fault that stays bad (seed 002's assumption).
    pub const PERMANENT: Intermittency = Intermittency { p_off: 0.0, p_on: 1.0 };

    fn check(self) -> Result<Self, ReliabilityError> {
        for (name, p) in [("p_off", self.p_off), ("p_on", self.p_on)] {
            if !(0.0..=1.0).contains(&p) {
                return Err(ReliabilityError::InvalidParameter { name, value: p, expected: "a probability in [0, 1]" });
            }
        }
        Ok(self)
    }
}

/// P_S,N with intermittent faults, split by which actuator is selected when
/// the N0-th bad frame in a row comes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IntermittentDuplex {
    /// The primary still selected: a missed (or intermittently hidden) failure.
    pub primary_selected: f64,
    /// The backup selected, after a detection or a false alarm.
    pub backup_selected: f64,
}

impl IntermittentDuplex {
    /// P_S,N.
    ///
    /// [ref: support]
    pub fn p_system(&self) -> f64 {
        self.primary_selected + self.backup_selected
    }
}

/// Actuator states.
const HEALTHY: usize = 0;
const BAD: usize = 1;
const DORMANT: usize = 2;

/// P_S,N of Definition 2 for intermittent faults and IID single-frame
/// decisions `frame`, by the chain of the module docs: O((N + N0) N0)
/// operations.
///
/// # Errors
/// The two laws on different windows, probabilities outside [0, 1],
/// `n0 = 0` or `n0 > N`.
///
/// # Accuracy
/// Every transition multiplies or adds non-negative numbers, and the absorbed
/// mass is summed with compensation, so P_S,N keeps a relative error of
/// about (N + N0) ulp (3.6e5 frames: below 1e-10); tests/intermittent.rs
/// checks eq. (14) to 1e-12 for permanent faults and a direct simulation of
/// the duplex for intermittent ones.
///
/// # Examples
/// ```
/// use fdcert_reliability::{FailureTime, Intermittency, intermittent_duplex, threshold_test};
/// let n = 360_000; // one hour at 100 Hz, MTBF 1000 h, f/σ = 3.5, H/σ = 5.03 (Hu and Seiler Sec. 5.4)
/// let act = FailureTime::from_mtbf(1000.0, 0.01, n).unwrap();
/// let test = threshold_test(5.03, 3.5).unwrap();
/// let permanent = intermittent_duplex(&act, &act, [Intermittency::PERMANENT; 2], test, 20).unwrap();
/// assert!((permanent.p_system() - 4.1e-4).abs() < 0.05e-4);
/// // The primary's fault bad a third of the time, in bursts of about 20 frames.
/// let bursts = Intermittency { p_off: 0.05, p_on: 0.025 };
/// let intermittent = intermittent_duplex(&act, &act, [bursts, Intermittency::PERMANENT], test, 20).unwrap();
/// assert!(intermittent.p_system() < permanent.p_system());
/// ```
///
/// [ref: seed002 Definition 2; beyond]
pub fn intermittent_duplex(
    primary: &FailureTime,
    backup: &FailureTime,
    activity: [Intermittency; 2],
    frame: SingleFrame,
    n0: u64,
) -> Result<IntermittentDuplex, ReliabilityError> {
    let n = primary.horizon();
    if backup.horizon() != n {
        return Err(ReliabilityError::HorizonMismatch {
            what: "backup failure time",
            expected: n,
            found: backup.horizon(),
        });
    }
    for (name, p) in [("p_f", frame.p_f), ("p_d", frame.p_d)] {
        if !(0.0..=1.0).contains(&p) {
            return Err(ReliabilityError::InvalidParameter { name, value: p, expected: "a probability in [0, 1]" });
        }
    }
    let [primary_activity, backup_activity] = [activity[0].check()?, activity[1].check()?];
    if n0 == 0 || n0 > n {
        return Err(ReliabilityError::InvalidParameter {
            name: "n0",
            value: n0 as f64,
            expected: "between 1 and the window's N frames",
        });
    }
    let runs = n0 as usize;
    let hazards = [hazards(primary), hazards(backup)];
    // before[p][b][run]: the primary selected; after[b][run]: the backup selected.
    let zeros = || std::array::from_fn::<_, 3, _>(|_| vec![0.0f64; runs]);
    let (mut before, mut after) = (std::array::from_fn::<_, 3, _>(|_| zeros()), zeros());
    let (mut next_before, mut next_after) = (before.clone(), after.clone());
    before[HEALTHY][HEALTHY][0] = 1.0;
    let (mut on_primary, mut on_backup) = (CompensatedSum::default(), CompensatedSum::default());
    for k in 1..=n + n0 - 1 {
        let h = hazards.each_ref().map(|hz| hz.get(k as usize - 1).copied().unwrap_or(0.0));
        let moves = [moves(h[0], primary_activity), moves(h[1], backup_activity)];
        // Hardware first: the states at frame k.
        next_before.iter_mut().flatten().chain(next_after.iter_mut()).for_each(|v| v.fill(0.0));
        for p in 0..3 {
            for b in 0..3 {
                for (p2, &mp) in moves[0][p].iter().enumerate().filter(|(_, m)| **m > 0.0) {
                    for (b2, &mb) in moves[1][b].iter().enumerate().filter(|(_, m)| **m > 0.0) {
                        for (dst, &src) in next_before[p2][b2].iter_mut().zip(&before[p][b]) {
                            *dst += src * mp * mb;
                        }
                    }
                }
            }
        }
        for b in 0..3 {
            for (b2, &mb) in moves[1][b].iter().enumerate().filter(|(_, m)| **m > 0.0) {
                for (dst, &src) in next_after[b2].iter_mut().zip(&after[b]) {
                    *dst += src * mb;
                }
            }
        }
        // Then the decision at frame k, and whether frame k is bad.
        before.iter_mut().flatten().chain(after.iter_mut()).for_each(|v| v.fill(0.0));
        for (p, row) in next_before.iter().enumerate() {
            let switch = if p == BAD { frame.p_d } else { frame.p_f };
            for (b, mass) in row.iter().enumerate() {
                for (run, &m) in mass.iter().enumerate().filter(|(_, m)| **m > 0.0) {
                    advance(&mut before[p][b], run, m * (1.0 - switch), p == BAD, &mut on_primary);
                    advance(&mut after[b], run, m * switch, b == BAD, &mut on_backup);
                }
            }
        }
        for (b, mass) in next_after.iter().enumerate() {
            for (run, &m) in mass.iter().enumerate().filter(|(_, m)| **m > 0.0) {
                advance(&mut after[b], run, m, b == BAD, &mut on_backup);
            }
        }
    }
    Ok(IntermittentDuplex { primary_selected: on_primary.value(), backup_selected: on_backup.value() })
}

/// Moves `mass` in run-length state `run` on by one frame that is bad or
/// not: a bad frame lengthens the run (the N0-th is a system failure, added
/// to `failed`), a good one ends it.  (A run that starts after N cannot
/// reach N0 frames by N + N0 − 1.)
fn advance(runs: &mut [f64], run: usize, mass: f64, bad: bool, failed: &mut CompensatedSum) {
    if bad {
        if run + 1 == runs.len() {
            failed.add(mass);
        } else {
            runs[run + 1] += mass;
        }
    } else {
        runs[0] += mass;
    }
}

/// P(state at k | state at k − 1) for one actuator with failure hazard `h`.
fn moves(h: f64, a: Intermittency) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    m[HEALTHY][HEALTHY] = 1.0 - h;
    m[HEALTHY][BAD] = h;
    m[BAD][BAD] = 1.0 - a.p_off;
    m[BAD][DORMANT] = a.p_off;
    m[DORMANT][DORMANT] = 1.0 - a.p_on;
    m[DORMANT][BAD] = a.p_on;
    m
}

/// P[T = k | T >= k] for k = 1..=N: the law's hazard (q for a geometric law),
/// from suffix sums of the pmf.
fn hazards(law: &FailureTime) -> Vec<f64> {
    let n = law.horizon();
    if let Some(q) = law.per_frame_q() {
        return vec![q; n as usize];
    }
    let mut at_least = CompensatedSum::default();
    at_least.add(law.survives());
    let mut out = vec![0.0; n as usize];
    for k in (1..=n).rev() {
        let p = law.pmf(k);
        at_least.add(p);
        let s = at_least.value();
        out[k as usize - 1] = if s > 0.0 { (p / s).min(1.0) } else { 0.0 };
    }
    out
}
