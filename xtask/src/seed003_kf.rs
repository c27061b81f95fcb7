//! Seed 003 (NASA CR-174797) Section 5.2: the Kalman-filter evaluation —
//! Table 5-2 (gain), Tables 5-3, 5-4, 5-5, 5-7 (Bhattacharyya distances of the
//! KF residuals) and Table 5-8 (robust MISO ARMA models), from
//! `fdcert::parity` (KFRES) and `fdcert::examples::f100`.
//!
//! Table 5-5 has no random part and is compared entry by entry, with a
//! tolerance propagated from the print precision of its inputs (the 4-digit
//! gain, the 3-digit R) and of its own entries.  The ensemble tables are
//! compared with the 1-99 % band over seeded ensembles of NL = 10 ("the
//! weighted sum of (10) Gaussians", Sec. 5.2.1).

use crate::band::{AngleRange, Band, angle_up_to_sign, angle_verdict, percentile};
use crate::report::{Report, Verdict};
use crate::seed003_data::{f64s, model, printed_gain, published};
use fdcert::figure::write_csv;
use fdcert::linsys::faer::Mat;
use fdcert::parity::{
    BasePointEquations, BasePointError, Ensemble, KalmanFilter, Noise, SeparabilityTable, kalman_separability,
    miso_arma, residual_statistics,
};
use std::fmt::Write as _;

const DIR: &str = "seed003";
/// Seeded ensembles per band (1 % and 99 % points to about ±0.16 % in level).
const DRAWS: usize = 4_000;
/// Models per KF ensemble (Sec. 5.2.1: "(10) Gaussians").
const NL: usize = 10;
/// Models per DESIGN ensemble for Table 5-8 (Fig. C-2's NL).
const NL_DESIGN: usize = 20;
const SEED_BASE: u64 = 0x5eed_0005_0000_0000;

fn filter_with(gain: &Mat<f64>) -> KalmanFilter {
    KalmanFilter::new(&model().system().expect("valid"), gain.as_ref()).expect("Table 5-2's gain is stabilising")
}

fn noise(r: &[f64]) -> Noise {
    Noise::diagonal(&model().design_inputs.q, r).expect("valid noise")
}

/// R(5) of Fig. C-2 as printed; the items read it 1.82e-6 (an 8/9 confusion).
const R5_PRINTED: f64 = 1.92e-6;

/// The published entries of a distance table: (row hypothesis, column hypothesis, value).
fn entries(table: &str) -> Vec<(i32, i32, f64)> {
    let mut out = Vec::new();
    for row in published()[table].as_array().unwrap() {
        let sensor = row["sensor"].as_i64().unwrap() as i32;
        let h = if row["sign"] == "+" { sensor } else { -sensor };
        for (col, v) in f64s(&row["values"]).into_iter().enumerate() {
            out.push((h, col as i32, v));
        }
    }
    out
}

fn lookup(t: &SeparabilityTable, a: i32, b: i32) -> f64 {
    t.distance[(t.index(a).expect("hypothesis"), t.index(b).expect("hypothesis"))]
}

fn label(h: i32) -> String {
    if h == 0 { "0".into() } else { format!("{}{}", h.abs(), if h > 0 { "+" } else { "−" }) }
}

