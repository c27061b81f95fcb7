//! Rare-event validation (importance sampling) against the exact first-order
//! metrics, with a fixed seed: the exact values lie inside the 95 %
//! intervals (each check fails falsely about once in 20 seeds, so the seed is
//! fixed and the test is a regression of the estimator, not a lottery), the
//! bounds of a general residual lie above the intervals' lower ends, and the
//! result does not depend on the thread count.

use fdcert_certify::{
    Actuator, Duplex, FaultSignal, Kind, Problem, ResidualModel, Timing, ValidationOptions, estimate_false_alarm,
    validate, worst_case::Options,
};
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::{Mat, mat};

fn problem(a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, d: Mat<f64>, size: f64) -> Problem {
    let sys = StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.01).unwrap();
    Problem::new(
        ResidualModel::new(sys, &[]).unwrap(),
        FaultSignal::Bias(vec![size]),
        Timing { rate_hz: 100.0, hours: 1.0, n0: 20 },
        Duplex {
            primary: Actuator { mtbf_hours: 1000.0, weibull_beta: None },
            backup: Actuator { mtbf_hours: 1000.0, weibull_beta: None },
            common_cause_mtbf_hours: None,
            requirement_per_hour: Some(1e-5),
            inspection_interval_flights: None,
        },
        Options::default(),
    )
    .unwrap()
}

#[test]
fn exact_first_order_metrics_lie_inside_the_validation_intervals() {
    // examples/certify_ar1.toml.
    let p = problem(mat![[0.9]], mat![[0.3, 0.1]], mat![[1.0]], mat![[0.0, 1.0]], 3.5);
    let c = p.certify(5.0).unwrap();
    assert_eq!(c.p_system.kind, Kind::Exact);
    let v = validate(&p, 5.0, &ValidationOptions { samples: 20_000, seed: 7, rel_target: None }).unwrap();
    let inside = |x: f64, e: &fdcert_certify::Estimate| e.ci_low <= x && x <= e.ci_high;
    eprintln!(
        "{v:#?}\nexact: fa {}, m1 {}, p {}",
        c.metrics.false_alarm.value, c.metrics.missed_detection.value, c.p_system.value
    );
    assert!(inside(c.metrics.false_alarm.value, &v.false_alarm));
    assert!(inside(c.metrics.missed_detection.value, &v.missed_detection));
    assert!(inside(c.p_system.value, &v.p_system));
    // Rare events seen with a bounded relative error: P̂_F ≈ 1.2e-7 to about 1 % from 2e4 samples.
    assert!(v.false_alarm.ci_high / v.false_alarm.value - 1.0 < 0.02);
}

#[test]
fn bounds_of_a_general_residual_lie_above_the_intervals() {
    // A second-order residual with direct noise feedthrough: the metrics are bounds.  At 5 σ the
    // false alarm is not rare (the window allowance is large); at 6.5 σ with a larger fault both
    // metrics are rare and the half-space bound is the active one.
    for (t_over_sd, size) in [(5.0, 2.0), (6.5, 6.0)] {
        let p = problem(
            mat![[0.6, 0.3], [-0.2, 0.5]],
            mat![[0.4, 0.0, 0.2], [0.1, 0.3, 0.0]],
            mat![[1.0, 0.5]],
            mat![[0.2, 0.1, 1.0]],
            size,
        );
        let h = t_over_sd * p.nominal_sd();
        let c = p.certify(h).unwrap();
        assert_eq!(c.p_system.kind, Kind::UpperBound);
        let v = validate(&p, h, &ValidationOptions { samples: 8_000, seed: 3, rel_target: None }).unwrap();
        eprintln!("{v:#?}\nbounds: fa {}, m1 {}", c.metrics.false_alarm.value, c.metrics.missed_detection.value);
        assert!(c.metrics.false_alarm.value >= v.false_alarm.ci_low);
        assert!(c.metrics.missed_detection.value >= v.missed_detection.ci_low);
        assert!(c.p_system.value >= v.p_system.ci_low);
        // The other side: every lower end at or below the interval's upper end.
        assert!(c.metrics.false_alarm.bracket().lower() <= v.false_alarm.ci_high);
        assert!(c.metrics.missed_detection.bracket().lower() <= v.missed_detection.ci_high);
        assert!(c.p_system.bracket().lower() <= v.p_system.ci_high);
        assert!(c.p_system.bracket().lower() > 0.0);
    }
}

#[test]
fn validation_is_bit_identical_across_thread_counts_and_stops_at_its_target() {
    let p = problem(mat![[0.9]], mat![[0.3, 0.1]], mat![[1.0]], mat![[0.0, 1.0]], 3.5);
    let o = ValidationOptions { samples: 4_000, seed: 11, rel_target: None };
    let many = validate(&p, 5.0, &o).unwrap();
    let one =
        rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| validate(&p, 5.0, &o).unwrap());
    assert_eq!(format!("{many:?}"), format!("{one:?}"));
    let early = validate(&p, 5.0, &ValidationOptions { samples: 200_000, seed: 11, rel_target: Some(0.05) }).unwrap();
    assert!(early.false_alarm.samples < 200_000);
    assert!(early.false_alarm.ci_high - early.false_alarm.value <= 0.05 * early.false_alarm.value);
}

