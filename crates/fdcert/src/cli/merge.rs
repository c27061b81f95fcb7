//! `fdcert merge PARTS…`: the output of a sharded `analyze` from its partial
//! documents, bit for bit what the unsharded run prints and writes.

use super::CliError;
use super::analyze::{PartialDocument, show};
use fdcert_faultchain::{PartialAnalysis, merge};
use std::path::PathBuf;

/// Arguments of `fdcert merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The partial documents of `fdcert analyze SPEC --shard I/N`, one per shard, in any order.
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
pub fn run(a: &MergeArgs) -> Result<(), CliError> {
    let docs = a
        .parts
        .iter()
        .map(|p| {
            let doc: PartialDocument = super::session::load_spec(p).map_err(|e| CliError::Input(e.to_string()))?;
            if doc.fdcert_partial != "analyze" {
                return Err(CliError::Input(format!(
                    "{}: fdcert_partial = {:?}: only analyze shards are merged",
                    p.display(),
                    doc.fdcert_partial
                )));
            }
            Ok(doc)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let context = &docs[0].context;
    if let Some((p, _)) = a.parts.iter().zip(&docs).find(|(_, d)| &d.context != context) {
        return Err(CliError::Input(format!(
            "{}: a shard of another analysis (its title, thresholds, tolerance or model differ from {}'s)",
            p.display(),
            a.parts[0].display()
        )));
    }
    let parts: Vec<PartialAnalysis> = docs.iter().map(|d| d.partial.clone()).collect();
    let result = merge(&parts).map_err(|e| CliError::Input(format!("merge: {e}")))?;
    show(context, &result, a.json, a.out.as_deref())
}
