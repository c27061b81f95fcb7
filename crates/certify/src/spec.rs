//! Spec files: the schema of `fdcert certify` and `fdcert false-alarm
//! worst-case`, and the state-space block other specs share.  Matrices are
//! arrays of rows; unknown keys are errors, so a misspelt option is never
//! silently ignored.  (Reading a file, TOML or JSON by extension, is the
//! facade's `fdcert::spec::load`.)

use crate::error::CertifyError;
use crate::problem::{Actuator, Duplex, Problem, Timing};
use crate::residual::ResidualModel;
use crate::worst_case::Options;
use fdcert_linsys::FaultSignal;
use fdcert_linsys::{LinsysError, StateSpace, UncertainSystem, descriptor_to_state_space, mat_from_rows};
use serde::{Deserialize, Serialize};

/// A discrete LTI system x⁺ = A x + B u, y = C x + D u, or with `e` the
/// descriptor system E x⁺ = A x + B u (the form FDITOOLS and
/// FaultDetectionTools.jl give), converted by
/// [`fdcert_linsys::descriptor_to_state_space`].
#[derive(Debug, Clone, Serialize, Deserialize)]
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
    /// E, rows: a descriptor system (E singular of index one, or invertible).
    #[serde(default)]
    pub e: Option<Vec<Vec<f64>>>,
}

/// `e` with the matrix it names ("A" … "D", as `StateSpace::new` calls them)
/// written as the spec names it.
fn spec_names(e: LinsysError, names: [&'static str; 4]) -> LinsysError {
    let named = |what: &'static str| ["A", "B", "C", "D"].iter().position(|m| *m == what).map_or(what, |i| names[i]);
    match e {
        LinsysError::DimensionMismatch { what, expected, found } => {
            LinsysError::DimensionMismatch { what: named(what), expected, found }
        }
        LinsysError::NotSquare { what, rows, cols } => LinsysError::NotSquare { what: named(what), rows, cols },
        LinsysError::NonFinite { what, row, col, value } => {
            LinsysError::NonFinite { what: named(what), row, col, value }
        }
        e => e,
    }
}

impl StateSpaceSpec {
    /// The system.
    ///
    /// # Errors
    /// Ragged rows, inconsistent shapes, non-finite entries, a bad dt.
    ///
    /// [ref: support]
    pub fn build(&self) -> Result<StateSpace, LinsysError> {
        self.build_named(["system.a", "system.b", "system.c", "system.d"])
    }

    /// The system, its matrices named as given in errors (e.g. `residual.a`;
    /// E is named `E`).
    ///
    /// # Errors
    /// As [`StateSpaceSpec::build`].
    ///
    /// [ref: support]
    pub fn build_named(&self, names: [&'static str; 4]) -> Result<StateSpace, LinsysError> {
        let (a, b, c, d) = (
            mat_from_rows(names[0], &self.a)?,
            mat_from_rows(names[1], &self.b)?,
            mat_from_rows(names[2], &self.c)?,
            mat_from_rows(names[3], &self.d)?,
        );
        match &self.e {
            None => StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), self.dt),
            Some(e) => {
                let e = mat_from_rows("E", e)?;
                descriptor_to_state_space(a.as_ref(), e.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), self.dt)
            }
        }
        .map_err(|e| spec_names(e, names))
    }

    /// The spec of a system (for writing example files).
    ///
    /// [ref: support]
    pub fn of(sys: &StateSpace) -> Self {
        let rows = |m: fdcert_linsys::faer::MatRef<'_, f64>| -> Vec<Vec<f64>> {
            (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
        };
        StateSpaceSpec { a: rows(sys.a()), b: rows(sys.b()), c: rows(sys.c()), d: rows(sys.d()), dt: sys.dt(), e: None }
    }
}

/// The uncertainty of Δ ⋆ M: one interval per real uncertain parameter.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// [lower, upper] for each parameter, in the order of M's first inputs/outputs.
    pub ranges: Vec<[f64; 2]>,
}

/// Grid and tolerance settings of `fdcert false-alarm worst-case`.
#[derive(Debug, Clone, Serialize, Deserialize)]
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
    ///
    /// [ref: support]
    pub fn system(&self) -> Result<UncertainSystem, LinsysError> {
        let ranges: Vec<(f64, f64)> = self.uncertainty.ranges.iter().map(|r| (r[0], r[1])).collect();
        UncertainSystem::new(self.system.build()?, &ranges)
    }
}

/// The spec of `fdcert certify`: the residual generator, its fault, the
/// decision rule, the timing and the architecture (docs/certify.md).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CertifySpec {
    /// A free-text description.
    #[serde(default)]
    pub title: String,
    /// x⁺ = A x + B [w; f], r = C x + D [w; f]: unit white noise inputs, the
    /// fault input last, one output (with `[uncertainty]`: the Δ channels first).
    pub residual: StateSpaceSpec,
    /// Real uncertain parameters, as `fdcert false-alarm worst-case` takes them.
    #[serde(default)]
    pub uncertainty: Option<UncertaintySpec>,
    /// Grid and tolerance of the worst case over the uncertainty.
    #[serde(default)]
    pub analysis: AnalysisSpec,
    /// The fault on the fault channel from the failure frame on.
    pub fault: FaultSpec,
    /// The decision rule.
    pub decision: DecisionSpec,
    /// Sample rate, window, tolerated bad frames.
    pub timing: TimingSpec,
    /// The redundant architecture.
    pub architecture: ArchitectureSpec,
}

