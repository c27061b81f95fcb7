//! `fdcert simulate SPEC`: seed 003's program SIMULATE — the linear plant
//! with white or first-order-Markov controls, sensor noise, a perturbed truth
//! model and bias failures; parity and Kalman-filter residuals; the two-level
//! WSSR/SPRT logic on the parity residuals, and the accommodation bank of
//! Appendix B switched by its isolations.

use super::CliError;
use super::Session;
use super::spec_parts::{CheckSpec, ModelSpec, SpecArgs, given_checks, input, model_of, out_dir, print_json, rows_of};
use crate::figure::{Axis, Figure, Panel, Scale, Series, Stroke, write_csv};
use fdcert_detect::{
    AccommodationBank, BiasFailure, DetectError, FdiEvent, FdiRun, InputModel, SensorChecks, SensorEstimator,
    Simulation, Trace, TwoLevel, age_weight, run_fdi, simulate, wald_thresholds,
};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::mat_from_rows;
use fdcert_parity::{
    Ensemble, KalmanFilter, Noise, ParityCheck, ParityError, Perturbation, Window, acf, miso_arma, robust_ar_predictor,
};
use serde::Deserialize;
use serde_json::json;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TruthSpec {
    /// PERTURB_FLAG: draw the truth model by eq. (C-2) from the model's uncertainty.
    perturbed: bool,
    #[serde(default)]
    seed: u64,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum InputSpec {
    White { variances: Vec<f64> },
    Markov { variances: Vec<f64>, tau: f64 },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FailureSpec {
    time: f64,
    /// 1-based, as FAIL_SENSOR.
    sensor: usize,
    size: f64,
}

/// The two-level logic (needs one check per sensor, check j for sensor j).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LogicSpec {
    /// WSSR time constant τ (α = exp(−Δt/τ)).
    tau: f64,
    wssr_threshold: f64,
    /// ±t of every SPRT, or `sprt_error` (α = β) for Wald's thresholds.
    #[serde(default)]
    sprt_threshold: Option<f64>,
    #[serde(default)]
    sprt_error: Option<f64>,
    /// Design bias size per sensor (signatures).
    bias_sizes: Vec<f64>,
    /// The residual covariance (checks × checks); or `design_ensemble` with `noise`.
    #[serde(default)]
    covariance: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    design_ensemble: Option<DesignEnsembleSpec>,
    #[serde(default)]
    noise: Option<NoiseDiagonal>,
    #[serde(default = "yes")]
    diagonal_isolation: bool,
    /// The SPRTs start this many samples before the trigger (0: at the trigger sample).
    #[serde(default)]
    sprt_lookback: usize,
}

fn yes() -> bool {
    true
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignEnsembleSpec {
    size: usize,
    seed: u64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct NoiseDiagonal {
    q: Vec<f64>,
    r: Vec<f64>,
}

/// The accommodation bank of Appendix B: one estimator per sensor.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AccommodationSpec {
    /// K of eq. (B-4).
    blend: f64,
    #[serde(default)]
    relations: RelationsSpec,
}

/// Where each sensor's relation comes from.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
enum RelationsSpec {
    /// `checks[j]` (1-based into [[checks]]) for sensor j; check j for sensor j by default.
    Checks {
        #[serde(default)]
        checks: Option<Vec<usize>>,
    },
    /// The robust MISO ARMA model of each sensor (Table 5-8) of this order.
    MisoArma {
        order: usize,
        #[serde(default)]
        design_ensemble: Option<DesignEnsembleSpec>,
    },
    /// Row j of the robust AR predictor (B-9)-(B-18) of this order: models without controls.
    ArPredictor {
        order: usize,
        #[serde(default)]
        design_ensemble: Option<DesignEnsembleSpec>,
    },
}

impl Default for RelationsSpec {
    fn default() -> Self {
        RelationsSpec::Checks { checks: None }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SimulateSpec {
    #[serde(default)]
    title: String,
    duration: f64,
    seed: u64,
    model: ModelSpec,
    truth: TruthSpec,
    input: InputSpec,
    sensor_noise: Vec<f64>,
    #[serde(default)]
    failures: Vec<FailureSpec>,
    #[serde(default)]
    checks: Vec<CheckSpec>,
    /// Kalman gain rows (NS × NO); no KF residuals when absent.
    #[serde(default)]
    kalman_gain: Option<Vec<Vec<f64>>>,
    #[serde(default)]
    logic: Option<LogicSpec>,
    #[serde(default)]
    accommodation: Option<AccommodationSpec>,
}

/// Runs `fdcert simulate`.
pub(crate) fn run(session: &Session, a: &SpecArgs) -> Result<(), CliError> {
    let path = &a.spec;
    let spec: SimulateSpec = session.load_spec(path).map_err(|e| CliError::Input(e.to_string()))?;
    let bad_p = |e: ParityError| input(path, e);
    let bad_d = |e: DetectError| input(path, e);
    let (nominal, perturbation) = model_of(path, &spec.model)?;
    let truth = if spec.truth.perturbed {
        let pert = perturbation.clone().ok_or_else(|| input(path, "truth.perturbed = true needs model.uncertainty"))?;
        Ensemble::perturbed(&nominal, &pert, 1, spec.truth.seed, false).map_err(bad_p)?.models()[0].clone()
    } else {
        nominal.clone()
    };
    let ensemble = Ensemble::uniform(vec![nominal.clone()]).map_err(bad_p)?;
    let checks: Vec<ParityCheck> = given_checks(path, &spec.checks, &ensemble)?;
    let filter = match &spec.kalman_gain {
        None => None,
        Some(rows) => {
            let k = mat_from_rows("kalman_gain", rows).map_err(|e| input(path, e))?;
            Some(KalmanFilter::new(&nominal, k.as_ref()).map_err(bad_p)?)
        }
    };
    let input_model = match &spec.input {
        InputSpec::White { variances } => InputModel::White { variances: variances.clone() },
        InputSpec::Markov { variances, tau } => InputModel::Markov { variances: variances.clone(), tau: *tau },
    };
    let failures = spec
        .failures
        .iter()
        .enumerate()
        .map(|(i, f)| {
            if f.sensor == 0 || f.sensor > nominal.n_outputs() {
                return Err(input(
                    path,
                    format!("failures[{i}].sensor = {}: sensors are 1..={}", f.sensor, nominal.n_outputs()),
                ));
            }
            for (name, v) in [("time", f.time), ("size", f.size)] {
                if !v.is_finite() || (name == "time" && v < 0.0) {
                    return Err(input(path, format!("failures[{i}].{name} = {v}: must be finite (a time >= 0)")));
                }
            }
            Ok(BiasFailure { time: f.time, sensor: f.sensor - 1, size: f.size })
        })
        .collect::<Result<Vec<_>, _>>()?;
    if !(spec.duration > 0.0 && spec.duration.is_finite()) {
        return Err(input(path, format!("duration = {}: must be positive and finite", spec.duration)));
    }
    let frames = spec.duration / nominal.dt();
    let signals = (nominal.n_states() + 2 * nominal.n_outputs() + nominal.n_inputs() + 3 * checks.len() + 8) as f64;
    // The SPRTs' lookback keeps up to that many residual vectors (at most one per frame).
    let lookback = spec.logic.as_ref().map_or(0.0, |l| (l.sprt_lookback as f64).min(frames));
    let history = lookback * (nominal.n_outputs() as f64 * 8.0 + 64.0);
    session.check("this simulation", frames * signals * signals, frames * signals * 8.0 * 2.0 + history)?;
    let sim = Simulation {
        truth,
        input: input_model,
        sensor_noise: spec.sensor_noise.clone(),
        failures,
        duration: spec.duration,
        seed: spec.seed,
    };
    let mut bank = match &spec.accommodation {
        None => None,
        Some(acc) => {
            if spec.logic.is_none() {
                return Err(input(path, "accommodation needs [logic]: its isolations switch the estimators"));
            }
            Some(build_bank(path, acc, &checks, &nominal, perturbation.as_ref())?)
        }
    };
    let trace = simulate(&sim, &checks, filter.as_ref()).map_err(bad_d)?;
    let run = match &spec.logic {
        Some(logic) => {
            let mut two = build_logic(path, logic, &checks, &nominal, perturbation.as_ref())?;
            run_fdi(&trace, &mut two, bank.as_mut()).map_err(bad_d)?
        }
        None => FdiRun::default(),
    };
    let errors = run.estimate_errors(&trace).map_err(bad_d)?;
    let (events, wssr, sprt) = (&run.events, &run.trigger_statistics, &run.sprt_statistics);
    let dt = nominal.dt();
    let describe = |e: &FdiEvent| match e {
        FdiEvent::Triggered { step, trigger } => {
            json!({"event": "triggered", "time": *step as f64 * dt, "trigger": trigger + 1})
        }
        FdiEvent::Cleared { step } => json!({"event": "cleared", "time": *step as f64 * dt}),
        FdiEvent::Isolated { step, sensor } => {
            json!({"event": "isolated", "time": *step as f64 * dt, "sensor": sensor})
        }
    };
    if let Some(dir) = &a.out {
        out_dir(dir)?;
        let rows: Vec<Vec<f64>> = (0..trace.time.len())
            .map(|k| {
                let mut row = vec![trace.time[k]];
                row.extend(&trace.parity[k]);
                if let Some(v) = trace.kalman.get(k) {
                    row.extend(v);
                }
                row.extend(wssr.get(k).into_iter().flatten());
                row.extend(sprt.get(k).into_iter().flatten());
                row.extend(run.estimates.get(k).into_iter().flatten());
                row.extend(errors.get(k).into_iter().flatten());
                row
            })
            .collect();
        let mut header = vec!["t".to_string()];
        header.extend((1..=checks.len()).map(|i| format!("parity_{i}")));
        header.extend((1..=trace.kalman.first().map_or(0, Vec::len)).map(|i| format!("kf_{i}")));
        header.extend((1..=wssr.first().map_or(0, Vec::len)).map(|i| format!("wssr_{i}")));
        header.extend((1..=sprt.first().map_or(0, Vec::len)).map(|i| format!("sprt_{i}")));
        header.extend((1..=run.estimates.first().map_or(0, Vec::len)).map(|i| format!("estimate_{i}")));
        header.extend((1..=errors.first().map_or(0, Vec::len)).map(|i| format!("estimate_error_{i}")));
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        session.wrote([write_csv(&dir.join("trace.csv"), &header, &rows).map_err(|e| CliError::Input(e.to_string()))?]);
        if !run.estimates.is_empty() {
            session.wrote(
                accommodation_figure(&trace, &run, &errors)
                    .write(dir, "accommodation")
                    .map_err(|e| CliError::Input(e.to_string()))?,
            );
        }
    }
    if a.json {
        let mut doc = json!({
            "title": spec.title,
            "seed": spec.seed,
            "truth": {"perturbed": spec.truth.perturbed, "seed": spec.truth.seed},
            "events": events.iter().map(describe).collect::<Vec<_>>(),
            "time": trace.time,
            "outputs": trace.outputs,
            "true_outputs": trace.true_outputs,
            "controls": trace.controls,
            "parity": trace.parity,
            "kalman": trace.kalman,
            "wssr": wssr,
            "sprt": sprt,
            "truth_a": rows_of(sim.truth.a()),
        });
        // Without [accommodation] the key is left out (never null).
        if let Some(acc) = &spec.accommodation {
            doc["accommodation"] = json!({
                "blend": acc.blend,
                "relations": relations_label(&acc.relations),
                "estimates": run.estimates,
                "errors": errors,
            });
        }
        return print_json(session, &doc);
    }
    if !spec.title.is_empty() {
        println!("{}", spec.title);
    }
    println!("{} samples of {dt} s, seed {}", trace.time.len(), spec.seed);
    if spec.logic.is_none() {
        println!("no [logic]: residuals only (--json or --out for the trace)");
    }
    if spec.logic.is_some() {
        if events.is_empty() {
            println!("the WSSR/SPRT logic decided nothing (no trigger fired)");
        } else {
            println!("  {:>8}  decision of the WSSR/SPRT logic", "time, s");
        }
    }
    for e in events {
        let (step, what) = match e {
            FdiEvent::Triggered { step, trigger } => {
                (step, format!("triggered: WSSR trigger {} fired, the SPRTs start", trigger + 1))
            }
            FdiEvent::Cleared { step } => {
                (step, "cleared: every verify SPRT accepted no failure, monitoring again".into())
            }
            FdiEvent::Isolated { step, sensor } => {
                (step, format!("isolated: sensor {sensor}, every SPRT involving it voted for it"))
            }
        };
        println!("  {:>8.2}  {what}", *step as f64 * dt);
    }
    if let (Some(acc), Some(bank)) = (&spec.accommodation, &bank) {
        print_accommodation(acc, bank, &trace, &run, &errors).map_err(bad_d)?;
    }
    Ok(())
}

/// The accommodated sensor (the first isolated, else sensor 1): its true
/// output, measurement and estimate, then the estimate's and the
/// measurement's errors, with the isolation marked.
fn accommodation_figure(trace: &Trace, run: &FdiRun, errors: &[Vec<f64>]) -> Figure {
    let isolated = run.isolation();
    let i = isolated.map_or(0, |(s, _)| s);
    let series = |name: &str, values: &dyn Fn(usize) -> f64, color: usize, stroke: Stroke| Series {
        name: name.to_string(),
        points: (0..trace.time.len()).map(|k| (trace.time[k], values(k))).collect(),
        color,
        stroke,
    };
    let top = vec![
        series("true output (no noise, no failure)", &|k| trace.true_outputs[k][i], 0, Stroke::Solid),
        series("measurement", &|k| trace.outputs[k][i], 1, Stroke::Dashed),
        series("accommodated estimate", &|k| run.estimates[k][i], 2, Stroke::Solid),
    ];
    let bottom = vec![
        series("measurement error", &|k| trace.outputs[k][i] - trace.true_outputs[k][i], 1, Stroke::Dashed),
        series("estimate error", &|k| errors[k][i], 2, Stroke::Solid),
    ];
    let t_end = trace.time.last().copied().unwrap_or(0.0).max(1e-9);
    let panel = |caption: String, label: &str, mut curves: Vec<Series>| {
        let (lo, hi) = curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.1))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        // Headroom above the curves for the legend, which sits top right.
        let span = (hi - lo).max(1e-12);
        let range = (lo - 0.08 * span, hi + 0.45 * span);
        if let Some((_, k)) = isolated {
            let t = trace.time[k];
            curves.push(Series {
                name: format!("sensor {} isolated, {t:.2} s", i + 1),
                points: vec![(t, range.0), (t, hi + 0.05 * span)], // below the legend
                color: 5,
                stroke: Stroke::Dashed,
            });
        }
        Panel {
            title: caption,
            x: Axis { label: "time, s".into(), range: (0.0, t_end), scale: Scale::Linear },
            y: Axis { label: label.into(), range, scale: Scale::Linear },
            series: curves,
            markers: vec![],
        }
    };
    Figure {
        panels: vec![
            panel(
                format!("sensor {} and its accommodated estimate (Weiss et al. 1985, App. B)", i + 1),
                "output (model units)",
                top,
            ),
            panel(format!("sensor {}: errors against the true output", i + 1), "error (model units)", bottom),
        ],
        panel_size: (900, 420),
    }
}

fn relations_label(r: &RelationsSpec) -> String {
    match r {
        RelationsSpec::Checks { checks: None } => "checks: check j for sensor j".into(),
        RelationsSpec::Checks { checks: Some(c) } => {
            format!("checks: {}", c.iter().map(usize::to_string).collect::<Vec<_>>().join(", "))
        }
        RelationsSpec::MisoArma { order, .. } => format!("robust MISO ARMA models of order {order}"),
        RelationsSpec::ArPredictor { order, .. } => format!("robust AR predictor of order {order}"),
    }
}

/// RMS of each sensor's estimate error before and after the isolation,
/// beside the measurement's own error after it.
fn print_accommodation(
    acc: &AccommodationSpec,
    bank: &AccommodationBank,
    trace: &Trace,
    run: &FdiRun,
    errors: &[Vec<f64>],
) -> Result<(), DetectError> {
    let rms = |v: &mut dyn Iterator<Item = f64>| {
        let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
        match n {
            0 => "—".to_string(),
            _ if s == 0.0 => "0".to_string(),
            _ => format!("{:.3e}", (s / n as f64).sqrt()),
        }
    };
    let isolated = run.isolation();
    let split = isolated.map_or(errors.len(), |(_, k)| k);
    println!(
        "accommodation (Appendix B, blend K = {}, {}): RMS error (model units) against the outputs without noise and failures,",
        acc.blend,
        relations_label(&acc.relations)
    );
    match isolated {
        Some((sensor, k)) => println!(
            "before and after the isolation of sensor {} at {:.2} s (from then on its estimate is open loop)",
            sensor + 1,
            trace.time[k]
        ),
        None => println!("over the whole run (nothing was isolated: every estimate stayed closed loop)"),
    }
    println!(
        "  {:>6}  {:>15}  {:>15}  {:>18}  {:>11}",
        "sensor", "estimate before", "estimate after", "measurement after", "open-loop ρ"
    );
    let mut unstable = Vec::new();
    for (i, estimator) in bank.estimators().iter().enumerate() {
        let rho = estimator.open_loop_spectral_radius()?;
        if rho >= 1.0 {
            unstable.push((i + 1).to_string());
        }
        let before = rms(&mut errors[..split].iter().map(|e| e[i]));
        let after = rms(&mut errors[split..].iter().map(|e| e[i]));
        let measured = rms(&mut (split..errors.len()).map(|k| trace.outputs[k][i] - trace.true_outputs[k][i]));
        let mark = if isolated.is_some_and(|(s, _)| s == i) { "  (isolated)" } else { "" };
        let rho_cell = if rho == 0.0 { "0".to_string() } else { format!("{rho:.6}") };
        println!("  {:>6}  {before:>15}  {after:>15}  {measured:>18}  {rho_cell:>11}{mark}", i + 1);
    }
    if !unstable.is_empty() {
        println!(
            "open-loop ρ >= 1 for sensor {}: the relation's AR part is unstable, so that estimate drifts once the sensor is isolated",
            unstable.join(", ")
        );
    }
    Ok(())
}

/// The design ensemble of `de` drawn from the model's uncertainty, or the nominal model alone.
fn design_ensemble(
    path: &std::path::Path,
    de: Option<&DesignEnsembleSpec>,
    nominal: &fdcert_linsys::StateSpace,
    perturbation: Option<&Perturbation>,
) -> Result<Ensemble, CliError> {
    let bad_p = |e: ParityError| input(path, e);
    match (de, perturbation) {
        (Some(de), Some(p)) => Ensemble::perturbed(nominal, p, de.size, de.seed, false).map_err(bad_p),
        _ => Ensemble::uniform(vec![nominal.clone()]).map_err(bad_p),
    }
}

fn build_bank(
    path: &std::path::Path,
    acc: &AccommodationSpec,
    checks: &[ParityCheck],
    nominal: &fdcert_linsys::StateSpace,
    perturbation: Option<&Perturbation>,
) -> Result<AccommodationBank, CliError> {
    let bad_p = |e: ParityError| input(path, e);
    let bad_d = |e: DetectError| input(path, format!("accommodation: {e}"));
    let sensors = nominal.n_outputs();
    if let RelationsSpec::MisoArma { order, .. } | RelationsSpec::ArPredictor { order, .. } = &acc.relations {
        if *order > fdcert_parity::MAX_ORDER {
            return Err(input(
                path,
                format!("accommodation.relations.order = {order}: at most {}", fdcert_parity::MAX_ORDER),
            ));
        }
    }
    let estimators: Vec<SensorEstimator> = match &acc.relations {
        RelationsSpec::Checks { checks: chosen } => {
            let chosen: Vec<usize> = chosen.clone().unwrap_or_else(|| (1..=sensors).collect());
            if chosen.len() != sensors {
                return Err(input(
                    path,
                    format!("accommodation.relations.checks: {} entries for {sensors} sensors", chosen.len()),
                ));
            }
            chosen
                .iter()
                .enumerate()
                .map(|(i, &c)| {
                    let check = c.checked_sub(1).and_then(|c| checks.get(c)).ok_or_else(|| {
                        input(
                            path,
                            format!(
                                "accommodation.relations.checks[{i}] = {c}: the spec has checks 1..={}",
                                checks.len()
                            ),
                        )
                    })?;
                    SensorEstimator::new(check, i, acc.blend)
                        .map_err(|e| input(path, format!("accommodation of sensor {} by check {c}: {e}", i + 1)))
                })
                .collect::<Result<_, _>>()?
        }
        RelationsSpec::MisoArma { order, design_ensemble: de } => {
            let ens = design_ensemble(path, de.as_ref(), nominal, perturbation)?;
            (0..sensors)
                .map(|i| {
                    let model = miso_arma(&ens, i, *order).map_err(bad_p)?;
                    SensorEstimator::from_arma(&model, sensors, acc.blend).map_err(bad_d)
                })
                .collect::<Result<_, _>>()?
        }
        RelationsSpec::ArPredictor { order, design_ensemble: de } => {
            if nominal.n_inputs() > 0 {
                return Err(input(
                    path,
                    format!(
                        "accommodation.relations: the AR predictor (B-7)-(B-9) is for models without controls; this one has {}",
                        nominal.n_inputs()
                    ),
                ));
            }
            let ens = design_ensemble(path, de.as_ref(), nominal, perturbation)?;
            let predictor = robust_ar_predictor(&ens, *order).map_err(bad_p)?;
            (0..sensors)
                .map(|i| SensorEstimator::from_ar_predictor(&predictor, i, acc.blend).map_err(bad_d))
                .collect::<Result<_, _>>()?
        }
    };
    AccommodationBank::new(estimators).map_err(bad_d)
}

fn build_logic(
    path: &std::path::Path,
    logic: &LogicSpec,
    checks: &[ParityCheck],
    nominal: &fdcert_linsys::StateSpace,
    perturbation: Option<&Perturbation>,
) -> Result<TwoLevel, CliError> {
    let bad_p = |e: ParityError| input(path, e);
    let bad_d = |e: DetectError| input(path, e);
    let n = checks.len();
    if n != nominal.n_outputs() {
        return Err(input(
            path,
            format!("logic needs one check per sensor: {n} checks for {} sensors", nominal.n_outputs()),
        ));
    }
    let covariance = match (&logic.covariance, &logic.design_ensemble, &logic.noise) {
        (Some(rows), None, _) => mat_from_rows("logic.covariance", rows).map_err(|e| input(path, e))?,
        (None, Some(de), Some(noise)) => {
            let ens = design_ensemble(path, Some(de), nominal, perturbation)?;
            let order = checks.iter().map(|c| c.window.order).max().unwrap_or(0);
            let window = Window::new(order, nominal.n_outputs(), nominal.n_inputs());
            let z = acf(&ens, &Noise::diagonal(&noise.q, &noise.r).map_err(bad_p)?, &window).map_err(bad_p)?;
            let mut w = Mat::<f64>::zeros(n, window.len());
            for (i, c) in checks.iter().enumerate() {
                for (j, x) in c.window.embed(&c.coefficients, &window).map_err(bad_p)?.into_iter().enumerate() {
                    w[(i, j)] = x;
                }
            }
            &w * &z * w.transpose()
        }
        _ => return Err(input(path, "logic: give `covariance`, or `design_ensemble` with `noise`")),
    };
    let thresholds = match (logic.sprt_threshold, logic.sprt_error) {
        (Some(t), None) => (t, -t),
        (None, Some(e)) => wald_thresholds(e, e).map_err(bad_d)?,
        _ => return Err(input(path, "logic: give `sprt_threshold` or `sprt_error`")),
    };
    let sens: Vec<Vec<f64>> =
        checks.iter().map(ParityCheck::bias_sensitivities).collect::<Result<_, _>>().map_err(bad_p)?;
    TwoLevel::for_sensor_checks(&SensorChecks {
        sensitivities: &sens,
        covariance: covariance.as_ref(),
        bias_sizes: &logic.bias_sizes,
        alpha: age_weight(nominal.dt(), logic.tau).map_err(bad_d)?,
        wssr_threshold: logic.wssr_threshold,
        sprt_thresholds: thresholds,
        diagonal_isolation: logic.diagonal_isolation,
    })
    .map(|t| t.with_lookback(logic.sprt_lookback))
    .map_err(bad_d)
}
