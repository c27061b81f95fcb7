//! The other side of the Sidak-type bounds: a rigorous lower bound on the
//! N-step false alarm P(|r_i| > T for some i <= N) of a zero-mean stationary
//! Gaussian residual, from its single, pairwise and three-frame probabilities.
//!
//! # Derivation (docs/certify.md, "lower bounds on the false alarm")
//! With A_i = {|r_i| > T}, the union is the disjoint sum of the first
//! exceedances, P(∪_{i<=N} A_i) = Σ_i P(A_i ∩ A_{i-1}ᶜ ∩ … ∩ A_1ᶜ).  The first
//! two terms are p_1 = P(A_1) and e_2 = P(A_1ᶜ A_2) (the bivariate kernel
//! [`box_escape`]); for i >= 3 the event "no exceedance in the two frames
//! before" contains the first exceedance at i, and the difference lies in
//! ∪_{j<=i-3} A_i A_j, so by stationarity each term is at least
//! `max(0, e_3 − Σ_{d=3}^{i-1} o_d)`, with e_3 = P(A_1ᶜ A_2ᶜ A_3)
//! ([`box3_escape`]) and o_d = P(A_0 A_d) ([`prob_both_outside`]).  This
//! "first-exceedance" bound is tight where exceedances are rare and come in
//! short runs (it is e_3 per frame where the third-order upper bound is
//! e_3/Q_2).  Where they are frequent or cluster over many frames, the
//! Dawson–Sankoff bound `2 S_1/(k+1) − 2 S_2/(k(k+1))`, k = 1 + ⌊2 S_2/S_1⌋,
//! with S_1 = N p_1 and S_2 = Σ_{d>=1} (N − d) o_d, is larger; the larger of
//! the two is returned.
//!
//! Lags beyond those given enter through a bound `tail` on their correlation:
//! o_d is non-decreasing in |ρ_d| (Šidák 1968: P(|X| <= t, |Y| <= t) is), so
//! o_d <= o(tail) for every later lag.  Without a tail bound only the frames
//! the given lags cover are used (the union over N frames contains theirs).

use crate::bivariate::box_escape;
use crate::error::GaussError;
use crate::interval::prob_outside;
use crate::runs::prob_both_outside;
use crate::sidak::{require_threshold, require_variance};
use crate::sum::CompensatedSum;
use crate::trivariate::box3_escape;

/// Relative evaluation error allowed for each term (the trivariate kernel
/// documents 1e-10, the others 1e-12): lowered terms are multiplied by
/// 1 − this, raised ones by 1 + this.
const TERM_REL_ERROR: f64 = 1e-10;

