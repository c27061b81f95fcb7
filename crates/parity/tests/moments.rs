//! The Gaussian algebra behind the moment-matched hypotheses (eqs. (4-17) …
//! (4-20), (5-4)), the signal lag covariances of eq. (C-6), and the small
//! pieces of windows, ensembles and filters, each against a computation by
//! hand or by another route.

use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::{Mat, mat};
use fdcert_parity::*;

#[test]
fn a_mixture_matches_its_first_two_moments() {
    // 0.25 N(0, 1) + 0.75 N(2, 4): mean 1.5, variance 0.25·1 + 0.75·(4 + 4) − 1.5² = 4.
    let g = Gaussian::moment_match(&[
        (0.25, Gaussian::new(vec![0.0], mat![[1.0]].as_ref()).unwrap()),
        (0.75, Gaussian::new(vec![2.0], mat![[4.0]].as_ref()).unwrap()),
    ])
    .unwrap();
    assert!((g.mean()[0] - 1.5).abs() < 1e-15 && (g.covariance()[(0, 0)] - 4.0).abs() < 1e-14);
    assert!(Gaussian::moment_match(&[]).is_err());
}

#[test]
fn a_linear_map_carries_the_mean_and_the_covariance() {
    // W = [1 2], x ~ N([1, −1], [[2, 0.5], [0.5, 1]]): mean −1, variance 2 + 2·2·0.5 + 4·1 = 8.
    let x = Gaussian::new(vec![1.0, -1.0], mat![[2.0, 0.5], [0.5, 1.0]].as_ref()).unwrap();
    assert_eq!(x.dim(), 2);
    let y = x.transformed(mat![[1.0, 2.0]].as_ref()).unwrap();
    assert_eq!(y.dim(), 1);
    assert!((y.mean()[0] + 1.0).abs() < 1e-15 && (y.covariance()[(0, 0)] - 8.0).abs() < 1e-14);
    assert!(x.transformed(mat![[1.0, 2.0, 3.0]].as_ref()).is_err());
}

#[test]
fn scalar_signal_lag_covariances_match_their_series() {
    // x⁺ = a x + b u, y = c x + d u + v: C_x = Σ_j a^{2j} b² q; E[y(k+i) y(k)] =
    // c aⁱ c C_x + c a^{i−1} b d q (i >= 1); E[y(k+i) u(k)] = c a^{i−1} b q.
    let (a, b, c, d, q, r) = (0.7, 0.5, 2.0, 0.3, 1.5, 0.2);
    let model =
        StateSpace::new(mat![[a]].as_ref(), mat![[b]].as_ref(), mat![[c]].as_ref(), mat![[d]].as_ref(), 1.0).unwrap();
    let cov = signal_lag_covariances(&model, &Noise::diagonal(&[q], &[r]).unwrap(), 3).unwrap();
    let cx: f64 = (0..200).map(|j| a.powi(2 * j) * b * b * q).sum();
    let lag0 = [[c * c * cx + d * d * q + r, d * q], [q * d, q]];
    for (i, row) in lag0.iter().enumerate() {
        for (j, &want) in row.iter().enumerate() {
            assert!((cov[0][(i, j)] - want).abs() < 1e-13, "lag 0 ({i}, {j})");
        }
    }
    for (i, m) in cov.iter().enumerate().skip(1) {
        let yy = c * a.powi(i as i32) * c * cx + c * a.powi(i as i32 - 1) * b * d * q;
        let yu = c * a.powi(i as i32 - 1) * b * q;
        assert!((m[(0, 0)] - yy).abs() < 1e-13 && (m[(0, 1)] - yu).abs() < 1e-13, "lag {i}");
        assert!(m[(1, 0)] == 0.0 && m[(1, 1)] == 0.0, "lag {i}: a white control is uncorrelated with the past");
    }
}

#[test]
fn an_embedded_relation_gives_the_same_residual_in_the_longer_window() {
    let (short, long) = (Window::new(1, 2, 1), Window::new(3, 2, 1));
    let w: Vec<f64> = (0..short.len()).map(|i| i as f64 - 2.5).collect();
    let z_long: Vec<f64> = (0..long.len()).map(|i| ((5 * i) % 7) as f64 - 3.0).collect();
    // The short window's samples are the long window's newest two.
    let mut z_short = vec![0.0; short.len()];
    for age in 0..=1 {
        for j in 0..2 {
            z_short[short.output_index(age, j)] = z_long[long.output_index(age + 2, j)];
        }
        z_short[short.control_index(age, 0)] = z_long[long.control_index(age + 2, 0)];
    }
    let embedded = short.embed(&w, &long).unwrap();
    let dot = |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>();
    assert!((dot(&w, &z_short) - dot(&embedded, &z_long)).abs() < 1e-13);
    assert!(long.embed(&embedded, &short).is_err());
}

#[test]
fn ensembles_report_their_sizes_and_filters_their_error_dynamics() {
    let model = |s: f64| {
        StateSpace::new(
            mat![[0.5 * s, 0.1], [0.0, 0.3]].as_ref(),
            mat![[1.0], [0.0]].as_ref(),
            Mat::from_fn(3, 2, |i, j| (i + j) as f64).as_ref(),
            Mat::zeros(3, 1).as_ref(),
            0.02,
        )
        .unwrap()
    };
    let e = Ensemble::new(vec![model(1.0), model(1.2)], vec![0.5, 0.5]).unwrap();
    assert_eq!(e.dims(), (2, 1, 3));
    // Scalar: A(I − K C) = 0.9 (1 − 0.25·2) = 0.45.
    let scalar =
        StateSpace::new(mat![[0.9]].as_ref(), mat![[1.0]].as_ref(), mat![[2.0]].as_ref(), mat![[0.0]].as_ref(), 1.0)
            .unwrap();
    let f = KalmanFilter::new(&scalar, mat![[0.25]].as_ref()).unwrap();
    assert!((f.error_dynamics()[(0, 0)] - 0.45).abs() < 1e-15);
}
