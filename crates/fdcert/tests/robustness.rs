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
    /// Wall-clock time of the case.
    seconds: f64,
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
    let seconds = start.elapsed().as_secs_f64();
    Outcome {
        code: status.code(),
        stdout: out_reader.join().unwrap(),
        stderr: err_reader.join().unwrap(),
        timed_out,
        seconds,
    }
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
    run_all_with(cases, |_, _| None)
}

/// Runs cases on every core; returns, sorted, those that `judge` or `also`
/// (the case's own expectation) finds wrong.
fn run_all_with(
    cases: Vec<(String, Vec<String>)>,
    also: impl Fn(&str, &Outcome) -> Option<String> + Sync,
) -> Vec<String> {
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::new());
    let times = Mutex::new(Vec::new());
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some((name, args)) = cases.get(i) else { break };
                    let o = run(args);
                    times.lock().unwrap().push((o.seconds, name));
                    if let Some(why) = judge(&o, args.iter().any(|a| a == "--json")).or_else(|| also(name, &o)) {
                        failures.lock().unwrap().push(format!("{name}: {why}"));
                    }
                }
            });
        }
    });
    // The slowest cases, so that the suite's time (most of CI's test step) shows where it goes.
    let mut t = times.into_inner().unwrap();
    t.sort_by(|a, b| b.0.total_cmp(&a.0));
    let total: f64 = t.iter().map(|c| c.0).sum();
    eprintln!("robustness: {} cases, {total:.0} s of processes; slowest:", t.len());
    for (seconds, name) in t.iter().take(12) {
        eprintln!("  {seconds:6.2} s  {name}");
    }
    let mut bases: Vec<(String, f64, usize)> = Vec::new();
    for (seconds, name) in &t {
        let base = name.split(['.', ' ']).next().unwrap_or(name);
        match bases.iter_mut().find(|b| b.0 == base) {
            Some(b) => (b.1, b.2) = (b.1 + seconds, b.2 + 1),
            None => bases.push((base.to_string(), *seconds, 1)),
        }
    }
    bases.sort_by(|a, b| b.1.total_cmp(&a.1));
    for (base, seconds, count) in bases.iter().take(8) {
        eprintln!("  {seconds:6.0} s in {count} cases of {base}");
    }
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

/// The documented maxima of count keys, by their last key: a value one above must be refused.
const DOCUMENTED_MAXIMA: [(&str, u64); 9] = [
    ("grid_points", 100_000),
    ("n0", 100_000),
    ("window", 1_000),
    ("persistence", 1_000),
    ("activity_window", 20),
    ("wssr_window", 100_000),
    ("size", 1_000_000),
    ("max_order", 20),
    ("inspection_interval_flights", 10_000_000),
];

