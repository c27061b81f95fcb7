//! The exact C₀ = E[M̄_p M̄_pᵀ] of any order against computations that share
//! nothing with its Hermite polynomials: Gauss–Hermite quadrature over every
//! perturbed entry of M̄_p as `augmented_window_matrix` builds it (exact for
//! these polynomials), the p = 0 closed form, and the Monte Carlo estimate.

mod common;

use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::Mat;
use fdcert_parity::*;

/// Nodes and weights of the k-point Gauss rule for the standard normal
/// (probabilists' Hermite), k = 1..=4: exact for polynomials of degree < 2k.
fn gauss_hermite(k: usize) -> Vec<(f64, f64)> {
    let s6 = 6f64.sqrt();
    match k {
        1 => vec![(0.0, 1.0)],
        2 => vec![(-1.0, 0.5), (1.0, 0.5)],
        3 => vec![(-3f64.sqrt(), 1.0 / 6.0), (0.0, 2.0 / 3.0), (3f64.sqrt(), 1.0 / 6.0)],
        4 => {
            let (inner, outer) = ((3.0 - s6).sqrt(), (3.0 + s6).sqrt());
            let (wi, wo) = ((3.0 + s6) / 12.0, (3.0 - s6) / 12.0);
            vec![(-outer, wo), (-inner, wi), (inner, wi), (outer, wo)]
        }
        _ => unreachable!(),
    }
}

#[test]
fn the_quadrature_rules_integrate_the_normal_moments() {
    // E[z^m] = (m − 1)!! for even m, 0 for odd.
    let moment = |m: u32| if m % 2 == 1 { 0.0 } else { (1..m).step_by(2).map(f64::from).product::<f64>() };
    for k in 1..=4 {
        for m in 0..(2 * k as u32) {
            let q: f64 = gauss_hermite(k).iter().map(|(z, w)| w * z.powi(m as i32)).sum();
            assert!((q - moment(m)).abs() < 1e-12 * moment(m).max(1.0), "k = {k}, m = {m}: {q}");
        }
    }
}

/// E[M̄_p M̄_pᵀ] by the product Gauss rule over every perturbed entry: k_A
/// points for the entries of A (degree <= 2p in each), 2 for B, C, D (degree <= 2).
fn quadrature(nominal: &StateSpace, spread: [&Mat<f64>; 4], order: usize) -> Mat<f64> {
    let mats = [nominal.a(), nominal.b(), nominal.c(), nominal.d()];
    // (matrix, row, column, rule) for every perturbed entry.
    let mut entries = Vec::new();
    for (which, s) in spread.iter().enumerate() {
        for i in 0..s.nrows() {
            for j in 0..s.ncols() {
                if s[(i, j)] != 0.0 {
                    entries.push((which, i, j, gauss_hermite(if which == 0 { order + 1 } else { 2 })));
                }
            }
        }
    }
    let mut total: Option<Mat<f64>> = None;
    let mut index = vec![0usize; entries.len()];
    loop {
        let mut m: Vec<Mat<f64>> = mats.iter().map(|x| x.to_owned()).collect();
        let mut weight = 1.0;
        for ((which, i, j, rule), &at) in entries.iter().zip(&index) {
            let (z, w) = rule[at];
            m[*which][(*i, *j)] += spread[*which][(*i, *j)] * z;
            weight *= w;
        }
        let model = StateSpace::new(m[0].as_ref(), m[1].as_ref(), m[2].as_ref(), m[3].as_ref(), nominal.dt()).unwrap();
        let window = augmented_window_matrix(&model, order).unwrap();
        let term = (&window * window.transpose()) * weight;
        total = Some(match total {
            None => term,
            Some(t) => t + term,
        });
        // Next node of the product rule.
        let mut pos = 0;
        loop {
            if pos == entries.len() {
                return total.unwrap();
            }
            index[pos] += 1;
            if index[pos] < entries[pos].3.len() {
                break;
            }
            index[pos] = 0;
            pos += 1;
        }
    }
}

fn small_model() -> StateSpace {
    StateSpace::new(
        Mat::from_fn(2, 2, |i, j| [[0.8, 0.3], [-0.4, 0.5]][i][j]).as_ref(),
        Mat::from_fn(2, 1, |i, _| [1.0, -0.5][i]).as_ref(),
        Mat::from_fn(1, 2, |_, j| [1.0, 2.0][j]).as_ref(),
        Mat::from_fn(1, 1, |_, _| 0.3).as_ref(),
        0.1,
    )
    .unwrap()
}

