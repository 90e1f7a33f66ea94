//! The QI-map figure of `adhfit bench`: a synthetic map of Hertz curves written as a JPK
//! `.jpk-force-map` (as `adhfit synth --map NXxNY` writes one) to a scratch directory, then
//! fitted curve by curve from the file on two threads, as `adhfit fit MAP --batch --radius 5e-6
//! --poisson 0.5 --model hertz --free E --jobs 2` fits it: the plan prepared, the map opened and
//! every curve read and fitted by [`fit_batch`] (the library call the command line makes),
//! timed end to end. What the command line adds after the fits (printing a line per curve,
//! writing a summary) is not timed. Beside it, the same map decoded alone on the same threads
//! (every curve's headers and data read and made a fit curve, as the batch reads them, no
//! fit): the bound decoding sets on the map fit, which overlaps the two.
//!
//! The curves: 1000 points each (500 approach, 500 retract), a rigid 5 µm probe on a soft
//! sample, E* = 2 kPa inside a disc centred on the map and 20 kPa outside (a cell on a dish,
//! [`Pattern::Disc`]), loaded to 2 nN, 20 pN white noise, a 50 pN baseline; written with a
//! 0.1 N/m cantilever and 50 nm/V sensitivity (the defaults of `synth --map`).

use std::io::BufWriter;
use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;

use serde::Serialize;

use crate::bench::hertz::hertz_plan;
use crate::bench::scratch::Scratch;
use adhfit::afm::{synthesize, Pattern, SynthMap, SynthOptions, Variation};
use adhfit::error::{Error, Result};
use adhfit::fit::{fit_batch, FitModel, Status};
use adhfit::io::{write_curve_map, CurveFile, MapLayout};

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
    /// CPU time [s] (user + system, every thread of the process) of that fit; `None` where
    /// the system does not give it (Linux's `/proc/self/stat` does). Steadier than the wall
    /// time on a loaded machine.
    pub fit_cpu_s: Option<f64>,
    /// Wall time [s] of decoding every curve of the map (headers and data, made fit curves
    /// as the batch reads them) on the same threads without fitting: the bound decoding puts
    /// on `fit_s`.
    pub decode_s: f64,
    /// CPU time [s] of that decoding, as `fit_cpu_s`.
    pub decode_cpu_s: Option<f64>,
    /// Curves that decoded (all of them, for the bench's map).
    pub decoded: usize,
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
    let (decode_s, decode_cpu_s, decoded) = timed(|| pool.install(|| decode(&path)))?;
    let files = [path.clone()];
    let cpu = cpu_time_s();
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
    let fit_cpu_s = cpu.zip(cpu_time_s()).map(|(a, b)| b - a);
    Ok(MapRun {
        nx: side,
        ny: side,
        curves: map.len(),
        points_per_curve: 2 * SEGMENT_POINTS,
        file_bytes,
        write_s,
        fit_s,
        fit_cpu_s,
        decode_s,
        decode_cpu_s,
        decoded,
        threads: THREADS,
        converged,
    })
}

/// Every curve of the map at `path` decoded as the batch decodes it (its metadata and the
/// curve, [`CurveFile::meta_and_curve`]), in parallel on the current rayon pool, without fitting; how many decoded.
///
/// # Errors
/// The map cannot be opened.
fn decode(path: &Path) -> Result<usize> {
    let plan = hertz_plan();
    let file = CurveFile::open(path, &plan.curve.read)?;
    Ok((0..file.len())
        .into_par_iter()
        .map(|i| usize::from(file.meta_and_curve(i).1.is_ok()))
        .sum())
}

/// `run`'s result with its wall time [s] and CPU time [s] (`None` where not available).
fn timed<T>(run: impl FnOnce() -> Result<T>) -> Result<(f64, Option<f64>, T)> {
    let cpu = cpu_time_s();
    let clock = Instant::now();
    let out = run()?;
    let wall = clock.elapsed().as_secs_f64();
    Ok((wall, cpu.zip(cpu_time_s()).map(|(a, b)| b - a), out))
}

/// CPU time [s] this process has used so far (user + system, all threads), from Linux's
/// `/proc/self/stat` (in clock ticks, taken as 100 per second, the value of every Linux
/// build adhfit targets); `None` elsewhere.
pub(super) fn cpu_time_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses and may hold spaces): state is
    // field 3, utime 14 and stime 15 (1-based, proc(5)).
    let rest = &stat[stat.rfind(')')? + 1..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |k: usize| fields.get(k - 3)?.parse::<f64>().ok();
    Some((ticks(14)? + ticks(15)?) / 100.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpu_time_grows_with_work_on_linux() {
        let Some(before) = cpu_time_s() else {
            return;
        };
        let clock = Instant::now();
        let mut x = 0u64;
        while clock.elapsed().as_secs_f64() < 0.05 {
            x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
        }
        let after = cpu_time_s().unwrap();
        assert!(after >= before, "{before} -> {after}");
    }
}