#[test]
fn sharded_validation_merges_into_the_whole_run_bit_for_bit() {
    use fdcert_certify::{ValidationPart, merge_validation, validate_shard};
    let bits = |v: &fdcert_certify::Validation| format!("{v:?}"); // Debug prints every f64 in round-trip form
    for (p, h) in [
        (problem(mat![[0.9]], mat![[0.3, 0.1]], mat![[1.0]], mat![[0.0, 1.0]], 3.5), 5.0),
        (
            problem(
                mat![[0.6, 0.3], [-0.2, 0.5]],
                mat![[0.4, 0.0, 0.2], [0.1, 0.3, 0.0]],
                mat![[1.0, 0.5]],
                mat![[0.3, 0.0, 1.0]],
                2.0,
            ),
            5.0,
        ),
    ] {
        let sd = p.nominal_sd();
        let options = ValidationOptions { samples: 9_000, seed: 11, rel_target: None };
        let whole = validate(&p, h * sd, &options).unwrap();
        for count in [1u64, 2, 4, 13] {
            // Written and read back as JSON, merged in reverse order.
            let parts: Vec<ValidationPart> = (0..count)
                .rev()
                .map(|i| {
                    let part = validate_shard(&p, h * sd, &options, i, count).unwrap();
                    serde_json::from_str(&serde_json::to_string(&part).unwrap()).unwrap()
                })
                .collect();
            assert_eq!(bits(&merge_validation(&p, h * sd, &options, &parts).unwrap()), bits(&whole), "{count} shards");
        }
        let part = |i, n| validate_shard(&p, h * sd, &options, i, n).unwrap();
        let refused = |parts: &[ValidationPart]| merge_validation(&p, h * sd, &options, parts).unwrap_err().to_string();
        assert!(refused(&[part(0, 3), part(2, 3)]).contains("shard 1/3 is missing"));
        assert!(refused(&[part(0, 2), part(0, 2), part(1, 2)]).contains("part 1: shard 0/2 is given twice"));
        assert!(refused(&[]).contains("none given"));
        let other = ValidationOptions { seed: 12, ..options };
        let mixed = [part(0, 2), validate_shard(&p, h * sd, &other, 1, 2).unwrap()];
        assert!(refused(&mixed).contains("part 1: options (samples 9000, seed 12) differ from the run's"));
        // Parts edited after they were written (as JSON): a count of 0 or 1e15, an index past the
        // count, another threshold or sample count, sums no batch of weights can have.
        let edited = |i: u64, f: &dyn Fn(&mut serde_json::Value)| {
            let mut v = serde_json::to_value(part(i, 2)).unwrap();
            f(&mut v);
            serde_json::from_value::<ValidationPart>(v).unwrap()
        };
        let zero = [edited(0, &|v| v["count"] = 0.into()), edited(1, &|v| v["count"] = 0.into())];
        assert!(refused(&zero).contains("part 0: count = 0: at least 1 shard"));
        let huge = |v: &mut serde_json::Value| v["count"] = 1_000_000_000_000_000u64.into();
        assert!(refused(&[edited(0, &huge), edited(1, &huge)]).ends_with("shard 2/1000000000000000 is missing"));
        assert!(refused(&[part(0, 2), edited(1, &|v| v["index"] = 5.into())]).contains("part 1: index = 5"));
        let threshold = |v: &mut serde_json::Value| v["threshold"] = (h * sd * 1.01).into();
        assert!(refused(&[edited(0, &threshold), edited(1, &threshold)]).contains("part 0: threshold = "));
        let samples = |v: &mut serde_json::Value| v["options"]["samples"] = 8000.into();
        assert!(refused(&[edited(0, &samples), edited(1, &samples)]).contains("part 0: options (samples 8000"));
        for (field, value) in [("sum", -1.0), ("sum_sq", -1.0), ("max", 1e300), ("n", 999.0)] {
            let sums = |v: &mut serde_json::Value| {
                v["estimators"][0]["sums"][0][field] = if field == "n" { (value as u64).into() } else { value.into() };
            };
            let m = refused(&[part(0, 2), edited(1, &sums)]);
            assert!(m.contains(&format!("part 1: estimators[0].sums[0].{field} = ")), "{m}");
        }
        let with_target = ValidationOptions { rel_target: Some(0.1), ..options };
        assert!(validate_shard(&p, h * sd, &with_target, 0, 2).unwrap_err().to_string().contains("relative target"));
        assert!(validate_shard(&p, h * sd, &options, 2, 2).is_err());
    }
}

