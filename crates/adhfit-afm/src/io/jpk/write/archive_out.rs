//! JPK archives written in the format-2.0 layout (JPK.md §2) that afmformats 0.18.7 and the
//! JPK reader (`jpk/read/`) read back: a single curve (`.jpk-force`, [`write_force`]) or a force
//! map (`.jpk-force-map`, [`ForceMapWriter`], taking one curve at a time so a 128×128 map is
//! never held in memory).
//!
//! Each curve has three channels, big-endian `i32` with a `signedinteger` encoder whose scale
//! is fixed for the whole file by [`Calibration`]'s ranges (offset 0, one raw step = range /
//! (2³¹ − 1)):
//! - `vDeflection` (lcd-info 1): raw → volts → distance (× sensitivity) → force (× spring
//!   constant); the volts written are force / (k·s).
//! - `capacitiveSensorHeight` (lcd-info 2), the measured height: encoder in metres (base
//!   `absolute`), slot `nominal` = 1.0 · absolute.
//! - `height` (lcd-info 0), the piezo height, equal to the measured height through its own
//!   chain: raw → volts → nominal (× [`PIEZO_M_PER_V`]) → calibrated (× 1.0).
//!
//! The segment settings (style, `segment-settings.type`, feedback mode `contact`,
//! approach-id) sit in `force-segment-header-info` blocks of the shared data; the actual and
//! settings point counts and durations, the first and last heights (`z-start`, `z-end`), the
//! time stamp (a fixed [`TIME_STAMP`], so the same input gives the same bytes) in each segment
//! header. Pauses are written as `constant-height-pause`. What is written (curves, segments,
//! grid, calibration) is in [`super::layout`].
//!
//! [`TIME_STAMP`]: super::layout::TIME_STAMP

use std::io::{Seek, Write};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

use crate::io::jpk::write::headers_out::{
    curve_header, map_header, segment_header, shared, CHANNELS, COMMENT,
};
use crate::io::jpk::write::layout::{Calibration, MapLayout, WriteCurve, PIEZO_M_PER_V};
use crate::io::jpk::write::props_out::PropsOut;
use adhfit_core::error::{Error, Result};

/// A force map being written: the headers at [`ForceMapWriter::new`], then each curve as it is
/// [pushed](ForceMapWriter::push) (`index/N/`, N = 0, 1, … in push order), the ZIP directory at
/// [`ForceMapWriter::finish`]. Only the current curve is in memory, and the ZIP writer's list
/// of entries for the directory written at the end (13 entries per two-segment curve, about
/// 7 kB: 120 MB for a 128×128 map, whatever the number of points).
pub struct ForceMapWriter<W: Write + Seek> {
    zip: ZipWriter<W>,
    cal: Calibration,
    layout: MapLayout,
    count: usize,
}

impl<W: Write + Seek> ForceMapWriter<W> {
    /// Starts a map on `w`: writes `header.properties` (the grid), `shared-data/` and
    /// `index/`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a calibration or layout out of range; [`Error::Io`]
    /// (its path the archive entry) if writing fails.
    pub fn new(w: W, cal: &Calibration, layout: &MapLayout) -> Result<Self> {
        cal.check()?;
        layout.check()?;
        let mut zip = ZipWriter::new(w);
        let top = map_header(layout);
        file(&mut zip, "header.properties", &top.to_bytes(COMMENT))?;
        write_shared(&mut zip, cal)?;
        dir(&mut zip, "index/")?;
        Ok(ForceMapWriter {
            zip,
            cal: *cal,
            layout: *layout,
            count: 0,
        })
    }

    /// Writes the next curve as `index/N/` (N = the number of curves pushed before).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the curve, segment and point if the map is full, a
    /// segment is empty, its columns differ in length, a value is not finite or lies outside
    /// the calibration's range; [`Error::Io`] if writing fails. After an error the file is
    /// unusable.
    pub fn push(&mut self, curve: &WriteCurve<'_>) -> Result<()> {
        let n = self.count;
        if n >= self.layout.len() {
            return Err(Error::param(
                &format!("curves[{n}]"),
                format!("the {} cells of the map are full", self.layout.len()),
            ));
        }
        check_curve(curve, &self.cal, n)?;
        let prefix = format!("index/{n}/");
        dir(&mut self.zip, &prefix)?;
        let header = curve_header(curve, n).to_bytes(COMMENT);
        file(
            &mut self.zip,
            &format!("{prefix}header.properties"),
            &header,
        )?;
        write_segments(&mut self.zip, &prefix, curve, n, &self.cal)?;
        self.count += 1;
        Ok(())
    }

    /// The number of curves written.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether no curve has been written.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Writes the ZIP directory and returns the writer. A map may hold fewer curves than
    /// cells (as JPK's extracts do), but at least one.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if no curve was pushed; [`Error::Io`] if writing fails.
    pub fn finish(self) -> Result<W> {
        if self.count == 0 {
            return Err(Error::param(
                "curves",
                "a force map needs at least one curve",
            ));
        }
        self.zip
            .finish()
            .map_err(|e| io_error("(ZIP directory)", e))
    }
}

/// Writes a force map of `curves` (in memory already) to `w`; a map made on the fly is
/// written with [`ForceMapWriter`], one curve at a time.
///
/// # Errors
/// As [`ForceMapWriter::new`], [`ForceMapWriter::push`] and [`ForceMapWriter::finish`].
pub fn write_force_map<'a, W: Write + Seek>(
    w: W,
    cal: &Calibration,
    layout: &MapLayout,
    curves: impl IntoIterator<Item = WriteCurve<'a>>,
) -> Result<W> {
    let mut map = ForceMapWriter::new(w, cal, layout)?;
    for c in curves {
        map.push(&c)?;
    }
    map.finish()
}

