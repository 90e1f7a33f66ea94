//! Identifiability and quality warnings of a fit: structural (what the kinds of data can carry,
//! MODEL.md §5, §7) and numerical (undetermined directions, strong correlations, large errors,
//! bounds, runaways, ill-conditioning, misfit, no convergence).

use crate::experiment::dispatch;
use crate::judge::covariance::Analysis;
use crate::judge::tabor::{Regime, JKR_LIMIT};
use crate::judge::verdict::{Check, Finding, MIN_IN_CONTACT};
use crate::judge::Evidence;
use crate::objective::Objective;
use crate::quantity::Quantity;

/// Collects findings: a check and its text.
struct Findings(Vec<Finding>);

impl Findings {
    fn push(&mut self, check: Check, text: String) {
        self.0.push(Finding { check, text });
    }
}

/// Identifiability warnings: structural (what the kinds of data can carry, MODEL.md §5, §7)
/// and numerical (undetermined directions, strong correlations, large errors, misfit).
/// Each finding carries its [`Check`], which decides whether it weighs on the verdict
/// (`fit::verdict`); the warnings are their texts.
/// `stand_ins` are the free quantities that started from a stand-in value (no start, no data
/// feature, 0 in the scenario).
pub(crate) fn findings(
    obj: &Objective,
    a: &Analysis,
    report: &Evidence<'_>,
    stand_ins: &[Quantity],
) -> Vec<Finding> {
    let mut w = Findings(Vec::new());
    let tangential = obj
        .experiments
        .iter()
        .any(|e| dispatch!(&e.kind, m => m.tangential()));
    let shaped = obj
        .experiments
        .iter()
        .any(|e| !dispatch!(&e.kind, m => m.only_work_of_adhesion()));
    let names: Vec<&str> = report.free.iter().map(String::as_str).collect();
    let mut structural = vec![false; names.len()];
    for (i, f) in obj.set.free.iter().enumerate() {
        if !f.quantity.is_normal() && !tangential {
            structural[i] = true;
            w.push(
                Check::Undetermined,
                format!(
                    "{q}: normal force curves and critical velocities carry no information on {q} \
                 (it needs tangential data: oblique rebounds or F_T histories); it stays at its \
                 start value",
                    q = f.quantity
                ),
            );
        }
    }
    if !shaped {
        let hyst: Vec<&str> = obj
            .set
            .free
            .iter()
            .filter(|f| {
                matches!(
                    f.quantity,
                    Quantity::AF0 | Quantity::FL | Quantity::KH | Quantity::W
                )
            })
            .map(|f| f.quantity.name())
            .collect();
        if hyst.len() > 1 {
            w.push(
                Check::Undetermined,
                format!(
                    "a critical velocity alone fixes only W = k_H a_F0 F_L (eq. 5): {} are not \
                 separately determined; add force curves or fix all but one",
                    hyst.join(", ")
                ),
            );
            for (i, f) in obj.set.free.iter().enumerate() {
                structural[i] |= hyst.contains(&f.quantity.name());
            }
        }
        for (i, f) in obj.set.free.iter().enumerate() {
            if matches!(f.quantity, Quantity::EStar | Quantity::E) {
                structural[i] = true;
                w.push(
                    Check::Undetermined,
                    format!(
                        "{}: a critical velocity does not depend on the elastic modulus",
                        f.quantity
                    ),
                );
            }
        }
    }
    let at_bound: Vec<bool> = report
        .parameters
        .iter()
        .map(|(_, e)| e.at_bound.is_some())
        .collect();
    for (i, name) in names.iter().enumerate() {
        if a.norms[i] == 0.0 && !structural[i] && !at_bound[i] {
            w.push(
                Check::Undetermined,
                format!("{name}: no experiment depends on it; it is not determined"),
            );
        }
    }
    for v in &a.null {
        let involved: Vec<&str> = v
            .iter()
            .enumerate()
            .filter(|(i, c)| c.abs() > 0.1 && *i < names.len() && !structural[*i])
            .map(|(i, _)| names[i])
            .collect();
        match involved.len() {
            0 => {}
            1 => w.push(
                Check::Undetermined,
                format!(
                    "{}: the data do not determine it (a null direction of the Jacobian)",
                    involved[0]
                ),
            ),
            _ => w.push(
                Check::RankDeficient,
                format!(
                    "the data determine only combinations of {}: the Jacobian is rank-deficient",
                    involved.join(", ")
                ),
            ),
        }
    }
    for i in 0..names.len() {
        for j in 0..i {
            let r = report.correlation[i][j];
            // A strong correlation only matters when it leaves one of the pair loose (k_H and
            // F_L are always anticorrelated when W = k_H a_F0 F_L is what the data pin down).
            let loose = |k: usize| {
                let e = &report.parameters[k].1;
                e.std_error.is_none_or(|s| s > 0.05 * e.value.abs())
            };
            if r.abs() > 0.995 && (loose(i) || loose(j)) && !structural[i] && !structural[j] {
                w.push(
                    Check::Correlated,
                    format!(
                    "{} and {} are strongly correlated (ρ = {r:.4}): the data determine mainly \
                     a combination of them",
                    names[j], names[i]
                ),
                );
            }
        }
    }
    for (i, (name, e)) in report.parameters.iter().enumerate() {
        if let Some(se) = e.std_error {
            if se > 0.5 * e.value.abs() && !structural[i] {
                w.push(
                    Check::LargeError,
                    format!(
                        "{name} is poorly determined: its standard error is {:.0} % of its value",
                        100.0 * se / e.value.abs()
                    ),
                );
            }
        }
    }
    for (f, (name, e)) in obj.set.free.iter().zip(report.parameters) {
        if e.initial == 0.0 && e.value == 0.0 {
            // A value the others fix at 0 (k_H = W/(a_F0 F_L) with F_L held at 0): not a
            // runaway, a parameter the fit could not start.
            w.push(
                Check::ZeroStart,
                format!(
                    "{name} started at 0 and stayed there: the fit works in ln {name}, and the \
                     fixed values make it 0 (k_H and W need a_F0 and F_L > 0); give the fixed \
                     values, free them too, or fix {name}"
                ),
            );
            continue;
        }
        if stand_ins.contains(&f.quantity) {
            // ln x cannot start from 0: the fit started from a stand-in. Where the data did
            // not move it, the value is the stand-in's, not the data's.
            let moved = (e.value / e.initial).ln().abs();
            let stuck = !(moved.is_finite() && moved > 1e-3);
            w.push(
                if stuck {
                    Check::ZeroStart
                } else {
                    Check::StandInStart
                },
                format!(
                    "{name} had no start (0 in the scenario or description, no feature of it in \
                     the data, no --initial): it started from the stand-in {:.4e} {}{}",
                    e.initial,
                    e.unit,
                    if stuck {
                        format!(
                            " and the data did not move it (it ended at {:.4e}): give a start \
                             with --initial {name}=VALUE, or fix it",
                            e.value
                        )
                    } else {
                        format!(" and ended at {:.4e}", e.value)
                    }
                ),
            );
        }
        match f.bounds {
            Some(b) if e.at_bound.is_some() => w.push(
                Check::AtBound,
                format!(
                    "{name} = {:.4e} {} is at its {} bound ({:e} .. {:e}): the data push it \
                 further, so the fit and the other standard errors are conditional on the bound",
                    e.value,
                    e.unit,
                    if e.at_bound == Some(crate::quantity::Bound::Lower) {
                        "lower"
                    } else {
                        "upper"
                    },
                    b.lo,
                    b.hi
                ),
            ),
            None if !e.value.is_normal() || !(1e-8..=1e8).contains(&(e.value / e.initial)) => w
                .push(
                    Check::RanAway,
                    format!(
                    "{name} ran away from its start ({:.4e} → {:.4e} {}): the data do not bound \
                     it; fix it, give --bounds, or add data that constrain it",
                    e.initial, e.value, e.unit
                ),
                ),
            _ => {}
        }
    }
    if a.condition > 1e8 && a.condition.is_finite() {
        w.push(
            Check::IllConditioned,
            format!(
                "the problem is ill-conditioned (condition number {:.2e}): standard errors are \
             unreliable",
                a.condition
            ),
        );
    }
    for (k, e) in report.experiments.iter().enumerate() {
        if let Some(sigma) = obj.curve_sigma[k] {
            if e.rms > 3.0 * sigma {
                w.push(
                    Check::Misfit,
                    format!(
                    "{}: residual RMS {:.3e} N is {:.1}× the noise estimate {:.3e} N: the model \
                     does not describe this curve within its noise (systematic misfit)",
                    e.name,
                    e.rms,
                    e.rms / sigma,
                    sigma
                ),
                );
            }
        }
    }
    if report.residual_variance.is_none() {
        w.push(
            Check::NoStandardErrors,
            format!(
                "{} residuals for {} unknowns: no standard errors",
                obj.rows(),
                obj.cols()
            ),
        );
    }
    contact(obj, report, &mut w);
    lateral(obj, report, &mut w);
    if let Some(t) = report
        .tabor
        .filter(|t| t.regime == Regime::Jkr && t.determined)
    {
        w.push(
            Check::JkrRegime,
            format!(
                "Tabor parameter {:.3} > {JKR_LIMIT}: the fitted contact is in the JKR regime, \
                 where this DMT-type model (attraction outside a Hertz contact) does not hold; \
                 read E* and F_L as biased (W_a = {:.3e} J/m², z0 = a_F0 = {:.3e} m)",
                t.value, t.work_of_adhesion_j_m2, t.z0_m
            ),
        );
    }
    if !report.converged {
        w.push(
            Check::NotConverged,
            format!("the optimiser did not converge: {}", report.reason),
        );
    }
    let mut seen = std::collections::HashSet::new();
    w.0.retain(|x| seen.insert(x.text.clone()));
    w.0
}

