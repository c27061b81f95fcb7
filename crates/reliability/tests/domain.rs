//! The duplex analysis over the whole input space, extremes included: every
//! result is a finite probability in [0, 1] (never −0, NaN or out of range)
//! or a typed error, never a panic.

use fdcert_reliability::{FailureTime, ThresholdDuplex, closed_form};
use proptest::prelude::*;

/// Any number, the awkward ones often.
fn anything() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-320.0f64..308.0).prop_map(|e| 10f64.powf(e)),
        (-320.0f64..308.0).prop_map(|e| -(10f64.powf(e))),
        Just(0.0),
        Just(-0.0),
        Just(1.0),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        0.0f64..1.0,
    ]
}

fn count() -> impl Strategy<Value = u64> {
    prop_oneof![Just(0u64), 1u64..100, 100u64..10_000_000, Just(u64::MAX)]
}

fn probability(v: f64, what: &str) -> Result<(), TestCaseError> {
    prop_assert!((0.0..=1.0).contains(&v) && !(v == 0.0 && v.is_sign_negative()), "{what} = {v:e}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    #[test]
    fn closed_form_is_a_probability_or_an_error(q1 in anything(), q2 in anything(), p_f in anything(),
                                                p_d in anything(), n0 in count(), n in count()) {
        if let Ok(t) = closed_form(q1, q2, p_f, p_d, n0, n) {
            probability(t.p_system(), "P_S,N")?;
            probability(t.missed_detection, "missed detection term")?;
            probability(t.false_alarm, "false alarm term")?;
        }
    }

    #[test]
    fn threshold_evaluation_is_a_probability_or_an_error(q in 0.0f64..1.0, h in anything(), f in anything(),
                                                         n0 in 1u64..100, n in 1u64..1_000_000) {
        let Ok(duplex) = ThresholdDuplex::new(q, q, n0, n) else { return Ok(()) };
        if let Ok(e) = duplex.evaluate(h, f) {
            probability(e.p_system, "P_S,N")?;
            probability(e.p_f_hat, "hat P_F")?;
            probability(e.p_d_hat, "hat P_D")?;
        }
    }

    /// A discrete Weibull law of any shape is a pmf over 1..=N+1: finite, in [0, 1], summing to 1
    /// (a huge β once made k^β - (k-1)^β = inf - inf, a NaN where nothing was left to fail).
    #[test]
    fn discrete_weibull_is_a_pmf_for_every_shape(
        q in prop_oneof![Just(0.0), Just(1.0), 0.0f64..1.0],
        beta in anything(),
        n in 1u64..2000,
    ) {
        let Ok(law) = FailureTime::discrete_weibull(q, beta, n) else { return Ok(()) };
        let mut total = 0.0;
        for k in 1..=n + 1 {
            let p = law.pmf(k);
            probability(p, "pmf")?;
            total += p;
        }
        prop_assert!((total - 1.0).abs() < 1e-9, "total {total} for q = {q:e}, beta = {beta:e}");
        probability(law.fails_within(), "fails within")?;
        probability(law.survives(), "survives")?;
    }
}
