//! A weighted window over one output: the system whose output o is
//! s_k = Σ_{i<L} w_i y_{o,k−i} (y_j = 0 for j < 0), the other outputs as they
//! were.  The windowed likelihood-ratio tests of fdcert-faultchain and
//! fdcert-certify are threshold tests on such an output.
//!
//! The L − 1 past values are states of a delay line, d_{i,k} = y_{o,k−i}:
//!
//! ```text
//! x_{k+1}   = A x_k + B u_k
//! d_{1,k+1} = C_o x_k + D_o u_k            (= y_{o,k})
//! d_{i,k+1} = d_{i−1,k}                    (i = 2..L−1)
//! s_k       = w_0 (C_o x_k + D_o u_k) + Σ_{i≥1} w_i d_{i,k}
//! ```
//!
//! The delay line starts at 0, which is the convention y_j = 0 for j < 0.

use crate::error::LinsysError;
use crate::simulate::StepMatrices;
use crate::statespace::StateSpace;
use faer::Mat;

/// The step matrices (Ā, B̄, C̄, D̄) of the windowed system, states [x; d_1 … d_{L−1}].
///
/// # Errors
/// [`LinsysError::InvalidParameter`] for no weights, a non-finite weight or
/// an output index outside the system's outputs.
///
/// # Accuracy
/// Exact: the new matrices are copies of the old entries, zeros, ones and
/// the products w_0·C_o, w_0·D_o (one rounding each).
///
/// [ref: beyond]
pub fn windowed_output_step(
    step: StepMatrices<'_>,
    output: usize,
    weights: &[f64],
) -> Result<[Mat<f64>; 4], LinsysError> {
    let (n, m, p) = (step.a.nrows(), step.b.ncols(), step.c.nrows());
    check_window(output, p, weights)?;
    let delays = weights.len() - 1;
    let total = n + delays;
    let a = Mat::from_fn(total, total, |i, j| match (i < n, j < n) {
        (true, true) => step.a[(i, j)],
        (true, false) => 0.0,
        // d_1 takes y_o's state part; d_i takes d_{i−1}.
        (false, true) => {
            if i == n {
                step.c[(output, j)]
            } else {
                0.0
            }
        }
        (false, false) => {
            if i > n && j == i - 1 {
                1.0
            } else {
                0.0
            }
        }
    });
    let b = Mat::from_fn(total, m, |i, j| match i {
        _ if i < n => step.b[(i, j)],
        _ if i == n => step.d[(output, j)],
        _ => 0.0,
    });
    let c = Mat::from_fn(p, total, |i, j| match (i == output, j < n) {
        (false, true) => step.c[(i, j)],
        (false, false) => 0.0,
        (true, true) => weights[0] * step.c[(i, j)],
        (true, false) => weights[j - n + 1],
    });
    let d = Mat::from_fn(p, m, |i, j| if i == output { weights[0] * step.d[(i, j)] } else { step.d[(i, j)] });
    Ok([a, b, c, d])
}

fn check_window(output: usize, outputs: usize, weights: &[f64]) -> Result<(), LinsysError> {
    if weights.is_empty() {
        return Err(LinsysError::InvalidParameter { name: "window length", value: 0.0, expected: "at least 1" });
    }
    if let Some(&w) = weights.iter().find(|w| !w.is_finite()) {
        return Err(LinsysError::InvalidParameter { name: "window weight", value: w, expected: "finite" });
    }
    if output >= outputs {
        return Err(LinsysError::InvalidParameter {
            name: "windowed output",
            value: output as f64,
            expected: "an index below the number of outputs",
        });
    }
    Ok(())
}

impl StateSpace {
    /// This system with output `output` replaced by Σ_{i<L} w_i y_{output,k−i}
    /// (see the module docs; [`windowed_output_step`] gives the matrices).
    /// The input and output groups and dt are kept; the delay states come
    /// after the system's own.
    ///
    /// # Errors
    /// Those of [`windowed_output_step`].
    ///
    /// # Examples
    /// A three-step mean of a white input is its own impulse response:
    /// ```
    /// use fdcert_linsys::{StateSpace, faer::mat};
    /// let g = StateSpace::gain(mat![[1.0]].as_ref(), 1.0).unwrap();
    /// let w = g.with_output_window(0, &[1.0 / 3.0; 3]).unwrap();
    /// assert_eq!(w.n_states(), 2);
    /// assert!((fdcert_linsys::h2_norm(&w).unwrap().powi(2) - 1.0 / 3.0).abs() < 1e-15);
    /// ```
    ///
    /// [ref: beyond]
    pub fn with_output_window(&self, output: usize, weights: &[f64]) -> Result<StateSpace, LinsysError> {
        let step = StepMatrices { a: self.a(), b: self.b(), c: self.c(), d: self.d() };
        let [a, b, c, d] = windowed_output_step(step, output, weights)?;
        let mut out = StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), self.dt())?;
        out.set_groups(self.input_groups().to_vec(), self.output_groups().to_vec());
        Ok(out)
    }
}
