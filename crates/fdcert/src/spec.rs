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
    let err = |message: String| SpecError { path: name.clone(), message };
    // Looked at before it is opened: opening a FIFO would wait for a writer, and a directory or a device is no spec.
    let meta = std::fs::metadata(path).map_err(|e| err(e.to_string()))?;
    if !meta.is_file() {
        let what = if meta.is_dir() { "a directory" } else { "a FIFO, socket or device" };
        return Err(err(format!("{what}, not a regular file")));
    }
    let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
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
        // serde_json's message ends with the line and column.
        serde_json::from_str(text).map_err(|e| err(clip_quoted(&e.to_string())))
    } else {
        toml::from_str(text).map_err(|e| {
            let what = clip_quoted(e.message().lines().next().unwrap_or("invalid TOML"));
            err(match e.span() {
                // The line itself names the key and the value.
                Some(span) => {
                    let start = span.start.min(text.len());
                    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
                    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
                    // 1-based line and column of the span's start (a span at a line's first byte is on that line).
                    let line = text[..line_start].matches('\n').count() + 1;
                    let column = text[line_start..start].chars().count() + 1;
                    let quoted = excerpt(&text[line_start..line_end], column - 1);
                    format!("line {line}, column {column} `{quoted}`: {what}")
                }
                None => what,
            })
        })
    }
}

/// At most this many characters of the input are quoted in a message.
const QUOTED_CHARS: usize = 120;

/// `line` (trimmed) if it is short, else the [`QUOTED_CHARS`] characters
/// around character `at`, an ellipsis marking each cut.
fn excerpt(line: &str, at: usize) -> String {
    let line = line.trim_end();
    let count = line.chars().count();
    if count <= QUOTED_CHARS {
        return line.trim_start().to_string();
    }
    let from = at.saturating_sub(QUOTED_CHARS / 2).min(count - QUOTED_CHARS);
    let cut: String = line.chars().skip(from).take(QUOTED_CHARS).collect();
    let before = if from > 0 { "…" } else { "" };
    let after = if from + QUOTED_CHARS < count { "…" } else { "" };
    format!("{before}{cut}{after}")
}

/// A parser's message with every quoted piece of input (between backticks
/// or double quotes) cut to [`QUOTED_CHARS`] characters.
fn clip_quoted(message: &str) -> String {
    let clip = |s: &str| match s.char_indices().nth(QUOTED_CHARS) {
        Some((i, _)) => format!("{}…", &s[..i]),
        None => s.to_string(),
    };
    let mut out = String::new();
    let mut rest = message;
    while let Some(open) = rest.find(['`', '"']) {
        let quote = &rest[open..=open];
        out.push_str(&rest[..=open]);
        rest = &rest[open + 1..];
        let Some(close) = rest.find(quote) else {
            // An unclosed quote's remainder is input too.
            out.push_str(&clip(rest));
            return out;
        };
        out.push_str(&clip(&rest[..close]));
        out.push_str(quote);
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    out
}

pub use fdcert_certify::spec::{AnalysisSpec, CertifySpec, StateSpaceSpec, UncertaintySpec, WorstCaseSpec};
