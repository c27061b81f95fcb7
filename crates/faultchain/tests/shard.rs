//! Shards merge into the unsharded analysis bit for bit: random detectors
//! (LTI by shifting, LTV by superposition), one to three components, exact
//! and bounded sums, any shard count, the parts merged in any order after a
//! JSON round trip; and the merge refuses parts that do not tile one analysis.

mod common;

use fdcert_faultchain::{
    Activity, Algorithm, Analysis, AnalysisOptions, Detector, FailureLaw, FaultChainError, FaultComponent, FaultSignal,
    PartialAnalysis, Precision, Shard, Threshold, analyze, analyze_shard, merge,
};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{Dynamics, StateSpace};
use proptest::prelude::*;

/// Every number of the analysis as bits (so -0.0, 0.0 and NaN are told apart).
fn bits(a: &Analysis) -> Vec<u64> {
    let mut v: Vec<u64> = a.mean.iter().chain(&a.std).chain(&a.p_h1).map(|x| x.to_bits()).collect();
    for s in &a.thresholds {
        for m in &s.steps {
            v.extend(
                [m.p_tn, m.p_fp, m.p_fn, m.p_tp, m.p_d.unwrap_or(f64::NAN), m.p_f, m.error_bound].map(f64::to_bits),
            );
        }
    }
    v
}

fn lti(a: f64, g: f64) -> StateSpace {
    StateSpace::new(
        Mat::from_fn(1, 1, |_, _| a).as_ref(),
        Mat::from_fn(1, 4, |_, j| [0.5, g, 0.3, -0.4][j]).as_ref(),
        Mat::from_fn(1, 1, |_, _| 1.0).as_ref(),
        Mat::from_fn(1, 4, |_, j| [0.2, 0.0, 0.1, 0.0][j]).as_ref(),
        0.01,
    )
    .unwrap()
}

fn components(l: usize, fault_inputs: usize, k: usize) -> Vec<FaultComponent> {
    (0..l)
        .map(|i| {
            let mut f = vec![0.0; fault_inputs];
            f[i % fault_inputs] = 1.0 + i as f64;
            FaultComponent {
                name: format!("c{i}"),
                law: FailureLaw::geometric([2e-4, 5e-3, 1e-3][i]).unwrap(),
                signal: if i == 1 {
                    FaultSignal::Ramp(f.iter().map(|x| x * 10.0 / k as f64).collect())
                } else {
                    FaultSignal::Bias(f)
                },
                activity: Activity::Permanent,
            }
        })
        .collect()
}

/// The shards of one analysis, each written as JSON and read back, merged in `order`.
fn sharded<D: Dynamics + Sync>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    thresholds: &[Threshold],
    at: &[usize],
    options: &AnalysisOptions<'_>,
    count: usize,
    rotate: usize,
) -> Analysis {
    let mut parts: Vec<PartialAnalysis> = (0..count)
        .map(|i| {
            let p = analyze_shard(det, comps, thresholds, at, options, Shard::new(i, count).unwrap()).unwrap();
            serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap()
        })
        .collect();
    parts.rotate_left(rotate % count);
    merge(&parts).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn lti_shards_merge_bit_identically(
        a in -0.9f64..0.95,
        g in 0.2f64..1.5,
        l in 1usize..=3,
        k in 200usize..1300,
        count in 1usize..9,
        rotate in 0usize..9,
        bounded in any::<bool>(),
    ) {
        // ℓ = 3 exact is O(k³) per step: keep it short.
        let k = if l == 3 && !bounded { k / 8 } else { k };
        let sys = lti(a, g);
        let det = Detector { system: &sys, known: 0..0, noise: 0..1, fault: 1..4, x0: vec![0.0], known_input: Mat::zeros(0, k + 1) };
        let comps = components(l, 3, k);
        let thresholds = [Threshold::Constant(2.0), Threshold::Constant(3.5)];
        let at = [k / 3, k];
        let precision = if bounded { Precision::Bounded { tol: 1e-9 } } else { Precision::Exact };
        let options = AnalysisOptions { algorithm: Algorithm::Shift, precision, progress: None };
        let whole = analyze(&det, &comps, &thresholds, &at, &options).unwrap();
        let merged = sharded(&det, &comps, &thresholds, &at, &options, count, rotate);
        prop_assert_eq!(bits(&whole), bits(&merged));
        prop_assert_eq!(whole, merged);
    }
}

