//! A minimal realization: the states no input reaches and no output sees
//! removed, the transfer function C (zI − A)⁻¹ B + D kept.  A residual
//! generator imported from a synthesis tool is often larger than it needs
//! to be (its internal form carries the plant's states that the filter
//! decouples), and an analysis that has an exact method for one state only
//! needs the minimal form to find it.
//!
//! The reachable subspace is the smallest A-invariant subspace containing
//! range B, built by block Krylov steps with re-orthogonalisation (never the
//! powers A^k B, whose columns lose the small directions); the observable
//! part of what remains is the reachable subspace of (Aᵀ, Cᵀ).  Restricting
//! to an A-invariant subspace that contains range B, and then projecting out
//! an A-invariant subspace in the kernel of C, both keep every Markov
//! parameter C A^k B, hence the transfer function.

use crate::error::LinsysError;
use crate::statespace::StateSpace;
use faer::{Mat, MatRef};

/// A Krylov direction is new when its singular value exceeds this fraction
/// of max(‖A‖_F, ‖start‖_F, 1).
pub const MINIMAL_RANK_TOL: f64 = 1e-10;

/// The orthonormal basis (columns) of the smallest A-invariant subspace
/// containing the range of `start`.
fn krylov_basis(a: MatRef<'_, f64>, start: MatRef<'_, f64>) -> Result<Mat<f64>, LinsysError> {
    let n = a.nrows();
    let frobenius = |m: MatRef<'_, f64>| {
        (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| (i, j))).map(|(i, j)| m[(i, j)].powi(2)).sum::<f64>()
    };
    let scale = frobenius(a).max(frobenius(start)).sqrt().max(1.0);
    if !scale.is_finite() {
        return Err(LinsysError::Overflow { what: "the minimal realization's ‖A‖ or ‖B‖" });
    }
    let mut basis = Mat::<f64>::zeros(n, 0);
    let mut block = start.to_owned();
    while basis.ncols() < n && block.ncols() > 0 {
        // Twice Gram–Schmidt against the basis so far.
        for _ in 0..2 {
            let coefficients = basis.transpose() * &block;
            block = &block - &basis * &coefficients;
        }
        let svd = block.svd().map_err(|_| LinsysError::Decomposition { what: "Krylov block", decomposition: "SVD" })?;
        let s: Vec<f64> = svd.S().column_vector().iter().copied().collect();
        let new = s.iter().filter(|&&v| v > MINIMAL_RANK_TOL * scale).count().min(n - basis.ncols());
        if new == 0 {
            break;
        }
        let u = svd.U();
        let old = basis.ncols();
        basis = Mat::from_fn(n, old + new, |i, j| if j < old { basis[(i, j)] } else { u[(i, j - old)] });
        let added = Mat::from_fn(n, new, |i, j| u[(i, j)]);
        block = a * &added;
    }
    Ok(basis)
}

/// The minimal realization of `sys`: (Vᵀ A V, Vᵀ B, C V, D) on the
/// reachable subspace, then the same on its observable part.  Same sample
/// time, inputs, outputs and transfer function; the state coordinates are
/// new.  Accuracy: the transfer function on the unit circle agrees to
/// 1e-13 relative on the tests' hand cases and to 1e-9 (the asserted
/// tolerance) on random systems padded with unreachable and unobservable
/// states in random coordinates; directions below [`MINIMAL_RANK_TOL`] are
/// removed.
///
/// # Errors
/// [`LinsysError::Overflow`] when ‖A‖_F or ‖B‖_F (or ‖C‖_F) overflows; a
/// failed SVD.
///
/// [ref: beyond]
pub fn minimal_realization(sys: &StateSpace) -> Result<StateSpace, LinsysError> {
    let reach = krylov_basis(sys.a(), sys.b())?;
    let (a1, b1, c1) = (reach.transpose() * sys.a() * &reach, reach.transpose() * sys.b(), sys.c() * &reach);
    let observe = krylov_basis(a1.transpose(), c1.transpose())?;
    let (a2, b2, c2) = (observe.transpose() * &a1 * &observe, observe.transpose() * &b1, &c1 * &observe);
    StateSpace::new(a2.as_ref(), b2.as_ref(), c2.as_ref(), sys.d(), sys.dt())
}