#[test]
fn the_observed_validation_reports_every_batch_and_changes_nothing() {
    use fdcert_certify::validate_observed;
    let p = problem(mat![[0.9]], mat![[0.3, 0.1]], mat![[1.0]], mat![[0.0, 1.0]], 3.5);
    let options = ValidationOptions { samples: 5_000, seed: 3, rel_target: None };
    let last = std::sync::Mutex::new((0u64, 0u64, 0u64)); // calls, largest done, total
    let report = |done: u64, total: u64| {
        let mut l = last.lock().unwrap();
        *l = (l.0 + 1, l.1.max(done), total);
    };
    let observed = validate_observed(&p, 5.0, &options, Some(&report)).unwrap();
    // Three estimators of 5 batches each, every one reported once.
    assert_eq!(*last.lock().unwrap(), (15, 15, 15));
    assert_eq!(format!("{observed:?}"), format!("{:?}", validate(&p, 5.0, &options).unwrap()));
}

#[test]
fn a_zero_variance_interval_still_holds_the_exact_value() {
    // Independent frames r = n + f: the missed-detection estimator has zero variance, so its interval
    // is only its numerical error; the exact M(1) = (1 - P_D)^N0 must lie inside it.
    let p = problem(mat![[0.0]], mat![[0.0, 0.0]], mat![[0.0]], mat![[1.0, 1.0]], 3.5);
    let c = p.certify(5.0).unwrap();
    let v = validate(&p, 5.0, &ValidationOptions { samples: 3_000, seed: 1, rel_target: None }).unwrap();
    let e = &v.missed_detection;
    assert_eq!(e.cv, 0.0, "{e:?}");
    let exact = c.metrics.missed_detection.value;
    assert!(e.ci_low <= exact && exact <= e.ci_high, "{exact} outside [{}, {}]", e.ci_low, e.ci_high);
    // The interval is no wider than the numerical error of 20 interval probabilities.
    assert!(e.ci_high - e.ci_low <= 2.0 * 20.0 * 1e-13 * e.value * (1.0 + 1e-9));
}

/// A threshold so high that no sample sees a second alarm in the window
/// (every weight is N p1, the sample variance is 0): the exact AR(1) false
/// alarm, N p1 less the clustering, must still be inside the interval.
/// Before the Clopper–Pearson lower end the interval was a point at N p1,
/// above the truth.
#[test]
fn a_false_alarm_whose_alarms_never_cluster_in_the_samples_keeps_a_valid_interval() {
    let (rho, threshold, frames) = (0.3f64, 7.0, 100u64);
    let beta: Vec<f64> = (0..200).map(|l| rho.powi(l) / (1.0 - rho * rho)).collect();
    let options = ValidationOptions { samples: 4_000, seed: 3, rel_target: None };
    let (e, window) = estimate_false_alarm(&beta, frames, threshold, &options, None).unwrap();
    assert!(window > 5 && window < 199, "window {window}");
    assert!(e.max_weight_share * 4000.0 - 1.0 < 1e-9, "a second alarm was sampled: {e:?}");
    let exact = fdcert_gauss::ar1_false_alarm(beta[0], beta[1], threshold, frames).unwrap();
    assert!(e.ci_low <= exact && exact <= e.ci_high, "{exact:e} outside [{:e}, {:e}]", e.ci_low, e.ci_high);
    // And lags that stop before the correlation has decayed are refused.
    let short = &beta[..10];
    assert!(
        estimate_false_alarm(short, frames, threshold, &options, None)
            .unwrap_err()
            .to_string()
            .contains("give more lags")
    );
}

/// Every estimate is a probability: at a threshold of 1e-300 every frame alarms and the union
/// estimator's weights N p1 / C reach N / (2L + 1), far above 1 (it reported 1031.9 and a P_S,N of
/// 1.03); an undetectable fault (size 0 at 14 σ: M = 1) widened its interval past 1.  Both are
/// clamped to [0, 1] with the estimator's own numbers kept; only the first is impossible.
#[test]
fn estimates_are_clamped_to_probabilities_and_impossible_ones_are_marked() {
    let options = ValidationOptions { samples: 2000, seed: 1, rel_target: None };
    let p = problem(mat![[0.9]], mat![[0.3, 0.1]], mat![[1.0]], mat![[0.0, 1.0]], 3.5);
    let v = validate(&p, 1e-300, &options).unwrap();
    for e in [&v.false_alarm, &v.missed_detection, &v.missed_average, &v.p_system] {
        assert!((0.0..=1.0).contains(&e.value) && e.ci_low <= e.ci_high && e.ci_high <= 1.0, "{e:?}");
    }
    let raw = v.false_alarm.unclamped.expect("the false alarm was clamped");
    assert!(raw.value > 1.0 && v.false_alarm.impossible(), "{raw:?}");
    assert!(v.p_system.impossible(), "{:?}", v.p_system);
    let undetectable = problem(mat![[0.9]], mat![[0.3, 0.1]], mat![[1.0]], mat![[0.0, 1.0]], 0.0);
    let v = validate(&undetectable, 10.0, &options).unwrap();
    let m = &v.missed_detection;
    assert_eq!((m.value, m.ci_high), (1.0, 1.0), "{m:?}");
    assert!(m.unclamped.is_some_and(|u| u.ci_high > 1.0) && !m.impossible(), "{m:?}");
    // An estimate inside [0, 1] is left as it was.
    let v = validate(&p, 5.0, &options).unwrap();
    assert!(v.false_alarm.unclamped.is_none() && !v.false_alarm.impossible());
}
