//! The m-consecutive persistence rule in the certification chain, against
//! computations that do not use its Markov chain or its bounds: every
//! exceedance sequence enumerated (independent frames, small windows), the
//! threshold test (m = 1), and a Monte Carlo simulation of a correlated
//! residual generator.

use fdcert_certify::{
    CertifyError, FaultSignal, Kind, Missed, Problem, ResidualModel, Timing, ValidationOptions, validate,
    worst_case::Options,
};
use fdcert_gauss::{compensated_sum, prob_inside, prob_outside};
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::{Mat, mat};
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};

mod common;

fn problem(sys: (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>), fault: FaultSignal, timing: Timing) -> Problem {
    let (a, b, c, d) = sys;
    let sys = StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.01).unwrap();
    Problem::new(ResidualModel::new(sys, &[]).unwrap(), fault, timing, common::plain_duplex(), Options::default())
        .unwrap()
}

/// r = 1.3 n + f: independent frames.
fn iid() -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    (mat![[0.0]], mat![[0.0, 0.0]], mat![[0.0]], mat![[1.3, 1.0]])
}

/// Whether the exceedance sequence `e` has m in a row.
fn has_run(e: impl Iterator<Item = bool>, m: usize) -> bool {
    let mut run = 0;
    e.into_iter().any(|x| {
        run = if x { run + 1 } else { 0 };
        run >= m
    })
}

/// P(a run of m) (`run = true`) or P(no run of m) over frames with
/// exceedance probabilities `p` and quiet probabilities `q`: the compensated
/// sum of the probabilities of the exceedance sequences of that kind (each
/// kind summed directly, so neither is one minus the other).
fn enumerate(p: &[f64], q: &[f64], m: usize, run: bool) -> f64 {
    compensated_sum(
        (0u32..1 << p.len())
            .filter(|bits| has_run((0..p.len()).map(|i| bits >> i & 1 == 1), m) == run)
            .map(|bits| (0..p.len()).map(|i| if bits >> i & 1 == 1 { p[i] } else { q[i] }).product::<f64>()),
    )
}

/// Independent frames, a ramp (so P_D changes from frame to frame), N = 12,
/// N0 = 4, m = 2 and 3: F and every M(k) agree with the enumeration.
#[test]
fn independent_frames_agree_with_every_exceedance_sequence() {
    let timing = Timing { rate_hz: 100.0, hours: 12.0 / 360_000.0, n0: 4 };
    let h = 2.0;
    for m in [2, 3] {
        let p = problem(iid(), FaultSignal::Ramp(vec![0.6]), timing).with_persistence(m).unwrap();
        let c = p.certify(h).unwrap();
        assert_eq!((c.metrics.false_alarm.kind, c.metrics.missed_detection.kind), (Kind::Exact, Kind::Exact));
        let (p_f, q_f) = (prob_outside(h, 0.0, 1.3), prob_inside(h, 0.0, 1.3));
        let fa = enumerate(&[p_f; 12], &[q_f; 12], m, true);
        let got = c.metrics.false_alarm.value;
        assert!((got - fa).abs() <= 1e-13 * fa, "m = {m}: F {got:e} vs {fa:e}");
        let Missed::Table(table) = &c.metrics.missed else { panic!("a table per failure frame") };
        assert_eq!(table.len(), 12);
        for (k, &got) in (1..=12).zip(table) {
            // Frames 1..k−1 fault-free, then the ramp's four frames.
            let (mut p, mut q) = (vec![p_f; k - 1], vec![q_f; k - 1]);
            p.extend((0..4).map(|i| prob_outside(h, 0.6 * (i + 1) as f64, 1.3)));
            q.extend((0..4).map(|i| prob_inside(h, 0.6 * (i + 1) as f64, 1.3)));
            let want = enumerate(&p, &q, m, false);
            assert!((got - want).abs() <= 1e-13 * want, "m = {m}, k = {k}: M {got:e} vs {want:e}");
        }
        assert_eq!(c.metrics.missed_detection.value, table[0]);
    }
}

