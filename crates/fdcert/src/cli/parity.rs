//! `fdcert parity design SPEC` and `fdcert parity evaluate SPEC`: seed 003's
//! programs DESIGN (robust parity checks from an uncertain model) and PARCEV
//! (their pairwise separability of sensor-bias hypotheses).

use super::CliError;
use super::Session;
use super::spec_parts::{
    Built, CheckSpec, EnsembleSpec, MatricesSpec, ModelSpec, NoiseSpec, SpecArgs, add_table_json, build, given_checks,
    input, matrices, out_dir, print_json, print_tables, rows_of, write_table_csv,
};
use crate::figure::write_csv;
use fdcert_linsys::StateSpace;
use fdcert_parity::{
    CheckMethod, Design, DesignOptions, Ensemble, GramMethod, Noise, OutputWeighting, ParityError, design, evaluate,
};
use serde::Deserialize;
use serde_json::json;
use std::path::Path;

/// `fdcert parity …`.
#[derive(Debug, clap::Subcommand)]
pub enum ParityCommand {
    /// Program DESIGN: robust parity checks (robust residual or robust
    /// detection, null-space or ACF C₀) with their S/N ratios.
    #[command(after_long_help = super::schema::PARITY)]
    Design(SpecArgs),
    /// Program PARCEV: Bhattacharyya distances, correlations and error bounds
    /// between no failure and a ± bias of each sensor.
    #[command(after_long_help = super::schema::PARITY)]
    Evaluate(SpecArgs),
}

/// DESIGN's method settings.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignSpec {
    max_order: usize,
    #[serde(default = "yes")]
    all_orders: bool,
    checks: usize,
    /// "null-space" or "acf".
    #[serde(default = "null_space")]
    gram: String,
    /// "robust-detection", "robust-residual", "minimum-entropy" or "frequency-sampled".
    method: String,
    /// Frequency-sampled only: N (p + 1 when absent).
    points: Option<usize>,
    bias_sizes: Vec<f64>,
    /// W(z) on the outputs, {a, b, c, d} at the model's sample time.
    weighting: Option<MatricesSpec>,
}

fn yes() -> bool {
    true
}
fn null_space() -> String {
    "null-space".into()
}

/// The spec of both subcommands.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParitySpec {
    #[serde(default)]
    title: String,
    model: ModelSpec,
    ensemble: EnsembleSpec,
    noise: NoiseSpec,
    design: DesignSpec,
    /// For `evaluate`: the checks to evaluate; DESIGN's result when absent.
    #[serde(default)]
    checks: Vec<CheckSpec>,
}

struct Setup {
    ensemble: Ensemble,
    options: DesignOptions,
    ensemble_json: serde_json::Value,
}

fn setup(path: &Path, spec: &ParitySpec) -> Result<Setup, CliError> {
    let bad = |e: ParityError| input(path, e);
    let Built { nominal, ensemble, json: ensemble_json } = build(path, &spec.model, &spec.ensemble)?;
    let gram = match spec.design.gram.as_str() {
        "null-space" => GramMethod::NullSpace,
        "acf" => GramMethod::Acf,
        other => return Err(input(path, format!("design.gram = {other:?}: must be \"null-space\" or \"acf\""))),
    };
    let method = match spec.design.method.as_str() {
        "robust-detection" => CheckMethod::RobustDetection,
        "robust-residual" => CheckMethod::RobustResidual,
        "minimum-entropy" => CheckMethod::MinimumEntropy,
        "frequency-sampled" => CheckMethod::FrequencySampled { points: spec.design.points },
        other => {
            return Err(input(
                path,
                format!(
                    "design.method = {other:?}: must be \"robust-detection\", \"robust-residual\", \
                     \"minimum-entropy\" or \"frequency-sampled\""
                ),
            ));
        }
    };
    if let (Some(n), false) = (spec.design.points, matches!(method, CheckMethod::FrequencySampled { .. })) {
        return Err(input(path, format!("design.points = {n}: only for method = \"frequency-sampled\"")));
    }
    let weighting = match &spec.design.weighting {
        None => None,
        Some(w) => Some(weighting_of(&nominal, w).map_err(|e| input(path, e))?),
    };
    let options = DesignOptions {
        max_order: spec.design.max_order,
        all_orders: spec.design.all_orders,
        checks: spec.design.checks,
        gram,
        method,
        noise: Noise::diagonal(&spec.noise.q, &spec.noise.r).map_err(bad)?,
        bias_sizes: spec.design.bias_sizes.clone(),
        weighting,
    };
    Ok(Setup { ensemble, options, ensemble_json })
}

/// `design.weighting`: W(z) at the model's sample time, its errors named by key.
fn weighting_of(nominal: &StateSpace, w: &MatricesSpec) -> Result<OutputWeighting, String> {
    let names = ["design.weighting.a", "design.weighting.b", "design.weighting.c", "design.weighting.d"];
    let filter = matrices(nominal, w, names).map_err(|e| format!("design.weighting: {e}"))?;
    OutputWeighting::new(filter).map_err(|e| format!("design.weighting: {e}"))
}

/// Runs `fdcert parity …`.
pub(crate) fn run(session: &Session, cmd: &ParityCommand) -> Result<(), CliError> {
    match cmd {
        ParityCommand::Design(a) => run_design(session, a),
        ParityCommand::Evaluate(a) => run_evaluate(session, a),
    }
}

fn load(session: &Session, a: &SpecArgs) -> Result<(ParitySpec, Setup), CliError> {
    let spec: ParitySpec = session.load_spec(&a.spec).map_err(|e| CliError::Input(e.to_string()))?;
    let setup = setup(&a.spec, &spec)?;
    Ok((spec, setup))
}

