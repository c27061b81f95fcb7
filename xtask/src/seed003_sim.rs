//! Seed 003 (NASA CR-174797) Sec. 5.1.4 and Fig. 5-7: the SIMULATE runs —
//! the five zeroth-order detection residuals of Table 5-1 on a perturbed
//! linear F-100 with a 50 rpm N1 bias at 1.0 s (Figs. 5-3 to 5-6), and the
//! Kalman-filter residuals of the same run (Fig. 5-7), from `fdcert::detect`.
//!
//! The authors' run cannot be replayed (their truth model and noise came
//! from an unknown generator), so the text's event times — a false trigger
//! near 0.42 s, the SPRTs turned off by 0.70 s, sensor 1 isolated at 1.24 s —
//! are compared with their distribution over seeded runs, each with its own
//! perturbed truth model and input.

use crate::band::{Band, percentile};
use crate::report::{Report, Verdict};
use crate::seed003_data::{f64s, model, printed_gain, published};
use fdcert::detect::{
    BiasFailure, FdiEvent, InputModel, SensorChecks, Simulation, Trace, TwoLevel, age_weight, simulate,
};
use fdcert::figure::{Axis, Figure, Panel, Scale, Series, Stroke, write_csv};
use fdcert::linsys::faer::Mat;
use fdcert::parity::{KalmanFilter, ParityCheck, Window, acf};
use std::fmt::Write as _;
use std::sync::OnceLock;

const DIR: &str = "seed003";
/// SIM_SEED of Fig. C-7, for the run that is plotted.
const SIM_SEED: u64 = 398_219;
/// Seeded runs behind each event-time band.
const RUNS: u64 = 2_000;
/// Length of every SIMULATE run, s (Figs. 5-3 to 5-7).
const DURATION: f64 = 2.0;
/// SEED0 of Fig. C-2, for the design ensemble behind the SPRT covariances.
const DESIGN_SEED: u64 = 239_457;
/// Fig. C-7's THR_WSSR (given for trigger 1; the others are elided and taken equal).
const WSSR_THRESHOLD: f64 = 4.0;
/// t± = ±9.2 (Sec. 5.1.4).
const SPRT_THRESHOLDS: (f64, f64) = (9.2, -9.2);

/// Table 5-1's five checks, FTIT of check 1 read 0.4465 (Table 4-4).
fn checks() -> Vec<ParityCheck> {
    published()["table_5_1"]
        .as_array()
        .unwrap()
        .iter()
        .map(|row| {
            let mut w = f64s(&row["w"]);
            if row["sensor"] == 1 {
                w[4] = 0.4465;
            }
            ParityCheck { window: Window::new(0, 5, 5), coefficients: w, metric: row["metric"].as_f64().unwrap() }
        })
        .collect()
}

/// The logic of Fig. 5-2 for these checks, with covariances from a design ensemble.
fn logic(diagonal_isolation: bool) -> TwoLevel {
    static BASE: OnceLock<[TwoLevel; 2]> = OnceLock::new();
    BASE.get_or_init(|| {
        [false, true].map(|diagonal_isolation| {
            let m = model();
            let cks = checks();
            let ensemble = m.ensemble(20, DESIGN_SEED, false).expect("valid");
            let a = acf(&ensemble, &m.design_noise().expect("valid"), &Window::new(0, 5, 5)).expect("stable");
            let w = Mat::from_fn(5, 10, |i, j| cks[i].coefficients[j]);
            let cov = &w * &a * w.transpose();
            let sens: Vec<Vec<f64>> = cks
                .iter()
                .map(ParityCheck::bias_sensitivities)
                .collect::<Result<_, _>>()
                .expect("checks fit their window");
            TwoLevel::for_sensor_checks(&SensorChecks {
                sensitivities: &sens,
                covariance: cov.as_ref(),
                bias_sizes: &m.design_inputs.bias_sizes,
                alpha: age_weight(m.dt, 0.02).expect("valid"),
                wssr_threshold: WSSR_THRESHOLD,
                sprt_thresholds: SPRT_THRESHOLDS,
                diagonal_isolation,
            })
            .expect("positive-definite residual covariance")
        })
    })[usize::from(diagonal_isolation)]
    .clone()
}

