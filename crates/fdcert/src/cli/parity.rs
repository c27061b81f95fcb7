//! `fdcert parity design SPEC` and `fdcert parity evaluate SPEC`: seed 003's
//! programs DESIGN (robust parity checks from an uncertain model) and PARCEV
//! (their pairwise separability of sensor-bias hypotheses).

use super::CliError;
use crate::examples::f100::F100Model;
use crate::figure::write_csv;
use crate::spec::{StateSpaceSpec, load};
use fdcert_linsys::faer::{Mat, MatRef};
use fdcert_linsys::{StateSpace, mat_from_rows};
use fdcert_parity::{
    CheckMethod, Design, DesignOptions, Ensemble, GramMethod, Noise, ParityCheck, ParityError, Perturbation,
    SeparabilityTable, Window, design, evaluate,
};
use serde::Deserialize;
use serde_json::json;
use std::path::{Path, PathBuf};

/// `fdcert parity …`.
#[derive(Debug, clap::Subcommand)]
pub enum ParityCommand {
    /// Program DESIGN: robust parity checks (robust residual or robust
    /// detection, null-space or ACF C₀) with their S/N ratios.
    Design(ParityArgs),
    /// Program PARCEV: Bhattacharyya distances, correlations and error bounds
    /// between no failure and a ± bias of each sensor.
    Evaluate(ParityArgs),
}

/// Arguments of both subcommands.
#[derive(Debug, clap::Args)]
pub struct ParityArgs {
    /// The spec file (TOML, or JSON with a .json extension); see examples/f100_design.toml.
    spec: PathBuf,
    /// Print a JSON document instead of tables.
    #[arg(long)]
    json: bool,
    /// Write the results as CSV into this directory.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// The element standard deviations of eq. (C-2), rows.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct UncertaintySpec {
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
    c: Vec<Vec<f64>>,
    d: Vec<Vec<f64>>,
}

/// The nominal model.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum ModelSpec {
    /// Seed 003 Table 4-1 with its element standard deviations.
    F100,
    /// A user model x⁺ = A x + B u, y = C x + D u with optional element standard deviations.
    Lti {
        system: StateSpaceSpec,
        #[serde(default)]
        uncertainty: Option<UncertaintySpec>,
    },
}

/// One model of a given ensemble (same sample time as the nominal one).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MatricesSpec {
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
    c: Vec<Vec<f64>>,
    d: Vec<Vec<f64>>,
}

/// Where the L models come from.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum EnsembleSpec {
    /// Drawn by eq. (C-2) from the model's uncertainty (DESIGN's NL, SEED0, TRUE_MODEL).
    Perturbed {
        size: usize,
        seed: u64,
        #[serde(default)]
        true_model: bool,
    },
    /// The nominal model alone (no uncertainty).
    Nominal,
    /// Explicit models and prior probabilities.
    Given { models: Vec<MatricesSpec>, weights: Vec<f64> },
}

/// Q and R diagonals (eqs. (C-1c)-(C-1d)).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct NoiseSpec {
    q: Vec<f64>,
    r: Vec<f64>,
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
    /// "robust-detection" or "robust-residual".
    method: String,
    bias_sizes: Vec<f64>,
}

fn yes() -> bool {
    true
}
fn null_space() -> String {
    "null-space".into()
}

/// A parity check given explicitly (PARCEV's input: DESIGN's primary output).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckSpec {
    order: usize,
    coefficients: Vec<f64>,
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

fn input(path: &Path, e: impl std::fmt::Display) -> CliError {
    CliError::Input(format!("{}: {e}", path.display()))
}

fn matrices(sys: &StateSpace, m: &MatricesSpec) -> Result<StateSpace, CliError> {
    let build = || -> Result<StateSpace, fdcert_linsys::LinsysError> {
        let (a, b, c, d) = (
            mat_from_rows("ensemble.models.a", &m.a)?,
            mat_from_rows("ensemble.models.b", &m.b)?,
            mat_from_rows("ensemble.models.c", &m.c)?,
            mat_from_rows("ensemble.models.d", &m.d)?,
        );
        StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), sys.dt())
    };
    build().map_err(|e| CliError::Input(e.to_string()))
}

struct Setup {
    ensemble: Ensemble,
    options: DesignOptions,
    ensemble_json: serde_json::Value,
}

