//! A fit's verdict: `good`, `poor` or `failed`, with its reasons. The verdict says whether the
//! values can be used. The reasons are the findings of `judge::checks` whose [`Check`]
//! weighs on the verdict. Every finding is a warning, and the checks below decide which of
//! them also make a fit poor or failed. There is one source of truth: a reason is a warning's
//! text prefixed by its check's name, never a re-parsed string.
//!
//! - **failed**: the optimiser met no convergence test, or an estimate is not finite
//!   ([`Check::NotConverged`]). The numbers are not a minimum and mean nothing.
//! - **poor**: a minimum whose values should not be used, because:
//!   - parameters are not determined ([`Check::Undetermined`], [`Check::RankDeficient`]),
//!     poorly determined (a standard error above half the value: [`Check::LargeError`]), held
//!     at a bound ([`Check::AtBound`]) or run away ([`Check::RanAway`]);
//!   - a fitted value is implausible for the probe and the data ([`Check::Implausible`]);
//!   - E moves beyond the change the data allow when the deeper half of the indentation is
//!     left out ([`Check::Unstable`]);
//!   - the curve barely enters contact ([`Check::FewInContact`]), its contact point lies
//!     outside the data ([`Check::ContactOutside`]), or its range holds only baseline
//!     ([`Check::BaselineOnly`]);
//!   - the indentation reaches the probe radius, outside the paraboloid's validity
//!     ([`Check::DeepIndentation`]);
//!   - a parameter with no start was not moved from its stand-in by the data
//!     ([`Check::ZeroStart`]).
//! - **warnings only** (the verdict stays good):
//!   - a misfit beyond the noise ([`Check::Misfit`], with its size; poor under
//!     `FitOptions::strict`, today's `--strict` reading);
//!   - strong correlations ([`Check::Correlated`], naming the combination the data fix);
//!   - a modulus that varies with depth beyond its errors across the windows of
//!     `--depth-profile` ([`Check::DepthDependent`]);
//!   - ill-conditioning, and too few residuals for standard errors;
//!   - a stand-in start the data moved away from;
//!   - a contact-point estimate that replaced the default ([`Check::ContactFallback`]);
//!   - the Tabor parameter in the JKR regime.
//!
//!   These values are still a determined minimum: read their errors (and, in the JKR regime,
//!   the model's validity).

use serde::Serialize;

/// A fit's verdict, from best to worst.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Converged, and no check that weighs on the verdict fired.
    Good,
    /// Converged, but the data do not support the fit (see the reasons).
    Poor,
    /// Not converged (or no fit at all): the numbers mean nothing.
    Failed,
}

impl Verdict {
    /// The name in tables, CSV and JSON: `good`, `poor`, `failed`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Good => "good",
            Verdict::Poor => "poor",
            Verdict::Failed => "failed",
        }
    }
}

/// The check behind a finding of `fit::warnings`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Check {
    /// A parameter the data (or the kinds of data) do not determine.
    Undetermined,
    /// The Jacobian is rank-deficient: only combinations of parameters are determined.
    RankDeficient,
    /// Two parameters strongly correlated, one of them loose.
    Correlated,
    /// A standard error above half the value.
    LargeError,
    /// A parameter ended at one of its bounds.
    AtBound,
    /// A parameter ran away from its start (no bounds).
    RanAway,
    /// The condition number is above 1e8.
    IllConditioned,
    /// A curve's residual RMS is beyond 3× its noise.
    Misfit,
    /// Fewer than [`MIN_IN_CONTACT`] fitted points of a curve are in contact (at least one).
    FewInContact,
    /// The fitted contact point of a curve lies outside its data.
    ContactOutside,
    /// No fitted point of a curve is in contact: the fitting range holds only baseline.
    BaselineOnly,
    /// No more residuals than unknowns: no standard errors.
    NoStandardErrors,
    /// The optimiser did not converge.
    NotConverged,
    /// A free parameter had no start (0 in the scenario, no data feature, no `--initial`),
    /// started from a stand-in, and the data did not move it.
    ZeroStart,
    /// As [`Check::ZeroStart`], but the data moved it away from the stand-in (a warning).
    StandInStart,
    /// The Tabor parameter of the fitted adhesion is in the JKR regime (`fit::tabor`), where
    /// the DMT-type model does not hold (a warning).
    JkrRegime,
    /// Every lateral record sits on the loading branch, where AD1 and AD2 give the same
    /// records: the data cannot tell the friction limits apart (a warning).
    LimitUndecided,
    /// A fitted value is implausible for the probe and the data (an attraction range
    /// comparable to R or to a deep indentation, an adhesion force far below the force
    /// resolution, a hysteresis that makes the retract meaningless). An `auto` candidate
    /// with this finding is not chosen.
    Implausible,
    /// The modulus moves, when the deeper half of the indentation is left out, by more than
    /// [`UNSTABLE_CHANGE`] of its value: the curve does not hold one modulus.
    Unstable,
    /// The indentation past the fitted contact point reaches the probe radius: outside the
    /// paraboloid's validity (h ≪ R).
    DeepIndentation,
    /// The default contact-point estimate left an impossible fitting range and another
    /// estimator's was used (a warning).
    ContactFallback,
    /// The modulus of the depth profile's windows (`--depth-profile N`) varies beyond its
    /// errors: the χ² test of homogeneity fails at the 0.001 level (a warning;
    /// `judge::depth_profile`).
    DepthDependent,
}

