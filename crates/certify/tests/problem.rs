//! What a problem, its residual model and its verdict report about
//! themselves, against values computed by hand: the AR(1) residual's
//! autocovariances, the geometric failure laws, the correlation window of
//! the estimators, the options' ranges and the spec round trip.

use fdcert_certify::spec::StateSpaceSpec;
use fdcert_certify::worst_case::{Options, check_options};
use fdcert_certify::{
    BATCH, Duplex, FaultSignal, Kind, Problem, ResidualModel, Timing, Verdict, validation_work, window_of,
};
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::mat;

mod common;

/// x⁺ = 0.5 x + n, r = x + f: β_l = 0.5^l · 4/3, and a bias shows in full at once.
fn problem() -> Problem {
    let model = common::scalar_residual(0.5, [1.0, 0.0], 1.0, [0.0, 1.0]);
    let duplex: Duplex = common::plain_duplex();
    Problem::new(
        model,
        FaultSignal::Bias(vec![3.0]),
        Timing { rate_hz: 100.0, hours: 0.5, n0: 4 },
        duplex,
        Options::default(),
    )
    .unwrap()
}

#[test]
fn a_problem_reports_its_statistics_laws_and_rule() {
    let p = problem();
    let (beta, means) = p.nominal_statistics();
    for (l, b) in beta.iter().enumerate().take(6) {
        assert!((b - 0.5f64.powi(l as i32) * 4.0 / 3.0).abs() < 1e-14, "β_{l}");
    }
    assert!(means.iter().all(|&m| (m - 3.0).abs() < 1e-14));
    // 0.5 h at 100 Hz: N = 180000 frames; MTBF 1000 h → q̂ = 1 − (1 − q)^N ≈ 0.5/1000.
    let (primary, backup) = p.failure_times().unwrap();
    assert_eq!(primary.horizon(), 180_000);
    assert!((primary.fails_within() / (1.0 - (-0.5f64 / 1000.0).exp()) - 1.0).abs() < 1e-9);
    assert_eq!(primary.fails_within(), backup.fails_within());
    assert_eq!(p.persistence(), None);
    assert_eq!(problem().with_persistence(3).unwrap().persistence(), Some(3));
    // The estimators' window: the last lag with |β_l| > 1e-8 β_0, 0.5^l > 1e-8 up to l = 26.
    let geometric: Vec<f64> = (0..40).map(|l| 0.5f64.powi(l)).collect();
    assert_eq!(window_of(&geometric).unwrap(), 26);
    assert!(window_of(&geometric[..20]).is_err(), "not decayed by the last lag given");
    // The work is the factorisations plus a cost per sample, in whole batches, at least two.
    let work = |samples| validation_work(&p, samples).unwrap();
    let (ten, twenty) = (work(10 * BATCH), work(20 * BATCH));
    assert!(ten > 0.0 && (twenty / ten - 2.0).abs() < 0.01, "work {ten} then {twenty}");
    assert_eq!(work(1), work(2 * BATCH));
    assert_eq!(work(10 * BATCH - 1), ten);
}

#[test]
fn a_residual_model_knows_its_ranges_and_its_nominal_point() {
    // M: inputs [w_Δ, n, f], outputs [z, r]; z = x, w_Δ = δ z enters the state.
    let m = StateSpace::new(
        mat![[0.5]].as_ref(),
        mat![[0.1, 1.0, 0.0]].as_ref(),
        mat![[1.0], [1.0]].as_ref(),
        mat![[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]].as_ref(),
        0.01,
    )
    .unwrap();
    let straddles = ResidualModel::new(m.clone(), &[(-1.0, 2.0)]).unwrap();
    assert_eq!(straddles.ranges(), &[(-1.0, 2.0)]);
    assert_eq!(straddles.nominal_delta(), [0.0]);
    let above = ResidualModel::new(m, &[(0.5, 1.5)]).unwrap();
    assert_eq!(above.nominal_delta(), [1.0]);
    // At δ = 1 the pole is 0.5 + 0.1 = 0.6; the system keeps noise then fault.
    let at = above.at(&[1.0]).unwrap();
    let sys = at.system();
    assert!((sys.a()[(0, 0)] - 0.6).abs() < 1e-15);
    assert_eq!((sys.n_inputs(), sys.n_outputs()), (2, 1));
}

#[test]
fn kinds_verdicts_options_and_specs() {
    assert_eq!(Kind::Exact.weakest(Kind::UpperBound), Kind::UpperBound);
    assert_eq!(Kind::Estimate.weakest(Kind::Exact), Kind::Estimate);
    assert!(Verdict::Meets { factor: 12.5 }.describe().contains("12.500 below"));
    assert!(Verdict::Fails { factor: 2.0 }.describe().starts_with("fails"));
    assert!(check_options(&Options::default()).is_ok());
    let e = check_options(&Options { grid_points: 1, ..Options::default() }).unwrap_err();
    assert!(e.to_string().contains("grid_points"), "{e}");
    let sys = StateSpace::new(
        mat![[0.5, 0.1], [0.0, 0.2]].as_ref(),
        mat![[1.0], [2.0]].as_ref(),
        mat![[1.0, -1.0]].as_ref(),
        mat![[0.5]].as_ref(),
        0.02,
    )
    .unwrap();
    let back = StateSpaceSpec::of(&sys).build_named(["m.a", "m.b", "m.c", "m.d"]).unwrap();
    assert_eq!((back.a(), back.b(), back.c(), back.d(), back.dt()), (sys.a(), sys.b(), sys.c(), sys.d(), sys.dt()));
    let mut bad = StateSpaceSpec::of(&sys);
    bad.b = vec![vec![1.0]];
    let e = bad.build_named(["m.a", "m.b", "m.c", "m.d"]).unwrap_err();
    assert!(e.to_string().contains("m.b"), "{e}");
}
