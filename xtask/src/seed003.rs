//! Weiss et al. 1985 (NASA CR-174797), Section 4 and Appendix A-2: the parity tables
//! 4-2, 4-3, 4-4 and 5-1 of the F-100 engine, and Fig. A-2-3 / Table A-2-2,
//! from `fdcert::parity` and `fdcert::examples::f100`.
//!
//! The published ensembles came from the authors' own draws (NL = 20, a VAX
//! generator that cannot be replayed; docs/papers/seed003.md R8), so a published
//! metric is compared with the distribution of the same statistic over
//! `DRAWS` seeded ensembles of NL = 20: it passes inside the 1-99 % band.
//! Coefficient vectors are compared by their angle (subspaces: their largest
//! principal angle) to the population design (the exact expectation of C₀ at
//! p = 0, a 20 000-model estimate at p = 1) against the same angle for the
//! seeded draws.

use crate::band::{AngleRange, Band, angle_verdict, percentile};
use crate::report::{Report, Verdict};
use crate::seed003_data::{f64s, model, published};
use fdcert::examples::f100::PlaPoint;
use fdcert::figure::{Axis, Figure, Panel, Scale, Series, Stroke, write_csv};
use fdcert::linsys::faer::Mat;
use fdcert::parity::{
    Ensemble, GramMethod, Noise, ParityCheck, Window, acf, expected_gram, gram, parity_space, robust_detection,
    robust_redundancy_function, robust_residual,
};
use serde_json::Value;
use std::fmt::Write as _;
use std::sync::OnceLock;

const DIR: &str = "seed003";
/// Seeded ensembles per band: the 1 % and 99 % points are then estimated to
/// about ±0.1 % in level (binomial standard error √(0.0099/DRAWS)); 400 draws
/// (±0.5 %) were too few for the values that sit near the 98th percentile.
const DRAWS: usize = 10_000;
/// Models per ensemble, as DESIGN's Fig. C-2 (NL = 20, TRUE_MODEL = F).
const NL: usize = 20;
const SEED_BASE: u64 = 0x5eed_0003_0000_0000;
/// Models behind the p = 1 population C₀.
/// The independent numpy bands of testdata/gen/seed003_bands.py.
const NUMPY_BANDS: &str = include_str!("../../testdata/seed003/bands_numpy.json");

/// A published table's rows with the OCR readings of published.json applied.
fn rows(table: &str) -> Vec<Value> {
    let mut rows = published()[table].as_array().expect("table").clone();
    for reading in published()["readings"].as_array().expect("readings") {
        if reading["table"] == table {
            let (row, index) = (reading["row"].as_u64().unwrap() as usize, reading["index"].as_u64().unwrap() as usize);
            rows[row]["w"][index] = reading["read"].clone();
        }
    }
    rows
}

fn window(p: usize) -> Window {
    Window::new(p, 5, 5)
}

/// What one seeded ensemble of NL models gives.
struct Draw {
    /// Ascending eigenvalues and eigenvector columns of C₀ for p = 0, 1.
    eigen: [(Vec<f64>, Mat<f64>); 2],
    /// Robust detection checks, p = 0 sensors 1..5 then p = 1 sensors 1..5.
    detection: Vec<ParityCheck>,
    /// wᵀ ACF w of the p = 0 detection check of sensor 1 (Fig. C-7's WS_COV).
    residual_variance_1: f64,
}

fn eigen(c0: &Mat<f64>, p: usize) -> (Vec<f64>, Mat<f64>) {
    let all = robust_residual(c0.as_ref(), &window(p), window(p).len()).expect("C₀ is symmetric");
    let vectors = Mat::from_fn(window(p).len(), all.len(), |i, j| all[j].coefficients[i]);
    (all.iter().map(|c| c.metric).collect(), vectors)
}

fn draw(seed: u64) -> Draw {
    let m = model();
    let ensemble = m.ensemble(NL, seed, false).expect("valid ensemble");
    let noise = m.design_noise().expect("valid noise");
    design_of(&ensemble, &noise)
}

