//! Small dense helpers: the inverse of a covariance by Cholesky, quadratic
//! forms, and picking residuals by index.

use crate::error::{DetectError, invalid};
use fdcert_linsys::faer::linalg::solvers::DenseSolveCore;
use fdcert_linsys::faer::{Mat, MatRef, Side};

/// C⁻¹ of a symmetric positive-definite C.
pub(crate) fn inverse_spd(what: &'static str, c: MatRef<'_, f64>) -> Result<Mat<f64>, DetectError> {
    let n = c.nrows();
    if c.ncols() != n {
        return Err(DetectError::Dimension { what, expected: n, found: c.ncols() });
    }
    let sym = Mat::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let llt = sym.llt(Side::Lower).map_err(|_| invalid(what, f64::NAN, "a positive-definite covariance"))?;
    Ok(llt.inverse())
}

/// xᵀ M x.
pub(crate) fn quadratic(x: &[f64], m: MatRef<'_, f64>) -> f64 {
    (0..x.len()).map(|i| x[i] * (0..x.len()).map(|j| m[(i, j)] * x[j]).sum::<f64>()).sum()
}

/// (v[i] for i in idx).
pub(crate) fn pick(v: &[f64], idx: &[usize]) -> Result<Vec<f64>, DetectError> {
    idx.iter()
        .map(|&i| {
            v.get(i).copied().ok_or(DetectError::Dimension { what: "residual index", expected: v.len(), found: i })
        })
        .collect()
}
