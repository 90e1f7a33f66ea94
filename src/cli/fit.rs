//! `adhfit fit` and `adhfit synth`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use adhfit::afm::synth::{synthesize, SynthOptions};
use adhfit::contact::model::Model;
use adhfit::fit::experiment::FitRange;
use adhfit::fit::points::write_points;
use adhfit::fit::{
    fit, Bounds, Experiment, FitOptions, Free, Kind, Measured, Objective, ParameterSet, Quantity,
};
use adhfit::io::experiment::ExperimentFile;
use adhfit::io::scenario::Scenario;
use adhfit::io::{read_curve_with, write_csv, ReadOptions};
use anyhow::{bail, Context, Result};
use clap::Args;

use crate::cli::output::{check_outputs, write_atomic, TempFile};

/// Arguments of `adhfit fit`.
#[derive(Args, Clone)]
pub struct FitArgs {
    /// Force-curve files (CSV/TSV with unit headers, or afmformats text), or directories of
    /// them (every .csv/.tsv/.tab/.txt): one joint fit, or one fit each with --batch.
    #[arg(value_name = "CURVE")]
    pub inputs: Vec<PathBuf>,
    /// Scenario with the fixed parameters (default: the experiment file's).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Free parameters, comma-separated: a_F0, F_L, k_H or W, E_star or E, G_eff, mu.
    #[arg(long, value_delimiter = ',')]
    pub free: Vec<String>,
    /// Experiment file (TOML) listing curves, targets, weights, bounds.
    #[arg(long)]
    pub experiment: Option<PathBuf>,
    /// Critical sticking velocity VALUE[:SIGMA] [m/s] (σ defaults to 1 % of the value).
    #[arg(long)]
    pub vcrit: Option<String>,
    /// Contact model: and, ad1 or ad2 (default: the experiment file's, else ad2).
    #[arg(long)]
    pub model: Option<String>,
    /// Force noise σ [N] of the curves given on the command line (default: estimated).
    #[arg(long)]
    pub noise: Option<f64>,
    /// Also fit a baseline slope for the curves given on the command line.
    #[arg(long)]
    pub baseline_slope: bool,
    /// Also fit a separate baseline offset of the retract segments (cantilever drag).
    #[arg(long)]
    pub retract_offset: bool,
    /// Fit only points up to this indentation [m] past the estimated contact point (the
    /// whole curve is still simulated).
    #[arg(long, value_name = "M")]
    pub max_indentation: Option<f64>,
    /// Fit only points with LO ≤ F − baseline ≤ HI [N] (e.g. -1e-6:2e-7; inf allowed).
    #[arg(long, value_name = "LO:HI", allow_hyphen_values = true)]
    pub force_window: Option<String>,
    /// Segments to fit: approach, retract or both.
    #[arg(long, default_value = "both")]
    pub segment: String,
    /// Keep every N-th data row of each curve file given here, read line by line (for curves
    /// too long to fit at full resolution; every row is still checked).
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub stride: usize,
    /// Cantilever spring constant [N/m] for raw AFM heights (default: from the metadata).
    #[arg(long)]
    pub spring_constant: Option<f64>,
    /// Starting values NAME=VALUE[,NAME=VALUE...] [SI] instead of the data-derived guesses.
    #[arg(long, value_delimiter = ',')]
    pub initial: Vec<String>,
    /// Bounds NAME=LO:HI[,...] [SI].
    #[arg(long, value_delimiter = ',')]
    pub bounds: Vec<String>,
    /// Number of starts: the data-derived guess plus the best points of a scrambled Halton
    /// scan of the box within a factor 3 of it.
    #[arg(long)]
    pub starts: Option<usize>,
    /// Seed of the random shift of the Halton scan (--starts).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Iteration limit per start.
    #[arg(long)]
    pub max_iterations: Option<u64>,
    /// Write the report as JSON.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Write data, model and residual per point as CSV.
    #[arg(long = "curves", value_name = "FILE")]
    pub curves_out: Option<PathBuf>,
    /// Draw the force curves (data, model, residuals, pull-off) as SVG.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Fit every curve (file, or each .csv/.tsv/.tab/.txt of a directory) on its own, in
    /// parallel, instead of one joint fit; exit 1 if any fails or does not converge.
    #[arg(long)]
    pub batch: bool,
    /// Threads for --batch (default: all cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// With --batch: a CSV with a row per curve (file, status, values, errors, RMS, R², warnings).
    #[arg(long, value_name = "FILE.csv")]
    pub summary: Option<PathBuf>,
    /// No progress bar and no table (outputs are still written).
    #[arg(long)]
    pub quiet: bool,
    /// Print the JSON report on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Print every iteration to stderr.
    #[arg(long)]
    pub verbose: bool,
}

