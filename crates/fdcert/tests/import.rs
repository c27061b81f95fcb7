//! `fdcert import`: a residual generator with FDITOOLS' input groups
//! (examples/fditools_filter.json, certify_descriptor.toml's filter with a
//! decoupled control and disturbance added) becomes the `certify` and
//! `analyze` tables; the commands then give what the hand-written forms give.

use std::path::Path;
use std::process::Command;

fn fdcert(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fdcert")).args(args).current_dir(repo()).output().unwrap()
}

fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().parent().unwrap()
}

fn stdout(args: &[&str]) -> String {
    let out = fdcert(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&stdout(args)).unwrap()
}

/// The spec text after its first table header `[name]`, through the end.
fn from_table(spec: &str, name: &str) -> String {
    let at = spec.find(&format!("\n[{name}]")).unwrap();
    spec[at..].to_string()
}

#[test]
fn an_imported_filter_certifies_as_the_hand_written_descriptor() {
    let table = stdout(&["import", "examples/fditools_filter.json", "--for", "certify", "--fault", "1"]);
    // The minimal realization: the descriptor's algebraic state and the disturbance's state removed.
    assert!(table.contains("[residual]\na = [[0.9]]\nb = [[0.3, 0.1]]\nc = [[1.0]]\nd = [[0.0, 1.0]]"), "{table}");
    assert!(table.contains("1 of the 3 states"), "{table}");
    let example = std::fs::read_to_string(repo().join("examples/certify_descriptor.toml")).unwrap();
    let spec = format!("title = \"imported\"\n{table}{}", from_table(&example, "fault"));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("imported.toml");
    std::fs::write(&path, spec).unwrap();
    let (imported, hand) = (
        json(&["certify", path.to_str().unwrap(), "--json"]),
        json(&["certify", "examples/certify_descriptor.toml", "--json"]),
    );
    for key in ["p_system", "threshold"] {
        let (a, b) = (imported[key].as_f64().unwrap(), hand[key].as_f64().unwrap());
        assert!((a / b - 1.0).abs() <= 1e-12, "{key}: imported {a} vs hand-written {b}");
    }
    // Recognised as one state: the exact first-order method, as for the hand-written form.
    for metric in ["false_alarm", "missed_detection"] {
        assert_eq!(imported[metric]["kind"], hand[metric]["kind"], "{metric}");
    }
}

#[test]
fn an_imported_filter_analyzes_as_its_state_space_form() {
    // Noise straight into the residual too (D_w = 0.2), so its variance is positive from the first step.
    let base = std::fs::read_to_string(repo().join("examples/fditools_filter.json")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("filter.json");
    std::fs::write(&file, base.replace("\"d\": [[0.0, 0.0, 1.0, 0.0]]", "\"d\": [[0.0, 0.0, 1.0, 0.2]]")).unwrap();
    let model = stdout(&["import", file.to_str().unwrap(), "--for", "analyze"]);
    let head = "horizon = 60\nevery = 10\nthresholds = [0.5]\n";
    let components = "\n[[components]]\nname = \"sensor\"\nq = 1e-3\nbias = [3.5]\n";
    // The filter's state-space form by hand: x⁺ = 0.9 x + 0.3 w + 0.1 f, r = x + 0.2 w + f, u without effect.
    let hand = "[model]\nkind = \"lti\"\nknown = [0, 1]\nnoise = [1, 2]\nfault = [2, 3]\nx0 = [0.0]\n\n\
                [model.system]\na = [[0.9]]\nb = [[0.0, 0.3, 0.1]]\nc = [[1.0]]\nd = [[0.0, 0.2, 1.0]]\ndt = 0.01\n";
    let run = |name: &str, model: &str| -> serde_json::Value {
        let path = dir.path().join(name);
        std::fs::write(&path, format!("{head}{model}{components}")).unwrap();
        json(&["analyze", path.to_str().unwrap(), "--json"])
    };
    let (imported, plain) = (run("imported.toml", &model), run("hand.toml", hand));
    for metric in ["p_tn", "p_fp", "p_fn", "p_tp"] {
        let (a, b) =
            (imported["thresholds"][0][metric].as_array().unwrap(), plain["thresholds"][0][metric].as_array().unwrap());
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(b) {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-12 * x.abs().max(1e-300) + 1e-300, "{metric}: {x} vs {y}");
        }
    }
}

