//! `adhfit bench`: measures the work–precision report in the library (`bench/`) and
//! writes it as bench.json, bench.csv, bench.md (also printed) and bench.svg; `--peers` adds
//! the side-by-side comparison with nanite to them.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use crate::bench::{measure, work_precision_figure, BenchOptions, PeerOptions, Scope};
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
    #[arg(long, conflicts_with = "map_only")]
    pub hertz_only: bool,
    /// Measure only the QI map (128 × 128, or 8 × 8 with --quick): its fit from the file and
    /// its decoding alone; every other figure is reported as not measured.
    #[arg(long)]
    pub map_only: bool,
    /// Also time nanite's Hertz fit of the three real curves side by side with adhfit's
    /// (the table in bench.md, `peers` in bench.json). Needs a Python with nanite (pip
    /// install nanite afmformats); without one the comparison is reported as not measured.
    #[arg(long)]
    pub peers: bool,
    /// The Python interpreter for --peers (default: the first of python3, python that
    /// imports nanite).
    #[arg(long, value_name = "PY", requires = "peers")]
    pub python: Option<PathBuf>,
    /// Rounds over the three curves for --peers (default 3, 1 with --quick).
    #[arg(long, value_name = "N", requires = "peers", value_parser = clap::value_parser!(u64).range(1..))]
    pub peer_rounds: Option<u64>,
    /// Fit calls per curve, side and round for --peers (default 21, 3 with --quick).
    #[arg(long, value_name = "N", requires = "peers", value_parser = clap::value_parser!(u64).range(1..))]
    pub peer_repeats: Option<u64>,
    /// Directory for bench.csv, bench.md, bench.svg and bench.json.
    #[arg(long, default_value = "bench-report")]
    pub output: PathBuf,
}

/// A count given on the command line (at least 1, checked by clap), else `default`.
fn count(given: Option<u64>, default: usize) -> usize {
    given.map_or(default, |n| usize::try_from(n).unwrap_or(usize::MAX))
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
    let peers = a.peers.then(|| PeerOptions {
        python: a.python.clone(),
        rounds: count(a.peer_rounds, if a.quick { 1 } else { 3 }),
        repeats: count(a.peer_repeats, if a.quick { 3 } else { 21 }),
    });
    let opts = BenchOptions {
        quick: a.quick,
        scope: match (a.hertz_only, a.map_only) {
            (true, _) => Scope::HertzFits,
            (_, true) => Scope::Map,
            _ => Scope::All,
        },
        peers,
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