fn parse_pairs(items: &[String], what: &str) -> Result<Vec<(Quantity, String)>> {
    items
        .iter()
        .map(|s| {
            let (k, v) = s
                .split_once('=')
                .with_context(|| format!("{what}: \"{s}\" is not NAME=VALUE"))?;
            Ok((k.parse::<Quantity>()?, v.trim().to_string()))
        })
        .collect()
}

fn number(s: &str, what: &str) -> Result<f64> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => bail!("{what}: \"{s}\" is not a finite number"),
    }
}

fn model(name: &str) -> Result<Model> {
    Model::preset(name).with_context(|| format!("unknown model \"{name}\" (use and, ad1 or ad2)"))
}

/// What a fit is set up with before any curve is read: the experiment file, the scenario,
/// the model, the free parameters and the fitting range.
struct Setup {
    file: Option<(ExperimentFile, PathBuf)>,
    scenario_path: PathBuf,
    sc: Scenario,
    model: Model,
    free: Vec<Free>,
    range: FitRange,
}

/// Reads and checks everything but the curves, so that a batch refuses a bad setting once
/// (exit 2) instead of failing every curve.
fn setup(a: &FitArgs) -> Result<Setup> {
    if !a.batch {
        for (given, flag) in [
            (a.summary.is_some(), "--summary"),
            (a.jobs.is_some(), "--jobs"),
        ] {
            if given {
                bail!("{flag} belongs to --batch (one fit per curve); add --batch or drop it");
            }
        }
    }
    let file = match &a.experiment {
        Some(p) => Some((ExperimentFile::load(p)?, p.clone())),
        None => None,
    };
    let scenario_path = match (&a.scenario, &file) {
        (Some(p), _) => p.clone(),
        (None, Some((f, p))) => match &f.scenario {
            Some(s) => p.parent().unwrap_or(Path::new(".")).join(s),
            None => bail!("give --scenario (the experiment file names none)"),
        },
        (None, None) => bail!("give --scenario SCENARIO.toml"),
    };
    let sc = Scenario::load(&scenario_path)?;
    let model = match (&a.model, file.as_ref().and_then(|(f, _)| f.model.as_ref())) {
        (Some(m), _) | (None, Some(m)) => model(m)?,
        (None, None) => Model::AD2,
    };
    let mut names = a.free.clone();
    if names.is_empty() {
        if let Some((f, _)) = &file {
            names = f.free.clone().unwrap_or_default();
        }
    }
    let mut bounds: Vec<(Quantity, Bounds)> = match &file {
        Some((f, p)) => f.bounds(p)?,
        None => vec![],
    };
    for (q, v) in parse_pairs(&a.bounds, "--bounds")? {
        let (lo, hi) = v
            .split_once(':')
            .with_context(|| format!("--bounds {q}: \"{v}\" is not LO:HI"))?;
        bounds.retain(|(b, _)| *b != q);
        bounds.push((
            q,
            Bounds {
                lo: number(lo, "--bounds")?,
                hi: number(hi, "--bounds")?,
            },
        ));
    }
    let free: Vec<Free> = names
        .iter()
        .map(|n| {
            let quantity: Quantity = n.parse()?;
            let bounds = bounds.iter().find(|(q, _)| *q == quantity).map(|b| b.1);
            Ok(Free { quantity, bounds })
        })
        .collect::<Result<_>>()?;
    let range = FitRange {
        max_indentation: a.max_indentation,
        force_window: match &a.force_window {
            Some(w) => {
                let (lo, hi) = w
                    .split_once(':')
                    .with_context(|| format!("--force-window: \"{w}\" is not LO:HI [N]"))?;
                let bound = |s: &str| -> Result<f64> {
                    match s.trim().parse::<f64>() {
                        Ok(v) if !v.is_nan() => Ok(v),
                        _ => bail!("--force-window: \"{s}\" is not a number [N]"),
                    }
                };
                Some((bound(lo)?, bound(hi)?))
            }
            None => None,
        },
        segments: a.segment.parse().context("--segment")?,
    };
    range
        .validate()
        .context("--max-indentation/--force-window")?;
    // The combination of free parameters against the scenario (W and k_H, E and E*, ...).
    let base = sc
        .scene(model)
        .with_context(|| format!("scenario {}", scenario_path.display()))?
        .params;
    ParameterSet::new(&sc, base, free.clone())?;
    Ok(Setup {
        file,
        scenario_path,
        sc,
        model,
        free,
        range,
    })
}