/// Groups that do not partition the columns, a left-out input that reaches
/// the residual, a missing or unknown fault, two residual rows: exit 2, one
/// line naming what is wrong.
#[test]
fn bad_generators_exit_2_naming_the_group() {
    let base = std::fs::read_to_string(repo().join("examples/fditools_filter.json")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (from, to, args, needle) in [
        // The disturbance now drives the residual's state.
        (
            "[0.0, 0.0, 0.1, 0.3], [0.0, 0.0, 0.0, 0.0]",
            "[0.0, 0.5, 0.1, 0.3], [0.0, 0.0, 0.0, 0.0]",
            &["--for", "analyze"][..],
            "disturbances input (column 2) reaches the residual",
        ),
        // A control that reaches the residual is fine for analyze (a known input), not for certify.
        (
            "\"d\": [[0.0, 0.0, 1.0, 0.0]]",
            "\"d\": [[0.2, 0.0, 1.0, 0.0]]",
            &["--for", "certify", "--fault", "1"][..],
            "controls input (column 1)",
        ),
        ("\"noise\": [4]", "\"noise\": [3]", &["--for", "analyze"][..], "column 3 is in both faults and noise"),
        ("\"noise\": [4]", "\"noise\": []", &["--for", "analyze"][..], "column 4 of b is in no input group"),
        ("\"noise\": [4]", "\"noise\": [5]", &["--for", "analyze"][..], "noise has column 5"),
        ("\"aux\": []", "\"aux\": []", &["--for", "certify"][..], "--fault K is needed"),
        (
            "[0.0, 0.0, 0.1, 0.3]",
            "[0.0, 0.0, 1e300, 1e300]",
            &["--for", "analyze"][..],
            "overflows the floating-point range",
        ),
        (
            "\"aux\": []",
            "\"aux\": []",
            &["--for", "certify", "--fault", "2"][..],
            "--fault 2: the faults group has 1 columns",
        ),
        (
            "\"c\": [[0.0, 1.0, 0.0]],\n  \"d\": [[0.0, 0.0, 1.0, 0.0]]",
            "\"c\": [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]],\n  \"d\": [[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0]]",
            &["--for", "analyze"][..],
            "c has 2 rows",
        ),
    ] {
        assert!(base.contains(from), "{from}");
        let path = dir.path().join("bad.json");
        std::fs::write(&path, base.replace(from, to)).unwrap();
        let mut all = vec!["import", path.to_str().unwrap()];
        all.extend(args);
        let out = fdcert(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{to}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{to}: {err}");
    }
    // The control reaching the residual is a known input of analyze (with noise in d, which analyze needs).
    let path = dir.path().join("control.json");
    std::fs::write(&path, base.replace("\"d\": [[0.0, 0.0, 1.0, 0.0]]", "\"d\": [[0.2, 0.0, 1.0, 0.2]]")).unwrap();
    assert!(fdcert(&["import", path.to_str().unwrap(), "--for", "analyze"]).status.success());
}

/// examples/fditools_filter.json's noise reaches the residual only through the state, and analyze starts
/// from a known state: its r_0 has no noise.  The import refuses, in one line, rather than write a table
/// that analyze refuses ("residual variance Q_k = 0").
#[test]
fn a_filter_without_direct_noise_is_refused_for_analyze() {
    let out = fdcert(&["import", "examples/fditools_filter.json", "--for", "analyze"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(out.stdout.is_empty(), "{}", String::from_utf8_lossy(&out.stdout));
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("noise 4") && stderr.contains("Q_0 = 0"), "{stderr}");
}
