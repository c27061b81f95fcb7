//! Wheeler et al. (Wheeler, Seiler, Packard, Balas: LTV fault detection under
//! Markov fault chains): Figs. 4-7 of the pitot-static example and the
//! claims of Sec. IV-C, from `fdcert::examples::pitot` and fdcert-faultchain.

use crate::report::{Report, Verdict};
use fdcert::examples::pitot::{PAPER, PitotExample};
use fdcert::faultchain::{
    Activity, Algorithm, Analysis, AnalysisOptions, Precision, Threshold, analyze, fault_response, residual_moments,
};
use fdcert::figure::{Axis, Figure, Panel, Scale, Series, Stroke, write_csv};
use serde_json::Value;
use std::fmt::Write as _;

const DIR: &str = "seed000";
/// 20 minutes at Δt = 0.05 s.
const HORIZON: usize = 24_000;
/// The fault of Figs. 4-5 at 1 min.
const FAULT_AT: usize = 1_200;
/// Thresholds of Figs. 6-7, m.
const EPS: [f64; 3] = [2.0, 3.5, 5.0];
/// Bound on every metric of Figs. 6-7 (bounded mode).
const TOL: f64 = 1e-9;

fn minutes(k: usize) -> f64 {
    k as f64 * PAPER.dt / 60.0
}

fn fact(r: &mut Report, claim: &str, published: &str, computed: String, tolerance: &str, holds: bool) {
    r.check(claim, published, &computed, tolerance, Verdict::of(holds), "");
}

/// Mean and σ of the residual, nominal and with the fault of `channel` at 1 min, for one washout a.
fn fault_case(a: f64, channel: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let ex = PitotExample { washout: a, ..PAPER };
    let model = ex.model(HORIZON).expect("valid");
    let det = model.detector();
    let (mean, sd) = residual_moments(&det).expect("noise reaches r");
    let comps = ex.components().expect("valid q");
    let g = fault_response(&det, &comps[channel], FAULT_AT, HORIZON).expect("within the horizon");
    (mean, sd, g)
}

/// Figs. 4 (f_t) and 5 (f_s): residual mean and ±3σ band, nominal and faulty, a = 0.003 and 0.0075.
fn fault_figure(r: &mut Report, channel: usize, fig: &str) -> [(Vec<f64>, Vec<f64>, Vec<f64>); 2] {
    let cases = [fault_case(0.003, channel), fault_case(0.0075, channel)];
    let step = 20; // 1 s
    let ks: Vec<usize> = (0..=HORIZON).step_by(step).collect();
    let mut series = Vec::new();
    let (nom_mean, nom_sd, _) = &cases[0];
    let band = |m: &[f64], s: &[f64], sign: f64, g: Option<&[f64]>| -> Vec<(f64, f64)> {
        ks.iter().map(|&k| (minutes(k), m[k] + g.map_or(0.0, |g| g[k]) + sign * 3.0 * s[k])).collect()
    };
    series.push(Series {
        name: "nominal mean".into(),
        points: band(nom_mean, nom_sd, 0.0, None),
        color: 5,
        stroke: Stroke::Solid,
    });
    for (i, (a, (m, s, g))) in [0.003, 0.0075].iter().zip(&cases).enumerate() {
        let color = if i == 0 { 0 } else { 2 };
        series.push(Series {
            name: format!("fault, a = {a}: mean"),
            points: band(m, s, 0.0, Some(g)),
            color,
            stroke: Stroke::Solid,
        });
        for sign in [-1.0, 1.0] {
            series.push(Series {
                name: if sign > 0.0 { format!("a = {a}: ±3σ") } else { String::new() },
                points: band(m, s, sign, Some(g)),
                color,
                stroke: Stroke::Dashed,
            });
        }
    }
    let (lo, hi) = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let name = if channel == 0 { "total pressure (f_t = -40 Pa)" } else { "static pressure (f_s = 50 Pa)" };
    let figure = Figure {
        panels: vec![Panel {
            title: format!("Wheeler et al. {fig}: residual with a {name} fault at 1 min (mean, ±3σ)"),
            x: Axis { label: "time, min".into(), range: (0.0, 20.0), scale: Scale::Linear },
            y: Axis { label: "residual r, m".into(), range: (lo - 0.3, hi + 0.3), scale: Scale::Linear },
            series,
            markers: vec![],
        }],
        panel_size: (900, 560),
    };
    let out = r.dir().join(DIR);
    r.figure(&figure, &out, &fig.to_lowercase().replace(". ", ""));
    let rows: Vec<Vec<f64>> = ks
        .iter()
        .map(|&k| {
            let mut row = vec![minutes(k)];
            for (m, s, g) in &cases {
                row.extend([m[k], s[k], g[k]]);
            }
            row
        })
        .collect();
    write_csv(
        &out.join(format!("{}.csv", fig.to_lowercase().replace(". ", ""))),
        &[
            "t_min",
            "mean_a0.003",
            "sd_a0.003",
            "fault_response_a0.003",
            "mean_a0.0075",
            "sd_a0.0075",
            "fault_response_a0.0075",
        ],
        &rows,
    )
    .expect("writable");
    cases
}

