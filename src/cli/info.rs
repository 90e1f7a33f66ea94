//! `adhfit info`: the curves of a file with their metadata, as a table or JSON, printed curve
//! by curve (a map's curves are never held together).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use adhfit::io::{
    json_curve, json_head, table_head, table_row, CurveFile, Missing, ReadOptions, JSON_TAIL,
};
use anyhow::Result;
use clap::Args;

/// Arguments of `adhfit info`.
#[derive(Args, Clone)]
pub(crate) struct InfoArgs {
    /// A curve file: JPK (.jpk-force, .jpk-force-map, .jpk-qi-data, .jpk-qi-series),
    /// afmformats .tab or CSV/TSV.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Print JSON: {"file", "format", "curves": [{"index", "spring_constant_n_m", ...}]}.
    #[arg(long)]
    pub json: bool,
    /// Cantilever spring constant [N/m], replacing the file's.
    #[arg(long, allow_hyphen_values = true)]
    pub spring_constant: Option<f64>,
    /// Deflection sensitivity [m/V], replacing the file's.
    #[arg(long, allow_hyphen_values = true)]
    pub sensitivity: Option<f64>,
}

/// `adhfit info`: exit 0, or 2 if the file cannot be read.
pub(crate) fn run_info(a: InfoArgs) -> Result<ExitCode> {
    let opts = ReadOptions {
        spring_constant: a.spring_constant,
        sensitivity: a.sensitivity,
        ..ReadOptions::default()
    };
    let file = CurveFile::open(&a.file, &opts)?;
    let mut out = std::io::stdout().lock();
    if a.json {
        out.write_all(json_head(&file).as_bytes())?;
        for i in 0..file.len() {
            out.write_all(json_curve(&file.meta(i)?, i == 0).as_bytes())?;
        }
        out.write_all(JSON_TAIL.as_bytes())?;
    } else {
        out.write_all(table_head(&file).as_bytes())?;
        let mut missing = Missing::new(&file);
        for i in 0..file.len() {
            let m = file.meta(i)?;
            out.write_all(table_row(&m).as_bytes())?;
            missing.add(&m);
        }
        out.write_all(missing.notes().as_bytes())?;
    }
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}
