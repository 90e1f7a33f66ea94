//! The force–distance curve: overlaps and forces split into approach and retract, and the
//! invariants every curve satisfies (equal lengths, finite values, enough points per segment,
//! a moving h), whether it was read, synthesised or built in memory. Reading and writing
//! files is in [`crate::io`].
//!
//! Conventions are the model's: the overlap `h` [m] grows as the probe pushes into the sample
//! (its zero, the contact point, is not known and is fitted); the force [N] is positive when
//! repulsive.

use serde::{Deserialize, Serialize};

use adhfit_core::error::{Error, Result};

/// Minimum number of points in each segment (approach and retract).
pub const MIN_POINTS: usize = 5;

/// One measured (or synthetic) force–distance curve in SI units, in the model's convention.
/// Serialisable (every field, bit for bit through `serde_json`'s `float_roundtrip`), so that
/// front ends can move curves between processes (the Python bindings pickle them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForceCurve {
    /// Display name (the file name as given).
    pub name: String,
    /// Overlap h [m] in data coordinates: grows as the probe pushes into the sample; the contact
    /// point (h = 0) is not known yet (a fit shifts it).
    pub h: Vec<f64>,
    /// Normal force [N], positive = repulsive (pushing), negative = attractive.
    pub force: Vec<f64>,
    /// Index of the first retract point: `h[..retract_start]` is the approach, the rest the
    /// retract.
    pub retract_start: usize,
    /// Cantilever spring constant [N/m] if known from metadata (afmformats) or given.
    pub spring_constant: Option<f64>,
    /// 1-based line number in the file of each point (for messages); empty for in-memory curves.
    pub lines: Vec<usize>,
    /// The file's columns the distance and the force came from (for messages); `None` for
    /// in-memory curves.
    pub columns: Option<Columns>,
    /// How the file's tip position relates to the overlap: tip = `tip_sign` · h [m] (±1),
    /// for files that give a tip position (JPK/afmformats "tip position" = height + F/k,
    /// nanite's convention; a separation column); `None` for files that give overlaps
    /// directly and for in-memory curves, whose reports take tip = −h
    /// ([`ForceCurve::tip_position`]).
    pub tip_sign: Option<f64>,
}

/// The columns of a curve file that a curve was read from, as the header names them (with
/// their units, e.g. `h_nm`, `force_nN`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Columns {
    /// The distance column.
    pub distance: String,
    /// The force column.
    pub force: String,
}

impl ForceCurve {
    /// Builds a curve from overlaps `h` [m] and forces `force` [N]; `h[..retract_start]` is the
    /// approach, the rest the retract. One of the two may be empty (an approach-only or a
    /// retract-only curve, which a fit of that segment alone uses).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if the lengths differ, a value is not finite, a segment has
    /// fewer than [`MIN_POINTS`] points (but none), both are empty, or a segment's `h` does not
    /// change.
    pub fn new(
        name: impl Into<String>,
        h: Vec<f64>,
        force: Vec<f64>,
        retract_start: usize,
    ) -> Result<Self> {
        let few = format!(" (retract_start = {retract_start}, {} points)", h.len());
        let naming = Naming {
            lines: &[],
            few: &few,
            constant: "",
        };
        check(&h, &force, retract_start, &naming).map_err(|b| Error::param(b.field, b.message))?;
        let (name, spring_constant, lines) = (name.into(), None, Vec::new());
        Ok(Self {
            name,
            h,
            force,
            retract_start,
            spring_constant,
            lines,
            columns: None,
            tip_sign: None,
        })
    }

    /// The tip position [m] of the data position `h` [m]: `tip_sign` · h, or −h where the
    /// curve has no tip coordinate (overlaps grow into the sample, tip positions away from it).
    pub fn tip_position(&self, h: f64) -> f64 {
        self.tip_sign.unwrap_or(-1.0) * h
    }

    /// The approach segment: (overlap [m], force [N]).
    pub fn approach(&self) -> (&[f64], &[f64]) {
        let n = self.retract_start;
        (split(&self.h, n).0, split(&self.force, n).0)
    }

    /// The retract segment: (overlap [m], force [N]).
    pub fn retract(&self) -> (&[f64], &[f64]) {
        let n = self.retract_start;
        (split(&self.h, n).1, split(&self.force, n).1)
    }

    /// The segment the curve lacks (an approach-only or retract-only measurement), if any.
    pub fn missing_segment(&self) -> Option<Segments> {
        match (self.retract_start == 0, self.retract_start >= self.h.len()) {
            (true, _) => Some(Segments::Approach),
            (_, true) => Some(Segments::Retract),
            _ => None,
        }
    }
}

/// `v` split at `n` (all of `v` and nothing if `n` is past the end).
fn split(v: &[f64], n: usize) -> (&[f64], &[f64]) {
    v.split_at_checked(n).unwrap_or((v, &[]))
}

/// The smallest and largest value of `v` (+∞, −∞ if empty).
pub fn min_max(v: &[f64]) -> (f64, f64) {
    let init = (f64::INFINITY, f64::NEG_INFINITY);
    v.iter().fold(init, |(lo, hi), &x| (lo.min(x), hi.max(x)))
}