/// The relative change of the modulus, with the deeper half of the indentation left out,
/// beyond which a fit is poor ([`Check::Unstable`]).
pub(crate) const UNSTABLE_CHANGE: f64 = 0.25;

/// Fewer fitted points in contact than this make a curve's fit poor: a modulus (and the
/// contact point) from a handful of points past contact is not determined by the curve.
pub(crate) const MIN_IN_CONTACT: usize = 10;

impl Check {
    /// The name that opens a reason: `undetermined`, `rank_deficient`, `at_bound`, …
    pub(crate) fn name(self) -> &'static str {
        match self {
            Check::Undetermined => "undetermined",
            Check::RankDeficient => "rank_deficient",
            Check::Correlated => "correlated",
            Check::LargeError => "large_error",
            Check::AtBound => "at_bound",
            Check::RanAway => "ran_away",
            Check::IllConditioned => "ill_conditioned",
            Check::Misfit => "misfit",
            Check::FewInContact => "few_in_contact",
            Check::ContactOutside => "contact_outside_data",
            Check::BaselineOnly => "baseline_only",
            Check::NoStandardErrors => "no_standard_errors",
            Check::NotConverged => "not_converged",
            Check::ZeroStart => "zero_start",
            Check::StandInStart => "stand_in_start",
            Check::JkrRegime => "jkr_regime",
            Check::LimitUndecided => "limit_undecided",
            Check::Implausible => "implausible",
            Check::Unstable => "unstable",
            Check::DeepIndentation => "deep_indentation",
            Check::ContactFallback => "contact_fallback",
            Check::DepthDependent => "depth_dependent",
        }
    }

    /// The verdict this check imposes when it fires (`Good`: a warning only); `strict`: the
    /// stricter reading, in which a misfit beyond the noise makes a fit poor.
    pub(crate) fn verdict(self, strict: bool) -> Verdict {
        match self {
            Check::NotConverged => Verdict::Failed,
            Check::Misfit if strict => Verdict::Poor,
            Check::Undetermined
            | Check::RankDeficient
            | Check::AtBound
            | Check::RanAway
            | Check::LargeError
            | Check::Implausible
            | Check::Unstable
            | Check::DeepIndentation
            | Check::FewInContact
            | Check::ContactOutside
            | Check::BaselineOnly
            | Check::ZeroStart => Verdict::Poor,
            Check::Misfit
            | Check::Correlated
            | Check::StandInStart
            | Check::JkrRegime
            | Check::LimitUndecided
            | Check::ContactFallback
            | Check::DepthDependent
            | Check::IllConditioned
            | Check::NoStandardErrors => Verdict::Good,
        }
    }
}

/// One finding of the checks: which check, and its message (the warning's text).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Finding {
    /// The check that fired.
    pub check: Check,
    /// What it found, with the numbers.
    pub text: String,
}

/// The verdict of `findings` and its reasons (`check_name: text`, in the findings' order);
/// `strict`: the stricter reading ([`Check::verdict`]).
pub(crate) fn judge(findings: &[Finding], strict: bool) -> (Verdict, Vec<String>) {
    let verdict = findings
        .iter()
        .map(|f| f.check.verdict(strict))
        .max()
        .unwrap_or(Verdict::Good);
    let reasons = findings
        .iter()
        .filter(|f| f.check.verdict(strict) > Verdict::Good)
        .map(|f| format!("{}: {}", f.check.name(), f.text))
        .collect();
    (verdict, reasons)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn finding(check: Check) -> Finding {
        Finding {
            check,
            text: "x".into(),
        }
    }

    #[test]
    fn the_worst_check_decides_and_warnings_alone_stay_good() {
        for strict in [false, true] {
            assert_eq!(judge(&[], strict), (Verdict::Good, vec![]));
            assert_eq!(
                judge(&[finding(Check::Correlated)], strict).0,
                Verdict::Good
            );
            let (v, r) = judge(
                &[finding(Check::Correlated), finding(Check::AtBound)],
                strict,
            );
            assert_eq!((v, r), (Verdict::Poor, vec!["at_bound: x".to_string()]));
        }
        // The stricter reading (today's before issue 24): a misfit is a reason.
        let (v, r) = judge(
            &[finding(Check::Misfit), finding(Check::NotConverged)],
            true,
        );
        assert_eq!(v, Verdict::Failed);
        assert_eq!(r.len(), 2);
        assert!(Verdict::Failed > Verdict::Poor && Verdict::Poor > Verdict::Good);
    }

    /// By default a misfit beyond the noise is a warning (the values are a determined
    /// minimum); under `strict` it makes the fit poor.
    #[test]
    fn a_misfit_is_a_warning_unless_strict() {
        assert_eq!(
            judge(&[finding(Check::Misfit)], false),
            (Verdict::Good, vec![])
        );
        let (v, r) = judge(&[finding(Check::Misfit)], true);
        assert_eq!((v, r), (Verdict::Poor, vec!["misfit: x".to_string()]));
        for c in [
            Check::Implausible,
            Check::Unstable,
            Check::DeepIndentation,
            Check::LargeError,
        ] {
            assert_eq!(judge(&[finding(c)], false).0, Verdict::Poor, "{c:?}");
        }
        assert_eq!(
            judge(&[finding(Check::ContactFallback)], false).0,
            Verdict::Good
        );
    }
}
