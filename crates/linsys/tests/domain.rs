//! The steady-state solvers over the whole input space, extremes included:
//! a result is finite (a covariance, a stabilising gain, a norm) or a typed
//! error — never NaN, never a panic, never a hang.

use fdcert_linsys::faer::Mat;
use fdcert_linsys::{StateSpace, dlyap, h2_norm, kalman_steady_state};
use proptest::prelude::*;

/// Matrix entries: ordinary, huge, tiny, zero, and the non-finite ones.
fn entry() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -1.5f64..1.5,
        1 => (-300.0f64..300.0).prop_map(|e| 10f64.powf(e)),
        1 => (-300.0f64..300.0).prop_map(|e| -(10f64.powf(e))),
        1 => Just(0.0),
        1 => Just(1.0),
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
    ]
}

fn matrix(n: usize, m: usize) -> impl Strategy<Value = Mat<f64>> {
    proptest::collection::vec(entry(), n * m).prop_map(move |v| Mat::from_fn(n, m, |i, j| v[i * m + j]))
}

fn finite(m: &Mat<f64>) -> bool {
    (0..m.nrows()).all(|i| (0..m.ncols()).all(|j| m[(i, j)].is_finite()))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, ..ProptestConfig::default() })]

    #[test]
    fn lyapunov_and_h2_are_finite_or_errors(a in matrix(2, 2), b in matrix(2, 1), c in matrix(1, 2)) {
        let q = &b * b.transpose();
        if let Ok(x) = dlyap(a.as_ref(), q.as_ref()) {
            prop_assert!(finite(&x), "dlyap gave {x:?}");
        }
        if let Ok(sys) = StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), Mat::zeros(1, 1).as_ref(), 1.0)
            && let Ok(h) = h2_norm(&sys)
        {
            prop_assert!(h.is_finite() && h >= 0.0, "h2 = {h}");
        }
    }

    #[test]
    fn kalman_is_stabilising_and_finite_or_an_error(a in matrix(2, 2), c in matrix(1, 2), g in matrix(2, 1), r in entry()) {
        let q = &g * g.transpose();
        let r = Mat::from_fn(1, 1, |_, _| r);
        if let Ok(k) = kalman_steady_state(a.as_ref(), c.as_ref(), q.as_ref(), r.as_ref()) {
            prop_assert!(finite(&k.p) && finite(&k.predictor_gain), "{k:?}");
            prop_assert!(k.closed_loop_radius < 1.0 && k.residual.is_finite(), "{k:?}");
        }
    }
}

/// The case proptest found: X_11 = B_1² underflows while C_1 = 3.6e283, so
/// C X Cᵀ formed from the computed X lost every digit (it came out negative,
/// and the H2 norm NaN; with B_1's sign flipped it came out positive and 88
/// orders of magnitude too small).  The balanced computation gives
/// |C_1 B_1 + C_2 B_2|: the terms k ≥ 1 of Σ‖C A^k B‖² are below 1e-200 of it.
#[test]
fn badly_scaled_states_give_the_true_h2_norm() {
    for b1 in [-7.23958139331496e-196, 7.23958139331496e-196] {
        let a = Mat::from_fn(2, 2, |i, j| if (i, j) == (0, 0) { -2.54070379632273e-192 } else { 0.0 });
        let b = Mat::from_fn(2, 1, |i, _| [b1, 0.6313752305989119][i]);
        let c = Mat::from_fn(1, 2, |_, j| [3.613093786936298e283, 0.7326289379442688][j]);
        let sys = StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), Mat::zeros(1, 1).as_ref(), 1.0).unwrap();
        let exact = (c[(0, 0)] * b[(0, 0)] + c[(0, 1)] * b[(1, 0)]).abs();
        let h = h2_norm(&sys).unwrap();
        assert!((h - exact).abs() <= 1e-14 * exact, "B_1 = {b1}: h2 = {h:e}, exact {exact:e}");
    }
}
