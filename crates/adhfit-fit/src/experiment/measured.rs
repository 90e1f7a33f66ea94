//! A measured value with its standard uncertainty, as the critical-velocity and impact
//! experiments give their targets.

use serde::Serialize;

use adhfit_core::error::{Error, Result};

/// A measured value with its standard uncertainty.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Measured {
    /// Value [unit of the observable].
    pub value: f64,
    /// Standard uncertainty σ > 0 [same unit].
    pub sigma: f64,
}

/// Relative σ of a critical sticking velocity given without one (`--vcrit V`, Python
/// `vcrit=V`): 1 %.
pub(crate) const CRITICAL_VELOCITY_RELATIVE_SIGMA: f64 = 0.01;

impl Measured {
    /// A critical sticking velocity v [m/s] ± σ [m/s]; without σ, σ =
    /// [`CRITICAL_VELOCITY_RELATIVE_SIGMA`] v. `what` names the setting in errors.
    pub fn critical_velocity(what: &str, value: f64, sigma: Option<f64>) -> Result<Self> {
        Measured::new(
            what,
            value,
            sigma.unwrap_or(CRITICAL_VELOCITY_RELATIVE_SIGMA * value),
        )
    }

    /// A value ± σ, checked (finite value, σ > 0).
    pub fn new(what: &str, value: f64, sigma: f64) -> Result<Self> {
        if !value.is_finite() {
            return Err(Error::setting(what, format!("value {value} is not finite")));
        }
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(Error::setting(
                what,
                format!("uncertainty must be > 0 (got {sigma})"),
            ));
        }
        Ok(Measured { value, sigma })
    }
}
