/* adhfit_lammps: fix adhfit/wall, adhfit's contact law between spheres and a plane
   (GPL-2.0-only, see adhfit_lammps.h).

   fix ID group adhfit/wall FACE POS E_star G_eff mu a_F0 F_L W model

   FACE is xlo, xhi, ylo, yhi, zlo or zhi: the plane x = POS (...) with the particles on its
   high side (lo) or its low side (hi). R_eff = R and m_eff = m of each sphere, the plane
   rigid and at rest (E_star is the pair's effective modulus). One contact per atom, kept in
   this fix's per-atom state (it moves with the atom and goes into restart files). */

#include "fix_adhfit_wall.h"

#include "atom.h"
#include "error.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixAdhfitWall::FixAdhfitWall(LAMMPS *lmp, int narg, char **arg) :
    FixAdhfitPerAtom(lmp, narg, arg, ADHFIT_STATE_LEN), axis(2), side(1.0), position(0.0)
{
  if (narg != 12)
    error->all(FLERR,
               "fix adhfit/wall: ID group adhfit/wall FACE POS E_star G_eff mu a_F0 F_L W model");
  const std::string face = arg[3];
  if (face.size() != 3 || (face[0] != 'x' && face[0] != 'y' && face[0] != 'z') ||
      (face.substr(1) != "lo" && face.substr(1) != "hi"))
    error->all(FLERR, "fix adhfit/wall: FACE {} is not xlo, xhi, ylo, yhi, zlo or zhi", face);
  axis = face[0] - 'x';
  side = face.substr(1) == "lo" ? 1.0 : -1.0;
  position = utils::numeric(FLERR, arg[4], false, lmp);
  memset(&params, 0, sizeof(params));
  params.e_star = utils::numeric(FLERR, arg[5], false, lmp);
  params.g_eff = utils::numeric(FLERR, arg[6], false, lmp);
  params.mu = utils::numeric(FLERR, arg[7], false, lmp);
  params.a_f0 = utils::numeric(FLERR, arg[8], false, lmp);
  params.f_l = utils::numeric(FLERR, arg[9], false, lmp);
  params.w = utils::numeric(FLERR, arg[10], false, lmp);
  const std::string model = arg[11];
  params.model = model == "AnD" ? ADHFIT_MODEL_AND
      : model == "AD1"          ? ADHFIT_MODEL_AD1
      : model == "AD2"          ? ADHFIT_MODEL_AD2
                                : -1;
  if (params.model < 0) error->all(FLERR, "fix adhfit/wall: model {} is not AnD, AD1 or AD2", model);
  params.r_eff = 1.0;
  params.m_eff = 1.0;
  const int code = adhfit_params_check(&params);
  if (code != ADHFIT_OK) error->all(FLERR, "fix adhfit/wall: {}", adhfit_error_message(code));
}

int FixAdhfitWall::setmask()
{
  return POST_FORCE;
}

void FixAdhfitWall::init()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "fix adhfit/wall needs atom_style sphere (radius, mass, omega, torque)");
}

void FixAdhfitWall::setup(int vflag)
{
  post_force(vflag);
}

void FixAdhfitWall::post_force(int /*vflag*/)
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega, **f = atom->f,
         **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  AdhfitTally step;
  const double zero[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    AdhfitInput in;
    const double dist = side * (x[i][axis] - position);
    in.h = radius[i] - dist;
    AdhfitState s;
    memcpy(&s, values[i], sizeof(AdhfitState));
    if (in.h <= -params.a_f0 && s.branch == 0.0) {
      // Out of range and fresh: a step from inside the range would have a stored state,
      // except on the approach branch; its exit is taken when h_prev is inside (below).
      const double vn = side * v[i][axis];
      if (in.h + vn * update->dt <= -params.a_f0) continue;
    }
    for (int k = 0; k < 3; k++) in.normal[k] = 0.0;
    in.normal[axis] = side;
    in.dt = update->dt;
    in.arm_i = radius[i];
    in.arm_j = 0.0;
    adhfit_contact_point_velocity(reinterpret_cast<const double(*)[3]>(v[i]), &zero,
                                  reinterpret_cast<const double(*)[3]>(omega[i]), &zero,
                                  in.arm_i, 0.0, &in.normal, &in.velocity);
    AdhfitParams p = params;
    p.r_eff = radius[i];
    p.m_eff = rmass[i];
    AdhfitOutput o;
    adhfit_check(error, adhfit_step(p, s, in, o, update->setupflag != 0), "fix adhfit/wall");
    memcpy(values[i], &s, sizeof(AdhfitState));
    for (int k = 0; k < 3; k++) {
      f[i][k] += o.force[k];
      torque[i][k] += o.torque_i[k];
    }
    step.in_contact += o.in_contact;
    if (o.in_contact && o.escape_energy < 0.0) step.stuck += 1.0;
    step.hysteresis += o.hysteresis_loss;
    step.friction += o.friction_loss;
  }
  tally.in_contact = step.in_contact;
  tally.stuck = step.stuck;
  tally.hysteresis += step.hysteresis;
  tally.friction += step.friction;
}
