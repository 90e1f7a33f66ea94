//! A critical sticking velocity as an experiment: the prediction v_c of eq. 5, which fixes only
//! the work of adhesion W (docs/model.md §4).

use crate::experiment::measured::Measured;
use crate::experiment::measurement::{Clues, Context, Measurement, PointColumns, Values};
use adhfit_core::contact::Params;
use adhfit_core::error::Result;
use adhfit_core::real::Real;

/// The [`Measurement`] view of a measured critical velocity v ± σ [m/s].
#[derive(Clone, Copy, Debug)]
pub(crate) struct CriticalVelocity<'a>(pub &'a Measured);

impl Measurement for CriticalVelocity<'_> {
    fn kind_name(&self) -> &'static str {
        "critical_velocity"
    }

    fn check(&self) -> std::result::Result<(), String> {
        match self.0.value <= 0.0 {
            true => Err(format!(
                "critical velocity must be > 0 (got {})",
                self.0.value
            )),
            false => Ok(()),
        }
    }

    fn values(&self, w: f64) -> Values {
        Values {
            data: vec![self.0.value],
            scale: vec![w / self.0.sigma],
            nuisance_scales: Vec::new(),
            noise: None,
            noise_estimate: None,
        }
    }

    fn predict<T: Real>(
        &self,
        _ctx: &Context<'_>,
        p: &Params<T>,
        _nuis: &[T],
        out: &mut Vec<T>,
    ) -> Result<()> {
        out.push(p.critical_velocity());
        Ok(())
    }

    /// The critical velocity fixes W directly: W = m v²/2 (eq. 5).
    fn clues(&self, _noise: f64, base: &Params<f64>) -> Clues {
        let v = self.0.value;
        Clues {
            w_exact: Some(0.5 * base.m_eff * v * v),
            ..Clues::default()
        }
    }

    fn columns(&self, _i: usize, _nuisance: &[f64]) -> PointColumns {
        PointColumns {
            segment: String::new(),
            x: String::new(),
            x_unit: "",
            overlap: String::new(),
            unit: "m/s",
        }
    }

    fn rms_unit(&self) -> &'static str {
        "m/s"
    }

    fn only_work_of_adhesion(&self) -> bool {
        true
    }
}
