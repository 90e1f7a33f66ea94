//! The work–precision report of `adhfit bench`: its measured figures ([`Report`], written as
//! `bench.json`) and its renderings as CSV (the impact ladder) and markdown (ladder, cheapest
//! setting per accuracy, the performance targets).

use std::fmt::Write as _;

use serde::Serialize;

use crate::bench::workprecision::{cheapest, Failure, ImpactPoint};
use crate::contact::model::Model;

/// The figures measured against the performance targets.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Targets {
    /// Median time [s] of one AD2 impact at the cheapest setting within 1e-6 (none reached it:
    /// `None`).
    #[serde(rename = "impact_1e-6_time_s")]
    pub impact_1e_6: Option<f64>,
    /// The same within 1e-4 [s].
    #[serde(rename = "impact_1e-4_time_s")]
    pub impact_1e_4: Option<f64>,
    /// Cost of the rebound Jacobian for 1 parameter over one f64 impact [-].
    pub jacobian1_over_f64: f64,
    /// The same for 4 parameters [-].
    pub jacobian4_over_f64: f64,
    /// The same for 6 parameters [-].
    pub jacobian6_over_f64: f64,
    /// Median time [s] of the quasi-static force on a 2000-point curve.
    pub curve_eval_2000_s: f64,
    /// Median time [s] of a 4 + 2 parameter fit to a 2000-point curve.
    pub fit_2000_s: f64,
    /// Wall time [s] of 1024 such fits on 2 threads (not measured with `--quick`: `None`).
    pub batch_1024_2threads_s: Option<f64>,
}

/// Everything `adhfit bench` measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// CPU model, logical cores and OS.
    pub machine: String,
    /// `release` or `debug`.
    pub profile: &'static str,
    /// adhfit's version.
    pub version: &'static str,
    /// Whether the short ladder and budgets were used.
    pub quick: bool,
    /// The work–precision ladder of every model.
    pub impact: Vec<ImpactPoint>,
    /// Settings of the ladder that failed.
    pub failures: Vec<Failure>,
    /// The figures against the targets.
    pub targets: Targets,
    /// Curves fitted in the batch.
    pub batch_curves: usize,
    /// Wall time [s] of the batch.
    pub batch_s: f64,
    /// Fits of the batch that converged (in the markdown, not in the JSON).
    #[serde(skip)]
    pub batch_converged: usize,
}

/// The machine as the report names it: CPU model, logical cores, OS.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} logical cores, {}", std::env::consts::OS)
}

impl Report {
    /// The impact ladder as CSV (`bench.csv`), SI units.
    pub fn csv(&self) -> String {
        let mut s =
            String::from("model,method,setting,error,time_per_impact_s,force_evaluations\n");
        for p in &self.impact {
            let _ = writeln!(
                s,
                "{},{},{:e},{:e},{:e},{}",
                p.model, p.method, p.setting, p.error, p.time_per_impact_s, p.force_evaluations
            );
        }
        s
    }

