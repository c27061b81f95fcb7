//! Minimum-entropy parity relations for an uncertain model (seed 003 Appendix
//! A-2, eqs. (A-2-31)-(A-2-35), (A-2-57)-(A-2-59)): minimise the average
//! entropy H(G) = Σ_ℓ p_ℓ [(t/2) ln 2πe + ½ ln det(Gᵀ Ĉ_ℓ G)] over G with
//! GᵀG = I_t.
//!
//! The printed successive substitution G ← Σ p_ℓ Ĉ_ℓ G (Gᵀ Ĉ_ℓ G)⁻¹
//! (eq. (A-2-35)) is repelled by the minimum (it climbs to the maximum-entropy
//! direction on Example 2.2; docs/papers/seed003.md R5).  This module descends instead:
//! Riemannian gradient steps on the Stiefel manifold with a QR retraction,
//! Barzilai–Borwein trial steps and Armijo backtracking, so every accepted step strictly decreases H; it
//! starts from the Gaussian-sum solution (the t smallest eigenvectors of
//! Σ p_ℓ Ĉ_ℓ, Theorem 2.2) and stops when the Riemannian gradient norm is
//! below the tolerance (a first-order stationarity certificate of eq.
//! (A-2-34)), or when the decrease a step could bring, s‖ξ‖², falls below the
//! rounding of H (16 ε |H|): H is then minimal to working precision and the
//! reported gradient norm says how stationary G is.

use crate::error::{ParityError, invalid, require_len};
use crate::linalg::{cholesky, cholesky_solve, ln_det_from_cholesky, symmetric_eigen};
use fdcert_linsys::faer::{Mat, MatRef};

/// Below this relative size a decrease of H is lost in rounding (a few ε).
const RESOLUTION: f64 = 16.0 * f64::EPSILON;

/// Controls of the descent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EntropyOptions {
    /// Stop when the Frobenius norm of the Riemannian gradient is below this
    /// (default 1e-9: H is then within ~g²/curvature ≈ 1e-18 of its stationary
    /// value; in double precision the gradient of H stops resolving near 1e-10).
    pub gradient_tol: f64,
    /// Give up (with [`ParityError::NotConverged`]) after this many steps.
    pub max_iterations: usize,
}

impl Default for EntropyOptions {
    fn default() -> Self {
        EntropyOptions { gradient_tol: 1e-9, max_iterations: 10_000 }
    }
}

/// The minimiser found.
#[derive(Debug, Clone)]
pub struct MinimumEntropy {
    /// G (n × t, orthonormal columns): the t parity relations.
    pub g: Mat<f64>,
    /// H(G), including (t/2) ln 2πe.
    pub entropy: f64,
    /// H at the Gaussian-sum start, for comparison (>= `entropy`).
    pub start_entropy: f64,
    /// Gradient steps taken.
    pub iterations: usize,
    /// Riemannian gradient norm at `g`.
    pub gradient_norm: f64,
}

/// The average entropy H(G) of eq. (A-2-32)/(A-2-57).
///
/// # Errors
/// Mismatched sizes, or Gᵀ Ĉ_ℓ G not positive definite for some ℓ.
///
/// [ref: seed003 eq. (A-2-32)]
pub fn average_entropy(covariances: &[(f64, Mat<f64>)], g: MatRef<'_, f64>) -> Result<f64, ParityError> {
    Ok(entropy_and_gradient(covariances, g, false)?.0)
}

fn entropy_and_gradient(
    covariances: &[(f64, Mat<f64>)],
    g: MatRef<'_, f64>,
    with_gradient: bool,
) -> Result<(f64, Mat<f64>), ParityError> {
    let t = g.ncols();
    let constant = 0.5 * t as f64 * (2.0 * std::f64::consts::PI * std::f64::consts::E).ln();
    let mut h = constant;
    let mut grad = Mat::<f64>::zeros(g.nrows(), t);
    for (w, c) in covariances {
        require_len("Ĉ_ℓ rows", g.nrows(), c.nrows())?;
        let cg = c * g;
        let small = g.transpose() * &cg;
        let l = cholesky("Gᵀ Ĉ_ℓ G", small.as_ref())?;
        h += w * 0.5 * ln_det_from_cholesky(l.as_ref());
        if with_gradient {
            // ∂/∂G of ½ ln det(Gᵀ C G) = C G (Gᵀ C G)⁻¹.
            let inv = cholesky_solve(l.as_ref(), Mat::<f64>::identity(t, t).as_ref());
            grad += (&cg * &inv) * *w;
        }
    }
    Ok((h, grad))
}

