//! The brackets against independent references computed outside the
//! library (testdata/gen/brackets.py: numpy/scipy importance sampling and
//! exact recursions, its own autocovariances; testdata/certify/brackets.json):
//! the N-step false alarm of 39 stationary residuals and the box probability
//! of 41 faulty windows.  Each reference is an estimate with a 95 % interval;
//! with some 160 comparisons, about 8 of those intervals would miss the
//! truth, so every check uses the interval widened to 4 standard errors
//! (each misses with probability 6e-5), fixed before the comparison.  The
//! test prints the brackets' measured tightness.

use fdcert_certify::{halfspace_miss_bound, minimax_miss_bound, tilted_miss_lower_bound};
use fdcert_gauss::{extended_sidak_bound, prob_outside, third_order_sidak_bound, union_lower_bound};
use serde_json::Value;

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata/certify/brackets.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// The reference's value and its interval widened from 1.96 to 4 standard errors.
fn widened(case: &Value) -> (f64, f64, f64) {
    let (v, lo, hi) =
        (case["value"].as_f64().unwrap(), case["ci_low"].as_f64().unwrap(), case["ci_high"].as_f64().unwrap());
    let k = 4.0 / 1.96;
    (v, v - k * (v - lo), v + k * (hi - v))
}

#[test]
fn false_alarm_brackets_hold_the_reference_values() {
    let r = reference();
    let (mut worst_upper, mut worst_lower) = (1.0f64, 1.0f64);
    for case in r["union"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let beta = numbers(&case["beta"]);
        let (h, n) = (case["threshold"].as_f64().unwrap(), case["frames"].as_u64().unwrap());
        let (value, low, high) = widened(case);
        let lower = union_lower_bound(&beta, None, h, n).unwrap();
        let upper = if n == 1 {
            prob_outside(h, 0.0, beta[0].sqrt())
        } else if n == 2 {
            extended_sidak_bound(beta[0], beta[1], h, n).unwrap()
        } else {
            extended_sidak_bound(beta[0], beta[1], h, n)
                .unwrap()
                .min(third_order_sidak_bound(beta[0], beta[1], beta[2], h, n).unwrap())
        };
        assert!(lower <= high, "{name}: lower {lower:e} above the reference {value:e} (interval to {high:e})");
        assert!(upper >= low, "{name}: upper {upper:e} below the reference {value:e} (interval from {low:e})");
        worst_upper = worst_upper.max(upper / value);
        worst_lower = worst_lower.min(lower / value);
    }
    eprintln!(
        "false alarm over {} residuals: upper/reference at most {worst_upper:.4}, lower/reference at least {worst_lower:.4}",
        r["union"].as_array().unwrap().len()
    );
}

#[test]
fn missed_detection_brackets_hold_the_reference_values() {
    let r = reference();
    let (mut worst_upper, mut worst_lower, mut worst_halfspace) = (1.0f64, 1.0f64, 1.0f64);
    for case in r["box"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let (beta, means) = (numbers(&case["beta"]), numbers(&case["means"]));
        let h = case["threshold"].as_f64().unwrap();
        let (value, low, high) = widened(case);
        let lower = tilted_miss_lower_bound(&beta, &means, h).unwrap().value;
        let halfspace = halfspace_miss_bound(&beta, &means, h).unwrap().value;
        let upper = minimax_miss_bound(&beta, &means, h).unwrap().map_or(halfspace, |m| m.min(halfspace));
        assert!(lower <= high, "{name}: lower {lower:e} above the reference {value:e} (interval to {high:e})");
        assert!(upper >= low, "{name}: upper {upper:e} below the reference {value:e} (interval from {low:e})");
        worst_upper = worst_upper.max(upper / value);
        worst_halfspace = worst_halfspace.max(halfspace / value);
        worst_lower = worst_lower.min(lower / value);
    }
    eprintln!(
        "missed detection over {} windows: upper/reference at most {worst_upper:.4} (half-space alone {worst_halfspace:.4}), lower/reference at least {worst_lower:.3e}",
        r["box"].as_array().unwrap().len()
    );
}
