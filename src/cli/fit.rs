//! `adhfit fit`: its arguments, parsed into the library's [`FitPlan`], and the runner that
//! fits, writes the outputs and chooses the exit code (`--batch` is in `cli::batch`).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use adhfit::fit::{
    fit_curves, Bounds, FitModel, FitPlan, Fitted, Measured, Quantity, Shard, Verdict,
};
use adhfit::fit::{
    is_contact_offset, write_points, ContactPointMethod, CurveOptions, LateralOptions, RangeFrom,
    Segments,
};
use adhfit::io::{LateralSign, ProbeSettings, ReadOptions};
use anyhow::{bail, Context, Result};
use clap::Args;

use crate::cli::args::FitModelArg;
use crate::cli::batch::{expand, run_batch, Batch};
use crate::cli::output::{check_outputs, write_atomic, TempFile};

/// Arguments of `adhfit fit`.
#[derive(Args, Clone)]
pub(crate) struct FitArgs {
    /// Force-curve files (CSV/TSV with unit headers, or afmformats text), or directories of
    /// them (every .csv/.tsv/.tab/.txt): one joint fit, or one fit each with --batch.
    #[arg(value_name = "CURVE")]
    pub inputs: Vec<PathBuf>,
    /// Scenario with the fixed parameters (default: the experiment file's); for impact data
    /// and joint fits. Refused together with a probe description.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Probe–sample file (TOML: [probe] radius_m, rigid or youngs_modulus_pa +
    /// poisson_ratio; [sample] youngs_modulus_pa, poisson_ratio; [adhesion]) for force
    /// curves, instead of a scenario; the flags below override it.
    #[arg(long, value_name = "FILE")]
    pub probe: Option<PathBuf>,
    /// Probe radius R [m] (paraboloid or sphere); with no probe modulus the probe is rigid.
    #[arg(long, value_name = "R_M", allow_hyphen_values = true)]
    pub radius: Option<f64>,
    /// Poisson ratio ν of the sample, in (−1, 0.5] (default 0.5).
    #[arg(long, value_name = "NU", allow_hyphen_values = true)]
    pub poisson: Option<f64>,
    /// Young's modulus [Pa] of an elastic probe (with --probe-poisson).
    #[arg(long, value_name = "PA", allow_hyphen_values = true)]
    pub probe_modulus: Option<f64>,
    /// Poisson ratio of an elastic probe.
    #[arg(long, value_name = "NU", allow_hyphen_values = true)]
    pub probe_poisson: Option<f64>,
    /// Free parameters, comma-separated: a_F0, F_L, k_H or W, E_star or E, G_eff, mu.
    #[arg(long, value_delimiter = ',')]
    pub free: Vec<String>,
    /// Experiment file (TOML) listing curves, targets, weights, bounds.
    #[arg(long)]
    pub experiment: Option<PathBuf>,
    /// Critical sticking velocity VALUE[:SIGMA] [m/s] (σ defaults to 1 % of the value).
    #[arg(long, allow_hyphen_values = true)]
    pub vcrit: Option<String>,
    /// Model: hertz (elastic), dmt (attraction: AnD), ad (and hysteresis: AD2), auto (fit
    /// the three, keep the smallest BIC; with a scenario and --lateral: fit the friction
    /// limits ad1 and ad2 and report their cost ratio), or the presets and, ad1, ad2.
    /// Default: the experiment file's; with a probe description hertz when no adhesion
    /// parameter is free, else auto; with a scenario ad2.
    #[arg(long, value_enum, ignore_case = true, hide_possible_values = true)]
    pub model: Option<FitModelArg>,
    /// Lateral force records (friction loops; CSV with contact, record, x_<unit>,
    /// force_lat_<unit>, force_normal_<unit>) to fit jointly: each contact is one experiment.
    /// Needs a --scenario; free G_eff, mu (and k_lat, F_L, ...) to fit them.
    #[arg(long, value_name = "FILE", num_args = 1..)]
    pub lateral: Vec<PathBuf>,
    /// Lateral stiffness [N/m] of the lever and tip of the --lateral records, in series with
    /// the contact (the start when k_lat is free). Without it and without k_lat free the
    /// lever is laterally rigid.
    #[arg(long, value_name = "N_M", allow_hyphen_values = true)]
    pub k_lat: Option<f64>,
    /// Which body the --lateral files' force acts on: tip (MODEL.md's sign, default) or
    /// lever (the reaction, as most instruments report it: negated on reading).
    #[arg(long, value_name = "SIDE", value_parser = lateral_sign)]
    pub lateral_sign: Option<LateralSign>,
    /// Force noise σ [N] of the curves given on the command line (default: estimated).
    #[arg(long, allow_hyphen_values = true)]
    pub noise: Option<f64>,
    /// Also fit a baseline slope for the curves given on the command line.
    #[arg(long)]
    pub baseline_slope: bool,
    /// Also fit a separate baseline offset of the retract segments (cantilever drag).
    #[arg(long)]
    pub retract_offset: bool,
    /// Fit only points up to this indentation [m] past the estimated contact point (the
    /// whole curve is still simulated).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub max_indentation: Option<f64>,
    /// Fit only points with LO ≤ F − baseline ≤ HI [N] (e.g. -1e-6:2e-7; inf allowed).
    #[arg(long, value_name = "LO:HI", allow_hyphen_values = true)]
    pub force_window: Option<String>,
    /// Segments to fit: approach, retract or both (default: approach for --model hertz,
    /// both otherwise).
    #[arg(long, value_parser = segments)]
    pub segment: Option<Segments>,
    /// How the contact point is estimated for the start and the fitting range: deviation
    /// (from the baseline, or the jump-in; default), gradient (zero crossing of the force
    /// gradient against the baseline's) or piecewise (a fit of a straight baseline plus a
    /// Hertz term; for tilted baselines).
    #[arg(long, value_name = "METHOD", value_parser = contact_point)]
    pub contact_point: Option<ContactPointMethod>,
    /// What --max-indentation and --force-window are measured from: estimate (the
    /// estimated contact point and baseline, once; default) or fitted (chosen again from the
    /// fitted ones and the fit rerun until the range settles, at most 5 fits).
    #[arg(long, value_name = "FROM", value_parser = range_from)]
    pub range_from: Option<RangeFrom>,
    /// Keep every N-th data row of each curve file given here, read line by line (for curves
    /// too long to fit at full resolution; every row is still checked).
    #[arg(
        long,
        default_value_t = 1,
        value_name = "N",
        allow_hyphen_values = true
    )]
    pub stride: usize,
    /// Cantilever spring constant [N/m] for raw AFM heights (default: from the metadata).
    #[arg(long, allow_hyphen_values = true)]
    pub spring_constant: Option<f64>,
    /// Deflection sensitivity [m/V] of JPK files (default: from the file; replaces the file's
    /// volts-to-metres step, so the force is recomputed from the raw deflection).
    #[arg(long, allow_hyphen_values = true)]
    pub sensitivity: Option<f64>,
    /// Starting values NAME=VALUE[,NAME=VALUE...] [SI] instead of the data-derived guesses;
    /// contact_offset=C [m] starts the contact point of the curves given here at the data
    /// position C (the report's contact_offset) and measures the fitting range from it.
    #[arg(long, value_delimiter = ',')]
    pub initial: Vec<String>,
    /// Bounds NAME=LO:HI[,...] [SI].
    #[arg(long, value_delimiter = ',')]
    pub bounds: Vec<String>,
    /// Number of starts: the data-derived guess plus the best points of a scrambled Halton
    /// scan of the box within a factor 3 of it.
    #[arg(long, allow_hyphen_values = true)]
    pub starts: Option<usize>,
    /// Seed of the random shift of the Halton scan (--starts).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub seed: u64,
    /// Levenberg–Marquardt iterations per start, over all its passes (robust pass, least
    /// squares, edge moves); a fit the limit stops is not converged (exit 1). Default 200.
    #[arg(long, allow_hyphen_values = true)]
    pub max_iterations: Option<u64>,
    /// Write the report as JSON.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Write data, model and residual per point as CSV.
    #[arg(long = "curves", value_name = "FILE")]
    pub curves_out: Option<PathBuf>,
    /// Draw the force curves (data, model, residuals, pull-off) as SVG; lateral records (their
    /// loops with the stick slope and ±F_c, and friction against load) go to FILE too, or
    /// beside it as FILE-lateral.svg when there are force curves as well.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Fit every curve (file, or each .csv/.tsv/.tab/.txt of a directory) on its own, in
    /// parallel, instead of one joint fit; the exit status is the worst curve's verdict.
    #[arg(long)]
    pub batch: bool,
    /// Threads for --batch (default: all cores).
    #[arg(long, allow_hyphen_values = true)]
    pub jobs: Option<usize>,
    /// With --batch: fit only share K of N (1 ≤ K ≤ N), the curves whose position i in the
    /// batch (0-based, file order then curve order: the order of the rows) has i mod N = K − 1;
    /// for array jobs (K = $SLURM_ARRAY_TASK_ID with --array=1-N).
    #[arg(long, value_name = "K/N", value_parser = shard)]
    pub shard: Option<Shard>,
    /// With --batch: a CSV with a row per curve (file, status, values, errors, RMS, R², warnings).
    #[arg(long, value_name = "FILE.csv")]
    pub summary: Option<PathBuf>,
    /// With --batch on a map (or files with positions): write map.csv (a row per curve with its
    /// position, grid index, values, contact point, baseline, RMS, R²) and one heat-map SVG per
    /// fitted quantity into DIR.
    #[arg(long, value_name = "DIR")]
    pub map_plot: Option<PathBuf>,
    /// Exit 0 for a fit whose verdict is poor (it converged but the data do not support it),
    /// instead of 3, for scripts that filter on the reported `status` later. A poor fit still
    /// says so on stderr.
    #[arg(long)]
    pub accept_poor: bool,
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

