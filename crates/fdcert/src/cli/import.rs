//! `fdcert import FILE --for certify|analyze`: a residual generator as
//! FDITOOLS or FaultDetectionTools.jl return it — a descriptor system
//! (A, E, B, C, D) with its input groups (controls, disturbances, faults,
//! noise, aux; 1-based columns) — written as the spec table the command
//! takes, the inputs reordered as it needs them.  The groups the command
//! leaves out must not reach the residual: that is checked on the Markov
//! parameters D, CB, …, CA^{n−1}B of the state-space form (the transfer
//! function of an input is zero exactly when these are).  The table is the
//! minimal realization of the kept inputs' system (a descriptor's algebraic
//! states, and the states only the left-out inputs drove, removed), so a
//! one-state residual is recognised as one.

use super::CliError;
use super::Session;
use super::spec_parts::input;
use crate::spec::StateSpaceSpec;
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{StateSpace, input_toeplitz, minimal_realization};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A left-out input counts as decoupled when its largest Markov parameter is
/// at most this fraction of the largest of all inputs (or of 1).
const DECOUPLED_TOL: f64 = 1e-9;

/// `fdcert import`'s arguments.
#[derive(Debug, clap::Args)]
pub(crate) struct ImportArgs {
    /// The residual generator: JSON or TOML with a, e (optional), b, c, d, dt and
    /// the 1-based input columns of controls, disturbances, faults, noise, aux.
    pub(super) file: PathBuf,
    /// The command whose spec table to write.
    #[arg(long = "for", value_enum)]
    pub(super) target: Target,
    /// Which fault (1-based within the faults group): certify's one fault; for
    /// analyze, all faults when absent.
    #[arg(long, value_parser = super::count_from_1)]
    pub(super) fault: Option<u64>,
}

/// The spec table `fdcert import` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(super) enum Target {
    /// `[residual]`: the noise inputs, then the fault.
    Certify,
    /// `[model]` of kind "lti": controls as known inputs, the noise, the faults.
    Analyze,
}

/// The file the Julia and MATLAB scripts of docs/import.md write.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GeneratorFile {
    /// What the filter is (printed with the table).
    #[serde(default)]
    title: String,
    a: Vec<Vec<f64>>,
    #[serde(default)]
    e: Option<Vec<Vec<f64>>>,
    b: Vec<Vec<f64>>,
    c: Vec<Vec<f64>>,
    d: Vec<Vec<f64>>,
    dt: f64,
    #[serde(default)]
    controls: Vec<usize>,
    #[serde(default)]
    disturbances: Vec<usize>,
    #[serde(default)]
    faults: Vec<usize>,
    #[serde(default)]
    noise: Vec<usize>,
    #[serde(default)]
    aux: Vec<usize>,
}

/// Runs `fdcert import`: prints the table on stdout.
pub(crate) fn run(session: &Session, args: &ImportArgs) -> Result<(), CliError> {
    let path = &args.file;
    let file: GeneratorFile = session.load_spec(path).map_err(|e| CliError::Input(e.to_string()))?;
    let bad = |e: fdcert_linsys::LinsysError| input(path, e);
    let (states, descriptor) = (file.a.len(), file.e.is_some());
    // The Markov parameters of n block rows and the reductions (a descriptor's SVDs, the Krylov bases):
    // measured 1.95 s at n = 300 and 13.9 s at n = 600 (2 inputs), 4.5 n³ at the budget's 7e7/s; and
    // the Toeplitz matrix of the Markov parameters, (n p) × (n m).
    let (n, inputs) = (states as f64, file.b.first().map_or(0, Vec::len) as f64);
    let outputs = file.c.len() as f64;
    session.check(
        "the import",
        n.powi(3) * (4.0 + inputs),
        8.0 * (n * outputs.max(1.0) * n * inputs + 12.0 * n * n),
    )?;
    let sys = StateSpaceSpec { a: file.a, b: file.b, c: file.c, d: file.d, dt: file.dt, e: file.e }
        .build_named(["a", "b", "c", "d"])
        .map_err(bad)?;
    if sys.n_outputs() != 1 {
        return Err(input(
            path,
            format!("c has {} rows: fdcert takes one residual, so select its row first", sys.n_outputs()),
        ));
    }
    let groups = [
        ("controls", &file.controls),
        ("disturbances", &file.disturbances),
        ("faults", &file.faults),
        ("noise", &file.noise),
        ("aux", &file.aux),
    ];
    let columns = zero_based(path, &groups, sys.n_inputs())?;
    let [controls, disturbances, faults, noise, aux] = columns;
    let faults = match args.fault {
        None if args.target == Target::Certify => {
            return Err(input(path, "--fault K is needed for certify (K-th column of the faults group, from 1)"));
        }
        None => faults,
        Some(k) => {
            let Some(&col) = usize::try_from(k - 1).ok().and_then(|i| faults.get(i)) else {
                return Err(input(path, format!("--fault {k}: the faults group has {} columns", faults.len())));
            };
            vec![col]
        }
    };
    if faults.is_empty() {
        return Err(input(path, "the faults group is empty: nothing to detect"));
    }
    let mut left_out: Vec<(&str, &[usize])> = vec![("disturbances", &disturbances), ("aux", &aux)];
    if args.target == Target::Certify {
        left_out.push(("controls", &controls));
    }
    require_decoupled(path, &sys, &left_out)?;
    let (kept, table) = match args.target {
        Target::Certify => ([noise.as_slice(), faults.as_slice()].concat(), "residual"),
        Target::Analyze => ([controls.as_slice(), noise.as_slice(), faults.as_slice()].concat(), "model.system"),
    };
    let pick = |m: fdcert_linsys::faer::MatRef<'_, f64>| Mat::from_fn(m.nrows(), kept.len(), |i, j| m[(i, kept[j])]);
    let chosen =
        StateSpace::new(sys.a(), pick(sys.b()).as_ref(), sys.c(), pick(sys.d()).as_ref(), sys.dt()).map_err(bad)?;
    let reduced = minimal_realization(&chosen).map_err(bad)?;
    if args.target == Target::Analyze {
        // analyze starts from a known state (P_0 = 0): r_0's variance is that of D's noise columns alone.
        let noise_cols = controls.len()..controls.len() + noise.len();
        if noise_cols.map(|j| reduced.d()[(0, j)].powi(2)).sum::<f64>() <= 0.0 {
            return Err(input(
                path,
                format!(
                    "noise {}: no noise column reaches the residual directly (d is 0 there), and analyze starts \
                     from a known state (P_0 = 0), so r_0 would have variance Q_0 = 0; analyze needs noise in d \
                     (certify, which starts from the stationary state, takes this filter)",
                    one_based(&noise)
                ),
            ));
        }
    }
    let source = super::escaped(&path.display().to_string());
    if !file.title.is_empty() {
        println!("# {}", file.title);
    }
    match args.target {
        Target::Certify => println!(
            "# From {source}: noise columns {} (unit-variance white noise), then column {} (fault {}).",
            one_based(&noise),
            faults[0] + 1,
            args.fault.unwrap_or(1)
        ),
        Target::Analyze => println!(
            "# From {source}: known inputs = controls {}, noise {}, faults {}.",
            one_based(&controls),
            one_based(&noise),
            one_based(&faults)
        ),
    }
    println!(
        "# The minimal realization: {} of the {} states{}.",
        reduced.n_states(),
        states,
        if descriptor { " of the descriptor system" } else { "" }
    );
    if args.target == Target::Analyze {
        let (nu, nw, nf) = (controls.len(), noise.len(), faults.len());
        println!("[model]\nkind = \"lti\"");
        println!("known = [0, {nu}]\nnoise = [{nu}, {}]\nfault = [{}, {}]", nu + nw, nu + nw, nu + nw + nf);
        println!("x0 = {}", row(&vec![0.0; reduced.n_states()]));
        println!();
    }
    println!("[{table}]");
    println!("a = {}", rows(reduced.a()));
    println!("b = {}", rows(reduced.b()));
    println!("c = {}", rows(reduced.c()));
    println!("d = {}", rows(reduced.d()));
    println!("dt = {:?}", reduced.dt());
    Ok(())
}

