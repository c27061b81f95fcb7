//! The four algorithms of seed 000 Table I give the same metrics (the
//! brute-force general-chain enumeration over all 4^(k) mode sequences is the
//! oracle), the metrics are probabilities that sum to one, and the limits
//! in ε hold.

use fdcert_faultchain::{
    Activity, Algorithm, Analysis, AnalysisOptions, Detector, FailureLaw, FaultComponent, FaultSignal, Precision,
    Threshold, analyze,
};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{LtvSystem, StateSpace};

const T: usize = 8;

mod common;

/// The shared LTV detector over the horizon (plus a margin).
fn ltv() -> LtvSystem {
    common::two_state_ltv(T + 4, 1.0)
}

fn lti() -> StateSpace {
    let s = ltv();
    let m = fdcert_linsys::Dynamics::step(&s, 0).unwrap();
    StateSpace::new(m.a, m.b, m.c, m.d, 0.05).unwrap()
}

fn components() -> Vec<FaultComponent> {
    vec![
        FaultComponent {
            name: "bias".into(),
            law: FailureLaw::geometric(0.08).unwrap(),
            signal: FaultSignal::Bias(vec![2.0, 0.0]),
            activity: Activity::Permanent,
        },
        FaultComponent {
            name: "ramp".into(),
            law: FailureLaw::geometric(0.15).unwrap(),
            signal: FaultSignal::Ramp(vec![0.0, 0.4]),
            activity: Activity::Permanent,
        },
    ]
}

fn detector<D: fdcert_linsys::Dynamics>(sys: &D) -> Detector<'_, D> {
    common::detector(sys, T)
}

fn thresholds() -> Vec<Threshold> {
    vec![
        Threshold::Constant(0.6),
        Threshold::Constant(1.5),
        Threshold::Sequence((0..=T).map(|k| 0.5 + 0.1 * k as f64).collect()),
    ]
}

fn opts(algorithm: Algorithm) -> AnalysisOptions<'static> {
    AnalysisOptions { algorithm, ..AnalysisOptions::default() }
}

fn run<D: fdcert_linsys::Dynamics + Sync>(sys: &D, alg: Algorithm) -> Analysis {
    analyze(&detector(sys), &components(), &thresholds(), &[], &opts(alg)).unwrap()
}

fn assert_same(a: &Analysis, b: &Analysis, what: &str) {
    let rel = |x: f64, y: f64| (x - y).abs() / x.abs().max(y.abs()).max(1e-300);
    for (sa, sb) in a.thresholds.iter().zip(&b.thresholds) {
        for (k, (x, y)) in sa.steps.iter().zip(&sb.steps).enumerate() {
            for (name, u, v) in
                [("TN", x.p_tn, y.p_tn), ("FP", x.p_fp, y.p_fp), ("FN", x.p_fn, y.p_fn), ("TP", x.p_tp, y.p_tp)]
            {
                assert!(rel(u, v) < 1e-13 || (u - v).abs() < 1e-300, "{what}: P^{name} at k = {k}: {u:e} vs {v:e}");
            }
        }
    }
}

#[test]
fn all_algorithms_agree_on_an_ltv_detector() {
    let sys = ltv();
    let oracle = run(&sys, Algorithm::GeneralChain);
    assert_same(&oracle, &run(&sys, Algorithm::Restricted), "restricted vs general chain");
    assert_same(&oracle, &run(&sys, Algorithm::Superposition), "superposition vs general chain");
    let auto = run(&sys, Algorithm::Auto);
    assert_eq!(auto.algorithm, Algorithm::Superposition);
    let shift = analyze(&detector(&sys), &components(), &thresholds(), &[], &opts(Algorithm::Shift));
    assert!(shift.is_err(), "shifting an LTV system must be refused");
}

#[test]
fn shift_agrees_on_an_lti_detector() {
    let sys = lti();
    let oracle = run(&sys, Algorithm::GeneralChain);
    let shift = run(&sys, Algorithm::Shift);
    assert_same(&oracle, &shift, "shift vs general chain");
    assert_same(&oracle, &run(&sys, Algorithm::Superposition), "superposition vs general chain (LTI)");
    assert_eq!(run(&sys, Algorithm::Auto).algorithm, Algorithm::Shift);
}

