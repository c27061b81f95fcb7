//! Properties of the parity designs, distances and bounds (proptest).

use fdcert_gauss::{norm_cdf, norm_sf};
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::Mat;
use fdcert_parity::*;
use proptest::prelude::*;

fn system(entries: &[f64], n: usize, m: usize, r: usize) -> StateSpace {
    let mut it = entries.iter().copied();
    let mut take = |rows: usize, cols: usize, scale: f64| {
        let v: Vec<f64> = (0..rows * cols).map(|_| it.next().unwrap() * scale).collect();
        Mat::from_fn(rows, cols, |i, j| v[i * cols + j])
    };
    let a = take(n, n, 0.4);
    let b = take(n, r, 1.0);
    let c = take(m, n, 1.0);
    let d = take(m, r, 1.0);
    StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 1.0).unwrap()
}

fn spd(entries: &[f64], n: usize, ridge: f64) -> Mat<f64> {
    let x = Mat::from_fn(n, n, |i, j| entries[i * n + j]);
    &x * x.transpose() + Mat::<f64>::identity(n, n) * ridge
}

/// The exact MAP error ∫ min(δ p_F, (1 − δ) p_N) of two 1-D Gaussians, from the
/// roots of the quadratic log-likelihood-ratio boundary.
fn exact_error(m1: f64, s1: f64, m0: f64, s0: f64, prior: f64) -> f64 {
    // f(x) = ln(δ p_F) − ln((1−δ) p_N) = a x² + b x + c; decide F where f > 0.
    let a = 0.5 / (s0 * s0) - 0.5 / (s1 * s1);
    let b = m1 / (s1 * s1) - m0 / (s0 * s0);
    let c = (prior * s0 / ((1.0 - prior) * s1)).ln() - m1 * m1 / (2.0 * s1 * s1) + m0 * m0 / (2.0 * s0 * s0);
    // P(X in (lo, hi)) for X ~ N(m, s²).
    let mass = |lo: f64, hi: f64, m: f64, s: f64| norm_cdf((hi - m) / s) - norm_cdf((lo - m) / s);
    let (f_inside_is_f, lo, hi) = if a.abs() < 1e-12 * b.abs().max(1e-300) {
        // Linear boundary: F for x > −c/b when b > 0.
        let x = -c / b;
        if b > 0.0 { (true, x, f64::INFINITY) } else { (true, f64::NEG_INFINITY, x) }
    } else {
        let disc = b * b - 4.0 * a * c;
        if disc <= 0.0 {
            // One decision everywhere: F if a > 0.
            return if a > 0.0 { 1.0 - prior } else { prior };
        }
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        let (r1, r2) = {
            let (x, y) = (q / a, c / q);
            (x.min(y), x.max(y))
        };
        // a > 0: f > 0 outside (r1, r2); a < 0: inside.
        (a < 0.0, r1, r2)
    };
    let (pf_in, pn_in) = (mass(lo, hi, m1, s1), mass(lo, hi, m0, s0));
    if f_inside_is_f {
        prior * (1.0 - pf_in) + (1.0 - prior) * pn_in
    } else {
        prior * pf_in + (1.0 - prior) * (1.0 - pn_in)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn null_space_vectors_annihilate_the_window_matrix(entries in prop::collection::vec(-1.0..1.0f64, 40), p in 0usize..3) {
        let sys = system(&entries, 2, 3, 1);
        let basis = parity_space(&sys, p).unwrap();
        let mbar = augmented_window_matrix(&sys, p).unwrap();
        // NO(p+1) − NS relations when M_p has full column rank (generic).
        prop_assert_eq!(basis.ncols(), 3 * (p + 1) - 2);
        let residual = basis.transpose() * &mbar;
        let scale = (0..mbar.nrows()).flat_map(|i| (0..mbar.ncols()).map(move |j| (i, j))).map(|(i, j)| mbar[(i, j)].abs()).fold(0.0, f64::max);
        for i in 0..residual.nrows() {
            for j in 0..residual.ncols() {
                prop_assert!(residual[(i, j)].abs() <= 1e-12 * scale);
            }
        }
    }

    #[test]
    fn bhattacharyya_is_nonnegative_symmetric_and_j_over_8_for_equal_covariances(
        e1 in prop::collection::vec(-1.0..1.0f64, 9), e2 in prop::collection::vec(-1.0..1.0f64, 9),
        m1 in prop::collection::vec(-2.0..2.0f64, 3), m2 in prop::collection::vec(-2.0..2.0f64, 3),
    ) {
        let (s1, s2) = (spd(&e1, 3, 0.1), spd(&e2, 3, 0.1));
        let a = Gaussian::new(m1.clone(), s1.as_ref()).unwrap();
        let b = Gaussian::new(m2.clone(), s2.as_ref()).unwrap();
        let bab = bhattacharyya(&a, &b).unwrap();
        prop_assert!(bab >= -1e-14);
        prop_assert!((bab - bhattacharyya(&b, &a).unwrap()).abs() <= 1e-12 * bab.max(1.0));
        prop_assert!(j_divergence(&a, &b).unwrap() >= -1e-12);
        let c = Gaussian::new(m2, s1.as_ref()).unwrap();
        let (bd, jd, id) = (bhattacharyya(&a, &c).unwrap(), j_divergence(&a, &c).unwrap(), i_divergence(&a, &c).unwrap());
        prop_assert!((bd - jd / 8.0).abs() <= 1e-12 * jd.max(1e-3));
        prop_assert!((bd - id / 4.0).abs() <= 1e-12 * jd.max(1e-3));
    }

    #[test]
    fn robust_detection_is_least_metric_for_its_sensitivity(
        e in prop::collection::vec(-1.0..1.0f64, 36), perturb in prop::collection::vec(-1.0..1.0f64, 6), sensor in 0usize..3,
    ) {
        let c0 = spd(&e, 6, 0.05);
        let window = Window::new(0, 3, 3);
        let check = robust_detection(c0.as_ref(), &window, sensor).unwrap();
        let b = window.bias_direction(sensor).unwrap();
        let k: f64 = check.coefficients.iter().zip(&b).map(|(w, x)| w * x).sum();
        prop_assert!(k > 0.0);
        // Any other vector with the same sensitivity: w* + n with nᵀb = 0.
        let nb: f64 = perturb.iter().zip(&b).map(|(n, x)| n * x).sum();
        let bb: f64 = b.iter().map(|x| x * x).sum();
        let v: Vec<f64> = check.coefficients.iter().zip(&perturb).zip(&b).map(|((w, n), x)| w + n - nb / bb * x).collect();
        let metric = |w: &[f64]| (0..6).map(|i| w[i] * (0..6).map(|j| c0[(i, j)] * w[j]).sum::<f64>()).sum::<f64>();
        prop_assert!(metric(&v) >= check.metric * (1.0 - 1e-12));
    }

    #[test]
    fn robust_redundancy_function_is_nondecreasing(e in prop::collection::vec(-1.0..1.0f64, 25)) {
        let c0 = spd(&e, 5, 0.0);
        let j = robust_redundancy_function(c0.as_ref(), &Window::new(0, 3, 2)).unwrap();
        prop_assert!(j.windows(2).all(|w| w[1] >= w[0]));
        prop_assert!(j[0] >= 0.0);
    }

    #[test]
    fn error_bounds_bracket_the_exact_error_of_two_gaussians(
        m1 in -3.0..3.0f64, m0 in -3.0..3.0f64, s1 in 0.3..3.0f64, s0 in 0.3..3.0f64, prior in 0.05..0.95f64,
    ) {
        let f = Gaussian::new(vec![m1], Mat::from_fn(1, 1, |_, _| s1 * s1).as_ref()).unwrap();
        let n = Gaussian::new(vec![m0], Mat::from_fn(1, 1, |_, _| s0 * s0).as_ref()).unwrap();
        let pe = exact_error(m1, s1, m0, s0, prior);
        let bounds = bhattacharyya_bounds(bhattacharyya(&f, &n).unwrap(), prior).unwrap();
        let slack = 1e-12;
        prop_assert!(bounds.lower <= pe + slack && pe <= bounds.upper + slack, "{} <= {pe} <= {}", bounds.lower, bounds.upper);
        let lower_j = j_divergence_lower_bound(j_divergence(&f, &n).unwrap(), prior).unwrap();
        prop_assert!(lower_j <= pe + slack, "J bound {lower_j} > {pe}");
    }

    #[test]
    fn covariance_separation_beats_every_single_direction(
        e1 in prop::collection::vec(-1.0..1.0f64, 16), e2 in prop::collection::vec(-1.0..1.0f64, 16),
        g in prop::collection::vec(-1.0..1.0f64, 4),
    ) {
        let (cn, cf) = (spd(&e1, 4, 0.1), spd(&e2, 4, 0.1));
        let gm = Mat::from_fn(4, 1, |i, _| g[i]);
        let project = |c: &Mat<f64>| gm.transpose() * c * &gm;
        let (vn, vf) = (project(&cn), project(&cf));
        if vn[(0, 0)] > 1e-9 {
            let a = Gaussian::new(vec![0.0], vf.as_ref()).unwrap();
            let b = Gaussian::new(vec![0.0], vn.as_ref()).unwrap();
            let jb = covariance_separation(cn.as_ref(), cf.as_ref(), 1, Divergence::JOrBhattacharyya).unwrap();
            prop_assert!(j_divergence(&a, &b).unwrap() <= jb.j_divergence * (1.0 + 1e-10) + 1e-14);
            prop_assert!(bhattacharyya(&a, &b).unwrap() <= jb.bhattacharyya * (1.0 + 1e-10) + 1e-14);
            let i = covariance_separation(cn.as_ref(), cf.as_ref(), 1, Divergence::I).unwrap();
            prop_assert!(i_divergence(&a, &b).unwrap() <= i.i_divergence * (1.0 + 1e-10) + 1e-14);
        }
    }

    #[test]
    fn minimum_entropy_never_exceeds_its_gaussian_sum_start(
        e1 in prop::collection::vec(-1.0..1.0f64, 16), e2 in prop::collection::vec(-1.0..1.0f64, 16), t in 1usize..3,
    ) {
        let covs = vec![(0.5, spd(&e1, 4, 0.2)), (0.5, spd(&e2, 4, 0.2))];
        let found = minimum_entropy_parity(&covs, t, &EntropyOptions::default()).unwrap();
        prop_assert!(found.entropy <= found.start_entropy);
        let gtg = found.g.transpose() * &found.g;
        for i in 0..t {
            for j in 0..t {
                let identity = f64::from(u8::from(i == j));
                prop_assert!((gtg[(i, j)] - identity).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn the_exact_error_helper_agrees_with_the_equal_variance_closed_form() {
    // Equal priors and variances: P_e = Φ(−d/2).
    let pe = exact_error(1.0, 1.0, -1.0, 1.0, 0.5);
    assert!((pe - norm_sf(1.0)).abs() < 1e-15);
}
