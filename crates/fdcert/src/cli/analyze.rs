//! `fdcert analyze SPEC`: seed 000's time-varying detection metrics of a
//! threshold detector under a Markov chain of fail-permanent components.

use super::CliError;
use super::Session;
use crate::examples::pitot::{Discretization, PitotExample};
use crate::figure::{Axis, Figure, Panel, Scale, Series, Stroke, write_csv};
use crate::spec::StateSpaceSpec;
use fdcert_faultchain::{
    Activity, Algorithm, Analysis, AnalysisOptions, DecisionRule, Detector, FailureLaw, FaultComponent, FaultSignal,
    MetricBrackets, PartialAnalysis, Precision, Shard, Simulation, Threshold, ThresholdSeries, WindowedDetector,
    analyze, analyze_intermittent, analyze_rule, analyze_shard, combined_system, simulate_metrics_observed,
};
use fdcert_gauss::Bracket;
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{Dynamics, PiecewiseSystem};
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `fdcert analyze`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = super::schema::ANALYZE)]
pub struct AnalyzeArgs {
    /// The spec file (TOML, or JSON with a .json extension); see examples/pitot.toml.
    spec: PathBuf,
    /// Only these steps k (comma separated, increasing, at most the horizon), instead of the spec's sampling.
    #[arg(long, value_delimiter = ',', value_parser = step)]
    at: Option<Vec<usize>>,
    /// Print a JSON document instead of a table.
    #[arg(long)]
    json: bool,
    /// Write the metric series as CSV and SVG/PNG figures into this directory.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Compute only shard I of N (0-based) of every step's sums and print its
    /// partial JSON document; `fdcert merge` joins the N parts bit for bit.
    #[arg(long, value_name = "I/N", value_parser = shard, conflicts_with_all = ["json", "out"])]
    shard: Option<Shard>,
    /// Check the metrics against a Monte Carlo simulation of the detector with
    /// this many runs (e.g. 2e4): each metric at each reported step must lie
    /// in its interval (simultaneous 95 %).  It resolves about 1/RUNS, so it
    /// checks the metrics where they are not rare.
    #[arg(long, value_name = "RUNS", value_parser = super::count_from_1, conflicts_with = "shard")]
    validate: Option<u64>,
    /// The simulation's seed.
    #[arg(long, default_value_t = 1, value_parser = super::count, requires = "validate")]
    seed: u64,
}

/// A step k of `--at`: a count.
fn step(s: &str) -> Result<usize, String> {
    let k = super::count(s)?;
    usize::try_from(k).map_err(|_| format!("{k} is not a step of this machine"))
}

/// `I/N`, 0 <= I < N.
fn shard(s: &str) -> Result<Shard, String> {
    let (i, n) = super::shard_arg(s)?;
    Shard::new(i as usize, n as usize).map_err(|e| e.to_string())
}

/// What an analysis's output shows besides its numbers; a shard's partial
/// document carries it, so that `fdcert merge` prints what `analyze` would.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct Context {
    pub title: String,
    pub discretization: String,
    /// The bounded mode's tolerance; exact when absent.
    pub bound: Option<f64>,
    /// The sampling interval, s.
    pub dt: f64,
    pub components: usize,
    /// Steps chosen with `--at`: drawn as points, not joined by lines.
    pub chosen_steps: bool,
    /// The decision rule in words, when it is not the single threshold test.
    #[serde(default)]
    pub decision: Option<String>,
    /// Which components are intermittent, and the activity window, in words.
    #[serde(default)]
    pub activity: Option<String>,
}

/// What a shard of `analyze --shard` carries in its partial document.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct AnalyzePart {
    pub context: Context,
    pub partial: PartialAnalysis,
}

/// The flags of `analyze` that change a shard's numbers.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ShardOptions {
    /// `--at`.
    at: Option<Vec<usize>>,
}

impl super::partial::Payload for AnalyzePart {
    const COMMAND: &'static str = "analyze";
    type Spec = AnalyzeSpec;
    type Options = ShardOptions;
}

/// The model: an LTI combined system (eq. (11)) or the pitot example (LTV).
#[derive(Debug, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum ModelSpec {
    /// x⁺ = A x + B [u; v; f], r = C x + D [u; v; f] with the input partition given.
    Lti {
        system: StateSpaceSpec,
        /// [start, end) of the known inputs u.
        known: [usize; 2],
        /// [start, end) of the unit-variance noise inputs v.
        noise: [usize; 2],
        /// [start, end) of the fault inputs f.
        fault: [usize; 2],
        /// E[x_0].
        x0: Vec<f64>,
        /// u_k held constant (one value per known input); zero if absent.
        #[serde(default)]
        known_input: Vec<f64>,
    },
    /// A plant (eq. (1): inputs [u, v, f], outputs y) and a residual filter
    /// (eq. (2): inputs [u, y], output r), combined as eq. (11).
    PlantFilter {
        plant: StateSpaceSpec,
        filter: StateSpaceSpec,
        /// Numbers of known inputs u, unit-noise inputs v and fault inputs f of the plant.
        known: usize,
        noise: usize,
        fault: usize,
        /// E[x_0] of the plant, then of the filter.
        x0: Vec<f64>,
        /// u_k held constant (one value per known input); zero if absent.
        #[serde(default)]
        known_input: Vec<f64>,
        /// A time-varying model: from step `from` on, another plant and filter
        /// (of the same sizes); `plant` and `filter` hold before the first.
        #[serde(default)]
        segments: Vec<SegmentSpec>,
    },
    /// The pitot-static probe of Wheeler et al., Sec. IV.
    Pitot {
        #[serde(default = "pitot_dt")]
        dt: f64,
        #[serde(default = "pitot_v")]
        airspeed: f64,
        #[serde(default = "pitot_gamma")]
        gamma_deg: f64,
        #[serde(default = "pitot_h0")]
        h0: f64,
        washout: f64,
        #[serde(default = "pitot_noise")]
        noise_variance: f64,
        #[serde(default = "pitot_zoh")]
        discretization: String,
    },
}

