//! The robustness suite: every example spec mutated field by field (NaN, ±inf,
//! 0, −1, 1e300, 1e-300, huge counts, empty, shortened, ragged and transposed
//! arrays, wrong types, unknown strings) and every numeric CLI flag given bad
//! values; each case runs the binary under a time and memory limit and must
//! end in exit 0 with a document free of NaN, inf and null, or in exit 2 with
//! one line on stderr.  Never a panic (101), an abort (134), a kill or a
//! time-out.  The specs' expensive settings are first reduced (a shorter
//! horizon, smaller ensembles) so that the few thousand cases run in minutes.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};
use toml::Value;

/// Longest a case may run (the debug binary; the refusals of oversized work must come first).
const TIME_LIMIT: Duration = Duration::from_secs(60);
/// The work limit every case runs under (`--max-work`): requests estimated
/// above it must be refused, and those below it must finish within the time
/// limit, which checks the estimates as much as the refusals.
const MAX_WORK: &str = "2e9";
/// Virtual memory per case, KiB (a request that would not fit must be refused, not attempted).
const MEMORY_LIMIT_KIB: u64 = 6_000_000;

fn example(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name);
    toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The example specs with their expensive settings reduced, and the command that runs each.
fn bases() -> Vec<(&'static str, Vec<&'static str>, Value)> {
    let mut pitot = example("pitot.toml");
    pitot["horizon"] = Value::Integer(1200);
    let mut plant_filter = example("plant_filter.toml");
    if let Some(h) = plant_filter.get_mut("horizon") {
        *h = Value::Integer(200);
    }
    let mut aileron = example("aileron.toml");
    aileron["frames"] = Value::Integer(3600);
    aileron["analysis"]["grid_points"] = Value::Integer(21);
    let mut design = example("f100_design.toml");
    design["ensemble"]["size"] = Value::Integer(4);
    design["design"]["max_order"] = Value::Integer(0);
    let mut user = example("parity_user_model.toml");
    user["ensemble"]["size"] = Value::Integer(4);
    let mut frequency = example("parity_frequency.toml");
    frequency["ensemble"]["size"] = Value::Integer(4);
    frequency["design"]["max_order"] = Value::Integer(1);
    frequency["design"].as_table_mut().unwrap().insert("points".into(), Value::Integer(3));
    let mut kf = example("f100_kf.toml");
    kf["ensemble"]["size"] = Value::Integer(3);
    let certify_iid = example("certify_iid.toml");
    let mut certify_ar1 = example("certify_ar1.toml");
    certify_ar1["timing"]["hours"] = Value::Float(0.01);
    let mut certify_descriptor = example("certify_descriptor.toml");
    certify_descriptor["timing"]["hours"] = Value::Float(0.01);
    let mut certify_aileron = example("certify_aileron_duplex.toml");
    certify_aileron["timing"]["hours"] = Value::Float(0.01);
    certify_aileron["analysis"]["grid_points"] = Value::Integer(11);
    let mut intermittent = example("intermittent.toml");
    intermittent["horizon"] = Value::Integer(40);
    intermittent["activity_window"] = Value::Integer(6);
    let mut sim = example("f100_simulate.toml");
    sim["duration"] = Value::Float(0.2);
    sim["logic"]["design_ensemble"]["size"] = Value::Integer(4);
    vec![
        ("pitot", vec!["analyze"], pitot),
        ("plant_filter", vec!["analyze"], plant_filter),
        ("intermittent", vec!["analyze"], intermittent),
        ("aileron", vec!["false-alarm", "worst-case"], aileron),
        ("f100_design", vec!["parity", "design"], design.clone()),
        ("f100_evaluate", vec!["parity", "evaluate"], design),
        ("parity_user_model", vec!["parity", "design"], user),
        ("parity_frequency", vec!["parity", "design"], frequency),
        ("f100_kf", vec!["kf", "evaluate"], kf),
        ("f100_simulate", vec!["simulate"], sim),
        ("certify_iid", vec!["certify"], certify_iid),
        ("certify_ar1", vec!["certify"], certify_ar1),
        ("certify_descriptor", vec!["certify"], certify_descriptor),
        ("certify_aileron", vec!["certify"], certify_aileron),
    ]
}

