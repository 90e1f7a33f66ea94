//! What lateral records can determine: the lever against G_eff, µ from sliding samples,
//! the friction limits AD1 and AD2.

use crate::experiment::dispatch;
use crate::judge::checks::Findings;
use crate::judge::verdict::Check;
use crate::judge::Evidence;
use crate::objective::Objective;
use crate::quantity::Quantity;

/// Fewer slipping samples than this in every lateral record leave the friction limit bounded
/// only from below (a clip of the loop's noisy extremes fits as well as any larger F_c).
pub(crate) const MIN_SLIDING: usize = 10;

/// What lateral records cannot tell (docs/model.md §10 "What the data determine"): G_eff from a
/// free k_lat at one load, and AD1 from AD2 on the loading branch.
pub(super) fn lateral(obj: &Objective, report: &Evidence<'_>, w: &mut Findings) {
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
