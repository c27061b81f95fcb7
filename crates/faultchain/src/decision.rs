//! Decision functions beyond one threshold under the Markov fault chain,
//! the next step Wheeler et al. name in Sec. V: an m-consecutive
//! persistence rule and an up-down counter (the F-100 report's Sec. 5.1.3
//! style), each driven by the exceedances e_k = I(|r_k| > ε_k).  The
//! metrics are those of eqs. (3)-(8) with the alarm A_k of the rule in
//! place of the single decision δ_k.
//!
//! # Exact where the residual is white given the mode sequence
//! Given the failure times τ = (τ_1, …, τ_ℓ), the residual is Gaussian with
//! mean r̂_j + Σ_i g_i(j, τ_i) and variance Q_j.  When its values at
//! different steps are uncorrelated (the noise reaches the residual through
//! D only, or through states the residual never sees), they are independent,
//! and the rule's state is a Markov chain with step-j transition
//! probabilities p_j(τ) = P(|r_j| > ε_j | τ) and 1 − p_j(τ).  So
//! P(A_k = 1 | τ) is one forward pass of that chain, and
//! P^TP_k = Σ_{τ: min τ_i <= k} P(τ) P(A_k = 1 | τ),
//! P^FP_k = P(no failure by k) P(A_k = 1 | no failure),
//! with the nominal chain shared by every tuple up to its first failure.
//! [`analyze_rule`] checks the whiteness on the horizon.
//!
//! # Bounds for a correlated residual (persistence)
//! When the residual is correlated the rule's state is not Markov.  For the
//! persistence rule, P(A_k = 1 | τ) is the probability that m consecutive
//! correlated Gaussians all exceed: it is at most every adjacent pair's
//! P(E_j ∩ E_{j+1}) (exact bivariate normal probabilities), and at least
//! Σ_j P(E_j ∩ E_{j+1}) − Σ_{interior j} P(E_j) (Hunter's bound on the union
//! of the complements over the chain of adjacent pairs).  For m <= 2 both
//! are exact.  Every metric is reported as the midpoint with half the width
//! as its error bound.
//!
//! # Bounds for a correlated residual (up-down counter)
//! With the count capped at `cap` and the alarm on while it is at least
//! `trip`: m = ⌈trip/up⌉ exceedances in a row raise any count to the trip
//! (the count is never below 0), so P(A_k = 1 | τ) is at least the
//! persistence-m lower bound; and W = ⌊(cap − trip)/down⌋ + 1 quiet steps in
//! a row take any count below the trip (it is never above the cap, and it
//! starts at 0), so A_k = 1 needs an exceedance among the last W steps, and
//! P(A_k = 1 | τ) is at most Hunter's upper bound on that union
//! ([`fdcert_gauss::any_outside_upper_bound`]).  Both are exact when m = W =
//! 1 (the counter is then the threshold test); otherwise the interval is
//! wide for rare exceedances (about p^m against W·p), and its upper end is
//! the informative number for false alarms.

use crate::error::FaultChainError;
use crate::metrics::{Algorithm, Analysis, AnalysisOptions, Plan, StepMetrics, analyze, p_h1};
use crate::model::{Detector, FaultComponent, Threshold};
use crate::response::fault_response;
use crate::windowed::{MAX_LR_WINDOW, WindowedDetector};
use fdcert_gauss::{CompensatedSum, all_outside_bounds, any_outside_upper_bound, prob_inside, prob_outside};
use fdcert_linsys::Dynamics;
use rayon::prelude::*;

/// The most states a rule's chain may have.
pub const MAX_RULE_STATES: usize = 10_000;

/// Cross-correlations of the residual below this (in absolute value) count
/// as zero in the whiteness check.
pub const WHITENESS_TOL: f64 = 1e-12;

