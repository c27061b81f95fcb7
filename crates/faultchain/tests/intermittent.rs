//! Intermittent faults against computations that share nothing with the
//! windowed sums: every failure time and every on/off sequence over the
//! horizon enumerated, each simulated without noise and weighted by its
//! probability; the fail-permanent analysis when a fault never switches off;
//! and a Monte Carlo simulation of the detector.

use fdcert_faultchain::{
    Activity, Analysis, AnalysisOptions, Detector, FailureLaw, FaultChainError, FaultComponent, FaultSignal, Threshold,
    analyze, analyze_intermittent, residual_moments, simulate_metrics,
};
use fdcert_gauss::{BRACKET_ROUNDING, prob_inside, prob_outside};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{Dynamics, StateSpace, simulate};
use proptest::prelude::*;

mod common;

use common::detector;

/// The shared components, the bias one intermittent.
fn components(p_off: f64, p_on: f64) -> Vec<FaultComponent> {
    let mut comps = common::components(2);
    comps[0].activity = Activity::Intermittent { p_off, p_on };
    comps
}

/// One scenario over the whole horizon: each component's failure time (None:
/// after the horizon) and activity per step, with its probability.
struct Scenario {
    weight: f64,
    taus: Vec<Option<usize>>,
    active: Vec<Vec<bool>>,
}

/// Every scenario of the components up to `last`: failure times 1..=last or
/// later, and for an intermittent fault every on/off sequence after the failure
/// step (active at it), weighted by the chain's transition probabilities.
fn scenarios(comps: &[FaultComponent], last: usize) -> Vec<Scenario> {
    let mut all = vec![Scenario { weight: 1.0, taus: vec![], active: vec![] }];
    for c in comps {
        let mut one: Vec<(f64, Option<usize>, Vec<bool>)> = vec![(c.law.survival(last), None, vec![false; last + 1])];
        for tau in 1..=last {
            let free = last - tau;
            for pattern in 0..(1u64 << free) {
                let mut active = vec![false; last + 1];
                active[tau] = true;
                let mut w = c.law.at(tau);
                for s in tau + 1..=last {
                    let on = match c.activity {
                        Activity::Permanent => true,
                        Activity::Intermittent { .. } => pattern >> (s - tau - 1) & 1 == 1,
                    };
                    if let Activity::Intermittent { p_off, p_on } = c.activity {
                        w *= match (active[s - 1], on) {
                            (true, true) => 1.0 - p_off,
                            (true, false) => p_off,
                            (false, true) => p_on,
                            (false, false) => 1.0 - p_on,
                        };
                    }
                    active[s] = on;
                }
                if c.activity == Activity::Permanent && pattern > 0 {
                    break;
                }
                one.push((w, Some(tau), active));
            }
        }
        all = all
            .into_iter()
            .flat_map(|s| {
                one.iter().map(move |(w, tau, act)| {
                    let mut taus = s.taus.clone();
                    taus.push(*tau);
                    let mut active = s.active.clone();
                    active.push(act.clone());
                    Scenario { weight: s.weight * w, taus, active }
                })
            })
            .collect();
    }
    all
}

/// P^TN, P^FP, P^FN, P^TP at every step 0..=last over every scenario, each
/// simulated without noise (the mean) with the fault-free deviation.
fn enumerated<D: Dynamics>(det: &Detector<'_, D>, comps: &[FaultComponent], eps: f64, last: usize) -> Vec<[f64; 4]> {
    let (_, sd) = residual_moments(det).unwrap();
    let m = det.system.n_inputs();
    let mut out = vec![[0.0; 4]; last + 1];
    let mut lam = vec![0.0; det.fault.len()];
    for sc in scenarios(comps, last) {
        let inputs = Mat::from_fn(m, last + 1, |i, k| {
            if det.known.contains(&i) {
                return det.known_input[(i - det.known.start, k)];
            }
            if !det.fault.contains(&i) {
                return 0.0;
            }
            let mut f = 0.0;
            for (c, (tau, active)) in comps.iter().zip(sc.taus.iter().zip(&sc.active)) {
                if let Some(t) = *tau
                    && active[k]
                {
                    c.signal.value_into(k - t, &mut lam);
                    f += lam[i - det.fault.start];
                }
            }
            f
        });
        let traj = simulate(det.system, &det.x0, inputs.as_ref()).unwrap();
        for (k, o) in out.iter_mut().enumerate() {
            let failed = sc.taus.iter().any(|t| t.is_some_and(|t| t <= k));
            let r = traj.outputs[(0, k)];
            let first = if failed { 2 } else { 0 };
            o[first] += sc.weight * prob_inside(eps, r, sd[k]);
            o[first + 1] += sc.weight * prob_outside(eps, r, sd[k]);
        }
    }
    out
}

