//! One command's run: its limits, its progress mode, the documents handed
//! over as text (by a program rather than a shell: the Python package), and
//! what it produced (its JSON document when captured, the files it wrote).
//! Every command takes its [`Session`] by reference, so that commands run
//! side by side (from Python threads) keep their own.

use super::budget::Budget;
use super::progress::{Progress, ProgressMode};
use super::{CliError, execute, parse, parse_error};
use crate::spec::SpecError;
use serde::de::DeserializeOwned;
use serde_json::Value;
use std::cell::RefCell;
use std::path::{Path, PathBuf};

/// What [`document`] returns: the command's JSON document (with `--json`,
/// or a shard's partial document) and the files it wrote (with `--out`).
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    /// The document the command would have printed.
    pub json: Option<Value>,
    /// The files written, in order.
    pub written: Vec<PathBuf>,
}

/// The state of one command's run.
pub(super) struct Session {
    budget: Budget,
    progress: ProgressMode,
    /// Documents given as text, by the name the arguments use for them.
    inputs: Vec<(String, String)>,
    /// Whether the JSON document is kept for [`document`] instead of printed.
    capture: bool,
    json: RefCell<Option<Value>>,
    written: RefCell<Vec<PathBuf>>,
}

impl Session {
    /// A run with these limits and progress mode; `inputs` and `capture` as [`document`] sets them.
    pub(super) fn new(budget: Budget, progress: ProgressMode, inputs: Vec<(String, String)>, capture: bool) -> Self {
        Session { budget, progress, inputs, capture, json: RefCell::new(None), written: RefCell::new(Vec::new()) }
    }

    /// Refuses a request whose estimated work or memory exceeds the run's limits ([`Budget::check`]).
    ///
    /// # Errors
    /// [`CliError::Input`] naming the request, the estimate and the limit.
    pub(super) fn check(&self, what: &str, work: f64, bytes: f64) -> Result<(), CliError> {
        self.budget.check(what, work, bytes)
    }

    /// A progress bar over `total` units for a command whose output is JSON when `json`.
    pub(super) fn progress(&self, what: &str, total: u64, json: bool) -> Progress {
        Progress::new(self.progress, what, total, json)
    }

    /// Prints a command's JSON document, or keeps it for [`document`].
    pub(super) fn emit_json(&self, doc: &Value) -> Result<(), CliError> {
        if self.capture {
            *self.json.borrow_mut() = Some(doc.clone());
        } else {
            println!("{}", serde_json::to_string_pretty(doc).map_err(|e| CliError::Internal(e.to_string()))?);
        }
        Ok(())
    }

    /// Reads and parses a spec (or partial document) named on the command
    /// line: an input of [`document`] of that name, else the file.
    pub(super) fn load_spec<T: DeserializeOwned>(&self, path: &Path) -> Result<T, SpecError> {
        let given = path.to_str().and_then(|name| self.inputs.iter().find(|(n, _)| n == name));
        match given {
            Some((_, text)) => {
                let toml = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
                crate::spec::parse(&path.display().to_string(), !toml, text)
            }
            None => crate::spec::load(path),
        }
    }

    /// Records files the command wrote (listed after `--out`).
    pub(super) fn wrote(&self, paths: impl IntoIterator<Item = PathBuf>) {
        self.written.borrow_mut().extend(paths);
    }

    /// The document kept and the files written.
    pub(super) fn finish(self) -> Document {
        Document { json: self.json.into_inner(), written: self.written.into_inner() }
    }
}

/// Runs `fdcert ARGS…` and returns its document instead of printing it.  A
/// file argument equal to the name of one of `inputs` is read from that
/// input's text, not from disk: TOML if the name ends in `.toml`, JSON
/// otherwise.
///
/// ```
/// let args = ["false-alarm", "bounds", "--beta0", "1", "--beta1", "0.5", "--threshold", "4", "--frames", "1000", "--json"];
/// let doc = fdcert::cli::document(&args.map(String::from), &[]).unwrap();
/// assert!(doc.json.unwrap()["extended_sidak"].as_f64().unwrap() > 0.0);
/// ```
///
/// # Errors
/// [`CliError::Input`] with the line the command line tool would print
/// (without its `fdcert: ` prefix) for bad arguments or input;
/// [`CliError::Internal`] for a failure the input did not cause.
///
/// [ref: support]
pub fn document(args: &[String], inputs: &[(String, String)]) -> Result<Document, CliError> {
    let args: Vec<String> = std::iter::once("fdcert".to_string()).chain(args.iter().cloned()).collect();
    let cli = parse(&args).map_err(|e| CliError::Input(parse_error(&e, &args)))?;
    execute(cli, inputs.to_vec(), true)
}