fn design_of(ensemble: &Ensemble, noise: &Noise) -> Draw {
    let c0: Vec<Mat<f64>> =
        (0..2).map(|p| gram(ensemble, p, GramMethod::NullSpace, noise).expect("null-space C₀")).collect();
    let detection: Vec<ParityCheck> = (0..2)
        .flat_map(|p| (0..5).map(move |j| (p, j)))
        .map(|(p, j)| robust_detection(c0[p].as_ref(), &window(p), j).expect("C₀ of an ensemble is positive definite"))
        .collect();
    let acf0 = acf(ensemble, noise, &window(0)).expect("the perturbed models are stable");
    let w = &detection[0].coefficients;
    let residual_variance_1 = (0..10).map(|i| w[i] * (0..10).map(|j| acf0[(i, j)] * w[j]).sum::<f64>()).sum();
    Draw { eigen: [eigen(&c0[0], 0), eigen(&c0[1], 1)], detection, residual_variance_1 }
}

fn draws() -> &'static [Draw] {
    static D: OnceLock<Vec<Draw>> = OnceLock::new();
    D.get_or_init(|| (0..DRAWS as u64).map(|i| draw(SEED_BASE + i)).collect())
}

/// The population design: C₀ exact at p = 0 and 1 (the L → ∞ limit of eq. (C-4b)).
struct Population {
    c0: [Mat<f64>; 2],
}

fn population() -> &'static Population {
    static P: OnceLock<Population> = OnceLock::new();
    P.get_or_init(|| {
        let m = model();
        let (sys, pert) = (m.system().expect("valid"), m.perturbation().expect("valid"));
        let exact = |p: usize| expected_gram(&sys, &pert, p).expect("a few polynomial terms at p <= 1");
        Population { c0: [exact(0), exact(1)] }
    })
}

fn unit(v: &[f64]) -> Vec<f64> {
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.iter().map(|x| x / n).collect()
}

fn angle(a: &[f64], b: &[f64]) -> f64 {
    let (a, b) = (unit(a), unit(b));
    a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>().clamp(-1.0, 1.0).acos()
}

/// Orthonormal columns spanning the given vectors (Gram-Schmidt, twice).
fn orthonormal(vectors: &[Vec<f64>]) -> Mat<f64> {
    let n = vectors[0].len();
    let mut q: Vec<Vec<f64>> = Vec::new();
    for v in vectors {
        let mut w = v.clone();
        for _ in 0..2 {
            for u in &q {
                let d: f64 = w.iter().zip(u).map(|(a, b)| a * b).sum();
                w.iter_mut().zip(u).for_each(|(a, b)| *a -= d * b);
            }
        }
        q.push(unit(&w));
    }
    Mat::from_fn(n, q.len(), |i, j| q[j][i])
}

/// Sine of the largest principal angle between two spans of equal dimension.
fn subspace_gap(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    let s = (a.transpose() * b).singular_values().expect("small SVD");
    let smallest = s.iter().copied().fold(f64::INFINITY, f64::min).min(1.0);
    (1.0 - smallest * smallest).max(0.0).sqrt()
}

fn first_columns(m: &Mat<f64>, k: usize) -> Mat<f64> {
    Mat::from_fn(m.nrows(), k, |i, j| m[(i, j)])
}