#[test]
fn three_components_agree_with_restricted_enumeration() {
    // ℓ = 3: the SIMD leaf under two levels of outer failure times (superposition
    // on the LTV detector, shifting on the LTI one) against the enumeration of
    // every restricted mode sequence.
    let mut comps = components();
    comps.push(FaultComponent {
        name: "both channels".into(),
        law: FailureLaw::geometric(0.05).unwrap(),
        signal: FaultSignal::Bias(vec![-0.7, 0.3]),
        activity: Activity::Permanent,
    });
    let (ltv_sys, lti_sys) = (ltv(), lti());
    let on_ltv = |alg| analyze(&detector(&ltv_sys), &comps, &thresholds(), &[], &opts(alg)).unwrap();
    assert_same(&on_ltv(Algorithm::Restricted), &on_ltv(Algorithm::Superposition), "ℓ = 3, LTV");
    let on_lti = |alg| analyze(&detector(&lti_sys), &comps, &thresholds(), &[], &opts(alg)).unwrap();
    assert_same(&on_lti(Algorithm::Restricted), &on_lti(Algorithm::Shift), "ℓ = 3, LTI");
}

#[test]
fn metrics_are_probabilities_that_sum_to_one() {
    let a = run(&ltv(), Algorithm::Auto);
    for s in &a.thresholds {
        for (k, m) in s.steps.iter().enumerate() {
            let total = m.p_tn + m.p_fp + m.p_fn + m.p_tp;
            assert!((total - 1.0).abs() < 1e-14, "k = {k}: {total}");
            assert!((m.p_fn + m.p_tp - a.p_h1[k]).abs() < 1e-14 * a.p_h1[k].max(1e-300) + 1e-300);
            assert!((0.0..=1.0).contains(&m.p_f));
            match m.p_d {
                Some(d) => assert!((0.0..=1.0).contains(&d)),
                None => assert_eq!(k, 0),
            }
        }
    }
}

#[test]
fn threshold_limits() {
    let sys = ltv();
    let det = detector(&sys);
    let tiny = analyze(&det, &components(), &[Threshold::Constant(1e-9)], &[T], &opts(Algorithm::Auto)).unwrap();
    let d = tiny.thresholds[0].steps[0];
    assert!(d.p_d.unwrap() > 1.0 - 1e-8 && d.p_f > 1.0 - 1e-8, "{d:?}");
    let huge = analyze(&det, &components(), &[Threshold::Constant(1e3)], &[T], &opts(Algorithm::Auto)).unwrap();
    let d = huge.thresholds[0].steps[0];
    assert!(d.p_f == 0.0 && d.p_fp == 0.0, "{d:?}");
}

#[test]
fn restricting_the_steps_changes_nothing() {
    let sys = ltv();
    let all = run(&sys, Algorithm::Superposition);
    let some =
        analyze(&detector(&sys), &components(), &thresholds(), &[2, 5, T], &opts(Algorithm::Superposition)).unwrap();
    assert_eq!(some.k, vec![2, 5, T]);
    for (j, s) in some.thresholds.iter().enumerate() {
        for (m, &k) in s.steps.iter().zip(&some.k) {
            assert_eq!(*m, all.thresholds[j].steps[k]);
        }
    }
}

#[test]
fn bad_inputs_are_named() {
    let sys = ltv();
    let det = detector(&sys);
    let e = analyze(&det, &components(), &[Threshold::Constant(-1.0)], &[], &opts(Algorithm::Auto)).unwrap_err();
    assert!(e.to_string().contains("threshold = -1"), "{e}");
    let e = analyze(&det, &components(), &thresholds(), &[T + 1], &opts(Algorithm::Auto)).unwrap_err();
    assert!(e.to_string().contains("step"), "{e}");
    let mut comps = components();
    comps[0].signal = FaultSignal::Bias(vec![1.0]);
    let e = analyze(&det, &comps, &thresholds(), &[], &opts(Algorithm::Auto)).unwrap_err();
    assert!(e.to_string().contains("fault signal entries"), "{e}");
    comps[0].signal = FaultSignal::Samples(vec![]);
    let e = analyze(&det, &comps, &thresholds(), &[], &opts(Algorithm::Auto)).unwrap_err();
    assert!(e.to_string().contains("samples"), "{e}");
}