/// How the exceedances e_k = I(|r_k| > ε_k) make the alarm A_k.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum DecisionRule {
    /// A_k = 1 when e_j = 1 for each of the `m` steps j = k−m+1..=k (steps
    /// before 0 count as quiet); m = 1 is the single threshold test.
    Persistence {
        /// Consecutive exceedances needed.
        m: usize,
    },
    /// c_k = min(cap, c_{k−1} + up) after an exceedance and
    /// max(0, c_{k−1} − down) otherwise, c_{−1} = 0; A_k = 1 while c_k >= trip.
    UpDown {
        /// Added per exceedance.
        up: usize,
        /// Taken away per quiet step.
        down: usize,
        /// The count at which the alarm is on.
        trip: usize,
        /// The largest count.
        cap: usize,
    },
    /// A_k = 1 when |b̂_k| > ε_k, b̂_k the mean of the last `window` residuals:
    /// the windowed likelihood-ratio test for a constant shift of unknown
    /// size ([`crate::WindowedDetector`] has the derivation).  It acts on the
    /// residual, not on the exceedances, and is exact for any residual.
    WindowedLikelihoodRatio {
        /// L, the steps in the window.
        window: usize,
    },
}

/// A rule as a finite-state machine: state 0 at the start.
pub(crate) struct Machine {
    on_exceed: Vec<usize>,
    on_quiet: Vec<usize>,
    alarm: Vec<bool>,
}

impl DecisionRule {
    /// Checks the parameters.
    ///
    /// # Errors
    /// m = 0; up = 0 or trip = 0 (the alarm would never or always be on);
    /// cap < trip; more than [`MAX_RULE_STATES`] states; a window of 0 or
    /// more than [`MAX_LR_WINDOW`] steps.
    ///
    /// [ref: support]
    pub fn check(&self) -> Result<(), FaultChainError> {
        let bad = |name, value: usize, expected| {
            Err(FaultChainError::InvalidParameter { name, value: value as f64, expected })
        };
        match *self {
            DecisionRule::Persistence { m } if m == 0 => bad("decision.m", m, "at least 1 step"),
            DecisionRule::Persistence { m } if m >= MAX_RULE_STATES => bad("decision.m", m, "below 10000 steps"),
            DecisionRule::UpDown { up, .. } if up == 0 => bad("decision.up", up, "at least 1"),
            DecisionRule::UpDown { trip, .. } if trip == 0 => bad("decision.trip", trip, "at least 1"),
            DecisionRule::UpDown { trip, cap, .. } if cap < trip => bad("decision.cap", cap, "at least decision.trip"),
            DecisionRule::UpDown { cap, .. } if cap >= MAX_RULE_STATES => bad("decision.cap", cap, "below 10000"),
            DecisionRule::WindowedLikelihoodRatio { window } if window == 0 || window > MAX_LR_WINDOW => {
                bad("decision.window", window, "between 1 and 1000 steps")
            }
            _ => Ok(()),
        }
    }

    /// The alarm in words, for tables and documents.
    ///
    /// [ref: support]
    pub fn describe(&self) -> String {
        match *self {
            DecisionRule::Persistence { m } => format!("{m} consecutive exceedances of |r_k| > ε_k"),
            DecisionRule::UpDown { up, down, trip, cap } => format!(
                "up-down counter on |r_k| > ε_k (+{up} per exceedance, −{down} per quiet step, alarm at >= {trip}, \
                 cap {cap})"
            ),
            DecisionRule::WindowedLikelihoodRatio { window } => {
                format!("windowed likelihood-ratio test |b̂_k| > ε_k, b̂_k the mean of the last {window} residuals")
            }
        }
    }

    /// The number of states of the rule's chain; `None` for the windowed
    /// likelihood-ratio test, which is a threshold test on another residual.
    ///
    /// [ref: support]
    pub fn states(&self) -> Option<usize> {
        self.machine().map(|m| m.alarm.len())
    }

