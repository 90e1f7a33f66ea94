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
    let mut t = Table {
        s: header(title, opts, start, scenario),
        runs,
    };
    t.row("model", |r| Some(r.model.clone()));
    t.row("status", |r| {
        Some(
            match r.status {
                Status::Rebound => "rebound",
                Status::Stuck => "stuck",
            }
            .into(),
        )
    });
    t.points(scenario.contact.adhesion_force_n);
    t.outcome();
    t.s
}

/// The table's first line: the title, the start velocities (only what was simulated), the
/// method and its setting.
fn header(title: &str, opts: &Options, start: &Start<f64>, scenario: &Scenario) -> String {
    let mut s = String::new();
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
    s
}

/// `x` with five decimals.
fn g(x: f64) -> String {
    format!("{x:.5}")
}

/// A time [s] in ns with five decimals.
fn ns(t: f64) -> String {
    g(t * 1e9)
}

/// The table being written: a row is a label and a cell per run.
struct Table<'a> {
    /// The text so far.
    s: String,
    /// The runs, a column each.
    runs: &'a [Summary],
}

impl Table<'_> {
    /// A row: `label`, then `f` of each run (`-` where it has no value).
    fn row(&mut self, label: &str, f: impl Fn(&Summary) -> Option<String>) {
        let _ = write!(self.s, "{label:<28}");
        for r in self.runs {
            let _ = write!(self.s, "{:>14}", f(r).unwrap_or_else(|| "-".into()));
        }
        let _ = writeln!(self.s);
    }

    /// The rows of the characteristic points L, U, B, F, C, G, A, D; the loads as multiples
    /// of the adhesion force `f_l` too where it is positive.
    fn points(&mut self, f_l: f64) {
        self.row("L contact start t [ns]", |r| r.points.L.map(|p| ns(p.t)));
        self.row("U max overlap t [ns]", |r| r.points.U.map(|p| ns(p.t)));
        self.row("  h_U [nm]", |r| r.points.U.map(|p| g(p.h * 1e9)));
        self.row("  F_U [uN]", |r| r.points.U.map(|p| g(p.f_n * 1e6)));
        if f_l > 0.0 {
            self.row("  F_U / F_L", |r| {
                r.points.U.map(|p| format!("{:.2}", p.f_n / f_l))
            });
        }
        self.row("B max |F_T| t [ns]", |r| r.points.B.map(|p| ns(p.t)));
        self.row("  F_T,B [uN]", |r| r.points.B.map(|p| g(p.f_t * 1e6)));
        self.row("F F_T = 0 t [ns]", |r| r.points.F.map(|p| ns(p.t)));
        self.row("C stick->slip t [ns]", |r| r.points.C.map(|p| ns(p.t)));
        self.row("G limit = 0 t [ns]", |r| r.points.G.map(|p| ns(p.t)));
        self.row("  h_G [nm]", |r| r.points.G.map(|p| g(p.h * 1e9)));
        self.row("A contact end t [ns]", |r| r.points.A.map(|p| ns(p.t)));
        self.row("  pull-off F_A [uN]", |r| {
            r.points.A.map(|p| g(-p.f_n * 1e6))
        });
        if f_l > 0.0 {
            self.row("  F_A / F_L", |r| {
                r.points.A.map(|p| format!("{:.2}", -p.f_n / f_l))
            });
        }
        self.row("  delta_A [nm]", |r| r.points.A.map(|p| g(p.delta_t * 1e9)));
        self.row("D interaction end t [ns]", |r| r.points.D.map(|p| ns(p.t)));
    }

    /// The rows of the outcome: the stick/slip transitions, the rebound, the energy losses and
    /// balance, the integrator's effort.
    fn outcome(&mut self) {
        self.row("transitions", |r| {
            Some(
                r.transitions
                    .iter()
                    .map(|t| if t.to == "stick" { "st" } else { "sl" })
                    .collect::<Vec<_>>()
                    .join(">"),
            )
        });
        self.row("e_N", |r| r.rebound.map(|b| format!("{:.6}", b.e_n)));
        self.row("v_n out [m/s]", |r| {
            r.rebound.map(|b| format!("{:.6}", b.v_n))
        });
        self.row("v_t out [m/s]", |r| {
            r.rebound.map(|b| format!("{:.6}", b.v_t))
        });
        self.row("omega out [rad/s]", |r| {
            r.rebound.map(|b| format!("{:.5e}", b.omega))
        });
        self.row("hysteresis loss [fJ]", |r| {
            Some(format!("{:.6}", r.energy.adhesion_hysteresis * 1e15))
        });
        self.row("friction loss [fJ]", |r| {
            Some(format!("{:.6}", r.energy.friction * 1e15))
        });
        self.row("balance error / initial", |r| {
            Some(format!(
                "{:.1e}",
                r.energy.balance_error / r.energy.initial.abs().max(f64::MIN_POSITIVE)
            ))
        });
        self.row("steps", |r| Some(r.effort.steps.to_string()));
        self.row("force evaluations", |r| {
            Some(r.effort.force_evaluations.to_string())
        });
    }
}