#[test]
fn bounded_mode_stays_within_its_bound() {
    let sys = ltv();
    let exact = run(&sys, Algorithm::Superposition);
    for tol in [1e-3, 1e-6, 1e-12] {
        let o = AnalysisOptions {
            algorithm: Algorithm::Superposition,
            precision: Precision::Bounded { tol },
            progress: None,
        };
        let b = analyze(&detector(&sys), &components(), &thresholds(), &[], &o).unwrap();
        for (se, sb) in exact.thresholds.iter().zip(&b.thresholds) {
            for (x, y) in se.steps.iter().zip(&sb.steps) {
                assert!(y.error_bound <= tol * (1.0 + 1e-12), "bound {} above tol {tol}", y.error_bound);
                for (u, v) in [(x.p_fn, y.p_fn), (x.p_tp, y.p_tp)] {
                    assert!(
                        (u - v).abs() <= y.error_bound * (1.0 + 1e-9) + 1e-15 * u.abs(),
                        "{u} vs {v}, bound {}",
                        y.error_bound
                    );
                }
            }
        }
    }
}

#[test]
fn the_mixture_reproduces_the_metrics() {
    // Integrating eq. (9)'s mixture over the alarm region gives P^TP and P^FP.
    let sys = ltv();
    let det = detector(&sys);
    let (k, eps) = (T, 1.5);
    let (mut tp, mut fp, mut total) = (0.0f64, 0.0f64, 0.0f64);
    let mut terms = Vec::new();
    let sd = fdcert_faultchain::mixture(&det, &components(), k, |w, m, taus| {
        total += w;
        terms.push((w, m, taus.iter().any(Option::is_some)));
    })
    .unwrap();
    assert!((total - 1.0).abs() < 1e-14, "{total}");
    for (w, m, failed) in terms {
        let out = fdcert_gauss::prob_outside(eps, m, sd);
        if failed { tp += w * out } else { fp += w * out }
    }
    let a = analyze(&det, &components(), &[Threshold::Constant(eps)], &[k], &opts(Algorithm::Auto)).unwrap();
    let m = a.thresholds[0].steps[0];
    assert!((tp / m.p_tp - 1.0).abs() < 1e-12 && (fp / m.p_fp - 1.0).abs() < 1e-12, "{tp} {} {fp} {}", m.p_tp, m.p_fp);
}

#[test]
fn a_user_chain_equal_to_the_fail_permanent_one_gives_the_same_metrics() {
    let sys = ltv();
    let chain = fdcert_faultchain::MarkovChain::fail_permanent(&[0.08, 0.15]);
    let via_chain =
        fdcert_faultchain::analyze_chain(&detector(&sys), &chain, &components(), &thresholds(), &[]).unwrap();
    assert_same(&run(&sys, Algorithm::Restricted), &via_chain, "user chain vs restricted");
}

#[test]
fn a_recovering_component_follows_its_chain() {
    // One component that fails with probability 0.1 and recovers with 0.5 per step:
    // P(H_1,k) is the chain's marginal, and the four metrics sum to one.
    let sys = ltv();
    let chain =
        fdcert_faultchain::MarkovChain::new(vec![vec![0.9, 0.1], vec![0.5, 0.5]], vec![1.0, 0.0], vec![0, 1]).unwrap();
    let comps = vec![components().remove(0)];
    let a = fdcert_faultchain::analyze_chain(&detector(&sys), &chain, &comps, &thresholds(), &[]).unwrap();
    let mut pi = [1.0, 0.0];
    for (k, &p_h1) in a.p_h1.iter().enumerate() {
        assert!((p_h1 - pi[1]).abs() < 1e-15, "k = {k}: {p_h1} vs {}", pi[1]);
        for s in &a.thresholds {
            let m = s.steps[k];
            assert!((m.p_tn + m.p_fp + m.p_fn + m.p_tp - 1.0).abs() < 1e-14);
        }
        pi = [0.9 * pi[0] + 0.5 * pi[1], 0.1 * pi[0] + 0.5 * pi[1]];
    }
    let bad = fdcert_faultchain::MarkovChain::new(vec![vec![0.9, 0.2], vec![0.5, 0.5]], vec![1.0, 0.0], vec![0, 1]);
    assert!(bad.unwrap_err().to_string().contains("transition row"));
}

