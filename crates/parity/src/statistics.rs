//! Stationary second moments of a model driven by white controls and sensor
//! noise (seed 003 eqs. (C-1c)-(C-1d), (C-5)-(C-8), (A-2-45)-(A-2-47)): the lag
//! covariances of z(k) = [y(k); u(k)], of a parity window Z(k), and their
//! ensemble averages (the ACF of program DESIGN).

use crate::ensemble::Ensemble;
use crate::error::{ParityError, invalid, require_len};
use crate::linalg::require_finite;
use crate::window::Window;
use fdcert_linsys::faer::{Mat, MatRef};
use fdcert_linsys::{StateSpace, dlyap};

/// The white control covariance Q (NC×NC) and sensor-noise covariance R (NO×NO)
/// of eqs. (C-1c)-(C-1d), (C-5c)-(C-5d).
#[derive(Debug, Clone, PartialEq)]
pub struct Noise {
    q: Mat<f64>,
    r: Mat<f64>,
}

impl Noise {
    /// Q = diag(q), R = diag(r), as DESIGN reads them.
    ///
    /// # Errors
    /// A negative or non-finite variance, named.
    ///
    /// [ref: support]
    pub fn diagonal(q: &[f64], r: &[f64]) -> Result<Self, ParityError> {
        for (name, v) in [("Q", q), ("R", r)] {
            for &x in v {
                if !(x >= 0.0 && x.is_finite()) {
                    return Err(invalid(name, x, "a variance: finite and >= 0"));
                }
            }
        }
        let diag = |v: &[f64]| Mat::from_fn(v.len(), v.len(), |i, j| if i == j { v[i] } else { 0.0 });
        Ok(Noise { q: diag(q), r: diag(r) })
    }

    /// Full covariance matrices.
    ///
    /// # Errors
    /// Non-square, non-symmetric or non-finite matrices.
    ///
    /// [ref: support]
    pub fn new(q: MatRef<'_, f64>, r: MatRef<'_, f64>) -> Result<Self, ParityError> {
        for (what, m) in [("Q", q), ("R", r)] {
            require_len(what, m.nrows(), m.ncols())?;
            require_finite(what, m)?;
            for i in 0..m.nrows() {
                for j in 0..i {
                    if (m[(i, j)] - m[(j, i)]).abs() > 1e-12 * (m[(i, j)].abs() + m[(j, i)].abs()) {
                        return Err(invalid(what, m[(i, j)] - m[(j, i)], "symmetric (this is M[i,j] − M[j,i])"));
                    }
                }
            }
        }
        Ok(Noise { q: q.to_owned(), r: r.to_owned() })
    }

    /// Q.
    ///
    /// [ref: support]
    pub fn q(&self) -> MatRef<'_, f64> {
        self.q.as_ref()
    }

    /// R.
    ///
    /// [ref: support]
    pub fn r(&self) -> MatRef<'_, f64> {
        self.r.as_ref()
    }

    fn check(&self, model: &StateSpace) -> Result<(), ParityError> {
        require_len("Q (controls)", model.n_inputs(), self.q.nrows())?;
        require_len("R (outputs)", model.n_outputs(), self.r.nrows())
    }
}

