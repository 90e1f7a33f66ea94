//! A curve an instrument reader read ([`InstrumentCurve`]): its columns in SI units as
//! afmformats gives them (force, height (measured), and where the file has them height
//! (piezo), time and the file's own tip position), its segments in order (approach, pause,
//! retract, as the file splits them), and the metadata the file holds; and the fit curve it
//! makes ([`InstrumentCurve::force_curve`]).

use crate::afm::{into_sample, turns_back, ForceCurve};
use crate::io::base::meta::ImagingMode;
use crate::io::text::columns::{height_curve, tip_position};
use crate::io::text::lines::Failure;

/// What a segment of an instrument curve is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SegmentKind {
    /// The tip moves towards the sample (JPK's `extend`).
    Approach,
    /// The piezo holds still (a dwell), or moves away from the surface without data a
    /// force–distance fit uses.
    Pause,
    /// The tip moves away from the sample.
    Retract,
}

impl SegmentKind {
    /// The name `adhfit info` gives it: `approach`, `pause`, `retract`.
    pub(crate) fn name(self) -> &'static str {
        match self {
            SegmentKind::Approach => "approach",
            SegmentKind::Pause => "pause",
            SegmentKind::Retract => "retract",
        }
    }

    /// The name `adhfit convert` writes in its `segment` column, as for JPK files: `extend`,
    /// `pause`, `retract`.
    pub(crate) fn style(self) -> &'static str {
        match self {
            SegmentKind::Approach => "extend",
            SegmentKind::Pause => "pause",
            SegmentKind::Retract => "retract",
        }
    }
}

/// One segment of an instrument curve: consecutive points of one kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Segment {
    /// What the segment is.
    pub kind: SegmentKind,
    /// Number of points.
    pub points: usize,
    /// Duration [s], where the file says.
    pub duration_s: Option<f64>,
}

impl Segment {
    /// The two segments of a curve of `approach` then `retract` points, durations unknown.
    pub(crate) fn approach_retract(approach: usize, retract: usize) -> Vec<Segment> {
        let seg = |kind, points| Segment {
            kind,
            points,
            duration_s: None,
        };
        vec![
            seg(SegmentKind::Approach, approach),
            seg(SegmentKind::Retract, retract),
        ]
    }
}

/// One curve of an instrument file, columns in SI units, approach then retract.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct InstrumentCurve {
    /// The file's curve number (afmformats' `enum`: AFM Workshop's `Point`, the group's
    /// number in an afmformats HDF5 export, 0 elsewhere).
    pub number: Option<usize>,
    /// What the curve measures, where the file says; `None`: force–distance.
    pub imaging_mode: Option<ImagingMode>,
    /// Spring constant [N/m] (the override if one is given); `None` if unknown.
    pub spring_constant: Option<f64>,
    /// Deflection sensitivity [m/V] (the override if one is given); `None` if unknown.
    pub sensitivity: Option<f64>,
    /// Position (x, y) [m] on the sample, where the file gives it.
    pub position: Option<(f64, f64)>,
    /// Grid index `[ix, iy]` on a map's grid.
    pub grid: Option<[usize; 2]>,
    /// The map's grid size `[nx, ny]`.
    pub grid_size: Option<[usize; 2]>,
    /// When the curve was recorded, as the file states it, written `YYYY-MM-DDTHH:MM:SS`
    /// (ISO 8601 local time, no zone: the files do not give one); `None` where it does not.
    pub recorded: Option<String>,
    /// Force [N].
    pub force: Vec<f64>,
    /// Height (measured) [m].
    pub height_measured: Vec<f64>,
    /// Height (piezo) [m], where the file has it.
    pub height_piezo: Option<Vec<f64>>,
    /// Time [s], where the file has it.
    pub time: Option<Vec<f64>>,
    /// The file's own tip position [m] (Chiaro: piezo − cantilever), where it has one.
    pub tip: Option<Vec<f64>>,
    /// The segments in the columns' order; their points add up to the columns' length.
    pub segments: Vec<Segment>,
}

impl InstrumentCurve {
    /// The tip position [m] of point `i`: the file's, else height (measured) + force / spring
    /// constant (afmformats' and nanite's convention), else the height itself.
    pub(crate) fn tip_at(&self, i: usize) -> f64 {
        match &self.tip {
            Some(t) => t[i],
            None => tip_position(self.height_measured[i], self.force[i], self.spring_constant),
        }
    }

