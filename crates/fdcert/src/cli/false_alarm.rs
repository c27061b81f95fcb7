//! `fdcert false-alarm bounds`: the per-frame false alarm probability and the
//! Sidak and extended Sidak bounds on the N-frame false alarm probability of a
//! threshold test on a zero-mean stationary Gaussian residual (seed 001 eqs.
//! (7), (19), (20)); `fdcert false-alarm worst-case SPEC`: the same over an
//! uncertain system, gridded, with the spectral-envelope bound α_N^(2).

use super::Session;
use super::{CliError, fixed, num, positive};
use crate::figure::write_csv;
use crate::spec::WorstCaseSpec;
use crate::worst_case::{EnvelopeBound, Options, Test, WorstCase, WorstCaseError, worst_case_observed};
use fdcert_certify::{BATCH, Estimate, MAX_WINDOW, ValidationOptions, estimate_false_alarm, window_of};
use fdcert_gauss::{
    GaussError, ar1_false_alarm, extended_sidak_bound, prob_outside, sidak_bound, third_order_sidak_bound,
};
use fdcert_linsys::BoundaryOperator;
use rayon::prelude::*;
use serde_json::{Value, json};
use std::path::PathBuf;

/// `fdcert false-alarm …`.
#[derive(Debug, clap::Subcommand)]
pub enum FalseAlarmCommand {
    /// The three bounds for one residual, given its variance and lag-one covariance.
    Bounds(BoundsArgs),
    /// The worst case over an uncertain system Δ ⋆ M described by a spec file
    /// (TOML or JSON; see examples/aileron.toml): per-Δ bounds, the gridded
    /// worst case and the spectral-envelope bound α_N^(2).
    WorstCase(WorstCaseArgs),
}

/// Arguments of `fdcert false-alarm worst-case`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = super::schema::WORST_CASE)]
pub struct WorstCaseArgs {
    /// The spec file (TOML, or JSON with a .json extension).
    spec: PathBuf,
    /// Grid points per uncertain parameter [default: the spec's, else 101].
    #[arg(long, value_parser = super::grid_count)]
    grid_points: Option<u64>,
    /// Relative change of α_N^(2) at which the frequency grid is accepted [default: the spec's, else 1e-6].
    #[arg(long, value_parser = positive)]
    envelope_tol: Option<f64>,
    /// The branch and bound over the box stops once its upper end is at most (1 + this) times its lower end.
    #[arg(long, default_value_t = 0.1, value_parser = positive)]
    pub(super) worst_case_tol: f64,
    /// The most cells the branch and bound evaluates (each an envelope bound on its sub-box).
    #[arg(long, default_value_t = 400, value_parser = super::count_from_1)]
    pub(super) max_cells: u64,
    /// Also the third-order bound 1 - (Q3/Q2)^(N-3) Q3 at every grid point (about 2 ms each) and its gridded worst case.
    #[arg(long)]
    third_order: bool,
    /// Print a JSON document instead of a table.
    #[arg(long)]
    json: bool,
    /// Write CSV tables and SVG/PNG figures into this directory.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Estimate the false alarm at the worst grid point by importance sampling with at most
    /// this many samples (e.g. 2e4), beside the bounds there (as `certify --validate`).
    #[arg(long, value_name = "SAMPLES", value_parser = super::count_from_1)]
    validate: Option<u64>,
    /// The validation's seed.
    #[arg(long, default_value_t = 1, value_parser = super::count, requires = "validate")]
    seed: u64,
}

/// Arguments of `fdcert false-alarm bounds`.
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct BoundsArgs {
    /// β0, the residual variance (Hu & Seiler write it as if it were a standard deviation).
    #[arg(long, value_parser = positive)]
    beta0: f64,
    /// β1, the lag-one covariance, |β1| < β0.
    #[arg(long)]
    beta1: f64,
    /// T, the threshold of the test |r_k| > T.
    #[arg(long, value_parser = positive)]
    threshold: f64,
    /// N, the number of frames (3.6e5 is one hour at 100 Hz).
    #[arg(long, value_parser = super::count_from_2)]
    frames: u64,
    /// β2, the lag-two covariance: adds the third-order bound (needs N >= 3).
    #[arg(long)]
    beta2: Option<f64>,
    /// Also the exact N-frame probability if the residual is AR(1) (β_l = β0 (β1/β0)^l; |β1/β0| <= 0.999).
    #[arg(long)]
    ar1: bool,
    /// Print a JSON document instead of a table.
    #[arg(long)]
    json: bool,
}

