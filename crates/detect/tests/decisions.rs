//! Decision functions against exact computations and Wald's theory; the
//! two-level logic, simulation and accommodation on cases with known answers.

use fdcert_detect::*;
use fdcert_gauss::norm_sf;
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::{Mat, mat};
use fdcert_parity::{Ensemble, KalmanFilter, Noise, ParityCheck, Window, parity_space, residual_statistics};
use rand_distr::{Distribution, StandardNormal};

fn normal(rng: &mut rand_chacha::ChaCha20Rng) -> f64 {
    StandardNormal.sample(rng)
}

/// The up-down counter on a white unit Gaussian residual: the exact chain
/// against 20 000 Monte Carlo runs; the exact value must lie in the 99.9 %
/// Wilson interval (false failure 1e-3 per compared step, 3 steps).
#[test]
fn up_down_counter_false_alarm_matches_its_exact_chain() {
    let eps = 1.5;
    let counter = UpDownCounter::new(eps, 2.0, 1.0, 5.0, Some(0.0)).unwrap();
    let p = 2.0 * norm_sf(eps);
    let exact = counter.first_alarm_probabilities(p, 60, 1.0).unwrap();
    for &k in &[10usize, 30, 60] {
        let mc = estimate_probability(20_000, 0x5eed_0c01 + k as u64, |rng| {
            let mut c = counter.clone();
            (0..=k).any(|_| c.step(normal(rng)))
        });
        let (lo, hi) = mc.wilson(0.999).unwrap();
        assert!(lo <= exact[k] && exact[k] <= hi, "k = {k}: exact {} vs MC {} [{lo}, {hi}]", exact[k], mc.estimate());
    }
    // Without a floor the exact chain is refused; bad parameters are typed errors.
    assert!(UpDownCounter::new(eps, 2.0, 1.0, 5.0, None).unwrap().first_alarm_probabilities(p, 5, 1.0).is_err());
    assert!(UpDownCounter::new(eps, 0.5, 1.0, 5.0, None).is_err());
    assert!(UpDownCounter::new(-1.0, 2.0, 1.0, 5.0, None).is_err());
}

/// Scalar SPRT, N(0, 1) noise, signatures 1 (first) vs 0 (second), α = β = 0.01.
/// Wald's inequalities bound the error rates: α' <= α/(1−β), β' <= β/(1−α)
/// (checked against the 99.9 % Clopper–Pearson lower end); the average sample
/// number is Wald's approximation plus at most the overshoot (≈ 2.5 steps
/// here), checked with 3 standard errors.
#[test]
fn sprt_error_rates_and_sample_numbers_follow_wald() {
    let (alpha, beta) = (0.01, 0.01);
    let t = wald_thresholds(alpha, beta).unwrap();
    assert!((t.0 - (0.99f64 / 0.01).ln()).abs() < 1e-15 && (t.1 + t.0).abs() < 1e-12);
    let (t9, _) = wald_thresholds(1e-4, 1e-4).unwrap();
    assert!((t9 - 9.21).abs() < 0.005, "±9.2 of Sec. 5.1.4: {t9}");
    let cov = mat![[1.0]];
    let sprt = Sprt::new(vec![0], &[1.0], &[0.0], cov.as_ref(), t).unwrap();
    let (asn1, asn0) = sprt.wald_average_sample_numbers(alpha, beta);
    for (mean, wrong, asn, bound) in [
        (1.0, SprtOutcome::AcceptSecond, asn1, beta / (1.0 - alpha)),
        (0.0, SprtOutcome::AcceptFirst, asn0, alpha / (1.0 - beta)),
    ] {
        let mut lengths = Vec::new();
        let errors = estimate_probability(20_000, 0x5eed_5791 + mean as u64, |rng| {
            let mut s = sprt.clone();
            let mut n = 0;
            loop {
                n += 1;
                let out = s.step(&[mean + normal(rng)]).unwrap();
                if out != SprtOutcome::Continue {
                    lengths.push(n as f64);
                    return out == wrong;
                }
            }
        });
        let (lo, _) = errors.clopper_pearson(0.999).unwrap();
        assert!(lo <= bound, "error rate {} exceeds Wald's bound {bound}", errors.estimate());
        let m = sample_mean(&lengths).unwrap();
        assert!(
            m.mean + 3.0 * m.standard_error >= asn && m.mean <= asn + 3.0 + 3.0 * m.standard_error,
            "ASN {} vs Wald {asn}",
            m.mean
        );
    }
}