fn pitot_dt() -> f64 {
    0.05
}
fn pitot_v() -> f64 {
    45.0
}
fn pitot_gamma() -> f64 {
    0.5
}
fn pitot_h0() -> f64 {
    200.0
}
fn pitot_noise() -> f64 {
    0.297
}
fn pitot_zoh() -> String {
    "zero-order-hold".into()
}

/// One fail-permanent component; its failure-time law is one of q,
/// mttf_hours and pmf.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ComponentSpec {
    name: String,
    /// Per-step failure probability (a geometric law).
    #[serde(default)]
    q: Option<f64>,
    /// Mean time to failure, hours: the geometric law q = 1 - exp(-dt/MTTF).
    #[serde(default)]
    mttf_hours: Option<f64>,
    /// P(τ = 1), P(τ = 2), …: any law (the rest of the mass fails after the horizon).
    #[serde(default)]
    pmf: Option<Vec<f64>>,
    /// A constant bias on the fault inputs once failed.
    #[serde(default)]
    bias: Option<Vec<f64>>,
    /// A ramp (per step) on the fault inputs once failed.
    #[serde(default)]
    ramp: Option<Vec<f64>>,
    /// An intermittent fault: on at the failure step, then off and on by its own chain.
    #[serde(default)]
    intermittent: Option<IntermittentSpec>,
}

/// `intermittent = { p_off, p_on }`: per-step probabilities of switching off and back on.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct IntermittentSpec {
    p_off: f64,
    p_on: f64,
}

/// The spec of `fdcert analyze`.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct AnalyzeSpec {
    #[serde(default)]
    title: String,
    /// Last step k.
    horizon: usize,
    /// Report every `every` steps (and the last); default 1.
    #[serde(default = "one")]
    every: usize,
    /// Thresholds: a number ε, or a list ε_0, ε_1, … per step (the last held beyond it).
    thresholds: Vec<ThresholdSpec>,
    /// auto, superposition, shift, restricted, general-chain.
    #[serde(default = "auto")]
    algorithm: String,
    /// A bound on every metric (bounded mode); exact when absent.
    #[serde(default)]
    bound: Option<f64>,
    /// A persistence or up-down counter rule on the exceedances, or the windowed
    /// likelihood-ratio test; the single threshold test when absent.
    #[serde(default)]
    decision: Option<DecisionRule>,
    /// With intermittent components: the steps whose on/off activity is
    /// enumerated (the older activity is bounded); 12 when absent.
    #[serde(default)]
    activity_window: Option<usize>,
    model: ModelSpec,
    components: Vec<ComponentSpec>,
}

/// `[[model.segments]]`: the plant and filter from step `from` on.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentSpec {
    from: usize,
    plant: StateSpaceSpec,
    filter: StateSpaceSpec,
}

/// A constant threshold or one per step.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
enum ThresholdSpec {
    Constant(f64),
    Sequence(Vec<f64>),
}

fn one() -> usize {
    1
}
fn auto() -> String {
    "auto".into()
}

fn input(path: &std::path::Path, e: impl std::fmt::Display) -> CliError {
    CliError::Input(format!("{}: {e}", path.display()))
}

/// What an analysis will cost, estimated before it runs.
struct Cost {
    algorithm: Algorithm,
    bounded: bool,
    /// The states of a decision rule's chain (a rule other than the threshold test).
    rule_states: Option<usize>,
    components: usize,
    /// Intermittent components and the activity window.
    intermittent: Option<(usize, usize)>,
    thresholds: usize,
    states: usize,
    inputs: usize,
}

impl Cost {
    /// Normal-tail terms and state updates: Σ over the reported k of (k+1)^ℓ
    /// terms per threshold (exact), (k+1)^(ℓ-1) outer combinations of some
    /// 64-term leaves (bounded), times k simulated steps per tuple
    /// (restricted); plus superposition's ℓ·K²/2 running-state updates.
    fn work(&self, steps: &[usize]) -> f64 {
        let l = self.components as i32;
        let n2 = (self.states * self.states).max(1) as f64;
        let per_step = |k: usize| {
            let k1 = k as f64 + 1.0;
            match self.algorithm {
                Algorithm::Restricted => k1.powi(l) * k1 * n2,
                Algorithm::GeneralChain => 0.0, // limited by the enumeration itself
                _ if self.bounded => k1.powi(l - 1) * 64.0,
                _ => k1.powi(l),
            }
        };
        let last = steps.last().map_or(0.0, |&k| k as f64 + 1.0);
        if let Some((count, window)) = self.intermittent {
            // Per step: (k+1)^ℓ failure times, 2^min(W, k) patterns per intermittent one; the Markov parameters.
            let per_step = |k: usize| (k as f64 + 1.0).powi(l) * 2f64.powi((window.min(k) * count) as i32) * 4.0;
            return steps.iter().map(|&k| per_step(k)).sum::<f64>() * self.thresholds as f64 + last * last * n2;
        }
        if let Some(states) = self.rule_states {
            // Every tuple's forward pass over the horizon, and the whiteness check's lags.
            return last.powi(l) * last * states as f64 * self.thresholds as f64 + last * last * n2;
        }
        let sums: f64 = steps.iter().map(|&k| per_step(k)).sum::<f64>() * self.thresholds as f64;
        let running = if self.algorithm == Algorithm::Superposition {
            self.components as f64 * last * last / 2.0 * n2
        } else {
            0.0
        };
        sums + running
    }