/// Table 5-2: the Riccati gain from the text's noise description beside the
/// printed one; the equivalent continuous eigenvalues; E{v_KF} under a 50 rpm N1 bias.
pub fn table5_2(r: &mut Report) {
    let m = model();
    let sys = m.system().expect("valid");
    let g = Mat::from_fn(4, 1, |i, _| sys.b()[(i, 0)]);
    let q = Mat::from_fn(1, 1, |_, _| m.design_inputs.q[0]);
    let printed = printed_gain();
    let mut note = String::from(
        "Riccati gain for fuel-flow process noise through B's first column (Q_w = q₁ of Fig. C-2) and sensor noise R, \
         beside Table 5-2 (largest relative entry difference):\n\n| R reading | max |ΔK|/|K| | median |\n|---|---|---|\n",
    );
    let readings: [(&str, Vec<f64>); 3] = [
        ("[1.96, 0.649, 1.5, 0.486, 1.82]e-6 (used)", m.design_inputs.r.clone()),
        ("Fig. C-2 with R(1) = 1.94e-6 (docs/papers/seed003.md R1)", vec![1.94e-6, 6.49e-7, 1.5e-6, 4.86e-7, 1.92e-6]),
        (
            "the text's σ (13.9 rpm, 12.1 rpm, 0.67, 0.09 PSI, 2.2 °F)",
            [13.9 / 1e4, 12.1 / 1.5e4, 0.67 / 550.0, 0.09 / 130.0, 2.2 / 1600.0].iter().map(|s: &f64| s * s).collect(),
        ),
    ];
    let mut best = f64::INFINITY;
    let mut per_entry: Vec<Vec<f64>> =
        (0..20).map(|e| vec![(e / 5) as f64 + 1.0, (e % 5) as f64 + 1.0, printed[(e / 5, e % 5)]]).collect();
    for (name, rv) in &readings {
        let rm = Mat::from_fn(5, 5, |i, j| if i == j { rv[i] } else { 0.0 });
        let (designed, _) = KalmanFilter::design(&sys, g.as_ref(), q.as_ref(), rm.as_ref()).expect("detectable");
        for (e, row) in per_entry.iter_mut().enumerate() {
            let k = designed.gain()[(e / 5, e % 5)];
            row.extend([k, k / printed[(e / 5, e % 5)] - 1.0]);
        }
        let mut rel: Vec<f64> = (0..4)
            .flat_map(|i| (0..5).map(move |j| (i, j)))
            .map(|(i, j)| (designed.gain()[(i, j)] / printed[(i, j)] - 1.0).abs())
            .collect();
        rel.sort_by(f64::total_cmp);
        let _ = writeln!(note, "| {name} | {:.2e} | {:.2e} |", rel[19], rel[10]);
        best = best.min(rel[19]);
    }
    write_csv(
        &r.dir().join(DIR).join("table5_2.csv"),
        &[
            "row",
            "column",
            "printed",
            "used_R",
            "used_R_rel_diff",
            "notes_R",
            "notes_R_rel_diff",
            "text_sigma",
            "text_sigma_rel_diff",
        ],
        &per_entry,
    )
    .expect("writable");
    let _ = writeln!(
        note,
        "\nEvery entry: target/reproduce/seed003/table5_2.csv. The report's gain came from LQGALPHA with unstated \"correction factors\"; no verdict is given on it. With \
         the used R the largest entry difference is {best:.1e} (the print has 4 digits)."
    );
    let filter = filter_with(&printed);
    let eig = filter.continuous_eigenvalues().expect("4×4");
    let want = f64s(&published()["table_5_2"]["continuous_eigenvalues"]);
    // "about -40, -6, -2, -.8": half a unit of the printed digit.
    let near = |re: f64, w: f64| (re - w).abs() <= if w.abs() < 1.0 { 0.05 } else { 0.5 };
    let ok = eig.iter().zip(&want).all(|((re, im), w)| near(*re, *w) && im.abs() < 1e-9);
    // The other reading of "equivalent continuous-time": ln(λ)/Δt.
    let log_form: Vec<f64> = eig.iter().map(|(re, _)| (1.0 + re * m.dt).ln() / m.dt).collect();
    let ok_log = log_form.iter().zip(&want).all(|(re, w)| near(*re, *w));
    r.check(
        "equivalent continuous-time eigenvalues of the filter (Sec. 5.2), (λ − 1)/Δt of A(I − K C)",
        "about −40, −6, −2, −0.8 rad/s",
        &eig.iter().map(|(re, _)| format!("{re:.2}")).collect::<Vec<_>>().join(", "),
        "half a unit of the printed digit",
        Verdict::of(ok),
        &format!(
            "reading chosen; under ln(λ)/Δt: {} → {}",
            log_form.iter().map(|x| format!("{x:.2}")).collect::<Vec<_>>().join(", "),
            if ok_log { "pass" } else { "fail" }
        ),
    );
    let mut bias = vec![0.0; 5];
    bias[0] = m.design_inputs.bias_sizes[0];
    let stats = residual_statistics(&filter, &sys, &noise(&m.design_inputs.r), &bias, None, 0).expect("stable");
    let want = f64s(&published()["kf_mean_n1_bias_x1000"]["values"]);
    let got: Vec<f64> = stats.mean.iter().map(|x| 1000.0 * x).collect();
    r.check(
        "E{v_KF} under a 50 rpm N1 bias, ×1000, scaled (Sec. 5.2, with Fig. 5-7)",
        &format!("{want:?}"),
        &format!("[{}]", got.iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>().join(", ")),
        "±0.05 (one printed decimal)",
        Verdict::of(got.iter().zip(&want).all(|(a, b)| (a - b).abs() <= 0.05)),
        "",
    );
    let _ = writeln!(
        note,
        "\nA sensor bias does not move the true state, so E{{v_KF}} = b − C (I − A(I − KC))⁻¹ A K b is the same for every \
         truth model; equivalent eigenvalues with ln(λ)/Δt instead would be {:.1} for the fastest mode.",
        eig.iter().map(|(re, _)| (1.0 + re * m.dt).ln() / m.dt).fold(f64::INFINITY, f64::min)
    );
    r.note(&note);
}

