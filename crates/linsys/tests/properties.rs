//! Invariants of fdcert-linsys as proptest properties, and the typed errors
//! for bad input.

use fdcert_linsys::faer::{Mat, mat};
use fdcert_linsys::{LinsysError, StateSpace, c2d_zoh, dlyap, simulate, upper_lft};
use proptest::prelude::*;

/// A random n×n matrix scaled to spectral-norm bound `rho` (so ρ(A) <= rho).
fn stable(n: usize, entries: &[f64], rho: f64) -> Mat<f64> {
    let a = Mat::from_fn(n, n, |i, j| entries[i * n + j]);
    let norm = a.singular_values().unwrap().into_iter().fold(0.0, f64::max).max(1e-12);
    Mat::from_fn(n, n, |i, j| a[(i, j)] * rho / norm)
}

fn system(n: usize, m: usize, p: usize, e: &[f64], rho: f64) -> StateSpace {
    let a = stable(n, e, rho);
    let b = Mat::from_fn(n, m, |i, j| e[(i * m + j + 7) % e.len()]);
    let c = Mat::from_fn(p, n, |i, j| e[(i * n + j + 13) % e.len()]);
    let d = Mat::from_fn(p, m, |i, j| 0.5 * e[(i * m + j + 29) % e.len()]);
    StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.1).unwrap()
}

