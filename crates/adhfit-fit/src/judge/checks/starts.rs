//! Starts and bounds: a parameter that started at 0 or from a stand-in, one that ended at a
//! bound, one that ran away from its start.

use crate::judge::checks::Findings;
use crate::judge::verdict::Check;
use crate::judge::Evidence;
use crate::objective::Objective;
use crate::quantity::Quantity;

/// The checks of each free parameter's start and end (`stand_ins`: the quantities that started
/// from a stand-in value).
pub(super) fn starts_and_bounds(
    obj: &Objective,
    report: &Evidence<'_>,
    stand_ins: &[Quantity],
    w: &mut Findings,
) {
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
}
