//! Robust accommodation of a failed sensor (seed 003 Appendix B, eqs.
//! (B-3)-(B-6)): a parity relation written as an ARMA model of sensor i,
//! y_i(k) = Σ_{j=1}^{p} ω_j y_i(k−j) + Σ_{l≠i} Σ_{j=0}^{p} μ_{lj} y_l(k−j),
//! drives a closed-loop estimate in normal operation and an open-loop one
//! once sensor i is declared failed.

use crate::error::{DetectError, invalid, require_len};
use fdcert_parity::ParityCheck;
use std::collections::VecDeque;

/// The estimator of one sensor from one parity relation over outputs only.
#[derive(Debug, Clone)]
pub struct SensorEstimator {
    sensor: usize,
    omega: Vec<f64>,
    mu: Vec<Vec<f64>>,
    blend: f64,
    failed: bool,
    own: VecDeque<f64>,
    others: VecDeque<Vec<f64>>,
}

impl SensorEstimator {
    /// From a check of order p over NO outputs and no controls (A-2-63):
    /// ω_j = −g_{(p−j)i}/g_{pi}, μ_{lj} = −g_{(p−j)l}/g_{pi}; K ∈ [0, 1] is the
    /// closed-loop blending gain of eq. (B-4) (unspecified in the report).
    ///
    /// # Errors
    /// A check with controls, a bad sensor index, a zero coefficient of
    /// y_i(k) (the relation is not of order p in y_i), or K outside [0, 1].
    ///
    /// [ref: seed003 eqs. (B-3)-(B-4)]
    pub fn new(check: &ParityCheck, sensor: usize, blend: f64) -> Result<Self, DetectError> {
        let w = &check.window;
        require_len("parity check coefficients (the window's length)", w.len(), check.coefficients.len())?;
        require_len("parity check controls (accommodation uses output relations)", 0, w.controls)?;
        if sensor >= w.outputs {
            return Err(DetectError::Dimension { what: "sensor index (0-based)", expected: w.outputs, found: sensor });
        }
        if !(0.0..=1.0).contains(&blend) {
            return Err(invalid("blending gain K", blend, "in [0, 1]"));
        }
        let p = w.order;
        let g = |age: usize, l: usize| check.coefficients[w.output_index(age, l)];
        let lead = g(p, sensor);
        if lead.abs() < 1e-12 {
            return Err(invalid("coefficient of y_i(k)", lead, "non-zero"));
        }
        // Sample k − j is age p − j from the oldest.
        let omega = (1..=p).map(|j| -g(p - j, sensor) / lead).collect();
        let mu = (0..=p)
            .map(|j| (0..w.outputs).map(|l| if l == sensor { 0.0 } else { -g(p - j, l) / lead }).collect())
            .collect();
        Ok(SensorEstimator {
            sensor,
            omega,
            mu,
            blend,
            failed: false,
            own: VecDeque::from(vec![0.0; p]),
            others: VecDeque::from(vec![vec![0.0; w.outputs]; p]),
        })
    }

    /// Declares the sensor failed: from now on the estimate is open loop (eq. (B-6)).
    ///
    /// [ref: seed003 eq. (B-6)]
    pub fn declare_failed(&mut self) {
        self.failed = true;
    }

    /// Feeds y(k) (all sensors; y_i is ignored once failed) and returns ŷ_i(k):
    /// ȳ_i(k) = Σ ω_j ŷ_i(k−j) + Σ_{l≠i} Σ_j μ_lj y_l(k−j) (eq. (B-5)), then
    /// ŷ_i = ȳ_i + K (y_i − ȳ_i) in normal operation (eq. (B-4)), ŷ_i = ȳ_i once failed.
    ///
    /// # Errors
    /// `y` of the wrong length.
    ///
    /// [ref: seed003 eqs. (B-4)-(B-5)]
    pub fn step(&mut self, y: &[f64]) -> Result<f64, DetectError> {
        require_len("output vector", self.mu[0].len(), y.len())?;
        self.others.push_front(y.to_vec());
        let p = self.omega.len();
        let ar: f64 = (0..p).map(|j| self.omega[j] * self.own[j]).sum();
        let ma: f64 = (0..=p).map(|j| self.mu[j].iter().zip(&self.others[j]).map(|(m, v)| m * v).sum::<f64>()).sum();
        let predicted = ar + ma;
        let estimate = if self.failed { predicted } else { predicted + self.blend * (y[self.sensor] - predicted) };
        self.others.truncate(p + 1);
        if p > 0 {
            self.own.push_front(estimate);
            self.own.truncate(p);
        }
        Ok(estimate)
    }
}
