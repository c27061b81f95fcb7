//! Runs of exceedances of correlated Gaussian frames: rigorous bounds on the
//! probability that every frame of a window is outside its interval,
//! P(|X_j| > ε_j for every j), and an upper bound on the probability that
//! any frame is, from the frames' single and adjacent-pair probabilities —
//! what persistence rules (an alarm after m exceedances in a row) and
//! up-down counters need on a correlated residual (Wheeler et al. Sec. V;
//! Hu & Seiler 2015's decision logic with persistence).

use crate::bivariate::bvn_upper;
use crate::interval::prob_outside;

/// Relative accuracy allowed for each bivariate normal term (`bvn_upper`
/// documents 1e-12).
const BVN_REL_ERROR: f64 = 1e-12;

/// P(|X| > ε_x, |Y| > ε_y) for X ~ N(μ_x, σ_x²), Y ~ N(μ_y, σ_y²) with
/// correlation ρ: the four orthants of the two outside sets, each a positive
/// bivariate tail (so no difference of probabilities is formed).
///
/// # Domain and accuracy
/// σ > 0, |ρ| <= 1; relative error below 1e-12 (a sum of four positive
/// orthants, each within 1e-12 in [`bvn_upper`]'s domain).
///
/// # Examples
/// ```
/// // Independent frames: the product of the two singles.
/// let both = fdcert_gauss::prob_both_outside([1.0, 0.2, 0.8], [1.5, -0.3, 1.1], 0.0);
/// let single = |e: f64, m: f64, s: f64| fdcert_gauss::prob_outside(e, m, s);
/// assert!((both / (single(1.0, 0.2, 0.8) * single(1.5, -0.3, 1.1)) - 1.0).abs() < 1e-12);
/// ```
///
/// [ref: beyond]
pub fn prob_both_outside(x: [f64; 3], y: [f64; 3], rho: f64) -> f64 {
    let z = |[eps, mean, sd]: [f64; 3]| ((eps - mean) / sd, (-eps - mean) / sd);
    let ((hi_x, lo_x), (hi_y, lo_y)) = (z(x), z(y));
    bvn_upper(hi_x, hi_y, rho)
        + bvn_upper(hi_x, -lo_y, -rho)
        + bvn_upper(-lo_x, hi_y, -rho)
        + bvn_upper(-lo_x, -lo_y, rho)
}

/// Rigorous bounds [L, U] on P(|X_j| > ε_j for every j of the window) for
/// Gaussian frames X_j ~ N(means_j, sds_j²) whose adjacent frames have
/// correlation `rho[j]` (between j and j + 1): U = min_j o_j over the adjacent
/// pairs o_j = P(both outside), and by Hunter's bound on the union of the
/// complements over the chain of adjacent pairs, L = Σ_j o_j − Σ_{interior j} p_j
/// with the singles p_j.  For one or two frames both are the exact value.
/// Each term is raised or lowered by its evaluation error, so the bounds
/// hold for the computed terms too.
///
/// # Domain
/// Equal lengths m of means, sds and eps (m >= 1), m − 1 correlations;
/// σ > 0, |ρ| <= 1.
///
/// # Examples
/// ```
/// // Three independent frames: the product lies within the bounds.
/// let (lo, hi) = fdcert_gauss::all_outside_bounds(&[0.5; 3], &[1.0; 3], &[1.0; 3], &[0.0; 2]);
/// let p = fdcert_gauss::prob_outside(1.0, 0.5, 1.0);
/// assert!(lo <= p.powi(3) && p.powi(3) <= hi);
/// ```
///
/// [ref: beyond]
pub fn all_outside_bounds(means: &[f64], sds: &[f64], eps: &[f64], rho: &[f64]) -> (f64, f64) {
    let m = means.len();
    let frame = |j: usize| [eps[j], means[j], sds[j]];
    if m == 1 {
        let p = prob_outside(eps[0], means[0], sds[0]);
        return (p * (1.0 - BVN_REL_ERROR), (p * (1.0 + BVN_REL_ERROR)).min(1.0));
    }
    let pairs: Vec<f64> = (0..m - 1).map(|j| prob_both_outside(frame(j), frame(j + 1), rho[j])).collect();
    let upper = pairs.iter().fold(1.0f64, |u, &o| u.min(o * (1.0 + BVN_REL_ERROR)));
    let interior: f64 = (1..m - 1).map(|j| prob_outside(eps[j], means[j], sds[j])).sum();
    let sum: f64 = pairs.iter().sum();
    let lower =
        if m == 2 { pairs[0] * (1.0 - BVN_REL_ERROR) } else { sum - interior - BVN_REL_ERROR * (sum + interior) };
    (lower.max(0.0).min(upper), upper)
}