#[test]
fn every_order_agrees_with_gauss_hermite_quadrature() {
    let nominal = small_model();
    // Every entry perturbed, some strongly, so that the high moments of A matter.
    let spread = [
        Mat::from_fn(2, 2, |i, j| [[0.2, 0.1], [0.15, 0.3]][i][j]),
        Mat::from_fn(2, 1, |i, _| [0.1, 0.2][i]),
        Mat::from_fn(1, 2, |_, j| [0.3, 0.05][j]),
        Mat::from_fn(1, 1, |_, _| 0.1),
    ];
    let perturbation =
        Perturbation::new(&nominal, spread[0].as_ref(), spread[1].as_ref(), spread[2].as_ref(), spread[3].as_ref())
            .unwrap();
    for order in 0..=3 {
        let exact = expected_gram(&nominal, &perturbation, order).unwrap();
        let want = quadrature(&nominal, [&spread[0], &spread[1], &spread[2], &spread[3]], order);
        let scale = (0..want.nrows()).map(|i| want[(i, i)].abs()).fold(0.0, f64::max);
        for i in 0..want.nrows() {
            for j in 0..want.ncols() {
                assert!(
                    (exact[(i, j)] - want[(i, j)]).abs() <= 1e-12 * scale,
                    "order {order} ({i}, {j}): {} vs quadrature {}",
                    exact[(i, j)],
                    want[(i, j)]
                );
            }
        }
    }
}

/// On the F-100 model and its perturbation: p = 0 is the closed form, and
/// p = 1, 2 lie within 4.5 standard errors of 4000 perturbed models.
#[test]
fn the_f100_gram_is_the_closed_form_and_the_mean_of_perturbed_models() {
    let r: serde_json::Value = serde_json::from_str(include_str!("../../../testdata/f100/model.json")).unwrap();
    let nominal = common::f100_nominal();
    let spread: Vec<Mat<f64>> = ["del_a", "del_b", "del_c", "del_d"].iter().map(|k| common::mat(&r[*k])).collect();
    let perturbation =
        Perturbation::new(&nominal, spread[0].as_ref(), spread[1].as_ref(), spread[2].as_ref(), spread[3].as_ref())
            .unwrap();
    let closed = expected_gram_order0(&nominal, &perturbation).unwrap();
    let exact0 = expected_gram(&nominal, &perturbation, 0).unwrap();
    assert!(common::rel_max_diff(&exact0, &closed) < 1e-14);
    for order in [1, 2] {
        let exact = expected_gram(&nominal, &perturbation, order).unwrap();
        let estimate = estimate_gram(&nominal, &perturbation, order, 4000, 20261221 + order as u64).unwrap();
        let mut varied = 0;
        for i in 0..exact.nrows() {
            for j in 0..exact.ncols() {
                let (x, m, se) = (exact[(i, j)], estimate.mean[(i, j)], estimate.standard_error[(i, j)]);
                let rounding = 1e-12 * x.abs().max(1.0);
                assert!(
                    (x - m).abs() <= 4.5 * se + rounding,
                    "order {order} ({i}, {j}): exact {x}, estimate {m} ± {se}"
                );
                varied += usize::from(se > 1e-9);
            }
        }
        assert!(varied > exact.nrows(), "the perturbation reaches C₀ at order {order}");
    }
}

#[test]
fn a_gram_beyond_the_term_limit_is_refused() {
    let n = 6;
    let nominal = StateSpace::new(
        Mat::from_fn(n, n, |i, j| if i == j { 0.5 } else { 0.01 }).as_ref(),
        Mat::from_fn(n, 1, |_, _| 1.0).as_ref(),
        Mat::from_fn(1, n, |_, _| 1.0).as_ref(),
        Mat::zeros(1, 1).as_ref(),
        0.1,
    )
    .unwrap();
    let perturbation = Perturbation::new(
        &nominal,
        Mat::from_fn(n, n, |_, _| 0.01).as_ref(),
        Mat::zeros(n, 1).as_ref(),
        Mat::zeros(1, n).as_ref(),
        Mat::zeros(1, 1).as_ref(),
    )
    .unwrap();
    assert!(matches!(expected_gram(&nominal, &perturbation, 8), Err(ParityError::Unsupported(_))));
    assert!(expected_gram(&nominal, &perturbation, 2).is_ok());
}
