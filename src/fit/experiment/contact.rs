//! How a force curve's contact point enters its fit ([`ContactSettings`]): the estimator
//! (`--contact-point`, [`ContactPointMethod`]), a user's start value (`--initial
//! contact_offset=`), and whether the fitting range is measured from the estimate or follows
//! the fitted contact point (`--range-from`, [`RangeFrom`]); and where the reported estimate
//! came from ([`ContactPointSource`]).
//!
//! A start value is the user's estimate: it replaces the method's contact point both as the
//! start of the contact offset and as the reference of the fitting range (with
//! `--range-from estimate`), while the baseline still comes from the method.

use serde::Serialize;

pub use crate::afm::contact_point::{ContactEstimate, ContactPointMethod, RangeFrom};

/// The contact-point settings of one curve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactSettings {
    /// How the contact point is estimated from the data (default `deviation`).
    pub method: ContactPointMethod,
    /// The user's start value of the contact offset [m] in data coordinates (the report's
    /// `contact_offset`); `None`: the method's estimate.
    pub start: Option<f64>,
    /// Whether the fitting range is measured from the estimate (default) or follows the
    /// fitted contact point and baseline.
    pub range_from: RangeFrom,
}

impl ContactSettings {
    /// Where the reported estimate comes from: the user's start value, else the method.
    pub fn source(&self) -> ContactPointSource {
        match (self.start, self.method) {
            (Some(_), _) => ContactPointSource::Given,
            (None, ContactPointMethod::Deviation) => ContactPointSource::Deviation,
            (None, ContactPointMethod::Gradient) => ContactPointSource::Gradient,
            (None, ContactPointMethod::Piecewise) => ContactPointSource::Piecewise,
        }
    }

    /// Whether the start and the range come from the default estimate alone (the deviation
    /// method, no start value): the fit behaves as it did before these settings existed.
    pub fn is_default_estimate(&self) -> bool {
        self.start.is_none() && self.method == ContactPointMethod::Deviation
    }
}

/// Where a curve's contact-point estimate came from, as the report names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactPointSource {
    /// The deviation-from-baseline (or jump-in) estimate.
    Deviation,
    /// The gradient zero crossing.
    Gradient,
    /// The piecewise baseline + Hertz fit.
    Piecewise,
    /// The user's start value (`--initial contact_offset=`, `contact_offset_m`).
    Given,
}

impl ContactPointSource {
    /// The name in reports: `deviation`, `gradient`, `piecewise`, `given`.
    pub fn name(self) -> &'static str {
        match self {
            ContactPointSource::Deviation => "deviation",
            ContactPointSource::Gradient => "gradient",
            ContactPointSource::Piecewise => "piecewise",
            ContactPointSource::Given => "given",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_start_value_is_reported_as_given() {
        let mut s = ContactSettings::default();
        assert!(s.is_default_estimate());
        assert_eq!(s.source(), ContactPointSource::Deviation);
        s.method = ContactPointMethod::Piecewise;
        assert_eq!(s.source().name(), "piecewise");
        assert!(!s.is_default_estimate());
        s.start = Some(1e-6);
        assert_eq!(s.source(), ContactPointSource::Given);
        let json = serde_json::to_string(&s.source()).unwrap();
        assert_eq!(json, "\"given\"");
    }
}
