//! The discrete Lyapunov equation X = A X Aᵀ + Q: the steady-state
//! covariance of x_{k+1} = A x_k + w_k, cov(w) = Q (seed 001 eq. (6), seed
//! 003 eqs. (A-2-45)-(A-2-47), (C-6)-(C-8)).

use crate::error::LinsysError;
use crate::matrix::{check, check_square, max_abs, require_schur_stable, symmetrize};
use faer::{Mat, MatRef};

/// Most doubling steps: A^(2^k) reaches 1e-300 by k = 60 for any
/// spectral radius below 1 - 1e-16.
const MAX_DOUBLINGS: usize = 64;

/// Solves X = A X Aᵀ + Q for a Schur-stable A.
///
/// # Method
/// Smith's doubling: X₀ = Q, A₀ = A, X_{k+1} = X_k + A_k X_k A_kᵀ,
/// A_{k+1} = A_k², so that X_k sums the first 2^k terms of Σ A^j Q A^jᵀ.
/// It stops when the last increment is below 2^-53 of X (about log2 of
/// ln(ε)/ln(ρ) steps: 16 at ρ = 0.999); cost O(n³) per step, never the
/// n²×n² Kronecker form.  The result is symmetrised when Q is symmetric.
///
/// # Errors
/// [`LinsysError::NotSquare`]/[`LinsysError::DimensionMismatch`] for bad
/// shapes, [`LinsysError::NonFinite`], [`LinsysError::NotStable`] with the
/// spectral radius when A is not Schur stable with the eigenvalues' rounding
/// margin (poles on the unit circle are `NotStable`, not a huge finite X);
/// [`LinsysError::Overflow`] when X does not fit in double precision.
///
/// # Accuracy
/// Relative residual ‖X - A X Aᵀ - Q‖/‖X‖ below 1e-12 on the reference
/// systems (n up to 12, ρ up to 0.999, tests/reference.rs against scipy).
///
/// # Examples
/// ```
/// use fdcert_linsys::{dlyap, faer::mat};
/// // Scalar AR(1): x = 0.9² x + 1 → x = 1/0.19.
/// let x = dlyap(mat![[0.9]].as_ref(), mat![[1.0]].as_ref()).unwrap();
/// assert!((x[(0, 0)] - 1.0 / 0.19).abs() < 1e-13);
/// ```
///
/// [ref: support]
pub fn dlyap(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<Mat<f64>, LinsysError> {
    let n = check_square("A", a)?;
    check("Q", q, n, n)?;
    require_schur_stable("A", a)?;
    let symmetric = (0..n).all(|i| (0..i).all(|j| q[(i, j)] == q[(j, i)]));
    let mut x = q.to_owned();
    let mut ak = a.to_owned();
    for _ in 0..MAX_DOUBLINGS {
        let inc = &ak * &x * ak.transpose();
        x += &inc;
        let size = max_abs(x.as_ref());
        if max_abs(inc.as_ref()) <= f64::EPSILON * 0.5 * size || size == 0.0 {
            break;
        }
        ak = &ak * &ak;
    }
    if !max_abs(x.as_ref()).is_finite() {
        return Err(LinsysError::Overflow { what: "the Lyapunov solution X" });
    }
    Ok(if symmetric { symmetrize(&x) } else { x })
}

/// The relative residual ‖X - A X Aᵀ - Q‖_max / ‖X‖_max of a Lyapunov solution.
///
/// [ref: support]
pub fn lyapunov_residual(a: MatRef<'_, f64>, q: MatRef<'_, f64>, x: MatRef<'_, f64>) -> f64 {
    let r = x - a * x * a.transpose() - q;
    max_abs(r.as_ref()) / max_abs(x).max(f64::MIN_POSITIVE)
}
