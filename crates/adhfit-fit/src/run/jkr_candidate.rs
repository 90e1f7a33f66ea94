//! `auto`'s JKR candidate: the nested models `hertz` ⊂ `dmt` ⊂ `ad` carry the paper's
//! DMT-type attraction outside a Hertz contact, which holds where the Tabor parameter is small
//! (`judge::tabor`: μ_T < 0.1). Where the candidate the criterion would choose among them has
//! a determined Tabor parameter outside that regime (the Maugis–Dugdale transition, or JKR's μ_T > 5: soft, large,
//! strongly adhering contacts, where the adhesion deforms the contact itself), `auto` fits
//! the JKR law (`--model jkr`, with the work of adhesion w_adh) on the same points as well,
//! and the criterion compares it with the others. The transition counts: a DMT-type fit of a
//! JKR curve mimics the adhesion inside the contact with a long attraction range a_F0, which
//! as Tabor's z₀ lowers μ_T (a JKR curve of μ_T ≈ 460 fits `dmt` with μ_T ≈ 0.4). It is
//! not nested in `dmt` or `ad` (only `hertz` is its limit w_adh → 0); the BIC compares
//! non-nested models as well as nested ones.

use crate::judge::Regime;
use crate::model::FitModel;
use crate::quantity::{Free, Quantity};
use crate::report::FitReport;
use crate::run::plan::Prepared;

/// The free quantities of the JKR candidate, where the `chosen` candidate's report has a
/// determined Tabor parameter outside the DMT regime and the plan's free quantities include the modulus (E or E*):
/// those of the plan JKR has (the modulus), and w_adh. `None` otherwise, and where the plan
/// fits a tip other than the paraboloid.
pub(super) fn jkr_candidate(
    prepared: &Prepared<'_>,
    chosen: Option<&FitReport>,
) -> Option<Vec<Free>> {
    let regime = chosen
        .and_then(|r| r.tabor.as_ref())
        .is_some_and(|t| t.determined && t.regime != Regime::Dmt);
    if !regime || prepared.setup.tip_law().is_some() {
        return None;
    }
    let mut free: Vec<Free> = (prepared.free.iter())
        .filter(|f| FitModel::Jkr.check_free(&[f.quantity]).is_ok())
        .copied()
        .collect();
    let has = |free: &[Free], q: Quantity| free.iter().any(|f| f.quantity == q);
    if !(has(&free, Quantity::E) || has(&free, Quantity::EStar)) {
        return None;
    }
    if !has(&free, Quantity::WAdh) {
        free.push(Free {
            quantity: Quantity::WAdh,
            bounds: None,
        });
    }
    Some(free)
}