/// Where each curve's fitted contact point lies: inside the data, and with enough fitted points
/// past it (h_data > contact offset: in contact, for every model).
fn contact(obj: &Objective, report: &Evidence<'_>, w: &mut Findings) {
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

/// Fewer slipping samples than this in every lateral record leave the friction limit bounded
/// only from below (a clip of the loop's noisy extremes fits as well as any larger F_c).
pub(crate) const MIN_SLIDING: usize = 10;

/// What lateral records cannot tell (MODEL.md §8 "What the data determine"): G_eff from a free
/// k_lat at one load, and AD1 from AD2 on the loading branch.
fn lateral(obj: &Objective, report: &Evidence<'_>, w: &mut Findings) {
    let records: Vec<_> = (obj.experiments.iter())
        .filter_map(|e| e.lateral())
        .collect();
    if records.is_empty() {
        return;
    }
    let other_tangential = (obj.experiments.iter())
        .any(|e| e.lateral().is_none() && dispatch!(&e.kind, m => m.tangential()));
    // The loads of the records that use the fit's k_lat (their files give none).
    let mut loads: Vec<f64> = (records.iter())
        .filter(|t| t.k_lat.is_none())
        .flat_map(|t| t.contact.records.iter().map(|r| r.load))
        .collect();
    loads.sort_by(f64::total_cmp);
    loads.dedup_by(|a, b| (*a - *b).abs() <= 1e-6 * a.abs().max(b.abs()));
    let free = |q| obj.set.is_free(q);
    if free(Quantity::KLat) && free(Quantity::GEff) && loads.len() == 1 && !other_tangential {
        let generic = "the data determine only combinations of G_eff, k_lat:";
        w.0.retain(|x| !(x.check == Check::RankDeficient && x.text.starts_with(generic)));
        w.push(
            Check::RankDeficient,
            format!(
                "G_eff and k_lat are not separable: every lateral record is held at one normal \
                 load ({:.4e} N), where the stick slope fixes only k_eff, 1/k_eff = 1/k_T + \
                 1/k_lat (their Jacobian columns are collinear); fix k_lat (--k-lat, from a \
                 lateral calibration of the lever) or add records at loads spread as widely as \
                 the tip allows",
                loads[0]
            ),
        );
    }
    let (ig, ik) = (
        obj.set.position(Quantity::GEff),
        obj.set.position(Quantity::KLat),
    );
    if let (Some(ig), Some(ik), true) = (ig, ik, loads.len() > 1) {
        let r = report.correlation[ig][ik];
        if r.abs() > 0.9 {
            w.push(
                Check::Correlated,
                format!(
                    "G_eff and k_lat are strongly correlated (ρ = {r:.4}): the records separate \
                     them only through k_T ∝ (F_N + F_L)^(1/3) over their {} loads ({:.3e} .. \
                     {:.3e} N); a wider load range, or a known k_lat, determines G_eff better",
                    loads.len(),
                    loads[0],
                    loads[loads.len() - 1]
                ),
            );
        }
    }
    let slides = (report.experiments.iter())
        .filter_map(|e| e.lateral.as_ref())
        .flat_map(|l| &l.records)
        .any(|r| r.slipped_samples >= MIN_SLIDING);
    if !slides && (free(Quantity::Mu) || free(Quantity::FL)) && !other_tangential {
        w.push(
            Check::Undetermined,
            format!(
                "no lateral record slides over {MIN_SLIDING} samples or more at the fitted \
                 parameters: the loops show the stick slope but hardly the friction limit F_c, \
                 which they bound only from below, so µ (and F_L through it) is not \
                 determined; ramp the base over an amplitude a few times F_c/k_eff"
            ),
        );
    }
    let limits_differ = obj.model().dissipative()
        && (free(Quantity::Mu) || free(Quantity::GEff) || free(Quantity::FL));
    // The branches the fit held the records on (a lowered load sits on the unloading one).
    let lowered = (report.experiments.iter())
        .filter_map(|e| e.lateral.as_ref())
        .flat_map(|l| &l.records)
        .any(|r| r.branch == "unloading");
    if limits_differ && !lowered {
        w.push(
            Check::LimitUndecided,
            "every lateral record sits on the loading branch (each contact's loads only rise), \
             where AD1 and AD2 give identical records: the data cannot tell the friction limits \
             apart; to tell them, lower the load within one contact (e.g. 20 → 50 → 100 → 50 → \
             20 nN) and fit with --model auto"
                .to_string(),
        );
    }
}
