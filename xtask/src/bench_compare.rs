//! `cargo xtask bench-compare [--python]`: fdcert and its peers timed on the
//! same inputs in the same run, written to docs/performance.md.
//!
//! The Rust side is timed here (median of five batches, each at least 0.2 s);
//! the numpy/scipy side by xtask/peers.py on inputs this command writes.
//! With `--python` a virtual environment under target/bench-venv gets numpy
//! and scipy; without it the `python3` on PATH is used if it has them, and
//! the peer columns say so when it does not.  Timings are not tests: CI only
//! compiles this.

use fdcert::examples::pitot::PAPER;
use fdcert::faultchain::{Algorithm, AnalysisOptions, Precision, Threshold, analyze};
use fdcert::gauss;
use fdcert::linsys::{dlyap, kalman_steady_state};
use fdcert_benches::{spread, stable_system};
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

/// Seconds per call of `f`: the median of five batches, each repeated until
/// it lasts at least 0.2 s.
fn seconds_per_call<T>(mut f: impl FnMut() -> T) -> f64 {
    let start = Instant::now();
    black_box(f());
    let once = start.elapsed().as_secs_f64().max(1e-9);
    let reps = ((0.2 / once).ceil() as usize).max(1);
    let mut batches: Vec<f64> = (0..5)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..reps {
                black_box(f());
            }
            t.elapsed().as_secs_f64() / reps as f64
        })
        .collect();
    batches.sort_by(f64::total_cmp);
    batches[2]
}

