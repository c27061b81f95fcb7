//! Exact checks from seed 003: Examples 2.1 and 2.2 of Appendix A, the
//! PARCEV worked numbers, and the typed errors for bad input.

mod common;

use common::f100_nominal;
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::{Mat, MatRef, mat};
use fdcert_parity::*;

fn static_sensors(c: Mat<f64>) -> StateSpace {
    let n = c.ncols();
    StateSpace::new(
        Mat::zeros(n, n).as_ref(),
        Mat::zeros(n, 0).as_ref(),
        c.as_ref(),
        Mat::zeros(c.nrows(), 0).as_ref(),
        1.0,
    )
    .unwrap()
}

#[test]
fn example_2_1_static_parity_relation() {
    // y = [1; α] x: the one parity relation is μ = α y1 − y2, u1 = [α, −1]/√(1+α²),
    // and the projector onto the parity space is I − C C† (eqs. (A-2-2)-(A-2-11)).
    let alpha = 1.3;
    let basis = parity_space(&static_sensors(mat![[1.0], [alpha]]), 0).unwrap();
    assert_eq!(basis.ncols(), 1);
    let s = basis[(0, 0)].signum();
    let norm = (1.0_f64 + alpha * alpha).sqrt();
    assert!((s * basis[(0, 0)] - alpha / norm).abs() < 1e-15);
    assert!((s * basis[(1, 0)] + 1.0 / norm).abs() < 1e-15);
    let p = &basis * basis.transpose();
    let want = [[alpha * alpha, -alpha], [-alpha, 1.0]];
    for i in 0..2 {
        for j in 0..2 {
            assert!((p[(i, j)] - want[i][j] / (1.0 + alpha * alpha)).abs() < 1e-15);
        }
    }
}

/// Ĉ_ℓ = C_ℓ Cᵀ_ℓ + 0.1 I for C_ℓ = [1; 1.2], [1; 1], [1; 0.8], p_ℓ = 1/3 (Example 2.2).
fn example_2_2() -> Vec<(f64, Mat<f64>)> {
    [1.2, 1.0, 0.8].iter().map(|&c2| (1.0 / 3.0, mat![[1.1, c2], [c2, c2 * c2 + 0.1]])).collect()
}

fn unit(angle: f64) -> Mat<f64> {
    mat![[angle.cos()], [angle.sin()]]
}

