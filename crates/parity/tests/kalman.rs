//! The Kalman-filter evaluation against the independent numpy implementation
//! of testdata/gen/kalman.py (Table 5-2's gain, the committed ensemble), and
//! the analytic steady-state residual statistics against a Monte Carlo run of
//! the filter on a perturbed truth model.

mod common;

use common::{f100_nominal, mat, model, rel_max_diff, vec_f64};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::faer::linalg::solvers::Solve;
use fdcert_parity::*;
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};

const TOL: f64 = 1e-10;

fn reference() -> serde_json::Value {
    serde_json::from_str(include_str!("../../../testdata/seed003/kalman_reference.json")).unwrap()
}

fn setup() -> (KalmanFilter, Ensemble, Noise, Vec<f64>, serde_json::Value) {
    let r = reference();
    let filter = KalmanFilter::new(&f100_nominal(), mat(&r["gain"]).as_ref()).unwrap();
    let parity: serde_json::Value =
        serde_json::from_str(include_str!("../../../testdata/seed003/parity_reference.json")).unwrap();
    let ensemble = Ensemble::uniform(parity["models"].as_array().unwrap().iter().map(model).collect()).unwrap();
    let noise = Noise::diagonal(&vec_f64(&r["q"]), &vec_f64(&r["r"])).unwrap();
    let bfm = vec_f64(&r["bfm"]);
    (filter, ensemble, noise, bfm, r)
}

#[test]
fn residual_statistics_of_one_model() {
    let (filter, ensemble, noise, bfm, r) = setup();
    let mut bias = vec![0.0; 5];
    bias[0] = bfm[0];
    let stats = residual_statistics(&filter, &ensemble.models()[0], &noise, &bias, None, 3).unwrap();
    let want = &r["model0_sensor1"];
    for (a, b) in stats.mean.iter().zip(vec_f64(&want["mean"])) {
        assert!((a - b).abs() <= TOL * b.abs().max(1e-3), "mean {a} vs {b}");
    }
    for (i, (got, w)) in stats.lag_covariances.iter().zip(want["lags"].as_array().unwrap()).enumerate() {
        let d = rel_max_diff(got, &mat(w));
        eprintln!("lag {i}: {d:.1e}");
        assert!(d < TOL, "lag {i}: {d:e}");
    }
}

#[test]
fn kfres_tables_ensemble_and_nominal() {
    let (filter, ensemble, noise, bfm, r) = setup();
    let table = kalman_separability(&filter, &ensemble, &noise, &bfm, None).unwrap();
    let d = rel_max_diff(&table.distance, &mat(&r["ensemble_table"]["b"]));
    eprintln!("ensemble B table {d:.1e}");
    assert!(d < TOL);
    let nominal = Ensemble::uniform(vec![f100_nominal()]).unwrap();
    let table = kalman_separability(&filter, &nominal, &noise, &bfm, None).unwrap();
    let d = rel_max_diff(&table.distance, &mat(&r["nominal_table"]["b"]));
    eprintln!("nominal B table {d:.1e}");
    assert!(d < TOL);
}

#[test]
fn riccati_gain_matches_scipy() {
    let (_, _, noise, _, r) = setup();
    let sys = f100_nominal();
    let g = Mat::from_fn(4, 1, |i, _| sys.b()[(i, 0)]);
    let q = Mat::from_fn(1, 1, |_, _| noise.q()[(0, 0)]);
    let (filter, solution) = KalmanFilter::design(&sys, g.as_ref(), q.as_ref(), noise.r()).unwrap();
    let d = rel_max_diff(&filter.gain().to_owned(), &mat(&r["riccati_gain"]));
    eprintln!("Riccati gain {d:.1e}, Riccati residual {:.1e}", solution.residual);
    assert!(d < 1e-9 && solution.residual < 1e-12);
}

