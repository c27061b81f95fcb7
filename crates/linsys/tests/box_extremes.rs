//! The spectrum's range over a box of several uncertain parameters
//! (`UncertainSystem::spectrum_range`, branch and bound) against an
//! independent computation: Φ_R(ω, Δ) of the closed loop Δ ⋆ M (`upper_lft`,
//! then the frequency response of the closed system) at sampled points.
//! A bound must hold at every sample; the bracket must be as tight as the
//! documented gap.

use fdcert_linsys::faer::Mat;
use fdcert_linsys::{SPECTRUM_RANGE_GAP, StateSpace, UncertainSystem, frequency_response};
use proptest::prelude::*;
use std::f64::consts::PI;

/// M with k uncertainty channels, `noise` noise inputs, two states: entries
/// from `e`, A scaled to spectral norm 0.8, the channels' feedthrough M11(∞)
/// scaled small so that every Δ in the box is well posed.
fn interconnection(k: usize, noise: usize, e: &[f64]) -> StateSpace {
    let n = 2;
    let at = |i: usize| e[i % e.len()];
    let a = Mat::from_fn(n, n, |i, j| at(i * n + j));
    let norm = a.singular_values().unwrap().into_iter().fold(1e-9, f64::max);
    let a = Mat::from_fn(n, n, |i, j| 0.8 * a[(i, j)] / norm);
    let b = Mat::from_fn(n, k + noise, |i, j| at(5 + i * (k + noise) + j));
    let c = Mat::from_fn(k + 1, n, |i, j| at(17 + i * n + j));
    let d =
        Mat::from_fn(k + 1, k + noise, |i, j| if i < k && j < k { 0.1 * at(29 + i * k + j) } else { at(37 + i + j) });
    StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.01).unwrap()
}

/// `points` samples per axis of the box (ends included), every combination.
fn samples(ranges: &[(f64, f64)], points: usize) -> Vec<Vec<f64>> {
    ranges.iter().fold(vec![Vec::new()], |acc, &(lo, hi)| {
        acc.iter()
            .flat_map(|p| {
                (0..points).map(move |i| {
                    let mut q = p.clone();
                    q.push(if i + 1 == points { hi } else { lo + (hi - lo) * i as f64 / (points - 1) as f64 });
                    q
                })
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Two or three parameters, random systems, boxes and frequencies: every
    /// sampled Φ_R lies in [lower, upper], each attained value is Φ_R at its
    /// point, and the bracket is within the gap: the search settles within
    /// `MAX_SPECTRUM_RANGE_CELLS` splits on these small systems.
    #[test]
    fn every_sampled_spectrum_lies_in_the_bounds(
        k in 2usize..=3,
        noise in 1usize..=2,
        e in proptest::collection::vec(-1.0f64..1.0, 48),
        widths in proptest::collection::vec(0.05f64..0.6, 3),
        omega in 0.0f64..PI,
    ) {
        let m = interconnection(k, noise, &e);
        // The box shrunk, where needed, until ‖M11(e^{jω})‖_F max|δ| <= 0.9: by the
        // small-gain theorem every Δ in it is then well posed (the dynamics can make
        // M11 large at ω even with a small feedthrough, and a box with a singular
        // I − M11 Δ inside is rightly refused as ill posed).
        let response = frequency_response(&m, &[omega]).unwrap();
        let m11 = (0..k).flat_map(|i| (0..k).map(move |j| (i, j))).map(|(i, j)| response[0][(i, j)].norm_sqr()).sum::<f64>().sqrt();
        let widest = widths[..k].iter().copied().fold(0.0, f64::max);
        let shrink = (0.9 / (m11 * widest)).min(1.0);
        let ranges: Vec<(f64, f64)> =
            widths[..k].iter().enumerate().map(|(i, &w)| (-w * shrink, w * shrink * (0.5 + 0.25 * i as f64))).collect();
        let sys = UncertainSystem::new(m, &ranges).unwrap();
        let r = sys.spectrum_range(omega).unwrap();
        let points = if k == 2 { 41 } else { 13 };
        let mut seen = (f64::INFINITY, f64::NEG_INFINITY);
        for d in samples(&ranges, points) {
            let v = sys.residual_spectrum(&d, &[omega]).unwrap()[0];
            prop_assert!(v >= r.lower * (1.0 - 1e-12) - 1e-300 && v <= r.upper * (1.0 + 1e-12), "Δ = {d:?}: {v} outside {r:?}");
            seen = (seen.0.min(v), seen.1.max(v));
        }
        for (value, at) in [(r.lower_attained, &r.lower_at), (r.upper_attained, &r.upper_at)] {
            let direct = sys.residual_spectrum(at, &[omega]).unwrap()[0];
            prop_assert!((value - direct).abs() <= 1e-12 * r.upper, "{value} at {at:?}, directly {direct}");
        }
        prop_assert!(r.lower <= r.lower_attained && r.upper_attained <= r.upper, "{r:?}");
        prop_assert!(r.upper - r.upper_attained <= 2.0 * SPECTRUM_RANGE_GAP * r.upper, "max not settled: {r:?}");
        prop_assert!(r.lower_attained - r.lower <= 2.0 * SPECTRUM_RANGE_GAP * r.upper, "min not settled: {r:?}");
        // The sampled extremes lie inside the attained bracket's tolerance too.
        prop_assert!(seen.1 <= r.upper_attained * (1.0 + 1e-8) && seen.0 >= r.lower_attained - 1e-8 * r.upper, "{seen:?} vs {r:?}");
    }
}

/// One parameter given as two, the second with a zero-width range: the
/// branch and bound reproduces the exact one-parameter extremes.
#[test]
fn a_degenerate_second_parameter_gives_the_exact_extremes() {
    let e: Vec<f64> = (0..48).map(|i| ((i * 37 % 101) as f64 / 50.0) - 1.0).collect();
    let m2 = interconnection(2, 1, &e);
    // The same M with the second channel removed (its input and output dropped).
    let keep_in: Vec<usize> = (0..m2.n_inputs()).filter(|&j| j != 1).collect();
    let keep_out: Vec<usize> = (0..m2.n_outputs()).filter(|&i| i != 1).collect();
    let b = Mat::from_fn(2, keep_in.len(), |i, j| m2.b()[(i, keep_in[j])]);
    let c = Mat::from_fn(keep_out.len(), 2, |i, j| m2.c()[(keep_out[i], j)]);
    let d = Mat::from_fn(keep_out.len(), keep_in.len(), |i, j| m2.d()[(keep_out[i], keep_in[j])]);
    let m1 = StateSpace::new(m2.a(), b.as_ref(), c.as_ref(), d.as_ref(), 0.01).unwrap();
    let one = UncertainSystem::new(m1, &[(-0.4, 0.3)]).unwrap();
    let two = UncertainSystem::new(m2, &[(-0.4, 0.3), (0.0, 0.0)]).unwrap();
    for omega in [0.0, 0.4, 1.3, 2.9, PI] {
        let (x, y) = (one.spectrum_range(omega).unwrap(), two.spectrum_range(omega).unwrap());
        let tol = 2.0 * SPECTRUM_RANGE_GAP * x.upper;
        assert!((x.upper - y.upper).abs() <= tol && (x.lower - y.lower).abs() <= tol, "ω = {omega}: {x:?} vs {y:?}");
    }
}
