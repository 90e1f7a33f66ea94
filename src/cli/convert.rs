//! `adhfit convert`: a curve file's curves as a unit-header CSV that adhfit reads back (the
//! library's [`adhfit::io::convert`]), written atomically.

use std::path::PathBuf;
use std::process::ExitCode;

use adhfit::io::{convert, CurveFile, ReadOptions};
use anyhow::Result;
use clap::Args;

use crate::cli::args::{metres_per_volt, newtons_per_metre};

use crate::cli::output::check_outputs;

/// Arguments of `adhfit convert`.
#[derive(Args, Clone)]
pub(crate) struct ConvertArgs {
    /// A curve file: JPK (.jpk-force, .jpk-force-map, .jpk-qi-data, .jpk-qi-series),
    /// afmformats .tab or CSV/TSV.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The CSV to write (columns curve, segment, time_s, height_measured_m, height_piezo_m,
    /// force_n, tip_position_m).
    #[arg(long, value_name = "OUT.csv")]
    pub output: PathBuf,
    /// Only this curve (its index, as `adhfit info` lists it); default: every curve.
    #[arg(long, value_name = "N")]
    pub curve: Option<usize>,
    /// Cantilever spring constant [N/m], replacing the file's.
    #[arg(long, allow_hyphen_values = true, value_parser = newtons_per_metre)]
    pub spring_constant: Option<f64>,
    /// Deflection sensitivity [m/V], replacing the file's.
    #[arg(long, allow_hyphen_values = true, value_parser = metres_per_volt)]
    pub sensitivity: Option<f64>,
}

/// `adhfit convert`: exit 0, or 2 if the file cannot be read or the output written.
pub(crate) fn run_convert(a: ConvertArgs, force: bool) -> Result<ExitCode> {
    check_outputs(&[a.output.as_path()], &[a.file.as_path()], force)?;
    let opts = ReadOptions {
        spring_constant: a.spring_constant,
        sensitivity: a.sensitivity,
        ..ReadOptions::default()
    };
    let file = CurveFile::open(&a.file, &opts)?;
    let done = convert(&file, a.curve, &a.output)?;
    eprintln!(
        "wrote {}: {} curve(s), {} rows",
        a.output.display(),
        done.curves,
        done.rows
    );
    Ok(ExitCode::SUCCESS)
}