/// Fig. 4: the total-pressure fault; Fig. 5: the static-pressure fault, and the claims about them.
pub fn fig4_5(r: &mut Report) {
    let ft = fault_figure(r, 0, "Fig. 4");
    let fs = fault_figure(r, 1, "Fig. 5");
    let sd = ft[0].1[FAULT_AT];
    let (jump_s, jump_t) = (fs[0].2[FAULT_AT], ft[0].2[FAULT_AT]);
    fact(
        r,
        "the f_s response jumps at the fault (direct feedthrough); f_t has none (Sec. IV-C, Fig. 5)",
        "instantaneous jump",
        format!("at 1 min: f_s {jump_s:.4} m ({:.0} σ), f_t {jump_t:.1e} m", jump_s.abs() / sd),
        "|f_s jump| >= 10σ, |f_t jump| <= 1e-9 m",
        jump_s.abs() >= 10.0 * sd && jump_t.abs() <= 1e-9,
    );
    // Zero crossing of the faulty mean after the jump (a = 0.003).
    let (mean, _, g) = &fs[0];
    let crossing = (FAULT_AT + 1..=HORIZON).find(|&k| (mean[k] + g[k]).signum() != (mean[k - 1] + g[k - 1]).signum());
    let t_cross = crossing.map(minutes);
    fact(
        r,
        "the f_s residual changes sign between about 3 and 8 min (Sec. IV-C)",
        "between 3 and 8 min",
        match t_cross {
            Some(t) => format!("mean crosses zero at {t:.2} min"),
            None => "no sign change".into(),
        },
        "crossing in [3, 8] min",
        t_cross.is_some_and(|t| (3.0..=8.0).contains(&t)),
    );
    // Settling and separation of the f_t response (no jump), for the two washouts.
    let settle = |g: &[f64]| -> f64 {
        let end = g[HORIZON];
        let k = (FAULT_AT..=HORIZON).rev().find(|&k| (g[k] - end).abs() > 0.05 * end.abs()).unwrap_or(FAULT_AT);
        minutes(k) - minutes(FAULT_AT)
    };
    let sep = |g: &[f64]| g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (s1, s2) = (settle(&ft[0].2), settle(&ft[1].2));
    let (p1, p2) = (sep(&ft[0].2), sep(&ft[1].2));
    fact(
        r,
        "larger a reaches steady state sooner but separates the fault less (Sec. IV-C, Figs. 4-5)",
        "a = 0.0075 faster, a = 0.003 more separation",
        format!(
            "f_t: within 5 % of its 20-min value after {s1:.1} min (a = 0.003) vs {s2:.1} min (0.0075); largest |Δr| {p1:.3} m vs {p2:.3} m"
        ),
        "s(0.0075) < s(0.003) and sep(0.0075) < sep(0.003)",
        s2 < s1 && p2 < p1,
    );
}

/// The pitot metrics over 20 min for one washout and noise variance.
fn metrics(ex: &PitotExample, steps: &[usize]) -> Analysis {
    let model = ex.model(*steps.last().expect("steps")).expect("valid");
    let ths: Vec<Threshold> = EPS.iter().map(|&e| Threshold::Constant(e)).collect();
    let options = AnalysisOptions {
        algorithm: Algorithm::Superposition,
        precision: Precision::Bounded { tol: TOL },
        progress: None,
    };
    analyze(&model.detector(), &ex.components().expect("valid q"), &ths, steps, &options).expect("valid analysis")
}

