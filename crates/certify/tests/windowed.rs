//! The windowed likelihood-ratio test in the certification chain: a window
//! of one frame is the threshold test bit for bit, and for longer windows the
//! false alarm and missed detection bounds lie above the 95 % intervals of a
//! Monte Carlo simulation of the original residual generator, whose window
//! means are formed here (not by the delay line under test).

use fdcert_certify::{CertifyError, FaultSignal, Kind, Problem, ResidualModel, Timing, worst_case::Options};
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::{Mat, mat};
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};

mod common;

/// 360 frames (0.001 h at 100 Hz), N0 = 10.
const TIMING: Timing = Timing { rate_hz: 100.0, hours: 0.001, n0: 10 };

fn residual(a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, d: Mat<f64>) -> ResidualModel {
    let sys = StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.01).unwrap();
    ResidualModel::new(sys, &[]).unwrap()
}

fn problem(model: ResidualModel, size: f64) -> Problem {
    Problem::new(model, FaultSignal::Bias(vec![size]), TIMING, common::plain_duplex(), Options::default()).unwrap()
}

/// A first-order residual r = x + D_w w + f, x⁺ = a x + b w (a = 0: IID),
/// started stationary; per run, whether some window mean over frames 1..=N
/// exceeds H without a fault, and whether none does in frames 1..=N0 with the
/// fault from frame 1.  Returns the two counts.
fn simulate(a: f64, b: f64, dw: f64, window: usize, h: f64, size: f64, runs: usize) -> (usize, usize) {
    let frames = TIMING.frames().unwrap() as usize;
    let n0 = TIMING.n0 as usize;
    let mut rng = ChaCha20Rng::seed_from_u64(20261221);
    let mut draw = || -> f64 { StandardNormal.sample(&mut rng) };
    let sd_x = if a == 0.0 { 0.0 } else { b / (1.0 - a * a).sqrt() };
    let (mut false_alarms, mut misses) = (0, 0);
    for _ in 0..runs {
        for (fault, last) in [(0.0, frames), (size, n0)] {
            let mut x = sd_x * draw();
            // The L − 1 frames before frame 1, then frames 1..=last (the fault from frame 1 on).
            let r: Vec<f64> = (0..window - 1 + last)
                .map(|j| {
                    let w = draw();
                    let out = x + dw * w + if j + 1 >= window { fault } else { 0.0 };
                    x = a * x + b * w;
                    out
                })
                .collect();
            let alarm = r.windows(window).any(|s| (s.iter().sum::<f64>() / window as f64).abs() > h);
            match (fault == 0.0, alarm) {
                (true, true) => false_alarms += 1,
                (false, false) => misses += 1,
                _ => {}
            }
        }
    }
    (false_alarms, misses)
}

/// The lower end of a two-sided 95 % interval of a binomial count (Wilson).
fn wilson_low(count: usize, runs: usize) -> f64 {
    let (n, p, z) = (runs as f64, count as f64 / runs as f64, 1.96);
    let centre = p + z * z / (2.0 * n);
    let spread = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    (centre - spread) / (1.0 + z * z / n)
}

#[test]
fn a_one_frame_window_is_the_threshold_test() {
    let model = residual(mat![[0.9]], mat![[0.3, 0.1]], mat![[1.0]], mat![[0.0, 1.0]]);
    let plain = problem(model.clone(), 2.0).certify(1.5).unwrap();
    let one = problem(model.with_window_mean(1).unwrap(), 2.0).certify(1.5).unwrap();
    assert_eq!(plain, one);
    for window in [0, 1001] {
        let e = model.with_window_mean(window).unwrap_err();
        assert!(matches!(e, CertifyError::InvalidParameter { name: "decision.window", .. }), "{e}");
    }
}

/// IID (r = n + f) and AR(1) (x⁺ = 0.9 x + 0.3 w, r = x + f) residuals, windows
/// of 4 and 3 frames: both metrics are upper bounds at or above the lower end
/// of the simulated interval.
#[test]
fn window_bounds_lie_above_a_simulation_of_the_original_residual() {
    const RUNS: usize = 20_000;
    for (a, b, dw, window, h, size) in [(0.0, 0.0, 1.0, 4, 1.6, 1.0), (0.9, 0.3, 0.0, 3, 1.9, 1.5)] {
        let model = residual(mat![[a]], mat![[b, 0.0]], mat![[1.0]], mat![[dw, 1.0]]);
        let c = problem(model.with_window_mean(window).unwrap(), size).certify(h).unwrap();
        let (fa, md) = (&c.metrics.false_alarm, &c.metrics.missed_detection);
        assert_eq!((fa.kind, md.kind), (Kind::UpperBound, Kind::UpperBound));
        let (false_alarms, misses) = simulate(a, b, dw, window, h, size, RUNS);
        let (fa_low, md_low) = (wilson_low(false_alarms, RUNS), wilson_low(misses, RUNS));
        println!(
            "a = {a}, L = {window}: false alarm bound {:.4e} vs simulated {:.4e} (low {fa_low:.4e}); \
             missed detection bound {:.4e} vs simulated {:.4e} (low {md_low:.4e})",
            fa.value,
            false_alarms as f64 / RUNS as f64,
            md.value,
            misses as f64 / RUNS as f64
        );
        assert!(fa.value >= fa_low && md.value >= md_low, "a = {a}, L = {window}: {c:?}");
    }
}
