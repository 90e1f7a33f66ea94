//! Hertz fits of the shipped real JPK curves, timed as `adhfit fit CURVE --radius 5e-6
//! --poisson 0.5 --model hertz --free E` runs them: three free coordinates (E, the contact
//! point, the force baseline) on the approach segment.
//!
//! The sizes are three real curves at their own resolution (none decimated), as issue 15
//! compared adhfit with nanite: `fmt-jpk-fd_spot3-0192.jpk-force` (2000 approach points),
//! `force-save-example.jpk-force` (6000, the curve of the README's AFM quick start) and
//! `fmt-jpk-fd_flipsign_2015.05.22-15.31.49.352.jpk-force` (10 000). They are compiled into
//! the library (about 310 kB) so that the bench runs anywhere, and written to a scratch
//! directory to be read as the command line reads them. `scripts/nanite_compare.py` fits the
//! same files with nanite.
//!
//! The objective is built once through [`FitPlan`] and [`Prepared`], as the command line
//! builds it (reading, noise and contact-point estimates, fitting range); only the fit call
//! [`fit`] is timed, the figure the report's `effort.wall_time_s` gives for one run.

use serde::Serialize;

use crate::bench::scratch::Scratch;
use crate::bench::workprecision::{median_time, paired_median_times};
use adhfit::error::{Error, Result};
use adhfit::fit::{fit, FitModel, FitPlan, FitReport, Quantity};
use adhfit::io::ProbeSettings;

/// Probe radius [m] of the fits (an assumption: the files do not give it; README, AFM quick
/// start).
pub(super) const RADIUS_M: f64 = 5e-6;
/// Sample Poisson ratio [-] of the fits.
pub(super) const POISSON: f64 = 0.5;

/// A shipped real curve, compiled in.
#[derive(Clone, Copy, Debug)]
pub(super) struct RealCurve {
    /// File name under `data/jpk/`.
    pub file: &'static str,
    /// Points of its approach segment (the points a Hertz fit uses).
    pub approach_points: usize,
    /// The file's bytes.
    pub bytes: &'static [u8],
}

/// The three real curves, 2000, 6000 and 10 000 approach points.
pub(super) const REAL_CURVES: [RealCurve; 3] = [
    RealCurve {
        file: "fmt-jpk-fd_spot3-0192.jpk-force",
        approach_points: 2000,
        bytes: include_bytes!("../../data/jpk/fmt-jpk-fd_spot3-0192.jpk-force"),
    },
    RealCurve {
        file: "force-save-example.jpk-force",
        approach_points: 6000,
        bytes: include_bytes!("../../data/jpk/force-save-example.jpk-force"),
    },
    RealCurve {
        file: "fmt-jpk-fd_flipsign_2015.05.22-15.31.49.352.jpk-force",
        approach_points: 10000,
        bytes: include_bytes!(
            "../../data/jpk/fmt-jpk-fd_flipsign_2015.05.22-15.31.49.352.jpk-force"
        ),
    },
];

/// One timed Hertz fit (an entry of bench.json's `hertz`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct HertzFit {
    /// The file under `data/jpk/`.
    pub file: &'static str,
    /// Points that entered the fit.
    pub points: usize,
    /// Fitted Young's modulus E [Pa] of the sample (R = 5 µm, ν = 0.5).
    pub youngs_modulus_pa: f64,
    /// Fitted contact point [m] in the file's tip coordinates.
    pub contact_point_m: f64,
    /// Levenberg–Marquardt iterations of the fit.
    pub iterations: u64,
    /// Residual evaluations (f64).
    pub cost_evaluations: u64,
    /// Jacobian evaluations (dual numbers).
    pub gradient_evaluations: u64,
    /// Whether the fit converged.
    pub converged: bool,
    /// Median wall time [s] of the fit call.
    pub time_s: f64,
    /// Median wall time [s] of one f64 residual evaluation of the objective at the solution.
    pub residuals_s: f64,
    /// Median wall time [s] of one Jacobian evaluation (with its residuals; the row-major
    /// buffer the optimiser takes) at the solution.
    pub jacobian_s: f64,
}

impl HertzFit {
    /// The share of the fit's time its evaluations account for [-]: (residual evaluations ×
    /// their time + Jacobian evaluations × theirs) / the fit's time. Near 1 the time is in
    /// the evaluations (fewer or cheaper ones close a miss); well below 1 it is in the
    /// strategy around them.
    pub(crate) fn evaluation_share(&self) -> f64 {
        (self.cost_evaluations as f64 * self.residuals_s
            + self.gradient_evaluations as f64 * self.jacobian_s)
            / self.time_s
    }
}