fn inputs(m: usize, t: usize, e: &[f64]) -> Mat<f64> {
    Mat::from_fn(m, t, |i, k| e[(i * 31 + k * 7) % e.len()])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn lyapunov_solution_is_symmetric_psd(n in 1usize..8, e in prop::collection::vec(-1.0..1.0f64, 64), rho in 0.0..0.99f64) {
        let a = stable(n, &e, rho);
        let b = Mat::from_fn(n, 2, |i, j| e[(i * 2 + j + 5) % 64]);
        let x = dlyap(a.as_ref(), (&b * b.transpose()).as_ref()).unwrap();
        for i in 0..n { for j in 0..n { prop_assert_eq!(x[(i, j)], x[(j, i)]); } }
        let eig = x.self_adjoint_eigenvalues(fdcert_linsys::faer::Side::Lower).unwrap();
        let top = eig.iter().copied().fold(0.0, f64::max);
        prop_assert!(eig.iter().all(|&l| l >= -1e-12 * top.max(1.0)), "{eig:?}");
    }

    #[test]
    fn series_equals_step_by_step(n1 in 1usize..4, n2 in 1usize..4, e in prop::collection::vec(-1.0..1.0f64, 64)) {
        let g1 = system(n1, 2, 2, &e, 0.9);
        let g2 = system(n2, 2, 1, &e[3..], 0.8);
        let u = inputs(2, 20, &e);
        let y1 = simulate(&g1, &vec![0.0; n1], u.as_ref()).unwrap().outputs;
        let y2 = simulate(&g2, &vec![0.0; n2], y1.as_ref()).unwrap().outputs;
        let ys = simulate(&g1.series(&g2).unwrap(), &vec![0.0; n1 + n2], u.as_ref()).unwrap().outputs;
        for k in 0..20 { prop_assert!((ys[(0, k)] - y2[(0, k)]).abs() <= 1e-12 * (1.0 + y2[(0, k)].abs())); }
    }

    #[test]
    fn an_output_window_is_the_weighted_sum_of_past_outputs(
        n in 1usize..4,
        window in 1usize..7,
        output in 0usize..3,
        e in prop::collection::vec(-1.0..1.0f64, 64),
    ) {
        let g = system(n, 2, 3, &e, 0.9);
        let weights: Vec<f64> = (0..window).map(|i| e[(5 * i + 3) % 64]).collect();
        let u = inputs(2, 20, &e);
        let x0: Vec<f64> = (0..n).map(|i| e[i + 40]).collect();
        let y = simulate(&g, &x0, u.as_ref()).unwrap().outputs;
        let w = g.with_output_window(output, &weights).unwrap();
        prop_assert_eq!(w.input_groups(), g.input_groups());
        let mut wx0 = x0.clone();
        wx0.resize(n + window - 1, 0.0);
        let yw = simulate(&w, &wx0, u.as_ref()).unwrap().outputs;
        for k in 0..20 {
            for o in 0..3 {
                let want = if o == output {
                    (0..window.min(k + 1)).map(|i| weights[i] * y[(o, k - i)]).sum::<f64>()
                } else {
                    y[(o, k)]
                };
                prop_assert!((yw[(o, k)] - want).abs() <= 1e-12 * (1.0 + want.abs()), "k = {k}, output {o}: {} vs {want}", yw[(o, k)]);
            }
        }
    }

    #[test]
    fn feedback_equals_step_by_step(n1 in 1usize..4, n2 in 1usize..4, e in prop::collection::vec(-1.0..1.0f64, 64)) {
        // Forward g (2 in, 1 out), feedback k (1 in, 2 out), small feedthrough: well posed.
        let g = system(n1, 2, 1, &e, 0.5);
        let k = system(n2, 1, 2, &e[11..], 0.5);
        let cl = g.feedback(&k).unwrap();
        let r = inputs(2, 15, &e);
        let y_cl = simulate(&cl, &vec![0.0; n1 + n2], r.as_ref()).unwrap().outputs;
        // Solve the algebraic loop at each step directly.
        let (mut x1, mut x2) = (Mat::<f64>::zeros(n1, 1), Mat::<f64>::zeros(n2, 1));
        for t in 0..15 {
            let rt = r.as_ref().subcols(t, 1);
            // y = C1 x1 + D1 (r - C2 x2 - D2 y)  →  (1 + D1 D2) y = C1 x1 + D1 (r - C2 x2).
            let lhs = 1.0 + (g.d() * k.d())[(0, 0)];
            let rhs = (g.c() * &x1 + g.d() * (rt - k.c() * &x2))[(0, 0)];
            let y = rhs / lhs;
            let ym = mat![[y]];
            let u = rt - k.c() * &x2 - k.d() * &ym;
            prop_assert!((y - y_cl[(0, t)]).abs() <= 1e-10 * (1.0 + y.abs()), "step {t}: {y} vs {}", y_cl[(0, t)]);
            x1 = g.a() * &x1 + g.b() * &u;
            x2 = k.a() * &x2 + k.b() * &ym;
        }
    }

    #[test]
    fn zoh_of_a_diagonal_system_is_elementwise(d in prop::collection::vec(-5.0..5.0f64, 1..6), dt in 0.001..2.0f64) {
        let n = d.len();
        let a = Mat::from_fn(n, n, |i, j| if i == j { d[i] } else { 0.0 });
        let b = Mat::from_fn(n, 1, |_, _| 1.0);
        let (ad, bd) = c2d_zoh(a.as_ref(), b.as_ref(), dt).unwrap();
        // Normwise: 1e-15 (about 9 ulp) of the largest entry times (1 + the augmented 1-norm).
        let norm = dt * (1.0 + d.iter().map(|x| x.abs()).fold(0.0, f64::max));
        let top = d.iter().map(|x| (x * dt).exp()).fold(0.0, f64::max);
        for i in 0..n {
            let e = (d[i] * dt).exp();
            prop_assert!((ad[(i, i)] - e).abs() <= 1e-15 * (1.0 + norm) * top, "{} vs {e}", ad[(i, i)]);
            let integral = if d[i] == 0.0 { dt } else { (d[i] * dt).exp_m1() / d[i] };
            let top_b = d.iter().map(|x| if *x == 0.0 { dt } else { (x * dt).exp_m1() / x }).fold(0.0, f64::max);
            prop_assert!((bd[(i, 0)] - integral).abs() <= 1e-15 * (1.0 + norm) * top_b.max(top), "{} vs {integral}", bd[(i, 0)]);
            for j in 0..n { if i != j { prop_assert_eq!(ad[(i, j)], 0.0); } }
        }
    }
}

