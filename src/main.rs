//! `adhfit`: the command-line tool (everything lives in the `adhfit_cli` library).

/// mimalloc: see Cargo.toml.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    adhfit_cli::run()
}
