//! `fdcert certify SPEC`: from a residual generator, its fault, a threshold
//! test, the timing and a duplex architecture to P_S,N per hour, with every
//! number labelled exact, upper bound or estimate, a requirement verdict, and
//! optionally a rare-event validation.

use super::Session;
use super::partial::{PartialDocument, Payload};
use super::{CliError, fixed, num};
use crate::spec::CertifySpec;
use fdcert_certify::{
    BATCH, Certification, CertifyError, Design, Estimate, Kind, Metric, Problem, ResidualClass, Validation,
    ValidationOptions, ValidationPart, Verdict, merge_validation, open_psa, validate_observed, validate_shard,
    validation_work,
};
use fdcert_reliability::IntervalTerms;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// Arguments of `fdcert certify`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = super::schema::CERTIFY)]
pub struct CertifyArgs {
    /// The spec file (TOML, or JSON with a .json extension); see examples/certify_*.toml.
    pub(super) spec: PathBuf,
    /// Print a JSON document instead of a table.
    #[arg(long)]
    pub(super) json: bool,
    /// Write report.md, report.html, CSV tables and SVG/PNG figures into this directory.
    #[arg(long, value_name = "DIR")]
    pub(super) out: Option<PathBuf>,
    /// Write the window's fault tree, with the FDI metrics as basic events, to this file in the
    /// Open-PSA Model Exchange Format (for SCRAM, XFTA or any MEF tool).
    #[arg(long, value_name = "FILE", conflicts_with = "shard")]
    pub(super) open_psa: Option<PathBuf>,
    /// Validate by importance sampling with at most this many samples per estimator (e.g. 2e4).
    #[arg(long, value_name = "SAMPLES", value_parser = super::count_from_1)]
    pub(super) validate: Option<u64>,
    /// The validation's seed.
    #[arg(long, default_value_t = 1, value_parser = super::count, requires = "validate")]
    pub(super) seed: u64,
    /// Stop each validation estimator once its 95 % half-width is at most this fraction of it.
    #[arg(long, value_name = "REL", value_parser = super::positive, requires = "validate")]
    pub(super) validate_rel: Option<f64>,
    /// Draw only shard I of N (0-based) of the validation's batches and print its
    /// partial JSON document; `fdcert merge` joins the N parts bit for bit.
    #[arg(long, value_name = "I/N", value_parser = super::shard_arg, requires = "validate",
          conflicts_with_all = ["json", "out", "validate_rel"])]
    pub(super) shard: Option<(u64, u64)>,
}

/// What a certify run produced, for the table, the JSON and the report.
pub(super) struct Outcome {
    pub(super) spec: CertifySpec,
    pub(super) problem: Problem,
    pub(super) at: Certification,
    pub(super) design: Option<Design>,
    pub(super) validation: Option<Validation>,
}

fn input(path: &Path, e: CertifyError) -> CliError {
    CliError::Input(format!("{}: {e}", path.display()))
}

/// Runs the command.
pub(crate) fn run(session: &Session, args: &CertifyArgs) -> Result<(), CliError> {
    let spec: CertifySpec = session.load_spec(&args.spec).map_err(|e| CliError::Input(e.to_string()))?;
    let (problem, at, design) = certification(session, &spec, &args.spec)?;
    if let Some(file) = &args.open_psa {
        let name = args.spec.file_stem().map_or("fdcert".into(), |s| s.to_string_lossy().into_owned());
        let text = open_psa(&at, &name);
        crate::figure::replace_file(file, |tmp| std::fs::write(tmp, &text).map_err(|e| e.to_string()))
            .map_err(|e| CliError::Input(format!("--open-psa {}: {}", file.display(), e.message)))?;
    }
    let options =
        args.validate.map(|samples| ValidationOptions { samples, seed: args.seed, rel_target: args.validate_rel });
    if let Some(o) = &options {
        let work = validation_work(&problem, o.samples).map_err(|e| input(&args.spec, e))?;
        session.check("the validation", work, 64.0 * 4e6)?;
    }
    if let (Some((index, count)), Some(o)) = (args.shard, &options) {
        let partial = validate_shard(&problem, at.threshold, o, index, count).map_err(|e| input(&args.spec, e))?;
        // The spec itself travels with the part, so that `fdcert merge` needs nothing else.
        let flags = ShardOptions { validate: o.samples, seed: o.seed };
        return PartialDocument::new(&args.spec, spec, flags, partial)?.emit(session);
    }
    let validation = match &options {
        None => None,
        Some(o) => {
            let bar = session.progress("validation batches", 3 * o.samples.div_ceil(BATCH).max(2), args.json);
            let report = |done: u64, total: u64| bar.set(done, total);
            Some(validate_observed(&problem, at.threshold, o, Some(&report)).map_err(|e| input(&args.spec, e))?)
        }
    };
    show(session, Outcome { spec, problem, at, design, validation }, args.json, args.out.as_deref())
}

