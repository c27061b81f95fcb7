//! Defining properties of the window matrices, Van Loan's covariance, the
//! LTV machinery and the LFT, on small hand-checkable systems.

use fdcert_linsys::faer::{Mat, mat};
use fdcert_linsys::{
    LtvSystem, StateSpace, augmented_observability, dlyap, input_toeplitz, noise_toeplitz, observability,
    propagate_moments, simulate, upper_lft, van_loan,
};

fn plant() -> StateSpace {
    StateSpace::new(
        mat![[0.9, 0.2], [-0.1, 0.7]].as_ref(),
        mat![[1.0, 0.0], [0.5, 1.0]].as_ref(),
        mat![[1.0, -1.0]].as_ref(),
        mat![[0.3, 0.0]].as_ref(),
        0.05,
    )
    .unwrap()
}

#[test]
fn window_matrices_reproduce_a_simulated_window() {
    // Seed 003 eq. (4-5) without noise: Y_p(k) = M_p x(k) + N_p U_p(k).
    let g = plant();
    let p = 4;
    let u = Mat::from_fn(2, p + 1, |i, k| ((i + 2 * k) as f64).sin());
    let x0 = [0.4, -1.2];
    let y = simulate(&g, &x0, u.as_ref()).unwrap().outputs;
    let mp = observability(g.a(), g.c(), p).unwrap();
    let np = input_toeplitz(g.a(), g.b(), g.c(), g.d(), p).unwrap();
    let up = Mat::from_fn(2 * (p + 1), 1, |r, _| u[(r % 2, r / 2)]);
    let yp = &mp * mat![[x0[0]], [x0[1]]] + &np * &up;
    for k in 0..=p {
        assert!((yp[(k, 0)] - y[(0, k)]).abs() < 1e-13, "k = {k}");
    }
    // Π_p with E = B: the same window driven through the noise channel, minus the direct term.
    let pi = noise_toeplitz(g.a(), g.b(), g.c(), p).unwrap();
    let diff = &np - &pi;
    for r in 0..=p {
        for c in 0..2 * (p + 1) {
            let expect = if r == c / 2 { g.d()[(0, c % 2)] } else { 0.0 };
            assert!((diff[(r, c)] - expect).abs() < 1e-15);
        }
    }
    let mbar = augmented_observability(g.a(), g.b(), g.c(), g.d(), p).unwrap();
    assert_eq!((mbar.nrows(), mbar.ncols()), ((p + 1) + 2 * (p + 1), 2 + 2 * (p + 1)));
    assert_eq!(mbar[(p + 1, 2)], 1.0);
}

#[test]
fn van_loan_matches_the_scalar_closed_form() {
    // ẋ = a x + w, E[w w] = q δ: Q_d = q (e^{2 a dt} - 1)/(2 a).
    let (a, q, dt) = (-0.7, 2.5, 0.3);
    let (ad, qd) = van_loan(mat![[a]].as_ref(), mat![[1.0]].as_ref(), mat![[q]].as_ref(), dt).unwrap();
    assert!((ad[(0, 0)] - (a * dt).exp()).abs() < 1e-15);
    let exact = q * (2.0 * a * dt).exp_m1() / (2.0 * a);
    assert!((qd[(0, 0)] / exact - 1.0).abs() < 1e-14, "{} vs {exact}", qd[(0, 0)]);
}

#[test]
fn ltv_with_constant_steps_is_the_lti_system() {
    let g = plant();
    let steps = (0..30).map(|_| [g.a().to_owned(), g.b().to_owned(), g.c().to_owned(), g.d().to_owned()]).collect();
    let ltv = LtvSystem::new(steps).unwrap();
    let u = Mat::from_fn(2, 30, |i, k| (k as f64 * 0.3 + i as f64).cos());
    let a = simulate(&g, &[1.0, 0.0], u.as_ref()).unwrap();
    let b = simulate(&ltv, &[1.0, 0.0], u.as_ref()).unwrap();
    assert_eq!(a, b);
    let long = Mat::zeros(2, 31);
    assert!(matches!(
        simulate(&ltv, &[1.0, 0.0], long.as_ref()),
        Err(fdcert_linsys::LinsysError::BeyondHorizon { step: 30, horizon: 30 })
    ));
}

#[test]
fn covariance_propagation_converges_to_the_lyapunov_solution() {
    let g = plant().select_inputs(&["u"]).unwrap();
    let t = 400;
    let m =
        propagate_moments(&g, &[0.0, 0.0], Mat::<f64>::zeros(2, 2).as_ref(), Mat::zeros(2, t).as_ref(), 0..2).unwrap();
    let x = dlyap(g.a(), (g.b() * g.b().transpose()).as_ref()).unwrap();
    let last = &m.state_cov[t];
    for i in 0..2 {
        for j in 0..2 {
            assert!((last[(i, j)] - x[(i, j)]).abs() < 1e-12 * x[(0, 0)].abs());
        }
    }
    // cov(y) = C P Cᵀ + D Dᵀ at the last step.
    let y = &m.output_cov[t - 1];
    let expect = g.c() * &m.state_cov[t - 1] * g.c().transpose() + g.d() * g.d().transpose();
    assert!((y[(0, 0)] - expect[(0, 0)]).abs() < 1e-13);
}

