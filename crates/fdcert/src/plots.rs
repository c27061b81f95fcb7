//! Figures of analysis results, drawn with [`crate::figure`].

use crate::figure::{Axis, Figure, Marker, Panel, Scale, Series, Stroke};
use fdcert_certify::worst_case::{BoundsAtDelta, WorstCase};

/// The worst-case figure of Hu & Seiler's worst-case false alarm analysis
/// (their Fig. 4) for this system: the sampled Sidak and extended Sidak bounds
/// over the first uncertain parameter and the α_N^(2) line.
pub fn worst_case_figure(wc: &WorstCase, title: &str) -> Figure {
    let pts = |f: fn(&BoundsAtDelta) -> f64| -> Vec<(f64, f64)> {
        wc.grid.iter().filter(|g| f(g) > 0.0).map(|g| (g.delta[0], f(g))).collect()
    };
    let sidak = pts(|g| g.sidak);
    let extended = pts(|g| g.extended_sidak);
    let (x0, x1) = wc
        .grid
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), g| (a.min(g.delta[0]), b.max(g.delta[0])));
    let mut series = vec![
        Series {
            name: "Sidak bound 1 - γ_N^(1)(Δ)".into(),
            points: sidak.clone(),
            color: 1,
            stroke: Stroke::Dashed,
        },
        Series {
            name: "extended Sidak bound 1 - γ_N^(2)(Δ)".into(),
            points: extended.clone(),
            color: 0,
            stroke: Stroke::Solid,
        },
    ];
    let mut values: Vec<f64> = sidak.iter().chain(&extended).map(|p| p.1).collect();
    if let Some(env) = &wc.envelope {
        series.push(Series {
            name: "α_N^(2), spectral envelope".into(),
            points: vec![(x0, env.alpha_n2), (x1, env.alpha_n2)],
            color: 2,
            stroke: Stroke::Solid,
        });
        values.push(env.alpha_n2);
    }
    let (lo, hi) = values.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    let lo = if lo.is_finite() { lo / 2.0 } else { 1e-300 };
    Figure {
        panels: vec![Panel {
            title: title.to_string(),
            x: Axis { label: "Δ".into(), range: (x0, x1), scale: Scale::Linear },
            y: Axis { label: "bound on P_N(Δ)".into(), range: (lo, (hi * 2.0).max(lo * 10.0)), scale: Scale::Log },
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
