//! The summary of one impact: characteristic points, stick/slip transitions, rebound, energy
//! and effort (the `--summary` JSON of `adhfit simulate`). SI units throughout.

use crate::contact::approach_potential;
use crate::impact::event::EventKind;
use crate::impact::scene::{Scene, Start};
use crate::impact::state::{Mode, Stick, Vector, H, OM, VN, VX, WN, WT};
use crate::impact::{Observer, Outcome, Sample, Status};
use crate::real::{abs_re, Real};
use serde::Serialize;

/// A point with time, overlap and normal force (L, U).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PointHF {
    /// Time [s].
    pub t: f64,
    /// Overlap h [m].
    pub h: f64,
    /// Normal force F_N [N] (positive repulsive).
    pub f_n: f64,
}

/// The maximum tangential force (B).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PointB {
    /// Time [s].
    pub t: f64,
    /// Tangential force F_T [N] (signed, on the particle along +x).
    pub f_t: f64,
}

/// A time only (F, D).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PointT {
    /// Time [s].
    pub t: f64,
}

/// A stick → slip transition (C).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PointC {
    /// Time [s].
    pub t: f64,
    /// Tangential force F_T [N].
    pub f_t: f64,
    /// Normal force F_N [N].
    pub f_n: f64,
}

/// The friction limit reaches 0 (G, AD2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PointG {
    /// Time [s].
    pub t: f64,
    /// Overlap h [m].
    pub h: f64,
}

/// Contact end (A or Lr).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PointA {
    /// Time [s].
    pub t: f64,
    /// Normal force F_N [N] there (minus the pull-off force).
    pub f_n: f64,
    /// Total tangential displacement δ of the contact point at contact end [m].
    pub delta_t: f64,
}

/// The characteristic points (docs/model.md §6); `null` where not reached.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct Points {
    /// L: contact start (first contact).
    pub L: Option<PointHF>,
    /// U: maximum overlap (first contact).
    pub U: Option<PointHF>,
    /// B: maximum |F_T|.
    pub B: Option<PointB>,
    /// F: first zero crossing of F_T after B.
    pub F: Option<PointT>,
    /// C: first stick → slip transition after F.
    pub C: Option<PointC>,
    /// G: the friction limit reaches 0 (AD2).
    pub G: Option<PointG>,
    /// A: contact end (last contact).
    pub A: Option<PointA>,
    /// D: end of the interaction.
    pub D: Option<PointT>,
}

/// A change of tangential mode. The first entry of a contact is the mode it starts in.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Transition {
    /// Time [s].
    pub t: f64,
    /// `stick` or `slip`.
    pub to: &'static str,
}

/// Rebound velocities at the range edge.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rebound {
    /// Normal rebound velocity [m/s], positive away from the plane.
    pub v_n: f64,
    /// Tangential velocity [m/s].
    pub v_t: f64,
    /// Angular velocity [rad/s].
    pub omega: f64,
    /// Normal coefficient of restitution v_n / v_N0 [-].
    pub e_n: f64,
}

/// Energy bookkeeping [J] (docs/model.md §6.2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Energy {
    /// Kinetic energy at the start plus the approach potential there (0 at the range edge).
    pub initial: f64,
    /// Kinetic energy at the end plus the potential there along the way out (0 for a rebound).
    #[serde(rename = "final")]
    pub final_: f64,
    /// Energy lost to adhesion hysteresis: normal loop work.
    pub adhesion_hysteresis: f64,
    /// Energy lost to friction, −∫ F_T v_c dt.
    pub friction: f64,
    /// initial − final − adhesion_hysteresis − friction.
    pub balance_error: f64,
}

/// The work of the run: steps, force evaluations and wall time (JSON key `effort`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct WorkReport {
    /// Accepted steps.
    pub steps: u64,
    /// Force evaluations (including event location).
    pub force_evaluations: u64,
    /// Wall time [s].
    pub wall_time_s: f64,
}

/// Summary of one impact.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Model name (AnD, AD1, AD2, ...).
    pub model: String,
    /// `rebound` or `stuck`.
    pub status: Status,
    /// Characteristic points.
    pub points: Points,
    /// Stick/slip transitions in time order.
    pub transitions: Vec<Transition>,
    /// Rebound velocities, `null` for a stuck particle.
    pub rebound: Option<Rebound>,
    /// Energy bookkeeping.
    pub energy: Energy,
    /// Effort.
    pub effort: WorkReport,
}