/// A bound error names a parameter; the flag has the same name.
fn flag_error(e: GaussError) -> CliError {
    let mut text = e.to_string();
    for p in ["beta0", "beta1", "beta2", "threshold"] {
        text = text.replace(&format!("invalid {p} "), &format!("invalid --{p} "));
    }
    CliError::Input(text.replace("invalid n ", "invalid --frames "))
}

/// Runs the command.
pub(crate) fn run(session: &Session, cmd: &FalseAlarmCommand) -> Result<(), CliError> {
    match cmd {
        FalseAlarmCommand::Bounds(a) => run_bounds(session, a),
        FalseAlarmCommand::WorstCase(a) => run_worst_case(session, a),
    }
}

fn run_bounds(session: &Session, a: &BoundsArgs) -> Result<(), CliError> {
    let p1 = prob_outside(a.threshold, 0.0, a.beta0.sqrt());
    let sidak = sidak_bound(p1, a.frames).map_err(flag_error)?;
    let extended = extended_sidak_bound(a.beta0, a.beta1, a.threshold, a.frames).map_err(flag_error)?;
    let third = a
        .beta2
        .map(|b2| third_order_sidak_bound(a.beta0, a.beta1, b2, a.threshold, a.frames))
        .transpose()
        .map_err(flag_error)?;
    let ar1 =
        if a.ar1 { Some(ar1_false_alarm(a.beta0, a.beta1, a.threshold, a.frames).map_err(flag_error)?) } else { None };
    if a.json {
        let mut doc = json!({
            "reference": crate::papers::HU_SEILER_WORST_CASE.json(),
            "beta0": a.beta0,
            "beta1": a.beta1,
            "threshold": a.threshold,
            "frames": a.frames,
            "p1": p1,
            "sidak": sidak,
            "extended_sidak": extended,
        });
        if let (Some(b2), Some(t)) = (a.beta2, third) {
            doc["beta2"] = json!(b2);
            doc["third_order"] = json!(t);
        }
        if let Some(p) = ar1 {
            doc["ar1_exact"] = json!(p);
        }
        session.emit_json(&doc)?;
    } else {
        println!(
            "zero-mean stationary Gaussian residual: β0 = {}, β1 = {} (ρ = {:.6}), threshold T = {} ({} σ), N = {} frames",
            num(a.beta0),
            num(a.beta1),
            a.beta1 / a.beta0,
            num(a.threshold),
            fixed(a.threshold / a.beta0.sqrt(), 4),
            a.frames
        );
        println!("  {:<48} {:>12.4e}", "P1, per-frame false alarm (Hu & Seiler eq. (7))", p1);
        println!("  {:<48} {:>12.4e}", "Sidak bound 1 - (1 - P1)^N (eq. (19))", sidak);
        println!("  {:<48} {:>12.4e}", "extended Sidak bound (eq. (20))", extended);
        if let Some(t) = third {
            println!("  {:<48} {:>12.4e}", "third-order bound (ref. [9])", t);
        }
        if let Some(p) = ar1 {
            println!("  {:<48} {:>12.4e}", "exact, if the residual is AR(1)", p);
        }
    }
    Ok(())
}

fn spec_error(path: &std::path::Path, e: impl std::fmt::Display) -> CliError {
    CliError::Input(format!("{}: {e}", path.display()))
}

