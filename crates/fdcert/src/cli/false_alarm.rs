//! `fdcert false-alarm bounds`: the per-frame false alarm probability and the
//! Sidak and extended Sidak bounds on the N-frame false alarm probability of a
//! threshold test on a zero-mean stationary Gaussian residual (seed 001 eqs.
//! (7), (19), (20)).

use super::{CliError, positive};
use fdcert_gauss::{GaussError, extended_sidak_bound, prob_outside, sidak_bound};
use serde_json::json;

/// `fdcert false-alarm …`.
#[derive(Debug, clap::Subcommand)]
pub enum FalseAlarmCommand {
    /// The three bounds for one residual, given its variance and lag-one covariance.
    Bounds(BoundsArgs),
}

/// Arguments of `fdcert false-alarm bounds`.
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct BoundsArgs {
    /// β0, the residual variance (seed 001 writes it as if it were a standard deviation).
    #[arg(long, value_parser = positive)]
    beta0: f64,
    /// β1, the lag-one covariance, |β1| < β0.
    #[arg(long)]
    beta1: f64,
    /// T, the threshold of the test |r_k| > T.
    #[arg(long, value_parser = positive)]
    threshold: f64,
    /// N, the number of frames (3.6e5 is one hour at 100 Hz).
    #[arg(long, value_parser = clap::value_parser!(u64).range(2..))]
    frames: u64,
    /// Print a JSON document instead of a table.
    #[arg(long)]
    json: bool,
}

/// A bound error names a parameter; the flag has the same name.
fn flag_error(e: GaussError) -> CliError {
    let text = e.to_string().replace("invalid beta1", "invalid --beta1").replace("invalid beta0", "invalid --beta0");
    CliError::Input(text)
}

/// Runs the command.
pub fn run(cmd: &FalseAlarmCommand) -> Result<(), CliError> {
    let FalseAlarmCommand::Bounds(a) = cmd;
    let p1 = prob_outside(a.threshold, 0.0, a.beta0.sqrt());
    let sidak = sidak_bound(p1, a.frames).map_err(flag_error)?;
    let extended = extended_sidak_bound(a.beta0, a.beta1, a.threshold, a.frames).map_err(flag_error)?;
    if a.json {
        let doc = json!({
            "seed": "001",
            "beta0": a.beta0,
            "beta1": a.beta1,
            "threshold": a.threshold,
            "frames": a.frames,
            "p1": p1,
            "sidak": sidak,
            "extended_sidak": extended,
        });
        println!("{}", serde_json::to_string_pretty(&doc).map_err(|e| CliError::Internal(e.to_string()))?);
    } else {
        println!(
            "zero-mean stationary Gaussian residual: β0 = {}, β1 = {} (ρ = {:.6}), threshold T = {} ({:.4} σ), N = {} frames",
            a.beta0,
            a.beta1,
            a.beta1 / a.beta0,
            a.threshold,
            a.threshold / a.beta0.sqrt(),
            a.frames
        );
        println!("  {:<48} {:>12.4e}", "P1, per-frame false alarm (seed 001 eq. (7))", p1);
        println!("  {:<48} {:>12.4e}", "Sidak bound 1 - (1 - P1)^N (eq. (19))", sidak);
        println!("  {:<48} {:>12.4e}", "extended Sidak bound (eq. (20))", extended);
    }
    Ok(())
}
