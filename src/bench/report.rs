//! The work–precision report of `adhfit bench`: its measured figures ([`Report`], written as
//! `bench.json`) and its renderings as CSV (the impact ladder) and markdown (ladder, cheapest
//! setting per accuracy, the performance targets with status, factor and what would close a
//! miss, the Hertz fits, the map, the critical velocity).

use std::fmt::Write as _;

use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use crate::bench::hertz::HertzFit;
use crate::bench::map::MapRun;
use crate::bench::peers::Peers;
use crate::bench::target::{Status, TargetEntry, Unit, TARGETS};
use crate::bench::workprecision::{cheapest, Failure, ImpactPoint};
use adhfit::contact::Model;
use adhfit::impact::Critical;

/// The figures measured against the performance targets (bench.json's `targets`: plain
/// numbers, `null` where not measured; [`Report::target_status`] judges them).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub(crate) struct Targets {
    /// Median time [s] of one AD2 impact at the cheapest setting within 1e-6 (none reached it:
    /// `None`).
    #[serde(rename = "impact_1e-6_time_s")]
    pub impact_1e_6: Option<f64>,
    /// The same within 1e-4 [s].
    #[serde(rename = "impact_1e-4_time_s")]
    pub impact_1e_4: Option<f64>,
    /// Cost of the rebound Jacobian for 1 parameter over one f64 impact [-].
    pub jacobian1_over_f64: Option<f64>,
    /// The same for 4 parameters [-].
    pub jacobian4_over_f64: Option<f64>,
    /// The same for 6 parameters [-].
    pub jacobian6_over_f64: Option<f64>,
    /// Median time [s] of the quasi-static force on a 2000-point curve.
    pub curve_eval_2000_s: Option<f64>,
    /// Median time [s] of a 4 + 2 parameter fit to a 2000-point curve.
    pub fit_2000_s: Option<f64>,
    /// Wall time [s] of 1024 such fits on 2 threads (not measured with `--quick`: `None`).
    pub batch_1024_2threads_s: Option<f64>,
    /// Median time [s] of the Hertz fit (E, contact point, baseline) of the 2000-point real
    /// JPK approach (`bench::hertz`).
    pub fit_hertz_2000_s: Option<f64>,
    /// The same for the 6000-point real approach [s] (the shipped example curve).
    pub fit_hertz_6000_s: Option<f64>,
    /// The same for the 10 000-point real approach [s].
    pub fit_hertz_10000_s: Option<f64>,
    /// Wall time [s] of the Hertz fits of a 128 × 128 map of 1000-point curves from its file on
    /// 2 threads (`bench::map`; not measured with `--quick`: `None`).
    pub qi_map_16384_2threads_s: Option<f64>,
    /// Median time of the objective's Jacobian (4 + 2 coordinates; `Objective::jacobian_rows`,
    /// the row-major buffer the optimiser takes) on the 2000-point curve over that of its f64
    /// residuals, timed alternately [-]. Both calls run the whole
    /// objective (prediction, fitting range, weights), so the ratio is the cost of the
    /// dual-number directions.
    pub curve_jacobian_2000_over_eval: Option<f64>,
    /// The same Jacobian time over the bare quasi-static force of the curve
    /// (`curve_eval_2000_s`) [-], the ratio issue 15 quoted (28×).
    pub curve_jacobian_2000_over_path_force: Option<f64>,
    /// Impact simulations of the AD2 critical velocity to 1e-9 relative on the reference
    /// scene.
    pub critical_velocity_simulations: Option<u32>,
}

