//! A file of curves, whatever its format: [`CurveFile`] opens it once and gives the number of
//! curves, each curve's metadata ([`CurveMeta`], what `adhfit info` prints) and each curve as
//! a fit curve, one at a time. A JPK map is never read whole: a curve is read when it is
//! asked for, from any thread, so a batch over a 128 × 128 map holds a few curves at a time.
//! Text formats (one curve per file) are read when opened.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::afm::ForceCurve;
use crate::io::format::{ReadOptions, TextCurve};
use crate::io::jpk::format::{force_curve, style_name};
use crate::io::jpk::{ImagingMode, JpkFile, JpkInfo};
use crate::io::lines::Failure;
use adhfit_core::error::{Error, Result};

/// The metadata of one curve of a file (JSON keys as `adhfit info --json` writes them; other
/// tools read them).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CurveMeta {
    /// The curve's 0-based position in the file (what `--curve` selects).
    pub index: usize,
    /// JPK's curve number (the folder N of `index/N/`; sparse in extracts); `null` for text
    /// formats.
    pub number: Option<usize>,
    /// Spring constant [N/m] (the override if one is given); `null` if unknown.
    pub spring_constant_n_m: Option<f64>,
    /// Deflection sensitivity [m/V] (the override if one is given); `null` if unknown.
    pub sensitivity_m_v: Option<f64>,
    /// Position x [m] on the sample; `null` if unknown.
    pub x_m: Option<f64>,
    /// Position y [m] on the sample; `null` if unknown.
    pub y_m: Option<f64>,
    /// Grid index `[ix, iy]` on a map's grid; `null` outside maps.
    pub grid: Option<[usize; 2]>,
    /// `force-distance`, `creep-compliance` or `stress-relaxation` (JPK files); `null` for
    /// text formats (force–distance by construction).
    pub imaging_mode: Option<&'static str>,
    /// The segments in order.
    pub segments: Vec<SegmentMeta>,
}

/// One segment of a curve.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SegmentMeta {
    /// `extend`, `pause` or `retract` (JPK's names; text formats: `approach`, `retract`).
    pub name: String,
    /// Number of points.
    pub points: usize,
    /// Duration [s]; `null` where the file does not say.
    pub duration_s: Option<f64>,
}

impl CurveMeta {
    /// The metadata of JPK curve `index` from its headers.
    fn from_jpk(index: usize, info: &JpkInfo) -> Self {
        CurveMeta {
            index,
            number: Some(info.number),
            spring_constant_n_m: info.spring_constant,
            sensitivity_m_v: info.sensitivity,
            x_m: info.position.map(|p| p.0),
            y_m: info.position.map(|p| p.1),
            grid: info.grid.map(|(x, y)| [x, y]),
            imaging_mode: Some(info.imaging_mode().name()),
            segments: (info.segments.iter())
                .map(|s| SegmentMeta {
                    name: style_name(s.style).into(),
                    points: s.points,
                    duration_s: Some(s.duration),
                })
                .collect(),
        }
    }

    /// The metadata of a text curve: its spring constant, what its file says (sensitivity,
    /// position, grid index, durations, imaging mode), approach and retract.
    fn from_text(index: usize, t: &TextCurve) -> Self {
        let (c, m) = (&t.curve, &t.meta);
        let seg = |name: &str, points, duration_s| SegmentMeta {
            name: name.into(),
            points,
            duration_s,
        };
        CurveMeta {
            index,
            number: None,
            spring_constant_n_m: c.spring_constant,
            sensitivity_m_v: m.sensitivity,
            x_m: m.x,
            y_m: m.y,
            grid: m.grid,
            imaging_mode: m.imaging_mode.map(ImagingMode::name),
            segments: vec![
                seg("approach", c.retract_start.min(c.h.len()), m.approach_s),
                seg(
                    "retract",
                    c.h.len().saturating_sub(c.retract_start),
                    m.retract_s,
                ),
            ],
        }
    }
}

/// What a [`CurveFile`] holds.
enum Content {
    /// A JPK file: curves read on demand.
    Jpk(Box<JpkFile>),
    /// A text format's curves with their metadata, read when opened.
    Text {
        format: &'static str,
        curves: Vec<TextCurve>,
    },
}

/// An open file of curves.
pub struct CurveFile {
    path: PathBuf,
    content: Content,
    stride: usize,
}

impl CurveFile {
    /// Opens `path` with `opts` (spring constant and sensitivity overrides, stride). The format
    /// is chosen as [`crate::io::read_curves`] chooses it.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read; [`Error::Parse`] naming the file (and line,
    /// or archive entry) if it is not a curve file or is malformed;
    /// [`Error::InvalidParameter`] if an override is not positive and finite.
    pub fn open(path: &Path, opts: &ReadOptions) -> Result<Self> {
        crate::io::registry::check_options(opts)?;
        let content = match crate::io::registry::is_archive(path)? {
            true => Content::Jpk(Box::new(JpkFile::open(path, opts)?)),
            false => {
                let (format, curves) = crate::io::registry::read_text(path, opts)?;
                Content::Text { format, curves }
            }
        };
        Ok(CurveFile {
            path: path.to_path_buf(),
            content,
            stride: opts.stride,
        })
    }

