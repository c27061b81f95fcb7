//! The minimal realization against the transfer function of the system it
//! reduces (frequency_response at three frequencies) and against the order
//! the construction of each test system fixes.

use fdcert_linsys::faer::{Mat, mat};
use fdcert_linsys::{StateSpace, frequency_response, minimal_realization};
use proptest::prelude::*;

fn largest_difference(a: &StateSpace, b: &StateSpace) -> f64 {
    let omegas = [0.3, 1.1, 2.5];
    let (ga, gb) = (frequency_response(a, &omegas).unwrap(), frequency_response(b, &omegas).unwrap());
    let mut worst = 0.0f64;
    for (x, y) in ga.iter().zip(&gb) {
        for i in 0..x.nrows() {
            for j in 0..x.ncols() {
                let scale = 1.0 + x[(i, j)].re.hypot(x[(i, j)].im);
                worst = worst.max((x[(i, j)].re - y[(i, j)].re).hypot(x[(i, j)].im - y[(i, j)].im) / scale);
            }
        }
    }
    worst
}

/// An orthogonal matrix from a square one (Gram–Schmidt on its columns).
fn orthogonal(entries: &[f64], n: usize) -> Mat<f64> {
    let mut q = Mat::<f64>::zeros(n, n);
    for j in 0..n {
        let mut v: Vec<f64> = (0..n).map(|i| entries[i * n + j] + if i == j { 2.0 } else { 0.0 }).collect();
        for k in 0..j {
            let dot: f64 = (0..n).map(|i| v[i] * q[(i, k)]).sum();
            (0..n).for_each(|i| v[i] -= dot * q[(i, k)]);
        }
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        (0..n).for_each(|i| q[(i, j)] = v[i] / norm);
    }
    q
}

/// By hand: a state driven by nothing and a state seen by nothing go; a
/// minimal system keeps its order; a static gain stays a gain.
#[test]
fn unreachable_and_unobservable_states_go() {
    // x1 the residual's state; x2 unreachable (no input, feeds x1 — but starts at rest, so it never moves);
    // x3 reachable but unobservable.
    let sys = StateSpace::new(
        mat![[0.9, 0.2, 0.0], [0.0, 0.5, 0.0], [0.3, 0.0, 0.7]].as_ref(),
        mat![[0.3, 0.1], [0.0, 0.0], [1.0, 0.0]].as_ref(),
        mat![[1.0, 0.0, 0.0]].as_ref(),
        mat![[0.0, 1.0]].as_ref(),
        0.01,
    )
    .unwrap();
    let min = minimal_realization(&sys).unwrap();
    assert_eq!(min.n_states(), 1);
    assert!((min.a()[(0, 0)] - 0.9).abs() < 1e-14, "{:?}", min.a());
    assert!(largest_difference(&sys, &min) < 1e-13);
    assert_eq!((min.n_inputs(), min.n_outputs(), min.dt()), (2, 1, 0.01));
    let already = StateSpace::new(
        mat![[0.5, 0.2], [-0.1, 0.3]].as_ref(),
        mat![[1.0], [0.5]].as_ref(),
        mat![[1.0, -1.0]].as_ref(),
        mat![[0.2]].as_ref(),
        0.1,
    )
    .unwrap();
    let kept = minimal_realization(&already).unwrap();
    assert_eq!(kept.n_states(), 2);
    assert!(largest_difference(&already, &kept) < 1e-13);
    let gain = StateSpace::gain(mat![[2.0, 3.0]].as_ref(), 0.1).unwrap();
    assert_eq!(minimal_realization(&gain).unwrap().n_states(), 0);
    let dead =
        StateSpace::new(mat![[0.5]].as_ref(), mat![[0.0]].as_ref(), mat![[1.0]].as_ref(), mat![[0.7]].as_ref(), 0.1)
            .unwrap();
    let reduced = minimal_realization(&dead).unwrap();
    assert_eq!(reduced.n_states(), 0);
    assert_eq!(reduced.d()[(0, 0)], 0.7);
    // Entries whose norms overflow are refused, not reduced to garbage.
    let huge =
        StateSpace::new(mat![[0.5]].as_ref(), mat![[1e300]].as_ref(), mat![[1.0]].as_ref(), mat![[0.0]].as_ref(), 0.1)
            .unwrap();
    assert!(matches!(minimal_realization(&huge), Err(fdcert_linsys::LinsysError::Overflow { .. })));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// A random minimal part of order r (stable, two inputs, one output),
    /// padded with an unreachable state and an unobservable one, in random
    /// orthogonal coordinates: the realization has order r (when the part
    /// is itself minimal, which random data almost always is) and the same
    /// transfer function to 1e-9.
    #[test]
    fn padded_random_systems_reduce_to_their_minimal_part(
        r in 1usize..4,
        a in prop::collection::vec(-0.5..0.5f64, 9),
        b in prop::collection::vec(-1.0..1.0f64, 6),
        c in prop::collection::vec(-1.0..1.0f64, 3),
        d in prop::collection::vec(-1.0..1.0f64, 2),
        coupling in prop::collection::vec(-1.0..1.0f64, 6),
        rotation in prop::collection::vec(-1.0..1.0f64, 25),
    ) {
        let n = r + 2;
        // States 0..r: the minimal part; r: unreachable (no input), r + 1: unobservable (no output, nothing from it).
        let big_a = Mat::from_fn(n, n, |i, j| match (i, j) {
            (i, j) if i < r && j < r => a[i * 3 + j],
            (i, j) if i < r && j == r => coupling[i],          // the unreachable state feeds the part
            (i, j) if i == r + 1 && j < r => coupling[3 + j],  // the part feeds the unobservable state
            (i, j) if i == j => 0.4,
            _ => 0.0,
        });
        let big_b = Mat::from_fn(n, 2, |i, j| if i < r { b[i * 2 + j] } else if i == r + 1 { 0.7 } else { 0.0 });
        let big_c = Mat::from_fn(1, n, |_, j| if j < r { c[j] } else if j == r { 0.9 } else { 0.0 });
        let q = orthogonal(&rotation, n);
        let sys = StateSpace::new(
            (q.transpose() * &big_a * &q).as_ref(),
            (q.transpose() * &big_b).as_ref(),
            (&big_c * &q).as_ref(),
            Mat::from_fn(1, 2, |_, j| d[j]).as_ref(),
            0.1,
        )
        .unwrap();
        let part = StateSpace::new(
            Mat::from_fn(r, r, |i, j| a[i * 3 + j]).as_ref(),
            Mat::from_fn(r, 2, |i, j| b[i * 2 + j]).as_ref(),
            Mat::from_fn(1, r, |_, j| c[j]).as_ref(),
            Mat::from_fn(1, 2, |_, j| d[j]).as_ref(),
            0.1,
        )
        .unwrap();
        let min = minimal_realization(&sys).unwrap();
        prop_assert!(largest_difference(&sys, &min) < 1e-9, "{}", largest_difference(&sys, &min));
        let part_min = minimal_realization(&part).unwrap();
        prop_assert_eq!(min.n_states(), part_min.n_states());
        prop_assert!(min.n_states() <= r);
    }
}
