//! Seed 001's worst-case false alarm analysis on the aileron example, and
//! the branch and bound that brackets the worst case over a box
//! (examples/two_parameter.toml): `cargo bench -p fdcert-benches --bench false_alarm`.  The peer of the
//! extended bound is the paper's route (a bivariate CDF on the rectangle,
//! then (Q2/Q1)^(N-2) Q2 in double precision): faster, and wrong when the
//! bound is small (docs/REPRODUCTION.md, seed001-cancellation).

use criterion::{Criterion, criterion_group, criterion_main};
use fdcert::certify::{autocovariances_with_tail, spec::WorstCaseSpec};
use fdcert::examples::aileron::{PAPER, PAPER_READING};
use fdcert::gauss::{
    ar1_false_alarm, bvn_upper, extended_sidak_bound, prob_inside, third_order_sidak_bound, union_lower_bound,
};
use fdcert::worst_case::{Options, Test, bounds_at, branch_and_bound, envelope_bound, worst_case};
use std::hint::black_box;
use std::path::Path;

fn bounds(c: &mut Criterion) {
    let sys = PAPER.system(PAPER_READING).unwrap();
    let test = Test { threshold: PAPER.threshold, frames: PAPER.frames };
    let b = bounds_at(&sys, &[1.0], test).unwrap();
    let (b0, b1, b2) = (b.beta0, b.beta1, b.beta2);
    let mut g = c.benchmark_group("seed001_bounds");
    g.bench_function("extended_sidak_fdcert", |bch| {
        bch.iter(|| extended_sidak_bound(black_box(b0), b1, PAPER.threshold, PAPER.frames))
    });
    g.bench_function("extended_sidak_generic_cdf_route", |bch| {
        bch.iter(|| {
            let (t, rho) = (PAPER.threshold / black_box(b0).sqrt(), b1 / b0);
            let cdf = |h: f64, k: f64| bvn_upper(-h, -k, rho);
            let q2 = cdf(t, t) - cdf(-t, t) - cdf(t, -t) + cdf(-t, -t);
            let q1 = prob_inside(t, 0.0, 1.0);
            1.0 - (q2 / q1).powf((PAPER.frames - 2) as f64) * q2
        })
    });
    g.bench_function("third_order", |bch| {
        bch.iter(|| third_order_sidak_bound(black_box(b0), b1, b2, PAPER.threshold, PAPER.frames))
    });
    g.bench_function("ar1_exact_rho0.976_N3.6e5", |bch| {
        bch.iter(|| ar1_false_alarm(black_box(b0), b1, PAPER.threshold, PAPER.frames))
    });
    g.bench_function("bounds_at_one_delta", |bch| bch.iter(|| bounds_at(&sys, black_box(&[1.0]), test)));
    let (lags, tail) = autocovariances_with_tail(&sys.at(&[1.0]).unwrap(), 3, PAPER.frames).unwrap();
    g.bench_function("union_lower_bound", |bch| {
        bch.iter(|| union_lower_bound(black_box(&lags), tail, PAPER.threshold, PAPER.frames))
    });
    g.finish();
}

fn bracketed(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/two_parameter.toml");
    let spec: WorstCaseSpec = fdcert::spec::load(&path).unwrap();
    let sys = spec.system().unwrap();
    let test = Test { threshold: spec.threshold, frames: spec.frames };
    let options = Options::default();
    let whole = envelope_bound(&sys, test, &options).unwrap().alpha_n2;
    let mut g = c.benchmark_group("two_parameter_worst_case");
    g.sample_size(10);
    g.bench_function("branch_and_bound_tol0.1", |b| {
        b.iter(|| branch_and_bound(&sys, test, &options, black_box(&[1.0, 1.0]), whole))
    });
    g.finish();
}

fn worst(c: &mut Criterion) {
    let sys = PAPER.system(PAPER_READING).unwrap();
    let test = Test { threshold: PAPER.threshold, frames: PAPER.frames };
    let mut g = c.benchmark_group("seed001_worst_case");
    g.sample_size(10);
    g.bench_function("envelope_bound_tol1e-6", |b| b.iter(|| envelope_bound(&sys, test, &Options::default())));
    g.bench_function("worst_case_101_points", |b| b.iter(|| worst_case(&sys, test, &Options::default())));
    g.finish();
}

criterion_group!(benches, bounds, worst, bracketed);
criterion_main!(benches);
