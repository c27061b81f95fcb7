//! A Monte Carlo estimate of the metrics of eqs. (3)-(8), independent of the
//! exact sums: each run draws the components' failure times from their laws
//! and the noise v ~ N(0, I) (and an intermittent fault's on/off steps from its
//! chain), simulates the detector's state-space model
//! step by step, applies the decision, and counts the four outcomes at every
//! reported step.  It resolves probabilities down to about 1/runs only, so
//! it checks the sums where the metrics are not rare (`fdcert analyze
//! --validate`); the exact sums are what resolve 1e-9.
//!
//! Runs are drawn in batches of [`SIMULATION_BATCH`], each from its own
//! ChaCha20 stream of the seed, so the counts do not depend on the thread count.

use crate::decision::{DecisionRule, Machine};
use crate::error::FaultChainError;
use crate::metrics::{Analysis, reported_steps};
use crate::model::{Activity, Detector, FaultComponent, Threshold};
use crate::windowed::WindowedDetector;
use fdcert_detect::{Proportion, trial_rng};
use fdcert_linsys::Dynamics;
use rand::Rng;
use rand_chacha::ChaCha20Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// Runs per random stream.
pub const SIMULATION_BATCH: u64 = 1000;

/// A simulated probability: the fraction of runs and its Clopper–Pearson interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SimulatedProbability {
    /// Runs in which the event happened.
    pub count: u64,
    /// count / runs.
    pub value: f64,
    /// The interval's ends.
    pub ci_low: f64,
    /// The interval's ends.
    pub ci_high: f64,
}

/// The four joint probabilities at one step for one threshold.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SimulatedStep {
    /// P^TN: no failure by k, no alarm.
    pub p_tn: SimulatedProbability,
    /// P^FP: no failure by k, alarm.
    pub p_fp: SimulatedProbability,
    /// P^FN: a failure by k, no alarm.
    pub p_fn: SimulatedProbability,
    /// P^TP: a failure by k, alarm.
    pub p_tp: SimulatedProbability,
}

/// The simulation's result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Simulation {
    /// Runs simulated.
    pub runs: u64,
    /// The seed of the streams.
    pub seed: u64,
    /// The confidence of each interval, 1 − 0.05 / (4 × steps × thresholds):
    /// all of them hold together with probability at least 95 % (Bonferroni).
    pub confidence: f64,
    /// The reported steps.
    pub k: Vec<usize>,
    /// Per threshold, per reported step.
    pub thresholds: Vec<Vec<SimulatedStep>>,
}

impl Simulation {
    /// How many metrics of `exact` (the same steps and thresholds), widened
    /// by their error bounds, miss their simulated intervals: 0 when the two
    /// agree.
    ///
    /// [ref: beyond]
    pub fn misses(&self, exact: &Analysis) -> usize {
        let mut missed = 0;
        for (e, s) in exact.thresholds.iter().zip(&self.thresholds) {
            for (m, s) in e.steps.iter().zip(s) {
                for (value, err, est) in [
                    (m.p_tn, m.healthy_error_bound, s.p_tn),
                    (m.p_fp, m.healthy_error_bound, s.p_fp),
                    (m.p_fn, m.error_bound, s.p_fn),
                    (m.p_tp, m.error_bound, s.p_tp),
                ] {
                    missed += usize::from(value + err < est.ci_low || value - err > est.ci_high);
                }
            }
        }
        missed
    }
}

/// Simulates `runs` runs of the detector under the fault chain with the
/// decision `rule` (the single threshold test when `None`) and estimates the
/// metrics at the steps `at` (every step of the horizon when empty).
///
/// # Errors
/// Those of [`Detector::check`]; a bad rule; runs = 0; a step beyond the
/// horizon or steps not strictly increasing (as [`crate::analyze`]).
///
/// # Accuracy
/// Each interval is the exact (Clopper–Pearson) binomial interval at the
/// stated confidence, so it covers at least that often at every p; the
/// counts are exact for the drawn runs.  Tested against the exact sums
/// (tests/simulation.rs).
///
/// [ref: beyond]
pub fn simulate_metrics<D: Dynamics + Sync>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    rule: Option<&DecisionRule>,
    thresholds: &[Threshold],
    at: &[usize],
    runs: u64,
    seed: u64,
) -> Result<Simulation, FaultChainError> {
    simulate_metrics_observed(det, comps, rule, thresholds, at, runs, seed, None)
}

