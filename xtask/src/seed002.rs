//! Hu & Seiler 2015 (Hu & Seiler, duplex actuator certification): Figs. 3-5 and the
//! numbers stated in Sections 5.1-5.4, from `fdcert::examples::duplex`.

use crate::report::{Report, Verdict};
use fdcert::examples::duplex::{PAPER, grid, threshold_sweep};
use fdcert::figure::{Axis, Figure, Marker, Panel, Scale, Series, Stroke, write_csv};
use fdcert::reliability::{Optimum, ThresholdDuplex};

const DIR: &str = "seed002";

fn system() -> ThresholdDuplex {
    PAPER.system().expect("the paper's parameters are valid")
}

/// A published number printed with a given precision, checked at half a
/// unit of its last digit (the convention of the issue), or at a tolerance
/// the caller states.
fn compare(r: &mut Report, claim: &str, printed: &str, computed: f64, half_unit: f64) {
    let published: f64 = printed.parse().expect("a published number");
    let ok = (computed - published).abs() <= half_unit;
    r.check(claim, printed, &format!("{computed:.4e}"), &format!("± {half_unit:e}"), Verdict::of(ok), "");
}

/// A qualitative claim of the text, decided by a computed fact.
fn fact(r: &mut Report, claim: &str, published: &str, computed: String, holds: bool) {
    r.check(claim, published, &computed, "as stated", Verdict::of(holds), "");
}

fn flat_line(x0: f64, x1: f64, v: f64) -> Vec<(f64, f64)> {
    vec![(x0, v), (x1, v)]
}

/// Sec. 5.1: the per-frame and per-hour failure probabilities and the benchmarks.
pub fn sec5_1(r: &mut Report) {
    let s = system();
    compare(r, "q, per-frame failure probability (Sec. 5.1)", "2.78e-9", s.q1, 0.005e-9);
    let single = PAPER.single_benchmark().expect("valid");
    compare(r, "q̂ = 1 - (1-q)^N, per-hour failure probability (Sec. 5.1)", "1e-3", single, 0.5e-3);
    compare(r, "triplex benchmark 3(1-q̂)q̂² + q̂³ (Sec. 5.1)", "3e-6", PAPER.triplex_benchmark().expect("valid"), 0.5e-6);
}

/// Fig. 3: P_S,N against H/σ for f/σ = 1 and 10, with the benchmarks.
pub fn fig3(r: &mut Report) {
    let s = system();
    let single = PAPER.single_benchmark().expect("valid");
    let triplex = PAPER.triplex_benchmark().expect("valid");
    let hs = grid(0.0, 16.0, 801);
    let mut series = Vec::new();
    let mut rows: Vec<Vec<f64>> = hs.iter().map(|&h| vec![h]).collect();
    for (i, f) in [1.0, 10.0].into_iter().enumerate() {
        let sweep = threshold_sweep(&s, f, &hs).expect("valid thresholds");
        for (row, e) in rows.iter_mut().zip(&sweep) {
            row.push(e.p_system);
        }
        let pts: Vec<(f64, f64)> = sweep.iter().map(|e| (e.h_over_sigma, e.p_system)).collect();
        let min = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let max = pts.iter().map(|p| p.1).fold(0.0, f64::max);
        if f == 1.0 {
            fact(
                r,
                "f/σ = 1: P_S,N exceeds the single actuator's for some thresholds (Sec. 5.2)",
                "P_S,N > 1e-3 for some H",
                format!("max P_S,N = {max:.4e} vs q̂ = {single:.4e}"),
                max > single,
            );
        } else {
            fact(
                r,
                "f/σ = 10: a threshold achieves P_S,N near 1e-6, better than triplex (Sec. 5.2)",
                "≈ 1e-6 < 3e-6",
                format!("min P_S,N = {min:.4e}, triplex = {triplex:.4e}"),
                min < triplex && min < 1.5e-6,
            );
        }
        let (small, large) = (pts[10].1, pts[pts.len() - 1].1);
        fact(
            r,
            &format!("f/σ = {f}: small and large thresholds give the single actuator's P_S,N (Sec. 5.2)"),
            "≈ 1e-3 at both ends",
            format!("H/σ = {:.1}: {small:.4e}; H/σ = {:.0}: {large:.4e}", pts[10].0, pts[pts.len() - 1].0),
            (small / single - 1.0).abs() < 0.01 && (large / single - 1.0).abs() < 0.01,
        );
        series.push(Series { name: format!("duplex, f/σ = {f}"), points: pts, color: i, stroke: Stroke::Solid });
    }
    let out = r.dir().join(DIR);
    write_csv(&out.join("fig3.csv"), &["h_over_sigma", "p_system_f1", "p_system_f10"], &rows).expect("writable");
    series.push(Series {
        name: "single actuator".into(),
        points: flat_line(0.0, 16.0, single),
        color: 5,
        stroke: Stroke::Dashed,
    });
    series.push(Series {
        name: "triplex".into(),
        points: flat_line(0.0, 16.0, triplex),
        color: 2,
        stroke: Stroke::Dashed,
    });
    let fig = Figure {
        panels: vec![Panel {
            title: "Hu & Seiler 2015 Fig. 3: P_S,N vs H/σ (MTBF 1000 h, 100 Hz, N0 = 20, 1 h)".into(),
            x: Axis { label: "threshold H/σ".into(), range: (0.0, 16.0), scale: Scale::Linear },
            y: Axis { label: "P_S,N per hour".into(), range: (3e-7, 3e-3), scale: Scale::Log },
            series,
            markers: vec![],
        }],
        panel_size: (900, 580),
    };
    r.figure(&fig, &out, "fig3");
}