    /// The report as markdown (`bench.md`, also printed): the ladder, the cheapest setting per
    /// accuracy, and the targets with their status.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# adhfit work–precision report\n");
        let _ = writeln!(
            s,
            "adhfit {} ({} build) on {}{}. Reference oblique impact of MODEL.md §6 (AD2 and the \
             others); error = largest relative deviation of the rebound v_N, v_T, ω and of t_L, \
             t_U, t_A from dopri5 at tolerance 1e-13; time = median wall time per impact on one \
             core.\n",
            self.version,
            self.profile,
            self.machine,
            if self.quick { " (--quick)" } else { "" }
        );
        self.ladder_table(&mut s);
        self.cheapest_table(&mut s);
        self.targets_table(&mut s);
        let _ = writeln!(
            s,
            "\nBatch measured: {} curves in {:.2} s on 2 threads, {} converged.",
            self.batch_curves, self.batch_s, self.batch_converged
        );
        s
    }

    fn ladder_table(&self, s: &mut String) {
        let _ = writeln!(
            s,
            "| model | method | setting | error | time | force evaluations |"
        );
        let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- |");
        for p in &self.impact {
            let setting = match p.method {
                "verlet" => format!("dt = {:.3e} s", p.setting),
                _ => format!("tol = {:.0e}", p.setting),
            };
            let _ = writeln!(
                s,
                "| {} | {} | {setting} | {:.2e} | {} | {} |",
                p.model,
                p.method,
                p.error,
                us(p.time_per_impact_s),
                p.force_evaluations
            );
        }
        for f in &self.failures {
            let _ = writeln!(
                s,
                "\nfailed: {} {} {:e}: {}",
                f.model, f.method, f.setting, f.error
            );
        }
    }

    fn cheapest_table(&self, s: &mut String) {
        let _ = writeln!(s, "\n## Cheapest setting per accuracy\n");
        let _ = writeln!(s, "| model | accuracy | method | setting | time |");
        let _ = writeln!(s, "| --- | --- | --- | --- | --- |");
        for model in Model::PRESETS {
            for acc in [1e-4, 1e-6, 1e-8] {
                match cheapest(&self.impact, &model.to_string(), acc) {
                    Some(p) => {
                        let _ = writeln!(
                            s,
                            "| {model} | {acc:.0e} | {} | {:.3e} | {} |",
                            p.method,
                            p.setting,
                            us(p.time_per_impact_s)
                        );
                    }
                    None => {
                        let _ = writeln!(s, "| {model} | {acc:.0e} | none reached it | | |");
                    }
                }
            }
        }
    }

    fn targets_table(&self, s: &mut String) {
        let t = &self.targets;
        let _ = writeln!(s, "\n## Targets\n");
        let _ = writeln!(s, "| quantity | measured | target | status |");
        let _ = writeln!(s, "| --- | --- | --- | --- |");
        target(
            s,
            "AD2 impact, all quantities within 1e-6",
            t.impact_1e_6,
            20e-6,
            us,
        );
        target(s, "AD2 impact within 1e-4", t.impact_1e_4, 20e-6, us);
        let ratio = |x: f64| format!("{x:.2}×");
        target(
            s,
            "Jacobian, 6 parameters / f64 impact",
            Some(t.jacobian6_over_f64),
            4.0,
            ratio,
        );
        let _ = writeln!(
            s,
            "| Jacobian, 1 and 4 parameters / f64 impact | {:.2}×, {:.2}× | | |",
            t.jacobian1_over_f64, t.jacobian4_over_f64
        );
        let _ = writeln!(
            s,
            "| quasi-static force, 2000-point curve (no target) | {} | | |",
            us(t.curve_eval_2000_s)
        );
        let ms = |x: f64| format!("{:.2} ms", x * 1e3);
        target(
            s,
            "fit 4 + 2 parameters, 2000 points",
            Some(t.fit_2000_s),
            2e-3,
            ms,
        );
        let sec = |x: f64| format!("{x:.2} s");
        target(
            s,
            "1024 such fits on 2 threads",
            t.batch_1024_2threads_s,
            2.0,
            sec,
        );
    }
}

/// Seconds as microseconds with one decimal.
fn us(s: f64) -> String {
    format!("{:.1} µs", s * 1e6)
}

/// One target line: measured value, the target, and by how much it is missed.
fn target(s: &mut String, what: &str, value: Option<f64>, goal: f64, unit: fn(f64) -> String) {
    let _ = match value {
        Some(v) if v <= goal => writeln!(s, "| {what} | {} | ≤ {} | met |", unit(v), unit(goal)),
        Some(v) => writeln!(
            s,
            "| {what} | {} | ≤ {} | missed by {:.1}× |",
            unit(v),
            unit(goal),
            v / goal
        ),
        None => writeln!(s, "| {what} | not measured | ≤ {} | - |", unit(goal)),
    };
}
