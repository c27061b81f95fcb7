//! Seed 000's exact mode-sequence sums on the pitot-static example:
//! `cargo bench -p fdcert-benches --bench faultchain`.  Throughput is in
//! normal-tail terms (failure-time pairs × thresholds), to compare with the
//! batch kernel's rate in the gauss bench (`prob_outside`), the physical limit
//! of this path.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use fdcert::examples::pitot::PAPER;
use fdcert::faultchain::{Algorithm, AnalysisOptions, Precision, Threshold, analyze};
use std::hint::black_box;

fn pitot(c: &mut Criterion) {
    let model = PAPER.model(24_000).unwrap();
    let det = model.detector();
    let comps = PAPER.components().unwrap();
    let ths = [Threshold::Constant(2.0), Threshold::Constant(3.5), Threshold::Constant(5.0)];
    let mut g = c.benchmark_group("pitot_one_step");
    g.sample_size(10);
    for k in [1_200usize, 4_800] {
        let terms = ((k + 1) * (k + 1) - 1) as u64 * ths.len() as u64;
        g.throughput(Throughput::Elements(terms));
        for (name, precision) in [("exact", Precision::Exact), ("bounded_1e-9", Precision::Bounded { tol: 1e-9 })] {
            let o = AnalysisOptions { algorithm: Algorithm::Superposition, precision, progress: None };
            g.bench_with_input(BenchmarkId::new(name, k), &k, |b, &k| {
                b.iter(|| analyze(&det, &comps, &ths, black_box(&[k]), &o).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, pitot);
criterion_main!(benches);
