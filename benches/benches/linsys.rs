//! Lyapunov and Riccati solves at n = 4, 16, 64:
//! `cargo bench -p fdcert-benches --bench linsys`.  Inputs are deterministic
//! stable systems with spectral radius 0.99.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use fdcert_benches::stable_system as system;
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{dlyap, kalman_steady_state};
use std::hint::black_box;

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