/// `(runs done, runs)` after each batch of runs, for a progress bar.
pub type RunProgress<'p> = Option<&'p (dyn Fn(u64, u64) + Sync)>;

/// [`simulate_metrics`], reporting the runs done to `progress` after each
/// batch (batches finish in any order; the counts do not depend on it).
///
/// # Errors
/// As [`simulate_metrics`].
///
/// [ref: beyond]
#[allow(clippy::too_many_arguments)]
pub fn simulate_metrics_observed<D: Dynamics + Sync>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    rule: Option<&DecisionRule>,
    thresholds: &[Threshold],
    at: &[usize],
    runs: u64,
    seed: u64,
    progress: RunProgress<'_>,
) -> Result<Simulation, FaultChainError> {
    if let Some(&DecisionRule::WindowedLikelihoodRatio { window }) = rule {
        // The window mean is the residual of the windowed detector: a threshold test there.
        let windowed = WindowedDetector::new(det, window)?;
        return simulate_metrics_observed(&windowed.detector(), comps, None, thresholds, at, runs, seed, progress);
    }
    det.check(comps, thresholds)?;
    if let Some(r) = rule {
        r.check()?;
    }
    if runs == 0 {
        return Err(FaultChainError::InvalidParameter { name: "runs", value: 0.0, expected: "at least 1" });
    }
    let steps = reported_steps(det.horizon(), at)?;
    let last = *steps.last().expect("non-empty");
    // P(τ <= j) for j = 0..=last, for drawing τ by inversion.
    let cdfs: Vec<Vec<f64>> = comps
        .iter()
        .map(|c| {
            let mut total = 0.0;
            (0..=last)
                .map(|j| {
                    total += c.law.at(j);
                    total
                })
                .collect()
        })
        .collect();
    let batches = runs.div_ceil(SIMULATION_BATCH);
    let done = AtomicU64::new(0);
    let counts = (0..batches)
        .into_par_iter()
        .map(|b| {
            let mut rng = trial_rng(seed, b);
            let n = SIMULATION_BATCH.min(runs - b * SIMULATION_BATCH);
            let mut counts = vec![vec![[0u64; 4]; steps.len()]; thresholds.len()];
            let mut sim = Run::new(det, comps, rule, thresholds, &steps, last);
            for _ in 0..n {
                sim.run(&mut rng, &cdfs, &mut counts)?;
            }
            if let Some(report) = progress {
                report(done.fetch_add(n, Ordering::Relaxed) + n, runs);
            }
            Ok(counts)
        })
        .collect::<Result<Vec<_>, FaultChainError>>()?
        .into_iter()
        .fold(vec![vec![[0u64; 4]; steps.len()]; thresholds.len()], |mut total, part| {
            for (t, p) in total.iter_mut().zip(part) {
                for (a, b) in t.iter_mut().zip(p) {
                    (0..4).for_each(|i| a[i] += b[i]);
                }
            }
            total
        });
    let confidence = 1.0 - 0.05 / (4 * steps.len() * thresholds.len()) as f64;
    let estimate = |count: u64| clopper_pearson(count, runs, confidence);
    let thresholds = counts
        .into_iter()
        .map(|per_step| {
            per_step
                .into_iter()
                .map(|c| {
                    Ok(SimulatedStep {
                        p_tn: estimate(c[0])?,
                        p_fp: estimate(c[1])?,
                        p_fn: estimate(c[2])?,
                        p_tp: estimate(c[3])?,
                    })
                })
                .collect()
        })
        .collect::<Result<_, FaultChainError>>()?;
    Ok(Simulation { runs, seed, confidence, k: steps, thresholds })
}

/// One run's scratch space.
struct Run<'a, D: Dynamics> {
    det: &'a Detector<'a, D>,
    comps: &'a [FaultComponent],
    machine: Option<Machine>,
    thresholds: &'a [Threshold],
    reported: Vec<Option<usize>>,
    last: usize,
    x: Vec<f64>,
    next: Vec<f64>,
    input: Vec<f64>,
    fault: Vec<f64>,
    taus: Vec<Option<usize>>,
    /// Whether each failed component's fault is present at the current step.
    active: Vec<bool>,
    states: Vec<usize>,
}

