//! `fdcert certify --out DIR`: report.md and report.html (figures inline),
//! CSV tables, and the figures as SVG and PNG.

use super::CliError;
use super::Session;
use super::certify::{Outcome, agrees, class_name, document, table, with_band};
use crate::figure::{OutputError, write_csv, write_file};
use crate::plots::{missed_detection_figure, threshold_figure};
use fdcert_certify::Certification;
use fdcert_reliability::FdiPerformance;
use rayon::prelude::*;
use std::fmt::Write;
use std::path::Path;

/// Thresholds of the report's sweep.
const SWEEP_POINTS: usize = 65;

fn out(e: OutputError) -> CliError {
    CliError::Input(e.to_string())
}

/// M(k) at about 400 log-spaced failure frames (every frame up to 100).
fn missed_points(at: &Certification, n0: u64) -> Result<Vec<(f64, f64)>, CliError> {
    let perf: FdiPerformance = at.metrics.performance(n0, at.frames).map_err(|e| CliError::Internal(e.to_string()))?;
    let n = at.frames;
    let mut ks: Vec<u64> = (1..=n.min(100)).collect();
    let steps = 300;
    for i in 0..=steps {
        let k = (100.0 * (n as f64 / 100.0).powf(i as f64 / steps as f64)).round() as u64;
        if k > *ks.last().unwrap_or(&0) && k <= n {
            ks.push(k);
        }
    }
    Ok(ks.into_iter().map(|k| (k as f64, perf.missed(k))).collect())
}

/// Writes the report files into `dir`.
pub(super) fn write(session: &Session, dir: &Path, o: &Outcome) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::Input(format!("cannot create {}: {e}", dir.display())))?;
    let at = &o.at;
    let n0 = o.problem.timing().n0;
    let title = if o.spec.title.is_empty() { "fdcert certify".to_string() } else { o.spec.title.clone() };
    // Missed detection against the failure frame.
    let missed = missed_points(at, n0)?;
    session.wrote([write_csv(
        &dir.join("missed_detection.csv"),
        &["failure_frame", "missed_detection"],
        &missed.iter().map(|p| vec![p.0, p.1]).collect::<Vec<_>>(),
    )
    .map_err(out)?]);
    let kind = at.metrics.missed_detection.kind.name();
    session.wrote(
        missed_detection_figure(&missed, kind, "Missed detection after a failure at frame k")
            .write(dir, "missed_detection")
            .map_err(out)?,
    );
    // False alarm and P_S,N against the threshold, around the chosen one.
    let sd = o.problem.nominal_sd();
    let (lo, hi) = match &o.design {
        Some(d) => d.searched,
        None => ((at.threshold - 4.0 * sd).max(0.5 * sd), at.threshold + 4.0 * sd),
    };
    let hs: Vec<f64> = (0..SWEEP_POINTS).map(|i| lo + (hi - lo) * i as f64 / (SWEEP_POINTS - 1) as f64).collect();
    let sweep: Vec<(f64, f64, f64)> = hs
        .par_iter()
        .filter_map(|&h| o.problem.certify(h).ok().map(|c| (h, c.metrics.false_alarm.value, c.objective())))
        .collect();
    let (column, objective) = match at.interval {
        Some(t) => ("average_per_flight", format!("average per flight over {} flights", t.flights)),
        None => ("p_system", "P_S,N".to_string()),
    };
    session.wrote([write_csv(
        &dir.join("threshold_sweep.csv"),
        &["threshold", "false_alarm", column],
        &sweep.iter().map(|p| vec![p.0, p.1, p.2]).collect::<Vec<_>>(),
    )
    .map_err(out)?]);
    let window_requirement = o.problem.requirement_per_hour().map(|r| r * o.problem.timing().hours);
    session.wrote(
        threshold_figure(
            &sweep,
            &objective,
            (at.metrics.false_alarm.kind.name(), at.p_system.kind.name()),
            window_requirement,
            (at.threshold, at.objective()),
            &format!("N-step false alarm and {objective} against the threshold"),
        )
        .write(dir, "threshold_sweep")
        .map_err(out)?,
    );
    let doc = document(o);
    let json = serde_json::to_string_pretty(&doc).map_err(|e| CliError::Internal(e.to_string()))?;
    session.wrote([write_file(&dir.join("certify.json"), &json).map_err(out)?]);
    let md = markdown(o, &title);
    session.wrote([write_file(&dir.join("report.md"), &md).map_err(out)?]);
    let svg = |stem: &str| std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap_or_default();
    let html = html(o, &title, &[svg("missed_detection"), svg("threshold_sweep")]);
    session.wrote([write_file(&dir.join("report.html"), &html).map_err(out)?]);
    Ok(())
}