/// The flags of `certify` that change a validation shard's numbers.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ShardOptions {
    /// `--validate`: samples per estimator.
    validate: u64,
    /// `--seed`.
    seed: u64,
}

impl Payload for ValidationPart {
    const COMMAND: &'static str = "certify";
    type Spec = CertifySpec;
    type Options = ShardOptions;
}

/// `fdcert merge` of `certify --shard` parts: the certification of their spec
/// with the validation joined from every part.
pub(super) fn merge(
    session: &Session,
    docs: &[(PathBuf, Value)],
    json: bool,
    out: Option<&Path>,
) -> Result<(), CliError> {
    let mut parts = super::partial::read_all::<ValidationPart>(docs)?;
    let name = PathBuf::from(&parts[0].spec_name);
    let (problem, at, design) = certification(session, &parts[0].spec, &name)?;
    let ShardOptions { validate: samples, seed } = parts[0].options;
    let options = ValidationOptions { samples, seed, rel_target: None };
    let payloads: Vec<ValidationPart> = parts.iter().map(|p| p.payload.clone()).collect();
    let validation = merge_validation(&problem, at.threshold, &options, &payloads).map_err(|e| match e {
        CertifyError::ShardPart { part, reason } => {
            CliError::Input(format!("{}: payload: {reason}", docs[part].0.display()))
        }
        e => input(&name, e),
    })?;
    let spec = parts.swap_remove(0).spec;
    show(session, Outcome { spec, problem, at, design, validation: Some(validation) }, json, out)
}

/// What a certification will cost, from the spec alone (the problem's own preparation is most of it):
/// at every Δ of the grid (one point without uncertainty) the closed loop, its Lyapunov equation
/// (n³, n the residual's states with a window mean's delay line) and N0 lags and fault means; per
/// threshold evaluated (one, or the optimiser's some 200) each point's N0-frame miss bound; the
/// hardware terms over the N frames.  Calibrated on measured runs (the commit that added it has them).
fn certification_cost(spec: &CertifySpec, frames: f64) -> (f64, f64) {
    let n = (spec.residual.a.len() + spec.decision.window.map_or(0, |w| w.saturating_sub(1))) as f64;
    let parameters = spec.uncertainty.as_ref().map_or(0, |u| u.ranges.len());
    // Beyond its maximum the count is refused by the problem itself, by name.
    let points = spec.analysis.grid_points.min(fdcert_certify::worst_case::MAX_GRID_POINTS);
    let grid = (points as f64).powi(parameters as i32);
    let n0 = spec.timing.n0 as f64;
    let thresholds = if spec.decision.optimize { 200.0 } else { 1.0 };
    let per_point = STATE_CUBE_WORK * n.powi(3) + GRID_POINT_WORK * n0 * (n + 1.0);
    let work = grid * (per_point + thresholds * MISS_BOUND_WORK * n0 * n0) + frames * 2e3;
    let bytes = 8.0 * (STATE_MATRICES * n * n + grid * (4.0 * n0 + n + 16.0)) + frames * 16.0;
    (work, bytes)
}

/// Operations (at the budget's 7e7/s) per n³ of one closed loop's preparation (its LFT and Lyapunov
/// equation): measured 1.9 s at n = 800 and 12.7 s at n = 1600 (certify_iid.toml's fault and timing,
/// 0.01 h, a diagonal A), 0.22 per n³; 2500 states, 55 s, are about 3.9e9.
const STATE_CUBE_WORK: f64 = 0.25;
/// Operations per N0 (n + 1) of one grid point's lags, fault means, miss-bound cells and envelope
/// samples: certify_aileron_duplex.toml (n = 3, N0 = 50) at 0.01 h with a fixed threshold took 0.72 s
/// for 500 grid points, 1.0e5 per point, half of it this part.
const GRID_POINT_WORK: f64 = 250.0;
/// Operations per N0² of one grid point's miss bound at one threshold: the same spec optimised (some
/// 200 thresholds) took 65 s for 500 grid points and 315 s for 2000, 18 per N0².
const MISS_BOUND_WORK: f64 = 20.0;
/// n × n matrices held at once while a closed loop is prepared.
const STATE_MATRICES: f64 = 16.0;

