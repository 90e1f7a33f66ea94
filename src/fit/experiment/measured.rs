//! A measured value with its standard uncertainty, as the critical-velocity and impact
//! experiments give their targets.

use serde::Serialize;

use crate::error::{Error, Result};

/// A measured value with its standard uncertainty.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Measured {
    /// Value [unit of the observable].
    pub value: f64,
    /// Standard uncertainty σ > 0 [same unit].
    pub sigma: f64,
}

impl Measured {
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