#[test]
fn wssr_weight_and_statistic() {
    assert!((age_weight(0.02, 0.02).unwrap() - (-1.0f64).exp()).abs() < 1e-16);
    assert!(age_weight(0.02, 0.0).is_err());
    let mut w = WssrTrigger::new(vec![1], mat![[4.0]].as_ref(), 0.5, 1.0).unwrap();
    // W = v²/4 = 1 → s = 0.5, then 0.75: alarm only above 1.
    assert!(!w.step(&[9.0, 2.0]).unwrap());
    assert_eq!(w.statistic(), 0.5);
    assert!(!w.step(&[9.0, 2.0]).unwrap());
    assert_eq!(w.statistic(), 0.75);
    assert!(w.step(&[0.0]).is_err());
}

#[test]
fn windowed_llr_of_white_residuals_is_the_summed_form() {
    // White residuals: C_vq = blkdiag(C⁰), ℓ = v̄ᵀ C⁰⁻¹ Σ v − ½ (q+1) v̄ᵀ C⁰⁻¹ v̄ (eq. (5-12)).
    let c0 = mat![[2.0, 0.3], [0.3, 1.0]];
    let lags = vec![c0.clone(), Mat::zeros(2, 2), Mat::zeros(2, 2)];
    let big = window_covariance(&lags, 2).unwrap();
    let vbar = [0.4, -0.2];
    let mean: Vec<f64> = (0..3).flat_map(|_| vbar).collect();
    let mut llr = WindowedLlr::new(&mean, big.as_ref(), 2).unwrap();
    let samples = [[0.1, 0.2], [0.5, -0.1], [-0.3, 0.4], [0.2, 0.2]];
    let inv = {
        let det = 2.0 * 1.0 - 0.09;
        mat![[1.0 / det, -0.3 / det], [-0.3 / det, 2.0 / det]]
    };
    let g = [inv[(0, 0)] * vbar[0] + inv[(0, 1)] * vbar[1], inv[(1, 0)] * vbar[0] + inv[(1, 1)] * vbar[1]];
    let q_form = g[0] * vbar[0] + g[1] * vbar[1];
    let mut outs = Vec::new();
    for s in &samples {
        outs.push(llr.step(s).unwrap());
    }
    assert_eq!(outs[..2], [None, None]);
    for (k, out) in outs.iter().enumerate().skip(2) {
        let sum = [(k - 2..=k).map(|i| samples[i][0]).sum::<f64>(), (k - 2..=k).map(|i| samples[i][1]).sum::<f64>()];
        let want = g[0] * sum[0] + g[1] * sum[1] - 1.5 * q_form;
        assert!((out.unwrap() - want).abs() < 1e-13);
    }
}

#[test]
fn proportion_intervals() {
    let p = Proportion { successes: 0, trials: 10 };
    let (lo, hi) = p.clopper_pearson(0.95).unwrap();
    assert_eq!(lo, 0.0);
    assert!((hi - (1.0 - 0.025f64.powf(0.1))).abs() < 1e-12, "{hi}");
    let q = Proportion { successes: 37, trials: 100 };
    let (w_lo, w_hi) = q.wilson(0.95).unwrap();
    let (c_lo, c_hi) = q.clopper_pearson(0.95).unwrap();
    assert!(w_lo < 0.37 && 0.37 < w_hi && c_lo <= w_lo + 0.01 && c_hi >= w_hi - 0.01);
    assert!(q.wilson(1.5).is_err());
    // All successes: the closed form a^(1/n); more successes than trials is refused.
    let all = Proportion { successes: 10, trials: 10 }.clopper_pearson(0.95).unwrap();
    assert!((all.0 - 0.025f64.powf(0.1)).abs() < 1e-15 && all.1 == 1.0, "{all:?}");
    assert!(Proportion { successes: 11, trials: 10 }.clopper_pearson(0.95).is_err());
    assert!(Proportion { successes: 0, trials: 0 }.clopper_pearson(0.95).is_err());
}