#[test]
fn the_combined_system_is_the_filter_driven_by_the_plant() {
    use fdcert_linsys::simulate;
    // Plant: inputs [u, v, f], two outputs; filter: inputs [u, y1, y2], one output.
    let plant = StateSpace::new(
        Mat::from_fn(2, 2, |i, j| [[0.8, 0.1], [-0.2, 0.7]][i][j]).as_ref(),
        Mat::from_fn(2, 3, |i, j| [[1.0, 0.3, 0.5], [0.2, 0.0, -0.4]][i][j]).as_ref(),
        Mat::from_fn(2, 2, |i, j| [[1.0, 0.0], [0.5, -1.0]][i][j]).as_ref(),
        Mat::from_fn(2, 3, |i, j| [[0.0, 0.2, 1.0], [0.1, 0.0, 0.0]][i][j]).as_ref(),
        0.1,
    )
    .unwrap();
    let filter = StateSpace::new(
        Mat::from_fn(1, 1, |_, _| 0.6).as_ref(),
        Mat::from_fn(1, 3, |_, j| [0.4, -0.3, 0.2][j]).as_ref(),
        Mat::from_fn(1, 1, |_, _| 1.5).as_ref(),
        Mat::from_fn(1, 3, |_, j| [0.1, 1.0, -0.5][j]).as_ref(),
        0.1,
    )
    .unwrap();
    let combined = fdcert_faultchain::combined_system(&plant, &filter, 1).unwrap();
    let w = Mat::from_fn(3, 20, |i, k| ((i * 7 + k * 3) as f64 * 0.37).sin());
    let y = simulate(&plant, &[0.2, -0.1], w.as_ref()).unwrap().outputs;
    let filter_in = Mat::from_fn(3, 20, |i, k| if i == 0 { w[(0, k)] } else { y[(i - 1, k)] });
    let r = simulate(&filter, &[0.3], filter_in.as_ref()).unwrap().outputs;
    let r2 = simulate(&combined, &[0.2, -0.1, 0.3], w.as_ref()).unwrap().outputs;
    for k in 0..20 {
        assert!((r[(0, k)] - r2[(0, k)]).abs() < 1e-13, "k = {k}");
    }
    assert!(fdcert_faultchain::combined_system(&plant, &filter, 2).is_err());
}

#[test]
fn three_rare_components_agree_with_the_enumeration_over_a_long_horizon() {
    // q = 1e-7 over 60 steps: the triple-failure terms (~1e-21 each) are below
    // half an ulp of P^FN (~1e-6), so an enumeration that sums them plainly
    // rounds them away (1.2e-13 relative at k = 30 here, 3e-10 on the pitot at
    // k = 200); compensated, it agrees with superposition.
    const K: usize = 60;
    let sys = common::two_state_ltv(K + 2, 1.0);
    let det = Detector { known_input: Mat::from_fn(1, K + 1, |_, k| (0.3 * k as f64).cos()), ..detector(&sys) };
    let rare = |name: &str, signal| FaultComponent {
        name: name.into(),
        law: FailureLaw::geometric(1e-7).unwrap(),
        signal,
        activity: Activity::Permanent,
    };
    let comps = vec![
        rare("bias", FaultSignal::Bias(vec![2.0, 0.0])),
        rare("ramp", FaultSignal::Ramp(vec![0.0, 0.4])),
        rare("both", FaultSignal::Bias(vec![-0.7, 0.3])),
    ];
    let at = [K / 2, K];
    let run =
        |alg| analyze(&det, &comps, &[Threshold::Constant(0.6), Threshold::Constant(1.5)], &at, &opts(alg)).unwrap();
    assert_same(&run(Algorithm::Restricted), &run(Algorithm::Superposition), "ℓ = 3, q = 1e-7, k = 60");
}

/// Steps out of order are refused naming the step that breaks the order (the
/// error said `steps = NaN`).
#[test]
fn steps_out_of_order_name_the_step() {
    let sys = ltv();
    let err = analyze(&detector(&sys), &components(), &thresholds(), &[5, 3, 7], &opts(Algorithm::Superposition))
        .unwrap_err()
        .to_string();
    assert!(err.contains("step = 3") && err.contains("strictly increasing") && !err.contains("NaN"), "{err}");
}