/// One leaf (or array) of a spec: its path of keys and indices.
#[derive(Clone, Debug)]
enum Key {
    Name(String),
    Index(usize),
}

fn get_mut<'v>(v: &'v mut Value, path: &[Key]) -> &'v mut Value {
    path.iter().fold(v, |v, k| match k {
        Key::Name(n) => &mut v[n.as_str()],
        Key::Index(i) => &mut v[*i],
    })
}

fn describe(path: &[Key]) -> String {
    path.iter()
        .map(|k| match k {
            Key::Name(n) => format!(".{n}"),
            Key::Index(i) => format!("[{i}]"),
        })
        .collect()
}

/// Every path to a value (tables recursed; arrays both as a whole and per element,
/// but only the first element of arrays of arrays or tables, to keep the count down).
fn paths(v: &Value, prefix: &mut Vec<Key>, out: &mut Vec<Vec<Key>>) {
    match v {
        Value::Table(t) => {
            for (k, child) in t {
                prefix.push(Key::Name(k.clone()));
                out.push(prefix.clone());
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(a) => {
            let nested = a.first().is_some_and(|x| x.is_array() || x.is_table());
            let take = if nested { 1 } else { a.len().min(3) };
            for (i, child) in a.iter().enumerate().take(take) {
                prefix.push(Key::Index(i));
                out.push(prefix.clone());
                paths(child, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

fn mutations(v: &Value) -> Vec<(String, Value)> {
    let floats = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -1.0, 1.0, 1e300, 1e-300, -1e-300];
    let mut out: Vec<(String, Value)> = Vec::new();
    match v {
        Value::Float(_) | Value::Integer(_) => {
            for f in floats {
                out.push((format!("{f:e}"), Value::Float(f)));
            }
            for i in [0i64, -1, 1_000_000_000, i64::MAX] {
                out.push((format!("{i}"), Value::Integer(i)));
            }
            out.push(("a string".into(), Value::String("x".into())));
        }
        Value::String(s) => {
            // Every other valid choice of an option, which may be far costlier (restricted enumeration).
            for alt in ALTERNATIVES.iter().filter(|group| group.contains(&s.as_str())).flat_map(|g| g.iter()) {
                if *alt != s {
                    out.push((format!("{alt:?}"), Value::String(alt.to_string())));
                }
            }
            out.push(("unknown string".into(), Value::String("bogus".into())));
            out.push(("empty string".into(), Value::String(String::new())));
            out.push(("a number".into(), Value::Float(1.0)));
        }
        Value::Boolean(b) => {
            out.push(("negated".into(), Value::Boolean(!b)));
            out.push(("a number".into(), Value::Integer(1)));
        }
        Value::Array(a) => {
            out.push(("empty array".into(), Value::Array(vec![])));
            if a.len() > 1 {
                out.push(("shortened".into(), Value::Array(a[..a.len() - 1].to_vec())));
            }
            if let Some(rows) = matrix(a) {
                let (r, c) = (rows.len(), rows[0].len());
                let t: Vec<Value> =
                    (0..c).map(|j| Value::Array((0..r).map(|i| rows[i][j].clone()).collect())).collect();
                if r != c {
                    out.push(("transposed".into(), Value::Array(t)));
                }
                let mut ragged = a.clone();
                if let Value::Array(row) = &mut ragged[0] {
                    row.pop();
                }
                out.push(("ragged".into(), Value::Array(ragged)));
            }
            out.push(("a number".into(), Value::Float(1.0)));
        }
        Value::Table(_) => out.push(("a number".into(), Value::Integer(1))),
        Value::Datetime(_) => {}
    }
    out
}

/// The choices of the specs' string options.
const ALTERNATIVES: [&[&str]; 6] = [
    &["auto", "superposition", "shift", "restricted", "general-chain"],
    &["zero-order-hold", "forward-euler"],
    &["null-space", "acf"],
    &["robust-detection", "robust-residual"],
    &["white", "markov"],
    &["bias", "ramp"],
];

/// The rows of an array of equal-length arrays.
fn matrix(a: &[Value]) -> Option<Vec<Vec<Value>>> {
    let rows: Vec<Vec<Value>> = a.iter().map(|r| r.as_array().cloned()).collect::<Option<_>>()?;
    let c = rows.first()?.len();
    (c > 0 && rows.iter().all(|r| r.len() == c)).then_some(rows)
}

/// How a case ended.
struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
    timed_out: bool,
}

fn run(args: &[String]) -> Outcome {
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {MEMORY_LIMIT_KIB}; exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_fdcert"))
        .args(["--max-work", MAX_WORK])
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sh runs");
    let (mut so, mut se) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let out_reader = std::thread::spawn(move || {
        let mut s = String::new();
        so.read_to_string(&mut s).ok();
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        se.read_to_string(&mut s).ok();
        s
    });
    let start = Instant::now();
    let mut timed_out = false;
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > TIME_LIMIT {
            timed_out = true;
            child.kill().ok();
            break child.wait().unwrap();
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    Outcome { code: status.code(), stdout: out_reader.join().unwrap(), stderr: err_reader.join().unwrap(), timed_out }
}

/// What is wrong with an outcome, if anything.
fn judge(o: &Outcome, json: bool) -> Option<String> {
    if o.timed_out {
        return Some(format!("timed out after {TIME_LIMIT:?}"));
    }
    match o.code {
        Some(0) => {
            if json {
                let doc: serde_json::Value = match serde_json::from_str(&o.stdout) {
                    Ok(d) => d,
                    Err(e) => return Some(format!("exit 0 but stdout is not JSON: {e}")),
                };
                if let Some(p) = bad_number(&doc, "") {
                    return Some(format!("exit 0 with a null/non-finite value at {p}"));
                }
            } else if o.stdout.contains("NaN") || o.stdout.contains("inf") {
                return Some("exit 0 with NaN or inf in the output".into());
            }
            None
        }
        Some(2) => {
            let lines: Vec<&str> = o.stderr.lines().filter(|l| !l.trim().is_empty()).collect();
            (lines.len() != 1 || !lines[0].starts_with("fdcert: "))
                .then(|| format!("exit 2 but stderr is not one `fdcert: …` line: {:?}", o.stderr))
        }
        other => Some(format!("exit {other:?}: {}", o.stderr.lines().take(3).collect::<Vec<_>>().join(" | "))),
    }
}

/// The first JSON path holding null (where a number belongs) or a string "NaN"/"inf".
fn bad_number(v: &serde_json::Value, at: &str) -> Option<String> {
    match v {
        serde_json::Value::Null => Some(at.to_string()),
        serde_json::Value::Object(m) => m.iter().find_map(|(k, x)| bad_number(x, &format!("{at}.{k}"))),
        serde_json::Value::Array(a) => a.iter().enumerate().find_map(|(i, x)| bad_number(x, &format!("{at}[{i}]"))),
        serde_json::Value::String(s) if ["NaN", "inf", "-inf"].contains(&s.as_str()) => Some(at.to_string()),
        _ => None,
    }
}

/// Runs cases on every core; returns the failures.
fn run_all(cases: Vec<(String, Vec<String>)>) -> Vec<String> {
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::new());
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some((name, args)) = cases.get(i) else { break };
                    let o = run(args);
                    if let Some(why) = judge(&o, args.iter().any(|a| a == "--json")) {
                        failures.lock().unwrap().push(format!("{name}: {why}"));
                    }
                }
            });
        }
    });
    let mut f = failures.into_inner().unwrap();
    f.sort();
    f
}

