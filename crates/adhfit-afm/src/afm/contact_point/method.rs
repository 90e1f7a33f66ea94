//! The contact-point choices: how a contact point is estimated ([`ContactPointMethod`]) and
//! what a fitting range is measured from ([`RangeFrom`]), with their names on the command
//! line, in experiment files and in reports; and what every method gives
//! ([`ContactEstimate`]).

use serde::Serialize;

use adhfit_core::error::{Error, Result};

/// How a curve's contact point is estimated from its data.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactPointMethod {
    /// Deviation from the baseline (or the jump-in minimum): the curve's [`features`].
    #[default]
    Deviation,
    /// Zero crossing of the force gradient relative to the baseline's gradient.
    Gradient,
    /// Piecewise least-squares fit of a straight baseline plus a Hertz term.
    Piecewise,
}

impl ContactPointMethod {
    /// Every method, in the order the help lists them.
    pub const ALL: [ContactPointMethod; 3] = [
        ContactPointMethod::Deviation,
        ContactPointMethod::Gradient,
        ContactPointMethod::Piecewise,
    ];

    /// The name on the command line, in experiment files and reports: `deviation`,
    /// `gradient`, `piecewise`.
    pub fn name(self) -> &'static str {
        match self {
            ContactPointMethod::Deviation => "deviation",
            ContactPointMethod::Gradient => "gradient",
            ContactPointMethod::Piecewise => "piecewise",
        }
    }
}

impl std::str::FromStr for ContactPointMethod {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let want = s.trim().to_ascii_lowercase();
        Self::ALL
            .into_iter()
            .find(|m| m.name() == want)
            .ok_or_else(|| {
                Error::setting(
                    "",
                    format!("contact-point method \"{s}\": use deviation, gradient or piecewise"),
                )
            })
    }
}

/// Which contact point and baseline a curve's fitting range (maximum indentation, force
/// window) is measured from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RangeFrom {
    /// The estimate (or the user's start value), once, before the fit.
    #[default]
    Estimate,
    /// The fitted contact point and baseline: the range is chosen again after each fit and
    /// the fit rerun until the range no longer changes.
    Fitted,
}

impl RangeFrom {
    /// The name on the command line, in experiment files and reports: `estimate`, `fitted`.
    pub fn name(self) -> &'static str {
        match self {
            RangeFrom::Estimate => "estimate",
            RangeFrom::Fitted => "fitted",
        }
    }
}

impl std::str::FromStr for RangeFrom {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "estimate" | "estimated" => Ok(RangeFrom::Estimate),
            "fitted" | "fit" => Ok(RangeFrom::Fitted),
            _ => Err(Error::setting(
                "",
                format!("range reference \"{s}\": use estimate or fitted"),
            )),
        }
    }
}

/// A contact-point estimate of one curve, in data coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEstimate {
    /// Contact point [m] in data coordinates (the model overlap is h_data − contact_m).
    pub contact_m: f64,
    /// Force baseline [N]: its value at h_data = 0 where the method estimates a slope (the
    /// baseline is then `baseline_n + slope_n_m · h_data`), else its constant level.
    pub baseline_n: f64,
    /// Baseline slope [N/m] where the method estimates one (`gradient`, `piecewise`).
    pub slope_n_m: Option<f64>,
}

impl ContactEstimate {
    /// The baseline force [N] at the data position `h` [m].
    pub fn baseline_at(&self, h: f64) -> f64 {
        self.baseline_n + self.slope_n_m.unwrap_or(0.0) * h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_unknown_ones_list_the_choices() {
        for m in ContactPointMethod::ALL {
            assert_eq!(m.name().parse::<ContactPointMethod>().unwrap(), m);
        }
        assert_eq!(
            " Piecewise ".parse::<ContactPointMethod>().unwrap(),
            ContactPointMethod::Piecewise
        );
        let e = "tangent".parse::<ContactPointMethod>().unwrap_err();
        assert!(
            e.to_string().contains("deviation, gradient or piecewise"),
            "{e}"
        );
        assert_eq!("fitted".parse::<RangeFrom>().unwrap(), RangeFrom::Fitted);
        assert!("later".parse::<RangeFrom>().is_err());
    }
}