/// Orthonormalises the columns (modified Gram–Schmidt, twice), fixing signs so
/// the diagonal of R is positive: the QR retraction.
fn orthonormalize(m: &Mat<f64>) -> Result<Mat<f64>, ParityError> {
    let mut q = m.clone();
    for j in 0..q.ncols() {
        for _ in 0..2 {
            for k in 0..j {
                let dot: f64 = (0..q.nrows()).map(|i| q[(i, j)] * q[(i, k)]).sum();
                for i in 0..q.nrows() {
                    q[(i, j)] -= dot * q[(i, k)];
                }
            }
        }
        let norm = (0..q.nrows()).map(|i| q[(i, j)].powi(2)).sum::<f64>().sqrt();
        if norm.is_nan() || norm <= 1e-300 {
            return Err(invalid("parity matrix column norm during retraction", norm, "positive"));
        }
        for i in 0..q.nrows() {
            q[(i, j)] /= norm;
        }
    }
    Ok(q)
}

fn inner(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    (0..a.ncols()).map(|j| (0..a.nrows()).map(|i| a[(i, j)] * b[(i, j)]).sum::<f64>()).sum()
}

fn frobenius(m: &Mat<f64>) -> f64 {
    (0..m.ncols()).flat_map(|j| (0..m.nrows()).map(move |i| (i, j))).map(|(i, j)| m[(i, j)].powi(2)).sum::<f64>().sqrt()
}

/// The minimum-entropy parity of `t` relations for the weighted window
/// covariances (p_ℓ, Ĉ_ℓ) (eqs. (A-2-31)-(A-2-34)); see the module doc.
///
/// # Errors
/// No covariances, t = 0 or larger than the window, weights not summing to 1,
/// a singular Gᵀ Ĉ_ℓ G on the path, or no convergence within the budget.
///
/// [ref: seed003 eqs. (A-2-31)-(A-2-34)]
pub fn minimum_entropy_parity(
    covariances: &[(f64, Mat<f64>)],
    t: usize,
    options: &EntropyOptions,
) -> Result<MinimumEntropy, ParityError> {
    let first =
        covariances.first().ok_or(ParityError::Dimension { what: "window covariances", expected: 1, found: 0 })?;
    let n = first.1.nrows();
    if t == 0 || t > n {
        return Err(ParityError::TooManyChecks { requested: t, available: n });
    }
    let total: f64 = covariances.iter().map(|(w, _)| w).sum();
    if (total - 1.0).abs() > 1e-9 {
        return Err(invalid("sum of the model weights", total, "1"));
    }
    if options.gradient_tol.is_nan() || options.gradient_tol <= 0.0 {
        return Err(invalid("gradient_tol", options.gradient_tol, "positive"));
    }
    let mut average = Mat::<f64>::zeros(n, n);
    for (w, c) in covariances {
        require_len("Ĉ_ℓ columns", n, c.ncols())?;
        average += c * *w;
    }
    let (_, vectors) = symmetric_eigen("Σ p_ℓ Ĉ_ℓ", average.as_ref())?;
    let mut g = Mat::from_fn(n, t, |i, j| vectors[(i, j)]);
    let (mut h, mut euclid) = entropy_and_gradient(covariances, g.as_ref(), true)?;
    let start_entropy = h;
    let mut step = 1.0;
    let mut previous: Option<(Mat<f64>, Mat<f64>)> = None;
    for iteration in 0..=options.max_iterations {
        // Gᵀ∇ = I_t (H is invariant under G → G O), so the Riemannian gradient is ∇ − G.
        let xi = &euclid - &g;
        let norm = frobenius(&xi);
        if norm <= options.gradient_tol {
            return Ok(MinimumEntropy { g, entropy: h, start_entropy, iterations: iteration, gradient_norm: norm });
        }
        if iteration == options.max_iterations {
            return Err(ParityError::NotConverged {
                what: "minimum-entropy descent",
                iterations: iteration,
                gradient_norm: norm,
            });
        }
        // First trial step: Barzilai–Borwein from the last move (fast on ill-conditioned
        // problems); Armijo backtracking then keeps every accepted step a strict decrease.
        if let Some((g_old, xi_old)) = &previous {
            let s = &g - g_old;
            let y = &xi - xi_old;
            let sy: f64 = inner(&s, &y).abs();
            if sy > 0.0 {
                step = (inner(&s, &s) / sy).clamp(1e-12, 1e12);
            }
        }
        loop {
            if step * norm * norm <= RESOLUTION * h.abs().max(1.0) {
                // The decrease this step could bring is below the rounding of H: the minimum
                // is attained to working precision (the gradient norm reports how closely).
                return Ok(MinimumEntropy { g, entropy: h, start_entropy, iterations: iteration, gradient_norm: norm });
            }
            let trial = orthonormalize(&(&g - &xi * step))?;
            if let Ok((h_new, grad_new)) = entropy_and_gradient(covariances, trial.as_ref(), true)
                && h_new <= h - 1e-4 * step * norm * norm
            {
                previous = Some((std::mem::replace(&mut g, trial), xi));
                h = h_new;
                euclid = grad_new;
                break;
            }
            step *= 0.5;
        }
    }
    unreachable!("the loop returns at max_iterations")
}