/// m = 1 is the threshold test, bit for bit; bad rules are refused by name,
/// and the validation, which estimates the threshold test, refuses a rule.
#[test]
fn one_frame_is_the_threshold_test_and_bad_rules_are_refused() {
    let timing = Timing { rate_hz: 100.0, hours: 1.0, n0: 20 };
    let ar1 = (mat![[0.9]], mat![[0.3, 0.1]], mat![[1.0]], mat![[0.0, 1.0]]);
    for sys in [iid(), ar1.clone()] {
        let plain = problem(sys.clone(), FaultSignal::Bias(vec![3.5]), timing).certify(5.0).unwrap();
        let one = problem(sys, FaultSignal::Bias(vec![3.5]), timing).with_persistence(1).unwrap().certify(5.0).unwrap();
        assert_eq!(plain, one);
    }
    for m in [0, 1001] {
        let e = problem(iid(), FaultSignal::Bias(vec![3.5]), timing).with_persistence(m).unwrap_err();
        assert!(matches!(e, CertifyError::InvalidParameter { name: "decision.persistence", .. }), "{e}");
    }
    let p = problem(ar1, FaultSignal::Bias(vec![3.5]), timing).with_persistence(2).unwrap();
    let e = validate(&p, 5.0, &ValidationOptions { samples: 100, seed: 1, rel_target: None }).unwrap_err();
    assert!(matches!(e, CertifyError::Validation(_)), "{e}");
}