/// The problem of a spec and its certification at the spec's threshold (or the optimised one).
fn certification(
    session: &Session,
    spec: &CertifySpec,
    path: &Path,
) -> Result<(Problem, Certification, Option<Design>), CliError> {
    let t = &spec.timing;
    let frames =
        fdcert_certify::Timing { rate_hz: t.rate_hz, hours: t.hours, n0: t.n0 }.frames().map_err(|e| input(path, e))?;
    let (work, bytes) = certification_cost(spec, frames as f64);
    session.check("the certification", work, bytes)?;
    let problem = spec.problem().map_err(|e| input(path, e))?;
    let (at, design) = match (spec.decision.threshold, spec.decision.optimize) {
        (Some(_), true) => {
            return Err(CliError::Input(format!(
                "{}: [decision] has both threshold and optimize = true: give one",
                path.display()
            )));
        }
        (Some(h), false) => (problem.certify(h).map_err(|e| input(path, e))?, None),
        (None, true) => {
            let d = problem.optimize().map_err(|e| input(path, e))?;
            (d.at.clone(), Some(d))
        }
        (None, false) => {
            return Err(CliError::Input(format!(
                "{}: [decision] needs threshold = H or optimize = true",
                path.display()
            )));
        }
    };
    Ok((problem, at, design))
}

/// Prints (table or `--json`) and writes (`--out`) a certification.
fn show(session: &Session, outcome: Outcome, json: bool, out: Option<&Path>) -> Result<(), CliError> {
    if let Some(dir) = out {
        super::certify_report::write(session, dir, &outcome)?;
    }
    if json {
        session.emit_json(&document(&outcome))
    } else {
        print!("{}", table(&outcome));
        Ok(())
    }
}

pub(super) fn class_name(c: ResidualClass) -> &'static str {
    match c {
        ResidualClass::Independent => "independent frames",
        ResidualClass::FirstOrder => "first order (AR(1))",
        ResidualClass::General => "general (bounds)",
    }
}

/// A number, with its error band where it has one.
pub(super) fn with_band(m: &Metric) -> String {
    if m.rel_error.is_finite() && m.rel_error > 0.0 {
        format!("{:.6e} (± {:.0e} rel.)", m.value, m.rel_error)
    } else {
        format!("{:.6e}", m.value)
    }
}

/// The bracket that holds a number, `[lower, upper]`.
pub(super) fn bracket_text(m: &Metric) -> String {
    let b = m.bracket();
    format!("[{:.4e}, {:.4e}]", b.lower(), b.upper())
}

/// What `false_alarm.gridded_worst` (and worst-case's `third_order_worst`) is: the largest
/// per-Δ bound over the grid points, which bounds the false alarm at every grid point and at no Δ between them.
pub(super) const GRIDDED_KIND: &str = "upper bound at the grid points";
const GRIDDED_METHOD: &str = "the largest per-Δ extended Sidak bound (Hu & Seiler eq. (20); P(|r| > H) for N = 1) over \
     the Δ grid points: a bound on the false alarm at each grid point, not between them, so no bound over the range";

/// An object of the finite entries (a number that does not exist is left out, never null or NaN).
fn finite_entries(entries: &[(&str, f64)]) -> Value {
    Value::Object(entries.iter().filter(|(_, v)| v.is_finite()).map(|(k, v)| (k.to_string(), json!(v))).collect())
}

fn metric_json(m: &Metric) -> Value {
    let b = m.bracket();
    let mut v =
        finite_entries(&[("value", m.value), ("rel_error", m.rel_error), ("lower", b.lower()), ("upper", b.upper())]);
    v["kind"] = json!(m.kind.name());
    v["method"] = json!(m.method);
    v
}

