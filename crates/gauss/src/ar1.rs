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
use crate::interval::{prob_inside, prob_outside};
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
///
/// [ref: beyond]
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

/// The two FDI metrics of a threshold test on a stationary AR(1) residual
/// (variance `beta0`, lag-one covariance `beta1`) to which a fault adds a
/// deterministic mean from frame k on: the N-frame false alarm probability
/// P[T_S <= N | no fault] and, for every failure frame k = 1..=n, the missed
/// detection probability P[T_S >= k + N0 | T_1 = k] = P(no alarm in frames
/// 1 … k+N0-1), seed 002 Sec. 2.2 items 2-3, with N0 = `fault_means.len()`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ar1Detection {
    /// P(at least one alarm in frames 1..=n), no fault: [`ar1_false_alarm`].
    pub false_alarm: f64,
    /// `missed[k-1]` = P(no alarm in frames 1 … k+N0-1 | fault from frame k), k = 1..=n.
    pub missed: Vec<f64>,
}

/// The false alarm and the missed detection after every failure frame of a
/// threshold test `|r| > threshold` on a stationary AR(1) residual whose mean
/// is `fault_means[i]` in the i-th frame after the fault (i = 0 at the failure
/// frame), for i < N0 = `fault_means.len()`, and 0 before the fault.  Frames
/// are numbered 1..=n as in seed 002; at frame 1 the residual is at its
/// stationary distribution.  The N0 frames after a fault may run past frame
/// n (the failure needs N0 consecutive bad frames wherever the window ends).
///
/// # Method
/// The healthy recursion of [`ar1_false_alarm`] gives the alarm-free density
/// f_{k-1} after frame k-1.  With the standardised means m_i and the
/// alarm-free sets D_i = [-t - m_i, t - m_i] of the noise in the faulty
/// frames, the probability of no alarm in frames k+i+1 … k+N0-1 given the
/// noise x at frame k+i obeys the backward recursion
/// `E_{N0-1} = 1`, `E_{N0-2}(x) = P(|ρx + s Z + m_{N0-1}| <= t)` (closed form),
/// `E_i(x) = ∫_{D_{i+1}} φ_s(y - ρx) E_{i+1}(y) dy` (15-point Kronrod panels of
/// width min(s, 1) on each D_i), and then `M(k) = ∫ f_{k-1} E_{-1}` for k >= 2,
/// `M(1) = ∫_{D_0} φ E_0`: one inner product per frame, since E does not
/// depend on k.  Once the healthy hazard has settled (see
/// [`ar1_false_alarm`]), f_{k-1} keeps its shape and only loses mass by the
/// factor 1 - h per frame, so M(k) = M(K) (1 - h)^{k-K} from there on: O(n)
/// after the settling time.
///
/// # Errors
/// Those of [`ar1_false_alarm`]; `fault_means` empty or not finite.
///
/// # Accuracy
/// The false alarm as [`ar1_false_alarm`]; each missed-detection probability
/// to 1e-10 relative or 1e-300 absolute on the domain of [`ar1_false_alarm`]
/// with |m_i| <= 40 (tests: against the closed form for ρ = 0, against an
/// adaptive bivariate integral for N0 = 2, and against Monte Carlo).
/// Memory: 8 n bytes for the table.
///
/// # Examples
/// ```
/// // Independent frames (ρ = 0), a bias of 4 on a unit residual, threshold 3, N0 = 2:
/// // M(k) = (1 - P_F)^(k-1) (1 - P_D)^2.
/// let d = fdcert_gauss::ar1_detection(1.0, 0.0, 3.0, &[4.0, 4.0], 10).unwrap();
/// let (p_f, p_d) = (fdcert_gauss::prob_outside(3.0, 0.0, 1.0), fdcert_gauss::prob_outside(3.0, 4.0, 1.0));
/// let closed = (1.0 - p_f).powi(4) * (1.0 - p_d).powi(2);
/// assert!((d.missed[4] / closed - 1.0).abs() < 1e-12);
/// ```
///
/// [ref: beyond]
pub fn ar1_detection(
    beta0: f64,
    beta1: f64,
    threshold: f64,
    fault_means: &[f64],
    n: u64,
) -> Result<Ar1Detection, GaussError> {
    ar1_false_alarm(beta0, beta1, threshold, n)?;
    if fault_means.is_empty() {
        return Err(GaussError::InvalidParameter {
            name: "fault_means",
            value: 0.0,
            expected: "at least one faulty frame (N0 >= 1)",
        });
    }
    if let Some(&bad) = fault_means.iter().find(|m| !m.is_finite()) {
        return Err(GaussError::InvalidParameter { name: "fault_means", value: bad, expected: "finite means" });
    }
    let count = usize::try_from(n).map_err(|_| GaussError::InvalidParameter {
        name: "n",
        value: n as f64,
        expected: "a table that fits in memory",
    })?;
    let sd = beta0.sqrt();
    let rho = beta1 / beta0;
    if threshold == f64::INFINITY {
        return Ok(Ar1Detection { false_alarm: 0.0, missed: vec![1.0; count] });
    }
    let t = threshold / sd;
    let chain = Ar1Chain::new(t, rho);
    let means: Vec<f64> = fault_means.iter().map(|m| m / sd).collect();
    let (after_healthy, first) = chain.fault_functional(&means);
    let sweep = chain.sweep(n, Some((&after_healthy, first)));
    Ok(Ar1Detection {
        false_alarm: sweep.false_alarm.clamp(0.0, 1.0),
        missed: sweep.missed.into_iter().map(|m| m.clamp(0.0, 1.0)).collect(),
    })
}