/// The rows of the report's main table: quantity, value, kind, method.
fn rows(o: &Outcome) -> Vec<[String; 4]> {
    let at = &o.at;
    let m = &at.metrics;
    let mut rows = vec![
        [
            "N-step false alarm".to_string(),
            with_band(&m.false_alarm),
            m.false_alarm.kind.name().into(),
            m.false_alarm.method.clone(),
        ],
        [
            "missed detection, max over k (k = 1)".into(),
            with_band(&m.missed_detection),
            m.missed_detection.kind.name().into(),
            m.missed_detection.method.clone(),
        ],
        [
            "P_S,N over the window".into(),
            with_band(&at.p_system),
            at.p_system.kind.name().into(),
            at.p_system.method.clone(),
        ],
    ];
    if at.interval.is_some() {
        rows.push([
            "average per flight hour over the inspection interval".into(),
            with_band(&at.p_per_hour),
            at.p_per_hour.kind.name().into(),
            at.p_per_hour.method.clone(),
        ]);
    }
    if let Some(v) = &o.validation {
        for (name, e, against) in [
            ("validation: false alarm", &v.false_alarm, Some(&m.false_alarm)),
            ("validation: missed detection M(1)", &v.missed_detection, Some(&m.missed_detection)),
            ("validation: P_S,N", &v.p_system, Some(&at.p_system)),
        ] {
            let verdict = match against.and_then(|x| agrees(x, e)) {
                Some(true) => "agrees with the computed value",
                Some(false) => "DISAGREES with the computed value",
                None => "",
            };
            rows.push([
                name.into(),
                format!("{:.4e} [{:.4e}, {:.4e}]", e.value, e.ci_low, e.ci_high),
                "estimate".into(),
                format!("importance sampling, {} samples, cv {:.3}, ess {:.0}; {verdict}", e.samples, e.cv, e.ess),
            ]);
        }
    }
    rows
}

fn markdown(o: &Outcome, title: &str) -> String {
    let mut s = String::new();
    let at = &o.at;
    let _ = writeln!(s, "# {title}\n");
    let _ = writeln!(
        s,
        "Residual: {}; threshold H = {:.6}; N = {} frames; N0 = {}. At frame 1 the residual's state is at its \
         stationary distribution with no fault. Methods: Hu & Seiler (2015) eq. (16) for P_S,N.\n",
        class_name(at.class),
        at.threshold,
        at.frames,
        o.problem.timing().n0
    );
    let _ = writeln!(s, "| quantity | value | kind | method |\n|---|---|---|---|");
    for r in rows(o) {
        let _ = writeln!(s, "| {} | {} | {} | {} |", r[0], r[1], r[2], r[3]);
    }
    if let (Some(r), Some(v)) = (o.problem.requirement_per_hour(), &at.verdict) {
        let _ = writeln!(s, "\nRequirement {r:e} per hour: **{}**.", v.describe());
    }
    let _ = writeln!(s, "\n![missed detection](missed_detection.svg)\n\n![threshold sweep](threshold_sweep.svg)\n");
    let _ = writeln!(s, "```\n{}```", table(o));
    s
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

fn html(o: &Outcome, title: &str, svgs: &[String]) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>{}</title>\n<style>body{{font-family:sans-serif;max-width:1000px;margin:2em auto}}\
         table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:4px 8px;text-align:left}}pre{{background:#f4f4f4;padding:1em;overflow-x:auto}}</style></head><body>\n",
        escape(title)
    );
    let _ = writeln!(s, "<h1>{}</h1>", escape(title));
    let _ = writeln!(
        s,
        "<p>At frame 1 the residual's state is at its stationary distribution with no fault. P_S,N by Hu &amp; Seiler (2015) eq. (16).</p>"
    );
    let _ = writeln!(s, "<table><tr><th>quantity</th><th>value</th><th>kind</th><th>method</th></tr>");
    for r in rows(o) {
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&r[0]),
            escape(&r[1]),
            escape(&r[2]),
            escape(&r[3])
        );
    }
    let _ = writeln!(s, "</table>");
    if let (Some(r), Some(v)) = (o.problem.requirement_per_hour(), &o.at.verdict) {
        let _ = writeln!(s, "<p>Requirement {r:e} per hour: <b>{}</b>.</p>", escape(&v.describe()));
    }
    for svg in svgs {
        let _ = writeln!(s, "<div>{svg}</div>");
    }
    let _ = writeln!(s, "<pre>{}</pre>\n</body></html>", escape(&table(o)));
    s
}