fn spec_cases(dir: &Path) -> Vec<(String, Vec<String>)> {
    let mut cases = Vec::new();
    for (name, command, base) in bases() {
        // The unmutated spec, as a table and with the flags the command takes.
        let file = dir.join(format!("{name}.toml"));
        std::fs::write(&file, toml::to_string(&base).unwrap()).unwrap();
        let with = |extra: &[&str]| -> Vec<String> {
            command
                .iter()
                .map(|s| s.to_string())
                .chain([file.display().to_string()])
                .chain(extra.iter().map(|s| s.to_string()))
                .collect()
        };
        cases.push((format!("{name} (table)"), with(&[])));
        let flags: &[&str] = match command[0] {
            "analyze" => &["--at", "--shard"],
            "false-alarm" => &["--grid-points", "--envelope-tol"],
            "certify" => &["--validate", "--seed", "--validate-rel", "--shard"],
            _ => &[],
        };
        for flag in flags {
            for v in ["0", "1", "1e-300", "nan", "-1", "3,2", "1200,99999999999", "1e5", "x"] {
                cases.push((format!("{name} {flag} {v:?}"), with(&[flag, v, "--json"])));
            }
        }
        let mut all = Vec::new();
        paths(&base, &mut Vec::new(), &mut all);
        for path in all {
            let original = get_mut(&mut base.clone(), &path).clone();
            for (what, value) in mutations(&original) {
                let mut spec = base.clone();
                *get_mut(&mut spec, &path) = value;
                let file: PathBuf = dir.join(format!("{name}-{}.toml", cases.len()));
                std::fs::write(&file, toml::to_string(&spec).unwrap()).unwrap();
                let mut args: Vec<String> = command.iter().map(|s| s.to_string()).collect();
                args.push(file.display().to_string());
                args.push("--json".into());
                cases.push((format!("{name}{} = {what}", describe(&path)), args));
            }
        }
    }
    cases
}

