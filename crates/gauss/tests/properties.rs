//! Invariants of the bivariate and bound functions, as proptest properties.
//! Failing inputs are kept in proptest-regressions/ beside this file.

use fdcert_gauss::{
    any_outside_upper_bound, ar1_false_alarm, box_escape, box_stay, box3_escape, bvn_upper, extended_sidak_bound,
    norm_sf, prob_both_outside, prob_inside, prob_outside, sidak_bound, third_order_sidak_bound,
};
use proptest::prelude::*;

/// Relative slack for comparisons between independently computed values:
/// two results each within 1e-12 of the truth.
const SLACK: f64 = 4e-12;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= SLACK * a.abs().max(b.abs())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn bvn_is_symmetric_in_h_and_k(h in -8.0..12.0f64, k in -8.0..12.0f64, rho in -0.999..0.999f64) {
        prop_assert_eq!(bvn_upper(h, k, rho), bvn_upper(k, h, rho));
    }

    #[test]
    fn bvn_lies_within_the_frechet_bounds(h in -8.0..12.0f64, k in -8.0..12.0f64, rho in -0.999..0.999f64) {
        let p = bvn_upper(h, k, rho);
        let upper = norm_sf(h).min(norm_sf(k));
        // Q(h) + Q(k) - 1, formed from its small side (Q(h) - Φ(k) cancels when both are near 1).
        let lower = if h < 0.0 { norm_sf(k) - fdcert_gauss::norm_cdf(h) } else { norm_sf(h) - fdcert_gauss::norm_cdf(k) };
        let lower = lower.max(0.0);
        prop_assert!(p <= upper * (1.0 + SLACK), "{p:e} > {upper:e}");
        prop_assert!(p >= lower * (1.0 - SLACK), "{p:e} < {lower:e}");
    }

    #[test]
    fn bvn_is_nondecreasing_in_rho(h in -6.0..10.0f64, k in -6.0..10.0f64, r1 in -0.999..0.999f64, r2 in -0.999..0.999f64) {
        let (lo, hi) = if r1 <= r2 { (r1, r2) } else { (r2, r1) };
        let (a, b) = (bvn_upper(h, k, lo), bvn_upper(h, k, hi));
        prop_assert!(a <= b * (1.0 + SLACK), "Slepian: P(rho={lo}) = {a:e} > P(rho={hi}) = {b:e}");
    }

    #[test]
    fn bvn_splits_the_marginal(h in -8.0..12.0f64, k in -8.0..12.0f64, rho in -0.999..0.999f64) {
        // P(X > h) = P(X > h, Y > k) + P(X > h, Y <= k), the second as P(X > h, -Y > -k).
        let sum = bvn_upper(h, k, rho) + bvn_upper(h, -k, -rho);
        prop_assert!(close(sum, norm_sf(h)), "{sum:e} vs {:e}", norm_sf(h));
    }

    #[test]
    fn box_probabilities_add_up(t in 1e-3..20.0f64, rho in -0.999_999..0.999_999f64) {
        let sum = box_stay(t, rho) + box_escape(t, rho);
        prop_assert!(close(sum, prob_inside(t, 0.0, 1.0)), "{sum:e} vs {:e}", prob_inside(t, 0.0, 1.0));
    }

    #[test]
    fn interval_probabilities_add_up(eps in 0.0..50.0f64, mean in -50.0..50.0f64, sd in 0.01..20.0f64) {
        let sum = prob_inside(eps, mean, sd) + prob_outside(eps, mean, sd);
        prop_assert!((sum - 1.0).abs() <= 4e-16, "{sum}");
    }

    #[test]
    fn extended_sidak_is_below_sidak_for_positive_correlation(
        rho in 0.0..0.999f64, t in 0.5..12.0f64, n in 2u64..10_000_000, b0 in 0.1..10.0f64,
    ) {
        let threshold = t * b0.sqrt();
        let ext = extended_sidak_bound(b0, rho * b0, threshold, n).unwrap();
        let sid = sidak_bound(prob_outside(threshold, 0.0, b0.sqrt()), n).unwrap();
        prop_assert!((0.0..=1.0).contains(&ext) && (0.0..=1.0).contains(&sid));
        prop_assert!(ext <= sid * (1.0 + SLACK), "extended {ext:e} > Sidak {sid:e}");
    }

    #[test]
    fn bounds_are_probabilities(rho in -0.999..0.999f64, t in 0.01..40.0f64, n in 2u64..u64::MAX / 2) {
        let ext = extended_sidak_bound(1.0, rho, t, n).unwrap();
        prop_assert!((0.0..=1.0).contains(&ext), "{ext}");
        let sid = sidak_bound(prob_outside(t, 0.0, 1.0), n).unwrap();
        prop_assert!((0.0..=1.0).contains(&sid), "{sid}");
    }
}

