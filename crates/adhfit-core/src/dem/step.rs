//! One contact, one fixed step: [`contact_step`]. The branch transitions are taken when the
//! step crosses them (docs/model.md §4: contact start at h = 0, the maximum overlap when h turns,
//! reloading above h_U, contact end at h = 0, the cut-off at h = −a_F0); the tangential spring
//! is rotated into the current tangent plane, loaded incrementally with the mean stiffness of
//! the step (as the planar velocity-Verlet step does) and mapped back to the Coulomb limit.

use crate::contact::{
    coulomb, normal_force, return_map, tangential_stiffness, Branch, Model, Params, Tangent,
};
use crate::dem::state::ContactState;
use crate::dem::vec3::{add_scaled, cross, dot, scale, tangential, Vec3};
use crate::real::Real;

/// What the engine knows of one contact at the force evaluation of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactInput<T> {
    /// Overlap h [m]: R_i + R_j − |x_i − x_j| (R − distance for a wall); < 0 is a gap.
    pub h: T,
    /// Relative velocity [m/s] of the contact point of body i with respect to that of body j
    /// over the last step ([`contact_point_velocity`]): the normal part −v·n is ḣ, the rest the
    /// tangential slip velocity. With velocity Verlet as LAMMPS runs it, the velocities held at
    /// the force evaluation are the half-step ones, so v dt is the step's displacement.
    pub velocity: Vec3<T>,
    /// Unit contact normal from body j to body i [-] (the direction of a repulsive force on i).
    pub normal: Vec3<T>,
    /// The time step dt [s] (> 0).
    pub dt: T,
    /// Torque arm of body i [m]: its radius (the paper's lever R, docs/model.md §2).
    pub arm_i: T,
    /// Torque arm of body j [m] (0 for a wall).
    pub arm_j: T,
}

/// What one step of a contact gives back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactOutput<T> {
    /// Total contact force on body i [N] (the force on j is its negative).
    pub force: Vec3<T>,
    /// Normal force F_N [N] along the normal (positive repulsive).
    pub f_n: T,
    /// Tangential force F_T [N] on body i.
    pub f_t: Vec3<T>,
    /// Torque on body i [N m]: −R_i n × F_T.
    pub torque_i: Vec3<T>,
    /// Torque on body j [N m]: −R_j n × F_T.
    pub torque_j: Vec3<T>,
    /// The history after the step.
    pub state: ContactState<T>,
    /// Whether the tangential spring slipped in this step.
    pub slipped: bool,
    /// Energy dissipated by the adhesion hysteresis in this step [J]: the work of the AD
    /// law's hysteresis terms (eq. 8, and the extra attraction of eq. 9) over the step's normal
    /// displacement, by the trapezoidal rule; W per complete cycle.
    pub hysteresis_loss: T,
    /// Energy the tangential force took from the relative motion in this step [J]:
    /// −½ (F_T,old + F_T,new) · v_t dt (slip, and the work of the incremental spring of
    /// varying stiffness); summed over a contact, the friction work of docs/model.md §5.
    pub friction_loss: T,
    /// Normal kinetic energy ½ m_eff ḣ² plus the potential of the way out to the range edge
    /// on the current branch [J]: < 0 where the pair, left to itself, cannot separate (stuck).
    pub escape_energy: T,
}

/// The relative velocity of the contact point of body i with respect to body j [m/s]:
/// v_i − v_j − (R_i ω_i + R_j ω_j) × n, for centre velocities `v_*` [m/s], spins `w_*`
/// [rad/s], arms (radii) `arm_*` [m] and the unit normal `n` from j to i.
pub fn contact_point_velocity<T: Real>(
    v_i: &Vec3<T>,
    v_j: &Vec3<T>,
    w_i: &Vec3<T>,
    w_j: &Vec3<T>,
    arm_i: T,
    arm_j: T,
    n: &Vec3<T>,
) -> Vec3<T> {
    let w = add_scaled(&scale(w_i, arm_i), arm_j, w_j);
    let spin = cross(&w, n);
    [
        v_i[0] - v_j[0] - spin[0],
        v_i[1] - v_j[1] - spin[1],
        v_i[2] - v_j[2] - spin[2],
    ]
}

