//! fdcert-gauss against its peers, measured in the same run:
//! `cargo bench -p fdcert-benches --bench gauss`.
//!
//! Inputs are built outside the timed closures; throughput is declared in
//! elements so criterion reports elements/s.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::f64::consts::FRAC_1_SQRT_2;
use std::hint::black_box;

const N: usize = 1024;

/// Deterministic inputs spread over `[lo, hi]`.
fn spread(lo: f64, hi: f64) -> Vec<f64> {
    fdcert_benches::spread(N, lo, hi)
}

fn erfc(c: &mut Criterion) {
    let xs = spread(0.0, 10.0);
    let mut g = c.benchmark_group("erfc");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("fdcert_gauss", |b| b.iter(|| xs.iter().map(|&x| fdcert_gauss::erfc(black_box(x))).sum::<f64>()));
    g.bench_function("libm", |b| b.iter(|| xs.iter().map(|&x| libm::erfc(black_box(x))).sum::<f64>()));
    g.bench_function("statrs", |b| {
        b.iter(|| xs.iter().map(|&x| statrs::function::erf::erfc(black_box(x))).sum::<f64>())
    });
    g.finish();
}

fn prob_outside(c: &mut Criterion) {
    let (eps, sd) = (3.5, 0.6);
    let mut g = c.benchmark_group("prob_outside");
    g.throughput(Throughput::Elements(N as u64));
    // Means of a residual under faults: from nominal to far beyond the threshold.
    for (label, means) in [("means_in_[-10,10]", spread(-10.0, 10.0)), ("means_in_[-1,1]", spread(-1.0, 1.0))] {
        let mut out = vec![0.0; N];
        g.bench_with_input(BenchmarkId::new("fdcert_gauss_batch", label), &means, |b, m| {
            b.iter(|| fdcert_gauss::prob_outside_batch(eps, black_box(m), sd, &mut out))
        });
        g.bench_with_input(BenchmarkId::new("libm_erfc_twice", label), &means, |b, m| {
            b.iter(|| {
                for (o, &mu) in out.iter_mut().zip(black_box(m)) {
                    let k = FRAC_1_SQRT_2 / sd;
                    *o = 0.5 * (libm::erfc((eps - mu) * k) + libm::erfc((eps + mu) * k));
                }
            })
        });
    }
    g.finish();
}

fn bivariate(c: &mut Criterion) {
    let rhos = spread(-0.95, 0.99);
    let mut g = c.benchmark_group("bivariate");
    g.throughput(Throughput::Elements(N as u64));
    // "body": answers mostly >= 1e-3 (Genz's rule); "tail": thresholds 4 to 12 sigma (the integral).
    for (label, lo, hi) in [("body", -2.0, 2.0), ("tail", 4.0, 12.0)] {
        let hs = spread(lo, hi);
        let ks: Vec<f64> = (0..N).map(|i| hs[(i * 7) % N]).collect();
        let input = (hs, ks);
        g.bench_with_input(BenchmarkId::new("fdcert_gauss_bvn_upper", label), &input, |b, (hs, ks)| {
            b.iter(|| (0..N).map(|i| fdcert_gauss::bvn_upper(black_box(hs[i]), ks[i], rhos[i])).sum::<f64>())
        });
        g.bench_with_input(BenchmarkId::new("owens_t_biv_norm", label), &input, |b, (hs, ks)| {
            b.iter(|| (0..N).map(|i| owens_t::biv_norm(black_box(hs[i]), ks[i], rhos[i])).sum::<f64>())
        });
    }
    // The seed 001 regime: thresholds 5 to 9 sigma, lag-one correlation 0.9 to 0.999.
    let ts = spread(5.0, 9.0);
    let rho_box = spread(0.9, 0.999);
    g.bench_function(BenchmarkId::new("fdcert_gauss_box_escape", "seed001"), |b| {
        b.iter(|| (0..N).map(|i| fdcert_gauss::box_escape(black_box(ts[i]), rho_box[(i * 13) % N])).sum::<f64>())
    });
    g.finish();
}

/// The Rust side of the Python package's overhead check: the same 1e6-element
/// calls as crates/python/bench/kernels.py, output allocated per call as the
/// package does.
fn million(c: &mut Criterion) {
    const M: usize = 1_000_000;
    let means: Vec<f64> = (0..M).map(|i| -10.0 + 20.0 * ((i * 7919) % M) as f64 / M as f64).collect();
    let mut g = c.benchmark_group("batch_1e6");
    g.throughput(Throughput::Elements(M as u64));
    g.sample_size(10);
    g.bench_function("prob_outside_batch", |b| {
        b.iter(|| {
            let mut out = vec![0.0; M];
            fdcert_gauss::prob_outside_batch(3.5, black_box(&means), 0.6, &mut out).unwrap();
            out
        })
    });
    g.bench_function("norm_sf", |b| {
        b.iter(|| black_box(&means).iter().map(|&x| fdcert_gauss::norm_sf(x)).collect::<Vec<f64>>())
    });
    g.finish();
}

fn config() -> Criterion {
    Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(500))
}

criterion_group! { name = benches; config = config(); targets = erfc, prob_outside, bivariate, million }
criterion_main!(benches);
