//! Seed 000's pitot-static example against an independent numpy
//! implementation (testdata/seed000/pitot.json, made by testdata/gen/seed000.py).

use fdcert::examples::pitot::{Discretization, PAPER, PitotExample};
use fdcert::faultchain::{Algorithm, AnalysisOptions, Threshold, analyze, fault_response, residual_moments};
use serde_json::Value;

fn reference() -> Value {
    let path = format!("{}/../../testdata/seed000/pitot.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b { 0.0 } else { (a - b).abs() / a.abs().max(b.abs()) }
}

#[test]
fn moments_and_fault_responses_match_numpy() {
    let doc = reference();
    let model = PAPER.model(24_000).unwrap();
    let (mean, sd) = residual_moments(&model.detector()).unwrap();
    let euler = PitotExample { discretization: Discretization::ForwardEuler, ..PAPER }.model(24_000).unwrap();
    let (mean_e, sd_e) = residual_moments(&euler.detector()).unwrap();
    for c in doc["cases"].as_array().unwrap() {
        let k = c["k"].as_u64().unwrap() as usize;
        // The mean is a small difference of altitudes near 200 m: compare on that scale.
        assert!((mean[k] - c["mean"].as_f64().unwrap()).abs() < 1e-12 * 200.0, "mean at {k}");
        assert!((mean_e[k] - c["mean_euler"].as_f64().unwrap()).abs() < 1e-12 * 200.0, "Euler mean at {k}");
        assert!(rel(sd[k], c["sd"].as_f64().unwrap()) < 1e-12, "sd at {k}: {} vs {}", sd[k], c["sd"]);
        assert!(rel(sd_e[k], c["sd_euler"].as_f64().unwrap()) < 1e-12, "Euler sd at {k}");
    }
    let steps: Vec<usize> =
        doc["fault_at_1min_response_steps"].as_array().unwrap().iter().map(|v| v.as_u64().unwrap() as usize).collect();
    for (a, key_a) in [(0.003, "0.003"), (0.0075, "0.0075")] {
        let model = PitotExample { washout: a, ..PAPER }.model(24_000).unwrap();
        let det = model.detector();
        let comps = PAPER.components().unwrap();
        for (comp, name) in comps.iter().zip(["f_t", "f_s"]) {
            let g = fault_response(&det, comp, 1200, 24_000).unwrap();
            let want = doc["fault_at_1min_response"][format!("{name}_a{key_a}")].as_array().unwrap();
            for (&k, w) in steps.iter().zip(want) {
                let w = w.as_f64().unwrap();
                assert!((g[k] - w).abs() < 1e-11 * 5.0, "{name}, a = {a}, k = {k}: {} vs {w}", g[k]);
            }
        }
    }
}

#[test]
fn metrics_match_numpy() {
    let doc = reference();
    let model = PAPER.model(3600).unwrap();
    let det = model.detector();
    let comps = PAPER.components().unwrap();
    let eps = [2.0, 3.5, 5.0];
    let ths: Vec<Threshold> = eps.iter().map(|&e| Threshold::Constant(e)).collect();
    // The references beyond 3 min (4 and 5 min) cost tens of seconds unoptimised; the
    // reproduction (release) uses them.
    let cases: Vec<&Value> =
        doc["cases"].as_array().unwrap().iter().filter(|c| c["k"].as_u64().unwrap() <= 3600).collect();
    let at: Vec<usize> = cases.iter().map(|c| c["k"].as_u64().unwrap() as usize).collect();
    let opts = AnalysisOptions { algorithm: Algorithm::Superposition, ..AnalysisOptions::default() };
    let a = analyze(&det, &comps, &ths, &at, &opts).unwrap();
    let mut worst = 0.0f64;
    for (i, c) in cases.iter().enumerate() {
        for (j, e) in eps.iter().enumerate() {
            let want = &c[format!("eps_{e}")];
            let got = a.thresholds[j].steps[i];
            for (name, v) in [("p_tn", got.p_tn), ("p_fp", got.p_fp), ("p_fn", got.p_fn), ("p_tp", got.p_tp)] {
                let w = want[name].as_f64().unwrap();
                // numpy sums up to 1.3e7 terms naively; values below 1e-290 are underflow noise there.
                if w.abs() < 1e-290 && v.abs() < 1e-290 {
                    continue;
                }
                let e_ = rel(v, w);
                worst = worst.max(e_);
                assert!(e_ < 1e-9, "k = {}, ε = {e}, {name}: {v:e} vs {w:e}", at[i]);
            }
        }
    }
    eprintln!("worst relative difference to numpy: {worst:.1e}");
}

#[test]
fn bounded_mode_is_within_its_bound_on_the_pitot_example() {
    // At k = 2400 the bounded mode both skips far terms and interpolates the
    // static-pressure sum over the total-pressure response.
    let model = PAPER.model(2400).unwrap();
    let det = model.detector();
    let comps = PAPER.components().unwrap();
    let ths: Vec<Threshold> = [2.0, 3.5, 5.0].iter().map(|&e| Threshold::Constant(e)).collect();
    let exact = analyze(&det, &comps, &ths, &[600, 2400], &AnalysisOptions::default()).unwrap();
    let tol = 1e-9;
    let opts =
        AnalysisOptions { precision: fdcert::faultchain::Precision::Bounded { tol }, ..AnalysisOptions::default() };
    let bounded = analyze(&det, &comps, &ths, &[600, 2400], &opts).unwrap();
    for (se, sb) in exact.thresholds.iter().zip(&bounded.thresholds) {
        for (x, y) in se.steps.iter().zip(&sb.steps) {
            assert!(y.error_bound > 0.0 && y.error_bound <= tol, "{}", y.error_bound);
            for (u, v) in [(x.p_fn, y.p_fn), (x.p_tp, y.p_tp)] {
                assert!((u - v).abs() <= y.error_bound, "{u:e} vs {v:e}, bound {:e}", y.error_bound);
            }
        }
    }
}