/// Table 5-5 (no modelling error) with tolerances propagated from the print.
pub fn table5_5(r: &mut Report) {
    let m = model();
    let nominal = Ensemble::uniform(vec![m.system().expect("valid")]).expect("one model");
    let bfm = &m.design_inputs.bias_sizes;
    let rv = m.design_inputs.r.clone();
    let table_of = |gain: &Mat<f64>, rv: &[f64]| {
        kalman_separability(&filter_with(gain), &nominal, &noise(rv), bfm, None).expect("nominal model")
    };
    let k = printed_gain();
    let base = table_of(&k, &rv);
    // First-order sensitivity to the inputs' print rounding: each gain entry ±½ unit of its
    // 4th digit, R(5) and R(1) ±½ unit of their 3rd digit.
    let entries = entries("table_5_5");
    let mut spread = vec![0.0; entries.len()];
    let mut bump = |t: &SeparabilityTable, scale: f64| {
        for (s, &(a, b, _)) in spread.iter_mut().zip(&entries) {
            *s += (lookup(t, a, b) - lookup(&base, a, b)).abs() * scale;
        }
    };
    for i in 0..4 {
        for j in 0..5 {
            let half = 0.5 * 10f64.powf(k[(i, j)].abs().log10().floor() - 3.0);
            let h = 1e-3 * half;
            let mut kp = k.clone();
            kp[(i, j)] += h;
            bump(&table_of(&kp, &rv), half / h);
        }
    }
    for idx in [0usize, 4] {
        let half = 0.5 * 10f64.powf(rv[idx].log10().floor() - 2.0);
        let h = 1e-3 * half;
        let mut rp = rv.clone();
        rp[idx] += h;
        bump(&table_of(&k, &rp), half / h);
    }
    // R(5) as printed (1.92e-6) instead of the reading 1.82e-6.
    let mut r_printed = rv.clone();
    r_printed[4] = R5_PRINTED;
    let as_printed = table_of(&k, &r_printed);
    let mut csv = Vec::new();
    for ((a, b, published_value), s) in entries.iter().zip(&spread) {
        let got = lookup(&base, *a, *b);
        let print = 0.5 * 10f64.powf(published_value.abs().log10().floor() - 3.0);
        let tol = s + print;
        let got_printed = lookup(&as_printed, *a, *b);
        r.check(
            &format!("Table 5-5: B({}, {}) of the KF residuals, known model", label(*a), label(*b)),
            &format!("{published_value:.4}"),
            &format!("{got:.5}"),
            &format!("±{tol:.1e} (print of K, R and B)"),
            Verdict::of((got - published_value).abs() <= tol),
            &format!(
                "R(5) read 1.82e-6; under R(5) = 1.92e-6 as printed: {got_printed:.5} → {}",
                if (got_printed - published_value).abs() <= tol { "pass" } else { "fail" }
            ),
        );
        csv.push(vec![f64::from(*a), f64::from(*b), *published_value, got, tol]);
    }
    write_csv(&r.dir().join(DIR).join("table5_5.csv"), &["row", "column", "published", "computed", "tolerance"], &csv)
        .expect("writable");
    r.note(
        "Known model (the nominal one), Table 5-2's printed gain, white controls Q of Fig. C-2, R read \
         [1.96, 0.649, 1.5, 0.486, 1.82]e-6, lag-0 residual vector (W = I). Column j means a positive bias of sensor \
         j; 0 is no failure. The tolerance adds the first-order effect of rounding each printed input (gain: ½ unit of \
         the 4th digit; R(1), R(5): of the 3rd) to half a unit of the entry's own 4th digit.",
    );
}