/// The plan of `adhfit fit --radius 5e-6 --poisson 0.5 --model hertz --free E` (also the
/// plan of the QI map's fits).
pub(super) fn hertz_plan() -> FitPlan {
    FitPlan {
        probe: ProbeSettings {
            radius_m: Some(RADIUS_M),
            sample_poisson: Some(POISSON),
            ..ProbeSettings::default()
        },
        model: Some(FitModel::Hertz),
        free: vec![Quantity::E],
        ..FitPlan::default()
    }
}

/// Fits each of [`REAL_CURVES`] once for its figures, then times the fit call for `budget`
/// seconds (at least 5 runs) and keeps the median; also the objective's residuals and
/// Jacobian at the solution (a fifth of `budget`), to tell how much of the fit they take.
///
/// # Errors
/// The scratch directory cannot be written, or a curve cannot be read or fitted.
pub(super) fn hertz_fits(budget: f64) -> Result<Vec<HertzFit>> {
    let dir = Scratch::new()?;
    let plan = hertz_plan();
    let prepared = plan.prepare()?;
    let mut out = Vec::with_capacity(REAL_CURVES.len());
    for c in REAL_CURVES {
        let path = dir.write(c.file, c.bytes)?;
        let (obj, opts) = prepared.objective_for(prepared.read(&[path])?)?;
        let report = fit(&obj, &opts)?;
        let e = modulus(&report)
            .ok_or_else(|| Error::Fit(format!("{}: the Hertz fit reports no E", c.file)))?;
        let contact = report
            .nuisance
            .first()
            .map_or(f64::NAN, |(_, n)| n.contact_point.tip_position_m);
        let time_s = median_time(budget, || fit(&obj, &opts));
        let u = &report.solution;
        let (residuals_s, jacobian_s) =
            paired_median_times(budget / 5.0, || obj.residuals(u), || obj.jacobian_rows(u));
        out.push(HertzFit {
            file: c.file,
            points: obj.rows(),
            youngs_modulus_pa: e,
            contact_point_m: contact,
            iterations: report.effort.iterations,
            cost_evaluations: report.effort.cost_evaluations,
            gradient_evaluations: report.effort.gradient_evaluations,
            converged: report.converged,
            time_s,
            residuals_s,
            jacobian_s,
        });
    }
    Ok(out)
}

/// The Young's modulus E [Pa] a Hertz fit's report gives, if it gives one.
pub(super) fn modulus(report: &FitReport) -> Option<f64> {
    (report.parameters.iter())
        .find(|(n, _)| n == Quantity::E.name())
        .map(|(_, e)| e.value)
}

/// The median time [s] of the fit of the real curve with `approach_points` points, if
/// `fits` holds it.
pub(super) fn time_at(fits: &[HertzFit], approach_points: usize) -> Option<f64> {
    let file = REAL_CURVES
        .iter()
        .find(|c| c.approach_points == approach_points)?
        .file;
    fits.iter().find(|f| f.file == file).map(|f| f.time_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_evaluations_share_is_their_summed_time_over_the_fit() {
        let h = HertzFit {
            file: "x",
            points: 6000,
            youngs_modulus_pa: 1.0,
            contact_point_m: 0.0,
            iterations: 9,
            cost_evaluations: 10,
            gradient_evaluations: 5,
            converged: true,
            time_s: 40e-3,
            residuals_s: 1e-3,
            jacobian_s: 2e-3,
        };
        // (10 × 1 ms + 5 × 2 ms) / 40 ms.
        approx::assert_relative_eq!(h.evaluation_share(), 0.5, max_relative = 1e-12);
    }

    #[test]
    fn sizes_name_their_curves() {
        let fit = |file, time_s| HertzFit {
            file,
            points: 0,
            youngs_modulus_pa: 1.0,
            contact_point_m: 0.0,
            iterations: 0,
            cost_evaluations: 0,
            gradient_evaluations: 0,
            converged: true,
            time_s,
            residuals_s: 0.0,
            jacobian_s: 0.0,
        };
        let fits = [fit(REAL_CURVES[1].file, 3.0), fit(REAL_CURVES[0].file, 2.0)];
        approx::assert_relative_eq!(time_at(&fits, 2000).unwrap(), 2.0);
        approx::assert_relative_eq!(time_at(&fits, 6000).unwrap(), 3.0);
        assert_eq!(time_at(&fits, 10000), None);
        assert_eq!(time_at(&fits, 1234), None);
    }
}
