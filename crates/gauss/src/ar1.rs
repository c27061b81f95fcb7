//! The exact N-frame false alarm probability of a threshold test on a
//! stationary first-order autoregressive (AR(1), Gauss-Markov) residual: the
//! truth that the Sidak-type bounds of seed 001 (eqs. (19), (20)) bound.
//!
//! # Method
//! Standardise the residual to unit variance, X_{k+1} = ρ X_k + s e_k with
//! s = sqrt(1 - ρ²).  Let f_k be the density of X_k restricted to the
//! paths that stayed inside `|x| <= t` up to k.  The probability of a first
//! alarm at k + 1 is the positive integral
//! `a_{k+1} = ∫_{-t}^{t} f_k(x) P(|N(ρx, s²)| > t) dx`,
//! and `P_N = P(|X_1| > t) + Σ_{k=1}^{N-1} a_{k+1}`, a sum of positive terms
//! that keeps its relative accuracy when P_N is 1e-12.  The recursion
//! `f_{k+1}(y) = ∫ f_k(x) φ((y - ρx)/s)/s dx` is discretised with the
//! 15-point Kronrod rule on panels of width min(s, 1) (Nyström's method),
//! each column scaled so that the mass leaving a node in one step is exactly
//! the exit probability computed in closed form (without this, the rule's
//! tiny but systematic mass error accumulates over thousands of frames).
//! After a few hundred to a few thousand steps f_k settles, up to scale, onto
//! the quasi-stationary density, and the conditional hazard
//! `h_k = a_{k+1} / ∫ f_k` converges geometrically (ratio about |ρ|); once its
//! remaining change is below 1e-15 relative, the rest of the sum is the
//! geometric tail `m_K (1 - (1 - h)^{N-K})`, evaluated with `ln_1p`/`exp_m1`.

use crate::error::GaussError;
use crate::interval::prob_outside;
use crate::normal::norm_pdf;
use crate::quad::kronrod_nodes;
use crate::sidak::{require_threshold, require_variance};

/// Kernel entries below this fraction of the peak density are dropped
/// (e^-40: far below the rounding of the row sums).
const KERNEL_REACH: f64 = 9.0;
/// Relative size of the hazard's remaining change at which the geometric tail is used.
const SETTLED: f64 = 1e-15;

/// The probability that a zero-mean stationary AR(1) residual with variance
/// `beta0` and lag-one covariance `beta1` (so ρ = β1/β0) crosses the band
/// `|r| <= threshold` at least once in `n` consecutive frames.
///
/// # Errors
/// [`GaussError::InvalidParameter`] for `beta0` not positive and finite,
/// `|beta1/beta0| > 0.999` (the quasi-stationary limit is reached too slowly
/// beyond), `threshold` not positive (+inf gives 0), `threshold/√β0 > 38`,
/// and `n = 0`.
///
/// # Accuracy
/// Relative error below 1e-10 for `threshold/√β0` in [0.5, 38], |ρ| <= 0.999
/// and any n (measured: 3.4e-13 against an independent dense Nyström sum over
/// every frame, testdata/seed001/ar1.json; 1e-11 against the bivariate and
/// trivariate kernels for n = 2, 3; and inside a Monte Carlo CI).  Cost: O(n_nodes² · min(n, K)), with n_nodes about
/// 30 t / min(s, 1) and K the settling time, about 35/ln(1/|ρ|) steps
/// (1.4e3 for ρ = 0.976).
///
/// # Examples
/// ```
/// // Independent frames (ρ = 0): exactly 1 - (1 - p1)^n.
/// let p1 = fdcert_gauss::prob_outside(3.0, 0.0, 1.0);
/// let exact = fdcert_gauss::ar1_false_alarm(1.0, 0.0, 3.0, 100).unwrap();
/// assert!((exact / fdcert_gauss::sidak_bound(p1, 100).unwrap() - 1.0).abs() < 1e-12);
/// ```
pub fn ar1_false_alarm(beta0: f64, beta1: f64, threshold: f64, n: u64) -> Result<f64, GaussError> {
    require_variance(beta0)?;
    let rho = beta1 / beta0;
    if rho.is_nan() || rho.abs() > 0.999 {
        return Err(GaussError::InvalidParameter {
            name: "beta1",
            value: beta1,
            expected: "a lag-one covariance with |beta1| <= 0.999 beta0",
        });
    }
    require_threshold(threshold)?;
    if n == 0 {
        return Err(GaussError::InvalidParameter { name: "n", value: 0.0, expected: "at least 1" });
    }
    if threshold == f64::INFINITY {
        return Ok(0.0);
    }
    let t = threshold / beta0.sqrt();
    if t > 38.0 {
        return Err(GaussError::InvalidParameter {
            name: "threshold",
            value: threshold,
            expected: "at most 38 standard deviations (the first-frame probability underflows)",
        });
    }
    Ok(Ar1Chain::new(t, rho).false_alarm(n).clamp(0.0, 1.0))
}

