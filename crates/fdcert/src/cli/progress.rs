//! Progress bars for long runs, drawn on stderr only when a person is watching:
//! `--progress auto` (the default) shows one when stderr is a terminal, the
//! output is not a JSON document and no CI variable is set; `always` draws
//! on a terminal whatever the output, `never` draws nothing (indicatif itself
//! never draws where stderr is not a terminal).  stdout is never touched, so tables and JSON stay
//! byte-stable.  The libraries take a `(done, total)` callback; the bar lives here.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// `--progress`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(super) enum ProgressMode {
    /// On a terminal, unless the output is JSON or in CI.
    Auto,
    /// On a terminal, whatever the output.
    Always,
    /// Never.
    Never,
}

/// Whether to draw a bar: the whole decision, as a pure function.
pub(super) fn bar_enabled(mode: ProgressMode, stderr_is_terminal: bool, json: bool, ci: bool) -> bool {
    match mode {
        ProgressMode::Never => false,
        ProgressMode::Always => true,
        ProgressMode::Auto => stderr_is_terminal && !json && !ci,
    }
}

/// A bar over `total` units of work, hidden where [`bar_enabled`] says so;
/// cleared when dropped (also on an error path).
pub(super) struct Progress(ProgressBar);

impl Progress {
    /// A bar labelled `what` for a command whose output is JSON when `json`, in `mode`.
    pub(super) fn new(mode: ProgressMode, what: &str, total: u64, json: bool) -> Progress {
        let on = bar_enabled(mode, std::io::stderr().is_terminal(), json, std::env::var_os("CI").is_some());
        if !on {
            return Progress(ProgressBar::hidden());
        }
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr_with_hz(10));
        bar.set_style(
            ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {elapsed_precise} eta {eta}")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        bar.set_prefix(what.to_string());
        Progress(bar)
    }

    /// `done` of `total` units finished.
    pub(super) fn set(&self, done: u64, total: u64) {
        self.0.set_length(total);
        self.0.set_position(done);
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bars_show_only_to_a_person_watching_unless_asked() {
        for mode in [ProgressMode::Auto, ProgressMode::Always, ProgressMode::Never] {
            for tty in [false, true] {
                for json in [false, true] {
                    for ci in [false, true] {
                        let expected = match mode {
                            ProgressMode::Always => true,
                            ProgressMode::Never => false,
                            ProgressMode::Auto => tty && !json && !ci,
                        };
                        assert_eq!(
                            bar_enabled(mode, tty, json, ci),
                            expected,
                            "{mode:?} tty {tty} json {json} ci {ci}"
                        );
                    }
                }
            }
        }
        // The one case auto draws: a terminal, a table, not CI.
        assert!(bar_enabled(ProgressMode::Auto, true, false, false));
        assert!(!bar_enabled(ProgressMode::Auto, false, false, false));
    }
}
