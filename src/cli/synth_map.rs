//! `adhfit synth --map NXxNY`: a synthetic force map written as a JPK `.jpk-force-map`, one
//! curve per cell, streamed to a temporary file and renamed into place.

use std::io::BufWriter;
use std::process::ExitCode;

use adhfit::afm::{synthesize, Pattern, SynthMap, SynthOptions, Variation};
use adhfit::contact::Model;
use adhfit::fit::{Free, ParameterSet, Quantity};
use adhfit::io::{write_curve_map, MapLayout, Scenario};
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};

use crate::cli::args::{metres, metres_per_volt, newtons_per_metre, seconds, SynthCommon};
use crate::cli::output::{check_outputs, TempFile};

/// The map flags of `adhfit synth`.
#[derive(Args)]
pub(crate) struct MapArgs {
    /// Write a synthetic force map of NX×NY curves (e.g. 64x64) as a JPK .jpk-force-map
    /// (afmformats reads it) instead of one CSV curve. Curve N sits in cell (N mod NX, N div
    /// NX), its noise seeded with --seed + N.
    #[arg(long, value_name = "NXxNY", value_parser = map_size)]
    pub map: Option<MapSize>,
    /// Distance between neighbouring curves of the map [m].
    #[arg(long, default_value = "1e-6", requires = "map", value_parser = metres)]
    pub pitch: f64,
    /// One parameter varying over the map, NAME=FIRST..SECOND (e.g. E_star=1e4..5e4; any of
    /// a_F0, F_L, k_H, W, E_star, E). With --pattern disc (a cell on a dish): FIRST inside a
    /// disc centred on the map, 60 % of its shorter side across, SECOND outside, with a smooth
    /// rim 10 % of the side wide. With --pattern gradient: FIRST in the first column to SECOND
    /// in the last, linear in x.
    #[arg(long, value_name = "NAME=FIRST..SECOND", requires = "map")]
    pub vary: Option<String>,
    /// Pattern of --vary: disc or gradient.
    #[arg(
        long,
        value_enum,
        ignore_case = true,
        hide_possible_values = true,
        default_value = "disc",
        requires = "vary"
    )]
    pub pattern: PatternArg,
    /// Cantilever spring constant written into the map [N/m].
    #[arg(
        long,
        default_value_t = 0.1,
        requires = "map",
        value_parser = newtons_per_metre
    )]
    pub spring_constant: f64,
    /// Deflection sensitivity written into the map [m/V].
    #[arg(long, default_value = "5e-8", requires = "map", value_parser = metres_per_volt)]
    pub sensitivity: f64,
    /// Duration of each segment (approach, retract) of the map's curves [s].
    #[arg(long, default_value_t = 1.0, requires = "map", value_parser = seconds)]
    pub segment_time: f64,
}

/// A map's size, NX×NY cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct MapSize {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
}

/// Parses `NXxNY` (`64x64`, `3X2`).
fn map_size(s: &str) -> std::result::Result<MapSize, String> {
    let bad = || format!("\"{s}\" is not NXxNY (for example 64x64)");
    let (x, y) = s.trim().split_once(['x', 'X', '×']).ok_or_else(bad)?;
    let side = |v: &str| v.trim().parse::<usize>().ok().filter(|&n| n > 0);
    match (side(x), side(y)) {
        (Some(nx), Some(ny)) => Ok(MapSize { nx, ny }),
        _ => Err(bad()),
    }
}

/// The pattern of `--vary`.
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PatternArg {
    // Variants without doc comments: clap would print them in `--help` as value descriptions.
    Disc,
    Gradient,
}

impl From<PatternArg> for Pattern {
    fn from(p: PatternArg) -> Pattern {
        match p {
            PatternArg::Disc => Pattern::Disc,
            PatternArg::Gradient => Pattern::Gradient,
        }
    }
}