    /// Bytes: per step k up to the horizon, the system's step (LTV), the
    /// known input, each component's pmf and response, superposition's
    /// running states; per reported step and threshold the metrics; and the
    /// output document (JSON values, then its text), per threshold and per
    /// reported step and threshold.
    fn bytes(&self, horizon: usize, reported: usize) -> f64 {
        let k1 = horizon as f64 + 1.0;
        let system = (self.states + 1) as f64 * (self.states + self.inputs) as f64;
        let per_component = 3.0 + if self.algorithm == Algorithm::Superposition { self.states as f64 } else { 0.0 };
        let thresholds = self.thresholds as f64;
        let document = thresholds * (DOCUMENT_BYTES_PER_THRESHOLD + reported as f64 * DOCUMENT_BYTES_PER_STEP);
        8.0 * (k1 * (system + self.inputs as f64 + self.components as f64 * per_component)
            + reported as f64 * (thresholds * 8.0 + 4.0))
            + document
    }
}

/// The output document's bytes per threshold (its object of 14 keys) and per
/// reported step and threshold (13 numbers, as JSON values and as text):
/// pitot.toml at horizon 10 (2 steps) with 1e5 thresholds peaked at 719 MB
/// with --json (82 MB of text), 7.2 kB per threshold.
const DOCUMENT_BYTES_PER_THRESHOLD: f64 = 2400.0;
const DOCUMENT_BYTES_PER_STEP: f64 = 2400.0;

/// The activity window when the spec gives none: 2^12 on/off patterns per failure time.
const DEFAULT_ACTIVITY_WINDOW: usize = 12;

