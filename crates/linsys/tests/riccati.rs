//! The Kalman solver against high-precision solutions (testdata/linsys/dare.json,
//! made by testdata/gen/dare.py: the regular DAREX cases in filter form and
//! unstable-A systems with large covariances, Newton in mpmath at 60 digits),
//! and its refusals on the inputs peers reject: a non-symmetric R or Q, an
//! indefinite joint noise covariance, a singular R.

use fdcert_linsys::faer::mat;
use fdcert_linsys::{LinsysError, kalman_steady_state, kalman_steady_state_with_noise_input};
use serde_json::Value;

mod common;
use common::mat as mat_of;

#[test]
fn matches_high_precision_solutions() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata/linsys/dare.json");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    for case in doc["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let k = kalman_steady_state(
            mat_of(&case["a"]).as_ref(),
            mat_of(&case["c"]).as_ref(),
            mat_of(&case["q"]).as_ref(),
            mat_of(&case["r"]).as_ref(),
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        let p = mat_of(&case["p"]);
        let mut num = 0.0f64;
        let mut den = 0.0f64;
        for j in 0..p.ncols() {
            for i in 0..p.nrows() {
                num = num.max((k.p[(i, j)] - p[(i, j)]).abs());
                den = den.max(p[(i, j)].abs());
            }
        }
        let rel = num / den;
        let scipy = case["scipy_relative_error"].as_f64().unwrap();
        eprintln!("{name}: relative error {rel:.2e} (scipy {scipy:.2e}), residual {:.2e}", k.residual);
        assert!(rel <= 1e-13, "{name}: relative error {rel:e}");
        assert!(k.residual <= 1e-13, "{name}: residual {:e}", k.residual);
    }
}

#[test]
fn non_symmetric_covariances_are_rejected() {
    let a = mat![[0.9, 0.1], [0.0, 0.8]];
    let c = mat![[1.0, 0.0], [0.0, 1.0]];
    let q = mat![[1.0, 0.0], [0.0, 1.0]];
    let r_bad = mat![[1.0, 0.5], [0.0, 1.0]];
    let e = kalman_steady_state(a.as_ref(), c.as_ref(), q.as_ref(), r_bad.as_ref()).unwrap_err();
    assert!(
        matches!(e, LinsysError::NotSymmetric { what, asymmetry } if what.starts_with("R") && asymmetry > 0.1),
        "{e}"
    );
    let q_bad = mat![[1.0, 0.3], [0.0, 1.0]];
    let e = kalman_steady_state(a.as_ref(), c.as_ref(), q_bad.as_ref(), q.as_ref()).unwrap_err();
    assert!(matches!(e, LinsysError::NotSymmetric { what, .. } if what.starts_with("Q_w")), "{e}");
}

#[test]
fn indefinite_joint_noise_is_named_not_a_convergence_failure() {
    // Q − S R⁻¹ Sᵀ = 1 − 4 < 0: the doubling would break down.
    let one = mat![[1.0]];
    let s = mat![[2.0]];
    let e = kalman_steady_state_with_noise_input(
        mat![[0.5]].as_ref(),
        one.as_ref(),
        one.as_ref(),
        one.as_ref(),
        one.as_ref(),
        Some(s.as_ref()),
    )
    .unwrap_err();
    assert!(matches!(e, LinsysError::NotDefinite { min_eigenvalue, .. } if min_eigenvalue < -2.9), "{e}");
    let q_neg = mat![[-1.0]];
    let e = kalman_steady_state(mat![[0.5]].as_ref(), one.as_ref(), q_neg.as_ref(), one.as_ref()).unwrap_err();
    assert!(matches!(e, LinsysError::NotDefinite { what, .. } if what.starts_with("Q_w")), "{e}");
}

#[test]
fn singular_r_says_why_it_must_be_definite() {
    let a = mat![[0.9, 0.1], [0.0, 0.8]];
    let c = mat![[1.0, 0.0], [0.0, 1.0]];
    let q = mat![[1.0, 0.0], [0.0, 1.0]];
    for r in [mat![[0.0, 0.0], [0.0, 0.0]], mat![[1.0, 1.0], [1.0, 1.0]]] {
        let e = kalman_steady_state(a.as_ref(), c.as_ref(), q.as_ref(), r.as_ref()).unwrap_err();
        let text = e.to_string();
        assert!(matches!(e, LinsysError::NotDefinite { .. }), "{text}");
        assert!(text.contains("positive definite") && text.contains("inverts"), "{text}");
    }
}
