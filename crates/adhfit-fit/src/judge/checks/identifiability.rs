//! Numerical identifiability: parameters no experiment depends on, null directions of the
//! Jacobian, strong correlations and large standard errors.

use crate::judge::checks::Findings;
use crate::judge::covariance::Analysis;
use crate::judge::verdict::Check;
use crate::judge::Evidence;

/// The numerical checks of the free parameters `names` (`structural`: those the structural
/// checks already marked).
pub(super) fn identifiability(
    a: &Analysis,
    report: &Evidence<'_>,
    names: &[&str],
    structural: &[bool],
    w: &mut Findings,
) {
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
}