/// Every path to a non-negative integer of a JSON document (in tables and lists).
fn count_paths(v: &serde_json::Value, prefix: &mut Vec<Key>, out: &mut Vec<Vec<Key>>) {
    match v {
        serde_json::Value::Number(n) if n.as_u64().is_some() => out.push(prefix.clone()),
        serde_json::Value::Object(m) => {
            for (k, child) in m {
                prefix.push(Key::Name(k.clone()));
                count_paths(child, prefix, out);
                prefix.pop();
            }
        }
        serde_json::Value::Array(a) => {
            for (i, child) in a.iter().enumerate().take(3) {
                prefix.push(Key::Index(i));
                count_paths(child, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

fn json_mut<'v>(v: &'v mut serde_json::Value, path: &[Key]) -> &'v mut serde_json::Value {
    path.iter().fold(v, |v, k| match k {
        Key::Name(n) => &mut v[n.as_str()],
        Key::Index(i) => &mut v[*i],
    })
}

/// A certify spec of `n` states: r = mean of n AR(1) states driven by one noise input, plus the fault.
fn certify_states(n: usize) -> serde_json::Value {
    let mut spec = serde_json::to_value(example("certify_iid.toml")).unwrap();
    let a: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| if i == j { 0.5 } else { 0.0 }).collect()).collect();
    spec["residual"] = serde_json::json!({
        "dt": spec["residual"]["dt"],
        "a": a,
        "b": vec![[1.0, 0.0]; n],
        "c": [vec![1.0 / n as f64; n]],
        "d": [[1.0, 1.0]],
    });
    spec["timing"]["hours"] = serde_json::json!(0.01);
    spec
}

/// Category "u64 counts": every count-like key of the example specs (horizons, windows, lookbacks,
/// known lists, grid points, ensemble sizes, frames, orders, seeds: every non-negative integer, alone
/// or in a list) set to 2^64 − 1, 1e9, 1e12 and one above its documented maximum, written as JSON
/// (TOML integers end at 2^63 − 1); and the counts without a key of their own: a million thresholds,
/// a 100000-point Δ grid over 36 frames, thousands of states.  Under `--max-work 2e9` each must
/// finish or be refused in one line within the time and memory limits, as the rest of the suite.
#[test]
fn u64_counts() {
    let dir = tempfile::tempdir().unwrap();
    let mut cases: Vec<(String, Vec<String>)> = Vec::new();
    let mut add = |name: String, command: &[&str], spec: &serde_json::Value| {
        let file = dir.path().join(format!("case-{}.json", cases.len()));
        std::fs::write(&file, serde_json::to_string(spec).unwrap()).unwrap();
        let args = command.iter().map(|s| s.to_string()).chain([file.display().to_string(), "--json".into()]);
        cases.push((name, args.collect()));
    };
    // An analyze model of kind "lti", whose known inputs are a [start, end) range of columns.
    let lti: Value = toml::from_str(
        "horizon = 60\nevery = 10\nthresholds = [0.5]\n\
         [model]\nkind = \"lti\"\nknown = [0, 1]\nnoise = [1, 2]\nfault = [2, 3]\nx0 = [0.0]\nknown_input = [0.5]\n\
         [model.system]\na = [[0.9]]\nb = [[0.0, 0.3, 0.1]]\nc = [[1.0]]\nd = [[0.0, 0.2, 1.0]]\ndt = 0.01\n\
         [[components]]\nname = \"sensor\"\nq = 1e-3\nbias = [3.5]\n",
    )
    .unwrap();
    // The optional count keys the examples leave at their defaults, given, so that they are mutated too.
    let defaults: [(&str, &[&str], u64); 4] = [
        ("f100_kf", &["wssr_window"], 3),
        ("f100_simulate", &["logic", "sprt_lookback"], 0),
        ("certify_iid", &["decision", "persistence"], 1),
        ("certify_ar1", &["decision", "window"], 1),
    ];
    for (name, command, base) in bases().into_iter().chain([("lti", vec!["analyze"], lti)]) {
        let mut base = serde_json::to_value(&base).unwrap();
        for (_, keys, value) in defaults.iter().filter(|(n, _, _)| *n == name) {
            let (last, tables) = keys.split_last().unwrap();
            let table = tables.iter().fold(&mut base, |v, k| &mut v[*k]);
            table[*last] = serde_json::json!(value);
        }
        let mut all = Vec::new();
        count_paths(&base, &mut Vec::new(), &mut all);
        for path in all {
            let last = match path.iter().rev().find_map(|k| if let Key::Name(n) = k { Some(n.as_str()) } else { None })
            {
                Some(n) => n,
                None => continue,
            };
            let above = DOCUMENTED_MAXIMA.iter().find(|(k, _)| *k == last).map(|&(_, max)| max + 1);
            for value in [u64::MAX, 1_000_000_000, 1_000_000_000_000].into_iter().chain(above) {
                let mut spec = base.clone();
                *json_mut(&mut spec, &path) = serde_json::json!(value);
                add(format!("{name}{} = {value}", describe(&path)), &command, &spec);
            }
        }
    }
    // The counts no key holds.
    // A million thresholds at two steps: little work, some 7 GB of output document (an abort before).
    // Its memory limit is stated below the suite's address-space limit, which counts more than the heap.
    let mut pitot = serde_json::to_value(example("pitot.toml")).unwrap();
    pitot["horizon"] = serde_json::json!(10);
    pitot["every"] = serde_json::json!(10);
    pitot["thresholds"] = serde_json::json!(vec![2.0; 1_000_000]);
    add("pitot with a million thresholds".into(), &["analyze", "--max-memory-gib", "4"], &pitot);
    let mut grid = serde_json::to_value(example("certify_aileron_duplex.toml")).unwrap();
    grid["analysis"]["grid_points"] = serde_json::json!(100_000);
    grid["timing"]["hours"] = serde_json::json!(0.01);
    add("certify_aileron with 100000 grid points".into(), &["certify"], &grid);
    add("certify with 3000 states".into(), &["certify"], &certify_states(3000));
    let total = cases.len();
    let start = Instant::now();
    let failures = run_all(cases);
    eprintln!("u64 counts: {total} cases in {:.0} s, {} failures", start.elapsed().as_secs_f64(), failures.len());
    for f in &failures {
        eprintln!("  {f}");
    }
    assert!(failures.is_empty(), "{} of {total} cases failed (listed above)", failures.len());
}

fn strings(args: &[&str]) -> Vec<String> {
    args.iter().map(|s| s.to_string()).collect()
}

/// Runs the cases on every core and fails listing each one that `judge` or
/// `also` (the case's own expectation) finds wrong.
fn assert_answered(cases: Vec<(String, Vec<String>)>, also: impl Fn(&str, &Outcome) -> Option<String> + Sync) {
    let total = cases.len();
    let failures = run_all_with(cases, also);
    assert!(failures.is_empty(), "{} of {total} cases failed:\n  {}", failures.len(), failures.join("\n  "));
}

/// Exit 2 (the input is refused, not answered).
fn refused(o: &Outcome) -> Option<String> {
    (o.code != Some(2)).then(|| format!("exit {:?}, not a refusal: {}", o.code, o.stderr.trim()))
}

/// Every command that reads a file argument, the file last.
const FILE_COMMANDS: [&[&str]; 9] = [
    &["analyze"],
    &["certify"],
    &["false-alarm", "worst-case"],
    &["parity", "design"],
    &["parity", "evaluate"],
    &["kf", "evaluate"],
    &["simulate"],
    &["import", "--for", "certify", "--fault", "1"],
    &["merge"],
];

/// File system: a spec (or part) that is a directory, a FIFO with no writer
/// (which would block in open), missing, or named with a newline is refused
/// in one line by every command that reads one; `--out` replaces a symbolic
/// link it finds instead of writing through it, and refuses a folder that
/// is a file.  (An unreadable file is not tried: the suite may run as root.)
#[test]
fn file_system_inputs_get_an_answer() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo.toml");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let newline = dir.path().join("two\nlines.toml");
    std::fs::write(&newline, "bogus = 1\n").unwrap();
    let missing = dir.path().join("missing.toml");
    let mut cases = Vec::new();
    for (what, file) in [("a directory", dir.path()), ("a FIFO", &fifo), ("missing", &missing), ("a newline", &newline)]
    {
        for command in FILE_COMMANDS {
            let mut args = strings(command);
            args.push(file.display().to_string());
            if command[0] != "import" {
                args.push("--json".into());
            }
            cases.push((format!("{} on {what}", command.join(" ")), args));
        }
    }
    // --out: every file a command writes already there as a link to a file outside the folder, or the folder a file.
    let specs = dir.path().join("specs");
    std::fs::create_dir(&specs).unwrap();
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, "not fdcert's").unwrap();
    let a_file = dir.path().join("a_file");
    std::fs::write(&a_file, "").unwrap();
    let wanted = ["pitot", "aileron", "parity_user_model", "f100_kf", "f100_simulate", "certify_iid"];
    let mut writers: Vec<(String, Vec<String>)> = vec![("duplex".into(), strings(&["duplex"]))];
    for (name, command, spec) in bases().into_iter().filter(|b| wanted.contains(&b.0)) {
        let file = specs.join(format!("{name}.toml"));
        std::fs::write(&file, toml::to_string(&spec).unwrap()).unwrap();
        let mut args = strings(&command);
        args.push(file.display().to_string());
        writers.push((name.to_string(), args));
    }
    for (i, (name, args)) in writers.iter().enumerate() {
        let fresh = dir.path().join(format!("fresh{i}"));
        let with_out = |out: &Path| -> Vec<String> {
            args.iter().cloned().chain(["--out".into(), out.display().to_string()]).collect()
        };
        let o = run(&with_out(&fresh));
        assert_eq!(o.code, Some(0), "{name} --out: {}", o.stderr);
        let linked = dir.path().join(format!("linked{i}"));
        assert!(!walk(&fresh).is_empty(), "{name} --out wrote nothing");
        for entry in walk(&fresh) {
            let link = linked.join(entry.strip_prefix(&fresh).unwrap());
            std::fs::create_dir_all(link.parent().unwrap()).unwrap();
            std::os::unix::fs::symlink(&victim, &link).unwrap();
        }
        let o = run(&with_out(&linked));
        assert_eq!(o.code, Some(0), "{name} --out over links: {}", o.stderr);
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "not fdcert's", "{name} --out wrote through a link");
        for entry in walk(&linked) {
            assert!(std::fs::symlink_metadata(&entry).unwrap().is_file(), "{name}: {} is not a file", entry.display());
        }
        cases.push((format!("{name} --out a file"), with_out(&a_file)));
    }
    let tree = dir.path().join("tree.xml");
    std::os::unix::fs::symlink(&victim, &tree).unwrap();
    let o = run(&strings(&[
        "certify",
        &specs.join("certify_iid.toml").display().to_string(),
        "--open-psa",
        &tree.display().to_string(),
    ]));
    assert_eq!(o.code, Some(0), "--open-psa over a link: {}", o.stderr);
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "not fdcert's", "--open-psa wrote through a link");
    assert_answered(cases, |_, o| refused(o));
}

