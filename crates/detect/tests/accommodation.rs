//! Appendix B accommodation (seed 003): estimators from parity checks with
//! controls, from robust MISO ARMA models and from the robust AR predictor,
//! the bank that substitutes the failed sensors' estimates, and the FDI loop
//! of SIMULATE that switches it.  Every expected value is the truth model's
//! own output, simulated here independently of the estimators.

use fdcert_detect::*;
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::{Mat, mat};
use fdcert_parity::{Ensemble, ParityCheck, Window, miso_arma, parity_space, robust_ar_predictor};
use proptest::prelude::*;

/// Four sensors of two states and one control: y3 = y1 + y2 + 0.2u and
/// y4 = y1 − y2 + 0.1u, so two order-0 relations hold exactly.
fn four_sensor_plant() -> StateSpace {
    StateSpace::new(
        mat![[0.9, 0.1], [-0.2, 0.7]].as_ref(),
        mat![[0.5], [1.0]].as_ref(),
        mat![[1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, -1.0]].as_ref(),
        mat![[0.0], [0.0], [0.2], [0.1]].as_ref(),
        0.01,
    )
    .unwrap()
}

/// r1: y1 + y2 − y3 + 0.2u = 0; r2: y1 − y2 − y4 + 0.1u = 0.
fn relation(which: usize) -> ParityCheck {
    let coefficients = if which == 1 { vec![1.0, 1.0, -1.0, 0.0, 0.2] } else { vec![1.0, -1.0, 0.0, -1.0, 0.1] };
    ParityCheck { window: Window::new(0, 4, 1), coefficients, metric: 0.0 }
}

/// (y(k), u(k)) of a noiseless run of `sys` from rest under the controls `u`.
fn outputs(sys: &StateSpace, u: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let (a, b, c, d) = (sys.a(), sys.b(), sys.c(), sys.d());
    let mut x = vec![0.0; sys.n_states()];
    u.iter()
        .map(|uk| {
            let y = (0..sys.n_outputs())
                .map(|i| {
                    (0..x.len()).map(|j| c[(i, j)] * x[j]).sum::<f64>()
                        + uk.iter().enumerate().map(|(j, v)| d[(i, j)] * v).sum::<f64>()
                })
                .collect();
            x = (0..x.len())
                .map(|i| {
                    (0..x.len()).map(|j| a[(i, j)] * x[j]).sum::<f64>()
                        + uk.iter().enumerate().map(|(j, v)| b[(i, j)] * v).sum::<f64>()
                })
                .collect();
            y
        })
        .collect()
}

fn controls(steps: usize, inputs: usize) -> Vec<Vec<f64>> {
    (0..steps).map(|k| (0..inputs).map(|j| ((k * 7 + j * 3) as f64 * 0.37).sin()).collect()).collect()
}

/// The order-p relation of `sys` with the largest coefficient of y_i(k).
fn relation_for(sys: &StateSpace, order: usize, sensor: usize) -> ParityCheck {
    let basis = parity_space(sys, order).unwrap();
    let window = Window::new(order, sys.n_outputs(), sys.n_inputs());
    let lead = window.output_index(order, sensor);
    let col = (0..basis.ncols()).max_by(|&a, &b| basis[(lead, a)].abs().total_cmp(&basis[(lead, b)].abs())).unwrap();
    ParityCheck { window, coefficients: (0..window.len()).map(|i| basis[(i, col)]).collect(), metric: 0.0 }
}

/// An exact order-1 relation with controls: after the sensor is declared
/// failed and its readings are garbage, the open-loop estimate (B-6) is the
/// true output; with K = 1 before, ŷ is the measurement (B-4).
#[test]
fn an_exact_relation_with_controls_estimates_a_lost_sensor() {
    let sys = StateSpace::new(
        mat![[0.9, 0.1], [0.0, 0.7]].as_ref(),
        mat![[0.0], [1.0]].as_ref(),
        mat![[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]].as_ref(),
        mat![[0.0], [0.0], [0.2]].as_ref(),
        0.01,
    )
    .unwrap();
    let check = relation_for(&sys, 1, 2);
    assert!(check.coefficients[check.window.control_index(1, 0)].abs() > 1e-3, "the relation uses the control");
    let u = controls(60, 1);
    let y = outputs(&sys, &u);
    let mut est = SensorEstimator::new(&check, 2, 1.0).unwrap();
    assert_eq!(est.sensor(), 2);
    for k in 0..60 {
        if k == 10 {
            est.declare_failed();
        }
        assert_eq!(est.is_failed(), k >= 10);
        let fed = if k >= 10 { vec![y[k][0], y[k][1], 1e3] } else { y[k].clone() };
        let yhat = est.step(&fed, &u[k]).unwrap();
        assert!((yhat - y[k][2]).abs() < 1e-9, "k = {k}: {yhat} vs {}", y[k][2]);
    }
}