fn estimate_json(e: &Estimate) -> Value {
    let mut v = finite_entries(&[
        ("value", e.value),
        ("ci_low", e.ci_low),
        ("ci_high", e.ci_high),
        ("cv", e.cv),
        ("ess", e.ess),
        ("max_weight_share", e.max_weight_share),
        ("bias_allowance", e.bias_allowance),
    ]);
    v["samples"] = json!(e.samples);
    if let Some(c) = clamped_json(e) {
        v["clamped"] = c;
    }
    v
}

/// `clamped`: an estimate's own numbers and why they were clamped to [0, 1], when they were.
pub(super) fn clamped_json(e: &Estimate) -> Option<Value> {
    e.unclamped
        .map(|u| json!({ "value": u.value, "ci_low": u.ci_low, "ci_high": u.ci_high, "reason": clamp_reason(e) }))
}

/// Why an estimate was clamped to [0, 1].
fn clamp_reason(e: &Estimate) -> &'static str {
    if e.impossible() {
        "the estimator's value left [0, 1] (its importance weights exceed 1 where alarms are not rare), so it is \
         no probability; value and interval are clamped to [0, 1] and it agrees with nothing"
    } else {
        "the interval's upper end passed 1 (the statistical and numerical error added to an estimate near 1); clamped to 1"
    }
}

/// Whether the validation agrees with a computed metric: an exact value inside
/// the interval, a bound's bracket overlapping it (the upper end at or above
/// its lower end, the lower end at or below its upper end); an estimate is not
/// judged; an estimator's value outside [0, 1] agrees with nothing.
pub(super) fn agrees(m: &Metric, e: &Estimate) -> Option<bool> {
    if e.impossible() {
        return Some(false);
    }
    match m.kind {
        Kind::Exact => Some(e.ci_low <= m.value && m.value <= e.ci_high),
        Kind::UpperBound => Some(m.value >= e.ci_low && m.bracket().lower() <= e.ci_high),
        Kind::Estimate => None,
    }
}

fn verdict_json(v: &Verdict) -> Value {
    serde_json::to_value(v).unwrap_or(Value::Null)
}

/// `decision`: the statistic tested (the residual, or its window mean) and the persistence rule.
fn decision_json(d: &fdcert_certify::spec::DecisionSpec) -> Value {
    let mut doc = match d.window {
        Some(window) => json!({ "kind": "windowed-likelihood-ratio", "window": window }),
        None => json!({ "kind": "threshold" }),
    };
    if let Some(m) = d.persistence {
        doc["persistence"] = json!(m);
    }
    doc
}