fn four(a: &Analysis, row: usize) -> ([f64; 4], f64, f64) {
    let m = a.thresholds[0].steps[row];
    ([m.p_tn, m.p_fp, m.p_fn, m.p_tp], m.healthy_error_bound, m.error_bound)
}

#[test]
fn within_the_window_the_sums_are_every_on_off_sequence() {
    const LAST: usize = 9;
    let sys = common::two_state_ltv(LAST, 0.7);
    let det = detector(&sys, LAST);
    let comps = components(0.3, 0.4);
    let got = analyze_intermittent(&det, &comps, &[Threshold::Constant(1.1)], &[], LAST).unwrap();
    let want = enumerated(&det, &comps, 1.1, LAST);
    for (k, w) in want.iter().enumerate() {
        let (m, healthy_bound, bound) = four(&got, k);
        assert_eq!((healthy_bound, bound), (0.0, 0.0), "k = {k}: exact within the window");
        for (a, b) in m.iter().zip(w) {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1e-300), "k = {k}: {m:?} vs {w:?}");
        }
    }
}

#[test]
fn beyond_the_window_the_bounds_hold_and_tighten() {
    const LAST: usize = 11;
    let sys = common::two_state_ltv(LAST, 0.7);
    let det = detector(&sys, LAST);
    let comps = components(0.25, 0.5);
    let want = enumerated(&det, &comps, 1.1, LAST);
    let mut previous = f64::INFINITY;
    for window in [2, 4, 6, 8] {
        let got = analyze_intermittent(&det, &comps, &[Threshold::Constant(1.1)], &[], window).unwrap();
        for (k, w) in want.iter().enumerate() {
            let (m, healthy_bound, bound) = four(&got, k);
            for (i, (a, &b)) in m.iter().zip(w).enumerate() {
                let allowed = if i < 2 { healthy_bound } else { bound };
                assert!((a - b).abs() <= allowed + 1e-13 * b, "window {window}, k = {k}: {a} vs {b} ± {allowed}");
            }
            // The brackets hold every metric, P^D = P^TP / P(H_1) and P^F = P^FP / P(H_0) included.
            let brackets = got.thresholds[0].steps[k].brackets(got.p_h1[k]);
            let [tn, fp, fn_, tp] = *w;
            let truths = [(brackets.p_tn, tn), (brackets.p_fp, fp), (brackets.p_fn, fn_), (brackets.p_tp, tp)];
            for (i, (b, truth)) in truths.into_iter().enumerate() {
                assert!(b.contains(truth), "window {window}, k = {k}, metric {i}: {truth} outside {b:?}");
            }
            assert!(brackets.p_f.contains(fp / (tn + fp)), "window {window}, k = {k}: P^F outside {:?}", brackets.p_f);
            if k > 0 {
                let d = brackets.p_d.expect("P(H_1) > 0 after step 0");
                assert!(d.contains(tp / (fn_ + tp)), "window {window}, k = {k}: P^D {} outside {d:?}", tp / (fn_ + tp));
                // Not every value: the bracket is as tight as the joint bound allows.
                let m = got.thresholds[0].steps[k];
                // (and the ends' own rounding: a few units in the last place of P^D)
                let widest =
                    2.0 * (bound + 2.0 * BRACKET_ROUNDING * m.p_tp) / got.p_h1[k] * (1.0 + 1e-9) + 4.0 * f64::EPSILON;
                assert!(d.upper() - d.lower() <= widest, "window {window}, k = {k}: P^D {d:?} wider than {widest:e}");
            }
        }
        let (_, _, at_last) = four(&got, LAST);
        assert!(!got.thresholds[0].steps[LAST].is_exact() && got.thresholds[0].steps[1].is_exact(), "window {window}");
        assert!(at_last > 0.0 && at_last < previous, "window {window}: bound {at_last} after {previous}");
        previous = at_last;
    }
    // The older activity's moments make the bound second order in the older
    // terms: 9.8e-4 at window 8, where their range alone gave 7.9e-3.
    assert!(previous < 1.2e-3, "window 8: {previous}");
}