fn setup(path: &Path, spec: &ParitySpec) -> Result<Setup, CliError> {
    let bad = |e: ParityError| input(path, e);
    let (nominal, perturbation) = match &spec.model {
        ModelSpec::F100 => {
            let m = F100Model::table_4_1();
            (m.system().map_err(|e| input(path, e))?, Some(m.perturbation().map_err(bad)?))
        }
        ModelSpec::Lti { system, uncertainty } => {
            let sys = system.build().map_err(|e| input(path, e))?;
            let pert = match uncertainty {
                None => None,
                Some(u) => {
                    let m = |what, rows| mat_from_rows(what, rows).map_err(|e| input(path, e));
                    let (a, b, c, d) = (
                        m("model.uncertainty.a", &u.a)?,
                        m("model.uncertainty.b", &u.b)?,
                        m("model.uncertainty.c", &u.c)?,
                        m("model.uncertainty.d", &u.d)?,
                    );
                    Some(Perturbation::new(&sys, a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref()).map_err(bad)?)
                }
            };
            (sys, pert)
        }
    };
    let (ensemble, ensemble_json) = match &spec.ensemble {
        EnsembleSpec::Perturbed { size, seed, true_model } => {
            let pert = perturbation.ok_or_else(|| {
                input(path, "ensemble.kind = \"perturbed\" needs model.uncertainty (element standard deviations)")
            })?;
            (
                Ensemble::perturbed(&nominal, &pert, *size, *seed, *true_model).map_err(bad)?,
                json!({"kind": "perturbed", "size": size, "seed": seed, "true_model": true_model, "generator": "ChaCha20"}),
            )
        }
        EnsembleSpec::Nominal => (Ensemble::uniform(vec![nominal.clone()]).map_err(bad)?, json!({"kind": "nominal"})),
        EnsembleSpec::Given { models, weights } => {
            let models = models.iter().map(|m| matrices(&nominal, m)).collect::<Result<Vec<_>, _>>()?;
            let n = models.len();
            (Ensemble::new(models, weights.clone()).map_err(bad)?, json!({"kind": "given", "size": n}))
        }
    };
    let gram = match spec.design.gram.as_str() {
        "null-space" => GramMethod::NullSpace,
        "acf" => GramMethod::Acf,
        other => return Err(input(path, format!("design.gram = {other:?}: must be \"null-space\" or \"acf\""))),
    };
    let method = match spec.design.method.as_str() {
        "robust-detection" => CheckMethod::RobustDetection,
        "robust-residual" => CheckMethod::RobustResidual,
        other => {
            return Err(input(
                path,
                format!("design.method = {other:?}: must be \"robust-detection\" or \"robust-residual\""),
            ));
        }
    };
    let options = DesignOptions {
        max_order: spec.design.max_order,
        all_orders: spec.design.all_orders,
        checks: spec.design.checks,
        gram,
        method,
        noise: Noise::diagonal(&spec.noise.q, &spec.noise.r).map_err(bad)?,
        bias_sizes: spec.design.bias_sizes.clone(),
    };
    Ok(Setup { ensemble, options, ensemble_json })
}

/// Runs `fdcert parity …`.
pub fn run(cmd: &ParityCommand) -> Result<(), CliError> {
    match cmd {
        ParityCommand::Design(a) => run_design(a),
        ParityCommand::Evaluate(a) => run_evaluate(a),
    }
}

fn load_spec(a: &ParityArgs) -> Result<(ParitySpec, Setup), CliError> {
    let spec: ParitySpec = load(&a.spec).map_err(|e| CliError::Input(e.to_string()))?;
    let setup = setup(&a.spec, &spec)?;
    Ok((spec, setup))
}

fn print_json(doc: &serde_json::Value) -> Result<(), CliError> {
    println!("{}", serde_json::to_string_pretty(doc).map_err(|e| CliError::Internal(e.to_string()))?);
    Ok(())
}

fn rows_of(m: MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

fn out_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::Input(format!("cannot create {}: {e}", dir.display())))
}

