//! `fdcert kf evaluate SPEC`: seed 003's program KFRES — the separability of
//! sensor-bias hypotheses in the residuals of a nominal Kalman filter under
//! model error, sensor noise and (optionally) base-point errors.

use super::Session;
use super::spec_parts::{
    EnsembleSpec, ModelSpec, NoiseSpec, SpecArgs, add_table_json, build, input, print_json, print_tables, rows_of,
    write_table_csv,
};
use super::{CliError, fixed};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::mat_from_rows;
use fdcert_parity::{
    BasePointEquations, BasePointError, KalmanFilter, Noise, ParityError, kalman_separability_observed,
    wssr_separability,
};
use serde::Deserialize;
use serde_json::json;

/// `fdcert kf …`.
#[derive(Debug, clap::Subcommand)]
pub enum KfCommand {
    /// Program KFRES: Bhattacharyya distances, correlations and error bounds
    /// between no failure and a ± bias of each sensor in the KF residuals.
    #[command(after_long_help = super::schema::KF)]
    Evaluate(SpecArgs),
}

/// The filter: a given measurement-update gain, or one designed by Riccati.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FilterSpec {
    /// K (NS × NO), rows.
    #[serde(default)]
    gain: Option<Vec<Vec<f64>>>,
    /// Design: process noise through these columns of B (0-based) with these
    /// variances; the sensor noise is `noise.r`.
    #[serde(default)]
    process_inputs: Option<Vec<usize>>,
    #[serde(default)]
    process_variances: Option<Vec<f64>>,
}

/// Base-point errors (eqs. (C-17), (5-32)-(5-35)).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BasePointSpec {
    /// PER_ERR, percent.
    percent: f64,
    /// KF_SEED.
    seed: u64,
    /// "main-body" (eqs. (5-34)-(5-35), default) or "kfres" (eqs. (C-18)-(C-21) as printed).
    #[serde(default = "main_body")]
    equations: String,
    /// Scaled base points XB, UB, YB.
    x: Vec<f64>,
    u: Vec<f64>,
    y: Vec<f64>,
}

