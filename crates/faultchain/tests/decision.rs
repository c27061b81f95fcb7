//! Persistence and up-down counter rules under the fault chain against three
//! independent computations: an enumeration of every exceedance sequence
//! (small horizons), the single threshold test of `analyze` (m = 1), and a
//! Monte Carlo simulation of the detector's state-space model (white, and
//! correlated for the persistence rule's bounds).

use fdcert_faultchain::{
    Analysis, AnalysisOptions, DecisionRule, Detector, FaultChainError, FaultComponent, Threshold, analyze,
    analyze_rule, fault_response, residual_moments,
};
use fdcert_gauss::{prob_inside, prob_outside};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{Dynamics, LtvSystem, StateSpace};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rand_distr::StandardNormal;

mod common;

/// Inputs [u, v1, v2, f1, f2]; the noise v1 reaches the residual through D
/// only, v2 through D and a state the residual never sees: white given the
/// mode sequence.
fn white_lti() -> StateSpace {
    StateSpace::new(
        Mat::from_fn(3, 3, |i, j| [[0.9, 0.1, 0.0], [0.0, 0.8, 0.0], [0.0, 0.0, 0.5]][i][j]).as_ref(),
        Mat::from_fn(3, 5, |i, j| {
            [[0.2, 0.0, 0.0, 0.5, 0.0], [0.0, 0.0, 0.0, 0.2, 0.7], [0.0, 0.0, 1.0, 0.0, 0.0]][i][j]
        })
        .as_ref(),
        Mat::from_fn(1, 3, |_, j| [1.0, -0.5, 0.0][j]).as_ref(),
        Mat::from_fn(1, 5, |_, j| [0.1, 0.3, 0.2, 0.0, 1.0][j]).as_ref(),
        0.05,
    )
    .unwrap()
}

/// The same with A_k varying: the superposition path of the responses.
fn white_ltv(horizon: usize) -> LtvSystem {
    let lti = white_lti();
    let steps = (0..=horizon)
        .map(|k| {
            let w = 0.1 * (0.7 * k as f64).sin();
            let mut a = lti.a().to_owned();
            a[(0, 1)] += w;
            [a, lti.b().to_owned(), lti.c().to_owned(), lti.d().to_owned()]
        })
        .collect();
    LtvSystem::new(steps).unwrap()
}

fn detector<D: Dynamics>(sys: &D, horizon: usize) -> Detector<'_, D> {
    Detector {
        system: sys,
        known: 0..1,
        noise: 1..3,
        fault: 3..5,
        x0: vec![0.3, -0.2, 0.0],
        known_input: Mat::from_fn(1, horizon + 1, |_, k| (0.3 * k as f64).cos()),
    }
}

use common::components;

const RULES: [DecisionRule; 4] = [
    DecisionRule::Persistence { m: 1 },
    DecisionRule::Persistence { m: 3 },
    DecisionRule::UpDown { up: 2, down: 1, trip: 3, cap: 4 },
    DecisionRule::UpDown { up: 1, down: 2, trip: 2, cap: 5 },
];

/// The rule applied to one exceedance sequence, as its definition reads.
fn alarms(rule: &DecisionRule, exceed: &[bool]) -> Vec<bool> {
    match *rule {
        DecisionRule::Persistence { m } => {
            (0..exceed.len()).map(|j| j + 1 >= m && exceed[j + 1 - m..=j].iter().all(|&e| e)).collect()
        }
        DecisionRule::UpDown { up, down, trip, cap } => {
            let mut c = 0usize;
            exceed
                .iter()
                .map(|&e| {
                    c = if e { (c + up).min(cap) } else { c.saturating_sub(down) };
                    c >= trip
                })
                .collect()
        }
        DecisionRule::WindowedLikelihoodRatio { .. } => unreachable!("a test on the residual (tests/windowed.rs)"),
    }
}

