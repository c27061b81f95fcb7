//! The frequency-sampled design after eq. (A-2-78) and the output weighting
//! of eqs. (A-2-79)-(A-2-80): hand cases, the weighted ACF (Lyapunov on the
//! weighted signal model) against the quadrature of W Φ W*, and every
//! sampled check at or above the time-domain optimum.

use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::{Mat, MatRef, mat};
use fdcert_parity::*;
use proptest::prelude::*;

mod common;
use common::two_state_model;

fn quadratic(w: &[f64], m: MatRef<'_, f64>) -> f64 {
    (0..w.len()).map(|i| (0..w.len()).map(|j| w[i] * m[(i, j)] * w[j]).sum::<f64>()).sum()
}

fn smallest_eigenvalue(m: MatRef<'_, f64>) -> f64 {
    m.self_adjoint_eigenvalues(fdcert_linsys::faer::Side::Lower).unwrap()[0]
}

/// ŷ(k) = a ŷ(k−1) + y(k): W(z) = 1/(1 − a z⁻¹), state ŷ(k−1).
fn first_order_weighting(a: f64) -> OutputWeighting {
    OutputWeighting::new(
        StateSpace::new(mat![[a]].as_ref(), mat![[1.0]].as_ref(), mat![[a]].as_ref(), mat![[1.0]].as_ref(), 1.0)
            .unwrap(),
    )
    .unwrap()
}

/// One sensor of white unit noise and no controls: y = v.
fn white_sensor() -> (Ensemble, Noise) {
    let sys = StateSpace::new(
        mat![[0.0]].as_ref(),
        Mat::zeros(1, 0).as_ref(),
        mat![[0.0]].as_ref(),
        Mat::zeros(1, 0).as_ref(),
        1.0,
    )
    .unwrap();
    (Ensemble::uniform(vec![sys]).unwrap(), Noise::diagonal(&[], &[1.0]).unwrap())
}

/// By hand: ŷ = W y is AR(1) with lag covariances aⁱ/(1 − a²).  The sampled
/// design at p = 1 on N = 2 points has samples (1 − a) at ω = 0 and (1 + a)
/// at π (|W|⁻¹, step b), whose inverse DFT is the whitening filter
/// ŷ(k) − a ŷ(k−1) = y(k): coefficients [−a, 1]/√(1 + a²), variance
/// 1/(1 + a²).  The time-domain optimum is [1, −1]/√2 with 1/(1 + a).
#[test]
fn a_first_order_weighting_by_hand() {
    let a = 0.5;
    let (ensemble, noise) = white_sensor();
    let weighting = first_order_weighting(a);
    let window = Window::new(1, 1, 0);
    let c0 = weighted_acf(&ensemble, &noise, Some(&weighting), &window).unwrap();
    let s = 1.0 / (1.0 - a * a);
    for (i, j, expected) in [(0, 0, s), (0, 1, a * s), (1, 0, a * s), (1, 1, s)] {
        assert!((c0[(i, j)] - expected).abs() < 1e-14, "C0[{i},{j}] = {}", c0[(i, j)]);
    }
    let checks = frequency_sampled_checks(&ensemble, &noise, Some(&weighting), &window, 2).unwrap();
    assert_eq!(checks.len(), 1);
    let norm = (1.0 + a * a).sqrt();
    assert!(
        (checks[0].coefficients[0] + a / norm).abs() < 1e-14 && (checks[0].coefficients[1] - 1.0 / norm).abs() < 1e-14
    );
    assert!((checks[0].metric - 1.0 / (1.0 + a * a)).abs() < 1e-14);
    // The whitening filter's residual is y(k)/√(1 + a²): its spectrum, by quadrature, gives the same.
    let spectral = spectral_residual_variance(&ensemble, &noise, Some(&weighting), &checks[0]).unwrap();
    assert!((spectral - checks[0].metric).abs() < 1e-12);
    // The time-domain design on the weighted outputs reaches the optimum 1/(1 + a).
    let options = |method| DesignOptions {
        max_order: 1,
        all_orders: false,
        checks: 1,
        gram: GramMethod::Acf,
        method,
        noise: noise.clone(),
        bias_sizes: vec![0.1],
        weighting: Some(weighting.clone()),
    };
    let exact = design(&ensemble, &options(CheckMethod::RobustResidual)).unwrap();
    assert!((exact.checks[0].check.metric - 1.0 / (1.0 + a)).abs() < 1e-14);
    let sampled = design(&ensemble, &options(CheckMethod::FrequencySampled { points: None })).unwrap();
    assert!((sampled.checks[0].check.metric - 1.0 / (1.0 + a * a)).abs() < 1e-14);
    // A bias b is b W(1) = 2b in ŷ: the whitening check sees 2 (1 − a)/√(1 + a²) per unit.
    let c = sampled.checks[0].sensitivities[0];
    assert!((c - 2.0 * (1.0 - a) / norm).abs() < 1e-14, "{c}");
    assert!((weighting.bias_sensitivities(&checks[0]).unwrap()[0] - c).abs() < 1e-15);
}

