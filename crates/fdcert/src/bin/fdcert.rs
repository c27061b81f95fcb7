//! The `fdcert` command-line tool; see `fdcert --help`.

fn main() -> std::process::ExitCode {
    fdcert::cli::main()
}
