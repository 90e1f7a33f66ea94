//! `adhfit bench`: measures the work–precision report in the library (`bench/`) and
//! writes it as bench.json, bench.csv, bench.md (also printed) and bench.svg.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::bench::{measure, work_precision_figure, BenchOptions, Scope};
use anyhow::{Context, Result};
use clap::Args;

use crate::cli::output::{check_outputs, write_atomic};

/// Arguments of `adhfit bench`.
#[derive(Args)]
pub(crate) struct BenchArgs {
    /// A short ladder and short timing budgets (for a smoke test; the figures are rougher);
    /// the batch is measured on 64 curves and the map on 8 × 8, neither reported as the
    /// target's figure (1024 curves, 128 × 128).
    #[arg(long)]
    pub quick: bool,
    /// Measure only the Hertz fits of the shipped real curves (2000, 6000, 10 000 points; a
    /// few seconds), e.g. for scripts/nanite_compare.py; every other figure is reported as not
    /// measured.
    #[arg(long)]
    pub hertz_only: bool,
    /// Directory for bench.csv, bench.md, bench.svg and bench.json.
    #[arg(long, default_value = "bench-report")]
    pub output: PathBuf,
}

/// `adhfit bench`.
pub(crate) fn run_bench(a: BenchArgs, force: bool) -> Result<ExitCode> {
    let clock = Instant::now();
    // Checked before the minutes of measuring, not after.
    if a.output.is_dir() {
        let files: Vec<PathBuf> = ["bench.json", "bench.csv", "bench.md", "bench.svg"]
            .iter()
            .map(|n| a.output.join(n))
            .collect();
        let files: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
        check_outputs(&files, &[], force)?;
    }
    let opts = BenchOptions {
        quick: a.quick,
        scope: match a.hertz_only {
            true => Scope::HertzFits,
            false => Scope::All,
        },
    };
    let report = measure(&opts, &mut |line| eprintln!("{line}"))?;
    std::fs::create_dir_all(&a.output)
        .with_context(|| format!("creating {}", a.output.display()))?;
    let out = |name: &str| a.output.join(name);
    write_atomic(
        &out("bench.json"),
        serde_json::to_string_pretty(&report)?.as_bytes(),
    )?;
    write_atomic(&out("bench.csv"), report.csv().as_bytes())?;
    let md = report.markdown();
    write_atomic(&out("bench.md"), md.as_bytes())?;
    work_precision_figure(&report, &out("bench.svg"))?;
    print!("{md}");
    eprintln!(
        "wrote {} in {:.0} s",
        a.output.display(),
        clock.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}
