//! fdcert-parity against the independent numpy/scipy implementation of
//! testdata/gen/parity.py, on the F-100 model with the ensemble committed in
//! testdata/seed003/parity_reference.json (so no random generator has to
//! match).  Agreement required: 1e-10 relative to the largest entry.

mod common;

use common::{f100_nominal, mat, model, reference, rel_max_diff, vec_f64};
use fdcert_linsys::faer::Mat;
use fdcert_parity::*;

const TOL: f64 = 1e-10;

fn ensemble_and_noise(r: &serde_json::Value) -> (Ensemble, Noise) {
    let models = r["models"].as_array().unwrap().iter().map(model).collect();
    (Ensemble::uniform(models).unwrap(), Noise::diagonal(&vec_f64(&r["q"]), &vec_f64(&r["r"])).unwrap())
}

#[test]
fn gram_acf_lag_covariance_and_parity_space() {
    let r = reference();
    let (ensemble, noise) = ensemble_and_noise(&r);
    for order in r["orders"].as_array().unwrap() {
        let p = order["p"].as_u64().unwrap() as usize;
        let window = Window::new(p, 5, 5);
        let c0 = gram(&ensemble, p, GramMethod::NullSpace, &noise).unwrap();
        assert!(rel_max_diff(&c0, &mat(&order["c0_null_space"])) < TOL, "C0 p={p}");
        eprintln!("p = {p}: C0 {:.1e}", rel_max_diff(&c0, &mat(&order["c0_null_space"])));
        let ev = gram_eigenvalues(c0.as_ref(), &window).unwrap();
        let want = vec_f64(&order["c0_eigenvalues"]);
        let top = want.last().copied().unwrap();
        for (a, b) in ev.iter().zip(&want) {
            assert!((a - b).abs() <= TOL * top, "eigenvalue p={p}: {a} vs {b}");
        }
        let acf = acf(&ensemble, &noise, &window).unwrap();
        assert!(rel_max_diff(&acf, &mat(&order["acf"])) < TOL, "ACF p={p}");
        eprintln!("p = {p}: ACF {:.1e}", rel_max_diff(&acf, &mat(&order["acf"])));
        let acf_gram = gram(&ensemble, p, GramMethod::Acf, &noise).unwrap();
        assert_eq!(acf_gram, acf);
        let lag1 = ensemble_window_lag_covariance(&ensemble, &noise, &window, 1).unwrap();
        assert!(rel_max_diff(&lag1, &mat(&order["window_lag1_covariance"])) < TOL, "lag-1 window covariance p={p}");
        // The exact parity space of the nominal model, as a projector.
        let basis = parity_space(&f100_nominal(), p).unwrap();
        assert_eq!(basis.ncols() as u64, order["parity_space_dim"].as_u64().unwrap());
        let projector = &basis * basis.transpose();
        assert!(rel_max_diff(&projector, &mat(&order["parity_space_projector"])) < TOL, "parity space p={p}");
        eprintln!(
            "p = {p}: parity-space projector {:.1e}",
            rel_max_diff(&projector, &mat(&order["parity_space_projector"]))
        );
    }
}

#[test]
fn robust_detection_vectors_metrics_and_snr() {
    let r = reference();
    let (ensemble, noise) = ensemble_and_noise(&r);
    let bfm = vec_f64(&r["bfm"]);
    for order in r["orders"].as_array().unwrap() {
        let p = order["p"].as_u64().unwrap() as usize;
        let window = Window::new(p, 5, 5);
        let c0 = gram(&ensemble, p, GramMethod::NullSpace, &noise).unwrap();
        let acf = acf(&ensemble, &noise, &window).unwrap();
        for (j, want) in order["robust_detection"].as_array().unwrap().iter().enumerate() {
            let check = robust_detection(c0.as_ref(), &window, j).unwrap();
            let w = vec_f64(&want["w"]);
            let err = check.coefficients.iter().zip(&w).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(err < TOL, "w p={p} sensor {j}: {err:e}");
            eprintln!("p = {p} sensor {j}: robust detection w {err:.1e}");
            let metric = want["metric"].as_f64().unwrap();
            assert!((check.metric - metric).abs() <= TOL * metric, "metric p={p} sensor {j}");
            let snr = signal_to_noise(&check, acf.as_ref(), &bfm).unwrap();
            for (a, b) in snr.iter().zip(vec_f64(&want["snr"])) {
                assert!((a - b).abs() <= TOL * b.abs().max(1.0), "S/N p={p} sensor {j}: {a} vs {b}");
            }
        }
    }
}

