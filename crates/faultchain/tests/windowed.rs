//! The windowed likelihood-ratio test under the fault chain against
//! computations that do not use the delay line: the window mean's Gaussian
//! law given every failure-time tuple from the residual's joint covariance
//! (propagated here) and noise-free simulations; the single threshold test
//! for a window of one step; and a Monte Carlo simulation of the detector.

use fdcert_faultchain::{
    Analysis, AnalysisOptions, DecisionRule, Detector, FaultChainError, FaultComponent, Precision, Threshold,
    WindowedDetector, analyze, analyze_rule,
};
use fdcert_gauss::{prob_inside, prob_outside};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{Dynamics, StateSpace, simulate};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rand_distr::StandardNormal;

mod common;

/// A correlated LTI residual: the noise reaches it through the states.
fn correlated_lti() -> StateSpace {
    let m = common::two_state_ltv(0, 1.0);
    let s = m.step(0).unwrap();
    StateSpace::new(s.a, s.b, s.c, s.d, 0.05).unwrap()
}

use common::detector;

/// Both components of the shared test detector.
fn components() -> Vec<FaultComponent> {
    common::components(2)
}

/// cov(r_i, r_j) for i, j = 0..=last from P_{k+1} = A P Aᵀ + B_v B_vᵀ
/// (P_0 = 0) and the cross terms C_j Φ(j, i+1)(A_i P_i C_iᵀ + B_v D_vᵀ).
fn residual_covariance<D: Dynamics>(det: &Detector<'_, D>, last: usize) -> Mat<f64> {
    let n = det.system.n_states();
    let v = det.noise.clone();
    let mut cov = Mat::<f64>::zeros(last + 1, last + 1);
    let mut p = Mat::<f64>::zeros(n, n);
    for i in 0..=last {
        let s = det.system.step(i).unwrap();
        let (bv, dv) = (s.b.subcols(v.start, v.len()), s.d.subcols(v.start, v.len()));
        cov[(i, i)] = (s.c * &p * s.c.transpose())[(0, 0)] + (dv * dv.transpose())[(0, 0)];
        // x_{j} after the seed, carried forward to every later step.
        let mut carry = s.a * &p * s.c.transpose() + bv * dv.transpose();
        for j in i + 1..=last {
            let sj = det.system.step(j).unwrap();
            let c = (sj.c * &carry)[(0, 0)];
            (cov[(i, j)], cov[(j, i)]) = (c, c);
            carry = sj.a * &carry;
        }
        p = s.a * &p * s.a.transpose() + bv * bv.transpose();
    }
    cov
}

/// The residual mean at 0..=last with the components failing at `taus`
/// (0: not failed within the horizon), by a noise-free simulation.
fn mean_given<D: Dynamics>(det: &Detector<'_, D>, comps: &[FaultComponent], taus: &[usize], last: usize) -> Vec<f64> {
    let inputs = Mat::from_fn(det.system.n_inputs(), last + 1, |i, k| {
        if det.known.contains(&i) {
            return det.known_input[(i - det.known.start, k)];
        }
        if !det.fault.contains(&i) {
            return 0.0;
        }
        let mut total = 0.0;
        for (c, &t) in comps.iter().zip(taus) {
            if t > 0 && k >= t {
                let mut f = vec![0.0; det.fault.len()];
                c.signal.value_into(k - t, &mut f);
                total += f[i - det.fault.start];
            }
        }
        total
    });
    let traj = simulate(det.system, &det.x0, inputs.as_ref()).unwrap();
    (0..=last).map(|k| traj.outputs[(0, k)]).collect()
}