fn run_design(session: &Session, a: &SpecArgs) -> Result<(), CliError> {
    let (spec, setup) = load(session, a)?;
    let result = design(&setup.ensemble, &setup.options).map_err(|e| input(&a.spec, e))?;
    if let Some(dir) = &a.out {
        write_design_csv(session, dir, &result)?;
    }
    if a.json {
        let mut doc = json!({
            "title": spec.title,
            "ensemble": setup.ensemble_json,
            "orders": result.orders.iter().map(|o| json!({"order": o.order, "trace": o.trace, "eigenvalues": o.eigenvalues})).collect::<Vec<_>>(),
            "checks": result.checks.iter().map(|c| json!({
                "order": c.check.window.order,
                "metric": c.check.metric,
                "coefficients": c.check.coefficients,
                "residual_std": c.residual_std,
                "sensitivities": c.sensitivities,
                "signal_to_noise": c.signal_to_noise,
            })).collect::<Vec<_>>(),
        });
        if let Some(w) = &setup.options.weighting {
            doc["weighting"] = json!({"states": w.filter().n_states(), "dc_gain": rows_of(w.dc_gain())});
        }
        // Only the minimum-entropy method has a descent to report (no null in the document).
        if let Some(e) = &result.entropy {
            doc["entropy"] = json!({
                "average_entropy": e.entropy,
                "gaussian_sum_start": e.start_entropy,
                "iterations": e.iterations,
                "gradient_norm": e.gradient_norm,
            });
        }
        return print_json(session, &doc);
    }
    if !spec.title.is_empty() {
        println!("{}", spec.title);
    }
    for o in &result.orders {
        println!(
            "order p = {}: tr C0 = {:.4e}, eigenvalues of C0 in [{:.3e}, {:.3e}]",
            o.order,
            o.trace,
            o.eigenvalues.first().copied().unwrap_or(f64::NAN),
            o.eigenvalues.last().copied().unwrap_or(f64::NAN)
        );
    }
    if let Some(e) = &result.entropy {
        println!(
            "minimum average entropy {:.6} (the Gaussian-sum start, the robust residual checks: {:.6}), \
             {} descent steps, Riemannian gradient norm {:.1e}",
            e.entropy, e.start_entropy, e.iterations, e.gradient_norm
        );
    }
    let signals = match &setup.options.weighting {
        Some(w) => {
            println!(
                "the checks act on ŷ = W(z) y and u (design.weighting, {} states); S/N takes a bias through W(1)",
                w.filter().n_states()
            );
            "ŷ"
        }
        None => "y",
    };
    println!(
        "{:>3} {:>2} {:>10} {:>10}  coefficients [{signals}(k-p)..{signals}(k), u(k-p)..u(k)] / S/N per sensor",
        "#", "p", "metric", "resid std"
    );
    for (i, c) in result.checks.iter().enumerate() {
        let coeffs: Vec<String> = c.check.coefficients.iter().map(|x| format!("{x:.4}")).collect();
        let snr: Vec<String> = c.signal_to_noise.iter().map(|x| format!("{x:.3}")).collect();
        println!(
            "{:>3} {:>2} {:>10.3e} {:>10.3e}  {}",
            i + 1,
            c.check.window.order,
            c.check.metric,
            c.residual_std,
            coeffs.join(" ")
        );
        println!("{:>29}S/N {}", "", snr.join(" "));
    }
    Ok(())
}

fn write_design_csv(session: &Session, dir: &Path, result: &Design) -> Result<(), CliError> {
    out_dir(dir)?;
    let width = result.checks.iter().map(|c| c.check.coefficients.len()).max().unwrap_or(0);
    let sensors = result.checks.first().map_or(0, |c| c.signal_to_noise.len());
    let mut header = vec!["check".to_string(), "order".into(), "metric".into(), "residual_std".into()];
    header.extend((0..sensors).map(|j| format!("snr_{}", j + 1)));
    header.extend((0..width).map(|i| format!("w_{i}")));
    let rows: Vec<Vec<f64>> = result
        .checks
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let mut row = vec![(i + 1) as f64, c.check.window.order as f64, c.check.metric, c.residual_std];
            row.extend(&c.signal_to_noise);
            row.extend(&c.check.coefficients);
            row.resize(4 + sensors + width, f64::NAN);
            row
        })
        .collect();
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    session.wrote([write_csv(&dir.join("design.csv"), &header, &rows).map_err(|e| CliError::Input(e.to_string()))?]);
    Ok(())
}

fn run_evaluate(session: &Session, a: &SpecArgs) -> Result<(), CliError> {
    let (spec, setup) = load(session, a)?;
    if setup.options.weighting.is_some() {
        return Err(input(
            &a.spec,
            "design.weighting applies to `parity design` only: PARCEV evaluates checks on the measured outputs",
        ));
    }
    let checks = if spec.checks.is_empty() {
        design(&setup.ensemble, &setup.options)
            .map_err(|e| input(&a.spec, e))?
            .checks
            .into_iter()
            .map(|c| c.check)
            .collect()
    } else {
        given_checks(&a.spec, &spec.checks, &setup.ensemble)?
    };
    let table = evaluate(&checks, &setup.ensemble, &setup.options.noise, &setup.options.bias_sizes)
        .map_err(|e| input(&a.spec, e))?;
    if let Some(dir) = &a.out {
        write_table_csv(session, dir, &table)?;
    }
    if a.json {
        let mut doc = json!({"title": spec.title, "ensemble": setup.ensemble_json, "checks": checks.len()});
        add_table_json(&mut doc, &table);
        return print_json(session, &doc);
    }
    if !spec.title.is_empty() {
        println!("{}", spec.title);
    }
    println!("{} checks; hypotheses: 0 = no failure, ±j = ± design bias of sensor j", checks.len());
    print_tables("", &table);
    Ok(())
}