fn metric_figure(
    r: &mut Report,
    a: &Analysis,
    stem: &str,
    title: &str,
    pick: [fn(&fdcert::faultchain::StepMetrics) -> f64; 2],
    labels: [&str; 2],
    log: bool,
) {
    let t: Vec<f64> = a.k.iter().map(|&k| minutes(k)).collect();
    let mut series = Vec::new();
    for (j, s) in a.thresholds.iter().enumerate() {
        for (p, (f, lab)) in pick.iter().zip(labels).enumerate() {
            let pts: Vec<(f64, f64)> =
                t.iter().zip(&s.steps).map(|(&x, m)| (x, f(m))).filter(|(_, v)| !log || *v > 0.0).collect();
            series.push(Series {
                name: format!("{lab}, ε = {} m", EPS[j]),
                points: pts,
                color: [0, 2, 1][j],
                stroke: if p == 0 { Stroke::Solid } else { Stroke::Dashed },
            });
        }
    }
    let vals: Vec<f64> = series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).collect();
    let (lo, hi) = vals.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    let y = if log {
        Axis { label: "probability".into(), range: ((lo / 3.0).max(1e-12), (hi * 3.0).min(1.5)), scale: Scale::Log }
    } else {
        Axis { label: "probability".into(), range: (0.0, (hi * 1.05).max(1e-3)), scale: Scale::Linear }
    };
    let fig = Figure {
        panels: vec![Panel {
            title: title.into(),
            x: Axis { label: "time, min".into(), range: (0.0, 20.0), scale: Scale::Linear },
            y,
            series,
            markers: vec![],
        }],
        panel_size: (900, 560),
    };
    let dir = r.dir().join(DIR);
    r.figure(&fig, &dir, stem);
}

fn reference() -> Value {
    let text = std::fs::read_to_string(crate::workspace_root().join("testdata/seed000/pitot.json"))
        .expect("testdata/seed000/pitot.json (testdata/gen/seed000.py)");
    serde_json::from_str(&text).expect("reference JSON")
}

