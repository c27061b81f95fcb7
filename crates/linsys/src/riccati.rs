//! The filtering discrete algebraic Riccati equation and the steady-state
//! Kalman filter (seed 003 Table 5-2, eqs. (5-24)-(5-31)):
//! x_{k+1} = A x_k + G w_k, y_k = C x_k + v_k, cov(w) = Q_w, cov(v) = R,
//! E[G w vᵀ] = S.

use crate::error::LinsysError;
use crate::matrix::{check, check_square, max_abs, spectral_radius, symmetrize};
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};

/// Most doubling steps of the SDA (it converges quadratically).
const MAX_STEPS: usize = 100;

/// The steady-state Kalman filter.
#[derive(Debug, Clone, PartialEq)]
pub struct KalmanSolution {
    /// P, the a-priori (one-step prediction) error covariance.
    pub p: Mat<f64>,
    /// K = P Cᵀ (C P Cᵀ + R)⁻¹, the measurement-update (filter) gain.
    pub filter_gain: Mat<f64>,
    /// L = (A P Cᵀ + S)(C P Cᵀ + R)⁻¹ (= A K when S = 0), the predictor gain.
    pub predictor_gain: Mat<f64>,
    /// C P Cᵀ + R, the innovation covariance.
    pub innovation_covariance: Mat<f64>,
    /// ρ(A - L C), the spectral radius of the predictor error dynamics (< 1).
    pub closed_loop_radius: f64,
    /// The relative residual of the Riccati equation at P.
    pub residual: f64,
}

/// The steady-state Kalman filter for x⁺ = A x + w (cov Q), y = C x + v (cov R).
///
/// # Errors
/// See [`kalman_steady_state_with_noise_input`].
///
/// # Examples
/// ```
/// use fdcert_linsys::{kalman_steady_state, faer::mat};
/// let k = kalman_steady_state(mat![[0.95]].as_ref(), mat![[1.0]].as_ref(), mat![[0.1]].as_ref(), mat![[1.0]].as_ref()).unwrap();
/// // Scalar DARE: p = a² p - a² p² / (p + r) + q.
/// let p = k.p[(0, 0)];
/// assert!((p - (0.9025 * p - 0.9025 * p * p / (p + 1.0) + 0.1)).abs() < 1e-14);
/// assert!(k.closed_loop_radius < 1.0);
/// ```
pub fn kalman_steady_state(
    a: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
) -> Result<KalmanSolution, LinsysError> {
    let n = check_square("A", a)?;
    kalman_steady_state_with_noise_input(a, Mat::<f64>::identity(n, n).as_ref(), c, q, r, None)
}

/// The steady-state Kalman filter with process noise through G and an
/// optional cross-covariance S = E[(G w) vᵀ] (n × p).
///
/// # Method
/// The correlated case is reduced to the uncorrelated one (A - S R⁻¹ C,
/// G Q_w Gᵀ - S R⁻¹ Sᵀ), then the structure-preserving doubling algorithm
/// (Chu, Fan, Lin 2005) on the dual control equation: H_k → P
/// quadratically.  The result is checked: its Riccati residual, and the
/// stability of the predictor error dynamics A - L C.
///
/// # Errors
/// Bad shapes or non-finite entries; R not positive definite
/// ([`LinsysError::InvalidParameter`] naming R); no stabilizing solution
/// ([`LinsysError::NoStabilizingSolution`]: (A, C) not detectable, or the
/// iteration did not converge).
pub fn kalman_steady_state_with_noise_input(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    q_w: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: Option<MatRef<'_, f64>>,
) -> Result<KalmanSolution, LinsysError> {
    let n = check_square("A", a)?;
    let nw = g.ncols();
    check("G", g, n, nw)?;
    let p_out = c.nrows();
    check("C", c, p_out, n)?;
    check("Q_w", q_w, nw, nw)?;
    check("R", r, p_out, p_out)?;
    if let Some(s) = s {
        check("S", s, n, p_out)?;
    }
    let r_llt = r.llt(Side::Lower).map_err(|_| LinsysError::InvalidParameter {
        name: "R (measurement noise covariance)",
        value: if p_out > 0 { r[(0, 0)] } else { f64::NAN },
        expected: "symmetric positive definite",
    })?;
    let r_inv = r_llt.solve(Mat::<f64>::identity(p_out, p_out));
    let q_full = g * q_w * g.transpose();
    let (a_eff, q_eff) = match s {
        Some(s) => (a - s * &r_inv * c, &q_full - s * &r_inv * s.transpose()),
        None => (a.to_owned(), q_full.clone()),
    };
    // SDA on X = Â X (I + Ĝ X)⁻¹ Âᵀ-dual: A₀ = Aᵀ, G₀ = Cᵀ R⁻¹ C, H₀ = Q.
    let eye = Mat::<f64>::identity(n, n);
    let mut ak = a_eff.transpose().to_owned();
    let mut gk = c.transpose() * &r_inv * c;
    let mut hk = symmetrize(&q_eff);
    let mut converged = false;
    for _ in 0..MAX_STEPS {
        let w = &eye + &gk * &hk;
        let lu = w.partial_piv_lu();
        let w_inv_a = lu.solve(&ak);
        let w_inv_g = lu.solve(&gk);
        let a_next = &ak * &w_inv_a;
        let g_next = &gk + &ak * &w_inv_g * ak.transpose();
        let h_next = &hk + ak.transpose() * &hk * &w_inv_a;
        let change = max_abs((&h_next - &hk).as_ref());
        let size = max_abs(h_next.as_ref());
        ak = a_next;
        gk = symmetrize(&g_next);
        hk = symmetrize(&h_next);
        if !size.is_finite() {
            break;
        }
        if change <= 4.0 * f64::EPSILON * size {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(LinsysError::NoStabilizingSolution {
            equation: "filter Riccati equation",
            reason: "the doubling iteration did not converge ((A, C) may not be detectable)",
        });
    }
    let p = hk;
    let innovation = c * &p * c.transpose() + r;
    let innov_inv = innovation.partial_piv_lu().solve(Mat::<f64>::identity(p_out, p_out));
    let pct = &p * c.transpose();
    let filter_gain = &pct * &innov_inv;
    let predictor_gain = match s {
        Some(s) => (a * &pct + s) * &innov_inv,
        None => a * &filter_gain,
    };
    let closed = a - &predictor_gain * c;
    let closed_loop_radius = spectral_radius("A - L C", closed.as_ref())?;
    if closed_loop_radius >= 1.0 {
        return Err(LinsysError::NoStabilizingSolution {
            equation: "filter Riccati equation",
            reason: "the solution found does not stabilize A - L C ((A, G) may not be stabilizable)",
        });
    }
    // Residual of P = A P Aᵀ + Q - L (C P Cᵀ + R) Lᵀ.
    let rhs = a * &p * a.transpose() + &q_full - &predictor_gain * &innovation * predictor_gain.transpose();
    let residual = max_abs((&p - &rhs).as_ref()) / max_abs(p.as_ref()).max(f64::MIN_POSITIVE);
    Ok(KalmanSolution {
        p,
        filter_gain,
        predictor_gain,
        innovation_covariance: innovation,
        closed_loop_radius,
        residual,
    })
}