fn flag_cases() -> Vec<(String, Vec<String>)> {
    let values = ["nan", "inf", "-inf", "0", "-1", "1e300", "1e-300", "1e7", "3.6e5", "x", ""];
    let commands: [(&[&str], &[&str]); 2] = [
        (
            &["duplex", "--json"],
            &[
                "--mtbf-hours",
                "--backup-mtbf-hours",
                "--rate-hz",
                "--n0",
                "--hours",
                "--f-over-sigma",
                "--threshold",
                "--weibull-beta",
                "--backup-weibull-beta",
                "--common-cause-mtbf-hours",
                "--validate",
            ],
        ),
        (
            &[
                "false-alarm",
                "bounds",
                "--json",
                "--beta0",
                "1",
                "--beta1",
                "0.9",
                "--threshold",
                "4",
                "--frames",
                "100",
            ],
            &["--beta0", "--beta1", "--threshold", "--frames", "--beta2"],
        ),
    ];
    let mut cases = Vec::new();
    for (base, flags) in commands {
        for flag in flags {
            for v in values {
                let mut args: Vec<String> = base.iter().map(|s| s.to_string()).collect();
                // A later flag overrides an earlier one of the same name? clap refuses repeats: replace instead.
                if let Some(i) = args.iter().position(|a| a == flag) {
                    args[i + 1] = v.to_string();
                } else {
                    args.push(flag.to_string());
                    args.push(v.to_string());
                }
                cases.push((format!("{} {flag} {v:?}", base[..2].join(" ")), args));
            }
        }
    }
    // Extreme but valid combinations.
    for (beta1, threshold) in [("0.999999", "40"), ("-0.999999", "0.01"), ("1", "1e-3"), ("0.5", "1e3")] {
        cases.push((
            format!("false-alarm bounds beta1 {beta1} threshold {threshold}"),
            ["false-alarm", "bounds", "--json", "--beta0", "1", "--beta1", beta1, "--threshold", threshold]
                .iter()
                .map(|s| s.to_string())
                .chain(["--frames".into(), "360000".into(), "--beta2".into(), "0.5".into()])
                .collect(),
        ));
    }
    cases
}

#[test]
fn no_input_panics_aborts_hangs_or_returns_nan() {
    let dir = tempfile::tempdir().unwrap();
    let mut cases = spec_cases(dir.path());
    cases.extend(flag_cases());
    let total = cases.len();
    let start = Instant::now();
    let failures = run_all(cases);
    eprintln!("robustness: {total} cases in {:.0} s, {} failures", start.elapsed().as_secs_f64(), failures.len());
    for f in &failures {
        eprintln!("  {f}");
    }
    assert!(failures.is_empty(), "{} of {total} cases failed (listed above)", failures.len());
}

