//! Every key of every command's `--json` document is documented: each command
//! runs on a small spec (the examples, reduced as the robustness suite reduces
//! them, with the keys and flags that make the optional parts appear), every
//! key path of its document is collected (`a.b`, array elements' keys once as
//! `a[].b`), and each must be listed in the first column of a key table of the
//! command's section in docs/json.md (certify's in docs/certify.md).  The docs
//! may list more (keys of other flags); a key printed but not listed fails,
//! named.  The documents also keep the docs' promise of no null anywhere.

use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use toml::Value as Toml;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn example(name: &str) -> Toml {
    toml::from_str(&std::fs::read_to_string(root().join("examples").join(name)).unwrap()).unwrap()
}

/// `a.{b,c}.d` → `a.b.d`, `a.c.d` (every brace group, left to right).
fn expand(pattern: &str) -> Vec<String> {
    let Some(open) = pattern.find('{') else { return vec![pattern.to_string()] };
    let close = open + pattern[open..].find('}').expect("a closing brace");
    pattern[open + 1..close]
        .split(',')
        .flat_map(|alt| expand(&format!("{}{}{}", &pattern[..open], alt.trim(), &pattern[close + 1..])))
        .collect()
}

/// The key paths in the first column of every `| key | …` table of the `## `
/// section of `file` whose heading contains `heading`.
fn documented(file: &str, heading: &str) -> BTreeSet<String> {
    let text = std::fs::read_to_string(root().join("docs").join(file)).unwrap();
    let start = text
        .lines()
        .position(|l| l.starts_with("## ") && l.contains(heading))
        .unwrap_or_else(|| panic!("docs/{file} has no section `## …{heading}…`"));
    let mut keys = BTreeSet::new();
    let mut in_key_table = false;
    for line in text.lines().skip(start + 1).take_while(|l| !l.starts_with("## ")) {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if !line.starts_with('|') || cells.len() < 3 {
            in_key_table = false;
            continue;
        }
        let first = cells[1];
        if first == "key" {
            in_key_table = true;
        } else if in_key_table {
            // Every `code span` of the first cell is a key path (or a brace pattern of them).
            for path in first.split('`').skip(1).step_by(2) {
                keys.extend(expand(path));
            }
        }
    }
    assert!(!keys.is_empty(), "docs/{file}, section {heading}: no key table");
    keys
}

/// Whether a value holds keys of its own: an object, or an array of them.
fn has_keys(v: &Value) -> bool {
    match v {
        Value::Object(_) => true,
        Value::Array(a) => a.iter().any(has_keys),
        _ => false,
    }
}

/// The key path of every value of a document that holds no keys of its own
/// (a number, text, boolean, or array of them), array elements' keys once as `a[].b`.
fn key_paths(v: &Value, at: &str, out: &mut BTreeSet<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let path = if at.is_empty() { k.clone() } else { format!("{at}.{k}") };
                if has_keys(x) {
                    key_paths(x, &path, out);
                } else {
                    out.insert(path);
                }
            }
        }
        Value::Array(a) => a.iter().for_each(|x| key_paths(x, &format!("{at}[]"), out)),
        _ => {}
    }
}

/// The first path holding null.
fn null_at(v: &Value, at: &str) -> Option<String> {
    match v {
        Value::Null => Some(at.to_string()),
        Value::Object(m) => m.iter().find_map(|(k, x)| null_at(x, &format!("{at}.{k}"))),
        Value::Array(a) => a.iter().find_map(|x| null_at(x, &format!("{at}[]"))),
        _ => None,
    }
}

/// Runs `fdcert ARGS` and returns stdout (exit 0 required).
fn fdcert(args: &[String]) -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_fdcert")).args(args).output().unwrap();
    assert!(out.status.success(), "fdcert {}: {}", args.join(" "), String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// Where a command's keys are documented: its section, and key prefixes
/// whose keys are those of another section (duplex's `validation` is certify's).
struct Docs {
    section: (&'static str, &'static str),
    borrowed: &'static [(&'static str, (&'static str, &'static str))],
}

const CERTIFY: (&str, &str) = ("certify.md", "The JSON document");

/// The undocumented key paths of the document `args` prints.
fn undocumented(args: &[String], docs: &Docs) -> Vec<String> {
    let doc: Value = serde_json::from_str(&fdcert(args)).unwrap();
    assert_eq!(null_at(&doc, ""), None, "fdcert {}: a null in the document", args.join(" "));
    let mut paths = BTreeSet::new();
    key_paths(&doc, "", &mut paths);
    let own: BTreeSet<String> =
        documented(docs.section.0, docs.section.1).union(&documented("json.md", "`reference`")).cloned().collect();
    paths
        .into_iter()
        .filter(|p| {
            let listed = match docs.borrowed.iter().find(|(prefix, _)| p.starts_with(&format!("{prefix}."))) {
                Some((_, (file, heading))) => documented(file, heading).contains(p),
                None => own.contains(p),
            };
            !listed
        })
        .map(|p| format!("fdcert {}: `{p}`", args.join(" ")))
        .collect()
}

