//! What an event does to the motion: [`snap`] puts the event variable exactly on its value,
//! [`transition`] applies the law change (contact start and end, the unloading branch and the
//! stuck verdict at a maximum overlap, stick/slip changes) and says whether the run goes on,
//! and [`decide_stick`] chooses the tangential mode a contact starts in.

use crate::contact::{outgoing_potential, Branch};
use crate::impact::dynamics::Forces;
use crate::impact::event::EventKind;
use crate::impact::options::Options;
use crate::impact::outcome::Status;
use crate::impact::scene::Scene;
use crate::impact::state::{Mode, Stick, Vector, DEL, FT, H, OM, TH, VN, VX, X};
use crate::real::{sign_re, Real};

/// Where the run goes after an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Flow {
    /// The motion goes on in the new mode.
    Continue,
    /// The run ends with this status.
    Finish(Status),
}

/// Puts the event variable exactly on its value (h = 0, ḣ = 0, h = h_U, h = −a_F0): it holds
/// identically in the parameters, so its derivative parts vanish too.
pub(super) fn snap<T: Real>(kind: EventKind, scene: &Scene<T>, mode: &Mode<T>, y: &mut Vector<T>) {
    match kind {
        EventKind::ContactStart | EventKind::ContactEnd => y[H] = T::zero(),
        EventKind::RangeExit => y[H] = -scene.params.a_f0,
        EventKind::MaxOverlap => y[VN] = T::zero(),
        EventKind::Reload => {
            if let Branch::Unloading { h_u, .. } = mode.branch {
                y[H] = h_u;
            }
        }
        _ => {}
    }
}

/// Applies the law change of event `kind` to the mode (and the tangential state), given the
/// forces `f` just before it; says whether the run goes on or ends (a stuck verdict, a rebound
/// decided with `stop_at_verdict`, the range left).
pub(super) fn transition<T: Real>(
    kind: EventKind,
    scene: &Scene<T>,
    mode: &mut Mode<T>,
    y: &mut Vector<T>,
    f: &Forces<T>,
    opts: &Options,
) -> Flow {
    let p = &scene.params;
    match kind {
        EventKind::ContactStart => {
            mode.branch = Branch::Loading;
            mode.contacts += 1;
            if scene.tangential() {
                mode.x_l = y[X];
                mode.th_l = y[TH];
                y[FT] = T::zero();
                y[DEL] = T::zero();
                mode.stick = Some(decide_stick(scene, mode, y));
            }
        }
        EventKind::MaxOverlap => {
            let h_u = y[H];
            mode.branch = Branch::unloading(scene.model.normal, p, h_u);
            let f_d0 = mode.branch.f_d0();
            // Normal motion is autonomous: at rest at h_U, the particle leaves the range iff the
            // outgoing potential there is positive.
            let u_top = outgoing_potential(p, h_u, f_d0, h_u).re();
            if u_top <= 0.0 {
                // Trapped in contact: the unloading curve from rest at h_U does not reach h = 0.
                let trapped = u_top < outgoing_potential(p, h_u, f_d0, T::zero()).re();
                if !opts.follow_stuck || opts.stop_at_verdict || trapped {
                    return Flow::Finish(Status::Stuck);
                }
            }
            if opts.stop_at_verdict {
                return Flow::Finish(Status::Rebound);
            }
        }
        EventKind::Reload => mode.branch = Branch::Loading,
        EventKind::ContactEnd => {
            mode.branch = mode.branch.detached();
            mode.stick = None;
            y[FT] = T::zero();
        }
        EventKind::RangeExit => return Flow::Finish(Status::Rebound),
        // |F_T| > F_T,crit ≥ 0 strictly past this event, so F_T has a sign.
        EventKind::StickToSlip => mode.stick = Some(Stick::Slip(sign_re(f.f_t))),
        EventKind::SlipToStick => {
            y[FT] = f.f_t;
            mode.stick = Some(Stick::Stick);
        }
        EventKind::FrictionVanishes => {
            y[FT] = T::zero();
            mode.stick = Some(Stick::Free);
        }
        EventKind::FrictionRestored => {
            y[FT] = T::zero();
            mode.stick = Some(decide_stick(scene, mode, y));
        }
        EventKind::TangentialPeak
        | EventKind::TangentialZero
        | EventKind::Start
        | EventKind::Stuck => {}
    }
    Flow::Continue
}

/// The tangential mode a contact starts in (or resumes in after the limit was 0), with
/// F_T = 0: stick if the limit is positive or the contact point does not move; otherwise slip
/// iff the stick trial k_T |v_c| grows faster than the limit dF_T,crit/dt (at h = 0 both
/// vanish like sqrt(h), and their ratio 8 G_eff |v_c| / (2 µ E* ḣ) decides).
pub(super) fn decide_stick<T: Real>(scene: &Scene<T>, mode: &Mode<T>, y: &Vector<T>) -> Stick {
    let p = &scene.params.re();
    let probe = Mode {
        stick: Some(Stick::Stick),
        ..mode.map(|v| v.re())
    };
    let yr = y.map(|v| v.re());
    let f = scene.re().forces(&probe, &yr);
    if f.f_crit > 0.0 {
        return Stick::Stick;
    }
    let v_c = yr[VX] - yr[OM] * p.lever;
    if v_c == 0.0 {
        return Stick::Stick;
    }
    let (trial, limit) = if yr[H] <= 0.0 {
        (8.0 * p.g_eff * v_c.abs(), 2.0 * p.mu * p.e_star * yr[VN])
    } else {
        (f.k_t * v_c.abs(), p.mu * f.f_eff_slope * yr[VN])
    };
    if trial > limit {
        Stick::Slip(-v_c.signum())
    } else {
        Stick::Stick
    }
}
