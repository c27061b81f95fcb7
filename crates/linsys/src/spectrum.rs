//! Frequency response, output spectra, autocovariances and the H2 norm of a
//! stable discrete system driven by unit-variance white noise (seed 001
//! eqs. (4)-(6), (13)-(14)).

use crate::error::LinsysError;
use crate::lyapunov::dlyap;
use crate::matrix::{max_abs, require_schur_stable};
use crate::statespace::StateSpace;
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, c64};

/// T(e^{jω}) = C (e^{jω} I - A)⁻¹ B + D at each ω (rad/sample) of `omegas`.
///
/// # Errors
/// [`LinsysError::IllPosed`] if e^{jω} is (numerically) an eigenvalue of A.
///
/// [ref: support]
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
///
/// [ref: seed001 eq. (4)]
pub fn output_spectrum(sys: &StateSpace, omegas: &[f64]) -> Result<Vec<Mat<c64>>, LinsysError> {
    Ok(frequency_response(sys, omegas)?.into_iter().map(|t| &t * t.adjoint()).collect())
}

/// Autocovariances β_l = E[y_{k+l} y_kᵀ], l = 0..=max_lag, of the stationary
/// output for unit white inputs, exactly from the state space: with
/// X = A X Aᵀ + B Bᵀ, β_0 = C X Cᵀ + D Dᵀ and β_l = C A^{l-1}(A X Cᵀ + B Dᵀ)
/// (seed 001 eq. (6), seed 003 eqs. (A-2-45)-(A-2-47)).
///
/// # Errors
/// [`LinsysError::NotStable`] if A is not Schur stable;
/// [`LinsysError::Overflow`] if a β_l does not fit in double precision;
/// [`LinsysError::Unresolved`] if an output variance is lost to rounding.
///
/// # Accuracy
/// β_0,ii = C_i X C_iᵀ + D_i D_iᵀ is formed from the computed X, whose error is
/// relative to ‖X‖, so rounding alone can move it by about
/// e_i = 2n²·u·‖C_i‖²·max|X| (u = 2⁻⁵³).  Where some β_0,ii < e_i — states
/// excited and observed on wildly different scales, such as B_1 = 1e-196 and
/// C_1 = 1e283, where X_11 underflows — the computation is repeated in the
/// coordinates x̃ = T⁻¹x, T = diag(2^{s_i}), that give each state's input and
/// output the same scale (a power of two: exact, and β_l is invariant under
/// it).  If a variance is still below its e_i, the answer is refused rather
/// than returned with no correct digit.  On systems that pass the first test
/// the result is the unscaled computation, bit for bit.
///
/// # Examples
/// ```
/// use fdcert_linsys::{StateSpace, autocovariances, faer::mat};
/// // y = x, x⁺ = 0.9 x + w: β_l = 0.9^l / 0.19.
/// let s = StateSpace::new(mat![[0.9]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[0.0]].as_ref(), 1.0).unwrap();
/// let beta = autocovariances(&s, 3).unwrap();
/// assert!((beta[3][(0, 0)] - 0.729 / 0.19).abs() < 1e-13);
/// ```
///
/// [ref: seed001 eq. (6); seed003 eqs. (A-2-45)-(A-2-47)]
pub fn autocovariances(sys: &StateSpace, max_lag: usize) -> Result<Vec<Mat<f64>>, LinsysError> {
    match covariances_if_resolved(sys.a(), sys.b(), sys.c(), sys.d(), max_lag)? {
        Some(beta) => Ok(beta),
        None => {
            let t = balanced(sys)?;
            covariances_if_resolved(t.a(), t.b(), t.c(), t.d(), max_lag)?
                .ok_or(LinsysError::Unresolved { what: "an output variance C X Cᵀ + D Dᵀ" })
        }
    }
}

