//! Bounded mode keeps its promise on random LTI detectors: the reported
//! bound never exceeds the tolerance, and the bounded metrics differ from
//! the exact ones by no more than the reported bound (plus the rounding of
//! sums of millions of terms, 1e-14 absolute). Unequal failure rates, ramps
//! and biases, and horizons in the thousands, so that the interpolated path
//! of the last component's sum runs.

use fdcert_faultchain::{
    Activity, Algorithm, AnalysisOptions, Detector, FailureLaw, FaultComponent, FaultSignal, Precision, Threshold,
    analyze,
};
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::Mat;
use proptest::prelude::*;

/// Rounding of the exact and the bounded sums (each of up to 1.6e7 terms below 1).
const ROUNDING: f64 = 1e-14;

/// A one-state detector r = x + d·v + f-feedthrough: x⁺ = a x + b v + g f.
#[derive(Debug, Clone)]
struct Case {
    a: f64,
    b: f64,
    d: f64,
    g: [f64; 2],
    q: [f64; 2],
    ramp: [bool; 2],
    size: [f64; 2],
    k: usize,
    tol: f64,
    eps: f64,
}

fn case() -> impl Strategy<Value = Case> {
    (
        (-0.9f64..0.95, 0.2f64..1.0, 0.1f64..0.5),
        (0.2f64..1.0, 0.2f64..1.0),
        (-7.0f64..-4.0, -4.5f64..-3.0),
        (any::<bool>(), any::<bool>(), any::<bool>()),
        (0.5f64..3.0, 0.5f64..3.0),
        1500usize..3500,
        -10.0f64..-6.0,
        1.5f64..4.0,
    )
        .prop_map(|((a, b, d), (g0, g1), (lq0, lq1), (r0, r1, swap), (s0, s1), k, ltol, eps)| {
            let mut q = [10f64.powf(lq0), 10f64.powf(lq1)];
            if swap {
                q.swap(0, 1);
            }
            Case { a, b, d, g: [g0, g1], q, ramp: [r0, r1], size: [s0, s1], k, tol: 10f64.powf(ltol), eps }
        })
}

fn check(c: &Case) -> Result<(), TestCaseError> {
    let sys = StateSpace::new(
        Mat::from_fn(1, 1, |_, _| c.a).as_ref(),
        Mat::from_fn(1, 3, |_, j| [c.b, c.g[0], c.g[1]][j]).as_ref(),
        Mat::from_fn(1, 1, |_, _| 1.0).as_ref(),
        Mat::from_fn(1, 3, |_, j| [c.d, 0.0, 0.0][j]).as_ref(),
        0.01,
    )
    .unwrap();
    let det = Detector {
        system: &sys,
        known: 0..0,
        noise: 0..1,
        fault: 1..3,
        x0: vec![0.0],
        known_input: Mat::zeros(0, c.k + 1),
    };
    let comps: Vec<FaultComponent> = (0..2)
        .map(|i| {
            // Ramps per step sized so their response stays within some tens of σ over k.
            let mut f = vec![0.0; 2];
            f[i] = if c.ramp[i] { c.size[i] * 20.0 / c.k as f64 } else { c.size[i] };
            FaultComponent {
                name: format!("c{i}"),
                law: FailureLaw::geometric(c.q[i]).unwrap(),
                signal: if c.ramp[i] { FaultSignal::Ramp(f) } else { FaultSignal::Bias(f) },
                activity: Activity::Permanent,
            }
        })
        .collect();
    let thresholds = [Threshold::Constant(c.eps)];
    let at = [c.k / 2, c.k];
    let run = |precision| {
        analyze(
            &det,
            &comps,
            &thresholds,
            &at,
            &AnalysisOptions { algorithm: Algorithm::Shift, precision, progress: None },
        )
        .unwrap()
    };
    let exact = run(Precision::Exact);
    let bounded = run(Precision::Bounded { tol: c.tol });
    for (e, b) in exact.thresholds[0].steps.iter().zip(&bounded.thresholds[0].steps) {
        prop_assert!(b.error_bound <= c.tol, "reported {:e} > tol {:e}", b.error_bound, c.tol);
        for (name, x, y) in [("FN", e.p_fn, b.p_fn), ("TP", e.p_tp, b.p_tp)] {
            prop_assert!(
                (x - y).abs() <= b.error_bound + ROUNDING,
                "P^{name}: exact {x:e}, bounded {y:e}, difference {:e} > reported {:e}",
                (x - y).abs(),
                b.error_bound
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn bounded_mode_holds_its_tolerance(c in case()) {
        check(&c)?;
    }
}

/// The case the review found (ℓ = 2, q = 1e-7 and 1e-4, ramps, k = 4000,
/// tol = 1e-9), where the nodes' cutoff was charged twice outside the budget
/// and the reported bound reached 1.25 tol.
#[test]
fn unequal_rates_with_ramps_stay_within_tolerance() {
    let c = Case {
        a: 0.9,
        b: 0.5,
        d: 0.2,
        g: [0.5, 0.5],
        q: [1e-7, 1e-4],
        ramp: [true, true],
        size: [1.0, 1.0],
        k: 4000,
        tol: 1e-9,
        eps: 2.5,
    };
    check(&c).unwrap();
}
