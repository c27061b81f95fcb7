//! Commands run by a program rather than from a shell (the Python package):
//! the arguments as strings, spec documents handed over as JSON text instead
//! of files, and the JSON document returned instead of printed.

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

/// A command running through [`document`] on this thread.
struct Capture {
    /// Documents given as text, by the name the arguments use for them.
    inputs: Vec<(String, String)>,
    json: Option<Value>,
}

thread_local! {
    static CAPTURE: RefCell<Option<Capture>> = const { RefCell::new(None) };
}

/// Ends the capture however the command ends.
struct Reset;

impl Drop for Reset {
    fn drop(&mut self) {
        CAPTURE.with(|c| c.borrow_mut().take());
    }
}

/// Runs `fdcert ARGS…` on this thread and returns its document instead of
/// printing it.  A file argument equal to the name of one of `inputs` is read
/// from that input's text, not from disk: TOML if the name ends in `.toml`,
/// JSON otherwise.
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
    let _reset = Reset;
    CAPTURE.with(|c| *c.borrow_mut() = Some(Capture { inputs: inputs.to_vec(), json: None }));
    crate::figure::take_written();
    let result = execute(cli);
    let written = crate::figure::take_written();
    result?;
    let json = CAPTURE.with(|c| c.borrow_mut().as_mut().and_then(|c| c.json.take()));
    Ok(Document { json, written })
}

/// Prints a command's JSON document, or hands it to [`document`].
pub(super) fn emit_json(doc: &Value) -> Result<(), CliError> {
    let captured = CAPTURE.with(|c| match c.borrow_mut().as_mut() {
        Some(capture) => {
            capture.json = Some(doc.clone());
            true
        }
        None => false,
    });
    if !captured {
        println!("{}", serde_json::to_string_pretty(doc).map_err(|e| CliError::Internal(e.to_string()))?);
    }
    Ok(())
}

/// The text a file argument names: an input of [`document`], else the file.
fn input_text(path: &Path) -> Option<String> {
    let name = path.to_str()?;
    CAPTURE.with(|c| c.borrow().as_ref()?.inputs.iter().find(|(n, _)| n == name).map(|(_, t)| t.clone()))
}

/// Reads and parses a spec (or partial document) named on the command line.
pub(super) fn load_spec<T: DeserializeOwned>(path: &Path) -> Result<T, SpecError> {
    match input_text(path) {
        Some(text) => {
            let toml = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
            crate::spec::parse(&path.display().to_string(), !toml, &text)
        }
        None => crate::spec::load(path),
    }
}
