//! The certification figures and the output files: what each figure shows
//! (axes that cover the data at whole decades, every curve and marker) and
//! that every file written is recorded and reported.

use fdcert::figure::{decade_range, write_file};
use fdcert::papers::{ALL, Paper};
use fdcert::plots::{missed_detection_figure, threshold_figure};

#[test]
fn log_axes_are_widened_to_whole_decades() {
    let (lo, hi) = decade_range(3e-6, 2e-3);
    assert!((lo / 1e-6 - 1.0).abs() < 1e-12 && (hi / 1e-2 - 1.0).abs() < 1e-12);
    assert_eq!(decade_range(0.0, 1.0), (0.0, 1.0), "a non-positive end is left as given");
    assert_eq!(decade_range(2.0, 1.0), (2.0, 1.0));
}

#[test]
fn the_missed_detection_figure_shows_every_positive_point_inside_its_axes() {
    let points: Vec<(f64, f64)> = (1..=50).map(|k| (k as f64, 0.3f64.powi(k).max(0.0))).collect();
    let fig = missed_detection_figure(&points, "upper bound", "M(k)");
    let panel = &fig.panels[0];
    assert_eq!(panel.series.len(), 1);
    assert!(panel.series[0].name.contains("upper bound"));
    let shown = &panel.series[0].points;
    assert_eq!(shown.len(), points.iter().filter(|p| p.1 > 0.0).count());
    assert!(shown.iter().all(|p| panel.y.range.0 <= p.1 && p.1 <= panel.y.range.1));
    assert!(shown.iter().all(|p| panel.x.range.0 <= p.0 && p.0 <= panel.x.range.1));
}

#[test]
fn the_threshold_figure_has_both_curves_the_requirement_and_the_choice() {
    let sweep: Vec<(f64, f64, f64)> = (0..20)
        .map(|i| {
            let h = 3.0 + 0.2 * f64::from(i);
            (h, (-h * h / 2.0).exp(), 1e-6 + 1e-9 * h)
        })
        .collect();
    let fig = threshold_figure(&sweep, "P_S,N", ("upper bound", "exact"), Some(5e-6), (4.0, 1.2e-6), "sweep");
    let panel = &fig.panels[0];
    let names: Vec<&str> = panel.series.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["P_S,N (exact)", "N-step false alarm (upper bound)", "requirement"]);
    assert_eq!(panel.series[0].points.len(), 20);
    assert_eq!(panel.markers[0].at, (4.0, 1.2e-6));
    let (lo, hi) = panel.y.range;
    assert!(lo <= 1e-6 && 5e-6 <= hi, "the objective and the requirement are on the axis: {lo}..{hi}");
    assert_eq!(panel.x.range, (3.0, 3.0 + 0.2 * 19.0));
}

#[test]
fn writers_return_the_paths_they_wrote() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("deep").join("report.md");
    assert_eq!(write_file(&report, "# report\n").unwrap(), report);
    let fig = missed_detection_figure(&[(1.0, 0.5), (2.0, 0.25)], "exact", "M(k)");
    let [svg, png] = fig.write(dir.path(), "missed").unwrap();
    assert_eq!(std::fs::read_to_string(&report).unwrap(), "# report\n");
    assert!(std::fs::metadata(&svg).unwrap().len() > 0 && std::fs::metadata(&png).unwrap().len() > 0);
}

#[test]
fn a_command_lists_every_file_it_wrote_once() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["duplex", "--f-over-sigma", "10", "--out", dir.path().to_str().unwrap()].map(String::from);
    let mut listed = fdcert::cli::document(&args, &[]).unwrap().written;
    listed.sort();
    let mut on_disk: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().path()).collect();
    on_disk.sort();
    assert!(on_disk.len() >= 3, "a CSV and the figure's SVG and PNG: {on_disk:?}");
    assert_eq!(listed, on_disk);
    // A second run in the same process starts its own list.
    assert_eq!(fdcert::cli::document(&args, &[]).unwrap().written.len(), on_disk.len());
}

#[test]
fn papers_are_found_by_id_and_cited_by_authors_and_title() {
    for p in ALL {
        assert_eq!(Paper::by_id(p.id), Some(p));
        let citation = p.citation();
        assert!(citation.starts_with(p.authors) && citation.ends_with(p.title));
    }
    assert_eq!(Paper::by_id("seed004"), None);
}
