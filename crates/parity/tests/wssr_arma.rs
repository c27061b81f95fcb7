//! WSSR moments against Monte Carlo (and the printed eq. (5-38) against both),
//! and the robust ARMA / AR models on exact cases and on an ensemble where
//! no relation is exact.

mod common;

use common::f100_nominal;
use fdcert_linsys::faer::{Mat, mat};
use fdcert_linsys::{StateSpace, dlyap};
use fdcert_parity::*;
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};

/// A correlated residual with a mean: e(k+1) = Φ e(k) + w, v = m + e.  40 000
/// independent windows of N = 15 started in the stationary law.  Mean and
/// variance must lie within 4.5 standard errors (false failure < 1e-5); the
/// printed formula (5-38), evaluated with the same inputs, must not.
#[test]
fn wssr_moments_match_monte_carlo_and_the_printed_variance_does_not() {
    let phi = mat![[0.8, 0.1], [-0.2, 0.6]];
    let q = mat![[1.0, 0.3], [0.3, 0.5]];
    let c0 = dlyap(phi.as_ref(), q.as_ref()).unwrap();
    let n = 15;
    let mut lags = vec![c0.clone()];
    for _ in 1..n {
        let next = &phi * lags.last().unwrap();
        lags.push(next);
    }
    let mean = [0.7, -0.4];
    let w_inv = mat![[1.5, 0.2], [0.2, 0.8]];
    let analytic = wssr_moments(&lags, &mean, w_inv.as_ref(), n).unwrap();

    let chol = |m: &Mat<f64>| {
        let l11 = m[(0, 0)].sqrt();
        let l21 = m[(1, 0)] / l11;
        [l11, l21, (m[(1, 1)] - l21 * l21).sqrt()]
    };
    let (lc, lq) = (chol(&c0), chol(&q));
    let mut rng = ChaCha20Rng::seed_from_u64(0x5eed_0538);
    let mut draw = |l: &[f64; 3]| {
        let (z1, z2): (f64, f64) = (StandardNormal.sample(&mut rng), StandardNormal.sample(&mut rng));
        [l[0] * z1, l[1] * z1 + l[2] * z2]
    };
    let samples = 40_000;
    let mut values = Vec::with_capacity(samples);
    for _ in 0..samples {
        let mut e = draw(&lc);
        let mut s = 0.0;
        for _ in 0..n {
            let v = [mean[0] + e[0], mean[1] + e[1]];
            s += v[0] * (w_inv[(0, 0)] * v[0] + w_inv[(0, 1)] * v[1])
                + v[1] * (w_inv[(1, 0)] * v[0] + w_inv[(1, 1)] * v[1]);
            let w = draw(&lq);
            e = [phi[(0, 0)] * e[0] + phi[(0, 1)] * e[1] + w[0], phi[(1, 0)] * e[0] + phi[(1, 1)] * e[1] + w[1]];
        }
        values.push(s);
    }
    let m = values.iter().sum::<f64>() / samples as f64;
    let var = values.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (samples - 1) as f64;
    let m4 = values.iter().map(|x| (x - m).powi(4)).sum::<f64>() / samples as f64;
    let (se_mean, se_var) = ((var / samples as f64).sqrt(), ((m4 - var * var) / samples as f64).sqrt());
    eprintln!(
        "WSSR mean {m:.4} ± {se_mean:.4} vs {:.4}; variance {var:.3} ± {se_var:.3} vs {:.3}",
        analytic.mean, analytic.variance
    );
    assert!((m - analytic.mean).abs() <= 4.5 * se_mean);
    assert!((var - analytic.variance).abs() <= 4.5 * se_var);
    // Eq. (5-38) as printed: Σ_k Σ_j {2 tr[W⁻¹C^{j−k}W⁻¹C^{k−j}] + tr[W⁻¹C^{j−k}] tr[W⁻¹C^{k−j}] − tr²[W⁻¹C⁰]}.
    let lag = |d: isize| if d >= 0 { lags[d as usize].clone() } else { lags[(-d) as usize].transpose().to_owned() };
    let tr = |x: &Mat<f64>| x[(0, 0)] + x[(1, 1)];
    let mut printed = 0.0;
    for k in 0..n as isize {
        for j in 0..n as isize {
            let (a, b) = (&w_inv * lag(j - k), &w_inv * lag(k - j));
            printed += 2.0 * tr(&(&a * &b)) + tr(&a) * tr(&b) - tr(&(&w_inv * &lags[0])).powi(2);
        }
    }
    eprintln!("printed (5-38): {printed:.3}");
    assert!((var - printed).abs() > 10.0 * se_var, "the printed variance {printed} is not distinguishable");
}