    /// The path as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The format's name: `jpk-force`, `jpk-force-map`, `jpk-qi-data`, `jpk-qi-series`,
    /// `afm-tab` or `csv`.
    pub fn format(&self) -> &'static str {
        match &self.content {
            Content::Jpk(j) => j.kind().name(),
            Content::Text { format, .. } => format,
        }
    }

    /// The number of curves.
    pub fn len(&self) -> usize {
        match &self.content {
            Content::Jpk(j) => j.len(),
            Content::Text { curves, .. } => curves.len(),
        }
    }

    /// Whether the file holds no curve.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The JPK file, if it is one (for its raw segments: [`JpkFile`]).
    pub fn jpk(&self) -> Option<&JpkFile> {
        match &self.content {
            Content::Jpk(j) => Some(j),
            Content::Text { .. } => None,
        }
    }

    /// The name of curve `i`: the path as given, with `#i` if the file holds several.
    pub fn name(&self, i: usize) -> String {
        match self.len() {
            1 => self.path.display().to_string(),
            _ => format!("{}#{i}", self.path.display()),
        }
    }

    /// The metadata of curve `i` (JPK: from the headers only, no data read).
    ///
    /// # Errors
    /// [`Error::Parse`] naming the file and entry if a header is missing or malformed, or `i`
    /// is past the last curve.
    pub fn meta(&self, i: usize) -> Result<CurveMeta> {
        match &self.content {
            Content::Jpk(j) => {
                let info = j.info(i).map_err(|e| e.at(&self.path))?;
                Ok(CurveMeta::from_jpk(i, &info))
            }
            Content::Text { curves, .. } => {
                let c = curves.get(i).ok_or_else(|| self.no_curve(i))?;
                Ok(CurveMeta::from_text(i, c))
            }
        }
    }

    /// Curve `i` as a fit curve, named by [`CurveFile::name`].
    ///
    /// # Errors
    /// [`Error::Parse`] naming the file (and entry) if the curve cannot be read or fails the
    /// checks of [`ForceCurve::new`], or is not a force–distance curve (a JPK curve's pauses,
    /// or a text curve's recorded imaging mode, say so), or `i` is past the last.
    pub fn curve(&self, i: usize) -> Result<ForceCurve> {
        self.curve_and_raw(i).map(|(c, _)| c)
    }

    /// Curve `i` as [`CurveFile::curve`] gives it, with the raw JPK curve it was made from
    /// (every segment and channel; `None` for text files), from one decoding.
    ///
    /// # Errors
    /// As [`CurveFile::curve`].
    pub fn curve_and_raw(
        &self,
        i: usize,
    ) -> Result<(ForceCurve, Option<crate::io::jpk::JpkCurve>)> {
        let (mut c, raw) = match &self.content {
            Content::Jpk(j) => {
                let read = || {
                    let raw = j.curve(i)?;
                    Ok((force_curve(&raw, self.stride)?, Some(raw)))
                };
                read().map_err(|e| self.in_curve(e, i))?
            }
            Content::Text { curves, .. } => {
                let t = curves.get(i).ok_or_else(|| self.no_curve(i))?;
                match t.meta.imaging_mode {
                    Some(m) if m != ImagingMode::ForceDistance => {
                        let msg = format!(
                            "is a {} curve (its imaging_mode metadata): force–distance fitting \
                             needs extend/retract segments, and this curve's information is in \
                             its pause; adhfit reads and shows it (adhfit info, adhfit convert) \
                             but does not fit it",
                            m.name()
                        );
                        return Err(self.in_curve(msg.into(), i));
                    }
                    _ => (t.curve.clone(), None),
                }
            }
        };
        c.name = self.name(i);
        Ok((c, raw))
    }

    /// Text curve `i` as read (whatever its imaging mode), `None` for JPK files.
    pub(crate) fn text_curve(&self, i: usize) -> Option<&ForceCurve> {
        match &self.content {
            Content::Jpk(_) => None,
            Content::Text { curves, .. } => curves.get(i).map(|t| &t.curve),
        }
    }

    /// The raw JPK curve `i` (every segment and channel), if the file is a JPK file.
    ///
    /// # Errors
    /// As [`CurveFile::curve`].
    pub fn jpk_curve(&self, i: usize) -> Option<Result<crate::io::jpk::JpkCurve>> {
        let j = self.jpk()?;
        Some(j.curve(i).map_err(|e| self.in_curve(e, i)))
    }

    /// `e` tied to the file, naming the curve if the file holds several.
    fn in_curve(&self, e: Failure, i: usize) -> Error {
        match (e, self.len()) {
            (Failure::Msg(m), n) if n > 1 => Failure::Msg(format!("curve {i}: {m}")).at(&self.path),
            (e, _) => e.at(&self.path),
        }
    }

    /// The error for a curve index past the last.
    pub(crate) fn no_curve(&self, i: usize) -> Error {
        let n = self.len();
        Failure::from(format!(
            "has {n} curves (0 to {}), no curve {i}",
            n.saturating_sub(1)
        ))
        .at(&self.path)
    }
}