/// The branch after a step that ends at overlap `h` from `h_prev`, starting on `b`: contact
/// start (h ≥ 0 outside contact: a new cycle), the maximum overlap (h falls on loading: h_U is
/// the step's start), reloading (h above h_U), contact end (h < 0 in contact).
fn next_branch<T: Real>(p: &Params<T>, model: Model, b: Branch<T>, h: T, h_prev: T) -> Branch<T> {
    let (hr, prev) = (h.re(), h_prev.re());
    let b = match b {
        Branch::Approach | Branch::Detachment { .. } if hr >= 0.0 => return Branch::Loading,
        Branch::Loading if hr < prev && prev >= 0.0 => Branch::unloading(model.normal, p, h_prev),
        Branch::Unloading { h_u, .. } if hr > h_u.re() => return Branch::Loading,
        other => other,
    };
    if hr < 0.0 && b.in_contact() {
        b.detached()
    } else {
        b
    }
}

/// The AD law's hysteresis part of the normal force on branch `b` at h [N] (≤ 0): F_N minus
/// the same branch with F_d0 = 0.
fn hysteresis_force<T: Real>(p: &Params<T>, b: &Branch<T>, h: T) -> T {
    let elastic = match *b {
        Branch::Unloading { h_u, .. } => Branch::Unloading {
            h_u,
            f_d0: T::zero(),
        },
        Branch::Detachment { .. } => Branch::Detachment { f_d0: T::zero() },
        other => other,
    };
    normal_force(p, b, h) - normal_force(p, &elastic, h)
}

/// The potential of the way out to the range edge from branch `b` at h [J] (docs/model.md §4; see
/// [`crate::contact::outgoing_potential`]); on loading, as if it turned at h.
fn exit_potential<T: Real>(p: &Params<T>, model: Model, b: &Branch<T>, h: T) -> T {
    match *b {
        Branch::Approach => crate::contact::approach_potential(p.f_l, p.a_f0, h),
        Branch::Detachment { f_d0 } => crate::contact::approach_potential(p.f_l + f_d0, p.a_f0, h),
        Branch::Loading => {
            let f_d0 = Branch::unloading(model.normal, p, h).f_d0();
            crate::contact::outgoing_potential(p, h, f_d0, h)
        }
        Branch::Unloading { h_u, f_d0 } => crate::contact::outgoing_potential(p, h_u, f_d0, h),
    }
}

/// One step of one contact (docs/model.md §4–5) under `model`, with the pair's parameters `p`
/// (`r_eff`, `m_eff`, `e_star`, `g_eff`, `mu`, `a_f0`, `f_l`, `w` are read; `inertia`,
/// `lever` and `k_lat` are not: the engine moves the bodies, and the arms are in the input).
///
/// Beyond the range (h ≤ −a_F0) the state is fresh: the attraction is cut off there and a new
/// approach is a new cycle. The cut-off is an event a fixed step cannot stop at; the samples
/// of the steps that cross it carry the impulse of the part of the step inside the range (see
/// `beyond_range`), so e_N does not depend on where the crossing falls in a step. Out of
/// contact the tangential force is 0.
pub fn contact_step<T: Real>(
    p: &Params<T>,
    model: Model,
    s: &ContactState<T>,
    inp: &ContactInput<T>,
) -> ContactOutput<T> {
    let zero = T::zero();
    let n = &inp.normal;
    let v_n = -dot(&inp.velocity, n);
    let h = inp.h;
    let h_prev = h - v_n * inp.dt;
    let kinetic = p.m_eff * v_n * v_n * 0.5;
    let edge = -p.a_f0;
    if h.re() <= edge.re() {
        return beyond_range(p, s, inp, h_prev, kinetic);
    }
    let branch = next_branch(p, model, s.branch, h, h_prev);
    let mut f_n = normal_force(p, &branch, h);
    if h_prev.re() <= edge.re() {
        // Entering the range this step: the force acts from the crossing on, so the sample
        // carries the impulse of (t_n − t*) + dt/2 instead of a whole step.
        f_n *= (h - edge) / (h - h_prev) + 0.5;
    }
    let hysteresis_loss = (hysteresis_force(p, &branch, h) + hysteresis_force(p, &branch, h_prev))
        * 0.5
        * (h - h_prev);
    // Out of contact the stored force is 0, so a new contact's spring starts at zero.
    let (f_t, slipped, friction_loss) = if branch.in_contact() {
        tangential_step(p, model, &branch, &s.f_t, inp, h_prev)
    } else {
        ([zero; 3], false, zero)
    };
    let arm_torque = scale(&cross(n, &f_t), -T::one());
    ContactOutput {
        force: add_scaled(&f_t, f_n, n),
        f_n,
        f_t,
        torque_i: scale(&arm_torque, inp.arm_i),
        torque_j: scale(&arm_torque, inp.arm_j),
        state: ContactState { branch, f_t },
        slipped,
        hysteresis_loss,
        friction_loss,
        escape_energy: kinetic + exit_potential(p, model, &branch, h),
    }
}

