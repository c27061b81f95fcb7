//! WSSR moments against Monte Carlo (and the printed eq. (5-38) against both),
//! and the robust ARMA / AR models on exact cases.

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
