//! The lower bound on the N-step false alarm against the exact AR(1) false
//! alarm (an independent algorithm: the Nyström recursion of the alarm-free
//! density) and the exact independent-frames value, over random inputs.

use fdcert_gauss::{GaussError, ar1_false_alarm, prob_outside, sidak_bound, union_lower_bound};
use proptest::prelude::*;

/// β_0 … β_lags of a unit-variance AR(1) residual and the bound |ρ|^(lags+1) on the rest.
fn ar1_lags(rho: f64, lags: usize) -> (Vec<f64>, f64) {
    ((0..=lags).map(|d| rho.powi(d as i32)).collect(), rho.abs().powi(lags as i32 + 1))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Lower bound <= truth, for either sign of ρ, short and long windows,
    /// with and without the tail; and within 1 % of it where alarms are rare,
    /// the lags reach a correlation of 1e-3 and |ρ| <= 0.5.  (A scan over ρ, T
    /// and N with N p1 <= 0.01 measured the worst ratio 0.9994 there, 0.949 for
    /// |ρ| <= 0.8, 0.684 for 0.9 and 0.548 for 0.95: clustered exceedances.)
    #[test]
    fn union_lower_bound_lies_below_the_ar1_truth(
        rho in -0.95..0.97f64, t in 1.0..5.5f64, n in 1u64..3000, lags in 2usize..60, with_tail: bool,
    ) {
        let exact = ar1_false_alarm(1.0, rho, t, n).unwrap();
        let (beta, tail) = ar1_lags(rho, lags);
        let lower = union_lower_bound(&beta, with_tail.then_some(tail), t, n).unwrap();
        prop_assert!(lower <= exact * (1.0 + 1e-9), "lower {lower:e} above the truth {exact:e}");
        let rare = n as f64 * prob_outside(t, 0.0, 1.0) <= 0.01;
        if rare && with_tail && tail <= 1e-3 && rho.abs() <= 0.5 {
            prop_assert!(lower >= 0.99 * exact, "lower {lower:e} against {exact:e}: ratio {}", lower / exact);
        }
    }
}

/// Independent frames: below 1 - (1 - p)^N, and the larger of the two bounds
/// is within the Dawson–Sankoff ratio where alarms are frequent.
#[test]
fn union_lower_bound_of_independent_frames() {
    for (t, n) in [(3.0, 10u64), (3.0, 1000), (2.0, 100), (4.5, 360_000), (6.0, 360_000)] {
        let exact = sidak_bound(prob_outside(t, 0.0, 1.0), n).unwrap();
        let lower = union_lower_bound(&[1.0, 0.0, 0.0], Some(0.0), t, n).unwrap();
        assert!(lower <= exact, "t {t} n {n}: {lower} > {exact}");
        assert!(lower >= 0.75 * exact, "t {t} n {n}: {lower} against {exact}");
    }
    // Without the tail only the three frames the lags reach count: exact for them.
    let three = sidak_bound(prob_outside(3.0, 0.0, 1.0), 3).unwrap();
    let lower = union_lower_bound(&[1.0, 0.0, 0.0], None, 3.0, 1000).unwrap();
    assert!(lower <= three && lower >= three * (1.0 - 1e-9));
}

/// One and two frames are exact (to the terms' evaluation error).
#[test]
fn union_lower_bound_is_exact_for_one_and_two_frames() {
    let p = prob_outside(2.5, 0.0, 1.0);
    let one = union_lower_bound(&[1.0], None, 2.5, 1).unwrap();
    assert!((one / p - 1.0).abs() < 1e-9);
    let two = union_lower_bound(&[1.0, 0.6], None, 2.5, 2).unwrap();
    let exact = ar1_false_alarm(1.0, 0.6, 2.5, 2).unwrap();
    assert!((two / exact - 1.0).abs() < 1e-9 && two <= exact);
}

#[test]
fn union_lower_bound_names_bad_inputs() {
    let name = |r: Result<f64, GaussError>| match r {
        Err(GaussError::InvalidParameter { name, .. }) => name,
        Err(GaussError::LengthMismatch { what, .. }) => what,
        other => panic!("expected an error, got {other:?}"),
    };
    assert_eq!(name(union_lower_bound(&[0.0, 0.0, 0.0], None, 1.0, 5)), "beta0");
    assert_eq!(name(union_lower_bound(&[1.0, 1.0, 0.5], None, 1.0, 5)), "beta");
    assert_eq!(name(union_lower_bound(&[1.0, 0.5, f64::NAN], None, 1.0, 5)), "beta");
    assert_eq!(name(union_lower_bound(&[1.0, 0.5], None, 1.0, 5)), "beta");
    assert_eq!(name(union_lower_bound(&[1.0, 0.5, 0.2], Some(1.0), 1.0, 5)), "tail");
    assert_eq!(name(union_lower_bound(&[1.0, 0.5, 0.2], None, 0.0, 5)), "threshold");
    assert_eq!(name(union_lower_bound(&[1.0, 0.5, 0.2], None, 1.0, 0)), "n");
    assert_eq!(union_lower_bound(&[1.0, 0.5, 0.2], None, f64::INFINITY, 5).unwrap(), 0.0);
}