/// Writes one curve as a single-curve `.jpk-force` file (JPK.md §2: `header.properties` is
/// the curve header, the segments are `segments/S/`).
///
/// # Errors
/// As [`ForceMapWriter::push`].
pub fn write_force<W: Write + Seek>(w: W, cal: &Calibration, curve: &WriteCurve<'_>) -> Result<W> {
    cal.check()?;
    check_curve(curve, cal, 0)?;
    let mut zip = ZipWriter::new(w);
    let mut top = PropsOut::new();
    top.put("jpk-data-file", "spm-forcefile")
        .put("file-format-version", "2.0");
    top.nest("", &curve_header(curve, 0));
    file(&mut zip, "header.properties", &top.to_bytes(COMMENT))?;
    write_shared(&mut zip, cal)?;
    write_segments(&mut zip, "", curve, 0, cal)?;
    zip.finish().map_err(|e| io_error("(ZIP directory)", e))
}

/// Refuses a curve the file cannot hold.
fn check_curve(curve: &WriteCurve<'_>, cal: &Calibration, n: usize) -> Result<()> {
    let at = format!("curves[{n}]");
    if curve.segments.is_empty() {
        return Err(Error::param(&at, "a curve needs at least one segment"));
    }
    if !(curve.x_m.is_finite() && curve.y_m.is_finite()) {
        return Err(Error::param(&at, "the position must be finite"));
    }
    for (s, seg) in curve.segments.iter().enumerate() {
        let at = format!("{at}.segments[{s}]");
        let points = seg.force_n.len();
        if points == 0 || points != seg.height_m.len() {
            return Err(Error::param(
                &at,
                format!(
                    "{points} forces and {} heights: need as many of each, at least one",
                    seg.height_m.len()
                ),
            ));
        }
        if !(seg.duration_s.is_finite() && seg.duration_s > 0.0) {
            return Err(Error::param(
                &format!("{at}.duration_s"),
                format!("must be > 0 s (got {})", seg.duration_s),
            ));
        }
        for (col, v, range, unit) in [
            ("force_n", seg.force_n, cal.force_range_n, "N"),
            ("height_m", seg.height_m, cal.height_range_m, "m"),
        ] {
            if let Some(i) = v.iter().position(|x| !x.is_finite() || x.abs() > range) {
                return Err(Error::param(
                    &format!("{at}.{col}[{i}]"),
                    format!(
                        "{:e} {unit} is not finite or outside the encoder's range ±{range:e} {unit}",
                        v[i]
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// `<prefix>segments/S/` for every segment: the three channels and the segment header.
fn write_segments<W: Write + Seek>(
    zip: &mut ZipWriter<W>,
    prefix: &str,
    curve: &WriteCurve<'_>,
    n: usize,
    cal: &Calibration,
) -> Result<()> {
    dir(zip, &format!("{prefix}segments/"))?;
    for (s, seg) in curve.segments.iter().enumerate() {
        let d = format!("{prefix}segments/{s}/");
        dir(zip, &d)?;
        dir(zip, &format!("{d}channels/"))?;
        let ks = cal.spring_constant * cal.sensitivity;
        let volts = |f: f64| f / ks;
        let piezo = |h: f64| h / PIEZO_M_PER_V;
        let raw = [
            encode(
                seg.height_m.iter().map(|&h| piezo(h)),
                cal.piezo_volts_per_raw(),
            ),
            encode(seg.force_n.iter().map(|&f| volts(f)), cal.volts_per_raw()),
            encode(seg.height_m.iter().copied(), cal.height_step_m()),
        ];
        for ((name, _), bytes) in CHANNELS.iter().zip(&raw) {
            file(zip, &format!("{d}channels/{name}.dat"), bytes)?;
        }
        let header = segment_header(seg, n).to_bytes(COMMENT);
        file(zip, &format!("{d}segment-header.properties"), &header)?;
    }
    Ok(())
}

/// Big-endian `i32` samples `round(x / step)` (the values are range-checked, so the clamp
/// only guards the last rounding).
fn encode(values: impl Iterator<Item = f64>, step: f64) -> Vec<u8> {
    let (lo, hi) = (f64::from(i32::MIN), f64::from(i32::MAX));
    values
        .flat_map(|x| ((x / step).round().clamp(lo, hi) as i32).to_be_bytes())
        .collect()
}

/// `shared-data/` and its header.
fn write_shared<W: Write + Seek>(zip: &mut ZipWriter<W>, cal: &Calibration) -> Result<()> {
    dir(zip, "shared-data/")?;
    file(
        zip,
        "shared-data/header.properties",
        &shared(cal).to_bytes(COMMENT),
    )
}

/// A deflated file entry.
fn file<W: Write + Seek>(zip: &mut ZipWriter<W>, name: &str, bytes: &[u8]) -> Result<()> {
    let opts = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    zip.start_file(name, opts).map_err(|e| io_error(name, e))?;
    zip.write_all(bytes).map_err(|e| io_error(name, e.into()))
}

/// An explicit directory record, as JPK writes them (afmformats needs them, JPK.md §2).
fn dir<W: Write + Seek>(zip: &mut ZipWriter<W>, name: &str) -> Result<()> {
    zip.add_directory(name, SimpleFileOptions::default())
        .map_err(|e| io_error(name, e))
}

/// A ZIP error as [`Error::Io`] whose path is the entry being written.
fn io_error(entry: &str, e: zip::result::ZipError) -> Error {
    let source = match e {
        zip::result::ZipError::Io(e) => e,
        other => std::io::Error::other(other),
    };
    Error::Io {
        path: entry.into(),
        source,
    }
}