/// (P^TN, P^FP, P^FN, P^TP) at every step 0..=horizon by enumerating every
/// failure-time tuple and every exceedance sequence.
fn enumerate<D: Dynamics>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    rule: &DecisionRule,
    eps: f64,
) -> Vec<[f64; 4]> {
    let horizon = det.horizon();
    let (mean, sd) = residual_moments(det).unwrap();
    let mut out = vec![[0.0; 4]; horizon + 1];
    let options = horizon + 1; // 0 = not within the horizon, τ = 1..=horizon
    for code in 0..options.pow(comps.len() as u32) {
        let tuple: Vec<usize> = (0..comps.len()).map(|i| code / options.pow(i as u32) % options).collect();
        let weight: f64 = comps
            .iter()
            .zip(&tuple)
            .map(|(c, &o)| if o == 0 { c.law.survival(horizon) } else { c.law.at(o) })
            .product();
        let mut mu = mean.clone();
        for (c, &o) in comps.iter().zip(&tuple) {
            if o > 0 {
                let g = fault_response(det, c, o, horizon).unwrap();
                mu.iter_mut().zip(&g).for_each(|(m, g)| *m += g);
            }
        }
        let p: Vec<f64> = (0..=horizon).map(|j| prob_outside(eps, mu[j], sd[j])).collect();
        let q: Vec<f64> = (0..=horizon).map(|j| prob_inside(eps, mu[j], sd[j])).collect();
        for bits in 0u32..1 << (horizon + 1) {
            let exceed: Vec<bool> = (0..=horizon).map(|j| bits >> j & 1 == 1).collect();
            let prob = weight * exceed.iter().enumerate().map(|(j, &e)| if e { p[j] } else { q[j] }).product::<f64>();
            for (j, &a) in alarms(rule, &exceed).iter().enumerate() {
                let failed = tuple.iter().any(|&o| o > 0 && o <= j);
                out[j][2 * usize::from(failed) + usize::from(a)] += prob;
            }
        }
    }
    out
}

fn metrics(a: &Analysis, j: usize) -> Vec<[f64; 4]> {
    a.thresholds[j].steps.iter().map(|s| [s.p_tn, s.p_fp, s.p_fn, s.p_tp]).collect()
}

fn assert_close(got: &[[f64; 4]], want: &[[f64; 4]], tol: f64, what: &str) {
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        for (i, (&x, &y)) in g.iter().zip(w).enumerate() {
            let err = (x - y).abs() / y.abs().max(1e-300);
            assert!(err <= tol || (x - y).abs() < 1e-300, "{what}: step {k} metric {i}: {x:e} vs {y:e} ({err:e})");
        }
    }
}

#[test]
fn every_rule_matches_the_enumeration_of_exceedance_sequences() {
    const HORIZON: usize = 8;
    let (lti, ltv) = (white_lti(), white_ltv(HORIZON));
    for l in [1, 2] {
        let comps = components(l);
        for rule in &RULES {
            for eps in [0.4, 1.2] {
                let want = enumerate(&detector(&lti, HORIZON), &comps, rule, eps);
                let got =
                    analyze_rule(&detector(&lti, HORIZON), &comps, rule, &[Threshold::Constant(eps)], &[]).unwrap();
                assert_close(&metrics(&got, 0), &want, 1e-12, &format!("LTI ℓ = {l} {rule:?} ε = {eps}"));
                let want = enumerate(&detector(&ltv, HORIZON), &comps, rule, eps);
                let got =
                    analyze_rule(&detector(&ltv, HORIZON), &comps, rule, &[Threshold::Constant(eps)], &[]).unwrap();
                assert_close(&metrics(&got, 0), &want, 1e-12, &format!("LTV ℓ = {l} {rule:?} ε = {eps}"));
            }
        }
    }
}

