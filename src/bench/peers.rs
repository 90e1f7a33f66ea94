//! The peer comparison of `adhfit bench --peers`: nanite's Hertz fit and adhfit's on the three
//! real curves of `bench::hertz`, timed side by side in one run.
//!
//! nanite runs in a Python process of its own, `PY nanite_compare.py --serve` (the script is
//! compiled in from `scripts/nanite_compare.py` and written to a scratch directory with the
//! curves), which answers one JSON line per request (the protocol is in the script's
//! docstring). The bench drives it: per round and curve, `repeats` nanite fit calls there, then
//! `repeats` adhfit fit calls here (the order alternating between curves and rounds), so both
//! sides are timed in the same window of a noisy machine and never at the same time. adhfit's
//! time is each fit's own `effort.wall_time_s`; nanite's the `time.perf_counter` span of its
//! `fit_model` call. Medians are over every call of every round.
//!
//! Without a Python that imports nanite the comparison is not measured, and the report says
//! why ([`Peers::not_measured`]); the bench goes on.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::thread::JoinHandle;

use serde::{Deserialize, Serialize};

use crate::bench::hertz::{hertz_plan, modulus, POISSON, RADIUS_M, REAL_CURVES};
use crate::bench::scratch::Scratch;
use crate::bench::target::{Bound, Target, Unit};
use adhfit::error::Result;
use adhfit::fit::{fit, FitReport};

/// The script `--peers` runs, compiled in.
const SCRIPT: &str = include_str!("../../scripts/nanite_compare.py");

/// The interpreters tried, in order, when `--python` is not given.
const PYTHONS: [&str; 2] = ["python3", "python"];

/// The peer target (issue 26): on each of the three real curves adhfit's fit at least this
/// many times faster than nanite's fit call, measured side by side [-].
pub(crate) const TARGET_SPEEDUP: f64 = 5.0;

/// The peer target as the report judges it: the slowest curve's speed-up ([`Peers::min_speedup`]).
pub(crate) const PEER_TARGET: Target = Target {
    key: "peer_speedup_min",
    quantity: "each real curve (2000, 6000, 10 000 points): nanite's fit call / adhfit's fit, \
               side by side (`--peers`; the slowest of the three)",
    value: TARGET_SPEEDUP,
    bound: Bound::AtLeast,
    unit: Unit::Ratio,
    to_close: "cheaper Hertz fits of the real curves (the fit_hertz targets): the table of \
               the peer comparison gives adhfit's iterations and evaluations beside nanite's \
               nfev",
};

/// How the comparison runs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct PeerOptions {
    /// The Python interpreter with nanite; `None`: the first of `python3`, `python` that
    /// imports it.
    pub python: Option<PathBuf>,
    /// Rounds over the three curves [-].
    pub rounds: usize,
    /// Fit calls per curve, side and round [-].
    pub repeats: usize,
}

/// The peer comparison (bench.json's `peers`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct Peers {
    /// Whether it was measured.
    pub measured: bool,
    /// Why not, where not measured.
    pub reason: Option<String>,
    /// The interpreter that ran nanite.
    pub python: Option<String>,
    /// Its Python version.
    pub python_version: Option<String>,
    /// nanite's version.
    pub nanite_version: Option<String>,
    /// lmfit's version (nanite's optimiser).
    pub lmfit_version: Option<String>,
    /// afmformats' version (nanite's reader).
    pub afmformats_version: Option<String>,
    /// The model both sides fit.
    pub model: &'static str,
    /// Probe radius [m].
    pub radius_m: f64,
    /// Sample Poisson ratio [-].
    pub poisson_ratio: f64,
    /// Rounds over the curves.
    pub rounds: usize,
    /// Fit calls per curve, side and round.
    pub repeats: usize,
    /// The target speed-up nanite / adhfit on each curve [-].
    pub target_speedup: f64,
    /// Per curve, 2000, 6000 and 10 000 approach points.
    pub curves: Vec<PeerCurve>,
    /// The smallest speed-up of the curves [-] (the target's figure); `None` where not
    /// measured.
    pub min_speedup: Option<f64>,
}