/// The files under a folder, recursively.
fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() { files.extend(walk(&path)) } else { files.push(path) }
    }
    files
}

/// The first path (in `paths` order) to a value of this kind.
fn first_path(spec: &Value, kind: fn(&Value) -> bool) -> Option<Vec<Key>> {
    let mut all = Vec::new();
    paths(spec, &mut Vec::new(), &mut all);
    all.into_iter().find(|p| kind(get_mut(&mut spec.clone(), p)))
}

/// Structural TOML: a table where an array belongs, an array of tables where
/// a table belongs, a duplicated key, a 300 kB line (as TOML and as JSON),
/// arrays nested 100 000 deep, an unknown top-level table, an empty file and
/// invalid UTF-8, in the spec of every command: each is refused in one line
/// of at most 1000 characters (quoted input is cut).
#[test]
fn structural_toml_gets_one_short_line() {
    let dir = tempfile::tempdir().unwrap();
    let mut bases = bases();
    let import =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/fditools_filter.json"));
    let import: serde_json::Value = serde_json::from_str(&import.unwrap()).unwrap();
    bases.push(("import", vec!["import", "--for", "certify", "--fault", "1"], toml::Value::try_from(import).unwrap()));
    let mut cases = Vec::new();
    for (name, command, base) in bases {
        let text = toml::to_string(&base).unwrap();
        let mut variants: Vec<(&str, &str, Vec<u8>)> = Vec::new();
        let edited = |kind: fn(&Value) -> bool, to: &dyn Fn(&Value) -> Value| {
            first_path(&base, kind).map(|p| {
                let mut spec = base.clone();
                let at = get_mut(&mut spec, &p);
                *at = to(at);
                toml::to_string(&spec).unwrap().into_bytes()
            })
        };
        let mut table = toml::value::Table::new();
        table.insert("a".into(), Value::Integer(1));
        if let Some(t) = edited(Value::is_array, &|_| Value::Table(table.clone())) {
            variants.push(("a table for an array", "toml", t));
        }
        if let Some(t) = edited(Value::is_table, &|v| Value::Array(vec![v.clone(), v.clone()])) {
            variants.push(("an array of tables for a table", "toml", t));
        }
        let long = "x".repeat(300_000);
        if let Some(t) = edited(|v| v.is_float() || v.is_integer(), &|_| Value::String(long.clone())) {
            variants.push(("a 300 kB string for a number", "toml", t));
        }
        let first_key = text.lines().position(|l| l.contains(" = ")).unwrap();
        let mut lines: Vec<&str> = text.lines().collect();
        lines.insert(first_key, lines[first_key]);
        variants.push(("a duplicated key", "toml", lines.join("\n").into_bytes()));
        let numbers = vec!["1.0"; 60_000].join(", ");
        variants.push(("a 300 kB line", "toml", format!("long = [{numbers}, \"x\"]\n{text}").into_bytes()));
        let mut json: serde_json::Value = serde_json::to_value(&base).unwrap();
        if let Some(p) = first_path(&base, |v| v.is_float() || v.is_integer()) {
            let mut at = &mut json;
            for k in &p {
                at = match k {
                    Key::Name(n) => &mut at[n.as_str()],
                    Key::Index(i) => &mut at[*i],
                };
            }
            *at = serde_json::Value::String(long.clone());
            variants.push(("a 300 kB string for a number", "json", serde_json::to_vec(&json).unwrap()));
        }
        let deep = format!("{}1{}", "[".repeat(100_000), "]".repeat(100_000));
        variants.push(("arrays nested 100 000 deep", "toml", format!("deep = {deep}\n{text}").into_bytes()));
        variants.push(("arrays nested 100 000 deep", "json", format!("{{\"deep\": {deep}}}").into_bytes()));
        variants.push(("an unknown top-level table", "toml", format!("{text}\n[bogus]\nx = 1\n").into_bytes()));
        variants.push(("an empty file", "toml", Vec::new()));
        let mut invalid = text.clone().into_bytes();
        invalid.splice(0..0, [b'#', 0xff, 0xfe, b'\n']);
        variants.push(("invalid UTF-8", "toml", invalid));
        for (i, (what, ext, bytes)) in variants.into_iter().enumerate() {
            let file = dir.path().join(format!("{name}-{i}.{ext}"));
            std::fs::write(&file, bytes).unwrap();
            let mut args = strings(&command);
            args.push(file.display().to_string());
            if name != "import" {
                args.push("--json".into());
            }
            cases.push((format!("{name}: {what} ({ext})"), args));
        }
    }
    assert_answered(cases, |_, o| {
        refused(o).or_else(|| (o.stderr.len() > 1000).then(|| format!("a message of {} bytes", o.stderr.len())))
    });
}

