//! Parity relations of order p (seed 003 Sec. 4, Appendix A-2, program
//! DESIGN): the exact left null space of M̄_p for a known model (Table 4-2),
//! the robust redundancy matrix C₀ of an ensemble by the null-space method
//! (eq. (C-4)) or the ACF method (eq. (C-8)), the robust-residual checks (its
//! smallest eigenvectors, eq. (4-9)), the robust redundancy function J*(p, t)
//! (eq. (A-2-56)), robust detection (eqs. (4-10)-(4-11), (C-9)-(C-10)) and the
//! signal-to-noise ratios of eq. (C-11).

use crate::ensemble::{Ensemble, Perturbation};
use crate::error::{ParityError, invalid, require_len};
use crate::linalg::{cholesky, cholesky_solve, column, left_null_space, quadratic, symmetric_eigen};
use crate::statistics::{Noise, window_lag_covariance};
use crate::window::Window;
use fdcert_linsys::faer::{Mat, MatRef};
use fdcert_linsys::{StateSpace, augmented_observability};

/// One parity check: a unit vector w over the window Z(k) of its order, with
/// its robustness metric (wᵀ C₀ w: zero for a perfect check).
#[derive(Debug, Clone, PartialEq)]
pub struct ParityCheck {
    /// The window the coefficients act on.
    pub window: Window,
    /// w, ordered as [`Window`] (outputs oldest first, then controls).
    pub coefficients: Vec<f64>,
    /// wᵀ C₀ w (eq. (4-9) eigenvalue, or eq. (C-10b)).
    pub metric: f64,
}

impl ParityCheck {
    /// The residual v(k) = wᵀ Z(k) of a window sample.
    ///
    /// # Errors
    /// `z` has the wrong length.
    ///
    /// [ref: seed003 eq. (C-12)]
    pub fn residual(&self, z: &[f64]) -> Result<f64, ParityError> {
        require_len("window sample", self.window.len(), z.len())?;
        Ok(self.coefficients.iter().zip(z).map(|(w, x)| w * x).sum())
    }

    /// The sensitivity to a unit bias of each sensor, c_j = wᵀ b_j (eq. (C-14a)).
    ///
    /// # Errors
    /// Coefficients that do not fit the window (the fields are public).
    ///
    /// [ref: seed003 eq. (C-14a)]
    pub fn bias_sensitivities(&self) -> Result<Vec<f64>, ParityError> {
        self.window.bias_sensitivities(&self.coefficients)
    }
}

/// Which matrix plays C₀.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GramMethod {
    /// C₀ = Σ p_ℓ N_ℓ N_ℓᵀ with N_ℓ = M̄_pℓ (eqs. (4-8), (C-4)): structure only, no noise.
    NullSpace,
    /// C₀ = ACF (eq. (C-8)): the window covariance under white controls and sensor noise.
    Acf,
}

/// M̄_p = [[M_p, Γ_p], [0, I]] of one model (eqs. (4-7), (C-3), (C-4a)).
///
/// # Errors
/// Shape errors from the state-space algebra.
///
/// [ref: seed003 eq. (4-7); seed003 eq. (C-3)]
pub fn augmented_window_matrix(model: &StateSpace, order: usize) -> Result<Mat<f64>, ParityError> {
    Ok(augmented_observability(model.a(), model.b(), model.c(), model.d(), order)?)
}

/// An orthonormal basis (columns) of the left null space of M̄_p of a known
/// model: every parity relation of order p (Table 4-2; NO(p+1) − NS of them
/// when M_p has full column rank).  Singular values below 1e-10·σ_max count as
/// zero.  A basis is not unique: compare subspaces, not coefficients.
///
/// # Errors
/// Shape errors.
///
/// [ref: seed003 Table 4-2]
pub fn parity_space(model: &StateSpace, order: usize) -> Result<Mat<f64>, ParityError> {
    let m = augmented_window_matrix(model, order)?;
    left_null_space(m.as_ref(), 1e-10)
}