/// (P^TN, P^FP, P^FN, P^TP) at step k from the law of the window mean
/// b̂_k = (1/L) Σ_{i<L, k−i>=0} r_{k−i} given each tuple of two components.
fn window_oracle<D: Dynamics>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    window: usize,
    eps: f64,
    k: usize,
    cov: &Mat<f64>,
) -> [f64; 4] {
    let js: Vec<usize> = (k.saturating_sub(window - 1)..=k).collect();
    let l = window as f64;
    let var: f64 = js.iter().flat_map(|&i| js.iter().map(move |&j| cov[(i, j)])).sum::<f64>() / (l * l);
    let sd = var.sqrt();
    let law = |taus: &[usize]| -> (f64, f64) {
        let mean = mean_given(det, comps, taus, k);
        let b: f64 = js.iter().map(|&j| mean[j]).sum::<f64>() / l;
        (prob_outside(eps, b, sd), prob_inside(eps, b, sd))
    };
    let mut out = [0.0; 4];
    let (on, off) = law(&[0, 0]);
    let healthy = comps[0].law.survival(k) * comps[1].law.survival(k);
    (out[0], out[1]) = (healthy * off, healthy * on);
    for t0 in 0..=k {
        for t1 in 0..=k {
            if t0 == 0 && t1 == 0 {
                continue;
            }
            let w = |c: &FaultComponent, t: usize| if t == 0 { c.law.survival(k) } else { c.law.at(t) };
            let weight = w(&comps[0], t0) * w(&comps[1], t1);
            let (on, off) = law(&[t0, t1]);
            out[2] += weight * off;
            out[3] += weight * on;
        }
    }
    out
}

fn metrics(a: &Analysis, r: usize) -> [f64; 4] {
    let s = a.thresholds[0].steps[r];
    [s.p_tn, s.p_fp, s.p_fn, s.p_tp]
}

