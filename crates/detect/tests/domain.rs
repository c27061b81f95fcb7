//! The decision logic's exact computations over the whole input space:
//! probabilities in [0, 1] or typed errors, never NaN, a panic or a hang.

use fdcert_detect::{UpDownCounter, wald_thresholds};
use proptest::prelude::*;

fn anything() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-320.0f64..308.0).prop_map(|e| 10f64.powf(e)),
        (-320.0f64..308.0).prop_map(|e| -(10f64.powf(e))),
        Just(0.0),
        Just(1.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        0.0f64..1.0,
        (1u32..20).prop_map(f64::from),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn counter_false_alarm_is_a_probability_or_an_error(up in anything(), down in anything(), level in anything(),
                                                        floor in anything(), p in anything(), unit in anything(),
                                                        steps in prop_oneof![0usize..200, Just(usize::MAX), Just(1usize << 40)]) {
        let Ok(counter) = UpDownCounter::new(1.0, up, down, level, Some(-floor.abs())) else { return Ok(()) };
        if let Ok(out) = counter.first_alarm_probabilities(p, steps, unit) {
            prop_assert!(out.iter().all(|v| (0.0..=1.0 + 1e-12).contains(v)), "{out:?}");
        }
    }

    #[test]
    fn wald_thresholds_are_finite_or_an_error(alpha in prop_oneof![anything(), Just(5e-324), Just(1e-320)],
                                             beta in prop_oneof![anything(), Just(5e-324)]) {
        if let Ok((hi, lo)) = wald_thresholds(alpha, beta) {
            prop_assert!(hi.is_finite() && lo.is_finite() && hi > lo, "{hi} {lo}");
        }
    }
}
