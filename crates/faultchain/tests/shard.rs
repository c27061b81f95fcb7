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

/// The detector of [`lti`]'s one-state system over `k` steps: noise on input 0, faults on 1..4.
fn scalar_detector(sys: &StateSpace, k: usize) -> Detector<'_, StateSpace> {
    Detector { system: sys, known: 0..0, noise: 0..1, fault: 1..4, x0: vec![0.0], known_input: Mat::zeros(0, k + 1) }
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
        let det = scalar_detector(&sys, k);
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
    let det = scalar_detector(&sys, k);
    let comps = components(2, 3, k);
    let thresholds = [Threshold::Constant(2.0)];
    let options = AnalysisOptions::default();
    let part =
        |i, n, at: &[usize]| analyze_shard(&det, &comps, &thresholds, at, &options, Shard::new(i, n).unwrap()).unwrap();
    let (a0, a1, a2) = (part(0, 3, &[k]), part(1, 3, &[k]), part(2, 3, &[k]));
    let refused = |r: Result<Analysis, FaultChainError>| match r {
        Err(FaultChainError::Shards(m)) => m,
        Err(FaultChainError::ShardPart { part, reason }) => format!("part {part}: {reason}"),
        other => panic!("not refused: {other:?}"),
    };
    assert!(merge(&[a0.clone(), a1.clone(), a2.clone()]).is_ok());
    assert_eq!(refused(merge(&[])), "none given");
    assert_eq!(refused(merge(&[a0.clone(), a2.clone()])), "shard 1/3 is missing");
    assert_eq!(refused(merge(&[a0.clone(), a1.clone(), a1.clone(), a2.clone()])), "part 2: shard 1/3 is given twice");
    assert_eq!(
        refused(merge(&[a0.clone(), a1.clone(), part(2, 3, &[k - 1])])),
        "part 2: steps k differ from the first part's"
    );
    assert_eq!(refused(merge(&[a0, part(1, 2, &[k])])), "part 1: shard.count = 2, the first part's is 3");
    assert!(matches!(Shard::new(3, 3), Err(FaultChainError::InvalidParameter { name: "shard index", .. })));
    assert!(matches!(Shard::new(0, 0), Err(FaultChainError::InvalidParameter { name: "shard count", .. })));
    let restricted = AnalysisOptions { algorithm: Algorithm::Restricted, ..AnalysisOptions::default() };
    assert!(matches!(
        analyze_shard(&det, &comps, &thresholds, &[5], &restricted, Shard::WHOLE),
        Err(FaultChainError::Unsupported(_))
    ));
}

/// Parts edited after they were written (as JSON, the only way in): a shard
/// that does not exist is not read back; a count far above the parts given
/// is a missing shard (nothing sized by it); a P(no failure) that does not
/// complement P(H_1), directly summed terms outside shard 0, a negative or
/// scaled chunk and a P(no failure) that differs between parts are refused,
/// naming the part and the field.
#[test]
fn merge_refuses_edited_parts_naming_the_part_and_field() {
    let k = 600;
    let sys = lti(0.5, 1.0);
    let det = scalar_detector(&sys, k);
    let comps = components(2, 3, k);
    let thresholds = [Threshold::Constant(2.0)];
    let bounded = AnalysisOptions { precision: Precision::Bounded { tol: 1e-9 }, ..AnalysisOptions::default() };
    let parts: Vec<serde_json::Value> = (0..2)
        .map(|i| {
            let p = analyze_shard(&det, &comps, &thresholds, &[k / 2, k], &bounded, Shard::new(i, 2).unwrap()).unwrap();
            serde_json::to_value(&p).unwrap()
        })
        .collect();
    let read = |v: &serde_json::Value| serde_json::from_value::<PartialAnalysis>(v.clone());
    let merged = |docs: &[serde_json::Value]| {
        let parts: Vec<PartialAnalysis> = docs.iter().map(|d| read(d).unwrap()).collect();
        match merge(&parts) {
            Err(FaultChainError::Shards(m)) => m,
            Err(FaultChainError::ShardPart { part, reason }) => format!("part {part}: {reason}"),
            other => panic!("not refused: {other:?}"),
        }
    };
    assert!(merge(&parts.iter().map(|d| read(d).unwrap()).collect::<Vec<_>>()).is_ok());
    let edit = |part: usize, f: &dyn Fn(&mut serde_json::Value)| {
        let mut docs = parts.clone();
        f(&mut docs[part]);
        docs
    };
    let shard =
        |index: u64, count: u64| edit(1, &|d| d["shard"] = serde_json::json!({ "index": index, "count": count }));
    assert!(read(&shard(0, 0)[1]).unwrap_err().to_string().contains("shard count = 0"));
    assert!(read(&shard(5, 2)[1]).unwrap_err().to_string().contains("shard index = 5"));
    let huge = [
        edit(0, &|d| d["shard"]["count"] = 1_000_000_000_000u64.into())[0].clone(),
        shard(1, 1_000_000_000_000)[1].clone(),
    ];
    assert_eq!(merged(&huge), "shard 2/1000000000000 is missing");
    let healthy = merged(&edit(1, &|d| d["steps"][1]["healthy"] = 0.5.into()));
    assert!(healthy.starts_with("part 1: steps[1].healthy = 0.5 with p_h1[1] = "), "{healthy}");
    let base = merged(&edit(1, &|d| d["steps"][0]["base"] = serde_json::json!([[0.1, 0.1, 0.0]])));
    assert_eq!(base, "part 1: steps[0].base: only shard 0 carries the directly summed terms");
    let negative = merged(&edit(1, &|d| d["steps"][0]["chunks"][0][0][0] = (-0.1).into()));
    assert_eq!(negative, "part 1: steps[0].chunks[0][0][0] = -0.1: must be a probability in [0, 1]");
    let scaled = |factor: f64| {
        let scale = |d: &mut serde_json::Value| {
            for v in d["steps"][0]["chunks"].as_array_mut().unwrap().iter_mut().flat_map(|c| c.as_array_mut().unwrap())
            {
                v[0] = (v[0].as_f64().unwrap() * factor).into();
            }
        };
        merged(&[edit(0, &scale)[0].clone(), edit(1, &scale)[1].clone()])
    };
    // P^TP at k = 300 five times over: a chunk above 1; a fifth more: each chunk a probability, their sum not.
    assert!(scaled(5.0).starts_with("part 0: steps[0].chunks[0][0][0] = "), "{}", scaled(5.0));
    let fifth = scaled(1.2);
    assert!(fifth.starts_with("at step k = 300, threshold 0: the chunks add up to P^TP + P^FN = "), "{fifth}");
    let healthy_ulp = |d: &mut serde_json::Value| {
        let h = d["steps"][1]["healthy"].as_f64().unwrap();
        d["steps"][1]["healthy"] = f64::from_bits(h.to_bits() - 1).into();
    };
    assert_eq!(merged(&edit(1, &healthy_ulp)), "part 1: steps[].healthy differ from the first part's");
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
