//! The time history of an impact kept in memory for figures: time, overlap, forces,
//! tangential displacement and the friction limit at every accepted step and event, and at
//! evenly spaced times while the particle is inside the attraction range (so curves are smooth
//! whatever step the error control takes).

use crate::error::Result;
use crate::impact::event::EventKind;
use crate::impact::method::Method;
use crate::impact::scene::{Scene, Start};
use crate::impact::simulate::simulate;
use crate::impact::state::{Mode, H};
use crate::impact::summary::Points;
use crate::impact::{Observer, Options, Sample};
use crate::real::Real;

/// One impact's history, SI units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    /// Model name (AnD, AD1, AD2, ...).
    pub model: String,
    /// Time [s].
    pub t: Vec<f64>,
    /// Overlap h [m].
    pub h: Vec<f64>,
    /// Normal force F_N [N] (positive repulsive).
    pub f_n: Vec<f64>,
    /// Tangential force F_T [N] on the particle along +x.
    pub f_t: Vec<f64>,
    /// Total tangential displacement δ of the contact point [m] (0 outside contact).
    pub delta: Vec<f64>,
    /// Friction limit F_T,crit = µ max(F_eff, 0) [N] (0 outside contact).
    pub f_crit: Vec<f64>,
    /// Whether the particle is in contact (h > 0 branch with a tangential mode).
    pub contact: Vec<bool>,
    /// Whether the particle is inside the attraction range (h > −a_F0).
    pub in_range: Vec<bool>,
    /// The characteristic points of this run that exist (L, U, B, F, C, G, A, D; docs/model.md
    /// §6), from its summary, in that order; the figures mark them.
    pub points: Vec<Mark>,
}

/// A characteristic point of a recorded run: its letter and time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mark {
    /// The letter (L, U, B, F, C, G, A, D).
    pub label: &'static str,
    /// Time [s].
    pub t: f64,
}

/// The points of `p` that exist, as marks in the order L, U, B, F, C, G, A, D.
pub(super) fn marks(p: &Points) -> Vec<Mark> {
    [
        ("L", p.L.map(|x| x.t)),
        ("U", p.U.map(|x| x.t)),
        ("B", p.B.map(|x| x.t)),
        ("F", p.F.map(|x| x.t)),
        ("C", p.C.map(|x| x.t)),
        ("G", p.G.map(|x| x.t)),
        ("A", p.A.map(|x| x.t)),
        ("D", p.D.map(|x| x.t)),
    ]
    .into_iter()
    .filter_map(|(label, t)| Some(Mark { label, t: t? }))
    .collect()
}

/// Observer that fills a [`Recording`]; asks for a sample every `spacing` seconds while the
/// particle is inside the attraction range (none for a zero spacing, e.g. with Verlet, whose
/// fixed steps are fine already and must not be cut).
#[derive(Clone, Debug)]
pub struct Recorder {
    /// The history so far.
    pub run: Recording,
    spacing: f64,
    next: f64,
    a_f0: f64,
}

impl Recorder {
    /// A recorder for `model`, sampling every `spacing` [s] inside the range edge −`a_f0` [m].
    pub fn new(model: &str, spacing: f64, a_f0: f64) -> Self {
        Recorder {
            run: Recording {
                model: model.to_string(),
                ..Recording::default()
            },
            spacing,
            next: f64::NAN,
            a_f0,
        }
    }

    /// The sample spacing [s] for figures of an impact of `scene` from `start`: 1/500 of the
    /// Hertz contact time with dopri5; 0 (none) with Verlet.
    pub fn spacing(scene: &Scene<f64>, start: &Start<f64>, opts: &Options) -> Result<f64> {
        Ok(match opts.method {
            Method::Dopri5 { .. } => scene.contact_time_scale(start)? / 500.0,
            Method::Verlet { .. } => 0.0,
        })
    }

    fn push<T: Real>(&mut self, s: &Sample<'_, T>) {
        let t = s.t.re();
        let r = &mut self.run;
        let h = s.y[H].re();
        r.t.push(t);
        r.h.push(h);
        r.f_n.push(s.forces.f_n.re());
        r.f_t.push(s.forces.f_t.re());
        r.delta.push(s.delta().re());
        r.f_crit.push(s.forces.f_crit.re());
        r.contact.push(s.mode.stick.is_some());
        let inside = h > -self.a_f0;
        r.in_range.push(inside);
        if self.spacing > 0.0 {
            self.next = if inside {
                // The next grid time strictly after t: a step clipped to a grid time lands
                // on it only to rounding, so t within 1e-6 spacings of it counts as on it.
                let k = (t / self.spacing + 1e-6).floor() + 1.0;
                k * self.spacing
            } else {
                f64::NAN
            };
        }
    }
}

impl<T: Real> Observer<T> for Recorder {
    fn sample(&mut self, s: &Sample<'_, T>) {
        self.push(s);
    }
    fn event(&mut self, _kind: EventKind, s: &Sample<'_, T>, _next: &Mode<T>) {
        self.push(s);
    }
    fn next_output(&self) -> Option<f64> {
        self.next.is_finite().then_some(self.next)
    }
}

/// Simulates one impact of `model` (its name in the figures) and records it, with the
/// characteristic points of this same run. A run of its own: the sample times it asks for
/// change the steps, so a summary or a trace must come from a plain run.
pub fn record(
    scene: &Scene<f64>,
    start: &Start<f64>,
    opts: &Options,
    model: &str,
) -> Result<Recording> {
    let spacing = Recorder::spacing(scene, start, opts)?;
    let mut rec = Recorder::new(model, spacing, scene.params.a_f0);
    let (summary, _) = simulate(scene, start, opts, &mut rec)?;
    rec.run.points = marks(&summary.points);
    Ok(rec.run)
}
