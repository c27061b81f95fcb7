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
///
/// [ref: support]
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

/// The larger of two values, NaN if either is NaN (`f64::max` drops a NaN,
/// so that a matrix of NaN would read as 0 and pass a convergence test).
pub(crate) fn max_nan(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() { f64::NAN } else { a.max(b) }
}

/// The largest absolute entry; NaN if any entry is NaN.
pub(crate) fn max_abs(m: MatRef<'_, f64>) -> f64 {
    let mut v = 0.0f64;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            v = max_nan(v, m[(i, j)].abs());
        }
    }
    v
}

/// The induced 1-norm (largest column sum of absolute values); NaN if any entry is NaN.
pub(crate) fn norm_1(m: MatRef<'_, f64>) -> f64 {
    (0..m.ncols()).map(|j| (0..m.nrows()).map(|i| m[(i, j)].abs()).sum::<f64>()).fold(0.0, max_nan)
}

/// The spectral radius max |λ_i(A)| (0 for an empty A), from faer's
/// eigenvalue iteration.
///
/// # Errors
/// A non-square A; a failed iteration or a NaN eigenvalue ([`LinsysError::Decomposition`], naming `what`).
///
/// [ref: support]
pub fn spectral_radius(what: &'static str, a: MatRef<'_, f64>) -> Result<f64, LinsysError> {
    if a.nrows() != a.ncols() {
        return Err(LinsysError::NotSquare { what, rows: a.nrows(), cols: a.ncols() });
    }
    if a.nrows() == 0 {
        return Ok(0.0);
    }
    let eig =
        a.eigenvalues().map_err(|_| LinsysError::Decomposition { what, decomposition: "eigenvalue iteration" })?;
    let rho = eig.iter().map(|z| z.re.hypot(z.im)).fold(0.0, max_nan);
    if rho.is_nan() {
        return Err(LinsysError::Decomposition { what, decomposition: "eigenvalue iteration (NaN eigenvalue)" });
    }
    Ok(rho)
}

/// How far below 1 a computed spectral radius must be for A to count as
/// Schur stable: 16·n·ε·max(1, ‖A‖₁), a multiple of the backward error of
/// the eigenvalue iteration.  Poles on the unit circle come out of it at
/// |λ| = 1 ± a few ε (the ZOH of 1/(s² + 1) gives 1 − 1.1e-16), so a plain
/// ρ < 1 test would call a marginal system stable and return a finite H2
/// norm or covariance for it.
pub(crate) fn stability_margin(a: MatRef<'_, f64>) -> f64 {
    16.0 * a.nrows() as f64 * f64::EPSILON * norm_1(a).max(1.0)
}

/// Errors unless A is Schur stable with the rounding margin 16 n ε max(‖A‖₁, 1),
/// ρ(A) < 1 − margin;
/// returns its spectral radius.
///
/// # Errors
/// [`LinsysError::NotStable`] with ρ(A) and the margin; a failed eigenvalue
/// iteration.
///
/// [ref: support]
pub fn require_schur_stable(what: &'static str, a: MatRef<'_, f64>) -> Result<f64, LinsysError> {
    let rho = spectral_radius(what, a)?;
    let margin = stability_margin(a);
    if rho < 1.0 - margin { Ok(rho) } else { Err(LinsysError::NotStable { what, spectral_radius: rho, margin }) }
}

/// Errors unless a covariance is symmetric to rounding: ‖M − Mᵀ‖₁ at most
/// 100 ε ‖M‖₁ (scipy's test).  Solvers that read one triangle would
/// otherwise solve a different equation than the one the full matrix states.
pub(crate) fn check_symmetric(what: &'static str, m: MatRef<'_, f64>) -> Result<(), LinsysError> {
    let diff = Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] - m[(j, i)]);
    let asym = norm_1(diff.as_ref());
    let size = norm_1(m);
    if asym > 100.0 * f64::EPSILON * size {
        return Err(LinsysError::NotSymmetric { what, asymmetry: asym / size.max(f64::MIN_POSITIVE) });
    }
    Ok(())
}

/// The smallest eigenvalue of a symmetric matrix (lower triangle read); +∞
/// for an empty one.
pub(crate) fn min_eigenvalue(what: &'static str, m: MatRef<'_, f64>) -> Result<f64, LinsysError> {
    if m.nrows() == 0 {
        return Ok(f64::INFINITY);
    }
    let eig = m
        .self_adjoint_eigenvalues(faer::Side::Lower)
        .map_err(|_| LinsysError::Decomposition { what, decomposition: "symmetric eigenvalue iteration" })?;
    Ok(eig[0])
}

/// Errors unless a symmetric covariance is positive semidefinite to within
/// rounding: no eigenvalue below −100·n·ε·`scale` (`scale` the size of what
/// it was formed from, ‖M‖₁ when formed directly).
pub(crate) fn require_semidefinite(
    what: &'static str,
    m: MatRef<'_, f64>,
    scale: f64,
    why: &'static str,
) -> Result<(), LinsysError> {
    let min_eigenvalue = min_eigenvalue(what, m)?;
    if min_eigenvalue < -100.0 * m.nrows() as f64 * f64::EPSILON * scale {
        return Err(LinsysError::NotDefinite { what, definiteness: "semidefinite", min_eigenvalue, why });
    }
    Ok(())
}

/// (M + Mᵀ)/2.
pub(crate) fn symmetrize(m: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| {
        let (a, b) = (m[(i, j)], m[(j, i)]);
        // The sum overflows for entries above half the range; halving first
        // would round subnormal entries, so only there.
        if (a + b).is_finite() { 0.5 * (a + b) } else { 0.5 * a + 0.5 * b }
    })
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