#[test]
fn bad_gain_and_bias_are_typed_errors() {
    let sys = f100_nominal();
    assert!(matches!(KalmanFilter::new(&sys, Mat::<f64>::zeros(4, 4).as_ref()), Err(ParityError::Dimension { .. })));
    // A gain that destabilises A(I − K C).
    let big = Mat::from_fn(4, 5, |i, j| if i == j { -60.0 } else { 0.0 });
    assert!(KalmanFilter::new(&sys, big.as_ref()).is_err());
    let (filter, ensemble, noise, _, _) = setup();
    assert!(residual_statistics(&filter, &ensemble.models()[0], &noise, &[0.0; 4], None, 0).is_err());
}

/// Simulates the truth model and the nominal filter (x̄(k) = A x̂(k−1) + B u(k−1),
/// v = y − C x̄ − D u, x̂ = x̄ + K v) and compares the sample mean and lag-0
/// covariance of v with the analytic steady state.  Batch means over 80 batches
/// of 5 000 steps (the residuals decorrelate within a few hundred steps); each
/// entry must lie within 4.5 standard errors: a false failure has probability
/// below 1e-4 over the 20 + 15 entries compared.
#[test]
fn monte_carlo_residual_mean_and_covariance() {
    let (filter, ensemble, noise, bfm, _) = setup();
    let truth = &ensemble.models()[2];
    let mut bias = vec![0.0; 5];
    bias[1] = 2.0 * bfm[1];
    let stats = residual_statistics(&filter, truth, &noise, &bias, None, 0).unwrap();
    let (batches, per) = (80usize, 5_000usize);
    let v = simulated_residuals(&filter, truth, &noise, &bias, batches * per, 0x5eed_0008);
    for i in 0..5 {
        let mean = v.chunks(per).map(|b| b.iter().map(|v| v[i]).sum::<f64>() / per as f64).collect();
        check_batches(mean, stats.mean[i], format!("mean {i}"));
        for j in i..5 {
            let centred = |v: &Vec<f64>| (v[i] - stats.mean[i]) * (v[j] - stats.mean[j]);
            let cov = v.chunks(per).map(|b| b.iter().map(centred).sum::<f64>() / per as f64).collect();
            check_batches(cov, stats.lag_covariances[0][(i, j)], format!("cov {i},{j}"));
        }
    }
}

/// The mean of batch estimates `values` lies within 4.5 standard errors of `want`.
fn check_batches(values: Vec<f64>, want: f64, what: String) {
    let m = values.iter().sum::<f64>() / values.len() as f64;
    let var = values.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (values.len() - 1) as f64;
    let se = (var / values.len() as f64).sqrt();
    assert!((m - want).abs() <= 4.5 * se, "{what}: Monte Carlo {m:e} ± {se:e} vs analytic {want:e}");
}