/// A second-order residual with direct noise feedthrough (correlated frames),
/// m = 2 and 3: both metrics are upper bounds above the lower end of a 95 %
/// interval from a simulation of the generator (stationary start).
#[test]
fn correlated_bounds_lie_above_a_simulation() {
    const RUNS: usize = 20_000;
    let timing = Timing { rate_hz: 100.0, hours: 0.001, n0: 10 };
    let (a, b, c, d) = (
        mat![[0.6, 0.3], [-0.2, 0.5]],
        mat![[0.4, 0.2, 0.0], [0.1, 0.0, 0.0]],
        mat![[1.0, 0.5]],
        mat![[0.3, 0.0, 1.0]],
    );
    let sd = problem((a.clone(), b.clone(), c.clone(), d.clone()), FaultSignal::Bias(vec![1.0]), timing).nominal_sd();
    let (h, size) = (3.0 * sd, 2.5 * sd);
    let p = problem((a.clone(), b.clone(), c.clone(), d.clone()), FaultSignal::Bias(vec![size]), timing);
    let frames = timing.frames().unwrap() as usize;
    // The stationary state covariance by iterating P ← A P Aᵀ + B_w B_wᵀ, its Cholesky factor for the start.
    let bw = Mat::from_fn(2, 2, |i, j| b[(i, j)]);
    let mut cov = Mat::<f64>::zeros(2, 2);
    for _ in 0..2000 {
        cov = &a * &cov * a.transpose() + &bw * bw.transpose();
    }
    let l00 = cov[(0, 0)].sqrt();
    let l10 = cov[(1, 0)] / l00;
    let l11 = (cov[(1, 1)] - l10 * l10).sqrt();
    for m in [2, 3] {
        let cert = p.clone().with_persistence(m).unwrap().certify(h).unwrap();
        let (fa, md) = (&cert.metrics.false_alarm, &cert.metrics.missed_detection);
        assert_eq!((fa.kind, md.kind), (Kind::UpperBound, Kind::UpperBound));
        let mut rng = ChaCha20Rng::seed_from_u64(5 + m as u64);
        let mut draw = || -> f64 { StandardNormal.sample(&mut rng) };
        let (mut false_alarms, mut misses) = (0usize, 0usize);
        for _ in 0..RUNS {
            for (fault, last) in [(0.0, frames), (size, timing.n0 as usize)] {
                let (z0, z1) = (draw(), draw());
                let mut x = [l00 * z0, l10 * z0 + l11 * z1];
                let exceed: Vec<bool> = (0..last)
                    .map(|_| {
                        let w = [draw(), draw()];
                        let r = c[(0, 0)] * x[0] + c[(0, 1)] * x[1] + d[(0, 0)] * w[0] + d[(0, 1)] * w[1] + fault;
                        x = [
                            a[(0, 0)] * x[0] + a[(0, 1)] * x[1] + b[(0, 0)] * w[0] + b[(0, 1)] * w[1],
                            a[(1, 0)] * x[0] + a[(1, 1)] * x[1] + b[(1, 0)] * w[0] + b[(1, 1)] * w[1],
                        ];
                        r.abs() > h
                    })
                    .collect();
                let alarm = has_run(exceed.into_iter(), m);
                if fault == 0.0 && alarm {
                    false_alarms += 1;
                }
                if fault != 0.0 && !alarm {
                    misses += 1;
                }
            }
        }
        let low = |count: usize| {
            let est = count as f64 / RUNS as f64;
            est - 1.96 * (est * (1.0 - est) / RUNS as f64).sqrt() - 1.0 / RUNS as f64
        };
        println!(
            "m = {m}: false alarm bound {:.4e} ({}) vs simulated {:.4e}; missed detection bound {:.4e} vs simulated {:.4e}",
            fa.value,
            fa.method,
            false_alarms as f64 / RUNS as f64,
            md.value,
            misses as f64 / RUNS as f64
        );
        assert!(fa.value >= low(false_alarms), "m = {m}: {fa:?} vs {false_alarms} of {RUNS}");
        assert!(md.value >= low(misses), "m = {m}: {md:?} vs {misses} of {RUNS}");
        // The rule cannot alarm more often than the threshold test, nor miss less.
        let plain = p.certify(h).unwrap();
        assert!(fa.value <= plain.metrics.false_alarm.value);
        let single: f64 = (0..m).map(|_| prob_inside(h, size, sd)).sum::<f64>();
        assert!(md.value <= single.min(1.0) + 1e-12);
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 24, ..Default::default() })]

    /// Random correlated first-order residuals r = x + d w₁ + f, x⁺ = a x + b w₀
    /// (stationary start), thresholds, faults and m = 2..=4 over 40 frames,
    /// N0 = 6: both bounds are at least the simulated frequency less 4.5
    /// binomial standard errors (4000 runs per case, seeded from the case).
    #[test]
    fn correlated_bounds_hold_on_random_residuals(
        a in -0.95f64..0.95,
        b in 0.1f64..1.0,
        d in 0.0f64..1.0,
        h_sigmas in 0.5f64..3.0,
        f_sigmas in 0.0f64..4.0,
        m in 2usize..=4,
    ) {
        const RUNS: usize = 4000;
        let timing = Timing { rate_hz: 100.0, hours: 40.0 / 360_000.0, n0: 6 };
        let sys = (mat![[a]], mat![[b, 0.0, 0.0]], mat![[1.0]], mat![[0.0, d, 1.0]]);
        let sd = (b * b / (1.0 - a * a) + d * d).sqrt();
        let (h, size) = (h_sigmas * sd, f_sigmas * sd);
        let cert = problem(sys, FaultSignal::Bias(vec![size]), timing).with_persistence(m).unwrap().certify(h).unwrap();
        let mut rng = ChaCha20Rng::seed_from_u64((a.to_bits() ^ h.to_bits()).wrapping_add(m as u64));
        let mut draw = || -> f64 { StandardNormal.sample(&mut rng) };
        let (mut false_alarms, mut misses) = (0usize, 0usize);
        for _ in 0..RUNS {
            for (fault, frames) in [(0.0, 40), (size, 6)] {
                let mut x = b / (1.0 - a * a).sqrt() * draw();
                let exceed: Vec<bool> = (0..frames)
                    .map(|_| {
                        let (w0, w1) = (draw(), draw());
                        let r = x + d * w1 + fault;
                        x = a * x + b * w0;
                        r.abs() > h
                    })
                    .collect();
                let alarm = has_run(exceed.into_iter(), m);
                false_alarms += usize::from(fault == 0.0 && alarm);
                misses += usize::from(fault != 0.0 && !alarm);
            }
        }
        for (bound, count, what) in [
            (cert.metrics.false_alarm.value, false_alarms, "false alarm"),
            (cert.metrics.missed_detection.value, misses, "missed detection"),
        ] {
            let est = count as f64 / RUNS as f64;
            let slack = 4.5 * (est * (1.0 - est) / RUNS as f64).sqrt() + 1.0 / RUNS as f64;
            proptest::prop_assert!(bound >= est - slack, "{what}: bound {bound:e} below simulated {est:e}");
        }
    }
}