fn optimum(s: &ThresholdDuplex, f: f64) -> Optimum {
    s.optimize(f).expect("valid fault level")
}

/// Fig. 4: the optimal P*_S,N and H* against f/σ; the f/σ = 10 optimum.
pub fn fig4(r: &mut Report) {
    let s = system();
    let single = PAPER.single_benchmark().expect("valid");
    let fs = grid(0.5, 10.0, 39);
    let opts: Vec<Optimum> = fs.iter().map(|&f| optimum(&s, f)).collect();
    let rows: Vec<Vec<f64>> = fs
        .iter()
        .zip(&opts)
        .map(|(&f, o)| vec![f, o.at.h_over_sigma, o.at.p_system, o.flat_interval.0, o.flat_interval.1])
        .collect();
    let out = r.dir().join(DIR);
    write_csv(&out.join("fig4.csv"), &["f_over_sigma", "h_star", "p_star", "flat_lo", "flat_hi"], &rows)
        .expect("writable");
    let decreasing = opts.windows(2).all(|w| w[1].at.p_system <= w[0].at.p_system * (1.0 + 1e-12));
    fact(
        r,
        "P*_S,N decreases monotonically with f/σ (Sec. 5.3)",
        "monotone",
        format!(
            "P* from {:.3e} (f/σ = 0.5) to {:.3e} (f/σ = 10)",
            opts[0].at.p_system,
            opts[opts.len() - 1].at.p_system
        ),
        decreasing,
    );
    let at2 = optimum(&s, 2.0);
    fact(
        r,
        "f/σ <= 2: the duplex is no better than a single actuator even at H* (Sec. 5.3)",
        "P* similar to q̂ = 1e-3",
        format!(
            "P*(f/σ = 2) / q̂ = {:.3}; P*(f/σ = 1) / q̂ = {:.3}",
            at2.at.p_system / single,
            optimum(&s, 1.0).at.p_system / single
        ),
        at2.at.p_system / single > 0.5,
    );
    let o10 = optimum(&s, 10.0);
    compare(r, "f/σ = 10: optimal P*_S,N ≈ 1e-6 (Sec. 5.3)", "1e-6", o10.at.p_system, 0.5e-6);
    let (lo, hi) = o10.flat_interval;
    fact(
        r,
        "f/σ = 10: H* = 8.4 (Sec. 5.3) lies in the flat optimum (P_S,N within 1 % of P*)",
        "H* = 8.4",
        format!("argmin {:.3}, flat interval [{lo:.3}, {hi:.3}]", o10.at.h_over_sigma),
        (lo..=hi).contains(&8.4),
    );
    let p_star: Vec<(f64, f64)> = fs.iter().zip(&opts).map(|(&f, o)| (f, o.at.p_system)).collect();
    let h_star: Vec<(f64, f64)> = fs.iter().zip(&opts).map(|(&f, o)| (f, o.at.h_over_sigma)).collect();
    let flat_lo: Vec<(f64, f64)> = fs.iter().zip(&opts).map(|(&f, o)| (f, o.flat_interval.0)).collect();
    let flat_hi: Vec<(f64, f64)> = fs.iter().zip(&opts).map(|(&f, o)| (f, o.flat_interval.1)).collect();
    let fig = Figure {
        panels: vec![
            Panel {
                title: "Hu & Seiler 2015 Fig. 4 (top): optimal P*_S,N vs f/σ".into(),
                x: Axis { label: "fault level f/σ".into(), range: (0.0, 10.0), scale: Scale::Linear },
                y: Axis { label: "P*_S,N per hour".into(), range: (5e-7, 2e-3), scale: Scale::Log },
                series: vec![
                    Series { name: "P*_S,N".into(), points: p_star, color: 0, stroke: Stroke::Solid },
                    Series {
                        name: "single actuator".into(),
                        points: flat_line(0.0, 10.0, single),
                        color: 5,
                        stroke: Stroke::Dashed,
                    },
                ],
                markers: vec![],
            },
            Panel {
                title: "Hu & Seiler 2015 Fig. 4 (bottom): optimal threshold H* vs f/σ".into(),
                x: Axis { label: "fault level f/σ".into(), range: (0.0, 10.0), scale: Scale::Linear },
                y: Axis { label: "threshold H*/σ".into(), range: (0.0, 12.0), scale: Scale::Linear },
                series: vec![
                    Series { name: "H*".into(), points: h_star, color: 1, stroke: Stroke::Solid },
                    Series {
                        name: "flat optimum (within 1 %), lower".into(),
                        points: flat_lo,
                        color: 3,
                        stroke: Stroke::Dashed,
                    },
                    Series { name: "flat optimum, upper".into(), points: flat_hi, color: 3, stroke: Stroke::Dashed },
                ],
                markers: vec![Marker { name: "paper: H* = 8.4 at f/σ = 10".into(), at: (10.0, 8.4), color: 4 }],
            },
        ],
        panel_size: (900, 460),
    };
    r.figure(&fig, &out, "fig4");
}