/// A flag, after the flags it needs.
type Flag<'a> = (&'a [&'a str], &'a str);

/// Flags: a negative value of every numeric flag reaches its value parser
/// (refused naming the flag, never "unexpected argument"; a flag that takes
/// negative numbers answers); a command group without its subcommand prints
/// one line naming them; a flag that only applies with another is refused
/// alone; the work and memory limits bind every command alike.
#[test]
fn flags_get_an_answer_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let spec = |name: &str| {
        let (_, _, base) = bases().into_iter().find(|b| b.0 == name).unwrap();
        let file = dir.path().join(format!("{name}.toml"));
        std::fs::write(&file, toml::to_string(&base).unwrap()).unwrap();
        file.display().to_string()
    };
    let (pitot, aileron, certify, design) = (spec("pitot"), spec("aileron"), spec("certify_iid"), spec("f100_design"));
    let (kf, simulate) = (spec("f100_kf"), spec("f100_simulate"));
    let import =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/fditools_filter.json").display().to_string();
    let bounds = ["--beta0", "1", "--beta1", "0.5", "--threshold", "4", "--frames", "100"];
    // Each command (with what it needs) and its numeric flags, each with the flags it needs.
    let validate: &[&str] = &["--validate", "100"];
    let threshold: &[&str] = &["--threshold", "5"];
    let commands: Vec<(Vec<&str>, Vec<Flag>)> = vec![
        (
            vec!["duplex"],
            [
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
                "--inspection-interval-flights",
                "--validate",
            ]
            .map(|f| (&[][..], f))
            .into_iter()
            .chain([(validate, "--seed"), (threshold, "--intermittent"), (threshold, "--backup-intermittent")])
            .collect(),
        ),
        (
            ["false-alarm", "bounds"].into_iter().chain(bounds).collect(),
            ["--beta0", "--beta1", "--threshold", "--frames", "--beta2"].map(|f| (&[][..], f)).to_vec(),
        ),
        (
            vec!["certify", &certify],
            vec![(&[][..], "--validate"), (validate, "--seed"), (validate, "--validate-rel"), (validate, "--shard")],
        ),
        (
            vec!["analyze", &pitot],
            vec![(&[][..], "--at"), (&[], "--shard"), (&[], "--validate"), (&["--validate", "10"], "--seed")],
        ),
        (
            vec!["false-alarm", "worst-case", &aileron],
            vec![(&[][..], "--grid-points"), (&[], "--envelope-tol"), (&[], "--validate"), (validate, "--seed")],
        ),
        (vec!["parity", "design", &design], vec![]),
        (vec!["parity", "evaluate", &design], vec![]),
        (vec!["kf", "evaluate", &kf], vec![]),
        (vec!["simulate", &simulate], vec![]),
        (vec!["import", &import, "--for", "certify"], vec![(&[][..], "--fault")]),
    ];
    // The flags that take negative numbers.
    let signed = ["--f-over-sigma", "--beta1", "--beta2"];
    let mut cases: Vec<(String, Vec<String>, &str)> = Vec::new();
    for (command, flags) in &commands {
        let title = command.iter().take_while(|a| !a.contains('/')).copied().collect::<Vec<_>>().join(" ");
        let json = command[0] != "import";
        // The limits are flags of every command.
        for &(needs, flag) in flags.iter().chain(&[(&[][..], "--max-work"), (&[], "--max-memory-gib")]) {
            let mut values = vec!["-1", "-0.5", "-1e-300"];
            values.extend(match flag {
                "--at" => &["-2,-1"][..],
                "--shard" => &["-1/2"],
                "--intermittent" | "--backup-intermittent" => &["-0.1,0.5"],
                _ => &[],
            });
            for value in values {
                let mut args = strings(command);
                match args.iter().position(|a| a == flag) {
                    Some(i) => args[i + 1] = value.into(),
                    None => args.extend(needs.iter().map(|s| s.to_string()).chain([flag.into(), value.into()])),
                }
                args.extend(json.then(|| "--json".to_string()));
                let expect = if signed.contains(&flag) { "" } else { flag };
                cases.push((format!("{title} {} {flag} {value}", needs.join(" ")), args, expect));
            }
        }
        // A flag that applies only with another, alone.
        for &(needs, lone) in flags.iter().filter(|f| !f.0.is_empty()) {
            let value = match lone {
                "--shard" => "0/2",
                "--intermittent" | "--backup-intermittent" => "0.05,0.025",
                _ => "5",
            };
            let mut args = strings(command);
            args.extend([lone.to_string(), value.to_string()]);
            cases.push((format!("{title} {lone} alone"), args, needs[0]));
        }
        // Limits that no run fits in.
        for (limit, value) in [("--max-work", "0"), ("--max-memory-gib", "1e-300")] {
            let mut args = strings(command);
            args.extend([limit.to_string(), value.to_string()]);
            cases.push((format!("{title} {limit} {value}"), args, limit));
        }
    }
    let optimize = strings(&["duplex", "--optimize", "--intermittent", "0.05,0.025", "--json"]);
    cases.push(("duplex --optimize --intermittent".into(), optimize, "--threshold"));
    cases.push(("analyze --at 5,3,200".into(), strings(&["analyze", &pitot, "--at", "5,3,200"]), "increasing"));
    for group in [&[][..], &["parity"], &["false-alarm"], &["kf"]] {
        let names = match group.first() {
            None => "certify, analyze, duplex, false-alarm, parity, kf, simulate, import, merge",
            Some(&"parity") => "design, evaluate",
            Some(&"false-alarm") => "bounds, worst-case",
            Some(_) => "evaluate",
        };
        cases.push((format!("fdcert {} without a subcommand", group.join(" ")), strings(group), names));
    }
    let expected: std::collections::HashMap<String, &str> = cases.iter().map(|(n, _, e)| (n.clone(), *e)).collect();
    assert_eq!(expected.len(), cases.len(), "case names are unique");
    let cases = cases.into_iter().map(|(n, a, _)| (n, a)).collect();
    assert_answered(cases, |name, o| {
        let line = o.stderr.trim();
        let needs = expected[name];
        match o.code {
            // A negative value the flag takes (a fault or a covariance), answered.
            Some(0) if needs.is_empty() => None,
            Some(2) if line.contains(needs) && !line.contains("unexpected argument") => None,
            _ => Some(format!("exit {:?}: not a refusal naming {needs:?}: {line}", o.code)),
        }
    });
    let help = run(&strings(&["parity", "--help"]));
    assert!(help.code == Some(0) && help.stdout.lines().count() > 5, "--help stays long: {}", help.stdout);
}

