//! `adhfit export lammps`: the include file `in.adhfit` (the exact law through the plugin, or
//! with `nearest` the built-in `granular` dmt + mindlin/force lines, the other commented, each
//! with what it keeps and loses in numbers for these parameters) and the self-check scene
//! `in.check` with adhfit's expected numbers.

use std::f64::consts::PI;
use std::fmt::Write;

use adhfit_core::contact::{dissipation_amplitude, hertz, Model, Params};
use adhfit_core::impact::{simulate, Options, Summary};
use adhfit_core::Result;

use crate::export::calibration::Calibration;

/// Which law the include file makes active.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportMode {
    /// The exact law: `pair_style adhfit` and `fix adhfit/wall` of the plugin.
    Exact,
    /// The nearest built-in model: `granular` dmt + mindlin/force.
    Nearest,
}

/// One file an export writes: its name in the output folder and its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExportedFile {
    /// The file name, relative to the output folder.
    pub name: String,
    /// Its contents.
    pub text: String,
}

/// The jkr surface energy whose hysteresis loss is W: W = c γ^{5/3} R^{4/3} E*^{−2/3} with
/// c = 11.12 (measured, DEM-HANDOFF.md §2) [J/m²].
/// The surface energy γ [J/m²] of LAMMPS' `dmt` whose pull-off 4π γ R_eff is F_L, for the
/// contact radius `r_eff` [m].
fn dmt_gamma(p: &Params<f64>, r_eff: f64) -> f64 {
    p.f_l / (4.0 * PI * r_eff)
}

pub(crate) fn jkr_gamma(p: &Params<f64>, r_eff: f64) -> f64 {
    (p.w * p.e_star.powf(2.0 / 3.0) / (11.12 * r_eff.powf(4.0 / 3.0))).powf(0.6)
}

fn model_name(m: Model) -> String {
    m.to_string()
}

/// The `pair_coeff`/`fix adhfit/wall` arguments after the types or the face.
fn law_args(p: &Params<f64>, m: Model) -> String {
    format!(
        "{:e} {:e} {} {:e} {:e} {:e} {}",
        p.e_star,
        p.g_eff,
        p.mu,
        p.a_f0,
        p.f_l,
        p.w,
        model_name(m)
    )
}

/// The include file's opening comments: the source, the parameters with the fit's errors.
fn header(cal: &Calibration, title: &str) -> String {
    let p = &cal.scene.params;
    let m = cal.scene.model;
    let mut s = String::new();
    let _ = writeln!(s, "# {title}");
    let _ = writeln!(
        s,
        "# from {} by adhfit {}",
        cal.source,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        s,
        "# Include after the box: it needs `units si` and `atom_style sphere` before it."
    );
    let _ = writeln!(
        s,
        "# Parameters [SI] (adhfit's names; ± the fit's standard errors):"
    );
    for (name, value) in [
        ("E_star", p.e_star),
        ("G_eff", p.g_eff),
        ("mu", p.mu),
        ("a_F0", p.a_f0),
        ("F_L", p.f_l),
        ("W", p.w),
    ] {
        let err = cal.spread.as_ref().and_then(|sp| {
            let i = sp.names.iter().position(|n| n == name)?;
            sp.std_errors[i]
        });
        match err {
            Some(e) => {
                let _ = writeln!(s, "#   {name} = {value:e} ± {e:.3e} (fitted)");
            }
            None => {
                let _ = writeln!(s, "#   {name} = {value:e}");
            }
        }
    }
    let _ = writeln!(s, "#   model = {}", model_name(m));
    s
}

