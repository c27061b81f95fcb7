//! The frequency-domain criterion of eqs. (A-2-72)-(A-2-76) against the
//! time-domain window covariance wᵀ ACF w (eq. (C-8), from Lyapunov
//! equations): Parseval says they are equal, and two different algorithms
//! (a spectral quadrature and a Lyapunov solve) must agree.

use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::mat;
use fdcert_parity::*;
use proptest::prelude::*;

mod common;
use common::two_state_model;

fn time_domain(ensemble: &Ensemble, noise: &Noise, check: &ParityCheck) -> f64 {
    let c = acf(ensemble, noise, &check.window).unwrap();
    let w = &check.coefficients;
    (0..w.len()).map(|i| (0..w.len()).map(|j| w[i] * c[(i, j)] * w[j]).sum::<f64>()).sum()
}

/// By hand: y = x, x⁺ = a x + u with unit white u and no sensor noise; the
/// check y(k) − a y(k−1) is the innovation u(k−1), variance 1; y(k) alone
/// has the stationary variance 1/(1 − a²).
#[test]
fn a_first_order_model_by_hand() {
    let a = 0.8;
    let sys =
        StateSpace::new(mat![[a]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[0.0]].as_ref(), 0.1)
            .unwrap();
    let ens = Ensemble::uniform(vec![sys]).unwrap();
    let noise = Noise::diagonal(&[1.0], &[0.0]).unwrap();
    // Window [y(k−1), y(k), u(k−1), u(k)].
    let innovation = ParityCheck { window: Window::new(1, 1, 1), coefficients: vec![-a, 1.0, 0.0, 0.0], metric: 0.0 };
    assert!((spectral_residual_variance(&ens, &noise, None, &innovation).unwrap() - 1.0).abs() < 1e-12);
    // The parity relation y(k) − a y(k−1) − u(k−1) is identically zero.
    let exact = ParityCheck { window: Window::new(1, 1, 1), coefficients: vec![-a, 1.0, -1.0, 0.0], metric: 0.0 };
    assert!(spectral_residual_variance(&ens, &noise, None, &exact).unwrap().abs() < 1e-12);
    let output = ParityCheck { window: Window::new(0, 1, 1), coefficients: vec![1.0, 0.0], metric: 0.0 };
    assert!((spectral_residual_variance(&ens, &noise, None, &output).unwrap() - 1.0 / (1.0 - a * a)).abs() < 1e-12);
    // Errors: a check over other signals, an unstable model.
    let wrong = ParityCheck { window: Window::new(0, 2, 1), coefficients: vec![1.0, 0.0, 0.0], metric: 0.0 };
    assert!(spectral_residual_variance(&ens, &noise, None, &wrong).is_err());
    let unstable = Ensemble::uniform(vec![
        StateSpace::new(mat![[1.2]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0]].as_ref(), mat![[0.0]].as_ref(), 0.1)
            .unwrap(),
    ])
    .unwrap();
    assert!(spectral_residual_variance(&unstable, &noise, None, &output).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// Random stable two-state models with two outputs and one control, in an
    /// ensemble of two with unequal weights, random noise and a random check
    /// of order 0–2: the spectral value equals wᵀ ACF w to 1e-10.
    #[test]
    fn the_spectral_criterion_equals_the_acf_metric(
        a in prop::collection::vec(-0.45..0.45f64, 8),
        b in prop::collection::vec(-1.0..1.0f64, 4),
        c in prop::collection::vec(-1.0..1.0f64, 8),
        d in prop::collection::vec(-1.0..1.0f64, 4),
        q in 0.1..2.0f64,
        r in prop::collection::vec(0.0..0.5f64, 2),
        order in 0usize..3,
        w in prop::collection::vec(-1.0..1.0f64, 9),
        weight in 0.1..0.9f64,
    ) {
        let model = |k| two_state_model(&a, &b, &c, &d, k);
        let ens = Ensemble::new(vec![model(0), model(1)], vec![weight, 1.0 - weight]).unwrap();
        let noise = Noise::diagonal(&[q], &r).unwrap();
        let window = Window::new(order, 2, 1);
        let check = ParityCheck { window, coefficients: w[..window.len()].to_vec(), metric: 0.0 };
        let (spectral, lyapunov) = (spectral_residual_variance(&ens, &noise, None, &check).unwrap(), time_domain(&ens, &noise, &check));
        prop_assert!((spectral - lyapunov).abs() <= 1e-10 * lyapunov.abs().max(1e-6), "{spectral} vs {lyapunov}");
    }
}