/// The filter's residuals v(k) on `truth` with white controls and sensor noise
/// and a sensor bias, simulated step by step after 2000 steps of burn-in.
fn simulated_residuals(
    filter: &KalmanFilter,
    truth: &fdcert_linsys::StateSpace,
    noise: &Noise,
    bias: &[f64],
    steps: usize,
    seed: u64,
) -> Vec<Vec<f64>> {
    let nom = filter.nominal();
    let (a, b, c, d) = (truth.a(), truth.b(), truth.c(), truth.d());
    let (a0, b0, c0, d0, k) = (nom.a(), nom.b(), nom.c(), nom.d(), filter.gain());
    let qs: Vec<f64> = (0..5).map(|i| noise.q()[(i, i)].sqrt()).collect();
    let rs: Vec<f64> = (0..5).map(|i| noise.r()[(i, i)].sqrt()).collect();
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    let mut x = vec![0.0; 4];
    let mut u_prev = vec![0.0; 5];
    let mut xhat = vec![0.0; 4];
    let mut out = Vec::with_capacity(steps);
    for step in 0..(2_000 + steps) {
        let mut normal = || -> f64 { StandardNormal.sample(&mut rng) };
        let u: Vec<f64> = qs.iter().map(|s| s * normal()).collect();
        let n: Vec<f64> = rs.iter().map(|s| s * normal()).collect();
        // x̄(k) = A0 x̂(k−1) + B0 u(k−1).
        let xbar: Vec<f64> = (0..4)
            .map(|i| {
                (0..4).map(|j| a0[(i, j)] * xhat[j]).sum::<f64>() + (0..5).map(|j| b0[(i, j)] * u_prev[j]).sum::<f64>()
            })
            .collect();
        let y: Vec<f64> = (0..5)
            .map(|i| {
                (0..4).map(|j| c[(i, j)] * x[j]).sum::<f64>()
                    + (0..5).map(|j| d[(i, j)] * u[j]).sum::<f64>()
                    + n[i]
                    + bias[i]
            })
            .collect();
        let v: Vec<f64> = (0..5)
            .map(|i| {
                y[i] - (0..4).map(|j| c0[(i, j)] * xbar[j]).sum::<f64>()
                    - (0..5).map(|j| d0[(i, j)] * u[j]).sum::<f64>()
            })
            .collect();
        xhat = (0..4).map(|i| xbar[i] + (0..5).map(|j| k[(i, j)] * v[j]).sum::<f64>()).collect();
        x = (0..4)
            .map(|i| (0..4).map(|j| a[(i, j)] * x[j]).sum::<f64>() + (0..5).map(|j| b[(i, j)] * u[j]).sum::<f64>())
            .collect();
        u_prev = u;
        if step >= 2_000 {
            out.push(v);
        }
    }
    out
}

/// Sec. 5.2.4: the WSSR statistic of the simulated residuals, over windows
/// of N = 3 samples weighted by the nominal residual covariance, has the mean
/// and variance `wssr_separability` gives the hypothesis (a one-model
/// ensemble: the truth model), within 4.5 standard errors of 80 batches.
#[test]
fn wssr_moments_of_the_simulated_filter() {
    let (filter, ensemble, noise, bfm, _) = setup();
    let truth = ensemble.models()[2].clone();
    let one = Ensemble::uniform(vec![truth.clone()]).unwrap();
    let window = 3;
    let table = wssr_separability(&filter, &one, &noise, &bfm, None, window, None).unwrap();
    // Hypothesis +2: sensor 2 biased by its design size.
    let h = table.hypotheses.iter().position(|&h| h == 2).unwrap();
    let (want_mean, want_var) = (table.densities[h].mean()[0], table.densities[h].covariance()[(0, 0)]);
    let mut bias = vec![0.0; 5];
    bias[1] = bfm[1];
    let nominal = residual_statistics(&filter, filter.nominal(), &noise, &[0.0; 5], None, 0).unwrap();
    let l = fdcert_linsys::faer::Mat::<f64>::identity(5, 5);
    let w_inv = nominal.lag_covariances[0].partial_piv_lu().solve(&l);
    let (batches, per) = (80usize, 1_500usize);
    let v = simulated_residuals(&filter, &truth, &noise, &bias, batches * per * window, 0x5eed_0009);
    let d: Vec<f64> = v
        .chunks(window)
        .map(|w| {
            w.iter()
                .map(|v| (0..5).map(|i| (0..5).map(|j| v[i] * w_inv[(i, j)] * v[j]).sum::<f64>()).sum::<f64>())
                .sum()
        })
        .collect();
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    let batch_mean: Vec<f64> = d.chunks(per).map(mean).collect();
    check_batches(batch_mean, want_mean, "WSSR mean".into());
    let m = mean(&d);
    let batch_var: Vec<f64> =
        d.chunks(per).map(|b| b.iter().map(|x| (x - m).powi(2)).sum::<f64>() / per as f64).collect();
    check_batches(batch_var, want_var, "WSSR variance".into());
    // The failure raises the statistic above the no-failure hypothesis.
    let h0 = table.hypotheses.iter().position(|&h| h == 0).unwrap();
    assert!(want_mean > table.densities[h0].mean()[0]);
}

