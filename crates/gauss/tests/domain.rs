//! Every public entry point over the whole input space, extremes included
//! (0, 1e±300, subnormals, correlations a rounding away from ±1, huge N):
//! a result is a probability in [0, 1] or a typed error — never NaN, never
//! out of range, never a panic.

use fdcert_gauss::{
    ar1_false_alarm, box_escape, box_stay, box3_escape, bvn_upper, extended_sidak_bound, prob_inside, prob_outside,
    sidak_bound, third_order_sidak_bound,
};
use proptest::prelude::*;

/// A positive number spread over the whole exponent range, with the edges.
fn magnitude() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-320.0f64..308.0).prop_map(|e| 10f64.powf(e)),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        Just(f64::MAX),
        Just(1.0),
    ]
}

/// A correlation in (-1, 1), often within a rounding of ±1.
fn correlation() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1.0f64..1.0,
        (-16.0f64..-1.0, any::<bool>()).prop_map(|(e, neg)| if neg {
            -(1.0 - 10f64.powf(e))
        } else {
            1.0 - 10f64.powf(e)
        }),
        Just(1.0 - f64::EPSILON),
        Just(-1.0 + f64::EPSILON),
        Just(0.0),
    ]
}

fn frames() -> impl Strategy<Value = u64> {
    prop_oneof![2u64..10, 10u64..1_000_000, Just(u64::MAX), Just(1u64 << 53)]
}

fn probability(r: Result<f64, fdcert_gauss::GaussError>, what: &str) -> Result<(), TestCaseError> {
    if let Ok(v) = r {
        prop_assert!((0.0..=1.0).contains(&v), "{what} = {v}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    #[test]
    fn bounds_are_probabilities_or_errors(beta0 in magnitude(), rho1 in correlation(), rho2 in correlation(),
                                          threshold in magnitude(), n in frames()) {
        let beta1 = rho1 * beta0;
        probability(extended_sidak_bound(beta0, beta1, threshold, n), "extended Sidak")?;
        probability(third_order_sidak_bound(beta0, beta1, rho2 * beta0, threshold, n), "third-order Sidak")?;
        probability(ar1_false_alarm(beta0, beta1, threshold, n), "AR(1) false alarm")?;
        probability(sidak_bound(prob_outside(threshold, 0.0, beta0.sqrt()), n), "Sidak")?;
    }

    #[test]
    fn normal_probabilities_are_probabilities(t in magnitude(), m in -1e300f64..1e300, s in magnitude(), rho in correlation()) {
        for (what, v) in [
            ("prob_inside", prob_inside(t, m, s)),
            ("prob_outside", prob_outside(t, m, s)),
            ("box_escape", box_escape(t.min(1e3), rho)),
            ("box_stay", box_stay(t.min(1e3), rho)),
            ("bvn_upper", bvn_upper(m.clamp(-1e3, 1e3), -t.min(1e3), rho)),
        ] {
            prop_assert!((0.0..=1.0).contains(&v), "{what}({t:e}, {m:e}, {s:e}, {rho}) = {v}");
        }
    }

}

proptest! {
    // Each trivariate evaluation is a nested integral (milliseconds).
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn trivariate_escape_is_a_probability(t in 1e-3f64..40.0, rho1 in correlation(), rho2 in correlation()) {
        // Only where the 3x3 Toeplitz covariance is positive semidefinite.
        prop_assume!((1.0 - rho2) * (1.0 + rho2 - 2.0 * rho1 * rho1) >= 0.0);
        let v = box3_escape(t, rho1, rho2);
        prop_assert!((0.0..=1.0).contains(&v), "box3_escape({t}, {rho1}, {rho2}) = {v}");
    }
}
/// The case proptest found: t = 5.3e-118 σ with ρ1 = ρ2 = 1 − 2.2e-16.  Three
/// frames all inside is ~1e-337, and P(two inside) − P(two inside, third out)
/// came out one ulp negative, so the bound was ln of a negative: NaN.  The
/// true Q3 underflows, so the bound is 1.
#[test]
fn a_third_frame_that_rounds_past_the_second_gives_a_bound_of_one() {
    let (beta0, rho) = (3.5424244701817455e234, 0.9999999999999998);
    assert_eq!(third_order_sidak_bound(beta0, rho * beta0, rho * beta0, 1.0, 3), Ok(1.0));
    assert_eq!(third_order_sidak_bound(beta0, rho * beta0, rho * beta0, 1.0, 1000), Ok(1.0));
}
