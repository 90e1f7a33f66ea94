//! `adhfit`: the command-line tool (everything lives in the `adhfit_cli` library).

fn main() -> std::process::ExitCode {
    adhfit_cli::run()
}
