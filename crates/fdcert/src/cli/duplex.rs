//! `fdcert duplex`: seed 002's duplex actuator analysis for one fault level.

use super::Session;
use super::{CliError, finite, non_negative, num, positive};
use crate::examples::duplex::{DuplexExample, PAPER, grid, threshold_sweep};
use crate::figure::{Axis, Figure, Marker, Panel, Scale, Series, Stroke, decade_range, write_csv};
use fdcert_certify::{BATCH, Certification, Validation, ValidationOptions, validate_observed, validation_work};
use fdcert_reliability::{
    FailureTime, FdiPerformance, Intermittency, MAX_OPTIMIZED_FAULT, ReliabilityError, ThresholdDuplex,
    ThresholdEvaluation, approximate, intermittent_duplex, threshold_test,
};
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `fdcert duplex` (defaults: the example of Hu & Seiler 2015 Sec. 5).
#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct DuplexArgs {
    /// MTBF of the primary actuator, hours.
    #[arg(long, default_value_t = PAPER.mtbf_hours, value_parser = positive)]
    mtbf_hours: f64,
    /// MTBF of the backup actuator, hours [default: the primary's].
    #[arg(long, value_parser = positive)]
    backup_mtbf_hours: Option<f64>,
    /// Sample rate, Hz.
    #[arg(long, default_value_t = PAPER.rate_hz, value_parser = positive)]
    rate_hz: f64,
    /// Consecutive bad frames that make a system failure (N0).
    #[arg(long, default_value_t = PAPER.n0, value_parser = super::count_from_1)]
    n0: u64,
    /// Length of the analysis window, hours.
    #[arg(long, default_value_t = PAPER.hours, value_parser = positive)]
    hours: f64,
    /// Fault size over noise standard deviation, f/σ.
    #[arg(long, default_value_t = 3.5, value_parser = finite)]
    f_over_sigma: f64,
    /// Threshold over noise standard deviation, H/σ [default: optimised].
    #[arg(long, value_parser = non_negative, conflicts_with = "optimize")]
    threshold: Option<f64>,
    /// Choose the threshold that minimises P_S,N (the default when --threshold is absent).
    #[arg(long)]
    optimize: bool,
    /// The primary's failure time discrete Weibull, P[T > k] = (1-q)^(k^β), with this β [default: geometric].
    #[arg(long, value_parser = positive)]
    weibull_beta: Option<f64>,
    /// The backup's discrete Weibull β [default: geometric].
    #[arg(long, value_parser = positive)]
    backup_weibull_beta: Option<f64>,
    /// Correlated failures: a common-cause shock that fails both actuators at once, with this MTBF, hours.
    #[arg(long, value_parser = positive)]
    common_cause_mtbf_hours: Option<f64>,
    /// Flights (each the window of --hours) between inspections that find a latent backup failure: the
    /// requirement's per-hour probability becomes the average per flight hour over the interval, and the
    /// threshold is optimised for it (geometric laws only).
    #[arg(long, value_name = "FLIGHTS", value_parser = super::count_from_1)]
    inspection_interval_flights: Option<u64>,
    /// Validate by importance sampling with at most this many samples per estimator (as `certify --validate`).
    #[arg(long, value_name = "SAMPLES", value_parser = super::count_from_1)]
    validate: Option<u64>,
    /// The validation's seed.
    #[arg(long, default_value_t = 1, value_parser = super::count, requires = "validate")]
    seed: u64,
    /// The primary's failure is intermittent: P_OFF,P_ON, the per-frame probabilities that the failed
    /// actuator turns dormant (works, for now) and bad again; needs --threshold.
    #[arg(long, value_name = "P_OFF,P_ON", value_parser = intermittency, requires = "threshold",
          conflicts_with_all = INTERMITTENT_CONFLICTS)]
    intermittent: Option<Intermittency>,
    /// The backup's failure is intermittent: P_OFF,P_ON as for --intermittent.
    #[arg(long, value_name = "P_OFF,P_ON", value_parser = intermittency, requires = "threshold",
          conflicts_with_all = INTERMITTENT_CONFLICTS)]
    backup_intermittent: Option<Intermittency>,
    /// Print a JSON document instead of a table.
    #[arg(long)]
    json: bool,
    /// Write CSV tables and SVG/PNG figures into this directory.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// Thresholds of the figures' sweep.
const SWEEP_POINTS: usize = 601;