/// One seeded ensemble's KF table for the given noise, optionally with base-point errors.
fn kf_table(seed: u64, r_diag: &[f64], base: Option<(f64, BasePointEquations)>) -> SeparabilityTable {
    let m = model();
    let ensemble = m.ensemble(NL, seed, false).expect("valid");
    let filter = filter_with(&printed_gain());
    let bfm = &m.design_inputs.bias_sizes;
    match base {
        None => kalman_separability(&filter, &ensemble, &noise(r_diag), bfm, None).expect("stable models"),
        Some((percent, eq)) => {
            let errors = base_point_errors(seed, percent);
            kalman_separability(&filter, &ensemble, &noise(r_diag), bfm, Some((&errors, eq))).expect("stable models")
        }
    }
}

/// Eq. (C-17) on the scaled base points of Table 5-6 (Fig. C-5's XB, UB, YB).
fn base_point_errors(seed: u64, percent: f64) -> Vec<BasePointError> {
    let m = model();
    let bp = &m.base_points;
    let scaled = |v: &[f64], s: &[f64]| v.iter().zip(s).map(|(a, b)| a / b).collect::<Vec<f64>>();
    // States are scaled like the outputs they share (N1, N2) and by 1600 (temperatures), as Fig. C-5's XB.
    let xb = scaled(&bp.x, &[1e4, 1.5e4, 1600.0, 1600.0]);
    let ub = scaled(&bp.u, &m.scale_controls);
    let yb = scaled(&bp.y, &m.scale_outputs);
    BasePointError::draw(&xb, &ub, &yb, percent, NL, seed ^ 0xba5e).expect("valid percentage")
}

/// The bands of a table's entries over seeded ensembles; `printed` gives the
/// same draws under the printed reading the item does not use, whose verdict
/// is shown beside each.
fn ensemble_band_item(
    r: &mut Report,
    (table, title, csv_name): (&str, &str, &str),
    tables: &[SeparabilityTable],
    printed: Option<(&str, &[SeparabilityTable])>,
) {
    let mut csv = Vec::new();
    for (a, b, value) in entries(table) {
        let values: Vec<f64> = tables.iter().map(|t| lookup(t, a, b)).collect();
        let band = Band::of(values.clone());
        let evidence = printed.map_or(String::new(), |(reading, alt)| {
            let alt_values: Vec<f64> = alt.iter().map(|t| lookup(t, a, b)).collect();
            let alt_band = Band::of(alt_values.clone());
            format!(
                "under {reading}: published at {} → {}",
                percentile(alt_values.into_iter(), value),
                if alt_band.contains(value) { "pass" } else { "fail" }
            )
        });
        r.check(
            &format!("{title}: B({}, {})", label(a), label(b)),
            &format!("{value:.3e}"),
            &format!(
                "{}; published at {} (NL = {NL}, {DRAWS} ensembles)",
                band.show(),
                percentile(values.into_iter(), value)
            ),
            "inside the 1-99 % band",
            Verdict::of(band.contains(value)),
            &evidence,
        );
        csv.push(vec![f64::from(a), f64::from(b), value, band.lo, band.median, band.hi]);
    }
    write_csv(&r.dir().join(DIR).join(csv_name), &["row", "column", "published", "band_1", "median", "band_99"], &csv)
        .expect("writable");
}