proptest! {
    // Each case runs the trivariate integral and, for the AR(1) truth, a
    // Nyström recursion: fewer cases.
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// For an AR(1) residual (β2 = β1²/β0) with β1 >= 0, the bounds are
    /// ordered above the truth: exact <= third order <= extended <= Sidak.
    #[test]
    fn ar1_truth_lies_below_the_ordered_bounds(rho in 0.0..0.95f64, t in 1.5..5.5f64, n in 3u64..400) {
        let exact = ar1_false_alarm(1.0, rho, t, n).unwrap();
        let third = third_order_sidak_bound(1.0, rho, rho * rho, t, n).unwrap();
        let ext = extended_sidak_bound(1.0, rho, t, n).unwrap();
        let sid = sidak_bound(prob_outside(t, 0.0, 1.0), n).unwrap();
        prop_assert!(exact <= third * (1.0 + SLACK), "exact {exact:e} > third {third:e}");
        prop_assert!(third <= ext * (1.0 + SLACK), "third {third:e} > extended {ext:e}");
        prop_assert!(ext <= sid * (1.0 + SLACK), "extended {ext:e} > Sidak {sid:e}");
    }

    /// More frames can only add alarms; a higher threshold can only remove them.
    #[test]
    fn bounds_grow_with_frames_and_shrink_with_threshold(
        rho in 0.0..0.99f64, t in 1.0..9.0f64, dt in 0.0..1.0f64, n in 3u64..1_000_000, dn in 0u64..1_000_000,
    ) {
        let (t2, n2) = (t + dt, n + dn);
        for (name, f) in [
            ("extended", &(|t: f64, n: u64| extended_sidak_bound(1.0, rho, t, n).unwrap()) as &dyn Fn(f64, u64) -> f64),
            ("third", &|t: f64, n: u64| third_order_sidak_bound(1.0, rho, rho * rho, t, n).unwrap()),
        ] {
            prop_assert!(f(t, n) <= f(t, n2) * (1.0 + SLACK), "{name} decreases with n");
            prop_assert!(f(t2, n) <= f(t, n) * (1.0 + SLACK), "{name} increases with T");
        }
    }

    /// {|X1| <= t, |X2| <= t, |X3| > t} lies inside {|X2| <= t, |X3| > t}.
    #[test]
    fn three_frame_escape_is_below_the_two_frame_one(rho1 in -0.99..0.99f64, c in -0.99..0.99f64, t in 0.5..9.0f64) {
        // ρ2 from a valid conditional correlation c = (ρ2 - ρ1²)/(1 - ρ1²).
        let rho2 = rho1 * rho1 + c * (1.0 - rho1 * rho1);
        let e3 = box3_escape(t, rho1, rho2);
        let e2 = box_escape(t, rho1);
        prop_assert!(e3 >= 0.0 && e3 <= e2 * (1.0 + SLACK), "box3 {e3:e} > box {e2:e}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// Hunter's upper bound on P(some frame outside): with independent frames
    /// it lies above 1 − Π(1 − p_j) and equals it for one or two frames.
    #[test]
    fn any_outside_bound_covers_independent_frames(
        frames in prop::collection::vec((-2.0f64..2.0, 0.2f64..1.5, 0.1f64..3.0), 1..7),
    ) {
        let means: Vec<f64> = frames.iter().map(|f| f.0).collect();
        let sds: Vec<f64> = frames.iter().map(|f| f.1).collect();
        let eps: Vec<f64> = frames.iter().map(|f| f.2).collect();
        let m = frames.len();
        // 1 − Π(1 − p_j) without cancellation: −expm1(Σ ln(1 − p_j)).
        let exact = -(0..m).map(|j| (-prob_outside(eps[j], means[j], sds[j])).ln_1p()).sum::<f64>().exp_m1();
        let hi = any_outside_upper_bound(&means, &sds, &eps, &vec![0.0; m - 1]);
        prop_assert!(exact <= hi * (1.0 + SLACK), "m = {m}: {exact:e} above {hi:e}");
        if m <= 2 {
            prop_assert!((hi - exact).abs() <= SLACK * exact.max(1e-300) + 1e-15, "m = {m}: {hi:e} vs {exact:e}");
        }
    }

    /// Three consecutive frames of a stationary correlated sequence: the
    /// exact P(some frame outside) = p + (p − o) + P(in, in, out), the last
    /// from the trivariate integral `box3_escape` (another algorithm), lies
    /// below the bound 3p − 2o.
    #[test]
    fn any_outside_bound_covers_three_correlated_frames(
        t in 1.0f64..5.0,
        rho1 in -0.95f64..0.95,
        rho2 in -0.95f64..0.95,
    ) {
        prop_assume!((1.0 - rho2) * (1.0 + rho2 - 2.0 * rho1 * rho1) >= 1e-6);
        let p = prob_outside(t, 0.0, 1.0);
        let o = prob_both_outside([t, 0.0, 1.0], [t, 0.0, 1.0], rho1);
        let exact = 2.0 * p - o + box3_escape(t, rho1, rho2);
        let hi = any_outside_upper_bound(&[0.0; 3], &[1.0; 3], &[t; 3], &[rho1, rho1]);
        prop_assert!(exact <= hi * (1.0 + 1e-10), "t = {t}, ρ = ({rho1}, {rho2}): {exact:e} above {hi:e}");
    }
}