/// The closed loop of eq. (B-4) by hand on r1 solved for y3: ȳ3 = y1 + y2 + 0.2u.
#[test]
fn the_closed_loop_blends_measurement_and_relation() {
    let mut est = SensorEstimator::new(&relation(1), 2, 0.25).unwrap();
    let (y, u) = ([1.0, 2.0, 10.0, 0.0], [5.0]);
    // ȳ3 = 1 + 2 + 1 = 4; ŷ3 = 4 + 0.25 (10 − 4) = 5.5.
    assert!((est.step(&y, &u).unwrap() - 5.5).abs() < 1e-12);
    est.declare_failed();
    assert!((est.step(&y, &u).unwrap() - 4.0).abs() < 1e-12);
    // Bad input is a typed error.
    assert!(matches!(est.step(&y[..3], &u), Err(DetectError::Dimension { .. })));
    assert!(matches!(est.step(&[1.0, f64::NAN, 0.0, 0.0], &u), Err(DetectError::InvalidParameter { .. })));
    assert!(matches!(SensorEstimator::new(&relation(1), 3, 0.5), Err(DetectError::InvalidParameter { .. })));
    assert!(matches!(SensorEstimator::new(&relation(1), 4, 0.5), Err(DetectError::Dimension { .. })));
    assert!(matches!(SensorEstimator::new(&relation(1), 0, 1.5), Err(DetectError::InvalidParameter { .. })));
}

/// The open-loop recursion's spectral radius by hand: none for p = 0, 0.5
/// for ω = (0.5), and 2 for ω = (2.5, −1) (roots of z² − 2.5z + 1 are 2 and 0.5).
#[test]
fn the_open_loop_spectral_radius_is_the_ar_parts_largest_root() {
    assert_eq!(SensorEstimator::new(&relation(1), 2, 0.5).unwrap().open_loop_spectral_radius().unwrap(), 0.0);
    // y1(k) − 0.5 y1(k−1) − y2(k) = 0 and y1(k) − 2.5 y1(k−1) + y1(k−2) − y2(k) = 0 over two sensors.
    let one = ParityCheck { window: Window::new(1, 2, 0), coefficients: vec![-0.5, 0.0, 1.0, -1.0], metric: 0.0 };
    let rho = SensorEstimator::new(&one, 0, 0.5).unwrap().open_loop_spectral_radius().unwrap();
    assert!((rho - 0.5).abs() < 1e-12, "{rho}");
    let two =
        ParityCheck { window: Window::new(2, 2, 0), coefficients: vec![1.0, 0.0, -2.5, 0.0, 1.0, -1.0], metric: 0.0 };
    let rho = SensorEstimator::new(&two, 0, 0.5).unwrap().open_loop_spectral_radius().unwrap();
    assert!((rho - 2.0).abs() < 1e-12, "{rho}");
}

/// Two failed sensors whose relations involve each other at the current
/// sample: the bank solves (I − M) ŷ_F = c and recovers both true outputs;
/// the healthy ones (K = 1) read their measurements.  One relation for
/// both cannot determine them: a typed error, not a guess.
#[test]
fn the_bank_recovers_two_coupled_failed_sensors() {
    let sys = four_sensor_plant();
    let u = controls(40, 1);
    let y = outputs(&sys, &u);
    let estimator = |which: usize, sensor: usize| SensorEstimator::new(&relation(which), sensor, 1.0).unwrap();
    let mut bank =
        AccommodationBank::new(vec![estimator(1, 0), estimator(2, 1), estimator(1, 2), estimator(2, 3)]).unwrap();
    for k in 0..40 {
        if k == 5 {
            bank.declare_failed(0).unwrap();
            bank.declare_failed(1).unwrap();
        }
        let mut fed = y[k].clone();
        if k >= 5 {
            fed[0] = -7.0;
            fed[1] = 9.0;
        }
        let yhat = bank.step(&fed, &u[k]).unwrap();
        for i in 0..4 {
            assert!((yhat[i] - y[k][i]).abs() < 1e-12, "k = {k}, sensor {i}: {} vs {}", yhat[i], y[k][i]);
        }
    }
    assert_eq!(bank.failed(), vec![0, 1]);
    let flags: Vec<bool> = bank.estimators().iter().map(SensorEstimator::is_failed).collect();
    assert_eq!(flags, [true, true, false, false]);
    let mut same =
        AccommodationBank::new(vec![estimator(1, 0), estimator(1, 1), estimator(1, 2), estimator(2, 3)]).unwrap();
    same.declare_failed(0).unwrap();
    same.declare_failed(1).unwrap();
    assert!(matches!(same.step(&y[3], &u[3]), Err(DetectError::System(fdcert_linsys::LinsysError::IllPosed { .. }))));
    // A bank needs estimator i for sensor i, one per sensor.
    assert!(AccommodationBank::new(vec![estimator(1, 2), estimator(2, 1), estimator(1, 0), estimator(2, 3)]).is_err());
    assert!(AccommodationBank::new(vec![estimator(1, 0)]).is_err());
    assert!(AccommodationBank::new(Vec::new()).is_err());
    assert!(bank.declare_failed(4).is_err());
}