/// The identity weighting (a static gain) gives the unweighted ACF, by the
/// signal model's Lyapunov equation instead of eq. (C-6).
#[test]
fn the_identity_weighting_gives_the_acf() {
    let sys = StateSpace::new(
        mat![[0.6, 0.2], [-0.1, 0.3]].as_ref(),
        mat![[1.0], [0.5]].as_ref(),
        mat![[1.0, 0.0], [0.3, 1.0]].as_ref(),
        mat![[0.0], [0.2]].as_ref(),
        0.1,
    )
    .unwrap();
    let ensemble = Ensemble::uniform(vec![sys]).unwrap();
    let noise = Noise::diagonal(&[0.7], &[0.1, 0.2]).unwrap();
    let identity = OutputWeighting::new(StateSpace::gain(mat![[1.0, 0.0], [0.0, 1.0]].as_ref(), 0.1).unwrap()).unwrap();
    for order in 0..3 {
        let window = Window::new(order, 2, 1);
        let (weighted, plain) = (
            weighted_acf(&ensemble, &noise, Some(&identity), &window).unwrap(),
            acf(&ensemble, &noise, &window).unwrap(),
        );
        let scale = (0..window.len()).map(|i| plain[(i, i)]).fold(0.0, f64::max);
        for i in 0..window.len() {
            for j in 0..window.len() {
                assert!((weighted[(i, j)] - plain[(i, j)]).abs() <= 1e-13 * scale, "order {order} [{i},{j}]");
            }
        }
    }
}

/// Outputs without dynamics (B = 0): Φ is constant, every sampled response
/// is the same, and the inverse DFT keeps the latest sample only, so the
/// sampled checks are the eigenvectors of one sample's covariance and reach
/// the time-domain optimum.
#[test]
fn a_flat_spectrum_gives_the_optimum() {
    let sys = StateSpace::new(
        mat![[0.5]].as_ref(),
        mat![[0.0]].as_ref(),
        mat![[1.0], [1.0]].as_ref(),
        mat![[1.0], [0.5]].as_ref(),
        1.0,
    )
    .unwrap();
    let ensemble = Ensemble::uniform(vec![sys]).unwrap();
    let noise = Noise::diagonal(&[1.0], &[0.01, 0.04]).unwrap();
    let window = Window::new(2, 2, 1);
    let sample = acf(&ensemble, &noise, &Window::new(0, 2, 1)).unwrap();
    let values = sample.self_adjoint_eigenvalues(fdcert_linsys::faer::Side::Lower).unwrap();
    let checks = frequency_sampled_checks(&ensemble, &noise, None, &window, 3).unwrap();
    assert_eq!(checks.len(), 3);
    for (check, value) in checks.iter().zip(&values) {
        assert!((check.metric - value).abs() < 1e-13 * values[2], "{} vs {value}", check.metric);
        // Only the latest sample (age p) carries coefficients.
        for age in 0..2 {
            assert!(check.coefficients[window.output_index(age, 0)].abs() < 1e-15);
            assert!(check.coefficients[window.output_index(age, 1)].abs() < 1e-15);
            assert!(check.coefficients[window.control_index(age, 0)].abs() < 1e-15);
        }
    }
    let optimum = smallest_eigenvalue(acf(&ensemble, &noise, &window).unwrap().as_ref());
    assert!((checks[0].metric - optimum).abs() < 1e-13 * values[2]);
}

