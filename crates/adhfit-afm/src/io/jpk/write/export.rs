//! Fit curves ([`ForceCurve`]) written as JPK curves: the approach as an `extend` segment,
//! the retract as a `retract` one, and the measured height the reader turns back into the
//! same overlap. The reader's tip position is height + force / k and its h = −tip (JPK.md
//! §11, `io/jpk/read/format.rs`), so the height written is −h − force / k: the approach (h rising)
//! moves the tip toward the sample, its height falling, as in JPK's files.
//!
//! [`write_curve_map`] writes a map of curves made on the fly in two passes over them (the
//! first finds the encoder ranges, the second writes), so no more than one curve is ever in
//! memory.

use std::io::{Seek, Write};

use crate::afm::ForceCurve;
use crate::io::jpk::read::segment::Style;
use crate::io::jpk::write::archive_out::ForceMapWriter;
use crate::io::jpk::write::layout::{Calibration, MapLayout, WriteCurve, WriteSegment};
use adhfit_core::error::{Error, Result};

/// The measured height [m] JPK stores for overlap `h` [m] and force `force` [N] with spring
/// constant `k` [N/m]: −h − force / k (the inverse of the reader's h = −(height + force / k)).
pub(crate) fn jpk_height(h: f64, force: f64, k: f64) -> f64 {
    -h - force / k
}

/// A fit curve's JPK heights (owned), ready to be borrowed as a [`WriteCurve`].
#[derive(Clone, Debug, PartialEq)]
pub struct JpkHeights {
    /// Measured heights [m], approach then retract, one per point of the curve.
    pub height_m: Vec<f64>,
}

impl JpkHeights {
    /// The heights of `curve` for spring constant `k` [N/m].
    pub fn of(curve: &ForceCurve, k: f64) -> Self {
        let height_m = (curve.h.iter().zip(&curve.force))
            .map(|(&h, &f)| jpk_height(h, f, k))
            .collect();
        JpkHeights { height_m }
    }

    /// The two segments of `curve` (approach = extend, retract = retract), each lasting
    /// `segment_duration_s` [s].
    pub fn segments<'a>(
        &'a self,
        curve: &'a ForceCurve,
        segment_duration_s: f64,
    ) -> [WriteSegment<'a>; 2] {
        let rs = curve.retract_start;
        let seg = |style, r: std::ops::Range<usize>| WriteSegment {
            style,
            duration_s: segment_duration_s,
            force_n: &curve.force[r.clone()],
            height_m: &self.height_m[r],
        };
        [
            seg(Style::Extend, 0..rs),
            seg(Style::Retract, rs..curve.h.len()),
        ]
    }
}

/// What [`write_curve_map`] wrote.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapWritten {
    /// Curves written.
    pub curves: usize,
    /// The calibration and encoder ranges written (the largest |force| and |height| of the
    /// map); its steps are the resolution of the values read back.
    pub calibration: Calibration,
}

/// Writes a force map of `layout.len()` curves to `w`: curve N = `make(N)` at the centre of
/// cell (N mod ilength, N div ilength), written as two segments of `segment_duration_s` [s]
/// each, with spring constant `k` [N/m] and sensitivity `s` [m/V]. `make` is called twice for
/// every curve (a pass for the encoder ranges, then the writing pass) and must give the same
/// curve both times.
///
/// # Errors
/// Those of `make`, of [`ForceMapWriter`] (a calibration or layout out of range, a write
/// failure), [`Error::InvalidParameter`] if a curve has no approach or no retract, or if the
/// second pass gives a curve outside the first pass's ranges.
pub fn write_curve_map<W: Write + Seek>(
    w: W,
    k: f64,
    s: f64,
    layout: &MapLayout,
    segment_duration_s: f64,
    mut make: impl FnMut(usize) -> Result<ForceCurve>,
) -> Result<(W, MapWritten)> {
    let (mut force_max, mut height_max) = (0.0f64, 0.0f64);
    for n in 0..layout.len() {
        let c = make(n)?;
        check_segments(&c, n)?;
        let h = JpkHeights::of(&c, k);
        force_max = c.force.iter().fold(force_max, |m, x| m.max(x.abs()));
        height_max = h.height_m.iter().fold(height_max, |m, x| m.max(x.abs()));
    }
    let cal = Calibration {
        spring_constant: k,
        sensitivity: s,
        force_range_n: force_max.max(f64::MIN_POSITIVE.sqrt()),
        height_range_m: height_max.max(f64::MIN_POSITIVE.sqrt()),
    };
    let mut map = ForceMapWriter::new(w, &cal, layout)?;
    for n in 0..layout.len() {
        let c = make(n)?;
        check_segments(&c, n)?;
        let h = JpkHeights::of(&c, k);
        let (x_m, y_m) = layout.cell_centre(n % layout.ilength, n / layout.ilength);
        let segments = h.segments(&c, segment_duration_s);
        map.push(&WriteCurve {
            segments: &segments,
            x_m,
            y_m,
        })?;
    }
    let w = map.finish()?;
    Ok((
        w,
        MapWritten {
            curves: layout.len(),
            calibration: cal,
        },
    ))
}

/// Refuses a curve without an approach or a retract.
fn check_segments(c: &ForceCurve, n: usize) -> Result<()> {
    if c.retract_start == 0 || c.retract_start >= c.h.len() || c.force.len() != c.h.len() {
        return Err(Error::param(
            &format!("curves[{n}]"),
            format!(
                "needs an approach and a retract (retract_start = {}, {} points)",
                c.retract_start,
                c.h.len()
            ),
        ));
    }
    Ok(())
}