fn run_worst_case(session: &Session, a: &WorstCaseArgs) -> Result<(), CliError> {
    let spec: WorstCaseSpec = session.load_spec(&a.spec).map_err(|e| CliError::Input(e.to_string()))?;
    let sys = spec.system().map_err(|e| spec_error(&a.spec, e))?;
    let test = Test { threshold: spec.threshold, frames: spec.frames };
    let options = Options {
        grid_points: a.grid_points.map_or(spec.analysis.grid_points, |g| g as usize),
        refine: spec.analysis.refine,
        envelope_tol: a.envelope_tol.unwrap_or(spec.analysis.envelope_tol),
        worst_case_tol: a.worst_case_tol,
        max_cells: usize::try_from(a.max_cells).unwrap_or(usize::MAX),
        ..Options::default()
    };
    if !(test.threshold > 0.0 && test.threshold.is_finite()) {
        return Err(spec_error(&a.spec, format!("threshold = {}: must be positive and finite", num(test.threshold))));
    }
    let cells = (options.grid_points as f64).powi(sys.ranges().len() as i32);
    session.check("the uncertainty grid", cells * 1e4, cells * 64.0 * (sys.ranges().len() as f64 + 8.0))?;
    // Each branch-and-bound cell is an envelope bound on its sub-box, measured (operations at the budget's
    // 7e7/s): 0.012 s at one parameter (aileron.toml, 41 cells in 0.5 s), 0.5 s at two
    // (two_parameter.toml, 33 cells in 19 s), 5 s at four (four_parameter.toml, 171 cells in 837 s on a
    // busy machine); three times more per parameter beyond.
    let per_cell = match sys.ranges().len() {
        0 | 1 => 1e6,
        2 => 4e7,
        3 => 1.2e8,
        k => 4e8 * 3f64.powi(k as i32 - 4),
    };
    session.check("the branch and bound", options.max_cells as f64 * per_cell, options.max_cells as f64 * 256.0)?;
    let bar = session.progress("grid points", cells as u64, a.json);
    let report = |done: usize, total: usize| bar.set(done as u64, total as u64);
    let wc = worst_case_observed(&sys, test, &options, Some(&report)).map_err(|e| match e {
        // The input asked for more than the frequency grid limit can give.
        WorstCaseError::NotConverged { .. } => {
            CliError::Input(format!("{}: {e}; raise envelope_tol", a.spec.display()))
        }
        other => spec_error(&a.spec, other),
    })?;
    // The third-order bound at every grid point, in parallel (each a trivariate integral).
    let third: Option<Vec<f64>> = if a.third_order {
        session.check("the third-order bounds", wc.grid.len() as f64 * 2e6, wc.grid.len() as f64 * 8.0)?;
        let values: Result<Vec<f64>, _> = wc.grid.par_iter().map(|g| g.third_order(test)).collect();
        Some(values.map_err(|e| spec_error(&a.spec, e))?)
    } else {
        None
    };
    // Its gridded worst case: the largest value and where.
    let third_worst = third.as_ref().and_then(|t| {
        t.iter().enumerate().max_by(|x, y| x.1.total_cmp(y.1)).map(|(i, &v)| (wc.grid[i].delta.clone(), v))
    });
    let validation = match a.validate {
        None => None,
        Some(samples) => Some(
            validate_worst(session, &sys, &wc, test, samples, a.seed, a.json).map_err(|e| spec_error(&a.spec, e))?,
        ),
    };
    if let Some(dir) = &a.out {
        write_worst_case(session, dir, &spec, &wc)?;
    }
    if a.json {
        let row = |g: &crate::worst_case::BoundsAtDelta| {
            json!({
                "delta": if g.delta.len() == 1 { json!(g.delta[0]) } else { json!(g.delta) },
                "beta0": g.beta0, "beta1": g.beta1, "beta2": g.beta2,
                "p1": g.p1, "sidak": g.sidak, "extended_sidak": g.extended_sidak,
            })
        };
        let mut grid: Vec<Value> = wc.grid.iter().map(row).collect();
        if let Some(t) = &third {
            for (r, v) in grid.iter_mut().zip(t) {
                r["third_order"] = json!(v);
            }
        }
        let mut doc = json!({
            "reference": crate::papers::HU_SEILER_WORST_CASE.json(),
            "title": spec.title,
            "threshold": spec.threshold,
            "frames": spec.frames,
            "grid_points": options.grid_points,
            "worst_delta": if wc.worst.delta.len() == 1 { json!(wc.worst.delta[0]) } else { json!(wc.worst.delta) },
            "worst": row(&wc.worst),
            "grid": grid,
            "alpha_n2": wc.envelope.alpha_n2,
            "worst_case": {
                "lower": wc.bracketed.lower,
                "upper": wc.bracketed.upper,
                "delta": wc.bracketed.delta,
                "lower_delta": wc.bracketed.lower_delta,
                "cells": wc.bracketed.cells,
                "converged": wc.bracketed.converged,
                "tol": options.worst_case_tol,
                "method": "branch and bound over the Δ box: α_N^(2) of each cell's sub-box above, the first-exceedance or \
                           Dawson–Sankoff lower bound at the cells' centres below",
            },
        });
        if let Some((delta, v)) = &third_worst {
            doc["third_order_worst"] = json!({
                "delta": if delta.len() == 1 { json!(delta[0]) } else { json!(delta) },
                "bound": v,
                "kind": super::certify::GRIDDED_KIND,
                "method": "the largest per-Δ third-order bound over the grid points: a bound on the false alarm at each \
                           grid point, not between them, so no bound over the range (alpha_n2 is one)",
            });
        }
        {
            let env = &wc.envelope;
            let method = if wc.worst.delta.len() == 1 {
                "spectral envelope, eq. (30): exact sup over Δ at each frequency, adaptive frequency grid"
            } else {
                "spectral envelope, eq. (30): verified branch-and-bound bound on the sup over the Δ box at each frequency, adaptive frequency grid"
            };
            doc["envelope"] = json!({
                "alpha_n2": env.alpha_n2,
                "attained_at": { "operator": operator_name(env.attained_at.operator), "c": env.attained_at.c,
                                  "beta0": env.attained_at.beta0, "beta1": env.attained_at.beta1 },
                "beta0_range": [env.beta0_range.0, env.beta0_range.1],
                "robust_h2_beta0_bound": env.beta0_range.1,
                "robust_h2_method": method,
                "robust_sidak": env.robust_sidak,
                "panels": env.panels,
                "last_change": env.last_change,
                "envelope_bracket": env.envelope_bracket,
            });
        }
        if let Some((e, window)) = &validation {
            let above = !e.impossible() && wc.worst.extended_sidak >= e.ci_low;
            doc["validation"] = json!({
                "delta": wc.worst.delta,
                "false_alarm": e.value, "ci_low": e.ci_low, "ci_high": e.ci_high,
                "samples": e.samples, "cv": e.cv, "ess": e.ess, "bias_allowance": e.bias_allowance,
                "window": window, "seed": a.seed,
                "method": "importance sampling (Adler, Blanchet & Liu union estimator), 95 % interval",
                "extended_sidak_at_delta": wc.worst.extended_sidak,
                "bound_above_interval_low": above,
            });
            if let Some(c) = super::certify::clamped_json(e) {
                doc["validation"]["clamped"] = c;
            }
        }
        session.emit_json(&doc)?;
    } else {
        print_worst_case(&spec, &options, &wc);
        if let Some((e, window)) = &validation {
            println!(
                "  validation at the worst grid point (importance sampling, {} samples, seed {}, window {window} frames): \
                 P_N = {:.4e}, 95 % interval [{:.4e}, {:.4e}]; the extended Sidak bound there ({:.4e}) is {} its lower end",
                e.samples,
                a.seed,
                e.value,
                e.ci_low,
                e.ci_high,
                wc.worst.extended_sidak,
                if wc.worst.extended_sidak >= e.ci_low { "above" } else { "BELOW" }
            );
        }
        if let Some((delta, v)) = &third_worst {
            println!(
                "  third-order bound: gridded worst case {v:.6e} at delta = {delta:?} (ratio to the extended Sidak worst case {})",
                ratio(*v, wc.worst.extended_sidak)
            );
        }
    }
    Ok(())
}

