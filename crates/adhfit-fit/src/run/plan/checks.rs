//! Checks of a plan's settings before any curve is read, with errors that name the flag or
//! the experiment file's key.

use std::path::Path;

use crate::experiment::{ContactSettings, FitRange};
use crate::quantity::{Bounds, Free, Quantity};
use crate::run::experiments::{entry_contact, entry_tip_window};
use adhfit_afm::io::{ExperimentFile, ReadOptions};
use adhfit_core::error::{Error, Result};

/// What the settings of a curve are called where they are given: the command line's flags
/// or an experiment file's keys, for the errors that refuse them.
pub(super) struct Names {
    noise: &'static str,
    stride: &'static str,
    spring_constant: &'static str,
    sensitivity: &'static str,
    max_indentation: &'static str,
    force_window: &'static str,
    range: &'static str,
    contact_offset: &'static str,
}

/// The flags of `adhfit fit` (and the Python keywords of the same names).
pub(super) const FLAGS: Names = Names {
    noise: "--noise",
    stride: "--stride",
    spring_constant: "--spring-constant",
    sensitivity: "--sensitivity",
    max_indentation: "--max-indentation",
    force_window: "--force-window",
    range: "--range",
    contact_offset: "--initial contact_offset",
};

/// The keys of a `[[curve]]` of an experiment file.
pub(super) const FILE_KEYS: Names = Names {
    noise: "noise_n",
    stride: "stride",
    spring_constant: "spring_constant_n_m",
    sensitivity: "sensitivity_m_v",
    max_indentation: "max_indentation_m",
    force_window: "force_window_n",
    range: "range_m",
    contact_offset: "contact_offset_m",
};

/// Checks the settings of a curve: a noise σ > 0 [N], a stride ≥ 1, a spring constant > 0
/// [N/m], a maximum indentation > 0 [m], a force window LO < HI [N] and a contact-point start
/// [m], all finite where given, and a window of tip positions LO < HI [m]. `names` names them in the errors, `prefix` (e.g. the
/// experiment file and curve) goes before the name.
pub(super) fn check_curve(
    noise: Option<f64>,
    read: &ReadOptions,
    range: &FitRange,
    contact: &ContactSettings,
    names: &Names,
    prefix: &str,
) -> Result<()> {
    let refuse =
        |name: &str, reason: String| Err(Error::setting(format!("{prefix}{name}"), reason));
    if let Some(c) = contact.start {
        if !c.is_finite() {
            return refuse(
                names.contact_offset,
                format!(
                    "the contact point's start must be a finite position [m] in data \
                     coordinates, as the report's contact_offset (got {c:e})"
                ),
            );
        }
    }
    if let Some(s) = noise {
        if !(s.is_finite() && s > 0.0) {
            return refuse(
                names.noise,
                format!("the force noise σ must be a finite number > 0 N (got {s:e})"),
            );
        }
    }
    if read.stride == 0 {
        return refuse(
            names.stride,
            "the stride must be ≥ 1 (1 keeps every row, N every N-th)".into(),
        );
    }
    if let Some(k) = read.spring_constant {
        if !(k.is_finite() && k > 0.0) {
            return refuse(
                names.spring_constant,
                format!("the spring constant must be a finite number > 0 N/m (got {k:e})"),
            );
        }
    }
    if let Some(s) = read.sensitivity {
        if !(s.is_finite() && s > 0.0) {
            return refuse(
                names.sensitivity,
                format!("the sensitivity must be a finite number > 0 m/V (got {s:e})"),
            );
        }
    }
    if let Some(m) = range.max_indentation {
        if !(m.is_finite() && m > 0.0) {
            return refuse(
                names.max_indentation,
                format!("the maximum indentation must be a finite length > 0 m (got {m:e})"),
            );
        }
    }
    let only = |r: FitRange| r.validate();
    if let Some(w) = range.force_window {
        if let Err(e) = only(FitRange {
            force_window: Some(w),
            ..FitRange::default()
        }) {
            return refuse(names.force_window, e.to_string());
        }
    }
    if let Some(w) = range.tip_window {
        if let Err(e) = only(FitRange {
            tip_window: Some(w),
            ..FitRange::default()
        }) {
            return refuse(names.range, e.to_string());
        }
    }
    Ok(())
}

/// Checks the contact-point weighting distance (`--weight-cp`): a finite length > 0 [m].
pub(super) fn check_weight_cp(d: Option<f64>) -> Result<()> {
    match d {
        Some(d) if !(d.is_finite() && d > 0.0) => Err(Error::setting(
            "--weight-cp",
            format!(
                "the contact-point weighting distance must be a finite length > 0 m (got \
                 {d:e}); leave it out for uniform weights"
            ),
        )),
        _ => Ok(()),
    }
}

/// Checks the starting values and bounds against the free quantities: every one named must
/// be free, a start must be finite and > 0 (the fit works in its logarithm) and inside the
/// quantity's bounds. `bounds_from` says where each bound was given (flag or file).
pub(super) fn check_starts_and_bounds(
    initial: &[(Quantity, f64)],
    bounds: &[(Quantity, Bounds, String)],
    free: &[Free],
) -> Result<()> {
    let names: Vec<&str> = free.iter().map(|f| f.quantity.name()).collect();
    let not_free = |what: &str, q: Quantity| {
        Error::setting(
            what,
            format!(
                "{q} is not free (free: {}): add it to the free parameters or drop its {}",
                names.join(", "),
                if what == "--initial" {
                    "starting value"
                } else {
                    "bounds"
                }
            ),
        )
    };
    for (q, _, from) in bounds {
        if !free.iter().any(|f| f.quantity == *q) {
            return Err(not_free(from, *q));
        }
    }
    for &(q, x) in initial {
        let Some(f) = free.iter().find(|f| f.quantity == q) else {
            return Err(not_free("--initial", q));
        };
        if !(x.is_finite() && x > 0.0) {
            return Err(Error::setting(
                "--initial",
                format!(
                    "{q} = {x:e}: a starting value must be a finite number > 0 {} (the fit works \
                     in ln {q})",
                    q.unit()
                ),
            ));
        }
        if let Some(b) = f.bounds {
            if !(b.lo <= x && x <= b.hi) {
                return Err(Error::setting(
                    "--initial",
                    format!(
                        "{q} = {x:e} {} is outside its bounds {:e} .. {:e}",
                        q.unit(),
                        b.lo,
                        b.hi
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Checks the curve settings of an experiment file `f` (at `p`) and its number of starts.
pub(super) fn check_file(f: &ExperimentFile, p: &Path) -> Result<()> {
    for c in &f.curve {
        let read = ReadOptions {
            spring_constant: c.spring_constant_n_m,
            stride: c.stride.unwrap_or(1),
            sensitivity: c.sensitivity_m_v,
        };
        let range = FitRange {
            max_indentation: c.max_indentation_m,
            force_window: c.force_window_n.map(|[lo, hi]| (lo, hi)),
            tip_window: entry_tip_window(c),
            segments: c.segment.unwrap_or_default(),
        };
        let prefix = format!("{} curve {}: ", p.display(), c.file.display());
        check_curve(
            c.noise_n,
            &read,
            &range,
            &entry_contact(c),
            &FILE_KEYS,
            &prefix,
        )?;
    }
    if f.fit.as_ref().and_then(|s| s.starts) == Some(0) {
        return Err(Error::setting(
            format!("{}: fit.starts", p.display()),
            "the number of starts must be ≥ 1",
        ));
    }
    Ok(())
}
