//! Invariants of the duplex analysis (seed 002), as proptest properties.

use fdcert_reliability::{FailureTime, FdiPerformance, SingleFrame, approximate, closed_form, exact_sum, regrouped};
use proptest::prelude::*;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs())
}

/// Log-uniform probabilities from 1e-12 to 1.
fn tiny_to_one() -> impl Strategy<Value = f64> {
    (-12.0..0.0f64).prop_map(|e| 10f64.powf(e))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn exact_and_regrouped_forms_agree(q1 in tiny_to_one(), q2 in tiny_to_one(), p_f in tiny_to_one(),
                                       p_d in tiny_to_one(), n0 in 1u64..30, n in 1u64..400) {
        let (a, b) = (FailureTime::geometric(q1, n).unwrap(), FailureTime::geometric(q2, n).unwrap());
        let fdi = FdiPerformance::iid(SingleFrame { p_f, p_d }, n0, n).unwrap();
        let e = exact_sum(&a, &b, &fdi).unwrap();
        let r = regrouped(&a, &b, &fdi).unwrap();
        let c = closed_form(q1, q2, p_f, p_d, n0, n).unwrap();
        prop_assert!(close(e.p_system(), r.p_system(), 1e-12), "(14) {:e} vs (16) {:e}", e.p_system(), r.p_system());
        prop_assert!(close(e.missed_detection, c.missed_detection, 1e-12));
        prop_assert!(close(e.detected_or_early, c.detected_or_early, 1e-12),
            "D+E: sum {:e} vs closed {:e}", e.detected_or_early, c.detected_or_early);
        for t in [e.missed_detection, e.false_alarm, e.detected_or_early, r.both_fail,
                  r.false_alarm_backup_fails, r.missed_backup_healthy, e.p_system()] {
            prop_assert!((0.0..=1.0).contains(&t));
        }
        // No FDI beats the hardware floor of eq. (16).
        prop_assert!(e.p_system() >= r.both_fail * (1.0 - 1e-14));
    }

    #[test]
    fn p_system_grows_with_missed_detections(q in tiny_to_one(), p_f in tiny_to_one(), p_d in 0.0..1.0f64,
                                             scale in 0.0..1.0f64, n0 in 1u64..30, n in 1u64..100_000) {
        // P_D enters only through the missed-detection sum, with a positive weight.
        let base = closed_form(q, q, p_f, p_d, n0, n).unwrap().p_system();
        let better_detection = closed_form(q, q, p_f, p_d + (1.0 - p_d) * scale, n0, n).unwrap().p_system();
        prop_assert!(better_detection <= base * (1.0 + 1e-13), "{better_detection:e} > {base:e}");
    }

    #[test]
    fn p_system_grows_with_false_alarms_where_they_are_rare(
        nq in 1e-9..0.1f64, np_f in 1e-12..0.5f64, p_d in 0.0..1.0f64, scale in 0.0..1.0f64,
        n0 in 1u64..30, n in 1u64..100_000,
    ) {
        // Not monotone in general: a false alarm also pre-empts a later missed
        // detection, and with P̂_F near 1 that gain wins (e.g. P_F = 1, P_D = 0).
        // Where P̂_F <= 0.4 and q̂ <= 0.1 the false-alarm term dominates.
        let (q, p_f) = (nq / n as f64, np_f / n as f64);
        let base = closed_form(q, q, p_f, p_d, n0, n).unwrap().p_system();
        let fewer_alarms = closed_form(q, q, p_f * scale, p_d, n0, n).unwrap().p_system();
        prop_assert!(fewer_alarms <= base * (1.0 + 1e-13), "{fewer_alarms:e} > {base:e}");
    }

    #[test]
    fn approximation_error_is_within_eq_26(q in tiny_to_one(), p_f in tiny_to_one(), p_d in 0.0..1.0f64,
                                            n0 in 1u64..30, n in 1u64..2000) {
        let a = FailureTime::geometric(q, n).unwrap();
        let fdi = FdiPerformance::iid(SingleFrame { p_f, p_d }, n0, n).unwrap();
        let exact = exact_sum(&a, &a, &fdi).unwrap().p_system();
        let approx = approximate(&a, &a, &fdi).unwrap();
        // Only the missed-detection term is approximated, by at most P̂_F of itself.
        let third = fdi.missed(1) * a.fails_within() * a.survives();
        let bound = approx.missed_term_error_bound * third + 1e-13 * exact;
        prop_assert!((approx.p_system - exact).abs() <= bound, "{:e} vs {exact:e}, bound {bound:e}", approx.p_system);
    }
}
