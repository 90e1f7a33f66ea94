//! The arguments of `adhfit fit` ([`FitArgs`], every flag with its help text) and the parsers
//! of the flags whose values are the library's names (`--segment`, `--contact-point`,
//! `--lateral-sign`, `--shard`, `--range-from`). `cli/fit_plan.rs` turns them into the
//! library's plan; `cli/fit.rs` runs it.

use std::path::PathBuf;

use adhfit::fit::{ContactPointMethod, FitPlan, RangeFrom, Segments, Shard};
use adhfit::io::{LateralSign, ReadOptions};
use clap::Args;

use crate::cli::args::{
    metres, metres_per_volt, newtons, newtons_per_metre, pascals, FitModelArg, MapScaleArg,
};

/// Arguments of `adhfit fit`.
#[derive(Args, Clone)]
pub(crate) struct FitArgs {
    /// Force-curve files (JPK, CSV/TSV with unit headers, afmformats text or HDF5, AFM
    /// Workshop CSV or zipped maps, NT-MDT Nova or Optics11 Chiaro text, Asylum .ibw, Bruker
    /// Nanoscope force curves and force volumes), or directories of them (every
    /// .csv/.tsv/.tab/.txt/.zip/.ibw/.h5/.jpk-*, numbered .000–.999, .spm or .pfc file a curve
    /// format recognises): one joint fit, or one fit each with --batch. Values on the flags are
    /// plain SI numbers (m, N, Pa).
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
    /// Tip shape: paraboloid (default: Hertz, and the adhesion models), sphere (exact
    /// Sneddon), cone, pyramid3, pyramid4 (Bilodeau) or cylinder (flat punch); shapes other
    /// than the paraboloid fit the elastic law of their shape (--model hertz).
    #[arg(long, value_name = "SHAPE")]
    pub tip: Option<String>,
    /// Probe radius R [m] (paraboloid, sphere or cylinder; e.g. 5e-6 for 5 µm); with no
    /// probe modulus the probe is rigid.
    #[arg(long, value_name = "R_M", allow_hyphen_values = true, value_parser = metres)]
    pub radius: Option<f64>,
    /// A cone's half-opening angle, or a pyramid's face angle (between a face and the axis, as
    /// Bilodeau 1992 and nanite define it) [degrees].
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub half_angle: Option<f64>,
    /// Poisson ratio ν of the sample, in (−1, 0.5] (default 0.5).
    #[arg(long, value_name = "NU", allow_hyphen_values = true)]
    pub poisson: Option<f64>,
    /// Young's modulus [Pa] of an elastic probe (with --probe-poisson).
    #[arg(long, value_name = "PA", allow_hyphen_values = true, value_parser = pascals)]
    pub probe_modulus: Option<f64>,
    /// Poisson ratio of an elastic probe.
    #[arg(long, value_name = "NU", allow_hyphen_values = true)]
    pub probe_poisson: Option<f64>,
    /// Free parameters, comma-separated: a_F0, F_L, k_H or W, E_star or E, G_eff, mu, k_lat,
    /// w_adh (JKR: --model jkr).
    #[arg(long, value_delimiter = ',')]
    pub free: Vec<String>,
    /// Experiment file (TOML) listing curves, targets, weights, bounds.
    #[arg(long)]
    pub experiment: Option<PathBuf>,
    /// Critical sticking velocity VALUE[:SIGMA] [m/s] (σ defaults to 1 % of the value).
    #[arg(long, allow_hyphen_values = true)]
    pub vcrit: Option<String>,
    /// Model: hertz (elastic), dmt (attraction: AnD), ad (and hysteresis: AD2), jkr (the JKR
    /// law of the paraboloid with the work of adhesion w_adh free), auto (fit the three, and
    /// jkr where a fitted Tabor parameter leaves the DMT regime, keep the smallest BIC; with a
    /// scenario and --lateral: fit the friction limits ad1 and ad2 and report their cost
    /// ratio), or the presets and, ad1, ad2. Default: the experiment file's; with a probe
    /// description jkr when w_adh is free, hertz when no adhesion parameter is free, else
    /// auto; with a scenario ad2.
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
    #[arg(
        long,
        value_name = "N_M",
        allow_hyphen_values = true,
        value_parser = newtons_per_metre
    )]
    pub k_lat: Option<f64>,
    /// Which body the --lateral files' force acts on: tip (docs/model.md §2's sign, default) or
    /// lever (the reaction, as most instruments report it: negated on reading).
    #[arg(long, value_name = "SIDE", value_parser = lateral_sign)]
    pub lateral_sign: Option<LateralSign>,
    /// Force noise σ [N] of the curves given on the command line (default: estimated).
    #[arg(long, allow_hyphen_values = true, value_parser = newtons)]
    pub noise: Option<f64>,
    /// Also fit a baseline slope for the curves given on the command line.
    #[arg(long)]
    pub baseline_slope: bool,
    /// The force offset of the curves given on the command line: fit (a free nuisance, the
    /// default) or fixed (held at the mean force of the approach before the estimated contact
    /// point, as nanite's correct_force_offset).
    #[arg(long, value_name = "MODE", value_parser = ["fit", "fixed"])]
    pub baseline: Option<String>,
    /// Weigh each residual by min(|x − c|/DIST_M, 1) around the fitted contact point c (x the
    /// tip position), as nanite's weight_cp (e.g. 5e-7; its fits default to 1e-6): the points
    /// near the contact point, which Hertz models worst, count less. Default: none.
    #[arg(long, value_name = "DIST_M", allow_hyphen_values = true, value_parser = metres)]
    pub weight_cp: Option<f64>,
    /// Smooth the height of each curve before the fit, as nanite's smooth_height: a median
    /// of 15 points in each segment, the window doubled (31, 63, ...) until the height is
    /// monotonic, equal neighbours then spread apart.
    #[arg(long)]
    pub smooth_height: bool,
    /// Also fit a separate baseline offset of the retract segments (cantilever drag).
    #[arg(long)]
    pub retract_offset: bool,
    /// Fit only points up to this indentation [m] past the estimated contact point (the
    /// whole curve is still simulated).
    #[arg(long, value_name = "M", allow_hyphen_values = true, value_parser = metres)]
    pub max_indentation: Option<f64>,
    /// Fit only points with LO ≤ F − baseline ≤ HI [N] (e.g. -1e-6:2e-7; inf allowed).
    #[arg(long, value_name = "LO:HI", allow_hyphen_values = true)]
    pub force_window: Option<String>,
    /// Fit only points whose tip position lies in LO:HI [m] (the file's tip position, as
    /// nanite and JPK give it; inf allowed): absolute tip positions, or with --range-from
    /// from the estimated or fitted contact point (e.g. -2e-6:0 with --range-from fitted).
    #[arg(long, value_name = "LO:HI", allow_hyphen_values = true)]
    pub range: Option<String>,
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
    /// What --max-indentation, --force-window and --range are measured from: estimate (the
    /// estimated contact point and baseline, once; default) or fitted (chosen again from the
    /// fitted ones and the fit rerun until the range settles, at most 5 fits). --range
    /// without it is in absolute tip positions.
    #[arg(long, value_name = "FROM", value_parser = range_from)]
    pub range_from: Option<RangeFrom>,
    /// Keep every N-th data row of each curve file given here, read line by line (for curves
    /// too long to fit at full resolution; every row is still checked).
    #[arg(
        long,
        default_value_t = ReadOptions::DEFAULT_STRIDE,
        value_name = "N",
        allow_hyphen_values = true
    )]
    pub stride: usize,
    /// Cantilever spring constant [N/m] for raw AFM heights (default: from the metadata).
    #[arg(long, allow_hyphen_values = true, value_parser = newtons_per_metre)]
    pub spring_constant: Option<f64>,
    /// Deflection sensitivity [m/V] of JPK files (default: from the file; replaces the file's
    /// volts-to-metres step, so the force is recomputed from the raw deflection).
    #[arg(long, allow_hyphen_values = true, value_parser = metres_per_volt)]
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
    #[arg(long, default_value_t = FitPlan::DEFAULT_SEED, allow_hyphen_values = true)]
    pub seed: u64,
    /// Levenberg–Marquardt iterations per start, over all its passes (held-edge steps or
    /// robust pass, least squares, edge moves); a fit the limit stops is not converged (exit
    /// 1). Default 200.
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
    /// Fit every curve (of each file, or of each curve file of a directory) on its own, in
    /// parallel, instead of one joint fit; the exit status is the worst curve's verdict. An
    /// input that does not exist is refused (exit 2) before anything is fitted or written.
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
    /// With --batch: a CSV with a row per curve (file, status, values, errors, rms_n, r2,
    /// warnings; the columns it shares with map.csv named as there).
    #[arg(long, value_name = "FILE.csv")]
    pub summary: Option<PathBuf>,
    /// With --batch on a map (or files with positions): write map.csv (a row per curve with its
    /// position, grid index, values, contact point, baseline, RMS, R²) and one heat-map SVG per
    /// fitted quantity into DIR.
    #[arg(long, value_name = "DIR")]
    pub map_plot: Option<PathBuf>,
    /// Write a self-contained HTML report as DIR/index.html (one file that opens from disk:
    /// no server, no network). With --batch: a heat map of each fitted quantity (linear or
    /// log), its histogram, a filter by verdict and quality, and a click or the arrow keys on
    /// a curve show its data, model, residuals, values, verdict and warnings (map.csv is
    /// written beside it). For one fit: its values and every curve.
    #[arg(long, value_name = "DIR")]
    pub report: Option<PathBuf>,
    /// The stricter verdict: a misfit beyond the noise makes a fit poor (exit 3), as before
    /// the verdicts said whether the values can be used; by default it is a warning with its
    /// size.
    #[arg(long)]
    pub strict: bool,
    /// Fit each curve's modulus in N windows of equal indentation depth, the contact point
    /// and baseline held at the whole fit's (JSON `experiments[].depth_profile`; a warning
    /// `depth_dependent` when E varies beyond its errors, by a χ² test).
    #[arg(long, value_name = "N")]
    pub depth_profile: Option<usize>,
    /// The heat maps' colour scale: linear (default) or log (decades, for moduli that span
    /// them; a map with a value ≤ 0, such as the contact point, stays linear and says so).
    /// Poor fits are drawn under a white dot and failed ones grey and crossed, either way.
    #[arg(
        long,
        value_enum,
        ignore_case = true,
        default_value = "linear",
        requires = "map_plot",
        value_name = "SCALE"
    )]
    pub map_scale: MapScaleArg,
    /// Exit 0 for a fit whose verdict is poor (it converged but the data do not support it),
    /// instead of 3, for scripts that filter on the reported `status` later. A poor fit still
    /// says so on stderr.
    #[arg(long)]
    pub accept_poor: bool,
    /// No progress bar, no table and no "skipped" lines for the files of a directory that are
    /// not curves (outputs are still written; errors and verdicts still go to stderr).
    #[arg(long)]
    pub quiet: bool,
    /// Print the JSON report on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Print every iteration to stderr.
    #[arg(long)]
    pub verbose: bool,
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