/// A piecewise-constant system simulates bit for bit as its expansion into
/// per-step matrices; bad segments are refused.
#[test]
fn a_piecewise_system_is_its_expansion() {
    let e: Vec<f64> = (0..64).map(|i| ((i * 37 % 101) as f64 / 50.0) - 1.0).collect();
    let segments: Vec<(usize, StateSpace)> =
        [0, 7, 19].iter().enumerate().map(|(i, &from)| (from, system(3, 2, 1, &e[5 * i..], 0.9))).collect();
    let piecewise = fdcert_linsys::PiecewiseSystem::new(segments.clone()).unwrap();
    let steps = (0..30)
        .map(|k| {
            let s = &segments.iter().rev().find(|(from, _)| *from <= k).unwrap().1;
            [s.a().to_owned(), s.b().to_owned(), s.c().to_owned(), s.d().to_owned()]
        })
        .collect();
    let ltv = fdcert_linsys::LtvSystem::new(steps).unwrap();
    let u = inputs(2, 30, &e);
    let x0 = [0.3, -0.1, 0.2];
    assert_eq!(simulate(&piecewise, &x0, u.as_ref()).unwrap(), simulate(&ltv, &x0, u.as_ref()).unwrap());
    let s = |n| system(n, 2, 1, &e, 0.9);
    for bad in [vec![], vec![(1, s(3))], vec![(0, s(3)), (0, s(3))], vec![(0, s(3)), (4, s(2))]] {
        assert!(fdcert_linsys::PiecewiseSystem::new(bad).is_err());
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let one = mat![[1.0]];
    let two = mat![[1.0, 2.0]];
    let e = StateSpace::new(two.as_ref(), one.as_ref(), one.as_ref(), one.as_ref(), 1.0).unwrap_err();
    assert_eq!(e, LinsysError::NotSquare { what: "A", rows: 1, cols: 2 });
    let e = StateSpace::new(one.as_ref(), mat![[1.0], [2.0]].as_ref(), one.as_ref(), one.as_ref(), 1.0).unwrap_err();
    assert_eq!(e, LinsysError::DimensionMismatch { what: "B", expected: (1, 1), found: (2, 1) });
    let e = StateSpace::new(one.as_ref(), one.as_ref(), one.as_ref(), two.as_ref(), 1.0).unwrap_err();
    assert_eq!(e, LinsysError::DimensionMismatch { what: "D", expected: (1, 1), found: (1, 2) });
    let e = StateSpace::new(mat![[f64::NAN]].as_ref(), one.as_ref(), one.as_ref(), one.as_ref(), 1.0).unwrap_err();
    assert!(matches!(e, LinsysError::NonFinite { what: "A", row: 0, col: 0, .. }));
    let e = dlyap(mat![[1.01]].as_ref(), one.as_ref()).unwrap_err();
    assert!(matches!(e, LinsysError::NotStable { spectral_radius, .. } if (spectral_radius - 1.01).abs() < 1e-12));
    assert!(e.to_string().contains("1.01"));
    // z = 2 w with δ = 0.5: I - Δ D11 = 0.
    let m = StateSpace::new(
        one.as_ref(),
        mat![[1.0, 0.0]].as_ref(),
        mat![[0.0], [1.0]].as_ref(),
        mat![[2.0, 0.0], [0.0, 0.0]].as_ref(),
        1.0,
    )
    .unwrap();
    assert!(matches!(upper_lft(&m, &[0.5]).unwrap_err(), LinsysError::IllPosed { .. }));
    assert!(upper_lft(&m, &[0.3]).is_ok());
    let e = StateSpace::new(one.as_ref(), one.as_ref(), one.as_ref(), one.as_ref(), 0.0).unwrap_err();
    assert!(matches!(e, LinsysError::InvalidParameter { name: "dt", .. }));
    let unobservable =
        fdcert_linsys::kalman_steady_state(mat![[1.5]].as_ref(), mat![[0.0]].as_ref(), one.as_ref(), one.as_ref());
    assert!(matches!(unobservable, Err(LinsysError::NoStabilizingSolution { .. })), "{unobservable:?}");
    let g = StateSpace::gain(two.as_ref(), 1.0).unwrap();
    for (output, weights, name) in
        [(0, vec![], "window length"), (0, vec![1.0, f64::NAN], "window weight"), (1, vec![1.0], "windowed output")]
    {
        let e = g.with_output_window(output, &weights).unwrap_err();
        assert!(matches!(e, LinsysError::InvalidParameter { name: n, .. } if n == name), "{e}");
    }
}