#[test]
fn one_step_persistence_is_the_threshold_test() {
    const HORIZON: usize = 80;
    let sys = white_lti();
    let det = detector(&sys, HORIZON);
    let comps = components(2);
    let thresholds =
        [Threshold::Constant(0.9), Threshold::Sequence((0..=HORIZON).map(|k| 0.5 + 0.02 * k as f64).collect())];
    let at = [0, 1, 5, 20, 79, 80];
    let single = analyze(&det, &comps, &thresholds, &at, &AnalysisOptions::default()).unwrap();
    let rule = analyze_rule(&det, &comps, &DecisionRule::Persistence { m: 1 }, &thresholds, &at).unwrap();
    assert_eq!(rule.k, single.k);
    for j in 0..thresholds.len() {
        assert_close(&metrics(&rule, j), &metrics(&single, j), 1e-13, "m = 1 vs analyze");
    }
}

/// Alarms of `rule` at the steps `at` over `runs` simulations of the
/// detector (ChaCha20, seeded): noise ~ N(0, I), failure times sampled from
/// the components' geometric laws.  Returns [alarms without a failure by k,
/// alarms with one] per step.
fn simulate_alarms(
    det: &Detector<'_, StateSpace>,
    comps: &[FaultComponent],
    rule: &DecisionRule,
    eps: f64,
    at: &[usize],
    runs: usize,
    seed: u64,
) -> Vec<[usize; 2]> {
    let sys = det.system;
    let (n, inputs, last) = (sys.n_states(), sys.n_inputs(), *at.last().unwrap());
    let (a, b, c, d) = (sys.a(), sys.b(), sys.c(), sys.d());
    let q: Vec<f64> = comps.iter().map(|c| c.law.per_step().expect("geometric laws")).collect();
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    let mut counts = vec![[0usize; 2]; at.len()];
    for _ in 0..runs {
        let taus: Vec<usize> = q.iter().map(|&q| (1..).find(|_| rng.random::<f64>() < q).unwrap()).collect();
        let mut x = det.x0.clone();
        let mut exceed = Vec::with_capacity(last + 1);
        for j in 0..=last {
            let mut input = vec![0.0; inputs];
            input[det.known.start] = det.known_input[(0, j)];
            det.noise.clone().for_each(|i| input[i] = rng.sample(StandardNormal));
            for (comp, &t) in comps.iter().zip(&taus) {
                if j >= t {
                    let mut lam = vec![0.0; det.fault.len()];
                    comp.signal.value_into(j - t, &mut lam);
                    det.fault.clone().zip(&lam).for_each(|(i, l)| input[i] += l);
                }
            }
            let r: f64 =
                (0..n).map(|t| c[(0, t)] * x[t]).sum::<f64>() + (0..inputs).map(|t| d[(0, t)] * input[t]).sum::<f64>();
            exceed.push(r.abs() > eps);
            x = (0..n)
                .map(|i| {
                    (0..n).map(|t| a[(i, t)] * x[t]).sum::<f64>()
                        + (0..inputs).map(|t| b[(i, t)] * input[t]).sum::<f64>()
                })
                .collect();
        }
        let alarm = alarms(rule, &exceed);
        for (slot, &k) in counts.iter_mut().zip(at) {
            if alarm[k] {
                slot[usize::from(taus.iter().any(|&t| t <= k))] += 1;
            }
        }
    }
    counts
}

/// Whether the Monte Carlo count lies within 4.5 binomial standard errors
/// of [value − bound, value + bound].
fn within(count: usize, runs: usize, value: f64, bound: f64) -> bool {
    let est = count as f64 / runs as f64;
    let p = value.clamp(1e-12, 1.0 - 1e-12);
    let slack = 4.5 * (p * (1.0 - p) / runs as f64).sqrt() + 1.0 / runs as f64;
    est >= value - bound - slack && est <= value + bound + slack
}