/// One curve of the comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct PeerCurve {
    /// The file under `data/jpk/`.
    pub file: &'static str,
    /// Points of adhfit's fit.
    pub points: usize,
    /// Points of nanite's fit.
    pub nanite_points: usize,
    /// Median [s] of nanite's fit calls, every round's.
    pub nanite_median_s: f64,
    /// Median [s] of adhfit's fits (`effort.wall_time_s`), every round's.
    pub adhfit_median_s: f64,
    /// nanite's median over adhfit's [-]: how many times faster adhfit is.
    pub speedup: f64,
    /// nanite's fitted E [Pa].
    pub nanite_youngs_modulus_pa: f64,
    /// adhfit's fitted E [Pa].
    pub adhfit_youngs_modulus_pa: f64,
    /// |E_nanite − E_adhfit| / |E_adhfit| [-].
    pub modulus_relative_difference: f64,
    /// E [Pa] at the minimum of the same sum of squares on nanite's points (scipy, machine
    /// precision, untimed).
    pub reference_youngs_modulus_pa: f64,
    /// nanite's E against it, relative [-].
    pub nanite_vs_reference: f64,
    /// adhfit's E against it, relative [-].
    pub adhfit_vs_reference: f64,
    /// nanite's contact point [m] (tip position).
    pub nanite_contact_point_m: f64,
    /// adhfit's contact point [m] (tip position).
    pub adhfit_contact_point_m: f64,
    /// lmfit's `nfev` of nanite's fit: residual evaluations, those of its finite-difference
    /// Jacobians included.
    pub nanite_nfev: u64,
    /// Calls of nanite's model residual function during the fit.
    pub nanite_model_evaluations: u64,
    /// adhfit's iterations (the report's `effort.iterations`).
    pub adhfit_iterations: u64,
    /// adhfit's residual evaluations (`effort.cost_evaluations`).
    pub adhfit_cost_evaluations: u64,
    /// adhfit's Jacobian evaluations (`effort.gradient_evaluations`).
    pub adhfit_gradient_evaluations: u64,
    /// nanite's median [s] per round.
    pub nanite_round_medians_s: Vec<f64>,
    /// adhfit's median [s] per round.
    pub adhfit_round_medians_s: Vec<f64>,
}

/// The first line of `--serve`: whether nanite imported, and the versions.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub(super) struct Ready {
    /// Whether nanite imported.
    pub ready: bool,
    /// Why not.
    #[serde(default)]
    pub error: Option<String>,
    /// nanite's version.
    #[serde(default)]
    pub nanite_version: Option<String>,
    /// lmfit's version.
    #[serde(default)]
    pub lmfit_version: Option<String>,
    /// afmformats' version.
    #[serde(default)]
    pub afmformats_version: Option<String>,
    /// The Python version.
    #[serde(default)]
    pub python: Option<String>,
}

/// nanite's answer to one request: `repeats` timed fit calls of a curve.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub(super) struct NaniteFit {
    /// Approach points nanite fitted.
    pub points: usize,
    /// The time [s] of each fit call.
    pub times_s: Vec<f64>,
    /// Fitted E [Pa].
    pub youngs_modulus_pa: f64,
    /// Fitted contact point [m].
    pub contact_point_m: f64,
    /// lmfit's `nfev`.
    pub nfev: u64,
    /// Calls of the model's residual function during the fit.
    pub model_evaluations: u64,
    /// E [Pa] at the minimum of the sum of squares on nanite's points.
    pub reference_youngs_modulus_pa: f64,
}

/// Parses the ready line of `--serve`.
///
/// # Errors
/// The line is not the ready object, or says nanite is not available (its reason).
pub(super) fn parse_ready(line: &str) -> std::result::Result<Ready, String> {
    let r: Ready = serde_json::from_str(line.trim())
        .map_err(|e| format!("not the ready line of --serve ({e}): {}", clip(line)))?;
    match r.ready {
        true => Ok(r),
        false => Err(r.error.unwrap_or_else(|| "nanite is not available".into())),
    }
}