/// E[z(k+i) z(k)ᵀ] for z = [y; u] and i = 0..=max_lag, for x(k+1) = A x + B u,
/// y = C x + D u + v, white u ~ (0, Q), v ~ (0, R), stationary state
/// covariance C_x = A C_x Aᵀ + B Q Bᵀ (eq. (C-6)).
///
/// Lag 0: [[C C_x Cᵀ + D Q Dᵀ + R, D Q], [Q Dᵀ, Q]]; lag i >= 1:
/// [[C Aⁱ C_x Cᵀ + C Aⁱ⁻¹ B Q Dᵀ, C Aⁱ⁻¹ B Q], [0, 0]].
///
/// # Errors
/// A not Schur stable, or Q/R of the wrong size.
///
/// [ref: seed003 eq. (C-6)]
pub fn signal_lag_covariances(model: &StateSpace, noise: &Noise, max_lag: usize) -> Result<Vec<Mat<f64>>, ParityError> {
    noise.check(model)?;
    let (a, b, c, d) = (model.a(), model.b(), model.c(), model.d());
    let (no, nc) = (model.n_outputs(), model.n_inputs());
    let bqbt = b * &noise.q * b.transpose();
    let cx = dlyap(a, bqbt.as_ref())?;
    let qdt = &noise.q * d.transpose();
    let mut out = Vec::with_capacity(max_lag + 1);
    let yy0 = c * &cx * c.transpose() + d * &qdt + &noise.r;
    out.push(Mat::from_fn(no + nc, no + nc, |i, j| match (i < no, j < no) {
        (true, true) => yy0[(i, j)],
        (true, false) => qdt[(j - no, i)],
        (false, true) => qdt[(i - no, j)],
        (false, false) => noise.q[(i - no, j - no)],
    }));
    // ca = C A^(i-1) as i runs from 1.
    let mut ca = c.to_owned();
    for _ in 1..=max_lag {
        let cab_q = &ca * b * &noise.q;
        ca = &ca * a;
        let yy = &ca * &cx * c.transpose() + &cab_q * d.transpose();
        out.push(Mat::from_fn(no + nc, no + nc, |i, j| match (i < no, j < no) {
            (true, true) => yy[(i, j)],
            (true, false) => cab_q[(i, j - no)],
            _ => 0.0,
        }));
    }
    Ok(out)
}

/// E[Z(k+lag) Z(k)ᵀ] of the parity window Z of `window` under one model
/// (lag 0 is eq. (C-7) in window form).
///
/// # Errors
/// As [`signal_lag_covariances`], or a window over other signals than the model's.
///
/// [ref: seed003 eq. (C-7)]
pub fn window_lag_covariance(
    model: &StateSpace,
    noise: &Noise,
    window: &Window,
    lag: usize,
) -> Result<Mat<f64>, ParityError> {
    require_len("window outputs", model.n_outputs(), window.outputs)?;
    require_len("window controls", model.n_inputs(), window.controls)?;
    let rz = signal_lag_covariances(model, noise, lag + window.order)?;
    Ok(window_covariance_from_lags(&rz, window, lag))
}

/// E[Z(k+lag) Z(k)ᵀ] of the window from the lag covariances
/// rz[i] = E[z(k+i) z(k)ᵀ] of z = [y; u], i = 0..=lag + p.
pub(crate) fn window_covariance_from_lags(rz: &[Mat<f64>], window: &Window, lag: usize) -> Mat<f64> {
    let (p, no) = (window.order, window.outputs);
    // E[z(k+i) z(k)ᵀ] for any integer i, entry (r, s).
    let lagged = |i: isize, r: usize, s: usize| {
        if i >= 0 { rz[i as usize][(r, s)] } else { rz[(-i) as usize][(s, r)] }
    };
    // Window position → (age from oldest, signal index in z).
    let locate = |idx: usize| {
        let ny = (p + 1) * no;
        if idx < ny {
            (idx / no, idx % no)
        } else {
            let nc = window.controls;
            ((idx - ny) / nc, no + (idx - ny) % nc)
        }
    };
    Mat::from_fn(window.len(), window.len(), |row, col| {
        let (ar, sr) = locate(row);
        let (ac, sc) = locate(col);
        lagged(lag as isize + ar as isize - ac as isize, sr, sc)
    })
}

/// The ACF of eq. (C-8): Σ_ℓ p_ℓ E_ℓ[Z(k) Z(k)ᵀ], the moment-matched
/// covariance of the window over the ensemble (zero mean under no failure).
///
/// # Errors
/// An unstable model is reported with its index ([`ParityError::Model`]).
///
/// [ref: seed003 eq. (C-8)]
pub fn acf(ensemble: &Ensemble, noise: &Noise, window: &Window) -> Result<Mat<f64>, ParityError> {
    ensemble_window_lag_covariance(ensemble, noise, window, 0)
}

/// Σ_ℓ p_ℓ E_ℓ[Z(k+lag) Z(k)ᵀ].
///
/// # Errors
/// As [`acf`].
///
/// [ref: seed003 eq. (C-7); seed003 eq. (C-8)]
pub fn ensemble_window_lag_covariance(
    ensemble: &Ensemble,
    noise: &Noise,
    window: &Window,
    lag: usize,
) -> Result<Mat<f64>, ParityError> {
    ensemble.expectation(|m| window_lag_covariance(m, noise, window, lag))
}
