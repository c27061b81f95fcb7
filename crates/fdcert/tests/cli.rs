//! The `fdcert` binary as a user runs it.

use std::process::Command;

fn fdcert(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fdcert")).args(args).output().expect("the binary runs")
}

/// Runs a command line given as one string of space-separated arguments.
fn fdcert_line(line: &str) -> std::process::Output {
    fdcert(&line.split_whitespace().collect::<Vec<_>>())
}

/// `duplex --intermittent`: the permanent chain is eq. (14) of the plain
/// command at the same threshold; a primary fault that is bad in bursts
/// shorter than it takes to fail the system lowers P_S,N; what the chain does
/// not take is refused in one line.
#[test]
fn duplex_takes_intermittent_faults() {
    let json = |line: &str| -> serde_json::Value {
        let out = fdcert_line(line);
        assert!(out.status.success(), "{line}: {}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let doc = json("duplex --threshold 5.03 --intermittent 0.05,0.025 --json");
    let plain = json("duplex --threshold 5.03 --json");
    let (p, permanent, paper) = (
        doc["p_system"].as_f64().unwrap(),
        doc["p_system_permanent"].as_f64().unwrap(),
        plain["p_system"].as_f64().unwrap(),
    );
    assert!((permanent / paper - 1.0).abs() < 1e-10, "{permanent} vs eq. (14) {paper}");
    assert!(p < 0.8 * permanent, "{p} vs {permanent}");
    assert_eq!(doc["faults"]["primary"], serde_json::json!({ "p_off": 0.05, "p_on": 0.025 }));
    assert_eq!(doc["faults"]["backup"], "permanent");
    let split = doc["primary_selected"].as_f64().unwrap() + doc["backup_selected"].as_f64().unwrap();
    assert!((split / p - 1.0).abs() < 1e-15);
    for (line, needle) in [
        ("duplex --intermittent 0.05,0.025", "--threshold"),
        ("duplex --threshold 5 --intermittent 0.05", "P_OFF,P_ON"),
        ("duplex --threshold 5 --intermittent 1.5,0.1", "P_OFF,P_ON"),
        ("duplex --threshold 5 --backup-intermittent 0.1,0.1 --weibull-beta 2", "--weibull-beta"),
    ] {
        let out = fdcert_line(line);
        assert_eq!(out.status.code(), Some(2), "{line}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{line}: {err}");
        assert!(err.contains(needle), "{line}: {err}");
    }
}

#[test]
fn duplex_json_has_every_documented_key() {
    let out = fdcert(&["duplex", "--optimize", "--f-over-sigma", "3.5", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    for key in
        ["q", "q_hat", "threshold", "p_f", "p_d", "p_f_hat", "p_d_hat", "p_system", "terms", "threshold_flat_interval"]
    {
        assert!(doc.get(key).is_some(), "missing key {key}");
    }
    for term in [
        "missed_detection",
        "false_alarm",
        "detected_or_early",
        "both_fail",
        "false_alarm_backup_fails",
        "missed_backup_healthy",
    ] {
        assert!(doc["terms"][term].as_f64().is_some(), "missing term {term}");
    }
    // Seed 002 Sec. 5.4: H* ≈ 5.0, P* ≈ 4.1e-4; (14) and (16) give the same total.
    let h = doc["threshold"].as_f64().unwrap();
    let p = doc["p_system"].as_f64().unwrap();
    assert!((h - 5.0).abs() < 0.05 && (p - 4.1e-4).abs() < 0.05e-4, "H* = {h}, P* = {p}");
    let t = &doc["terms"];
    let regrouped = ["both_fail", "false_alarm_backup_fails", "missed_backup_healthy"]
        .iter()
        .map(|k| t[*k].as_f64().unwrap())
        .sum::<f64>();
    assert!((regrouped / p - 1.0).abs() < 1e-12);
}

#[test]
fn fixed_threshold_has_no_flat_interval() {
    let out = fdcert(&["duplex", "--threshold", "5", "--json"]);
    assert!(out.status.success());
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["threshold"].as_f64(), Some(5.0));
    assert!(doc.get("threshold_flat_interval").is_none());
}

#[test]
fn bad_flags_exit_2_with_one_line_naming_the_flag() {
    for (args, flag) in [
        (vec!["duplex", "--mtbf-hours", "-3"], "--mtbf-hours"),
        (vec!["duplex", "--rate-hz", "abc"], "--rate-hz"),
        (vec!["duplex", "--n0", "0"], "--n0"),
        (vec!["duplex", "--threshold", "5", "--optimize"], "--threshold"),
        (vec!["duplex", "--bogus"], "--bogus"),
        // The missing arguments are named on the same line, not left for lines not shown.
        (vec!["false-alarm", "bounds", "--beta0", "1"], "--beta1"),
        (vec!["duplex", "--n0", "400000"], "--n0"),
        (vec!["duplex", "--f-over-sigma", "1e7"], "f/σ"),
    ] {
        let out = fdcert(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
    }
}

#[test]
fn out_writes_csv_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = fdcert(&["duplex", "--f-over-sigma", "10", "--out", dir.path().to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for f in ["duplex_threshold_sweep.csv", "duplex_p_system.svg", "duplex_p_system.png"] {
        let meta = std::fs::metadata(dir.path().join(f)).unwrap_or_else(|_| panic!("{f} missing"));
        assert!(meta.len() > 100, "{f} is empty");
    }
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("P_S,N, system failure, eq. (14)"));
}

#[test]
fn false_alarm_bounds_json_and_errors() {
    let out = fdcert(&[
        "false-alarm",
        "bounds",
        "--beta0",
        "1",
        "--beta1",
        "0.99",
        "--threshold",
        "7.7",
        "--frames",
        "360000",
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["beta0", "beta1", "threshold", "frames", "p1", "sidak", "extended_sidak"] {
        assert!(doc.get(key).is_some(), "missing key {key}");
    }
    let (p1, sidak, ext) =
        (doc["p1"].as_f64().unwrap(), doc["sidak"].as_f64().unwrap(), doc["extended_sidak"].as_f64().unwrap());
    assert_eq!(p1, fdcert::gauss::prob_outside(7.7, 0.0, 1.0));
    assert!(ext < sidak && sidak < 360_000.0 * p1 * (1.0 + 1e-9));
    let bad =
        fdcert(&["false-alarm", "bounds", "--beta0", "1", "--beta1", "1.5", "--threshold", "7.7", "--frames", "10"]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("--beta1") && err.trim_end().lines().count() == 1, "{err}");
    let bad = fdcert(&["false-alarm", "bounds", "--beta0", "-1", "--beta1", "0", "--threshold", "1", "--frames", "10"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--beta0"));
    let bad = fdcert_line("false-alarm bounds --beta0 1 --beta1 0.9 --beta2 0.1 --threshold 3 --frames 10");
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--beta2"));
}

#[test]
fn false_alarm_bounds_third_order_and_ar1_are_ordered() {
    let out =
        fdcert_line("false-alarm bounds --beta0 1 --beta1 0.9 --beta2 0.81 --ar1 --threshold 3.6 --frames 100 --json");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let get = |k: &str| doc[k].as_f64().unwrap_or_else(|| panic!("missing {k}"));
    assert!(get("ar1_exact") <= get("third_order") && get("third_order") <= get("extended_sidak"));
    assert!(get("extended_sidak") <= get("sidak"));
}

fn example(name: &str) -> String {
    format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn worst_case_json_has_every_documented_key_and_out_writes_files() {
    let dir = tempfile::tempdir().unwrap();
    let spec = example("aileron.toml");
    let out = fdcert(&[
        "false-alarm",
        "worst-case",
        &spec,
        "--grid-points",
        "11",
        "--json",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let alpha = doc["alpha_n2"].as_f64().expect("alpha_n2");
    assert_eq!(doc["worst_delta"].as_f64(), Some(1.0));
    let grid = doc["grid"].as_array().expect("grid");
    assert_eq!(grid.len(), 11);
    for row in grid {
        for key in ["delta", "beta0", "beta1", "p1", "sidak", "extended_sidak"] {
            assert!(row[key].as_f64().is_some(), "grid row misses {key}: {row}");
        }
        assert!(alpha >= row["extended_sidak"].as_f64().unwrap());
    }
    for f in ["worst_case_grid.csv", "envelope_boundary.csv", "worst_case_bounds.svg", "worst_case_bounds.png"] {
        let meta = std::fs::metadata(dir.path().join(f)).unwrap_or_else(|_| panic!("{f} missing"));
        assert!(meta.len() > 100, "{f} is empty");
    }
}

/// Two uncertain parameters: the envelope bound is computed (branch and
/// bound over the box at each frequency) and lies above every grid point's
/// extended Sidak bound and variance, as a bound over the whole box must.
#[test]
fn two_parameter_worst_case_has_an_envelope_bound_above_the_grid() {
    let out = fdcert(&[
        "false-alarm",
        "worst-case",
        &example("two_parameter.toml"),
        "--grid-points",
        "21",
        "--json",
        "--validate",
        "4000",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let alpha = doc["alpha_n2"].as_f64().expect("alpha_n2");
    let beta0_max = doc["envelope"]["beta0_range"][1].as_f64().unwrap();
    let grid = doc["grid"].as_array().expect("grid");
    assert_eq!(grid.len(), 21 * 21);
    for row in grid {
        assert_eq!(row["delta"].as_array().map(Vec::len), Some(2), "{row}");
        assert!(alpha >= row["extended_sidak"].as_f64().unwrap(), "{row}");
        assert!(beta0_max >= row["beta0"].as_f64().unwrap(), "{row}");
    }
    assert!(doc["envelope"]["robust_h2_method"].as_str().unwrap().contains("branch-and-bound"));
    // The importance-sampling estimate at the worst grid point: the bounds there lie above its
    // interval's lower end (no sample sees a second alarm at 8.9 σ, so that end is the
    // Clopper–Pearson one, not the zero-variance point).
    let v = &doc["validation"];
    let (low, value) = (v["ci_low"].as_f64().unwrap(), v["false_alarm"].as_f64().unwrap());
    assert_eq!(v["bound_above_interval_low"], true, "{v}");
    assert!(low < value && alpha >= low && v["window"].as_u64().unwrap() > 10, "{v}");
    // The branch and bound brackets the worst case: its upper end at most α_N^(2) and within the
    // tolerance of its lower end; the importance-sampling interval at the worst grid point (the
    // corner where the lower end was found) overlaps the bracket. α_N^(2) is 6.8e4 times the bracket.
    let w = &doc["worst_case"];
    let (lower, upper) = (w["lower"].as_f64().unwrap(), w["upper"].as_f64().unwrap());
    assert_eq!(w["converged"], true, "{w}");
    assert!(lower > 0.0 && lower <= upper && upper <= 1.1 * lower && upper <= alpha, "{w}");
    assert_eq!(w["lower_delta"], v["delta"], "{w}");
    assert!(lower <= v["ci_high"].as_f64().unwrap() && upper >= low, "{w} against {v}");
    assert!(alpha / upper > 1e4, "{w}");
}

#[test]
fn worst_case_bad_specs_exit_2_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("aileron.toml")).unwrap();
    let cases = [
        ("typo.toml", text.replace("threshold = 45.0", "treshold = 45.0"), "treshold"),
        ("range.toml", text.replace("ranges = [[-1.0, 1.0]]", "ranges = [[1.0, -1.0]]"), "lower end"),
        ("shape.toml", text.replace("[0.0, 0.0, 0.995],", "[0.0, 0.995],"), "system.a"),
        ("threshold.toml", text.replace("threshold = 45.0", "threshold = -45.0"), "threshold"),
        ("missing.toml", String::new(), "missing"),
    ];
    for (name, body, needle) in cases {
        let path = dir.path().join(name);
        if !body.is_empty() {
            std::fs::write(&path, body).unwrap();
        }
        let out = fdcert(&["false-alarm", "worst-case", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: {err}");
        assert!(err.contains(needle) || (needle == "missing" && err.contains("No such file")), "{name}: {err}");
    }
}

/// A loop that is ill-posed inside the Δ range (D11 = 2: 1 − 2δ = 0 at δ = 0.5, between grid points
/// of a 40-point grid) is refused by every command that closes Δ, by one check over the whole range;
/// false-alarm worst-case reported a finite worst case and an H2 bound (β0 → ∞ there).
#[test]
fn ill_posed_loops_are_refused_over_the_whole_range() {
    let dir = tempfile::tempdir().unwrap();
    for (name, command, grid) in [
        ("aileron.toml", &["false-alarm", "worst-case"][..], "grid_points = 101"),
        ("certify_aileron_duplex.toml", &["certify"][..], "grid_points = 41"),
    ] {
        let text = std::fs::read_to_string(example(name)).unwrap();
        let ill =
            text.replacen("d = [\n  [0.0, 0.0, 0.5", "d = [\n  [2.0, 0.0, 0.5", 1).replace(grid, "grid_points = 40");
        assert_ne!(ill, text);
        let path = dir.path().join(name);
        std::fs::write(&path, ill).unwrap();
        let args: Vec<&str> = command.iter().copied().chain([path.to_str().unwrap(), "--json"]).collect();
        let out = fdcert(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: {err}");
        assert!(err.contains("ill-posed inside the uncertainty ranges"), "{name}: {err}");
    }
}

/// `known_input` has one value per known input, or none: extra (or missing) values are refused, naming both.
#[test]
fn analyze_refuses_a_known_input_of_another_length() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("plant_filter.toml")).unwrap();
    let path = dir.path().join("known.toml");
    std::fs::write(&path, text.replace("known_input = [0.5]", "known_input = [0.5, 1, 2]")).unwrap();
    let out = fdcert(&["analyze", path.to_str().unwrap(), "--at", "10"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("model.known_input has 3 values") && err.contains("model.known gives 1"), "{err}");
}

#[test]
fn analyze_json_has_every_documented_key() {
    let spec = example("pitot.toml");
    let out = fdcert(&["analyze", &spec, "--at", "0,1200,2400", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(doc["discretization"].as_str(), Some("zero-order hold"));
    let ths = doc["thresholds"].as_array().expect("thresholds");
    assert_eq!(ths.len(), 3);
    for t in ths {
        assert!(t["eps"].as_f64().is_some());
        for key in ["k", "t_s", "p_tn", "p_fp", "p_fn", "p_tp", "p_f", "mean", "std"] {
            assert_eq!(t[key].as_array().map(Vec::len), Some(3), "{key}");
        }
        // P^D is undefined at k = 0 (no component can have failed): listed only
        // where defined, with its steps, never null or NaN.
        assert_eq!(t["p_d_k"], serde_json::json!([1200, 2400]));
        assert_eq!(t["p_d"].as_array().map(Vec::len), Some(2));
        let total: f64 = ["p_tn", "p_fp", "p_fn", "p_tp"].iter().map(|k| t[*k][2].as_f64().unwrap()).sum();
        assert!((total - 1.0).abs() < 1e-12, "{total}");
    }
}

#[test]
fn analyze_bad_specs_exit_2_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("pitot.toml")).unwrap();
    for (name, body, needle) in [
        ("alg.toml", text.replace("\"superposition\"", "\"fastest\""), "algorithm"),
        ("q.toml", text.replacen("q = 1.389e-7\nbias", "q = 1.5\nbias", 1), "q = 1.5"),
        ("eps.toml", text.replace("[2.0, 3.5, 5.0]", "[2.0, -1.0]"), "threshold = -1"),
        // The quoted line is the offending one, not the line before it.
        ("key.toml", text.replace("horizon = 24000", "horizn = 24000"), "`horizn = 24000`"),
        // No sum is accurate below 1e-12 of a metric: a finer bound cannot be honoured (it ran for minutes).
        ("bound.toml", text.replace("bound = 1e-9", "bound = 1e-300"), "must be in [1e-12, 1)"),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, body).unwrap();
        let out = fdcert(&["analyze", path.to_str().unwrap(), "--at", "10"]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: {err}");
        assert!(err.contains(needle), "{name}: {err}");
    }
    // Work beyond the limit is refused before it starts, with the estimate and the flag that raises it.
    let out = fdcert(&["analyze", &example("pitot.toml"), "--max-work", "1e6"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("operations") && err.contains("--max-work"), "{err}");
    let out = fdcert(&["analyze", &example("pitot.toml"), "--at", "30000"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("step"));
}

#[test]
fn analyze_combines_a_plant_and_a_filter() {
    let out = fdcert(&["analyze", &example("plant_filter.toml"), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["algorithm"].as_str(), Some("shift"), "an LTI plant and filter are shifted");
    let pd = doc["thresholds"][0]["p_d"].as_array().unwrap();
    assert!(pd.last().and_then(|v| v.as_f64()).is_some_and(|d| d > 0.99), "{pd:?}");
    let bad = std::fs::read_to_string(example("plant_filter.toml")).unwrap().replace("fault = 1", "fault = 2");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, bad).unwrap();
    let out = fdcert(&["analyze", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("must be the plant's 3 inputs"));
}

#[test]
fn analyze_takes_a_descriptor_plant_with_the_same_metrics() {
    // The plant of plant_filter.toml with an algebraic state z = x added (E singular, index one).
    let spec = std::fs::read_to_string(example("plant_filter.toml")).unwrap();
    let descriptor = spec
        .replace("[model.plant]\na = [[0.9]]\nb = [[1.0, 0.2, 0.5]]\nc = [[1.0]]", "[model.plant]\na = [[0.9, 0.0], [1.0, -1.0]]\ne = [[1.0, 0.0], [0.0, 0.0]]\nb = [[1.0, 0.2, 0.5], [0.0, 0.0, 0.0]]\nc = [[0.0, 1.0]]")
        .replace("x0 = [0.0, 0.0]", "x0 = [0.0, 0.0, 0.0]");
    assert_ne!(descriptor, spec);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("descriptor.toml");
    std::fs::write(&path, &descriptor).unwrap();
    let run = |p: &str| -> serde_json::Value {
        let out = fdcert(&["analyze", p, "--json"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let (plain, desc) = (run(&example("plant_filter.toml")), run(path.to_str().unwrap()));
    for metric in ["p_tn", "p_fp", "p_fn", "p_tp"] {
        let (a, b) =
            (plain["thresholds"][0][metric].as_array().unwrap(), desc["thresholds"][0][metric].as_array().unwrap());
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-12 * x.abs().max(1e-300) + 1e-300, "{metric}: {x} vs {y}");
        }
    }
    // A nonzero initial state has no meaning in the state-space form's coordinates.
    std::fs::write(&path, descriptor.replace("x0 = [0.0, 0.0, 0.0]", "x0 = [1.0, 0.0, 0.0]")).unwrap();
    let out = fdcert(&["analyze", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("descriptor system"));
}

fn repo(path: &str) -> String {
    format!("{}/../../{path}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn parity_design_json_matches_the_library_bit_for_bit() {
    let out = fdcert(&["parity", "design", &repo("examples/f100_design.toml"), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let checks = doc["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 10);
    assert_eq!(doc["orders"].as_array().unwrap().len(), 2);
    assert_eq!(doc["ensemble"]["seed"].as_u64(), Some(239457));
    // The same design from the library.
    use fdcert::examples::f100::F100Model;
    use fdcert::parity::design;
    let m = F100Model::table_4_1();
    let ensemble = m.ensemble(20, 239457, false).unwrap();
    let lib = design(&ensemble, &m.design_options(1).unwrap()).unwrap();
    for (c, l) in checks.iter().zip(&lib.checks) {
        assert_eq!(c["metric"].as_f64(), Some(l.check.metric));
        let w: Vec<f64> = c["coefficients"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert_eq!(w, l.check.coefficients);
        assert_eq!(c["order"].as_u64(), Some(l.check.window.order as u64));
    }
}

#[test]
fn parity_evaluate_gives_a_symmetric_table_over_the_eleven_hypotheses() {
    let dir = tempfile::tempdir().unwrap();
    let out = fdcert(&[
        "parity",
        "evaluate",
        &repo("examples/f100_design.toml"),
        "--json",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let h: Vec<i64> = doc["hypotheses"].as_array().unwrap().iter().map(|x| x.as_i64().unwrap()).collect();
    assert_eq!(h, (-5..=5).collect::<Vec<_>>());
    let b = &doc["bhattacharyya"];
    for i in 0..11 {
        assert_eq!(b[i][i].as_f64(), Some(0.0));
        for j in 0..11 {
            assert_eq!(b[i][j], b[j][i]);
        }
        // ± the same bias is equally far from no failure (common covariance).
        assert_eq!(b[5][i].as_f64(), b[5][10 - i].as_f64());
    }
    for stem in ["bhattacharyya", "correlation", "lower_bound", "upper_bound"] {
        assert!(dir.path().join(format!("{stem}.csv")).exists(), "{stem}.csv");
    }
    // The user-model example runs too (robust residual on the ACF).
    let user = fdcert(&["parity", "evaluate", &repo("examples/parity_user_model.toml")]);
    assert!(user.status.success(), "{}", String::from_utf8_lossy(&user.stderr));
}

#[test]
fn parity_bad_specs_exit_2_with_one_line_naming_the_field() {
    let base = std::fs::read_to_string(repo("examples/parity_user_model.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (from, to, needle, command) in [
        ("max_order = 0", "max_order = -1", "max_order = -1", "design"),
        ("checks = 2", "checks = 5", "5 parity checks requested, but only 4 exist", "design"),
        ("bias_sizes = [0.05, 0.05, 0.05]", "bias_sizes = [0.05]", "bias failure magnitudes", "evaluate"),
        ("r = [1e-4, 1e-4, 1e-4]", "r = [1e-4, -1e-4, 1e-4]", "R", "design"),
        ("method = \"robust-residual\"", "method = \"robust\"", "design.method", "design"),
        (
            "bias_sizes = [0.05, 0.05, 0.05]",
            "bias_sizes = [0.05, 0.05, 0.05]\n\n[[checks]]\norder = 0\ncoefficients = [1.0, 0.0]",
            "checks[0].coefficients",
            "evaluate",
        ),
    ] {
        assert!(base.contains(from), "{from}");
        let path = dir.path().join("spec.toml");
        std::fs::write(&path, base.replace(from, to)).unwrap();
        let out = fdcert(&["parity", command, path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{to}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{to}: {err}");
    }
}

#[test]
fn kf_evaluate_reproduces_table_5_5_for_a_known_model() {
    // Nominal truth (no modelling error), Table 5-2's gain: B(1±, 0) = 1.294, B(5±, 0) = 0.6828 (Table 5-5).
    let base = std::fs::read_to_string(repo("examples/f100_kf.toml")).unwrap();
    let spec =
        base.replace("kind = \"perturbed\"\nsize = 10\nseed = 700549\nskip_unstable = true", "kind = \"nominal\"");
    assert_ne!(spec, base);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("kf.toml");
    std::fs::write(&path, spec).unwrap();
    let out = fdcert(&["kf", "evaluate", path.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let b = &doc["bhattacharyya"];
    let (b10, b50) = (b[6][5].as_f64().unwrap(), b[10][5].as_f64().unwrap());
    assert!((b10 - 1.294).abs() < 5e-4 && (b50 - 0.6828).abs() < 5e-4, "{b10} {b50}");
    assert_eq!(doc["continuous_eigenvalues"].as_array().unwrap().len(), 4);
    // The perturbed example runs and reports what it skipped.
    let out = fdcert(&["kf", "evaluate", &repo("examples/f100_kf.toml"), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["ensemble"]["skipped_unstable"].as_u64(), Some(0));
    // Sec. 5.2.4: the WSSR statistic's table, over 3 samples by default; a quadratic statistic
    // does not see a bias's sign, so ±1 are one hypothesis (B = 0) when the no-failure mean is 0.
    let w = &doc["wssr"];
    assert_eq!(w["window"].as_u64(), Some(3));
    let b = w["bhattacharyya"].as_array().unwrap();
    assert_eq!(b.len(), 11);
    assert!(b[6][4].as_f64().unwrap().abs() < 1e-12, "{}", b[6][4]);
    assert!(b[9][5].as_f64().unwrap() > 1.0, "sensor 4 stands out: {}", b[9][5]);
}

#[test]
fn simulate_example_isolates_sensor_1_and_is_reproducible() {
    let run = || fdcert(&["simulate", &repo("examples/f100_simulate.toml"), "--json"]);
    let (a, b) = (run(), run());
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert_eq!(a.stdout, b.stdout, "same seed, same output");
    let doc: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    let events = doc["events"].as_array().unwrap();
    let isolated: Vec<_> = events.iter().filter(|e| e["event"] == "isolated").collect();
    assert_eq!(isolated.len(), 1, "{events:?}");
    assert_eq!(isolated[0]["sensor"].as_u64(), Some(1));
    assert!(isolated[0]["time"].as_f64().unwrap() >= 1.0);
    assert_eq!(doc["time"].as_array().unwrap().len(), 101);
}

/// The example's accommodation bank (Appendix B): the JSON's errors are its
/// estimates minus the noise- and failure-free outputs; the N1 measurement
/// carries the 5e-3 bias from 1.0 s; after the isolation the open-loop
/// estimate of N1 is nearer the truth than the failed measurement (RMS
/// 6.2e-4 against 5e-3 when this was written); the text shows the table.
#[test]
fn simulate_accommodates_the_isolated_sensor() {
    let out = fdcert(&["simulate", &repo("examples/f100_simulate.toml"), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = |key: &str, v: &serde_json::Value| -> Vec<Vec<f64>> {
        v[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
            .collect()
    };
    let acc = &doc["accommodation"];
    assert_eq!(acc["blend"].as_f64(), Some(0.5));
    let (estimates, errors) = (rows("estimates", acc), rows("errors", acc));
    let (measured, truth) = (rows("outputs", &doc), rows("true_outputs", &doc));
    let time: Vec<f64> = doc["time"].as_array().unwrap().iter().map(|t| t.as_f64().unwrap()).collect();
    assert_eq!(estimates.len(), time.len());
    for k in 0..time.len() {
        for i in 0..5 {
            assert!((errors[k][i] - (estimates[k][i] - truth[k][i])).abs() < 1e-15);
        }
        let bias = if time[k] >= 1.0 - 1e-9 { 5e-3 } else { 0.0 };
        assert!((measured[k][0] - truth[k][0] - bias).abs() < 1e-12, "k = {k}");
    }
    let isolated =
        doc["events"].as_array().unwrap().iter().find(|e| e["event"] == "isolated").unwrap()["time"].as_f64().unwrap();
    let after: Vec<f64> = (0..time.len()).filter(|&k| time[k] >= isolated - 1e-9).map(|k| errors[k][0]).collect();
    let rms = (after.iter().map(|e| e * e).sum::<f64>() / after.len() as f64).sqrt();
    assert!(rms < 0.25 * 5e-3, "N1 estimate after the isolation: RMS {rms}");
    let text = fdcert(&["simulate", &repo("examples/f100_simulate.toml")]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("accommodation (Appendix B, blend K = 0.5"), "{text}");
    assert!(text.lines().any(|l| l.trim_start().starts_with("1 ") && l.ends_with("(isolated)")), "{text}");
    // --out draws the accommodated sensor beside its truth and measurement, the isolation marked.
    let out_dir = tempfile::tempdir().unwrap();
    let out = fdcert(&["simulate", &repo("examples/f100_simulate.toml"), "--out", out_dir.path().to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let svg = std::fs::read_to_string(out_dir.path().join("accommodation.svg")).unwrap();
    for label in ["accommodated estimate", "true output", "sensor 1 isolated, 1.62 s", "estimate error"] {
        assert!(svg.contains(label), "{label} missing from the figure");
    }
    assert!(out_dir.path().join("accommodation.png").exists() && out_dir.path().join("trace.csv").exists());
    let csv = std::fs::read_to_string(out_dir.path().join("trace.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with("estimate_error_5"), "{}", csv.lines().next().unwrap());
    // Accommodation is switched by the logic's isolations: without [logic] it is refused.
    let mut spec: toml::Value =
        toml::from_str(&std::fs::read_to_string(repo("examples/f100_simulate.toml")).unwrap()).unwrap();
    spec.as_table_mut().unwrap().remove("logic");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no_logic.toml");
    std::fs::write(&path, toml::to_string(&spec).unwrap()).unwrap();
    let out = fdcert(&["simulate", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("accommodation needs [logic]"));
}

#[test]
fn kf_and_simulate_bad_specs_exit_2_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let kf = std::fs::read_to_string(repo("examples/f100_kf.toml")).unwrap();
    let sim = std::fs::read_to_string(repo("examples/f100_simulate.toml")).unwrap();
    for (base, command, from, to, needle) in [
        (
            &kf,
            "kf",
            "bias_sizes = [5.0e-3, 3.3333333e-3, 5.4545455e-3, 2.3076923e-2, 5.0e-3]",
            "bias_sizes = [5.0e-3]",
            "bias failure magnitudes",
        ),
        (&kf, "kf", "[filter]\n", "[filter]\nprocess_inputs = [0]\nprocess_variances = [1.0]\n", "filter: give either"),
        (&sim, "simulate", "sensor = 1\n", "sensor = 0\n", "failures[0].sensor = 0"),
        (&sim, "simulate", "tau = 0.02\n", "tau = -0.02\n", "τ"),
        (&sim, "simulate", "duration = 2.0", "duration = -1.0", "duration"),
        (&sim, "simulate", "blend = 0.5", "blend = 1.5", "blending gain K"),
        (
            &sim,
            "simulate",
            "relations = { kind = \"checks\" }",
            "relations = { kind = \"checks\", checks = [1, 2, 3, 4, 9] }",
            "accommodation.relations.checks[4] = 9",
        ),
        (
            &sim,
            "simulate",
            "relations = { kind = \"checks\" }",
            "relations = { kind = \"ar-predictor\", order = 2 }",
            "for models without controls",
        ),
        (&sim, "simulate", "[logic]\n", "[accommodation_logic]\n", "unknown field `accommodation_logic`"),
    ] {
        assert!(base.contains(from), "{from}");
        let path = dir.path().join(format!("{command}.toml"));
        std::fs::write(&path, base.replace(from, to)).unwrap();
        let out = fdcert(
            &[command, if command == "kf" { "evaluate" } else { "--json" }, path.to_str().unwrap()]
                .iter()
                .copied()
                .filter(|s| *s != "--json")
                .collect::<Vec<_>>(),
        );
        assert_eq!(out.status.code(), Some(2), "{to}: {}", String::from_utf8_lossy(&out.stderr));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{to}: {err}");
    }
}

#[test]
fn a_closed_stdout_ends_quietly() {
    // `fdcert … | head`: the reader goes away; the command must not print a panic.
    let mut child = Command::new(env!("CARGO_BIN_EXE_fdcert"))
        .args(["parity", "evaluate", &repo("examples/f100_design.toml")])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{:?}", out.status);
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn json_documents_cite_their_paper() {
    for (args, id) in [
        (vec!["duplex", "--threshold", "5.0", "--json"], "seed002"),
        (
            vec![
                "false-alarm",
                "bounds",
                "--beta0",
                "1",
                "--beta1",
                "0.5",
                "--threshold",
                "4",
                "--frames",
                "100",
                "--json",
            ],
            "seed001",
        ),
    ] {
        let out = fdcert(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(doc["reference"]["id"], id);
        assert!(doc["reference"]["citation"].as_str().unwrap().contains("Seiler"));
        assert!(doc.get("seed").is_none());
    }
}

/// Every key of a table, nested tables and arrays of tables included.
fn keys(v: &toml::Value, out: &mut Vec<String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                out.push(k.clone());
                keys(v, out);
            }
        }
        toml::Value::Array(a) => a.iter().for_each(|v| keys(v, out)),
        _ => {}
    }
}

#[test]
fn help_gives_the_spec_schema_with_every_key_of_the_examples() {
    for (command, examples) in [
        (
            vec!["certify"],
            vec![
                "certify_iid.toml",
                "certify_ar1.toml",
                "certify_descriptor.toml",
                "certify_aileron_duplex.toml",
                "guide_actuator.toml",
            ],
        ),
        (vec!["analyze"], vec!["pitot.toml", "plant_filter.toml", "guide_actuator_analyze.toml", "intermittent.toml"]),
        (vec!["false-alarm", "worst-case"], vec!["aileron.toml"]),
        (vec!["parity", "design"], vec!["f100_design.toml", "parity_user_model.toml", "parity_frequency.toml"]),
        (vec!["kf", "evaluate"], vec!["f100_kf.toml"]),
        (vec!["simulate"], vec!["f100_simulate.toml"]),
    ] {
        let mut args = command.clone();
        args.push("--help");
        let out = fdcert(&args);
        assert!(out.status.success());
        let help = String::from_utf8(out.stdout).unwrap();
        for ex in examples {
            let text = std::fs::read_to_string(format!("{}/../../examples/{ex}", env!("CARGO_MANIFEST_DIR"))).unwrap();
            let mut found = Vec::new();
            keys(&toml::Value::Table(toml::from_str::<toml::Table>(&text).unwrap()), &mut found);
            for k in found {
                assert!(
                    help.contains(&k),
                    "`fdcert {} --help` does not name `{k}` of examples/{ex}",
                    command.join(" ")
                );
            }
        }
    }
}

#[test]
fn worst_case_third_order_is_the_bounds_commands_at_every_grid_point() {
    let spec = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/aileron.toml");
    let out = fdcert(&["false-alarm", "worst-case", spec, "--grid-points", "7", "--third-order", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let (threshold, frames) = (doc["threshold"].as_f64().unwrap(), doc["frames"].as_u64().unwrap());
    let mut largest = 0.0f64;
    for row in doc["grid"].as_array().unwrap() {
        let arg = |k: &str| format!("{:?}", row[k].as_f64().unwrap());
        let (b0, b1, b2) = (arg("beta0"), arg("beta1"), arg("beta2"));
        let (t, n) = (format!("{threshold:?}"), frames.to_string());
        let args = [
            "false-alarm",
            "bounds",
            "--beta0",
            &b0,
            "--beta1",
            &b1,
            "--beta2",
            &b2,
            "--threshold",
            &t,
            "--frames",
            &n,
            "--json",
        ];
        let single: serde_json::Value = serde_json::from_slice(&fdcert(&args).stdout).unwrap();
        assert_eq!(row["third_order"], single["third_order"], "at delta {}", row["delta"]);
        largest = largest.max(row["third_order"].as_f64().unwrap());
    }
    assert_eq!(doc["third_order_worst"]["bound"].as_f64().unwrap(), largest);
    // A bound at the grid points, labelled so (it was "an estimate of the sup over Δ").
    assert_eq!(doc["third_order_worst"]["kind"], "upper bound at the grid points");
    // Without the flag the key is absent.
    let out = fdcert(&["false-alarm", "worst-case", spec, "--grid-points", "7", "--json"]);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(doc.get("third_order_worst").is_none() && doc["grid"][0].get("third_order").is_none());
}

/// examples/plant_filter.toml with its component's law and its threshold replaced.
fn plant_filter_with(dir: &std::path::Path, name: &str, law: &str, thresholds: &str) -> String {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/plant_filter.toml")).unwrap();
    let text =
        text.replace("\nq = 0.01", &format!("\n{law}")).replace("\nthresholds = [1.0]", &format!("\n{thresholds}"));
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

fn analyze_json(spec: &str) -> serde_json::Value {
    let out = fdcert(&["analyze", spec, "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn analyze_takes_mttf_pmf_and_time_varying_thresholds() {
    let dir = tempfile::tempdir().unwrap();
    let series = |d: &serde_json::Value, key: &str| -> Vec<f64> {
        d["thresholds"][0][key].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect()
    };
    // MTTF: the geometric law with q = 1 - exp(-dt/MTTF), dt = 0.1 s.
    let mttf_hours = 0.1 / 3600.0 / -(-0.01f64).ln_1p();
    let by_q = analyze_json(&plant_filter_with(dir.path(), "q.toml", "q = 0.01", "thresholds = [1.0]"));
    let by_mttf = analyze_json(&plant_filter_with(
        dir.path(),
        "m.toml",
        &format!("mttf_hours = {mttf_hours:?}"),
        "thresholds = [1.0]",
    ));
    // A pmf equal to the geometric law's over the horizon.
    let pmf: Vec<String> = (1..=200).map(|j| format!("{:?}", 0.01 * 0.99f64.powi(j - 1))).collect();
    let by_pmf = analyze_json(&plant_filter_with(
        dir.path(),
        "p.toml",
        &format!("pmf = [{}]", pmf.join(", ")),
        "thresholds = [1.0]",
    ));
    for key in ["p_tp", "p_fn", "p_tn", "p_fp"] {
        for (other, tol) in [(&by_mttf, 1e-12), (&by_pmf, 1e-12)] {
            for (a, b) in series(&by_q, key).iter().zip(series(other, key)) {
                assert!((a - b).abs() <= tol * a.abs().max(1e-300), "{key}: {a} vs {b}");
            }
        }
    }
    // A constant sequence of thresholds is the constant threshold, to the bit; a rising one lowers P^F.
    let flat = analyze_json(&plant_filter_with(dir.path(), "f.toml", "q = 0.01", "thresholds = [[1.0, 1.0, 1.0]]"));
    assert_eq!(series(&flat, "p_tp"), series(&by_q, "p_tp"));
    assert_eq!(series(&flat, "eps"), vec![1.0; series(&by_q, "p_tp").len()]);
    let rising: Vec<String> = (0..=200).map(|k| format!("{:?}", 1.0 + 0.005 * k as f64)).collect();
    let up = analyze_json(&plant_filter_with(
        dir.path(),
        "r.toml",
        "q = 0.01",
        &format!("thresholds = [[{}]]", rising.join(", ")),
    ));
    let (pf_flat, pf_up) = (series(&by_q, "p_f"), series(&up, "p_f"));
    assert!(pf_up.iter().zip(&pf_flat).skip(1).all(|(u, f)| u < f), "{pf_up:?} vs {pf_flat:?}");
    // Two laws at once is refused by name.
    let both = plant_filter_with(dir.path(), "b.toml", "q = 0.01\nmttf_hours = 1.0", "thresholds = [1.0]");
    let out = fdcert(&["analyze", &both]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("exactly one of q, mttf_hours or pmf"));
}

fn duplex_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["duplex", "--json"];
    all.extend(args);
    let out = fdcert(&all);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn duplex_takes_weibull_laws_and_a_common_cause_shock() {
    let p = |d: &serde_json::Value| d["p_system"].as_f64().unwrap();
    let geometric = duplex_json(&["--threshold", "5.03"]);
    // β = 1 is the geometric law: eq. (16) through the chain equals the closed form (22)-(24).
    let beta_one = duplex_json(&["--threshold", "5.03", "--weibull-beta", "1", "--backup-weibull-beta", "1"]);
    assert!((p(&beta_one) / p(&geometric) - 1.0).abs() < 1e-12, "{} vs {}", p(&beta_one), p(&geometric));
    assert_eq!(beta_one["laws"]["primary"], "discrete Weibull, beta = 1");
    // A shock C failing both: P = P[C <= N] + P[C > N]·P_S,N (Hu & Seiler 2015, App. A, with T_i = min(A_i, C)).
    let shocked = duplex_json(&["--threshold", "5.03", "--common-cause-mtbf-hours", "1e5"]);
    let c = shocked["common_cause"]["q_hat"].as_f64().unwrap();
    let frames = geometric["n"].as_f64().unwrap();
    assert!((c / -(-frames / 100.0 / (1e5 * 3600.0)).exp_m1() - 1.0).abs() < 1e-12, "P[C <= N] = {c}");
    let expected = c + (1.0 - c) * p(&geometric);
    assert!((p(&shocked) / expected - 1.0).abs() < 1e-12, "{} vs {expected}", p(&shocked));
    // An increasing hazard (β > 1) fails the primary sooner: a larger P_S,N at the same threshold.
    let wearing = duplex_json(&["--threshold", "5.03", "--weibull-beta", "1.05"]);
    assert!(p(&wearing) > p(&geometric));
    // The geometric-only outputs are refused rather than silently wrong.
    let out = fdcert(&["duplex", "--weibull-beta", "1.5", "--out", "/tmp/never"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("one window with geometric laws"));
}

/// An inspection interval: the average per flight hour over 100 one-hour
/// flights against the chain's closed form in mpmath
/// (testdata/reliability/inspection.json, the paper's example at H/σ = 5.03),
/// and the spec form through `certify`.
#[test]
fn duplex_and_certify_average_over_an_inspection_interval() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata/reliability/inspection.json");
    let reference: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let case = &reference["window"][0];
    assert_eq!((case["threshold"].as_f64(), case["flights"].as_u64()), (Some(5.03), Some(100)));
    let want = case["expect"]["average_per_flight"][0].as_f64().unwrap();
    let doc = duplex_json(&["--threshold", "5.03", "--inspection-interval-flights", "100"]);
    let got = doc["inspection_interval"]["average_per_flight_hour"].as_f64().unwrap();
    assert!((got / want - 1.0).abs() < 1e-12, "{got:e} vs mpmath {want:e}");
    assert!(
        (doc["inspection_interval"]["first_flight"].as_f64().unwrap() / doc["p_system"].as_f64().unwrap() - 1.0).abs()
            < 1e-14
    );
    let out = fdcert(&["certify", &example("certify_inspection.toml"), "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let cert: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((cert["p_per_hour"].as_f64().unwrap() / want - 1.0).abs() < 1e-12);
    assert_eq!(cert["verdict"]["verdict"], "fails");
    for (args, key) in [
        (&["duplex", "--inspection-interval-flights", "0"][..], "--inspection-interval-flights"),
        (&["duplex", "--inspection-interval-flights", "10", "--weibull-beta", "2"][..], "inspection_interval_flights"),
    ] {
        let out = fdcert(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(key) && err.lines().count() == 1, "{args:?}: {err}");
    }
}

#[test]
fn duplex_validates_by_importance_sampling() {
    for extra in [&[][..], &["--weibull-beta", "1.2"][..]] {
        let mut args = vec!["--threshold", "5", "--validate", "4000", "--seed", "2"];
        args.extend(extra);
        let d = duplex_json(&args);
        let v = &d["validation"];
        assert_eq!(v["seed"], 2);
        for key in ["false_alarm", "missed_detection", "p_system"] {
            assert_eq!(v["agrees"][key], true, "{extra:?}: {key} {v}");
        }
        let (lo, hi) = (v["ci_low"].as_f64().unwrap(), v["ci_high"].as_f64().unwrap());
        let p = d["p_system"].as_f64().unwrap();
        assert!(lo <= p && p <= hi, "{extra:?}: {p} outside [{lo}, {hi}]");
    }
}

/// The windowed likelihood-ratio test from the spec, on a correlated residual
/// (process noise): exact. Near steady state P^F is P(|b̂| > ε) for the window
/// mean of the stationary residual r = e + 0.3 v, e⁺ = 0.9 e + 0.2 v, whose
/// autocovariances are written out here; bounded mode and shards run as for
/// the threshold test.
#[test]
fn analyze_takes_a_windowed_likelihood_ratio_test() {
    let spec = example("windowed_lr.toml");
    let json = |args: &[&str]| -> serde_json::Value {
        let out = fdcert(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let doc = json(&["analyze", &spec, "--json"]);
    assert_eq!(doc["decision"], "windowed likelihood-ratio test |b̂_k| > ε_k, b̂_k the mean of the last 5 residuals");
    assert_eq!(doc["precision"], "exact");
    assert_eq!(doc["thresholds"][0]["kind"]["p_f"], "exact");
    assert!(doc["thresholds"][0].get("bounds").is_none(), "exact: no bounds");
    let var_e = 0.04 / (1.0 - 0.81);
    let beta =
        |l: usize| if l == 0 { var_e + 0.09 } else { 0.9f64.powi(l as i32) * var_e + 0.9f64.powi(l as i32 - 1) * 0.06 };
    let var_mean = (0..5).flat_map(|i: usize| (0..5).map(move |j: usize| beta(i.abs_diff(j)))).sum::<f64>() / 25.0;
    let want = fdcert_gauss::prob_outside(1.2, 0.0, var_mean.sqrt());
    let p_f = doc["thresholds"][0]["p_f"].as_array().unwrap().last().unwrap().as_f64().unwrap();
    assert!((p_f / want - 1.0).abs() < 1e-9, "P^F {p_f:e} vs stationary {want:e}");
    // Two shards merged are the whole run; bounded mode is within its bound of it.
    let dir = std::env::temp_dir().join(format!("fdcert-window-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let parts: Vec<String> = (0..2)
        .map(|i| {
            let path = dir.join(format!("part{i}.json"));
            std::fs::write(&path, fdcert(&["analyze", &spec, "--shard", &format!("{i}/2")]).stdout).unwrap();
            path.to_str().unwrap().to_string()
        })
        .collect();
    let merged = json(&["merge", &parts[0], &parts[1], "--json"]);
    assert_eq!(merged, doc);
    let bounded_spec = dir.join("bounded.toml");
    std::fs::write(&bounded_spec, format!("bound = 1e-9\n{}", std::fs::read_to_string(&spec).unwrap())).unwrap();
    let bounded = json(&["analyze", bounded_spec.to_str().unwrap(), "--json"]);
    for key in ["p_tn", "p_fp", "p_fn", "p_tp"] {
        let (e, b) = (doc["thresholds"][0][key].as_array().unwrap(), bounded["thresholds"][0][key].as_array().unwrap());
        for (e, b) in e.iter().zip(b) {
            assert!((e.as_f64().unwrap() - b.as_f64().unwrap()).abs() <= 1e-9, "{key}: {e} vs {b}");
        }
    }
}

/// Intermittent components from the spec: the healthy metrics are those of
/// the same spec with every fault permanent (no fault is present before a
/// failure), P^TP is smaller (the fault is absent part of the time), the
/// bounds are zero up to the activity window and small after it; what the
/// windowed sums cannot do is refused in one line.
#[test]
fn analyze_takes_intermittent_faults() {
    let dir = tempfile::tempdir().unwrap();
    let spec = example("intermittent.toml");
    let text = std::fs::read_to_string(&spec).unwrap();
    let line = "intermittent = { p_off = 0.2, p_on = 0.1 }\n";
    assert!(text.contains(line));
    let doc = analyze_json(&spec);
    assert_eq!(
        doc["activity"],
        "intermittent: \"actuator\" (off 0.2, on 0.1 per step); the on/off activity of the last 12 steps is \
         enumerated, the older bounded"
    );
    let permanent_path = dir.path().join("permanent.toml");
    std::fs::write(&permanent_path, text.replace(line, "").replace("activity_window = 12\n", "")).unwrap();
    let permanent = analyze_json(permanent_path.to_str().unwrap());
    assert_eq!(permanent["activity"], "every fault permanent");
    let series = |d: &serde_json::Value, key: &str| -> Vec<f64> {
        d["thresholds"][0][key].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect()
    };
    for key in ["p_tn", "p_fp", "p_f"] {
        for (a, b) in series(&doc, key).iter().zip(series(&permanent, key)) {
            assert!((a - b).abs() <= 1e-12 * b, "{key}: {a} vs {b}");
        }
    }
    let (tp, tp_permanent) = (series(&doc, "p_tp"), series(&permanent, "p_tp"));
    assert!(tp.last().unwrap() < &(0.5 * tp_permanent.last().unwrap()), "{tp:?} vs {tp_permanent:?}");
    let bounds = series(&doc, "error_bound");
    let k = series(&doc, "k");
    for (k, b) in k.iter().zip(&bounds) {
        assert!(if *k <= 12.0 { *b == 0.0 } else { *b > 0.0 && *b < 1e-3 }, "k = {k}: bound {b}");
    }
    let refused = |name: &str, body: String, args: &[&str], needle: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, body).unwrap();
        let mut line = vec!["analyze", path.to_str().unwrap()];
        line.extend_from_slice(args);
        let out = fdcert(&line);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: {err}");
        assert!(err.contains(needle), "{name}: {err}");
    };
    refused("p_off.toml", text.replace("p_off = 0.2", "p_off = 2"), &[], "p_off = 2");
    refused("window.toml", text.replace("activity_window = 12", "activity_window = 0"), &[], "activity window = 0");
    refused("rule.toml", format!("{text}[decision]\nkind = \"persistence\"\nm = 2\n"), &[], "threshold tests only");
    refused("shard.toml", text.clone(), &["--shard", "0/2"], "--shard");
    let lr = std::fs::read_to_string(example("windowed_lr.toml")).unwrap();
    refused(
        "none.toml",
        format!("activity_window = 4\n{lr}"),
        &[],
        "activity_window = 4: no component is intermittent",
    );
}

/// A persistence rule from the spec: at steady state the nominal residual
/// is 0.3 v, so P^F is the probability of three exceedances in a row,
/// P(|0.3 v| > 0.6)³, from the normal tail.
#[test]
fn analyze_takes_a_persistence_rule() {
    let out = fdcert(&["analyze", &example("persistence.toml"), "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["decision"], "3 consecutive exceedances of |r_k| > ε_k");
    let p_f = doc["thresholds"][0]["p_f"].as_array().unwrap();
    let single = fdcert_gauss::prob_outside(0.6, 0.0, 0.3);
    let last = p_f.last().unwrap().as_f64().unwrap();
    assert!((last / single.powi(3) - 1.0).abs() < 1e-13, "{last:e} vs {:e}", single.powi(3));
    assert_eq!(p_f[0].as_f64(), Some(0.0)); // three steps are needed
    let text = String::from_utf8_lossy(&fdcert(&["analyze", &example("persistence.toml")]).stdout).to_string();
    assert!(text.contains("alarm A_k: 3 consecutive exceedances"), "{text}");
    // A residual with process noise is correlated: a persistence rule and an up-down counter give
    // bounds (P^FP + its error bound is an upper bound); bounded mode with a rule is refused.
    let spec = std::fs::read_to_string(example("plant_filter.toml")).unwrap();
    let dir = std::env::temp_dir().join(format!("fdcert-decision-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (head, tail) = spec.split_at(spec.find("[model]").unwrap());
    let path = dir.join("bounded.toml");
    std::fs::write(&path, format!("{head}bound = 1e-9\n[decision]\nkind = \"persistence\"\nm = 2\n{tail}")).unwrap();
    let out = fdcert(&["analyze", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("remove bound") && err.lines().count() == 1, "{err}");
    for (name, rule) in [
        ("persistence_correlated.toml", "kind = \"persistence\"\nm = 3\n"),
        ("counter_correlated.toml", "kind = \"up-down\"\nup = 1\ndown = 1\ntrip = 2\ncap = 3\n"),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, format!("{head}[decision]\n{rule}{tail}")).unwrap();
        let out = fdcert(&["analyze", path.to_str().unwrap(), "--json"]);
        assert_eq!(out.status.code(), Some(0), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let widths = doc["thresholds"][0]["error_bound"].as_array().unwrap();
        assert!(widths.iter().any(|w| w.as_f64().unwrap() > 0.0), "{name}: bounds, not exact values: {widths:?}");
        // Labelled as what they are: brackets, with both ends of every metric, P^D and P^F included.
        assert_eq!(doc["precision"], "bracketed", "{name}");
        let t = &doc["thresholds"][0];
        assert_eq!(t["kind"]["p_d"], "bracket", "{name}");
        for metric in ["p_tn", "p_fp", "p_fn", "p_tp", "p_d", "p_f"] {
            let values = t[metric].as_array().unwrap();
            let (lower, upper) =
                (t["bounds"][metric]["lower"].as_array().unwrap(), t["bounds"][metric]["upper"].as_array().unwrap());
            assert_eq!((lower.len(), upper.len()), (values.len(), values.len()), "{name} {metric}");
            for ((v, lo), hi) in values.iter().zip(lower).zip(upper) {
                let (v, lo, hi) = (v.as_f64().unwrap(), lo.as_f64().unwrap(), hi.as_f64().unwrap());
                assert!(0.0 <= lo && lo <= v && v <= hi && hi <= 1.0, "{name} {metric}: {v} outside [{lo}, {hi}]");
            }
        }
        // P^D's bracket is the joint one over P(H_1): wider than P^TP's where P(H_1) < 1.
        let half = |m: &str, i: usize| {
            let b = &t["bounds"][m];
            0.5 * (b["upper"][i].as_f64().unwrap() - b["lower"][i].as_f64().unwrap())
        };
        let last = t["p_tp"].as_array().unwrap().len() - 1;
        assert!(half("p_d", t["p_d"].as_array().unwrap().len() - 1) > half("p_tp", last), "{name}");
        let text = String::from_utf8_lossy(&fdcert(&["analyze", path.to_str().unwrap()]).stdout).to_string();
        assert!(text.contains("bracketed, the rule on a correlated residual is bounded"), "{name}: {text}");
        assert!(text.contains("(P^D)") && text.contains("(P^F)"), "{name}: {text}");
    }
}

/// `parity design` with `method = "minimum-entropy"` on the F-100 (ACF C₀):
/// three orthonormal checks of the highest order, the entropy no higher than
/// its Gaussian-sum start; with the null-space C₀ it is refused in one line.
#[test]
fn parity_design_takes_the_minimum_entropy_method() {
    let dir = std::env::temp_dir().join(format!("fdcert-entropy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(example("f100_design.toml")).unwrap();
    let spec = base
        .replace("method = \"robust-detection\"", "method = \"minimum-entropy\"")
        .replace("checks = 10", "checks = 3");
    let path = dir.join("entropy.toml");
    std::fs::write(&path, spec.replace("gram = \"null-space\"", "gram = \"acf\"")).unwrap();
    let out = fdcert(&["parity", "design", path.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let e = &doc["entropy"];
    assert!(e["average_entropy"].as_f64().unwrap() <= e["gaussian_sum_start"].as_f64().unwrap(), "{e}");
    let checks = doc["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 3);
    let w: Vec<Vec<f64>> = checks
        .iter()
        .map(|c| c["coefficients"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
        .collect();
    for (i, a) in w.iter().enumerate() {
        assert_eq!(checks[i]["order"], 1);
        for (j, b) in w.iter().enumerate() {
            let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
            assert!((dot - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12, "checks {i}, {j}: {dot}");
        }
    }
    // Other methods have no descent to report: the key is absent, not null.
    let out = fdcert(&["parity", "design", &example("f100_design.toml"), "--json"]);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(doc.get("entropy").is_none(), "{}", doc["entropy"]);
    std::fs::write(&path, spec).unwrap();
    let out = fdcert(&["parity", "design", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("gram = acf") && err.trim_end().lines().count() == 1, "{err}");
}

/// `parity design` with `method = "frequency-sampled"` on weighted outputs
/// (examples/parity_frequency.toml): the JSON names the weighting and its
/// W(1); the checks are unit vectors whose metric is at or above the exact
/// robust-residual design on the same weighted outputs; the settings the
/// design refuses exit 2 with one line naming the key.
#[test]
fn parity_design_takes_the_frequency_sampled_method_and_a_weighting() {
    let base = std::fs::read_to_string(example("parity_frequency.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let run = |spec: &str, command: &str| {
        let path = dir.path().join("spec.toml");
        std::fs::write(&path, spec).unwrap();
        let mut args = vec!["parity", command, path.to_str().unwrap()];
        if command == "design" {
            args.push("--json");
        }
        fdcert(&args)
    };
    let metrics = |spec: &str| -> Vec<f64> {
        let out = run(spec, "design");
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(doc["weighting"]["states"], 3);
        let row: Vec<f64> =
            doc["weighting"]["dc_gain"][1].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert!(row[0].abs() < 1e-12 && (row[1] - 1.0).abs() < 1e-12 && row[2].abs() < 1e-12, "W(1) row 2: {row:?}");
        doc["checks"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                let norm: f64 = c["coefficients"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap().powi(2)).sum();
                assert!((norm - 1.0).abs() < 1e-12, "{norm}");
                c["metric"].as_f64().unwrap()
            })
            .collect()
    };
    let sampled = metrics(&base);
    let exact = metrics(&base.replace("method = \"frequency-sampled\"", "method = \"robust-residual\""));
    assert_eq!(sampled.len(), 2);
    assert!(sampled[0] >= exact[0] && sampled[1] >= exact[0], "{sampled:?} vs {exact:?}");
    let more = metrics(&base.replace("method = \"frequency-sampled\"", "method = \"frequency-sampled\"\npoints = 6"));
    assert_ne!(more, sampled);
    for (from, to, needle, command) in [
        (
            "method = \"frequency-sampled\"",
            "method = \"frequency-sampled\"\npoints = 2",
            "frequency points N",
            "design",
        ),
        ("method = \"frequency-sampled\"", "method = \"robust-residual\"\npoints = 3", "design.points", "design"),
        ("gram = \"acf\"", "gram = \"null-space\"", "gram = acf", "design"),
        ("method = \"frequency-sampled\"", "method = \"robust-detection\"", "design.weighting", "design"),
        ("a = [[0.8, 0.0, 0.0],", "a = [[1.8, 0.0, 0.0],", "design.weighting", "design"),
        ("d = [[0.2, 0.0, 0.0],", "d = [[0.2, 0.0],", "design.weighting.d", "design"),
        ("title =", "title =", "PARCEV evaluates checks on the measured outputs", "evaluate"),
    ] {
        assert!(base.contains(from), "{from}");
        let out = run(&base.replace(from, to), command);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{to}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{to}: {err}");
    }
}

/// `analyze --validate RUNS` simulates the detector and checks every metric:
/// on the persistence and windowed examples every one lies in its interval;
/// the table says so; and it cannot be combined with --shard.
#[test]
fn analyze_validates_the_metrics_by_simulation() {
    for name in ["persistence.toml", "windowed_lr.toml", "intermittent.toml"] {
        let out = fdcert(&["analyze", &example(name), "--validate", "5000", "--seed", "3", "--json"]);
        assert_eq!(out.status.code(), Some(0), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let v = &doc["validation"];
        assert_eq!((v["runs"].as_u64(), v["seed"].as_u64()), (Some(5000), Some(3)), "{v}");
        assert_eq!(v["agrees"], true, "{name}: {v}");
        let (lo, hi) = (&v["thresholds"][0]["p_tp"]["ci_low"], &v["thresholds"][0]["p_tp"]["ci_high"]);
        let exact = doc["thresholds"][0]["p_tp"].as_array().unwrap();
        for (i, p) in exact.iter().enumerate() {
            let p = p.as_f64().unwrap();
            assert!(lo[i].as_f64().unwrap() <= p && p <= hi[i].as_f64().unwrap(), "{name} step {i}: {p} outside");
        }
    }
    let text =
        String::from_utf8_lossy(&fdcert(&["analyze", &example("persistence.toml"), "--validate", "2000"]).stdout)
            .to_string();
    assert!(text.contains("Monte Carlo check (2000 runs, seed 1") && text.contains("(agrees)"), "{text}");
    let out = fdcert(&["analyze", &example("persistence.toml"), "--validate", "2000", "--shard", "0/2"]);
    assert_eq!(out.status.code(), Some(2));
}

/// A time-varying plant-filter model by `[[model.segments]]`: before the
/// first switch the metrics are the LTI model's (to 1e-12; superposition
/// against shifting), after it they differ, a simulation agrees with them, and
/// a bad segment is refused in one line.
#[test]
fn analyze_takes_a_time_varying_plant_filter_model_by_segments() {
    let dir = std::env::temp_dir().join(format!("fdcert-segments-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(example("plant_filter.toml")).unwrap();
    let segment = "\n[[model.segments]]\nfrom = 100\n[model.segments.plant]\na = [[0.8]]\nb = [[1.0, 0.3, 0.5]]\n\
                   c = [[1.0]]\nd = [[0.0, 0.3, 1.0]]\ndt = 0.1\n[model.segments.filter]\na = [[0.9]]\n\
                   b = [[-1.0, 0.0]]\nc = [[1.0]]\nd = [[0.0, 1.0]]\ndt = 0.1\n";
    let (head, tail) = base.split_at(base.find("[[components]]").unwrap());
    let path = dir.join("segments.toml");
    std::fs::write(&path, format!("{head}{segment}{tail}")).unwrap();
    let json = |args: &[&str]| -> serde_json::Value {
        let out = fdcert(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let spec = path.to_str().unwrap();
    let varying = json(&["analyze", spec, "--validate", "5000", "--json"]);
    let lti = json(&["analyze", &example("plant_filter.toml"), "--json"]);
    assert_eq!(varying["algorithm"], "superposition");
    assert_eq!(varying["validation"]["agrees"], true, "{}", varying["validation"]);
    let k: Vec<u64> = varying["thresholds"][0]["k"].as_array().unwrap().iter().map(|x| x.as_u64().unwrap()).collect();
    for key in ["p_tn", "p_fp", "p_fn", "p_tp"] {
        let (v, l) = (&varying["thresholds"][0][key], &lti["thresholds"][0][key]);
        for (i, &step) in k.iter().enumerate() {
            let (v, l) = (v[i].as_f64().unwrap(), l[i].as_f64().unwrap());
            if step < 100 {
                assert!((v - l).abs() <= 1e-12 * l.abs().max(1e-300), "{key} k = {step}: {v} vs {l}");
            } else if step > 100 {
                assert!((v - l).abs() > 1e-6 * l.abs(), "{key} k = {step}: the switch changed nothing");
            }
        }
    }
    std::fs::write(&path, format!("{head}{}{tail}", segment.replace("from = 100", "from = 0"))).unwrap();
    let out = fdcert(&["analyze", spec]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("segment") && err.trim_end().lines().count() == 1, "{err}");
}