/// The Nyström discretisation of the killed AR(1) transition on [-t, t].
struct Ar1Chain {
    nodes: Vec<f64>,
    weights: Vec<f64>,
    /// P(|X_{k+1}| > t | X_k = node).
    exit: Vec<f64>,
    /// Row i: the first column index and the kernel values w_j φ((x_i - ρ x_j)/s)/s
    /// for the j in the band (the density at node i after one step).
    rows: Vec<(usize, Vec<f64>)>,
    first_frame_alarm: f64,
}

impl Ar1Chain {
    fn new(t: f64, rho: f64) -> Self {
        let s = ((1.0 - rho) * (1.0 + rho)).sqrt();
        let panels = ((2.0 * t) / s.min(1.0)).ceil().max(2.0) as usize;
        let h = 2.0 * t / panels as f64;
        let (mut nodes, mut weights) = (Vec::new(), Vec::new());
        for p in 0..panels {
            let a = -t + h * p as f64;
            let b = if p + 1 == panels { t } else { a + h };
            for (x, w) in kronrod_nodes(a, b) {
                nodes.push(x);
                weights.push(w);
            }
        }
        // kronrod_nodes interleaves the mirror nodes; sort once so bands are contiguous.
        let mut order: Vec<usize> = (0..nodes.len()).collect();
        order.sort_unstable_by(|&i, &j| nodes[i].total_cmp(&nodes[j]));
        let nodes: Vec<f64> = order.iter().map(|&i| nodes[i]).collect();
        let weights: Vec<f64> = order.iter().map(|&i| weights[i]).collect();
        let exit: Vec<f64> = nodes.iter().map(|&x| prob_outside(t, rho * x, s)).collect();
        let mut rows: Vec<(usize, Vec<f64>)> = nodes
            .iter()
            .map(|&y| {
                let (lo, hi) = if rho == 0.0 {
                    (0, nodes.len())
                } else {
                    // |y - ρ x| <= reach·s  ⇔  x within (y ∓ reach·s)/ρ.
                    let (a, b) = ((y - KERNEL_REACH * s) / rho, (y + KERNEL_REACH * s) / rho);
                    let (a, b) = (a.min(b), a.max(b));
                    (nodes.partition_point(|&x| x < a), nodes.partition_point(|&x| x <= b))
                };
                let vals = (lo..hi).map(|j| weights[j] * norm_pdf((y - rho * nodes[j]) / s) / s).collect();
                (lo, vals)
            })
            .collect();
        // Conserve probability exactly: the mass that leaves node j in one
        // step is the exact exit probability, so scale column j to carry
        // 1 - exit_j.  This removes the kernel quadrature's (tiny but
        // systematic) mass error, which would otherwise accumulate over
        // thousands of frames.
        let mut carried = vec![0.0; nodes.len()];
        for (i, (lo, vals)) in rows.iter().enumerate() {
            for (j, v) in (*lo..).zip(vals) {
                carried[j] += weights[i] * v / weights[j];
            }
        }
        for (lo, vals) in &mut rows {
            for (j, v) in (*lo..).zip(vals.iter_mut()) {
                if carried[j] > 0.0 {
                    *v *= (1.0 - exit[j]) / carried[j];
                }
            }
        }
        Ar1Chain { nodes, weights, exit, rows, first_frame_alarm: prob_outside(t, 0.0, 1.0) }
    }

