//! Descriptor systems against their transfer function C (zE − A)⁻¹ B + D,
//! evaluated from the pencil itself (a real 2n × 2n solve at z on the unit
//! circle), which never forms the reduction.

use fdcert_linsys::faer::linalg::solvers::Solve;
use fdcert_linsys::faer::{Mat, MatRef, mat};
use fdcert_linsys::{LinsysError, descriptor_to_state_space, frequency_response};
use proptest::prelude::*;

/// (re, im) of C (zE − A)⁻¹ B + D at z = e^{jω}, from the pencil.
fn pencil_response(
    a: MatRef<'_, f64>,
    e: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    omega: f64,
) -> (Mat<f64>, Mat<f64>) {
    let (n, m) = (a.nrows(), b.ncols());
    let (co, si) = (omega.cos(), omega.sin());
    // [[cos·E − A, −sin·E], [sin·E, cos·E − A]] [Xr; Xi] = [B; 0].
    let big = Mat::from_fn(2 * n, 2 * n, |i, j| {
        let (bi, bj, ii, jj) = (i / n, j / n, i % n, j % n);
        match (bi, bj) {
            (0, 0) | (1, 1) => co * e[(ii, jj)] - a[(ii, jj)],
            (0, 1) => -si * e[(ii, jj)],
            _ => si * e[(ii, jj)],
        }
    });
    let rhs = Mat::from_fn(2 * n, m, |i, j| if i < n { b[(i, j)] } else { 0.0 });
    let x = big.partial_piv_lu().solve(&rhs);
    let xr = Mat::from_fn(n, m, |i, j| x[(i, j)]);
    let xi = Mat::from_fn(n, m, |i, j| x[(n + i, j)]);
    (c * &xr + d, c * &xi)
}

/// Checks the reduced system's response against the pencil's at three frequencies.
fn agrees(a: MatRef<'_, f64>, e: MatRef<'_, f64>, b: MatRef<'_, f64>, c: MatRef<'_, f64>, d: MatRef<'_, f64>) -> f64 {
    let sys = descriptor_to_state_space(a, e, b, c, d, 0.1).unwrap();
    let omegas = [0.3, 1.1, 2.5];
    let reduced = frequency_response(&sys, &omegas).unwrap();
    let mut worst = 0.0f64;
    for (w, g) in omegas.iter().zip(&reduced) {
        let (re, im) = pencil_response(a, e, b, c, d, *w);
        for i in 0..re.nrows() {
            for j in 0..re.ncols() {
                let scale = 1.0 + re[(i, j)].hypot(im[(i, j)]);
                worst = worst.max((g[(i, j)].re - re[(i, j)]).abs() / scale);
                worst = worst.max((g[(i, j)].im - im[(i, j)]).abs() / scale);
            }
        }
    }
    worst
}

#[test]
fn an_invertible_e_keeps_every_state() {
    let (a, e) = (mat![[0.5, 0.2], [-0.1, 0.3]], mat![[2.0, 0.5], [0.0, 1.0]]);
    let (b, c, d) = (mat![[1.0], [0.5]], mat![[1.0, -1.0]], mat![[0.2]]);
    let sys = descriptor_to_state_space(a.as_ref(), e.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.1).unwrap();
    assert_eq!(sys.n_states(), 2);
    assert!(agrees(a.as_ref(), e.as_ref(), b.as_ref(), c.as_ref(), d.as_ref()) < 1e-12);
}

#[test]
fn a_singular_e_of_index_one_drops_the_algebraic_states() {
    // x₂ = 0.4 x₁ − u is algebraic; y = x₁ + x₂ feeds u through.
    let (a, e) = (mat![[0.6, 0.3], [0.4, -1.0]], mat![[1.0, 0.0], [0.0, 0.0]]);
    let (b, c, d) = (mat![[1.0], [-1.0]], mat![[1.0, 1.0]], mat![[0.0]]);
    let sys = descriptor_to_state_space(a.as_ref(), e.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.1).unwrap();
    assert_eq!(sys.n_states(), 1);
    // By hand: x₁⁺ = (0.6 + 0.3·0.4) x₁ + (1 − 0.3) u, y = 1.4 x₁ − u.
    assert!((sys.a()[(0, 0)] - 0.72).abs() < 1e-14);
    assert!((sys.d()[(0, 0)] + 1.0).abs() < 1e-14);
    assert!((sys.b()[(0, 0)] * sys.c()[(0, 0)] - 0.7 * 1.4).abs() < 1e-14);
    assert!(agrees(a.as_ref(), e.as_ref(), b.as_ref(), c.as_ref(), d.as_ref()) < 1e-12);
}

#[test]
fn an_impulsive_system_and_bad_shapes_are_refused() {
    // E singular and A₂₂ = 0: x₂ is not determined (not index one).
    let (a, e) = (mat![[0.5, 1.0], [1.0, 0.0]], mat![[1.0, 0.0], [0.0, 0.0]]);
    let (b, c, d) = (mat![[1.0], [0.0]], mat![[1.0, 0.0]], mat![[0.0]]);
    let err = descriptor_to_state_space(a.as_ref(), e.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.1).unwrap_err();
    assert!(matches!(err, LinsysError::NotIndexOne { .. }), "{err}");
    let wrong = mat![[1.0]];
    let err =
        descriptor_to_state_space(a.as_ref(), wrong.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.1).unwrap_err();
    assert!(matches!(err, LinsysError::DimensionMismatch { what: "E", .. }), "{err}");
    let nan = mat![[1.0, f64::NAN], [0.0, 1.0]];
    assert!(descriptor_to_state_space(a.as_ref(), nan.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.1).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// E = P diag(σ₁, σ₂, 0) Q and A = P Ã Q with Ã₃₃ away from 0: random
    /// index-one systems in random coordinates.
    #[test]
    fn random_index_one_systems_keep_their_transfer_function(
        p in prop::collection::vec(-0.4f64..0.4, 9),
        q in prop::collection::vec(-0.4f64..0.4, 9),
        at in prop::collection::vec(-1.0f64..1.0, 9),
        a33 in 0.5f64..2.0,
        sigma in (0.3f64..3.0, 0.3f64..3.0),
        bc in prop::collection::vec(-1.0f64..1.0, 10),
    ) {
        let near_identity = |v: &[f64]| Mat::from_fn(3, 3, |i, j| f64::from(u8::from(i == j)) + v[3 * i + j]);
        let (pm, qm) = (near_identity(&p), near_identity(&q));
        let mut atilde = Mat::from_fn(3, 3, |i, j| at[3 * i + j]);
        atilde[(2, 2)] = a33;
        let s = Mat::from_fn(3, 3, |i, j| if i == j { [sigma.0, sigma.1, 0.0][i] } else { 0.0 });
        let (a, e) = (&pm * &atilde * &qm, &pm * &s * &qm);
        let b = Mat::from_fn(3, 2, |i, j| bc[2 * i + j]);
        let c = Mat::from_fn(1, 3, |_, j| bc[6 + j]);
        let d = mat![[bc[9], 0.0]];
        let sys = descriptor_to_state_space(a.as_ref(), e.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.1).unwrap();
        prop_assert_eq!(sys.n_states(), 2);
        let worst = agrees(a.as_ref(), e.as_ref(), b.as_ref(), c.as_ref(), d.as_ref());
        prop_assert!(worst < 1e-10, "worst relative error {worst}");
    }
}