/// The white detector simulated: P^TP and P^FP within 4.5 standard errors.
#[test]
fn monte_carlo_simulation_of_the_detector_agrees() {
    const HORIZON: usize = 30;
    const RUNS: usize = 40_000;
    let sys = white_lti();
    let det = detector(&sys, HORIZON);
    let comps = components(2);
    let at = [5, 12, 30];
    for (i, rule) in RULES[1..].iter().enumerate() {
        let exact = analyze_rule(&det, &comps, rule, &[Threshold::Constant(0.8)], &at).unwrap();
        let counts = simulate_alarms(&det, &comps, rule, 0.8, &at, RUNS, 18 + i as u64);
        for (r, &k) in at.iter().enumerate() {
            let s = exact.thresholds[0].steps[r];
            assert_eq!((s.error_bound, s.healthy_error_bound), (0.0, 0.0));
            assert!(within(counts[r][0], RUNS, s.p_fp, 0.0), "{rule:?} k = {k}: P^FP {} vs {}", counts[r][0], s.p_fp);
            assert!(within(counts[r][1], RUNS, s.p_tp, 0.0), "{rule:?} k = {k}: P^TP {} vs {}", counts[r][1], s.p_tp);
        }
    }
}

/// The first step of the two-state LTV system as an LTI one: its noise
/// enters through B, so its residual is correlated.
fn correlated_system() -> StateSpace {
    let ltv = common::two_state_ltv(0, 1.0);
    let m = fdcert_linsys::Dynamics::step(&ltv, 0).unwrap();
    StateSpace::new(m.a, m.b, m.c, m.d, 0.05).unwrap()
}

/// A correlated residual (noise through B): the persistence rule's bounds,
/// exact for m = 2, hold against Monte Carlo simulation for m = 2, 3, 4.
#[test]
fn persistence_bounds_on_a_correlated_residual_hold_against_monte_carlo() {
    const HORIZON: usize = 30;
    const RUNS: usize = 40_000;
    let sys = correlated_system();
    let det = Detector { x0: vec![0.3, -0.2], ..detector(&sys, HORIZON) };
    let (comps, at) = (components(2), [1, 5, 12, 30]);
    for (i, m) in [2, 3, 4].into_iter().enumerate() {
        let rule = DecisionRule::Persistence { m };
        let bounds = analyze_rule(&det, &comps, &rule, &[Threshold::Constant(0.8)], &at).unwrap();
        let counts = simulate_alarms(&det, &comps, &rule, 0.8, &at, RUNS, 40 + i as u64);
        for (r, &k) in at.iter().enumerate() {
            let s = bounds.thresholds[0].steps[r];
            if m == 2 {
                assert!(s.error_bound <= 2e-12 * s.p_tp.max(1e-300) + 1e-300, "m = 2 is exact: ± {:e}", s.error_bound);
            }
            println!(
                "m = {m}, k = {k}: P^TP {:.4e} ± {:.1e}, P^FP {:.4e} ± {:.1e}",
                s.p_tp, s.error_bound, s.p_fp, s.healthy_error_bound
            );
            assert!(
                within(counts[r][0], RUNS, s.p_fp, s.healthy_error_bound),
                "m = {m} k = {k}: P^FP {} vs {s:?}",
                counts[r][0]
            );
            assert!(
                within(counts[r][1], RUNS, s.p_tp, s.error_bound),
                "m = {m} k = {k}: P^TP {} vs {s:?}",
                counts[r][1]
            );
        }
    }
}