/// Table 4-2: the exact left null space of M̄_p of the nominal model.
pub fn table4_2(r: &mut Report) {
    let sys = model().system().expect("valid");
    let unreadable: Vec<usize> =
        published()["unreadable"][0]["rows"].as_array().unwrap().iter().map(|x| x.as_u64().unwrap() as usize).collect();
    let mut note = String::from(
        "| row | p | distance of the printed vector to the exact parity space | tolerance |\n|---|---|---|---|\n",
    );
    for p in 0..2 {
        let basis = parity_space(&sys, p).expect("valid");
        let count = rows("table_4_2").iter().filter(|row| row["p"].as_u64() == Some(p as u64)).count();
        r.check(
            &format!("Table 4-2: order p = {p} has NO(p+1) - NS independent parity checks"),
            &format!("{count} rows"),
            &format!("left null space of M̄_{p}: dimension {}", basis.ncols()),
            "exact",
            Verdict::of(basis.ncols() == count),
            "",
        );
        for (k, row) in rows("table_4_2").iter().enumerate().filter(|(_, row)| row["p"].as_u64() == Some(p as u64)) {
            let w = f64s(&row["w"]);
            // ‖(I − P) w‖: distance to the span of the exact basis.
            let coeffs: Vec<f64> =
                (0..basis.ncols()).map(|c| (0..w.len()).map(|i| basis[(i, c)] * w[i]).sum()).collect();
            let dist = (0..w.len())
                .map(|i| (w[i] - (0..basis.ncols()).map(|c| basis[(i, c)] * coeffs[c]).sum::<f64>()).powi(2))
                .sum::<f64>()
                .sqrt();
            // Printed to 4 decimals: at most 5e-5 per coefficient.
            let tol = 5e-5 * (w.len() as f64).sqrt();
            let _ = writeln!(note, "| {} | {p} | {dist:.2e} | {tol:.2e} |", k + 1);
            if unreadable.contains(&k) {
                continue;
            }
            r.check(
                &format!(
                    "Table 4-2 row {} (p = {p}, seed line {}) is a parity relation of the nominal model",
                    k + 1,
                    row["line"]
                ),
                "wᵀ M̄_p = 0",
                &format!("distance to the exact null space {dist:.2e}"),
                &format!("{tol:.2e} (4-decimal print)"),
                Verdict::of(dist <= tol),
                "",
            );
        }
    }
    let _ = writeln!(
        note,
        "\nRows {} are not checked: {} (OCR). The null space is computed from the SVD of M̄_p (singular values below \
         1e-10 σ_max); a basis is not unique, so rows are compared with the subspace.",
        unreadable.iter().map(|k| (k + 1).to_string()).collect::<Vec<_>>().join(" and "),
        published()["unreadable"][0]["why"].as_str().unwrap()
    );
    r.note(&note);
}

/// Table 4-3 and the largest eigenvalues quoted with it.
pub fn table4_3(r: &mut Report) {
    let table = rows("table_4_3");
    let pooled = |d: &Draw| -> Vec<(f64, usize)> {
        let mut all: Vec<(f64, usize)> = (0..2).flat_map(|p| d.eigen[p].0.iter().map(move |&l| (l, p))).collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0));
        all.truncate(10);
        all
    };
    let pop = population();
    let pop_draw_eigen: Vec<(Vec<f64>, Mat<f64>)> = (0..2).map(|p| eigen(&pop.c0[p], p)).collect();
    let mut pop_pooled: Vec<(f64, usize)> =
        (0..2).flat_map(|p| pop_draw_eigen[p].0.iter().map(move |&l| (l, p))).collect();
    pop_pooled.sort_by(|a, b| a.0.total_cmp(&b.0));
    let pooled_draws: Vec<Vec<(f64, usize)>> = draws().iter().map(pooled).collect();
    let mut csv = Vec::new();
    for (k, row) in table.iter().enumerate() {
        let metric = row["metric"].as_f64().unwrap();
        let band = Band::of(pooled_draws.iter().map(|d| d[k].0).collect());
        r.check(
            &format!("Table 4-3: eigenvalue k = {} of C₀ (ascending, pooled over p = 0, 1)", k + 1),
            &format!("{metric:.3e} (p = {})", row["p"]),
            &format!(
                "{} over {DRAWS} ensembles of NL = {NL}; published at {}",
                band.show(),
                percentile(pooled_draws.iter().map(|d| d[k].0), metric)
            ),
            "inside the 1-99 % band",
            Verdict::of(band.contains(metric)),
            "",
        );
        csv.push(vec![(k + 1) as f64, metric, band.lo, band.median, band.hi, pop_pooled[k].0]);
    }
    for (p, key) in [(0usize, "p0"), (1, "p1")] {
        let value = published()["largest_eigenvalues"][key].as_f64().unwrap();
        let band = Band::of(draws().iter().map(|d| *d.eigen[p].0.last().unwrap()).collect());
        r.check(
            &format!("largest eigenvalue of C₀ at p = {p} (text with Table 4-3)"),
            &format!("{value}"),
            &format!(
                "{}; published at {}; population {:.3}",
                band.show(),
                percentile(draws().iter().map(|d| *d.eigen[p].0.last().unwrap()), value),
                pop_draw_eigen[p].0.last().unwrap()
            ),
            "inside the 1-99 % band",
            Verdict::of(band.contains(value)),
            "",
        );
    }
    // The orders of the ten checks, and the subspaces per order.
    let orders: Vec<usize> = table.iter().map(|row| row["p"].as_u64().unwrap() as usize).collect();
    let same_orders = pooled_draws.iter().filter(|d| d.iter().map(|x| x.1).collect::<Vec<_>>() == orders).count();
    let mut note = format!(
        "Orders of the ten checks as printed: {orders:?}; {same_orders} of {DRAWS} seeded ensembles give the same \
         sequence.\n\n| k | published | 1 % | median | 99 % | population C₀ |\n|---|---|---|---|---|---|\n"
    );
    for row in &csv {
        let _ = writeln!(
            note,
            "| {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.3e} |",
            row[0], row[1], row[2], row[3], row[4], row[5]
        );
    }
    write_csv(
        &r.dir().join(DIR).join("table4_3.csv"),
        &["k", "published", "band_1", "median", "band_99", "population"],
        &csv,
    )
    .expect("writable");
    for (p, (_, population_vectors)) in pop_draw_eigen.iter().enumerate() {
        let vectors: Vec<Vec<f64>> =
            table.iter().filter(|row| row["p"].as_u64() == Some(p as u64)).map(|row| f64s(&row["w"])).collect();
        let k = vectors.len();
        let reference = first_columns(population_vectors, k);
        let gap = subspace_gap(&orthonormal(&vectors), &reference);
        let band =
            Band::of(draws().iter().map(|d| subspace_gap(&first_columns(&d.eigen[p].1, k), &reference)).collect());
        r.check(
            &format!("Table 4-3: the {k} printed checks of order {p} span the robust-residual subspace"),
            &format!("sin of the largest principal angle to the population's {k} smallest eigenvectors: {gap:.3}"),
            &format!("same for the seeded ensembles: {}", band.show()),
            "<= the 99 % point",
            Verdict::of(gap <= band.hi),
            "",
        );
    }
    let _ = writeln!(
        note,
        "\nPopulation C₀: the exact expectation under the perturbation at p = 0 and 1. OCR readings applied: {}.",
        readings_text("table_4_3")
    );
    r.note(&note);
}