/// A rigorous lower bound on the probability that a zero-mean stationary
/// Gaussian residual with autocovariances `beta` = [β_0, β_1, …, β_L] leaves
/// the band |r| <= `threshold` in at least one of `n` consecutive frames;
/// `tail`, when given, bounds |β_d|/β_0 for every lag L < d < n.
///
/// # Errors
/// [`GaussError::InvalidParameter`] for β_0 not positive and finite, a
/// correlation |β_d/β_0| >= 1 (d >= 1) or NaN, a threshold not positive (+inf
/// gives 0), a tail outside [0, 1), `n = 0`; [`GaussError::LengthMismatch`]
/// for fewer than 3 lags when n >= 3 (2 when n = 2).
///
/// # Accuracy
/// A bound on the truth for the given lags (every term is lowered or raised by
/// its evaluation error, 1e-10 relative), for T/√β_0 <= 38.  Measured against
/// the exact AR(1) false alarm ([`crate::ar1_false_alarm`]) over random ρ, T and
/// N in tests/union.rs: below it everywhere; where N·P(|r| > T) <= 0.01 the
/// worst lower/truth measured is 0.9994 for |ρ| <= 0.5, 0.949 for |ρ| <= 0.8,
/// 0.684 for |ρ| <= 0.9 and 0.548 for |ρ| <= 0.95 (clustered exceedances).
///
/// # Examples
/// ```
/// // Independent frames: the bound lies below 1 - (1 - p)^N and near it when N p is small.
/// let p = fdcert_gauss::prob_outside(4.0, 0.0, 1.0);
/// let exact = fdcert_gauss::sidak_bound(p, 1000).unwrap();
/// let lower = fdcert_gauss::union_lower_bound(&[1.0, 0.0, 0.0], Some(0.0), 4.0, 1000).unwrap();
/// assert!(lower <= exact && lower > 0.96 * exact);
/// ```
///
/// [ref: beyond]
pub fn union_lower_bound(beta: &[f64], tail: Option<f64>, threshold: f64, n: u64) -> Result<f64, GaussError> {
    let beta0 = beta.first().copied().unwrap_or(f64::NAN);
    require_variance(beta0)?;
    require_threshold(threshold)?;
    if n == 0 {
        return Err(GaussError::InvalidParameter { name: "n", value: 0.0, expected: "at least 1" });
    }
    let needed = (n.min(3)) as usize;
    if beta.len() < needed {
        return Err(GaussError::LengthMismatch { what: "beta", expected: needed, found: beta.len() });
    }
    let rho: Vec<f64> = beta.iter().map(|b| b / beta0).collect();
    if let Some(&bad) = rho[1..].iter().find(|r| r.is_nan() || r.abs() >= 1.0) {
        return Err(GaussError::InvalidParameter {
            name: "beta",
            value: bad * beta0,
            expected: "lags with |beta_d| < beta_0 (a regular stationary residual)",
        });
    }
    if let Some(t) = tail
        && !(0.0..1.0).contains(&t)
    {
        return Err(GaussError::InvalidParameter { name: "tail", value: t, expected: "a correlation bound in [0, 1)" });
    }
    let t = threshold / beta0.sqrt();
    if t == f64::INFINITY {
        return Ok(0.0);
    }
    let low = |x: f64| x * (1.0 - TERM_REL_ERROR);
    let high = |x: f64| x * (1.0 + TERM_REL_ERROR);
    let p1 = prob_outside(t, 0.0, 1.0);
    if n == 1 {
        return Ok(low(p1));
    }
    let last_lag = rho.len() - 1;
    // Frames the bound covers: all n with a tail bound, else those the lags reach.
    let frames = if tail.is_some() { n } else { n.min(last_lag as u64 + 1) };
    let both = |r: f64| high(prob_both_outside([t, 0.0, 1.0], [t, 0.0, 1.0], r));
    let pairs: Vec<f64> = (1..=last_lag.min((frames - 1) as usize)).map(|d| both(rho[d])).collect();
    let tail_pair = tail.map_or(0.0, both);

    // Dawson–Sankoff with S_2 = Σ_d (N − d) o_d.
    let k_frames = frames as f64;
    let s1 = low(k_frames * p1);
    let mut s2 = CompensatedSum::default();
    for (i, o) in pairs.iter().enumerate() {
        s2.add((k_frames - (i + 1) as f64) * o);
    }
    let beyond = (frames - 1).saturating_sub(last_lag as u64) as f64;
    s2.add(tail_pair * beyond * (beyond + 1.0) / 2.0);
    let s2 = s2.value();
    let k = 1.0 + (2.0 * s2 / s1).floor();
    let dawson_sankoff = if s1 > 0.0 { 2.0 * s1 / (k + 1.0) - 2.0 * s2 / (k * (k + 1.0)) } else { 0.0 };

    // The first-exceedance bound.
    let mut first = CompensatedSum::default();
    first.add(low(p1));
    first.add(low(box_escape(t, rho[1])));
    if frames >= 3 {
        let e3 = low(box3_escape(t, rho[1], rho[2]));
        // T_i = Σ_{d=3}^{i-1} o_d over the explicit lags, frame by frame.
        let mut lagged = CompensatedSum::default();
        let explicit_end = frames.min(last_lag as u64 + 1);
        let mut exhausted = false;
        for i in 3..=explicit_end {
            if i >= 4 {
                lagged.add(pairs[(i - 2) as usize]);
            }
            let term = e3 - lagged.value();
            if term <= 0.0 {
                // T_i only grows: no later frame adds anything.
                exhausted = true;
                break;
            }
            first.add(term);
        }
        // Frame last_lag + 1 + j: T_i is the explicit sum plus at most j·o(tail).
        if !exhausted && frames > explicit_end {
            let start = e3 - lagged.value();
            let count = (frames - explicit_end) as f64;
            let positive = if tail_pair > 0.0 { count.min((start / tail_pair).floor()) } else { count };
            if positive > 0.0 {
                first.add(positive * start - tail_pair * positive * (positive + 1.0) / 2.0);
            }
        }
    }
    let bound = first.value().max(dawson_sankoff).max(0.0);
    Ok(if bound.is_nan() { 0.0 } else { bound.min(1.0) })
}
