//! The terminal table of a fit report and the readable forms of its numbers (`value ±
//! error unit` in the SI prefix that reads it 1 to 999, the verdict line); the report type
//! itself holds data only.

use std::fmt::Write as _;

use crate::experiment::{Nuisance, RangeFrom};
use crate::judge::Estimate;
use crate::judge::Regime;
use crate::quantity::Bound;
use crate::report::fit_report::FitReport;
use adhfit_afm::afm::NoiseMethod;

impl FitReport {
    /// A readable table for the terminal: the model and how it stopped, the model selection,
    /// the parameters, each curve's nuisances and contact point, each experiment's residuals,
    /// the correlations, the work, the Tabor parameter, the warnings and the verdict.
    pub fn table(&self) -> String {
        let mut s = String::new();
        heading(self, &mut s);
        model_selection(self, &mut s);
        parameters(self, &mut s);
        curves(self, &mut s);
        experiments(self, &mut s);
        correlation(self, &mut s);
        effort_and_tabor(self, &mut s);
        for w in &self.warnings {
            let _ = writeln!(s, "warning: {w}");
        }
        let _ = writeln!(s, "{}", self.verdict_line());
        s
    }

    /// The verdict and its reasons on one line: `verdict: good`, or `verdict: poor (2
    /// reasons: at_bound, misfit)`.
    pub fn verdict_line(&self) -> String {
        if self.reasons.is_empty() {
            return format!("verdict: {}", self.status.name());
        }
        let names: Vec<&str> = (self.reasons.iter())
            .map(|r| r.split_once(':').map_or(r.as_str(), |(n, _)| n))
            .collect();
        format!(
            "verdict: {} ({} reason{}: {})",
            self.status.name(),
            names.len(),
            if names.len() == 1 { "" } else { "s" },
            names.join(", ")
        )
    }
}

/// The model and why the optimiser stopped.
fn heading(r: &FitReport, s: &mut String) {
    let _ = writeln!(
        s,
        "fit ({}): {} — {}",
        r.model,
        if r.converged {
            "converged"
        } else {
            "NOT converged"
        },
        r.reason
    );
}

/// The candidates of `--model auto` with their criterion, where there are some.
fn model_selection(r: &FitReport, s: &mut String) {
    if let Some(sel) = &r.model_selection {
        let _ = writeln!(
            s,
            "model selection ({}: χ²_eff + k ln n_eff; the smallest among the good candidates, \
             implausible ones excluded):",
            sel.criterion.to_uppercase()
        );
        for c in &sel.candidates {
            let d = c
                .delta_bic
                .map_or("not eligible".into(), |d| format!("ΔBIC {d:.1}"));
            // The kind of exclusion only ("implausible"); the whole reason is in the report.
            let status = match &c.excluded {
                Some(why) => format!("excluded: {}", why.split(':').next().unwrap_or(why)),
                None => c.status.name().to_string(),
            };
            let _ = writeln!(
                s,
                "  {:<6} {:<28} χ²_eff {:>12.4e}  k {:>3}  BIC {:>12.4e}  {d}, {status}{}",
                c.model,
                c.free.join(","),
                c.chi2,
                c.parameters,
                c.bic,
                if c.chosen { "  ← chosen" } else { "" }
            );
        }
        if let Some(r) = sel.cost_ratio {
            let _ = writeln!(s, "  cost ratio (next best / chosen): {r:.4e}");
        }
    }
}

/// The fitted and derived parameters: the numbers, then their readable forms.
fn parameters(r: &FitReport, s: &mut String) {
    let _ = writeln!(
        s,
        "{:<8} {:>13} {:>13} {:>8} {:>13}  unit",
        "param", "value", "std error", "rel", "initial"
    );
    for (name, e) in r.parameters.iter().chain(&r.derived) {
        let rel = e.std_error.map_or("-".to_string(), |x| {
            format!("{:.2}%", 100.0 * x / e.value.abs())
        });
        let _ = writeln!(
            s,
            "{name:<8} {:>13.6e} {:>13} {rel:>8} {:>13.6e}  {}",
            e.value,
            fmt_se(e),
            e.initial,
            e.unit
        );
    }
    let values: Vec<String> = (r.parameters.iter().chain(&r.derived))
        .map(|(name, e)| format!("{name} = {}", readable(e.value, e.std_error, e.unit)))
        .collect();
    let _ = writeln!(s, "  {}", values.join("; "));
}

