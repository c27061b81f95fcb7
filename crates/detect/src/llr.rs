//! The windowed log-likelihood-ratio statistic of seed 003 eq. (5-5):
//! ℓ_i = m_iᵀ C⁻¹ v_q(k) − ½ m_iᵀ C⁻¹ m_i over the stacked residual window
//! v_q(k) = [v(k−q); …; v(k)] (eq. (5-1)), with the moment-matched mean m_i
//! (eqs. (5-6)-(5-7)) and covariance C (eqs. (5-8)-(5-11)) of the window.

use crate::error::{DetectError, require_len};
use crate::linalg::{inverse_spd, quadratic};
use fdcert_linsys::faer::{Mat, MatRef};
use std::collections::VecDeque;

/// The block-Toeplitz covariance of [v(k−q); …; v(k)] from the lag
/// covariances C^i = E[(v(k+i) − v̄)(v(k) − v̄)ᵀ], i = 0..=q (eq. (5-9)).
///
/// # Errors
/// Fewer than q + 1 lags or lags of different sizes.
///
/// [ref: seed003 eq. (5-9)]
pub fn window_covariance(lags: &[Mat<f64>], q: usize) -> Result<Mat<f64>, DetectError> {
    if lags.len() <= q {
        return Err(DetectError::Dimension {
            what: "lag covariances (lags 0..=q)",
            expected: q + 1,
            found: lags.len(),
        });
    }
    let t = lags[0].nrows();
    for c in &lags[..=q] {
        require_len("lag covariance size", t, c.nrows())?;
    }
    // Block (a, b) = E[v(k−q+a) v(k−q+b)ᵀ] = C^{a−b} (a >= b), (C^{b−a})ᵀ otherwise.
    Ok(Mat::from_fn((q + 1) * t, (q + 1) * t, |r, c| {
        let (a, b) = (r / t, c / t);
        if a >= b { lags[a - b][(r % t, c % t)] } else { lags[b - a][(c % t, r % t)] }
    }))
}

/// The statistic, over a sliding window of q + 1 residual vectors.
#[derive(Debug, Clone)]
pub struct WindowedLlr {
    gain: Vec<f64>,
    offset: f64,
    dim: usize,
    buffer: VecDeque<Vec<f64>>,
    depth: usize,
}

impl WindowedLlr {
    /// ℓ for the stacked mean `mean` ((q+1)·t, oldest first) and the window
    /// covariance `covariance`, for residual vectors of dimension `dim`.
    ///
    /// # Errors
    /// Sizes that disagree, or a covariance that is not positive definite.
    ///
    /// [ref: seed003 eqs. (5-1)-(5-11)]
    pub fn new(mean: &[f64], covariance: MatRef<'_, f64>, dim: usize) -> Result<Self, DetectError> {
        require_len("LLR covariance rows", mean.len(), covariance.nrows())?;
        if dim == 0 || mean.len() % dim != 0 {
            return Err(DetectError::Dimension {
                what: "LLR window (a multiple of the residual dimension)",
                expected: dim,
                found: mean.len(),
            });
        }
        let w = inverse_spd("LLR window covariance", covariance)?;
        let n = mean.len();
        let gain = (0..n).map(|i| (0..n).map(|j| w[(i, j)] * mean[j]).sum()).collect();
        Ok(WindowedLlr {
            gain,
            offset: 0.5 * quadratic(mean, w.as_ref()),
            dim,
            buffer: VecDeque::new(),
            depth: n / dim,
        })
    }

    /// Feeds v(k); returns ℓ once the window is full.
    ///
    /// # Errors
    /// `v` of the wrong dimension.
    ///
    /// [ref: seed003 eqs. (5-1)-(5-11)]
    pub fn step(&mut self, v: &[f64]) -> Result<Option<f64>, DetectError> {
        require_len("residual vector", self.dim, v.len())?;
        self.buffer.push_back(v.to_vec());
        if self.buffer.len() > self.depth {
            self.buffer.pop_front();
        }
        if self.buffer.len() < self.depth {
            return Ok(None);
        }
        let dot: f64 = self.buffer.iter().flatten().zip(&self.gain).map(|(x, g)| x * g).sum();
        Ok(Some(dot - self.offset))
    }
}
