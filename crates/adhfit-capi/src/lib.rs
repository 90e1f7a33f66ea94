//! # adhfit-capi
//!
//! A C ABI over adhfit's contact law for fixed-step integrators ([`adhfit_core::dem`]): the
//! LAMMPS plugin of `plugins/lammps/` calls it once per contact and step. The structs are
//! `#[repr(C)]` and of fixed size; the functions never unwind across the boundary (each body
//! runs under `catch_unwind`) and report failures as codes (`ADHFIT_OK` = 0, the others named
//! by [`adhfit_error_message`]). The header `include/adhfit.h` is generated from this file by
//! cbindgen (`tests/header.rs` fails when it is not current).
//!
//! Units are SI throughout, signs as in docs/model.md: h > 0 is an overlap, a positive normal force
//! is repulsive, the normal points from body j to body i and forces are those on body i.
//!
//! The crate links adhfit-core without its feature `dual`, so its whole tree is under
//! GPL-2-compatible licences (`tests/licences.rs`).
#![deny(clippy::float_cmp)]

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

use adhfit_core::contact::{Model, Params};
use adhfit_core::dem::{contact_point_velocity, contact_step, ContactInput, ContactState};

/// The version of this ABI: raised on any change of a struct or a signature.
pub const ADHFIT_ABI_VERSION: u32 = 1;

/// Success.
pub const ADHFIT_OK: i32 = 0;
/// A pointer argument was null.
pub const ADHFIT_ERR_NULL: i32 = 1;
/// A parameter is out of its range (see [`adhfit_params_check`]).
pub const ADHFIT_ERR_PARAMS: i32 = 2;
/// The model code is not one of `ADHFIT_MODEL_*`.
pub const ADHFIT_ERR_MODEL: i32 = 3;
/// The state is not one the law wrote (unknown branch code, non-finite value).
pub const ADHFIT_ERR_STATE: i32 = 4;
/// The input is not finite, dt ≤ 0, or the normal is not a unit vector.
pub const ADHFIT_ERR_INPUT: i32 = 5;
/// The library panicked (a bug): caught at the boundary.
pub const ADHFIT_ERR_PANIC: i32 = 6;

/// The paper's AnD model: adhesive, non-dissipative; friction limit µ F_H.
pub const ADHFIT_MODEL_AND: i32 = 0;
/// The paper's AD1 model: adhesion hysteresis W per cycle; friction limit µ F_H.
pub const ADHFIT_MODEL_AD1: i32 = 1;
/// The paper's AD2 model: adhesion hysteresis; friction limit µ (F_H − F_d).
pub const ADHFIT_MODEL_AD2: i32 = 2;

/// Numbers in an [`AdhfitState`] (it is this many doubles, in this order).
pub const ADHFIT_STATE_LEN: usize = 6;

/// The contact parameters of one pair, in SI units (adhfit's names).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdhfitParams {
    /// Effective radius R_eff = R_i R_j / (R_i + R_j) [m] (R for a sphere on a wall).
    pub r_eff: f64,
    /// Effective mass m_eff = m_i m_j / (m_i + m_j) [kg] (m on a wall); read only for the
    /// escape energy.
    pub m_eff: f64,
    /// Effective modulus E* [Pa].
    pub e_star: f64,
    /// Effective shear modulus G_eff of the tangential spring [Pa].
    pub g_eff: f64,
    /// Friction coefficient µ [-].
    pub mu: f64,
    /// Adhesion distance a_F0 [m]: the range of the attraction.
    pub a_f0: f64,
    /// Adhesion force F_L [N] at h = 0.
    pub f_l: f64,
    /// Hysteresis energy W [J] per AD cycle.
    pub w: f64,
    /// `ADHFIT_MODEL_AND`, `ADHFIT_MODEL_AD1` or `ADHFIT_MODEL_AD2`.
    pub model: i32,
    /// Unused, 0 (keeps the size a multiple of 8 on every platform).
    pub reserved: i32,
}

/// One contact's history: the normal branch (0 approach, 1 loading, 2 unloading,
/// 3 detachment) with its h_U [m] and F_d0 [N], and the tangential force on body i [N]. Six
/// doubles: an engine stores them per contact and moves them with its atoms.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdhfitState {
    /// Branch code (0–3).
    pub branch: f64,
    /// Maximum overlap h_U of the cycle [m] (unloading; else 0).
    pub h_u: f64,
    /// Hysteresis amplitude F_d0 [N] (unloading, detachment; else 0).
    pub f_d0: f64,
    /// Tangential force F_T on body i [N].
    pub f_t: [f64; 3],
}

