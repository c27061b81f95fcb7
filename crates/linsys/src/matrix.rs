//! Small matrix helpers shared by the modules: validation, construction from
//! rows, norms and the spectral radius.

use crate::error::LinsysError;
use faer::{Mat, MatRef};

/// Checks the shape and finiteness of a matrix.
pub(crate) fn check(what: &'static str, m: MatRef<'_, f64>, rows: usize, cols: usize) -> Result<(), LinsysError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(LinsysError::DimensionMismatch { what, expected: (rows, cols), found: (m.nrows(), m.ncols()) });
    }
    check_finite(what, m)
}

/// Checks that every entry is finite.
pub(crate) fn check_finite(what: &'static str, m: MatRef<'_, f64>) -> Result<(), LinsysError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let value = m[(i, j)];
            if !value.is_finite() {
                return Err(LinsysError::NonFinite { what, row: i, col: j, value });
            }
        }
    }
    Ok(())
}

/// Checks that a matrix is square and finite; returns its order.
pub(crate) fn check_square(what: &'static str, m: MatRef<'_, f64>) -> Result<usize, LinsysError> {
    if m.nrows() != m.ncols() {
        return Err(LinsysError::NotSquare { what, rows: m.nrows(), cols: m.ncols() });
    }
    check_finite(what, m)?;
    Ok(m.nrows())
}

/// A matrix from its rows (the spec-file convention: arrays of rows).
///
/// # Errors
/// [`LinsysError::DimensionMismatch`] if the rows have different lengths.
pub fn mat_from_rows(what: &'static str, rows: &[Vec<f64>]) -> Result<Mat<f64>, LinsysError> {
    let ncols = rows.first().map_or(0, Vec::len);
    for r in rows {
        if r.len() != ncols {
            return Err(LinsysError::DimensionMismatch {
                what,
                expected: (rows.len(), ncols),
                found: (rows.len(), r.len()),
            });
        }
    }
    Ok(Mat::from_fn(rows.len(), ncols, |i, j| rows[i][j]))
}

/// The largest absolute entry.
pub(crate) fn max_abs(m: MatRef<'_, f64>) -> f64 {
    let mut v = 0.0f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            v = v.max(m[(i, j)].abs());
        }
    }
    v
}

/// The induced 1-norm (largest column sum of absolute values).
pub(crate) fn norm_1(m: MatRef<'_, f64>) -> f64 {
    (0..m.ncols()).map(|j| (0..m.nrows()).map(|i| m[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// The spectral radius max |λ_i(A)|.
pub(crate) fn spectral_radius(what: &'static str, a: MatRef<'_, f64>) -> Result<f64, LinsysError> {
    if a.nrows() == 0 {
        return Ok(0.0);
    }
    let eig =
        a.eigenvalues().map_err(|_| LinsysError::Decomposition { what, decomposition: "eigenvalue iteration" })?;
    Ok(eig.iter().map(|z| z.re.hypot(z.im)).fold(0.0, f64::max))
}

/// Errors unless A is Schur stable; returns its spectral radius.
pub(crate) fn require_stable(what: &'static str, a: MatRef<'_, f64>) -> Result<f64, LinsysError> {
    let rho = spectral_radius(what, a)?;
    if rho < 1.0 { Ok(rho) } else { Err(LinsysError::NotStable { what, spectral_radius: rho }) }
}

/// (M + Mᵀ)/2.
pub(crate) fn symmetrize(m: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

/// Block matrix from a 2×2 arrangement of blocks with consistent sizes.
pub(crate) fn block2(a: MatRef<'_, f64>, b: MatRef<'_, f64>, c: MatRef<'_, f64>, d: MatRef<'_, f64>) -> Mat<f64> {
    let (r1, c1) = (a.nrows(), a.ncols());
    let (r2, c2) = (c.nrows(), b.ncols());
    Mat::from_fn(r1 + r2, c1 + c2, |i, j| match (i < r1, j < c1) {
        (true, true) => a[(i, j)],
        (true, false) => b[(i, j - c1)],
        (false, true) => c[(i - r1, j)],
        (false, false) => d[(i - r1, j - c1)],
    })
}