    pub(crate) fn machine(&self) -> Option<Machine> {
        Some(match *self {
            // State = the current run of exceedances, capped at m.
            DecisionRule::Persistence { m } => Machine {
                on_exceed: (0..=m).map(|s| (s + 1).min(m)).collect(),
                on_quiet: vec![0; m + 1],
                alarm: (0..=m).map(|s| s == m).collect(),
            },
            DecisionRule::UpDown { up, down, trip, cap } => Machine {
                on_exceed: (0..=cap).map(|c| (c + up).min(cap)).collect(),
                on_quiet: (0..=cap).map(|c| c.saturating_sub(down)).collect(),
                alarm: (0..=cap).map(|c| c >= trip).collect(),
            },
            DecisionRule::WindowedLikelihoodRatio { .. } => return None,
        })
    }
}

impl Machine {
    /// The state after `state` on an exceedance or a quiet step.
    pub(crate) fn next(&self, state: usize, exceed: bool) -> usize {
        if exceed { self.on_exceed[state] } else { self.on_quiet[state] }
    }

    /// Whether the alarm is on in `state`.
    pub(crate) fn alarm(&self, state: usize) -> bool {
        self.alarm[state]
    }

    /// One step of the state distribution: exceedance with `p`, quiet with `q`
    /// (each computed directly, so neither is formed as 1 minus the other).
    fn step(&self, from: &[f64], p: f64, q: f64, to: &mut [f64]) {
        to.iter_mut().for_each(|v| *v = 0.0);
        for (s, &w) in from.iter().enumerate() {
            if w != 0.0 {
                to[self.on_exceed[s]] += w * p;
                to[self.on_quiet[s]] += w * q;
            }
        }
    }

    /// (P(A = 1), P(A = 0)), each a sum of the states' probabilities.
    fn split(&self, dist: &[f64]) -> (f64, f64) {
        let (mut on, mut off) = (0.0, 0.0);
        for (&w, &a) in dist.iter().zip(&self.alarm) {
            if a { on += w } else { off += w }
        }
        (on, off)
    }
}

/// s_i = cov(x_{i+1}, r_i) = A_i P_i C_iᵀ + B_v,i D_v,iᵀ for i = 0..last, with
/// P_0 = 0 and P_{i+1} = A_i P_i A_iᵀ + B_v,i B_v,iᵀ: the seeds of every
/// residual cross-covariance, cov(r_j, r_i) = C_j Φ(j, i+1) s_i for j > i.
fn cross_covariance_seeds<D: Dynamics>(det: &Detector<'_, D>, last: usize) -> Result<Vec<Vec<f64>>, FaultChainError> {
    let n = det.system.n_states();
    let noise = det.noise.clone();
    let mut cov = vec![0.0; n * n]; // P_i, row-major
    let mut seeds = Vec::with_capacity(last);
    for i in 0..last {
        let s = det.system.step(i)?;
        let (a, c) = (s.a, s.c);
        let (bv, dv) = (s.b.subcols(noise.start, noise.len()), s.d.subcols(noise.start, noise.len()));
        let pc: Vec<f64> = (0..n).map(|r| (0..n).map(|t| cov[r * n + t] * c[(0, t)]).sum()).collect();
        seeds.push(
            (0..n)
                .map(|r| {
                    (0..n).map(|t| a[(r, t)] * pc[t]).sum::<f64>()
                        + (0..noise.len()).map(|t| bv[(r, t)] * dv[(0, t)]).sum::<f64>()
                })
                .collect(),
        );
        let mut next = vec![0.0; n * n];
        for r in 0..n {
            for t in 0..n {
                let mut acc = (0..noise.len()).map(|u| bv[(r, u)] * bv[(t, u)]).sum::<f64>();
                for x in 0..n {
                    for y in 0..n {
                        acc += a[(r, x)] * cov[x * n + y] * a[(t, y)];
                    }
                }
                next[r * n + t] = acc;
            }
        }
        cov = next;
    }
    Ok(seeds)
}