/// The include file of one parameter set (also the samples' files).
pub(crate) fn include_file(cal: &Calibration, mode: ExportMode, title: &str) -> String {
    let p = &cal.scene.params;
    let m = cal.scene.model;
    let mut s = header(cal, title);
    let skin = p.a_f0.max(0.1 * cal.radius);
    let cut = 2.0 * cal.radius + p.a_f0;
    let (t_c, v) = (cal.contact_time(), cal.v_max());
    let _ = writeln!(
        s,
        "# Time step min(t_c/50, a_F0/(5 v_max)) = {:.4e} s: t_c = 2.9432 h_max/v_max = {t_c:.4e} s \
         (Hertz, R_eff = {:.4e} m, m_eff = {:.4e} kg) at v_max = {v:.4} m/s; use t_c/100 for e_N \
         within 2e-3.",
        cal.time_step(),
        p.r_eff,
        p.m_eff
    );
    // Pair newton off (the plugin computes each ghost pair on both processes); the bond
    // setting stays as it is, which LAMMPS requires once the box exists.
    s.push_str("newton off on\ncomm_modify vel yes\n");
    let _ = writeln!(
        s,
        "# Skin max(a_F0, 0.1 R): contacts live down to h = -a_F0.\nneighbor {skin:e} bin\n\
         neigh_modify delay 0 every 1 check yes"
    );
    let wall = format!(
        "fix adhfit_wall all adhfit/wall zlo 0.0 {}\n",
        law_args(p, m)
    );
    let exact = format!(
        "plugin load ${{adhfit_plugin}}\npair_style adhfit {cut:e}\npair_coeff * * {}\n{}",
        law_args(p, m),
        if cal.spheres() {
            commented(&wall)
        } else {
            wall
        }
    );
    // γ per contact geometry: R_eff = R/2 between equal spheres, R against the wall; the
    // wall line is active in a plane scene only, as the plugin's wall fix.
    let (r_pair, r_wall) = (0.5 * cal.radius, cal.radius);
    let granular =
        |normal: &str, gamma_pair: f64, gamma_wall: f64| {
            let tail = format!(
                "damping viscoelastic tangential mindlin/force {:e} 0.0 {}",
                8.0 * p.g_eff,
                p.mu
            );
            let e = 2.0 * p.e_star;
            let wall = format!(
            "fix adhfit_wall all wall/gran granular {normal} {e:e} 0.0 0.0 {gamma_wall:e} {tail} \
             zplane 0.0 NULL\n"
        );
            format!(
            "pair_style granular\npair_coeff * * {normal} {e:e} 0.0 0.0 {gamma_pair:e} {tail}\n{}",
            if cal.spheres() { commented(&wall) } else { wall }
        )
        };
    let dmt = granular("dmt", dmt_gamma(p, r_pair), dmt_gamma(p, r_wall));
    let _ = writeln!(
        s,
        "# The plugin's path: lmp -var adhfit_plugin /path/to/adhfit_lammps.so\n\
         variable adhfit_plugin index adhfit_lammps.so"
    );
    let _ = writeln!(
        s,
        "# The exact law (plugins/lammps; the wall: a plane z = 0 under the particles):"
    );
    match mode {
        ExportMode::Exact => s.push_str(&exact),
        ExportMode::Nearest => s.push_str(&commented(&exact)),
    }
    s.push_str(&nearest_comment(cal));
    match mode {
        ExportMode::Exact => s.push_str(&commented(&dmt)),
        ExportMode::Nearest => s.push_str(&dmt),
    }
    let jkr = granular("jkr", jkr_gamma(p, r_pair), jkr_gamma(p, r_wall));
    s.push_str(&jkr_comment(cal));
    s.push_str(&commented(&jkr));
    let _ = writeln!(s, "timestep {:e}", cal.time_step());
    s
}

fn commented(lines: &str) -> String {
    lines.lines().map(|l| format!("# {l}\n")).collect()
}

/// h_U and the AD pull-off F_L + 2W/(a_F0 + h_U) at the scene's speed (Hertz energy balance).
fn load_point(cal: &Calibration) -> (f64, f64) {
    let p = &cal.scene.params;
    let h_u = p.hertz_max_overlap(cal.v_max());
    (h_u, p.f_l + dissipation_amplitude(p.w, p.a_f0, h_u))
}

fn nearest_comment(cal: &Calibration) -> String {
    let p = &cal.scene.params;
    // e_N of the AD law from the range edge: sqrt(1 − v_cr²/v_N0²) (eq. 5).
    let v = cal.start.v_n;
    let v_cr = p.critical_velocity();
    let e_ad = if v > v_cr {
        (1.0 - (v_cr / v).powi(2)).sqrt()
    } else {
        0.0
    };
    let (h_u, pull) = load_point(cal);
    format!(
        "# Nearest built-in: granular dmt (E = 2 E*, nu = 0, gamma = F_L/(4 pi R_eff) = {:.4e} J/m^2 \
         between equal spheres, R_eff = R/2, and {:.4e} J/m^2 against the wall, R_eff = R) \
         + mindlin/force (k_t = 8 G_eff).\n\
         #   Keeps: the Hertz stiffness (F = {:.4e} N at h = {h_u:.4e} m), the pull-off at first \
         touch F_L = {:.4e} N, the tangential response (v_t and spin within 0.2% on the paper's \
         oblique impact).\n\
         #   Loses: the hysteresis W = {:.4e} J: e_N = 1 instead of {e_ad:.5} at {v:.4} m/s, \
         no sticking below v_cr = {v_cr:.5} m/s, the pull-off {pull:.4e} N after this load \
         (dmt: F_L); the attraction for -a_F0 < h < 0 (work {:.3e} J).\n",
        dmt_gamma(p, 0.5 * cal.radius),
        dmt_gamma(p, cal.radius),
        hertz(p.e_star, p.r_eff, h_u) - p.f_l,
        p.f_l,
        p.w,
        0.5 * p.f_l * p.a_f0
    )
}