/// What the engine knows of one contact at a force evaluation.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdhfitInput {
    /// Overlap h [m] (< 0: a gap).
    pub h: f64,
    /// Relative velocity of the contact points, i with respect to j [m/s]
    /// ([`adhfit_contact_point_velocity`]); the half-step velocity of velocity Verlet.
    pub velocity: [f64; 3],
    /// Unit normal from body j to body i [-].
    pub normal: [f64; 3],
    /// Time step [s] (> 0).
    pub dt: f64,
    /// Torque arm (radius) of body i [m].
    pub arm_i: f64,
    /// Torque arm of body j [m] (0 for a wall).
    pub arm_j: f64,
}

/// What one step of a contact gives back.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AdhfitOutput {
    /// Total force on body i [N] (on body j: its negative).
    pub force: [f64; 3],
    /// Normal force [N], positive repulsive.
    pub f_n: f64,
    /// Tangential force on body i [N].
    pub f_t: [f64; 3],
    /// Torque on body i [N m].
    pub torque_i: [f64; 3],
    /// Torque on body j [N m].
    pub torque_j: [f64; 3],
    /// Energy dissipated by the adhesion hysteresis in this step [J].
    pub hysteresis_loss: f64,
    /// Energy taken by the tangential force in this step [J].
    pub friction_loss: f64,
    /// ½ m_eff ḣ² plus the potential of the way out [J]: < 0 the pair is stuck.
    pub escape_energy: f64,
    /// 1 if the tangential spring slipped in this step.
    pub slipped: i32,
    /// 1 if the pair is in contact (h ≥ 0 on the loading or unloading branch).
    pub in_contact: i32,
}

/// Runs `f` so that no panic crosses the boundary.
fn guarded(f: impl FnOnce() -> i32) -> i32 {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(ADHFIT_ERR_PANIC)
}

/// The model of a code.
fn model_of(code: i32) -> Option<Model> {
    match code {
        ADHFIT_MODEL_AND => Some(Model::AND),
        ADHFIT_MODEL_AD1 => Some(Model::AD1),
        ADHFIT_MODEL_AD2 => Some(Model::AD2),
        _ => None,
    }
}

/// The core's parameters of a pair (the engine moves the bodies: inertia and lever are not
/// read by the law, and there is no lever in series).
fn params_of(p: &AdhfitParams) -> Result<(Params<f64>, Model), i32> {
    let model = model_of(p.model).ok_or(ADHFIT_ERR_MODEL)?;
    let q = Params {
        r_eff: p.r_eff,
        m_eff: p.m_eff,
        inertia: 1.0,
        lever: 1.0,
        e_star: p.e_star,
        g_eff: p.g_eff,
        mu: p.mu,
        a_f0: p.a_f0,
        f_l: p.f_l,
        w: p.w,
        k_lat: f64::INFINITY,
        w_adh: 0.0,
    };
    q.validate().map_err(|_| ADHFIT_ERR_PARAMS)?;
    Ok((q, model))
}

fn state_of(s: &AdhfitState) -> Option<ContactState<f64>> {
    ContactState::from_flat(&[s.branch, s.h_u, s.f_d0, s.f_t[0], s.f_t[1], s.f_t[2]])
}

fn flat_state(s: &ContactState<f64>) -> AdhfitState {
    let v = s.to_flat();
    AdhfitState {
        branch: v[0],
        h_u: v[1],
        f_d0: v[2],
        f_t: [v[3], v[4], v[5]],
    }
}

fn input_ok(i: &AdhfitInput) -> bool {
    let finite = [i.h, i.dt, i.arm_i, i.arm_j]
        .iter()
        .chain(&i.velocity)
        .chain(&i.normal)
        .all(|x| x.is_finite());
    let n2 = i.normal.iter().map(|x| x * x).sum::<f64>();
    finite && i.dt > 0.0 && i.arm_i >= 0.0 && i.arm_j >= 0.0 && (n2 - 1.0).abs() < 1e-6
}

/// The library's version (the crate version), a static NUL-terminated string.
#[no_mangle]
pub extern "C" fn adhfit_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// [`ADHFIT_ABI_VERSION`] of the library, to compare with the header's at load time.
#[no_mangle]
pub extern "C" fn adhfit_abi_version() -> u32 {
    ADHFIT_ABI_VERSION
}