#[test]
fn lft_closes_the_uncertainty_loop() {
    // M: x⁺ = 0.5 x + w + d, z = x + 0.2 w, r = x; w = δ z.
    let m = StateSpace::new(
        mat![[0.5]].as_ref(),
        mat![[1.0, 1.0]].as_ref(),
        mat![[1.0], [1.0]].as_ref(),
        mat![[0.2, 0.0], [0.0, 0.0]].as_ref(),
        1.0,
    )
    .unwrap();
    let delta = 0.5;
    let g = upper_lft(&m, &[delta]).unwrap();
    // w = δ x / (1 - 0.2 δ): A = 0.5 + δ/(1 - 0.2 δ).
    assert!((g.a()[(0, 0)] - (0.5 + delta / (1.0 - 0.2 * delta))).abs() < 1e-15);
    assert_eq!((g.n_inputs(), g.n_outputs()), (1, 1));
}

#[test]
fn named_groups_select_and_append() {
    let g = plant().with_inputs(&[("u", 1), ("f", 1)]).unwrap();
    assert_eq!(g.input_range("f").unwrap(), 1..2);
    let only_f = g.select_inputs(&["f"]).unwrap();
    assert_eq!(only_f.b()[(1, 0)], 1.0);
    assert!(g.select_inputs(&["w"]).is_err());
    let gain = StateSpace::gain(mat![[2.0]].as_ref(), 0.05).unwrap().with_inputs(&[("v", 1)]).unwrap();
    // Both have an output group "y": appending must not silently merge them.
    assert!(g.append(&gain).is_err());
    let two = g.append(&gain.with_outputs(&[("r", 1)]).unwrap()).unwrap();
    assert_eq!(two.input_range("v").unwrap(), 2..3);
    assert_eq!(two.output_range("r").unwrap(), 1..2);
    assert!(g.clone().with_inputs(&[("u", 1)]).is_err());
}

/// Poles on the unit circle: the ZOH of 1/(s² + 1) has |λ| = 1 − 1.1e-16 in
/// floating point; every steady-state computation calls it unstable instead
/// of returning a huge finite covariance or H2 norm.
#[test]
fn marginal_systems_are_not_stable() {
    let (ad, bd) =
        fdcert_linsys::c2d_zoh(mat![[0.0, 1.0], [-1.0, 0.0]].as_ref(), mat![[0.0], [1.0]].as_ref(), 0.1).unwrap();
    let sys = StateSpace::new(ad.as_ref(), bd.as_ref(), mat![[1.0, 0.0]].as_ref(), mat![[0.0]].as_ref(), 0.1).unwrap();
    let not_stable = |e: fdcert_linsys::LinsysError| matches!(e, fdcert_linsys::LinsysError::NotStable { .. });
    assert!(not_stable(fdcert_linsys::h2_norm(&sys).unwrap_err()));
    assert!(not_stable(fdcert_linsys::autocovariances(&sys, 3).unwrap_err()));
    assert!(not_stable(fdcert_linsys::autocovariances_from_spectrum(&sys, 3, None).unwrap_err()));
    let q = &bd * bd.transpose();
    assert!(not_stable(fdcert_linsys::dlyap(ad.as_ref(), q.as_ref()).unwrap_err()));
    // Just inside the margin is still stable.
    let a = mat![[1.0 - 1e-9]];
    assert!(fdcert_linsys::dlyap(a.as_ref(), mat![[1.0]].as_ref()).is_ok());
}

/// An input sequence with every entry different (m × T).
fn inputs(m: usize, t: usize) -> Mat<f64> {
    Mat::from_fn(m, t, |i, k| ((3 * k + 7 * i) % 11) as f64 / 5.0 - 1.0)
}

#[test]
fn parallel_outputs_are_the_sum_and_selected_outputs_are_the_rows() {
    let p = plant();
    let other = StateSpace::new(
        mat![[0.5]].as_ref(),
        mat![[1.0, -2.0]].as_ref(),
        mat![[0.4]].as_ref(),
        mat![[0.0, 1.0]].as_ref(),
        0.05,
    )
    .unwrap();
    let u = inputs(2, 25);
    let sum = simulate(&p.parallel(&other).unwrap(), &[0.0; 3], u.as_ref()).unwrap();
    let (y1, y2) = (simulate(&p, &[0.0; 2], u.as_ref()).unwrap(), simulate(&other, &[0.0], u.as_ref()).unwrap());
    for k in 0..25 {
        assert!((sum.outputs[(0, k)] - y1.outputs[(0, k)] - y2.outputs[(0, k)]).abs() < 1e-13);
    }
    let mismatched_dt = StateSpace::gain(mat![[1.0, 1.0]].as_ref(), 0.1).unwrap();
    assert!(p.parallel(&mismatched_dt).is_err());

    let two = StateSpace::new(
        p.a(),
        p.b(),
        mat![[1.0, -1.0], [0.2, 0.6]].as_ref(),
        mat![[0.3, 0.0], [0.0, -0.4]].as_ref(),
        0.05,
    )
    .unwrap()
    .with_outputs(&[("y", 1), ("z", 1)])
    .unwrap();
    assert_eq!(two.output_groups().iter().map(|g| g.name.as_str()).collect::<Vec<_>>(), ["y", "z"]);
    let z = two.select_outputs(&["z"]).unwrap();
    assert_eq!(z.n_outputs(), 1);
    let (both, only_z) = (
        simulate(&two, &[0.0; 2], inputs(2, 10).as_ref()).unwrap(),
        simulate(&z, &[0.0; 2], inputs(2, 10).as_ref()).unwrap(),
    );
    for k in 0..10 {
        assert_eq!(only_z.outputs[(0, k)], both.outputs[(1, k)]);
    }
    assert!(two.select_outputs(&["w"]).is_err());
}