/// β_0 … β_max_lag of [`autocovariances`] in the given coordinates, or `None`
/// when X overflows or a variance β_0,ii is below its rounding level e_i.
fn covariances_if_resolved(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    max_lag: usize,
) -> Result<Option<Vec<Mat<f64>>>, LinsysError> {
    let x = match dlyap(a, (b * b.transpose()).as_ref()) {
        Ok(x) => x,
        Err(LinsysError::Overflow { .. }) => return Ok(None),
        Err(e) => return Err(e),
    };
    let mut out = Vec::with_capacity(max_lag + 1);
    out.push(c * &x * c.transpose() + d * d.transpose());
    let n = a.nrows() as f64;
    let x_max = max_abs(x.as_ref());
    let resolved = (0..c.nrows()).all(|i| {
        let c_norm2: f64 = (0..c.ncols()).map(|j| c[(i, j)] * c[(i, j)]).sum();
        let level = if x_max == 0.0 { 0.0 } else { n * n * f64::EPSILON * c_norm2 * x_max };
        out[0][(i, i)] >= level
    });
    if !resolved {
        return Ok(None);
    }
    let mut g = a * &x * c.transpose() + b * d.transpose();
    for _ in 0..max_lag {
        out.push(c * &g);
        g = a * &g;
    }
    if out.iter().any(|m| !max_abs(m.as_ref()).is_finite()) {
        return Err(LinsysError::Overflow { what: "the output autocovariance" });
    }
    Ok(Some(out))
}

/// (T⁻¹AT, T⁻¹B, CT, D) for T = diag(2^{s_i}), s_i = round(½ log2(max|B_i,:| / max|C_:,i|)):
/// each state's input and output gains on one scale (s_i = 0 for a state
/// with no direct input or output).
fn balanced(sys: &StateSpace) -> Result<StateSpace, LinsysError> {
    let (a, b, c) = (sys.a(), sys.b(), sys.c());
    let s: Vec<i32> = (0..a.nrows())
        .map(|i| {
            let bi = (0..b.ncols()).fold(0.0f64, |m, j| m.max(b[(i, j)].abs()));
            let ci = (0..c.nrows()).fold(0.0f64, |m, j| m.max(c[(j, i)].abs()));
            if bi > 0.0 && ci > 0.0 { (0.5 * (bi.log2() - ci.log2())).round() as i32 } else { 0 }
        })
        .collect();
    let a = Mat::from_fn(a.nrows(), a.ncols(), |i, j| times_pow2(a[(i, j)], s[j] - s[i]));
    let b = Mat::from_fn(b.nrows(), b.ncols(), |i, j| times_pow2(b[(i, j)], -s[i]));
    let c = Mat::from_fn(c.nrows(), c.ncols(), |i, j| times_pow2(c[(i, j)], s[j]));
    if [&a, &b, &c].iter().any(|m| !max_abs(m.as_ref()).is_finite()) {
        return Err(LinsysError::Overflow { what: "the balanced state space" });
    }
    StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), sys.d(), sys.dt())
}

/// x·2^k, exact unless it leaves the normal range, for any k (2^k itself
/// need not be representable).
fn times_pow2(x: f64, k: i32) -> f64 {
    let step = |k: i32| if k > 0 { 1000.min(k) } else { (-1000).max(k) };
    let (mut x, mut k) = (x, k);
    while k != 0 && x != 0.0 && x.is_finite() {
        let e = step(k);
        x *= 2f64.powi(e);
        k -= e;
    }
    x
}

/// Autocovariances by integrating the spectrum, β_l = (1/2π) ∫ Φ(ω) e^{jωl} dω
/// (seed 001 eq. (6)), with the periodic trapezoid rule on `points` equally
/// spaced frequencies, whose error is the aliasing sum Σ_{k≠0} β_{l+k·points}:
/// below 1e-16 relative once ρ(A)^points < 1e-17.  `points = None` picks that
/// number from the spectral radius (at least 64).
///
/// # Errors
/// [`LinsysError::NotStable`] if A is not Schur stable.
///
/// [ref: seed001 eq. (6)]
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
/// As [`autocovariances`]; [`LinsysError::Overflow`] if the sum of the
/// variances does not fit in double precision.
///
/// # Accuracy
/// As [`autocovariances`]' variances, halved by the square root.
///
/// [ref: seed001 eqs. (13)-(14)]
pub fn h2_norm(sys: &StateSpace) -> Result<f64, LinsysError> {
    let b0 = &autocovariances(sys, 0)?[0];
    let square = (0..b0.nrows()).map(|i| b0[(i, i)]).sum::<f64>();
    if square.is_finite() { Ok(square.sqrt()) } else { Err(LinsysError::Overflow { what: "the H2 norm" }) }
}
