//! Parity relations that maximise the separation of two hypotheses (seed 003
//! Sec. 4 "Identification of sensor bias failures of known magnitude" and
//! "… noise variance and scale factor failures"; Appendix A-3, Theorems 3.1
//! and 3.2; the general failure modes of eqs. (A-3-102)-(A-3-108)).

use crate::distance::{Gaussian, bhattacharyya, i_divergence, j_divergence};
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
    let (values, f) = simultaneous_diagonalizer(c_normal, c_failed)?;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| covariance_score(divergence, values[b]).total_cmp(&covariance_score(divergence, values[a])));
    order.truncate(t);
    let g = unit_columns(&f, &order);
    let kept: Vec<f64> = order.iter().map(|&k| values[k]).collect();
    Ok(CovarianceSeparation {
        g,
        j_divergence: 0.5 * kept.iter().map(|l| l + 1.0 / l - 2.0).sum::<f64>(),
        bhattacharyya: 0.5 * kept.iter().map(|l| ((l.sqrt() + 1.0 / l.sqrt()) / 2.0).ln()).sum::<f64>(),
        i_divergence: 0.5 * kept.iter().map(|l| l - l.ln() - 1.0).sum::<f64>(),
        eigenvalues: kept,
    })
}

/// The generalized eigenvalues λ of C_F f = λ C_N f and the eigenvectors as
/// columns of F, scaled so that Fᵀ C_N F = I and Fᵀ C_F F = Λ (eq. (A-3-102):
/// the report's rows of F are these columns).  With C_N = L Lᵀ, the
/// eigenvectors u of L⁻¹ C_F L⁻ᵀ give f = L⁻ᵀ u.
fn simultaneous_diagonalizer(
    c_normal: MatRef<'_, f64>,
    c_failed: MatRef<'_, f64>,
) -> Result<(Vec<f64>, Mat<f64>), ParityError> {
    let n = c_normal.nrows();
    let l = cholesky("C_N", c_normal)?;
    cholesky("C_F", c_failed)?;
    let y = forward_solve(l.as_ref(), c_failed);
    let m = forward_solve(l.as_ref(), y.transpose());
    let (values, u) = symmetric_eigen("L⁻¹ C_F L⁻ᵀ", m.as_ref())?;
    // f = L⁻ᵀ u: back substitution with Lᵀ.
    let mut f = Mat::<f64>::zeros(n, n);
    for k in 0..n {
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|r| l[(r, i)] * f[(r, k)]).sum();
            f[(i, k)] = (u[(i, k)] - s) / l[(i, i)];
        }
    }
    Ok((values, f))
}

/// The covariance-only selection score of an eigenvalue (Theorem 3.2).
fn covariance_score(divergence: Divergence, lam: f64) -> f64 {
    match divergence {
        Divergence::JOrBhattacharyya => lam + 1.0 / lam,
        Divergence::I => lam - lam.ln(),
    }
}

/// The columns `picked` of F, each scaled to unit length.
fn unit_columns(f: &Mat<f64>, picked: &[usize]) -> Mat<f64> {
    let n = f.nrows();
    let norms: Vec<f64> = picked.iter().map(|&k| (0..n).map(|i| f[(i, k)].powi(2)).sum::<f64>().sqrt()).collect();
    Mat::from_fn(n, picked.len(), |i, c| f[(i, picked[c])] / norms[c])
}

/// Which distance the general recipe maximises: in the general case J and
/// B weigh the mean and the covariance differently, so they are separate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criterion {
    /// The J-divergence (eqs. (A-3-103)-(A-3-104)).
    J,
    /// The Bhattacharyya distance (eqs. (A-3-105)-(A-3-106)).
    Bhattacharyya,
    /// The I-divergence I_FN (eqs. (A-3-107)-(A-3-108)).
    I,
}

impl Criterion {
    /// The criterion's value along one simultaneously diagonalizing
    /// direction with C_N-variance 1, C_F-variance λ and mean change d:
    /// J = ½[(1 + 1/λ) d² + λ + 1/λ − 2], B = ¼ d²/(1 + λ) + ½ ln[(√λ + 1/√λ)/2],
    /// I = ½(d² + λ − ln λ − 1).  The print's (A-3-104) drops the ½ and
    /// (A-3-108) has + ln λ (docs/papers/seed003.md R22); these are the
    /// one-dimensional cases of eqs. (A-3-17), (4-19), (4-14).
    ///
    /// [ref: seed003 eqs. (A-3-103)-(A-3-108)]
    pub fn contribution(self, lambda: f64, d: f64) -> f64 {
        let d2 = d * d;
        match self {
            Criterion::J => 0.5 * ((1.0 + 1.0 / lambda) * d2 + lambda + 1.0 / lambda - 2.0),
            Criterion::Bhattacharyya => {
                0.25 * d2 / (1.0 + lambda) + 0.5 * ((lambda.sqrt() + 1.0 / lambda.sqrt()) / 2.0).ln()
            }
            Criterion::I => 0.5 * (d2 + lambda - lambda.ln() - 1.0),
        }
    }

    fn divergence(self) -> Divergence {
        match self {
            Criterion::J | Criterion::Bhattacharyya => Divergence::JOrBhattacharyya,
            Criterion::I => Divergence::I,
        }
    }

