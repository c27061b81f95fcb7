//! `fdcert simulate SPEC`: seed 003's program SIMULATE — the linear plant
//! with white or first-order-Markov controls, sensor noise, a perturbed truth
//! model and bias failures; parity and Kalman-filter residuals; the two-level
//! WSSR/SPRT logic on the parity residuals.

use super::CliError;
use super::spec_parts::{CheckSpec, ModelSpec, SpecArgs, given_checks, input, model_of, out_dir, print_json, rows_of};
use crate::figure::write_csv;
use fdcert_detect::{
    BiasFailure, DetectError, FdiEvent, InputModel, SensorChecks, Simulation, TwoLevel, age_weight, simulate,
    wald_thresholds,
};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::mat_from_rows;
use fdcert_parity::{Ensemble, KalmanFilter, Noise, ParityCheck, ParityError, Window, acf};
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
}

/// Runs `fdcert simulate`.
pub(crate) fn run(a: &SpecArgs) -> Result<(), CliError> {
    let path = &a.spec;
    let spec: SimulateSpec = super::session::load_spec(path).map_err(|e| CliError::Input(e.to_string()))?;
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
    super::budget::check("this simulation", frames * signals * signals, frames * signals * 8.0 * 2.0)?;
    let sim = Simulation {
        truth,
        input: input_model,
        sensor_noise: spec.sensor_noise.clone(),
        failures,
        duration: spec.duration,
        seed: spec.seed,
    };
    let trace = simulate(&sim, &checks, filter.as_ref()).map_err(bad_d)?;
    let mut events = Vec::new();
    let (mut wssr, mut sprt) = (Vec::new(), Vec::new());
    if let Some(logic) = &spec.logic {
        let mut two = build_logic(path, logic, &checks, &nominal, perturbation.as_ref())?;
        for v in &trace.parity {
            events.extend(two.step(v).map_err(bad_d)?);
            wssr.push(two.trigger_statistics());
            sprt.push(two.sprt_statistics());
        }
    }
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
                row
            })
            .collect();
        let mut header = vec!["t".to_string()];
        header.extend((1..=checks.len()).map(|i| format!("parity_{i}")));
        header.extend((1..=trace.kalman.first().map_or(0, Vec::len)).map(|i| format!("kf_{i}")));
        header.extend((1..=wssr.first().map_or(0, Vec::len)).map(|i| format!("wssr_{i}")));
        header.extend((1..=sprt.first().map_or(0, Vec::len)).map(|i| format!("sprt_{i}")));
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        write_csv(&dir.join("trace.csv"), &header, &rows).map_err(|e| CliError::Input(e.to_string()))?;
    }
    if a.json {
        return print_json(&json!({
            "title": spec.title,
            "seed": spec.seed,
            "truth": {"perturbed": spec.truth.perturbed, "seed": spec.truth.seed},
            "events": events.iter().map(describe).collect::<Vec<_>>(),
            "time": trace.time,
            "parity": trace.parity,
            "kalman": trace.kalman,
            "wssr": wssr,
            "sprt": sprt,
            "truth_a": rows_of(sim.truth.a()),
        }));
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
    for e in &events {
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
    Ok(())
}

fn build_logic(
    path: &std::path::Path,
    logic: &LogicSpec,
    checks: &[ParityCheck],
    nominal: &fdcert_linsys::StateSpace,
    perturbation: Option<&fdcert_parity::Perturbation>,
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
            let ens = match perturbation {
                Some(p) => Ensemble::perturbed(nominal, p, de.size, de.seed, false).map_err(bad_p)?,
                None => Ensemble::uniform(vec![nominal.clone()]).map_err(bad_p)?,
            };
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
