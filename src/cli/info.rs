//! `adhfit info`: the curves of a file with their metadata, as a table or JSON, printed curve
//! by curve (a map's curves are never held together), and a check that each curve's data are
//! all there (JPK: every channel entry present with the size its header declares; the values
//! themselves are not decoded).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use adhfit::io::{
    data_notes, json_curve, json_head, table_head, table_row, CurveFile, Missing, ReadOptions,
    JSON_TAIL,
};
use anyhow::{bail, Result};
use clap::Args;

use crate::cli::args::{metres_per_volt, newtons_per_metre};

/// Arguments of `adhfit info` (which also checks that each curve's data are there: a JPK
/// curve's channel entries present with the sizes its headers declare; exit 2 and a note per
/// curve if not).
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
    #[arg(long, allow_hyphen_values = true, value_parser = newtons_per_metre)]
    pub spring_constant: Option<f64>,
    /// Deflection sensitivity [m/V], replacing the file's.
    #[arg(long, allow_hyphen_values = true, value_parser = metres_per_volt)]
    pub sensitivity: Option<f64>,
}

/// `adhfit info`: exit 0, or 2 if the file cannot be read or a curve's data are missing or
/// truncated (every curve is listed first, with what is wrong).
pub(crate) fn run_info(a: InfoArgs) -> Result<ExitCode> {
    let opts = ReadOptions {
        spring_constant: a.spring_constant,
        sensitivity: a.sensitivity,
        ..ReadOptions::default()
    };
    let file = CurveFile::open(&a.file, &opts)?;
    let mut out = std::io::stdout().lock();
    let mut broken: Vec<(usize, String)> = Vec::new();
    // The path is said once, in the error: each curve's reason without it.
    let path = format!("{}: ", file.path().display());
    let mut check = |i: usize| {
        let e = file.check_data(i).err()?.to_string();
        let why = e.strip_prefix(&path).unwrap_or(&e).to_string();
        broken.push((i, why.clone()));
        Some(why)
    };
    if a.json {
        out.write_all(json_head(&file).as_bytes())?;
        for i in 0..file.len() {
            let data = check(i);
            out.write_all(json_curve(&file.meta(i)?, data.as_deref(), i == 0).as_bytes())?;
        }
        out.write_all(JSON_TAIL.as_bytes())?;
    } else {
        out.write_all(table_head(&file).as_bytes())?;
        let mut missing = Missing::new(&file);
        for i in 0..file.len() {
            let m = file.meta(i)?;
            out.write_all(table_row(&m).as_bytes())?;
            missing.add(&m);
            check(i);
        }
        out.write_all(missing.notes().as_bytes())?;
        out.write_all(data_notes(file.len(), &broken).as_bytes())?;
    }
    out.flush()?;
    if !broken.is_empty() {
        bail!(
            "{}: the data of {} of {} curves are missing or truncated (curve {}: {})",
            file.path().display(),
            broken.len(),
            file.len(),
            broken[0].0,
            broken[0].1
        );
    }
    Ok(ExitCode::SUCCESS)
}