/// The `--json` document.
pub(super) fn document(o: &Outcome) -> Value {
    let at = &o.at;
    let timing = o.problem.timing();
    let m = &at.metrics;
    let mut doc = json!({
        "reference": [crate::papers::HU_SEILER_2015.json(), crate::papers::HU_SEILER_WORST_CASE.json(), crate::papers::WHEELER.json()],
        "title": o.spec.title,
        "assumption": "at frame 1 the residual's state is at its stationary distribution with no fault",
        "residual_class": class_name(at.class),
        "fault": o.spec.fault,
        "decision": decision_json(&o.spec.decision),
        "threshold": at.threshold,
        "threshold_over_sigma": at.threshold / o.problem.nominal_sd(),
        "sigma": o.problem.nominal_sd(),
        "beta": &o.problem.nominal_statistics().0[..3],
        "frames": at.frames,
        "n0": timing.n0,
        "rate_hz": timing.rate_hz,
        "hours": timing.hours,
        "q_hat_primary": at.q_hat.0,
        "q_hat_backup": at.q_hat.1,
        "false_alarm": metric_json(&m.false_alarm),
        "missed_detection": {
            "max": m.missed_detection.value,
            "lower": m.missed_detection.bracket().lower(),
            "upper": m.missed_detection.bracket().upper(),
            "kind": m.missed_detection.kind.name(),
            "method": m.missed_detection.method,
            "at_failure_frame": 1,
        },
        "terms": {
            "both_fail": at.terms.both_fail,
            "false_alarm_backup_fails": at.terms.false_alarm_backup_fails,
            "missed_backup_healthy": at.terms.missed_backup_healthy,
        },
        "p_system": at.p_system.value,
        "p_system_lower": at.p_system.bracket().lower(),
        "p_system_upper": at.p_system.bracket().upper(),
        "p_system_kind": at.p_system.kind.name(),
        "p_per_hour": at.p_per_hour.value,
        "p_per_hour_lower": at.p_per_hour.bracket().lower(),
        "p_per_hour_upper": at.p_per_hour.bracket().upper(),
        "meets_requirement": at.verdict.is_some_and(|v| v.meets()),
        "optimized": o.design.is_some(),
    });
    if at.p_system.rel_error.is_finite() {
        doc["p_system_rel_error"] = json!(at.p_system.rel_error);
    }
    if at.common_cause_hat > 0.0 {
        doc["q_hat_common_cause"] = json!(at.common_cause_hat);
    }
    if m.missed_detection.rel_error.is_finite() {
        doc["missed_detection"]["rel_error"] = json!(m.missed_detection.rel_error);
    }
    if let Some(t) = &at.interval {
        doc["inspection_interval"] = interval_json(t, &at.p_per_hour);
    }
    if let (Some(r), Some(v)) = (o.problem.requirement_per_hour(), &at.verdict) {
        doc["requirement_per_hour"] = json!(r);
        doc["verdict"] = verdict_json(v);
    }
    if let Some(d) = &m.worst_missed_delta {
        doc["missed_detection"]["worst_delta"] = json!(d);
    }
    if let (Some(g), Some(d)) = (m.gridded_false_alarm, &m.worst_false_alarm_delta) {
        doc["false_alarm"]["gridded_worst"] =
            json!({ "value": g, "kind": GRIDDED_KIND, "method": GRIDDED_METHOD, "delta": d });
    }
    if let Some(d) = &o.design {
        doc["threshold_flat_interval"] = json!([d.flat_interval.0, d.flat_interval.1]);
        doc["threshold_searched"] = json!([d.searched.0, d.searched.1]);
    }
    if let Some(v) = &o.validation {
        doc["validation"] = validation_json(v, at);
    }
    doc
}

/// A validation as JSON, with whether it agrees with the certification's metrics.
pub(super) fn validation_json(v: &Validation, at: &Certification) -> Value {
    let m = &at.metrics;
    let mut doc = json!({
        "method": "importance sampling: union estimator for the false alarm, dominating-point shift for the missed detection",
        "seed": v.seed,
        "window": v.window,
        "p_system": v.p_system.value,
        "ci_low": v.p_system.ci_low,
        "ci_high": v.p_system.ci_high,
        "samples": v.p_system.samples,
        "false_alarm": estimate_json(&v.false_alarm),
        "missed_detection": estimate_json(&v.missed_detection),
        "missed_average": estimate_json(&v.missed_average),
    });
    let agreement: serde_json::Map<String, Value> = [
        ("false_alarm", agrees(&m.false_alarm, &v.false_alarm)),
        ("missed_detection", agrees(&m.missed_detection, &v.missed_detection)),
        ("p_system", agrees(&at.p_system, &v.p_system)),
    ]
    .into_iter()
    .filter_map(|(k, a)| a.map(|a| (k.to_string(), json!(a))))
    .collect();
    doc["agrees"] = Value::Object(agreement);
    doc
}

/// A validation's lines of the table, each estimate with its interval and whether it agrees.
pub(super) fn validation_table(s: &mut String, v: &Validation, at: &Certification) {
    use std::fmt::Write;
    let m = &at.metrics;
    let _ = writeln!(
        s,
        "  validation by importance sampling (seed {}, window L = {} frames, 95 % intervals):",
        v.seed, v.window
    );
    let est = |s: &mut String, name: &str, e: &Estimate, against: Option<&Metric>, combined: bool| {
        let verdict = match against.and_then(|m| agrees(m, e)) {
            Some(true) => "agrees",
            Some(false) => "DISAGREES",
            None => "",
        };
        let diagnostics = if !combined {
            format!(
                "n = {}, cv {:.3}, ess {:.0}, largest weight {:.2e} of the sum",
                e.samples, e.cv, e.ess, e.max_weight_share
            )
        } else {
            format!("n = {} (both estimators), allowance {:.1e}", e.samples, e.bias_allowance)
        };
        let _ = writeln!(
            s,
            "    {:<40} {:.4e} [{:.4e}, {:.4e}]  {diagnostics}  {verdict}",
            name, e.value, e.ci_low, e.ci_high
        );
        if let Some(u) = &e.unclamped {
            let _ = writeln!(
                s,
                "      clamped to [0, 1] from {:.4e} [{:.4e}, {:.4e}]: {}",
                u.value,
                u.ci_low,
                u.ci_high,
                clamp_reason(e)
            );
        }
    };
    est(s, "N-step false alarm", &v.false_alarm, Some(&m.false_alarm), false);
    est(s, "missed detection M(1)", &v.missed_detection, Some(&m.missed_detection), false);
    est(s, "E[M(K)], K from the failure law", &v.missed_average, None, false);
    est(s, "P_S,N over the window", &v.p_system, Some(&at.p_system), true);
}

