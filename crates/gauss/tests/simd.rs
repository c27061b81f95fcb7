//! The SIMD slice kernels against the scalar functions, bit for bit.
//!
//! The scalar functions run the lane code with one `pulp::Scalar` lane; the
//! slice kernels run it with the widest level the processor has (AVX2 on
//! this project's x86-64 machines, NEON on aarch64).  Equal bits over every
//! branch of the kernels — body, both tails, the cancellation-free narrow
//! integral, underflow, NaN and infinities, every slice length around the
//! register and block sizes — is what "the same numbers on every machine"
//! rests on.

use fdcert_gauss::{GaussError, prob_inside, prob_inside_batch, prob_outside, prob_outside_batch, threshold_sums};
use proptest::prelude::*;

fn assert_batches_match(eps: f64, means: &[f64], sd: f64) {
    let mut out = vec![0.0; means.len()];
    prob_outside_batch(eps, means, sd, &mut out).unwrap();
    for (m, o) in means.iter().zip(&out) {
        assert_eq!(o.to_bits(), prob_outside(eps, *m, sd).to_bits(), "outside eps {eps} mean {m} sd {sd}");
    }
    prob_inside_batch(eps, means, sd, &mut out).unwrap();
    for (m, o) in means.iter().zip(&out) {
        assert_eq!(o.to_bits(), prob_inside(eps, *m, sd).to_bits(), "inside eps {eps} mean {m} sd {sd}");
    }
}

/// Σ scale·w·P in four partial sums (term j into sum j mod 4), from the
/// scalar functions: the order `threshold_sums` documents.
fn four_way(eps: f64, shift: f64, g: &[f64], w: &[f64], scale: f64, sd: f64) -> (f64, f64) {
    let (mut o, mut i) = ([0.0f64; 4], [0.0f64; 4]);
    for (j, (&gj, &wj)) in g.iter().zip(w).enumerate() {
        let m = shift + gj;
        let out = prob_outside(eps, m, sd);
        let inside = if out <= 0.5 { 1.0 - out } else { prob_inside(eps, m, sd) };
        let weight = scale * wj;
        o[j % 4] += weight * out;
        i[j % 4] += weight * inside;
    }
    ((o[0] + o[1]) + (o[2] + o[3]), (i[0] + i[1]) + (i[2] + i[3]))
}

#[test]
fn every_branch_and_length() {
    // Means from the body to past underflow, with a few special values.
    let mut means: Vec<f64> = (0..400).map(|i| -50.0 + 0.25 * i as f64).collect();
    means.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, 1e300, -1e-300]);
    for (eps, sd) in [(3.5, 0.7), (2.0, 1.0), (1e-3, 1.0), (0.2, 0.05), (0.0, 1.0), (40.0, 1.0), (5.0, 1e-3)] {
        for len in [0, 1, 3, 4, 5, 7, 8, 9, 63, 64, 65, 129, means.len()] {
            assert_batches_match(eps, &means[..len], sd);
        }
        assert_batches_match(eps, &means, sd);
    }
    // Degenerate thresholds and deviations take the scalar path in both.
    for (eps, sd) in [
        (-1.0, 1.0),
        (1.0, 0.0),
        (f64::NAN, 1.0),
        (1.0, f64::NAN),
        (1.0, -1.0),
        (f64::INFINITY, 2.0),
        (1.0, f64::INFINITY),
    ] {
        assert_batches_match(eps, &means, sd);
    }
}

#[test]
fn threshold_sums_follow_the_documented_order() {
    let g: Vec<f64> = (0..200).map(|i| 12.0 * ((i * 37) % 200) as f64 / 200.0 - 4.0).collect();
    let w: Vec<f64> = (0..200).map(|i| 1e-3 * (1.0 + (i % 7) as f64)).collect();
    for len in [0, 1, 2, 3, 4, 5, 63, 64, 65, 127, 128, 200] {
        for (eps, shift, sd) in
            [(3.5, 0.0, 0.7), (1e-3, 2.0, 1.0), (2.0, -30.0, 0.5), (-1.0, 0.0, 1.0), (1.0, 0.0, 0.0)]
        {
            let s = threshold_sums(eps, shift, &g[..len], &w[..len], 0.25, sd).unwrap();
            let (o, i) = four_way(eps, shift, &g[..len], &w[..len], 0.25, sd);
            if eps >= 0.0 && sd > 0.0 {
                assert_eq!(
                    (s.outside.to_bits(), s.inside.to_bits()),
                    (o.to_bits(), i.to_bits()),
                    "len {len} eps {eps}"
                );
            } else {
                // Point-mass answers: every term is 0 or its weight.
                assert!(
                    (s.outside - o).abs() <= 1e-15
                        && (s.inside + s.outside - 0.25 * w[..len].iter().sum::<f64>()).abs() <= 1e-15
                );
            }
        }
    }
    let err = threshold_sums(1.0, 0.0, &g, &w[..3], 1.0, 1.0).unwrap_err();
    assert_eq!(err, GaussError::LengthMismatch { what: "weights", expected: 200, found: 3 });
}

fn mean_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -60.0..60.0f64,
        1 => -1e6..1e6f64,
        1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, 1e-310]),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Random thresholds, deviations (1e-4 … 1e4) and means: batch = scalar.
    #[test]
    fn batch_equals_scalar(eps in 0.0..30.0f64, log_sd in -4.0..4.0f64, means in prop::collection::vec(mean_strategy(), 0..150)) {
        let sd = 10f64.powf(log_sd);
        assert_batches_match(eps * sd, &means, sd);
    }

    /// Random weights and offsets: the sums are the four-way scalar sums, bit for bit.
    #[test]
    fn sums_equal_scalar(eps in 0.0..10.0f64, shift in -20.0..20.0f64, sd in 0.05..5.0f64,
                         terms in prop::collection::vec((-30.0..30.0f64, 0.0..1.0f64), 0..150)) {
        let (g, w): (Vec<f64>, Vec<f64>) = terms.into_iter().unzip();
        let s = threshold_sums(eps, shift, &g, &w, 0.5, sd).unwrap();
        let (o, i) = four_way(eps, shift, &g, &w, 0.5, sd);
        prop_assert_eq!((s.outside.to_bits(), s.inside.to_bits()), (o.to_bits(), i.to_bits()));
    }
}