/// The first pair of steps i < j whose residual correlation exceeds
/// [`WHITENESS_TOL`], with it.  For an LTI system n lags suffice
/// (Cayley–Hamilton); otherwise every pair up to `last` is checked.
fn first_correlation<D: Dynamics>(
    det: &Detector<'_, D>,
    sd: &[f64],
    seeds: &[Vec<f64>],
    lti: bool,
) -> Result<Option<(usize, usize, f64)>, FaultChainError> {
    let (n, last) = (det.system.n_states(), seeds.len());
    for (i, seed) in seeds.iter().enumerate() {
        let mut v = seed.clone();
        let reach = if lti { (i + n).min(last) } else { last };
        for j in i + 1..=reach {
            if v.iter().all(|&x| x == 0.0) {
                break;
            }
            let sj = det.system.step(j)?;
            let corr = (0..n).map(|t| sj.c[(0, t)] * v[t]).sum::<f64>() / (sd[i] * sd[j]);
            if corr.abs() > WHITENESS_TOL {
                return Ok(Some((i, j, corr)));
            }
            v = (0..n).map(|r| (0..n).map(|t| sj.a[(r, t)] * v[t]).sum()).collect();
        }
    }
    Ok(None)
}

/// The g_i(j, τ) of one component for every τ: one response shifted (LTI) or
/// one simulation per τ (LTV), both from [`fault_response`].
enum Responses {
    Shift(Vec<f64>),
    PerStart(Vec<Vec<f64>>),
}

impl Responses {
    fn new<D: Dynamics>(
        det: &Detector<'_, D>,
        comp: &FaultComponent,
        last: usize,
        lti: bool,
    ) -> Result<Self, FaultChainError> {
        if lti {
            return Ok(Responses::Shift(fault_response(det, comp, 0, last)?));
        }
        (1..=last).map(|t| fault_response(det, comp, t, last)).collect::<Result<_, _>>().map(Responses::PerStart)
    }

    /// g(j, τ), 0 for j < τ.
    fn at(&self, j: usize, tau: usize) -> f64 {
        match self {
            _ if j < tau => 0.0,
            Responses::Shift(h) => h[j - tau],
            Responses::PerStart(g) => g[tau - 1][j],
        }
    }
}