/// Parses nanite's answer to a request.
///
/// # Errors
/// The answer is an error (its message), or not a fit's answer, or holds no time.
pub(super) fn parse_fit(line: &str) -> std::result::Result<NaniteFit, String> {
    let v: serde_json::Value = serde_json::from_str(line.trim())
        .map_err(|e| format!("not a JSON answer ({e}): {}", clip(line)))?;
    if let Some(e) = v.get("error") {
        return Err(format!(
            "nanite's fit failed: {}",
            e.as_str().unwrap_or("?")
        ));
    }
    let fit: NaniteFit = serde_json::from_value(v)
        .map_err(|e| format!("not a fit's answer ({e}): {}", clip(line)))?;
    match fit.times_s.iter().all(|t| t.is_finite() && *t >= 0.0) && !fit.times_s.is_empty() {
        true => Ok(fit),
        false => Err(format!("no valid fit times in the answer: {}", clip(line))),
    }
}

/// The first 200 characters of `line`, for messages.
fn clip(line: &str) -> String {
    line.trim().chars().take(200).collect()
}

/// What times nanite's fits: the `--serve` process, or a stand-in in tests.
pub(super) trait NaniteSide {
    /// `repeats` timed nanite fits of the curve at `file`.
    ///
    /// # Errors
    /// The fit failed or the answer cannot be read (the reason).
    fn fit(&mut self, file: &Path, repeats: usize) -> std::result::Result<NaniteFit, String>;
}

/// The `--serve` process.
struct Server {
    child: Child,
    stdin: Option<ChildStdin>,
    stdout: BufReader<ChildStdout>,
    stderr: Option<JoinHandle<String>>,
    python: String,
}

impl Server {
    /// Starts `python script --serve` and reads its ready line.
    fn start(python: &Path, script: &Path) -> std::result::Result<(Self, Ready), String> {
        let name = python.display().to_string();
        let mut child = Command::new(python)
            .arg(script)
            .arg("--serve")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot run {name}: {e}"))?;
        let (Some(stdin), Some(stdout), Some(mut err)) =
            (child.stdin.take(), child.stdout.take(), child.stderr.take())
        else {
            return Err(format!("{name}: no pipes to the process"));
        };
        // Drained on a thread of its own so that a chatty stderr cannot block the answers.
        let stderr = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = err.read_to_string(&mut s);
            s
        });
        let mut server = Server {
            child,
            stdin: Some(stdin),
            stdout: BufReader::new(stdout),
            stderr: Some(stderr),
            python: name,
        };
        let ready = server.line().and_then(|l| parse_ready(&l));
        match ready {
            Ok(r) => Ok((server, r)),
            Err(e) => Err(server.failed(&e)),
        }
    }

    /// The next line of the process's output.
    fn line(&mut self) -> std::result::Result<String, String> {
        let mut line = String::new();
        match self.stdout.read_line(&mut line) {
            Ok(0) => Err("the process ended without answering".into()),
            Ok(_) => Ok(line),
            Err(e) => Err(format!("reading its answer: {e}")),
        }
    }

    /// `why`, with the interpreter's name and the end of its stderr, the process ended.
    fn failed(mut self, why: &str) -> String {
        let stderr = self.finish();
        let tail: Vec<&str> = stderr.lines().rev().take(3).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        match tail.is_empty() {
            true => format!("{}: {why}", self.python),
            false => format!("{}: {why} (stderr: {})", self.python, tail.join(" / ")),
        }
    }

    /// Closes its input (the end of the protocol), waits for it and returns its stderr.
    fn finish(&mut self) -> String {
        drop(self.stdin.take());
        let _ = self.child.wait();
        self.stderr
            .take()
            .and_then(|h| h.join().ok())
            .unwrap_or_default()
    }
}

