//! The intermittent-fault duplex chain against computations it does not
//! share: eq. (14) for permanent faults, Definition 2 evaluated on every
//! outcome of small windows, and a direct simulation of the duplex.

use fdcert_reliability::{
    FailureTime, FdiPerformance, Intermittency, ReliabilityError, SingleFrame, exact_sum, intermittent_duplex,
    threshold_test,
};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;

/// P(activity pattern over frames t..=last | bad at t), pattern bit i = frame t + 1 + i bad.
fn pattern_weight(a: Intermittency, bits: u64, frames: usize) -> (f64, Vec<bool>) {
    let mut w = 1.0;
    let mut bad = vec![true];
    for i in 0..frames {
        let now = bits >> i & 1 == 1;
        let before = *bad.last().unwrap();
        w *= match (before, now) {
            (true, true) => 1.0 - a.p_off,
            (true, false) => a.p_off,
            (false, true) => a.p_on,
            (false, false) => 1.0 - a.p_on,
        };
        bad.push(now);
    }
    (w, bad)
}

/// Bad at frames 1..=last for a failure at `t` (None: never) and its pattern.
fn outcomes(law: &FailureTime, a: Intermittency, last: usize) -> Vec<(f64, Vec<bool>)> {
    let n = law.horizon() as usize;
    let mut out = vec![(law.survives(), vec![false; last + 1])];
    for t in 1..=n {
        let frames = last - t;
        for bits in 0..1u64 << frames {
            let (w, after) = pattern_weight(a, bits, frames);
            let mut bad = vec![false; t];
            bad.extend(after);
            out.push((w * law.pmf(t as u64), bad));
        }
    }
    out
}

/// P_S,N by Definition 2 on every failure time, activity pattern and switch time.
fn definition_2(p: &FailureTime, b: &FailureTime, act: [Intermittency; 2], frame: SingleFrame, n0: usize) -> f64 {
    let n = p.horizon() as usize;
    let last = n + n0 - 1;
    let mut total = 0.0;
    for (wp, bad_p) in outcomes(p, act[0], last) {
        for (wb, bad_b) in outcomes(b, act[1], last) {
            // The switch at frame s (last + 1: never within the frames that matter).
            let mut stay = 1.0;
            for s in 1..=last + 1 {
                let switch = if s > last {
                    1.0
                } else if bad_p[s] {
                    frame.p_d
                } else {
                    frame.p_f
                };
                let w = wp * wb * stay * switch;
                stay *= 1.0 - switch;
                let bad = |k: usize| if k < s { bad_p[k] } else { bad_b[k] };
                if (1..=n).any(|k0| (k0..k0 + n0).all(bad)) {
                    total += w;
                }
            }
        }
    }
    total
}

