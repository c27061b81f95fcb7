//! What was public and untested: the Mahalanobis distance, the optimal mean
//! separation of Theorem 3.1, the sample count of eq. (A-3-28), and the
//! Gram matrix's exact expectation at p = 0 against its Monte Carlo
//! estimate — each against an independent computation.

use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::Mat;
use fdcert_parity::*;
use proptest::prelude::*;

/// A random symmetric positive definite n × n matrix X Xᵀ + ridge·I.
fn spd(entries: &[f64], n: usize, ridge: f64) -> Mat<f64> {
    let x = Mat::from_fn(n, n, |i, j| entries[i * n + j]);
    &x * x.transpose() + Mat::<f64>::identity(n, n) * ridge
}

fn quadratic(v: &[f64], c: &Mat<f64>) -> f64 {
    (0..v.len()).map(|i| (0..v.len()).map(|j| v[i] * c[(i, j)] * v[j]).sum::<f64>()).sum()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// d² = Δᵀ C⁻¹ Δ equals the J-divergence of N(0, C) and N(Δ, C), 8 times their
    /// Bhattacharyya distance and twice the I-divergence (eqs. (A-3-20)-(A-3-22)),
    /// each computed by its own formula (traces and log-determinants).
    #[test]
    fn mahalanobis_is_the_divergences_of_a_mean_change(
        entries in prop::collection::vec(-1.0f64..1.0, 9),
        delta in prop::collection::vec(-3.0f64..3.0, 3),
        ridge in 0.05f64..2.0,
    ) {
        let c = spd(&entries, 3, ridge);
        let d2 = mahalanobis(&delta, c.as_ref()).unwrap();
        let (a, b) = (Gaussian::new(vec![0.0; 3], c.as_ref()).unwrap(), Gaussian::new(delta.clone(), c.as_ref()).unwrap());
        let tol = 1e-9 * d2.max(1e-3);
        prop_assert!((j_divergence(&a, &b).unwrap() - d2).abs() <= tol);
        prop_assert!((8.0 * bhattacharyya(&a, &b).unwrap() - d2).abs() <= tol);
        prop_assert!((2.0 * i_divergence(&b, &a).unwrap() - d2).abs() <= tol);
    }

    /// Theorem 3.1: w = C⁻¹Δ/‖C⁻¹Δ‖ attains max over v of (vᵀΔ)²/(vᵀCv) = d²
    /// (Cauchy–Schwarz in the C inner product); no other direction does better.
    #[test]
    fn mean_separation_is_the_best_single_relation(
        entries in prop::collection::vec(-1.0f64..1.0, 16),
        delta in prop::collection::vec(-3.0f64..3.0, 4),
        others in prop::collection::vec(prop::collection::vec(-1.0f64..1.0, 4), 20),
        ridge in 0.05f64..2.0,
    ) {
        prop_assume!(delta.iter().any(|x| x.abs() > 1e-3));
        let c = spd(&entries, 4, ridge);
        let s = mean_separation(c.as_ref(), &delta).unwrap();
        let ratio = |v: &[f64]| v.iter().zip(&delta).map(|(a, b)| a * b).sum::<f64>().powi(2) / quadratic(v, &c);
        let d2 = mahalanobis(&delta, c.as_ref()).unwrap();
        prop_assert!((s.w.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-12);
        prop_assert!((ratio(&s.w) / d2 - 1.0).abs() < 1e-10, "attained {} of {d2}", ratio(&s.w));
        prop_assert!((s.mahalanobis / d2 - 1.0).abs() < 1e-12);
        prop_assert_eq!((s.i_divergence, s.j_divergence, s.bhattacharyya), (0.5 * s.mahalanobis, s.mahalanobis, s.mahalanobis / 8.0));
        for v in &others {
            if quadratic(v, &c) > 1e-9 {
                prop_assert!(ratio(v) <= d2 * (1.0 + 1e-12), "{} > {d2}", ratio(v));
            }
        }
    }

    /// The sample count is the smallest k whose bound √(δ_N δ_F) e^{−k B̄} (eq. (A-3-28))
    /// meets the target: the bound of k·B̄ (from bhattacharyya_bounds) is at most
    /// the target, that of k − 1 above it.
    #[test]
    fn sufficient_samples_is_the_smallest_count_the_bound_allows(
        b in 1e-4f64..5.0,
        log_target in -12.0f64..-0.5,
        prior in 1e-6f64..0.5,
    ) {
        let target = 10f64.powf(log_target);
        let k = sufficient_samples(b, target, prior).unwrap();
        let upper = |k: u64| bhattacharyya_bounds(k as f64 * b, prior).unwrap().upper;
        prop_assert!(upper(k) <= target * (1.0 + 1e-12), "k = {k}: {} > {target}", upper(k));
        if k > 0 {
            prop_assert!(upper(k - 1) > target * (1.0 - 1e-12), "k - 1 = {} suffices already", k - 1);
        }
    }
}

#[test]
fn bad_inputs_are_refused_by_name() {
    let c = Mat::<f64>::identity(2, 2);
    assert!(mean_separation(c.as_ref(), &[0.0, 0.0]).unwrap_err().to_string().contains("mean change"));
    assert!(mean_separation(c.as_ref(), &[1.0]).is_err());
    assert!(mahalanobis(&[1.0, 2.0], Mat::<f64>::zeros(2, 2).as_ref()).is_err());
    for (b, t, p) in [(0.0, 0.1, 0.5), (1.0, 1.0, 0.5), (1.0, 0.1, 0.0), (f64::NAN, 0.1, 0.5)] {
        assert!(sufficient_samples(b, t, p).is_err(), "({b}, {t}, {p})");
    }
}

/// The exact E[M̄₀ M̄₀ᵀ] at p = 0 (eq. (C-4b), L → ∞) against the Monte Carlo
/// mean of 4000 perturbed models: every entry within 4.5 standard errors
/// (a false failure about once in 10⁵ per entry under normality of the mean).
#[test]
fn expected_gram_at_order_zero_is_the_mean_of_perturbed_models() {
    let nominal = StateSpace::new(
        Mat::from_fn(2, 2, |i, j| [[0.8, 0.1], [-0.2, 0.6]][i][j]).as_ref(),
        Mat::from_fn(2, 1, |i, _| [1.0, 0.5][i]).as_ref(),
        Mat::from_fn(3, 2, |i, j| [[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]][i][j]).as_ref(),
        Mat::from_fn(3, 1, |i, _| [0.0, 0.2, 0.0][i]).as_ref(),
        0.1,
    )
    .unwrap();
    let perturbation = Perturbation::new(
        &nominal,
        Mat::<f64>::zeros(2, 2).as_ref(),
        Mat::<f64>::zeros(2, 1).as_ref(),
        Mat::from_fn(3, 2, |i, j| 0.05 * (1 + i + j) as f64).as_ref(),
        Mat::from_fn(3, 1, |i, _| 0.03 * (1 + i) as f64).as_ref(),
    )
    .unwrap();
    let exact = expected_gram_order0(&nominal, &perturbation).unwrap();
    let estimate = estimate_gram(&nominal, &perturbation, 0, 4000, 20261215).unwrap();
    assert_eq!((exact.nrows(), exact.ncols()), (estimate.mean.nrows(), estimate.mean.ncols()));
    let mut diagonal_seen = false;
    for i in 0..exact.nrows() {
        for j in 0..exact.ncols() {
            let (x, m, se) = (exact[(i, j)], estimate.mean[(i, j)], estimate.standard_error[(i, j)]);
            // The mean of 4000 numbers in f64 carries a rounding of about 1e-15 relative beside its
            // statistical error (entries that never vary have only that).
            let rounding = 1e-12 * x.abs().max(1.0);
            assert!((x - m).abs() <= 4.5 * se + rounding, "({i}, {j}): exact {x}, estimate {m} ± {se}");
            diagonal_seen |= i == j && i < 3 && se > 1e-6;
        }
    }
    assert!(diagonal_seen, "the perturbation reaches the diagonal");
    assert!(estimate_gram(&nominal, &perturbation, 0, 1, 1).is_err());
}

/// The criterion between N(GᵀΔ, GᵀC_F G) and N(0, GᵀC_N G) by the determinant formulas.
fn exact_after(g: &Mat<f64>, cn: &Mat<f64>, cf: &Mat<f64>, delta: &[f64], criterion: Criterion) -> f64 {
    let normal = Gaussian::new(vec![0.0; delta.len()], cn.as_ref()).unwrap().transformed(g.transpose()).unwrap();
    let failed = Gaussian::new(delta.to_vec(), cf.as_ref()).unwrap().transformed(g.transpose()).unwrap();
    match criterion {
        Criterion::J => j_divergence(&failed, &normal).unwrap(),
        Criterion::Bhattacharyya => bhattacharyya(&failed, &normal).unwrap(),
        Criterion::I => i_divergence(&failed, &normal).unwrap(),
    }
}

const CRITERIA: [Criterion; 3] = [Criterion::J, Criterion::Bhattacharyya, Criterion::I];

proptest! {
    #![proptest_config(ProptestConfig { cases: 120, ..ProptestConfig::default() })]

    /// The general recipe (eqs. (A-3-102)-(A-3-108)): its distance, the sum of
    /// the per-direction contributions, equals the determinant formula of
    /// the chosen relations' Gaussians, for every t and criterion; at t = n
    /// it is the whole window's distance; no other t of the eigen-directions
    /// does better (their exact distances are at most the recipe's).
    #[test]
    fn the_general_recipe_sums_to_the_exact_distance_and_picks_the_best_directions(
        a in prop::collection::vec(-1.0f64..1.0, 16),
        b in prop::collection::vec(-1.0f64..1.0, 16),
        delta in prop::collection::vec(-2.0f64..2.0, 4),
        ridge in 0.05f64..1.0,
        subset in prop::collection::vec(0usize..4, 1..4),
    ) {
        let (cn, cf) = (spd(&a, 4, ridge), spd(&b, 4, ridge));
        for criterion in CRITERIA {
            let all = general_separation(cn.as_ref(), cf.as_ref(), &delta, 4, criterion, GeneralChoice::Eigen).unwrap();
            let whole = exact_after(&Mat::<f64>::identity(4, 4), &cn, &cf, &delta, criterion);
            prop_assert!((all.distance - whole).abs() <= 1e-9 * whole.max(1.0), "{criterion:?}: {} vs {whole}", all.distance);
            for t in 1..=4 {
                let s = general_separation(cn.as_ref(), cf.as_ref(), &delta, t, criterion, GeneralChoice::Eigen).unwrap();
                let exact = exact_after(&s.g, &cn, &cf, &delta, criterion);
                prop_assert!((s.distance - exact).abs() <= 1e-9 * exact.max(1.0), "{criterion:?} t = {t}: {} vs {exact}", s.distance);
                for (r, (&lam, &d)) in s.eigenvalues.iter().zip(&s.mean_components).enumerate() {
                    let col: Vec<f64> = (0..4).map(|i| s.g[(i, r)]).collect();
                    // λ_r and d_r are the column's variance ratio and its normalised mean.
                    prop_assert!((quadratic(&col, &cf) / quadratic(&col, &cn) / lam - 1.0).abs() < 1e-8);
                    let dot: f64 = col.iter().zip(&delta).map(|(x, y)| x * y).sum();
                    prop_assert!((dot * dot / quadratic(&col, &cn) - d * d).abs() <= 1e-8 * (d * d).max(1.0));
                }
            }
            let mut picked = subset.clone();
            picked.sort_unstable();
            picked.dedup();
            let other = Mat::from_fn(4, picked.len(), |i, c| all.g[(i, picked[c])]);
            let best = general_separation(cn.as_ref(), cf.as_ref(), &delta, picked.len(), criterion, GeneralChoice::Eigen).unwrap();
            let theirs = exact_after(&other, &cn, &cf, &delta, criterion);
            prop_assert!(theirs <= best.distance * (1.0 + 1e-9) + 1e-12, "{criterion:?}: {picked:?} gives {theirs} > {}", best.distance);
        }
    }

    /// Limits: with no mean change the recipe is Theorem 3.2's
    /// (covariance_separation's distances); with equal covariances the
    /// mean-first choice at t = 1 is Theorem 3.1's w ∝ C⁻¹Δ, J = d²,
    /// B = d²/8, I = d²/2.
    #[test]
    fn the_general_recipe_reduces_to_theorems_3_1_and_3_2(
        a in prop::collection::vec(-1.0f64..1.0, 9),
        b in prop::collection::vec(-1.0f64..1.0, 9),
        delta in prop::collection::vec(-2.0f64..2.0, 3),
        ridge in 0.05f64..1.0,
        t in 1usize..=3,
    ) {
        prop_assume!(delta.iter().any(|x| x.abs() > 1e-2));
        let (cn, cf) = (spd(&a, 3, ridge), spd(&b, 3, ridge));
        let zero = [0.0; 3];
        let jb = covariance_separation(cn.as_ref(), cf.as_ref(), t, Divergence::JOrBhattacharyya).unwrap();
        let i = covariance_separation(cn.as_ref(), cf.as_ref(), t, Divergence::I).unwrap();
        for (criterion, want) in [(Criterion::J, jb.j_divergence), (Criterion::Bhattacharyya, jb.bhattacharyya), (Criterion::I, i.i_divergence)] {
            let s = general_separation(cn.as_ref(), cf.as_ref(), &zero, t, criterion, GeneralChoice::Eigen).unwrap();
            prop_assert!((s.distance - want).abs() <= 1e-9 * want.max(1.0), "{criterion:?}: {} vs {want}", s.distance);
        }
        let d2 = mahalanobis(&delta, cn.as_ref()).unwrap();
        for (criterion, want) in [(Criterion::J, d2), (Criterion::Bhattacharyya, d2 / 8.0), (Criterion::I, d2 / 2.0)] {
            let s = general_separation(cn.as_ref(), cn.as_ref(), &delta, 1, criterion, GeneralChoice::MeanFirst).unwrap();
            prop_assert!((s.distance - want).abs() <= 1e-9 * want.max(1.0), "{criterion:?}: {} vs {want}", s.distance);
            let w = mean_separation(cn.as_ref(), &delta).unwrap().w;
            let cos: f64 = (0..3).map(|k| s.g[(k, 0)] * w[k]).sum();
            prop_assert!((cos.abs() - 1.0).abs() < 1e-9);
        }
        // Unequal covariances: the first relation is w ∝ ((C_N + C_F)/2)⁻¹Δ (eq. (A-3-70)),
        // the others eigen-directions with their λ, and the distance that of G.
        let average = Mat::from_fn(3, 3, |r, c| 0.5 * (cn[(r, c)] + cf[(r, c)]));
        let w = mean_separation(average.as_ref(), &delta).unwrap().w;
        for criterion in CRITERIA {
            let s = general_separation(cn.as_ref(), cf.as_ref(), &delta, t, criterion, GeneralChoice::MeanFirst).unwrap();
            let cos: f64 = (0..3).map(|k| s.g[(k, 0)] * w[k]).sum();
            prop_assert!((cos.abs() - 1.0).abs() < 1e-9, "{criterion:?}: cos {cos}");
            prop_assert_eq!(s.eigenvalues.len(), t - 1);
            for (r, &lam) in s.eigenvalues.iter().enumerate() {
                let col: Vec<f64> = (0..3).map(|i| s.g[(i, r + 1)]).collect();
                prop_assert!((quadratic(&col, &cf) / quadratic(&col, &cn) / lam - 1.0).abs() < 1e-8);
            }
            let exact = exact_after(&s.g, &cn, &cf, &delta, criterion);
            prop_assert!((s.distance - exact).abs() <= 1e-12 * exact.max(1.0));
        }
    }
}

/// A one-dimensional case by hand: C_N = 1, C_F = 4, Δ = 2 give
/// J = ½[(1 + ¼)·4 + 4 + ¼ − 2] = 3.625, B = ¼·4/5 + ½ ln(1.25) = 0.31157 and
/// I = ½(4 + 4 − ln 4 − 1) = 2.80685; bad input is refused by name.
#[test]
fn the_general_recipe_by_hand_and_its_errors() {
    let (cn, cf) = (Mat::from_fn(1, 1, |_, _| 1.0), Mat::from_fn(1, 1, |_, _| 4.0));
    let value =
        |criterion| general_separation(cn.as_ref(), cf.as_ref(), &[2.0], 1, criterion, GeneralChoice::Eigen).unwrap();
    assert!((value(Criterion::J).distance - 3.625).abs() < 1e-12);
    assert!((value(Criterion::Bhattacharyya).distance - (0.2 + 0.5 * 1.25f64.ln())).abs() < 1e-12);
    assert!((value(Criterion::I).distance - 0.5 * (7.0 - 4f64.ln())).abs() < 1e-12);
    assert_eq!(Criterion::J.contribution(4.0, 2.0), 3.625);
    let s = value(Criterion::J);
    assert_eq!((s.eigenvalues.len(), s.mean_components.len()), (1, 1));
    assert!((s.eigenvalues[0] - 4.0).abs() < 1e-12 && (s.mean_components[0].abs() - 2.0).abs() < 1e-12);
    let two = Mat::<f64>::identity(2, 2);
    let run = |cf: &Mat<f64>, delta: &[f64], t, choice| {
        general_separation(two.as_ref(), cf.as_ref(), delta, t, Criterion::J, choice)
    };
    assert!(matches!(run(&two, &[1.0, 0.0], 3, GeneralChoice::Eigen), Err(ParityError::TooManyChecks { .. })));
    assert!(matches!(run(&two, &[1.0, 0.0], 0, GeneralChoice::Eigen), Err(ParityError::TooManyChecks { .. })));
    assert!(run(&two, &[1.0], 1, GeneralChoice::Eigen).is_err());
    assert!(run(&two, &[f64::NAN, 0.0], 1, GeneralChoice::Eigen).unwrap_err().to_string().contains("mean change"));
    assert!(run(&Mat::<f64>::zeros(2, 2), &[1.0, 0.0], 1, GeneralChoice::Eigen).is_err());
    assert!(run(&two, &[0.0, 0.0], 1, GeneralChoice::MeanFirst).unwrap_err().to_string().contains("mean change"));
}
