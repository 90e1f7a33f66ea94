//! `adhfit export liggghts|yade --load F_N`: the nearest history-dependent adhesive models
//! at one calibration load, the linear hysteretic model of Walton–Braun and Luding (LIGGGHTS
//! `hooke/hysteresis`, Yade `Law2_ScGeom_LudingPhys_Basic`): loading stiffness k1 = the
//! secant (F_N + F_L)/h_U at the load, unloading stiffness k2 so that the loop loses W there,
//! adhesive stiffness kc from the AD pull-off there. Their pull-off grows with the load and
//! their loss too, whereas the AD law's loss is W at any load and its pull-off falls: the
//! header gives both at half and twice the load.

use std::fmt::Write;

use adhfit_core::contact::{dissipation_amplitude, loading_overlap, Params};
use adhfit_core::{Error, Result};

use crate::export::calibration::Calibration;
use crate::export::lammps::ExportedFile;

/// The engines with a nearest-model export.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Engine {
    /// LIGGGHTS 3.8: `hooke/hysteresis` with `cohesion`-free pull-off (kn2k2, kn2kc).
    Liggghts,
    /// Yade: Luding's model (k1, kp, kc).
    Yade,
}

/// The linear hysteretic model at one load.
struct Linear {
    h_u: f64,
    k1: f64,
    k2: f64,
    kc: f64,
}

fn linear(p: &Params<f64>, load: f64) -> Result<Linear> {
    let h_u = loading_overlap(p, load);
    let f = load + p.f_l;
    let k1 = f / h_u;
    // Loop loss of the linear model: ½ F h_U (1 − k1/k2) = W.
    let frac = 2.0 * p.w / (f * h_u);
    if frac.is_nan() || frac >= 1.0 {
        return Err(Error::setting(
            "--load",
            format!(
                "at {load:e} N the loading work {:.3e} J is below 2W: raise the load",
                0.5 * f * h_u
            ),
        ));
    }
    let k2 = k1 / (1.0 - frac);
    // Pull-off: the linear model's adhesive branch reaches −kc δ_min at the point where
    // unloading meets it; taken so that the pull-off equals the AD one at this load.
    let pull = p.f_l + dissipation_amplitude(p.w, p.a_f0, h_u);
    let delta0 = h_u * (1.0 - k1 / k2);
    let kc = pull / delta0.max(f64::MIN_POSITIVE);
    Ok(Linear { h_u, k1, k2, kc })
}

/// The linear model's loss and pull-off at another load, against the AD law's.
fn errors(p: &Params<f64>, m: &Linear, load: f64) -> String {
    // The linear model reaches δ = (F_N + F_L)/k1; the AD law h_U from Hertz.
    let f = load + p.f_l;
    let delta = f / m.k1;
    let loss = 0.5 * f * delta * (1.0 - m.k1 / m.k2);
    let pull = m.kc * delta * (1.0 - m.k1 / m.k2);
    let pull_ad = p.f_l + dissipation_amplitude(p.w, p.a_f0, loading_overlap(p, load));
    format!(
        "#   at {load:.4e} N: loss {loss:.4e} J (AD law: W = {:.4e} J, {:+.1}%), pull-off {pull:.4e} N \
         (AD law: {pull_ad:.4e} N, {:+.1}%)\n",
        p.w,
        100.0 * (loss / p.w - 1.0),
        100.0 * (pull / pull_ad - 1.0)
    )
}

/// The file of `adhfit export liggghts|yade` at the calibration load `load` [N].
///
/// Errors: a load that is not > 0, or one whose loading work is below 2W.
pub fn nearest_files(cal: &Calibration, engine: Engine, load: f64) -> Result<Vec<ExportedFile>> {
    if !(load.is_finite() && load > 0.0) {
        return Err(Error::setting(
            "--load",
            format!("must be finite and > 0 (got {load})"),
        ));
    }
    let p = &cal.scene.params;
    let m = linear(p, load)?;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# adhfit export {}: the nearest linear hysteretic model (Walton-Braun/Luding) at the \
         calibration load F_N = {load:.4e} N\n# from {} by adhfit {}",
        match engine {
            Engine::Liggghts => "liggghts",
            Engine::Yade => "yade",
        },
        cal.source,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        s,
        "# At the load: h_U = {:.4e} m, k1 = {:.4e} N/m (secant), k2 = {:.4e} N/m (loses W = {:.4e} J), \
         kc = {:.4e} N/m (pull-off F_L + 2W/(a_F0 + h_U)).\n# Mapping errors away from the load:",
        m.h_u, m.k1, m.k2, p.w, m.kc
    );
    s.push_str(&errors(p, &m, 0.5 * load));
    s.push_str(&errors(p, &m, 2.0 * load));
    let _ = writeln!(
        s,
        "#   the tangential law: Mindlin k_t = 8 G_eff a with µ = {} (the AD law's limit µ F_H)",
        p.mu
    );
    let name = match engine {
        Engine::Liggghts => {
            let _ = writeln!(
                s,
                "pair_style gran model hooke/hysteresis tangential history\npair_coeff * *\n\
                 fix m1 all property/global kn peratomtypepair 1 {:e}\n\
                 fix m2 all property/global kn2k2Max peratomtypepair 1 {:e}\n\
                 fix m3 all property/global kn2kc peratomtypepair 1 {:e}\n\
                 fix m4 all property/global coefficientFriction peratomtypepair 1 {}",
                m.k1,
                m.k2 / m.k1,
                m.kc / m.k1,
                p.mu
            );
            "in.liggghts"
        }
        Engine::Yade => {
            let _ = writeln!(
                s,
                "# Python (yade):\n# mat = LudingMat(k1={:e}, kp={:e}, kc={:e}, ks={:e}, PhiF=1.0, \
                 G0=0.0, frictionAngle=atan({}))",
                m.k1,
                m.k2,
                m.kc,
                8.0 * p.g_eff * (p.r_eff * m.h_u).sqrt(),
                p.mu
            );
            "yade_luding.py"
        }
    };
    Ok(vec![ExportedFile {
        name: name.into(),
        text: s,
    }])
}