/// The human-readable table.
pub(super) fn table(o: &Outcome) -> String {
    use std::fmt::Write;
    let at = &o.at;
    let t = o.problem.timing();
    let m = &at.metrics;
    let sd = o.problem.nominal_sd();
    let mut s = String::new();
    if !o.spec.title.is_empty() {
        let _ = writeln!(s, "{}", o.spec.title);
    }
    // One fault input (Problem::new checks it).
    let fault = match o.problem.fault() {
        fdcert_certify::FaultSignal::Bias(size) => format!("bias {}", num(size[0])),
        fdcert_certify::FaultSignal::Ramp(slope) => format!("ramp {} per frame", num(slope[0])),
        fdcert_certify::FaultSignal::Samples(v) => format!("{} samples, the last held", v.len()),
    };
    let _ = writeln!(
        s,
        "certification (Hu & Seiler 2015 duplex analysis): residual {}, σ = {}; fault {fault}; threshold H = {} ({} σ){}",
        class_name(at.class),
        fixed(sd, 6),
        fixed(at.threshold, 6),
        fixed(at.threshold / sd, 4),
        if o.design.is_some() { ", optimised" } else { "" }
    );
    if let Some(m) = o.spec.decision.persistence {
        let _ = writeln!(s, "  persistence: the alarm once |r| > H in {m} frames in a row");
    }
    if let Some(window) = o.spec.decision.window {
        let _ = writeln!(
            s,
            "  windowed likelihood-ratio test: r is the mean of the last {window} frames of the residual generator's output, \
             and σ, H and every metric are of that mean"
        );
    }
    let _ = writeln!(
        s,
        "  window N = {} frames ({} h at {} Hz), N0 = {}; the residual is stationary at frame 1 (no fault before the failure frame)",
        at.frames,
        num(t.hours),
        num(t.rate_hz),
        t.n0
    );
    let beta = o.problem.nominal_statistics().0;
    let _ = writeln!(
        s,
        "  residual autocovariances{} β0, β1, β2 = {:.6e}, {:.6e}, {:.6e}",
        if o.problem.model().ranges().is_empty() { "" } else { " at the nominal Δ" },
        beta[0],
        beta[1],
        beta[2]
    );
    let means = o.problem.nominal_statistics().1;
    let last = means[means.len() - 1];
    let peak = means.iter().fold(0.0f64, |a, m| if m.abs() > a.abs() { *m } else { a });
    let _ = writeln!(
        s,
        "  fault response over the N0 frames from the failure: {} at the first, {} ({} σ) at the last, largest {} ({} σ)",
        fixed(means[0], 6),
        fixed(last, 6),
        fixed(last / sd, 3),
        fixed(peak, 6),
        fixed(peak / sd, 3)
    );
    let row = |s: &mut String, name: &str, m: &Metric| {
        let _ = writeln!(
            s,
            "  {:<44} {:<30} {:<26} {:<12} {}",
            name,
            with_band(m),
            bracket_text(m),
            m.kind.name(),
            m.method
        );
    };
    let _ = writeln!(s, "  {:<44} {:<30} {:<26} {:<12} method", "quantity", "value", "bracket [lower, upper]", "kind");
    row(&mut s, "N-step false alarm P[T_S <= N | T1 = N+1]", &m.false_alarm);
    row(&mut s, "missed detection max_k P[T_S >= k+N0 | T1 = k]", &m.missed_detection);
    if let (Some(g), Some(d)) = (m.gridded_false_alarm, &m.worst_false_alarm_delta) {
        let _ = writeln!(
            s,
            "  {:<44} {:<30} {GRIDDED_KIND}, not over the range: at Δ = {:?}",
            "  (false alarm, largest per-Δ bound on the grid)",
            format!("{g:.6e}"),
            d
        );
    }
    if let Some(d) = &m.worst_missed_delta {
        // A bound over the range comes from a Δ cell (its two ends), a grid estimate from a grid point.
        let _ = match (m.missed_detection.kind, &d[..]) {
            (Kind::UpperBound, [low, high]) => {
                writeln!(s, "  {:<44} Δ in [{low}, {high}]", "  (missed detection's worst Δ cell)")
            }
            _ => writeln!(s, "  {:<44} at Δ = {:?}", "  (missed detection's worst grid point)", d),
        };
    }
    let _ =
        writeln!(s, "  {:<44} {:.6e}, {:.6e}", "P[A1 <= N], P[A2 <= N] (independent modes)", at.q_hat.0, at.q_hat.1);
    if at.common_cause_hat > 0.0 {
        let _ = writeln!(s, "  {:<44} {:.6e}", "P[C <= N], common-cause shock (eq. (A2))", at.common_cause_hat);
    }
    let _ = writeln!(s, "  {:<44} {:.6e}", "both fail (eq. (16), term 1)", at.terms.both_fail);
    let _ = writeln!(s, "  {:<44} {:.6e}", "false alarm, backup fails (term 2)", at.terms.false_alarm_backup_fails);
    let _ = writeln!(s, "  {:<44} {:.6e}", "missed detection, backup healthy (term 3)", at.terms.missed_backup_healthy);
    row(&mut s, "P_S,N over the window", &at.p_system);
    match &at.interval {
        Some(i) => interval_rows(&mut s, i, &at.p_per_hour),
        None if t.hours != 1.0 => row(&mut s, "P_S,N per hour (window / hours)", &at.p_per_hour),
        None => {}
    }
    if let (Some(r), Some(v)) = (o.problem.requirement_per_hour(), &at.verdict) {
        let _ = writeln!(s, "  requirement {r:e} per hour: {}", v.describe());
    }
    if let Some(d) = &o.design {
        let _ = writeln!(
            s,
            "  threshold search on [{}, {}]: {} within 1.01 of its minimum for H in [{}, {}]",
            fixed(d.searched.0, 4),
            fixed(d.searched.1, 4),
            if at.interval.is_some() { "the interval's average" } else { "P_S,N" },
            fixed(d.flat_interval.0, 4),
            fixed(d.flat_interval.1, 4)
        );
    }
    if let Some(v) = &o.validation {
        validation_table(&mut s, v, at);
    }
    s
}

