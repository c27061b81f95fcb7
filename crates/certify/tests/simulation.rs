//! The whole chain against a plain Monte Carlo simulation of the duplex
//! system at inflated failure rates (MTBF of a few seconds, a 500-frame
//! window): actuator failure times, the residual's path with the fault from
//! the primary's failure on, the switching time T_S of the threshold test,
//! and the failure events of Hu & Seiler 2015 Sec. 3.1 — no formula of the
//! analysis is used.  The exact P_S,N must lie within 4.5 standard errors
//! (a false failure about once in 1.5e5 runs of the test).

use fdcert_certify::{Actuator, Duplex, FaultSignal, Kind, Problem, ResidualModel, Timing, worst_case::Options};
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};

#[test]
fn exact_p_system_agrees_with_a_simulation_of_the_duplex_system() {
    // x⁺ = 0.8 x + 0.6 w + 0.2 f, r = x + 0.5 f (σ = 1); bias 2.0, threshold 3.2, N0 = 5.
    let (a, b_w, b_f, d_f, size, h, n0) = (0.8f64, 0.6f64, 0.2f64, 0.5f64, 2.0f64, 3.2f64, 5usize);
    let sys = StateSpace::new(
        mat![[a]].as_ref(),
        mat![[b_w, b_f]].as_ref(),
        mat![[1.0]].as_ref(),
        mat![[0.0, d_f]].as_ref(),
        0.01,
    )
    .unwrap();
    let (mtbf1, mtbf2) = (20.0 / 3600.0, 30.0 / 3600.0); // 20 s and 30 s: P[T_i <= N] = 0.22 and 0.15
    let p = Problem::new(
        ResidualModel::new(sys, &[]).unwrap(),
        FaultSignal::Bias(vec![size]),
        Timing { rate_hz: 100.0, hours: 5.0 / 3600.0, n0: n0 as u64 },
        Duplex {
            primary: Actuator { mtbf_hours: mtbf1, weibull_beta: None },
            backup: Actuator { mtbf_hours: mtbf2, weibull_beta: None },
            common_cause_mtbf_hours: None,
            requirement_per_hour: None,
            inspection_interval_flights: None,
        },
        Options::default(),
    )
    .unwrap();
    let n = p.frames() as usize;
    assert_eq!(n, 500);
    let c = p.certify(h).unwrap();
    assert_eq!(c.p_system.kind, Kind::Exact);
    let q = |m: f64| -(-1.0 / (100.0 * m * 3600.0)).exp_m1();
    let (q1, q2) = (q(mtbf1), q(mtbf2));
    let stationary_sd = b_w / (1.0 - a * a).sqrt();
    let mut rng = ChaCha20Rng::seed_from_u64(0xd0_91e5);
    let runs = 200_000u32;
    let mut failures = 0u32;
    // A geometric failure frame on 1..=N, or N + 1 (beyond the window).
    let failure_frame = |rng: &mut ChaCha20Rng, q: f64| -> usize {
        let u: f64 = rng.random();
        let k = ((1.0 - u).ln() / (-q).ln_1p()).floor() as usize + 1;
        k.min(n + 1)
    };
    for _ in 0..runs {
        let t1 = failure_frame(&mut rng, q1);
        let t2 = failure_frame(&mut rng, q2);
        // Run the residual until the switch, or to the last frame that matters.
        let last = if t1 <= n { t1 + n0 - 1 } else { n };
        let z: f64 = StandardNormal.sample(&mut rng);
        let mut x = stationary_sd * z;
        let mut switch = usize::MAX;
        for frame in 1..=last {
            let f = if frame >= t1 { size } else { 0.0 };
            let w: f64 = StandardNormal.sample(&mut rng);
            if (x + d_f * f).abs() > h {
                switch = frame;
                break;
            }
            x = a * x + b_w * w + b_f * f;
        }
        let fails = if t1 <= n { switch >= t1 + n0 || t2 <= n } else { switch <= n && t2 <= n };
        failures += u32::from(fails);
    }
    let est = f64::from(failures) / f64::from(runs);
    let se = (est * (1.0 - est) / f64::from(runs)).sqrt();
    eprintln!("simulated P_S,N = {est:.5} ± {se:.5}; exact {:.5}", c.p_system.value);
    assert!((c.p_system.value - est).abs() <= 4.5 * se, "exact {} vs simulated {est} ± {se}", c.p_system.value);
}