impl Targets {
    /// The figure bench.json's `targets` holds under `key`, if measured (`None` also for a
    /// key that is not there).
    pub(crate) fn value(&self, key: &str) -> Option<f64> {
        match key {
            "impact_1e-6_time_s" => self.impact_1e_6,
            "impact_1e-4_time_s" => self.impact_1e_4,
            "jacobian1_over_f64" => self.jacobian1_over_f64,
            "jacobian4_over_f64" => self.jacobian4_over_f64,
            "jacobian6_over_f64" => self.jacobian6_over_f64,
            "curve_eval_2000_s" => self.curve_eval_2000_s,
            "fit_2000_s" => self.fit_2000_s,
            "batch_1024_2threads_s" => self.batch_1024_2threads_s,
            "fit_hertz_2000_s" => self.fit_hertz_2000_s,
            "fit_hertz_6000_s" => self.fit_hertz_6000_s,
            "fit_hertz_10000_s" => self.fit_hertz_10000_s,
            "qi_map_16384_2threads_s" => self.qi_map_16384_2threads_s,
            "curve_jacobian_2000_over_eval" => self.curve_jacobian_2000_over_eval,
            "curve_jacobian_2000_over_path_force" => self.curve_jacobian_2000_over_path_force,
            "critical_velocity_simulations" => self.critical_velocity_simulations.map(f64::from),
            _ => None,
        }
    }

    /// Every target of [`TARGETS`] judged on these figures, in the catalogue's order.
    pub(crate) fn status(&self) -> Vec<TargetEntry> {
        TARGETS.iter().map(|t| t.judge(self.value(t.key))).collect()
    }
}

/// What a run of the bench measured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Scope {
    /// Everything.
    #[default]
    All,
    /// Only the Hertz fits of the real curves (`--hertz-only`, for
    /// `scripts/nanite_compare.py`).
    HertzFits,
    /// Only the QI map, fitted and decoded alone (`--map-only`).
    Map,
}

/// Everything `adhfit bench` measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct Report {
    /// CPU model, logical cores and OS.
    pub machine: String,
    /// `release` or `debug`.
    pub profile: &'static str,
    /// adhfit's version.
    pub version: &'static str,
    /// Whether the short ladder and budgets were used.
    pub quick: bool,
    /// `all`, or `hertz_fits` for `--hertz-only`.
    pub scope: Scope,
    /// The work–precision ladder of every model.
    pub impact: Vec<ImpactPoint>,
    /// Settings of the ladder that failed.
    pub failures: Vec<Failure>,
    /// The figures against the targets, as plain numbers.
    pub targets: Targets,
    /// Every target with its figure, target, unit, status, factor and, for a miss, what would
    /// close it (a map by the keys of `targets`, in the order of
    /// [`TARGETS`](crate::bench::target::TARGETS)).
    #[serde(serialize_with = "by_key")]
    pub target_status: Vec<TargetEntry>,
    /// The Hertz fits of the real curves, 2000, 6000 and 10 000 points.
    pub hertz: Vec<HertzFit>,
    /// The map fit (the small map with `--quick`); `None` when not measured.
    pub qi_map: Option<MapRun>,
    /// The AD2 critical velocity search on the reference scene; `None` when not measured.
    pub critical_velocity: Option<Critical>,
    /// Curves fitted in the batch.
    pub batch_curves: usize,
    /// Wall time [s] of the batch; `None` when not measured.
    pub batch_s: Option<f64>,
    /// Fits of the batch that converged (in the markdown, not in the JSON).
    #[serde(skip)]
    pub batch_converged: usize,
    /// The side-by-side comparison with nanite (`--peers`); `None` when not asked for (and
    /// `measured: false` with the reason when asked for but nanite is not available).
    pub peers: Option<Peers>,
}

/// The target entries as a map by key, in order.
fn by_key<S: Serializer>(v: &[TargetEntry], s: S) -> Result<S::Ok, S::Error> {
    let mut m = s.serialize_map(Some(v.len()))?;
    for e in v {
        m.serialize_entry(e.key, e)?;
    }
    m.end()
}

