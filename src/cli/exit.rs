//! The exit status of a fit's verdict, shared by `adhfit fit` (one joint fit) and
//! `adhfit fit --batch` (the worst curve's verdict).

use std::process::ExitCode;

use adhfit::fit::Verdict;

/// The exit status of a verdict: 0 good, 3 poor (0 with `--accept-poor`), 1 failed.
pub(crate) fn verdict_exit(v: Verdict, accept_poor: bool) -> ExitCode {
    match v {
        Verdict::Good => ExitCode::SUCCESS,
        Verdict::Poor if accept_poor => ExitCode::SUCCESS,
        Verdict::Poor => ExitCode::from(3),
        Verdict::Failed => ExitCode::from(1),
    }
}