/// A robust AR predictor of an exact model (cost 0, eq. (B-12)) makes a
/// bank whose estimates stay exact after a sensor fails: the failed one
/// open loop, the others fed its estimate in place of its garbage.
#[test]
fn the_ar_predictor_bank_tracks_an_autonomous_plant() {
    let sys = StateSpace::new(
        mat![[0.9, 0.2], [-0.3, 0.8]].as_ref(),
        Mat::zeros(2, 0).as_ref(),
        mat![[1.0, 0.0], [0.5, 1.0], [0.0, 1.0]].as_ref(),
        Mat::zeros(3, 0).as_ref(),
        0.01,
    )
    .unwrap();
    let predictor = robust_ar_predictor(&Ensemble::uniform(vec![sys.clone()]).unwrap(), 2).unwrap();
    assert!(predictor.cost < 1e-20, "exact model: {}", predictor.cost);
    let estimators = (0..3).map(|i| SensorEstimator::from_ar_predictor(&predictor, i, 1.0).unwrap()).collect();
    let mut bank = AccommodationBank::new(estimators).unwrap();
    // From x0 = (1, −1): y(k) = C A^k x0.
    let (mut x, mut worst) = ([1.0, -1.0], 0.0_f64);
    for k in 0..50 {
        let y = [x[0], 0.5 * x[0] + x[1], x[1]];
        if k == 8 {
            bank.declare_failed(1).unwrap();
        }
        let fed = if k >= 8 { [y[0], 1e6, y[2]] } else { y };
        let yhat = bank.step(&fed, &[]).unwrap();
        worst = worst.max((0..3).map(|i| (yhat[i] - y[i]).abs()).fold(0.0, f64::max));
        x = [0.9 * x[0] + 0.2 * x[1], -0.3 * x[0] + 0.8 * x[1]];
    }
    assert!(worst < 1e-9, "largest error {worst}");
    let wrong = fdcert_parity::ArPredictor { phi: Mat::zeros(3, 5), ..predictor.clone() };
    assert!(SensorEstimator::from_ar_predictor(&wrong, 0, 1.0).is_err());
    assert!(SensorEstimator::from_ar_predictor(&predictor, 3, 1.0).is_err());
}

/// The robust MISO ARMA model (Table 5-8) of an exact model predicts its
/// sensor from its own past and the controls alone: open loop from the
/// start, it equals the true output.
#[test]
fn a_miso_arma_estimator_runs_on_the_controls_alone() {
    let sys = four_sensor_plant();
    let model = miso_arma(&Ensemble::uniform(vec![sys.clone()]).unwrap(), 3, 2).unwrap();
    assert!(model.metric.abs() < 1e-12, "exact model: {}", model.metric);
    let mut est = SensorEstimator::from_arma(&model, 4, 0.0).unwrap();
    est.declare_failed();
    let u = controls(60, 1);
    let y = outputs(&sys, &u);
    for k in 0..60 {
        let yhat = est.step(&[0.0; 4], &u[k]).unwrap();
        assert!((yhat - y[k][3]).abs() < 1e-9, "k = {k}: {yhat} vs {}", y[k][3]);
    }
    assert!(SensorEstimator::from_arma(&model, 3, 0.0).is_err());
}

