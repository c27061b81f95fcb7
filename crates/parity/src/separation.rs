//! Parity relations that maximise the separation of two hypotheses (seed 003
//! Sec. 4 "Identification of sensor bias failures of known magnitude" and
//! "… noise variance and scale factor failures"; Appendix A-3, Theorems 3.1
//! and 3.2).

use crate::error::{ParityError, require_len};
use crate::linalg::{cholesky, cholesky_solve, column, forward_solve, symmetric_eigen};
use fdcert_linsys::faer::{Mat, MatRef};

/// The optimal single relation for a mean change Δ under a common covariance
/// C (eq. (4-21), Theorem 3.1): w ∝ C⁻¹ Δ, scaled to unit length, with the
/// distances it achieves, I = ½ d², J = d², B = d²/8, d² = Δᵀ C⁻¹ Δ (the
/// printed "M = ½J = B" should read I = ½J = 4B, docs/papers/seed003.md R17).
#[derive(Debug, Clone, PartialEq)]
pub struct MeanSeparation {
    /// w = C⁻¹Δ / ‖C⁻¹Δ‖.
    pub w: Vec<f64>,
    /// d² = Δᵀ C⁻¹ Δ, the largest (wᵀΔ)² / wᵀCw over all w.
    pub mahalanobis: f64,
    /// I-divergence ½ d².
    pub i_divergence: f64,
    /// J-divergence d².
    pub j_divergence: f64,
    /// Bhattacharyya distance d²/8.
    pub bhattacharyya: f64,
}

/// See [`MeanSeparation`].
///
/// # Errors
/// Mismatched sizes, C not positive definite, or Δ = 0.
///
/// [ref: seed003 eq. (4-21); seed003 Theorem 3.1]
pub fn mean_separation(covariance: MatRef<'_, f64>, delta: &[f64]) -> Result<MeanSeparation, ParityError> {
    require_len("covariance rows", delta.len(), covariance.nrows())?;
    let l = cholesky("covariance C", covariance)?;
    let x = cholesky_solve(l.as_ref(), column(delta).as_ref());
    let d2: f64 = (0..delta.len()).map(|i| x[(i, 0)] * delta[i]).sum();
    let norm = (0..x.nrows()).map(|i| x[(i, 0)].powi(2)).sum::<f64>().sqrt();
    if norm.is_nan() || norm <= 0.0 {
        return Err(crate::error::invalid("‖Δ‖ (mean change)", 0.0, "non-zero"));
    }
    Ok(MeanSeparation {
        w: (0..x.nrows()).map(|i| x[(i, 0)] / norm).collect(),
        mahalanobis: d2,
        i_divergence: 0.5 * d2,
        j_divergence: d2,
        bhattacharyya: d2 / 8.0,
    })
}

/// Which distance a covariance-change parity maximises; it decides which
/// generalized eigenvalues λ of C_F g = λ C_N g are kept.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Divergence {
    /// J-divergence and Bhattacharyya distance: the largest λ + 1/λ (Theorem
    /// 3.2, eq. (A-3-86)).  The main text's "smallest" (eq. (4-22)) picks the
    /// least separating directions.
    JOrBhattacharyya,
    /// I-divergence I_FN: the largest λ − ln λ (the paper's "largest λ" misses
    /// λ → 0, where λ − ln λ − 1 is large too; docs/papers/seed003.md R3).
    I,
}

/// The optimal t relations for a covariance change C_N → C_F with equal means
/// (eq. (4-22), Theorem 3.2), and the distances they achieve.
#[derive(Debug, Clone, PartialEq)]
pub struct CovarianceSeparation {
    /// G (n × t): unit-length generalized eigenvectors, in the order kept.
    pub g: Mat<f64>,
    /// Their generalized eigenvalues λ (Σ_F = λ Σ_N along each).
    pub eigenvalues: Vec<f64>,
    /// J* = ½ Σ (λ + 1/λ − 2) (eq. (A-3-87a)).
    pub j_divergence: f64,
    /// B* = ½ Σ ln[(√λ + 1/√λ)/2] (eq. (A-3-87b), corrected).
    pub bhattacharyya: f64,
    /// I* = ½ Σ (λ − ln λ − 1) (eq. (A-3-87c)).
    pub i_divergence: f64,
}

/// See [`CovarianceSeparation`].  The pencil is solved as a symmetric-definite
/// problem: with C_N = L Lᵀ, the eigenvectors u of L⁻¹ C_F L⁻ᵀ give g = L⁻ᵀ u.
///
/// # Errors
/// Mismatched sizes, C_N or C_F not positive definite, t = 0 or t > n.
///
/// [ref: seed003 eq. (4-22); seed003 Theorem 3.2]
pub fn covariance_separation(
    c_normal: MatRef<'_, f64>,
    c_failed: MatRef<'_, f64>,
    t: usize,
    divergence: Divergence,
) -> Result<CovarianceSeparation, ParityError> {
    let n = c_normal.nrows();
    require_len("C_F rows", n, c_failed.nrows())?;
    require_len("C_F columns", n, c_failed.ncols())?;
    if t == 0 || t > n {
        return Err(ParityError::TooManyChecks { requested: t, available: n });
    }
    let l = cholesky("C_N", c_normal)?;
    cholesky("C_F", c_failed)?;
    let y = forward_solve(l.as_ref(), c_failed);
    let m = forward_solve(l.as_ref(), y.transpose());
    let (values, u) = symmetric_eigen("L⁻¹ C_F L⁻ᵀ", m.as_ref())?;
    let score = |lam: f64| match divergence {
        Divergence::JOrBhattacharyya => lam + 1.0 / lam,
        Divergence::I => lam - lam.ln(),
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| score(values[b]).total_cmp(&score(values[a])));
    order.truncate(t);
    // g = L⁻ᵀ u: back substitution with Lᵀ.
    let mut g = Mat::<f64>::zeros(n, t);
    for (col, &k) in order.iter().enumerate() {
        let mut x: Vec<f64> = (0..n).map(|i| u[(i, k)]).collect();
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|r| l[(r, i)] * x[r]).sum();
            x[i] = (x[i] - s) / l[(i, i)];
        }
        let norm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        for i in 0..n {
            g[(i, col)] = x[i] / norm;
        }
    }
    let kept: Vec<f64> = order.iter().map(|&k| values[k]).collect();
    Ok(CovarianceSeparation {
        g,
        j_divergence: 0.5 * kept.iter().map(|l| l + 1.0 / l - 2.0).sum::<f64>(),
        bhattacharyya: 0.5 * kept.iter().map(|l| ((l.sqrt() + 1.0 / l.sqrt()) / 2.0).ln()).sum::<f64>(),
        i_divergence: 0.5 * kept.iter().map(|l| l - l.ln() - 1.0).sum::<f64>(),
        eigenvalues: kept,
    })
}