fn main_body() -> String {
    "main-body".into()
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct KfSpec {
    #[serde(default)]
    title: String,
    model: ModelSpec,
    ensemble: EnsembleSpec,
    noise: NoiseSpec,
    filter: FilterSpec,
    /// BFM: design bias size per sensor (scaled).
    bias_sizes: Vec<f64>,
    #[serde(default)]
    base_points: Option<BasePointSpec>,
    /// N of the WSSR statistic Σ_{j<N} vᵀ W⁻¹ v (eq. (5-36)); 3 as in the
    /// algorithm Sec. 5.2.4 evaluates (5 residuals × 3 samples).
    #[serde(default = "wssr_window")]
    wssr_window: usize,
}

fn wssr_window() -> usize {
    3
}

/// Runs `fdcert kf …`.
pub(crate) fn run(session: &Session, cmd: &KfCommand) -> Result<(), CliError> {
    match cmd {
        KfCommand::Evaluate(a) => run_evaluate(session, a),
    }
}

fn run_evaluate(session: &Session, a: &SpecArgs) -> Result<(), CliError> {
    let path = &a.spec;
    let spec: KfSpec = session.load_spec(path).map_err(|e| CliError::Input(e.to_string()))?;
    let bad = |e: ParityError| input(path, e);
    let built = build(path, &spec.model, &spec.ensemble)?;
    let noise = Noise::diagonal(&spec.noise.q, &spec.noise.r).map_err(bad)?;
    let filter = match (&spec.filter.gain, &spec.filter.process_inputs, &spec.filter.process_variances) {
        (Some(rows), None, None) => {
            let k = mat_from_rows("filter.gain", rows).map_err(|e| input(path, e))?;
            KalmanFilter::new(&built.nominal, k.as_ref()).map_err(bad)?
        }
        (None, Some(cols), Some(vars)) => {
            if cols.len() != vars.len() {
                return Err(input(
                    path,
                    format!("filter.process_variances: {} values for {} process inputs", vars.len(), cols.len()),
                ));
            }
            let b = built.nominal.b();
            if let Some(&c) = cols.iter().find(|&&c| c >= b.ncols()) {
                return Err(input(
                    path,
                    format!("filter.process_inputs: column {c} of B does not exist (B has {})", b.ncols()),
                ));
            }
            let g = Mat::from_fn(b.nrows(), cols.len(), |i, j| b[(i, cols[j])]);
            let q = Mat::from_fn(cols.len(), cols.len(), |i, j| if i == j { vars[i] } else { 0.0 });
            KalmanFilter::design(&built.nominal, g.as_ref(), q.as_ref(), noise.r()).map_err(bad)?.0
        }
        _ => return Err(input(path, "filter: give either `gain`, or `process_inputs` with `process_variances`")),
    };
    let errors = match &spec.base_points {
        None => None,
        Some(bp) => {
            let eq = match bp.equations.as_str() {
                "main-body" => BasePointEquations::MainBody,
                "kfres" => BasePointEquations::Kfres,
                other => {
                    return Err(input(
                        path,
                        format!("base_points.equations = {other:?}: must be \"main-body\" or \"kfres\""),
                    ));
                }
            };
            let n = built.ensemble.models().len();
            Some((BasePointError::draw(&bp.x, &bp.u, &bp.y, bp.percent, n, bp.seed).map_err(bad)?, eq))
        }
    };
    // Per truth model: the steady state of the augmented system (n = truth + filter states, t sensors),
    // then the WSSR's N lag covariances (held) and every hypothesis's moments over them.
    let models = built.ensemble.models().len() as f64;
    let (n, t) = ((2 * built.nominal.n_states()) as f64, built.nominal.n_outputs() as f64);
    let (window, hypotheses) = (spec.wssr_window as f64, 2.0 * t + 1.0);
    session.check(
        "the WSSR window",
        models * (30.0 * n.powi(3) + window * (2.0 * t * n * n + hypotheses * 4.0 * t.powi(3))),
        window * (8.0 * t * t + 64.0),
    )?;
    let bar = session.progress("truth models", built.ensemble.models().len() as u64, a.json);
    let report = |done: usize, total: usize| bar.set(done as u64, total as u64);
    let table = kalman_separability_observed(
        &filter,
        &built.ensemble,
        &noise,
        &spec.bias_sizes,
        errors.as_ref().map(|(e, eq)| (e.as_slice(), *eq)),
        Some(&report),
    )
    .map_err(bad)?;
    drop(bar);
    let bar = session.progress("truth models (WSSR)", built.ensemble.models().len() as u64, a.json);
    let report = |done: usize, total: usize| bar.set(done as u64, total as u64);
    let wssr = wssr_separability(
        &filter,
        &built.ensemble,
        &noise,
        &spec.bias_sizes,
        errors.as_ref().map(|(e, eq)| (e.as_slice(), *eq)),
        spec.wssr_window,
        Some(&report),
    )
    .map_err(bad)?;
    drop(bar);
    let eig = filter.continuous_eigenvalues().map_err(bad)?;
    if let Some(dir) = &a.out {
        write_table_csv(session, dir, &table)?;
        write_table_csv(session, &dir.join("wssr"), &wssr)?;
    }
    if a.json {
        let mut doc = json!({
            "title": spec.title,
            "ensemble": built.json,
            "gain": rows_of(filter.gain()),
            "continuous_eigenvalues": eig.iter().map(|(re, im)| json!([re, im])).collect::<Vec<_>>(),
        });
        add_table_json(&mut doc, &table);
        let mut statistic = json!({ "window": spec.wssr_window });
        add_table_json(&mut statistic, &wssr);
        doc["wssr"] = statistic;
        return print_json(session, &doc);
    }
    if !spec.title.is_empty() {
        println!("{}", spec.title);
    }
    println!(
        "{} truth models{}",
        built.ensemble.models().len(),
        match built.json.get("skipped_unstable") {
            Some(n) => format!(" ({n} unstable models skipped)"),
            None => String::new(),
        }
    );
    println!(
        "equivalent continuous eigenvalues of A(I − K C), (λ − 1)/Δt: {}",
        eig.iter()
            .map(|&(re, im)| if im.abs() > 0.0 {
                format!("{}{}{}i", fixed(re, 3), if im > 0.0 { "+" } else { "" }, fixed(im, 3))
            } else {
                fixed(re, 3)
            })
            .collect::<Vec<_>>()
            .join(", ")
    );
    print_tables(" of the KF residuals", &table);
    println!(
        "\nthe WSSR statistic d = Σ_(j<{n}) vᵀ W⁻¹ v (eq. (5-36)), W the nominal residual covariance, taken as \
         Gaussian with the corrected moments of eqs. (5-37)-(5-38):",
        n = spec.wssr_window
    );
    print_tables(&format!(" of the WSSR over {} samples", spec.wssr_window), &wssr);
    Ok(())
}
