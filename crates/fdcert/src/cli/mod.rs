//! The `fdcert` command line.  Human-readable tables by default, `--json`
//! for a machine-readable document on stdout, `--out DIR` for CSV, SVG and
//! PNG.  Exit status 0 on success, 2 on bad input (one line on stderr that
//! names the flag), 1 on an internal failure.

mod analyze;
mod budget;
mod certify;
mod certify_report;
mod duplex;
mod false_alarm;
mod import;
mod kf;
mod merge;
mod parity;
mod partial;
mod progress;
mod schema;
mod session;
mod simulate;
mod spec_parts;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

use session::Session;
pub use session::{Document, document};

/// fdcert: certify model-based fault detection and isolation.
#[derive(Debug, Parser)]
#[command(name = "fdcert", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Refuse requests estimated to need more elementary operations than this.
    #[arg(long, global = true, value_parser = count, default_value_t = budget::DEFAULT_MAX_WORK as u64)]
    max_work: u64,
    /// Refuse requests estimated to need more memory than this, GiB.
    #[arg(long, global = true, value_parser = positive, default_value_t = budget::DEFAULT_MAX_MEMORY_GIB)]
    max_memory_gib: f64,
    /// Progress bars of long runs on stderr: auto (on a terminal, not with --json or in CI), always (on a terminal), never.
    #[arg(long, global = true, value_enum, default_value_t = progress::ProgressMode::Auto)]
    progress: progress::ProgressMode,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// From a residual generator, its fault, a threshold test and a duplex
    /// architecture to the failure probability per hour, every number labelled
    /// exact, upper bound or estimate (Hu & Seiler 2015, with the worst-case
    /// false alarm analysis and first-order and bound methods for the metrics).
    Certify(certify::CertifyArgs),
    /// Time-varying detection metrics of a threshold detector under a Markov
    /// chain of fail-permanent components (Wheeler, Seiler, Packard & Balas).
    Analyze(analyze::AnalyzeArgs),
    /// Failure probability per window of a duplex actuator system switched by
    /// a threshold FDI test (Hu & Seiler 2015).
    Duplex(duplex::DuplexArgs),
    /// N-frame false alarm bounds of a threshold test on a stationary Gaussian
    /// residual (Hu & Seiler, worst-case false alarm analysis).
    #[command(subcommand)]
    FalseAlarm(false_alarm::FalseAlarmCommand),
    /// Robust parity relations of an uncertain model and their separability
    /// of sensor-bias failures: programs DESIGN and PARCEV (Weiss et al. 1985).
    #[command(subcommand)]
    Parity(parity::ParityCommand),
    /// Separability of sensor-bias failures in the residuals of a nominal
    /// Kalman filter under model error: program KFRES (Weiss et al. 1985).
    #[command(subcommand)]
    Kf(kf::KfCommand),
    /// Simulate the plant, parity and Kalman-filter residuals and the
    /// WSSR/SPRT logic with bias failures: program SIMULATE (Weiss et al. 1985).
    #[command(after_long_help = schema::SIMULATE)]
    Simulate(spec_parts::SpecArgs),
    /// Write a residual generator from FDITOOLS or FaultDetectionTools.jl (a
    /// descriptor system with its input groups) as the spec table of
    /// `certify` or `analyze`, after checking that the groups left out do
    /// not reach the residual.
    #[command(after_long_help = schema::IMPORT)]
    Import(import::ImportArgs),
    /// Merge the partial documents of a sharded run (`analyze --shard I/N`,
    /// `certify --validate N --shard I/N`) into the unsharded run's output, bit for bit.
    Merge(merge::MergeArgs),
}

/// How a command failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The input was wrong: exit status 2.
    #[error("{0}")]
    Input(String),
    /// Something failed that the input did not cause: exit status 1.
    #[error("{0}")]
    Internal(String),
}

/// Parses the arguments, runs the command, and maps the outcome to an exit status.
///
/// [ref: support]
pub fn main() -> ExitCode {
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let cli = match parse(&args) {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                print!("{e}");
                return ExitCode::SUCCESS;
            }
            eprintln!("fdcert: {}", escaped(&parse_error(&e, &args)));
            return ExitCode::from(2);
        }
    };
    match execute(cli, Vec::new(), false) {
        Ok(document) => {
            // `--out`: say what was written (on stderr, so a JSON document on stdout stays clean).
            if !document.written.is_empty() {
                let names: Vec<String> = document.written.iter().map(|p| p.display().to_string()).collect();
                eprintln!("fdcert: wrote {} files: {}", names.len(), escaped(&names.join(", ")));
            }
            ExitCode::SUCCESS
        }
        Err(CliError::Input(m)) => {
            eprintln!("fdcert: {}", escaped(&m));
            ExitCode::from(2)
        }
        Err(CliError::Internal(m)) => {
            eprintln!("fdcert: internal error: {}", escaped(&m));
            ExitCode::from(1)
        }
    }
}