/// Builds the objective from the command line and the experiment file.
pub fn objective(a: &FitArgs) -> Result<(Objective, FitOptions)> {
    let Setup {
        file,
        scenario_path,
        sc,
        model,
        free,
        range,
    } = setup(a)?;
    let mut experiments = Vec::new();
    let read = ReadOptions {
        spring_constant: a.spring_constant,
        stride: a.stride,
    };
    // A directory stands for its curve files: a joint fit over all of them.
    for p in &crate::cli::batch::expand(&a.inputs)? {
        let curve = read_curve_with(p, &read)?;
        let mut e = Experiment::force_curve(curve);
        if let Kind::ForceCurve(t) = &mut e.kind {
            t.sigma = a.noise;
            t.baseline_slope = a.baseline_slope;
            t.retract_offset = a.retract_offset;
            t.range = range;
        }
        experiments.push(e);
    }
    if let Some((f, p)) = &file {
        experiments.extend(f.experiments(p, sc.start().gap)?);
    }
    if let Some(v) = &a.vcrit {
        let (value, sigma) = match v.split_once(':') {
            Some((x, s)) => (number(x, "--vcrit")?, number(s, "--vcrit")?),
            None => {
                let x = number(v, "--vcrit")?;
                (x, 0.01 * x)
            }
        };
        experiments.push(Experiment::critical_velocity(Measured::new(
            "--vcrit", value, sigma,
        )?));
    }
    let obj = Objective::from_scenario(&sc, model, free, experiments)
        .with_context(|| format!("scenario {}", scenario_path.display()))?;
    let section = file
        .as_ref()
        .and_then(|(f, _)| f.fit.clone())
        .unwrap_or_default();
    let defaults = FitOptions::default();
    let opts = FitOptions {
        max_iterations: a
            .max_iterations
            .or(section.max_iterations)
            .unwrap_or(defaults.max_iterations),
        starts: a.starts.or(section.starts).unwrap_or(defaults.starts),
        seed: a.seed,
        initial: parse_pairs(&a.initial, "--initial")?
            .into_iter()
            .map(|(q, v)| Ok((q, number(&v, "--initial")?)))
            .collect::<Result<_>>()?,
        verbose: a.verbose,
    };
    Ok((obj, opts))
}

