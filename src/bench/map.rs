//! The QI-map figure of `adhfit bench`: a synthetic map of Hertz curves written as a JPK
//! `.jpk-force-map` (as `adhfit synth --map NXxNY` writes one) to a scratch directory, then
//! fitted curve by curve from the file on two threads, as `adhfit fit MAP --batch --radius 5e-6
//! --poisson 0.5 --model hertz --free E --jobs 2` fits it: the plan prepared, the map opened and
//! every curve read and fitted by [`fit_batch`] (the library call the command line makes),
//! timed end to end. What the command line adds after the fits (printing a line per curve,
//! writing a summary) is not timed.
//!
//! The curves: 1000 points each (500 approach, 500 retract), a rigid 5 µm probe on a soft
//! sample, E* = 2 kPa inside a disc centred on the map and 20 kPa outside (a cell on a dish,
//! [`Pattern::Disc`]), loaded to 2 nN, 20 pN white noise, a 50 pN baseline; written with a
//! 0.1 N/m cantilever and 50 nm/V sensitivity (the defaults of `synth --map`).

use std::io::BufWriter;
use std::time::Instant;

use serde::Serialize;

use crate::bench::hertz::hertz_plan;
use crate::bench::scratch::Scratch;
use adhfit::afm::{synthesize, Pattern, SynthMap, SynthOptions, Variation};
use adhfit::error::{Error, Result};
use adhfit::fit::{fit_batch, FitModel, Status};
use adhfit::io::{write_curve_map, MapLayout};

/// Points per segment of the map's curves (1000 per curve).
pub(super) const SEGMENT_POINTS: usize = 500;
/// Threads of the map fit.
pub(super) const THREADS: usize = 2;

/// A measured map fit (bench.json's `qi_map`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct MapRun {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Curves in the map.
    pub curves: usize,
    /// Points per curve (both segments).
    pub points_per_curve: usize,
    /// Size of the map file [bytes].
    pub file_bytes: u64,
    /// Wall time [s] of writing the map (not part of the figure).
    pub write_s: f64,
    /// Wall time [s] of the batch fit from the file on [`THREADS`] threads: the figure.
    pub fit_s: f64,
    /// Threads of the fit.
    pub threads: usize,
    /// Curves whose fit converged.
    pub converged: usize,
}

/// Writes an `side × side` map into a scratch directory and times its batch fit.
///
/// # Errors
/// The map cannot be synthesised or written, or the thread pool cannot be built. A curve
/// that fails to fit is counted as not converged, as the batch reports it.
pub(super) fn qi_map(side: usize) -> Result<MapRun> {
    let dir = Scratch::new()?;
    let path = dir.path().join(format!("qi{side}x{side}.jpk-force-map"));
    let plan = hertz_plan();
    let prepared = plan.prepare()?;
    // The parameters the Hertz fit runs with (F_L = W = 0), E* set per cell.
    let base = prepared.setup.parts(FitModel::Hertz, &prepared.free)?.scene;
    let map = SynthMap::new(
        side,
        side,
        1e-6,
        Some(Variation {
            pattern: Pattern::Disc,
            inner: 2e3,
            outer: 2e4,
        }),
    )?;
    let layout = MapLayout::centred(side, side, map.pitch_m);
    let opts = SynthOptions {
        max_load: 2e-9,
        points: SEGMENT_POINTS,
        noise: 2e-11,
        force_offset: 5e-11,
        ..SynthOptions::default()
    };
    let make = |n: usize| {
        let mut p = base.params;
        p.e_star = map.value(n).unwrap_or(p.e_star);
        let o = SynthOptions {
            seed: map.seed(1, n),
            ..opts.clone()
        };
        synthesize(&format!("curve {n}"), &p, base.model.normal, &o)
    };
    let io = |source: std::io::Error| Error::Io {
        path: path.clone(),
        source,
    };
    let clock = Instant::now();
    let file = std::fs::File::create(&path).map_err(io)?;
    let (buf, _) = write_curve_map(BufWriter::new(file), 0.1, 5e-8, &layout, 1.0, make)?;
    buf.into_inner()
        .map_err(|e| io(e.into_error()))?
        .sync_all()
        .map_err(io)?;
    let write_s = clock.elapsed().as_secs_f64();
    let file_bytes = std::fs::metadata(&path).map_err(io)?.len();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(THREADS)
        .build()
        .map_err(|e| Error::setting("threads", e.to_string()))?;
    let files = [path.clone()];
    let clock = Instant::now();
    let converged = pool.install(|| {
        let plan = hertz_plan();
        let prepared = plan.prepare()?;
        let rows = fit_batch(&prepared, &files, &());
        Ok::<_, Error>(
            rows.iter()
                .filter(|r| r.status == Status::Converged)
                .count(),
        )
    })?;
    let fit_s = clock.elapsed().as_secs_f64();
    Ok(MapRun {
        nx: side,
        ny: side,
        curves: map.len(),
        points_per_curve: 2 * SEGMENT_POINTS,
        file_bytes,
        write_s,
        fit_s,
        threads: THREADS,
        converged,
    })
}
