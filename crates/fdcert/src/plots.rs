//! Figures of analysis results, drawn with [`crate::figure`].

use crate::figure::{Axis, Figure, Marker, Panel, Scale, Series, Stroke, decade_range};
use fdcert_certify::worst_case::{BoundsAtDelta, WorstCase};

/// The worst-case figure of Hu & Seiler's worst-case false alarm analysis
/// (their Fig. 4) for this system: the sampled Sidak and extended Sidak bounds
/// over the first uncertain parameter and the α_N^(2) line.
///
/// [ref: seed001 Fig. 4]
pub fn worst_case_figure(wc: &WorstCase, title: &str) -> Figure {
    let pts = |f: fn(&BoundsAtDelta) -> f64| -> Vec<(f64, f64)> {
        wc.grid.iter().filter(|g| f(g) > 0.0).map(|g| (g.delta[0], f(g))).collect()
    };
    let sidak = pts(|g| g.sidak);
    let extended = pts(|g| g.extended_sidak);
    let (x0, x1) =
        wc.grid.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), g| (a.min(g.delta[0]), b.max(g.delta[0])));
    let mut series = vec![
        Series { name: "Sidak bound 1 - γ_N^(1)(Δ)".into(), points: sidak.clone(), color: 1, stroke: Stroke::Dashed },
        Series {
            name: "extended Sidak bound 1 - γ_N^(2)(Δ)".into(),
            points: extended.clone(),
            color: 0,
            stroke: Stroke::Solid,
        },
    ];
    let mut values: Vec<f64> = sidak.iter().chain(&extended).map(|p| p.1).collect();
    series.push(Series {
        name: "α_N^(2), spectral envelope".into(),
        points: vec![(x0, wc.envelope.alpha_n2), (x1, wc.envelope.alpha_n2)],
        color: 2,
        stroke: Stroke::Solid,
    });
    values.push(wc.envelope.alpha_n2);
    let (lo, hi) = values.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    let lo = if lo.is_finite() { lo / 2.0 } else { 1e-300 };
    Figure {
        panels: vec![Panel {
            title: title.to_string(),
            x: Axis { label: "Δ".into(), range: (x0, x1), scale: Scale::Linear },
            // Whole decades, the top one above the curves for the legend.
            y: Axis {
                label: "bound on P_N(Δ)".into(),
                range: decade_range(lo, (hi * 3.0).max(lo * 10.0)),
                scale: Scale::Log,
            },
            series,
            markers: vec![Marker {
                name: "refined worst case".into(),
                at: (wc.worst.delta[0], wc.worst.extended_sidak),
                color: 3,
            }],
        }],
        panel_size: (900, 560),
    }
}

/// A log-scale axis range covering the positive values, with a margin.
fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| *v > 0.0 && v.is_finite()).fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if lo.is_finite() { decade_range(lo / 3.0, (hi * 3.0).max(lo * 10.0)) } else { (1e-300, 1.0) }
}

/// A certification's missed detection M(k) against the failure frame k.
///
/// [ref: support]
pub fn missed_detection_figure(points: &[(f64, f64)], kind: &str, title: &str) -> Figure {
    let (x0, x1) = points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p.0), b.max(p.0)));
    Figure {
        panels: vec![Panel {
            title: title.to_string(),
            x: Axis { label: "failure frame k".into(), range: (x0.max(1.0), x1.max(2.0)), scale: Scale::Log },
            y: Axis {
                label: "P[T_S >= k + N0 | T1 = k]".into(),
                range: log_range(points.iter().map(|p| p.1)),
                scale: Scale::Log,
            },
            series: vec![Series {
                name: format!("missed detection ({kind})"),
                points: points.iter().copied().filter(|p| p.1 > 0.0).collect(),
                color: 0,
                stroke: Stroke::Solid,
            }],
            markers: vec![],
        }],
        panel_size: (900, 480),
    }
}

/// A certification's N-step false alarm and its objective (`objective`
/// names it: P_S,N, or the average per flight over an inspection interval)
/// against the threshold, with the requirement (per window) and the chosen threshold.
///
/// [ref: support]
pub fn threshold_figure(
    sweep: &[(f64, f64, f64)],
    objective: &str,
    kinds: (&str, &str),
    requirement: Option<f64>,
    chosen: (f64, f64),
    title: &str,
) -> Figure {
    let (x0, x1) = sweep.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.0), b.max(p.0)));
    // Three decades below the smallest P_S,N (or the requirement): the false alarm's far tail is cut there.
    let floor = sweep.iter().map(|p| p.2).chain(requirement).filter(|v| *v > 0.0).fold(f64::INFINITY, f64::min) / 1e3;
    let mut series = vec![
        Series {
            name: format!("{objective} ({})", kinds.1),
            points: sweep.iter().filter(|p| p.2 > 0.0).map(|p| (p.0, p.2)).collect(),
            color: 0,
            stroke: Stroke::Solid,
        },
        Series {
            name: format!("N-step false alarm ({})", kinds.0),
            points: sweep.iter().filter(|p| p.1 > 0.0 && p.1 >= floor).map(|p| (p.0, p.1)).collect(),
            color: 1,
            stroke: Stroke::Dashed,
        },
    ];
    if let Some(r) = requirement {
        series.push(Series {
            name: "requirement".into(),
            points: vec![(x0, r), (x1, r)],
            color: 2,
            stroke: Stroke::Solid,
        });
    }
    let values = sweep.iter().flat_map(|p| [p.1, p.2]).filter(|v| *v >= floor).chain(requirement);
    Figure {
        panels: vec![Panel {
            title: title.to_string(),
            x: Axis { label: "threshold H".into(), range: (x0, x1), scale: Scale::Linear },
            y: Axis { label: "probability over the window".into(), range: log_range(values), scale: Scale::Log },
            series,
            markers: vec![Marker { name: "chosen threshold".into(), at: chosen, color: 3 }],
        }],
        panel_size: (900, 520),
    }
}