/// A step that ends beyond the range (h ≤ −a_F0): the state is fresh and the force 0, except
/// on the step that leaves the range, whose sample corrects the impulse of the last one inside
/// (which acted for dt/2 past it) to end at the crossing t*: F_edge (φ − ½) with
/// φ = (t* − t_{n−1})/dt from the linear path, F_edge the force of the branch at the last
/// sample. With it the abrupt cut-off costs O(dt²) per crossing, not O(dt).
fn beyond_range<T: Real>(
    p: &Params<T>,
    s: &ContactState<T>,
    inp: &ContactInput<T>,
    h_prev: T,
    kinetic: T,
) -> ContactOutput<T> {
    let zero = T::zero();
    let edge = -p.a_f0;
    let (f_n, hysteresis_loss) = if h_prev.re() > edge.re() {
        let phi = (h_prev - edge) / (h_prev - inp.h);
        (
            normal_force(p, &s.branch, h_prev) * (phi - 0.5),
            hysteresis_force(p, &s.branch, h_prev) * (edge - h_prev),
        )
    } else {
        (zero, zero)
    };
    ContactOutput {
        force: scale(&inp.normal, f_n),
        f_n,
        f_t: [zero; 3],
        torque_i: [zero; 3],
        torque_j: [zero; 3],
        state: ContactState::fresh(),
        slipped: false,
        hysteresis_loss,
        friction_loss: zero,
        escape_energy: kinetic,
    }
}

/// The tangential spring over one step in contact: the stored force `f_old` rotated into the
/// current tangent plane (its magnitude kept), the increment −k̄_T v_t dt with the mean of
/// k_T at the step's ends, and the return map to F_T,crit; returns the force, whether it
/// slipped and the work taken from the relative motion.
fn tangential_step<T: Real>(
    p: &Params<T>,
    model: Model,
    branch: &Branch<T>,
    f_old: &Vec3<T>,
    inp: &ContactInput<T>,
    h_prev: T,
) -> (Vec3<T>, bool, T) {
    let n = &inp.normal;
    let mut f = tangential(f_old, n);
    let (m_old, m_new) = (f_old.magnitude(), f.magnitude());
    if m_new.re() > 0.0 {
        f = scale(&f, m_old / m_new);
    }
    let d = scale(&tangential(&inp.velocity, n), inp.dt);
    let k = (tangential_stiffness(p.g_eff, p.r_eff, h_prev)
        + tangential_stiffness(p.g_eff, p.r_eff, inp.h))
        * 0.5;
    let lim = coulomb(p, model.limit, branch, inp.h);
    let rm = return_map(f, k, d, lim.f_crit);
    // The work the relative motion does against the tangential force over the step
    // (trapezoidal): slip, and what the incremental spring of varying stiffness does not
    // store. Summed over a contact it is the planar scene's friction work.
    let mean = add_scaled(&f, T::one(), &rm.force);
    let loss = -dot(&mean, &d) * 0.5;
    (rm.force, rm.slipped, loss)
}