#[test]
fn the_windowed_output_is_the_weighted_sum_of_past_outputs() {
    use fdcert_linsys::{Dynamics, windowed_output_step};
    let p = plant();
    let weights = [0.5, -1.0, 0.25];
    let [a, b, c, d] = windowed_output_step(p.step(0).unwrap(), 0, &weights).unwrap();
    let w = StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), p.dt()).unwrap();
    assert_eq!((w.n_states(), Dynamics::n_outputs(&w)), (4, 1));
    let u = inputs(2, 30);
    let (y, s) = (simulate(&p, &[0.0; 2], u.as_ref()).unwrap(), simulate(&w, &[0.0; 4], u.as_ref()).unwrap());
    for k in 0..30 {
        let want: f64 = (0..3).filter(|&i| i <= k).map(|i| weights[i] * y.outputs[(0, k - i)]).sum();
        assert!((s.outputs[(0, k)] - want).abs() < 1e-13, "k = {k}");
    }
    assert!(windowed_output_step(p.step(0).unwrap(), 1, &weights).is_err());
    assert!(windowed_output_step(p.step(0).unwrap(), 0, &[]).is_err());
}

#[test]
fn rows_become_matrices_and_stability_is_the_spectral_radius() {
    use fdcert_linsys::{mat_from_rows, require_schur_stable};
    let a = mat_from_rows("A", &[vec![0.5, 0.3], vec![0.0, -0.8]]).unwrap();
    assert_eq!((a.nrows(), a.ncols(), a[(0, 1)], a[(1, 1)]), (2, 2, 0.3, -0.8));
    assert!(mat_from_rows("A", &[vec![1.0], vec![1.0, 2.0]]).is_err());
    // Triangular: the spectral radius is the largest |diagonal entry|.
    assert!((require_schur_stable("A", a.as_ref()).unwrap() - 0.8).abs() < 1e-12);
    let unstable = mat_from_rows("A", &[vec![0.5, 1.0], vec![0.0, 1.2]]).unwrap();
    assert!(require_schur_stable("A", unstable.as_ref()).is_err());
}

/// The spectral radius and the checked inverse by hand: a triangular A has
/// its diagonal as eigenvalues, a rotation by 90° scaled by 0.5 has ±0.5i;
/// the inverse of [[2, 1], [0, 4]] is [[1/2, −1/8], [0, 1/4]], and a
/// singular or non-square matrix is refused.
#[test]
fn spectral_radius_and_checked_inverse_by_hand() {
    use fdcert_linsys::{LinsysError, invert_checked, spectral_radius};
    assert_eq!(spectral_radius("A", mat![[0.3, 5.0], [0.0, -0.7]].as_ref()).unwrap(), 0.7);
    assert!((spectral_radius("A", mat![[0.0, -0.5], [0.5, 0.0]].as_ref()).unwrap() - 0.5).abs() < 1e-15);
    assert_eq!(spectral_radius("A", Mat::<f64>::zeros(0, 0).as_ref()).unwrap(), 0.0);
    assert!(matches!(spectral_radius("A", Mat::<f64>::zeros(2, 3).as_ref()), Err(LinsysError::NotSquare { .. })));
    let inv = invert_checked("test", "L", mat![[2.0, 1.0], [0.0, 4.0]].as_ref()).unwrap();
    for (got, want) in [(inv[(0, 0)], 0.5), (inv[(0, 1)], -0.125), (inv[(1, 0)], 0.0), (inv[(1, 1)], 0.25)] {
        assert!((got - want).abs() < 1e-15, "{got} vs {want}");
    }
    let singular = invert_checked("test", "L", mat![[1.0, 2.0], [2.0, 4.0]].as_ref()).unwrap_err();
    assert!(matches!(singular, LinsysError::IllPosed { what: "test", loop_gain: "L", .. }), "{singular}");
    assert!(matches!(invert_checked("t", "L", Mat::<f64>::zeros(2, 1).as_ref()), Err(LinsysError::NotSquare { .. })));
}
