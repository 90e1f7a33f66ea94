//! A curve an instrument reader read ([`InstrumentCurve`]): its columns in SI units as
//! afmformats gives them (force, height (measured), and where the file has them height
//! (piezo), time and the file's own tip position), where the retract starts, and the
//! metadata the file holds; and the fit curve it makes ([`InstrumentCurve::force_curve`]).

use crate::afm::{check, Columns, ForceCurve, Naming};
use crate::io::text::columns::{orient_tip, tip_position};
use crate::io::text::lines::Failure;

/// One curve of an instrument file, columns in SI units, approach then retract.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct InstrumentCurve {
    /// The file's curve number (afmformats' `enum`: AFM Workshop's `Point`, 0 elsewhere).
    pub number: Option<usize>,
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
    /// Index of the first retract point (afmformats' segment 1).
    pub retract_start: usize,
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

    /// The fit curve: h = −tip position (flipped if that makes the approach move out of the
    /// sample, as the JPK reader does), every `stride`-th point. Not yet named.
    ///
    /// # Errors
    /// Without the file's tip position and without a spring constant (the height needs the
    /// deflection correction), or if the curve fails the checks of [`ForceCurve::new`].
    pub(crate) fn force_curve(&self, stride: usize) -> Result<ForceCurve, Failure> {
        if self.tip.is_none() && self.spring_constant.is_none() {
            return Err(
                "has no spring constant (the tip position is height + force / spring \
                        constant): give it with --spring-constant N_PER_M"
                    .into(),
            );
        }
        let n = self.force.len();
        let mut h: Vec<f64> = (0..n).map(|i| -self.tip_at(i)).collect();
        let mut force = self.force.clone();
        let mut rs = self.retract_start.min(n);
        let stride = stride.max(1);
        if stride > 1 {
            let keep = |v: Vec<f64>| v.into_iter().step_by(stride).collect::<Vec<f64>>();
            (h, force, rs) = (keep(h), keep(force), rs.div_ceil(stride));
        }
        let tip_sign = if orient_tip(&mut h, Some(rs)) {
            1.0
        } else {
            -1.0
        };
        let naming = Naming {
            lines: &[],
            few: " (a fit needs an approach and a retract)",
            constant: " (column \"height (measured)\")",
        };
        check(&h, &force, rs, &naming).map_err(|b| Failure::Msg(b.message))?;
        Ok(ForceCurve {
            name: String::new(),
            h,
            force,
            retract_start: rs,
            spring_constant: self.spring_constant,
            lines: Vec::new(),
            columns: Some(Columns {
                distance: "height (measured)".into(),
                force: "force".into(),
            }),
            tip_sign: Some(tip_sign),
        })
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
