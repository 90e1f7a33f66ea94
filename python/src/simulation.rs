//! `simulate` (one impact per model, as `adhfit simulate`), `synth` (a synthetic curve, as
//! `adhfit synth`) and the checks behind `adhfit.Probe` and `adhfit.Scenario`.

use std::path::PathBuf;

use adhfit::afm::{synthesize, SynthOptions};
use adhfit::contact::Model;
use adhfit::impact::simulate as run;
use adhfit::io::{ProbeSettings, Scenario, TraceWriter, HEADER};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::curve::{Curve, CurveState};
use crate::errors::{setting, to_py, OrPy};

/// The trace columns that hold names, not numbers.
const NAMES: [&str; 4] = ["model", "branch", "stick", "event"];

/// The models of `name`: `and`, `ad1`, `ad2` (any case) or `all`.
fn models(name: &str) -> PyResult<Vec<Model>> {
    if name.eq_ignore_ascii_case("all") {
        return Ok(Model::PRESETS.to_vec());
    }
    Model::preset(name).map(|m| vec![m]).ok_or_else(|| {
        setting(
            "model",
            format!("unknown model \"{name}\" (use and, ad1, ad2 or all)"),
        )
    })
}

/// One run: the summary as JSON (as `adhfit simulate --json`) and the trace's CSV.
struct Run {
    summary: String,
    trace: Option<Vec<u8>>,
}

/// Simulates the scenario's impact for `model` (`and`, `ad1`, `ad2` or `all`): per model the
/// summary as JSON (what `adhfit simulate --json` prints) and, with `trace`, its time history
/// as a dict of numpy arrays keyed by the `--trace` CSV's columns.
#[pyfunction]
#[pyo3(signature = (scenario, model="all", trace=false))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: PathBuf,
    model: &str,
    trace: bool,
) -> PyResult<Vec<(String, Option<Bound<'py, PyDict>>)>> {
    let models = models(model)?;
    let runs = py.detach(|| -> adhfit::Result<Vec<Run>> {
        let sc = Scenario::load(&scenario)?;
        let start = sc.start();
        let mut out = Vec::new();
        for m in models {
            let scene = sc.scene(m)?;
            let opts = sc.options(&scene)?;
            let (summary, trace) = match trace {
                true => {
                    let mut w = TraceWriter::new(Vec::new());
                    w.set_model(&m.to_string());
                    let (s, _) = run(&scene, &start, &opts, &mut w)?;
                    let bytes = w
                        .finish()
                        .map_err(|e| adhfit::Error::Fit(format!("trace: {e}")))?;
                    (s, Some(bytes))
                }
                false => (run(&scene, &start, &opts, &mut ())?.0, None),
            };
            let summary = serde_json::to_string(&summary)
                .map_err(|e| adhfit::Error::Fit(format!("serialising the summary: {e}")))?;
            out.push(Run { summary, trace });
        }
        Ok(out)
    });
    let runs = runs.map_err(to_py)?;
    let mut out = Vec::with_capacity(runs.len());
    for r in runs {
        let t = match r.trace {
            Some(bytes) => Some(trace_dict(py, &bytes)?),
            None => None,
        };
        out.push((r.summary, t));
    }
    Ok(out)
}

/// The trace CSV as columns: numbers as float64 arrays, names as lists of str.
fn trace_dict<'py>(py: Python<'py>, bytes: &[u8]) -> PyResult<Bound<'py, PyDict>> {
    let mut numbers: Vec<Vec<f64>> = vec![Vec::new(); HEADER.len()];
    let mut names: Vec<Vec<String>> = vec![Vec::new(); HEADER.len()];
    let mut r = csv::Reader::from_reader(bytes);
    let bad = |e: String| crate::errors::Error::new_err(format!("trace: {e}"));
    for rec in r.records() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        for (j, cell) in rec.iter().enumerate().take(HEADER.len()) {
            match NAMES.contains(&HEADER[j]) {
                true => names[j].push(cell.to_string()),
                false => numbers[j].push(cell.parse().map_err(|_| bad(cell.to_string()))?),
            }
        }
    }
    let d = PyDict::new(py);
    for (j, col) in HEADER.iter().enumerate() {
        match NAMES.contains(col) {
            true => d.set_item(*col, std::mem::take(&mut names[j]))?,
            false => d.set_item(*col, std::mem::take(&mut numbers[j]).into_pyarray(py))?,
        }
    }
    Ok(d)
}

/// A synthetic approach/retract curve from the scenario's parameters, as `adhfit synth`
/// writes it (docs/model.md §9), with Gaussian force noise.
#[pyfunction]
#[pyo3(signature = (scenario, max_load, noise=0.0, points=1000, seed=1, model="ad2", contact_offset=0.0, force_offset=0.0, name="synth"))]
#[allow(clippy::too_many_arguments)] // Python keywords, as `adhfit synth`'s flags.
pub fn synth(
    py: Python<'_>,
    scenario: PathBuf,
    max_load: f64,
    noise: f64,
    points: usize,
    seed: u64,
    model: &str,
    contact_offset: f64,
    force_offset: f64,
    name: &str,
) -> PyResult<Curve> {
    let m = match models(model)?.as_slice() {
        [m] => *m,
        _ => {
            return Err(setting(
                "model",
                "synth makes one curve: give and, ad1 or ad2",
            ))
        }
    };
    let opts = SynthOptions {
        max_load,
        points,
        noise,
        seed,
        contact_offset,
        force_offset,
        start_gap: None,
    };
    let curve = py
        .detach(|| {
            let sc = Scenario::load(&scenario)?;
            let p = sc.scene(m)?.params;
            synthesize(name, &p, m.normal, &opts)
        })
        .map_err(to_py)?;
    Ok(Curve::new(CurveState {
        curve,
        meta: None,
        time: None,
        height: None,
    }))
}

/// Checks a probe–sample description (file and overrides) as the fit reads it.
#[pyfunction]
#[pyo3(signature = (file=None, radius=None, poisson=None, probe_modulus=None, probe_poisson=None, tip=None, half_angle=None))]
pub fn check_probe(
    file: Option<PathBuf>,
    radius: Option<f64>,
    poisson: Option<f64>,
    probe_modulus: Option<f64>,
    probe_poisson: Option<f64>,
    tip: Option<String>,
    half_angle: Option<f64>,
) -> PyResult<()> {
    let s = ProbeSettings {
        file,
        tip,
        radius_m: radius,
        half_angle_deg: half_angle,
        sample_poisson: poisson,
        probe_modulus_pa: probe_modulus,
        probe_poisson,
    };
    s.resolve().or_py().map(|_| ())
}

/// Reads and checks a scenario; returns its name.
#[pyfunction]
pub fn check_scenario(py: Python<'_>, path: PathBuf) -> PyResult<String> {
    let sc = py.detach(|| Scenario::load(&path)).map_err(to_py)?;
    Ok(sc.name)
}
