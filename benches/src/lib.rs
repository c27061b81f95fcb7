//! The inputs the criterion benchmarks (`benches/`) and `cargo xtask
//! bench-compare` share, so that fdcert and its peers are timed on the same
//! numbers.

use fdcert_linsys::faer::{Mat, Scale};

/// `n` deterministic points spread over `[lo, hi]` in a scrambled order (so
/// that neighbouring elements do not share a branch by construction).
pub fn spread(n: usize, lo: f64, hi: f64) -> Vec<f64> {
    (0..n).map(|i| lo + (hi - lo) * ((i * 617) % n) as f64 / n as f64).collect()
}

/// A dense stable system (A, B, C, Q = BBᵀ + 1e-3·I) of order n with two
/// inputs and two outputs: A is upper triangular with diagonal 0.99·(0.3 …
/// 1), so its spectral radius is below 0.99.
pub fn stable_system(n: usize) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    let a = Mat::from_fn(n, n, |i, j| {
        let phase = ((i * 7 + j * 13) % 17) as f64 / 17.0;
        let base = if i == j { 0.99 * (0.3 + 0.7 * phase) } else { 0.0 };
        base + if j > i { 0.05 * (phase - 0.5) / n as f64 } else { 0.0 }
    });
    let b = Mat::from_fn(n, 2, |i, j| ((i + 3 * j) as f64).sin());
    let c = Mat::from_fn(2, n, |i, j| ((2 * i + j) as f64).cos());
    let q = &b * b.transpose() + Mat::<f64>::identity(n, n) * Scale(1e-3);
    (a, b, c, q)
}