/// The shard of a partial document: `payload` (or, before partial documents had an envelope, `partial`),
/// and inside it the analysis part's `partial` where there is one.
fn shard_part(doc: &mut serde_json::Value) -> &mut serde_json::Value {
    let outer = if doc.get("payload").is_some() { &mut doc["payload"] } else { &mut doc["partial"] };
    if outer.get("partial").is_some() { &mut outer["partial"] } else { outer }
}

/// Tampered shards: real partial documents of a short pitot analysis (bounded sums, two components)
/// and of a validated certification, merged after each edit a mistaken or careless user could make
/// (a count of 0, an index past the count, a count of 1e12 or 1e15, a part of another spec, an added
/// base, an edited P(no failure), scaled chunks, an edited threshold or sample count, edited sums, a
/// part given twice or left out, another format, a stripped digest): each must exit 2 with one line;
/// the honest merge exits 0 with the unsharded run's document byte for byte.
#[test]
fn tampered_shards_are_refused_with_one_line() {
    use serde_json::json;
    let dir = tempfile::tempdir().unwrap();
    let strings = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let write_spec = |name: &str, spec: &Value| {
        let file = dir.path().join(name);
        std::fs::write(&file, toml::to_string(spec).unwrap()).unwrap();
        file.display().to_string()
    };
    let mut pitot = example("pitot.toml");
    pitot["horizon"] = Value::Integer(1200);
    let mut other_pitot = pitot.clone();
    other_pitot["components"][0]["bias"][0] = Value::Float(-41.0);
    let mut certify = example("certify_ar1.toml");
    certify["timing"]["hours"] = Value::Float(0.01);
    let mut other_certify = certify.clone();
    other_certify["fault"]["size"] = Value::Float(other_certify["fault"]["size"].as_float().unwrap() * 1.01);
    let specs = [
        (["analyze"].as_slice(), write_spec("pitot.toml", &pitot), write_spec("other_pitot.toml", &other_pitot)),
        (
            ["certify", "--validate", "4000", "--seed", "3"].as_slice(),
            write_spec("certify.toml", &certify),
            write_spec("other_certify.toml", &other_certify),
        ),
    ];
    let mut failures = Vec::new();
    for (command, spec, other) in &specs {
        let with = |spec: &str, extra: &[&str]| {
            let mut args = strings(&command[..1]);
            args.push(spec.to_string());
            args.extend(strings(&command[1..]));
            args.extend(strings(extra));
            args
        };
        let shard = |spec: &str, i: usize| -> serde_json::Value {
            let o = run(&with(spec, &["--shard", &format!("{i}/2")]));
            assert_eq!(o.code, Some(0), "{command:?} shard {i}/2: {}", o.stderr);
            serde_json::from_str(&o.stdout).unwrap()
        };
        let whole = run(&with(spec, &["--json"]));
        assert_eq!(whole.code, Some(0), "{command:?}: {}", whole.stderr);
        let parts = [shard(spec, 0), shard(spec, 1)];
        let merge = |docs: &[serde_json::Value]| {
            let mut args = strings(&["merge", "--json"]);
            for (i, d) in docs.iter().enumerate() {
                let file = dir.path().join(format!("{}-part{i}.json", command[0]));
                std::fs::write(&file, serde_json::to_string(d).unwrap()).unwrap();
                args.push(file.display().to_string());
            }
            run(&args)
        };
        let honest = merge(&parts);
        if honest.code != Some(0) || honest.stdout != whole.stdout {
            failures.push(format!("{}: the honest merge is not the whole run: {}", command[0], honest.stderr));
        }
        // Each edit of parts 0 and 1 (a closure over both documents), by name.
        type Edit = Box<dyn Fn(&mut [serde_json::Value; 2])>;
        let set_count = |n: u64| -> Edit {
            Box::new(move |p| {
                for d in p.iter_mut() {
                    let s = shard_part(d);
                    let place = if s.get("shard").is_some() { &mut s["shard"] } else { s };
                    place["count"] = json!(n);
                }
            })
        };
        let huge: u64 = if command[0] == "analyze" { 1_000_000_000_000 } else { 1_000_000_000_000_000 };
        let mut edits: Vec<(&str, Edit)> = vec![
            ("count 0", set_count(0)),
            ("count 1e12 / 1e15", set_count(huge)),
            (
                "index past the count",
                Box::new(|p| {
                    let s = shard_part(&mut p[1]);
                    let place = if s.get("shard").is_some() { &mut s["shard"] } else { s };
                    place["index"] = json!(5);
                }),
            ),
            ("another format", Box::new(|p| p[0]["format"] = json!(99))),
            (
                "a stripped digest",
                Box::new(|p| {
                    for d in p.iter_mut() {
                        d.as_object_mut().unwrap().remove("part_digest");
                    }
                }),
            ),
        ];
        let other_part = shard(other, 1);
        edits.push(("a part of another spec", Box::new(move |p| p[1] = other_part.clone())));
        if command[0] == "analyze" {
            edits.push((
                "an added base",
                Box::new(|p| shard_part(&mut p[1])["steps"][1]["base"] = json!(vec![[0.1, 0.1, 0.0]; 3])),
            ));
            for i in 0..2 {
                let name = if i == 0 { "healthy edited in shard 0" } else { "healthy edited in shard 1" };
                edits.push((name, Box::new(move |p| shard_part(&mut p[i])["steps"][1]["healthy"] = json!(0.5))));
            }
            edits.push((
                "scaled chunks",
                Box::new(|p| {
                    for d in p.iter_mut() {
                        for step in shard_part(d)["steps"].as_array_mut().unwrap() {
                            for chunk in step["chunks"].as_array_mut().unwrap() {
                                for term in chunk.as_array_mut().unwrap() {
                                    for v in term.as_array_mut().unwrap() {
                                        *v = json!(v.as_f64().unwrap() * 5.0);
                                    }
                                }
                            }
                        }
                    }
                }),
            ));
        } else {
            let both = |f: fn(&mut serde_json::Value)| -> Edit {
                Box::new(move |p| {
                    for d in p.iter_mut() {
                        f(d)
                    }
                })
            };
            edits.push((
                "the part's threshold edited in both",
                both(|d| {
                    let t = shard_part(d)["threshold"].as_f64().unwrap();
                    shard_part(d)["threshold"] = json!(t * 1.01);
                }),
            ));
            edits.push((
                "the spec's threshold edited in both",
                both(|d| {
                    let t = d["spec"]["decision"]["threshold"].as_f64().unwrap();
                    d["spec"]["decision"]["threshold"] = json!(t * 1.01);
                }),
            ));
            edits
                .push(("the sample count edited in both", both(|d| shard_part(d)["options"]["samples"] = json!(3000))));
            edits.push((
                "edited sums",
                Box::new(|p| shard_part(&mut p[0])["estimators"][0]["sums"][0]["sum"] = json!(-1.0)),
            ));
        }
        for (name, edit) in &edits {
            let mut p = parts.clone();
            edit(&mut p);
            let o = merge(&p);
            if o.code != Some(2) || judge(&o, true).is_some() {
                failures.push(format!("{} {name}: exit {:?}, {:?}", command[0], o.code, o.stderr));
            }
        }
        for (name, docs) in [
            ("a part given twice", vec![parts[0].clone(), parts[0].clone()]),
            ("a part missing", vec![parts[1].clone()]),
        ] {
            let o = merge(&docs);
            if o.code != Some(2) || judge(&o, true).is_some() {
                failures.push(format!("{} {name}: exit {:?}, {:?}", command[0], o.code, o.stderr));
            }
        }
    }
    for f in &failures {
        eprintln!("  {f}");
    }
    assert!(failures.is_empty(), "{} tampered merges were not refused (listed above)", failures.len());
}
