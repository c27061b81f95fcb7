//! `fdcert certify SPEC`: from a residual generator, its fault, a threshold
//! test, the timing and a duplex architecture to P_S,N per hour, with every
//! number labelled exact, upper bound or estimate, a requirement verdict, and
//! optionally a rare-event validation.

use super::CliError;
use super::partial::{PartialDocument, Payload};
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
    #[arg(long, default_value_t = 1, value_parser = super::count)]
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
pub(crate) fn run(args: &CertifyArgs) -> Result<(), CliError> {
    let spec: CertifySpec = super::session::load_spec(&args.spec).map_err(|e| CliError::Input(e.to_string()))?;
    let (problem, at, design) = certification(&spec, &args.spec)?;
    if let Some(file) = &args.open_psa {
        let name = args.spec.file_stem().map_or("fdcert".into(), |s| s.to_string_lossy().into_owned());
        std::fs::write(file, open_psa(&at, &name))
            .map_err(|e| CliError::Input(format!("--open-psa {}: {e}", file.display())))?;
    }
    let options =
        args.validate.map(|samples| ValidationOptions { samples, seed: args.seed, rel_target: args.validate_rel });
    if let Some(o) = &options {
        let work = validation_work(&problem, o.samples).map_err(|e| input(&args.spec, e))?;
        super::budget::check("the validation", work, 64.0 * 4e6)?;
    }
    if let (Some((index, count)), Some(o)) = (args.shard, &options) {
        let partial = validate_shard(&problem, at.threshold, o, index, count).map_err(|e| input(&args.spec, e))?;
        // The spec itself travels with the part, so that `fdcert merge` needs nothing else.
        let flags = ShardOptions { validate: o.samples, seed: o.seed };
        return PartialDocument::new(&args.spec, spec, flags, partial)?.emit();
    }
    let validation = match &options {
        None => None,
        Some(o) => {
            let bar =
                super::progress::Progress::new("validation batches", 3 * o.samples.div_ceil(BATCH).max(2), args.json);
            let report = |done: u64, total: u64| bar.set(done, total);
            Some(validate_observed(&problem, at.threshold, o, Some(&report)).map_err(|e| input(&args.spec, e))?)
        }
    };
    show(Outcome { spec, problem, at, design, validation }, args.json, args.out.as_deref())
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
pub(super) fn merge(docs: &[(PathBuf, Value)], json: bool, out: Option<&Path>) -> Result<(), CliError> {
    let mut parts = super::partial::read_all::<ValidationPart>(docs)?;
    let name = PathBuf::from(&parts[0].spec_name);
    let (problem, at, design) = certification(&parts[0].spec, &name)?;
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
    show(Outcome { spec, problem, at, design, validation: Some(validation) }, json, out)
}

/// The problem of a spec and its certification at the spec's threshold (or the optimised one).
fn certification(spec: &CertifySpec, path: &Path) -> Result<(Problem, Certification, Option<Design>), CliError> {
    let problem = spec.problem().map_err(|e| input(path, e))?;
    let frames = problem.frames() as f64;
    super::budget::check("the certification", frames * 2e3, frames * 16.0)?;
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
fn show(outcome: Outcome, json: bool, out: Option<&Path>) -> Result<(), CliError> {
    if let Some(dir) = out {
        super::certify_report::write(dir, &outcome)?;
    }
    if json {
        super::session::emit_json(&document(&outcome))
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

/// An object of the finite entries (a number that does not exist is left out, never null or NaN).
fn finite_entries(entries: &[(&str, f64)]) -> Value {
    Value::Object(entries.iter().filter(|(_, v)| v.is_finite()).map(|(k, v)| (k.to_string(), json!(v))).collect())
}

fn metric_json(m: &Metric) -> Value {
    let mut v = finite_entries(&[("value", m.value), ("rel_error", m.rel_error)]);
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
    v
}

/// Whether the validation agrees with a computed metric: an exact value inside
/// the interval, a bound at or above its lower end; an estimate is not judged.
pub(super) fn agrees(m: &Metric, e: &Estimate) -> Option<bool> {
    match m.kind {
        Kind::Exact => Some(e.ci_low <= m.value && m.value <= e.ci_high),
        Kind::UpperBound => Some(m.value >= e.ci_low),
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
        "fault": o.problem.fault(),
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
        "p_system_kind": at.p_system.kind.name(),
        "p_per_hour": at.p_per_hour.value,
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
        doc["false_alarm"]["gridded_worst"] = json!({ "value": g, "kind": "estimate", "delta": d });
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
    let fault = match *o.problem.fault() {
        fdcert_certify::FaultSignal::Bias { size } => format!("bias {size}"),
        fdcert_certify::FaultSignal::Ramp { slope } => format!("ramp {slope} per frame"),
    };
    let _ = writeln!(
        s,
        "certification (Hu & Seiler 2015 duplex analysis): residual {}, σ = {:.6}; fault {fault}; threshold H = {:.6} ({:.4} σ){}",
        class_name(at.class),
        sd,
        at.threshold,
        at.threshold / sd,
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
        at.frames, t.hours, t.rate_hz, t.n0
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
        "  fault response over the N0 frames from the failure: {:.6} at the first, {:.6} ({:.3} σ) at the last, largest {:.6} ({:.3} σ)",
        means[0],
        last,
        last / sd,
        peak,
        peak / sd
    );
    let row = |s: &mut String, name: &str, m: &Metric| {
        let _ = writeln!(s, "  {:<44} {:<30} {:<12} {}", name, with_band(m), m.kind.name(), m.method);
    };
    let _ = writeln!(s, "  {:<44} {:<30} {:<12} method", "quantity", "value", "kind");
    row(&mut s, "N-step false alarm P[T_S <= N | T1 = N+1]", &m.false_alarm);
    row(&mut s, "missed detection max_k P[T_S >= k+N0 | T1 = k]", &m.missed_detection);
    if let (Some(g), Some(d)) = (m.gridded_false_alarm, &m.worst_false_alarm_delta) {
        let _ = writeln!(
            s,
            "  {:<44} {:<30} {:<12} at Δ = {:?}",
            "  (false alarm, worst on the Δ grid)",
            format!("{g:.6e}"),
            "estimate",
            d
        );
    }
    if let Some(d) = &m.worst_missed_delta {
        let _ = writeln!(s, "  {:<44} at Δ = {:?}", "  (missed detection's worst grid point)", d);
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
            "  threshold search on [{:.4}, {:.4}]: {} within 1.01 of its minimum for H in [{:.4}, {:.4}]",
            d.searched.0,
            d.searched.1,
            if at.interval.is_some() { "the interval's average" } else { "P_S,N" },
            d.flat_interval.0,
            d.flat_interval.1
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
        "  {:<44} {:<30} {:<12} {}",
        "average per flight hour",
        with_band(per_hour),
        per_hour.kind.name(),
        per_hour.method
    );
}
