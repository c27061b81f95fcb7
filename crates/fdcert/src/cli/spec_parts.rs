//! The pieces of spec files shared by `parity`, `kf` and `simulate`: the
//! nominal model with its element uncertainty, the ensemble, the noise, given
//! parity checks; and the output helpers for JSON, CSV and pairwise tables.

use super::CliError;
use super::Session;
use crate::examples::f100::F100Model;
use crate::figure::write_csv;
use crate::spec::StateSpaceSpec;
use fdcert_linsys::faer::{Mat, MatRef};
use fdcert_linsys::{StateSpace, mat_from_rows};
use fdcert_parity::{Ensemble, ParityCheck, ParityError, Perturbation, SeparabilityTable, Window};
use serde::Deserialize;
use serde_json::json;
use std::path::Path;

/// The arguments of every spec-driven command.
#[derive(Debug, clap::Args)]
pub(super) struct SpecArgs {
    /// The spec file (TOML, or JSON with a .json extension); see the examples/ folder.
    pub(super) spec: std::path::PathBuf,
    /// Print a JSON document instead of tables.
    #[arg(long)]
    pub(super) json: bool,
    /// Write the results as CSV into this directory.
    #[arg(long, value_name = "DIR")]
    pub(super) out: Option<std::path::PathBuf>,
}

/// The nominal model.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub(super) enum ModelSpec {
    /// The F-100 engine of Weiss et al. 1985, Table 4-1, with its element standard deviations.
    F100,
    /// A user model x⁺ = A x + B u, y = C x + D u with optional element standard deviations.
    Lti {
        system: Box<StateSpaceSpec>,
        #[serde(default)]
        uncertainty: Option<MatricesSpec>,
    },
}

/// Four matrices A, B, C, D as rows: a model of a given ensemble (same sample
/// time as the nominal one), or the element standard deviations of eq. (C-2).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MatricesSpec {
    pub(super) a: Vec<Vec<f64>>,
    pub(super) b: Vec<Vec<f64>>,
    pub(super) c: Vec<Vec<f64>>,
    pub(super) d: Vec<Vec<f64>>,
}

/// Where the L models come from.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub(super) enum EnsembleSpec {
    /// Drawn by eq. (C-2) from the model's uncertainty (DESIGN's NL, SEED0, TRUE_MODEL).
    Perturbed {
        size: usize,
        seed: u64,
        #[serde(default)]
        true_model: bool,
        /// Drop (and count) models that are not Schur stable instead of stopping.
        #[serde(default)]
        skip_unstable: bool,
    },
    /// The nominal model alone (no uncertainty).
    Nominal,
    /// Explicit models and prior probabilities.
    Given {
        models: Vec<MatricesSpec>,
        weights: Vec<f64>,
        #[serde(default)]
        skip_unstable: bool,
    },
}

/// The nominal model of `[model]` and its element uncertainty, if any.
pub(super) fn model_of(path: &Path, model: &ModelSpec) -> Result<(StateSpace, Option<Perturbation>), CliError> {
    let bad = |e: ParityError| input(path, e);
    Ok(match model {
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
    })
}

/// The nominal model, the ensemble the spec asks for, and its JSON description.
pub(super) struct Built {
    pub(super) nominal: StateSpace,
    pub(super) ensemble: Ensemble,
    pub(super) json: serde_json::Value,
}

/// `[model]` and `[ensemble]` of a spec.  With `ensemble.skip_unstable`,
/// models whose A is not Schur stable are dropped and counted in the JSON
/// (`skipped_unstable`); without it they stop the analysis with an error.
pub(super) fn build(path: &Path, model: &ModelSpec, ensemble: &EnsembleSpec) -> Result<Built, CliError> {
    let bad = |e: ParityError| input(path, e);
    let (nominal, perturbation) = model_of(path, model)?;
    let (ensemble_built, ensemble_json) = match ensemble {
        EnsembleSpec::Perturbed { size, seed, true_model, .. } => {
            let pert = perturbation.ok_or_else(|| {
                input(path, "ensemble.kind = \"perturbed\" needs model.uncertainty (element standard deviations)")
            })?;
            (
                Ensemble::perturbed(&nominal, &pert, *size, *seed, *true_model).map_err(bad)?,
                json!({"kind": "perturbed", "size": size, "seed": seed, "true_model": true_model, "generator": "ChaCha20"}),
            )
        }
        EnsembleSpec::Nominal => (Ensemble::uniform(vec![nominal.clone()]).map_err(bad)?, json!({"kind": "nominal"})),
        EnsembleSpec::Given { models, weights, .. } => {
            let names = ["ensemble.models.a", "ensemble.models.b", "ensemble.models.c", "ensemble.models.d"];
            let models = models
                .iter()
                .map(|m| matrices(&nominal, m, names).map_err(|e| CliError::Input(e.to_string())))
                .collect::<Result<Vec<_>, _>>()?;
            let n = models.len();
            (Ensemble::new(models, weights.clone()).map_err(bad)?, json!({"kind": "given", "size": n}))
        }
    };
    let (ensemble, json) = if ensemble_spec_skips(ensemble) {
        let (stable, skipped) = ensemble_built.without_unstable().map_err(bad)?;
        let mut json = ensemble_json;
        json["skipped_unstable"] = json!(skipped.len());
        json["skipped_models"] = json!(skipped);
        (stable, json)
    } else {
        (ensemble_built, ensemble_json)
    };
    Ok(Built { nominal, ensemble, json })
}