#[test]
fn example_2_2_gaussian_sum_and_minimum_entropy() {
    let covs = example_2_2();
    // Gaussian-sum solution (Theorem 2.2): Ĉ = [[1.1, 1], [1, 1.126667]], λ_min = 0.1132445.
    let window = Window::new(0, 2, 0);
    let mut c_hat = Mat::<f64>::zeros(2, 2);
    for (w, c) in &covs {
        c_hat += c * *w;
    }
    assert!((c_hat[(1, 1)] - 1.126_666_666_666_667).abs() < 1e-15);
    let best = robust_residual(c_hat.as_ref(), &window, 1).unwrap().remove(0);
    // Closed form of the 2×2 eigenvalue: 0.11324445 (the report prints ".12").
    let (a, b, d) = (c_hat[(0, 0)], c_hat[(0, 1)], c_hat[(1, 1)]);
    let lambda_min = 0.5 * (a + d) - (0.25 * (a - d).powi(2) + b * b).sqrt();
    assert!((best.metric - lambda_min).abs() < 1e-14, "{} vs {lambda_min}", best.metric);
    assert!((best.metric - 0.113_244_5).abs() < 1e-7);
    assert!((best.coefficients[0].abs() - 0.711_805).abs() < 5e-7);

    // Brute force over the angle (coarse scan, then golden section) for the exact minimum of eq. (A-2-32).
    let h = |a: f64| average_entropy(&covs, unit(a).as_ref()).unwrap();
    let n = 20_000;
    let k = (0..n)
        .min_by(|&i, &j| {
            h(i as f64 * std::f64::consts::PI / n as f64).total_cmp(&h(j as f64 * std::f64::consts::PI / n as f64))
        })
        .unwrap();
    let step = std::f64::consts::PI / n as f64;
    let (mut lo, mut hi) = ((k as f64 - 1.0) * step, (k as f64 + 1.0) * step);
    let phi = 0.5 * (5.0_f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (x1, x2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
        if h(x1) < h(x2) { hi = x2 } else { lo = x1 }
    }
    let brute = 0.5 * (lo + hi);
    let brute_g = unit(brute);
    assert!((h(brute) - 0.327_982).abs() < 5e-7, "brute-force H = {}", h(brute));

    let found = minimum_entropy_parity(&covs, 1, &EntropyOptions::default()).unwrap();
    assert!(found.entropy <= found.start_entropy);
    assert!((found.entropy - h(brute)).abs() < 1e-13, "{} vs {}", found.entropy, h(brute));
    let cos = (found.g[(0, 0)] * brute_g[(0, 0)] + found.g[(1, 0)] * brute_g[(1, 0)]).abs();
    assert!(1.0 - cos < 1e-12, "direction differs: cos = {cos}");
    assert!((found.g[(0, 0)].abs() - 0.712_644).abs() < 5e-7 && (found.g[(1, 0)].abs() - 0.701_526).abs() < 5e-7);
    assert!(found.iterations > 0 && found.gradient_norm <= 1e-7, "{:e}", found.gradient_norm);
    eprintln!("minimum entropy: {} iterations, gradient norm {:e}", found.iterations, found.gradient_norm);
}

#[test]
fn the_printed_successive_substitution_climbs_away_from_the_minimum() {
    // Eq. (A-2-35): G ← Σ p_ℓ Ĉ_ℓ G (Gᵀ Ĉ_ℓ G)⁻¹, normalised.  From the Gaussian-sum
    // start it increases the entropy (docs/papers/seed003.md R5) — why fdcert descends instead.
    let covs = example_2_2();
    let start = minimum_entropy_parity(&covs, 1, &EntropyOptions { gradient_tol: 1.0, max_iterations: 0 }).unwrap();
    let mut g = start.g.clone();
    let h0 = average_entropy(&covs, g.as_ref()).unwrap();
    for _ in 0..50 {
        let mut next = Mat::<f64>::zeros(2, 1);
        for (w, c) in &covs {
            let cg = c * &g;
            let q = (g.transpose() * &cg)[(0, 0)];
            next += cg * (*w / q);
        }
        let n = (next[(0, 0)].powi(2) + next[(1, 0)].powi(2)).sqrt();
        g = next * (1.0 / n);
    }
    let h_end = average_entropy(&covs, g.as_ref()).unwrap();
    assert!(h_end > h0 + 1.0, "successive substitution: H {h0} → {h_end}");
}

#[test]
fn parcev_worked_numbers_for_parity_1_sensor_1() {
    // Fig. C-2 / Table 5-1: w₁₁ = 0.6828, BFM₁ = 5e-3, WS_COV = 1.7877e-6 (Fig. C-7):
    // S/N = 2.553, B = 0.815, ρ = 0.443, LB = 0.0516, UB = 0.221 (recomputed independently with numpy).
    let cov = mat![[1.7877e-6]];
    let failed = Gaussian::new(vec![0.6828 * 5e-3], cov.as_ref()).unwrap();
    let normal = Gaussian::new(vec![0.0], cov.as_ref()).unwrap();
    let b = bhattacharyya(&failed, &normal).unwrap();
    let snr = 0.6828 * 5e-3 / 1.7877e-6_f64.sqrt();
    assert!((snr - 2.553).abs() < 5e-4);
    assert!((b - 0.815).abs() < 5e-4, "{b}");
    let bounds = bhattacharyya_bounds(b, 0.5).unwrap();
    assert!(((-b).exp() - 0.443).abs() < 5e-4);
    // LB = ½(1 − √(1 − ρ²)) evaluated directly (the notes give 0.0516; from these inputs it is 0.05165).
    let rho = (-b).exp();
    assert!((bounds.lower - 0.5 * (1.0 - (1.0 - rho * rho).sqrt())).abs() < 1e-15);
    assert!((bounds.lower - 0.0516).abs() < 1e-4, "{}", bounds.lower);
    assert!((bounds.upper - 0.221).abs() < 5e-4, "{}", bounds.upper);
}

#[test]
fn bad_input_is_a_typed_error() {
    let nominal = f100_nominal();
    let one = Ensemble::uniform(vec![nominal.clone()]).unwrap();
    let noise =
        Noise::diagonal(&[5.343e-4, 1e-8, 1e-8, 1e-8, 1e-8], &[1.96e-6, 6.49e-7, 1.5e-6, 4.86e-7, 1.82e-6]).unwrap();
    let window = Window::new(0, 5, 5);
    // A known model has an exact parity relation: C₀ is singular and robust detection says so.
    let c0 = gram(&one, 0, GramMethod::NullSpace, &noise).unwrap();
    assert!(matches!(
        robust_detection(c0.as_ref(), &window, 0),
        Err(ParityError::NotPositiveDefinite { what: "C₀", .. })
    ));
    assert!(matches!(
        robust_residual(c0.as_ref(), &window, 11),
        Err(ParityError::TooManyChecks { requested: 11, available: 10 })
    ));
    assert!(matches!(robust_detection(c0.as_ref(), &window, 5), Err(ParityError::Dimension { .. })));
    // Failure vectors that do not match the sensors.
    let c0_ens =
        gram(&Ensemble::uniform(vec![nominal.clone(), perturbed(&nominal)]).unwrap(), 0, GramMethod::NullSpace, &noise)
            .unwrap();
    let check = robust_detection(c0_ens.as_ref(), &window, 0).unwrap();
    assert!(matches!(
        evaluate(std::slice::from_ref(&check), &one, &noise, &[5e-3; 4]),
        Err(ParityError::Dimension { expected: 5, found: 4, .. })
    ));
    assert!(windowed_statistics(&[mat![[1.0]]], &[1.0, 2.0], 0).is_err());
    // An unstable model is named by its index.
    let mut a = nominal.a().to_owned();
    a[(0, 0)] = 1.5;
    let unstable = StateSpace::new(a.as_ref(), nominal.b(), nominal.c(), nominal.d(), 0.02).unwrap();
    let two = Ensemble::uniform(vec![nominal.clone(), unstable]).unwrap();
    assert!(matches!(acf(&two, &noise, &window), Err(ParityError::Model { index: 1, .. })));
    // Weights, noise, priors.
    assert!(Ensemble::new(vec![nominal.clone()], vec![0.5]).is_err());
    assert!(Noise::diagonal(&[-1.0], &[]).is_err());
    assert!(bhattacharyya_bounds(0.1, 1.0).is_err());
    assert!(Gaussian::new(vec![0.0, 0.0], mat![[1.0, 2.0], [2.0, 1.0]].as_ref()).is_err());
    let design_options = DesignOptions {
        max_order: 0,
        all_orders: true,
        checks: 6,
        gram: GramMethod::NullSpace,
        method: CheckMethod::RobustDetection,
        noise: noise.clone(),
        bias_sizes: vec![5e-3; 5],
        weighting: None,
    };
    let ens = Ensemble::uniform(vec![nominal.clone(), perturbed(&nominal)]).unwrap();
    assert!(matches!(design(&ens, &design_options), Err(ParityError::TooManyChecks { requested: 6, available: 5 })));
}

fn perturbed(nominal: &StateSpace) -> StateSpace {
    let mut c = nominal.c().to_owned();
    c[(2, 0)] += 0.05;
    c[(4, 1)] -= 0.05;
    let mut d = nominal.d().to_owned();
    d[(3, 1)] += 0.02;
    StateSpace::new(nominal.a(), nominal.b(), c.as_ref(), d.as_ref(), 0.02).unwrap()
}

#[test]
fn unstable_models_are_skipped_only_on_request_and_counted() {
    let nominal = f100_nominal();
    let mut a = nominal.a().to_owned();
    a[(0, 0)] = 1.2;
    let unstable = StateSpace::new(a.as_ref(), nominal.b(), nominal.c(), nominal.d(), 0.02).unwrap();
    let ens = Ensemble::uniform(vec![nominal.clone(), unstable.clone(), nominal.clone()]).unwrap();
    let noise =
        Noise::diagonal(&[5.343e-4, 1e-8, 1e-8, 1e-8, 1e-8], &[1.96e-6, 6.49e-7, 1.5e-6, 4.86e-7, 1.82e-6]).unwrap();
    // Not asked: an error naming the model.
    assert!(matches!(acf(&ens, &noise, &Window::new(0, 5, 5)), Err(ParityError::Model { index: 1, .. })));
    // Asked: the stable part, renormalised, and the skipped indices.
    let (stable, skipped) = ens.without_unstable().unwrap();
    assert_eq!(skipped, vec![1]);
    assert_eq!(stable.weights(), &[0.5, 0.5]);
    assert!(acf(&stable, &noise, &Window::new(0, 5, 5)).is_ok());
    assert!(Ensemble::uniform(vec![unstable]).unwrap().without_unstable().is_err());
}

/// DESIGN with the minimum-entropy method on a perturbed two-state model
/// (ACF C₀): the reported entropy is the average entropy of the designed
/// checks over the models' Ĉ_ℓ, no higher than the robust residual checks'
/// (the Gaussian-sum start of Theorem 2.2), the checks diagonalise C₀, H is
/// stationary along tangent directions (central differences), and the
/// null-space C₀ is refused.
#[test]
fn minimum_entropy_design_checks_are_a_stationary_minimum_of_the_average_entropy() {
    let nominal = StateSpace::new(
        mat![[0.8, 0.2], [-0.1, 0.6]].as_ref(),
        mat![[1.0], [0.5]].as_ref(),
        mat![[1.0, 0.0], [0.3, 1.0], [0.5, -0.4]].as_ref(),
        mat![[0.0], [0.0], [0.1]].as_ref(),
        1.0,
    )
    .unwrap();
    let spread = |m: MatRef<'_, f64>| Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.15 * m[(i, j)].abs());
    let perturbation = Perturbation::new(
        &nominal,
        spread(nominal.a()).as_ref(),
        spread(nominal.b()).as_ref(),
        spread(nominal.c()).as_ref(),
        spread(nominal.d()).as_ref(),
    )
    .unwrap();
    let ensemble = Ensemble::perturbed(&nominal, &perturbation, 12, 7, true).unwrap();
    let noise = Noise::diagonal(&[0.2], &[0.01, 0.02, 0.015]).unwrap();
    let options = DesignOptions {
        max_order: 1,
        all_orders: true,
        checks: 2,
        gram: GramMethod::Acf,
        method: CheckMethod::MinimumEntropy,
        noise: noise.clone(),
        bias_sizes: vec![0.1; 3],
        weighting: None,
    };
    let result = design(&ensemble, &options).unwrap();
    let found = result.entropy.as_ref().unwrap();
    assert_eq!(result.checks.len(), 2);
    let grams = model_grams(&ensemble, 1, GramMethod::Acf, &noise).unwrap();
    let n = grams[0].1.nrows();
    let g = Mat::from_fn(n, 2, |i, j| result.checks[j].check.coefficients[i]);
    let h = |g: &Mat<f64>| average_entropy(&grams, g.as_ref()).unwrap();
    assert!((h(&g) - found.entropy).abs() <= 1e-12 * found.entropy.abs(), "{} vs {}", h(&g), found.entropy);
    // The robust residual checks of the same order (the two smallest eigenvectors of C₀).
    let c0 = gram(&ensemble, 1, GramMethod::Acf, &noise).unwrap();
    let window = Window::new(1, 3, 1);
    let rr = robust_residual(c0.as_ref(), &window, 2).unwrap();
    let g_rr = Mat::from_fn(n, 2, |i, j| rr[j].coefficients[i]);
    assert!((h(&g_rr) - found.start_entropy).abs() <= 1e-12 * found.start_entropy.abs());
    assert!(found.entropy <= found.start_entropy, "{} > {}", found.entropy, found.start_entropy);
    // Orthonormal checks that diagonalise C₀, ascending.
    let gtg = g.transpose() * &g;
    let gcg = g.transpose() * &c0 * &g;
    assert!((gtg[(0, 0)] - 1.0).abs() < 1e-12 && (gtg[(1, 1)] - 1.0).abs() < 1e-12 && gtg[(0, 1)].abs() < 1e-12);
    assert!(gcg[(0, 1)].abs() <= 1e-12 * gcg[(1, 1)] && gcg[(0, 0)] <= gcg[(1, 1)]);
    assert!((result.checks[0].check.metric - gcg[(0, 0)]).abs() <= 1e-12 * gcg[(0, 0)]);
    // Stationary: along tangent directions Δ = (I − G Gᵀ) E the slope of H is far below the start's.
    let slope = |g: &Mat<f64>, e: &Mat<f64>| {
        let tangent = e - g * (g.transpose() * e);
        let step = 1e-5;
        let moved = |s: f64| {
            let q = (g + &tangent * s).qr().compute_thin_Q();
            h(&q)
        };
        (moved(step) - moved(-step)) / (2.0 * step)
    };
    for seed in 0..4 {
        let e = Mat::from_fn(n, 2, |i, j| ((i * 7 + j * 3 + seed * 11) % 13) as f64 / 13.0 - 0.5);
        let (at_min, at_start) = (slope(&g, &e), slope(&g_rr, &e));
        println!("direction {seed}: slope {at_min:.3e} at the minimum, {at_start:.3e} at the start");
        assert!(at_min.abs() <= 1e-4 * at_start.abs().max(1.0), "direction {seed}: slope {at_min:e}");
    }
    let null_space = DesignOptions { gram: GramMethod::NullSpace, ..options };
    assert!(matches!(design(&ensemble, &null_space), Err(ParityError::Unsupported(_))));
}