    /// The criterion between N(Δ, C_F) (failure) and N(0, C_N) (normal), by
    /// the determinant formulas of [`crate::distance`].
    fn exact(self, failed: &Gaussian, normal: &Gaussian) -> Result<f64, ParityError> {
        match self {
            Criterion::J => j_divergence(failed, normal),
            Criterion::Bhattacharyya => bhattacharyya(failed, normal),
            Criterion::I => i_divergence(failed, normal),
        }
    }
}

/// How the general recipe picks its t relations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GeneralChoice {
    /// The t eigen-directions of (A-3-102) with the largest contributions
    /// (A-3-103, A-3-105, A-3-107): G simultaneously diagonalizes C_N and
    /// C_F, and the distance is the sum of the contributions.
    Eigen,
    /// "When the mean related term is dominant": the first relation by
    /// eq. (A-3-70) with C = (C_N + C_F)/2, w ∝ C⁻¹Δ, then the t − 1
    /// eigen-directions by the covariance score of Theorem 3.2 (A-3-86).
    /// The columns are not orthogonal, and the distance is computed exactly.
    MeanFirst,
}

/// t parity relations for a failure that changes both the mean (by Δ) and
/// the covariance (C_N → C_F) of the window: the report's suboptimal
/// recipe, in place of a gradient search it does not give.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralSeparation {
    /// G (n × t): unit-length relations, in the order chosen.
    pub g: Mat<f64>,
    /// λ_r of each eigen-direction kept (for `MeanFirst`, of columns 2 … t).
    pub eigenvalues: Vec<f64>,
    /// d_r = f_rᵀ Δ of the same directions, f_r scaled so that f_rᵀ C_N f_r = 1.
    pub mean_components: Vec<f64>,
    /// The criterion between N(GᵀΔ, GᵀC_F G) and N(0, GᵀC_N G): for `Eigen`
    /// the sum of the kept contributions (A-3-104, A-3-106, A-3-108
    /// corrected), for `MeanFirst` by the determinant formulas.
    pub distance: f64,
}

/// See [`GeneralSeparation`].  Accuracy: that of the symmetric
/// eigen-decomposition of L⁻¹ C_F L⁻ᵀ; tests find the sum of the
/// contributions equal to the determinant formulas within 1e-9 relative
/// (the asserted tolerance) on random 4 × 4 covariance pairs.
///
/// # Errors
/// Mismatched sizes, C_N or C_F not positive definite, t = 0 or t > n,
/// non-finite Δ; for `MeanFirst` also Δ = 0, or a first relation that
/// lies in the span of the eigen-directions (Gᵀ C G singular).
///
/// [ref: seed003 eqs. (A-3-102)-(A-3-108)]
pub fn general_separation(
    c_normal: MatRef<'_, f64>,
    c_failed: MatRef<'_, f64>,
    mean_change: &[f64],
    t: usize,
    criterion: Criterion,
    choice: GeneralChoice,
) -> Result<GeneralSeparation, ParityError> {
    let n = c_normal.nrows();
    require_len("C_F rows", n, c_failed.nrows())?;
    require_len("C_F columns", n, c_failed.ncols())?;
    require_len("mean change Δ", n, mean_change.len())?;
    if let Some(&bad) = mean_change.iter().find(|v| !v.is_finite()) {
        return Err(crate::error::invalid("mean change Δ entry", bad, "finite"));
    }
    if t == 0 || t > n {
        return Err(ParityError::TooManyChecks { requested: t, available: n });
    }
    let (values, f) = simultaneous_diagonalizer(c_normal, c_failed)?;
    let d: Vec<f64> = (0..n).map(|k| (0..n).map(|i| f[(i, k)] * mean_change[i]).sum()).collect();
    let mut order: Vec<usize> = (0..n).collect();
    match choice {
        GeneralChoice::Eigen => {
            let score = |k: usize| criterion.contribution(values[k], d[k]);
            order.sort_by(|&a, &b| score(b).total_cmp(&score(a)));
            order.truncate(t);
            Ok(GeneralSeparation {
                g: unit_columns(&f, &order),
                distance: order.iter().map(|&k| score(k)).sum(),
                eigenvalues: order.iter().map(|&k| values[k]).collect(),
                mean_components: order.iter().map(|&k| d[k]).collect(),
            })
        }
        GeneralChoice::MeanFirst => {
            let average = Mat::from_fn(n, n, |i, j| 0.5 * (c_normal[(i, j)] + c_failed[(i, j)]));
            let first = mean_separation(average.as_ref(), mean_change)?;
            let divergence = criterion.divergence();
            order.sort_by(|&a, &b| {
                covariance_score(divergence, values[b]).total_cmp(&covariance_score(divergence, values[a]))
            });
            order.truncate(t - 1);
            let rest = unit_columns(&f, &order);
            let g = Mat::from_fn(n, t, |i, c| if c == 0 { first.w[i] } else { rest[(i, c - 1)] });
            let normal = Gaussian::new(vec![0.0; n], c_normal)?.transformed(g.transpose())?;
            let failed = Gaussian::new(mean_change.to_vec(), c_failed)?.transformed(g.transpose())?;
            Ok(GeneralSeparation {
                distance: criterion.exact(&failed, &normal)?,
                g,
                eigenvalues: order.iter().map(|&k| values[k]).collect(),
                mean_components: order.iter().map(|&k| d[k]).collect(),
            })
        }
    }
}
