//! Simulate a scene built in code (no scenario file): the paper's 0.6 µm silica sphere hitting
//! a silica plane at 45° (v_N0 = v_T0 = 1 m/s), for the models AnD, AD1 and AD2. Prints the
//! characteristic points, the rebound and the energy balance, checks the balance, and draws
//! the paper-style figures into the system's temporary directory.
//!
//! `cargo run --release --example simulate_scene`

use adhfit::contact::{effective_modulus, mindlin_shear_modulus, Model, Params};
use adhfit::impact::{record, simulate, Geometry, Options, Scene, Start};
use adhfit::plot::impact_figures;

fn main() -> Result<(), adhfit::Error> {
    // Silica on silica (docs/model.md §8): E = 75 GPa, ν = 0.17, ρ = 2201 kg/m³.
    let (r, e, nu, rho) = (0.6e-6, 75e9, 0.17, 2201.0);
    let m = 4.0 / 3.0 * std::f64::consts::PI * r * r * r * rho;
    let params = Params {
        r_eff: r,
        m_eff: m,
        inertia: 0.4 * m * r * r,
        lever: r,
        e_star: effective_modulus(e, nu, e, nu),
        g_eff: mindlin_shear_modulus(e, nu, e, nu),
        mu: 0.3,
        a_f0: 0.336e-9,
        f_l: 5e-9,
        w: 0.5e-15,
        k_lat: f64::INFINITY,
        w_adh: 0.0,
    };
    params.validate()?;
    // Start at the edge of the attraction range, moving in at 45°.
    let start = Start {
        gap: params.a_f0,
        v_n: 1.0,
        v_t: 1.0,
        omega: 0.0,
    };
    let opts = Options::default();
    let mut runs = Vec::new();
    for model in Model::PRESETS {
        let scene = Scene {
            params,
            model,
            geometry: Geometry::ObliquePlane,
            z0: params.lever,
        };
        let (s, _) = simulate(&scene, &start, &opts, &mut ())?;
        println!("{model}: {:?}", s.status);
        let p = &s.points;
        if let (Some(l), Some(u)) = (p.L, p.U) {
            println!("  L contact start  t = {:8.4} ns", l.t * 1e9);
            println!(
                "  U max overlap    t = {:8.4} ns, h = {:.4} nm, F_N = {:.4} µN",
                u.t * 1e9,
                u.h * 1e9,
                u.f_n * 1e6
            );
        }
        if let Some(a) = p.A {
            println!(
                "  A contact end    t = {:8.4} ns, F_N = {:.4} nN, δ = {:.4} nm",
                a.t * 1e9,
                a.f_n * 1e9,
                a.delta_t * 1e9
            );
        }
        if let Some(b) = s.rebound {
            println!(
                "  rebound: v_N = {:.5} m/s (e_N = {:.5}), v_T = {:.5} m/s, ω = {:.4e} rad/s",
                b.v_n, b.e_n, b.v_t, b.omega
            );
        }
        let en = &s.energy;
        println!(
            "  energy [fJ]: initial {:.4}, final {:.4}, hysteresis {:.4}, friction {:.4}, balance error {:.2e}",
            en.initial * 1e15,
            en.final_ * 1e15,
            en.adhesion_hysteresis * 1e15,
            en.friction * 1e15,
            en.balance_error * 1e15
        );
        // What goes in comes out, is dissipated by the hysteresis, or by friction.
        assert!(en.balance_error.abs() < 1e-6 * en.initial, "energy balance");
        // AD1 and AD2 dissipate W per contact in the normal loop; AnD none.
        let w = if model == Model::AND { 0.0 } else { params.w };
        assert!(
            (en.adhesion_hysteresis - w).abs() < 1e-6 * params.w,
            "{model}: hysteresis"
        );
        // The same run again, recorded for the figures.
        runs.push(record(&scene, &start, &opts, &model.to_string())?);
    }
    let svg = std::env::temp_dir().join("adhfit_simulate_scene.svg");
    impact_figures(&runs, "silica sphere on silica, 45°, 1 m/s", &svg)?;
    println!("figures: {}", svg.display());
    Ok(())
}