/// A rigorous upper bound on P(|X_j| > ε_j for some j of the window), for
/// frames as in [`all_outside_bounds`]: Hunter's bound on a union over the
/// chain of adjacent pairs, Σ_j p_j − Σ_j o_j with the singles p_j and the
/// adjacent pairs o_j = P(both outside), at most 1.  Exact for one or two
/// frames (inclusion–exclusion).  The singles are raised and the pairs
/// lowered by their evaluation error, so the bound holds for the computed
/// terms too.
///
/// # Domain
/// Equal lengths m of means, sds and eps (m >= 1), m − 1 correlations;
/// σ > 0, |ρ| <= 1.
///
/// # Examples
/// ```
/// // Three independent frames: 1 − Π(1 − p_j) lies below the bound.
/// let hi = fdcert_gauss::any_outside_upper_bound(&[0.5; 3], &[1.0; 3], &[1.0; 3], &[0.0; 2]);
/// let p = fdcert_gauss::prob_outside(1.0, 0.5, 1.0);
/// assert!(1.0 - (1.0 - p).powi(3) <= hi);
/// ```
///
/// [ref: seed000 Sec. V]
pub fn any_outside_upper_bound(means: &[f64], sds: &[f64], eps: &[f64], rho: &[f64]) -> f64 {
    let m = means.len();
    let frame = |j: usize| [eps[j], means[j], sds[j]];
    let singles: f64 = (0..m).map(|j| prob_outside(eps[j], means[j], sds[j])).sum();
    let pairs: f64 = (0..m.saturating_sub(1)).map(|j| prob_both_outside(frame(j), frame(j + 1), rho[j])).sum();
    (singles * (1.0 + BVN_REL_ERROR) - pairs * (1.0 - BVN_REL_ERROR)).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With ρ = 0 the window's frames are independent: the exact value Π p_j
    /// lies within the bounds, which are exact for m <= 2, and the upper one
    /// is the smallest adjacent pair's product.
    #[test]
    fn bounds_contain_the_independent_product() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..2000 {
            let m = 1 + case % 6;
            let means: Vec<f64> = (0..m).map(|_| 4.0 * uniform() - 2.0).collect();
            let sds: Vec<f64> = (0..m).map(|_| 0.2 + uniform()).collect();
            let eps: Vec<f64> = (0..m).map(|_| 0.1 + 2.0 * uniform()).collect();
            let exact: f64 = (0..m).map(|j| prob_outside(eps[j], means[j], sds[j])).product();
            let (lo, hi) = all_outside_bounds(&means, &sds, &eps, &vec![0.0; m - 1]);
            assert!(
                lo <= exact * (1.0 + 1e-12) && exact <= hi * (1.0 + 1e-12),
                "m = {m}: {exact:e} not in [{lo:e}, {hi:e}]"
            );
            if m <= 2 {
                assert!(hi - lo <= 3e-12 * exact, "m = {m}: [{lo:e}, {hi:e}] around {exact:e}");
            }
            // The upper bound is the smallest adjacent pair, here a product of two singles.
            let p: Vec<f64> = (0..m).map(|j| prob_outside(eps[j], means[j], sds[j])).collect();
            let pair = (1..m).map(|j| p[j - 1] * p[j]).fold(p[0], f64::min);
            assert!(hi <= pair * (1.0 + 3e-12), "m = {m}: upper {hi:e} above the smallest pair {pair:e}");
        }
    }
}
