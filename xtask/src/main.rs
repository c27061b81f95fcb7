//! `cargo xtask reproduce [--check] [ITEM…]`: regenerate every table and
//! figure of the seeds into target/reproduce/ and compare each number with
//! the published one.  Items are named after the paper's numbering
//! (`seed002-fig3`, …); with none named, all run.
//!
//! `cargo xtask bench-compare [--python]`: time fdcert against its peers in
//! one run and write the table of docs/performance.md ([`bench_compare`]).
//!
//! `cargo xtask trace [--check]`: write docs/TRACEABILITY.md, every place in
//! the papers fdcert implements → the public functions → their tests and
//! reproduction items, read from the code ([`trace`]).

mod band;
mod bench_compare;
mod certify;
mod report;
mod seed000;
mod seed001;
mod seed002;
mod seed003;
mod seed003_data;
mod seed003_kf;
mod seed003_sim;
mod trace;

use report::{Report, Verdict};
use std::path::PathBuf;
use std::process::ExitCode;

/// A reproduction item: its name and the function that computes it.
type Item = (&'static str, fn(&mut Report));

/// Every reproduction, in report order.  Each seed's issue adds its items.
const ITEMS: &[Item] = &[
    ("seed000-fig4-5", seed000::fig4_5),
    ("seed000-fig6-7", seed000::fig6_7),
    ("seed000-sensitivity", seed000::sensitivity),
    ("seed000-table1", seed000::table1),
    ("seed001-fig4", seed001::fig4),
    ("seed001-readings", seed001::readings),
    ("seed001-cancellation", seed001::cancellation),
    ("seed002-sec5.1", seed002::sec5_1),
    ("seed002-fig3", seed002::fig3),
    ("seed002-fig4", seed002::fig4),
    ("seed002-fig5", seed002::fig5),
    ("seed003-table4-2", seed003::table4_2),
    ("seed003-table4-3", seed003::table4_3),
    ("seed003-table4-4", seed003::table4_4),
    ("seed003-table5-1", seed003::table5_1),
    ("seed003-figA-2-3", seed003::fig_a2_3),
    ("seed003-table5-2", seed003_kf::table5_2),
    ("seed003-table5-5", seed003_kf::table5_5),
    ("seed003-tables5-3-5-4", seed003_kf::tables5_3_5_4),
    ("seed003-table5-7", seed003_kf::table5_7),
    ("seed003-table5-8", seed003_kf::table5_8),
    ("seed003-figs5-3-to-5-7", seed003_sim::figs5_3_to_5_7),
    ("certify-examples", certify::examples),
];

fn usage() -> ExitCode {
    eprintln!("usage: cargo xtask reproduce [--check] [ITEM...]");
    eprintln!("       cargo xtask bench-compare [--python]");
    eprintln!("       cargo xtask trace [--check]");
    eprintln!("items: {}", ITEMS.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", "));
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    match args.next().as_deref() {
        Some("reproduce") => {}
        Some("bench-compare") => return bench_compare::main(&workspace_root(), &args.collect::<Vec<_>>()),
        Some("trace") => return trace::main(&workspace_root(), &args.collect::<Vec<_>>()),
        _ => return usage(),
    }
    let mut check = false;
    let mut wanted = Vec::new();
    for a in args {
        match a.as_str() {
            "--check" => check = true,
            s if s.starts_with('-') => return usage(),
            s if ITEMS.iter().any(|(n, _)| *n == s) => wanted.push(a),
            _ => {
                eprintln!("unknown item {a:?}");
                return usage();
            }
        }
    }
    let out = workspace_root().join("target").join("reproduce");
    let mut report = Report::new(out.clone());
    for (name, run) in ITEMS {
        if wanted.is_empty() || wanted.iter().any(|w| w == name) {
            report.section(name);
            let start = std::time::Instant::now();
            run(&mut report);
            // On stderr, not in the report (which stays byte-stable): where CI's reproduce step spends its time.
            eprintln!("reproduce: {name} in {:.1} s", start.elapsed().as_secs_f64());
        }
    }
    let path = match report.write() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("cannot write the report under {}: {e}", out.display());
            return ExitCode::from(1);
        }
    };
    // The full report is also kept in the repository, so that a reader sees
    // the verdicts without running anything.  It holds no timings, so an
    // unchanged result leaves the file unchanged.
    if wanted.is_empty() {
        let docs = workspace_root().join("docs").join("REPRODUCTION.md");
        if let Err(e) = std::fs::copy(&path, &docs) {
            eprintln!("cannot write {}: {e}", docs.display());
            return ExitCode::from(1);
        }
    }
    let fails = report.count(Verdict::Fail);
    println!("reproduce: {}; report at {}", report.summary(), path.display());
    if check && fails > 0 { ExitCode::from(1) } else { ExitCode::SUCCESS }
}

pub(crate) fn workspace_root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().map(PathBuf::from).unwrap_or(manifest)
}