/// Each curve's nuisances, noise and contact point.
fn curves(r: &FitReport, s: &mut String) {
    for (name, n) in &r.nuisance {
        let _ = writeln!(
            s,
            "curve {name}: contact offset {:.4e} m, force offset {:.4e} N{}, noise {:.3e} N \
             ({})",
            n.contact_offset,
            n.force_offset,
            n.baseline_slope
                .map_or(String::new(), |b| format!(", slope {b:.4e} N/m"))
                + &n.retract_offset
                    .map_or(String::new(), |r| format!(", retract offset {r:.4e} N")),
            n.noise,
            noise_origin(n)
        );
        let cp = &n.contact_point;
        let rounds = match cp.range_from {
            RangeFrom::Estimate => "the range from the estimate".to_string(),
            RangeFrom::Fitted => format!(
                "the range from the fitted contact point ({} fit{})",
                cp.range_rounds,
                if cp.range_rounds == 1 { "" } else { "s" }
            ),
        };
        let _ = writeln!(
            s,
            "  contact point (tip position) {:.4e} m{}, estimate {:.4e} m ({}), shift {:+.4e} \
             m; {rounds}",
            cp.tip_position_m,
            cp.std_error_m
                .map_or(String::new(), |e| format!(" ± {e:.2e}")),
            cp.estimate_tip_position_m,
            cp.method.name(),
            cp.shift_m,
        );
        let _ = writeln!(
            s,
            "  contact point {}, maximum indentation {}{}, pull-off force {}",
            readable(cp.tip_position_m, cp.std_error_m, "m"),
            readable(n.max_indentation_m, None, "m"),
            n.max_indentation_retract_m
                .map_or(String::new(), |r| format!(
                    " (approach; retract {})",
                    readable(r, None, "m")
                )),
            n.pull_off_n
                .map_or("- (no retract)".into(), |f| readable(f, None, "N")),
        );
    }
}

/// Each experiment's points, residual RMS and R², with a lateral experiment's records.
fn experiments(r: &FitReport, s: &mut String) {
    let _ = writeln!(
        s,
        "{:<40} {:>6} {:>12} {:>10}",
        "experiment", "points", "rms", "R²"
    );
    for e in &r.experiments {
        let _ = writeln!(
            s,
            "{:<40} {:>6} {:>12.4e} {:>10}  {}",
            e.name,
            e.points,
            e.rms,
            e.r2.map_or("-".into(), |r| format!("{r:.6}")),
            e.rms_unit
        );
        for r in e.lateral.iter().flat_map(|l| &l.records) {
            let _ = writeln!(
                s,
                "  record {:<6} F_N {:>9} {:<9} F_c {:>9} (loop {:>9})  k_eff {:>10}  \
                 slips {:>3.0} %",
                r.record,
                readable(r.load_n, None, "N"),
                r.branch,
                readable(r.friction_n, None, "N"),
                readable(r.measured_friction_n, None, "N"),
                readable(r.stick_slope_n_m, None, "N/m"),
                100.0 * r.slip_fraction
            );
        }
        for w in e.depth_profile.iter().flatten() {
            let _ = writeln!(
                s,
                "  depth {:>10} – {:<10} E {:>22}  ({} points)",
                depth(w.from_m),
                depth(w.to_m),
                w.e.map_or("-".into(), |e| readable(e, w.e_std_error, "Pa")),
                w.points
            );
        }
    }
}

/// The correlation matrix of the free parameters, where there are two or more.
fn correlation(r: &FitReport, s: &mut String) {
    if r.correlation.len() > 1 {
        let _ = writeln!(s, "correlation:");
        for (name, row) in r.free.iter().zip(&r.correlation) {
            let cells: Vec<String> = row.iter().map(|r| format!("{r:>7.3}")).collect();
            let _ = writeln!(s, "  {name:<8} {}", cells.join(" "));
        }
    }
}