/// Fig. 5: single-frame and N-step ROC curves at f/σ = 3.5 with the optimum.
pub fn fig5(r: &mut Report) {
    let s = system();
    let f = 3.5;
    let o = optimum(&s, f);
    compare(r, "f/σ = 3.5: optimal threshold H* ≈ 5.0 (Sec. 5.4)", "5.0", o.at.h_over_sigma, 0.05);
    compare(r, "f/σ = 3.5: P*_S,N ≈ 4.1e-4 (Sec. 5.4)", "4.1e-4", o.at.p_system, 0.05e-4);
    compare(r, "f/σ = 3.5: single-frame P_F at H* (Sec. 5.4)", "4.9e-7", o.at.single.p_f, 0.05e-7);
    compare(r, "f/σ = 3.5: single-frame P_D at H* (Sec. 5.4)", "0.06", o.at.single.p_d, 0.005);
    compare(r, "f/σ = 3.5: N-step P̂_F at H* (Sec. 5.4)", "0.16", o.at.p_f_hat, 0.005);
    compare(r, "f/σ = 3.5: N-step P̂_D at H* (Sec. 5.4)", "0.73", o.at.p_d_hat, 0.005);
    let hs = grid(0.0, 12.0, 1201);
    let roc = s.roc(f, &hs).expect("valid thresholds");
    let rows: Vec<Vec<f64>> = roc.iter().map(|p| vec![p.h_over_sigma, p.p_f, p.p_d, p.p_f_hat, p.p_d_hat]).collect();
    let out = r.dir().join(DIR);
    write_csv(&out.join("fig5.csv"), &["h_over_sigma", "p_f", "p_d", "p_f_hat", "p_d_hat"], &rows).expect("writable");
    let keep = |x: f64| x >= 1e-12;
    let single: Vec<(f64, f64)> = roc.iter().filter(|p| keep(p.p_f)).map(|p| (p.p_f, p.p_d)).collect();
    let multi: Vec<(f64, f64)> = roc.iter().filter(|p| keep(p.p_f_hat)).map(|p| (p.p_f_hat, p.p_d_hat)).collect();
    let fig = Figure {
        panels: vec![Panel {
            title: "Hu & Seiler 2015 Fig. 5: ROC curves at f/σ = 3.5".into(),
            x: Axis {
                label: "false alarm probability (single frame, or over N frames)".into(),
                range: (1e-12, 1.0),
                scale: Scale::Log,
            },
            y: Axis {
                label: "detection probability (single frame, or within N0 frames)".into(),
                range: (0.0, 1.0),
                scale: Scale::Linear,
            },
            series: vec![
                Series { name: "single frame: P_D vs P_F".into(), points: single, color: 0, stroke: Stroke::Solid },
                Series { name: "N-step: hat P_D vs hat P_F".into(), points: multi, color: 1, stroke: Stroke::Dashed },
            ],
            markers: vec![
                Marker {
                    name: format!("optimum H* = {:.2}, single frame", o.at.h_over_sigma),
                    at: (o.at.single.p_f, o.at.single.p_d),
                    color: 0,
                },
                Marker { name: "optimum, N-step".into(), at: (o.at.p_f_hat, o.at.p_d_hat), color: 1 },
            ],
        }],
        panel_size: (900, 580),
    };
    r.figure(&fig, &out, "fig5");
}
