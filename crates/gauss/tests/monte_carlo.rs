//! The N-frame false alarm probability of a zero-mean stationary AR(1)
//! Gaussian residual, simulated with a fixed seed: the exact value
//! (`ar1_false_alarm`) lies inside the simulation's confidence interval, and
//! the Sidak-type bounds of seed 001 (eqs. (19), (20) and the third-order
//! member) lie above it.

use fdcert_gauss::{ar1_false_alarm, extended_sidak_bound, prob_outside, sidak_bound, third_order_sidak_bound};
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};

#[test]
fn extended_sidak_bounds_a_simulated_ar1_false_alarm_rate() {
    // r_{k+1} = rho r_k + sqrt(1 - rho²) w_k, stationary with beta0 = 1, beta1 = rho.
    let (rho, threshold, frames): (f64, f64, usize) = (0.9, 3.6, 100);
    let runs = 200_000u32;
    let mut rng = ChaCha20Rng::seed_from_u64(0x5eed_0001);
    let innovation = (1.0 - rho * rho).sqrt();
    let mut alarms = 0u32;
    for _ in 0..runs {
        let mut r: f64 = StandardNormal.sample(&mut rng);
        let mut fired = r.abs() > threshold;
        for _ in 1..frames {
            let w: f64 = StandardNormal.sample(&mut rng);
            r = rho * r + innovation * w;
            fired |= r.abs() > threshold;
        }
        alarms += u32::from(fired);
    }
    let p = f64::from(alarms) / f64::from(runs);
    let se = (p * (1.0 - p) / f64::from(runs)).sqrt();
    let n = frames as u64;
    let bound = extended_sidak_bound(1.0, rho, threshold, n).unwrap();
    let third = third_order_sidak_bound(1.0, rho, rho * rho, threshold, n).unwrap();
    let sidak = sidak_bound(prob_outside(threshold, 0.0, 1.0), n).unwrap();
    let exact = ar1_false_alarm(1.0, rho, threshold, n).unwrap();
    eprintln!(
        "simulated P_N = {p:.5} ± {se:.5} (1 s.e., {runs} runs); exact {exact:.5}; bounds: third order {third:.5}, \
         extended Sidak {bound:.5}, Sidak {sidak:.5}"
    );
    assert!(p > 3e-3 && p < 3e-2, "the case should have P_N near 1e-2, got {p}");
    // Two-sided test at z = 3.29: a correct exact value fails it with probability 0.1 %.
    assert!((exact - p).abs() <= 3.29 * se, "exact {exact} outside simulated {p} ± 3.29 × {se}");
    // One-sided tests at z = 3.09: a correct bound fails each with probability <= 0.1 %.
    for (name, b) in [("third-order", third), ("extended Sidak", bound), ("Sidak", sidak)] {
        assert!(b >= p - 3.09 * se, "{name} bound {b} below simulated {p} - 3.09 × {se}");
    }
    assert!(exact <= third && third <= bound && bound <= sidak, "{exact} {third} {bound} {sidak}");
}

#[test]
fn ar1_missed_detection_lies_inside_a_simulated_interval() {
    // A fault adds means 2.5, 2.0, 3.0 in the three frames from frame k on; the missed detection is
    // P(no alarm in frames 1..k+2).  k = 400 lies past the healthy recursion's settling (about 160 frames).
    let (rho, threshold) = (0.8f64, 2.6f64);
    let means = [2.5, 2.0, 3.0];
    let n = 400u64;
    let exact = fdcert_gauss::ar1_detection(1.0, rho, threshold, &means, n).unwrap();
    let innovation = (1.0 - rho * rho).sqrt();
    let mut rng = ChaCha20Rng::seed_from_u64(0x5eed_0002);
    for k in [1usize, 37, 400] {
        let runs = 100_000u32;
        let mut stayed = 0u32;
        for _ in 0..runs {
            let mut r: f64 = StandardNormal.sample(&mut rng);
            let mut inside = true;
            for frame in 1..k + means.len() - 1 {
                let mean = if frame >= k { means[frame - k] } else { 0.0 };
                inside &= (r + mean).abs() <= threshold;
                if !inside {
                    break;
                }
                let w: f64 = StandardNormal.sample(&mut rng);
                r = rho * r + innovation * w;
            }
            let last = k + means.len() - 1;
            stayed += u32::from(inside && (r + means[last - k]).abs() <= threshold);
        }
        let p = f64::from(stayed) / f64::from(runs);
        let se = (p * (1.0 - p) / f64::from(runs)).sqrt();
        let m = exact.missed[k - 1];
        eprintln!("k = {k}: simulated {p:.5} ± {se:.5}, exact {m:.5}");
        // 4.5 standard errors: a false failure about once in 1.5e5 runs of each of the three checks.
        assert!((m - p).abs() <= 4.5 * se, "k = {k}: exact {m} outside {p} ± 4.5·{se}");
    }
}