/// How the messages of [`check`] name the points, and what they add for the reader.
pub(crate) struct Naming<'a> {
    /// The file line of each point; empty: points are named by index.
    pub lines: &'a [usize],
    /// Appended to the message about a segment with too few points.
    pub few: &'a str,
    /// Appended to the messages about a constant h.
    pub constant: &'a str,
}

/// A broken invariant: the field it concerns and the message.
pub(crate) struct Broken {
    /// `h`, `force` or `retract_start`.
    pub field: &'static str,
    /// What is wrong, naming the points.
    pub message: String,
}

/// The invariants of a curve with overlaps `h`, forces `f` and the retract from index `rs`.
pub(crate) fn check(
    h: &[f64],
    f: &[f64],
    rs: usize,
    naming: &Naming<'_>,
) -> std::result::Result<(), Broken> {
    let broken = |field, message| Err(Broken { field, message });
    let at = |i: usize| match naming.lines.get(i) {
        Some(l) => format!("line {l}"),
        None => format!("point {i}"),
    };
    if h.len() != f.len() {
        return broken(
            "force",
            format!("{} force values for {} overlaps", f.len(), h.len()),
        );
    }
    for (field, v) in [("h", h), ("force", f)] {
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return broken(field, format!("{}: {field} = {x} is not finite", at(i)));
        }
    }
    let (lo, hi) = min_max(h);
    if hi <= lo && h.len() > 1 {
        let (moves, span) = (
            naming.constant,
            format!(" ({} to {})", at(0), at(h.len() - 1)),
        );
        let msg = format!(
            "the curve{span} does not move: h is constant{moves}; is this the distance column?"
        );
        return broken("h", msg);
    }
    let (approach, retract) = split(h, rs);
    let n0 = approach.len();
    // One segment may be missing (an approach-only or retract-only measurement, fitted with
    // that segment alone), not both.
    let one_empty = approach.is_empty() != retract.is_empty();
    for (seg, s, start) in [("approach", approach, 0), ("retract", retract, n0)] {
        let span = match s.len() {
            0 => String::new(),
            n => format!(" ({} to {})", at(start), at(start + n - 1)),
        };
        let n = s.len();
        if n == 0 && one_empty {
            continue;
        }
        if n < MIN_POINTS {
            let msg = format!("the {seg} has {n} points{span}, at least {MIN_POINTS} are needed");
            return broken("retract_start", msg + naming.few);
        }
        let (lo, hi) = min_max(s);
        if hi <= lo {
            let msg = format!(
                "the {seg}{span} does not move: h is constant{}",
                naming.constant
            );
            return broken("h", msg);
        }
    }
    Ok(())
}

/// Which segments of a curve a fit uses (or a tool selects).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Segments {
    /// Approach and retract.
    #[default]
    Both,
    /// The approach only.
    Approach,
    /// The retract only.
    Retract,
}

impl std::str::FromStr for Segments {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "both" | "all" => Ok(Segments::Both),
            "approach" | "extend" => Ok(Segments::Approach),
            "retract" => Ok(Segments::Retract),
            _ => Err(Error::setting(
                "",
                format!("segment \"{s}\": use approach, retract or both"),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_validates() {
        let h: Vec<f64> = (0..10).map(f64::from).collect();
        let mut c = ForceCurve::new(String::from("ok"), h.clone(), h.clone(), 5).unwrap();
        let mut nan = h.clone();
        nan[7] = f64::NAN;
        for (h2, f2, rs, want) in [
            (h.clone(), vec![0.0; 9], 5, "force: 9 force values for 10"),
            (
                h.clone(),
                h.clone(),
                4,
                "approach has 4 points (point 0 to point 3)",
            ),
            (vec![], vec![], 0, "approach has 0 points, at least 5"),
            (h.clone(), h.clone(), 7, "retract has 3 points"),
            (
                vec![1.0; 10],
                h.clone(),
                5,
                "h: the curve (point 0 to point 9) does not move",
            ),
            (
                [1.0, 1.0, 1.0, 1.0, 1.0, 5.0, 4.0, 3.0, 2.0, 1.0].to_vec(),
                h.clone(),
                5,
                "h: the approach (point 0 to point 4) does not move",
            ),
            (nan, h.clone(), 5, "h: point 7: h = NaN is not finite"),
        ] {
            let e = ForceCurve::new("x", h2, f2, rs).unwrap_err();
            let ok = matches!(e, Error::InvalidParameter { .. }) && e.to_string().contains(want);
            assert!(ok, "{e}");
        }
        c.retract_start = 100;
        assert_eq!((c.approach().0.len(), c.retract().0.len()), (10, 0));
        // One segment alone is a curve (fitted with that segment only).
        let only = ForceCurve::new("a", h.clone(), h.clone(), 10).unwrap();
        assert_eq!(only.missing_segment(), Some(Segments::Retract));
        let back: Vec<f64> = h.iter().rev().copied().collect();
        let only = ForceCurve::new("r", back.clone(), back, 0).unwrap();
        assert_eq!(only.missing_segment(), Some(Segments::Approach));
        assert_eq!(c.missing_segment(), Some(Segments::Retract));
    }
}