/// The groups' 1-based columns as 0-based, each column in exactly one group.
fn zero_based(path: &Path, groups: &[(&str, &Vec<usize>); 5], inputs: usize) -> Result<[Vec<usize>; 5], CliError> {
    let mut owner: Vec<Option<&str>> = vec![None; inputs];
    let mut out: [Vec<usize>; 5] = Default::default();
    for (slot, (name, cols)) in out.iter_mut().zip(groups) {
        for &col in cols.iter() {
            if col == 0 || col > inputs {
                return Err(input(path, format!("{name} has column {col}: b has columns 1..={inputs}")));
            }
            if let Some(other) = owner[col - 1].replace(name) {
                return Err(input(path, format!("column {col} is in both {other} and {name}")));
            }
            slot.push(col - 1);
        }
    }
    if let Some(free) = owner.iter().position(Option::is_none) {
        return Err(input(path, format!("column {} of b is in no input group", free + 1)));
    }
    Ok(out)
}

/// Errors unless every input of `left_out` has Markov parameters (D, CB, …,
/// CA^{n−1}B) within [`DECOUPLED_TOL`] of zero, relative to the largest.
fn require_decoupled(path: &Path, sys: &StateSpace, left_out: &[(&str, &[usize])]) -> Result<(), CliError> {
    let n = sys.n_states();
    let markov = input_toeplitz(sys.a(), sys.b(), sys.c(), sys.d(), n).map_err(|e| input(path, e))?;
    // Block column 0 holds D, CB, …, CA^{n−1}B for every input.
    let size = |j: usize| (0..markov.nrows()).map(|i| markov[(i, j)].abs()).fold(0.0, f64::max);
    let scale = (0..sys.n_inputs()).map(size).fold(1.0, f64::max);
    if !scale.is_finite() {
        return Err(input(path, "the Markov parameters D, CB, ... overflow: scale the filter's matrices"));
    }
    for (name, cols) in left_out {
        if let Some(&j) = cols.iter().find(|&&j| size(j) > DECOUPLED_TOL * scale) {
            return Err(input(
                path,
                format!(
                    "{name} input (column {}) reaches the residual (largest Markov parameter {:.3e}): decouple it or model it as noise",
                    j + 1,
                    size(j)
                ),
            ));
        }
    }
    Ok(())
}

fn one_based(cols: &[usize]) -> String {
    if cols.is_empty() {
        return "(none)".into();
    }
    cols.iter().map(|c| (c + 1).to_string()).collect::<Vec<_>>().join(", ")
}

/// A TOML array of numbers that reads back to the same doubles.
fn row(values: &[f64]) -> String {
    format!("[{}]", values.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(", "))
}

fn rows(m: fdcert_linsys::faer::MatRef<'_, f64>) -> String {
    let r: Vec<String> = (0..m.nrows()).map(|i| row(&(0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>())).collect();
    format!("[{}]", r.join(", "))
}