/// One comparison row: what, fdcert's time, and the peers' times (by name).
struct Row {
    what: String,
    fdcert: f64,
    peers: Vec<(&'static str, Option<f64>)>,
}

const PITOT_STEPS: [usize; 2] = [2000, 4800];
const KERNEL_N: usize = 1_000_000;
const ORDERS: [usize; 3] = [4, 16, 64];
/// Bivariate cases per call batch (h, k in [4, 12]; box t in [5, 9], ρ in [0.9, 0.999]).
const BIVARIATE_N: usize = 200;

fn pitot_rows(rows: &mut Vec<Row>, peers: &Value) -> Result<(), String> {
    let model = PAPER.model(24_000).map_err(|e| e.to_string())?;
    let det = model.detector();
    let comps = PAPER.components().map_err(|e| e.to_string())?;
    let ths = [Threshold::Constant(2.0), Threshold::Constant(3.5), Threshold::Constant(5.0)];
    let o = AnalysisOptions { algorithm: Algorithm::Superposition, precision: Precision::Exact, progress: None };
    for k in PITOT_STEPS {
        let t = seconds_per_call(|| analyze(&det, &comps, &ths, &[k], &o).expect("the pitot example analyses"));
        let terms = ((k + 1) * (k + 1) - 1) as f64 * ths.len() as f64;
        rows.push(Row {
            what: format!("pitot, one exact step at k = {k} (ℓ = 2, 3 thresholds; {:.0} M terms/s)", terms / t / 1e6),
            fdcert: t,
            peers: vec![("numpy/scipy", peers[format!("pitot_{k}")].as_f64())],
        });
    }
    Ok(())
}

fn kernel_rows(rows: &mut Vec<Row>, peers: &Value) {
    let (eps, sd) = (3.5, 0.6);
    let means = spread(KERNEL_N, -1.0, 1.0);
    let mut out = vec![0.0; KERNEL_N];
    let k = std::f64::consts::FRAC_1_SQRT_2 / sd;
    rows.push(Row {
        what: format!("P(\\|N(m, σ²)\\| > ε), 1e6 means in [-1, 1] (both tails), ε = {eps}, σ = {sd}"),
        fdcert: seconds_per_call(|| gauss::prob_outside_batch(eps, &means, sd, &mut out)),
        peers: vec![
            (
                "libm erfc ×2",
                Some(seconds_per_call(|| {
                    for (o, &m) in out.iter_mut().zip(&means) {
                        *o = 0.5 * (libm::erfc((eps - m) * k) + libm::erfc((eps + m) * k));
                    }
                })),
            ),
            (
                "statrs erfc ×2",
                Some(seconds_per_call(|| {
                    for (o, &m) in out.iter_mut().zip(&means) {
                        *o = 0.5
                            * (statrs::function::erf::erfc((eps - m) * k) + statrs::function::erf::erfc((eps + m) * k));
                    }
                })),
            ),
            ("scipy erfc ×2", peers["prob_outside"].as_f64()),
        ],
    });
    let xs = spread(KERNEL_N, 0.0, 10.0);
    rows.push(Row {
        what: "erfc(x), 1e6 x in [0, 10]".into(),
        fdcert: seconds_per_call(|| xs.iter().map(|&x| gauss::erfc(x)).sum::<f64>()),
        peers: vec![
            ("libm", Some(seconds_per_call(|| xs.iter().map(|&x| libm::erfc(x)).sum::<f64>()))),
            ("statrs", Some(seconds_per_call(|| xs.iter().map(|&x| statrs::function::erf::erfc(x)).sum::<f64>()))),
            ("scipy", peers["erfc"].as_f64()),
        ],
    });
}

/// The bivariate cases, shared with peers.py through the inputs file.
fn bivariate_inputs() -> (Vec<[f64; 3]>, Vec<[f64; 2]>) {
    let (h, rho) = (spread(BIVARIATE_N, 4.0, 12.0), spread(BIVARIATE_N, -0.95, 0.99));
    let tails = (0..BIVARIATE_N).map(|i| [h[i], h[(i * 7) % BIVARIATE_N], rho[i]]).collect();
    let (t, r) = (spread(BIVARIATE_N, 5.0, 9.0), spread(BIVARIATE_N, 0.9, 0.999));
    let boxes = (0..BIVARIATE_N).map(|i| [t[i], r[(i * 13) % BIVARIATE_N]]).collect();
    (tails, boxes)
}

fn bivariate_rows(rows: &mut Vec<Row>, peers: &Value) {
    let (tails, boxes) = bivariate_inputs();
    let per = BIVARIATE_N as f64;
    rows.push(Row {
        what: "bvn_upper, h, k in [4, 12] (per call)".into(),
        fdcert: seconds_per_call(|| tails.iter().map(|c| gauss::bvn_upper(c[0], c[1], c[2])).sum::<f64>()) / per,
        peers: vec![("scipy multivariate_normal.cdf", peers["bvn_upper"].as_f64())],
    });
    rows.push(Row {
        what: "box_escape, t in [5, 9], ρ in [0.9, 0.999] (per call)".into(),
        fdcert: seconds_per_call(|| boxes.iter().map(|c| gauss::box_escape(c[0], c[1])).sum::<f64>()) / per,
        peers: vec![("scipy multivariate_normal.cdf", peers["box_escape"].as_f64())],
    });
}

fn linsys_rows(rows: &mut Vec<Row>, peers: &Value) -> Result<(), String> {
    for n in ORDERS {
        let (a, _b, c, q) = stable_system(n);
        let r = fdcert::linsys::faer::Mat::<f64>::identity(2, 2);
        dlyap(a.as_ref(), q.as_ref()).map_err(|e| e.to_string())?;
        rows.push(Row {
            what: format!("dlyap, n = {n}"),
            fdcert: seconds_per_call(|| dlyap(a.as_ref(), q.as_ref())),
            peers: vec![("scipy solve_discrete_lyapunov", peers[format!("dlyap_{n}")].as_f64())],
        });
        rows.push(Row {
            what: format!("kalman_steady_state, n = {n}"),
            fdcert: seconds_per_call(|| kalman_steady_state(a.as_ref(), c.as_ref(), q.as_ref(), r.as_ref())),
            peers: vec![("scipy solve_discrete_are", peers[format!("kalman_{n}")].as_f64())],
        });
    }
    Ok(())
}

/// The inputs peers.py times, in the same values as the Rust side.
fn inputs() -> Value {
    let (tails, boxes) = bivariate_inputs();
    let systems: Vec<Value> = ORDERS
        .iter()
        .map(|&n| {
            let (a, _b, c, q) = stable_system(n);
            let rows = |m: &fdcert::linsys::faer::Mat<f64>| -> Vec<Vec<f64>> {
                (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
            };
            json!({"n": n, "a": rows(&a), "c": rows(&c), "q": rows(&q)})
        })
        .collect();
    json!({
        "pitot_steps": PITOT_STEPS,
        "kernel": {"n": KERNEL_N, "eps": 3.5, "sd": 0.6, "means": spread(KERNEL_N, -1.0, 1.0), "xs": spread(KERNEL_N, 0.0, 10.0)},
        "bvn_tails": tails,
        "boxes": boxes,
        "systems": systems,
    })
}

/// The Python to run: the venv's (made on request) or python3 if it has numpy and scipy.
fn python(root: &Path, make_venv: bool) -> Result<PathBuf, String> {
    let venv = root.join("target").join("bench-venv");
    let venv_python = venv.join("bin").join("python");
    if make_venv && !venv_python.exists() {
        eprintln!("bench-compare: creating {} with numpy and scipy", venv.display());
        let ok =
            Command::new("python3").arg("-m").arg("venv").arg(&venv).status().map_err(|e| e.to_string())?.success()
                && Command::new(&venv_python)
                    .args(["-m", "pip", "install", "--quiet", "numpy", "scipy"])
                    .status()
                    .map_err(|e| e.to_string())?
                    .success();
        if !ok {
            return Err("could not create the virtual environment".into());
        }
    }
    let candidate = if venv_python.exists() { venv_python } else { PathBuf::from("python3") };
    let has = Command::new(&candidate).args(["-c", "import numpy, scipy"]).output().is_ok_and(|o| o.status.success());
    if has {
        Ok(candidate)
    } else {
        Err("numpy/scipy not found (run with --python to install them under target/)".into())
    }
}

fn run_peers(root: &Path, make_venv: bool) -> Result<Value, String> {
    let py = python(root, make_venv)?;
    let dir = root.join("target").join("bench-compare");
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let input = dir.join("inputs.json");
    std::fs::write(&input, inputs().to_string()).map_err(|e| e.to_string())?;
    eprintln!("bench-compare: timing numpy/scipy ({})", py.display());
    let out =
        Command::new(&py).arg(root.join("xtask").join("peers.py")).arg(&input).output().map_err(|e| e.to_string())?;
    if !out.status.success() {
        return Err(format!("peers.py failed: {}", String::from_utf8_lossy(&out.stderr)));
    }
    serde_json::from_slice(&out.stdout).map_err(|e| format!("peers.py output: {e}"))
}

fn human(seconds: f64) -> String {
    match seconds {
        s if s >= 1.0 => format!("{s:.2} s"),
        s if s >= 1e-3 => format!("{:.2} ms", s * 1e3),
        s if s >= 1e-6 => format!("{:.2} µs", s * 1e6),
        s => format!("{:.0} ns", s * 1e9),
    }
}

fn processor() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = info
        .lines()
        .find_map(|l| l.strip_prefix("model name"))
        .map(|l| l.trim_start_matches([' ', '\t', ':']).to_string());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("{} ({cores} threads available)", model.unwrap_or_else(|| std::env::consts::ARCH.to_string()))
}

/// The markers around the generated part of docs/performance.md.
const BEGIN: &str = "<!-- written by cargo xtask bench-compare: begin -->";
const END: &str = "<!-- written by cargo xtask bench-compare: end -->";

fn document(rows: &[Row], peer_note: &str) -> String {
    let mut d = String::new();
    let _ = writeln!(d, "## Against peers, one run\n");
    let _ = writeln!(
        d,
        "Written by `cargo xtask bench-compare --python` (release build; the Rust side timed in-process, \
         numpy/scipy by `xtask/peers.py` on the same inputs, in the same run). Each time is the median of five \
         batches of at least 0.2 s. Ratios above 1 mean fdcert is faster. Timings depend on the machine and its \
         load; the criterion benchmarks (`cargo bench -p fdcert-benches`) give confidence intervals.\n"
    );
    let _ = writeln!(d, "Machine: {}. {peer_note}\n", processor());
    let _ = writeln!(d, "| computation | fdcert | peer | peer time | ratio |");
    let _ = writeln!(d, "|---|---|---|---|---|");
    for r in rows {
        for (i, (name, t)) in r.peers.iter().enumerate() {
            let what = if i == 0 { r.what.as_str() } else { "" };
            let ours = if i == 0 { human(r.fdcert) } else { String::new() };
            let (peer, ratio) = match t {
                Some(t) => (human(*t), format!("{:.1}×", t / r.fdcert)),
                None => ("not measured".into(), "—".into()),
            };
            let _ = writeln!(d, "| {what} | {ours} | {name} | {peer} | {ratio} |");
        }
    }
    d
}

/// Runs the comparison; `args` are the flags after `bench-compare`.
pub fn main(root: &Path, args: &[String]) -> ExitCode {
    let make_venv = match args {
        [] => false,
        [f] if f == "--python" => true,
        _ => {
            eprintln!("usage: cargo xtask bench-compare [--python]");
            return ExitCode::from(2);
        }
    };
    let (peers, note) = match run_peers(root, make_venv) {
        Ok(p) => {
            let versions = p["versions"].as_str().unwrap_or("").to_string();
            (p, format!("Peers: {versions}."))
        }
        Err(e) => {
            eprintln!("bench-compare: {e}; Python peers not measured");
            (Value::Null, format!("Python peers not measured: {e}."))
        }
    };
    eprintln!("bench-compare: timing fdcert");
    let mut rows = Vec::new();
    if let Err(e) = pitot_rows(&mut rows, &peers).and_then(|()| {
        kernel_rows(&mut rows, &peers);
        bivariate_rows(&mut rows, &peers);
        linsys_rows(&mut rows, &peers)
    }) {
        eprintln!("bench-compare: {e}");
        return ExitCode::FAILURE;
    }
    let path = root.join("docs").join("performance.md");
    let table = document(&rows, &note);
    // Only the generated part is replaced; the rest of the page is written by hand.
    let page = match std::fs::read_to_string(&path) {
        Ok(old) => match (old.find(BEGIN), old.find(END)) {
            (Some(b), Some(e)) if b < e => format!("{}{BEGIN}\n{table}{}", &old[..b], &old[e..]),
            _ => format!("{old}\n{BEGIN}\n{table}{END}\n"),
        },
        Err(_) => format!("# Performance\n\n{BEGIN}\n{table}{END}\n"),
    };
    match std::fs::write(&path, page) {
        Ok(()) => {
            eprintln!("bench-compare: wrote {}", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("bench-compare: {}: {e}", path.display());
            ExitCode::FAILURE
        }
    }
}