/// The machine as the report names it: CPU model, logical cores, OS.
pub(super) fn machine() -> String {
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
    pub(crate) fn csv(&self) -> String {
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
    /// accuracy, the targets with their status, factor and what would close a miss, then the
    /// figures behind them.
    pub(crate) fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# adhfit work–precision report\n");
        let _ = writeln!(
            s,
            "adhfit {} ({} build) on {}{}{}.",
            self.version,
            self.profile,
            self.machine,
            if self.quick { " (--quick)" } else { "" },
            match self.scope {
                Scope::All => "",
                Scope::HertzFits => " (--hertz-only: the Hertz fits alone)",
                Scope::Map => " (--map-only: the map alone)",
            }
        );
        if !self.impact.is_empty() || !self.failures.is_empty() {
            let _ = writeln!(
                s,
                "\nReference oblique impact of docs/model.md §8 (AD2 and the others); error = largest \
                 relative deviation of the rebound v_N, v_T, ω and of t_L, t_U, t_A from dopri5 \
                 at tolerance 1e-13; time = median wall time per impact on one core.\n"
            );
            self.ladder_table(&mut s);
            self.cheapest_table(&mut s);
        }
        targets_table(&mut s, &self.target_status);
        self.details(&mut s);
        if let Some(p) = &self.peers {
            peers_table(&mut s, p);
        }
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

    /// The figures behind the targets: the other Jacobian ratios, the Hertz fits, the map,
    /// the critical velocity and the batch.
    fn details(&self, s: &mut String) {
        let t = &self.targets;
        let _ = writeln!(s, "\n## Behind the targets\n");
        if let (Some(j1), Some(j4)) = (t.jacobian1_over_f64, t.jacobian4_over_f64) {
            let _ = writeln!(
                s,
                "- Impact Jacobian for 1 and 4 parameters: {j1:.2}× and {j4:.2}× an f64 impact."
            );
        }
        if let Some(e) = t.curve_eval_2000_s {
            let _ = writeln!(
                s,
                "- Quasi-static force of the 2000-point curve (no target): {}.",
                us(e)
            );
        }
        if let Some(r) = t.curve_jacobian_2000_over_path_force {
            let _ = writeln!(
                s,
                "- Curve Jacobian over that bare force evaluation: {r:.1}× (the target is \
                 judged against one f64 residual evaluation of the objective)."
            );
        }
        if !self.hertz.is_empty() {
            let _ = writeln!(
                s,
                "\nHertz fits of the shipped real JPK curves (R = 5 µm, ν = 0.5, free E, \
                 contact point, baseline; approach only; median of the fit call):\n"
            );
            let _ = writeln!(
                s,
                "| file | points | E | iterations | residuals, Jacobians | time | one residual, \
                 one Jacobian | evaluations' share |"
            );
            let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- | --- | --- |");
            let sec = |x| Unit::Seconds.format(x);
            for h in &self.hertz {
                let _ = writeln!(
                    s,
                    "| {} | {} | {:.6e} Pa | {}{} | {}, {} | {} | {}, {} | {:.0} % |",
                    h.file,
                    h.points,
                    h.youngs_modulus_pa,
                    h.iterations,
                    if h.converged { "" } else { " (not converged)" },
                    h.cost_evaluations,
                    h.gradient_evaluations,
                    sec(h.time_s),
                    sec(h.residuals_s),
                    sec(h.jacobian_s),
                    100.0 * h.evaluation_share()
                );
            }
        }
        if let Some(m) = &self.qi_map {
            let cpu = |c: Option<f64>| c.map_or(String::new(), |c| format!(", CPU {c:.2} s"));
            let _ = writeln!(
                s,
                "\nMap measured: {}×{} curves of {} points ({:.1} MB, written in {:.1} s), \
                 Hertz fits from the file on {} threads in {:.2} s{}, {} converged. Decoding \
                 alone (every curve read and made a fit curve as the batch reads it, no fit; \
                 the same threads): {:.2} s{}, {} curves; the fit overlaps decoding with \
                 fitting, so decoding bounds it from below ({:.2}× the decode time).",
                m.nx,
                m.ny,
                m.points_per_curve,
                m.file_bytes as f64 / 1e6,
                m.write_s,
                m.threads,
                m.fit_s,
                cpu(m.fit_cpu_s),
                m.converged,
                m.decode_s,
                cpu(m.decode_cpu_s),
                m.decoded,
                m.fit_s / m.decode_s
            );
        }
        if let Some(c) = &self.critical_velocity {
            let _ = writeln!(
                s,
                "\nCritical velocity (AD2 reference scene, 1e-9 relative): {:.9e} m/s in {} \
                 simulations (closed form {:.9e} m/s).",
                c.simulated, c.simulations, c.closed_form
            );
        }
        if let Some(b) = self.batch_s {
            let _ = writeln!(
                s,
                "\nBatch measured: {} curves in {b:.2} s on 2 threads, {} converged.",
                self.batch_curves, self.batch_converged
            );
        }
    }
}

/// The side-by-side table of `--peers` (or why it was not measured).
fn peers_table(s: &mut String, p: &Peers) {
    let _ = writeln!(s, "\n## Against nanite (--peers)\n");
    if !p.measured {
        let _ = writeln!(
            s,
            "Not measured: {}.",
            p.reason.as_deref().unwrap_or("no reason given")
        );
        return;
    }
    let v = |x: &Option<String>| x.clone().unwrap_or_else(|| "?".into());
    let _ = writeln!(
        s,
        "nanite {} (lmfit {}, afmformats {}; Python {}, {}) and adhfit on the same points: \
         {}, R = {} µm, ν = {}. Side by side in one run, interleaved ({} rounds × {} calls \
         per curve and side); nanite's fit call (`fit_model`) against adhfit's own fit time \
         (`effort.wall_time_s`), medians over every call. nanite's evaluations: lmfit's \
         `nfev` (finite-difference Jacobians included) and the calls of its model residual.\n",
        v(&p.nanite_version),
        v(&p.lmfit_version),
        v(&p.afmformats_version),
        v(&p.python_version),
        v(&p.python),
        p.model,
        p.radius_m * 1e6,
        p.poisson_ratio,
        p.rounds,
        p.repeats
    );
    let _ = writeln!(
        s,
        "| curve | points | nanite | adhfit | nanite / adhfit | E nanite | E adhfit | \
         relative difference | nanite nfev (model calls) | adhfit iterations, residuals, \
         Jacobians |"
    );
    let _ = writeln!(
        s,
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    );
    let sec = |x| Unit::Seconds.format(x);
    for c in &p.curves {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.2}× | {:.6e} Pa | {:.6e} Pa | {:.1e} | {} ({}) | {}, {}, {} |",
            c.file,
            c.points,
            sec(c.nanite_median_s),
            sec(c.adhfit_median_s),
            c.speedup,
            c.nanite_youngs_modulus_pa,
            c.adhfit_youngs_modulus_pa,
            c.modulus_relative_difference,
            c.nanite_nfev,
            c.nanite_model_evaluations,
            c.adhfit_iterations,
            c.adhfit_cost_evaluations,
            c.adhfit_gradient_evaluations
        );
    }
    let _ = writeln!(
        s,
        "\nAgainst the minimum of the same sum of squares on nanite's points (scipy at machine \
         precision, untimed): {}.",
        (p.curves.iter())
            .map(|c| format!(
                "{} points nanite {:.1e}, adhfit {:.1e}",
                c.points, c.nanite_vs_reference, c.adhfit_vs_reference
            ))
            .collect::<Vec<_>>()
            .join("; ")
    );
    if let Some(r) = &p.reason {
        let _ = writeln!(s, "\nLeft out: {r}.");
    }
}

