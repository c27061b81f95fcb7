//! `fdcert certify` as a user runs it, on the three example specs.

use std::path::Path;
use std::process::Command;

fn fdcert(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fdcert")).args(args).output().expect("the binary runs")
}

fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name).display().to_string()
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = fdcert(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

#[test]
fn the_iid_example_equals_fdcert_duplex() {
    let c = json(&["certify", &example("certify_iid.toml"), "--json"]);
    // σ = 2, f = 7, H = 10.06: f/σ = 3.5, H/σ = 5.03.
    let d = json(&["duplex", "--f-over-sigma", "3.5", "--threshold", "5.03", "--json"]);
    let (pc, pd) = (c["p_system"].as_f64().unwrap(), d["p_system"].as_f64().unwrap());
    assert!((pc / pd - 1.0).abs() <= 1e-12, "certify {pc} vs duplex {pd}");
    assert_eq!(c["p_system_kind"], "exact");
    assert_eq!(c["false_alarm"]["kind"], "exact");
    assert_eq!(c["missed_detection"]["kind"], "exact");
    assert!((c["false_alarm"]["value"].as_f64().unwrap() / d["p_f_hat"].as_f64().unwrap() - 1.0).abs() <= 1e-12);
}

#[test]
fn every_number_in_the_json_carries_its_kind() {
    let c = json(&["certify", &example("certify_ar1.toml"), "--json", "--validate", "4000", "--seed", "5"]);
    for key in ["p_system", "p_system_kind", "threshold", "requirement_per_hour", "meets_requirement"] {
        assert!(c.get(key).is_some(), "missing {key}");
    }
    for (metric, value) in [("false_alarm", "value"), ("missed_detection", "max")] {
        assert!(c[metric][value].as_f64().is_some(), "{metric}.{value}");
        assert!(c[metric]["kind"].is_string() && c[metric]["method"].is_string(), "{metric}");
    }
    assert_eq!(c["p_system_kind"], "exact");
    let v = &c["validation"];
    for key in ["p_system", "ci_low", "ci_high", "samples"] {
        assert!(v.get(key).is_some(), "validation.{key}");
    }
    let p = c["p_system"].as_f64().unwrap();
    assert!(v["ci_low"].as_f64().unwrap() <= p && p <= v["ci_high"].as_f64().unwrap(), "{p} outside {v}");
    assert_eq!(c["meets_requirement"], true);
}

#[test]
fn the_aileron_example_gives_a_bound_over_delta_and_an_optimised_threshold() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().display().to_string();
    let c = json(&["certify", &example("certify_aileron_duplex.toml"), "--json", "--out", &out]);
    assert_eq!(c["p_system_kind"], "upper bound");
    assert_eq!(c["false_alarm"]["kind"], "upper bound");
    assert_eq!(c["missed_detection"]["kind"], "upper bound");
    assert_eq!(c["optimized"], true);
    let flat = c["threshold_flat_interval"].as_array().unwrap();
    let h = c["threshold"].as_f64().unwrap();
    assert!(flat[0].as_f64().unwrap() <= h && h <= flat[1].as_f64().unwrap());
    // The envelope bound is at least the gridded worst case it bounds.
    assert!(
        c["false_alarm"]["value"].as_f64().unwrap() >= c["false_alarm"]["gridded_worst"]["value"].as_f64().unwrap()
    );
    // The gridded worst case is a per-Δ bound at the grid points, no estimate and no bound over the range.
    assert_eq!(c["false_alarm"]["gridded_worst"]["kind"], "upper bound at the grid points");
    assert!(c["false_alarm"]["gridded_worst"]["method"].as_str().unwrap().contains("no bound over the range"));
    // The missed detection's bound over the range comes from a Δ cell, and the table says so.
    let cell = c["missed_detection"]["worst_delta"].as_array().unwrap();
    assert!(cell.len() == 2 && cell[0].as_f64().unwrap() < cell[1].as_f64().unwrap(), "{cell:?}");
    let table = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(table.contains("upper bound at the grid points, not over the range"), "{table}");
    assert!(table.contains("(missed detection's worst Δ cell)"), "{table}");
    for file in [
        "report.md",
        "report.html",
        "certify.json",
        "missed_detection.csv",
        "missed_detection.svg",
        "missed_detection.png",
        "threshold_sweep.csv",
        "threshold_sweep.svg",
        "threshold_sweep.png",
    ] {
        assert!(dir.path().join(file).exists(), "missing {file}");
    }
    let html = std::fs::read_to_string(dir.path().join("report.html")).unwrap();
    assert!(html.contains("<svg") && html.contains("upper bound"));
}