/// Tables 5-3 (with sensor noise) and 5-4 (without).
pub fn tables5_3_5_4(r: &mut Report) {
    let rv = model().design_inputs.r.clone();
    let with_noise: Vec<SeparabilityTable> = (0..DRAWS as u64).map(|i| kf_table(SEED_BASE + i, &rv, None)).collect();
    ensemble_band_item(
        r,
        ("table_5_3", "Table 5-3 (KF residuals, model error and sensor noise)", "table5_3.csv"),
        &with_noise,
        None,
    );
    let without: Vec<SeparabilityTable> = (0..DRAWS as u64).map(|i| kf_table(SEED_BASE + i, &[0.0; 5], None)).collect();
    ensemble_band_item(r, ("table_5_4", "Table 5-4 (KF residuals, no sensor noise)", "table5_4.csv"), &without, None);
    r.note(
        "Each seeded ensemble: NL = 10 models drawn by eq. (C-2), Table 5-2's printed gain, white controls of Fig. C-2, \
         each hypothesis moment-matched over the ensemble (eq. C-22), B on the lag-0 residual vector. The same seeds \
         serve both tables (the report probably drew them separately).",
    );
}

/// Table 5-7: 1 % base-point errors (PER_ERR = 1), by the main-body equations; the printed KFRES equations shown.
pub fn table5_7(r: &mut Report) {
    let rv = model().design_inputs.r.clone();
    let main: Vec<SeparabilityTable> =
        (0..DRAWS as u64).map(|i| kf_table(SEED_BASE + i, &rv, Some((1.0, BasePointEquations::MainBody)))).collect();
    let kfres: Vec<SeparabilityTable> =
        (0..DRAWS as u64).map(|i| kf_table(SEED_BASE + i, &rv, Some((1.0, BasePointEquations::Kfres)))).collect();
    ensemble_band_item(
        r,
        ("table_5_7", "Table 5-7 (KF, 1 % base-point errors, eqs. 5-34/5-35)", "table5_7.csv"),
        &main,
        Some(("the printed KFRES equations (C-18)-(C-21)", &kfres)),
    );
    let mut note = String::from(
        "Base-point errors by eq. (C-17) with PER_ERR = 1 % of the scaled base points of Table 5-6 (Fig. C-5's XB, UB, \
         YB; YB(5) of Fig. C-5 is negative, Table 5-6's positive value is used), main-body equations (5-34)-(5-35). \
         The printed KFRES equations (C-18)-(C-21) give, for the same draws:\n\n| entry | published | percentile \
         (main body) | percentile (KFRES as printed) |\n|---|---|---|---|\n",
    );
    for (a, b, value) in entries("table_5_7") {
        let _ = writeln!(
            note,
            "| B({}, {}) | {value:.3e} | {} | {} |",
            label(a),
            label(b),
            percentile(main.iter().map(|t| lookup(t, a, b)), value),
            percentile(kfres.iter().map(|t| lookup(t, a, b)), value)
        );
    }
    note.push_str(
        "\nThe table's ± asymmetry (B(1+, 0) ≠ B(1−, 0)) cannot come from one base-point offset common to both signs \
         when the negative failure is simulated with −b; it does if the negative mean is taken as minus the positive \
         one, offset included (PARCEV's eq. C-14 convention).",
    );
    r.note(&note);
}

