//! Spec files: TOML or JSON with the same schema (chosen by the file's
//! extension, `.json` for JSON and anything else for TOML); matrices are
//! arrays of rows.  Unknown keys are errors, so a misspelt option is never
//! silently ignored.

use serde::de::DeserializeOwned;
use std::path::Path;

/// A spec file could not be read or does not describe a valid model.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct SpecError {
    /// The file.
    pub path: String,
    /// One line: where and what.
    pub message: String,
}

/// Reads and parses a spec file.
///
/// # Errors
/// An unreadable file, or a parse error with its line and the offending key.
///
/// [ref: support]
pub fn load<T: DeserializeOwned>(path: &Path) -> Result<T, SpecError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| SpecError { path: name.clone(), message: e.to_string() })?;
    parse(&name, path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json")), &text)
}

/// Parses a spec document named `name` (in errors), JSON or TOML.
///
/// # Errors
/// A parse error with its line and the offending key.
///
/// [ref: support]
pub fn parse<T: DeserializeOwned>(name: &str, json: bool, text: &str) -> Result<T, SpecError> {
    let err = |message: String| SpecError { path: name.to_string(), message };
    if json {
        serde_json::from_str(text).map_err(|e| err(e.to_string()))
    } else {
        toml::from_str(text).map_err(|e| {
            // 1-based line of the span's start (a span at a line's first byte is on that line).
            let line = e
                .span()
                .map(|s| text.as_bytes()[..s.start.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1);
            let what = e.message().lines().next().unwrap_or("invalid TOML").to_string();
            err(match line {
                // The line itself names the key and the value.
                Some(l) => format!("line {l} `{}`: {what}", text.lines().nth(l - 1).unwrap_or("").trim()),
                None => what,
            })
        })
    }
}

pub use fdcert_certify::spec::{AnalysisSpec, CertifySpec, StateSpaceSpec, UncertaintySpec, WorstCaseSpec};