/// A static NUL-terminated description of an error code.
#[no_mangle]
pub extern "C" fn adhfit_error_message(code: i32) -> *const c_char {
    let s: &'static str = match code {
        ADHFIT_OK => "ok\0",
        ADHFIT_ERR_NULL => "a pointer argument is null\0",
        ADHFIT_ERR_PARAMS => "a contact parameter is out of range: r_eff, m_eff, e_star, g_eff, a_f0 must be finite and > 0; mu, f_l, w finite and >= 0\0",
        ADHFIT_ERR_MODEL => "unknown model code (ADHFIT_MODEL_AND, _AD1 or _AD2)\0",
        ADHFIT_ERR_STATE => "the contact state is not one the law wrote (branch code 0-3, finite values)\0",
        ADHFIT_ERR_INPUT => "the input is not finite, dt <= 0, an arm < 0, or the normal is not a unit vector\0",
        ADHFIT_ERR_PANIC => "internal error in the adhfit library (caught panic)\0",
        _ => "unknown error code\0",
    };
    s.as_ptr().cast()
}

/// Checks a parameter set: `ADHFIT_OK`, `ADHFIT_ERR_PARAMS`, `ADHFIT_ERR_MODEL` or
/// `ADHFIT_ERR_NULL`.
///
/// # Safety
/// `params` is null or points to a valid [`AdhfitParams`].
#[no_mangle]
pub unsafe extern "C" fn adhfit_params_check(params: *const AdhfitParams) -> i32 {
    guarded(|| {
        // SAFETY: the caller passes null or a valid pointer.
        let Some(p) = (unsafe { params.as_ref() }) else {
            return ADHFIT_ERR_NULL;
        };
        match params_of(p) {
            Ok(_) => ADHFIT_OK,
            Err(code) => code,
        }
    })
}

/// Sets `state` to a fresh contact (approach, no tangential force).
///
/// # Safety
/// `state` is null or points to writable memory for an [`AdhfitState`].
#[no_mangle]
pub unsafe extern "C" fn adhfit_state_init(state: *mut AdhfitState) -> i32 {
    guarded(|| {
        // SAFETY: the caller passes null or a valid pointer.
        let Some(s) = (unsafe { state.as_mut() }) else {
            return ADHFIT_ERR_NULL;
        };
        *s = flat_state(&ContactState::fresh());
        ADHFIT_OK
    })
}

/// One step of one contact: reads `state`, writes the new history into `state` and the
/// forces into `out`. On an error code neither is changed.
///
/// # Safety
/// Each pointer is null or valid (`params`, `input` for reading; `state` for reading and
/// writing; `out` for writing).
#[no_mangle]
pub unsafe extern "C" fn adhfit_contact_step(
    params: *const AdhfitParams,
    state: *mut AdhfitState,
    input: *const AdhfitInput,
    out: *mut AdhfitOutput,
) -> i32 {
    guarded(|| {
        // SAFETY: the caller passes null or valid pointers.
        let (Some(p), Some(s), Some(i), Some(o)) = (unsafe {
            (
                params.as_ref(),
                state.as_mut(),
                input.as_ref(),
                out.as_mut(),
            )
        }) else {
            return ADHFIT_ERR_NULL;
        };
        let (q, model) = match params_of(p) {
            Ok(v) => v,
            Err(code) => return code,
        };
        let Some(cs) = state_of(s) else {
            return ADHFIT_ERR_STATE;
        };
        if !input_ok(i) {
            return ADHFIT_ERR_INPUT;
        }
        let r = contact_step(
            &q,
            model,
            &cs,
            &ContactInput {
                h: i.h,
                velocity: i.velocity,
                normal: i.normal,
                dt: i.dt,
                arm_i: i.arm_i,
                arm_j: i.arm_j,
            },
        );
        *s = flat_state(&r.state);
        *o = AdhfitOutput {
            force: r.force,
            f_n: r.f_n,
            f_t: r.f_t,
            torque_i: r.torque_i,
            torque_j: r.torque_j,
            hysteresis_loss: r.hysteresis_loss,
            friction_loss: r.friction_loss,
            escape_energy: r.escape_energy,
            slipped: i32::from(r.slipped),
            in_contact: i32::from(r.state.branch.in_contact()),
        };
        ADHFIT_OK
    })
}