/// The starting values of `--initial`.
struct Initial {
    /// The contact point's start [m] (the last `contact_offset=` given; the plan checks it).
    contact_offset: Option<f64>,
    /// The quantities' starting values [SI].
    quantities: Vec<(Quantity, f64)>,
}

/// `--initial`: the contact point's start and the quantities' starting values.
fn initial(items: &[String]) -> Result<Initial> {
    let (mut contact, mut rest) = (None, Vec::new());
    for s in items {
        match s.split_once('=') {
            Some((k, v)) if is_contact_offset(k) => {
                let x = v.trim().parse::<f64>().map_err(|_| {
                    anyhow::anyhow!("--initial contact_offset: \"{v}\" is not a number [m]")
                })?;
                contact = Some(x);
            }
            _ => rest.push(s.clone()),
        }
    }
    let quantities = parse_pairs(&rest, "--initial")?
        .into_iter()
        .map(|(q, v)| Ok((q, number(&v, "--initial")?)))
        .collect::<Result<_>>()?;
    Ok(Initial {
        contact_offset: contact,
        quantities,
    })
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

/// `--segment`: the library's names (approach or extend, retract, both or all; any case).
fn segments(s: &str) -> std::result::Result<Segments, adhfit::Error> {
    s.parse()
}

/// `--contact-point`: deviation, gradient or piecewise (any case).
fn contact_point(s: &str) -> std::result::Result<ContactPointMethod, adhfit::Error> {
    s.parse()
}

/// `--lateral-sign`: tip or lever (any case).
fn lateral_sign(s: &str) -> std::result::Result<LateralSign, String> {
    s.parse()
}

/// `--shard`: K/N with 1 ≤ K ≤ N.
fn shard(s: &str) -> std::result::Result<Shard, adhfit::Error> {
    s.parse()
}

/// `--range-from`: estimate or fitted (any case).
fn range_from(s: &str) -> std::result::Result<RangeFrom, adhfit::Error> {
    s.parse()
}

/// Parses the flags into the library's plan of the fit (the curves are given separately).
fn plan(a: &FitArgs) -> Result<FitPlan> {
    if !a.batch {
        for (given, flag) in [
            (a.summary.is_some(), "--summary"),
            (a.jobs.is_some(), "--jobs"),
            (a.map_plot.is_some(), "--map-plot"),
            (a.shard.is_some(), "--shard"),
        ] {
            if given {
                bail!("{flag} belongs to --batch (one fit per curve); add --batch or drop it");
            }
        }
    }
    let mut bounds: Vec<(Quantity, Bounds)> = Vec::new();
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
    let free: Vec<Quantity> = a
        .free
        .iter()
        .map(|n| n.parse())
        .collect::<std::result::Result<_, _>>()?;
    let force_window = match &a.force_window {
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
    };
    // The plan checks the range (and every other setting) with the flags' names.
    let Initial {
        contact_offset,
        quantities: initial,
    } = initial(&a.initial)?;
    let critical_velocity = match &a.vcrit {
        Some(v) => {
            let (value, sigma) = match v.split_once(':') {
                Some((x, s)) => (number(x, "--vcrit")?, Some(number(s, "--vcrit")?)),
                None => (number(v, "--vcrit")?, None),
            };
            Some(Measured::critical_velocity("--vcrit", value, sigma)?)
        }
        None => None,
    };
    Ok(FitPlan {
        scenario: a.scenario.clone(),
        probe: ProbeSettings {
            file: a.probe.clone(),
            radius_m: a.radius,
            sample_poisson: a.poisson,
            probe_modulus_pa: a.probe_modulus,
            probe_poisson: a.probe_poisson,
        },
        experiment: a.experiment.clone(),
        model: a.model.map(FitModel::from),
        free,
        bounds,
        curve: CurveOptions {
            noise: a.noise,
            baseline_slope: a.baseline_slope,
            retract_offset: a.retract_offset,
            max_indentation: a.max_indentation,
            force_window,
            segments: a.segment,
            read: ReadOptions {
                spring_constant: a.spring_constant,
                stride: a.stride,
                sensitivity: a.sensitivity,
            },
            contact_point: a.contact_point.unwrap_or_default(),
            range_from: a.range_from.unwrap_or_default(),
            contact_offset,
        },
        critical_velocity,
        lateral: LateralOptions {
            files: a.lateral.clone(),
            k_lat: a.k_lat,
            sign: a.lateral_sign.unwrap_or_default(),
        },
        initial,
        max_iterations: a.max_iterations,
        starts: a.starts,
        seed: a.seed,
        verbose: a.verbose,
    })
}

/// `adhfit fit`: the exit status of the fit's verdict ([`verdict_exit`]; the report is written
/// whatever it is), 2 on bad input.
pub(crate) fn run_fit(a: FitArgs, force: bool) -> Result<ExitCode> {
    // The figure's name is checked before the fit runs (it is drawn last).
    crate::cli::output::check_svg("--plot", a.plot.as_deref())?;
    let plan = plan(&a)?;
    let prepared = plan.prepare()?;
    if a.batch {
        if a.experiment.is_some() || a.vcrit.is_some() || !a.lateral.is_empty() {
            bail!(
                "--batch fits each curve on its own: --experiment, --vcrit and --lateral belong \
                 to a joint fit"
            );
        }
        if a.curves_out.is_some() || a.plot.is_some() {
            bail!("--batch writes one summary (--output JSON, --summary CSV); --curves and --plot are per fit");
        }
        let batch = Batch {
            inputs: &a.inputs,
            // The scenario or the probe file: an input no output may replace.
            scenario: a.scenario.as_deref().or(a.probe.as_deref()),
            output: a.output.as_deref(),
            summary: a.summary.as_deref(),
            map_plot: a.map_plot.as_deref(),
            jobs: a.jobs,
            shard: a.shard.unwrap_or_default(),
            quiet: a.quiet,
            json: a.json,
            accept_poor: a.accept_poor,
        };
        return run_batch(&batch, &prepared, force);
    }
    // A directory stands for its curve files: a joint fit over all of them.
    let curves = prepared.read(&expand(&a.inputs)?)?;
    // Built before the fit to know every file it reads (an experiment file's curves too).
    let (obj, _) = prepared.objective_for(curves.clone())?;
    // Every file read, including those an experiment file lists (curves carry their path).
    let mut inputs: Vec<PathBuf> = a
        .inputs
        .iter()
        .chain(&a.experiment)
        .chain(&a.scenario)
        .chain(&a.probe)
        .chain(&a.lateral)
        .cloned()
        .collect();
    inputs.extend(
        obj.experiments
            .iter()
            .filter(|e| e.curve().is_some())
            .map(|e| PathBuf::from(&e.name)),
    );
    inputs.extend(
        obj.experiments
            .iter()
            .filter_map(|e| Some(e.lateral()?.file.clone())),
    );
    let lateral_plot = (a.plot.as_deref())
        .filter(|_| obj.experiments.iter().any(|e| e.curve().is_some()))
        .filter(|_| obj.experiments.iter().any(|e| e.lateral().is_some()))
        .map(lateral_plot_path);
    let outputs: Vec<&Path> = [&a.output, &a.curves_out, &a.plot, &lateral_plot]
        .into_iter()
        .flatten()
        .map(PathBuf::as_path)
        .collect();
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    check_outputs(&outputs, &inputs, force)?;
    let Fitted {
        objective: obj,
        report,
        ..
    } = fit_curves(&prepared, curves)?;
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
        let curves = obj.experiments.iter().any(|e| e.curve().is_some());
        let lateral = obj.experiments.iter().any(|e| e.lateral().is_some());
        if curves || !lateral {
            adhfit::plot::fit_curves(&obj, &report, p)?;
        }
        if lateral {
            let to = match curves {
                true => lateral_plot_path(p),
                false => p.clone(),
            };
            adhfit::plot::fit_lateral(&obj, &report, &to)?;
        }
    }
    if let Some(p) = &a.output {
        write_atomic(p, json.as_bytes())?;
    }
    if a.json {
        println!("{json}");
    } else if !a.quiet {
        print!("{}", report.table());
    }
    if report.status != Verdict::Good {
        eprintln!("{}", report.verdict_line());
        for r in &report.reasons {
            eprintln!("  {r}");
        }
    }
    Ok(verdict_exit(report.status, a.accept_poor))
}

/// Where `--plot PATH` draws the lateral records when it draws force curves too:
/// `STEM-lateral.svg` beside PATH.
pub(crate) fn lateral_plot_path(p: &Path) -> PathBuf {
    let stem = p
        .file_stem()
        .map_or("fit".into(), |s| s.to_string_lossy().into_owned());
    p.with_file_name(format!("{stem}-lateral.svg"))
}

/// The exit status of a verdict: 0 good, 3 poor (0 with `--accept-poor`), 1 failed.
pub(crate) fn verdict_exit(v: Verdict, accept_poor: bool) -> ExitCode {
    match v {
        Verdict::Good => ExitCode::SUCCESS,
        Verdict::Poor if accept_poor => ExitCode::SUCCESS,
        Verdict::Poor => ExitCode::from(3),
        Verdict::Failed => ExitCode::from(1),
    }
}