/// Every metric of the test at `at` agrees with [`window_oracle`] at 1e-12
/// relative; returns the algorithm's name.
fn agrees_with_the_oracle<D: Dynamics + Sync>(det: &Detector<'_, D>, window: usize, at: &[usize]) -> &'static str {
    let comps = components();
    let rule = DecisionRule::WindowedLikelihoodRatio { window };
    let result = analyze_rule(det, &comps, &rule, &[Threshold::Constant(0.7)], at).unwrap();
    let cov = residual_covariance(det, det.horizon());
    for (r, &k) in at.iter().enumerate() {
        let want = window_oracle(det, &comps, window, 0.7, k, &cov);
        for (got, want) in metrics(&result, r).into_iter().zip(want) {
            assert!((got - want).abs() <= 1e-12 * want, "L = {window} k = {k}: {got:e} vs {want:e}");
        }
    }
    result.algorithm.name()
}

/// A correlated LTI residual (by shifting) and an LTV one (by superposition),
/// windows of 1, 4 and 9 steps, steps inside the first window and after it.
#[test]
fn the_window_mean_agrees_with_its_law_from_the_joint_covariance() {
    const HORIZON: usize = 16;
    let (lti, ltv) = (correlated_lti(), common::two_state_ltv(HORIZON, 0.7));
    let at = [0, 2, 7, 16];
    for window in [1, 4, 9] {
        assert_eq!(agrees_with_the_oracle(&detector(&lti, HORIZON), window, &at), "shift");
        assert_eq!(agrees_with_the_oracle(&detector(&ltv, HORIZON), window, &at), "superposition");
    }
}

/// A window of one step is the single threshold test, bit for bit; the
/// windowed detector runs bounded like any other.
#[test]
fn a_one_step_window_is_the_threshold_test_and_bounds_hold() {
    const HORIZON: usize = 40;
    let sys = correlated_lti();
    let det = detector(&sys, HORIZON);
    let comps = components();
    let thresholds =
        [Threshold::Constant(0.7), Threshold::Sequence((0..=HORIZON).map(|k| 0.5 + 0.02 * k as f64).collect())];
    let at = [3, 20, 40];
    let one =
        analyze_rule(&det, &comps, &DecisionRule::WindowedLikelihoodRatio { window: 1 }, &thresholds, &at).unwrap();
    let plain = analyze(&det, &comps, &thresholds, &at, &AnalysisOptions::default()).unwrap();
    assert_eq!(one, plain);
    let windowed = WindowedDetector::new(&det, 6).unwrap();
    let exact = analyze(&windowed.detector(), &comps, &thresholds, &at, &AnalysisOptions::default()).unwrap();
    let tol = 1e-6;
    let options = AnalysisOptions { precision: Precision::Bounded { tol }, ..AnalysisOptions::default() };
    let bounded = analyze(&windowed.detector(), &comps, &thresholds, &at, &options).unwrap();
    for (e, b) in exact.thresholds.iter().zip(&bounded.thresholds) {
        for (e, b) in e.steps.iter().zip(&b.steps) {
            for (x, y) in [(e.p_tn, b.p_tn), (e.p_fp, b.p_fp), (e.p_fn, b.p_fn), (e.p_tp, b.p_tp)] {
                assert!((x - y).abs() <= tol, "{x:e} vs bounded {y:e}");
            }
        }
    }
}

/// The detector simulated with its noise (ChaCha20, seeded) and the window
/// mean formed from the simulated residuals: P^FP and P^TP within 4.5
/// binomial standard errors at each step.
#[test]
fn monte_carlo_simulation_of_the_windowed_test_agrees() {
    const HORIZON: usize = 30;
    const RUNS: usize = 40_000;
    const WINDOW: usize = 5;
    const EPS: f64 = 0.6;
    let sys = correlated_lti();
    let det = detector(&sys, HORIZON);
    let comps = components();
    let at = [2, 10, 30];
    let rule = DecisionRule::WindowedLikelihoodRatio { window: WINDOW };
    let exact = analyze_rule(&det, &comps, &rule, &[Threshold::Constant(EPS)], &at).unwrap();
    let q: Vec<f64> = comps.iter().map(|c| c.law.per_step().unwrap()).collect();
    let (a, b, c, d) = (sys.a(), sys.b(), sys.c(), sys.d());
    let mut rng = ChaCha20Rng::seed_from_u64(77);
    let mut counts = vec![[0usize; 2]; at.len()];
    for _ in 0..RUNS {
        let taus: Vec<usize> = q.iter().map(|&q| (1..).find(|_| rng.random::<f64>() < q).unwrap()).collect();
        let mut x = det.x0.clone();
        let mut r = Vec::with_capacity(HORIZON + 1);
        for j in 0..=HORIZON {
            let mut u = vec![0.0; sys.n_inputs()];
            u[0] = det.known_input[(0, j)];
            det.noise.clone().for_each(|i| u[i] = rng.sample(StandardNormal));
            for (comp, &t) in comps.iter().zip(&taus) {
                if j >= t {
                    let mut f = vec![0.0; 2];
                    comp.signal.value_into(j - t, &mut f);
                    (0..2).for_each(|i| u[3 + i] += f[i]);
                }
            }
            r.push((0..2).map(|t| c[(0, t)] * x[t]).sum::<f64>() + (0..5).map(|t| d[(0, t)] * u[t]).sum::<f64>());
            x = (0..2)
                .map(|i| (0..2).map(|t| a[(i, t)] * x[t]).sum::<f64>() + (0..5).map(|t| b[(i, t)] * u[t]).sum::<f64>())
                .collect();
        }
        for (slot, &k) in counts.iter_mut().zip(&at) {
            let mean = r[k.saturating_sub(WINDOW - 1)..=k].iter().sum::<f64>() / WINDOW as f64;
            if mean.abs() > EPS {
                slot[usize::from(taus.iter().any(|&t| t <= k))] += 1;
            }
        }
    }
    for (r, &k) in at.iter().enumerate() {
        let s = exact.thresholds[0].steps[r];
        for (count, p, what) in [(counts[r][0], s.p_fp, "P^FP"), (counts[r][1], s.p_tp, "P^TP")] {
            let est = count as f64 / RUNS as f64;
            let slack = 4.5 * (p * (1.0 - p) / RUNS as f64).sqrt() + 1.0 / RUNS as f64;
            assert!((est - p).abs() <= slack, "k = {k}: {what} simulated {est:e}, exact {p:e}");
        }
    }
}

#[test]
fn bad_windows_are_refused_with_their_key() {
    let sys = correlated_lti();
    let det = detector(&sys, 5);
    for window in [0, 1001] {
        let rule = DecisionRule::WindowedLikelihoodRatio { window };
        let e = analyze_rule(&det, &components(), &rule, &[Threshold::Constant(1.0)], &[]).unwrap_err();
        assert!(matches!(e, FaultChainError::InvalidParameter { name: "decision.window", .. }), "{e}");
        assert!(WindowedDetector::new(&det, window).is_err());
    }
}