/// Fuel flow first-order Markov, τ = 0.1 s, σ = 350 PPH (scaled by S_u = 1.5e4); other controls still.
fn input() -> InputModel {
    let s = 350.0 / model().scale_controls[0];
    InputModel::Markov { variances: vec![s * s, 0.0, 0.0, 0.0, 0.0], tau: 0.1 }
}

fn run(seed: u64, with_failure: bool) -> Trace {
    let m = model();
    let truth = m.ensemble(1, seed, false).expect("valid").models()[0].clone();
    let filter = KalmanFilter::new(&m.system().expect("valid"), printed_gain().as_ref()).expect("stabilising");
    let sim = Simulation {
        truth,
        input: input(),
        sensor_noise: vec![0.0; 5],
        failures: if with_failure {
            vec![BiasFailure { time: 1.0, sensor: 0, size: m.design_inputs.bias_sizes[0] }]
        } else {
            vec![]
        },
        duration: DURATION,
        seed,
    };
    simulate(&sim, &checks(), Some(&filter)).expect("valid simulation")
}

/// The logic over a trace: events, per-step statistics, the step each test decided.
struct Logged {
    events: Vec<FdiEvent>,
    wssr: Vec<Vec<f64>>,
    sprt: Vec<Vec<f64>>,
    decided_at: Vec<Option<usize>>,
    pairs: Vec<(usize, usize)>,
}

fn run_logic(trace: &Trace, diagonal_isolation: bool) -> Logged {
    let mut l = logic(diagonal_isolation);
    let pairs = l.test_pairs();
    let mut out =
        Logged { events: Vec::new(), wssr: Vec::new(), sprt: Vec::new(), decided_at: vec![None; pairs.len()], pairs };
    for (k, v) in trace.parity.iter().enumerate() {
        let ev = l.step(v).expect("five residuals");
        if ev.iter().any(|e| matches!(e, FdiEvent::Triggered { .. })) {
            out.decided_at.iter_mut().for_each(|d| *d = None);
        }
        for (d, vote) in out.decided_at.iter_mut().zip(l.votes()) {
            if vote.is_some() && d.is_none() {
                *d = Some(k);
            }
        }
        out.events.extend(ev);
        out.wssr.push(l.trigger_statistics());
        out.sprt.push(l.sprt_statistics());
    }
    out
}

fn series(time: &[f64], values: &[Vec<f64>], pick: &[usize], names: &[String], scale: f64) -> Vec<Series> {
    pick.iter()
        .zip(names)
        .enumerate()
        .map(|(c, (&i, name))| Series {
            name: name.clone(),
            points: time.iter().zip(values).map(|(&t, v)| (t, scale * v[i])).collect(),
            color: c % 6,
            stroke: Stroke::Solid,
        })
        .collect()
}

/// One time-series panel of the columns `pick` of `values` (scaled), with a range that fits them.
fn panel(
    title: &str,
    y: &str,
    (time, values): (&[f64], &[Vec<f64>]),
    pick: &[usize],
    names: &[String],
    scale: f64,
) -> Panel {
    Panel {
        title: title.into(),
        x: Axis { label: "time (s)".into(), range: (0.0, DURATION), scale: Scale::Linear },
        y: Axis { label: y.into(), range: span(values, pick, scale), scale: Scale::Linear },
        series: series(time, values, pick, names, scale),
        markers: vec![],
    }
}

fn span(values: &[Vec<f64>], pick: &[usize], scale: f64) -> (f64, f64) {
    let (lo, hi) = values
        .iter()
        .flat_map(|v| pick.iter().map(move |&i| scale * v[i]))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let pad = 0.05 * (hi - lo).max(1e-12);
    (lo - pad, hi + pad)
}

/// Event times over `RUNS` seeded runs; +∞ where a run has no such event in
/// the window, so that the bands are of the unconditional distribution.
struct Events {
    trigger: Vec<f64>,
    clear_after: Vec<f64>,
    isolation: Vec<f64>,
    s51_last: Vec<bool>,
    delays: Vec<Vec<f64>>,
    isolated_1: u64,
    isolated_other: u64,
}