#[test]
fn a_fault_that_never_switches_off_is_fail_permanent() {
    const LAST: usize = 40;
    let sys = common::two_state_ltv(LAST, 0.3);
    let det = detector(&sys, LAST);
    let thresholds = [Threshold::Constant(0.8), Threshold::Constant(1.6)];
    let got = analyze_intermittent(&det, &components(0.0, 0.5), &thresholds, &[], 3).unwrap();
    let want = analyze(&det, &common::components(2), &thresholds, &[], &AnalysisOptions::default()).unwrap();
    for (g, w) in got.thresholds.iter().zip(&want.thresholds) {
        for (k, (a, b)) in g.steps.iter().zip(&w.steps).enumerate() {
            assert_eq!(a.error_bound, 0.0);
            for (x, y) in [(a.p_tn, b.p_tn), (a.p_fp, b.p_fp), (a.p_fn, b.p_fn), (a.p_tp, b.p_tp)] {
                assert!((x - y).abs() <= 1e-12 * y, "k = {k}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn the_simulated_detector_agrees_with_the_bounds() {
    const LAST: usize = 60;
    let sys = common::two_state_ltv(LAST, 0.3);
    let det = detector(&sys, LAST);
    let comps = components(0.2, 0.3);
    let thresholds = [Threshold::Constant(1.0)];
    let at: Vec<usize> = (0..=LAST).step_by(10).collect();
    let got = analyze_intermittent(&det, &comps, &thresholds, &at, 8).unwrap();
    let sim = simulate_metrics(&det, &comps, None, &thresholds, &at, 20_000, 7).unwrap();
    assert_eq!(sim.misses(&got), 0, "{got:?}\n{sim:?}");
    // The simulation sees the difference: the permanent analysis misses its intervals.
    let permanent = analyze(&det, &common::components(2), &thresholds, &at, &AnalysisOptions::default()).unwrap();
    assert!(sim.misses(&permanent) > 0);
}

#[test]
fn bad_input_is_refused_with_what_is_wrong() {
    let sys = common::two_state_ltv(5, 0.3);
    let det = detector(&sys, 5);
    let eps = [Threshold::Constant(1.0)];
    for window in [0, 21] {
        assert!(matches!(
            analyze_intermittent(&det, &components(0.2, 0.3), &eps, &[], window),
            Err(FaultChainError::InvalidParameter { name: "activity window", .. })
        ));
    }
    assert!(matches!(
        analyze_intermittent(&det, &components(1.5, 0.3), &eps, &[], 4),
        Err(FaultChainError::InvalidParameter { name: "p_off", value: 1.5, .. })
    ));
    assert!(matches!(
        analyze_intermittent(&det, &components(0.2, f64::NAN), &eps, &[], 4),
        Err(FaultChainError::InvalidParameter { name: "p_on", .. })
    ));
    let refused = analyze(&det, &components(0.2, 0.3), &eps, &[], &AnalysisOptions::default());
    assert!(matches!(refused, Err(FaultChainError::Unsupported(m)) if m.contains("\"bias\" is intermittent")));
}

/// A one-state LTI detector r_k = c x_k + v_k + d f_k, x⁺ = a x + b f, whose
/// Markov parameters change sign when a < 0 or c b and d differ in sign.
fn scalar(a: f64, b: f64, c: f64, d: f64) -> StateSpace {
    StateSpace::new(
        Mat::from_fn(1, 1, |_, _| a).as_ref(),
        Mat::from_fn(1, 2, |_, j| [0.0, b][j]).as_ref(),
        Mat::from_fn(1, 1, |_, _| c).as_ref(),
        Mat::from_fn(1, 2, |_, j| [1.0, d][j]).as_ref(),
        1.0,
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// On random detectors, fault sizes, chains and windows the enumeration
    /// lies within the bounds at every step.
    #[test]
    fn the_bounds_contain_every_on_off_sequence(
        a in -0.95f64..0.95, b in -2.0f64..2.0, c in -2.0f64..2.0, d in -2.0f64..2.0,
        bias in -3.0f64..3.0, p_off in 0.01f64..1.0, p_on in 0.0f64..1.0,
        q in 0.02f64..0.3, eps in 0.3f64..3.0, window in 1usize..8, ramp in any::<bool>(),
    ) {
        const LAST: usize = 10;
        let sys = scalar(a, b, c, d);
        let det = Detector { system: &sys, known: 0..0, noise: 0..1, fault: 1..2, x0: vec![0.0], known_input: Mat::zeros(0, LAST + 1) };
        let comps = [FaultComponent {
            name: "f".into(),
            law: FailureLaw::geometric(q).unwrap(),
            signal: if ramp { FaultSignal::Ramp(vec![bias / 4.0]) } else { FaultSignal::Bias(vec![bias]) },
            activity: Activity::Intermittent { p_off, p_on },
        }];
        let got = analyze_intermittent(&det, &comps, &[Threshold::Constant(eps)], &[], window).unwrap();
        let want = enumerated(&det, &comps, eps, LAST);
        for (k, w) in want.iter().enumerate() {
            let (m, _, bound) = four(&got, k);
            for (x, &y) in m.iter().zip(w) {
                prop_assert!((x - y).abs() <= bound + 1e-12 * y.max(1e-300), "k = {}: {} vs {} ± {}", k, x, y, bound);
            }
        }
    }
}
