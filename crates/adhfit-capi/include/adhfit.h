/* adhfit's contact law for DEM engines: the C ABI of crates/adhfit-capi.
 * Generated from the Rust source by cbindgen (crates/adhfit-capi/tests/header.rs); do not edit.
 * SPDX-License-Identifier: MIT OR Apache-2.0 */

#ifndef ADHFIT_H
#define ADHFIT_H

#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

// The version of this ABI: raised on any change of a struct or a signature.
#define ADHFIT_ABI_VERSION 1

// Success.
#define ADHFIT_OK 0

// A pointer argument was null.
#define ADHFIT_ERR_NULL 1

// A parameter is out of its range (see [`adhfit_params_check`]).
#define ADHFIT_ERR_PARAMS 2

// The model code is not one of `ADHFIT_MODEL_*`.
#define ADHFIT_ERR_MODEL 3

// The state is not one the law wrote (unknown branch code, non-finite value).
#define ADHFIT_ERR_STATE 4

// The input is not finite, dt ≤ 0, or the normal is not a unit vector.
#define ADHFIT_ERR_INPUT 5

// The library panicked (a bug): caught at the boundary.
#define ADHFIT_ERR_PANIC 6

// The paper's AnD model: adhesive, non-dissipative; friction limit µ F_H.
#define ADHFIT_MODEL_AND 0

// The paper's AD1 model: adhesion hysteresis W per cycle; friction limit µ F_H.
#define ADHFIT_MODEL_AD1 1

// The paper's AD2 model: adhesion hysteresis; friction limit µ (F_H − F_d).
#define ADHFIT_MODEL_AD2 2

// Numbers in an [`AdhfitState`] (it is this many doubles, in this order).
#define ADHFIT_STATE_LEN 6

// The contact parameters of one pair, in SI units (adhfit's names).
typedef struct {
  // Effective radius R_eff = R_i R_j / (R_i + R_j) [m] (R for a sphere on a wall).
  double r_eff;
  // Effective mass m_eff = m_i m_j / (m_i + m_j) [kg] (m on a wall); read only for the
  // escape energy.
  double m_eff;
  // Effective modulus E* [Pa].
  double e_star;
  // Effective shear modulus G_eff of the tangential spring [Pa].
  double g_eff;
  // Friction coefficient µ [-].
  double mu;
  // Adhesion distance a_F0 [m]: the range of the attraction.
  double a_f0;
  // Adhesion force F_L [N] at h = 0.
  double f_l;
  // Hysteresis energy W [J] per AD cycle.
  double w;
  // `ADHFIT_MODEL_AND`, `ADHFIT_MODEL_AD1` or `ADHFIT_MODEL_AD2`.
  int32_t model;
  // Unused, 0 (keeps the size a multiple of 8 on every platform).
  int32_t reserved;
} AdhfitParams;

// One contact's history: the normal branch (0 approach, 1 loading, 2 unloading,
// 3 detachment) with its h_U [m] and F_d0 [N], and the tangential force on body i [N]. Six
// doubles: an engine stores them per contact and moves them with its atoms.
typedef struct {
  // Branch code (0–3).
  double branch;
  // Maximum overlap h_U of the cycle [m] (unloading; else 0).
  double h_u;
  // Hysteresis amplitude F_d0 [N] (unloading, detachment; else 0).
  double f_d0;
  // Tangential force F_T on body i [N].
  double f_t[3];
} AdhfitState;

// What the engine knows of one contact at a force evaluation.
typedef struct {
  // Overlap h [m] (< 0: a gap).
  double h;
  // Relative velocity of the contact points, i with respect to j [m/s]
  // ([`adhfit_contact_point_velocity`]); the half-step velocity of velocity Verlet.
  double velocity[3];
  // Unit normal from body j to body i [-].
  double normal[3];
  // Time step [s] (> 0).
  double dt;
  // Torque arm (radius) of body i [m].
  double arm_i;
  // Torque arm of body j [m] (0 for a wall).
  double arm_j;
} AdhfitInput;

// What one step of a contact gives back.
typedef struct {
  // Total force on body i [N] (on body j: its negative).
  double force[3];
  // Normal force [N], positive repulsive.
  double f_n;
  // Tangential force on body i [N].
  double f_t[3];
  // Torque on body i [N m].
  double torque_i[3];
  // Torque on body j [N m].
  double torque_j[3];
  // Energy dissipated by the adhesion hysteresis in this step [J].
  double hysteresis_loss;
  // Energy taken by the tangential force in this step [J].
  double friction_loss;
  // ½ m_eff ḣ² plus the potential of the way out [J]: < 0 the pair is stuck.
  double escape_energy;
  // 1 if the tangential spring slipped in this step.
  int32_t slipped;
  // 1 if the pair is in contact (h ≥ 0 on the loading or unloading branch).
  int32_t in_contact;
} AdhfitOutput;

#ifdef __cplusplus
extern "C" {
#endif // __cplusplus

// The library's version (the crate version), a static NUL-terminated string.
const char *adhfit_version(void);

// [`ADHFIT_ABI_VERSION`] of the library, to compare with the header's at load time.
uint32_t adhfit_abi_version(void);

// A static NUL-terminated description of an error code.
const char *adhfit_error_message(int32_t code);

// Checks a parameter set: `ADHFIT_OK`, `ADHFIT_ERR_PARAMS`, `ADHFIT_ERR_MODEL` or
// `ADHFIT_ERR_NULL`.
//
// # Safety
// `params` is null or points to a valid [`AdhfitParams`].
int32_t adhfit_params_check(const AdhfitParams *params);

// Sets `state` to a fresh contact (approach, no tangential force).
//
// # Safety
// `state` is null or points to writable memory for an [`AdhfitState`].
int32_t adhfit_state_init(AdhfitState *state);

// One step of one contact: reads `state`, writes the new history into `state` and the
// forces into `out`. On an error code neither is changed.
//
// # Safety
// Each pointer is null or valid (`params`, `input` for reading; `state` for reading and
// writing; `out` for writing).
int32_t adhfit_contact_step(const AdhfitParams *params,
                            AdhfitState *state,
                            const AdhfitInput *input,
                            AdhfitOutput *out);

// The relative velocity of the contact points [m/s] of body i (centre velocity `v_i`, spin
// `w_i`, arm `arm_i`) with respect to body j, for the unit normal `n` from j to i, into `out`.
//
// # Safety
// Each pointer is null or points to 3 doubles (`out` writable).
int32_t adhfit_contact_point_velocity(const double (*v_i)[3],
                                      const double (*v_j)[3],
                                      const double (*w_i)[3],
                                      const double (*w_j)[3],
                                      double arm_i,
                                      double arm_j,
                                      const double (*n)[3],
                                      double (*out)[3]);

#ifdef __cplusplus
}  // extern "C"
#endif  // __cplusplus

#endif  /* ADHFIT_H */
