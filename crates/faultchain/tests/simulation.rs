//! The Monte Carlo estimate of the metrics against the exact sums: every
//! metric inside its simultaneous interval for the threshold test, a
//! persistence rule (with its bounds) and the windowed test; the counts do
//! not depend on the thread count; and the check has power (a threshold
//! 0.1 off is seen).

use fdcert_faultchain::{DecisionRule, Detector, Threshold, analyze_rule, simulate_metrics, simulate_metrics_observed};
use fdcert_linsys::{Dynamics, StateSpace};

mod common;

/// The shared detector with its A, B, C, D at step 0 held: a correlated LTI residual.
fn correlated_lti() -> StateSpace {
    let m = common::two_state_ltv(0, 1.0);
    let s = m.step(0).unwrap();
    StateSpace::new(s.a, s.b, s.c, s.d, 0.05).unwrap()
}

/// The exact metrics of `rule` and the simulation (20000 runs, seed) on one detector: how many miss.
fn misses<D: Dynamics + Sync>(det: &Detector<'_, D>, rule: Option<&DecisionRule>, seed: u64) -> usize {
    let comps = common::components(2);
    let thresholds =
        [Threshold::Constant(0.8), Threshold::Sequence((0..=det.horizon()).map(|k| 0.6 + 0.03 * k as f64).collect())];
    let at = [1, 6, 14, 25];
    let exact = match rule {
        Some(r) => analyze_rule(det, &comps, r, &thresholds, &at).unwrap(),
        None => fdcert_faultchain::analyze(det, &comps, &thresholds, &at, &Default::default()).unwrap(),
    };
    let sim = simulate_metrics(det, &comps, rule, &thresholds, &at, 20_000, seed).unwrap();
    assert_eq!(sim.k, at);
    sim.misses(&exact)
}

/// The threshold test, 2 consecutive exceedances (bounds on these correlated
/// residuals) and the window of 4, on the LTI and the LTV detector, two
/// thresholds (one time-varying): no metric misses its interval.
#[test]
fn the_simulation_agrees_with_the_exact_sums_for_every_decision() {
    const HORIZON: usize = 25;
    let lti = correlated_lti();
    let ltv = common::two_state_ltv(HORIZON, 0.7);
    let rules =
        [None, Some(DecisionRule::Persistence { m: 2 }), Some(DecisionRule::WindowedLikelihoodRatio { window: 4 })];
    for (i, rule) in rules.iter().enumerate() {
        assert_eq!(misses(&common::detector(&lti, HORIZON), rule.as_ref(), 11 + i as u64), 0, "LTI {rule:?}");
        assert_eq!(misses(&common::detector(&ltv, HORIZON), rule.as_ref(), 21 + i as u64), 0, "LTV {rule:?}");
    }
}

#[test]
fn the_counts_do_not_depend_on_the_thread_count_and_the_check_has_power() {
    const HORIZON: usize = 25;
    let sys = correlated_lti();
    let det = common::detector(&sys, HORIZON);
    let comps = common::components(2);
    let at = [6, 14, 25];
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| simulate_metrics(&det, &comps, None, &[Threshold::Constant(0.8)], &at, 5_500, 3).unwrap())
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one.runs, 5_500);
    // The exact metrics of a threshold 0.1 higher lie outside the intervals at some step.
    let other =
        fdcert_faultchain::analyze(&det, &comps, &[Threshold::Constant(0.9)], &at, &Default::default()).unwrap();
    let sim = simulate_metrics(&det, &comps, None, &[Threshold::Constant(0.8)], &at, 20_000, 4).unwrap();
    assert!(sim.misses(&other) > 0);
}

/// The observed simulation reports every batch, ends at the number of runs,
/// and gives the same counts as the plain one.
#[test]
fn the_observed_simulation_reports_every_run_and_changes_nothing() {
    let sys = correlated_lti();
    let det = common::detector(&sys, 12);
    let comps = common::components(2);
    let eps = [Threshold::Constant(0.8)];
    let seen = std::sync::Mutex::new(Vec::new());
    let report = |done: u64, total: u64| seen.lock().unwrap().push((done, total));
    let observed = simulate_metrics_observed(&det, &comps, None, &eps, &[12], 3_500, 9, Some(&report)).unwrap();
    assert_eq!(observed, simulate_metrics(&det, &comps, None, &eps, &[12], 3_500, 9).unwrap());
    let mut seen = seen.into_inner().unwrap();
    seen.sort_unstable();
    assert_eq!(seen.len(), 4, "one report per batch of 1000: {seen:?}");
    assert_eq!(seen.last(), Some(&(3_500, 3_500)));
    assert!(seen.iter().all(|&(_, total)| total == 3_500));
}

/// Reported steps are checked as `analyze` checks them: a repeated or
/// decreasing step would otherwise leave a row of the counts empty.
#[test]
fn steps_out_of_order_are_refused() {
    let sys = correlated_lti();
    let det = common::detector(&sys, 10);
    let comps = common::components(1);
    for at in [&[3usize, 3][..], &[5, 2], &[11]] {
        let e = simulate_metrics(&det, &comps, None, &[Threshold::Constant(0.8)], at, 100, 1).unwrap_err();
        assert!(matches!(e, fdcert_faultchain::FaultChainError::InvalidParameter { .. }), "{at:?}: {e}");
    }
}
