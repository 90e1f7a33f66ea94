//! `adhfit fit`'s flags parsed into the library's [`FitPlan`]: the numbers and pairs of
//! `--bounds`, `--initial`, `--force-window`, `--range` and `--vcrit`, checked with the flags' names (the
//! plan checks every other setting).

use adhfit::fit::{
    is_contact_offset, Baseline, Bounds, CurveOptions, FitModel, FitPlan, LateralOptions, Measured,
    Quantity, TipOrigin, TipWindow,
};
use adhfit::io::{ProbeSettings, ReadOptions};
use anyhow::{bail, Context, Result};

use crate::cli::fit_args::FitArgs;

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

/// `NAME=VALUE` items of the flag `what`: the quantity and the value's text.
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

/// A finite number of the flag `what`.
fn number(s: &str, what: &str) -> Result<f64> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => bail!("{what}: \"{s}\" is not a finite number"),
    }
}

/// Parses the flags into the library's plan of the fit (the curves are given separately).
pub(crate) fn plan(a: &FitArgs) -> Result<FitPlan> {
    refuse_batch_flags(a)?;
    let bounds = bounds(&a.bounds)?;
    let free: Vec<Quantity> = a
        .free
        .iter()
        .map(|n| n.parse())
        .collect::<std::result::Result<_, _>>()?;
    let force_window = (a.force_window.as_deref())
        .map(|w| window(w, "--force-window", "N"))
        .transpose()?;
    let tip_window = (a.range.as_deref())
        .map(|w| window(w, "--range", "m"))
        .transpose()?
        .map(|(lo, hi)| TipWindow {
            lo,
            hi,
            origin: if a.range_from.is_some() {
                TipOrigin::ContactPoint
            } else {
                TipOrigin::Absolute
            },
        });
    // The plan checks the range (and every other setting) with the flags' names.
    let Initial {
        contact_offset,
        quantities: initial,
    } = initial(&a.initial)?;
    let critical_velocity = a.vcrit.as_deref().map(critical_velocity).transpose()?;
    Ok(FitPlan {
        scenario: a.scenario.clone(),
        probe: ProbeSettings {
            file: a.probe.clone(),
            tip: a.tip.clone(),
            radius_m: a.radius,
            half_angle_deg: a.half_angle,
            sample_poisson: a.poisson,
            probe_modulus_pa: a.probe_modulus,
            probe_poisson: a.probe_poisson,
        },
        experiment: a.experiment.clone(),
        model: a.model.map(FitModel::from),
        free,
        bounds,
        curve: CurveOptions {
            tip_window,
            ..curve_options(a, force_window, contact_offset)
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
        strict: a.strict,
        depth_profile: a.depth_profile,
    })
}

/// Refuses the flags of `--batch` (`--summary`, `--jobs`, `--map-plot`, `--shard`) without it.
fn refuse_batch_flags(a: &FitArgs) -> Result<()> {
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
    Ok(())
}

/// `--bounds NAME=LO:HI,...`: a quantity named twice keeps its last bounds.
fn bounds(items: &[String]) -> Result<Vec<(Quantity, Bounds)>> {
    let mut bounds: Vec<(Quantity, Bounds)> = Vec::new();
    for (q, v) in parse_pairs(items, "--bounds")? {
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
    Ok(bounds)
}

/// `--force-window LO:HI` [N] or `--range LO:HI` [m] (`flag`, `unit`; infinite bounds
/// allowed, NaN not; the plan checks LO < HI).
fn window(w: &str, flag: &str, unit: &str) -> Result<(f64, f64)> {
    let (lo, hi) = w
        .split_once(':')
        .with_context(|| format!("{flag}: \"{w}\" is not LO:HI [{unit}]"))?;
    let bound = |s: &str| -> Result<f64> {
        match s.trim().parse::<f64>() {
            Ok(v) if !v.is_nan() => Ok(v),
            _ => bail!("{flag}: \"{s}\" is not a number [{unit}]"),
        }
    };
    Ok((bound(lo)?, bound(hi)?))
}

/// `--vcrit VALUE[:SIGMA]` [m/s]: the measured critical velocity.
fn critical_velocity(v: &str) -> Result<Measured> {
    let (value, sigma) = match v.split_once(':') {
        Some((x, s)) => (number(x, "--vcrit")?, Some(number(s, "--vcrit")?)),
        None => (number(v, "--vcrit")?, None),
    };
    Ok(Measured::critical_velocity("--vcrit", value, sigma)?)
}

/// The options of the curves given on the command line, with the parsed `--force-window` and
/// the contact point's start of `--initial`.
fn curve_options(
    a: &FitArgs,
    force_window: Option<(f64, f64)>,
    contact_offset: Option<f64>,
) -> CurveOptions {
    CurveOptions {
        noise: a.noise,
        baseline_slope: a.baseline_slope,
        baseline: match a.baseline.as_deref() {
            Some("fixed") => Baseline::Fixed,
            _ => Baseline::Fit,
        },
        weight_cp: a.weight_cp,
        smooth_height: a.smooth_height,
        retract_offset: a.retract_offset,
        max_indentation: a.max_indentation,
        force_window,
        tip_window: None,
        segments: a.segment,
        read: ReadOptions {
            spring_constant: a.spring_constant,
            stride: a.stride,
            sensitivity: a.sensitivity,
        },
        contact_point: a.contact_point,
        range_from: a.range_from.unwrap_or_default(),
        contact_offset,
    }
}