/// The WSSR window sizes the lag covariances held per model: a window above
/// MAX_WSSR_WINDOW is refused before any is computed (1e9 was an allocation
/// failure, usize::MAX a loop without end).
#[test]
fn wssr_windows_beyond_the_maximum_are_refused() {
    use fdcert_parity::{MAX_WSSR_WINDOW, ParityError};
    let (filter, ensemble, noise, bfm, _) = setup();
    for window in [0, MAX_WSSR_WINDOW + 1, 1_000_000_000, usize::MAX] {
        let e = wssr_separability(&filter, &ensemble, &noise, &bfm, None, window, None).unwrap_err();
        assert!(matches!(e, ParityError::InvalidParameter { name: "WSSR window N", .. }), "{window}: {e}");
        assert!(e.to_string().contains("1..=100000"), "{e}");
    }
}

/// Eq. (C-17): each entry of a base-point error is N(0, (Pe/100 · x)²). Over 20000
/// draws the sample mean of every entry lies within 4.5 standard errors of 0 and
/// the sample standard deviation within 4.5 of its standard errors
/// (σ/√(2(n−1))) of Pe/100·|x|; zero entries stay zero; the draws are the seed's.
#[test]
fn base_point_errors_have_the_printed_spread() {
    use fdcert_parity::BasePointError;
    let (state, control, output) = (vec![2.0, -0.5, 0.0], vec![10.0], vec![1.0, 3.0]);
    let n = 20_000;
    let draws = BasePointError::draw(&state, &control, &output, 2.0, n, 42).unwrap();
    assert_eq!(draws.len(), n);
    let columns: Vec<(f64, Vec<f64>)> = state
        .iter()
        .enumerate()
        .map(|(i, &x)| (x, draws.iter().map(|d| d.state[i]).collect()))
        .chain(std::iter::once((control[0], draws.iter().map(|d| d.control[0]).collect())))
        .chain(output.iter().enumerate().map(|(i, &x)| (x, draws.iter().map(|d| d.output[i]).collect())))
        .collect();
    for (x, v) in &columns {
        let sigma = 0.02 * x.abs();
        if sigma == 0.0 {
            assert!(v.iter().all(|&e| e == 0.0));
            continue;
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = (v.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        assert!(mean.abs() <= 4.5 * sigma / (n as f64).sqrt(), "x = {x}: mean {mean}");
        assert!((sd - sigma).abs() <= 4.5 * sigma / (2.0 * (n - 1) as f64).sqrt(), "x = {x}: sd {sd} vs {sigma}");
    }
    let again = BasePointError::draw(&state, &control, &output, 2.0, 3, 42).unwrap();
    assert_eq!(again[..], draws[..3]);
    assert!(
        BasePointError::draw(&state, &control, &output, 0.0, 2, 1)
            .unwrap()
            .iter()
            .all(|d| d.state.iter().all(|&e| e == 0.0))
    );
    assert!(BasePointError::draw(&state, &control, &output, -1.0, 2, 1).is_err());
    assert!(BasePointError::draw(&state, &control, &output, f64::NAN, 2, 1).is_err());
}

/// The observed evaluation reports every truth model once, in order, and
/// gives the same table bit for bit.
#[test]
fn the_observed_kfres_reports_every_model_and_changes_nothing() {
    let (filter, ensemble, noise, bfm, _) = setup();
    let seen = std::cell::RefCell::new(Vec::new());
    let report = |done: usize, total: usize| seen.borrow_mut().push((done, total));
    let observed = kalman_separability_observed(&filter, &ensemble, &noise, &bfm, None, Some(&report)).unwrap();
    let plain = kalman_separability(&filter, &ensemble, &noise, &bfm, None).unwrap();
    assert_eq!(observed.distance, plain.distance);
    let l = ensemble.models().len();
    assert_eq!(*seen.borrow(), (1..=l).map(|i| (i, l)).collect::<Vec<_>>());
}