/// Writes `spec` as `name.toml` in `dir`; returns its path.
fn write(dir: &Path, name: &str, spec: &Toml) -> String {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, toml::to_string(spec).unwrap()).unwrap();
    path.display().to_string()
}

fn args(a: &[&str]) -> Vec<String> {
    a.iter().map(|s| s.to_string()).collect()
}

fn check(runs: &[(Vec<String>, Docs)]) {
    let missing: Vec<String> = runs.iter().flat_map(|(a, d)| undocumented(a, d)).collect();
    assert!(missing.is_empty(), "keys missing from the docs' key tables:\n{}", missing.join("\n"));
}

#[test]
fn every_key_of_certify_is_documented() {
    let dir = tempfile::tempdir().unwrap();
    let docs = || Docs { section: CERTIFY, borrowed: &[] };
    // A requirement, persistence and a common-cause shock.
    let mut iid = example("certify_iid.toml");
    iid["decision"].as_table_mut().unwrap().insert("persistence".into(), Toml::Integer(2));
    iid["architecture"].as_table_mut().unwrap().insert("common_cause_mtbf_hours".into(), Toml::Float(1e5));
    // A ramp through the windowed test, and the validation.
    let mut ar1 = example("certify_ar1.toml");
    ar1["timing"]["hours"] = Toml::Float(0.01);
    ar1["fault"] = toml::from_str("kind = \"ramp\"\nslope = 0.5").unwrap();
    ar1["decision"].as_table_mut().unwrap().insert("window".into(), Toml::Integer(2));
    // One uncertain parameter, the threshold optimised.
    let mut aileron = example("certify_aileron_duplex.toml");
    aileron["timing"]["hours"] = Toml::Float(0.01);
    aileron["analysis"]["grid_points"] = Toml::Integer(11);
    let inspection = example("certify_inspection.toml");
    let runs = [
        (args(&["certify", &write(dir.path(), "iid", &iid), "--json"]), docs()),
        (args(&["certify", &write(dir.path(), "ar1", &ar1), "--json", "--validate", "2000"]), docs()),
        (args(&["certify", &write(dir.path(), "aileron", &aileron), "--json"]), docs()),
        (args(&["certify", &write(dir.path(), "inspection", &inspection), "--json"]), docs()),
    ];
    check(&runs);
}

#[test]
fn every_key_of_analyze_and_merge_is_documented() {
    let dir = tempfile::tempdir().unwrap();
    let docs = || Docs { section: ("json.md", "`fdcert analyze`"), borrowed: &[] };
    let mut pitot = example("pitot.toml");
    pitot["horizon"] = Toml::Integer(1200);
    let pitot = write(dir.path(), "pitot", &pitot);
    let mut intermittent = example("intermittent.toml");
    intermittent["horizon"] = Toml::Integer(40);
    intermittent["activity_window"] = Toml::Integer(6);
    let plant_filter = root().join("examples/plant_filter.toml").display().to_string();
    let persistence = root().join("examples/persistence.toml").display().to_string();
    let parts: Vec<String> = (0..2)
        .map(|i| {
            let part = dir.path().join(format!("part{i}.json"));
            std::fs::write(&part, fdcert(&args(&["analyze", &pitot, "--shard", &format!("{i}/2")]))).unwrap();
            part.display().to_string()
        })
        .collect();
    let runs = [
        (args(&["analyze", &pitot, "--json"]), docs()),
        (args(&["analyze", &plant_filter, "--json", "--validate", "500"]), docs()),
        (args(&["analyze", &persistence, "--json"]), docs()),
        (args(&["analyze", &write(dir.path(), "intermittent", &intermittent), "--json"]), docs()),
        (args(&["merge", &parts[0], &parts[1], "--json"]), docs()),
    ];
    check(&runs);
}