fn readings_text(table: &str) -> String {
    published()["readings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|x| x["table"] == table)
        .map(|x| {
            format!(
                "row {} entry {}: printed {} read {} ({})",
                x["row"].as_u64().unwrap() + 1,
                x["index"],
                x["printed"],
                x["read"],
                x["why"].as_str().unwrap()
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Table 4-4: robust detection, p = 0 and 1.
pub fn table4_4(r: &mut Report) {
    let pop = population();
    let reference: Vec<ParityCheck> = (0..2)
        .flat_map(|p| (0..5).map(move |j| (p, j)))
        .map(|(p, j)| robust_detection(pop.c0[p].as_ref(), &window(p), j).expect("population C₀ is positive definite"))
        .collect();
    let mut note = String::from(
        "| sensor | p | published metric | band 1 % | median | 99 % | population metric | angle to population (rad) | 99 % angle of the draws |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut csv = Vec::new();
    for row in rows("table_4_4") {
        let (sensor, p) = (row["sensor"].as_u64().unwrap() as usize, row["p"].as_u64().unwrap() as usize);
        let idx = p * 5 + sensor - 1;
        let metric = row["metric"].as_f64().unwrap();
        let w = f64s(&row["w"]);
        let band = Band::of(draws().iter().map(|d| d.detection[idx].metric).collect());
        r.check(
            &format!("Table 4-4: robust detection metric wᵀC₀w, sensor {sensor}, p = {p}"),
            &format!("{metric:.3e}"),
            &format!(
                "{}; published at {}",
                band.show(),
                percentile(draws().iter().map(|d| d.detection[idx].metric), metric)
            ),
            "inside the 1-99 % band",
            Verdict::of(band.contains(metric)),
            "",
        );
        let reference_w = &reference[idx].coefficients;
        let got = angle(&w, reference_w);
        let angles = Band::of(draws().iter().map(|d| angle(&d.detection[idx].coefficients, reference_w)).collect());
        let (v, evidence) = angle_verdict(got, &angles, w.len(), AngleRange::Signed);
        r.check(
            &format!("Table 4-4: coefficients of the sensor-{sensor}, p = {p} check"),
            &format!("angle to the population check {got:.3} rad"),
            &format!("angles of the seeded ensembles' checks: {}", angles.show()),
            "<= the 99 % point",
            v,
            &evidence,
        );
        let _ = writeln!(
            note,
            "| {sensor} | {p} | {metric:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {got:.3} | {:.3} |",
            band.lo, band.median, band.hi, reference[idx].metric, angles.hi
        );
        csv.push(vec![
            sensor as f64,
            p as f64,
            metric,
            band.lo,
            band.median,
            band.hi,
            reference[idx].metric,
            got,
            angles.hi,
        ]);
    }
    write_csv(
        &r.dir().join(DIR).join("table4_4.csv"),
        &[
            "sensor",
            "p",
            "published_metric",
            "band_1",
            "median",
            "band_99",
            "population_metric",
            "angle",
            "angle_band_99",
        ],
        &csv,
    )
    .expect("writable");
    let numpy: Value = serde_json::from_str(NUMPY_BANDS).expect("testdata/seed003/bands_numpy.json parses");
    let show = |reading: &str| {
        f64s(&numpy["readings"][reading]["percentile_of_published"])
            .iter()
            .map(|x| format!("{x:.1} %"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        note,
        "\nThe bands come from {DRAWS} draws: with 400 the 99 % point of sensor 5's p = 0 metric came out at \
         4.333e-2, below the published 4.391e-2, a quantile error of about ±0.5 % in level at that sample size. \
         Independent check (testdata/gen/seed003_bands.py: numpy's generator and code, 20 000 ensembles): the \
         published p = 0 metrics of sensors 1-5 sit at the {} points under Table 4-1's data and at {} under \
         Fig. C-2's. The checks of sensors 1 and 5 are nearly the same vector, so their high percentiles are one \
         fact: the authors' ensemble was a high-metric draw.",
        show("table_4_1"),
        show("fig_c_2")
    );
    r.note(&note);
}

/// Table 5-1: the p = 0 checks used by SIMULATE (the p = 0 rows of Table
/// 4-4, whose bands that item checks), and the residual variance of check 1
/// (Fig. C-7's WS_COV).
pub fn table5_1(r: &mut Report) {
    let t44 = rows("table_4_4");
    for row in rows("table_5_1") {
        let twin = t44.iter().find(|x| x["sensor"] == row["sensor"] && x["p"] == row["p"]).expect("Table 4-4 has it");
        let (a, b) = (f64s(&row["w"]), f64s(&twin["w"]));
        let diff = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        r.check(
            &format!("Table 5-1 check {} is Table 4-4's p = 0 check of that sensor", row["sensor"]),
            &format!("metric {:.3e}", row["metric"].as_f64().unwrap()),
            &format!("largest coefficient difference {diff:.1e}, metric {:.3e}", twin["metric"].as_f64().unwrap()),
            "identical",
            // Published data against published data: not a reproduction.
            if diff == 0.0 && row["metric"] == twin["metric"] { Verdict::Consistency } else { Verdict::Fail },
            "the paper's own tables compared with each other",
        );
    }
    r.note(&format!("OCR reading applied: {}.", readings_text("table_5_1")));
    let ws_cov = 1.7877e-6;
    let band = Band::of(draws().iter().map(|d| d.residual_variance_1).collect());
    let m = model();
    let nominal = Ensemble::uniform(vec![m.system().expect("valid")]).expect("one model");
    let acf0 = acf(&nominal, &m.design_noise().expect("valid"), &window(0)).expect("stable");
    let w = &draws()[0].detection[0].coefficients;
    let nominal_var: f64 = (0..10).map(|i| w[i] * (0..10).map(|j| acf0[(i, j)] * w[j]).sum::<f64>()).sum();
    r.check(
        "variance of residual 1 (WS_COV = SP_COV of SIMULATE's sample input, Fig. C-7)",
        &format!("{ws_cov:.4e}"),
        &format!(
            "wᵀ ACF w over the ensembles: {}; published at {}; nominal model alone {nominal_var:.3e}",
            band.show(),
            percentile(draws().iter().map(|d| d.residual_variance_1), ws_cov)
        ),
        "inside the 1-99 % band",
        Verdict::of(band.contains(ws_cov)),
        "",
    );
}

/// Fig. A-2-3: J*(p, t) for the three PLA models under the declared
/// discretisation, with Table A-2-2 beside the computed G (no verdict).
pub fn fig_a2_3(r: &mut Report) {
    let dt = 0.02;
    let points = PlaPoint::table_a_2_1();
    let models = points.iter().map(|p| p.discrete(dt).expect("valid")).collect();
    let ensemble = Ensemble::uniform(models).expect("three models");
    let noise = Noise::diagonal(&[], &[0.0; 5]).expect("valid");
    let out = r.dir().join(DIR);
    let mut series = Vec::new();
    let mut csv = Vec::new();
    let mut note = String::from("| p | J*(p, 1) | J*(p, 5) | J*(p, 6) |\n|---|---|---|---|\n");
    let mut g2 = None;
    for p in 0..4 {
        let w = Window::new(p, 5, 0);
        let c = gram(&ensemble, p, GramMethod::NullSpace, &noise).expect("valid");
        let j = robust_redundancy_function(c.as_ref(), &w).expect("valid");
        let shown = (5 * (p + 1)).min(12);
        series.push(Series {
            name: format!("p = {p}"),
            points: (1..=shown).map(|t| (t as f64, j[t - 1].max(1e-12))).collect(),
            color: p,
            stroke: Stroke::Solid,
        });
        for (t, v) in j.iter().enumerate() {
            csv.push(vec![p as f64, (t + 1) as f64, *v]);
        }
        let at = |t: usize| j.get(t - 1).map_or("—".to_string(), |v| format!("{v:.3e}"));
        let _ = writeln!(note, "| {p} | {} | {} | {} |", at(1), at(5), at(6));
        if p == 2 {
            g2 = Some(robust_residual(c.as_ref(), &w, 5).expect("valid"));
        }
    }
    write_csv(&out.join("figA_2_3.csv"), &["p", "t", "J_star"], &csv).expect("writable");
    let figure = Figure {
        panels: vec![Panel {
            title: "Weiss et al. 1985 Fig. A-2-3: robust redundancy J*(p, t), F-100 at PLA 60/65/70 (expm, Δt = 0.02 s, Σ = I, R = 0)".into(),
            x: Axis { label: "number of parity relations t".into(), range: (1.0, 12.0), scale: Scale::Linear },
            y: Axis { label: "J*(p, t)".into(), range: (1e-12, 1e2), scale: Scale::Log },
            series,
            markers: vec![],
        }],
        panel_size: (900, 580),
    };
    r.figure(&figure, &out, "figA_2_3");
    // Table A-2-2 beside the computed G of p = 2, t = 5.
    let printed = PlaPoint::table_a_2_2();
    let ours = g2.expect("p = 2 computed");
    let ours_m = Mat::from_fn(15, 5, |i, j| ours[j].coefficients[i]);
    let gap = subspace_gap(&orthonormal(&printed), &ours_m);
    let mut rows_csv = Vec::new();
    for (k, row) in printed.iter().enumerate() {
        rows_csv.push(row.clone());
        rows_csv.push(ours[k].coefficients.clone());
    }
    write_csv(&out.join("tableA_2_2.csv"), &(0..15).map(|_| "g").collect::<Vec<_>>(), &rows_csv).expect("writable");
    let _ = writeln!(
        note,
        "\nReading (declared, not the report's, which gives no sample time): A_d = expm(A Δt), Δt = 0.02 s, Σ_ℓ = I, \
         R_ℓ = 0, no controls, Ĉ_ℓ = M_pℓ M_pℓᵀ, equal weights. Table A-2-2 is shown beside the computed five \
         relations of order 2 (tableA_2_2.csv, printed row then computed row) without a verdict: it has not been \
         reproduced under any reading tried (docs/papers/seed003.md R21). Sine of the largest principal angle between the \
         printed and computed five-dimensional spans: {gap:.3}. Smallest eigenvalues at p = 2: {}.",
        ours.iter().map(|c| format!("{:.2e}", c.metric)).collect::<Vec<_>>().join(", ")
    );
    r.note(&note);
}