/// `--vary NAME=FIRST..SECOND` (or `FIRST:SECOND`).
fn parse_vary(s: &str) -> Result<(Quantity, f64, f64)> {
    let (name, range) = s
        .split_once('=')
        .with_context(|| format!("--vary: \"{s}\" is not NAME=FIRST..SECOND"))?;
    let q: Quantity = name.parse()?;
    if !q.is_normal() {
        bail!("--vary {q}: it does not change a force curve (vary a_F0, F_L, k_H, W, E_star or E)");
    }
    let (a, b) = range
        .split_once("..")
        .or_else(|| range.split_once(':'))
        .with_context(|| format!("--vary {q}: \"{range}\" is not FIRST..SECOND"))?;
    let num = |v: &str| -> Result<f64> {
        match v.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => bail!("--vary {q}: \"{v}\" is not a number [{}]", q.unit()),
        }
    };
    Ok((q, num(a)?, num(b)?))
}

/// `adhfit synth --map`: writes the map of `size` cells with the map flags `mf` and the shared
/// flags `a`, streaming, through a temporary file.
pub(crate) fn run_synth_map(
    a: &SynthCommon,
    mf: &MapArgs,
    size: MapSize,
    force: bool,
) -> Result<ExitCode> {
    check_outputs(&[&a.output], &[a.scenario()], force)?;
    if a.output.extension().and_then(|e| e.to_str()) != Some("jpk-force-map") {
        bail!(
            "with --map the output is a JPK force map: name it *.jpk-force-map (got {})",
            a.output.display()
        );
    }
    let sc = Scenario::load(a.scenario())?;
    let m = Model::from(a.model);
    let p = sc.scene(m)?.params;
    let vary = mf.vary.as_deref().map(parse_vary).transpose()?;
    let set = match vary {
        Some((q, first, second)) => {
            let free = vec![Free {
                quantity: q,
                bounds: None,
            }];
            let set = ParameterSet::new(&sc, p, free)?;
            for v in [first, second] {
                set.params(&[v])
                    .validate()
                    .with_context(|| format!("--vary {q} = {v:e} {}", q.unit()))?;
            }
            Some(set)
        }
        None => None,
    };
    let variation = vary.map(|(_, inner, outer)| Variation {
        pattern: mf.pattern.into(),
        inner,
        outer,
    });
    let map = SynthMap::new(size.nx, size.ny, mf.pitch, variation)?;
    let layout = MapLayout::centred(size.nx, size.ny, mf.pitch);
    let opts = a.options();
    let make = |n: usize| {
        let pn = match (&set, map.value(n)) {
            (Some(set), Some(v)) => set.params(&[v]),
            _ => p,
        };
        let o = SynthOptions {
            seed: map.seed(a.seed, n),
            ..opts.clone()
        };
        synthesize(&format!("curve {n}"), &pn, m.normal, &o)
    };
    let tmp = TempFile::create(&a.output)?;
    let (buf, written) = write_curve_map(
        BufWriter::new(tmp.file()),
        mf.spring_constant,
        mf.sensitivity,
        &layout,
        mf.segment_time,
        make,
    )
    .with_context(|| format!("writing {}", a.output.display()))?;
    buf.into_inner()
        .map_err(|e| e.into_error())
        .with_context(|| format!("writing {}", a.output.display()))?;
    tmp.commit()
        .with_context(|| format!("writing {}", a.output.display()))?;
    let cal = written.calibration;
    println!(
        "wrote {} ({}x{} curves of {} points, pitch {:e} m, k {:e} N/m, sensitivity {:e} m/V; \
         resolution {:.3e} N, {:.3e} m)",
        a.output.display(),
        size.nx,
        size.ny,
        2 * a.points,
        mf.pitch,
        cal.spring_constant,
        cal.sensitivity,
        cal.force_step_n(),
        cal.height_step_m()
    );
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_variations_parse() {
        assert_eq!(map_size("64x32"), Ok(MapSize { nx: 64, ny: 32 }));
        assert_eq!(map_size("3X2"), Ok(MapSize { nx: 3, ny: 2 }));
        assert!(map_size("0x2").is_err() && map_size("64").is_err());
        let (q, a, b) = parse_vary("E_star=1e4..5e4").unwrap();
        assert_eq!(
            (q, a.to_bits(), b.to_bits()),
            (Quantity::EStar, 1e4f64.to_bits(), 5e4f64.to_bits())
        );
        assert!(parse_vary("mu=0.1..0.2").is_err());
        assert!(parse_vary("E_star=1e4").is_err());
        assert!(parse_vary("E_star=a..b").is_err());
    }
}