/// The command line parsed, every option's value allowed to start with a
/// hyphen: a negative number (`-0.1`, `-1e-300`, `-0.1,0.5`) reaches the
/// option's value parser, which states the accepted range, instead of being
/// taken for a flag.
fn parse<S: Into<std::ffi::OsString> + Clone>(args: &[S]) -> Result<Cli, clap::Error> {
    use clap::{CommandFactory, FromArgMatches};
    fn hyphen_values(command: clap::Command) -> clap::Command {
        let subcommands: Vec<String> = command.get_subcommands().map(|s| s.get_name().to_string()).collect();
        let command = command.mut_args(|a| {
            let takes_value = a.get_action().takes_values() && !a.is_positional();
            if takes_value { a.allow_hyphen_values(true) } else { a }
        });
        subcommands.iter().fold(command, |c, name| c.mut_subcommand(name, hyphen_values))
    }
    let matches = hyphen_values(Cli::command()).try_get_matches_from(args.iter().cloned())?;
    Cli::from_arg_matches(&matches)
}

/// A message with its control characters escaped (`\n`, `\u{1b}`, …), so
/// that a path or a value holding a newline still prints as one line.
fn escaped(message: &str) -> String {
    message.chars().map(|c| if c.is_control() { c.escape_debug().to_string() } else { c.to_string() }).collect()
}

/// The one line for a command line clap refused: for a command group given
/// without its subcommand the group and its subcommands (the help stays for
/// `--help`), otherwise clap's message.
fn parse_error<S: AsRef<std::ffi::OsStr>>(e: &clap::Error, args: &[S]) -> String {
    use clap::CommandFactory;
    use clap::error::ErrorKind;
    if !matches!(e.kind(), ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand | ErrorKind::MissingSubcommand) {
        return one_line(&e.to_string());
    }
    // The group: the subcommands named so far.
    let mut group = Cli::command();
    let mut path = Vec::new();
    for arg in args.iter().skip(1).filter_map(|a| a.as_ref().to_str()) {
        if let Some(sub) = group.find_subcommand(arg).cloned() {
            path.push(sub.get_name().to_string());
            group = sub;
        }
    }
    let names: Vec<&str> = group.get_subcommands().map(clap::Command::get_name).collect();
    let (names, path) = (names.join(", "), path.join(" "));
    let help = if path.is_empty() { "fdcert --help".to_string() } else { format!("fdcert {path} --help") };
    let group = if path.is_empty() { String::new() } else { format!("{path}: ") };
    format!("{group}a subcommand is needed: {names} (`{help}` describes them)")
}

/// Operations every run takes at least (parsing its arguments and input, writing its output).
const RUN_WORK: f64 = 1e4;
/// Bytes every run holds at least (the program's code and stack).
const RUN_BYTES: f64 = 4.0 * 1024.0 * 1024.0;

/// Runs a parsed command line in a session of its own, with its work and
/// memory limits; `inputs` and `capture` as [`document`] sets them.
fn execute(cli: Cli, inputs: Vec<(String, String)>, capture: bool) -> Result<Document, CliError> {
    let session =
        Session::new(budget::Budget::new(cli.max_work as f64, cli.max_memory_gib), cli.progress, inputs, capture);
    // What every run needs whatever it computes, so that a limit below it binds every command alike.
    session.check("any run (reading its input and the program itself)", RUN_WORK, RUN_BYTES)?;
    match cli.command {
        Command::Analyze(args) => analyze::run(&session, &args),
        Command::Certify(args) => certify::run(&session, &args),
        Command::Duplex(args) => duplex::run(&session, &args),
        Command::FalseAlarm(cmd) => false_alarm::run(&session, &cmd),
        Command::Parity(cmd) => parity::run(&session, &cmd),
        Command::Kf(cmd) => kf::run(&session, &cmd),
        Command::Simulate(args) => simulate::run(&session, &args),
        Command::Import(args) => import::run(&session, &args),
        Command::Merge(args) => merge::run(&session, &args),
    }?;
    Ok(session.finish())
}