/// What the intermittent-fault chain does not take (geometric laws, one window, no figures).
const INTERMITTENT_CONFLICTS: [&str; 6] = [
    "weibull_beta",
    "backup_weibull_beta",
    "common_cause_mtbf_hours",
    "inspection_interval_flights",
    "validate",
    "out",
];

/// `P_OFF,P_ON`: two probabilities.
fn intermittency(s: &str) -> Result<Intermittency, String> {
    let bad = || format!("'{s}' is not P_OFF,P_ON (two probabilities in [0, 1])");
    let (off, on) = s.split_once(',').ok_or_else(bad)?;
    let (p_off, p_on): (f64, f64) = (off.trim().parse().map_err(|_| bad())?, on.trim().parse().map_err(|_| bad())?);
    if (0.0..=1.0).contains(&p_off) && (0.0..=1.0).contains(&p_on) {
        Ok(Intermittency { p_off, p_on })
    } else {
        Err(bad())
    }
}

/// The duplex the flags describe (one window, geometric laws).
fn example_of(args: &DuplexArgs) -> DuplexExample {
    DuplexExample {
        mtbf_hours: args.mtbf_hours,
        backup_mtbf_hours: args.backup_mtbf_hours.unwrap_or(args.mtbf_hours),
        rate_hz: args.rate_hz,
        n0: args.n0,
        hours: args.hours,
    }
}

fn input(e: ReliabilityError) -> CliError {
    CliError::Input(e.to_string())
}

