//! A rigorous upper bound on the missed detection of a threshold test on a
//! stationary Gaussian residual of any order, after a fault that adds known
//! means in the N0 frames from the failure on.
//!
//! # Derivation (docs/certify.md, "missed detection")
//! M(k) = P(no alarm in frames 1 … k+N0-1 | T_1 = k).  Dropping the frames
//! before k only enlarges the event, and by stationarity the rest does not
//! depend on k: `M(k) <= M(1) = P(n ∈ C)`, where n = (n_0 … n_{N0-1}) is the
//! noise in the faulty frames, n ~ N(0, Σ) with Σ_ij = β_|i-j|, and
//! `C = {x : |x_i + μ_i| <= H for all i}` is a box.  Two bounds follow:
//! - **one frame**: P(n ∈ C) <= min_i P(|n_i + μ_i| <= H);
//! - **a half-space**: for any direction v, C lies in the half-space
//!   {x : vᵀx >= c(v)}, `c(v) = min_{x∈C} vᵀx = Σ_i min(v_i l_i, v_i u_i)`
//!   (exact for a box), and vᵀn ~ N(0, vᵀΣv), so
//!   `P(n ∈ C) <= Φ̄(c(v) / √(vᵀΣv))` whenever c(v) > 0.
//!   The bound holds for every v; the best is v = Σ⁻¹x* with x* the point of C
//!   nearest the origin in the metric Σ⁻¹ (the dominating point of the rare
//!   event), found here by coordinate descent.  How well x* is found changes
//!   only how tight the bound is, never whether it holds.
//!
//! Rounding: c(v) is lowered and vᵀΣv raised by 4·N0·ε relative to the sizes
//! summed, so the reported bound is a bound on the computed Σ and μ.

use crate::error::{CertifyError, require};
use fdcert_gauss::{norm_sf, prob_inside};
use serde::Serialize;

/// The missed-detection bound and its pieces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissBound {
    /// min(single_frame, halfspace): an upper bound on M(k) for every k.
    pub value: f64,
    /// min over the faulty frames of P(|r| <= H).
    pub single_frame: f64,
    /// Φ̄(c(v)/√(vᵀΣv)) at the dominating point's direction (1 when the box holds the origin).
    pub halfspace: f64,
    /// The dominating point x* of the noise in the faulty frames (the
    /// importance-sampling shift of the validation).
    pub dominating_point: Vec<f64>,
}