/// Runs the command.
pub(crate) fn run(session: &Session, a: &AnalyzeArgs) -> Result<(), CliError> {
    let spec: AnalyzeSpec = session.load_spec(&a.spec).map_err(|e| CliError::Input(e.to_string()))?;
    let bad = |m: String| input(&a.spec, m);
    let algorithm = match spec.algorithm.as_str() {
        "auto" => Algorithm::Auto,
        "superposition" => Algorithm::Superposition,
        "shift" => Algorithm::Shift,
        "restricted" => Algorithm::Restricted,
        "general-chain" => Algorithm::GeneralChain,
        other => {
            return Err(bad(format!(
                "algorithm = {other:?}: must be auto, superposition, shift, restricted or general-chain"
            )));
        }
    };
    if spec.every == 0 {
        return Err(bad("every = 0: must be at least 1".into()));
    }
    let precision = match spec.bound {
        Some(tol) if !(fdcert_faultchain::MIN_TOLERANCE..1.0).contains(&tol) => {
            return Err(bad(format!(
                "bound = {tol:e}: must be in [1e-12, 1) (every metric's own evaluation errs by up to 1e-12 of its \
                 value, so no smaller bound can be honoured; omit bound for the exact sums)"
            )));
        }
        Some(tol) => Precision::Bounded { tol },
        None => Precision::Exact,
    };
    if let Some(rule) = &spec.decision {
        rule.check().map_err(|e| bad(e.to_string()))?;
        if rule.states().is_some() && (spec.bound.is_some() || algorithm != Algorithm::Auto || a.shard.is_some()) {
            return Err(bad(
                "[decision]: a persistence or counter rule runs its own exact sums; remove bound and algorithm, \
                 and run it without --shard"
                    .into(),
            ));
        }
    }
    // The sample time, for failure laws given by their MTTF.
    let model_dt = match &spec.model {
        ModelSpec::Lti { system, .. } => system.dt,
        ModelSpec::PlantFilter { plant, .. } => plant.dt,
        ModelSpec::Pitot { dt, .. } => *dt,
    };
    let components = spec
        .components
        .iter()
        .map(|c| {
            let signal = match (&c.bias, &c.ramp) {
                (Some(b), None) => FaultSignal::Bias(b.clone()),
                (None, Some(r)) => FaultSignal::Ramp(r.clone()),
                _ => return Err(bad(format!("component {:?}: give exactly one of bias or ramp", c.name))),
            };
            let law = match (c.q, c.mttf_hours, &c.pmf) {
                (Some(q), None, None) => FailureLaw::geometric(q),
                (None, Some(mttf), None) => FailureLaw::from_mttf(mttf * 3600.0, model_dt),
                (None, None, Some(pmf)) => FailureLaw::pmf(pmf.clone()),
                _ => return Err(bad(format!("component {:?}: give exactly one of q, mttf_hours or pmf", c.name))),
            }
            .map_err(|e| bad(format!("component {:?}: {e}", c.name)))?;
            let activity = match &c.intermittent {
                Some(i) => Activity::Intermittent { p_off: i.p_off, p_on: i.p_on },
                None => Activity::Permanent,
            };
            Ok(FaultComponent { name: c.name.clone(), law, signal, activity })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let intermittent = components.iter().filter(|c| c.activity != Activity::Permanent).count();
    let activity_window = match (intermittent, spec.activity_window) {
        (0, Some(w)) => return Err(bad(format!("activity_window = {w}: no component is intermittent"))),
        (0, None) => None,
        (_, w) => Some(w.unwrap_or(DEFAULT_ACTIVITY_WINDOW)),
    };
    if intermittent > 0 && (spec.decision.is_some() || spec.bound.is_some() || algorithm != Algorithm::Auto) {
        return Err(bad("intermittent components: threshold tests only, by their own windowed sums; remove \
             [decision], bound and algorithm"
            .into()));
    }
    if intermittent > 0 && a.shard.is_some() {
        return Err(bad("intermittent components: --shard is not supported; run the analysis whole".into()));
    }
    // The list of reported steps itself, before it is built (the analysis is estimated below).
    let reported = spec.horizon as f64 / spec.every as f64 + 2.0;
    session.check("the reported steps", 0.0, 8.0 * reported)?;
    let steps: Vec<usize> = match &a.at {
        Some(at) => {
            let list = || at.iter().map(usize::to_string).collect::<Vec<_>>().join(",");
            if let Some(w) = at.windows(2).find(|w| w[1] <= w[0]) {
                return Err(CliError::Input(format!(
                    "--at {}: the steps must be strictly increasing ({} follows {})",
                    list(),
                    w[1],
                    w[0]
                )));
            }
            if let Some(&k) = at.iter().find(|&&k| k > spec.horizon) {
                return Err(CliError::Input(format!(
                    "--at {}: step {k} is beyond the horizon (steps in 0..={})",
                    list(),
                    spec.horizon
                )));
            }
            at.clone()
        }
        None => {
            let mut s: Vec<usize> = (0..=spec.horizon).step_by(spec.every).collect();
            if s.last() != Some(&spec.horizon) {
                s.push(spec.horizon);
            }
            s
        }
    };
    let thresholds: Vec<Threshold> = spec
        .thresholds
        .iter()
        .map(|t| match t {
            ThresholdSpec::Constant(e) => Threshold::Constant(*e),
            ThresholdSpec::Sequence(v) => Threshold::Sequence(v.clone()),
        })
        .collect();
    let bar = session.progress("steps", steps.len() as u64, a.json || a.shard.is_some());
    let report = |done: usize, total: usize| bar.set(done as u64, total as u64);
    let options = AnalysisOptions { algorithm, precision, progress: Some(&report) };
    let cost = Cost {
        algorithm: match (algorithm, &spec.model) {
            (Algorithm::Auto, ModelSpec::Pitot { .. }) => Algorithm::Superposition,
            (Algorithm::Auto, ModelSpec::PlantFilter { segments, .. }) if !segments.is_empty() => {
                Algorithm::Superposition
            }
            (Algorithm::Auto, _) => Algorithm::Shift,
            (a, _) => a,
        },
        bounded: spec.bound.is_some(),
        rule_states: spec.decision.and_then(|r| r.states()),
        components: components.len(),
        intermittent: activity_window.map(|w| (intermittent, w)),
        thresholds: thresholds.len(),
        states: match &spec.model {
            ModelSpec::Lti { system, .. } => system.a.len(),
            ModelSpec::PlantFilter { plant, filter, .. } => plant.a.len() + filter.a.len(),
            ModelSpec::Pitot { .. } => 2,
        } + match spec.decision {
            Some(DecisionRule::WindowedLikelihoodRatio { window }) => window - 1,
            _ => 0,
        },
        // Inputs of the combined system: [u, v, f] (the filter's y is internal).
        inputs: match &spec.model {
            ModelSpec::Lti { system, .. } => system.b.first().map_or(0, Vec::len),
            ModelSpec::PlantFilter { plant, .. } => plant.b.first().map_or(0, Vec::len),
            ModelSpec::Pitot { .. } => 6,
        },
    };
    if let Some(&last) = steps.last()
        && last <= spec.horizon
    {
        session.check("this analysis", cost.work(&steps), cost.bytes(spec.horizon, steps.len()))?;
    }
    let request = Request {
        components: &components,
        decision: spec.decision.as_ref(),
        thresholds: &thresholds,
        steps: &steps,
        options: &options,
        activity_window,
        shard: a.shard,
        validate: a.validate.map(|runs| (runs, a.seed)),
        quiet: a.json || a.shard.is_some(),
    };
    if let Some(runs) = a.validate {
        // Per run and step: a state update and the residual (n (n + m) products each), per threshold a decision.
        let per_step = (cost.states * (cost.states + cost.inputs) + cost.thresholds) as f64;
        let last = steps.last().map_or(0.0, |&k| k as f64 + 1.0);
        session.check(
            "the validation",
            runs as f64 * last * per_step,
            32.0 * (steps.len() * cost.thresholds) as f64,
        )?;
    }
    let ((result, simulation), dt, discretization) = match &spec.model {
        ModelSpec::Lti { system, known, noise, fault, x0, known_input } => {
            let sys = system.build().map_err(|e| bad(e.to_string()))?;
            let x0 = initial_state(&[system], x0, sys.n_states()).map_err(bad)?;
            // The known input's rows are allocated from the range: it must lie within the inputs first.
            if known[0] > known[1] || known[1] > sys.n_inputs() {
                return Err(bad(format!(
                    "model.known = [{}, {}]: must be [start, end) with start <= end <= {} (the system's inputs)",
                    known[0],
                    known[1],
                    sys.n_inputs()
                )));
            }
            require_known_input(known[1] - known[0], known_input).map_err(bad)?;
            let u =
                Mat::from_fn(known[1] - known[0], spec.horizon + 1, |i, _| known_input.get(i).copied().unwrap_or(0.0));
            let det = Detector {
                system: &sys,
                known: known[0]..known[1],
                noise: noise[0]..noise[1],
                fault: fault[0]..fault[1],
                x0,
                known_input: u,
            };
            let r = sums(session, &det, &request).map_err(|e| bad(e.to_string()))?;
            (r, sys.dt(), "given (discrete-time LTI)".to_string())
        }
        ModelSpec::PlantFilter { plant, filter, known, noise, fault, x0, known_input, segments } => {
            // Eq. (11) for one plant and filter; `name` says which in an error.
            let combined = |plant: &StateSpaceSpec, filter: &StateSpaceSpec, name: &str| {
                let (p, f) = (
                    plant.build().map_err(|e| bad(format!("{name}plant: {e}")))?,
                    filter.build().map_err(|e| bad(format!("{name}filter: {e}")))?,
                );
                if known.checked_add(*noise).and_then(|s| s.checked_add(*fault)) != Some(p.n_inputs()) {
                    return Err(bad(format!(
                        "{name}model.known + noise + fault = {known} + {noise} + {fault}: must be the plant's {} inputs",
                        p.n_inputs()
                    )));
                }
                combined_system(&p, &f, *known).map_err(|e| bad(format!("{name}{e}")))
            };
            // One segment is an LTI system, analysed by shifting as before.
            let mut pieces = vec![(0, combined(plant, filter, "")?)];
            for (i, seg) in segments.iter().enumerate() {
                pieces.push((seg.from, combined(&seg.plant, &seg.filter, &format!("segments[{i}]: "))?));
            }
            let dt = pieces[0].1.dt();
            let sys = PiecewiseSystem::new(pieces).map_err(|e| bad(format!("segments: {e}")))?;
            let specs: Vec<&StateSpaceSpec> =
                [plant, filter].into_iter().chain(segments.iter().flat_map(|s| [&s.plant, &s.filter])).collect();
            let x0 = initial_state(&specs, x0, sys.n_states()).map_err(bad)?;
            require_known_input(*known, known_input).map_err(bad)?;
            let u = Mat::from_fn(*known, spec.horizon + 1, |i, _| known_input.get(i).copied().unwrap_or(0.0));
            let det = Detector {
                system: &sys,
                known: 0..*known,
                noise: *known..known + noise,
                fault: known + noise..known + noise + fault,
                x0,
                known_input: u,
            };
            let r = sums(session, &det, &request).map_err(|e| bad(e.to_string()))?;
            let what = if segments.is_empty() {
                "given (discrete-time plant and filter)"
            } else {
                "given (discrete-time plant and filter, time-varying by segments)"
            };
            (r, dt, what.to_string())
        }
        ModelSpec::Pitot { dt, airspeed, gamma_deg, h0, washout, noise_variance, discretization } => {
            let disc = match discretization.as_str() {
                "zero-order-hold" => Discretization::ZeroOrderHold,
                "forward-euler" => Discretization::ForwardEuler,
                other => {
                    return Err(bad(format!("discretization = {other:?}: must be zero-order-hold or forward-euler")));
                }
            };
            let ex = PitotExample {
                dt: *dt,
                airspeed: *airspeed,
                gamma_deg: *gamma_deg,
                h0: *h0,
                washout: *washout,
                noise_variance: *noise_variance,
                discretization: disc,
                ..crate::examples::pitot::PAPER
            };
            let model = ex.model(spec.horizon).map_err(|e| bad(e.to_string()))?;
            let r = sums(session, &model.detector(), &request).map_err(|e| bad(e.to_string()))?;
            (r, *dt, disc.name().to_string())
        }
    };
    let context = Context {
        title: spec.title.clone(),
        discretization,
        bound: spec.bound,
        dt,
        components: components.len(),
        chosen_steps: a.at.is_some(),
        decision: spec.decision.map(|r| r.describe()),
        activity: activity_window.map(|w| {
            let named: Vec<String> = components
                .iter()
                .filter_map(|c| match c.activity {
                    Activity::Intermittent { p_off, p_on } => {
                        Some(format!("{:?} (off {p_off}, on {p_on} per step)", c.name))
                    }
                    Activity::Permanent => None,
                })
                .collect();
            format!(
                "intermittent: {}; the on/off activity of the last {w} steps is enumerated, the older bounded",
                named.join(", ")
            )
        }),
    };
    match result {
        Sums::Whole(result) => show(session, &context, &result, simulation.as_ref(), a.json, a.out.as_deref()),
        Sums::Part(partial) => {
            let options = ShardOptions { at: a.at.clone() };
            super::partial::PartialDocument::new(&a.spec, spec, options, AnalyzePart { context, partial })?
                .emit(session)
        }
    }
}

/// The whole analysis, or one shard's part of it.
enum Sums {
    Whole(Analysis),
    Part(PartialAnalysis),
}

/// What every model's analysis is asked for, besides the detector.
struct Request<'r> {
    components: &'r [FaultComponent],
    decision: Option<&'r DecisionRule>,
    thresholds: &'r [Threshold],
    steps: &'r [usize],
    options: &'r AnalysisOptions<'r>,
    /// With intermittent components: the activity window of `analyze_intermittent`.
    activity_window: Option<usize>,
    shard: Option<Shard>,
    /// `--validate`: runs and seed of the simulation.
    validate: Option<(u64, u64)>,
    /// No progress bars (JSON or partial output).
    quiet: bool,
}

fn sums<D: fdcert_linsys::Dynamics + Sync>(
    session: &Session,
    det: &Detector<'_, D>,
    r: &Request<'_>,
) -> Result<(Sums, Option<Simulation>), fdcert_faultchain::FaultChainError> {
    let simulation = r
        .validate
        .map(|(runs, seed)| {
            let bar = session.progress("simulated runs", runs, r.quiet);
            let report = |done: u64, total: u64| bar.set(done, total);
            simulate_metrics_observed(det, r.components, r.decision, r.thresholds, r.steps, runs, seed, Some(&report))
        })
        .transpose()?;
    if let Some(&DecisionRule::WindowedLikelihoodRatio { window }) = r.decision {
        // A threshold test on the window mean: every option of the threshold analysis applies.
        let windowed = WindowedDetector::new(det, window)?;
        let (whole, _) = sums(session, &windowed.detector(), &Request { decision: None, validate: None, ..*r })?;
        return Ok((whole, simulation));
    }
    if let Some(window) = r.activity_window {
        let whole = analyze_intermittent(det, r.components, r.thresholds, r.steps, window)?;
        return Ok((Sums::Whole(whole), simulation));
    }
    let whole = match (r.decision, r.shard) {
        (Some(rule), _) => Sums::Whole(analyze_rule(det, r.components, rule, r.thresholds, r.steps)?),
        (None, None) => Sums::Whole(analyze(det, r.components, r.thresholds, r.steps, r.options)?),
        (None, Some(s)) => Sums::Part(analyze_shard(det, r.components, r.thresholds, r.steps, r.options, s)?),
    };
    Ok((whole, simulation))
}

/// `validation`: the simulated intervals beside the metrics, and whether every metric lies in its interval.
fn validation_json(sim: &Simulation, result: &Analysis) -> serde_json::Value {
    let series =
        |steps: &[fdcert_faultchain::SimulatedStep],
         pick: fn(&fdcert_faultchain::SimulatedStep) -> fdcert_faultchain::SimulatedProbability| {
            let p: Vec<_> = steps.iter().map(pick).collect();
            json!({
                "value": p.iter().map(|x| x.value).collect::<Vec<_>>(),
                "ci_low": p.iter().map(|x| x.ci_low).collect::<Vec<_>>(),
                "ci_high": p.iter().map(|x| x.ci_high).collect::<Vec<_>>(),
            })
        };
    let misses = sim.misses(result);
    json!({
        "method": "Monte Carlo simulation of the detector: failure times from their laws, noise N(0, I), Clopper–Pearson intervals",
        "runs": sim.runs,
        "seed": sim.seed,
        "confidence_each": sim.confidence,
        "outside": misses,
        "agrees": misses == 0,
        "thresholds": sim.thresholds.iter().map(|steps| json!({
            "p_tn": series(steps, |s| s.p_tn),
            "p_fp": series(steps, |s| s.p_fp),
            "p_fn": series(steps, |s| s.p_fn),
            "p_tp": series(steps, |s| s.p_tp),
        })).collect::<Vec<_>>(),
    })
}

/// Each metric's kind: "exact", or "bracket" where some step's value is a
/// point of a rigorous bracket (`bounds` then has the ends).
fn metric_kinds(s: &ThresholdSeries) -> serde_json::Value {
    let kind = |exact: bool| if exact { "exact" } else { "bracket" };
    let failed = kind(s.steps.iter().all(|m| m.error_bound == 0.0));
    let healthy = kind(s.steps.iter().all(|m| m.healthy_error_bound == 0.0));
    json!({ "p_tn": healthy, "p_fp": healthy, "p_f": healthy, "p_fn": failed, "p_tp": failed, "p_d": failed })
}

/// `bounds`: the lower and upper ends of every metric's bracket per step
/// (P^D at the steps `p_d_k`), from [`fdcert_faultchain::StepMetrics::brackets`].
fn bounds_json(result: &Analysis, s: &ThresholdSeries) -> serde_json::Value {
    let brackets: Vec<MetricBrackets> = s.steps.iter().zip(&result.p_h1).map(|(m, &p)| m.brackets(p)).collect();
    let ends = |pick: fn(&MetricBrackets) -> Option<Bracket>| {
        let b: Vec<Bracket> = brackets.iter().filter_map(pick).collect();
        json!({
            "lower": b.iter().map(|b| b.lower()).collect::<Vec<_>>(),
            "upper": b.iter().map(|b| b.upper()).collect::<Vec<_>>(),
        })
    };
    json!({
        "p_tn": ends(|b| Some(b.p_tn)),
        "p_fp": ends(|b| Some(b.p_fp)),
        "p_fn": ends(|b| Some(b.p_fn)),
        "p_tp": ends(|b| Some(b.p_tp)),
        "p_d": ends(|b| b.p_d),
        "p_f": ends(|b| Some(b.p_f)),
    })
}

/// The widest half-widths of the brackets over every step and threshold, of
/// P^TN and P^FP, P^FN and P^TP, P^D, P^F; `None` when every metric is exact.
fn widest_half_widths(result: &Analysis) -> Option<[f64; 4]> {
    let mut widest = [0.0f64; 4];
    let mut bracketed = false;
    for s in &result.thresholds {
        for (m, &p) in s.steps.iter().zip(&result.p_h1) {
            bracketed |= !m.is_exact();
            let b = m.brackets(p);
            let half = |b: Bracket| 0.5 * (b.upper() - b.lower());
            let d = b.p_d.map_or(0.0, half);
            for (w, h) in
                widest.iter_mut().zip([half(b.p_tn).max(half(b.p_fp)), half(b.p_fn).max(half(b.p_tp)), d, half(b.p_f)])
            {
                *w = w.max(h);
            }
        }
    }
    bracketed.then_some(widest)
}

/// Prints (table or `--json`) and writes (`--out`) an analysis.
pub(super) fn show(
    session: &Session,
    context: &Context,
    result: &Analysis,
    simulation: Option<&Simulation>,
    json: bool,
    out: Option<&std::path::Path>,
) -> Result<(), CliError> {
    let dt = context.dt;
    let discretization = &context.discretization;
    let precision = match context.bound {
        Some(tol) => Precision::Bounded { tol },
        None => Precision::Exact,
    };
    if let Some(dir) = out {
        write_outputs(session, dir, context, result)?;
    }
    if json {
        let doc = json!({
            "reference": crate::papers::WHEELER.json(),
            "title": context.title,
            "algorithm": result.algorithm.name(),
            "discretization": discretization,
            "precision": match precision { Precision::Exact => json!("exact"), Precision::Bounded { tol } => json!({ "bound": tol }) },
            "decision": context.decision.as_deref().unwrap_or("threshold test |r_k| > ε_k"),
            "activity": context.activity.as_deref().unwrap_or("every fault permanent"),
            "thresholds": result.thresholds.iter().map(|s| json!({
                // A constant ε, or ε_k at the reported steps.
                "eps": match &s.threshold {
                    Threshold::Constant(e) => json!(e),
                    Threshold::Sequence(_) => json!(result.k.iter().map(|&k| s.threshold.at(k)).collect::<Vec<_>>()),
                },
                "k": result.k,
                "t_s": result.k.iter().map(|&k| k as f64 * dt).collect::<Vec<_>>(),
                "p_tn": s.steps.iter().map(|m| m.p_tn).collect::<Vec<_>>(),
                "p_fp": s.steps.iter().map(|m| m.p_fp).collect::<Vec<_>>(),
                "p_fn": s.steps.iter().map(|m| m.p_fn).collect::<Vec<_>>(),
                "p_tp": s.steps.iter().map(|m| m.p_tp).collect::<Vec<_>>(),
                // P^D is undefined while P(H_1,k) = 0: listed only where defined, with its steps.
                "p_d": s.steps.iter().filter_map(|m| m.p_d).collect::<Vec<_>>(),
                "p_d_k": result.k.iter().zip(&s.steps).filter(|(_, m)| m.p_d.is_some()).map(|(k, _)| k).collect::<Vec<_>>(),
                "p_f": s.steps.iter().map(|m| m.p_f).collect::<Vec<_>>(),
                "error_bound": s.steps.iter().map(|m| m.error_bound).collect::<Vec<_>>(),
                "error_bound_healthy": s.steps.iter().map(|m| m.healthy_error_bound).collect::<Vec<_>>(),
                "kind": metric_kinds(s),
                "mean": result.mean,
                "std": result.std,
            })).collect::<Vec<_>>(),
            "p_h1": result.p_h1,
        });
        let mut doc = doc;
        for (t, s) in doc["thresholds"].as_array_mut().into_iter().flatten().zip(&result.thresholds) {
            if s.steps.iter().any(|m| !m.is_exact()) {
                t["bounds"] = bounds_json(result, s);
            }
        }
        if precision == Precision::Exact && result.thresholds.iter().flat_map(|s| &s.steps).any(|m| !m.is_exact()) {
            doc["precision"] = json!("bracketed");
        }
        if let Some(sim) = simulation {
            doc["validation"] = validation_json(sim, result);
        }
        session.emit_json(&doc)?;
    } else {
        if !context.title.is_empty() {
            println!("{}", context.title);
        }
        let plural = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        let bound = match precision {
            Precision::Exact => None,
            Precision::Bounded { tol } => Some(tol),
        };
        println!(
            "metrics of Wheeler et al.: {} algorithm, {discretization}, {}, {}{}",
            result.algorithm.name(),
            plural(context.components, "component", "components"),
            plural(result.k.len(), "step", "steps"),
            bound.map_or(String::new(), |b| format!(", bounded: every number within {b:e}"))
        );
        if let Some(sim) = simulation {
            let checked = 4 * sim.k.len() * sim.thresholds.len();
            let misses = sim.misses(result);
            println!(
                "  Monte Carlo check ({} runs, seed {}, intervals holding together with 95 %): {}",
                sim.runs,
                sim.seed,
                if misses == 0 {
                    format!("all {checked} metrics inside their intervals (agrees)")
                } else {
                    format!(
                        "{misses} of {checked} metrics outside their intervals (DISAGREES; --json has the intervals)"
                    )
                }
            );
        }
        if let Some(activity) = &context.activity {
            println!("  {activity}");
        }
        if let Some(rule) = &context.decision {
            println!("  alarm A_k: {rule} (P^FP, P^TP, P^D, P^F are of the alarm)");
        }
        if let Some(widths) = widest_half_widths(result) {
            let why = match (&context.activity, &context.decision) {
                (Some(_), _) => "the activity before the window is bounded (a longer activity_window narrows them)",
                (None, Some(_)) if bound.is_none() => "the rule on a correlated residual is bounded",
                _ => "the sums are bounded",
            };
            println!(
                "  bracketed, {why}: each number lies in a rigorous bracket of half-width at most \
                 {:.1e} (P^TN, P^FP), {:.1e} (P^FN, P^TP), {:.1e} (P^D), {:.1e} (P^F) (--json: thresholds[].bounds)",
                widths[0], widths[1], widths[2], widths[3]
            );
        }
        // A probability as a table cell: 0 and 1 plainly, below a bounded run's resolution as "< bound".
        let cell = |p: f64| -> String {
            match bound {
                Some(b) if p < b => format!("< {b:.0e}"),
                _ => super::probability_cell(p),
            }
        };
        let stride = result.k.len().div_ceil(12).max(1);
        if stride > 1 {
            println!("  (every {stride}th of {} steps; --json or --out for all)", result.k.len());
        }
        for s in &result.thresholds {
            match &s.threshold {
                Threshold::Constant(e) => println!("  ε = {e}"),
                Threshold::Sequence(v) => {
                    let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &e| (a.min(e), b.max(e)));
                    println!("  ε_k time-varying, {lo} to {hi} over {} steps (the last held beyond)", v.len());
                }
            }
            println!(
                "  {:>8} {:>10} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11}",
                "k", "t, s", "P^TN", "P^FP", "P^FN", "P^TP", "P^D", "P^F"
            );
            for (i, m) in s.steps.iter().enumerate().step_by(stride) {
                println!(
                    "  {:>8} {:>10.2} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11}",
                    result.k[i],
                    result.k[i] as f64 * dt,
                    cell(m.p_tn),
                    cell(m.p_fp),
                    cell(m.p_fn),
                    cell(m.p_tp),
                    m.p_d.map_or("-".into(), cell),
                    cell(m.p_f)
                );
            }
        }
    }
    Ok(())
}