/// The metrics of eqs. (3)-(8) for the alarm of `rule`, at the steps `at`
/// (every step of the horizon when empty), one series per threshold.
///
/// - A residual white given the mode sequence: exact.  The sum runs over
///   every failure-time tuple with its first failure within the horizon
///   K = the last step: O(K^ℓ) tuples, each a forward pass of the rule's
///   chain from its first failure (O(K·S) for S states).
/// - A correlated residual and the persistence rule: rigorous bounds.  Per
///   tuple and reported step, [`all_outside_bounds`] of the m-step window from
///   exact bivariate normal probabilities of adjacent steps (exact for
///   m <= 2); every metric is the midpoint, `error_bound` (P^FN, P^TP) and
///   `healthy_error_bound` (P^TN, P^FP) half the width.
/// - A correlated residual and the up-down counter: rigorous bounds, from
///   the last ⌈trip/up⌉ steps all exceeding (lower) and some exceedance
///   among the last ⌊(cap − trip)/down⌋ + 1 (upper; the module doc has the
///   argument), reported as for persistence.
/// - The windowed likelihood-ratio test: [`crate::analyze`] (exact, default
///   options) on the [`WindowedDetector`], for any residual.
///
/// The sums run in parallel over the first component's failure time and are
/// added in a fixed order, so the result is the same bits whatever the
/// thread count.
///
/// # Errors
/// Those of [`crate::analyze`]; a bad rule ([`DecisionRule::check`]).
///
/// # Accuracy
/// Each exceedance and quiet probability has relative error below 1e-13
/// (fdcert-gauss), and the chain and the sums only add and multiply
/// non-negative numbers, so every exact metric is within about
/// K·(1e-13 + 2⁻⁵²) relative of its value at the computed conditional means.
/// The bounds allow 1e-12 relative per bivariate term.  Tests
/// (tests/decision.rs): an enumeration of every exceedance sequence, the
/// single threshold test of [`crate::analyze`] for m = 1, Monte Carlo
/// simulation of white and correlated detectors (both rules' bounds).
///
/// [ref: seed000 eqs. (3)-(8); beyond]
pub fn analyze_rule<D: Dynamics + Sync>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    rule: &DecisionRule,
    thresholds: &[Threshold],
    at: &[usize],
) -> Result<Analysis, FaultChainError> {
    rule.check()?;
    if let DecisionRule::WindowedLikelihoodRatio { window } = *rule {
        return analyze(
            &WindowedDetector::new(det, window)?.detector(),
            comps,
            thresholds,
            at,
            &AnalysisOptions::default(),
        );
    }
    let machine = rule.machine().expect("every rule but the window has a chain");
    let plan = Plan::new(det, comps, thresholds, at, &AnalysisOptions::default())?;
    let last = *plan.steps.last().expect("non-empty steps");
    let lti = plan.algorithm == Algorithm::Shift;
    let seeds = cross_covariance_seeds(det, last)?;
    let correlated = first_correlation(det, &plan.nom.sd, &seeds, lti)?;
    // On a correlated residual: the windows the bounds need.
    let windows = match (*rule, correlated) {
        (_, None) => None,
        (DecisionRule::Persistence { m }, Some(_)) => Some(Windows { all: m, any: None }),
        (DecisionRule::UpDown { up, down, trip, cap }, Some(_)) => {
            Some(Windows { all: trip.div_ceil(up), any: Some(counter_quiet_window(down, trip, cap)) })
        }
        (DecisionRule::WindowedLikelihoodRatio { .. }, Some(_)) => unreachable!("handled above"),
    };
    // Lag-one correlations of the noise part, cov(r_{j+1}, r_j) / (σ_j σ_{j+1}).
    let rho: Vec<f64> = match windows {
        None => Vec::new(),
        Some(_) => (0..last)
            .map(|j| {
                let c = det.system.step(j + 1)?.c;
                let cov: f64 = (0..seeds[j].len()).map(|t| c[(0, t)] * seeds[j][t]).sum();
                Ok((cov / (plan.nom.sd[j] * plan.nom.sd[j + 1])).clamp(-1.0, 1.0))
            })
            .collect::<Result<_, FaultChainError>>()?,
    };
    let responses = comps.iter().map(|c| Responses::new(det, c, last, lti)).collect::<Result<Vec<_>, _>>()?;
    let reported: Vec<Option<usize>> = {
        let mut idx = vec![None; last + 1];
        plan.steps.iter().enumerate().for_each(|(r, &k)| idx[k] = Some(r));
        idx
    };
    let mut out = vec![Vec::with_capacity(thresholds.len()); plan.steps.len()];
    for threshold in thresholds {
        let eps: Vec<f64> = (0..=last).map(|j| threshold.at(j)).collect();
        let leaf = match windows {
            None => Leaf::Chain { machine: &machine, nominal: nominal_chain(&machine, &plan, &eps, last) },
            Some(windows) => Leaf::Window { windows, rho: &rho },
        };
        let tuples = FailedTuples { comps, responses: &responses, plan: &plan, eps: &eps, reported: &reported, leaf };
        let failed = tuples.sums(last);
        for (r, &k) in plan.steps.iter().enumerate() {
            let healthy: f64 = comps.iter().map(|c| c.law.survival(k)).product();
            // The nominal alarm probability, as [lo, hi] (lo = hi when exact), and its complement.
            let ((on_lo, on_hi), (off_lo, off_hi)) = match &tuples.leaf {
                Leaf::Chain { machine, nominal } => {
                    let (on, off) = machine.split(&nominal[k + 1]);
                    ((on, on), (off, off))
                }
                Leaf::Window { windows, rho } => {
                    let (lo, hi) = tuples.window(k, windows, rho, &[]);
                    ((lo, hi), (1.0 - hi, 1.0 - lo))
                }
            };
            let p_h1 = p_h1(comps, k);
            let [tp_lo, tp_hi, fn_lo, fn_hi] = failed[r].map(|s| s.value());
            let tp = 0.5 * (tp_lo + tp_hi);
            let mid = |lo: f64, hi: f64| 0.5 * (lo + hi);
            out[r].push(StepMetrics {
                p_tn: healthy * mid(off_lo, off_hi),
                p_fp: healthy * mid(on_lo, on_hi),
                p_fn: mid(fn_lo, fn_hi),
                p_tp: tp,
                p_d: if p_h1 > 0.0 { Some((tp / p_h1).min(1.0)) } else { None },
                p_f: mid(on_lo, on_hi),
                error_bound: 0.5 * (tp_hi - tp_lo).max(fn_hi - fn_lo),
                healthy_error_bound: 0.5 * healthy * (on_hi - on_lo).max(off_hi - off_lo),
            });
        }
    }
    Ok(plan.analysis(comps, thresholds, out))
}