/// Lower-triangular Cholesky factor of a symmetric matrix; `None` unless it
/// is numerically positive definite (every pivot above 1e-13 of the largest diagonal).
pub(crate) fn cholesky(a: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let scale = (0..n).map(|i| a[i][i]).fold(0.0f64, f64::max);
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = a[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                if !(s > 1e-13 * scale) {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    Some(l)
}

/// The Toeplitz matrix Σ_ij = β_|i-j|, i, j < n.
pub(crate) fn toeplitz(beta: &[f64], n: usize) -> Vec<Vec<f64>> {
    (0..n).map(|i| (0..n).map(|j| beta[i.abs_diff(j)]).collect()).collect()
}

/// Solves L Lᵀ y = x.
pub(crate) fn cholesky_solve(l: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut z = vec![0.0; n];
    for i in 0..n {
        z[i] = (x[i] - (0..i).map(|k| l[i][k] * z[k]).sum::<f64>()) / l[i][i];
    }
    let mut y = vec![0.0; n];
    for i in (0..n).rev() {
        y[i] = (z[i] - (i + 1..n).map(|k| l[k][i] * y[k]).sum::<f64>()) / l[i][i];
    }
    y
}

/// Most coordinate-descent sweeps for the dominating point.
const SWEEPS: usize = 2000;

/// The dominating point: argmin xᵀΣ⁻¹x over the box [lo, hi], by coordinate
/// descent on the precision matrix Q = Σ⁻¹ (a strictly convex quadratic on a
/// box: every sweep lowers it, and it converges to the minimiser).
fn dominating_point(l: &[Vec<f64>], lo: &[f64], hi: &[f64]) -> Vec<f64> {
    let n = lo.len();
    // Q column by column from the factor.
    let q: Vec<Vec<f64>> = (0..n)
        .map(|j| {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            cholesky_solve(l, &e)
        })
        .collect();
    let mut x: Vec<f64> = (0..n).map(|i| 0.0f64.clamp(lo[i], hi[i])).collect();
    let mut qx: Vec<f64> = (0..n).map(|i| (0..n).map(|j| q[j][i] * x[j]).sum()).collect();
    for _ in 0..SWEEPS {
        let mut moved = 0.0f64;
        for i in 0..n {
            let new = (x[i] - qx[i] / q[i][i]).clamp(lo[i], hi[i]);
            let step = new - x[i];
            if step != 0.0 {
                for (k, v) in qx.iter_mut().enumerate() {
                    *v += q[i][k] * step;
                }
                x[i] = new;
                moved = moved.max(step.abs() / (1.0 + new.abs()));
            }
        }
        if moved < 1e-13 {
            break;
        }
    }
    x
}

/// The bound of the module doc on M(k), every k, for a threshold test
/// `|r| > threshold` whose stationary noise has autocovariances `beta`
/// (β_0 … β_{N0-1} at least) and whose fault adds `means` (N0 frames).
///
/// # Errors
/// A threshold that is not positive, no faulty frame, fewer covariances than
/// frames, a non-positive β_0, non-finite means.
///
/// # Accuracy
/// A bound on every input (property test against exact AR(1) values and the
/// closed form for independent frames, tests/bounds.rs); the halfspace part
/// is tight to a factor that grows like the square root of the distance
/// c/σ_v (it is the Gaussian tail of the nearest face of C).
pub fn halfspace_miss_bound(beta: &[f64], means: &[f64], threshold: f64) -> Result<MissBound, CertifyError> {
    let n0 = means.len();
    require(threshold > 0.0 && threshold.is_finite(), "threshold", threshold, "positive and finite")?;
    require(n0 >= 1, "n0", 0.0, "at least one faulty frame")?;
    require(beta.len() >= n0, "autocovariance lags", beta.len() as f64, "at least N0")?;
    require(beta[0] > 0.0 && beta[0].is_finite(), "beta0", beta[0], "a positive, finite variance")?;
    if let Some(&bad) = means.iter().find(|m| !m.is_finite()) {
        return Err(CertifyError::InvalidParameter { name: "fault mean", value: bad, expected: "finite" });
    }
    let sd = beta[0].sqrt();
    let single_frame = means.iter().map(|&m| prob_inside(threshold, m, sd)).fold(1.0, f64::min);
    let lo: Vec<f64> = means.iter().map(|m| -threshold - m).collect();
    let hi: Vec<f64> = means.iter().map(|m| threshold - m).collect();
    let contains_origin = lo.iter().zip(&hi).all(|(a, b)| *a <= 0.0 && 0.0 <= *b);
    let (halfspace, x_star) = match cholesky(&toeplitz(beta, n0)) {
        Some(l) if !contains_origin => {
            let x = dominating_point(&l, &lo, &hi);
            let v = cholesky_solve(&l, &x);
            let eps = 4.0 * n0 as f64 * f64::EPSILON;
            let c: f64 = (0..n0).map(|i| (v[i] * lo[i]).min(v[i] * hi[i])).sum();
            let c_size: f64 = (0..n0).map(|i| v[i].abs() * lo[i].abs().max(hi[i].abs())).sum();
            let var: f64 = (0..n0).map(|i| (0..n0).map(|j| v[i] * beta[i.abs_diff(j)] * v[j]).sum::<f64>()).sum();
            let var_size: f64 =
                (0..n0).map(|i| (0..n0).map(|j| (v[i] * beta[i.abs_diff(j)] * v[j]).abs()).sum::<f64>()).sum();
            let c_low = c - eps * c_size;
            let sd_high = (var + eps * var_size).sqrt() * (1.0 + f64::EPSILON);
            (if c_low > 0.0 && sd_high > 0.0 { norm_sf(c_low / sd_high) } else { 1.0 }, x)
        }
        _ => (1.0, (0..n0).map(|i| 0.0f64.clamp(lo[i], hi[i])).collect()),
    };
    Ok(MissBound { value: single_frame.min(halfspace), single_frame, halfspace, dominating_point: x_star })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn independent_frames_are_bounded_by_the_product_truth() {
        // β = (1, 0, 0, …): the truth is the product of the frames' stay probabilities.
        let (h, means) = (3.0, [5.0, 6.0, 4.5, 5.5]);
        let b = halfspace_miss_bound(&[1.0, 0.0, 0.0, 0.0], &means, h).unwrap();
        let truth: f64 = means.iter().map(|&m| prob_inside(h, m, 1.0)).product();
        assert!(b.value >= truth && b.halfspace < b.single_frame, "{b:?} vs {truth}");
        // The nearest point of the box is its corner (H - μ_i), at distance √Σ(μ_i - H)².
        let d: f64 = means.iter().map(|m| (m - h) * (m - h)).sum::<f64>().sqrt();
        assert!((b.halfspace / norm_sf(d) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn a_box_around_the_origin_gives_the_single_frame_bound() {
        let b = halfspace_miss_bound(&[1.0, 0.5], &[1.0, 1.0], 3.0).unwrap();
        assert_eq!(b.halfspace, 1.0);
        assert_eq!(b.value, prob_inside(3.0, 1.0, 1.0));
    }

    #[test]
    fn bad_inputs_are_named() {
        let name = |r: Result<MissBound, CertifyError>| match r {
            Err(CertifyError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert_eq!(name(halfspace_miss_bound(&[1.0], &[1.0], 0.0)), "threshold");
        assert_eq!(name(halfspace_miss_bound(&[1.0], &[], 1.0)), "n0");
        assert_eq!(name(halfspace_miss_bound(&[1.0], &[1.0, 2.0], 1.0)), "autocovariance lags");
        assert_eq!(name(halfspace_miss_bound(&[1.0], &[f64::NAN], 1.0)), "fault mean");
    }
}