#[test]
fn wssr_moments_of_white_residuals_are_the_chi_square_ones() {
    // v ~ N(0, I_t) white, W = I: d ~ χ²(N t): mean N t, variance 2 N t.
    let lags: Vec<Mat<f64>> =
        (0..4).map(|i| if i == 0 { Mat::<f64>::identity(3, 3) } else { Mat::zeros(3, 3) }).collect();
    let m = wssr_moments(&lags, &[0.0; 3], Mat::<f64>::identity(3, 3).as_ref(), 4).unwrap();
    assert_eq!((m.mean, m.variance), (12.0, 24.0));
    assert!(wssr_moments(&lags, &[0.0; 3], Mat::<f64>::identity(3, 3).as_ref(), 5).is_err());
}

#[test]
fn a_known_model_has_an_exact_arma_relation_and_ar_predictor() {
    // p >= n: every sensor of the nominal F-100 obeys an exact ARMA relation of order 4.
    let nominal = f100_nominal();
    let ensemble = Ensemble::uniform(vec![nominal.clone()]).unwrap();
    for sensor in 0..5 {
        let arma = miso_arma(&ensemble, sensor, 4).unwrap();
        assert!(arma.metric.abs() < 1e-12, "sensor {sensor}: metric {}", arma.metric);
        assert_eq!((arma.ar.len(), arma.ma.nrows(), arma.ma.ncols()), (5, 5, 5));
    }
    // The autonomous part x⁺ = A x, y = C x: an exact AR predictor of order 1 needs
    // y(k) = φ y(k−1), possible here as C has full column rank.
    let auto =
        StateSpace::new(nominal.a(), Mat::zeros(4, 0).as_ref(), nominal.c(), Mat::zeros(5, 0).as_ref(), 0.02).unwrap();
    let ar = robust_ar_predictor(&Ensemble::uniform(vec![auto]).unwrap(), 1).unwrap();
    assert!(ar.cost < 1e-20, "cost {}", ar.cost);
    assert_eq!(ar.rank, 4);
    assert!(miso_arma(&ensemble, 5, 1).is_err());
    assert!(robust_ar_predictor(&ensemble, 0).is_err());
}

/// Two F-100 models that differ (A scaled by 0.97, C by 1.05): no ARMA
/// relation is exact for both, so the robust one has a non-zero metric.
fn two_model_ensemble() -> (Ensemble, Vec<StateSpace>) {
    let nominal = f100_nominal();
    let a = Mat::from_fn(4, 4, |i, j| 0.97 * nominal.a()[(i, j)]);
    let c = Mat::from_fn(5, 4, |i, j| 1.05 * nominal.c()[(i, j)]);
    let other = StateSpace::new(a.as_ref(), nominal.b(), c.as_ref(), nominal.d(), nominal.dt()).unwrap();
    let models = vec![nominal, other];
    (Ensemble::uniform(models.clone()).unwrap(), models)
}