/// Figs. 6 (P^TN, P^FP) and 7 (P^D, P^F), a = 0.003, ε = 2, 3.5, 5 m, and the claims about them.
pub fn fig6_7(r: &mut Report) {
    // Every second over the 20 minutes.
    let steps: Vec<usize> = (0..=HORIZON).step_by(20).collect();
    let a = metrics(&PAPER, &steps);
    let out = r.dir().join(DIR);
    let mut rows = Vec::new();
    for (i, &k) in a.k.iter().enumerate() {
        let mut row = vec![minutes(k), a.mean[i], a.std[i], a.p_h1[i]];
        for s in &a.thresholds {
            let m = s.steps[i];
            row.extend([m.p_tn, m.p_fp, m.p_fn, m.p_tp, m.p_d.unwrap_or(0.0), m.p_f, m.error_bound]);
        }
        rows.push(row);
    }
    let mut header = vec!["t_min".to_string(), "mean".into(), "std".into(), "p_h1".into()];
    for e in EPS {
        for n in ["p_tn", "p_fp", "p_fn", "p_tp", "p_d", "p_f", "error_bound"] {
            header.push(format!("{n}_eps{e}"));
        }
    }
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    write_csv(&out.join("fig6_7.csv"), &header, &rows).expect("writable");
    metric_figure(
        r,
        &a,
        "fig6",
        "Wheeler et al. Fig. 6: P^TN (solid) and P^FP (dashed), a = 0.003",
        [|m| m.p_tn, |m| m.p_fp],
        ["P^TN", "P^FP"],
        true,
    );
    metric_figure(
        r,
        &a,
        "fig7",
        "Wheeler et al. Fig. 7: P^D (solid) and P^F (dashed), a = 0.003",
        [|m| m.p_d.unwrap_or(0.0), |m| m.p_f],
        ["P^D", "P^F"],
        false,
    );

    let max_of = |f: fn(&fdcert::faultchain::StepMetrics) -> f64| {
        a.thresholds.iter().flat_map(|s| s.steps.iter().map(f)).fold(0.0f64, f64::max)
    };
    let (fn_max, tp_max, fp_max) = (max_of(|m| m.p_fn), max_of(|m| m.p_tp), max_of(|m| m.p_fp));
    let bound_max = max_of(|m| m.error_bound);
    // Not a check of a published number: P^FN, P^TP <= P(H_1) by construction. (The bound
    // of bounded mode is the tool's own setting; the parameters note below gives it.)
    r.note(&format!(
        "Sec. IV-C says P^FN and P^TP are essentially zero over the window (Fig. 6). That holds by \
         construction, since both are at most P(H_1) = {:.3e} at 20 min, so it is not counted as a check: \
         max P^FN = {fn_max:.3e}, max P^TP = {tp_max:.3e}. That bounded mode's reported bound holds is \
         tested by fdcert-faultchain's property test (tests/bounded.rs), not here.",
        a.p_h1.last().copied().unwrap_or(0.0),
    ));
    // The claims that do not hold under the printed parameters, with the independent evidence.
    let doc = reference();
    let cases = doc["cases"].as_array().expect("cases");
    let sd_ref = cases.iter().find(|c| c["k"] == 1200).and_then(|c| c["sd"].as_f64()).expect("k = 1200");
    let i1 = a.k.iter().position(|&k| k == 1200).expect("1 min sampled");
    let evidence_fp = format!(
        "testdata/gen/seed000.py (numpy, independent): σ = {sd_ref:.5} m at 1 min (fdcert {:.5}), so ε = 2 m is {:.0} σ and P^FP <= 2Q({:.0}) < 1e-300; its P^FP is 0 at every checked step",
        a.std[i1],
        2.0 / sd_ref,
        2.0 / sd_ref
    );
    let ref_fp_zero = cases.iter().all(|c| EPS.iter().all(|e| c[format!("eps_{e}")]["p_fp"].as_f64() == Some(0.0)));
    let verdict = if fp_max > 0.0 {
        Verdict::Pass
    } else if ref_fp_zero && (a.std[i1] / sd_ref - 1.0).abs() < 1e-9 {
        Verdict::PaperDiscrepancy
    } else {
        Verdict::Fail
    };
    r.check(
        "P^FP is visibly non-zero (Fig. 6 plots it as dashed curves)",
        "visible P^FP",
        &format!("max P^FP = {fp_max:e} (residual σ ≈ {:.3} m)", a.std[i1]),
        "> 0 at plot scale",
        verdict,
        &evidence_fp,
    );
    // P^D near 4 min: a local maximum of P^D in [3, 5] min for some ε?
    let mut peaks = Vec::new();
    for (j, s) in a.thresholds.iter().enumerate() {
        let pd: Vec<(f64, f64)> =
            a.k.iter().zip(&s.steps).filter_map(|(&k, m)| m.p_d.map(|d| (minutes(k), d))).collect();
        let peak = pd
            .windows(3)
            .filter(|w| w[1].1 > w[0].1 && w[1].1 >= w[2].1 && (3.0..=5.0).contains(&w[1].0))
            .map(|w| w[1].0)
            .next();
        peaks.push((
            EPS[j],
            peak,
            pd.iter().find(|p| (p.0 - 1.0).abs() < 1e-9).map(|p| p.1),
            pd.iter().find(|p| (p.0 - 4.0).abs() < 1e-9).map(|p| p.1),
        ));
    }
    let any_peak = peaks.iter().any(|p| p.1.is_some());
    // Independent evidence: the numpy P^D at 1, 2, 3, 4, 5 min for ε = 2 m.
    let ref_pd: Vec<(f64, f64)> = cases
        .iter()
        .filter(|c| c["k"].as_u64().unwrap_or(0) >= 1200)
        .map(|c| {
            let m = &c["eps_2"];
            let (tp, fn_) = (m["p_tp"].as_f64().unwrap_or(0.0), m["p_fn"].as_f64().unwrap_or(0.0));
            (minutes(c["k"].as_u64().unwrap_or(0) as usize), tp / (tp + fn_))
        })
        .collect();
    // No local maximum at 4 min in the independent values: P^D(3) > P^D(4) > P^D(5).
    let at = |t: f64| ref_pd.iter().find(|p| (p.0 - t).abs() < 1e-9).map(|p| p.1);
    let ref_no_peak = matches!((at(3.0), at(4.0), at(5.0)), (Some(a), Some(b), Some(c)) if a > b && b > c);
    let mut computed = String::new();
    for (e, peak, d1, d4) in &peaks {
        let _ = write!(
            computed,
            "ε = {e}: P^D(1 min) = {:.3e}, P^D(4 min) = {:.3e}, peak in [3, 5] min: {}; ",
            d1.unwrap_or(0.0),
            d4.unwrap_or(0.0),
            peak.map_or("none".to_string(), |t| format!("{t:.2} min"))
        );
    }
    let verdict = if any_peak {
        Verdict::Pass
    } else if ref_no_peak {
        Verdict::PaperDiscrepancy
    } else {
        Verdict::Fail
    };
    r.check(
        "the jump of Fig. 5 causes a peak of P^D at 4 min (Sec. IV-C, Fig. 7)",
        "peak near 4 min",
        computed.trim_end_matches("; "),
        "local max in [3, 5] min",
        verdict,
        &format!(
            "testdata/gen/seed000.py (numpy, independent) gives P^D for ε = 2 m at {} min = {}: falling through 3-5 min, no peak at 4 min",
            ref_pd.iter().map(|p| format!("{:.1}", p.0)).collect::<Vec<_>>().join(", "),
            ref_pd.iter().map(|p| format!("{:.4}", p.1)).collect::<Vec<_>>().join(", ")
        ),
    );
    r.note(&format!(
        "Parameters as printed (q = 1.389e-7 per step although the text calls it an MTTF of 1000 h, which at Δt = 0.05 s is \
         q = 1.389e-8; docs/papers/seed000.md, readings), discretisation: {} (the --json output of `fdcert analyze` records it). Figs. 6-7 are \
         sampled every second, in bounded mode with a bound of {TOL:e} on every metric (largest bound \
         incurred {bound_max:.2e}). With σ ≈ 0.046 m the thresholds are 43-108 σ: the false-alarm curves underflow to 0 and the \
         detection probability is set by which failure times put the mean beyond ε, which decreases after the first minute as \
         the early f_s jumps decay. seed000-sensitivity shows P^F becoming visible once the noise variance is 100-400 times \
         the printed one (σ ≈ 0.5-0.9 m), while no noise level tried produces the P^D peak at 4 min.",
        PAPER.discretization.name()
    ));
}