/// Runs the analysis and prints it.
pub(crate) fn run(session: &Session, args: &DuplexArgs) -> Result<(), CliError> {
    if args.intermittent.is_some() || args.backup_intermittent.is_some() {
        return run_intermittent(session, args);
    }
    if args.weibull_beta.is_some()
        || args.backup_weibull_beta.is_some()
        || args.common_cause_mtbf_hours.is_some()
        || args.inspection_interval_flights.is_some()
    {
        return run_general(session, args);
    }
    let example = example_of(args);
    let system = example.system().map_err(input)?;
    // The closed form: some hundreds of operations per threshold, on the optimiser's grid and the figures' sweep.
    let thresholds = (args.f_over_sigma.abs().min(MAX_OPTIMIZED_FAULT) + 12.0) / 0.01 + SWEEP_POINTS as f64;
    session.check("the duplex analysis", thresholds * 1e3, thresholds * 16.0)?;
    if system.n0 > system.n {
        return Err(CliError::Input(format!(
            "--n0 {}: at most the window's N = {} frames (a detection latency beyond the window's end is outside \
             the analysis of the window; lengthen --hours)",
            system.n0, system.n
        )));
    }
    let f = args.f_over_sigma;
    let (at, flat) = match args.threshold {
        Some(h) => (system.evaluate(h, f).map_err(input)?, None),
        None => {
            let opt = system.optimize(f).map_err(input)?;
            (opt.at, Some(opt.flat_interval))
        }
    };
    let primary = FailureTime::geometric(system.q1, system.n).map_err(input)?;
    let backup = FailureTime::geometric(system.q2, system.n).map_err(input)?;
    let fdi = FdiPerformance::iid(at.single, system.n0, system.n).map_err(input)?;
    let approx = approximate(&primary, &backup, &fdi).map_err(input)?;
    let single = example.single_benchmark().map_err(input)?;
    let triplex = example.triplex_benchmark().map_err(input)?;

    if let Some(dir) = &args.out {
        write_outputs(session, dir, &system, f, &at, single, triplex)?;
    }
    if args.json {
        let mut doc = json!({
            "reference": crate::papers::HU_SEILER_2015.json(),
            "inputs": example,
            "f_over_sigma": f,
            "n": system.n,
            "n0": system.n0,
            "q": system.q1,
            "q_backup": system.q2,
            "q_hat": primary.fails_within(),
            "q_hat_backup": backup.fails_within(),
            "threshold": at.h_over_sigma,
            "optimized": flat.is_some(),
            "p_f": at.single.p_f,
            "p_d": at.single.p_d,
            "p_f_hat": at.p_f_hat,
            "p_d_hat": at.p_d_hat,
            "p_system": at.p_system,
            "terms": {
                "missed_detection": at.terms.missed_detection,
                "false_alarm": at.terms.false_alarm,
                "detected_or_early": at.terms.detected_or_early,
                "both_fail": at.regrouped.both_fail,
                "false_alarm_backup_fails": at.regrouped.false_alarm_backup_fails,
                "missed_backup_healthy": at.regrouped.missed_backup_healthy,
            },
            "approximation": approx,
            "benchmarks": { "single_actuator": single, "triplex": triplex },
        });
        if let Some((lo, hi)) = flat {
            doc["threshold_flat_interval"] = json!([lo, hi]);
        }
        if let Some((v, c)) = validation(session, args, at.h_over_sigma)? {
            doc["validation"] = super::certify::validation_json(&v, &c);
        }
        session.emit_json(&doc)?;
    } else {
        print_table(&example, &system, f, &at, flat, approx.p_system, single, triplex);
        if let Some((v, c)) = validation(session, args, at.h_over_sigma)? {
            let mut s = String::new();
            super::certify::validation_table(&mut s, &v, &c);
            print!("{s}");
        }
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn print_table(
    ex: &DuplexExample,
    system: &ThresholdDuplex,
    f: f64,
    at: &ThresholdEvaluation,
    flat: Option<(f64, f64)>,
    approx: f64,
    single: f64,
    triplex: f64,
) {
    println!(
        "duplex actuator system (Hu & Seiler 2015): MTBF {} h / {} h, {} Hz, N0 = {}, N = {} frames ({} h)",
        num(ex.mtbf_hours),
        num(ex.backup_mtbf_hours),
        num(ex.rate_hz),
        system.n0,
        system.n,
        num(ex.hours)
    );
    match flat {
        Some((lo, hi)) => println!(
            "fault f/σ = {}, threshold H/σ = {:.4} (optimised; P_S,N within 1 % of its minimum for H/σ in [{lo:.3}, {hi:.3}])",
            num(f),
            at.h_over_sigma
        ),
        None => println!("fault f/σ = {}, threshold H/σ = {}", num(f), num(at.h_over_sigma)),
    }
    let rows: [(&str, f64); 16] = [
        ("q, per-frame failure probability", system.q1),
        ("P_F, single-frame false alarm, eq. (30)", at.single.p_f),
        ("P_D, single-frame detection, eq. (31)", at.single.p_d),
        ("hat P_F, N-step false alarm, eq. (19)", at.p_f_hat),
        ("hat P_D, N0-step detection, eq. (20)", at.p_d_hat),
        ("missed detection P[M_N], eq. (9)", at.terms.missed_detection),
        ("false alarm, backup fails P[F_N], eq. (10)", at.terms.false_alarm),
        ("detected or early, backup fails, eq. (13)", at.terms.detected_or_early),
        ("both actuators fail (eq. (16), term 1)", at.regrouped.both_fail),
        ("false alarm, backup fails (eq. (16), term 2)", at.regrouped.false_alarm_backup_fails),
        ("missed, backup healthy (eq. (16), term 3)", at.regrouped.missed_backup_healthy),
        ("P_S,N, system failure, eq. (14)", at.p_system),
        ("P_S,N, approximation of eq. (21)", approx),
        ("single actuator benchmark", single),
        ("triplex benchmark", triplex),
        ("P_S,N / single actuator", at.p_system / single),
    ];
    for (name, v) in rows {
        println!("  {name:<44} {:>12}", super::probability_cell(v));
    }
}

fn write_outputs(
    session: &Session,
    dir: &std::path::Path,
    system: &ThresholdDuplex,
    f: f64,
    at: &ThresholdEvaluation,
    single: f64,
    triplex: f64,
) -> Result<(), CliError> {
    let out = |e: crate::figure::OutputError| CliError::Input(e.to_string());
    let hs = grid(0.0, f.abs() + 12.0, SWEEP_POINTS);
    let sweep = threshold_sweep(system, f, &hs).map_err(input)?;
    let rows: Vec<Vec<f64>> = sweep
        .iter()
        .map(|e| {
            vec![
                e.h_over_sigma,
                e.p_system,
                e.terms.missed_detection,
                e.terms.false_alarm,
                e.terms.detected_or_early,
                e.single.p_f,
                e.single.p_d,
                e.p_f_hat,
                e.p_d_hat,
            ]
        })
        .collect();
    session.wrote([write_csv(
        &dir.join("duplex_threshold_sweep.csv"),
        &[
            "h_over_sigma",
            "p_system",
            "missed_detection",
            "false_alarm",
            "detected_or_early",
            "p_f",
            "p_d",
            "p_f_hat",
            "p_d_hat",
        ],
        &rows,
    )
    .map_err(out)?]);
    let curve: Vec<(f64, f64)> = sweep.iter().map(|e| (e.h_over_sigma, e.p_system)).collect();
    let lo = curve.iter().map(|p| p.1).fold(triplex, f64::min) / 3.0;
    let flat_line = |v: f64| vec![(hs[0], v), (hs[hs.len() - 1], v)];
    let fig = Figure {
        panels: vec![Panel {
            title: format!("Duplex P_S,N vs threshold, f/σ = {}", num(f)),
            x: Axis { label: "threshold H/σ".into(), range: (hs[0], hs[hs.len() - 1]), scale: Scale::Linear },
            // Whole decades; the top one (above the single actuator's level) keeps the legend off the curves.
            y: Axis {
                label: "P_S,N per window".into(),
                range: decade_range(lo, 3e-3f64.max(single * 3.0)),
                scale: Scale::Log,
            },
            series: vec![
                Series { name: "duplex with FDI".into(), points: curve, color: 0, stroke: Stroke::Solid },
                Series { name: "single actuator".into(), points: flat_line(single), color: 5, stroke: Stroke::Dashed },
                Series { name: "triplex".into(), points: flat_line(triplex), color: 2, stroke: Stroke::Dashed },
            ],
            markers: vec![Marker { name: "chosen threshold".into(), at: (at.h_over_sigma, at.p_system), color: 1 }],
        }],
        panel_size: (900, 560),
    };
    session.wrote(fig.write(dir, "duplex_p_system").map_err(out)?);
    Ok(())
}

/// The duplex as a certify problem: the static residual r = n + f (σ = 1,
/// independent frames), whose metrics are the paper's eqs. (30)-(31), with
/// the flags' laws, timing and fault.
fn static_problem(args: &DuplexArgs) -> Result<fdcert_certify::Problem, CliError> {
    use fdcert_certify::{Actuator, Duplex, FaultSignal, Problem, ResidualModel, Timing, worst_case::Options};
    let bad = |e: fdcert_certify::CertifyError| CliError::Input(e.to_string());
    let dt = 1.0 / args.rate_hz;
    let one = |v: f64| fdcert_linsys::faer::Mat::from_fn(1, 1, |_, _| v);
    let residual = fdcert_linsys::StateSpace::new(
        one(0.0).as_ref(),
        fdcert_linsys::faer::Mat::zeros(1, 2).as_ref(),
        one(0.0).as_ref(),
        fdcert_linsys::faer::Mat::from_fn(1, 2, |_, _| 1.0).as_ref(),
        dt,
    )
    .map_err(|e| CliError::Input(e.to_string()))?;
    Problem::new(
        ResidualModel::new(residual, &[]).map_err(bad)?,
        FaultSignal::Bias(vec![args.f_over_sigma]),
        Timing { rate_hz: args.rate_hz, hours: args.hours, n0: args.n0 },
        Duplex {
            primary: Actuator { mtbf_hours: args.mtbf_hours, weibull_beta: args.weibull_beta },
            backup: Actuator {
                mtbf_hours: args.backup_mtbf_hours.unwrap_or(args.mtbf_hours),
                weibull_beta: args.backup_weibull_beta,
            },
            common_cause_mtbf_hours: args.common_cause_mtbf_hours,
            requirement_per_hour: None,
            inspection_interval_flights: args.inspection_interval_flights,
        },
        Options::default(),
    )
    .map_err(bad)
}

/// `--validate`: the certification of the static problem at H/σ and its validation.
fn validation(session: &Session, args: &DuplexArgs, h: f64) -> Result<Option<(Validation, Certification)>, CliError> {
    let Some(samples) = args.validate else { return Ok(None) };
    let bad = |e: fdcert_certify::CertifyError| CliError::Input(e.to_string());
    let problem = static_problem(args)?;
    let work = validation_work(&problem, samples).map_err(bad)?;
    session.check("the validation", work, 64.0 * 4e6)?;
    let at = problem.certify(h).map_err(bad)?;
    let options = ValidationOptions { samples, seed: args.seed, rel_target: None };
    let bar = session.progress("validation batches", 3 * samples.div_ceil(BATCH).max(2), args.json);
    let report = |done: u64, total: u64| bar.set(done, total);
    Ok(Some((validate_observed(&problem, h, &options, Some(&report)).map_err(bad)?, at)))
}

/// Discrete Weibull laws, a common-cause shock or an inspection interval:
/// P_S,N by eq. (16) with those laws (Hu & Seiler 2015, Appendix A for the
/// shock) and the interval's average per flight, through the certify chain
/// with the static residual.  The closed form (22)-(24), its
/// approximation and the triplex benchmark assume geometric laws and are not
/// given.
fn run_general(session: &Session, args: &DuplexArgs) -> Result<(), CliError> {
    if args.out.is_some() {
        return Err(CliError::Input(
            "--out: the figures of duplex are those of one window with geometric laws; with --weibull-beta, \
             --common-cause-mtbf-hours or --inspection-interval-flights use fdcert certify with a static residual \
             (examples/certify_iid.toml) and --out"
                .into(),
        ));
    }
    let bad = |e: fdcert_certify::CertifyError| CliError::Input(e.to_string());
    let problem = static_problem(args)?;
    let frames = problem.frames() as f64;
    session.check("the duplex analysis", frames * 2e3, frames * 16.0)?;
    let (at, flat) = match args.threshold {
        Some(h) => (problem.certify(h).map_err(bad)?, None),
        None => {
            let d = problem.optimize().map_err(bad)?;
            (d.at.clone(), Some(d.flat_interval))
        }
    };
    let law =
        |beta: Option<f64>| beta.map_or("geometric".to_string(), |b| format!("discrete Weibull, beta = {}", num(b)));
    if args.json {
        let mut doc = json!({
            "reference": crate::papers::HU_SEILER_2015.json(),
            "f_over_sigma": args.f_over_sigma,
            "n": at.frames,
            "n0": args.n0,
            "laws": { "primary": law(args.weibull_beta), "backup": law(args.backup_weibull_beta) },
            "q_hat": at.q_hat.0,
            "q_hat_backup": at.q_hat.1,
            "threshold": at.threshold,
            "optimized": flat.is_some(),
            "p_f_hat": at.metrics.false_alarm.value,
            "p_system": at.p_system.value,
            "terms": {
                "both_fail": at.terms.both_fail,
                "false_alarm_backup_fails": at.terms.false_alarm_backup_fails,
                "missed_backup_healthy": at.terms.missed_backup_healthy,
            },
        });
        if let Some(cc) = args.common_cause_mtbf_hours {
            doc["common_cause"] = json!({ "mtbf_hours": cc, "q_hat": at.common_cause_hat });
        }
        if let Some(t) = &at.interval {
            doc["inspection_interval"] = super::certify::interval_json(t, &at.p_per_hour);
        }
        if let Some((lo, hi)) = flat {
            doc["threshold_flat_interval"] = json!([lo, hi]);
        }
        if let Some((v, c)) = validation(session, args, at.threshold)? {
            doc["validation"] = super::certify::validation_json(&v, &c);
        }
        return session.emit_json(&doc);
    }
    println!(
        "duplex actuator system (Hu & Seiler 2015, eq. (16)): primary {} (q from MTBF {} h), backup {} (q from MTBF {} h), {} Hz, N0 = {}, N = {} frames",
        law(args.weibull_beta),
        num(args.mtbf_hours),
        law(args.backup_weibull_beta),
        num(args.backup_mtbf_hours.unwrap_or(args.mtbf_hours)),
        num(args.rate_hz),
        args.n0,
        at.frames
    );
    if let Some(cc) = args.common_cause_mtbf_hours {
        println!(
            "common-cause shock failing both at once: MTBF {} h, P[shock within the window] = {:.4e}",
            num(cc),
            at.common_cause_hat
        );
    }
    let objective = if at.interval.is_some() { "the interval's average" } else { "P_S,N" };
    match flat {
        Some((lo, hi)) => println!(
            "fault f/σ = {}, threshold H/σ = {:.4} (optimised; {objective} within 1 % of its minimum for H/σ in [{lo:.3}, {hi:.3}])",
            num(args.f_over_sigma),
            at.threshold
        ),
        None => println!("fault f/σ = {}, threshold H/σ = {}", num(args.f_over_sigma), num(at.threshold)),
    }
    let rows = [
        ("hat Q1, primary fails within the window", at.q_hat.0),
        ("hat Q2, backup fails within the window", at.q_hat.1),
        ("hat P_F, N-step false alarm, eq. (19)", at.metrics.false_alarm.value),
        ("both actuators fail (eq. (16), term 1)", at.terms.both_fail),
        ("false alarm, backup fails (eq. (16), term 2)", at.terms.false_alarm_backup_fails),
        ("missed, backup healthy (eq. (16), term 3)", at.terms.missed_backup_healthy),
        ("P_S,N, system failure", at.p_system.value),
    ];
    for (name, v) in rows {
        println!("  {name:<44} {:>12}", super::probability_cell(v));
    }
    if let Some(t) = &at.interval {
        let mut s = String::new();
        super::certify::interval_rows(&mut s, t, &at.p_per_hour);
        print!("{s}");
    }
    if let Some((v, c)) = validation(session, args, at.threshold)? {
        let mut s = String::new();
        super::certify::validation_table(&mut s, &v, &c);
        print!("{s}");
    }
    Ok(())
}

/// `--intermittent` / `--backup-intermittent`: P_S,N of Definition 2 with
/// intermittent faults at the given threshold, beside the permanent faults'.
fn run_intermittent(session: &Session, args: &DuplexArgs) -> Result<(), CliError> {
    let example = example_of(args);
    let system = example.system().map_err(input)?;
    let frames = (system.n + system.n0) as f64;
    // clap drops the requirement of --threshold when --optimize, which conflicts with it, is given.
    let Some(h) = args.threshold else {
        return Err(CliError::Input(
            "--intermittent, --backup-intermittent: need --threshold H (the threshold is not optimised with \
             intermittent faults; drop --optimize)"
                .into(),
        ));
    };
    session.check("the intermittent-fault chain", frames * system.n0 as f64 * 200.0, frames * 16.0)?;
    let frame = threshold_test(h, args.f_over_sigma).map_err(input)?;
    let primary = FailureTime::geometric(system.q1, system.n).map_err(input)?;
    let backup = FailureTime::geometric(system.q2, system.n).map_err(input)?;
    let activity = [
        args.intermittent.unwrap_or(Intermittency::PERMANENT),
        args.backup_intermittent.unwrap_or(Intermittency::PERMANENT),
    ];
    let got = intermittent_duplex(&primary, &backup, activity, frame, system.n0).map_err(input)?;
    let permanent =
        intermittent_duplex(&primary, &backup, [Intermittency::PERMANENT; 2], frame, system.n0).map_err(input)?;
    let describe = |a: Option<Intermittency>| match a {
        Some(a) => format!("intermittent (off {}, on {} per frame)", num(a.p_off), num(a.p_on)),
        None => "permanent".to_string(),
    };
    if args.json {
        let activity_json = |a: Option<Intermittency>| a.map_or(json!("permanent"), |a| json!(a));
        return session.emit_json(&json!({
            "reference": crate::papers::HU_SEILER_2015.json(),
            "inputs": example,
            "f_over_sigma": args.f_over_sigma,
            "n": system.n,
            "n0": system.n0,
            "q": system.q1,
            "q_backup": system.q2,
            "threshold": h,
            "p_f": frame.p_f,
            "p_d": frame.p_d,
            "faults": { "primary": activity_json(args.intermittent), "backup": activity_json(args.backup_intermittent) },
            "p_system": got.p_system(),
            "primary_selected": got.primary_selected,
            "backup_selected": got.backup_selected,
            "p_system_permanent": permanent.p_system(),
        }));
    }
    println!(
        "duplex actuator system (Hu & Seiler 2015, Definition 2) with intermittent faults: primary {}, backup {}; \
         MTBF {} h / {} h, {} Hz, N0 = {}, N = {} frames",
        describe(args.intermittent),
        describe(args.backup_intermittent),
        num(example.mtbf_hours),
        num(example.backup_mtbf_hours),
        num(args.rate_hz),
        system.n0,
        system.n
    );
    println!(
        "  H/σ = {}, f/σ = {}: P_F = {:.4e}, P_D = {:.4e} per frame",
        num(h),
        num(args.f_over_sigma),
        frame.p_f,
        frame.p_d
    );
    println!(
        "  P_S,N = {:.4e} (primary selected {:.4e}, backup selected {:.4e})",
        got.p_system(),
        got.primary_selected,
        got.backup_selected
    );
    println!("  with both faults permanent (eq. (14)): P_S,N = {:.4e}", permanent.p_system());
    Ok(())
}
