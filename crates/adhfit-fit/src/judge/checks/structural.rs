//! Structural checks: what the kinds of data can carry (docs/model.md §6, §9). A parameter that
//! no experiment of the fit can determine is marked, so the numerical checks do not report
//! it again.

use crate::experiment::dispatch;
use crate::judge::checks::Findings;
use crate::judge::verdict::Check;
use crate::objective::Objective;
use crate::quantity::Quantity;

/// Tangential parameters without tangential data, and a critical velocity alone (which fixes
/// only W = k_H a_F0 F_L and not the modulus). Returns, per free parameter, whether it is
/// structurally undetermined.
pub(super) fn structural(obj: &Objective, names: &[&str], w: &mut Findings) -> Vec<bool> {
    let tangential = obj
        .experiments
        .iter()
        .any(|e| dispatch!(&e.kind, m => m.tangential()));
    let shaped = obj
        .experiments
        .iter()
        .any(|e| !dispatch!(&e.kind, m => m.only_work_of_adhesion()));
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
    structural
}
