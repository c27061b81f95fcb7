//! The few dense-matrix kernels the parity computations share: symmetric
//! eigendecomposition in ascending order, Cholesky solves and log-determinants
//! that report a non-positive-definite matrix by name, and a left null space.

use crate::error::ParityError;
use fdcert_linsys::faer::{Mat, MatRef, Side};

/// Eigenvalues in ascending order and the matching unit eigenvectors (columns)
/// of the symmetric part of `m` (none for an empty `m`, which faer's
/// workspace arithmetic does not take).
pub(crate) fn symmetric_eigen(what: &'static str, m: MatRef<'_, f64>) -> Result<(Vec<f64>, Mat<f64>), ParityError> {
    if m.nrows() == 0 {
        return Ok((Vec::new(), Mat::zeros(0, 0)));
    }
    let sym = symmetrized(m);
    let evd = sym
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| ParityError::NotPositiveDefinite { what, detail: format!("eigendecomposition failed: {e:?}") })?;
    let values: Vec<f64> = evd.S().column_vector().iter().copied().collect();
    let vectors = evd.U().to_owned();
    // faer sorts nondecreasing; keep the order explicit for the callers that rely on it.
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    let sorted = order.iter().map(|&i| values[i]).collect();
    let columns = Mat::from_fn(vectors.nrows(), order.len(), |r, c| vectors[(r, order[c])]);
    Ok((sorted, columns))
}

/// (M + Mᵀ)/2.
pub(crate) fn symmetrized(m: MatRef<'_, f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

/// The lower Cholesky factor of a symmetric positive-definite matrix.
pub(crate) fn cholesky(what: &'static str, m: MatRef<'_, f64>) -> Result<Mat<f64>, ParityError> {
    let sym = symmetrized(m);
    let llt = sym.llt(Side::Lower).map_err(|_| ParityError::NotPositiveDefinite {
        what,
        detail: format!("Cholesky failed; smallest eigenvalue {:e}", smallest_eigenvalue(sym.as_ref())),
    })?;
    Ok(llt.L().to_owned())
}

fn smallest_eigenvalue(m: MatRef<'_, f64>) -> f64 {
    m.self_adjoint_eigenvalues(Side::Lower).ok().and_then(|v| v.first().copied()).unwrap_or(f64::NAN)
}

/// ln det M from the Cholesky factor L: 2 Σ ln L_ii.
pub(crate) fn ln_det_from_cholesky(l: MatRef<'_, f64>) -> f64 {
    2.0 * (0..l.nrows()).map(|i| l[(i, i)].ln()).sum::<f64>()
}

/// Solves M X = B for symmetric positive-definite M by its Cholesky factor L.
pub(crate) fn cholesky_solve(l: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let n = l.nrows();
    let mut x = b.to_owned();
    for col in 0..x.ncols() {
        for i in 0..n {
            let s: f64 = (0..i).map(|k| l[(i, k)] * x[(k, col)]).sum();
            x[(i, col)] = (x[(i, col)] - s) / l[(i, i)];
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|k| l[(k, i)] * x[(k, col)]).sum();
            x[(i, col)] = (x[(i, col)] - s) / l[(i, i)];
        }
    }
    x
}

/// Solves L Y = B (forward substitution with the lower Cholesky factor).
pub(crate) fn forward_solve(l: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let n = l.nrows();
    let mut y = b.to_owned();
    for col in 0..y.ncols() {
        for i in 0..n {
            let s: f64 = (0..i).map(|k| l[(i, k)] * y[(k, col)]).sum();
            y[(i, col)] = (y[(i, col)] - s) / l[(i, i)];
        }
    }
    y
}

/// An orthonormal basis (columns) of the left null space {w : wᵀ M = 0} of
/// `m`, from its full SVD: the left singular vectors whose singular value is
/// below `rel_tol · σ_max` (or that have none, when M has more rows than columns).
pub(crate) fn left_null_space(m: MatRef<'_, f64>, rel_tol: f64) -> Result<Mat<f64>, ParityError> {
    let svd = m
        .svd()
        .map_err(|e| ParityError::NotPositiveDefinite { what: "M̄_p", detail: format!("SVD failed: {e:?}") })?;
    let s: Vec<f64> = svd.S().column_vector().iter().copied().collect();
    let u = svd.U();
    let s_max = s.iter().copied().fold(0.0_f64, f64::max);
    let null: Vec<usize> = (0..m.nrows()).filter(|&i| i >= s.len() || s[i] <= rel_tol * s_max).collect();
    Ok(Mat::from_fn(m.nrows(), null.len(), |r, c| u[(r, null[c])]))
}

/// xᵀ M y.
pub(crate) fn quadratic(x: &[f64], m: MatRef<'_, f64>, y: &[f64]) -> f64 {
    (0..x.len()).map(|i| x[i] * (0..y.len()).map(|j| m[(i, j)] * y[j]).sum::<f64>()).sum()
}

/// The column vector of a slice.
pub(crate) fn column(v: &[f64]) -> Mat<f64> {
    Mat::from_fn(v.len(), 1, |i, _| v[i])
}

/// Rejects a NaN or infinite entry of a user matrix, naming it.
pub(crate) fn require_finite(what: &'static str, m: MatRef<'_, f64>) -> Result<(), ParityError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(ParityError::System(fdcert_linsys::LinsysError::NonFinite {
                    what,
                    row: i,
                    col: j,
                    value: m[(i, j)],
                }));
            }
        }
    }
    Ok(())
}