/// The relative velocity of the contact points [m/s] of body i (centre velocity `v_i`, spin
/// `w_i`, arm `arm_i`) with respect to body j, for the unit normal `n` from j to i, into `out`.
///
/// # Safety
/// Each pointer is null or points to 3 doubles (`out` writable).
#[no_mangle]
pub unsafe extern "C" fn adhfit_contact_point_velocity(
    v_i: *const [f64; 3],
    v_j: *const [f64; 3],
    w_i: *const [f64; 3],
    w_j: *const [f64; 3],
    arm_i: f64,
    arm_j: f64,
    n: *const [f64; 3],
    out: *mut [f64; 3],
) -> i32 {
    guarded(|| {
        // SAFETY: the caller passes null or valid pointers.
        let (Some(vi), Some(vj), Some(wi), Some(wj), Some(n), Some(o)) = (unsafe {
            (
                v_i.as_ref(),
                v_j.as_ref(),
                w_i.as_ref(),
                w_j.as_ref(),
                n.as_ref(),
                out.as_mut(),
            )
        }) else {
            return ADHFIT_ERR_NULL;
        };
        *o = contact_point_velocity(vi, vj, wi, wj, arm_i, arm_j, n);
        ADHFIT_OK
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    fn reference() -> AdhfitParams {
        let p = Params::reference_case();
        AdhfitParams {
            r_eff: p.r_eff,
            m_eff: p.m_eff,
            e_star: p.e_star,
            g_eff: p.g_eff,
            mu: p.mu,
            a_f0: p.a_f0,
            f_l: p.f_l,
            w: p.w,
            model: ADHFIT_MODEL_AD1,
            reserved: 0,
        }
    }

    #[test]
    fn sizes_are_fixed() {
        assert_eq!(std::mem::size_of::<AdhfitParams>(), 72);
        assert_eq!(std::mem::size_of::<AdhfitState>(), 8 * ADHFIT_STATE_LEN);
        assert_eq!(std::mem::size_of::<AdhfitInput>(), 8 * 10);
        assert_eq!(std::mem::size_of::<AdhfitOutput>(), 8 * 16 + 8);
    }

    #[test]
    fn version_and_messages_are_c_strings() {
        // SAFETY: the functions return static NUL-terminated strings.
        let v = unsafe { CStr::from_ptr(adhfit_version()) };
        assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
        for code in 0..8 {
            // SAFETY: as above.
            let m = unsafe { CStr::from_ptr(adhfit_error_message(code)) };
            assert!(!m.to_bytes().is_empty());
        }
        assert_eq!(adhfit_abi_version(), ADHFIT_ABI_VERSION);
    }

    #[test]
    fn bad_arguments_are_codes_and_change_nothing() {
        let p = reference();
        let mut s = AdhfitState {
            branch: 0.0,
            h_u: 0.0,
            f_d0: 0.0,
            f_t: [0.0; 3],
        };
        let inp = AdhfitInput {
            h: 1e-9,
            velocity: [0.0, 0.0, -1.0],
            normal: [0.0, 0.0, 1.0],
            dt: 1e-11,
            arm_i: 0.6e-6,
            arm_j: 0.0,
        };
        let mut o = AdhfitOutput::default();
        // SAFETY (all calls below): pointers to locals or null.
        unsafe {
            assert_eq!(adhfit_params_check(&p), ADHFIT_OK);
            assert_eq!(adhfit_params_check(std::ptr::null()), ADHFIT_ERR_NULL);
            let bad = AdhfitParams { a_f0: -1.0, ..p };
            assert_eq!(adhfit_params_check(&bad), ADHFIT_ERR_PARAMS);
            let nan = AdhfitParams {
                e_star: f64::NAN,
                ..p
            };
            assert_eq!(
                adhfit_contact_step(&nan, &mut s, &inp, &mut o),
                ADHFIT_ERR_PARAMS
            );
            let m = AdhfitParams { model: 7, ..p };
            assert_eq!(adhfit_params_check(&m), ADHFIT_ERR_MODEL);
            let bad_in = AdhfitInput { dt: 0.0, ..inp };
            assert_eq!(
                adhfit_contact_step(&p, &mut s, &bad_in, &mut o),
                ADHFIT_ERR_INPUT
            );
            let bad_n = AdhfitInput {
                normal: [0.0, 0.0, 2.0],
                ..inp
            };
            assert_eq!(
                adhfit_contact_step(&p, &mut s, &bad_n, &mut o),
                ADHFIT_ERR_INPUT
            );
            let mut bs = AdhfitState { branch: 9.0, ..s };
            assert_eq!(
                adhfit_contact_step(&p, &mut bs, &inp, &mut o),
                ADHFIT_ERR_STATE
            );
            approx::assert_abs_diff_eq!(bs.branch, 9.0);
            assert_eq!(
                adhfit_contact_step(&p, std::ptr::null_mut(), &inp, &mut o),
                ADHFIT_ERR_NULL
            );
            assert_eq!(o, AdhfitOutput::default());
            // A good call: a fresh pair at 1 nm overlap moving in starts loading.
            assert_eq!(adhfit_contact_step(&p, &mut s, &inp, &mut o), ADHFIT_OK);
        }
        approx::assert_abs_diff_eq!(s.branch, 1.0);
        assert_eq!(o.in_contact, 1);
        let q = Params::reference_case();
        let f = adhfit_core::contact::hertz(q.e_star, q.r_eff, 1e-9) - q.f_l;
        approx::assert_relative_eq!(o.f_n, f, max_relative = 1e-15);
        approx::assert_relative_eq!(o.force[2], f, max_relative = 1e-15);
    }
}