/// What one pass of the healthy recursion yields.
struct Sweep {
    false_alarm: f64,
    /// M(k), k = 1..=n, when a fault functional was given.
    missed: Vec<f64>,
}

/// 15-point Kronrod nodes and weights on [a, b] in panels of width at most
/// `width`, sorted by abscissa.
fn panel_nodes(a: f64, b: f64, width: f64) -> (Vec<f64>, Vec<f64>) {
    let panels = ((b - a) / width).ceil().max(2.0) as usize;
    let h = (b - a) / panels as f64;
    let mut pairs: Vec<(f64, f64)> = (0..panels)
        .flat_map(|p| {
            let lo = a + h * p as f64;
            let hi = if p + 1 == panels { b } else { lo + h };
            kronrod_nodes(lo, hi)
        })
        .collect();
    // kronrod_nodes interleaves the mirror nodes; sort once so bands are contiguous.
    pairs.sort_unstable_by(|p, q| p.0.total_cmp(&q.0));
    pairs.into_iter().unzip()
}

/// The Nyström discretisation of the killed AR(1) transition on [-t, t].
struct Ar1Chain {
    t: f64,
    rho: f64,
    s: f64,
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
        let (nodes, weights) = panel_nodes(-t, t, s.min(1.0));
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
        Ar1Chain { t, rho, s, nodes, weights, exit, rows, first_frame_alarm: prob_outside(t, 0.0, 1.0) }
    }

    fn false_alarm(&self, n: u64) -> f64 {
        self.sweep(n, None).false_alarm
    }

    /// The fault functional: E_{-1} at the healthy nodes and M(1) (see
    /// [`ar1_detection`]), for the standardised faulty-frame means `m`.
    fn fault_functional(&self, m: &[f64]) -> (Vec<f64>, f64) {
        let (t, rho, s) = (self.t, self.rho, self.s);
        let last = m.len() - 1;
        // E on the nodes of D_i, from i = N0-1 down; `None` stands for E_{N0-1} = 1.
        let mut e: Option<(Vec<f64>, Vec<f64>, Vec<f64>)> = None;
        // E_{i}(x) given E_{i+1} on D_{i+1} (its nodes, weights, values) and the mean of frame i+1.
        let step = |x: f64, next: &Option<(Vec<f64>, Vec<f64>, Vec<f64>)>, m_next: f64| -> f64 {
            match next {
                None => prob_inside(t, rho * x + m_next, s),
                Some((ys, ws, vs)) => {
                    let (lo, hi) = (rho * x - KERNEL_REACH * s, rho * x + KERNEL_REACH * s);
                    let (a, b) = (ys.partition_point(|&y| y < lo), ys.partition_point(|&y| y <= hi));
                    (a..b).map(|j| ws[j] * norm_pdf((ys[j] - rho * x) / s) / s * vs[j]).sum()
                }
            }
        };
        for i in (0..last).rev() {
            let (xs, ws) = panel_nodes(-t - m[i], t - m[i], s.min(1.0));
            let vs: Vec<f64> = xs.iter().map(|&x| step(x, &e, m[i + 1])).collect();
            e = Some((xs, ws, vs));
        }
        let after_healthy: Vec<f64> = self.nodes.iter().map(|&x| step(x, &e, m[0])).collect();
        let first = match &e {
            None => prob_inside(t, m[0], 1.0),
            Some((xs, ws, vs)) => xs.iter().zip(ws).zip(vs).map(|((&x, w), v)| w * norm_pdf(x) * v).sum(),
        };
        (after_healthy, first)
    }

    /// The healthy recursion over frames 1..=n: the first-alarm probabilities
    /// summed into the false alarm and, given a fault functional (E_{-1} at
    /// the nodes, M(1)), the missed detection after every failure frame.
    fn sweep(&self, n: u64, fault: Option<(&[f64], f64)>) -> Sweep {
        let table = fault.map_or(0, |_| n as usize);
        let mut missed = Vec::with_capacity(table);
        if let Some((_, first)) = fault {
            missed.push(first);
        }
        // Frames k+1..=n: M(k+1) = M(k) (1 - h)^(...) once f keeps its shape; absent mass gives 0.
        let finish = |missed: &mut Vec<f64>, from: f64, hazard: f64| {
            let ln_keep = (-hazard).ln_1p();
            let start = missed.len();
            missed.extend((1..=table - start).map(|j| from * (j as f64 * ln_keep).exp()));
        };
        // f holds f_k / scale; `mass` is ∫ f_k in absolute terms.
        let mut f: Vec<f64> = self.nodes.iter().map(|&x| norm_pdf(x)).collect();
        let mut next = vec![0.0; f.len()];
        let mut total = self.first_frame_alarm;
        let mut scale = 1.0;
        let (mut hazard_prev, mut change_prev) = (f64::NAN, f64::NAN);
        let mut ratio_prev = f64::NAN;
        // The settling test must hold on two consecutive frames, so that a
        // momentary zero of the change (two decaying modes crossing) cannot stop it.
        let mut settled_frames = 0;
        for k in 1..n {
            let mass: f64 = f.iter().zip(&self.weights).map(|(v, w)| v * w).sum::<f64>() * scale;
            if mass.is_nan() || mass <= 0.0 {
                // No mass left inside (a threshold of almost no width): every path has alarmed.
                missed.resize(table, 0.0);
                return Sweep { false_alarm: total.min(1.0), missed };
            }
            let alarm: f64 =
                f.iter().zip(&self.weights).zip(&self.exit).map(|((v, w), e)| v * w * e).sum::<f64>() * scale;
            total += alarm;
            // M(k+1) and its ratio to the surviving mass, which must settle too.
            let mut ratio_settled = true;
            if let Some((e, _)) = fault {
                let m = f.iter().zip(&self.weights).zip(e).map(|((v, w), e)| v * w * e).sum::<f64>() * scale;
                missed.push(m);
                let ratio = m / mass;
                ratio_settled = (ratio - ratio_prev).abs() <= 1e-14 * ratio;
                ratio_prev = ratio;
            }
            let hazard = alarm / mass;
            let change = (hazard - hazard_prev).abs();
            if k + 1 < n && change_prev.is_finite() {
                let ratio = (change / change_prev).min(0.999_999);
                let remaining = if change_prev > 0.0 { change * ratio / (1.0 - ratio) } else { 0.0 };
                let settled = ratio_settled && (remaining <= SETTLED * hazard || change <= 4.0 * f64::EPSILON * hazard);
                settled_frames = if settled { settled_frames + 1 } else { 0 };
                if settled_frames == 2 {
                    // Frames k+2..n: the surviving mass after frame k+1 decays by (1 - h).
                    let survive = mass - alarm;
                    let steps = (n - k - 1) as f64;
                    if fault.is_some() {
                        let from = *missed.last().expect("pushed above");
                        finish(&mut missed, from, hazard);
                    }
                    return Sweep { false_alarm: total + survive * -(steps * (-hazard).ln_1p()).exp_m1(), missed };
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
        Sweep { false_alarm: total, missed }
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
    fn missed_detection_matches_the_closed_form_for_independent_frames() {
        let (t, means) = (3.0, [2.0, 4.5, 3.5]);
        let d = ar1_detection(1.0, 0.0, t, &means, 50).unwrap();
        let p_f = prob_outside(t, 0.0, 1.0);
        let stay: f64 = means.iter().map(|&m| prob_inside(t, m, 1.0)).product();
        for k in [1usize, 2, 17, 50] {
            let closed = (1.0 - p_f).powi(k as i32 - 1) * stay;
            eprintln!("ρ = 0, k = {k}: rel. error {:.1e}", (d.missed[k - 1] / closed - 1.0).abs());
            assert!((d.missed[k - 1] / closed - 1.0).abs() < 1e-12, "k={k}: {} vs {closed}", d.missed[k - 1]);
        }
        assert!((d.false_alarm / ar1_false_alarm(1.0, 0.0, t, 50).unwrap() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn two_faulty_frames_match_an_adaptive_integral() {
        // M(1) = ∫_{D_0} φ(x) P(|ρx + sZ + m_1| <= t) dx, integrated adaptively with breaks at the
        // ends; M(2) = ∫_{-t}^{t} φ(x) ∫_{D_0} φ_s(y - ρx) P(|ρy + sZ + m_1| <= t) dy dx.
        for &(t, rho, m0, m1) in
            &[(3.0f64, 0.9f64, 4.0f64, 5.0f64), (2.0, -0.6, 1.0, 2.5), (5.0, 0.99, 7.0, 6.0), (4.0, 0.5, -6.0, -6.0)]
        {
            let s: f64 = ((1.0 - rho) * (1.0 + rho)).sqrt();
            let d = ar1_detection(1.0, rho, t, &[m0, m1], 2).unwrap();
            let inner = |y: f64| prob_inside(t, rho * y + m1, s);
            let m1_direct = crate::quad::integrate(|x| norm_pdf(x) * inner(x), &[-t - m0, -m0, t - m0], 1e-14);
            assert!((d.missed[0] / m1_direct - 1.0).abs() < 1e-10, "M(1) {} vs {m1_direct}", d.missed[0]);
            let after = |x: f64| {
                let c = rho * x;
                crate::quad::integrate(
                    |y| norm_pdf((y - c) / s) / s * inner(y),
                    &[
                        -t - m0,
                        (c - 8.0 * s).clamp(-t - m0, t - m0),
                        c.clamp(-t - m0, t - m0),
                        (c + 8.0 * s).clamp(-t - m0, t - m0),
                        t - m0,
                    ],
                    1e-14,
                )
            };
            let m2_direct = crate::quad::integrate(|x| norm_pdf(x) * after(x), &[-t, 0.0, t], 1e-13);
            eprintln!(
                "t = {t}, ρ = {rho}: M(1) rel. error {:.1e}, M(2) {:.1e}",
                (d.missed[0] / m1_direct - 1.0).abs(),
                (d.missed[1] / m2_direct - 1.0).abs()
            );
            assert!((d.missed[1] / m2_direct - 1.0).abs() < 1e-10, "M(2) {} vs {m2_direct}", d.missed[1]);
        }
    }

    #[test]
    fn missed_detection_never_grows_with_the_failure_frame() {
        // M(k+1) <= M(k): stationarity shifts frames 1..k+N0 onto 0..k+N0-1 and drops frame 0's test.
        let d = ar1_detection(2.0, 1.7, 4.0, &[3.0, 3.5, 4.0, 4.5], 5000).unwrap();
        assert!(d.missed.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-13)));
        assert!(d.missed[4999] < d.missed[0]);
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