fn jkr_comment(cal: &Calibration) -> String {
    let p = &cal.scene.params;
    let g = jkr_gamma(p, p.r_eff);
    let (_, pull) = load_point(cal);
    format!(
        "# Nearest for restitution: granular jkr with gamma_J = (W E*^(2/3)/(11.12 R_eff^(4/3)))^(3/5) \
         = {g:.4e} J/m^2.\n\
         #   Keeps: e_N(v) and v_cr = {:.5} m/s (within 1e-3 at dt = t_c/1000; 5e-3 at t_c/100).\n\
         #   Loses: the force curve (pull-off 3 pi gamma_J R_eff = {:.4e} N against {pull:.4e} N \
         here, constant in the load; on the silica pair F_max +30%, h_max +40%).\n",
        p.critical_velocity(),
        3.0 * PI * g * p.r_eff
    )
}

/// The self-check scene: the calibration's own impact (two spheres head-on, or the sphere on
/// the wall), with adhfit's expected numbers printed beside LAMMPS's.
fn check_file(cal: &Calibration, sum: &Summary) -> String {
    let p = &cal.scene.params;
    let st = &cal.start;
    let r = cal.radius;
    let mass = if cal.spheres() {
        2.0 * p.m_eff
    } else {
        p.m_eff
    };
    let gap = p.a_f0 * (1.0 - 1e-9);
    let dt = cal.contact_time() / 100.0;
    let steps =
        (3.0 * cal.contact_time() / dt + 2.0 * p.a_f0 / cal.v_max() / dt).round() as u64 + 20;
    let e_n = sum.rebound.map_or(0.0, |b| b.e_n);
    let h_u = sum.points.U.map_or(0.0, |u| u.h);
    let density = mass / (4.0 / 3.0 * PI * r.powi(3));
    let mut s = format!(
        "# The self-check of {}: adhfit's impact of this calibration in LAMMPS.\n\
         # Run: lmp -in in.check -var adhfit_plugin /path/to/adhfit_lammps.so\n\
         units si\natom_style sphere\natom_modify map array\nboundary f f f\n\
         region box block -{b:e} {b:e} -{b:e} {b:e} -{b:e} {b:e}\ncreate_box 1 box\n",
        cal.source,
        b = 8.0 * r
    );
    if cal.spheres() {
        let _ = write!(
            s,
            "create_atoms 1 single 0 0 {:e}\ncreate_atoms 1 single 0 0 {:e}\n",
            r + gap / 2.0,
            -r - gap / 2.0
        );
    } else {
        let _ = writeln!(s, "create_atoms 1 single 0 0 {:e}", r + gap);
    }
    let _ = write!(
        s,
        "set type 1 diameter {:e}\nset type 1 density {density:e}\ninclude in.adhfit\n\
         timestep {dt:e}\nfix 1 all nve/sphere\n",
        2.0 * r
    );
    if cal.spheres() {
        let _ = write!(
            s,
            "group a id 1\ngroup b id 2\nvelocity a set 0 0 {:e}\n\
             velocity b set 0 0 {:e}\nvariable h equal {:e}-(z[1]-z[2])\n\
             variable vrel equal (vz[1]-vz[2])/{:e}\n",
            -st.v_n / 2.0,
            st.v_n / 2.0,
            2.0 * r,
            st.v_n
        );
    } else {
        let _ = write!(
            s,
            "velocity all set {:e} 0 {:e}\nvariable h equal {r:e}-z[1]\n\
             variable vrel equal vz[1]/{:e}\n",
            st.v_t, -st.v_n, st.v_n
        );
    }
    let _ = write!(
        s,
        "thermo_style custom step v_h v_vrel\nthermo 50\nrun {steps}\n\
         print \"adhfit expects e_N = {e_n:.6} (2e-3 at this step), h_U = {h_u:.6e} m\"\n\
         print \"LAMMPS gives   e_N = ${{vrel}}\"\n"
    );
    s
}

/// The files of `adhfit export lammps`: `in.adhfit` and `in.check`.
///
/// Errors: the calibration's impact fails to simulate (the check's expected numbers).
pub fn lammps_files(cal: &Calibration, mode: ExportMode) -> Result<Vec<ExportedFile>> {
    let (sum, _) = simulate(&cal.scene, &cal.start, &Options::default(), &mut ())?;
    Ok(vec![
        ExportedFile {
            name: "in.adhfit".into(),
            text: include_file(
                cal,
                mode,
                "adhfit's contact law for LAMMPS (adhfit export lammps)",
            ),
        },
        ExportedFile {
            name: "in.check".into(),
            text: check_file(cal, &sum),
        },
    ])
}
