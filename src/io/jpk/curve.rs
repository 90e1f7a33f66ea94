//! A single-curve JPK file (`.jpk-force`, JPK.md §§2, 4, 10): the archive's hierarchy, its
//! segments `segments/0/`, `segments/1/`, … read in order with their properties resolved, and the
//! curve's calibration (segment 0's, as afmformats' metadata merge gives).

use std::path::Path;

use crate::error::Result;
use crate::io::format::ReadOptions;
use crate::io::jpk::archive::Archive;
use crate::io::jpk::properties::{parse, Raw};
use crate::io::jpk::resolve::{resolve, Overrides, Sources};
use crate::io::jpk::segment::{self, Place, Segment};
use crate::io::lines::Failure;

/// The largest `.properties` entry read [bytes] (real headers are below 100 kB).
const MAX_HEADER: u64 = 16 << 20;

/// One JPK force curve as afmformats reads it: every segment in order, pauses included.
#[derive(Clone, Debug, PartialEq)]
pub struct JpkCurve {
    /// Spring constant [N/m] (segment 0's; the override if one is given).
    pub spring_constant: f64,
    /// Sensitivity [m/V] (segment 0's).
    pub sensitivity: f64,
    /// The segments, S = 0, 1, ….
    pub segments: Vec<Segment>,
}

/// Reads a single-curve JPK file (`.jpk-force`, `.jpk-qi-series`): every segment, with
/// `opts.spring_constant` replacing the file's spring constant (JPK.md §8).
///
/// # Errors
/// [`crate::Error::Io`] if the file cannot be opened; [`crate::Error::Parse`] naming the file
/// and the entry inside it if it is not a readable archive, is a map, lacks a key or channel,
/// has a `.dat` that does not match its header, or has no spring constant or sensitivity (the
/// message says how to give the spring constant).
pub fn read_jpk_force(path: &Path, opts: &ReadOptions) -> Result<JpkCurve> {
    read(path, opts).map_err(|e| e.at(path))
}

/// [`read_jpk_force`] with the error not yet tied to the path.
pub(crate) fn read(path: &Path, opts: &ReadOptions) -> std::result::Result<JpkCurve, Failure> {
    let mut zip = Archive::open(path)?;
    if !zip.has_dir("segments/") {
        let why = match zip.has_dir("index/") {
            true => "a force map or QI map (index/N/ folders); maps are not read yet",
            false => "no segments/ folder (not a JPK force file)",
        };
        return Err(format!("holds {why}").into());
    }
    let top = properties(&mut zip, "header.properties")?;
    let shared = match zip.has("shared-data/header.properties") {
        true => properties(&mut zip, "shared-data/header.properties")?,
        false => Raw::new(),
    };
    let over = Overrides {
        spring_constant: opts.spring_constant,
        sensitivity: None,
    };
    let (mut segments, mut start) = (Vec::new(), 0.0);
    while zip.has_dir(&format!("segments/{}/", segments.len())) {
        let index = segments.len();
        let dir = format!("segments/{index}/");
        let header = format!("{dir}segment-header.properties");
        let seg = properties(&mut zip, &header)?;
        let src = Sources {
            curve: &top,
            segment: &seg,
            shared: &shared,
            top: &top,
        };
        let p = resolve(&src, over);
        let at = Place {
            dir: &dir,
            index,
            start,
        };
        let s = segment::read(&mut zip, &at, &p).map_err(|e| match e {
            Failure::Msg(m) if !m.starts_with("entry ") => {
                Failure::Msg(format!("entry {header}: {m}"))
            }
            other => other,
        })?;
        start += s.duration;
        segments.push(s);
    }
    let first = segments.first().ok_or("no segments/0/ folder")?;
    Ok(JpkCurve {
        spring_constant: first.spring_constant,
        sensitivity: first.sensitivity,
        segments,
    })
}

/// The parsed `.properties` entry `name`.
fn properties(zip: &mut Archive, name: &str) -> std::result::Result<Raw, Failure> {
    let bytes = zip.read(name, MAX_HEADER)?;
    parse(&bytes).map_err(|e| Failure::Msg(format!("entry {name}: {e}")))
}