/// Table 5-8: the robust ARMA models (p = 5) of each sensor's MISO subsystem.
pub fn table5_8(r: &mut Report) {
    let m = model();
    let rows = published()["table_5_8"].as_array().unwrap().clone();
    let vector = |a: &fdcert::parity::ArmaModel| -> Vec<f64> {
        let mut v = a.ar.clone();
        v.extend((0..a.ma.nrows()).flat_map(|r| (0..a.ma.ncols()).map(move |j| (r, j))).map(|(r, j)| a.ma[(r, j)]));
        v
    };
    let draws: Vec<Vec<(f64, Vec<f64>)>> = (0..DRAWS as u64 / 4)
        .map(|i| {
            let ensemble = m.ensemble(NL_DESIGN, SEED_BASE + 7_000_000 + i, false).expect("valid");
            (0..5)
                .map(|s| {
                    let a = miso_arma(&ensemble, s, 5).expect("valid");
                    (a.metric, vector(&a))
                })
                .collect()
        })
        .collect();
    // The population model: 4000 perturbed models at once.
    let population = m.ensemble(4_000, SEED_BASE + 6_999_999, false).expect("valid");
    let reference: Vec<Vec<f64>> = (0..5).map(|s| vector(&miso_arma(&population, s, 5).expect("valid"))).collect();
    for (s, row) in rows.iter().enumerate() {
        let ar = f64s(&row["ar"]);
        let ma: Vec<Vec<f64>> = row["ma"].as_array().unwrap().iter().map(f64s).collect();
        let mut published_vector = ar.clone();
        published_vector.extend(ma.iter().flatten());
        // Up to sign: the printed models do not share one sign convention.
        let got = angle_up_to_sign(&published_vector, &reference[s]);
        let band = Band::of(draws.iter().map(|d| angle_up_to_sign(&d[s].1, &reference[s])).collect());
        let (v, evidence) = angle_verdict(got, &band, published_vector.len(), AngleRange::UpToSign);
        r.check(
            &format!(
                "Table 5-8: ARMA coefficients of sensor {} (AR and MA, 36 numbers)",
                row["sensor"].as_str().unwrap()
            ),
            &format!("angle to the population model {got:.2e} rad"),
            &format!("angles of the seeded ensembles' models: {}", band.show()),
            "<= the 99 % point",
            v,
            &evidence,
        );
    }
    let mut note = String::from("| sensor | published metric | band | percentile |\n|---|---|---|---|\n");
    for (s, row) in rows.iter().enumerate() {
        let metric = row["metric"].as_f64().unwrap();
        let values: Vec<f64> = draws.iter().map(|d| d[s].0).collect();
        let band = Band::of(values.clone());
        let pct = percentile(values.into_iter(), metric);
        r.check(
            &format!("Table 5-8: robust ARMA metric of sensor {} (p = 5)", row["sensor"].as_str().unwrap()),
            &format!("{metric:.3e}"),
            &format!("{}; published at {pct} (NL = {NL_DESIGN}, {} ensembles)", band.show(), draws.len()),
            "inside the 1-99 % band",
            Verdict::of(band.contains(metric)),
            "",
        );
        let _ = writeln!(note, "| {} | {metric:.3e} | {} | {pct} |", row["sensor"].as_str().unwrap(), band.show());
    }
    let _ = write!(
        note,
        "\nEach model: the smallest-eigenvalue eigenvector of the null-space C₀ of the single-output subsystem (A, B, \
         C_i, D_i) with a window of p + 1 = 6 samples of y_i and of the five controls; the band is over {} seeded \
         ensembles of NL = {NL_DESIGN} (Fig. C-2's size; the report does not say which ensemble it used).",
        draws.len()
    );
    r.note(&note);
}