#[test]
fn bad_input_is_refused() {
    let (ensemble, noise) = white_sensor();
    let window = Window::new(2, 1, 0);
    // Fewer points than coefficients, and more than the quadrature's limit.
    for points in [0, 2, MAX_SPECTRAL_POINTS + 1] {
        let e = frequency_sampled_checks(&ensemble, &noise, None, &window, points).unwrap_err();
        assert!(matches!(e, ParityError::InvalidParameter { name: "frequency points N", .. }), "{e}");
    }
    // No sensor noise: the spectrum is zero, step (b) cannot scale.
    let silent = Noise::diagonal(&[], &[0.0]).unwrap();
    let e = frequency_sampled_checks(&ensemble, &silent, None, &window, 3).unwrap_err();
    assert!(
        matches!(e, ParityError::InvalidParameter { name: "eigenvalue of the average spectrum Φ(ω)", value, .. } if value == 0.0),
        "{e}"
    );
    // An unstable second model is named by its index.
    let stable = ensemble.models()[0].clone();
    let unstable = StateSpace::new(
        mat![[1.5]].as_ref(),
        Mat::zeros(1, 0).as_ref(),
        mat![[1.0]].as_ref(),
        Mat::zeros(1, 0).as_ref(),
        1.0,
    )
    .unwrap();
    let mixed = Ensemble::uniform(vec![stable, unstable]).unwrap();
    assert!(matches!(
        frequency_sampled_checks(&mixed, &noise, None, &window, 3).unwrap_err(),
        ParityError::Model { index: 1, .. }
    ));
    // A weighting that is not square, or not stable; one of another size than the outputs.
    let wide = StateSpace::gain(mat![[1.0, 0.0]].as_ref(), 1.0).unwrap();
    assert!(OutputWeighting::new(wide).is_err());
    let growing =
        StateSpace::new(mat![[1.1]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), 1.0)
            .unwrap();
    assert!(OutputWeighting::new(growing).is_err());
    let two = OutputWeighting::new(StateSpace::gain(mat![[1.0, 0.0], [0.0, 1.0]].as_ref(), 1.0).unwrap()).unwrap();
    assert!(weighted_acf(&ensemble, &noise, Some(&two), &window).is_err());
    // A weighting at another sample time than the models'.
    let slower = OutputWeighting::new(StateSpace::gain(mat![[1.0]].as_ref(), 2.0).unwrap()).unwrap();
    assert!(weighted_acf(&ensemble, &noise, Some(&slower), &window).is_err());
    // Settings the design refuses.
    let options = |gram, method, weighting| DesignOptions {
        max_order: 1,
        all_orders: true,
        checks: 1,
        gram,
        method,
        noise: noise.clone(),
        bias_sizes: vec![0.1],
        weighting,
    };
    let sampled = CheckMethod::FrequencySampled { points: None };
    let w = Some(first_order_weighting(0.5));
    for (gram, method, weighting) in [
        (GramMethod::NullSpace, sampled, None),
        (GramMethod::NullSpace, CheckMethod::RobustResidual, w.clone()),
        (GramMethod::Acf, CheckMethod::RobustDetection, w.clone()),
        (GramMethod::Acf, CheckMethod::MinimumEntropy, w),
    ] {
        let e = design(&ensemble, &options(gram, method, weighting)).unwrap_err();
        assert!(matches!(e, ParityError::Unsupported(_)), "{method:?}: {e}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    /// Random stable two-state models with two outputs and one control, in an
    /// ensemble of two, a random diagonal first-order weighting (or none), an
    /// order of 0-2 and N = p + 1 … p + 3 points: every sampled check has
    /// unit norm, a metric at or above the time-domain optimum λ_min(C₀), and
    /// a metric equal to the quadrature of its weighted spectrum (eq. (A-2-80))
    /// within 1e-10: the weighted ACF by Lyapunov and W Φ W* by quadrature agree.
    #[test]
    fn sampled_checks_are_never_better_than_the_optimum(
        a in prop::collection::vec(-0.45..0.45f64, 8),
        b in prop::collection::vec(-1.0..1.0f64, 4),
        c in prop::collection::vec(-1.0..1.0f64, 8),
        d in prop::collection::vec(-1.0..1.0f64, 4),
        q in 0.1..2.0f64,
        r in prop::collection::vec(0.05..0.5f64, 2),
        poles in prop::collection::vec(-0.8..0.8f64, 2),
        weighted in any::<bool>(),
        order in 0usize..3,
        extra in 0usize..3,
        weight in 0.1..0.9f64,
    ) {
        let model = |k| two_state_model(&a, &b, &c, &d, k);
        let ensemble = Ensemble::new(vec![model(0), model(1)], vec![weight, 1.0 - weight]).unwrap();
        let noise = Noise::diagonal(&[q], &r).unwrap();
        let diagonal = |v: &[f64]| Mat::from_fn(2, 2, |i, j| if i == j { v[i] } else { 0.0 });
        let filter = StateSpace::new(
            diagonal(&poles).as_ref(),
            diagonal(&[1.0, 1.0]).as_ref(),
            diagonal(&poles).as_ref(),
            diagonal(&[1.0, 1.0]).as_ref(),
            0.1,
        )
        .unwrap();
        let weighting = weighted.then(|| OutputWeighting::new(filter).unwrap());
        let window = Window::new(order, 2, 1);
        let c0 = weighted_acf(&ensemble, &noise, weighting.as_ref(), &window).unwrap();
        let optimum = smallest_eigenvalue(c0.as_ref());
        let checks = frequency_sampled_checks(&ensemble, &noise, weighting.as_ref(), &window, order + 1 + extra).unwrap();
        prop_assert_eq!(checks.len(), 3);
        for check in &checks {
            let norm: f64 = check.coefficients.iter().map(|x| x * x).sum();
            prop_assert!((norm - 1.0).abs() < 1e-14);
            let metric = quadratic(&check.coefficients, c0.as_ref());
            prop_assert!((check.metric - metric).abs() <= 1e-14 * metric);
            prop_assert!(check.metric >= optimum * (1.0 - 1e-12), "{} below the optimum {optimum}", check.metric);
            let spectral = spectral_residual_variance(&ensemble, &noise, weighting.as_ref(), check).unwrap();
            prop_assert!((spectral - check.metric).abs() <= 1e-10 * check.metric, "{spectral} vs {}", check.metric);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    /// With N = p + 1 the check's frequency response passes through the
    /// scaled samples of step (b), so its residual spectrum gᵀ Φ(ω_n) conj(g)
    /// is the same at every ω_n (one before the normalisation of step (c)),
    /// and two checks' residuals are uncorrelated at each ω_n.  The spectrum is
    /// built here from the models by hand: this pins the inverse DFT's sign,
    /// the conjugation and the λ^(-1/2) scaling.
    #[test]
    fn the_sampled_residual_spectrum_is_flat(
        a in prop::collection::vec(-0.45..0.45f64, 4),
        b in prop::collection::vec(-1.0..1.0f64, 2),
        c in prop::collection::vec(-1.0..1.0f64, 4),
        d in prop::collection::vec(-1.0..1.0f64, 2),
        q in 0.1..2.0f64,
        r in prop::collection::vec(0.05..0.5f64, 2),
        order in 1usize..4,
    ) {
        let model = two_state_model(&a, &b, &c, &d, 0);
        let ensemble = Ensemble::uniform(vec![model.clone()]).unwrap();
        let noise = Noise::diagonal(&[q], &r).unwrap();
        let window = Window::new(order, 2, 1);
        let points = order + 1;
        let checks = frequency_sampled_checks(&ensemble, &noise, None, &window, points).unwrap();
        // z = [y; u] from unit white [ū; v̄₁; v̄₂].
        let sq = q.sqrt();
        let signals = StateSpace::new(
            model.a(),
            Mat::from_fn(2, 3, |i, j| if j == 0 { model.b()[(i, 0)] * sq } else { 0.0 }).as_ref(),
            Mat::from_fn(3, 2, |i, j| if i < 2 { model.c()[(i, j)] } else { 0.0 }).as_ref(),
            Mat::from_fn(3, 3, |i, j| match (i, j) {
                (0 | 1, 0) => model.d()[(i, 0)] * sq,
                (0, 1) => r[0].sqrt(),
                (1, 2) => r[1].sqrt(),
                (2, 0) => sq,
                _ => 0.0,
            })
            .as_ref(),
            0.1,
        )
        .unwrap();
        let omegas: Vec<f64> = (0..points).map(|n| 2.0 * std::f64::consts::PI * n as f64 / points as f64).collect();
        let spectra = fdcert_linsys::output_spectrum(&signals, &omegas).unwrap();
        use fdcert_linsys::faer::c64;
        // G(e^{jω}) = Σ_lag g_lag e^{−jω lag} over z = [y; u], lag = p − age.
        let response = |check: &ParityCheck, omega: f64| -> Vec<c64> {
            (0..3)
                .map(|k| {
                    (0..=order).fold(c64::new(0.0, 0.0), |acc, lag| {
                        let age = order - lag;
                        let index = if k < 2 { window.output_index(age, k) } else { window.control_index(age, 0) };
                        acc + c64::new(check.coefficients[index], 0.0) * c64::new((omega * lag as f64).cos(), -(omega * lag as f64).sin())
                    })
                })
                .collect()
        };
        let cross = |g: &[c64], h: &[c64], phi: &Mat<c64>| -> c64 {
            (0..3).flat_map(|i| (0..3).map(move |j| (i, j))).fold(c64::new(0.0, 0.0), |acc, (i, j)| acc + g[i] * phi[(i, j)] * h[j].conj())
        };
        for (i, check) in checks.iter().enumerate() {
            let level = cross(&response(check, 0.0), &response(check, 0.0), &spectra[0]).re;
            for (omega, phi) in omegas.iter().zip(&spectra) {
                let g = response(check, *omega);
                let value = cross(&g, &g, phi);
                prop_assert!((value.re - level).abs() <= 1e-9 * level && value.im.abs() <= 1e-9 * level, "check {i} at {omega}: {value} vs {level}");
                for other in &checks[i + 1..] {
                    let h = response(other, *omega);
                    let scale = (level * cross(&h, &h, phi).re).sqrt();
                    prop_assert!(cross(&g, &h, phi).norm() <= 1e-9 * scale, "checks correlated at {omega}");
                }
            }
        }
    }
}
