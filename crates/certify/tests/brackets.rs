//! The lower ends of the brackets against exact values computed by an
//! independent algorithm (the first-order Nyström recursion of
//! `fdcert_gauss::ar1_detection`, and the product formula of independent
//! frames), over random residuals, faults and thresholds: every lower bound
//! lies below the truth, for the missed detection at every failure frame k,
//! and so does eq. (16) at the lower metrics.

use fdcert_certify::{Residual, halfspace_miss_bound, minimax_miss_bound, tilted_miss_lower_bound};
use fdcert_gauss::{ar1_detection, prob_inside, union_lower_bound};
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::mat;
use fdcert_reliability::{FailureTime, FdiPerformance, regrouped};
use proptest::prelude::*;

/// β_0 … β_lags of a unit-variance AR(1) residual and the bound |ρ|^(lags+1) on the rest.
fn ar1_lags(rho: f64, lags: usize) -> (Vec<f64>, f64) {
    ((0..=lags).map(|d| rho.powi(d as i32)).collect(), rho.abs().powi(lags as i32 + 1))
}

/// A fault response rising to `level` with time constant `tau` frames.
fn rising(level: f64, tau: f64, n0: usize) -> Vec<f64> {
    (0..n0).map(|i| level * (1.0 - (-(i as f64 + 1.0) / tau).exp())).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// M(k) >= the tilted lower bound's table at every k, and eq. (16) at the
    /// lower metrics is at most eq. (16) at the exact ones.
    #[test]
    fn lower_metrics_lie_below_the_exact_first_order_ones(
        rho in -0.9f64..0.97,
        t in 2.0f64..6.0,
        level in 0.0f64..12.0,
        tau in 0.5f64..8.0,
        n0 in 1usize..25,
        n in 3u64..3000,
        lags in 30usize..200,
    ) {
        let means = rising(level, tau, n0);
        let exact = ar1_detection(1.0, rho, t, &means, n).unwrap();
        let (beta, tail) = ar1_lags(rho, lags.max(n0));
        let low = tilted_miss_lower_bound(&beta, &means, t).unwrap();
        let table = low.table(&beta, Some(tail), t, n);
        prop_assert_eq!(table.len() as u64, n);
        // Below 1e-40 the recursion's own floor is reached (it returned -0 for a true M(1) near 1e-65).
        for (k, (lower, truth)) in table.iter().zip(&exact.missed).enumerate().filter(|(_, (_, t))| **t >= 1e-40) {
            prop_assert!(*lower <= truth * (1.0 + 1e-9), "k = {}: lower {lower:e} above the truth {truth:e}", k + 1);
        }
        let fa_lower = union_lower_bound(&beta, Some(tail), t, n).unwrap();
        prop_assert!(fa_lower <= exact.false_alarm * (1.0 + 1e-9));
        let primary = FailureTime::geometric(1e-6, n).unwrap();
        let backup = FailureTime::geometric(2e-6, n).unwrap();
        let p = |fa: f64, m: Vec<f64>| regrouped(&primary, &backup, &FdiPerformance::tabulated(fa, m).unwrap()).unwrap().p_system();
        let (lower, truth) = (p(fa_lower, table), p(exact.false_alarm, exact.missed.clone()));
        prop_assert!(lower <= truth * (1.0 + 1e-9), "P_S,N lower {lower:e} above {truth:e}");
    }

    /// Botev's minimax value lies above the exact M(1) (and is never looser than 1).
    #[test]
    fn minimax_bound_lies_above_the_exact_first_order_miss(
        rho in -0.9f64..0.97,
        t in 2.0f64..6.0,
        level in 0.0f64..12.0,
        tau in 0.5f64..8.0,
        n0 in 1usize..30,
    ) {
        let means = rising(level, tau, n0);
        let exact = ar1_detection(1.0, rho, t, &means, 3).unwrap().missed[0];
        let (beta, _) = ar1_lags(rho, n0.max(3));
        if let Some(bound) = minimax_miss_bound(&beta, &means, t).unwrap() {
            prop_assert!(bound >= exact * (1.0 - 1e-9), "minimax {bound:e} below the truth {exact:e}");
            prop_assert!(bound <= 1.0);
        }
    }

    /// Independent frames: M(1) is the product of the frames' stay probabilities.
    #[test]
    fn tilted_lower_bound_lies_below_the_independent_product(
        t in 1.0f64..6.0,
        level in 0.0f64..12.0,
        tau in 0.5f64..8.0,
        n0 in 1usize..40,
    ) {
        let means = rising(level, tau, n0);
        let mut beta = vec![0.0; n0];
        beta[0] = 1.0;
        let truth: f64 = means.iter().map(|&m| prob_inside(t, m, 1.0)).product();
        let low = tilted_miss_lower_bound(&beta, &means, t).unwrap();
        prop_assert!(low.value <= truth * (1.0 + 1e-12), "{} > {truth}", low.value);
    }
}