#[test]
fn bad_specs_exit_2_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(example("certify_ar1.toml")).unwrap();
    for (edit, expect) in [
        (("threshold = 5.0", "threshold = 5.0\noptimize = true"), "give one"),
        (("dt = 0.01", "dt = 0.02"), "residual.dt"),
        (("n0 = 20", "n0 = 0"), "timing.n0"),
        (("a = [[0.9]]", "a = [[1.5]]"), "stable"),
        (("size = 3.5", "size = nan"), "fault.size"),
        (("kind = \"bias\"", "kind = \"step\""), "line"),
        (("requirement_per_hour = 1e-5", "requirement_per_hour = -1"), "requirement_per_hour"),
        (("threshold = 5.0", "threshold = 5.0\nwindow = 0"), "decision.window"),
        (("threshold = 5.0", "threshold = 5.0\npersistence = 0"), "decision.persistence"),
    ] {
        let path = dir.path().join("spec.toml");
        std::fs::write(&path, base.replace(edit.0, edit.1)).unwrap();
        let out = fdcert(&["certify", path.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{edit:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{edit:?}: {err}");
        assert!(err.contains(expect), "{edit:?}: {err}");
    }
}

#[test]
fn several_uncertain_parameters_bound_the_false_alarm_and_estimate_the_missed_detection() {
    // x⁺ = 0.5 x + w1 + w2 + n + f, z1 = z2 = r = x: two gain perturbations of the pole.
    let spec = r#"
[residual]
a = [[0.5]]
b = [[1.0, 1.0, 1.0, 1.0]]
c = [[1.0], [1.0], [1.0]]
d = [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]
dt = 0.01
[uncertainty]
ranges = [[-0.1, 0.1], [-0.1, 0.1]]
[analysis]
grid_points = 5
[fault]
kind = "ramp"
slope = 0.5
[decision]
threshold = 6.0
[timing]
rate_hz = 100.0
hours = 0.01
n0 = 10
[architecture]
kind = "duplex"
primary_mtbf_hours = 1000.0
backup_mtbf_hours = 1000.0
requirement_per_hour = 1e-2
"#;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("two.toml");
    std::fs::write(&path, spec).unwrap();
    let out = fdcert(&["certify", path.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!text.contains("null") && !text.contains("NaN"), "{text}");
    let c: serde_json::Value = serde_json::from_str(&text).unwrap();
    // The false alarm: the envelope bound over the whole box, at least the grid's worst case.
    assert_eq!(c["false_alarm"]["kind"], "upper bound", "{text}");
    assert!(
        c["false_alarm"]["value"].as_f64().unwrap() >= c["false_alarm"]["gridded_worst"]["value"].as_f64().unwrap()
    );
    // The missed detection stays a grid estimate, and so does the system probability.
    assert_eq!(c["missed_detection"]["kind"], "estimate");
    assert_eq!(c["p_system_kind"], "estimate");
    assert_eq!(c["meets_requirement"], false);
    assert_eq!(c["verdict"]["verdict"], "estimate-only");
    // Validation is for one fixed system.
    let v = fdcert(&["certify", path.to_str().unwrap(), "--validate", "1000"]);
    assert_eq!(v.status.code(), Some(2));
}

/// `[decision] window = L` certifies the windowed likelihood-ratio test: the
/// JSON names it, the table says what σ and H are of, the metrics become
/// bounds, and σ is the window mean's (for L = 1 the run is the plain one).
#[test]
fn a_windowed_test_certifies_the_window_mean() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(example("certify_ar1.toml")).unwrap();
    let run = |window: usize| {
        let path = dir.path().join(format!("window{window}.toml"));
        std::fs::write(&path, base.replace("threshold = 5.0", &format!("threshold = 2.0\nwindow = {window}"))).unwrap();
        (json(&["certify", path.to_str().unwrap(), "--json"]), fdcert(&["certify", path.to_str().unwrap()]))
    };
    let plain = json(&["certify", &example("certify_ar1.toml"), "--json"]);
    assert_eq!(plain["decision"]["kind"], "threshold");
    let (one, _) = run(1);
    let (five, text) = run(5);
    assert_eq!(five["decision"], serde_json::json!({ "kind": "windowed-likelihood-ratio", "window": 5 }));
    assert_eq!(one["false_alarm"]["kind"], "exact");
    assert_eq!(five["false_alarm"]["kind"], "upper bound");
    assert!(five["sigma"].as_f64().unwrap() < one["sigma"].as_f64().unwrap());
    let text = String::from_utf8_lossy(&text.stdout).to_string();
    assert!(text.contains("windowed likelihood-ratio test: r is the mean of the last 5 frames"), "{text}");
}

/// `[decision] persistence = m`: on independent frames both metrics stay
/// exact; at H = 5.03 σ the false alarm of 3 in a row is p³ + (N − 3)(1 − p)p³
/// to first order in N p³ (a run starts at frame 1 or after a quiet frame),
/// where the threshold test's is 0.16; the JSON and the table name the rule,
/// and `--validate` (which estimates the threshold test) is refused in one line.
#[test]
fn a_persistence_rule_certifies_m_exceedances_in_a_row() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("persistence.toml");
    let base = std::fs::read_to_string(example("certify_iid.toml")).unwrap();
    std::fs::write(&path, base.replace("threshold = 10.06", "threshold = 10.06\npersistence = 3")).unwrap();
    let spec = path.to_str().unwrap();
    let rule = json(&["certify", spec, "--json"]);
    assert_eq!(rule["decision"], serde_json::json!({ "kind": "threshold", "persistence": 3 }));
    assert_eq!(rule["false_alarm"]["kind"], "exact");
    assert_eq!(rule["missed_detection"]["kind"], "exact");
    let p = fdcert_gauss::prob_outside(10.06, 0.0, 2.0);
    let first_order = p.powi(3) + (360_000.0 - 3.0) * (1.0 - p) * p.powi(3);
    let fa = rule["false_alarm"]["value"].as_f64().unwrap();
    assert!((fa / first_order - 1.0).abs() < 1e-6, "{fa:e} vs {first_order:e}");
    let plain = json(&["certify", &example("certify_iid.toml"), "--json"]);
    assert!(plain["false_alarm"]["value"].as_f64().unwrap() > 0.1);
    let text = String::from_utf8_lossy(&fdcert(&["certify", spec]).stdout).to_string();
    assert!(text.contains("persistence: the alarm once |r| > H in 3 frames in a row"), "{text}");
    let out = fdcert(&["certify", spec, "--validate", "100"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("persistence") && err.trim_end().lines().count() == 1, "{err}");
}

/// `--open-psa FILE` writes the window's MEF fault tree: the false-alarm basic
/// event is the JSON's number with its kind; the tree's top label carries
/// P_S,N; an unwritable path is one clear line and exit 2.
#[test]
fn certify_writes_an_open_psa_fault_tree() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("duplex.xml");
    let doc = json(&["certify", &example("certify_iid.toml"), "--json", "--open-psa", file.to_str().unwrap()]);
    let xml = std::fs::read_to_string(&file).unwrap();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<opsa-mef>"));
    assert!(xml.contains("<define-fault-tree name=\"certify_iid\">"));
    let fa = &doc["false_alarm"];
    let event = &xml[xml.find("<define-basic-event name=\"fdi-false-alarm\">").unwrap()..];
    let event = &event[..event.find("</define-basic-event>").unwrap()];
    let value: f64 = event.split("<float value=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
    assert_eq!(value, fa["value"].as_f64().unwrap());
    assert!(event.contains(&format!("<attribute name=\"kind\" value=\"{}\"/>", fa["kind"].as_str().unwrap())));
    assert!(xml.contains(&format!("P = {:e}", doc["p_system"].as_f64().unwrap())));
    let out = fdcert(&["certify", &example("certify_iid.toml"), "--open-psa", "/nonexistent/dir/x.xml"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("--open-psa /nonexistent/dir/x.xml"), "{err}");
}

#[test]
fn a_descriptor_residual_certifies_as_its_state_space_form() {
    // examples/certify_descriptor.toml is certify_ar1.toml with an algebraic state added.
    let (desc, plain) = (
        json(&["certify", &example("certify_descriptor.toml"), "--json"]),
        json(&["certify", &example("certify_ar1.toml"), "--json"]),
    );
    for key in ["p_system", "threshold"] {
        let (a, b) = (desc[key].as_f64().unwrap(), plain[key].as_f64().unwrap());
        assert!((a / b - 1.0).abs() <= 1e-12, "{key}: descriptor {a} vs state space {b}");
    }
    for metric in ["false_alarm", "missed_detection"] {
        assert_eq!(desc[metric]["kind"], plain[metric]["kind"], "{metric}");
    }
    // A descriptor system with no state-space form is refused in one line naming why.
    let dir = tempfile::tempdir().unwrap();
    let spec = std::fs::read_to_string(example("certify_descriptor.toml")).unwrap();
    let impulsive = spec.replace("a = [[0.9, 0.0], [1.0, -1.0]]", "a = [[0.9, 1.0], [1.0, 0.0]]");
    assert_ne!(impulsive, spec);
    let path = dir.path().join("impulsive.toml");
    std::fs::write(&path, impulsive).unwrap();
    let out = fdcert(&["certify", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("not of index one") && err.lines().count() == 1, "{err}");
}