#[test]
fn every_key_of_duplex_and_false_alarm_is_documented() {
    let dir = tempfile::tempdir().unwrap();
    let duplex = || Docs {
        section: ("json.md", "`fdcert duplex`"),
        borrowed: &[("validation", CERTIFY), ("inspection_interval", CERTIFY)],
    };
    let mut aileron = example("aileron.toml");
    aileron["frames"] = Toml::Integer(3600);
    aileron["analysis"]["grid_points"] = Toml::Integer(21);
    let aileron = write(dir.path(), "aileron", &aileron);
    let mut two = example("two_parameter.toml");
    two["analysis"]["grid_points"] = Toml::Integer(5);
    let two = write(dir.path(), "two", &two);
    let runs = [
        (args(&["duplex", "--json", "--hours", "0.1"]), duplex()),
        (args(&["duplex", "--json", "--hours", "0.1", "--threshold", "5", "--validate", "1000"]), duplex()),
        (
            args(&["duplex", "--json", "--hours", "0.1", "--weibull-beta", "1.2", "--common-cause-mtbf-hours", "1e5"]),
            duplex(),
        ),
        (
            args(&["duplex", "--json", "--hours", "0.1", "--inspection-interval-flights", "10", "--validate", "1000"]),
            duplex(),
        ),
        (
            args(&["duplex", "--json", "--hours", "0.1", "--threshold", "5.03", "--intermittent", "0.05,0.025"]),
            duplex(),
        ),
        (
            args(&[
                "false-alarm",
                "bounds",
                "--json",
                "--beta0",
                "1",
                "--beta1",
                "0.5",
                "--beta2",
                "0.25",
                "--threshold",
                "4",
                "--frames",
                "1000",
                "--ar1",
            ]),
            Docs { section: ("json.md", "`fdcert false-alarm bounds`"), borrowed: &[] },
        ),
        (
            args(&["false-alarm", "worst-case", &aileron, "--json", "--third-order"]),
            Docs { section: ("json.md", "`fdcert false-alarm worst-case`"), borrowed: &[] },
        ),
        (
            args(&["false-alarm", "worst-case", &two, "--json", "--validate", "1000"]),
            Docs { section: ("json.md", "`fdcert false-alarm worst-case`"), borrowed: &[] },
        ),
    ];
    check(&runs);
}

#[test]
fn every_key_of_parity_kf_and_simulate_is_documented() {
    let dir = tempfile::tempdir().unwrap();
    let mut design = example("f100_design.toml");
    design["ensemble"]["size"] = Toml::Integer(4);
    design["design"]["max_order"] = Toml::Integer(1);
    let design = write(dir.path(), "design", &design);
    let mut frequency = example("parity_frequency.toml");
    frequency["ensemble"]["size"] = Toml::Integer(4);
    frequency["design"]["max_order"] = Toml::Integer(1);
    frequency["design"].as_table_mut().unwrap().insert("points".into(), Toml::Integer(3));
    let mut entropy = example("parity_user_model.toml");
    entropy["ensemble"]["size"] = Toml::Integer(4);
    entropy["design"]["method"] = Toml::String("minimum-entropy".into());
    let mut kf = example("f100_kf.toml");
    kf["ensemble"]["size"] = Toml::Integer(3);
    let mut sim = example("f100_simulate.toml");
    // The failure early, so that the logic triggers and isolates within the run.
    sim["duration"] = Toml::Float(0.4);
    sim["failures"][0]["time"] = Toml::Float(0.05);
    sim["logic"]["design_ensemble"]["size"] = Toml::Integer(4);
    let mut bare = sim.clone();
    bare.as_table_mut().unwrap().remove("accommodation");
    let parity = || Docs { section: ("json.md", "`fdcert parity design`"), borrowed: &[] };
    let simulate = || Docs { section: ("json.md", "`fdcert simulate`"), borrowed: &[] };
    let runs = [
        (args(&["parity", "design", &design, "--json"]), parity()),
        (args(&["parity", "design", &write(dir.path(), "frequency", &frequency), "--json"]), parity()),
        (args(&["parity", "design", &write(dir.path(), "entropy", &entropy), "--json"]), parity()),
        (
            args(&["parity", "evaluate", &design, "--json"]),
            Docs { section: ("json.md", "`fdcert parity evaluate`"), borrowed: &[] },
        ),
        (
            args(&["kf", "evaluate", &write(dir.path(), "kf", &kf), "--json"]),
            Docs { section: ("json.md", "`fdcert kf evaluate`"), borrowed: &[] },
        ),
        (args(&["simulate", &write(dir.path(), "simulate", &sim), "--json"]), simulate()),
        (args(&["simulate", &write(dir.path(), "bare", &bare), "--json"]), simulate()),
    ];
    check(&runs);
}

#[test]
fn the_walk_and_the_tables_write_paths_alike() {
    let doc: Value = serde_json::json!({ "a": { "b": 1 }, "c": [{ "d": [1, 2] }] });
    let mut paths = BTreeSet::new();
    key_paths(&doc, "", &mut paths);
    assert_eq!(paths, BTreeSet::from(["a.b", "c[].d"].map(String::from)));
    assert_eq!(expand("x.{p,q}.{lower,upper}"), ["x.p.lower", "x.p.upper", "x.q.lower", "x.q.upper"]);
    let certify = documented(CERTIFY.0, CERTIFY.1);
    for key in ["missed_detection.at_failure_frame", "false_alarm.gridded_worst.kind", "validation.false_alarm.cv"] {
        assert!(certify.contains(key), "{key}");
    }
}