/// The exact coverage Σ_k P(k) [p in CI(k)] of the Clopper–Pearson interval
/// is at least its confidence, near 0 too (Wilson's is not there: 6.8 % of
/// runs with p = 3.5e-5, n = 2000 see one event, and its lower end at one
/// event is above p).
#[test]
fn clopper_pearson_covers_at_least_its_confidence_at_every_p() {
    let confidence = 1.0 - 0.05 / 44.0;
    for n in [50u64, 2000] {
        for p in [3.5e-5f64, 1e-3, 0.05, 0.3, 0.9] {
            // ln P(k), carried in logs: (1 − p)^n underflows for p = 0.9.
            let mut ln_pmf = n as f64 * (-p).ln_1p();
            let mut covered = 0.0;
            for k in 0..=n {
                let (lo, hi) = Proportion { successes: k, trials: n }.clopper_pearson(confidence).unwrap();
                if lo <= p && p <= hi {
                    covered += ln_pmf.exp();
                }
                ln_pmf += ((n - k) as f64 / (k + 1) as f64).ln() + (p / (1.0 - p)).ln();
            }
            assert!(covered >= confidence - 1e-9, "n = {n}, p = {p}: coverage {covered}");
        }
    }
    // Wilson's lower end at one event in 2000 is above p = 3.5e-5.
    assert!(Proportion { successes: 1, trials: 2000 }.wilson(confidence).unwrap().0 > 3.5e-5);
}

/// Two sensors, one residual each, signatures: a bias of sensor 1 moves
/// residual 1 only.  A failure of sensor 2 triggers and is isolated; with no
/// failure after a forced trigger the verify tests clear.
#[test]
fn two_level_isolates_and_clears() {
    let var = 1.0;
    let build = || {
        let triggers = vec![
            WssrTrigger::new(vec![0], mat![[var]].as_ref(), 0.37, 4.0).unwrap(),
            WssrTrigger::new(vec![1], mat![[var]].as_ref(), 0.37, 4.0).unwrap(),
        ];
        let t = wald_thresholds(1e-4, 1e-4).unwrap();
        let cov2 = mat![[var, 0.0], [0.0, var]];
        let tests = vec![
            PairTest {
                first: 1,
                second: 0,
                sprt: Sprt::new(vec![0], &[3.0], &[0.0], mat![[var]].as_ref(), t).unwrap(),
            },
            PairTest {
                first: 2,
                second: 0,
                sprt: Sprt::new(vec![1], &[3.0], &[0.0], mat![[var]].as_ref(), t).unwrap(),
            },
            PairTest {
                first: 2,
                second: 1,
                sprt: Sprt::new(vec![0, 1], &[0.0, 3.0], &[3.0, 0.0], cov2.as_ref(), t).unwrap(),
            },
        ];
        TwoLevel::new(triggers, tests, 2).unwrap()
    };
    let mut rng = trial_rng(0x5eed_2222, 0);
    let mut logic = build();
    let mut events = Vec::new();
    for k in 0..200 {
        let bias = if k >= 50 { 3.0 } else { 0.0 };
        events.extend(logic.step(&[normal(&mut rng), bias + normal(&mut rng)]).unwrap());
    }
    let isolated: Vec<_> = events
        .iter()
        .filter_map(|e| if let FdiEvent::Isolated { sensor, step } = e { Some((*sensor, *step)) } else { None })
        .collect();
    assert_eq!(isolated.len(), 1, "{events:?}");
    assert!(isolated[0].0 == 2 && isolated[0].1 >= 50, "{events:?}");
    assert_eq!(logic.ambiguity_set(), vec![2]);
    // A 3σ spike triggers (s = 0.63·9 > 4) without deciding any SPRT at once;
    // then no failure: the verify tests clear.  (A 20σ spike would isolate
    // sensor 1 at the trigger sample: the SPRTs start there.)
    let mut logic = build();
    let mut events = logic.step(&[3.0, 0.0]).unwrap();
    for _ in 0..100 {
        events.extend(logic.step(&[normal(&mut rng), normal(&mut rng)]).unwrap());
    }
    assert!(matches!(events[0], FdiEvent::Triggered { step: 0, trigger: 0 }));
    assert!(events.iter().any(|e| matches!(e, FdiEvent::Cleared { .. })), "{events:?}");
}

fn plant() -> StateSpace {
    StateSpace::new(
        mat![[0.9, 0.1], [0.0, 0.7]].as_ref(),
        mat![[0.0], [1.0]].as_ref(),
        mat![[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]].as_ref(),
        mat![[0.0], [0.0], [0.2]].as_ref(),
        0.01,
    )
    .unwrap()
}

