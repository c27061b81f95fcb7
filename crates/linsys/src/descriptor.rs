//! Descriptor systems E x⁺ = A x + B u, y = C x + D u, the form in which
//! Varga's FDITOOLS (MATLAB) and FaultDetectionTools.jl (Julia) return
//! residual generators, as standard state space.
//!
//! With the SVD E = U diag(Σ, 0) Vᵀ (Σ the r singular values above
//! [`DESCRIPTOR_RANK_TOL`] · σ_max) and x = V [x₁; x₂], the rows of Uᵀ split
//! the equations into
//!
//! ```text
//! Σ x₁⁺ = A₁₁ x₁ + A₁₂ x₂ + B₁ u        (A_ij = U_iᵀ A V_j, B_i = U_iᵀ B, C_j = C V_j)
//!     0 = A₂₁ x₁ + A₂₂ x₂ + B₂ u
//! ```
//!
//! The system has index one (regular, no impulsive modes) when A₂₂ is
//! invertible; then x₂ = −A₂₂⁻¹ (A₂₁ x₁ + B₂ u) and
//!
//! ```text
//! x₁⁺ = Σ⁻¹ (A₁₁ − A₁₂ A₂₂⁻¹ A₂₁) x₁ + Σ⁻¹ (B₁ − A₁₂ A₂₂⁻¹ B₂) u
//! y   = (C₁ − C₂ A₂₂⁻¹ A₂₁) x₁ + (D − C₂ A₂₂⁻¹ B₂) u
//! ```
//!
//! which has the same transfer function C (zE − A)⁻¹ B + D.  An invertible E
//! is the case r = n.

use crate::error::LinsysError;
use crate::matrix::check;
use crate::statespace::{StateSpace, invert_checked};
use faer::{Mat, MatRef};

/// Singular values of E below this fraction of the largest count as zero.
pub const DESCRIPTOR_RANK_TOL: f64 = 1e-12;

/// The standard state space of the descriptor system (A, E, B, C, D) with
/// sample time `dt` (the module doc's reduction).
///
/// # Errors
/// Those of [`StateSpace::new`] for (A, B, C, D); E not the shape of A or
/// not finite; [`LinsysError::NotIndexOne`] when the algebraic part A₂₂ is
/// singular (reciprocal condition at most 1e-13: an impulsive or
/// non-regular system, which has no state-space form); a failed SVD.
///
/// # Accuracy
/// Backward stable steps (an SVD, an LU solve, products): the transfer
/// function agrees with C (zE − A)⁻¹ B + D to a few ulp times the
/// conditioning of Σ and A₂₂ (tests/descriptor.rs checks 1e-10 relative on
/// the unit circle over random index-one systems).
///
/// # Examples
/// An algebraic state x₂ = x₁ read out: y = x₂ is y = x₁.
/// ```
/// use fdcert_linsys::{descriptor_to_state_space, faer::mat};
/// let sys = descriptor_to_state_space(
///     mat![[0.5, 0.0], [1.0, -1.0]].as_ref(),
///     mat![[1.0, 0.0], [0.0, 0.0]].as_ref(),
///     mat![[1.0], [0.0]].as_ref(),
///     mat![[0.0, 1.0]].as_ref(),
///     mat![[0.0]].as_ref(),
///     0.1,
/// )
/// .unwrap();
/// assert_eq!(sys.n_states(), 1);
/// assert!((sys.a()[(0, 0)] - 0.5).abs() < 1e-15 && (sys.c()[(0, 0)].abs() - 1.0).abs() < 1e-15);
/// ```
///
/// [ref: beyond]
pub fn descriptor_to_state_space(
    a: MatRef<'_, f64>,
    e: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    dt: f64,
) -> Result<StateSpace, LinsysError> {
    let checked = StateSpace::new(a, b, c, d, dt)?;
    let n = checked.n_states();
    check("E", e, n, n)?;
    if n == 0 {
        return Ok(checked);
    }
    let svd = e.svd().map_err(|_| LinsysError::Decomposition { what: "E", decomposition: "SVD" })?;
    let s: Vec<f64> = svd.S().column_vector().iter().copied().collect();
    let s_max = s.iter().copied().fold(0.0, f64::max);
    let r = s.iter().filter(|&&v| v > DESCRIPTOR_RANK_TOL * s_max).count();
    let (u, v) = (svd.U(), svd.V());
    let (ua, ub, cv) = (u.transpose() * a * v, u.transpose() * b, c * v);
    let block = |m: &Mat<f64>, rows: std::ops::Range<usize>, cols: std::ops::Range<usize>| {
        Mat::from_fn(rows.len(), cols.len(), |i, j| m[(rows.start + i, cols.start + j)])
    };
    let (x1, x2) = (0..r, r..n);
    let a22_inv = invert_checked("descriptor system", "A₂₂", block(&ua, x2.clone(), x2.clone()).as_ref()).map_err(
        |err| match err {
            LinsysError::IllPosed { rcond, .. } => LinsysError::NotIndexOne { rcond },
            other => other,
        },
    )?;
    let (a12, a21) = (block(&ua, x1.clone(), x2.clone()), block(&ua, x2.clone(), x1.clone()));
    let (b1, b2) = (block(&ub, x1.clone(), 0..b.ncols()), block(&ub, x2.clone(), 0..b.ncols()));
    let (c1, c2) = (block(&cv, 0..c.nrows(), x1.clone()), block(&cv, 0..c.nrows(), x2));
    let (x2_of_x1, x2_of_u) = (&a22_inv * &a21, &a22_inv * &b2);
    let inv_sigma = |m: Mat<f64>| Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] / s[i]);
    let a_r = inv_sigma(block(&ua, x1.clone(), x1) - &a12 * &x2_of_x1);
    let b_r = inv_sigma(&b1 - &a12 * &x2_of_u);
    let c_r = &c1 - &c2 * &x2_of_x1;
    let d_r = d - &c2 * &x2_of_u;
    StateSpace::new(a_r.as_ref(), b_r.as_ref(), c_r.as_ref(), d_r.as_ref(), dt)
}