impl NaniteSide for Server {
    fn fit(&mut self, file: &Path, repeats: usize) -> std::result::Result<NaniteFit, String> {
        let request = serde_json::json!({ "file": file, "repeats": repeats });
        let stdin = self.stdin.as_mut().ok_or("the process's input is closed")?;
        writeln!(stdin, "{request}")
            .and_then(|()| stdin.flush())
            .map_err(|e| format!("sending the request: {e}"))?;
        parse_fit(&self.line()?)
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

/// Runs the comparison: finds the Python (the given one, or the first of [`PYTHONS`] that
/// imports nanite), then times both sides round by round ([`compare`]). Never fails for
/// want of nanite: the result then says why it was not measured.
///
/// # Errors
/// The scratch directory cannot be written, or adhfit's own fit of a real curve fails.
pub(crate) fn peers(opts: &PeerOptions, progress: &mut dyn FnMut(&str)) -> Result<Peers> {
    let dir = Scratch::new()?;
    let script = dir.write("nanite_compare.py", SCRIPT.as_bytes())?;
    let candidates: Vec<PathBuf> = match &opts.python {
        Some(p) => vec![p.clone()],
        None => PYTHONS.iter().map(PathBuf::from).collect(),
    };
    let mut reasons = Vec::new();
    let mut found = None;
    for python in &candidates {
        match Server::start(python, &script) {
            Ok(s) => {
                found = Some(s);
                break;
            }
            Err(e) => reasons.push(e),
        }
    }
    let Some((mut server, ready)) = found else {
        let hint = match opts.python {
            Some(_) => "",
            None => "; give the interpreter with --python PY",
        };
        let reason = format!(
            "no Python with nanite ({}){hint} (install: pip install nanite afmformats)",
            reasons.join("; ")
        );
        progress(&format!("peer comparison not measured: {reason}"));
        return Ok(Peers::not_measured(reason, opts));
    };
    let files: Vec<PathBuf> = REAL_CURVES
        .iter()
        .map(|c| dir.write(c.file, c.bytes))
        .collect::<Result<_>>()?;
    let python = server.python.clone();
    let mut out = compare(&files, &mut server, opts, progress)?;
    out.python = Some(python);
    out.python_version = ready.python;
    out.nanite_version = ready.nanite_version;
    out.lmfit_version = ready.lmfit_version;
    out.afmformats_version = ready.afmformats_version;
    Ok(out)
}

/// One side's record of a curve: every call's time and the last run's values.
struct Side<T> {
    times: Vec<f64>,
    round_medians: Vec<f64>,
    last: Option<T>,
}

impl<T> Side<T> {
    /// Nothing recorded yet.
    fn new() -> Self {
        Side {
            times: Vec::new(),
            round_medians: Vec::new(),
            last: None,
        }
    }

    /// Records a round's `times` and what it fitted.
    fn push(&mut self, times: Vec<f64>, last: T) {
        self.round_medians.push(median(&times));
        self.times.extend(times);
        self.last = Some(last);
    }
}

/// Times nanite (through `nanite`) and adhfit on the real curves written at `files` (in the
/// order of [`REAL_CURVES`]), interleaved: per round and curve, one side's `repeats` calls
/// and then the other's, the side that goes first alternating. A curve nanite cannot fit is
/// left out, with the reason in the result (not measured if none is left).
///
/// # Errors
/// adhfit cannot read or fit a curve.
pub(super) fn compare(
    files: &[PathBuf],
    nanite: &mut dyn NaniteSide,
    opts: &PeerOptions,
    progress: &mut dyn FnMut(&str),
) -> Result<Peers> {
    let plan = hertz_plan();
    let prepared = plan.prepare()?;
    let objectives = (files.iter())
        .map(|f| prepared.objective_for(prepared.read(std::slice::from_ref(f))?))
        .collect::<Result<Vec<_>>>()?;
    let (rounds, repeats) = (opts.rounds.max(1), opts.repeats.max(1));
    let mut n_sides: Vec<Side<NaniteFit>> = files.iter().map(|_| Side::new()).collect();
    let mut a_sides: Vec<Side<(usize, FitReport)>> = files.iter().map(|_| Side::new()).collect();
    let mut failures: Vec<Option<String>> = vec![None; files.len()];
    for round in 0..rounds {
        for (k, (file, (obj, fopts))) in files.iter().zip(&objectives).enumerate() {
            if failures[k].is_some() {
                continue;
            }
            let mut adhfit = || -> Result<()> {
                let mut reports = (0..repeats)
                    .map(|_| fit(obj, fopts))
                    .collect::<Result<Vec<_>>>()?;
                let times = reports.iter().map(|r| r.effort.wall_time_s).collect();
                if let Some(last) = reports.pop() {
                    a_sides[k].push(times, (obj.rows(), last));
                }
                Ok(())
            };
            let mut nanite_side = || match nanite.fit(file, repeats) {
                Ok(n) => n_sides[k].push(n.times_s.clone(), n),
                Err(e) => failures[k] = Some(e),
            };
            if (round + k) % 2 == 0 {
                nanite_side();
                adhfit()?;
            } else {
                adhfit()?;
                nanite_side();
            }
        }
        progress(&format!("peer comparison: round {} of {rounds}", round + 1));
    }
    let mut curves = Vec::new();
    let mut reasons = Vec::new();
    for (k, (n, a)) in n_sides.into_iter().zip(a_sides).enumerate() {
        let file = REAL_CURVES.get(k).map_or("?", |c| c.file);
        match (failures[k].take(), n.last.as_ref(), a.last.as_ref()) {
            (None, Some(nf), Some(af)) => curves.push(curve_row(file, &n, nf, &a, af)),
            (why, _, _) => reasons.push(format!("{file}: {}", why.unwrap_or_default())),
        }
    }
    let mut out = Peers::not_measured(String::new(), opts);
    out.measured = !curves.is_empty();
    out.reason = (!reasons.is_empty()).then(|| reasons.join("; "));
    out.min_speedup = (curves.iter().map(|c| c.speedup)).reduce(f64::min);
    out.curves = curves;
    Ok(out)
}

/// The row of one curve from both sides' records.
fn curve_row(
    file: &'static str,
    n: &Side<NaniteFit>,
    nf: &NaniteFit,
    a: &Side<(usize, FitReport)>,
    (points, af): &(usize, FitReport),
) -> PeerCurve {
    let (n_s, a_s) = (median(&n.times), median(&a.times));
    let e_a = modulus(af).unwrap_or(f64::NAN);
    let (e_n, e_ref) = (nf.youngs_modulus_pa, nf.reference_youngs_modulus_pa);
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
    PeerCurve {
        file,
        points: *points,
        nanite_points: nf.points,
        nanite_median_s: n_s,
        adhfit_median_s: a_s,
        speedup: n_s / a_s,
        nanite_youngs_modulus_pa: e_n,
        adhfit_youngs_modulus_pa: e_a,
        modulus_relative_difference: rel(e_n, e_a),
        reference_youngs_modulus_pa: e_ref,
        nanite_vs_reference: rel(e_n, e_ref),
        adhfit_vs_reference: rel(e_a, e_ref),
        nanite_contact_point_m: nf.contact_point_m,
        adhfit_contact_point_m: (af.nuisance.first())
            .map_or(f64::NAN, |(_, x)| x.contact_point.tip_position_m),
        nanite_nfev: nf.nfev,
        nanite_model_evaluations: nf.model_evaluations,
        adhfit_iterations: af.effort.iterations,
        adhfit_cost_evaluations: af.effort.cost_evaluations,
        adhfit_gradient_evaluations: af.effort.gradient_evaluations,
        nanite_round_medians_s: n.round_medians.clone(),
        adhfit_round_medians_s: a.round_medians.clone(),
    }
}

/// The median of `x` (the mean of the middle two for an even count; NaN if empty).
pub(super) fn median(x: &[f64]) -> f64 {
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

impl Peers {
    /// A comparison not measured, for `reason`.
    pub(crate) fn not_measured(reason: String, opts: &PeerOptions) -> Self {
        Peers {
            measured: false,
            reason: Some(reason),
            python: None,
            python_version: None,
            nanite_version: None,
            lmfit_version: None,
            afmformats_version: None,
            model: "F = 4/3 E/(1 − ν²) √R max(c − tip, 0)^1.5 + f0 on the approach; free E, c, f0",
            radius_m: RADIUS_M,
            poisson_ratio: POISSON,
            rounds: opts.rounds,
            repeats: opts.repeats,
            target_speedup: TARGET_SPEEDUP,
            curves: Vec::new(),
            min_speedup: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::hertz::hertz_fits;

    /// A stand-in for nanite: answers every request with `times` and a fixed modulus, or with
    /// an error for the file named `fails`; records the requests.
    struct Fake {
        times: Vec<f64>,
        fails: Option<&'static str>,
        asked: Vec<(String, usize)>,
    }

    impl NaniteSide for Fake {
        fn fit(&mut self, file: &Path, repeats: usize) -> std::result::Result<NaniteFit, String> {
            let name = file.file_name().unwrap().to_string_lossy().to_string();
            self.asked.push((name.clone(), repeats));
            if self.fails == Some(name.as_str()) {
                return Err("nanite's fit failed: RuntimeError: no".into());
            }
            Ok(NaniteFit {
                points: 1234,
                times_s: self.times.clone(),
                youngs_modulus_pa: 300.0,
                contact_point_m: 1e-6,
                nfev: 37,
                model_evaluations: 40,
                reference_youngs_modulus_pa: 290.0,
            })
        }
    }

    fn opts(rounds: usize, repeats: usize) -> PeerOptions {
        PeerOptions {
            python: None,
            rounds,
            repeats,
        }
    }

    #[test]
    fn the_protocol_lines_parse_and_errors_say_why() {
        let r = parse_ready(
            r#"{"ready": true, "nanite_version": "4.2.3", "lmfit_version": "1.3.4", "python": "3.11.7"}"#,
        )
        .unwrap();
        assert_eq!(r.nanite_version.as_deref(), Some("4.2.3"));
        assert_eq!(r.afmformats_version, None);
        let e = parse_ready(r#"{"ready": false, "error": "nanite is not installed (x)"}"#);
        assert_eq!(e.unwrap_err(), "nanite is not installed (x)");
        assert!(parse_ready("Traceback (most recent call last):")
            .unwrap_err()
            .contains("not the ready line"));
        let line =
            r#"{"file": "a", "points": 2000, "times_s": [0.003, 0.001], "youngs_modulus_pa": 2.0e4,
            "contact_point_m": 1e-6, "baseline_n": 0.0, "nfev": 37, "model_evaluations": 40,
            "reference_youngs_modulus_pa": 2.1e4}"#
                .replace('\n', " ");
        let f = parse_fit(&line).unwrap();
        assert_eq!((f.points, f.nfev, f.model_evaluations), (2000, 37, 40));
        assert_eq!(f.times_s, [0.003, 0.001]);
        let e = parse_fit(r#"{"error": "IndexError: list index out of range"}"#).unwrap_err();
        assert!(e.contains("IndexError"), "{e}");
        let no_times = line.replace("[0.003, 0.001]", "[]");
        assert!(parse_fit(&no_times)
            .unwrap_err()
            .contains("no valid fit times"));
        assert!(parse_fit(r#"{"points": 1}"#)
            .unwrap_err()
            .contains("not a fit's answer"));
    }

    #[test]
    fn medians_take_the_middle_or_the_mean_of_the_middle_two() {
        approx::assert_relative_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        approx::assert_relative_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(&[]).is_nan());
    }

    #[test]
    fn the_comparison_interleaves_the_sides_and_tabulates_both() {
        let dir = Scratch::new().unwrap();
        let files: Vec<PathBuf> = (REAL_CURVES.iter())
            .map(|c| dir.write(c.file, c.bytes).unwrap())
            .collect();
        let mut fake = Fake {
            times: vec![0.004, 0.002, 0.003],
            fails: None,
            asked: Vec::new(),
        };
        let p = compare(&files, &mut fake, &opts(2, 3), &mut |_| {}).unwrap();
        // Two rounds over the three curves, each asked for its three calls.
        let want: Vec<(String, usize)> = (0..2)
            .flat_map(|_| REAL_CURVES.iter().map(|c| (c.file.to_string(), 3)))
            .collect();
        assert_eq!(fake.asked, want);
        assert!(p.measured && p.reason.is_none());
        assert_eq!(p.curves.len(), 3);
        // adhfit's side is the bench's own Hertz fit of each curve.
        let own = hertz_fits(0.0).unwrap();
        for (c, h) in p.curves.iter().zip(&own) {
            assert_eq!((c.file, c.points), (h.file, h.points));
            approx::assert_relative_eq!(
                c.adhfit_youngs_modulus_pa,
                h.youngs_modulus_pa,
                max_relative = 1e-12
            );
            assert_eq!(c.adhfit_iterations, h.iterations);
            assert_eq!(c.adhfit_cost_evaluations, h.cost_evaluations);
            assert_eq!(c.adhfit_gradient_evaluations, h.gradient_evaluations);
            // nanite's side: the median of its six calls (4, 2, 3 ms twice) is 3 ms.
            approx::assert_relative_eq!(c.nanite_median_s, 0.003, max_relative = 1e-12);
            assert_eq!(c.nanite_round_medians_s, [0.003, 0.003]);
            assert_eq!(c.adhfit_round_medians_s.len(), 2);
            approx::assert_relative_eq!(c.speedup, 0.003 / c.adhfit_median_s);
            let e = h.youngs_modulus_pa;
            approx::assert_relative_eq!(
                c.modulus_relative_difference,
                (300.0 - e).abs() / e,
                max_relative = 1e-9
            );
            approx::assert_relative_eq!(c.nanite_vs_reference, 10.0 / 290.0, max_relative = 1e-12);
            assert_eq!(
                (c.nanite_nfev, c.nanite_model_evaluations, c.nanite_points),
                (37, 40, 1234)
            );
        }
        let slowest = p
            .curves
            .iter()
            .map(|c| c.speedup)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(p.min_speedup, Some(slowest));
    }

    #[test]
    fn a_curve_nanite_cannot_fit_is_left_out_with_its_reason() {
        let dir = Scratch::new().unwrap();
        let files: Vec<PathBuf> = (REAL_CURVES.iter())
            .map(|c| dir.write(c.file, c.bytes).unwrap())
            .collect();
        let mut fake = Fake {
            times: vec![0.01],
            fails: Some(REAL_CURVES[2].file),
            asked: Vec::new(),
        };
        let p = compare(&files, &mut fake, &opts(2, 1), &mut |_| {}).unwrap();
        // After its failure in the first round the curve is not asked for again.
        assert_eq!(fake.asked.len(), 5);
        assert!(p.measured);
        assert_eq!(p.curves.len(), 2);
        let reason = p.reason.unwrap();
        assert!(
            reason.contains(REAL_CURVES[2].file) && reason.contains("RuntimeError"),
            "{reason}"
        );
    }

    #[test]
    fn without_nanite_the_comparison_is_not_measured_and_says_why() {
        let o = PeerOptions {
            python: Some(PathBuf::from("/nonexistent/python-for-adhfit")),
            rounds: 1,
            repeats: 1,
        };
        let mut lines = Vec::new();
        let p = peers(&o, &mut |l| lines.push(l.to_string())).unwrap();
        assert!(!p.measured && p.curves.is_empty() && p.min_speedup.is_none());
        let reason = p.reason.unwrap();
        assert!(
            reason.contains("cannot run /nonexistent/python-for-adhfit"),
            "{reason}"
        );
        assert!(
            lines.iter().any(|l| l.contains("not measured")),
            "{lines:?}"
        );
        // The target is then not measured either.
        let e = PEER_TARGET.judge(p.min_speedup);
        assert_eq!(e.status.name(), "not_measured");
        // A speed-up of 4 misses the target of 5 by 1.25.
        approx::assert_relative_eq!(PEER_TARGET.judge(Some(4.0)).factor.unwrap(), 1.25);
    }
}
