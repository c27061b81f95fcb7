//! fdcert-linsys against scipy (testdata/linsys/systems.json, made by
//! testdata/gen/linsys.py): 40 random systems of order 1..12 with spectral
//! radius up to 0.999.  Each test prints its worst relative difference.

use fdcert_linsys::faer::MatRef;
use fdcert_linsys::{
    StateSpace, autocovariances, autocovariances_from_spectrum, dlyap, expm, h2_norm, kalman_steady_state,
    lyapunov_residual,
};
use serde_json::Value;

fn systems() -> Vec<Value> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata/linsys/systems.json");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).expect("reference file")).unwrap();
    doc["systems"].as_array().unwrap().clone()
}

mod common;
use common::mat;

/// max |a - b| / max |b|.
fn rel(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    let mut num = 0.0f64;
    let mut den = 0.0f64;
    for j in 0..b.ncols() {
        for i in 0..b.nrows() {
            num = num.max((a[(i, j)] - b[(i, j)]).abs());
            den = den.max(b[(i, j)].abs());
        }
    }
    num / den.max(f64::MIN_POSITIVE)
}

fn system(s: &Value) -> StateSpace {
    StateSpace::new(mat(&s["a"]).as_ref(), mat(&s["b"]).as_ref(), mat(&s["c"]).as_ref(), mat(&s["d"]).as_ref(), 1.0)
        .unwrap()
}

#[test]
fn lyapunov_matches_scipy_with_small_residual() {
    let (mut worst, mut worst_res) = (0.0f64, 0.0f64);
    for s in systems() {
        let a = mat(&s["a"]);
        let b = mat(&s["b"]);
        let q = &b * b.transpose();
        let x = dlyap(a.as_ref(), q.as_ref()).unwrap();
        let res = lyapunov_residual(a.as_ref(), q.as_ref(), x.as_ref());
        let d = rel(x.as_ref(), mat(&s["lyapunov_x"]).as_ref());
        assert!(res <= 1e-12, "residual {res:e} at rho = {}", s["spectral_radius"]);
        assert!(d <= 1e-9, "differs from scipy by {d:e} at rho = {}", s["spectral_radius"]);
        worst = worst.max(d);
        worst_res = worst_res.max(res);
    }
    eprintln!("dlyap: worst relative difference from scipy {worst:.2e}, worst relative residual {worst_res:.2e}");
}

#[test]
fn kalman_filter_matches_scipy_dare() {
    let (mut worst, mut worst_res) = (0.0f64, 0.0f64);
    for s in systems() {
        let (a, c) = (mat(&s["a"]), mat(&s["c"]));
        let k = kalman_steady_state(a.as_ref(), c.as_ref(), mat(&s["q"]).as_ref(), mat(&s["r"]).as_ref()).unwrap();
        let d = rel(k.p.as_ref(), mat(&s["dare_p"]).as_ref())
            .max(rel(k.filter_gain.as_ref(), mat(&s["filter_gain"]).as_ref()))
            .max(rel(k.predictor_gain.as_ref(), mat(&s["predictor_gain"]).as_ref()));
        assert!(k.residual <= 1e-12, "Riccati residual {:e}", k.residual);
        assert!(d <= 1e-9, "differs from scipy by {d:e} at rho = {}", s["spectral_radius"]);
        assert!(k.closed_loop_radius < 1.0);
        worst = worst.max(d);
        worst_res = worst_res.max(k.residual);
    }
    eprintln!("kalman: worst relative difference from scipy {worst:.2e}, worst relative residual {worst_res:.2e}");
}

#[test]
fn expm_matches_scipy() {
    let mut worst = 0.0f64;
    for s in systems() {
        let dt = s["dt"].as_f64().unwrap();
        let ac = mat(&s["ac"]);
        let e = expm((&ac * fdcert_linsys::faer::Scale(dt)).as_ref()).unwrap();
        let d = rel(e.as_ref(), mat(&s["expm_ac_dt"]).as_ref());
        assert!(d <= 1e-12, "expm differs by {d:e}");
        worst = worst.max(d);
    }
    eprintln!("expm: worst relative difference from scipy {worst:.2e}");
}

#[test]
fn autocovariances_and_h2_agree_with_scipy_and_the_spectrum() {
    let (mut worst, mut worst_spec) = (0.0f64, 0.0f64);
    for s in systems() {
        let sys = system(&s);
        let exact = autocovariances(&sys, 5).unwrap();
        let spec = autocovariances_from_spectrum(&sys, 5, None).unwrap();
        let refs = s["autocovariances"].as_array().unwrap();
        let scale = exact[0].as_ref();
        for l in 0..=5 {
            let d = rel(exact[l].as_ref(), mat(&refs[l]).as_ref());
            worst = worst.max(d);
            // Relative to β0, the natural scale of every lag.
            let ds = rel((&spec[l] - &exact[l] + scale).as_ref(), scale);
            worst_spec = worst_spec.max(ds);
            assert!(ds <= 1e-10, "spectrum route differs by {ds:e} at lag {l}, rho = {}", s["spectral_radius"]);
        }
        let h2 = h2_norm(&sys).unwrap();
        let h2_ref = s["h2_norm"].as_f64().unwrap();
        assert!((h2 / h2_ref - 1.0).abs() <= 1e-10, "h2 {h2} vs {h2_ref}");
    }
    assert!(worst <= 1e-9, "autocovariances differ from scipy by {worst:e}");
    eprintln!(
        "autocovariances: worst vs scipy {worst:.2e}; spectrum route vs state space {worst_spec:.2e} (relative to beta0)"
    );
}
