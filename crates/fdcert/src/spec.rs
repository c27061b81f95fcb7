//! Spec files: TOML or JSON with the same schema (chosen by the file's
//! extension, `.json` for JSON and anything else for TOML); matrices are
//! arrays of rows.  Unknown keys are errors, so a misspelt option is never
//! silently ignored.

use fdcert_linsys::{LinsysError, StateSpace, UncertainSystem, mat_from_rows};
use serde::Deserialize;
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
pub fn load<T: DeserializeOwned>(path: &Path) -> Result<T, SpecError> {
    let err = |message: String| SpecError { path: path.display().to_string(), message };
    let text = std::fs::read_to_string(path).map_err(|e| err(e.to_string()))?;
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json")) {
        serde_json::from_str(&text).map_err(|e| err(e.to_string()))
    } else {
        toml::from_str(&text).map_err(|e| {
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

/// A discrete LTI system x⁺ = A x + B u, y = C x + D u.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateSpaceSpec {
    /// A, rows.
    pub a: Vec<Vec<f64>>,
    /// B, rows.
    pub b: Vec<Vec<f64>>,
    /// C, rows.
    pub c: Vec<Vec<f64>>,
    /// D, rows.
    pub d: Vec<Vec<f64>>,
    /// Sample time, s.
    pub dt: f64,
}

impl StateSpaceSpec {
    /// The system.
    ///
    /// # Errors
    /// Ragged rows, inconsistent shapes, non-finite entries, a bad dt.
    pub fn build(&self) -> Result<StateSpace, LinsysError> {
        let (a, b, c, d) = (
            mat_from_rows("system.a", &self.a)?,
            mat_from_rows("system.b", &self.b)?,
            mat_from_rows("system.c", &self.c)?,
            mat_from_rows("system.d", &self.d)?,
        );
        StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), self.dt)
    }

    /// The spec of a system (for writing example files).
    pub fn of(sys: &StateSpace) -> Self {
        let rows = |m: fdcert_linsys::faer::MatRef<'_, f64>| -> Vec<Vec<f64>> {
            (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
        };
        StateSpaceSpec { a: rows(sys.a()), b: rows(sys.b()), c: rows(sys.c()), d: rows(sys.d()), dt: sys.dt() }
    }
}

/// The uncertainty of Δ ⋆ M: one interval per real uncertain parameter.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// [lower, upper] for each parameter, in the order of M's first inputs/outputs.
    pub ranges: Vec<[f64; 2]>,
}

/// Grid and tolerance settings of `fdcert false-alarm worst-case`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSpec {
    /// Grid points per uncertain parameter.
    #[serde(default = "default_grid_points")]
    pub grid_points: usize,
    /// Refine the gridded maximum by golden section.
    #[serde(default = "default_true")]
    pub refine: bool,
    /// Relative change of α_N^(2) at which the frequency grid is accepted.
    #[serde(default = "default_envelope_tol")]
    pub envelope_tol: f64,
}

fn default_grid_points() -> usize {
    101
}
fn default_true() -> bool {
    true
}
fn default_envelope_tol() -> f64 {
    1e-6
}

impl Default for AnalysisSpec {
    fn default() -> Self {
        AnalysisSpec { grid_points: default_grid_points(), refine: true, envelope_tol: default_envelope_tol() }
    }
}

/// The spec of `fdcert false-alarm worst-case` (seed 001): an uncertain
/// system Δ ⋆ M whose first inputs/outputs are the uncertainty channels,
/// whose other inputs are unit-variance white noise and whose last output is
/// the residual; the threshold test; the analysis settings.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorstCaseSpec {
    /// A free-text description.
    #[serde(default)]
    pub title: String,
    /// T of |r_k| > T.
    pub threshold: f64,
    /// N, frames in the window.
    pub frames: u64,
    /// M.
    pub system: StateSpaceSpec,
    /// Δ.
    pub uncertainty: UncertaintySpec,
    /// Settings.
    #[serde(default)]
    pub analysis: AnalysisSpec,
}

impl WorstCaseSpec {
    /// The uncertain system.
    ///
    /// # Errors
    /// Those of [`StateSpaceSpec::build`] and [`UncertainSystem::new`].
    pub fn system(&self) -> Result<UncertainSystem, LinsysError> {
        let ranges: Vec<(f64, f64)> = self.uncertainty.ranges.iter().map(|r| (r[0], r[1])).collect();
        UncertainSystem::new(self.system.build()?, &ranges)
    }
}