/// Seconds as microseconds with one decimal.
fn us(s: f64) -> String {
    format!("{:.1} µs", s * 1e6)
}

/// The targets table: quantity, measured, target, status, factor and what would close a miss.
fn targets_table(s: &mut String, entries: &[TargetEntry]) {
    let _ = writeln!(s, "\n## Targets\n");
    let _ = writeln!(
        s,
        "Factor: measured / target (target / measured for a bound from below); above 1 the \
         target is missed by that factor.\n"
    );
    let _ = writeln!(
        s,
        "| quantity | key | measured | target | status | factor | what would close it |"
    );
    let _ = writeln!(s, "| --- | --- | --- | --- | --- | --- | --- |");
    for e in entries {
        let measured = e
            .measured
            .map_or("not measured".into(), |m| e.unit.format(m));
        let factor = e.factor.map_or("-".into(), |f| format!("{f:.2}"));
        let status = match e.status {
            Status::Missed => format!(
                "missed by {}×",
                e.factor.map_or("?".into(), |f| format!("{f:.1}"))
            ),
            other => other.name().replace('_', " "),
        };
        let _ = writeln!(
            s,
            "| {} | `{}` | {measured} | {} {} | {status} | {factor} | {} |",
            e.quantity,
            e.key,
            e.bound.symbol(),
            e.unit.format(e.target),
            e.to_close.unwrap_or("")
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::target::target;

    /// A report with the given figures and nothing else measured.
    fn report(targets: Targets) -> Report {
        Report {
            machine: "test machine".into(),
            profile: "release",
            version: "0",
            quick: false,
            scope: Scope::All,
            impact: vec![],
            failures: vec![],
            target_status: targets.status(),
            targets,
            hertz: vec![],
            qi_map: None,
            critical_velocity: None,
            batch_curves: 0,
            batch_s: None,
            batch_converged: 0,
            peers: None,
        }
    }

    /// The markdown row of the target `key`.
    fn row<'a>(md: &'a str, key: &str) -> &'a str {
        md.lines()
            .find(|l| l.contains(&format!("`{key}`")))
            .unwrap_or_else(|| panic!("no row for {key} in\n{md}"))
    }

    #[test]
    fn every_target_key_reads_its_figure() {
        // Distinct figures, so a key wired to the wrong field shows.
        let t = Targets {
            impact_1e_6: Some(1.0),
            impact_1e_4: Some(2.0),
            jacobian1_over_f64: Some(3.0),
            jacobian4_over_f64: Some(4.0),
            jacobian6_over_f64: Some(5.0),
            curve_eval_2000_s: Some(6.0),
            fit_2000_s: Some(7.0),
            batch_1024_2threads_s: Some(8.0),
            fit_hertz_2000_s: Some(9.0),
            fit_hertz_6000_s: Some(10.0),
            fit_hertz_10000_s: Some(11.0),
            qi_map_16384_2threads_s: Some(12.0),
            curve_jacobian_2000_over_eval: Some(13.0),
            curve_jacobian_2000_over_path_force: Some(14.0),
            critical_velocity_simulations: Some(15),
        };
        let json = serde_json::to_value(&t).unwrap();
        let keys = json.as_object().unwrap();
        assert_eq!(keys.len(), 15);
        for (k, v) in keys {
            approx::assert_relative_eq!(t.value(k).unwrap(), v.as_f64().unwrap());
        }
        // Every target has its figure among them.
        for e in t.status() {
            assert!(e.measured.is_some(), "{}", e.key);
        }
        assert_eq!(t.value("no_such_key"), None);
    }

    #[test]
    fn a_missed_target_shows_its_factor_and_what_would_close_it() {
        let r = report(Targets {
            fit_hertz_6000_s: Some(1.25e-3),
            critical_velocity_simulations: Some(8),
            ..Targets::default()
        });
        let md = r.markdown();
        let missed = row(&md, "fit_hertz_6000_s");
        let note = target("fit_hertz_6000_s").unwrap().to_close;
        assert!(missed.contains("1.25 ms"), "{missed}");
        assert!(missed.contains("≤ 500.0 µs"), "{missed}");
        assert!(missed.contains("missed by 2.5×"), "{missed}");
        assert!(missed.contains("| 2.50 |"), "{missed}");
        assert!(missed.contains(note), "{missed}");
        // At the target is met, with its factor and no note.
        let met = row(&md, "critical_velocity_simulations");
        assert!(met.contains("| met | 1.00 |"), "{met}");
        assert!(met.ends_with("|  |"), "{met}");
        // A figure not measured stays in the table.
        let none = row(&md, "qi_map_16384_2threads_s");
        assert!(
            none.contains("not measured") && none.contains("≤ 5.00 s"),
            "{none}"
        );
        assert_eq!(
            md.matches(note).count(),
            1,
            "only the missed Hertz fit has a note"
        );
    }

    #[test]
    fn bench_json_keeps_the_numbers_and_adds_the_status_map() {
        let r = report(Targets {
            impact_1e_6: Some(15e-6),
            jacobian6_over_f64: Some(2.0),
            ..Targets::default()
        });
        let v = serde_json::to_value(&r).unwrap();
        approx::assert_relative_eq!(v["targets"]["impact_1e-6_time_s"].as_f64().unwrap(), 15e-6);
        assert!(v["targets"]["fit_hertz_6000_s"].is_null());
        let st = v["target_status"].as_object().unwrap();
        assert_eq!(st.len(), TARGETS.len());
        let missed = &st["impact_1e-6_time_s"];
        assert_eq!(missed["status"], "missed");
        assert_eq!(missed["bound"], "at_most");
        assert_eq!(missed["unit"], "seconds");
        approx::assert_relative_eq!(
            missed["factor"].as_f64().unwrap(),
            1.5,
            max_relative = 1e-12
        );
        approx::assert_relative_eq!(missed["target"].as_f64().unwrap(), 10e-6);
        assert!(missed["to_close"]
            .as_str()
            .unwrap()
            .contains("dense output"));
        let met = &st["jacobian6_over_f64"];
        assert_eq!(met["status"], "met");
        assert!(met["to_close"].is_null());
        let none = &st["fit_hertz_6000_s"];
        assert_eq!(none["status"], "not_measured");
        assert!(none["measured"].is_null() && none["factor"].is_null());
        // The map keeps the catalogue's order in the text.
        let text = serde_json::to_string(&r).unwrap();
        let status = &text[text.find("\"target_status\"").unwrap()..];
        let at: Vec<usize> = TARGETS
            .iter()
            .map(|t| status.find(&format!("\"{}\":", t.key)).unwrap())
            .collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "{at:?}");
    }

    #[test]
    fn the_peer_table_shows_both_sides_and_a_missing_peer_says_why() {
        use crate::bench::peers::{PeerCurve, PeerOptions, Peers};
        let opts = PeerOptions {
            python: None,
            rounds: 3,
            repeats: 21,
        };
        let mut r = report(Targets::default());
        r.peers = Some(Peers::not_measured(
            "no Python with nanite (x)".into(),
            &opts,
        ));
        let md = r.markdown();
        assert!(md.contains("## Against nanite (--peers)"), "{md}");
        assert!(
            md.contains("Not measured: no Python with nanite (x)."),
            "{md}"
        );
        let mut p = Peers::not_measured(String::new(), &opts);
        p.measured = true;
        p.reason = None;
        p.nanite_version = Some("4.2.3".into());
        p.curves = vec![PeerCurve {
            file: "force-save-example.jpk-force",
            points: 6000,
            nanite_points: 6000,
            nanite_median_s: 6e-3,
            adhfit_median_s: 1e-3,
            speedup: 6.0,
            nanite_youngs_modulus_pa: 291.8124,
            adhfit_youngs_modulus_pa: 291.82,
            modulus_relative_difference: 2.6e-5,
            reference_youngs_modulus_pa: 291.82,
            nanite_vs_reference: 2.6e-5,
            adhfit_vs_reference: 4.4e-10,
            nanite_contact_point_m: 5.1e-5,
            adhfit_contact_point_m: 5.1e-5,
            nanite_nfev: 37,
            nanite_model_evaluations: 40,
            adhfit_iterations: 10,
            adhfit_cost_evaluations: 44,
            adhfit_gradient_evaluations: 2,
            nanite_round_medians_s: vec![6e-3],
            adhfit_round_medians_s: vec![1e-3],
        }];
        r.peers = Some(p);
        let md = r.markdown();
        let row = md
            .lines()
            .find(|l| {
                l.starts_with("| force-save-example.jpk-force | 6000 |") && l.contains("6.00×")
            })
            .unwrap_or_else(|| panic!("{md}"));
        for want in [
            "6.00 ms",
            "1.00 ms",
            "2.918124e2 Pa",
            "2.6e-5",
            "37 (40)",
            "10, 44, 2",
        ] {
            assert!(row.contains(want), "{want} in {row}");
        }
        assert!(md.contains("nanite 4.2.3"), "{md}");
        assert!(
            md.contains("6000 points nanite 2.6e-5, adhfit 4.4e-10"),
            "{md}"
        );
        let v = serde_json::to_value(&r).unwrap();
        approx::assert_relative_eq!(v["peers"]["curves"][0]["speedup"].as_f64().unwrap(), 6.0);
        assert_eq!(v["peers"]["curves"][0]["nanite_nfev"], 37);
    }
}