fn run_design(a: &ParityArgs) -> Result<(), CliError> {
    let (spec, setup) = load_spec(a)?;
    let result = design(&setup.ensemble, &setup.options).map_err(|e| input(&a.spec, e))?;
    if let Some(dir) = &a.out {
        write_design_csv(dir, &result)?;
    }
    if a.json {
        return print_json(&json!({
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
        }));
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
    println!(
        "{:>3} {:>2} {:>10} {:>10}  coefficients [y(k-p)..y(k), u(k-p)..u(k)] / S/N per sensor",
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

fn write_design_csv(dir: &Path, result: &Design) -> Result<(), CliError> {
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
    write_csv(&dir.join("design.csv"), &header, &rows).map_err(|e| CliError::Input(e.to_string()))
}

fn given_checks(path: &Path, spec: &ParitySpec, ensemble: &Ensemble) -> Result<Vec<ParityCheck>, CliError> {
    let (_, nc, no) = ensemble.dims();
    spec.checks
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let window = Window::new(c.order, no, nc);
            if c.coefficients.len() != window.len() {
                return Err(input(
                    path,
                    format!(
                        "checks[{i}].coefficients: {} values, but a check of order {} over {no} sensors and {nc} controls has {}",
                        c.coefficients.len(),
                        c.order,
                        window.len()
                    ),
                ));
            }
            Ok(ParityCheck { window, coefficients: c.coefficients.clone(), metric: f64::NAN })
        })
        .collect()
}

fn run_evaluate(a: &ParityArgs) -> Result<(), CliError> {
    let (spec, setup) = load_spec(a)?;
    let checks = if spec.checks.is_empty() {
        design(&setup.ensemble, &setup.options)
            .map_err(|e| input(&a.spec, e))?
            .checks
            .into_iter()
            .map(|c| c.check)
            .collect()
    } else {
        given_checks(&a.spec, &spec, &setup.ensemble)?
    };
    let table = evaluate(&checks, &setup.ensemble, &setup.options.noise, &setup.options.bias_sizes)
        .map_err(|e| input(&a.spec, e))?;
    if let Some(dir) = &a.out {
        write_table_csv(dir, &table)?;
    }
    if a.json {
        return print_json(&json!({
            "title": spec.title,
            "ensemble": setup.ensemble_json,
            "checks": checks.len(),
            "hypotheses": table.hypotheses,
            "means": table.densities.iter().map(|g| g.mean().to_vec()).collect::<Vec<_>>(),
            "covariance": rows_of(table.densities[0].covariance()),
            "bhattacharyya": rows_of(table.distance.as_ref()),
            "correlation": rows_of(table.correlation.as_ref()),
            "lower_bound": rows_of(table.lower_bound.as_ref()),
            "upper_bound": rows_of(table.upper_bound.as_ref()),
        }));
    }
    if !spec.title.is_empty() {
        println!("{}", spec.title);
    }
    println!("{} checks; hypotheses: 0 = no failure, ±j = ± design bias of sensor j", checks.len());
    print_lower("Bhattacharyya distance B_ij (eq. C-15a)", &table, &table.distance);
    print_lower("error probability upper bound ρ/2 (eq. C-15d)", &table, &table.upper_bound);
    print_lower("error probability lower bound ½(1 − √(1 − ρ²)) (eq. C-15c)", &table, &table.lower_bound);
    Ok(())
}

fn label(h: i32) -> String {
    if h == 0 { "0".into() } else { format!("{h:+}") }
}

fn print_lower(title: &str, table: &SeparabilityTable, m: &Mat<f64>) {
    println!("\n{title}");
    print!("{:>5}", "");
    for &h in &table.hypotheses[..table.hypotheses.len() - 1] {
        print!(" {:>10}", label(h));
    }
    println!();
    for (i, &h) in table.hypotheses.iter().enumerate().skip(1) {
        print!("{:>5}", label(h));
        for j in 0..i {
            print!(" {:>10.3e}", m[(i, j)]);
        }
        println!();
    }
}

fn write_table_csv(dir: &Path, table: &SeparabilityTable) -> Result<(), CliError> {
    out_dir(dir)?;
    let labels: Vec<String> = table.hypotheses.iter().map(|&h| format!("h{}", label(h))).collect();
    let mut header = vec!["hypothesis"];
    header.extend(labels.iter().map(String::as_str));
    for (stem, m) in [
        ("bhattacharyya", &table.distance),
        ("correlation", &table.correlation),
        ("lower_bound", &table.lower_bound),
        ("upper_bound", &table.upper_bound),
    ] {
        let rows: Vec<Vec<f64>> = table
            .hypotheses
            .iter()
            .enumerate()
            .map(|(i, &h)| std::iter::once(f64::from(h)).chain((0..m.ncols()).map(|j| m[(i, j)])).collect())
            .collect();
        write_csv(&dir.join(format!("{stem}.csv")), &header, &rows).map_err(|e| CliError::Input(e.to_string()))?;
    }
    Ok(())
}
