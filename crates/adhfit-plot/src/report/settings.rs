//! The run's settings as the report lists them ([`plan_settings`]): the model and the free
//! quantities the plan resolved, and every curve option that differs from its default, named
//! as the command line names them; a front end adds what only it knows (the command line).

use crate::report::page::Setting;
use adhfit_fit::{Baseline, Prepared, Setup};

/// A setting.
fn setting(name: &str, value: impl Into<String>) -> Setting {
    Setting {
        name: name.to_string(),
        value: value.into(),
    }
}

/// The settings of the prepared plan `p`: model, free quantities (with their bounds), the
/// scenario or probe, and the curve options that are not their defaults.
pub fn plan_settings(p: &Prepared<'_>) -> Vec<Setting> {
    let plan = p.plan;
    let c = &plan.curve;
    let mut out = vec![setting("model", p.model.to_string())];
    let free: Vec<String> = (p.free.iter())
        .map(|f| match f.bounds {
            Some(b) => format!("{} in [{:e}, {:e}]", f.quantity.name(), b.lo, b.hi),
            None => f.quantity.name().to_string(),
        })
        .collect();
    out.push(setting("free", free.join(", ")));
    match &p.setup {
        Setup::Scenario { path, .. } => out.push(setting("scenario", path.display().to_string())),
        Setup::Probe(_) => {
            let pr = &plan.probe;
            let mut probe = Vec::new();
            if let Some(f) = &pr.file {
                probe.push(format!("file {}", f.display()));
            }
            if let Some(t) = &pr.tip {
                probe.push(format!("tip {t}"));
            }
            let num = [
                ("radius", pr.radius_m, " m"),
                ("probe modulus", pr.probe_modulus_pa, " Pa"),
            ];
            for (name, v, unit) in num {
                if let Some(v) = v {
                    probe.push(format!("{name} {v:e}{unit}"));
                }
            }
            let plain = [
                ("half angle", pr.half_angle_deg, "°"),
                ("poisson", pr.sample_poisson, ""),
                ("probe poisson", pr.probe_poisson, ""),
            ];
            for (name, v, unit) in plain {
                if let Some(v) = v {
                    probe.push(format!("{name} {v}{unit}"));
                }
            }
            out.push(setting("probe", probe.join(", ")));
        }
    }
    if let Some(s) = c.segments {
        out.push(setting("segment", format!("{s:?}").to_lowercase()));
    }
    if let Some(m) = c.contact_point {
        out.push(setting("contact point", m.name()));
    }
    out.push(setting("range from", c.range_from.name()));
    if let Some(h) = c.max_indentation {
        out.push(setting("max indentation", format!("{h:e} m")));
    }
    if let Some((lo, hi)) = c.force_window {
        out.push(setting("force window", format!("{lo:e} to {hi:e} N")));
    }
    if let Some(w) = c.tip_window {
        out.push(setting(
            "range",
            format!("{:e} to {:e} m ({:?})", w.lo, w.hi, w.origin),
        ));
    }
    let baseline = match c.baseline {
        Baseline::Fit => "fit".to_string(),
        Baseline::Fixed => "fixed".to_string(),
        Baseline::Held { offset_n, .. } => format!("held at {offset_n:e} N"),
    };
    out.push(setting("baseline", baseline));
    if c.baseline_slope {
        out.push(setting("baseline slope", "fitted"));
    }
    if c.retract_offset {
        out.push(setting("retract offset", "fitted"));
    }
    if let Some(n) = c.noise {
        out.push(setting("noise", format!("{n:e} N")));
    }
    if let Some(k) = c.read.spring_constant {
        out.push(setting("spring constant", format!("{k:e} N/m")));
    }
    if let Some(s) = c.read.sensitivity {
        out.push(setting("sensitivity", format!("{s:e} m/V")));
    }
    if c.read.stride != 1 {
        out.push(setting("stride", c.read.stride.to_string()));
    }
    if let Some(n) = plan.starts {
        out.push(setting("starts", n.to_string()));
    }
    out.push(setting("seed", plan.seed.to_string()));
    if let Some(n) = plan.max_iterations {
        out.push(setting("max iterations", n.to_string()));
    }
    if plan.strict {
        out.push(setting("strict", "yes"));
    }
    if let Some(n) = plan.depth_profile {
        out.push(setting("depth profile", format!("{n} windows")));
    }
    out
}