/// C₀ of an ensemble by `method` (eq. (C-4b) or (C-8)); `noise` is used by the ACF method only.
///
/// # Errors
/// An unstable model (ACF method), or Q/R of the wrong size.
///
/// [ref: seed003 eq. (4-8); seed003 eq. (C-4b); seed003 eq. (C-8)]
pub fn gram(ensemble: &Ensemble, order: usize, method: GramMethod, noise: &Noise) -> Result<Mat<f64>, ParityError> {
    ensemble.expectation(|m| model_gram(m, order, method, noise))
}

/// The Ĉ_ℓ whose weighted sum is [`gram`], one per model with its weight p_ℓ:
/// what the minimum-entropy design of eqs. (A-2-31)-(A-2-34) averages over.
///
/// # Errors
/// As [`gram`], the model named by index.
///
/// [ref: seed003 eqs. (A-2-31)-(A-2-34)]
pub fn model_grams(
    ensemble: &Ensemble,
    order: usize,
    method: GramMethod,
    noise: &Noise,
) -> Result<Vec<(f64, Mat<f64>)>, ParityError> {
    ensemble.per_model(|m| model_gram(m, order, method, noise))
}

/// One model's C₀ term: M̄_p M̄_pᵀ (null space) or E[Z Zᵀ] (ACF).
fn model_gram(model: &StateSpace, order: usize, method: GramMethod, noise: &Noise) -> Result<Mat<f64>, ParityError> {
    match method {
        GramMethod::NullSpace => {
            let n = augmented_window_matrix(model, order)?;
            Ok(&n * n.transpose())
        }
        GramMethod::Acf => {
            window_lag_covariance(model, noise, &Window::new(order, model.n_outputs(), model.n_inputs()), 0)
        }
    }
}

/// The exact expectation of the null-space C₀ at p = 0 under the Gaussian
/// perturbation of eq. (C-2) (the limit L → ∞ of eq. (C-4b)):
/// M̄₀ = [[C, D], [0, I]], so E[M̄₀ M̄₀ᵀ] = [[C̄C̄ᵀ + D̄D̄ᵀ + diag(Σ_j ΔC²_ij + ΔD²_ij), D̄], [D̄ᵀ, I]].
///
/// # Errors
/// Shape errors.
///
/// [ref: seed003 eq. (C-2)]
pub fn expected_gram_order0(nominal: &StateSpace, perturbation: &Perturbation) -> Result<Mat<f64>, ParityError> {
    let n = augmented_window_matrix(nominal, 0)?;
    let mut g = &n * n.transpose();
    let (dc, dd) = (perturbation.c(), perturbation.d());
    for i in 0..nominal.n_outputs() {
        g[(i, i)] += (0..dc.ncols()).map(|j| dc[(i, j)].powi(2)).sum::<f64>()
            + (0..dd.ncols()).map(|j| dd[(i, j)].powi(2)).sum::<f64>();
    }
    Ok(g)
}

/// A Monte Carlo estimate of E[M̄_p M̄_pᵀ] under the perturbation of eq.
/// (C-2) from `draws` seeded models, with the standard error of every entry
/// (sample standard deviation / √draws): the large-L C₀ for p >= 1, where no
/// closed form is implemented.
#[derive(Debug, Clone)]
pub struct GramEstimate {
    /// The sample mean.
    pub mean: Mat<f64>,
    /// Entrywise standard errors of the mean.
    pub standard_error: Mat<f64>,
    /// Number of draws.
    pub draws: usize,
}

