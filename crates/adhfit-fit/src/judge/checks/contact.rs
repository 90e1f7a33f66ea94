//! Where each curve's fitted contact point lies against its data, how deep the indentation
//! past it goes against the probe radius, which estimator it came from, and whether the
//! modulus holds when the deeper half of the indentation is left out.

use crate::judge::checks::Findings;
use crate::judge::verdict::Check;
use crate::judge::verdict::{MIN_IN_CONTACT, UNSTABLE_CHANGE};
use crate::judge::{chi2_survival, homogeneity, Evidence, ExperimentFit, DEPTH_LEVEL};
use crate::objective::Objective;

/// A length [m] in nanometres to three significant digits, whole numbers kept (`147 nm`,
/// `40 nm`, `5000 nm`, `0.25 nm`).
fn nanometres(x: f64) -> String {
    let nm = x * 1e9;
    let decimals = (2 - nm.abs().max(1e-30).log10().floor() as i32).clamp(0, 9) as usize;
    let text = format!("{nm:.decimals$}");
    let text = match text.contains('.') {
        true => text.trim_end_matches('0').trim_end_matches('.'),
        false => &text,
    };
    format!("{text} nm")
}

/// The warning of a depth profile whose windows do not hold one modulus: the χ² of
/// homogeneity exceeded with a probability below 0.001 (`judge::depth_profile`).
fn depth_dependence(name: &str, fit: &ExperimentFit, w: &mut Findings) {
    let Some(windows) = &fit.depth_profile else {
        return;
    };
    let Some((chi2, dof)) = homogeneity(windows) else {
        return;
    };
    let p = chi2_survival(chi2, dof);
    if p >= DEPTH_LEVEL {
        return;
    }
    let with: Vec<_> = windows.iter().filter(|x| x.e.is_some()).collect();
    let (first, last) = (with[0], with[with.len() - 1]);
    w.push(
        Check::DepthDependent,
        format!(
            "{name}: E varies with the indentation beyond its errors: χ² = {chi2:.3e} on {dof} \
             degrees of freedom across {} depth windows, p = {p:.1e} < {DEPTH_LEVEL} for one \
             modulus (E = {:.4e} Pa at {}–{}, {:.4e} Pa at {}–{}): a layer, the substrate or \
             the model; see depth_profile",
            with.len(),
            first.e.unwrap_or(f64::NAN),
            nanometres(first.from_m),
            nanometres(first.to_m),
            last.e.unwrap_or(f64::NAN),
            nanometres(last.from_m),
            nanometres(last.to_m),
        ),
    );
}

/// Where each curve's fitted contact point lies: inside the data, and with enough fitted points
/// past it (h_data > contact offset: in contact, for every model).
pub(super) fn contact(obj: &Objective, report: &Evidence<'_>, w: &mut Findings) {
    let curves =
        (obj.experiments.iter().enumerate()).filter_map(|(k, e)| e.curve().map(|t| (k, e, t)));
    let r_eff = obj.params(report.solution).r_eff;
    for ((k, e, t), (_, n)) in curves.zip(report.nuisance) {
        if let Some(replaced) = t.contact.fallback_from {
            w.push(
                Check::ContactFallback,
                format!(
                    "{}: the {} estimate of the contact point left an impossible fitting range \
                     (an indentation reaching R, or too few points), so the {} estimate was \
                     used (--contact-point chooses one)",
                    e.name,
                    replaced.name(),
                    t.contact.method.name()
                ),
            );
        }
        let deepest = n.deepest_indentation_m();
        // The paraboloid's law needs h ≪ R; the other tip laws hold at any depth.
        if deepest >= t.law(r_eff).validity_depth() {
            w.push(
                Check::DeepIndentation,
                format!(
                    "{}: indentation {} exceeds R = {}: outside the paraboloid's validity \
                     (h ≪ R); use the Sneddon sphere (--tip sphere), fit a shallower range \
                     (--max-indentation) or check the contact point",
                    e.name,
                    nanometres(deepest),
                    nanometres(r_eff)
                ),
            );
        }
        if let Some(s) = report.experiments[k].depth_stability {
            if s.relative_change.abs() > UNSTABLE_CHANGE {
                w.push(
                    Check::Unstable,
                    format!(
                        "{}: {} = {:.4e} Pa from the indentation down to {:.3e} m (half the \
                         deepest), {:+.1} % from the whole range's: the curve does not hold one \
                         modulus (depth dependence, a layer or substrate, or the model), so no \
                         single value describes it",
                        e.name,
                        s.quantity,
                        s.modulus,
                        s.to_m,
                        100.0 * s.relative_change
                    ),
                );
            }
        }
        depth_dependence(&e.name, &report.experiments[k], w);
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

#[cfg(test)]
mod tests {
    use super::nanometres;

    #[test]
    fn lengths_read_in_nanometres() {
        assert_eq!(nanometres(147.3e-9), "147 nm");
        assert_eq!(nanometres(40e-9), "40 nm");
        assert_eq!(nanometres(5e-6), "5000 nm");
        assert_eq!(nanometres(0.25e-9), "0.25 nm");
        assert_eq!(nanometres(1.2345e-8), "12.3 nm");
    }
}
