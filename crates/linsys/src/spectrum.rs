//! Frequency response, output spectra, autocovariances and the H2 norm of a
//! stable discrete system driven by unit-variance white noise (seed 001
//! eqs. (4)-(6), (13)-(14)).

use crate::error::LinsysError;
use crate::lyapunov::dlyap;
use crate::matrix::{max_abs, require_schur_stable};
use crate::statespace::StateSpace;
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};

/// T(e^{jω}) = C (e^{jω} I - A)⁻¹ B + D at each ω (rad/sample) of `omegas`.
///
/// # Errors
/// [`LinsysError::IllPosed`] if e^{jω} is (numerically) an eigenvalue of A.
pub fn frequency_response(sys: &StateSpace, omegas: &[f64]) -> Result<Vec<Mat<c64>>, LinsysError> {
    let n = sys.n_states();
    let to_c = |m: faer::MatRef<'_, f64>| Mat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0));
    let (a, b, c, d) = (to_c(sys.a()), to_c(sys.b()), to_c(sys.c()), to_c(sys.d()));
    omegas
        .iter()
        .map(|&w| {
            let z = c64::new(w.cos(), w.sin());
            let m = Mat::from_fn(n, n, |i, j| if i == j { z - a[(i, j)] } else { -a[(i, j)] });
            let lu = m.partial_piv_lu();
            let x = lu.solve(&b);
            let t = &c * &x + &d;
            if t.as_ref().norm_max().is_finite() {
                Ok(t)
            } else {
                Err(LinsysError::IllPosed { what: "frequency response", loop_gain: "e^{-jω} A", rcond: 0.0 })
            }
        })
        .collect()
}

/// The output spectrum Φ(ω) = T(e^{jω}) T(e^{jω})ᴴ (= T(e^{jω}) T(e^{-jω})ᵀ for a
/// real system) for unit-variance white inputs, at each ω (seed 001 eq. (4)).
///
/// # Errors
/// As [`frequency_response`].
pub fn output_spectrum(sys: &StateSpace, omegas: &[f64]) -> Result<Vec<Mat<c64>>, LinsysError> {
    Ok(frequency_response(sys, omegas)?.into_iter().map(|t| &t * t.adjoint()).collect())
}

/// Autocovariances β_l = E[y_{k+l} y_kᵀ], l = 0..=max_lag, of the stationary
/// output for unit white inputs, exactly from the state space: with
/// X = A X Aᵀ + B Bᵀ, β_0 = C X Cᵀ + D Dᵀ and β_l = C A^{l-1}(A X Cᵀ + B Dᵀ)
/// (seed 001 eq. (6), seed 003 eqs. (A-2-45)-(A-2-47)).
///
/// # Errors
/// [`LinsysError::NotStable`] if A is not Schur stable.
///
/// # Examples
/// ```
/// use fdcert_linsys::{StateSpace, autocovariances, faer::mat};
/// // y = x, x⁺ = 0.9 x + w: β_l = 0.9^l / 0.19.
/// let s = StateSpace::new(mat![[0.9]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[0.0]].as_ref(), 1.0).unwrap();
/// let beta = autocovariances(&s, 3).unwrap();
/// assert!((beta[3][(0, 0)] - 0.729 / 0.19).abs() < 1e-13);
/// ```
pub fn autocovariances(sys: &StateSpace, max_lag: usize) -> Result<Vec<Mat<f64>>, LinsysError> {
    let x = dlyap(sys.a(), (sys.b() * sys.b().transpose()).as_ref())?;
    let mut out = Vec::with_capacity(max_lag + 1);
    out.push(sys.c() * &x * sys.c().transpose() + sys.d() * sys.d().transpose());
    let mut g = sys.a() * &x * sys.c().transpose() + sys.b() * sys.d().transpose();
    for _ in 0..max_lag {
        out.push(sys.c() * &g);
        g = sys.a() * &g;
    }
    if out.iter().any(|m| !max_abs(m.as_ref()).is_finite()) {
        return Err(LinsysError::Overflow { what: "the output autocovariance" });
    }
    Ok(out)
}

/// Autocovariances by integrating the spectrum, β_l = (1/2π) ∫ Φ(ω) e^{jωl} dω
/// (seed 001 eq. (6)), with the periodic trapezoid rule on `points` equally
/// spaced frequencies, whose error is the aliasing sum Σ_{k≠0} β_{l+k·points}:
/// below 1e-16 relative once ρ(A)^points < 1e-17.  `points = None` picks that
/// number from the spectral radius (at least 64).
///
/// # Errors
/// [`LinsysError::NotStable`] if A is not Schur stable.
pub fn autocovariances_from_spectrum(
    sys: &StateSpace,
    max_lag: usize,
    points: Option<usize>,
) -> Result<Vec<Mat<f64>>, LinsysError> {
    let rho = require_schur_stable("A", sys.a())?;
    let needed = if rho > 0.0 { (-39.0 / rho.ln()).ceil() as usize } else { 0 };
    let count = points.unwrap_or_else(|| (needed + 2 * max_lag + 2).max(64));
    let omegas: Vec<f64> = (0..count).map(|k| std::f64::consts::TAU * k as f64 / count as f64).collect();
    let phi = output_spectrum(sys, &omegas)?;
    let p = sys.n_outputs();
    Ok((0..=max_lag)
        .map(|l| {
            Mat::from_fn(p, p, |i, j| {
                phi.iter()
                    .zip(&omegas)
                    .map(|(f, &w)| {
                        let e = c64::new((w * l as f64).cos(), (w * l as f64).sin());
                        (f[(i, j)] * e).re
                    })
                    .sum::<f64>()
                    / count as f64
            })
        })
        .collect())
}

/// The H2 norm sqrt(trace(C X Cᵀ + D Dᵀ)), X = A X Aᵀ + B Bᵀ.  Its square is β0
/// of seed 001 eqs. (13)-(14) (docs/papers/seed001.md R1).
///
/// # Errors
/// [`LinsysError::NotStable`] if A is not Schur stable.
pub fn h2_norm(sys: &StateSpace) -> Result<f64, LinsysError> {
    let b0 = &autocovariances(sys, 0)?[0];
    Ok((0..b0.nrows()).map(|i| b0[(i, i)]).sum::<f64>().sqrt())
}