/// How the two failing claims depend on the noise level: P^F and P^D for noise variances 1, 100, 400 and 1000 × 0.297 Pa².
pub fn sensitivity(r: &mut Report) {
    let steps: Vec<usize> = (0..=9_600).step_by(600).collect();
    let mut series = Vec::new();
    let mut table = String::from(
        "| noise variance | σ at 4 min, m | P^F (ε = 2 m) | P^D peak in [3, 5] min (ε = 2, 3.5, 5 m) |\n|---|---|---|---|\n",
    );
    let mut rows: Vec<Vec<f64>> = steps.iter().map(|&k| vec![minutes(k)]).collect();
    for (c, scale) in [1.0, 100.0, 400.0, 1000.0].into_iter().enumerate() {
        let ex = PitotExample { noise_variance: PAPER.noise_variance * scale, ..PAPER };
        let a = metrics(&ex, &steps);
        let i4 = a.k.iter().position(|&k| k == 4_800).expect("4 min");
        let mut peaks = Vec::new();
        for (j, s) in a.thresholds.iter().enumerate() {
            let pd: Vec<(f64, f64)> =
                a.k.iter().zip(&s.steps).filter_map(|(&k, m)| m.p_d.map(|d| (minutes(k), d))).collect();
            let peak = pd.windows(3).any(|w| w[1].1 > w[0].1 && w[1].1 >= w[2].1 && (3.0..=5.0).contains(&w[1].0));
            peaks.push(if peak { "yes" } else { "no" });
            if j == 0 {
                series.push(Series {
                    name: format!("P^D, ε = 2 m, noise × {scale}"),
                    points: pd.clone(),
                    color: c,
                    stroke: Stroke::Solid,
                });
                series.push(Series {
                    name: format!("P^F, ε = 2 m, noise × {scale}"),
                    points: a.k.iter().zip(&s.steps).map(|(&k, m)| (minutes(k), m.p_f)).collect(),
                    color: c,
                    stroke: Stroke::Dashed,
                });
            }
            for (row, m) in rows.iter_mut().zip(&s.steps) {
                row.extend([m.p_d.unwrap_or(0.0), m.p_f]);
            }
        }
        let _ = writeln!(
            table,
            "| {scale} × 0.297 Pa² | {:.3} | {:.3e} | {} |",
            a.std[i4],
            a.thresholds[0].steps[i4].p_f,
            peaks.join(", ")
        );
    }
    let fig = Figure {
        panels: vec![Panel {
            title: "Wheeler et al. sensitivity: P^D (solid) and P^F (dashed) at ε = 2 m vs the sensor noise variance"
                .into(),
            x: Axis { label: "time, min".into(), range: (0.0, 8.0), scale: Scale::Linear },
            y: Axis { label: "probability".into(), range: (0.0, 1.0), scale: Scale::Linear },
            series,
            markers: vec![],
        }],
        panel_size: (900, 560),
    };
    let out = r.dir().join(DIR);
    r.figure(&fig, &out, "sensitivity_noise");
    let mut header = vec!["t_min".to_string()];
    for scale in [1, 100, 400, 1000] {
        for e in EPS {
            header.push(format!("p_d_noise{scale}_eps{e}"));
            header.push(format!("p_f_noise{scale}_eps{e}"));
        }
    }
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    write_csv(&out.join("sensitivity_noise.csv"), &header, &rows).expect("writable");
    r.note(&table);
}

