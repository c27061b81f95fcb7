//! The `fdcert` command-line tool; see `fdcert --help`.

use std::process::ExitCode;

fn main() -> ExitCode {
    // `fdcert … | head` closes stdout early: printing then fails with a broken
    // pipe, which Rust's print macros turn into a panic.  That is not an
    // error of the command; end quietly, as Unix tools do.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !is_broken_pipe(info.payload()) {
            default_hook(info);
        }
    }));
    match std::panic::catch_unwind(fdcert::cli::main) {
        Ok(code) => code,
        Err(payload) if is_broken_pipe(payload.as_ref()) => ExitCode::SUCCESS,
        Err(payload) => std::panic::resume_unwind(payload),
    }
}

fn is_broken_pipe(payload: &(dyn std::any::Any + Send)) -> bool {
    let text = payload.downcast_ref::<String>().map(String::as_str).or_else(|| payload.downcast_ref::<&str>().copied());
    text.is_some_and(|t| t.contains("Broken pipe"))
}