#[test]
fn ltv_superposition_shards_merge_bit_identically() {
    let k = 700;
    let sys = common::two_state_ltv(k, 0.05);
    let det = Detector {
        system: &sys,
        known: 0..1,
        noise: 1..3,
        fault: 3..5,
        x0: vec![0.1, 0.0],
        known_input: Mat::from_fn(1, k + 1, |_, _| 0.5),
    };
    let comps = components(2, 2, k);
    let thresholds = [Threshold::Constant(1.5), Threshold::Sequence((0..=k).map(|j| 2.0 + j as f64 * 1e-3).collect())];
    let at: Vec<usize> = (0..=k).step_by(50).collect();
    for precision in [Precision::Exact, Precision::Bounded { tol: 1e-10 }] {
        let options = AnalysisOptions { algorithm: Algorithm::Superposition, precision, progress: None };
        let whole = analyze(&det, &comps, &thresholds, &at, &options).unwrap();
        for count in [1, 2, 3, 5] {
            assert_eq!(
                bits(&whole),
                bits(&sharded(&det, &comps, &thresholds, &at, &options, count, 1)),
                "{count} shards"
            );
        }
    }
}

#[test]
fn merge_refuses_what_does_not_tile_one_analysis() {
    let k = 600;
    let sys = lti(0.5, 1.0);
    let det = Detector {
        system: &sys,
        known: 0..0,
        noise: 0..1,
        fault: 1..4,
        x0: vec![0.0],
        known_input: Mat::zeros(0, k + 1),
    };
    let comps = components(2, 3, k);
    let thresholds = [Threshold::Constant(2.0)];
    let options = AnalysisOptions::default();
    let part =
        |i, n, at: &[usize]| analyze_shard(&det, &comps, &thresholds, at, &options, Shard::new(i, n).unwrap()).unwrap();
    let (a0, a1, a2) = (part(0, 3, &[k]), part(1, 3, &[k]), part(2, 3, &[k]));
    let refused = |r: Result<Analysis, FaultChainError>| match r {
        Err(FaultChainError::Shards(m)) => m,
        other => panic!("not refused: {other:?}"),
    };
    assert!(merge(&[a0.clone(), a1.clone(), a2.clone()]).is_ok());
    assert_eq!(refused(merge(&[])), "none given");
    assert_eq!(refused(merge(&[a0.clone(), a2.clone()])), "shard 1/3 is missing");
    assert_eq!(refused(merge(&[a0.clone(), a1.clone(), a1.clone(), a2.clone()])), "shard 1/3 is given twice");
    assert_eq!(refused(merge(&[a0.clone(), a1.clone(), part(2, 3, &[k - 1])])), "their steps differ");
    assert_eq!(refused(merge(&[a0, part(1, 2, &[k])])), "their shard counts differ");
    assert!(matches!(Shard::new(3, 3), Err(FaultChainError::InvalidParameter { name: "shard index", .. })));
    assert!(matches!(Shard::new(0, 0), Err(FaultChainError::InvalidParameter { name: "shard count", .. })));
    let restricted = AnalysisOptions { algorithm: Algorithm::Restricted, ..AnalysisOptions::default() };
    assert!(matches!(
        analyze_shard(&det, &comps, &thresholds, &[5], &restricted, Shard::WHOLE),
        Err(FaultChainError::Unsupported(_))
    ));
}

#[test]
fn a_shard_knows_its_place_and_signals_their_width() {
    use fdcert_faultchain::{FaultSignal, Shard};
    let s = Shard::new(2, 5).unwrap();
    assert_eq!((s.index(), s.count()), (2, 5));
    assert!(Shard::new(5, 5).is_err() && Shard::new(0, 0).is_err());
    let bias = FaultSignal::Bias(vec![1.0, -2.0]);
    let ramp = FaultSignal::Ramp(vec![0.5]);
    let held = FaultSignal::Samples(vec![vec![1.0, 0.0, 3.0], vec![2.0, 0.0, 3.0]]);
    assert_eq!((bias.dim(), ramp.dim(), held.dim()), (2, 1, 3));
    assert!(bias.is_constant() && !ramp.is_constant() && !held.is_constant());
}