/// A known model: the exact p = 0 parity check is zero until the bias, then
/// the bias times its sensitivity; the nominal Kalman filter's residual
/// settles on the analytic steady mean; runs are bit-identical per seed.
#[test]
fn simulation_residuals_on_a_known_model() {
    let sys = plant();
    let basis = parity_space(&sys, 0).unwrap();
    let w: Vec<f64> = (0..4).map(|i| basis[(i, 0)]).collect();
    let check = ParityCheck { window: Window::new(0, 3, 1), coefficients: w.clone(), metric: 0.0 };
    let filter = KalmanFilter::new(&sys, mat![[0.3, 0.0, 0.2], [0.0, 0.3, 0.2]].as_ref()).unwrap();
    let sim = Simulation {
        truth: sys.clone(),
        input: InputModel::Markov { variances: vec![1.0], tau: 0.1 },
        sensor_noise: vec![0.0; 3],
        failures: vec![BiasFailure { time: 0.5, sensor: 2, size: 0.1 }],
        duration: 3.0,
        seed: 7,
    };
    let trace = simulate(&sim, std::slice::from_ref(&check), Some(&filter)).unwrap();
    assert_eq!(trace, simulate(&sim, std::slice::from_ref(&check), Some(&filter)).unwrap());
    for (k, &t) in trace.time.iter().enumerate() {
        let want = if t >= 0.5 - 1e-12 { 0.1 * w[2] } else { 0.0 };
        assert!((trace.parity[k][0] - want).abs() < 1e-12, "t = {t}: {}", trace.parity[k][0]);
        if t < 0.5 {
            assert!(trace.kalman[k].iter().all(|v| v.abs() < 1e-12));
        }
    }
    let stats =
        residual_statistics(&filter, &sys, &Noise::diagonal(&[1.0], &[0.0; 3]).unwrap(), &[0.0, 0.0, 0.1], None, 0)
            .unwrap();
    let last = trace.kalman.last().unwrap();
    for (i, (got, want)) in last.iter().zip(&stats.mean).enumerate() {
        assert!((got - want).abs() < 1e-9, "{i}: {got} vs {want}");
    }
    let _ = Ensemble::uniform(vec![sys]).unwrap();
    let bad = Simulation { failures: vec![BiasFailure { time: 0.1, sensor: 3, size: 1.0 }], ..sim };
    assert!(simulate(&bad, &[], None).is_err());
}

/// An exact order-1 output relation of an autonomous model gives, after the
/// sensor is declared failed (its readings replaced by garbage), an open-loop
/// estimate equal to the true sensor value.
#[test]
fn open_loop_accommodation_reproduces_a_lost_sensor() {
    let sys = plant();
    let auto = StateSpace::new(sys.a(), Mat::zeros(2, 0).as_ref(), sys.c(), Mat::zeros(3, 0).as_ref(), 0.01).unwrap();
    // The order-1 relation with the largest y3(k) coefficient.
    let basis = parity_space(&auto, 1).unwrap();
    let win = Window::new(1, 3, 0);
    let col = (0..basis.ncols())
        .max_by(|&a, &b| basis[(win.output_index(1, 2), a)].abs().total_cmp(&basis[(win.output_index(1, 2), b)].abs()))
        .unwrap();
    let check = ParityCheck { window: win, coefficients: (0..6).map(|i| basis[(i, col)]).collect(), metric: 0.0 };
    // K = 1: in normal operation ŷ = y, so the history is exact when the sensor fails.
    let mut est = SensorEstimator::new(&check, 2, 1.0).unwrap();
    let mut x = [1.0, -0.5];
    for k in 0..40 {
        let y = [x[0], x[1], x[0] + x[1]];
        if k == 5 {
            est.declare_failed();
        }
        let fed = if k >= 5 { [y[0], y[1], 1e3] } else { y };
        let yhat = est.step(&fed, &[]).unwrap();
        assert!((yhat - y[2]).abs() < 1e-9, "k = {k}: {yhat} vs {}", y[2]);
        x = [0.9 * x[0] + 0.1 * x[1], 0.7 * x[1]];
    }
}