/// `--validate`: the false alarm at the worst grid point by importance sampling.
fn validate_worst(
    session: &Session,
    sys: &fdcert_linsys::UncertainSystem,
    wc: &WorstCase,
    test: Test,
    samples: u64,
    seed: u64,
    quiet: bool,
) -> Result<(Estimate, usize), String> {
    let beta = sys.residual_autocovariances(&wc.worst.delta, MAX_WINDOW + 1).map_err(|e| e.to_string())?;
    let options = ValidationOptions { samples, seed, rel_target: None };
    let w = window_of(&beta).map_err(|e| e.to_string())? as f64;
    let draws = samples.div_ceil(BATCH).max(2) as f64 * BATCH as f64;
    let work = (2.0 * w).powi(3) / 3.0 + draws * (2.0 * w + 1.0).powi(2) / 2.0;
    session.check("the validation", work, 8.0 * (2.0 * w + 1.0).powi(2)).map_err(|e| e.to_string())?;
    let bar = session.progress("validation batches", samples.div_ceil(BATCH).max(2), quiet);
    let report = |done: u64, total: u64| bar.set(done, total);
    estimate_false_alarm(&beta, test.frames, test.threshold, &options, Some(&report)).map_err(|e| e.to_string())
}

/// `a / b` to five decimals, or why there is none (`b` is 0: a false alarm too rare to represent).
fn ratio(a: f64, b: f64) -> String {
    if b > 0.0 { format!("{:.5}", a / b) } else { "none (the worst case is 0)".into() }
}

