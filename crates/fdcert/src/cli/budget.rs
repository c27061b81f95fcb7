//! What a request may cost before it starts: every command that could run for
//! hours or exhaust memory estimates its work and memory first and refuses
//! (exit 2, with the estimate, the limit and the flag that raises it) what
//! would not finish or not fit.

use super::CliError;
use std::io::IsTerminal;

/// The limits of this run (`--max-work`, `--max-memory-gib`).
#[derive(Debug, Clone, Copy)]
pub(super) struct Budget {
    /// Most elementary operations (normal-tail terms, simulated steps × states²).
    pub(super) max_work: f64,
    /// Most bytes held at once.
    pub(super) max_bytes: f64,
}

/// The default work limit: about an hour at the exact sums' 70 M terms/s on two cores.
pub(super) const DEFAULT_MAX_WORK: f64 = 2.5e11;
/// The default memory limit, GiB.
pub(super) const DEFAULT_MAX_MEMORY_GIB: f64 = 8.0;

const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

impl Budget {
    /// The limits of the command line's `--max-work` and `--max-memory-gib`.
    pub(super) fn new(max_work: f64, max_memory_gib: f64) -> Budget {
        Budget { max_work, max_bytes: max_memory_gib * GIB }
    }

    /// Refuses a request whose estimated work or memory exceeds the limits.
    ///
    /// # Errors
    /// [`CliError::Input`] naming the request, the estimate and the limit.
    pub(super) fn check(&self, what: &str, work: f64, bytes: f64) -> Result<(), CliError> {
        let b = self;
        if work.is_nan() || work > b.max_work {
            return Err(CliError::Input(format!(
                "{what}: about {work:.2e} operations, above the limit {:.2e} (raise it with --max-work N)",
                b.max_work
            )));
        }
        if bytes.is_nan() || bytes > b.max_bytes {
            return Err(CliError::Input(format!(
                "{what}: about {} GiB of memory, above the limit {} GiB (raise it with --max-memory-gib G)",
                super::fixed(bytes / GIB, 3),
                super::fixed(b.max_bytes / GIB, 3)
            )));
        }
        if work > LONG_WORK && std::io::stderr().is_terminal() {
            eprintln!(
                "fdcert: {what}: about {work:.1e} operations, some {:.0} minutes at the exact sums' 7e7/s",
                work / 7e7 / 60.0
            );
        }
        Ok(())
    }
}

/// Above this many operations (a few minutes) the estimate is shown on a terminal before the run.
const LONG_WORK: f64 = 1e10;
