//! The layout of a parity window of order p: Z(k) = [y(k−p); …; y(k); u(k−p);
//! …; u(k)], oldest first, outputs then controls (seed 003 eqs. (4-3)-(4-7),
//! (C-4a); DESIGN's ordering), and the bias directions b_j of eq. (C-9).

use crate::error::{ParityError, require_len};

/// A window of order p over `outputs` sensors and `controls` inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Window {
    /// The order p: the window spans p + 1 samples.
    pub order: usize,
    /// Number of sensors NO.
    pub outputs: usize,
    /// Number of controls NC.
    pub controls: usize,
}

impl Window {
    /// The window of order `order` over NO outputs and NC controls.
    ///
    /// [ref: seed003 eqs. (4-3)-(4-7)]
    pub fn new(order: usize, outputs: usize, controls: usize) -> Self {
        Window { order, outputs, controls }
    }

    /// Its length (p + 1)(NO + NC).
    ///
    /// [ref: support]
    pub fn len(&self) -> usize {
        (self.order + 1) * (self.outputs + self.controls)
    }

    /// True when the window holds no signal at all.
    ///
    /// [ref: support]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index of sensor `j` at sample k − p + `age_from_oldest`.
    ///
    /// [ref: support]
    pub fn output_index(&self, age_from_oldest: usize, j: usize) -> usize {
        age_from_oldest * self.outputs + j
    }

    /// Index of control `j` at sample k − p + `age_from_oldest`.
    ///
    /// [ref: support]
    pub fn control_index(&self, age_from_oldest: usize, j: usize) -> usize {
        (self.order + 1) * self.outputs + age_from_oldest * self.controls + j
    }

    /// b_j of eq. (C-9): a unit entry for sensor j in every sample of the
    /// output part, zeros for the controls: the direction a bias of sensor j
    /// takes in the window.
    ///
    /// # Errors
    /// `sensor` >= NO.
    ///
    /// [ref: seed003 eq. (C-9)]
    pub fn bias_direction(&self, sensor: usize) -> Result<Vec<f64>, ParityError> {
        if sensor >= self.outputs {
            return Err(ParityError::Dimension {
                what: "sensor index (0-based)",
                expected: self.outputs,
                found: sensor,
            });
        }
        let mut b = vec![0.0; self.len()];
        for age in 0..=self.order {
            b[self.output_index(age, sensor)] = 1.0;
        }
        Ok(b)
    }

    /// The sensor-bias sensitivities c_j = wᵀ b_j of a window vector, one per
    /// sensor (eq. (C-14a): the sum of the coefficients of sensor j).
    ///
    /// # Errors
    /// `w` has the wrong length.
    ///
    /// [ref: seed003 eq. (C-14a)]
    pub fn bias_sensitivities(&self, w: &[f64]) -> Result<Vec<f64>, ParityError> {
        require_len("parity vector", self.len(), w.len())?;
        Ok((0..self.outputs).map(|j| (0..=self.order).map(|age| w[self.output_index(age, j)]).sum()).collect())
    }

    /// The vector `w` of this window written in the longer window `target`
    /// (same signals, order >= this one): zeros for the older samples.  This is
    /// exact: a relation of order p is one of order p' >= p that ignores the
    /// first p' − p samples.
    ///
    /// # Errors
    /// `w` has the wrong length, or `target` is shorter or over other signals.
    ///
    /// [ref: support]
    pub fn embed(&self, w: &[f64], target: &Window) -> Result<Vec<f64>, ParityError> {
        require_len("parity vector", self.len(), w.len())?;
        require_len("window outputs", self.outputs, target.outputs)?;
        require_len("window controls", self.controls, target.controls)?;
        if target.order < self.order {
            return Err(ParityError::Dimension {
                what: "target window order",
                expected: self.order,
                found: target.order,
            });
        }
        let shift = target.order - self.order;
        let mut out = vec![0.0; target.len()];
        for age in 0..=self.order {
            for j in 0..self.outputs {
                out[target.output_index(age + shift, j)] = w[self.output_index(age, j)];
            }
            for j in 0..self.controls {
                out[target.control_index(age + shift, j)] = w[self.control_index(age, j)];
            }
        }
        Ok(out)
    }
}
