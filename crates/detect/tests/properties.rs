//! Properties of the decision functions (proptest).

use fdcert_detect::*;
use fdcert_linsys::faer::mat;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The up-down counter's first-alarm probability is a distribution
    /// function in k and grows with the exceedance probability.
    #[test]
    fn counter_alarm_probability_is_monotone(p in 0.0..1.0f64, dp in 0.0..0.2f64, up in 1u32..4, tau in 1u32..8) {
        let c = UpDownCounter::new(1.0, f64::from(up), 1.0, f64::from(tau), Some(0.0)).unwrap();
        let lo = c.first_alarm_probabilities(p, 40, 1.0).unwrap();
        let hi = c.first_alarm_probabilities((p + dp).min(1.0), 40, 1.0).unwrap();
        prop_assert!(lo.windows(2).all(|w| w[1] >= w[0] - 1e-15));
        prop_assert!(lo.iter().all(|x| (0.0..=1.0 + 1e-12).contains(x)));
        prop_assert!(lo.iter().zip(&hi).all(|(a, b)| *b >= *a - 1e-12));
    }

    /// The SPRT statistic is the log-likelihood ratio: feeding the midpoint
    /// of the two signatures leaves it at zero, and it is antisymmetric in
    /// the residual about that midpoint.
    #[test]
    fn sprt_statistic_is_the_log_likelihood_ratio(m1 in -3.0..3.0f64, m0 in -3.0..3.0f64, var in 0.1..4.0f64, x in -5.0..5.0f64) {
        prop_assume!((m1 - m0).abs() > 1e-3);
        let t = (1e6, -1e6);
        let mut s = Sprt::new(vec![0], &[m1], &[m0], mat![[var]].as_ref(), t).unwrap();
        let mid = 0.5 * (m1 + m0);
        s.step(&[mid]).unwrap();
        prop_assert!(s.statistic().abs() < 1e-12 * (1.0 + m1.abs() + m0.abs()).powi(2) / var);
        let mut a = s.clone();
        let mut b = s.clone();
        a.step(&[mid + x]).unwrap();
        b.step(&[mid - x]).unwrap();
        prop_assert!((a.statistic() + b.statistic()).abs() < 1e-9 * (1.0 + a.statistic().abs()));
        // The exact LLR of N(m1, var) against N(m0, var) at mid + x.
        let y = mid + x;
        let llr = ((y - m0).powi(2) - (y - m1).powi(2)) / (2.0 * var);
        prop_assert!((a.statistic() - llr).abs() < 1e-9 * (1.0 + llr.abs()));
    }

    /// The WSSR statistic stays between 0 and the largest weighted square seen.
    #[test]
    fn wssr_statistic_is_a_weighted_average(values in prop::collection::vec(-5.0..5.0f64, 1..50), alpha in 0.0..0.99f64) {
        let mut w = WssrTrigger::new(vec![0], mat![[2.0]].as_ref(), alpha, 1e9).unwrap();
        let mut biggest = 0.0f64;
        for v in values {
            w.step(&[v]).unwrap();
            biggest = biggest.max(v * v / 2.0);
            prop_assert!(w.statistic() >= 0.0 && w.statistic() <= biggest * (1.0 + 1e-12));
        }
    }
}
