//! The analytic metrics of seed 000 against a seeded simulation of the
//! stochastic LTV plant with random failure times (q large enough that
//! faults happen): each analytic P^TN, P^FP, P^FN, P^TP lies inside the
//! simulated frequency's 99.9 % Wilson interval.  A correct implementation
//! fails one of the 24 checks with probability below 2.4 % over seeds; with
//! the fixed seed the outcome is deterministic.

use fdcert_detect::Proportion;
use fdcert_faultchain::{
    Activity, AnalysisOptions, Detector, FailureLaw, FaultComponent, FaultSignal, Threshold, analyze,
};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{Dynamics, LtvSystem};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};

const T: usize = 30;

mod common;

fn system() -> LtvSystem {
    common::two_state_ltv(T, 0.7)
}

#[test]
fn simulated_frequencies_contain_the_analytic_metrics() {
    let sys = system();
    let comps = vec![
        FaultComponent {
            name: "bias".into(),
            law: FailureLaw::geometric(0.03).unwrap(),
            signal: FaultSignal::Bias(vec![1.5, 0.0]),
            activity: Activity::Permanent,
        },
        FaultComponent {
            name: "ramp".into(),
            law: FailureLaw::geometric(0.02).unwrap(),
            signal: FaultSignal::Ramp(vec![0.0, 0.2]),
            activity: Activity::Permanent,
        },
    ];
    let u = Mat::from_fn(1, T + 1, |_, k| (0.3 * k as f64).cos());
    let det =
        Detector { system: &sys, known: 0..1, noise: 1..3, fault: 3..5, x0: vec![0.3, -0.2], known_input: u.clone() };
    let eps = [0.8, 1.6];
    let ths: Vec<Threshold> = eps.iter().map(|&e| Threshold::Constant(e)).collect();
    let checks = [5usize, 15, 30];
    let a = analyze(&det, &comps, &ths, &checks, &AnalysisOptions::default()).unwrap();

    let runs = 40_000u32;
    let mut rng = ChaCha20Rng::seed_from_u64(0x5eed_0000);
    // counts[check][threshold][TN, FP, FN, TP]
    let mut counts = vec![vec![[0u32; 4]; eps.len()]; checks.len()];
    for _ in 0..runs {
        // Failure times in {1, 2, …}: the first step at which a uniform falls below q.
        let taus: Vec<usize> = comps
            .iter()
            .map(|c| {
                let q = c.law.per_step().unwrap();
                (1..).find(|_| rng.random::<f64>() < q).unwrap()
            })
            .collect();
        let mut x = det.x0.clone();
        let mut lam = [0.0; 2];
        for k in 0..=T {
            let s = sys.step(k).unwrap();
            let v: [f64; 2] = [StandardNormal.sample(&mut rng), StandardNormal.sample(&mut rng)];
            let mut f = [0.0; 2];
            for (c, &tau) in comps.iter().zip(&taus) {
                if k >= tau {
                    c.signal.value_into(k - tau, &mut lam);
                    f[0] += lam[0];
                    f[1] += lam[1];
                }
            }
            let input = [u[(0, k)], v[0], v[1], f[0], f[1]];
            let r =
                (0..2).map(|j| s.c[(0, j)] * x[j]).sum::<f64>() + (0..5).map(|j| s.d[(0, j)] * input[j]).sum::<f64>();
            if let Some(ci) = checks.iter().position(|&c| c == k) {
                let failed = taus.iter().any(|&t| t <= k);
                for (ti, &e) in eps.iter().enumerate() {
                    let alarm = r.abs() > e;
                    counts[ci][ti][usize::from(failed) * 2 + usize::from(alarm)] += 1;
                }
            }
            x = (0..2)
                .map(|i| {
                    (0..2).map(|j| s.a[(i, j)] * x[j]).sum::<f64>()
                        + (0..5).map(|j| s.b[(i, j)] * input[j]).sum::<f64>()
                })
                .collect();
        }
    }
    for (ci, &k) in checks.iter().enumerate() {
        for ti in 0..eps.len() {
            let m = a.thresholds[ti].steps[ci];
            for (slot, (name, p)) in
                [("TN", m.p_tn), ("FP", m.p_fp), ("FN", m.p_fn), ("TP", m.p_tp)].into_iter().enumerate()
            {
                let simulated = Proportion { successes: u64::from(counts[ci][ti][slot]), trials: u64::from(runs) };
                let (lo, hi) = simulated.wilson(0.999).unwrap();
                eprintln!("k = {k:2}, ε = {}: P^{name} = {p:.5}, simulated [{lo:.5}, {hi:.5}]", eps[ti]);
                assert!(p >= lo && p <= hi, "k = {k}, ε = {}: P^{name} = {p} outside [{lo}, {hi}]", eps[ti]);
            }
        }
    }
}