/// See [`GramEstimate`].
///
/// # Errors
/// `draws` < 2.
///
/// [ref: seed003 eq. (4-8); beyond]
pub fn estimate_gram(
    nominal: &StateSpace,
    perturbation: &Perturbation,
    order: usize,
    draws: usize,
    seed: u64,
) -> Result<GramEstimate, ParityError> {
    if draws < 2 {
        return Err(invalid("draws", draws as f64, "at least 2"));
    }
    let ensemble = Ensemble::perturbed(nominal, perturbation, draws, seed, false)?;
    let mean = gram(&ensemble, order, GramMethod::NullSpace, &Noise::diagonal(&[], &[])?)?;
    let mut square = Mat::<f64>::zeros(mean.nrows(), mean.ncols());
    for m in ensemble.models() {
        let n = augmented_window_matrix(m, order)?;
        let g = &n * n.transpose();
        square += Mat::from_fn(g.nrows(), g.ncols(), |i, j| (g[(i, j)] - mean[(i, j)]).powi(2));
    }
    let scale = 1.0 / ((draws - 1) as f64 * draws as f64);
    let standard_error = Mat::from_fn(mean.nrows(), mean.ncols(), |i, j| (square[(i, j)] * scale).sqrt());
    Ok(GramEstimate { mean, standard_error, draws })
}

/// The t most robust parity checks: unit eigenvectors of C₀ for its t
/// smallest eigenvalues, which are their metrics (eq. (4-9), Theorem 2.3 of
/// Appendix A).  The sign is fixed so that the largest-magnitude coefficient is positive.
///
/// # Errors
/// C₀ not square of the window's length, or t larger than the window.
///
/// [ref: seed003 eq. (4-9); seed003 Theorem 2.3]
pub fn robust_residual(c0: MatRef<'_, f64>, window: &Window, t: usize) -> Result<Vec<ParityCheck>, ParityError> {
    let (values, vectors) = eigen_of_gram(c0, window)?;
    if t > values.len() {
        return Err(ParityError::TooManyChecks { requested: t, available: values.len() });
    }
    Ok((0..t).map(|k| column_check(vectors.as_ref(), k, values[k], window)).collect())
}

/// Column k of `vectors` as a check with `metric`, its largest coefficient positive.
pub(crate) fn column_check(vectors: MatRef<'_, f64>, k: usize, metric: f64, window: &Window) -> ParityCheck {
    let mut w: Vec<f64> = (0..vectors.nrows()).map(|i| vectors[(i, k)]).collect();
    let big = w.iter().copied().fold(0.0_f64, |a, x| if x.abs() > a.abs() { x } else { a });
    if big < 0.0 {
        w.iter_mut().for_each(|x| *x = -*x);
    }
    ParityCheck { window: *window, coefficients: w, metric }
}

fn eigen_of_gram(c0: MatRef<'_, f64>, window: &Window) -> Result<(Vec<f64>, Mat<f64>), ParityError> {
    require_len("C₀ rows", window.len(), c0.nrows())?;
    require_len("C₀ columns", window.len(), c0.ncols())?;
    symmetric_eigen("C₀", c0)
}

/// The eigenvalues of C₀ in ascending order: λ_i is the robustness of the
/// i-th best check (eq. (4-9)).
///
/// # Errors
/// As [`robust_residual`].
///
/// [ref: seed003 eq. (4-9)]
pub fn gram_eigenvalues(c0: MatRef<'_, f64>, window: &Window) -> Result<Vec<f64>, ParityError> {
    Ok(eigen_of_gram(c0, window)?.0)
}

/// The robust redundancy function J*(p, t) = λ₁ + … + λ_t for t = 1..=len
/// (eq. (A-2-56), Fig. A-2-3): the smallest achievable tr(Gᵀ C₀ G) with t
/// orthonormal checks.  Non-decreasing in t because C₀ is positive semidefinite.
///
/// # Errors
/// As [`robust_residual`].
///
/// [ref: seed003 eq. (A-2-56); seed003 Fig. A-2-3]
pub fn robust_redundancy_function(c0: MatRef<'_, f64>, window: &Window) -> Result<Vec<f64>, ParityError> {
    let values = gram_eigenvalues(c0, window)?;
    Ok(values
        .iter()
        .scan(0.0, |acc, &l| {
            *acc += l.max(0.0);
            Some(*acc)
        })
        .collect())
}