    /// The kind of each point, in order (as many as the segments hold).
    pub(crate) fn kinds(&self) -> impl Iterator<Item = SegmentKind> + '_ {
        (self.segments.iter()).flat_map(|s| std::iter::repeat_n(s.kind, s.points))
    }

    /// Each segment's duration [s]: the file's, else from the time column where the file has
    /// one (points × the segment's mean sample interval, (t_last − t_first) · n / (n − 1), so
    /// that the durations of back-to-back segments add up to the recording's), else `None`.
    pub(crate) fn durations(&self) -> Vec<Option<f64>> {
        let mut start = 0;
        (self.segments.iter())
            .map(|s| {
                let range = start..start + s.points;
                start = range.end;
                let t = self.time.as_deref().and_then(|t| t.get(range));
                s.duration_s.or_else(|| match t {
                    Some([first, .., last]) => {
                        let n = s.points as f64;
                        Some((last - first) * n / (n - 1.0))
                    }
                    _ => None,
                })
            })
            .collect()
    }

    /// Splits a record the file gives no segments for (one approach of every point, as
    /// afmformats reads an Asylum wave without `Indexes`) at the turning point of its height
    /// (piezo, else measured): the approach up to it, the retract from it, as the instrument's
    /// own segments split such a curve, where the height comes back ([`turns_back`]); the
    /// durations shared by the points. A record that only approaches is left as it is.
    pub(crate) fn split_at_turn(&mut self) {
        let [only] = self.segments[..] else {
            return;
        };
        let height = self.height_piezo.as_ref().unwrap_or(&self.height_measured);
        if only.kind != SegmentKind::Approach || height.len() != only.points {
            return;
        }
        let Some(turn) = turns_back(&into_sample(height)) else {
            return;
        };
        let share = |points: usize| Segment {
            points,
            duration_s: only
                .duration_s
                .map(|d| d * points as f64 / only.points as f64),
            ..only
        };
        self.segments = vec![
            share(turn),
            Segment {
                kind: SegmentKind::Retract,
                ..share(only.points - turn)
            },
        ];
    }

    /// The fit curve: the approach then the retract points (pauses skipped), h = −tip position
    /// (flipped if that makes the approach move out of the sample, as the JPK reader does),
    /// every `stride`-th point. Not yet named.
    ///
    /// # Errors
    /// If the file says it is not a force–distance curve (creep compliance, stress
    /// relaxation), without the file's tip position and without a spring constant (the
    /// height needs the deflection correction), if an approach follows a retract, or if the
    /// curve fails the checks of [`ForceCurve::new`].
    pub(crate) fn force_curve(&self, stride: usize) -> Result<ForceCurve, Failure> {
        if let Some(mode) = self
            .imaging_mode
            .filter(|&m| m != ImagingMode::ForceDistance)
        {
            let names: Vec<&str> = self.segments.iter().map(|s| s.kind.name()).collect();
            return Err(format!(
                "is a {} curve (its imaging mode metadata; segments {}): force–distance \
                 fitting needs approach/retract segments, and this curve's information is in \
                 its pause; adhfit reads and shows it (adhfit info, adhfit convert) but does \
                 not fit it",
                mode.name(),
                names.join(", ")
            )
            .into());
        }
        if self.tip.is_none() && self.spring_constant.is_none() {
            return Err(
                "has no spring constant (the tip position is height + force / spring \
                        constant): give it with --spring-constant N_PER_M"
                    .into(),
            );
        }
        let n = self.force.len();
        let (mut h, mut force, mut retract_start) = (Vec::new(), Vec::new(), None);
        for (i, kind) in self.kinds().enumerate().take(n) {
            match (kind, retract_start) {
                (SegmentKind::Pause, _) => continue,
                (SegmentKind::Approach, Some(_)) => {
                    return Err("an approach segment follows a retract: a fit needs the \
                                approach before the retract"
                        .into())
                }
                (SegmentKind::Retract, None) => retract_start = Some(h.len()),
                _ => {}
            }
            h.push(-self.tip_at(i));
            force.push(self.force[i]);
        }
        let rs = retract_start.unwrap_or(h.len());
        let few = " (a fit needs an approach and a retract)";
        height_curve(h, force, rs, stride, self.spring_constant, few)
    }
}

/// The error for a file that lacks the calibration its deflection column needs.
pub(crate) fn missing_calibration(missing: &[&str], why: &str) -> Failure {
    let flags: Vec<String> = missing
        .iter()
        .map(|m| match *m {
            "spring constant" => "--spring-constant N_PER_M".to_string(),
            _ => "--sensitivity M_PER_V".to_string(),
        })
        .collect();
    Failure::Msg(format!(
        "lacks calibration: no {} ({why}); give {}",
        missing.join(" and no "),
        flags.join(" and ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pauses_are_skipped_and_the_retract_follows_the_approach() {
        let pause = Segment {
            kind: SegmentKind::Pause,
            points: 2,
            duration_s: Some(1.0),
        };
        let mut segments = Segment::approach_retract(6, 6);
        segments.insert(1, pause);
        // Tip position = height + force (k = 1): into the sample, a pause, out again.
        let approach = [6.0, 5.0, 4.0, 3.0, 2.0, 1.0];
        let retract: Vec<f64> = approach.iter().rev().copied().collect();
        let height: Vec<f64> = [&approach[..], &[0.5, 0.5], &retract].concat();
        let force: Vec<f64> = (height.iter()).map(|h| (2.0 - h).max(0.0)).collect();
        let force = [&force[..6], &[9.0, 9.0], &force[8..]].concat();
        let c = InstrumentCurve {
            spring_constant: Some(1.0),
            height_measured: height,
            force,
            segments,
            ..Default::default()
        };
        let f = c.force_curve(1).unwrap();
        assert_eq!(f.h.len(), 12);
        assert_eq!(f.retract_start, 6);
        assert!(!f.force.contains(&9.0));
        assert_eq!(c.durations(), [None, Some(1.0), None]);
        let timed = InstrumentCurve {
            time: Some((0..14).map(|i| 0.5 * i as f64).collect()),
            ..c.clone()
        };
        assert_eq!(timed.durations(), [Some(3.0), Some(1.0), Some(3.0)]);
        let back = InstrumentCurve {
            segments: vec![
                segments_of(SegmentKind::Retract),
                segments_of(SegmentKind::Approach),
            ],
            ..c
        };
        let e = back.force_curve(1).unwrap_err();
        assert!(matches!(e, Failure::Msg(m) if m.contains("follows a retract")));
    }

    fn segments_of(kind: SegmentKind) -> Segment {
        Segment {
            kind,
            points: 7,
            duration_s: None,
        }
    }
}
