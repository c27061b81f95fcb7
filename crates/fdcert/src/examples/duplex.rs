//! The duplex actuator example of seed 002, Sec. 5: two actuators with an
//! MTBF of 1000 h, sampled at 100 Hz, a system failure after N0 = 20
//! consecutive bad frames, over one hour (N = 3.6e5), and the threshold test
//! of Sec. 4.1 on a residual with IID Gaussian noise.

use fdcert_reliability::{ReliabilityError, ThresholdDuplex, ThresholdEvaluation, single_actuator, triplex};
use serde::Serialize;

/// The parameters of a duplex example in the paper's units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DuplexExample {
    /// MTBF of the primary actuator, hours.
    pub mtbf_hours: f64,
    /// MTBF of the backup actuator, hours.
    pub backup_mtbf_hours: f64,
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// Consecutive bad frames that make a system failure.
    pub n0: u64,
    /// Length of the analysis window, hours.
    pub hours: f64,
}

/// Seed 002, Sec. 5.1.
pub const PAPER: DuplexExample =
    DuplexExample { mtbf_hours: 1000.0, backup_mtbf_hours: 1000.0, rate_hz: 100.0, n0: 20, hours: 1.0 };

impl DuplexExample {
    /// N, the window in frames: hours × 3600 × rate, rounded.
    ///
    /// # Errors
    /// A non-positive, non-finite or too long window (N below 1 or above 1e15).
    ///
    /// [ref: support]
    pub fn frames(&self) -> Result<u64, ReliabilityError> {
        let n = self.hours * 3600.0 * self.rate_hz;
        if !(n.is_finite() && (0.5..=1e15).contains(&n)) {
            return Err(ReliabilityError::InvalidParameter {
                name: "hours × 3600 × rate_hz",
                value: n,
                expected: "a window of 1 to 1e15 frames",
            });
        }
        Ok(n.round() as u64)
    }

    /// Per-frame failure probability of an actuator with the given MTBF:
    /// q = 1 - exp(-Δt/MTBF) (seed 002 Sec. 2.2).
    ///
    /// [ref: seed002 eq. (3)]
    pub fn q_of(&self, mtbf_hours: f64) -> f64 {
        -(-1.0 / (self.rate_hz * mtbf_hours * 3600.0)).exp_m1()
    }

    /// The duplex system of the example.
    ///
    /// # Errors
    /// Parameters out of range (a non-positive MTBF or rate, N0 = 0, …).
    ///
    /// [ref: seed002 Sec. 5.1]
    pub fn system(&self) -> Result<ThresholdDuplex, ReliabilityError> {
        for (name, value) in
            [("mtbf_hours", self.mtbf_hours), ("backup_mtbf_hours", self.backup_mtbf_hours), ("rate_hz", self.rate_hz)]
        {
            if !(value > 0.0 && value.is_finite()) {
                return Err(ReliabilityError::InvalidParameter { name, value, expected: "positive and finite" });
            }
        }
        ThresholdDuplex::new(self.q_of(self.mtbf_hours), self.q_of(self.backup_mtbf_hours), self.n0, self.frames()?)
    }

    /// The single-actuator benchmark q̂ of Sec. 5.1 (primary actuator's MTBF).
    ///
    /// [ref: seed002 Sec. 5.1]
    pub fn single_benchmark(&self) -> Result<f64, ReliabilityError> {
        single_actuator(self.q_of(self.mtbf_hours), self.frames()?)
    }

    /// The triplex benchmark 3(1 - q̂)q̂² + q̂³ of Sec. 5.1.
    ///
    /// [ref: seed002 Sec. 5.1]
    pub fn triplex_benchmark(&self) -> Result<f64, ReliabilityError> {
        triplex(self.q_of(self.mtbf_hours), self.frames()?)
    }
}

/// `count` evenly spaced values from `lo` to `hi`.
///
/// [ref: support]
pub fn grid(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    let steps = count.max(2) - 1;
    (0..=steps).map(|i| lo + (hi - lo) * i as f64 / steps as f64).collect()
}

/// P_S,N against H/σ for one fault level (seed 002 Fig. 3).
///
/// # Errors
/// A negative threshold or a non-finite fault.
///
/// [ref: seed002 Fig. 3]
pub fn threshold_sweep(
    system: &ThresholdDuplex,
    f_over_sigma: f64,
    thresholds: &[f64],
) -> Result<Vec<ThresholdEvaluation>, ReliabilityError> {
    thresholds.iter().map(|&h| system.evaluate(h, f_over_sigma)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_window_and_rate() {
        assert_eq!(PAPER.frames().unwrap(), 360_000);
        assert!((PAPER.q_of(1000.0) / 2.777_777_774_e-9 - 1.0).abs() < 1e-9);
        let bad = DuplexExample { rate_hz: -1.0, ..PAPER };
        assert!(bad.system().is_err());
    }
}