/// The nominal chain after each step j (index j + 1; index 0 is the start).
fn nominal_chain(machine: &Machine, plan: &Plan, eps: &[f64], last: usize) -> Vec<Vec<f64>> {
    let mut nominal = vec![vec![0.0; machine.alarm.len()]; last + 2];
    nominal[0][0] = 1.0;
    for j in 0..=last {
        let (m, s) = (plan.nom.mean[j], plan.nom.sd[j]);
        let (from, to) = nominal.split_at_mut(j + 1);
        machine.step(&from[j], prob_outside(eps[j], m, s), prob_inside(eps[j], m, s), &mut to[0]);
    }
    nominal
}

/// How many of the last steps must hold an exceedance while the up-down
/// counter's alarm is on: ⌊(cap − trip)/down⌋ + 1 quiet steps take a count of
/// at most `cap` below `trip`; with `down = 0` the count never falls, so the
/// exceedance may be any earlier step (the whole history).
fn counter_quiet_window(down: usize, trip: usize, cap: usize) -> usize {
    (cap - trip).checked_div(down).map_or(usize::MAX, |w| w + 1)
}

/// The windows of a correlated residual's bounds on P(A_k = 1 | τ): at
/// least P(the last `all` steps all exceed), at most P(some of the last
/// `any` steps exceeds) (persistence: the first bound's own upper end).
#[derive(Clone, Copy)]
struct Windows {
    all: usize,
    any: Option<usize>,
}

/// What each failure-time tuple contributes.
enum Leaf<'a> {
    /// White residual: the rule's chain from the nominal one at the first failure.
    Chain { machine: &'a Machine, nominal: Vec<Vec<f64>> },
    /// Correlated residual: bounds per reported step.
    Window { windows: Windows, rho: &'a [f64] },
}

/// The failed side of the sums: every tuple with a failure within the horizon.
struct FailedTuples<'a> {
    comps: &'a [FaultComponent],
    responses: &'a [Responses],
    plan: &'a Plan,
    eps: &'a [f64],
    reported: &'a [Option<usize>],
    leaf: Leaf<'a>,
}