fn write_outputs(session: &Session, dir: &std::path::Path, context: &Context, a: &Analysis) -> Result<(), CliError> {
    let (title, dt) = (context.title.as_str(), context.dt);
    let (pd, pf) = if context.chosen_steps { (Stroke::Dots, Stroke::Rings) } else { (Stroke::Solid, Stroke::Dashed) };
    let out = |e: crate::figure::OutputError| CliError::Input(e.to_string());
    std::fs::create_dir_all(dir).map_err(|e| CliError::Input(format!("cannot create {}: {e}", dir.display())))?;
    let mut header = vec!["k".to_string(), "t_s".into(), "mean".into(), "std".into(), "p_h1".into()];
    // Columns named by their threshold: p_tn_eps_2, p_fp_eps_2, … (an empty p_d where P^D is undefined).
    for (j, s) in a.thresholds.iter().enumerate() {
        let eps = match &s.threshold {
            Threshold::Constant(e) => format!("{e}"),
            Threshold::Sequence(_) => format!("seq{j}"),
        };
        for n in ["p_tn", "p_fp", "p_fn", "p_tp", "p_d", "p_f", "error_bound", "error_bound_healthy"] {
            header.push(format!("{n}_eps_{eps}"));
        }
    }
    let rows: Vec<Vec<f64>> =
        a.k.iter()
            .enumerate()
            .map(|(i, &k)| {
                let mut r = vec![k as f64, k as f64 * dt, a.mean[i], a.std[i], a.p_h1[i]];
                for s in &a.thresholds {
                    let m = s.steps[i];
                    r.extend([
                        m.p_tn,
                        m.p_fp,
                        m.p_fn,
                        m.p_tp,
                        m.p_d.unwrap_or(f64::NAN),
                        m.p_f,
                        m.error_bound,
                        m.healthy_error_bound,
                    ]);
                }
                r
            })
            .collect();
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    session.wrote([write_csv(&dir.join("metrics.csv"), &header, &rows).map_err(out)?]);
    let t_end = a.k.last().copied().unwrap_or(0) as f64 * dt;
    let series: Vec<Series> = a
        .thresholds
        .iter()
        .enumerate()
        .flat_map(|(j, s)| {
            let pts = |f: fn(&fdcert_faultchain::StepMetrics) -> f64| -> Vec<(f64, f64)> {
                a.k.iter().zip(&s.steps).map(|(&k, m)| (k as f64 * dt, f(m))).collect()
            };
            let eps = match &s.threshold {
                Threshold::Constant(e) => format!("ε = {e}"),
                Threshold::Sequence(v) => format!("ε_k from {}", v[0]),
            };
            [
                Series {
                    name: format!("P^D, {eps}"),
                    // P^D is undefined while no failure is possible (P(H1, k) = 0): not drawn there.
                    points: a.k.iter().zip(&s.steps).filter_map(|(&k, m)| m.p_d.map(|d| (k as f64 * dt, d))).collect(),
                    color: j,
                    stroke: pd,
                },
                Series { name: format!("P^F, {eps}"), points: pts(|m| m.p_f), color: j, stroke: pf },
            ]
        })
        .collect();
    let fig = Figure {
        panels: vec![Panel {
            title: if title.is_empty() { "Detection and false-alarm probability".into() } else { title.into() },
            x: Axis { label: "time, s".into(), range: (0.0, t_end.max(dt)), scale: Scale::Linear },
            y: Axis { label: "probability".into(), range: (0.0, 1.0), scale: Scale::Linear },
            series,
            markers: vec![],
        }],
        panel_size: (900, 560),
    };
    session.wrote(fig.write(dir, "metrics").map_err(out)?);
    Ok(())
}

/// `model.known_input` holds one value per known input, or none (all zero).
fn require_known_input(known: usize, given: &[f64]) -> Result<(), String> {
    if given.is_empty() || given.len() == known {
        return Ok(());
    }
    Err(format!(
        "model.known_input has {} values but model.known gives {known} known inputs: give one value per known input, \
         or none (zero)",
        given.len()
    ))
}

/// E[x_0] as the spec gives it; zeros when a system is a descriptor system
/// (with `e`), whose state-space form has other states: only x_0 = 0 carries over.
fn initial_state(systems: &[&StateSpaceSpec], x0: &[f64], states: usize) -> Result<Vec<f64>, String> {
    if systems.iter().all(|s| s.e.is_none()) {
        return Ok(x0.to_vec());
    }
    match x0.iter().find(|v| **v != 0.0) {
        Some(v) => Err(format!(
            "model.x0 has {v}: with a descriptor system (e given) the state starts at 0, as its state-space form \
             has other states"
        )),
        None => Ok(vec![0.0; states]),
    }
}
