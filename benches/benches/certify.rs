//! The certify chain: `cargo bench -p fdcert-benches --bench certify`.  The
//! exact first-order case at N = 3.6e5 (examples/certify_ar1.toml), the
//! aileron duplex design, worst case over δ with the threshold optimised
//! (examples/certify_aileron_duplex.toml), brackets included, and the
//! guide's general residual at its optimum with the missed detection's two
//! new bounds alone.

use criterion::{Criterion, criterion_group, criterion_main};
use fdcert::certify::spec::CertifySpec;
use std::hint::black_box;
use std::path::Path;

fn spec(name: &str) -> CertifySpec {
    fdcert::spec::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples").join(name)).unwrap()
}

fn certify(c: &mut Criterion) {
    let ar1 = spec("certify_ar1.toml").problem().unwrap();
    let aileron = spec("certify_aileron_duplex.toml").problem().unwrap();
    let mut g = c.benchmark_group("certify");
    g.sample_size(10);
    g.bench_function("first_order_exact_n_3.6e5", |b| b.iter(|| ar1.certify(black_box(5.0)).unwrap()));
    g.bench_function("aileron_worst_case_optimised_n_3.6e5", |b| b.iter(|| aileron.optimize().unwrap()));
    let guide = spec("guide_actuator.toml").problem().unwrap();
    g.bench_function("guide_general_bracketed_n_3.6e5", |b| b.iter(|| guide.certify(black_box(0.101143)).unwrap()));
    let (beta, means) = guide.nominal_statistics();
    let h = 0.101143;
    g.bench_function("minimax_miss_bound_n0_20", |b| {
        b.iter(|| fdcert::certify::minimax_miss_bound(black_box(beta), means, h).unwrap())
    });
    g.bench_function("tilted_miss_lower_bound_n0_20", |b| {
        b.iter(|| fdcert::certify::tilted_miss_lower_bound(black_box(beta), means, h).unwrap())
    });
    g.finish();
}

criterion_group!(benches, certify);
criterion_main!(benches);