/// `[fault]`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum FaultSpec {
    /// f = size from the failure frame on.
    Bias {
        /// The bias, in the fault input's units.
        size: f64,
    },
    /// f = slope·(i + 1) at the i-th frame after the failure.
    Ramp {
        /// Increase per frame.
        slope: f64,
    },
}

/// `[decision]`: the threshold test |r| > H, or with `window` the windowed
/// likelihood-ratio test |b̂| > H on the mean b̂ of the last `window` frames.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DecisionSpec {
    /// H, in the residual's units.
    #[serde(default)]
    pub threshold: Option<f64>,
    /// L: test the mean of the last L frames ([`ResidualModel::with_window_mean`]).
    #[serde(default)]
    pub window: Option<usize>,
    /// m: the alarm once the test is exceeded in m frames in a row ([`Problem::with_persistence`]).
    #[serde(default)]
    pub persistence: Option<usize>,
    /// Choose the H that minimises P_S,N (or its bound).
    #[serde(default)]
    pub optimize: bool,
}

/// `[timing]`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimingSpec {
    /// Frames per second (the residual's dt must be 1/rate_hz).
    pub rate_hz: f64,
    /// The window, hours.
    pub hours: f64,
    /// Consecutive bad frames that make a system failure.
    pub n0: u64,
}

/// `[architecture]`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum ArchitectureSpec {
    /// Hu & Seiler 2015: a primary monitored by the FDI test, a backup switched in on an alarm.
    Duplex {
        /// MTBF of the primary actuator, hours.
        primary_mtbf_hours: f64,
        /// MTBF of the backup actuator, hours.
        backup_mtbf_hours: f64,
        /// The shape of a discrete Weibull law for the primary (default: geometric).
        #[serde(default)]
        primary_weibull_beta: Option<f64>,
        /// The shape of a discrete Weibull law for the backup (default: geometric).
        #[serde(default)]
        backup_weibull_beta: Option<f64>,
        /// MTBF, hours, of a common-cause shock that fails both at once.
        #[serde(default)]
        common_cause_mtbf_hours: Option<f64>,
        /// The requirement on the failure probability per hour.
        #[serde(default)]
        requirement_per_hour: Option<f64>,
        /// Flights (each the window of `timing.hours`) between inspections that find a latent backup failure.
        #[serde(default)]
        inspection_interval_flights: Option<u64>,
    },
}

impl CertifySpec {
    /// The problem the spec describes.
    ///
    /// # Errors
    /// Bad matrices, ranges, timing, failure laws or options (each names its key).
    ///
    /// [ref: support]
    pub fn problem(&self) -> Result<Problem, CertifyError> {
        let m = self.residual.build_named(["residual.a", "residual.b", "residual.c", "residual.d"])?;
        let ranges: Vec<(f64, f64)> =
            self.uncertainty.as_ref().map_or(Vec::new(), |u| u.ranges.iter().map(|r| (r[0], r[1])).collect());
        let model = ResidualModel::new(m, &ranges)?;
        let model = match self.decision.window {
            Some(window) => model.with_window_mean(window)?,
            None => model,
        };
        let fault = match self.fault {
            FaultSpec::Bias { size } => FaultSignal::Bias(vec![size]),
            FaultSpec::Ramp { slope } => FaultSignal::Ramp(vec![slope]),
        };
        let timing = Timing { rate_hz: self.timing.rate_hz, hours: self.timing.hours, n0: self.timing.n0 };
        let ArchitectureSpec::Duplex {
            primary_mtbf_hours,
            backup_mtbf_hours,
            primary_weibull_beta,
            backup_weibull_beta,
            common_cause_mtbf_hours,
            requirement_per_hour,
            inspection_interval_flights,
        } = self.architecture;
        let options = Options {
            grid_points: self.analysis.grid_points,
            refine: self.analysis.refine,
            envelope_tol: self.analysis.envelope_tol,
            ..Options::default()
        };
        let problem = Problem::new(
            model,
            fault,
            timing,
            Duplex {
                primary: Actuator { mtbf_hours: primary_mtbf_hours, weibull_beta: primary_weibull_beta },
                backup: Actuator { mtbf_hours: backup_mtbf_hours, weibull_beta: backup_weibull_beta },
                common_cause_mtbf_hours,
                requirement_per_hour,
                inspection_interval_flights,
            },
            options,
        )?;
        match self.decision.persistence {
            Some(m) => problem.with_persistence(m),
            None => Ok(problem),
        }
    }
}