fn ensemble_spec_skips(e: &EnsembleSpec) -> bool {
    match e {
        EnsembleSpec::Perturbed { skip_unstable, .. } | EnsembleSpec::Given { skip_unstable, .. } => *skip_unstable,
        EnsembleSpec::Nominal => false,
    }
}

/// Q and R diagonals (eqs. (C-1c)-(C-1d)).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct NoiseSpec {
    pub(super) q: Vec<f64>,
    pub(super) r: Vec<f64>,
}

/// A parity check given explicitly (PARCEV's input: DESIGN's primary output).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CheckSpec {
    pub(super) order: usize,
    pub(super) coefficients: Vec<f64>,
}

pub(super) fn input(path: &Path, e: impl std::fmt::Display) -> CliError {
    CliError::Input(format!("{}: {e}", path.display()))
}

/// The system of `m` at `sys`'s sample time, each matrix's errors named by
/// its key in `names` (A, B, C, D).
pub(super) fn matrices(
    sys: &StateSpace,
    m: &MatricesSpec,
    names: [&'static str; 4],
) -> Result<StateSpace, fdcert_linsys::LinsysError> {
    let (a, b, c, d) = (
        mat_from_rows(names[0], &m.a)?,
        mat_from_rows(names[1], &m.b)?,
        mat_from_rows(names[2], &m.c)?,
        mat_from_rows(names[3], &m.d)?,
    );
    StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), sys.dt())
}

pub(super) fn print_json(session: &Session, doc: &serde_json::Value) -> Result<(), CliError> {
    session.emit_json(doc)?;
    Ok(())
}

pub(super) fn rows_of(m: MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

pub(super) fn out_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::Input(format!("cannot create {}: {e}", dir.display())))
}

pub(super) fn given_checks(
    path: &Path,
    checks: &[CheckSpec],
    ensemble: &Ensemble,
) -> Result<Vec<ParityCheck>, CliError> {
    let (_, nc, no) = ensemble.dims();
    checks
        .iter()
        .enumerate()
        .map(|(i, c)| {
            if c.order > fdcert_parity::MAX_ORDER {
                return Err(input(
                    path,
                    format!("checks[{i}].order = {}: at most {}", c.order, fdcert_parity::MAX_ORDER),
                ));
            }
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

pub(super) fn label(h: i32) -> String {
    if h == 0 { "0".into() } else { format!("{h:+}") }
}

/// Adds the pairwise table to a JSON document: hypotheses, per-hypothesis
/// means and covariances, B, ρ and the error-probability bounds.
pub(super) fn add_table_json(doc: &mut serde_json::Value, table: &SeparabilityTable) {
    doc["hypotheses"] = json!(table.hypotheses);
    doc["means"] = json!(table.densities.iter().map(|g| g.mean().to_vec()).collect::<Vec<_>>());
    doc["covariances"] = json!(table.densities.iter().map(|g| rows_of(g.covariance())).collect::<Vec<_>>());
    doc["bhattacharyya"] = json!(rows_of(table.distance.as_ref()));
    doc["correlation"] = json!(rows_of(table.correlation.as_ref()));
    doc["lower_bound"] = json!(rows_of(table.lower_bound.as_ref()));
    doc["upper_bound"] = json!(rows_of(table.upper_bound.as_ref()));
}

/// Prints B and the two error-probability bounds as lower triangles; `of` names the residual.
pub(super) fn print_tables(of: &str, table: &SeparabilityTable) {
    print_lower(&format!("Bhattacharyya distance B_ij{of} (eq. C-15a)"), table, &table.distance);
    print_lower("error probability upper bound ρ/2 (eq. C-15d)", table, &table.upper_bound);
    print_lower("error probability lower bound ½(1 − √(1 − ρ²)) (eq. C-15c)", table, &table.lower_bound);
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

pub(super) fn write_table_csv(session: &Session, dir: &Path, table: &SeparabilityTable) -> Result<(), CliError> {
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
        session
            .wrote([write_csv(&dir.join(format!("{stem}.csv")), &header, &rows)
                .map_err(|e| CliError::Input(e.to_string()))?]);
    }
    Ok(())
}
