//! P_S,N and its terms against an independent mpmath evaluation of seed 002
//! eqs. (14), (16), (A1), (A2) at 30 digits (testdata/reliability/duplex.json,
//! made by testdata/gen/reliability.py).

use fdcert_reliability::{
    ExactTerms, FailureTime, FdiPerformance, JointFailureTimes, RegroupedTerms, SingleFrame, closed_form,
    correlated_exact, correlated_regrouped, exact_sum, regrouped,
};
use serde_json::Value;

fn cases() -> Vec<Value> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata/reliability/duplex.json");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).expect("reference file")).unwrap();
    doc["cases"].as_array().unwrap().clone()
}

fn list(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// Relative error against a [hi, lo] reference.
fn rel(got: f64, want: &Value) -> f64 {
    let (hi, lo) = (want[0].as_f64().unwrap(), want[1].as_f64().unwrap());
    if hi == 0.0 { got.abs() } else { (((got - hi) - lo) / hi).abs() }
}

fn check(label: &str, case: &Value, exact: &ExactTerms, split: &RegroupedTerms, tol: f64) -> f64 {
    let pairs = [
        ("missed_detection", exact.missed_detection),
        ("false_alarm", exact.false_alarm),
        ("detected_or_early", exact.detected_or_early),
        ("p_system", exact.p_system()),
        ("both_fail", split.both_fail),
        ("false_alarm_backup_fails", split.false_alarm_backup_fails),
        ("missed_backup_healthy", split.missed_backup_healthy),
    ];
    let mut worst = 0.0f64;
    for (key, got) in pairs {
        let e = rel(got, &case[key]);
        assert!(e <= tol, "{label} {key}: {got:e} vs {}, relative error {e:e}", case[key]);
        worst = worst.max(e);
    }
    worst
}

#[test]
fn duplex_terms_match_mpmath() {
    let mut worst = 0.0f64;
    for case in cases() {
        let kind = case["kind"].as_str().unwrap();
        match kind {
            "pmf" => {
                let p1 = FailureTime::from_pmf(list(&case["primary"])).unwrap();
                let p2 = FailureTime::from_pmf(list(&case["backup"])).unwrap();
                let fdi = FdiPerformance::tabulated(case["fdi_false_alarm"].as_f64().unwrap(), list(&case["missed"]))
                    .unwrap();
                let (e, r) = (exact_sum(&p1, &p2, &fdi).unwrap(), regrouped(&p1, &p2, &fdi).unwrap());
                worst = worst.max(check(kind, &case, &e, &r, 1e-13));
            }
            "geometric_iid" | "weibull_iid" => {
                let n = case["n"].as_u64().unwrap();
                let n0 = case["n0"].as_u64().unwrap();
                let single = SingleFrame { p_f: case["p_f"].as_f64().unwrap(), p_d: case["p_d"].as_f64().unwrap() };
                let fdi = FdiPerformance::iid(single, n0, n).unwrap();
                let (p1, p2) = if kind == "weibull_iid" {
                    let (q, beta) = (case["q"].as_f64().unwrap(), case["beta"].as_f64().unwrap());
                    let w = FailureTime::discrete_weibull(q, beta, n).unwrap();
                    (w.clone(), w)
                } else {
                    let (q1, q2) = (case["q1"].as_f64().unwrap(), case["q2"].as_f64().unwrap());
                    (FailureTime::geometric(q1, n).unwrap(), FailureTime::geometric(q2, n).unwrap())
                };
                let (e, r) = (exact_sum(&p1, &p2, &fdi).unwrap(), regrouped(&p1, &p2, &fdi).unwrap());
                worst = worst.max(check(kind, &case, &e, &r, 1e-13));
                if let (Some(q1), Some(q2)) = (p1.per_frame_q(), p2.per_frame_q()) {
                    let c = closed_form(q1, q2, single.p_f, single.p_d, n0, n).unwrap();
                    worst = worst.max(check("closed_form", &case, &c, &r, 1e-13));
                }
            }
            "correlated" => {
                let joint = JointFailureTimes::new(list(&case["joint"])).unwrap();
                let fdi = FdiPerformance::tabulated(case["fdi_false_alarm"].as_f64().unwrap(), list(&case["missed"]))
                    .unwrap();
                let (e, r) = (correlated_exact(&joint, &fdi).unwrap(), correlated_regrouped(&joint, &fdi).unwrap());
                worst = worst.max(check(kind, &case, &e, &r, 1e-13));
                assert!(rel(r.p_system(), &case["p_system_a2"]) < 1e-13);
            }
            other => panic!("unknown case kind {other}"),
        }
    }
    eprintln!("duplex terms: worst relative error {worst:.2e} against mpmath");
}
