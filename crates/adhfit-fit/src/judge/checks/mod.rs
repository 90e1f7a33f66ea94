//! Identifiability and quality warnings of a fit, one group of checks per file: structural
//! (what the kinds of data can carry, docs/model.md §6, §9), numerical identifiability
//! (undetermined directions, strong correlations, large errors), starts and bounds, misfit,
//! the contact point, lateral records, the JKR regime and convergence.

mod contact;
mod identifiability;
mod lateral;
mod misfit;
mod plausible;
mod starts;
mod structural;

use crate::judge::covariance::Analysis;
use crate::judge::verdict::{Check, Finding};
use crate::judge::Evidence;
use crate::objective::Objective;
use crate::quantity::Quantity;

/// Collects findings: a check and its text.
pub(super) struct Findings(Vec<Finding>);

impl Findings {
    /// Adds a finding.
    pub(super) fn push(&mut self, check: Check, text: String) {
        self.0.push(Finding { check, text });
    }
}

/// Identifiability warnings: structural (what the kinds of data can carry, docs/model.md §6, §9)
/// and numerical (undetermined directions, strong correlations, large errors, misfit).
/// Each finding carries its [`Check`], which decides whether it weighs on the verdict
/// (`judge::verdict`); the warnings are their texts, in the order of the groups here, each
/// text once.
/// `stand_ins` are the free quantities that started from a stand-in value (no start, no data
/// feature, 0 in the scenario).
pub(crate) fn findings(
    obj: &Objective,
    a: &Analysis,
    report: &Evidence<'_>,
    stand_ins: &[Quantity],
) -> Vec<Finding> {
    let mut w = Findings(Vec::new());
    let names: Vec<&str> = report.free.iter().map(String::as_str).collect();
    let structural = structural::structural(obj, &names, &mut w);
    identifiability::identifiability(a, report, &names, &structural, &mut w);
    starts::starts_and_bounds(obj, report, stand_ins, &mut w);
    misfit::misfit(obj, a, report, &mut w);
    contact::contact(obj, report, &mut w);
    plausible::plausible(obj, report, &mut w);
    lateral::lateral(obj, report, &mut w);
    misfit::regime_and_convergence(report, &mut w);
    let mut seen = std::collections::HashSet::new();
    w.0.retain(|x| seen.insert(x.text.clone()));
    w.0
}