fn events(diagonal_isolation: bool) -> Events {
    let dt = model().dt;
    let mut e = Events {
        trigger: Vec::new(),
        clear_after: Vec::new(),
        isolation: Vec::new(),
        s51_last: Vec::new(),
        delays: Vec::new(),
        isolated_1: 0,
        isolated_other: 0,
    };
    for i in 0..RUNS {
        let logged = run_logic(&run(SIM_SEED + 1 + i, true), diagonal_isolation);
        let first = logged
            .events
            .iter()
            .find_map(|x| if let FdiEvent::Triggered { step, .. } = x { Some(*step) } else { None });
        match first.filter(|&s| (s as f64) * dt < 1.0) {
            Some(s) => {
                e.trigger.push(s as f64 * dt);
                // Among runs with a false trigger: the time to clear it, +∞ if not before the failure.
                let cleared = logged
                    .events
                    .iter()
                    .find_map(|x| if let FdiEvent::Cleared { step } = x { Some(*step) } else { None });
                e.clear_after
                    .push(cleared.filter(|&c| (c as f64) * dt < 1.0).map_or(f64::INFINITY, |c| (c - s) as f64 * dt));
            }
            None => e.trigger.push(f64::INFINITY),
        }
        let isolated = logged
            .events
            .iter()
            .find_map(|x| if let FdiEvent::Isolated { step, sensor } = x { Some((*step, *sensor)) } else { None });
        match isolated {
            Some((s, 1)) => {
                e.isolated_1 += 1;
                e.isolation.push(s as f64 * dt);
                // s51 has the longest delay when no test involving sensor 1 decided after it (ties count).
                let involved: Vec<usize> =
                    (0..logged.pairs.len()).filter(|&k| logged.pairs[k].0 == 1 || logged.pairs[k].1 == 1).collect();
                let s51 = logged.pairs.iter().position(|p| *p == (5, 1)).expect("the (5, 1) test");
                let latest = involved.iter().filter_map(|&k| logged.decided_at[k]).max();
                e.s51_last.push(latest.is_some() && logged.decided_at[s51] == latest);
                e.delays.push(
                    involved
                        .iter()
                        .map(|&k| logged.decided_at[k].map_or(f64::NAN, |d| (d as f64 - s as f64) * dt))
                        .collect(),
                );
            }
            Some(_) => {
                e.isolated_other += 1;
                e.isolation.push(f64::INFINITY);
            }
            None => e.isolation.push(f64::INFINITY),
        }
    }
    e
}