/// SPRTs that start before the trigger (`with_lookback`): at the trigger
/// they have run over the buffered samples, so the statistic is the sum of
/// the LLR increments 2v − 2 (signature 2 against 0, unit variance) over
/// the lookback and the trigger sample, computed here by hand.
#[test]
fn sprts_may_start_before_the_trigger() {
    let one = mat![[1.0]];
    let make = |lookback: usize| {
        let trigger = WssrTrigger::new(vec![0], one.as_ref(), 0.0, 9.0).unwrap(); // s = v²: fires at |v| > 3
        let sprt = Sprt::new(vec![0], &[2.0], &[0.0], one.as_ref(), (9.2, -9.2)).unwrap();
        TwoLevel::new(vec![trigger], vec![PairTest { first: 1, second: 0, sprt }], 1).unwrap().with_lookback(lookback)
    };
    let samples = [0.5, 1.0, 2.0, 2.5, 3.5];
    let run = |lookback: usize| {
        let mut logic = make(lookback);
        let events: Vec<Vec<FdiEvent>> = samples.iter().map(|&v| logic.step(&[v]).unwrap()).collect();
        (events, logic.sprt_statistics()[0])
    };
    let llr = |vs: &[f64]| vs.iter().map(|v| 2.0 * v - 2.0).sum::<f64>();
    // At the trigger sample only: s = 5, undecided.
    let (events, s) = run(0);
    assert_eq!(s, llr(&samples[4..]));
    assert_eq!(events[4], vec![FdiEvent::Triggered { step: 4, trigger: 0 }]);
    // From three samples earlier: s = 10 > 9.2, the failure is isolated at the trigger.
    let (events, s) = run(3);
    assert_eq!(s, llr(&samples[1..]));
    assert_eq!(events[4], vec![FdiEvent::Triggered { step: 4, trigger: 0 }, FdiEvent::Isolated { step: 4, sensor: 1 }]);
    // A lookback longer than the run so far takes what there is, whatever the count (nothing is
    // allocated from it: usize::MAX was a capacity overflow).
    let (_, s) = run(50);
    assert_eq!(s, llr(&samples));
    let (_, s) = run(usize::MAX);
    assert_eq!(s, llr(&samples));
}

#[test]
fn counters_and_statistics_restart_from_zero_on_reset() {
    // ε = 1, +2 per exceedance, −1 per quiet step: 2, 4, 3, then −1 without a floor.
    let mut c = UpDownCounter::new(1.0, 2.0, 1.0, 3.0, None).unwrap();
    for (r, want) in [(5.0, 2.0), (-5.0, 4.0), (0.0, 3.0)] {
        c.step(r);
        assert_eq!(c.count(), want);
    }
    c.reset();
    assert_eq!(c.count(), 0.0);
    c.step(0.0);
    assert_eq!(c.count(), -1.0);
    let mut floored = UpDownCounter::new(1.0, 2.0, 1.0, 3.0, Some(0.0)).unwrap();
    floored.step(0.0);
    assert_eq!(floored.count(), 0.0);

    // A reset SPRT or WSSR trigger continues as a fresh one would.
    let cov = mat![[1.0, 0.2], [0.2, 2.0]];
    let samples = [[0.5, -1.0], [1.5, 0.3], [-0.2, 0.8]];
    let fresh_sprt = || Sprt::new(vec![0, 1], &[1.0, 0.0], &[0.0, 1.0], cov.as_ref(), (4.0, -4.0)).unwrap();
    let fresh_wssr = || WssrTrigger::new(vec![0, 1], cov.as_ref(), 0.8, 50.0).unwrap();
    let (mut sprt, mut wssr) = (fresh_sprt(), fresh_wssr());
    for v in &samples {
        sprt.step(v).unwrap();
        wssr.step(v).unwrap();
    }
    assert!(sprt.statistic() != 0.0 && wssr.statistic() > 0.0);
    sprt.reset();
    wssr.reset();
    assert_eq!((sprt.statistic(), wssr.statistic()), (0.0, 0.0));
    let (mut s2, mut w2) = (fresh_sprt(), fresh_wssr());
    for v in &samples[..2] {
        sprt.step(v).unwrap();
        wssr.step(v).unwrap();
        s2.step(v).unwrap();
        w2.step(v).unwrap();
    }
    assert_eq!((sprt.statistic(), wssr.statistic()), (s2.statistic(), w2.statistic()));
}