/// One measured row of Table I: algorithm, ℓ, horizons, the paper's growth,
/// "exp" (factor per step) or "pow" (power of T), and the paper's wording.
type TableRow = (Algorithm, usize, &'static [usize], f64, &'static str, &'static str);

/// Table I as a measured table: wall time of each algorithm at one final step
/// T for ℓ = 1, 2, 3 components on a small LTI detector, with the fitted
/// growth next to the paper's complexity.  Timings go to table1.csv only (the
/// report keeps the fitted exponents, rounded, and their verdicts).
pub fn table1(r: &mut Report) {
    use fdcert::faultchain::{Detector, FailureLaw, FaultComponent, FaultSignal};
    use fdcert::linsys::{StateSpace, faer::Mat};
    let sys = StateSpace::new(
        Mat::from_fn(2, 2, |i, j| [[0.9, 0.1], [0.05, 0.8]][i][j]).as_ref(),
        Mat::from_fn(2, 6, |i, j| [[1.0, 0.4, 0.0, 0.5, 0.0, 0.3], [0.0, 0.0, 0.3, 0.2, 0.7, -0.2]][i][j]).as_ref(),
        Mat::from_fn(1, 2, |_, j| [1.0, -0.5][j]).as_ref(),
        Mat::from_fn(1, 6, |_, j| [0.0, 0.3, 0.1, 0.0, 1.0, 0.5][j]).as_ref(),
        1.0,
    )
    .expect("valid");
    let comp = |i: usize| FaultComponent {
        name: format!("c{i}"),
        law: FailureLaw::geometric(0.01).expect("valid"),
        signal: FaultSignal::Bias((0..3).map(|j| if j == i { 1.0 } else { 0.0 }).collect()),
        activity: Activity::Permanent,
    };
    let time_at = |l: usize, t: usize, alg: Algorithm| -> f64 {
        let comps: Vec<FaultComponent> = (0..l).map(comp).collect();
        let det = Detector {
            system: &sys,
            known: 0..1,
            noise: 1..3,
            fault: 3..6,
            x0: vec![0.1, 0.0],
            known_input: Mat::from_fn(1, t + 1, |_, k| (0.1 * k as f64).cos()),
        };
        let options = AnalysisOptions { algorithm: alg, ..AnalysisOptions::default() };
        (0..3)
            .map(|_| {
                let start = std::time::Instant::now();
                analyze(&det, &comps, &[Threshold::Constant(1.0)], &[t], &options).expect("valid");
                start.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    // (algorithm, ℓ, horizons, expected growth, kind) — kind: "exp" fits log2(time) per step, "pow" the power of T.
    let plan: [TableRow; 11] = [
        (Algorithm::GeneralChain, 1, &[10, 11, 12, 13, 14], 2.0, "exp", "O(m^{T+1}), m = 2"),
        (Algorithm::GeneralChain, 2, &[5, 6, 7, 8], 4.0, "exp", "O(m^{T+1}), m = 4"),
        (Algorithm::Restricted, 1, &[500, 1000, 2000], 2.0, "pow", "O(T^ℓ) simulations of O(T) steps: T^2"),
        (Algorithm::Restricted, 2, &[40, 80, 160], 3.0, "pow", "T^3"),
        (Algorithm::Restricted, 3, &[24, 36, 54], 4.0, "pow", "T^4"),
        (Algorithm::Superposition, 1, &[2000, 4000, 8000], 2.0, "pow", "O(ℓT) responses of O(T) steps: T^2"),
        (Algorithm::Superposition, 2, &[1000, 2000, 4000], 2.0, "pow", "T^2 (erf calls O(T^2))"),
        (Algorithm::Superposition, 3, &[100, 200, 400], 3.0, "pow", "erf calls O(T^3)"),
        (Algorithm::Shift, 1, &[20_000, 40_000, 80_000], 1.0, "pow", "O(ℓ) simulations, O(T) erf calls: T"),
        (Algorithm::Shift, 2, &[1000, 2000, 4000], 2.0, "pow", "erf calls O(T^2)"),
        (Algorithm::Shift, 3, &[100, 200, 400], 3.0, "pow", "erf calls O(T^3)"),
    ];
    let mut rows = Vec::new();
    let mut table = String::from("| algorithm | ℓ | T | fitted growth | paper |\n|---|---|---|---|---|\n");
    for (alg, l, ts, want, kind, paper) in plan {
        let pts: Vec<(f64, f64)> = ts
            .iter()
            .map(|&t| {
                let secs = time_at(l, t, alg);
                rows.push(vec![f64::from(alg as u8), l as f64, t as f64, secs]);
                (t as f64, secs)
            })
            .collect();
        // Least squares on (x, ln time): x = T for "exp", ln T for "pow".
        let xs: Vec<f64> = pts.iter().map(|p| if kind == "exp" { p.0 } else { p.0.ln() }).collect();
        let ys: Vec<f64> = pts.iter().map(|p| p.1.ln()).collect();
        let n = xs.len() as f64;
        let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
        let slope = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum::<f64>()
            / xs.iter().map(|x| (x - mx) * (x - mx)).sum::<f64>();
        let fitted = if kind == "exp" { slope.exp() } else { slope };
        let _ = writeln!(
            table,
            "| {alg:?} | {l} | {} | {} {fitted:.2} | {paper} ({want}) |",
            ts.iter().map(usize::to_string).collect::<Vec<_>>().join(", "),
            if kind == "exp" { "×/step" } else { "T^" },
        );
    }
    write_csv(&r.dir().join(DIR).join("table1.csv"), &["algorithm", "components", "T", "seconds"], &rows)
        .expect("writable");
    let path = r.dir().join(DIR).join("table1.md");
    let text = "Wall times (minimum of 3 runs, release build, both cores) are in table1.csv; algorithm codes: 0 Auto, \
                1 GeneralChain, 2 Restricted, 3 Superposition, 4 Shift. Each run evaluates the metrics at the final \
                step T only, so superposition's T^2 for ℓ = 1 is its O(ℓT) running responses advanced over T steps. \
                The horizons are chosen in the asymptotic regime: at T <= 24 the restricted enumeration for ℓ = 3 \
                still grows as T^3 (the per-tuple overhead, not the O(T) simulation, dominates). Small timings are \
                noisy: the fits move by a few tenths between runs.";
    std::fs::write(&path, format!("# Wheeler et al. Table I, measured\n\n{text}\n\n{table}")).expect("writable");
    r.note(
        "Table I is measured, not checked (timings are not tests): target/reproduce/seed000/table1.md has the wall \
         times' fitted growth next to the paper's complexity, table1.csv the times; `cargo bench -p fdcert-benches \
         --bench faultchain` has the criterion medians.",
    );
}
