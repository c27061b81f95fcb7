//! The two-state LTV detector the integration tests share: inputs
//! [u, v1, v2, f1, f2], one residual; A_k and C_k vary with sin(freq·k).

use fdcert_linsys::LtvSystem;
use fdcert_linsys::faer::Mat;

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