impl FailedTuples<'_> {
    /// Per reported step, the compensated sums [TP lower, TP upper, FN lower,
    /// FN upper] over all tuples, combined over the first component's options
    /// 0..=last in that order (lower = upper when exact).
    fn sums(&self, last: usize) -> Vec<[CompensatedSum; 4]> {
        let steps = self.plan.steps.len();
        let parts: Vec<Vec<[CompensatedSum; 4]>> = (0..=last)
            .into_par_iter()
            .map(|first| {
                let mut acc = vec![[CompensatedSum::default(); 4]; steps];
                let mut tuple = vec![0usize; self.comps.len()];
                tuple[0] = first;
                self.rest(&mut tuple, 1, last, &mut acc);
                acc
            })
            .collect();
        let mut total = vec![[CompensatedSum::default(); 4]; steps];
        for part in parts {
            for (t, p) in total.iter_mut().zip(part) {
                for (a, b) in t.iter_mut().zip(p) {
                    a.add(b.value());
                }
            }
        }
        total
    }

    /// The conditional mean at step j given the tuple.
    fn mean(&self, j: usize, tuple: &[usize]) -> f64 {
        let shift: f64 = self.responses.iter().zip(tuple).filter(|&(_, &o)| o > 0).map(|(g, &o)| g.at(j, o)).sum();
        self.plan.nom.mean[j] + shift
    }

    /// Bounds on P(A_k = 1) given the tuple (empty: nominal) from the
    /// windows ending at k (see [`Windows`]).
    fn window(&self, k: usize, windows: &Windows, rho: &[f64], tuple: &[usize]) -> (f64, f64) {
        let frames = |first: usize| {
            let js = first..=k;
            let means: Vec<f64> = js.clone().map(|j| self.mean(j, tuple)).collect();
            (means, &self.plan.nom.sd[js.clone()], &self.eps[js], &rho[first..k])
        };
        let (lo, all_hi) = if k + 1 < windows.all {
            (0.0, 0.0) // fewer steps so far than the run needs
        } else {
            let (means, sd, eps, rho) = frames(k + 1 - windows.all);
            all_outside_bounds(&means, sd, eps, rho)
        };
        match windows.any {
            None => (lo, all_hi),
            Some(w) => {
                let (means, sd, eps, rho) = frames((k + 1).saturating_sub(w));
                let hi = any_outside_upper_bound(&means, sd, eps, rho);
                (lo.min(hi), hi)
            }
        }
    }

    /// Enumerates components `i..` (option 0: no failure within the horizon;
    /// option τ >= 1: fails at τ), then adds the tuple's terms.
    fn rest(&self, tuple: &mut [usize], i: usize, last: usize, acc: &mut [[CompensatedSum; 4]]) {
        if i < tuple.len() {
            for o in 0..=last {
                tuple[i] = o;
                self.rest(tuple, i + 1, last, acc);
            }
            return;
        }
        let Some(start) = tuple.iter().filter(|&&o| o > 0).min().copied() else { return };
        let weight: f64 = self
            .comps
            .iter()
            .zip(tuple.iter())
            .map(|(c, &o)| if o == 0 { c.law.survival(last) } else { c.law.at(o) })
            .product();
        if weight == 0.0 {
            return;
        }
        let mut add = |r: usize, (on_lo, on_hi): (f64, f64), (off_lo, off_hi): (f64, f64)| {
            for (a, v) in acc[r].iter_mut().zip([on_lo, on_hi, off_lo, off_hi]) {
                a.add(weight * v);
            }
        };
        match &self.leaf {
            Leaf::Chain { machine, nominal } => {
                let mut dist = nominal[start].clone();
                let mut next = vec![0.0; dist.len()];
                for j in start..=last {
                    let (m, s) = (self.mean(j, tuple), self.plan.nom.sd[j]);
                    machine.step(&dist, prob_outside(self.eps[j], m, s), prob_inside(self.eps[j], m, s), &mut next);
                    std::mem::swap(&mut dist, &mut next);
                    if let Some(r) = self.reported[j] {
                        let (on, off) = machine.split(&dist);
                        add(r, (on, on), (off, off));
                    }
                }
            }
            Leaf::Window { windows, rho } => {
                for (r, &k) in self.plan.steps.iter().enumerate().filter(|&(_, &k)| k >= start) {
                    let (lo, hi) = self.window(k, windows, rho, tuple);
                    add(r, (lo, hi), (1.0 - hi, 1.0 - lo));
                }
            }
        }
    }
}
