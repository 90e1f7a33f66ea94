//! Where each curve's fitted contact point lies against its data.

use crate::judge::checks::Findings;
use crate::judge::verdict::Check;
use crate::judge::verdict::MIN_IN_CONTACT;
use crate::judge::Evidence;
use crate::objective::Objective;

/// Where each curve's fitted contact point lies: inside the data, and with enough fitted points
/// past it (h_data > contact offset: in contact, for every model).
pub(super) fn contact(obj: &Objective, report: &Evidence<'_>, w: &mut Findings) {
    let curves =
        (obj.experiments.iter().enumerate()).filter_map(|(k, e)| e.curve().map(|t| (k, e, t)));
    for ((k, e, t), (_, n)) in curves.zip(report.nuisance) {
        let c = n.contact_offset;
        let h = &t.curve.h;
        let (lo, hi) = h
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        if !(lo..=hi).contains(&c) {
            w.push(
                Check::ContactOutside,
                format!(
                    "{}: the fitted contact point {c:.4e} m lies outside the data ({lo:.4e} .. \
                     {hi:.4e} m): the curve does not show its contact",
                    e.name
                ),
            );
        }
        let fitted = obj.selected(k);
        let inside = fitted
            .iter()
            .filter(|&&i| h.get(i).is_some_and(|&x| x > c))
            .count();
        if inside == 0 {
            w.push(
                Check::BaselineOnly,
                format!(
                    "{}: none of the {} fitted points is past the fitted contact point \
                     {c:.4e} m: the fitting range holds only baseline, so the contact \
                     parameters are not determined; widen the range",
                    e.name,
                    fitted.len()
                ),
            );
        } else if inside < MIN_IN_CONTACT {
            w.push(
                Check::FewInContact,
                format!(
                    "{}: only {inside} of the {} fitted points are past the fitted contact \
                     point {c:.4e} m (at least {MIN_IN_CONTACT} wanted): the contact region \
                     barely enters the fit",
                    e.name,
                    fitted.len()
                ),
            );
        }
    }
}