fn operator_name(op: BoundaryOperator) -> &'static str {
    match op {
        BoundaryOperator::Lower => "M-",
        BoundaryOperator::Upper => "M+",
    }
}

fn print_worst_case(spec: &WorstCaseSpec, options: &Options, wc: &WorstCase) {
    if !spec.title.is_empty() {
        println!("{}", spec.title);
    }
    println!(
        "worst-case false alarm (Hu & Seiler): threshold T = {}, N = {} frames, {} grid points per parameter",
        num(spec.threshold),
        spec.frames,
        options.grid_points
    );
    let delta_text = |d: &[f64]| d.iter().map(|&v| fixed(v, 4)).collect::<Vec<_>>().join(", ");
    let width = 10.max(8 * wc.worst.delta.len());
    println!("  {:>width$} {:>12} {:>12} {:>12} {:>12} {:>12}", "delta", "beta0", "beta1", "P1", "Sidak", "ext. Sidak");
    let step = wc.grid.len().div_ceil(21).max(1);
    for g in wc.grid.iter().step_by(step) {
        println!(
            "  {:>width$} {:>12} {:>12} {:>12.4e} {:>12.4e} {:>12.4e}",
            delta_text(&g.delta),
            fixed(g.beta0, 6),
            fixed(g.beta1, 6),
            g.p1,
            g.sidak,
            g.extended_sidak
        );
    }
    if step > 1 {
        println!("  (every {step}th of {} rows; --json or --out for all)", wc.grid.len());
    }
    let w = &wc.worst;
    println!(
        "  worst case: delta = {:?}, extended Sidak bound {:.6e} (Sidak {:.6e})",
        w.delta, w.extended_sidak, w.sidak
    );
    {
        let env = &wc.envelope;
        println!(
            "  spectral-envelope bound α_N^(2) = {:.6e}, attained on the {} edge of the (β0, β1) set at the switching frequency c = {:.4} rad/frame ({} frequency panels, last change {:.1e}); ratio to the gridded worst case {}",
            env.alpha_n2,
            if env.attained_at.operator == BoundaryOperator::Lower { "lower (M⁻)" } else { "upper (M⁺)" },
            env.attained_at.c,
            env.panels,
            env.last_change,
            ratio(env.alpha_n2, w.extended_sidak)
        );
        println!(
            "  robust H2: the worst-case variance β0* <= {} (envelope, eq. (30)); the worst-case Sidak bound from it {:.6e}",
            fixed(env.beta0_range.1, 6),
            env.robust_sidak
        );
        if wc.worst.delta.len() > 1 {
            println!(
                "  the envelope over the {}-parameter box is a verified bound at each frequency, at most {:.1e} (relative) above the largest spectrum found there",
                wc.worst.delta.len(),
                env.envelope_bracket
            );
        }
    }
    let b = &wc.bracketed;
    println!(
        "  worst case over the box by branch and bound ({} cells{}): [{:.6e}, {:.6e}] (ratio {}), the upper end in the cell at delta = [{}], the lower end at delta = [{}]",
        b.cells,
        if b.converged {
            format!(", within {} of each other", num(options.worst_case_tol))
        } else {
            format!(", not within {}: the cell limit or the cells' resolution came first", num(options.worst_case_tol))
        },
        b.lower,
        b.upper,
        ratio(b.upper, b.lower),
        delta_text(&b.delta),
        delta_text(&b.lower_delta)
    );
}

fn write_worst_case(
    session: &Session,
    dir: &std::path::Path,
    spec: &WorstCaseSpec,
    wc: &WorstCase,
) -> Result<(), CliError> {
    let out = |e: crate::figure::OutputError| CliError::Input(e.to_string());
    std::fs::create_dir_all(dir).map_err(|e| CliError::Input(format!("cannot create {}: {e}", dir.display())))?;
    let header = wc.grid_header();
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    session.wrote([write_csv(&dir.join("worst_case_grid.csv"), &header, &wc.grid_rows()).map_err(out)?]);
    session.wrote([write_csv(
        &dir.join("envelope_boundary.csv"),
        &EnvelopeBound::BOUNDARY_HEADER,
        &wc.envelope.boundary_rows(),
    )
    .map_err(out)?]);
    if wc.worst.delta.len() == 1 {
        let title =
            if spec.title.is_empty() { "Worst-case false alarm bounds".to_string() } else { spec.title.clone() };
        session.wrote(crate::plots::worst_case_figure(wc, &title).write(dir, "worst_case_bounds").map_err(out)?);
    }
    Ok(())
}
