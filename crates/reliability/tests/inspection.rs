//! The inspection interval (latent backup failures carried from flight to
//! flight) against two independent computations: the chain's closed form in
//! mpmath at 60 digits (testdata/reliability/inspection.json, made by
//! testdata/gen/inspection.py), and a frame-by-frame enumeration of the
//! physical model that never forms the per-flight quantities.

use fdcert_reliability::{
    FailureTime, FdiPerformance, Flight, IntervalTerms, ReliabilityError, SingleFrame, exact_sum, latent_interval,
};
use proptest::prelude::*;
use serde_json::Value;

const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata/reliability/inspection.json");
    serde_json::from_str(&std::fs::read_to_string(path).expect("reference file")).unwrap()
}

/// Relative error against a [hi, lo] reference.
fn rel(got: f64, want: &Value) -> f64 {
    let (hi, lo) = (want[0].as_f64().unwrap(), want[1].as_f64().unwrap());
    if hi == 0.0 { got.abs() } else { (((got - hi) - lo) / hi).abs() }
}

fn check(label: &str, got: &IntervalTerms, want: &Value, tol: f64) -> f64 {
    let mut worst = 0.0f64;
    for (key, value) in [
        ("expected_failures", got.expected_failures),
        ("average_per_flight", got.average_per_flight),
        ("first_flight", got.first_flight),
        ("last_flight", got.last_flight),
        ("latent_at_last", got.latent_at_last),
    ] {
        let e = rel(value, &want[key]);
        assert!(e <= tol, "{label} {key}: {value:e} vs {}, relative error {e:e} > {tol:e}", want[key]);
        worst = worst.max(e);
    }
    worst
}

#[test]
fn the_chain_matches_its_closed_form_in_mpmath() {
    let doc = reference();
    let mut worst = 0.0f64;
    for (i, case) in doc["chain"].as_array().unwrap().iter().enumerate() {
        let f = |k: &str| case[k].as_f64().unwrap();
        let flight = Flight::new(
            f("primary_fails"),
            f("backup_fails"),
            f("missed_detection"),
            f("false_alarm"),
            f("common_cause"),
        )
        .unwrap();
        let flights = case["flights"].as_u64().unwrap();
        let got = latent_interval(&flight, flights).unwrap();
        // The documented accuracy: (2M + 8) unit roundoffs.
        let tol = (2 * flights + 8) as f64 * UNIT_ROUNDOFF;
        worst = worst.max(check(&format!("chain case {i}"), &got, &case["expect"], tol) / tol);
    }
    println!("worst error / documented bound: {worst:.3}");
}

#[test]
fn the_duplex_example_matches_mpmath() {
    let doc = reference();
    for case in doc["window"].as_array().unwrap() {
        let f = |k: &str| case[k].as_f64().unwrap();
        let n = case["frames"].as_u64().unwrap();
        let law = FailureTime::geometric(f("q"), n).unwrap();
        let fdi =
            FdiPerformance::iid(SingleFrame { p_f: f("p_f"), p_d: f("p_d") }, case["n0"].as_u64().unwrap(), n).unwrap();
        let flight = Flight::from_window(&law, &law, &fdi).unwrap();
        let got = latent_interval(&flight, case["flights"].as_u64().unwrap()).unwrap();
        // The flight's inputs are sums over 360000 frames (exact_sum: a few ulp each).
        check(&format!("H/σ = {}", f("threshold")), &got, &case["expect"], 1e-12);
    }
}

#[test]
fn one_flight_is_the_window_analysis() {
    let law = FailureTime::geometric(3e-4, 500).unwrap();
    let backup = FailureTime::geometric(7e-4, 500).unwrap();
    let fdi = FdiPerformance::iid(SingleFrame { p_f: 2e-4, p_d: 0.4 }, 5, 500).unwrap();
    let one = latent_interval(&Flight::from_window(&law, &backup, &fdi).unwrap(), 1).unwrap();
    let p = exact_sum(&law, &backup, &fdi).unwrap().p_system();
    assert!((one.expected_failures / p - 1.0).abs() < 1e-15, "{:e} vs {p:e}", one.expected_failures);
    assert_eq!(one.first_flight, one.last_flight);
    assert_eq!(one.latent_at_last, 0.0);
    // The same metrics as a table take the O(N) sum instead of the closed form.
    let table = FdiPerformance::tabulated(fdi.false_alarm(), (1..=500).map(|k| fdi.missed(k)).collect()).unwrap();
    let (closed, summed) = (
        latent_interval(&Flight::from_window(&law, &backup, &fdi).unwrap(), 50).unwrap(),
        latent_interval(&Flight::from_window(&law, &backup, &table).unwrap(), 50).unwrap(),
    );
    assert!((closed.expected_failures / summed.expected_failures - 1.0).abs() < 1e-13);
}

/// The duplex model of one inspection interval with IID decisions.
#[derive(Debug, Clone, Copy)]
struct Model {
    q1: f64,
    q2: f64,
    qc: f64,
    p_f: f64,
    p_d: f64,
    n0: usize,
    n: usize,
    flights: usize,
}

