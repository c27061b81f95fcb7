//! The duplex analysis of seed 002: `cargo bench -p fdcert-benches --bench reliability`.
//! The closed form (O(log N)) beside the exact O(N) sum it replaces, and the
//! threshold optimisation behind `fdcert duplex --optimize`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use fdcert_reliability::{FailureTime, FdiPerformance, ThresholdDuplex, closed_form, exact_sum, threshold_test};
use std::hint::black_box;

fn duplex(c: &mut Criterion) {
    let n = 360_000u64;
    let q = -(-0.01f64 / 3.6e6).exp_m1();
    let sf = threshold_test(5.03, 3.5).unwrap();
    let mut g = c.benchmark_group("duplex");
    g.bench_function(BenchmarkId::new("closed_form", n), |b| {
        b.iter(|| closed_form(black_box(q), q, sf.p_f, sf.p_d, 20, n).unwrap().p_system())
    });
    let act = FailureTime::geometric(q, n).unwrap();
    let fdi = FdiPerformance::iid(sf, 20, n).unwrap();
    g.bench_function(BenchmarkId::new("exact_sum", n), |b| b.iter(|| exact_sum(black_box(&act), &act, &fdi).unwrap()));
    let system = ThresholdDuplex::new(q, q, 20, n).unwrap();
    g.bench_function("optimize_f3.5", |b| b.iter(|| system.optimize(black_box(3.5)).unwrap()));
    g.finish();
}

criterion_group! { name = benches; config = Criterion::default().sample_size(20); targets = duplex }
criterion_main!(benches);