/// The inspection interval's terms in the JSON document.
pub(super) fn interval_json(t: &IntervalTerms, per_hour: &Metric) -> serde_json::Value {
    let mut doc = json!({
        "flights": t.flights,
        "expected_failures": t.expected_failures,
        "average_per_flight": t.average_per_flight,
        "average_per_flight_hour": per_hour.value,
        "average_per_flight_hour_lower": per_hour.bracket().lower(),
        "average_per_flight_hour_upper": per_hour.bracket().upper(),
        "kind": per_hour.kind.name(),
        "first_flight": t.first_flight,
        "last_flight": t.last_flight,
        "latent_at_last": t.latent_at_last,
    });
    if per_hour.rel_error.is_finite() {
        doc["rel_error"] = json!(per_hour.rel_error);
    }
    doc
}

/// The inspection interval's rows of the text table.
pub(super) fn interval_rows(s: &mut String, t: &IntervalTerms, per_hour: &Metric) {
    use std::fmt::Write;
    let m = t.flights;
    let _ = writeln!(s, "  inspection every {m} flights (a backup failure without a switch stays latent until then):");
    let rows = [
        ("first flight (both units healthy) = P_S,N", t.first_flight),
        ("last flight before the inspection", t.last_flight),
        ("backup latently failed at the last flight", t.latent_at_last),
        ("expected failures over the interval", t.expected_failures),
        ("average per flight", t.average_per_flight),
    ];
    for (name, v) in rows {
        let _ = writeln!(s, "    {name:<42} {v:.6e}");
    }
    let _ = writeln!(
        s,
        "  {:<44} {:<30} {:<26} {:<12} {}",
        "average per flight hour",
        with_band(per_hour),
        bracket_text(per_hour),
        per_hour.kind.name(),
        per_hour.method
    );
}
