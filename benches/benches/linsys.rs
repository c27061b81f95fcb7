//! Lyapunov and Riccati solves at n = 4, 16, 64:
//! `cargo bench -p fdcert-benches --bench linsys`.  Inputs are deterministic
//! stable systems with spectral radius 0.99.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{dlyap, kalman_steady_state};
use std::hint::black_box;

/// A dense n×n matrix with spectral radius 0.99: a scaled rotation-like
/// orthogonal matrix plus a small nilpotent part.
fn system(n: usize) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    let a = Mat::from_fn(n, n, |i, j| {
        let phase = ((i * 7 + j * 13) % 17) as f64 / 17.0;
        let base = if i == j { 0.99 * (0.3 + 0.7 * phase) } else { 0.0 };
        base + if j > i { 0.05 * (phase - 0.5) / n as f64 } else { 0.0 }
    });
    let b = Mat::from_fn(n, 2, |i, j| ((i + 3 * j) as f64).sin());
    let c = Mat::from_fn(2, n, |i, j| ((2 * i + j) as f64).cos());
    let q = &b * b.transpose() + Mat::<f64>::identity(n, n) * fdcert_linsys::faer::Scale(1e-3);
    (a, b, c, q)
}

fn solves(cr: &mut Criterion) {
    let mut g = cr.benchmark_group("linsys");
    for n in [4usize, 16, 64] {
        let (a, _b, c, q) = system(n);
        let r = Mat::<f64>::identity(2, 2);
        g.bench_with_input(BenchmarkId::new("dlyap", n), &n, |bench, _| {
            bench.iter(|| dlyap(black_box(a.as_ref()), q.as_ref()).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("kalman_steady_state", n), &n, |bench, _| {
            bench.iter(|| kalman_steady_state(black_box(a.as_ref()), c.as_ref(), q.as_ref(), r.as_ref()).unwrap())
        });
    }
    g.finish();
}

criterion_group! { name = benches; config = Criterion::default().sample_size(20); targets = solves }
criterion_main!(benches);