    fn false_alarm(&self, n: u64) -> f64 {
        // f holds f_k / scale; `mass` is ∫ f_k in absolute terms.
        let mut f: Vec<f64> = self.nodes.iter().map(|&x| norm_pdf(x)).collect();
        let mut next = vec![0.0; f.len()];
        let mut total = self.first_frame_alarm;
        let mut scale = 1.0;
        let (mut hazard_prev, mut change_prev) = (f64::NAN, f64::NAN);
        // The settling test must hold on two consecutive frames, so that a
        // momentary zero of the change (two decaying modes crossing) cannot stop it.
        let mut settled_frames = 0;
        for k in 1..n {
            let mass: f64 = f.iter().zip(&self.weights).map(|(v, w)| v * w).sum::<f64>() * scale;
            if mass.is_nan() || mass <= 0.0 {
                // No mass left inside (a threshold of almost no width): every path has alarmed.
                return total.min(1.0);
            }
            let alarm: f64 =
                f.iter().zip(&self.weights).zip(&self.exit).map(|((v, w), e)| v * w * e).sum::<f64>() * scale;
            total += alarm;
            let hazard = alarm / mass;
            let change = (hazard - hazard_prev).abs();
            if k + 1 < n && change_prev.is_finite() {
                let ratio = (change / change_prev).min(0.999_999);
                let remaining = if change_prev > 0.0 { change * ratio / (1.0 - ratio) } else { 0.0 };
                let settled = remaining <= SETTLED * hazard || change <= 4.0 * f64::EPSILON * hazard;
                settled_frames = if settled { settled_frames + 1 } else { 0 };
                if settled_frames == 2 {
                    // Frames k+2..n: the surviving mass after frame k+1 decays by (1 - h).
                    let survive = mass - alarm;
                    let steps = (n - k - 1) as f64;
                    return total + survive * -(steps * (-hazard).ln_1p()).exp_m1();
                }
            }
            (hazard_prev, change_prev) = (hazard, if hazard_prev.is_finite() { change } else { f64::NAN });
            for (out, (lo, vals)) in next.iter_mut().zip(&self.rows) {
                *out = vals.iter().zip(&f[*lo..]).map(|(kv, fv)| kv * fv).sum();
            }
            std::mem::swap(&mut f, &mut next);
            // Keep f near unit mass so nothing underflows over long horizons.
            let m: f64 = f.iter().zip(&self.weights).map(|(v, w)| v * w).sum();
            if m > 0.0 {
                f.iter_mut().for_each(|v| *v /= m);
                scale *= m;
            }
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bivariate::box_escape;
    use crate::trivariate::box3_escape;

    #[test]
    fn two_and_three_frames_match_the_box_kernels() {
        for &(t, rho) in &[(2.0, 0.5), (4.0, 0.9), (6.0, 0.97), (3.0, -0.7), (7.5, 0.99)] {
            let p2 = ar1_false_alarm(1.0, rho, t, 2).unwrap();
            let truth2 = prob_outside(t, 0.0, 1.0) + box_escape(t, rho);
            assert!((p2 / truth2 - 1.0).abs() < 1e-11, "n=2 t={t} rho={rho}: {p2} vs {truth2}");
            let p3 = ar1_false_alarm(1.0, rho, t, 3).unwrap();
            let truth3 = truth2 + box3_escape(t, rho, rho * rho);
            assert!((p3 / truth3 - 1.0).abs() < 1e-11, "n=3 t={t} rho={rho}: {p3} vs {truth3}");
        }
    }

    #[test]
    fn errors_name_the_parameter() {
        let name = |r: Result<f64, GaussError>| match r {
            Err(GaussError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert_eq!(name(ar1_false_alarm(0.0, 0.0, 1.0, 5)), "beta0");
        assert_eq!(name(ar1_false_alarm(1.0, 0.9995, 1.0, 5)), "beta1");
        assert_eq!(name(ar1_false_alarm(1.0, 0.5, -1.0, 5)), "threshold");
        assert_eq!(name(ar1_false_alarm(1.0, 0.5, 39.0, 5)), "threshold");
        assert_eq!(name(ar1_false_alarm(1.0, 0.5, 1.0, 0)), "n");
        assert_eq!(ar1_false_alarm(1.0, 0.5, f64::INFINITY, 5).unwrap(), 0.0);
    }
}