/// The robust ARMA model's metric is E[r²] of its residual over the
/// ensemble when the initial state and the window's controls are N(0, I):
/// checked by simulating the state-space models (20 000 windows per model,
/// within 4.5 standard errors), and it is no larger than the metric of the
/// nominal model's own exact relation on the same ensemble.
#[test]
fn the_robust_arma_metric_is_the_mean_square_residual_of_simulated_windows() {
    let (ensemble, models) = two_model_ensemble();
    let order = 3;
    let mut rng = ChaCha20Rng::seed_from_u64(5_113);
    for sensor in [0, 3] {
        let arma = miso_arma(&ensemble, sensor, order).unwrap();
        assert!(arma.metric > 1e-8, "sensor {sensor}: metric {}", arma.metric);
        let draws = 20_000;
        let mut squares = Vec::with_capacity(2 * draws);
        for model in &models {
            let (a, b, c, d) = (model.a(), model.b(), model.c(), model.d());
            for _ in 0..draws {
                let mut x: Vec<f64> = (0..4).map(|_| StandardNormal.sample(&mut rng)).collect();
                let mut r = 0.0;
                for row in 0..=order {
                    let u: Vec<f64> = (0..5).map(|_| StandardNormal.sample(&mut rng)).collect();
                    let y = (0..4).map(|j| c[(sensor, j)] * x[j]).sum::<f64>()
                        + (0..5).map(|j| d[(sensor, j)] * u[j]).sum::<f64>();
                    r += arma.ar[row] * y + (0..5).map(|j| arma.ma[(row, j)] * u[j]).sum::<f64>();
                    x = (0..4)
                        .map(|i| {
                            (0..4).map(|j| a[(i, j)] * x[j]).sum::<f64>()
                                + (0..5).map(|j| b[(i, j)] * u[j]).sum::<f64>()
                        })
                        .collect();
                }
                squares.push(r * r);
            }
        }
        let n = squares.len() as f64;
        let mean = squares.iter().sum::<f64>() / n;
        let se = (squares.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / (n - 1.0) / n).sqrt();
        assert!(
            (mean - arma.metric).abs() <= 4.5 * se,
            "sensor {sensor}: E[r²] = {mean:e} ± {se:e}, metric {:e}",
            arma.metric
        );
        // The nominal model's exact relation is a competitor: its metric on the ensemble is no smaller.
        let exact = miso_arma(&Ensemble::uniform(vec![models[0].clone()]).unwrap(), sensor, order).unwrap();
        let window = Window::new(order, 1, 5);
        let mut w = vec![0.0; window.len()];
        for row in 0..=order {
            w[window.output_index(row, 0)] = exact.ar[row];
            for j in 0..5 {
                w[window.control_index(row, j)] = exact.ma[(row, j)];
            }
        }
        let competitor: f64 = models
            .iter()
            .map(|m| {
                let single = StateSpace::new(
                    m.a(),
                    m.b(),
                    Mat::from_fn(1, 4, |_, j| m.c()[(sensor, j)]).as_ref(),
                    Mat::from_fn(1, 5, |_, j| m.d()[(sensor, j)]).as_ref(),
                    m.dt(),
                )
                .unwrap();
                let mbar = augmented_window_matrix(&single, order).unwrap();
                (0..mbar.ncols())
                    .map(|col| (0..w.len()).map(|i| w[i] * mbar[(i, col)]).sum::<f64>().powi(2))
                    .sum::<f64>()
                    / 2.0
            })
            .sum();
        assert!(arma.metric <= competitor * (1.0 + 1e-12), "sensor {sensor}: {:e} > {competitor:e}", arma.metric);
    }
}

/// The robust AR predictor on two differing models: Φ satisfies the normal
/// equations E[(C A − Φ C) Cᵀ] = 0 (p = 1: M = C, formed here; at p = 2 the
/// 50 coefficients fit both models exactly),
/// its reported cost is E‖C A^p − Φ M‖²_F, and every random perturbation of
/// Φ costs more.
#[test]
fn the_robust_ar_predictor_solves_its_least_squares_problem() {
    let (_, models) = two_model_ensemble();
    let order = 1;
    let auto: Vec<StateSpace> = models
        .iter()
        .map(|m| StateSpace::new(m.a(), Mat::zeros(4, 0).as_ref(), m.c(), Mat::zeros(5, 0).as_ref(), m.dt()).unwrap())
        .collect();
    let ar = robust_ar_predictor(&Ensemble::uniform(auto.clone()).unwrap(), order).unwrap();
    let pieces = |m: &StateSpace| (m.c().to_owned(), m.c() * m.a());
    let cost_of = |phi: &Mat<f64>| {
        auto.iter()
            .map(|m| {
                let (mm, target) = pieces(m);
                let e = &target - phi * &mm;
                (0..5).flat_map(|i| (0..4).map(move |j| (i, j))).map(|(i, j)| e[(i, j)].powi(2)).sum::<f64>() / 2.0
            })
            .sum::<f64>()
    };
    let cost = cost_of(&ar.phi);
    assert!(cost > 1e-10 && (ar.cost / cost - 1.0).abs() < 1e-10, "reported {:e}, direct {cost:e}", ar.cost);
    let mut gradient = Mat::<f64>::zeros(5, 5);
    for m in &auto {
        let (mm, target) = pieces(m);
        gradient += (&target - &ar.phi * &mm) * mm.transpose();
    }
    let scale = ar.phi.norm_l2() * 10.0;
    assert!(gradient.norm_l2() < 1e-9 * scale, "normal equations off by {:e}", gradient.norm_l2());
    let mut rng = ChaCha20Rng::seed_from_u64(77);
    for _ in 0..20 {
        let step =
            Mat::from_fn(5, 5, |_, _| 1e-3 * <StandardNormal as Distribution<f64>>::sample(&StandardNormal, &mut rng));
        assert!(cost_of(&(&ar.phi + &step)) > cost);
    }
}