/// `adhfit fit`: exit 0 when converged, 1 when the optimiser did not converge (the report is
/// still written), 2 on bad input.
pub fn run_fit(a: FitArgs, force: bool) -> Result<ExitCode> {
    if a.batch {
        setup(&a)?;
        return crate::cli::batch::run_batch(&a, force);
    }
    let (obj, opts) = objective(&a)?;
    // Every file read, including those an experiment file lists (curves carry their path).
    let mut inputs: Vec<PathBuf> = a
        .inputs
        .iter()
        .chain(&a.experiment)
        .chain(&a.scenario)
        .cloned()
        .collect();
    inputs.extend(
        obj.experiments
            .iter()
            .filter(|e| matches!(e.kind, Kind::ForceCurve(_)))
            .map(|e| PathBuf::from(&e.name)),
    );
    let outputs: Vec<&Path> = [&a.output, &a.curves_out, &a.plot]
        .into_iter()
        .flatten()
        .map(PathBuf::as_path)
        .collect();
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    check_outputs(&outputs, &inputs, force)?;
    let report = fit(&obj, &opts)?;
    let json = serde_json::to_string_pretty(&report)?;
    if let Some(p) = &a.curves_out {
        let t = TempFile::create(p)?;
        let mut w = std::io::BufWriter::new(t.file());
        write_points(&obj, &report, &mut w)?;
        std::io::Write::flush(&mut w)?;
        drop(w);
        t.commit()
            .with_context(|| format!("writing {}", p.display()))?;
    }
    if let Some(p) = &a.plot {
        adhfit::plot::fit_curves(&obj, &report, p)?;
    }
    if let Some(p) = &a.output {
        write_atomic(p, json.as_bytes())?;
    }
    if a.json {
        println!("{json}");
    } else if !a.quiet {
        print!("{}", report.table());
    }
    Ok(if report.converged {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Arguments of `adhfit synth`.
#[derive(Args)]
pub struct SynthArgs {
    /// Scenario with the parameters that make the curve.
    #[arg(long)]
    pub scenario: PathBuf,
    /// Maximum force at the turning point [N].
    #[arg(long)]
    pub max_load: f64,
    /// Standard deviation of Gaussian force noise [N].
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    /// Points per segment.
    #[arg(long, default_value_t = 1000)]
    pub points: usize,
    /// Noise seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Contact model: and, ad1 or ad2.
    #[arg(long, default_value = "ad2")]
    pub model: String,
    /// Contact point in the data coordinates [m].
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub contact_offset: f64,
    /// Force baseline [N].
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub force_offset: f64,
    /// Output CSV (h_nm, force_nN, segment).
    #[arg(short, long)]
    pub output: PathBuf,
}

/// `adhfit synth`: writes the curve with `#` lines recording what made it.
pub fn run_synth(a: SynthArgs, force: bool) -> Result<ExitCode> {
    check_outputs(&[&a.output], &[&a.scenario], force)?;
    let sc = Scenario::load(&a.scenario)?;
    let m = model(&a.model)?;
    let p = sc.scene(m)?.params;
    let opts = SynthOptions {
        max_load: a.max_load,
        points: a.points,
        noise: a.noise,
        seed: a.seed,
        contact_offset: a.contact_offset,
        force_offset: a.force_offset,
        start_gap: None,
    };
    let name = a.output.display().to_string();
    let curve = synthesize(&name, &p, m.normal, &opts)?;
    let mut buf = Vec::new();
    use std::io::Write;
    writeln!(
        buf,
        "# adhfit synth {}: scenario {}, model {m}",
        env!("CARGO_PKG_VERSION"),
        a.scenario.display()
    )?;
    writeln!(
        buf,
        "# R_eff = {:e} m, E_star = {:e} Pa, a_F0 = {:e} m, F_L = {:e} N, W = {:e} J, k_H = {}",
        p.r_eff,
        p.e_star,
        p.a_f0,
        p.f_l,
        p.w,
        p.k_h().map_or("-".into(), |k| format!("{k:e}"))
    )?;
    writeln!(
        buf,
        "# max load {:e} N, {} points per segment, noise sigma {:e} N, seed {}, contact offset {:e} m, force offset {:e} N",
        a.max_load, a.points, a.noise, a.seed, a.contact_offset, a.force_offset
    )?;
    write_csv(&curve, &mut buf)?;
    write_atomic(&a.output, &buf)?;
    println!("wrote {} ({} points)", a.output.display(), curve.h.len());
    Ok(ExitCode::SUCCESS)
}
