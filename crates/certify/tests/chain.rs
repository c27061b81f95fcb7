//! The certify chain against independent computations: the IID case against
//! the duplex analysis of fdcert-reliability (Hu & Seiler 2015 eqs.
//! (22)-(24)), the bounds against the exact first-order metrics, the bound
//! over Δ against the exact metrics at sampled Δ, and eq. (16)'s
//! monotonicity in the metrics.

use fdcert_certify::{
    Actuator, Duplex, FaultSignal, Kind, Problem, ResidualModel, Timing, halfspace_miss_bound, worst_case::Options,
};
use fdcert_gauss::{ar1_detection, ar1_false_alarm, extended_sidak_bound, third_order_sidak_bound};
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::mat;
use fdcert_reliability::{FailureTime, FdiPerformance, ThresholdDuplex, regrouped};
use proptest::prelude::*;

mod common;

/// r = σ n + f: independent frames.
fn static_residual(sigma: f64) -> ResidualModel {
    common::scalar_residual(0.0, [0.0, 0.0], 0.0, [sigma, 1.0])
}

fn problem(model: ResidualModel, fault: FaultSignal, n0: u64, hours: f64, mtbf: (f64, f64)) -> Problem {
    Problem::new(
        model,
        fault,
        Timing { rate_hz: 100.0, hours, n0 },
        Duplex {
            primary: Actuator { mtbf_hours: mtbf.0, weibull_beta: None },
            backup: Actuator { mtbf_hours: mtbf.1, weibull_beta: None },
            common_cause_mtbf_hours: None,
            requirement_per_hour: Some(1e-6),
            inspection_interval_flights: None,
        },
        Options::default(),
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A static residual r = σ n + f is seed 002's own setting: certify equals
    /// `fdcert duplex` (ThresholdDuplex at H/σ, f/σ) to 1e-12, with kind exact.
    #[test]
    fn iid_residual_equals_the_duplex_analysis(
        sigma in 0.1f64..10.0,
        f_over_sigma in 0.5f64..12.0,
        h_over_sigma in 1.0f64..9.0,
        mtbf in (10.0f64..1e5, 10.0f64..1e5),
        n0 in 1u64..60,
        hours in 0.01f64..3.0,
    ) {
        let p = problem(static_residual(sigma), FaultSignal::Bias(vec![f_over_sigma * sigma]), n0, hours, mtbf);
        let c = p.certify(h_over_sigma * sigma).unwrap();
        let q = |m: f64| -(-1.0 / (100.0 * m * 3600.0)).exp_m1();
        let duplex = ThresholdDuplex::new(q(mtbf.0), q(mtbf.1), n0, p.frames()).unwrap();
        let e = duplex.evaluate(c.threshold / sigma, f_over_sigma * sigma / sigma).unwrap();
        prop_assert!((c.p_system.value / e.p_system - 1.0).abs() <= 1e-12, "{} vs {}", c.p_system.value, e.p_system);
        prop_assert_eq!(c.p_system.kind, Kind::Exact);
        prop_assert!((c.metrics.false_alarm.value / e.p_f_hat - 1.0).abs() <= 1e-12);
    }

    /// Applied to an AR(1) residual, the general methods' bounds lie above the exact metrics.
    #[test]
    fn general_bounds_lie_above_the_exact_first_order_metrics(
        rho in -0.9f64..0.98,
        t in 2.0f64..7.0,
        shift in 0.5f64..3.0,
        n0 in 1usize..12,
        n in 3u64..5000,
    ) {
        let beta: Vec<f64> = (0..n0.max(3)).map(|l| rho.powi(l as i32)).collect();
        let means: Vec<f64> = (0..n0).map(|i| (t + shift) * (1.0 - 0.5f64.powi(i as i32 + 1)) * 2.0).collect();
        let exact = ar1_detection(1.0, rho, t, &means, n).unwrap();
        let miss = halfspace_miss_bound(&beta, &means, t).unwrap();
        prop_assert!(miss.value >= exact.missed[0] * (1.0 - 1e-9), "{} < {}", miss.value, exact.missed[0]);
        let fa = ar1_false_alarm(1.0, rho, t, n).unwrap();
        let ext = extended_sidak_bound(1.0, rho, t, n).unwrap();
        let third = third_order_sidak_bound(1.0, rho, rho * rho, t, n).unwrap();
        prop_assert!(ext.min(third) >= fa * (1.0 - 1e-9), "{} < {fa}", ext.min(third));
    }

    /// Eq. (16) does not decrease when either metric grows: bounds on the metrics bound P_S,N.
    #[test]
    fn p_system_is_non_decreasing_in_each_metric(
        fa in 0.0f64..1.0,
        missed in proptest::collection::vec(0.0f64..1.0, 40),
        bump in 0.0f64..0.5,
        at in 0usize..40,
        q in (1e-6f64..0.05, 1e-6f64..0.05),
    ) {
        let primary = FailureTime::geometric(q.0, 40).unwrap();
        let backup = FailureTime::geometric(q.1, 40).unwrap();
        let base = regrouped(&primary, &backup, &FdiPerformance::tabulated(fa, missed.clone()).unwrap()).unwrap();
        let mut higher = missed.clone();
        higher[at] = (higher[at] + bump).min(1.0);
        let more_missed = regrouped(&primary, &backup, &FdiPerformance::tabulated(fa, higher).unwrap()).unwrap();
        let more_fa = regrouped(&primary, &backup, &FdiPerformance::tabulated((fa + bump).min(1.0), missed).unwrap()).unwrap();
        prop_assert!(more_missed.p_system() >= base.p_system());
        prop_assert!(more_fa.p_system() >= base.p_system());
    }
}

/// x⁺ = a x + w_Δ + 0.5 n + f, z = x, r = x: at each δ an AR(1) residual with
/// pole a + δ, so the bounds over the range can be checked against exact values.
fn uncertain_first_order(a: f64, range: (f64, f64)) -> ResidualModel {
    let m = StateSpace::new(
        mat![[a]].as_ref(),
        mat![[1.0, 0.5, 1.0]].as_ref(),
        mat![[1.0], [1.0]].as_ref(),
        mat![[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]].as_ref(),
        0.01,
    )
    .unwrap();
    ResidualModel::new(m, &[range]).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// The false alarm (envelope) and the missed detection (interval cells)
    /// bound the exact first-order metrics at every sampled Δ of the range.
    #[test]
    fn bounds_over_the_range_hold_at_every_sampled_delta(
        a in 0.2f64..0.7,
        half_width in 0.01f64..0.2,
        size in 1.0f64..4.0,
        t_over_sd in 3.0f64..6.0,
        n0 in 2u64..15,
        samples in proptest::collection::vec(0.0f64..1.0, 6),
    ) {
        let range = (-half_width, half_width);
        let model = uncertain_first_order(a, range);
        let options = Options { grid_points: 11, ..Options::default() };
        let p = Problem::new(
            model.clone(),
            FaultSignal::Bias(vec![size]),
            Timing { rate_hz: 100.0, hours: 0.01, n0 },
            Duplex { primary: Actuator { mtbf_hours: 1000.0, weibull_beta: None }, backup: Actuator { mtbf_hours: 1000.0, weibull_beta: None }, common_cause_mtbf_hours: None, requirement_per_hour: None, inspection_interval_flights: None },
        options,
        ).unwrap();
        let threshold = t_over_sd * p.nominal_sd();
        let c = p.certify(threshold).unwrap();
        prop_assert_eq!(c.metrics.false_alarm.kind, Kind::UpperBound);
        prop_assert_eq!(c.metrics.missed_detection.kind, Kind::UpperBound);
        for s in samples {
            let d = range.0 + (range.1 - range.0) * s;
            let r = model.at(&[d]).unwrap();
            let beta = r.autocovariances(1).unwrap();
            let means = r.fault_means(&FaultSignal::Bias(vec![size]), n0 as usize).unwrap();
            let exact = ar1_detection(beta[0], beta[1], threshold, &means, p.frames()).unwrap();
            prop_assert!(c.metrics.false_alarm.value >= exact.false_alarm * (1.0 - 1e-9),
                "δ = {d}: false alarm bound {} < exact {}", c.metrics.false_alarm.value, exact.false_alarm);
            prop_assert!(c.metrics.missed_detection.value >= exact.missed[0] * (1.0 - 1e-9),
                "δ = {d}: missed bound {} < exact {}", c.metrics.missed_detection.value, exact.missed[0]);
        }
    }
}

#[test]
fn a_first_order_residual_is_exact_and_an_uncertain_one_bounded() {
    let ar1 = StateSpace::new(
        mat![[0.9]].as_ref(),
        mat![[0.3, 0.1]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[0.0, 1.0]].as_ref(),
        0.01,
    )
    .unwrap();
    let p = problem(ResidualModel::new(ar1, &[]).unwrap(), FaultSignal::Bias(vec![3.5]), 20, 1.0, (1000.0, 1000.0));
    let c = p.certify(5.0).unwrap();
    assert_eq!(c.p_system.kind, Kind::Exact);
    // The missed detection never grows with the failure frame, and is at most M(1).
    let perf = c.metrics.performance(20, p.frames()).unwrap();
    assert!((1..p.frames()).step_by(997).all(|k| perf.missed(k + 1) <= perf.missed(k) * (1.0 + 1e-12)));
    let u = problem(uncertain_first_order(0.5, (-0.1, 0.1)), FaultSignal::Ramp(vec![0.5]), 10, 0.1, (1000.0, 1000.0));
    assert_eq!(u.certify(0.5).unwrap().p_system.kind, Kind::UpperBound);
}

#[test]
fn bad_inputs_are_named() {
    let model = static_residual(1.0);
    let mk = |timing: Timing, fault: FaultSignal, req: Option<f64>| {
        Problem::new(
            model.clone(),
            fault,
            timing,
            Duplex {
                primary: Actuator { mtbf_hours: 1000.0, weibull_beta: None },
                backup: Actuator { mtbf_hours: 1000.0, weibull_beta: None },
                common_cause_mtbf_hours: None,
                requirement_per_hour: req,
                inspection_interval_flights: None,
            },
            Options::default(),
        )
        .map(|_| ())
        .unwrap_err()
        .to_string()
    };
    let ok = Timing { rate_hz: 100.0, hours: 1.0, n0: 20 };
    let bias = FaultSignal::Bias(vec![1.0]);
    assert!(mk(Timing { rate_hz: 50.0, ..ok }, bias.clone(), None).contains("residual.dt"));
    assert!(mk(Timing { n0: 0, ..ok }, bias.clone(), None).contains("timing.n0"));
    assert!(mk(ok, FaultSignal::Bias(vec![f64::NAN]), None).contains("fault.size"));
    assert!(mk(ok, FaultSignal::Ramp(vec![f64::INFINITY]), None).contains("fault.slope"));
    assert!(mk(ok, FaultSignal::Samples(vec![vec![1.0], vec![f64::NAN]]), None).contains("fault.samples"));
    // The residual has one fault channel: a signal on two inputs, or on none, is refused.
    assert!(mk(ok, FaultSignal::Bias(vec![1.0, 2.0]), None).contains("fault inputs"));
    assert!(mk(ok, FaultSignal::Samples(vec![]), None).contains("fault inputs"));
    assert!(mk(ok, bias.clone(), Some(2.0)).contains("requirement_per_hour"));
    let p = problem(static_residual(1.0), bias, 20, 1.0, (1000.0, 1000.0));
    assert!(p.certify(-1.0).unwrap_err().to_string().contains("decision.threshold"));
}

/// A fault given as samples is the bias or ramp it samples: the same certification bit for bit.
#[test]
fn sampled_faults_certify_as_the_signal_they_sample() {
    let (n0, h) = (20, 3.0);
    let samples = |f: &dyn Fn(usize) -> f64| FaultSignal::Samples((0..n0).map(|i| vec![f(i)]).collect());
    for (signal, sampled) in [
        (FaultSignal::Bias(vec![2.5]), samples(&|_| 2.5)),
        (FaultSignal::Ramp(vec![0.25]), samples(&|i| 0.25 * (i as f64 + 1.0))),
    ] {
        let a = problem(static_residual(1.0), signal, n0 as u64, 1.0, (1000.0, 1000.0)).certify(h).unwrap();
        let b = problem(static_residual(1.0), sampled, n0 as u64, 1.0, (1000.0, 1000.0)).certify(h).unwrap();
        assert_eq!(a.p_system.value.to_bits(), b.p_system.value.to_bits());
        assert_eq!(a.metrics.missed_detection.value.to_bits(), b.metrics.missed_detection.value.to_bits());
    }
}

/// The common-cause shock against the appendix's general correlated form
/// (A2) evaluated on the full joint table of T_i = min(A_i, C).
#[test]
fn common_cause_matches_the_correlated_analysis_on_its_joint_table() {
    use fdcert_reliability::{JointFailureTimes, correlated_regrouped};
    let duplex = Duplex {
        primary: Actuator { mtbf_hours: 0.05, weibull_beta: None },
        backup: Actuator { mtbf_hours: 0.08, weibull_beta: None },
        common_cause_mtbf_hours: Some(0.2),
        requirement_per_hour: None,
        inspection_interval_flights: None,
    };
    let p = Problem::new(
        static_residual(1.0),
        FaultSignal::Ramp(vec![0.3]),
        Timing { rate_hz: 100.0, hours: 0.001, n0: 5 },
        duplex,
        Options::default(),
    )
    .unwrap();
    let n = p.frames();
    let c = p.certify(3.0).unwrap();
    let q = |m: f64| -(-1.0 / (100.0 * m * 3600.0)).exp_m1();
    let (q1, q2, qc) = (q(0.05), q(0.08), q(0.2));
    // pmf of a geometric time on 1..=N+1 (N+1: beyond the window).
    let geo = |q: f64, k: u64| if k <= n { (1.0 - q).powi(k as i32 - 1) * q } else { (1.0 - q).powi(n as i32) };
    let side = n as usize + 1;
    let mut joint = vec![0.0; side * side];
    for a1 in 1..=n + 1 {
        for a2 in 1..=n + 1 {
            for cc in 1..=n + 1 {
                let (t1, t2) = (a1.min(cc), a2.min(cc));
                joint[(t1 as usize - 1) * side + (t2 as usize - 1)] += geo(q1, a1) * geo(q2, a2) * geo(qc, cc);
            }
        }
    }
    let joint = JointFailureTimes::new(joint).unwrap();
    let reference = correlated_regrouped(&joint, &c.metrics.performance(5, n).unwrap()).unwrap();
    assert!(
        (c.p_system.value / reference.p_system() - 1.0).abs() < 1e-10,
        "{} vs {}",
        c.p_system.value,
        reference.p_system()
    );
}

/// A discrete Weibull law with β = 1 is the geometric law: the two paths agree.
#[test]
fn weibull_with_shape_one_is_the_geometric_law() {
    let run = |beta: Option<f64>| {
        let ar1 = StateSpace::new(
            mat![[0.8]].as_ref(),
            mat![[0.5, 0.0]].as_ref(),
            mat![[1.0]].as_ref(),
            mat![[0.0, 1.0]].as_ref(),
            0.01,
        )
        .unwrap();
        let duplex = Duplex {
            primary: Actuator { mtbf_hours: 0.5, weibull_beta: beta },
            backup: Actuator { mtbf_hours: 0.7, weibull_beta: beta },
            common_cause_mtbf_hours: None,
            requirement_per_hour: None,
            inspection_interval_flights: None,
        };
        let p = Problem::new(
            ResidualModel::new(ar1, &[]).unwrap(),
            FaultSignal::Bias(vec![4.0]),
            Timing { rate_hz: 100.0, hours: 0.1, n0: 10 },
            duplex,
            Options::default(),
        )
        .unwrap();
        p.certify(3.0).unwrap().p_system.value
    };
    let (geometric, weibull1, wear_out) = (run(None), run(Some(1.0)), run(Some(1.5)));
    assert!((weibull1 / geometric - 1.0).abs() < 1e-12, "{weibull1} vs {geometric}");
    assert!(wear_out != geometric);
}
