//! The filtering discrete algebraic Riccati equation and the steady-state
//! Kalman filter (seed 003 Table 5-2, eqs. (5-24)-(5-31)):
//! x_{k+1} = A x_k + G w_k, y_k = C x_k + v_k, cov(w) = Q_w, cov(v) = R,
//! E[G w vᵀ] = S.

use crate::error::LinsysError;
use crate::lyapunov::dlyap;
use crate::matrix::{
    check, check_square, check_symmetric, max_abs, min_eigenvalue, norm_1, require_semidefinite, spectral_radius,
    stability_margin, symmetrize,
};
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
///
/// [ref: support]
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
/// quadratically.  The doubling's accumulated rounding is then removed by
/// Newton (Hewer/Kleinman) steps in defect-correction form, Δ = F Δ Fᵀ +
/// 𝓡(P) with F = A − L C, taken while they lower the residual.  The result
/// is checked: its Riccati residual, and the stability of the predictor
/// error dynamics A - L C.
///
/// # Errors
/// Bad shapes or non-finite entries; Q_w or R not symmetric
/// ([`LinsysError::NotSymmetric`]); Q_w or the joint noise covariance
/// [[G Q_w Gᵀ, S], [Sᵀ, R]] not positive semidefinite, or R not positive
/// definite ([`LinsysError::NotDefinite`]: the filter inverts C P Cᵀ + R,
/// and with a singular R the filtering equation may have no stabilizing
/// solution; scipy's `solve_discrete_are` solves the control equation, which
/// tolerates it); no stabilizing solution ([`LinsysError::NoStabilizingSolution`]:
/// (A, C) not detectable, a doubling step that broke down, or an iteration
/// that did not converge).
///
/// # Accuracy
/// Relative Riccati residual at rounding level (below 1e-13 on the scipy
/// reference systems and the DAREX cases in tests/reference.rs and
/// tests/riccati.rs, against high-precision solutions).
///
/// [ref: support]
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
    check_symmetric("Q_w (process noise covariance)", q_w)?;
    check_symmetric("R (measurement noise covariance)", r)?;
    require_semidefinite("Q_w (process noise covariance)", q_w, norm_1(q_w), "it is a covariance")?;
    let r_not_definite = |min_eigenvalue| LinsysError::NotDefinite {
        what: "R (measurement noise covariance)",
        definiteness: "definite",
        min_eigenvalue,
        why: "the Kalman filter inverts C P Cᵀ + R; with a singular R the filtering Riccati equation may have \
              no stabilizing solution",
    };
    let r_min = min_eigenvalue("R", r)?;
    if r_min <= 0.0 {
        return Err(r_not_definite(r_min));
    }
    let r_llt = r.llt(Side::Lower).map_err(|_| r_not_definite(r_min))?;
    let r_inv = symmetrize(&r_llt.solve(Mat::<f64>::identity(p_out, p_out)));
    let q_full = symmetrize(&(g * q_w * g.transpose()));
    let (a_eff, q_eff) = match s {
        Some(s) => (a - s * &r_inv * c, symmetrize(&(&q_full - s * &r_inv * s.transpose()))),
        None => (a.to_owned(), q_full.clone()),
    };
    if s.is_some() {
        // Rounding on the scale of what it was formed from: G Q_w Gᵀ, not the difference.
        require_semidefinite(
            "G Q_w Gᵀ − S R⁻¹ Sᵀ (the joint noise covariance's Schur complement)",
            q_eff.as_ref(),
            norm_1(q_full.as_ref()).max(norm_1(q_eff.as_ref())),
            "[[G Q_w Gᵀ, S], [Sᵀ, R]] is a covariance",
        )?;
    }
    let mut p = doubling(a_eff.as_ref(), c, r_inv.as_ref(), q_eff.as_ref())?;
    // Newton steps in defect-correction form while they lower the residual.
    let mut res = riccati_defect(a_eff.as_ref(), c, r, q_eff.as_ref(), &p)?;
    for _ in 0..MAX_NEWTON {
        let size = max_abs(res.defect.as_ref());
        if size == 0.0 {
            break;
        }
        let Ok(delta) = dlyap(res.closed_loop.as_ref(), res.defect.as_ref()) else { break };
        let p_next = symmetrize(&(&p + &delta));
        let Ok(next) = riccati_defect(a_eff.as_ref(), c, r, q_eff.as_ref(), &p_next) else { break };
        let next_size = max_abs(next.defect.as_ref());
        if next_size.is_nan() || next_size >= size {
            break;
        }
        p = p_next;
        res = next;
    }
    let innovation = symmetrize(&(c * &p * c.transpose() + r));
    let innov_inv = innovation.partial_piv_lu().solve(Mat::<f64>::identity(p_out, p_out));
    let pct = &p * c.transpose();
    let filter_gain = &pct * &innov_inv;
    let predictor_gain = match s {
        Some(s) => (a * &pct + s) * &innov_inv,
        None => a * &filter_gain,
    };
    let closed = a - &predictor_gain * c;
    let closed_loop_radius = spectral_radius("A - L C", closed.as_ref())?;
    if closed_loop_radius >= 1.0 - stability_margin(closed.as_ref()) {
        return Err(LinsysError::NoStabilizingSolution {
            equation: "filter Riccati equation",
            reason: "the solution found does not stabilize A - L C ((A, G) may not be stabilizable, or the \
                     closed loop has poles on the unit circle)",
        });
    }
    // Residual of P = A P Aᵀ + Q - L (C P Cᵀ + R) Lᵀ.
    let rhs = a * &p * a.transpose() + &q_full - &predictor_gain * &innovation * predictor_gain.transpose();
    let residual = max_abs((&p - &rhs).as_ref()) / max_abs(p.as_ref()).max(f64::MIN_POSITIVE);
    if !residual.is_finite() {
        return Err(LinsysError::NoStabilizingSolution {
            equation: "filter Riccati equation",
            reason: "the solution is not finite",
        });
    }
    Ok(KalmanSolution {
        p,
        filter_gain,
        predictor_gain,
        innovation_covariance: innovation,
        closed_loop_radius,
        residual,
    })
}