/// How tight the lower bound is where frames decide: within 0.7 of the truth
/// for a single frame 5σ out; each further frame far out costs its own
/// factor (measured 0.399 for three independent frames 4σ, 5σ and 6σ out).
#[test]
fn tilted_lower_bound_tightness_where_frames_decide() {
    let one = tilted_miss_lower_bound(&[1.0], &[7.0], 2.0).unwrap();
    let truth = prob_inside(2.0, 7.0, 1.0);
    assert!(one.value > 0.7 * truth, "{} against {truth}", one.value / truth);
    let means = [6.0, 7.0, 8.0];
    let low = tilted_miss_lower_bound(&[1.0, 0.0, 0.0], &means, 2.0).unwrap();
    let truth: f64 = means.iter().map(|&m| prob_inside(2.0, m, 1.0)).product();
    assert!(low.value > 0.39 * truth, "{} against {truth}: {}", low.value, low.value / truth);
}

/// How much tighter Botev's minimax value is than the half-space bound, on
/// AR(1) residuals against the exact M(1) (a regression of the measured
/// ratios: bound / truth, measured 1.000, 1.209, 2.401, 5.964, 2.287 with
/// the half-space bound at 8.2, 559, 24.7, 1348, 6.9).
#[test]
fn minimax_bound_tightness_on_correlated_residuals() {
    let cases = [
        (0.0, 2.0, 7.0, 3usize, 1.001),
        (0.5, 3.0, 6.0, 10, 1.22),
        (0.9, 3.0, 5.0, 20, 2.41),
        (0.9, 3.0, 5.0, 40, 5.97),
        (0.97, 3.0, 4.0, 40, 2.29),
    ];
    for (rho, t, level, n0, ratio) in cases {
        let beta: Vec<f64> = (0..n0.max(3)).map(|d| f64::powi(rho, d as i32)).collect();
        let means: Vec<f64> = (0..n0).map(|i| level * (1.0 - (-(i as f64 + 1.0) / 3.0).exp())).collect();
        let exact = ar1_detection(1.0, rho, t, &means, 3).unwrap().missed[0];
        let minimax = minimax_miss_bound(&beta, &means, t).unwrap().unwrap();
        let halfspace = halfspace_miss_bound(&beta, &means, t).unwrap().value;
        assert!(minimax >= exact && minimax <= ratio * exact, "ρ {rho}, N0 {n0}: {}", minimax / exact);
        assert!(minimax < halfspace, "ρ {rho}, N0 {n0}: minimax {minimax:e}, half-space {halfspace:e}");
    }
}

/// The lags with their tail bound: the bound holds at lags beyond those
/// returned (checked against the lags themselves, computed far out), and a
/// residual of independent frames needs none.
#[test]
fn autocovariance_tail_bounds_the_later_lags() {
    let sys = StateSpace::new(
        mat![[0.95, 0.2], [-0.3, 0.6]].as_ref(),
        mat![[0.4, 0.0, 0.2], [0.1, 0.3, 0.0]].as_ref(),
        mat![[1.0, 0.5]].as_ref(),
        mat![[0.2, 0.1, 1.0]].as_ref(),
        0.01,
    )
    .unwrap();
    let r = Residual::new(sys).unwrap();
    let (beta, tail) = r.autocovariances_with_tail(3, 360_000).unwrap();
    let tail = tail.expect("a two-state residual has a tail bound");
    assert!(tail <= fdcert_certify::TAIL_TARGET, "{tail}");
    let far = r.autocovariances(beta.len() + 400).unwrap();
    for (d, b) in far.iter().enumerate().skip(beta.len()) {
        assert!(b.abs() / far[0] <= tail, "lag {d}: {} above {tail}", b.abs() / far[0]);
    }
    for (a, b) in beta.iter().zip(&far) {
        assert!((a - b).abs() <= 1e-12 * far[0], "{a} vs {b}");
    }
}

/// The table's factors are those of its formula: M_low(k) = M_low(1)
/// Π_{j<k} P(|y| <= H − |m_j|) with the tilt's means m_j = Σ_l β_(j+l) a_l in
/// the frames before the failure (to the rounding allowance).
#[test]
fn the_lower_table_multiplies_the_pre_fault_frames_factors() {
    let (rho, t) = (0.9f64, 3.0);
    let means = rising(5.5, 3.0, 20);
    let (beta, tail) = ar1_lags(rho, 400);
    let low = tilted_miss_lower_bound(&beta, &means, t).unwrap();
    let table = low.table(&beta, Some(tail), t, 60);
    let mut product = low.value;
    for (j, m) in table.iter().enumerate() {
        assert!((m - product).abs() <= 1e-9 * product, "k = {}: {m:e} against {product:e}", j + 1);
        let mean: f64 = low.tilt.iter().enumerate().map(|(i, a)| beta[j + 1 + i] * a).sum();
        product *= prob_inside(t - mean.abs(), 0.0, 1.0);
    }
    // The conditional means matter: near the failure the factors are well below 1 − P(|y| > H).
    assert!(table[1] / table[0] < 0.99 * prob_inside(t, 0.0, 1.0), "{:e} {:e}", table[0], table[1]);
}