impl<'a, D: Dynamics> Run<'a, D> {
    fn new(
        det: &'a Detector<'a, D>,
        comps: &'a [FaultComponent],
        rule: Option<&'a DecisionRule>,
        thresholds: &'a [Threshold],
        steps: &[usize],
        last: usize,
    ) -> Self {
        let mut reported = vec![None; last + 1];
        steps.iter().enumerate().for_each(|(r, &k)| reported[k] = Some(r));
        let (n, m) = (det.system.n_states(), det.system.n_inputs());
        Run {
            det,
            comps,
            // The window rule is simulated as a threshold test on the windowed detector.
            machine: rule.and_then(DecisionRule::machine),
            thresholds,
            reported,
            last,
            x: vec![0.0; n],
            next: vec![0.0; n],
            input: vec![0.0; m],
            fault: vec![0.0; det.fault.len()],
            taus: vec![None; comps.len()],
            active: vec![false; comps.len()],
            states: vec![0; thresholds.len()],
        }
    }

    /// Draws the failure times and the noise, runs the detector to `last`,
    /// and adds the outcome of every reported step to `counts`.
    fn run(
        &mut self,
        rng: &mut ChaCha20Rng,
        cdfs: &[Vec<f64>],
        counts: &mut [Vec<[u64; 4]>],
    ) -> Result<(), FaultChainError> {
        for (tau, cdf) in self.taus.iter_mut().zip(cdfs) {
            let u: f64 = rng.random();
            let j = cdf.partition_point(|&c| c <= u);
            *tau = (j <= self.last).then_some(j);
        }
        self.x.copy_from_slice(&self.det.x0);
        self.states.iter_mut().for_each(|s| *s = 0);
        for j in 0..=self.last {
            let s = self.det.system.step(j)?;
            self.input.iter_mut().for_each(|v| *v = 0.0);
            for (i, col) in self.det.known.clone().enumerate() {
                self.input[col] = self.det.known_input[(i, j)];
            }
            for col in self.det.noise.clone() {
                self.input[col] = rng.sample(StandardNormal);
            }
            for ((comp, tau), active) in self.comps.iter().zip(&self.taus).zip(&mut self.active) {
                if let Some(t) = *tau
                    && j >= t
                {
                    // Active at the failure step; an intermittent fault then switches by its chain.
                    if j == t {
                        *active = true;
                    } else if let Activity::Intermittent { p_off, p_on } = comp.activity {
                        let u: f64 = rng.random();
                        *active = if *active { u >= p_off } else { u < p_on };
                    }
                    if !*active {
                        continue;
                    }
                    comp.signal.value_into(j - t, &mut self.fault);
                    for (col, f) in self.det.fault.clone().zip(&self.fault) {
                        self.input[col] += f;
                    }
                }
            }
            let (n, m) = (self.x.len(), self.input.len());
            let r: f64 = (0..n).map(|t| s.c[(0, t)] * self.x[t]).sum::<f64>()
                + (0..m).map(|t| s.d[(0, t)] * self.input[t]).sum::<f64>();
            for (i, next) in self.next.iter_mut().enumerate() {
                *next = (0..n).map(|t| s.a[(i, t)] * self.x[t]).sum::<f64>()
                    + (0..m).map(|t| s.b[(i, t)] * self.input[t]).sum::<f64>();
            }
            std::mem::swap(&mut self.x, &mut self.next);
            let failed = self.taus.iter().any(|t| t.is_some_and(|t| t <= j));
            for (ti, threshold) in self.thresholds.iter().enumerate() {
                let exceed = r.abs() > threshold.at(j);
                let alarm = match &self.machine {
                    None => exceed,
                    Some(machine) => {
                        self.states[ti] = machine.next(self.states[ti], exceed);
                        machine.alarm(self.states[ti])
                    }
                };
                if let Some(row) = self.reported[j] {
                    counts[ti][row][2 * usize::from(failed) + usize::from(alarm)] += 1;
                }
            }
        }
        Ok(())
    }
}

/// `count` of `runs` with its exact (Clopper–Pearson) interval at two-sided
/// `confidence` ([`Proportion::clopper_pearson`], conservative at every count).
fn clopper_pearson(count: u64, runs: u64, confidence: f64) -> Result<SimulatedProbability, FaultChainError> {
    let (ci_low, ci_high) = Proportion { successes: count, trials: runs }
        .clopper_pearson(confidence)
        .map_err(|e| FaultChainError::Unsupported(format!("the simulated probabilities' intervals: {e}")))?;
    Ok(SimulatedProbability { count, value: count as f64 / runs as f64, ci_low, ci_high })
}