fn law(kind: u8, q: f64, n: u64) -> FailureTime {
    match kind {
        0 => FailureTime::geometric(q, n).unwrap(),
        _ => FailureTime::discrete_weibull(q, 1.7, n).unwrap(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Small windows: the chain is Definition 2 over every outcome.
    #[test]
    fn the_chain_is_definition_2_on_every_outcome(
        n in 1u64..5, n0 in 1u64..4, q1 in 0.0f64..0.5, q2 in 0.0f64..0.5, kinds in (0u8..2, 0u8..2),
        p_f in 0.0f64..0.4, p_d in 0.3f64..1.0,
        a1 in (0.0f64..1.0, 0.0f64..1.0), a2 in (0.0f64..1.0, 0.0f64..1.0),
    ) {
        prop_assume!(n0 <= n);
        let (p, b) = (law(kinds.0, q1, n), law(kinds.1, q2, n));
        let act = [Intermittency { p_off: a1.0, p_on: a1.1 }, Intermittency { p_off: a2.0, p_on: a2.1 }];
        let frame = SingleFrame { p_f, p_d };
        let got = intermittent_duplex(&p, &b, act, frame, n0).unwrap().p_system();
        let want = definition_2(&p, &b, act, frame, n0 as usize);
        prop_assert!((got - want).abs() <= 1e-13 + 1e-12 * want, "{} vs {}", got, want);
    }

    /// Permanent faults: the chain is eq. (14) with IID decisions.
    #[test]
    fn permanent_faults_give_eq_14(
        n in 1u64..400, n0 in 1u64..30, q1 in 1e-6f64..0.05, q2 in 1e-6f64..0.05, kinds in (0u8..2, 0u8..2),
        p_f in 1e-8f64..0.05, p_d in 0.05f64..1.0,
    ) {
        prop_assume!(n0 <= n);
        let (p, b) = (law(kinds.0, q1, n), law(kinds.1, q2, n));
        let frame = SingleFrame { p_f, p_d };
        let got = intermittent_duplex(&p, &b, [Intermittency::PERMANENT; 2], frame, n0).unwrap().p_system();
        let want = exact_sum(&p, &b, &FdiPerformance::iid(frame, n0, n).unwrap()).unwrap().p_system();
        prop_assert!((got / want - 1.0).abs() <= 1e-12, "{} vs {}", got, want);
    }
}

/// Hu and Seiler's example (one hour at 100 Hz, MTBF 1000 h, N0 = 20) with
/// permanent faults is eq. (14) to 1e-10 over 3.6e5 frames.
#[test]
fn the_paper_example_with_permanent_faults_is_eq_14() {
    let n = 360_000;
    let act = FailureTime::from_mtbf(1000.0, 0.01, n).unwrap();
    let frame = threshold_test(5.03, 3.5).unwrap();
    let got = intermittent_duplex(&act, &act, [Intermittency::PERMANENT; 2], frame, 20).unwrap();
    let want = exact_sum(&act, &act, &FdiPerformance::iid(frame, 20, n).unwrap()).unwrap();
    assert!((got.p_system() / want.p_system() - 1.0).abs() < 1e-10, "{got:?} vs {want:?}");
    // With the backup selected the system fails when it has failed too: eq. (14)'s last two terms.
    let backup = want.false_alarm + want.detected_or_early;
    assert!((got.backup_selected / backup - 1.0).abs() < 1e-10, "{} vs {backup}", got.backup_selected);
}

/// A direct simulation of the duplex frame by frame (failure times by their
/// hazards, activity chains, decisions, runs of bad frames) agrees within
/// 4.5 binomial standard errors.
#[test]
fn a_simulated_duplex_agrees() {
    let (n, n0) = (60u64, 3usize);
    let (q1, q2) = (0.01, 0.02);
    let (p, b) = (FailureTime::geometric(q1, n).unwrap(), FailureTime::geometric(q2, n).unwrap());
    let act = [Intermittency { p_off: 0.4, p_on: 0.2 }, Intermittency { p_off: 0.1, p_on: 0.5 }];
    let frame = SingleFrame { p_f: 0.005, p_d: 0.3 };
    let got = intermittent_duplex(&p, &b, act, frame, n0 as u64).unwrap();
    let runs = 200_000;
    let mut rng = ChaCha20Rng::seed_from_u64(11);
    let (mut on_primary, mut on_backup) = (0u64, 0u64);
    for _ in 0..runs {
        // 0 healthy, 1 bad, 2 dormant; q per frame.
        let (mut sp, mut sb, mut switched, mut run) = (0u8, 0u8, false, 0usize);
        for k in 1..=n as usize + n0 - 1 {
            for (s, q, a) in [(&mut sp, q1, act[0]), (&mut sb, q2, act[1])] {
                let u: f64 = rng.random();
                *s = match *s {
                    0 if k as u64 <= n && u < q => 1,
                    0 => 0,
                    1 if u < a.p_off => 2,
                    1 => 1,
                    _ if u < a.p_on => 1,
                    _ => 2,
                };
            }
            if !switched {
                let u: f64 = rng.random();
                switched = u < if sp == 1 { frame.p_d } else { frame.p_f };
            }
            let bad = if switched { sb == 1 } else { sp == 1 };
            run = if bad && (run > 0 || k as u64 <= n) { run + 1 } else { 0 };
            if run == n0 {
                if switched {
                    on_backup += 1
                } else {
                    on_primary += 1
                }
                break;
            }
        }
    }
    for (count, p) in [(on_primary, got.primary_selected), (on_backup, got.backup_selected)] {
        let est = count as f64 / runs as f64;
        let se = (p * (1.0 - p) / runs as f64).sqrt();
        assert!((est - p).abs() < 4.5 * se, "simulated {est} vs chain {p} (se {se})");
    }
    // The simulation resolves intermittency: with permanent faults the chain is far outside.
    let permanent = intermittent_duplex(&p, &b, [Intermittency::PERMANENT; 2], frame, n0 as u64).unwrap();
    let est = (on_primary + on_backup) as f64 / runs as f64;
    assert!((permanent.p_system() - est).abs() > 10.0 * (est / runs as f64).sqrt(), "{permanent:?} vs {est} ({got:?})");
}

#[test]
fn bad_input_is_refused_by_name() {
    let p = FailureTime::geometric(0.01, 50).unwrap();
    let frame = SingleFrame { p_f: 0.01, p_d: 0.9 };
    let bad = Intermittency { p_off: 1.5, p_on: 0.1 };
    assert!(matches!(
        intermittent_duplex(&p, &p, [bad, Intermittency::PERMANENT], frame, 3),
        Err(ReliabilityError::InvalidParameter { name: "p_off", value: 1.5, .. })
    ));
    for n0 in [0, 51] {
        assert!(matches!(
            intermittent_duplex(&p, &p, [Intermittency::PERMANENT; 2], frame, n0),
            Err(ReliabilityError::InvalidParameter { name: "n0", .. })
        ));
    }
    let other = FailureTime::geometric(0.01, 40).unwrap();
    assert!(matches!(
        intermittent_duplex(&p, &other, [Intermittency::PERMANENT; 2], frame, 3),
        Err(ReliabilityError::HorizonMismatch { .. })
    ));
    let nan = SingleFrame { p_f: f64::NAN, p_d: 0.9 };
    assert!(matches!(
        intermittent_duplex(&p, &p, [Intermittency::PERMANENT; 2], nan, 3),
        Err(ReliabilityError::InvalidParameter { name: "p_f", .. })
    ));
}