/// No number is printed positionally (1e300 as 301 digits, 1e-300 as 300
/// zeros) in a table or a message: every numeric key of certify's,
/// worst-case's and kf's specs and every numeric flag of duplex set to
/// ±1e300 and 1e-300, without `--json`.
#[test]
fn numbers_are_printed_in_shortest_form() {
    let dir = tempfile::tempdir().unwrap();
    let mut cases = Vec::new();
    for (name, command, base) in bases().into_iter().filter(|b| ["certify_iid", "aileron", "f100_kf"].contains(&b.0)) {
        let mut all = Vec::new();
        paths(&base, &mut Vec::new(), &mut all);
        for path in all.into_iter().filter(|p| get_mut(&mut base.clone(), p).is_float()) {
            for value in [1e300, -1e300, 1e-300] {
                let mut spec = base.clone();
                *get_mut(&mut spec, &path) = Value::Float(value);
                let file = dir.path().join(format!("{name}-{}.toml", cases.len()));
                std::fs::write(&file, toml::to_string(&spec).unwrap()).unwrap();
                let mut args = strings(&command);
                args.push(file.display().to_string());
                cases.push((format!("{name}{} = {value:e}", describe(&path)), args));
            }
        }
    }
    let flags = ["--mtbf-hours", "--rate-hz", "--hours", "--f-over-sigma", "--threshold", "--weibull-beta"];
    for flag in flags {
        for value in ["1e300", "-1e300", "1e-300"] {
            cases.push((format!("duplex {flag} {value}"), strings(&["duplex", flag, value])));
        }
    }
    assert_answered(cases, |_, o| {
        [&o.stdout, &o.stderr].into_iter().find_map(|text| {
            let run = text.split(|c: char| !c.is_ascii_digit()).find(|run| run.len() > 24)?;
            Some(format!("{} digits in a row: {}", run.len(), text.chars().take(300).collect::<String>()))
        })
    });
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
