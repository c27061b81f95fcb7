//! Uncertain systems as the upper linear fractional transformation Δ ⋆ M of
//! seed 001 eq. (3): M maps [w; d] to [z; r] and the uncertainty closes
//! w = Δ z, with Δ real and diagonal, so that an analysis can grid Δ.

use crate::error::LinsysError;
use crate::statespace::{StateSpace, invert_checked};
use faer::Mat;

/// Δ ⋆ M for a real diagonal Δ = diag(`delta`): the first `delta.len()`
/// inputs of M are w and its first `delta.len()` outputs are z; the result
/// keeps M's other inputs and outputs.
///
/// # Formula
/// With M's D partitioned as [[D11, D12], [D21, D22]] and w = Δ z:
/// w = (I - Δ D11)⁻¹ Δ (C1 x + D12 d), then substituted into the state and
/// output equations.
///
/// # Errors
/// [`LinsysError::IllPosed`] if I - Δ D11 is singular (the interconnection
/// is not well posed), [`LinsysError::Signals`] if M has too few inputs or
/// outputs, [`LinsysError::NonFinite`] for a non-finite Δ entry.
///
/// # Examples
/// ```
/// use fdcert_linsys::{StateSpace, upper_lft, faer::mat};
/// // M: z = d, r = x, x⁺ = 0.5 x + w; closing w = δ z gives x⁺ = 0.5 x + δ d.
/// let m = StateSpace::new(mat![[0.5]].as_ref(), mat![[1.0, 0.0]].as_ref(), mat![[0.0], [1.0]].as_ref(),
///                         mat![[0.0, 1.0], [0.0, 0.0]].as_ref(), 1.0).unwrap();
/// let g = upper_lft(&m, &[0.3]).unwrap();
/// assert_eq!(g.b()[(0, 0)], 0.3);
/// ```
///
/// [ref: seed001 eq. (3)]
pub fn upper_lft(m: &StateSpace, delta: &[f64]) -> Result<StateSpace, LinsysError> {
    let k = delta.len();
    if k > m.n_inputs() || k > m.n_outputs() {
        return Err(LinsysError::Signals(format!(
            "Δ has {k} channels but M has {} inputs and {} outputs",
            m.n_inputs(),
            m.n_outputs()
        )));
    }
    for (i, &v) in delta.iter().enumerate() {
        if !v.is_finite() {
            return Err(LinsysError::NonFinite { what: "Δ", row: i, col: i, value: v });
        }
    }
    let (n, mi, po) = (m.n_states(), m.n_inputs(), m.n_outputs());
    let (a, b, c, d) = (m.a(), m.b(), m.c(), m.d());
    let dd = |i: usize, j: usize| d[(i, j)];
    // (I - Δ D11) w = Δ C1 x + Δ D12 d.
    let loop_m = Mat::from_fn(k, k, |i, j| f64::from(u8::from(i == j)) - delta[i] * dd(i, j));
    let e = invert_checked("upper LFT Δ ⋆ M", "Δ D11", loop_m.as_ref())?;
    let dc1 = Mat::from_fn(k, n, |i, j| delta[i] * c[(i, j)]);
    let dd12 = Mat::from_fn(k, mi - k, |i, j| delta[i] * dd(i, k + j));
    let wx = &e * &dc1; // w = wx x + wd d
    let wd = &e * &dd12;
    let b1 = Mat::from_fn(n, k, |i, j| b[(i, j)]);
    let b2 = Mat::from_fn(n, mi - k, |i, j| b[(i, k + j)]);
    let c2 = Mat::from_fn(po - k, n, |i, j| c[(k + i, j)]);
    let d21 = Mat::from_fn(po - k, k, |i, j| dd(k + i, j));
    let d22 = Mat::from_fn(po - k, mi - k, |i, j| dd(k + i, k + j));
    let a_cl = a + &b1 * &wx;
    let b_cl = &b2 + &b1 * &wd;
    let c_cl = &c2 + &d21 * &wx;
    let d_cl = &d22 + &d21 * &wd;
    StateSpace::new(a_cl.as_ref(), b_cl.as_ref(), c_cl.as_ref(), d_cl.as_ref(), m.dt())
}