/// The condition number, cost and work, and the Tabor parameter where there is one.
fn effort_and_tabor(r: &FitReport, s: &mut String) {
    let _ = writeln!(
        s,
        "condition number {:.3e}; cost {:.6e}; {} iterations, {} cost and {} Jacobian \
         evaluations, {} start(s) (limit {} iterations each), {:.3} s",
        r.condition_number,
        r.cost,
        r.effort.iterations,
        r.effort.cost_evaluations,
        r.effort.gradient_evaluations,
        r.effort.starts,
        r.effort.max_iterations,
        r.effort.wall_time_s
    );
    if let Some(t) = &r.tabor {
        let _ = writeln!(
            s,
            "Tabor parameter {:.3} ({}{}): W_a = {:.3e} J/m², z0 = {:.3e} m ({})",
            t.value,
            match t.regime {
                Regime::Dmt => "DMT regime",
                Regime::Transition => "DMT–JKR transition",
                Regime::Jkr => "JKR regime: this model does not hold",
            },
            if t.determined { "" } else { "; not determined" },
            t.work_of_adhesion_j_m2,
            t.z0_m,
            t.mapping
        );
    }
}

/// Where a curve's noise came from, for the table: the method, the baseline's lag-1
/// autocorrelation and the factor on the standard errors.
fn noise_origin(n: &Nuisance) -> String {
    match &n.noise_autocorrelation {
        Some(a) => format!(
            "{}, {} points, lag-1 autocorrelation {:.3}: standard errors ×{:.3} (Newey–West, \
             {:.0} lags)",
            n.noise_method.name(),
            n.noise_points,
            a.first().copied().unwrap_or(f64::NAN),
            n.std_error_inflation,
            n.noise_bandwidth
        ),
        None if n.noise_method == NoiseMethod::SecondDifferences => {
            "second differences: baseline too short, no autocorrelation".to_string()
        }
        None => n.noise_method.name().to_string(),
    }
}

/// `value ± std_error unit` in the SI prefix that reads the value 1 to 999 (`291.82 ± 0.41
/// Pa`, `38.64 ± 0.02 GPa`, `51.4731 µm ± 1.98 nm`), with the digits the error supports
/// (two significant digits of the error; four of the value without one). Dimensionless
/// values (`-`) keep their unit-free form.
pub fn readable(value: f64, std_error: Option<f64>, unit: &str) -> String {
    use adhfit_core::si::{prefix_for, sig, VALUE_PREFIXES};
    if unit == "-" || unit.is_empty() || !value.is_finite() {
        return match std_error {
            Some(e) => format!("{} ± {}", sig(value, 4), sig(e, 2)),
            None => sig(value, 4),
        };
    }
    let p = prefix_for(value, &VALUE_PREFIXES);
    let (v, unit) = (value / p.factor, format!("{}{unit}", p.symbol));
    match std_error.filter(|e| e.is_finite() && *e > 0.0) {
        Some(e) => {
            let e = e / p.factor;
            // Decimals down to the error's second significant digit.
            let decimals = (1 - e.log10().floor() as i32).clamp(0, 12) as usize;
            format!("{v:.decimals$} ± {e:.decimals$} {unit}")
        }
        None => format!("{} {unit}", sig(v, 4)),
    }
}

/// An indentation depth [m] as [`readable`] writes it, 0 as `0 m`.
fn depth(x: f64) -> String {
    match x == 0.0 {
        true => "0 m".into(),
        false => readable(x, None, "m"),
    }
}

fn fmt_se(e: &Estimate) -> String {
    match (e.at_bound, e.std_error) {
        (Some(Bound::Lower), _) => "at lower bound".into(),
        (Some(Bound::Upper), _) => "at upper bound".into(),
        (None, Some(s)) => format!("{s:.4e}"),
        (None, None) => "undetermined".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::readable;

    #[test]
    fn values_read_in_their_prefix_with_the_digits_their_error_supports() {
        assert_eq!(readable(291.82002, Some(0.40729), "Pa"), "291.82 ± 0.41 Pa");
        assert_eq!(
            readable(3.8644e10, Some(2.16e7), "Pa"),
            "38.644 ± 0.022 GPa"
        );
        assert_eq!(readable(2.5e3, Some(120.0), "Pa"), "2.50 ± 0.12 kPa");
        assert_eq!(readable(4.941e-9, None, "N"), "4.941 nN");
        assert_eq!(readable(290.9, Some(9.5), "-"), "290.9 ± 9.5");
    }
}