/// The physical model frame by frame, with IID decisions: per-frame shock
/// `qc` (fails the system), primary failure `q1`, backup failure `q2`, then
/// the decision (alarm with `p_f` on a healthy primary, `p_d` on a failed
/// one).  A switch with the backup failed, or N0 frames without an alarm
/// after a primary failure, fail the system; a failure pending at the end of
/// the flight is resolved with the frames after it (the paper's M(k) runs
/// past the window).  Returns the expected failures over `flights` flights.
fn enumerate_frames(model: &Model) -> f64 {
    let Model { q1, q2, qc, p_f, p_d, n0, n, flights } = *model;
    // State of an unfailed flight: [healthy primary; failed primary after c quiet decisions (c < N0);
    // switched], each with the backup ok (index 0) or failed (1; never for switched).
    #[derive(Clone)]
    struct Frame {
        healthy: [f64; 2],
        failed: Vec<[f64; 2]>,
        switched: f64,
    }
    let mut start = [1.0, 0.0]; // P[flight starts in H], P[in L]
    let mut total = 0.0;
    for _ in 0..flights {
        let mut s = Frame { healthy: start, failed: vec![[0.0; 2]; n0], switched: 0.0 };
        let mut fails = 0.0;
        for _ in 0..n {
            let mut next = Frame { healthy: [0.0; 2], failed: vec![[0.0; 2]; n0], switched: 0.0 };
            let live = 1.0 - qc;
            fails += qc * (s.healthy.iter().sum::<f64>() + s.failed.iter().flatten().sum::<f64>() + s.switched);
            // Switched: only the backup matters now.
            fails += live * s.switched * q2;
            next.switched += live * s.switched * (1.0 - q2);
            // Backup failures of this frame, for the unswitched states.
            let backup = |p: [f64; 2]| [p[0] * (1.0 - q2), p[1] + p[0] * q2];
            for b in 0..2 {
                // Healthy primary: fails now (then decides with P_D), or decides with P_F.
                let h = backup(s.healthy)[b] * live;
                let (stays, breaks) = (h * (1.0 - q1), h * q1);
                let decide = |p: f64, alarm: f64, fails: &mut f64, next: &mut Frame, quiet: &mut f64| {
                    if b == 1 {
                        *fails += p * alarm;
                    } else {
                        next.switched += p * alarm;
                    }
                    *quiet = p * (1.0 - alarm);
                };
                let mut quiet = 0.0;
                decide(stays, p_f, &mut fails, &mut next, &mut quiet);
                next.healthy[b] += quiet;
                decide(breaks, p_d, &mut fails, &mut next, &mut quiet);
                if n0 == 1 {
                    fails += quiet
                } else {
                    next.failed[1][b] += quiet
                }
                for c in 1..n0 {
                    let p = backup(s.failed[c])[b] * live;
                    decide(p, p_d, &mut fails, &mut next, &mut quiet);
                    if c + 1 == n0 { fails += quiet } else { next.failed[c + 1][b] += quiet }
                }
            }
            s = next;
        }
        // Pending failures after the window: missed after N0 - c more quiet decisions.
        let mut to_healthy = s.switched + s.healthy[0];
        for (c, p) in s.failed.iter().enumerate().skip(1) {
            let missed = (1.0 - p_d).powi((n0 - c) as i32);
            fails += (p[0] + p[1]) * missed + p[1] * (1.0 - missed);
            to_healthy += p[0] * (1.0 - missed);
        }
        total += fails;
        start = [to_healthy + fails, s.healthy[1]];
    }
    total
}

/// The chain for the same model, from the window analysis of one flight.
fn chain(model: &Model) -> f64 {
    let Model { q1, q2, qc, p_f, p_d, n0, n, flights } = *model;
    let n = n as u64;
    let (a, b) = (FailureTime::geometric(q1, n).unwrap(), FailureTime::geometric(q2, n).unwrap());
    let fdi = FdiPerformance::iid(SingleFrame { p_f, p_d }, n0 as u64, n).unwrap();
    let f = Flight::from_window(&a, &b, &fdi).unwrap();
    let f = f.with_common_cause(0.0 - (n as f64 * (-qc).ln_1p()).exp_m1()).unwrap();
    latent_interval(&f, flights as u64).unwrap().expected_failures
}