/// SIMULATE with the two-level logic and the bank: a bias of 5 on sensor 1
/// from sample 5 fires the trigger at once (v = 5, s = 25 > 9); the SPRT
/// (signature 5 against 0, unit variance) adds 12.5 per sample and passes
/// 30 at sample 7, where sensor 1 is isolated.  With K = 0.5 the estimate
/// of sensor 1 is off by K·5 = 2.5 at samples 5 and 6 and exact from 7 on;
/// every other sensor's relation uses y1, so each is off by the same until
/// the isolation substitutes ŷ1 for the biased y1.
#[test]
fn simulate_switches_the_bank_at_the_isolation() {
    let sys = four_sensor_plant();
    let sim = Simulation {
        truth: sys.clone(),
        input: InputModel::White { variances: vec![1.0] },
        sensor_noise: vec![0.0; 4],
        failures: vec![BiasFailure { time: 0.05, sensor: 0, size: 5.0 }],
        duration: 0.2,
        seed: 11,
    };
    let trace = simulate(&sim, &[relation(1)], None).unwrap();
    let one = mat![[1.0]];
    let trigger = WssrTrigger::new(vec![0], one.as_ref(), 0.0, 9.0).unwrap();
    let sprt = Sprt::new(vec![0], &[5.0], &[0.0], one.as_ref(), (30.0, -30.0)).unwrap();
    let mut logic = TwoLevel::new(vec![trigger], vec![PairTest { first: 1, second: 0, sprt }], 1).unwrap();
    let estimator = |which: usize, sensor: usize| SensorEstimator::new(&relation(which), sensor, 0.5).unwrap();
    let mut bank =
        AccommodationBank::new(vec![estimator(1, 0), estimator(2, 1), estimator(1, 2), estimator(2, 3)]).unwrap();
    let run = run_fdi(&trace, &mut logic, Some(&mut bank)).unwrap();
    assert_eq!(
        run.events,
        vec![FdiEvent::Triggered { step: 5, trigger: 0 }, FdiEvent::Isolated { step: 7, sensor: 1 }]
    );
    assert_eq!(run.isolation(), Some((0, 7)));
    assert_eq!(run.trigger_statistics.len(), trace.time.len());
    let errors = run.estimate_errors(&trace).unwrap();
    for (k, e) in errors.iter().enumerate() {
        let lag = if (5..7).contains(&k) { 2.5 } else { 0.0 };
        for (i, ei) in e.iter().enumerate() {
            assert!((ei - lag).abs() < 1e-9, "k = {k}, sensor {}: error {ei} not {lag}", i + 1);
        }
    }
    // The measurement of sensor 1 keeps its bias; the truth is the trace's.
    assert!((trace.outputs[10][0] - trace.true_outputs[10][0] - 5.0).abs() < 1e-12);
    // Without a bank: the same decisions, no estimates.
    let mut again = TwoLevel::new(
        vec![WssrTrigger::new(vec![0], one.as_ref(), 0.0, 9.0).unwrap()],
        vec![PairTest {
            first: 1,
            second: 0,
            sprt: Sprt::new(vec![0], &[5.0], &[0.0], one.as_ref(), (30.0, -30.0)).unwrap(),
        }],
        1,
    )
    .unwrap();
    let bare = run_fdi(&trace, &mut again, None).unwrap();
    assert_eq!(bare.events, run.events);
    assert!(bare.estimates.is_empty() && bare.estimate_errors(&trace).unwrap().is_empty());
    assert_eq!(FdiRun::default().isolation(), None);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// On random plants (two states, one control, three sensors) the most
    /// y3(k)-weighted exact order-1 relation's open-loop estimate equals the
    /// true y3 after the sensor fails, to 1e-8 of the signal's size.
    #[test]
    fn open_loop_estimates_of_random_exact_plants_are_exact(
        a in proptest::collection::vec(-0.6..0.6f64, 4),
        b in proptest::collection::vec(-1.0..1.0f64, 2),
        c in proptest::collection::vec(-1.0..1.0f64, 6),
        d in proptest::collection::vec(-1.0..1.0f64, 3),
        blend in 0.0..1.0f64,
    ) {
        let sys = StateSpace::new(
            Mat::from_fn(2, 2, |i, j| a[2 * i + j]).as_ref(),
            Mat::from_fn(2, 1, |i, _| b[i]).as_ref(),
            Mat::from_fn(3, 2, |i, j| c[2 * i + j]).as_ref(),
            Mat::from_fn(3, 1, |i, _| d[i]).as_ref(),
            0.1,
        )
        .unwrap();
        let check = relation_for(&sys, 1, 2);
        let lead = check.coefficients[check.window.output_index(1, 2)];
        prop_assume!(lead.abs() > 0.1);
        let u = controls(40, 1);
        let y = outputs(&sys, &u);
        let scale = y.iter().flatten().fold(1.0_f64, |m, v| m.max(v.abs()));
        let mut est = SensorEstimator::new(&check, 2, 1.0).unwrap();
        for k in 0..40 {
            if k == 3 {
                est.declare_failed();
            }
            let fed = if k >= 3 { vec![y[k][0], y[k][1], blend * 1e3] } else { y[k].clone() };
            let yhat = est.step(&fed, &u[k]).unwrap();
            prop_assert!((yhat - y[k][2]).abs() <= 1e-8 * scale, "k = {}: {} vs {}", k, yhat, y[k][2]);
        }
    }
}