/// clap's message as one line: its first paragraph (which for a missing
/// argument lists the arguments on the lines after the first), joined.
fn one_line(text: &str) -> String {
    let joined: Vec<&str> = text.lines().take_while(|l| !l.trim().is_empty()).map(str::trim).collect();
    let line = joined.join(" ");
    let line = line.trim_start_matches("error: ");
    if line.is_empty() { "invalid arguments".into() } else { line.to_string() }
}

/// A clap value parser for a positive, finite number.
fn positive(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if v > 0.0 && v.is_finite() { Ok(v) } else { Err(format!("must be positive and finite, got {s}")) }
}

/// A clap value parser for a count: an integer, or a number in scientific
/// notation with an integral value (`3.6e5`, as the help texts write them).
fn count(s: &str) -> Result<u64, String> {
    if let Ok(v) = s.parse::<u64>() {
        return Ok(v);
    }
    let bad = || format!("'{s}' is not a whole number in 0..=2^53");
    let v: f64 = s.parse().map_err(|_| bad())?;
    if v >= 0.0 && v.fract() == 0.0 && v <= 9.007_199_254_740_992e15 { Ok(v as u64) } else { Err(bad()) }
}

fn count_in(s: &str, lo: u64, hi: u64) -> Result<u64, String> {
    let v = count(s)?;
    match v {
        _ if (lo..=hi).contains(&v) => Ok(v),
        _ if hi == u64::MAX => Err(format!("{v}: must be at least {lo}")),
        _ => Err(format!("{v} is not in {lo}..={hi}")),
    }
}

/// A count of at least 1.
fn count_from_1(s: &str) -> Result<u64, String> {
    count_in(s, 1, u64::MAX)
}

/// A count of at least 2.
fn count_from_2(s: &str) -> Result<u64, String> {
    count_in(s, 2, u64::MAX)
}

/// Grid points per uncertain parameter: 2..=100000, as the spec key.
fn grid_count(s: &str) -> Result<u64, String> {
    count_in(s, 2, crate::worst_case::MAX_GRID_POINTS as u64)
}

/// `I/N` of `--shard`: shard I of N, 0 <= I < N.
fn shard_arg(s: &str) -> Result<(u64, u64), String> {
    let bad = || format!("'{s}' is not I/N (shard I of N, from 0)");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n) = (i.trim().parse::<u64>().map_err(|_| bad())?, n.trim().parse::<u64>().map_err(|_| bad())?);
    if n == 0 {
        return Err(format!("'{s}': at least one shard"));
    }
    if i >= n {
        return Err(format!("'{s}': shard {i} is not below the shard count {n} (shards are numbered from 0)"));
    }
    Ok((i, n))
}

/// A probability as a table cell: 0 and 1 plainly, near 1 as `1 - x` (the
/// distance to 1 is what the digits must show), otherwise four digits.
fn probability_cell(p: f64) -> String {
    if p == 0.0 {
        "0".into()
    } else if p == 1.0 {
        "1".into()
    } else if p > 0.9999 && p < 1.0 {
        format!("1 - {:.2e}", 1.0 - p)
    } else {
        format!("{p:.4e}")
    }
}

/// A clap value parser for a finite number >= 0.
fn non_negative(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if v >= 0.0 && v.is_finite() { Ok(v) } else { Err(format!("must be >= 0 and finite, got {s}")) }
}

/// A clap value parser for a finite number.
fn finite(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if v.is_finite() { Ok(v) } else { Err(format!("must be finite, got {s}")) }
}

/// A number a message or a table echoes, in its shortest round-trip form:
/// plain in a moderate range, with an exponent beyond it (Rust's `{:?}`:
/// 0.05, 45, 1e300, 1e-300, never 301 digits), a whole number without `.0`.
fn num(v: f64) -> String {
    let s = format!("{v:?}");
    s.strip_suffix(".0").map_or_else(|| s.clone(), str::to_string)
}

/// A number with `decimals` decimals (`{:.N}`) where that shows it, else
/// with an exponent (`{:.Ne}`): a huge value is not printed in full, a
/// tiny one not as zeros.
fn fixed(v: f64, decimals: usize) -> String {
    let a = v.abs();
    if a == 0.0 || (a >= 10f64.powi(-(decimals as i32)) && a < 1e9) || !a.is_finite() {
        format!("{v:.decimals$}")
    } else {
        format!("{v:.decimals$e}")
    }
}