fn p0_detection_checks(ensemble: &Ensemble, noise: &Noise) -> Vec<ParityCheck> {
    let window = Window::new(0, 5, 5);
    let c0 = gram(ensemble, 0, GramMethod::NullSpace, noise).unwrap();
    (0..5).map(|j| robust_detection(c0.as_ref(), &window, j).unwrap()).collect()
}

#[test]
fn parcev_table() {
    let r = reference();
    let (ensemble, noise) = ensemble_and_noise(&r);
    let checks = p0_detection_checks(&ensemble, &noise);
    let table = evaluate(&checks, &ensemble, &noise, &vec_f64(&r["bfm"])).unwrap();
    let want = &r["parcev_p0"];
    assert_eq!(table.hypotheses, (-5..=5).collect::<Vec<_>>());
    assert!(rel_max_diff(&table.densities[0].covariance().to_owned(), &mat(&want["cv"])) < TOL);
    assert!(rel_max_diff(&table.distance, &mat(&want["b"])) < TOL);
    eprintln!("PARCEV B table {:.1e}", rel_max_diff(&table.distance, &mat(&want["b"])));
    for i in 0..11 {
        for j in 0..11 {
            let b = table.distance[(i, j)];
            assert!((table.correlation[(i, j)] - (-b).exp()).abs() < 1e-15);
            assert!(table.lower_bound[(i, j)] <= table.upper_bound[(i, j)]);
        }
    }
}

#[test]
fn residual_lag_covariances_and_windowed_statistic() {
    let r = reference();
    let (ensemble, noise) = ensemble_and_noise(&r);
    let checks = p0_detection_checks(&ensemble, &noise);
    let want = &r["windowed_sensor1"];
    let lags = residual_lag_covariances(&checks, &ensemble, &noise, 5).unwrap();
    for (got, w) in lags.iter().zip(want["lags"].as_array().unwrap()) {
        assert!(rel_max_diff(got, &mat(w)) < TOL);
    }
    let stats = windowed_statistics(&lags, &vec_f64(&want["mean"]), 5).unwrap();
    for (s, b) in stats.iter().zip(vec_f64(&want["b10"])) {
        assert!((s.bhattacharyya - b).abs() <= TOL * b, "B10(q={}) {} vs {b}", s.q, s.bhattacharyya);
        eprintln!("B10(q = {}) {:.1e}", s.q, (s.bhattacharyya - b).abs() / b);
    }
}

#[test]
fn distances_and_covariance_separation() {
    let r = reference();
    for case in r["gaussian_cases"].as_array().unwrap() {
        let g1 = Gaussian::new(vec_f64(&case["m1"]), mat(&case["s1"]).as_ref()).unwrap();
        let g2 = Gaussian::new(vec_f64(&case["m2"]), mat(&case["s2"]).as_ref()).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= TOL * b.abs().max(1.0);
        assert!(close(i_divergence(&g1, &g2).unwrap(), case["i12"].as_f64().unwrap()));
        assert!(close(j_divergence(&g1, &g2).unwrap(), case["j"].as_f64().unwrap()));
        assert!(close(bhattacharyya(&g1, &g2).unwrap(), case["b"].as_f64().unwrap()));
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        eprintln!(
            "I {:.1e}, J {:.1e}, B {:.1e}",
            rel(i_divergence(&g1, &g2).unwrap(), case["i12"].as_f64().unwrap()),
            rel(j_divergence(&g1, &g2).unwrap(), case["j"].as_f64().unwrap()),
            rel(bhattacharyya(&g1, &g2).unwrap(), case["b"].as_f64().unwrap())
        );
        let (c_n, c_f): (Mat<f64>, Mat<f64>) = (mat(&case["s1"]), mat(&case["s2"]));
        for (key, div) in [("jb", Divergence::JOrBhattacharyya), ("i", Divergence::I)] {
            let want = &case["separation_t2"][key];
            let sep = covariance_separation(c_n.as_ref(), c_f.as_ref(), 2, div).unwrap();
            for (a, b) in sep.eigenvalues.iter().zip(vec_f64(&want["eigenvalues"])) {
                assert!(close(*a, b), "{key}: λ {a} vs {b}");
            }
            // The closed forms (A-3-87) equal the general formulas on the projected Gaussians.
            assert!(close(sep.j_divergence, want["j"].as_f64().unwrap()), "{key}: J");
            assert!(close(sep.bhattacharyya, want["b"].as_f64().unwrap()), "{key}: B");
            assert!(close(sep.i_divergence, want["i"].as_f64().unwrap()), "{key}: I");
        }
    }
}