/// Robust detection of sensor `sensor` (eqs. (4-10)-(4-11), (C-9)-(C-10)):
/// w = C₀⁻¹ b_j / ‖C₀⁻¹ b_j‖, the unit vector of least wᵀ C₀ w among those
/// with the same sensitivity wᵀ b_j, signed so that wᵀ b_j > 0; metric wᵀ C₀ w.
///
/// # Errors
/// C₀ not positive definite ([`ParityError::NotPositiveDefinite`]), a bad
/// sensor index or a C₀ of the wrong size.
///
/// [ref: seed003 eqs. (4-10)-(4-11); seed003 eqs. (C-9)-(C-10)]
pub fn robust_detection(c0: MatRef<'_, f64>, window: &Window, sensor: usize) -> Result<ParityCheck, ParityError> {
    require_len("C₀ rows", window.len(), c0.nrows())?;
    require_len("C₀ columns", window.len(), c0.ncols())?;
    let b = window.bias_direction(sensor)?;
    let l = cholesky("C₀", c0)?;
    let x = cholesky_solve(l.as_ref(), column(&b).as_ref());
    let norm = (0..x.nrows()).map(|i| x[(i, 0)].powi(2)).sum::<f64>().sqrt();
    let w: Vec<f64> = (0..x.nrows()).map(|i| x[(i, 0)] / norm).collect();
    let metric = quadratic(&w, c0, &w);
    Ok(ParityCheck { window: *window, coefficients: w, metric })
}

/// S/N_ij = wᵀ b_j · BFM_j / √(wᵀ ACF w) for each sensor j (eq. (C-11)): the
/// mean residual a bias of the design size causes, in residual standard deviations.
///
/// # Errors
/// `bias_sizes` not one per sensor, an ACF of the wrong size, or a check with
/// zero residual variance.
///
/// [ref: seed003 eq. (C-11)]
pub fn signal_to_noise(check: &ParityCheck, acf: MatRef<'_, f64>, bias_sizes: &[f64]) -> Result<Vec<f64>, ParityError> {
    signal_to_noise_of(&check.bias_sensitivities()?, check, acf, bias_sizes)
}

/// S/N_j = c_j b_j / √(wᵀ ACF w) for given sensitivities c_j (eq. (C-11)).
pub(crate) fn signal_to_noise_of(
    sensitivities: &[f64],
    check: &ParityCheck,
    acf: MatRef<'_, f64>,
    bias_sizes: &[f64],
) -> Result<Vec<f64>, ParityError> {
    require_len("bias failure magnitudes (one per sensor)", check.window.outputs, bias_sizes.len())?;
    require_len("ACF rows", check.window.len(), acf.nrows())?;
    let var = quadratic(&check.coefficients, acf, &check.coefficients);
    if var.is_nan() || var <= 0.0 {
        return Err(invalid("residual variance wᵀ ACF w", var, "positive"));
    }
    let sd = var.sqrt();
    Ok(sensitivities.iter().zip(bias_sizes).map(|(c, b)| c * b / sd).collect())
}

/// W = [w₁ᵀ; …; w_Nᵀ] of eq. (C-12), every check written in the window of
/// the highest order among them ([`Window::embed`]), so checks of different
/// orders share one residual vector v(k) = W Z(k).
///
/// # Errors
/// No checks, or checks over different signals.
///
/// [ref: seed003 eq. (C-12)]
pub fn parity_matrix(checks: &[ParityCheck]) -> Result<(Window, Mat<f64>), ParityError> {
    let first = checks.first().ok_or(ParityError::Dimension { what: "parity checks", expected: 1, found: 0 })?;
    let order = checks.iter().map(|c| c.window.order).max().unwrap_or(0);
    let window = Window::new(order, first.window.outputs, first.window.controls);
    let mut w = Mat::<f64>::zeros(checks.len(), window.len());
    for (row, check) in checks.iter().enumerate() {
        let embedded = check.window.embed(&check.coefficients, &window)?;
        for (col, x) in embedded.into_iter().enumerate() {
            w[(row, col)] = x;
        }
    }
    Ok((window, w))
}