/// Figs. 5-3 to 5-7 from the SIM_SEED run, and the event-time bands.
pub fn figs5_3_to_5_7(r: &mut Report) {
    let out = r.dir().join(DIR);
    let trace = run(SIM_SEED, true);
    let logged = run_logic(&trace, true);
    let t = &trace.time;
    let five: Vec<usize> = (0..5).collect();
    let names = |prefix: &str| (1..=5).map(|i| format!("{prefix}{i}")).collect::<Vec<_>>();
    let verify: Vec<usize> = (0..5).collect();
    let vs1: Vec<usize> =
        logged.pairs.iter().enumerate().filter(|(_, p)| p.1 == 1 && p.0 > 1).map(|(i, _)| i).collect();
    let mut pick56 = vec![0usize];
    pick56.extend(&vs1);
    let fig = Figure {
        panels: vec![
            panel(
                "Weiss et al. 1985 Fig. 5-3: the five zeroth-order detection residuals (×1000), noiseless, 50 rpm N1 bias at 1.0 s",
                "residual ×1000 (scaled)",
                (t, &trace.parity),
                &five,
                &names("v"),
                1e3,
            ),
            panel("Fig. 5-4: WSSR statistics (α = e⁻¹ = 0.37)", "s_k", (t, &logged.wssr), &five, &names("WSSR "), 1.0),
            panel(
                "Fig. 5-5: SPRTs of each sensor failure against no failure (t± = ±9.2)",
                "s_i0",
                (t, &logged.sprt),
                &verify,
                &(1..=5).map(|i| format!("s{i}0")).collect::<Vec<_>>(),
                1.0,
            ),
            panel(
                "Fig. 5-6: SPRTs for sensor-1 failures (s10 and s21 … s51)",
                "s",
                (t, &logged.sprt),
                &pick56,
                &["s10".into(), "s21".into(), "s31".into(), "s41".into(), "s51".into()],
                1.0,
            ),
            panel(
                "Fig. 5-7: Kalman-filter residuals (×1000), same run, Table 5-2's gain",
                "KF residual ×1000",
                (t, &trace.kalman),
                &five,
                &names("v_KF "),
                1e3,
            ),
        ],
        panel_size: (900, 380),
    };
    r.figure(&fig, &out, "figs5_3_to_5_7");
    let rows: Vec<Vec<f64>> = (0..t.len())
        .map(|k| {
            let mut row = vec![t[k]];
            row.extend(&trace.parity[k]);
            row.extend(&logged.wssr[k]);
            row.extend(&logged.sprt[k]);
            row.extend(&trace.kalman[k]);
            row
        })
        .collect();
    let mut header = vec!["t".to_string()];
    header.extend(names("v"));
    header.extend(names("wssr"));
    header.extend(logged.pairs.iter().map(|(a, b)| format!("s{a}{b}")));
    header.extend(names("kf"));
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    write_csv(&out.join("figs5_3_to_5_7.csv"), &header, &rows).expect("writable");

    // Event times over seeded runs, under both readings of the isolate SPRTs' SP_COV.
    let used = events(true);
    let full = events(false);
    // Bands over every run (+∞ for a run without the event): a band that spans the
    // whole window in which the event can happen admits every time and is not judged.
    let check_band = |r: &mut Report,
                      claim: &str,
                      published: f64,
                      (values, full_values): (&[f64], Option<&[f64]>),
                      what: &str,
                      window: (f64, f64)| {
        let band = Band::of(values.to_vec());
        // The same runs with the isolate SPRTs on the full SP_COV (the printed logic's reading not used).
        let beside = full_values.map_or(String::new(), |full_values| {
            let full_band = Band::of(full_values.to_vec());
            format!(
                "isolate SPRTs on a diagonal SP_COV (reading chosen); with the full SP_COV: {} → {}",
                full_band.show(),
                if full_band.contains(published) { "pass" } else { "fail" }
            )
        });
        let with = values.iter().filter(|v| v.is_finite()).count();
        let (verdict, evidence) = if band.lo <= window.0 && band.hi >= window.1 {
            (
                Verdict::NotJudged,
                format!(
                    "the band covers the whole window [{}, {}] s in which the event can happen; {beside}",
                    window.0, window.1
                ),
            )
        } else {
            (Verdict::of(band.contains(published)), beside)
        };
        r.check(
            claim,
            &format!("{published} s"),
            &format!(
                "{}; published at {} ({with} of {} runs with {what}, the others counted as +∞)",
                band.show(),
                percentile(values.iter().copied(), published),
                values.len()
            ),
            "inside the 1-99 % band",
            verdict,
            &evidence,
        );
    };
    check_band(
        r,
        "Sec. 5.1.4: a false trigger before the failure (WSSR thresholds set so that it came at 0.42 s)",
        0.42,
        (&used.trigger, None),
        "a trigger before 1.0 s",
        (0.0, 1.0),
    );
    check_band(
        r,
        "Sec. 5.1.4: after the false trigger all verify SPRTs accept no failure (by 0.70 s: 0.28 s later)",
        0.28,
        (&used.clear_after, None),
        "a false trigger cleared before 1.0 s",
        (0.0, 1.0),
    );
    check_band(
        r,
        "Sec. 5.1.4: correct isolation of sensor 1 (at 1.24 s)",
        1.24,
        (&used.isolation, Some(&full.isolation)),
        "sensor 1 isolated",
        (1.0, DURATION),
    );
    let last = used.s51_last.iter().filter(|x| **x).count();
    r.check(
        "Sec. 5.1.4: the most difficult decision (longest SPRT delay) is between sensors 1 and 5",
        "s51 decides last",
        &format!("s51 decides last (ties included) in {last} of {} runs isolating sensor 1", used.s51_last.len()),
        "in most runs",
        Verdict::of(2 * last > used.s51_last.len()),
        &{
            let full_last = full.s51_last.iter().filter(|x| **x).count();
            format!(
                "isolate SPRTs on a diagonal SP_COV (reading chosen); with the full SP_COV: {full_last} of {} → {}",
                full.s51_last.len(),
                if 2 * full_last > full.s51_last.len() { "pass" } else { "fail" }
            )
        },
    );
    let mut note = String::new();
    let _ = writeln!(
        note,
        "Configuration (Sec. 5.1.4, Fig. C-7): truth = one model drawn by eq. (C-2) per run; fuel flow first-order \
         Markov (τ = 0.1 s, σ = 350 PPH, the other controls still); no sensor noise (Fig. 5-3 is noiseless); 50 rpm N1 \
         bias (5e-3 scaled) from 1.0 s; Table 5-1's checks; WSSR α = exp(−Δt/τ) = {:.3} with threshold {WSSR_THRESHOLD} \
         on every residual (Fig. C-7 gives it for trigger 1); SPRTs as in Fig. 5-2 (verify: residual j, signatures \
         BFM_j c_jj and 0; isolate (i, j): residuals i and j), covariances W·ACF·Wᵀ of an NL = 20 design ensemble \
         (SEED0 {DESIGN_SEED} through ChaCha20) with Fig. C-2's noise; t± = ±9.2. The plotted run uses SIM_SEED \
         {SIM_SEED}; the bands come from {RUNS} runs with seeds SIM_SEED + 1 … .",
        age_weight(model().dt, 0.02).expect("valid")
    );
    let _ = writeln!(
        note,
        "\nIsolate SPRTs read with a diagonal SP_COV (the two residuals treated as uncorrelated; Fig. C-7 elides the \
         isolate tests' inputs). Of {RUNS} runs, {} isolate sensor 1, {} another sensor, {} nothing by 2.0 s. With the \
         full 2×2 covariance of the residual pair instead: {} isolate sensor 1 (median at {:.2} s), {} another sensor, \
         and s51 decides last in only {} of {} — there the verify test s10 is usually the last, so the text's \
         \"most difficult decision between 1 and 5\" points to the diagonal reading. Events of the plotted run: {:?}.",
        used.isolated_1,
        used.isolated_other,
        RUNS - used.isolated_1 - used.isolated_other,
        full.isolated_1,
        Band::of(full.isolation.iter().copied().filter(|v| v.is_finite()).collect()).median,
        full.isolated_other,
        full.s51_last.iter().filter(|x| **x).count(),
        full.s51_last.len(),
        logged.events
    );
    let pairs = run_logic(&run(SIM_SEED, true), true).pairs;
    let involved: Vec<(usize, usize)> = pairs.iter().copied().filter(|p| p.0 == 1 || p.1 == 1).collect();
    let medians: Vec<String> = (0..involved.len())
        .map(|c| {
            let mut v: Vec<f64> = used.delays.iter().map(|d: &Vec<f64>| d[c]).filter(|x| x.is_finite()).collect();
            v.sort_by(f64::total_cmp);
            format!("s{}{}: {:.2} s", involved[c].0, involved[c].1, v.get(v.len() / 2).copied().unwrap_or(f64::NAN))
        })
        .collect();
    let _ = writeln!(
        note,
        "\nDecision time of each sensor-1 test relative to the isolation (median over runs isolating sensor 1): {}.",
        medians.join(", ")
    );
    let clean = run(SIM_SEED, false);
    let last = trace.kalman.len() - 1;
    let response: Vec<f64> = (0..5).map(|i| 1e3 * (trace.kalman[last][i] - clean.kalman[last][i])).collect();
    let _ = writeln!(
        note,
        "\nFig. 5-7: the KF residual's response to the bias alone (the run minus the same run without failure) at 2.0 s \
         is [{}]×1e-3; it tends to E{{v_KF}} = [4.14, −0.41, −0.32, −0.20, 1.49]×1e-3 (seed003-table5-2) as the slowest \
         filter mode (−0.82 rad/s) settles.",
        response.iter().map(|x| format!("{x:.2}")).collect::<Vec<_>>().join(", ")
    );
    r.note(&note);
}
