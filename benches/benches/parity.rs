//! Seed 003's DESIGN, PARCEV and KFRES on the F-100 engine, one SIMULATE run
//! with the two-level logic, and the minimum-entropy descent:
//! `cargo bench -p fdcert-benches --bench parity`.  The peer of the
//! Bhattacharyya distance is the naive formula with explicit inverses and LU
//! determinants.

use criterion::{Criterion, criterion_group, criterion_main};
use fdcert::examples::f100::F100Model;
use fdcert::linsys::faer::Mat;
use fdcert::linsys::faer::linalg::solvers::Solve;
use fdcert::parity::{EntropyOptions, Gaussian, bhattacharyya, design, evaluate, minimum_entropy_parity};
use std::hint::black_box;

fn programs(c: &mut Criterion) {
    let m = F100Model::table_4_1();
    let ensemble = m.ensemble(20, 239457, false).unwrap();
    let opts = m.design_options(1).unwrap();
    let mut g = c.benchmark_group("f100");
    g.bench_function("draw_20_models", |b| b.iter(|| m.ensemble(20, black_box(1), false).unwrap()));
    g.bench_function("design_p0_p1_robust_detection", |b| b.iter(|| design(black_box(&ensemble), &opts).unwrap()));
    let checks: Vec<_> = design(&ensemble, &opts).unwrap().checks.into_iter().map(|c| c.check).collect();
    g.bench_function("parcev_10_checks", |b| {
        b.iter(|| evaluate(black_box(&checks), &ensemble, &opts.noise, &opts.bias_sizes).unwrap())
    });
    g.finish();
}

fn spd(n: usize, seed: f64) -> Mat<f64> {
    let x = Mat::from_fn(n, n, |i, j| ((i * 7 + j * 3) as f64 * seed).sin());
    &x * x.transpose() + Mat::<f64>::identity(n, n) * 0.1
}

fn naive_bhattacharyya(m1: &[f64], s1: &Mat<f64>, m2: &[f64], s2: &Mat<f64>) -> f64 {
    let n = m1.len();
    let avg = Mat::from_fn(n, n, |i, j| 0.5 * (s1[(i, j)] + s2[(i, j)]));
    let inv = avg.partial_piv_lu().solve(Mat::<f64>::identity(n, n));
    let d: Vec<f64> = m1.iter().zip(m2).map(|(a, b)| a - b).collect();
    let q: f64 = (0..n).map(|i| d[i] * (0..n).map(|j| inv[(i, j)] * d[j]).sum::<f64>()).sum();
    let det = |m: &Mat<f64>| m.determinant();
    q / 8.0 + 0.5 * (det(&avg) / (det(s1) * det(s2)).sqrt()).ln()
}

fn distances(c: &mut Criterion) {
    let (s1, s2) = (spd(10, 0.37), spd(10, 0.71));
    let (m1, m2): (Vec<f64>, Vec<f64>) = ((0..10).map(|i| i as f64 * 0.1).collect(), vec![0.0; 10]);
    let a = Gaussian::new(m1.clone(), s1.as_ref()).unwrap();
    let b = Gaussian::new(m2.clone(), s2.as_ref()).unwrap();
    let mut g = c.benchmark_group("bhattacharyya_10d");
    g.bench_function("fdcert_cholesky", |bch| bch.iter(|| bhattacharyya(black_box(&a), black_box(&b)).unwrap()));
    g.bench_function("naive_inverse_det", |bch| bch.iter(|| naive_bhattacharyya(black_box(&m1), &s1, &m2, &s2)));
    g.finish();
    let covs: Vec<(f64, Mat<f64>)> = (0..3).map(|k| (1.0 / 3.0, spd(20, 0.2 + 0.1 * k as f64))).collect();
    c.bench_function("minimum_entropy_20d_t5", |bch| {
        bch.iter(|| minimum_entropy_parity(black_box(&covs), 5, &EntropyOptions::default()).unwrap())
    });
}

fn kalman_and_simulation(c: &mut Criterion) {
    use fdcert::detect::{BiasFailure, InputModel, Simulation, simulate};
    use fdcert::parity::{KalmanFilter, ParityCheck, Window, kalman_separability};
    let m = F100Model::table_4_1();
    let sys = m.system().unwrap();
    let gain = Mat::from_fn(4, 5, |i, j| {
        [
            [1.487e-1, 2.183e-1, 7.458e-2, 1.428e-1, -2.716e-1],
            [7.242e-2, 1.064e-1, 3.635e-2, 6.955e-2, -1.323e-1],
            [4.811e-3, 7.052e-3, 2.407e-3, 4.614e-3, -8.793e-3],
            [5.883e-3, 8.641e-3, 2.950e-3, 5.643e-3, -1.075e-2],
        ][i][j]
    });
    let filter = KalmanFilter::new(&sys, gain.as_ref()).unwrap();
    let ensemble = m.ensemble(10, 700549, false).unwrap();
    let noise = m.design_noise().unwrap();
    let bfm = m.design_inputs.bias_sizes.clone();
    c.bench_function("f100/kfres_nl10_11_hypotheses", |b| {
        b.iter(|| kalman_separability(&filter, black_box(&ensemble), &noise, &bfm, None).unwrap())
    });
    let checks: Vec<ParityCheck> = (0..5)
        .map(|j| ParityCheck {
            window: Window::new(0, 5, 5),
            coefficients: (0..10).map(|i| if i == j { 1.0 } else { 0.1 }).collect(),
            metric: 0.0,
        })
        .collect();
    let sim = Simulation {
        truth: ensemble.models()[0].clone(),
        input: InputModel::Markov { variances: vec![5.44e-4, 0.0, 0.0, 0.0, 0.0], tau: 0.1 },
        sensor_noise: vec![0.0; 5],
        failures: vec![BiasFailure { time: 1.0, sensor: 0, size: 5e-3 }],
        duration: 2.0,
        seed: 398219,
    };
    c.bench_function("f100/simulate_2s_parity_and_kf", |b| {
        b.iter(|| simulate(black_box(&sim), &checks, Some(&filter)).unwrap())
    });
}

criterion_group!(benches, programs, distances, kalman_and_simulation);
criterion_main!(benches);
