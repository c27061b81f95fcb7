//! `fdcert merge PARTS…`: the output of a sharded `analyze` or `certify
//! --validate` from its partial documents, bit for bit what the unsharded run
//! prints and writes.

use super::CliError;
use super::Session;
use super::analyze::{AnalyzePart, show};
use fdcert_faultchain::{FaultChainError, PartialAnalysis, merge};
use serde_json::Value;
use std::path::PathBuf;

/// Arguments of `fdcert merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The partial documents of `fdcert analyze SPEC --shard I/N` (or of `certify SPEC
    /// --validate N --shard I/N`), one per shard, in any order.
    #[arg(required = true)]
    parts: Vec<PathBuf>,
    /// Print a JSON document instead of a table.
    #[arg(long)]
    json: bool,
    /// Write the metric series as CSV and SVG/PNG figures into this directory.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// Runs the command.
pub(crate) fn run(session: &Session, a: &MergeArgs) -> Result<(), CliError> {
    let docs = a
        .parts
        .iter()
        .map(|p| {
            let doc: Value = session.load_spec(p).map_err(|e| CliError::Input(e.to_string()))?;
            Ok((p.clone(), doc))
        })
        .collect::<Result<Vec<_>, CliError>>()?;
    let kind = |d: &Value| d["fdcert_partial"].as_str().unwrap_or("").to_string();
    let first = kind(&docs[0].1);
    if let Some((p, d)) =
        docs.iter().find(|(_, d)| kind(d) != first || !["analyze", "certify"].contains(&kind(d).as_str()))
    {
        return Err(CliError::Input(format!(
            "{}: fdcert_partial = {}: not a shard of the same command as {} (analyze and certify shards are merged)",
            p.display(),
            d["fdcert_partial"],
            docs[0].0.display()
        )));
    }
    if first == "certify" {
        return super::certify::merge(session, &docs, a.json, a.out.as_deref());
    }
    let parts = super::partial::read_all::<AnalyzePart>(&docs)?;
    let context = parts[0].payload.context.clone();
    if let Some((p, _)) = docs.iter().zip(&parts).find(|(_, d)| d.payload.context != context) {
        return Err(CliError::Input(format!(
            "{}: payload.context: a shard of another analysis (its title, thresholds, tolerance or model differ from {}'s)",
            p.0.display(),
            docs[0].0.display()
        )));
    }
    let partials: Vec<PartialAnalysis> = parts.into_iter().map(|d| d.payload.partial).collect();
    let result = merge(&partials).map_err(|e| match e {
        FaultChainError::ShardPart { part, reason } => {
            CliError::Input(format!("{}: payload.partial: {reason}", docs[part].0.display()))
        }
        e => CliError::Input(format!("merge: {e}")),
    })?;
    show(session, &context, &result, None, a.json, a.out.as_deref())
}
