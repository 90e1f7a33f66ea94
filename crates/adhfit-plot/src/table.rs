//! Readable tables of results for the terminal.

use adhfit_afm::io::Scenario;
use adhfit_core::impact::{Options, Start, Status, Summary};
use std::fmt::Write;

/// A table of the characteristic points and rebound figures, one column per summary, in
/// engineering units (ns, nm, µN, fJ) with SI in the JSON output.
pub fn simulation_table(
    title: &str,
    opts: &Options,
    start: &Start<f64>,
    runs: &[Summary],
    scenario: &Scenario,
) -> String {
    let mut s = String::new();
    let f_l = scenario.contact.adhesion_force_n;
    // A normal-only scene simulates v_N0 alone: the header shows only what was simulated.
    let velocities = if scenario.normal_only() {
        format!("v_N0 = {} m/s (normal motion only)", start.v_n)
    } else {
        format!(
            "v_N0 = {} m/s, v_T0 = {} m/s, omega0 = {} rad/s",
            start.v_n, start.v_t, start.omega
        )
    };
    let _ = writeln!(
        s,
        "{title}: {velocities}; {} {:e}",
        opts.method.name(),
        opts.method.setting()
    );
    let mut row = |label: &str, f: &dyn Fn(&Summary) -> Option<String>| {
        let _ = write!(s, "{label:<28}");
        for r in runs {
            let _ = write!(s, "{:>14}", f(r).unwrap_or_else(|| "-".into()));
        }
        let _ = writeln!(s);
    };
    let g = |x: f64| format!("{x:.5}");
    let ns = |t: f64| g(t * 1e9);
    row("model", &|r| Some(r.model.clone()));
    row("status", &|r| {
        Some(
            match r.status {
                Status::Rebound => "rebound",
                Status::Stuck => "stuck",
            }
            .into(),
        )
    });
    row("L contact start t [ns]", &|r| r.points.L.map(|p| ns(p.t)));
    row("U max overlap t [ns]", &|r| r.points.U.map(|p| ns(p.t)));
    row("  h_U [nm]", &|r| r.points.U.map(|p| g(p.h * 1e9)));
    row("  F_U [uN]", &|r| r.points.U.map(|p| g(p.f_n * 1e6)));
    if f_l > 0.0 {
        row("  F_U / F_L", &|r| {
            r.points.U.map(|p| format!("{:.2}", p.f_n / f_l))
        });
    }
    row("B max |F_T| t [ns]", &|r| r.points.B.map(|p| ns(p.t)));
    row("  F_T,B [uN]", &|r| r.points.B.map(|p| g(p.f_t * 1e6)));
    row("F F_T = 0 t [ns]", &|r| r.points.F.map(|p| ns(p.t)));
    row("C stick->slip t [ns]", &|r| r.points.C.map(|p| ns(p.t)));
    row("G limit = 0 t [ns]", &|r| r.points.G.map(|p| ns(p.t)));
    row("  h_G [nm]", &|r| r.points.G.map(|p| g(p.h * 1e9)));
    row("A contact end t [ns]", &|r| r.points.A.map(|p| ns(p.t)));
    row("  pull-off F_A [uN]", &|r| {
        r.points.A.map(|p| g(-p.f_n * 1e6))
    });
    if f_l > 0.0 {
        row("  F_A / F_L", &|r| {
            r.points.A.map(|p| format!("{:.2}", -p.f_n / f_l))
        });
    }
    row("  delta_A [nm]", &|r| {
        r.points.A.map(|p| g(p.delta_t * 1e9))
    });
    row("D interaction end t [ns]", &|r| r.points.D.map(|p| ns(p.t)));
    row("transitions", &|r| {
        Some(
            r.transitions
                .iter()
                .map(|t| if t.to == "stick" { "st" } else { "sl" })
                .collect::<Vec<_>>()
                .join(">"),
        )
    });
    row("e_N", &|r| r.rebound.map(|b| format!("{:.6}", b.e_n)));
    row("v_n out [m/s]", &|r| {
        r.rebound.map(|b| format!("{:.6}", b.v_n))
    });
    row("v_t out [m/s]", &|r| {
        r.rebound.map(|b| format!("{:.6}", b.v_t))
    });
    row("omega out [rad/s]", &|r| {
        r.rebound.map(|b| format!("{:.5e}", b.omega))
    });
    row("hysteresis loss [fJ]", &|r| {
        Some(format!("{:.6}", r.energy.adhesion_hysteresis * 1e15))
    });
    row("friction loss [fJ]", &|r| {
        Some(format!("{:.6}", r.energy.friction * 1e15))
    });
    row("balance error / initial", &|r| {
        Some(format!(
            "{:.1e}",
            r.energy.balance_error / r.energy.initial.abs().max(f64::MIN_POSITIVE)
        ))
    });
    row("steps", &|r| Some(r.effort.steps.to_string()));
    row("force evaluations", &|r| {
        Some(r.effort.force_evaluations.to_string())
    });
    s
}