/// Observer that collects what a [`Summary`] needs from the events and steps.
#[derive(Clone, Debug, Default)]
pub struct SummaryRecorder {
    points: Points,
    transitions: Vec<Transition>,
    zero_crossings: Vec<f64>,
    slips: Vec<PointC>,
}

impl<T: Real> Observer<T> for SummaryRecorder {
    fn sample(&mut self, s: &Sample<'_, T>) {
        self.track_peak(s);
    }

    fn event(&mut self, kind: EventKind, s: &Sample<'_, T>, next: &Mode<T>) {
        self.track_peak(s);
        let t = s.t.re();
        let hf = PointHF {
            t,
            h: s.y[H].re(),
            f_n: s.forces.f_n.re(),
        };
        match kind {
            EventKind::ContactStart => {
                if self.points.L.is_none() {
                    self.points.L = Some(hf);
                }
                if let Some(st) = next.stick {
                    self.transitions.push(Transition {
                        t,
                        to: stick_name(st),
                    });
                }
            }
            EventKind::MaxOverlap if self.points.U.is_none() => self.points.U = Some(hf),
            EventKind::ContactEnd => {
                self.points.A = Some(PointA {
                    t,
                    f_n: hf.f_n,
                    delta_t: s.delta().re(),
                })
            }
            EventKind::RangeExit => self.points.D = Some(PointT { t }),
            EventKind::StickToSlip => {
                self.transitions.push(Transition { t, to: "slip" });
                self.slips.push(PointC {
                    t,
                    f_t: s.forces.f_t.re(),
                    f_n: hf.f_n,
                });
            }
            EventKind::SlipToStick => self.transitions.push(Transition { t, to: "stick" }),
            EventKind::FrictionVanishes if self.points.G.is_none() => {
                self.points.G = Some(PointG { t, h: hf.h })
            }
            EventKind::FrictionRestored => {
                if let Some(st) = next.stick {
                    self.transitions.push(Transition {
                        t,
                        to: stick_name(st),
                    });
                }
            }
            EventKind::TangentialZero => self.zero_crossings.push(t),
            _ => {}
        }
    }
}

fn stick_name(s: Stick) -> &'static str {
    match s {
        Stick::Stick => "stick",
        _ => "slip",
    }
}

impl SummaryRecorder {
    fn track_peak<T: Real>(&mut self, s: &Sample<'_, T>) {
        let f_t = s.forces.f_t.re();
        if f_t != 0.0 && self.points.B.is_none_or(|b| abs_re(f_t) > b.f_t.abs()) {
            self.points.B = Some(PointB { t: s.t.re(), f_t });
        }
    }

    /// Builds the summary from the run's outcome.
    pub fn finish<T: Real>(
        mut self,
        scene: &Scene<T>,
        start: &Start<T>,
        y0: &Vector<T>,
        out: &Outcome<T>,
        wall_time_s: f64,
    ) -> Summary {
        let p = scene.params.re();
        let t_b = self.points.B.map(|b| b.t);
        if let Some(tb) = t_b {
            self.points.F = self
                .zero_crossings
                .iter()
                .find(|&&t| t > tb)
                .map(|&t| PointT { t });
        }
        if let Some(tf) = self.points.F.map(|f| f.t) {
            self.points.C = self.slips.iter().find(|c| c.t > tf).copied();
        }
        let h0 = (-start.gap.re()).max(-p.a_f0);
        let u0 = approach_potential(p.f_l, p.a_f0, h0);
        let ke0 = scene.kinetic_energy(y0).re();
        let y = &out.y;
        let ke1 = scene.kinetic_energy(y).re();
        let u1 = out.potential.re();
        let initial = ke0 + u0;
        let final_ = ke1 + u1;
        let adhesion_hysteresis = u0 - u1 - y[WN].re();
        let friction = -y[WT].re();
        let rebound = (out.status == Status::Rebound).then(|| {
            let v_n0 = start.v_n.re();
            Rebound {
                v_n: -y[VN].re(),
                v_t: y[VX].re(),
                omega: y[OM].re(),
                e_n: -y[VN].re() / v_n0,
            }
        });
        Summary {
            model: scene.model.to_string(),
            status: out.status,
            points: self.points,
            transitions: self.transitions,
            rebound,
            energy: Energy {
                initial,
                final_,
                adhesion_hysteresis,
                friction,
                balance_error: initial - final_ - adhesion_hysteresis - friction,
            },
            effort: WorkReport {
                steps: out.effort.steps,
                force_evaluations: out.effort.force_evaluations,
                wall_time_s,
            },
        }
    }
}
