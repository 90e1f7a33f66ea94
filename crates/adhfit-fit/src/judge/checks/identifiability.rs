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
            if r.abs() > MAX_CORRELATION && !structural[i] && !structural[j] {
                w.push(Check::Correlated, correlated(report, names, j, i, r));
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

/// Correlations beyond this (in absolute value) are reported with the combination the data
/// fix.
const MAX_CORRELATION: f64 = 0.99;

/// The warning for the free parameters `names[a]` and `names[b]` correlated by `r`: for two
/// of a_F0, F_L and k_H, the data fix W = k_H a_F0 F_L (with its relative error, when W is
/// derived) and the fit should free W in place of k_H; otherwise the pair's combination.
fn correlated(report: &Evidence<'_>, names: &[&str], a: usize, b: usize, r: f64) -> String {
    let adhesion = |n: &str| matches!(n, "a_F0" | "F_L" | "k_H");
    let (x, y) = (names[a], names[b]);
    if adhesion(x) && adhesion(y) && (x == "k_H" || y == "k_H") {
        let w_error = (report.parameters.iter())
            .chain(report.derived)
            .find(|(n, _)| n == "W")
            .and_then(|(_, e)| e.std_error.map(|s| 100.0 * s / e.value.abs()))
            .map_or(String::new(), |p| format!(" (±{p:.2} %)"));
        let free: Vec<&str> = names
            .iter()
            .map(|&n| if n == "k_H" { "W" } else { n })
            .collect();
        return format!(
            "{x} and {y} are correlated (ρ = {r:.4}): the data fix W = k_H a_F0 F_L{w_error} \
             rather than {x} and {y} apart; fit W in place of k_H (--free {})",
            free.join(",")
        );
    }
    format!(
        "{x} and {y} are strongly correlated (ρ = {r:.4}): the data determine mainly a \
         combination of them"
    )
}