/// Most Newton refinement steps after the doubling (one is usually enough).
const MAX_NEWTON: usize = 3;

/// The structure-preserving doubling algorithm for the uncorrelated filter
/// equation P = A P Aᵀ − A P Cᵀ (C P Cᵀ + R)⁻¹ C P Aᵀ + Q, on the dual
/// control form: A₀ = Aᵀ, G₀ = Cᵀ R⁻¹ C, H₀ = Q.
fn doubling(
    a: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    r_inv: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> Result<Mat<f64>, LinsysError> {
    let n = a.nrows();
    let eye = Mat::<f64>::identity(n, n);
    let mut ak = a.transpose().to_owned();
    let mut gk = symmetrize(&(c.transpose() * r_inv * c));
    let mut hk = q.to_owned();
    for _ in 0..MAX_STEPS {
        let w = &eye + &gk * &hk;
        let lu = w.partial_piv_lu();
        let w_inv_a = lu.solve(&ak);
        let w_inv_g = lu.solve(&gk);
        let a_next = &ak * &w_inv_a;
        let g_next = &gk + &ak * &w_inv_g * ak.transpose();
        let h_next = &hk + ak.transpose() * &hk * &w_inv_a;
        // max_abs propagates NaN: a breakdown never reads as convergence.
        let change = max_abs((&h_next - &hk).as_ref());
        let size = max_abs(h_next.as_ref());
        if !size.is_finite() || !change.is_finite() || !max_abs(a_next.as_ref()).is_finite() {
            return Err(LinsysError::NoStabilizingSolution {
                equation: "filter Riccati equation",
                reason: "a doubling step broke down (I + G_k H_k singular or the iterates overflowed: \
                         (A, C) may not be detectable, or the noise covariance is indefinite)",
            });
        }
        ak = a_next;
        gk = symmetrize(&g_next);
        hk = symmetrize(&h_next);
        if change <= 4.0 * f64::EPSILON * size {
            return Ok(hk);
        }
    }
    Err(LinsysError::NoStabilizingSolution {
        equation: "filter Riccati equation",
        reason: "the doubling iteration did not converge ((A, C) may not be detectable)",
    })
}

/// The Riccati defect 𝓡(P) = A P Aᵀ + Q − A P Cᵀ (C P Cᵀ + R)⁻¹ C P Aᵀ − P of
/// the uncorrelated filter equation and the closed loop F = A − L C at P.
struct Defect {
    defect: Mat<f64>,
    closed_loop: Mat<f64>,
}

fn riccati_defect(
    a: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    p: &Mat<f64>,
) -> Result<Defect, LinsysError> {
    let innovation = symmetrize(&(c * p * c.transpose() + r));
    let llt = innovation.llt(Side::Lower).map_err(|_| LinsysError::NoStabilizingSolution {
        equation: "filter Riccati equation",
        reason: "the innovation covariance C P Cᵀ + R is not positive definite at the iterate",
    })?;
    let apct = a * p * c.transpose();
    let gain = llt.solve(apct.transpose()).transpose().to_owned();
    let closed_loop = a - &gain * c;
    let defect = symmetrize(&(a * p * a.transpose() + q - &gain * apct.transpose() - p));
    Ok(Defect { defect, closed_loop })
}
