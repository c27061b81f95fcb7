//! The two-state LTV detector the integration tests share: inputs
//! [u, v1, v2, f1, f2], one residual; A_k and C_k vary with sin(freq·k).
//! Each test binary uses a part of this module.
#![allow(dead_code)]

use fdcert_faultchain::{Activity, Detector, FailureLaw, FaultComponent, FaultSignal};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{Dynamics, LtvSystem};

pub fn two_state_ltv(horizon: usize, freq: f64) -> LtvSystem {
    let steps = (0..=horizon)
        .map(|k| {
            let w = 0.1 * (freq * k as f64).sin();
            [
                Mat::from_fn(2, 2, |i, j| [[0.9, w], [0.05, 0.8]][i][j]),
                Mat::from_fn(2, 5, |i, j| [[1.0, 0.4, 0.0, 0.5, 0.0], [0.0, 0.0, 0.3, 0.2, 0.7]][i][j]),
                Mat::from_fn(1, 2, |_, j| [1.0, -0.5 + w][j]),
                Mat::from_fn(1, 5, |_, j| [0.0, 0.3, 0.1, 0.0, 1.0][j]),
            ]
        })
        .collect();
    LtvSystem::new(steps).unwrap()
}

/// The detector over `horizon` steps: x0 = (0.3, −0.2), u_k = cos(0.3 k).
pub fn detector<D: Dynamics>(sys: &D, horizon: usize) -> Detector<'_, D> {
    Detector {
        system: sys,
        known: 0..1,
        noise: 1..3,
        fault: 3..5,
        x0: vec![0.3, -0.2],
        known_input: Mat::from_fn(1, horizon + 1, |_, k| (0.3 * k as f64).cos()),
    }
}

/// The first `l` of: a bias on f1 (q = 0.08) and a ramp on f2 (q = 0.12).
pub fn components(l: usize) -> Vec<FaultComponent> {
    let all = vec![
        FaultComponent {
            name: "bias".into(),
            law: FailureLaw::geometric(0.08).unwrap(),
            signal: FaultSignal::Bias(vec![1.5, 0.0]),
            activity: Activity::Permanent,
        },
        FaultComponent {
            name: "ramp".into(),
            law: FailureLaw::geometric(0.12).unwrap(),
            signal: FaultSignal::Ramp(vec![0.0, 0.3]),
            activity: Activity::Permanent,
        },
    ];
    all.into_iter().take(l).collect()
}