/// The combinatorial argument of the counter's bounds, checked on every
/// exceedance sequence up to 12 steps with the rule as its definition reads:
/// ⌈trip/up⌉ exceedances in a row put the alarm on, and the alarm on needs
/// an exceedance among the last ⌊(cap − trip)/down⌋ + 1 steps.
#[test]
fn the_counter_bounds_windows_hold_on_every_exceedance_sequence() {
    let rules = [
        RULES[2],
        RULES[3],
        DecisionRule::UpDown { up: 1, down: 1, trip: 2, cap: 2 },
        DecisionRule::UpDown { up: 1, down: 1, trip: 3, cap: 7 },
        DecisionRule::UpDown { up: 3, down: 2, trip: 5, cap: 9 },
        // Never falls: on for good after `trip` exceedances, so the window is the whole history.
        DecisionRule::UpDown { up: 1, down: 0, trip: 2, cap: 3 },
    ];
    for rule in rules {
        let DecisionRule::UpDown { up, down, trip, cap } = rule else { unreachable!() };
        let (m, w) = (trip.div_ceil(up), (cap - trip).checked_div(down).map_or(usize::MAX, |w| w + 1));
        for len in 1..=12usize {
            for bits in 0..1u32 << len {
                let exceed: Vec<bool> = (0..len).map(|j| bits >> j & 1 == 1).collect();
                let on = alarms(&rule, &exceed);
                for k in 0..len {
                    if k + 1 >= m && exceed[k + 1 - m..=k].iter().all(|&e| e) {
                        assert!(on[k], "{rule:?}: {m} exceedances in a row end at {k} of {exceed:?}, no alarm");
                    }
                    if on[k] {
                        assert!(
                            exceed[(k + 1).saturating_sub(w)..=k].iter().any(|&e| e),
                            "{rule:?}: alarm at {k} of {exceed:?} with the last {w} steps quiet"
                        );
                    }
                }
            }
        }
    }
}

/// A correlated residual (noise through B): the up-down counter's bounds
/// hold against Monte Carlo simulation; with ⌈trip/up⌉ = 1 and one quiet
/// step enough to drop the count below the trip it is the threshold test,
/// and its bounds close on that test's exact value.
#[test]
fn up_down_bounds_on_a_correlated_residual_hold_against_monte_carlo() {
    const HORIZON: usize = 30;
    const RUNS: usize = 40_000;
    let sys = correlated_system();
    let det = Detector { x0: vec![0.3, -0.2], ..detector(&sys, HORIZON) };
    let (comps, at) = (components(2), [1, 5, 12, 30]);
    let rules = [
        RULES[2],
        RULES[3],
        DecisionRule::UpDown { up: 1, down: 1, trip: 2, cap: 2 },
        // down = 0 divided by zero in the bound's window (a panic).
        DecisionRule::UpDown { up: 1, down: 0, trip: 2, cap: 3 },
    ];
    for (i, rule) in rules.iter().enumerate() {
        let bounds = analyze_rule(&det, &comps, rule, &[Threshold::Constant(0.8)], &at).unwrap();
        let counts = simulate_alarms(&det, &comps, rule, 0.8, &at, RUNS, 60 + i as u64);
        for (r, &k) in at.iter().enumerate() {
            let s = bounds.thresholds[0].steps[r];
            println!(
                "{rule:?}, k = {k}: P^TP {:.4e} ± {:.1e}, P^FP {:.4e} ± {:.1e}",
                s.p_tp, s.error_bound, s.p_fp, s.healthy_error_bound
            );
            // (down = 0's upper end looks back over the whole history: no width claimed for it.)
            let never_falls = matches!(rule, DecisionRule::UpDown { down: 0, .. });
            assert!(s.error_bound > 0.0, "{rule:?} k = {k}: ± {:e}", s.error_bound);
            assert!(never_falls || s.error_bound < 0.25, "{rule:?} k = {k}: ± {:e}", s.error_bound);
            assert!(
                within(counts[r][0], RUNS, s.p_fp, s.healthy_error_bound),
                "{rule:?} k = {k}: P^FP {} vs {s:?}",
                counts[r][0]
            );
            assert!(
                within(counts[r][1], RUNS, s.p_tp, s.error_bound),
                "{rule:?} k = {k}: P^TP {} vs {s:?}",
                counts[r][1]
            );
            // P^F and P^D brackets, scaled back by P(H_0) and P(H_1), hold the simulated joint counts.
            let (b, p_h1) = (s.brackets(bounds.p_h1[r]), bounds.p_h1[r]);
            let d = b.p_d.expect("a failure is possible from step 1");
            for (bracket, p_h, count, name) in
                [(b.p_f, 1.0 - p_h1, counts[r][0], "P^F"), (d, p_h1, counts[r][1], "P^D")]
            {
                let (mid, half) =
                    (0.5 * (bracket.lower() + bracket.upper()), 0.5 * (bracket.upper() - bracket.lower()));
                assert!(within(count, RUNS, mid * p_h, half * p_h), "{rule:?} k = {k}: {name} {bracket:?} vs {count}");
            }
        }
    }
    let threshold = analyze_rule(&det, &comps, &RULES[0], &[Threshold::Constant(0.8)], &at).unwrap();
    let counter = DecisionRule::UpDown { up: 3, down: 2, trip: 3, cap: 4 };
    let same = analyze_rule(&det, &comps, &counter, &[Threshold::Constant(0.8)], &at).unwrap();
    for (a, b) in threshold.thresholds[0].steps.iter().zip(&same.thresholds[0].steps) {
        assert!(b.error_bound <= 4e-12 * b.p_tp + 1e-300 && b.healthy_error_bound <= 4e-12 * b.p_fp + 1e-300, "{b:?}");
        assert!(
            (a.p_tp - b.p_tp).abs() <= 4e-12 * a.p_tp && (a.p_fp - b.p_fp).abs() <= 4e-12 * a.p_fp,
            "{a:?} vs {b:?}"
        );
    }
}