#[test]
fn frame_enumeration_agrees_on_a_hand_picked_case() {
    let model = Model { q1: 0.01, q2: 0.02, qc: 0.0, p_f: 0.01, p_d: 0.5, n0: 3, n: 30, flights: 6 };
    let (e, c) = (enumerate_frames(&model), chain(&model));
    assert!((e / c - 1.0).abs() < 1e-12, "{e:e} vs {c:e}");
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.log10()..hi.log10()).prop_map(|e| 10f64.powf(e))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn frame_enumeration_agrees_with_the_chain(
        q1 in log_uniform(1e-4, 0.2), q2 in log_uniform(1e-4, 0.2), shock in 0usize..2, qc in log_uniform(1e-4, 1e-2),
        p_f in log_uniform(1e-4, 0.3), p_d in 0.0..1.0f64, n0 in 1usize..5, extra in 0usize..40, flights in 1usize..9,
    ) {
        let qc = if shock == 0 { 0.0 } else { qc };
        let model = Model { q1, q2, qc, p_f, p_d, n0, n: n0 + extra, flights };
        let (e, c) = (enumerate_frames(&model), chain(&model));
        prop_assert!((e / c - 1.0).abs() < 1e-11, "frames {e:e} vs chain {c:e}");
    }

    /// The module doc's proof: raising either FDI metric never lowers E_M,
    /// so upper bounds on the metrics give an upper bound.
    #[test]
    fn expected_failures_never_fall_when_a_metric_rises(
        q1 in log_uniform(1e-10, 0.5), q2 in log_uniform(1e-10, 0.5), missed_share in 0.0..1.0f64,
        p_f in log_uniform(1e-12, 1.0), qc in log_uniform(1e-12, 1e-2), raise_missed in 0.0..2.0f64,
        raise_false_alarm in 0.0..2.0f64, flights in 1u64..3000,
    ) {
        let base = Flight::new(q1, q2, q1 * missed_share, p_f, qc).unwrap();
        let raised = Flight::new(
            q1, q2, (base.missed_detection() * (1.0 + raise_missed)).min(q1), (p_f * (1.0 + raise_false_alarm)).min(1.0), qc,
        ).unwrap();
        let rounding = 2.0 * (2 * flights + 8) as f64 * UNIT_ROUNDOFF;
        let (lo, hi) = (latent_interval(&base, flights).unwrap(), latent_interval(&raised, flights).unwrap());
        prop_assert!(hi.expected_failures >= lo.expected_failures * (1.0 - rounding),
            "raised {:e} < base {:e}", hi.expected_failures, lo.expected_failures);
        let bound = latent_interval(&base.with_metrics_raised(1e-6), flights).unwrap();
        prop_assert!(bound.expected_failures >= lo.expected_failures * (1.0 - rounding));
    }
}

#[test]
fn bad_inputs_are_named() {
    let ok = Flight::new(1e-3, 1e-3, 1e-4, 0.1, 0.0).unwrap();
    assert!(matches!(latent_interval(&ok, 0), Err(ReliabilityError::InvalidParameter { name: "flights", .. })));
    assert!(matches!(
        Flight::new(1e-3, 1e-3, 2e-3, 0.1, 0.0),
        Err(ReliabilityError::InvalidParameter { name: "missed_detection", .. })
    ));
    assert!(matches!(
        Flight::new(1e-3, f64::NAN, 0.0, 0.1, 0.0),
        Err(ReliabilityError::InvalidParameter { name: "backup_fails", .. })
    ));
    let weibull = FailureTime::discrete_weibull(1e-3, 2.0, 10).unwrap();
    let geometric = FailureTime::geometric(1e-3, 10).unwrap();
    let fdi = FdiPerformance::iid(SingleFrame { p_f: 1e-3, p_d: 0.5 }, 2, 10).unwrap();
    assert_eq!(
        Flight::from_window(&geometric, &weibull, &fdi).unwrap_err(),
        ReliabilityError::NotMemoryless { what: "backup" }
    );
}

#[test]
fn the_approximations_validity_measure_bounds_the_deviation_of_the_missed_detection() {
    // IID decisions: the deviation of missed(k) from missed(1) over the window
    // is at most P̂_F (seed 002 eq. (26)), which is what the function returns.
    let iid = FdiPerformance::iid(SingleFrame { p_f: 1e-4, p_d: 0.3 }, 5, 2000).unwrap();
    assert_eq!(iid.horizon(), 2000);
    let first = iid.missed(1);
    let deviation = (1..=2000).map(|k| ((iid.missed(k) - first) / first).abs()).fold(0.0, f64::max);
    assert!(deviation > 0.0 && deviation <= iid.approximation_deviation());
    assert_eq!(iid.approximation_deviation(), iid.false_alarm());
    // Tabulated metrics: the deviation itself, here |0.12 − 0.1| / 0.1.
    let table = FdiPerformance::tabulated(1e-3, vec![0.1, 0.12, 0.09]).unwrap();
    assert_eq!(table.horizon(), 3);
    assert!((table.approximation_deviation() - 0.2).abs() < 1e-12);
}

#[test]
fn a_flight_keeps_the_probabilities_it_was_given() {
    let f = Flight::new(1e-3, 2e-3, 4e-4, 1e-5, 3e-7).unwrap();
    assert_eq!((f.primary_fails(), f.backup_fails(), f.common_cause()), (1e-3, 2e-3, 3e-7));
    assert!(Flight::new(1e-3, 2e-3, 2e-3, 1e-5, 0.0).is_err(), "P[M_N] above q̂1");
}
