//! A seeded simulation of the duplex system of seed 002 (Definition 2,
//! frame by frame) against the exact P_S,N.

use fdcert_reliability::closed_form;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;

/// One window: geometric failure times (a failure after frame N counts as
/// none), IID decisions, and a system failure when the selected actuator is
/// failed for N0 consecutive frames starting at some k0 <= N.
fn simulate_once(rng: &mut impl Rng, q: f64, p_f: f64, p_d: f64, n0: u64, n: u64) -> bool {
    let failure_time =
        |rng: &mut dyn rand::RngCore| -> u64 { (1..=n).find(|_| rng.random::<f64>() < q).unwrap_or(u64::MAX) };
    let t1 = failure_time(rng);
    let t2 = failure_time(rng);
    let mut switched = false;
    let mut bad_run = 0u64;
    for k in 1..=n + n0 {
        if !switched {
            let p_alarm = if k >= t1 { p_d } else { p_f };
            switched = rng.random::<f64>() < p_alarm;
        }
        let bad = if switched { k >= t2 } else { k >= t1 };
        bad_run = if bad { bad_run + 1 } else { 0 };
        if bad_run >= n0 && k + 1 - n0 <= n {
            return true;
        }
    }
    false
}

#[test]
fn simulated_failure_rate_matches_the_exact_value() {
    let (q, p_f, p_d, n0, n) = (2e-4, 1e-3, 0.3, 3u64, 200u64);
    let runs = 200_000u32;
    let mut rng = ChaCha20Rng::seed_from_u64(0x5eed_0002);
    let failures = (0..runs).filter(|_| simulate_once(&mut rng, q, p_f, p_d, n0, n)).count() as f64;
    let p_hat = failures / f64::from(runs);
    let se = (p_hat * (1.0 - p_hat) / f64::from(runs)).sqrt();
    let exact = closed_form(q, q, p_f, p_d, n0, n).unwrap().p_system();
    eprintln!("simulated P_S,N = {p_hat:.5} ± {se:.5} (1 s.e., {runs} runs); exact = {exact:.5}");
    assert!(exact > 5e-3 && exact < 5e-2, "the setting should have P_S,N near 1e-2");
    // Two-sided 99 % interval: a correct formula fails this with probability 1 %.
    assert!((p_hat - exact).abs() <= 2.576 * se, "exact {exact} outside {p_hat} ± 2.576 × {se}");
}