#[test]
fn bad_rules_are_refused() {
    const HORIZON: usize = 10;
    let sys = white_lti();
    let det = detector(&sys, HORIZON);
    for (rule, name) in [
        (DecisionRule::Persistence { m: 0 }, "decision.m"),
        (DecisionRule::UpDown { up: 0, down: 1, trip: 1, cap: 1 }, "decision.up"),
        (DecisionRule::UpDown { up: 1, down: 1, trip: 0, cap: 1 }, "decision.trip"),
        (DecisionRule::UpDown { up: 1, down: 1, trip: 3, cap: 2 }, "decision.cap"),
    ] {
        let e = analyze_rule(&det, &components(1), &rule, &[Threshold::Constant(1.0)], &[]).unwrap_err();
        assert!(matches!(e, FaultChainError::InvalidParameter { name: n, .. } if n == name), "{rule:?}: {e}");
    }
}

#[test]
fn rules_are_checked_described_and_sized_by_their_counter() {
    // Persistence: the run of exceedances 0..=m; up-down: the count 0..=cap.
    assert_eq!(DecisionRule::Persistence { m: 3 }.states(), Some(4));
    assert_eq!(DecisionRule::UpDown { up: 2, down: 1, trip: 4, cap: 6 }.states(), Some(7));
    assert_eq!(DecisionRule::WindowedLikelihoodRatio { window: 5 }.states(), None);
    assert!(DecisionRule::Persistence { m: 3 }.describe().starts_with("3 consecutive"));
    assert!(DecisionRule::WindowedLikelihoodRatio { window: 5 }.describe().contains("last 5 residuals"));
    for bad in [
        DecisionRule::Persistence { m: 0 },
        DecisionRule::UpDown { up: 0, down: 1, trip: 1, cap: 1 },
        DecisionRule::UpDown { up: 1, down: 1, trip: 3, cap: 2 },
        DecisionRule::WindowedLikelihoodRatio { window: 0 },
    ] {
        let e = bad.check().unwrap_err();
        assert!(matches!(e, FaultChainError::InvalidParameter { name, .. } if name.starts_with("decision.")), "{e}");
    }
    assert!(DecisionRule::UpDown { up: 2, down: 1, trip: 4, cap: 6 }.check().is_ok());
}
