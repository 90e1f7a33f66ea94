/* adhfit_lammps: pair style adhfit, adhfit's exact contact law between spheres
   (GPL-2.0-only, see adhfit_lammps.h).

   pair_style adhfit [CUTOFF_M]
   pair_coeff I J E_star G_eff mu a_F0 F_L W model      (model: AnD, AD1 or AD2)

   R_eff and m_eff come from the atoms' radii and masses. Each pair's history (the normal
   branch with h_U and F_d0, the tangential force) lives in both atoms' contact lists of the
   fix adhfit/history this style creates, so it moves with the atoms between processes and is
   written into restart files. Needs newton_pair off, atom_style sphere and
   comm_modify vel yes. */

#include "pair_adhfit.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;

static const char *const HISTORY_ID = "ADHFIT_HISTORY";

PairAdhfit::PairAdhfit(LAMMPS *lmp) :
    Pair(lmp), cut_global(0.0), params(nullptr), maxrad(nullptr), history(nullptr),
    saved(nullptr), nsaved(0)
{
  single_enable = 1;
  single_extra = 4;
  svector = new double[4];
  restartinfo = 1;
  finitecutflag = 1;
  no_virial_fdotr_compute = 0;
  if (adhfit_abi_version() != ADHFIT_ABI_VERSION)
    error->all(FLERR, "adhfit: library ABI {} but header ABI {}", adhfit_abi_version(),
               ADHFIT_ABI_VERSION);
}

PairAdhfit::~PairAdhfit()
{
  delete[] svector;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(params);
    delete[] maxrad;
  }
  memory->destroy(saved);
}

void PairAdhfit::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(params, n, n, "pair:params");
  maxrad = new double[n];
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) setflag[i][j] = 0;
}

void PairAdhfit::settings(int narg, char **arg)
{
  if (narg > 1) error->all(FLERR, "Illegal pair_style adhfit command: adhfit [CUTOFF_M]");
  cut_global = narg == 1 ? utils::numeric(FLERR, arg[0], false, lmp) : 0.0;
  if (cut_global < 0.0) error->all(FLERR, "pair_style adhfit: the cut-off must be >= 0");
}

// The model code of a name.
static int model_code(const char *s)
{
  if (strcmp(s, "AnD") == 0) return ADHFIT_MODEL_AND;
  if (strcmp(s, "AD1") == 0) return ADHFIT_MODEL_AD1;
  if (strcmp(s, "AD2") == 0) return ADHFIT_MODEL_AD2;
  return -1;
}

void PairAdhfit::coeff(int narg, char **arg)
{
  if (narg != 9)
    error->all(FLERR, "pair_coeff adhfit: I J E_star G_eff mu a_F0 F_L W model (AnD|AD1|AD2)");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  AdhfitParams p;
  memset(&p, 0, sizeof(p));
  p.e_star = utils::numeric(FLERR, arg[2], false, lmp);
  p.g_eff = utils::numeric(FLERR, arg[3], false, lmp);
  p.mu = utils::numeric(FLERR, arg[4], false, lmp);
  p.a_f0 = utils::numeric(FLERR, arg[5], false, lmp);
  p.f_l = utils::numeric(FLERR, arg[6], false, lmp);
  p.w = utils::numeric(FLERR, arg[7], false, lmp);
  p.model = model_code(arg[8]);
  if (p.model < 0) error->all(FLERR, "pair_coeff adhfit: model {} is not AnD, AD1 or AD2", arg[8]);
  // The radii and masses come with each contact; check the rest with placeholders.
  p.r_eff = 1.0;
  p.m_eff = 1.0;
  const int code = adhfit_params_check(&p);
  if (code != ADHFIT_OK) error->all(FLERR, "pair_coeff adhfit: {}", adhfit_error_message(code));
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      params[i][j] = p;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairAdhfit::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "pair adhfit needs atom_style sphere (radius, mass, omega, torque)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "pair adhfit needs ghost velocities: comm_modify vel yes");
  if (force->newton_pair)
    error->all(FLERR, "pair adhfit needs newton_pair off (newton off)");
  neighbor->add_request(this);
  // The history fix: created once, under a fixed ID so that a restart file's contact lists
  // are given back to it.
  history = dynamic_cast<FixAdhfitHistory *>(modify->get_fix_by_id(HISTORY_ID));
  if (!history) {
    modify->add_fix(std::string(HISTORY_ID) + " all adhfit/history");
    history = dynamic_cast<FixAdhfitHistory *>(modify->get_fix_by_id(HISTORY_ID));
  }
  if (!history) error->all(FLERR, "pair adhfit: cannot create its history fix");
  // The largest radius per type (for the cut-offs).
  const int n = atom->ntypes + 1;
  std::vector<double> local(n, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    local[atom->type[i]] = MAX(local[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(local.data(), maxrad, n, MPI_DOUBLE, MPI_MAX, world);
}

double PairAdhfit::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "pair adhfit: no pair_coeff for types {} {}", i, j);
  params[j][i] = params[i][j];
  if (cut_global > 0.0) return cut_global;
  // Contacts live down to h = -a_F0: the centres are then R_i + R_j + a_F0 apart.
  return maxrad[i] + maxrad[j] + params[i][j].a_f0;
}

int PairAdhfit::evaluate(int i, int j, AdhfitState &s, AdhfitOutput &o)
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const double *radius = atom->radius, *rmass = atom->rmass;
  AdhfitParams p = params[atom->type[i]][atom->type[j]];
  const double dx[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
  const double r = sqrt(dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
  AdhfitInput in;
  in.h = radius[i] + radius[j] - r;
  for (int k = 0; k < 3; k++) in.normal[k] = dx[k] / r;
  in.dt = update->dt;
  in.arm_i = radius[i];
  in.arm_j = radius[j];
  adhfit_contact_point_velocity(reinterpret_cast<const double(*)[3]>(v[i]),
                                reinterpret_cast<const double(*)[3]>(v[j]),
                                reinterpret_cast<const double(*)[3]>(omega[i]),
                                reinterpret_cast<const double(*)[3]>(omega[j]), in.arm_i,
                                in.arm_j, &in.normal, &in.velocity);
  p.r_eff = radius[i] * radius[j] / (radius[i] + radius[j]);
  p.m_eff = rmass[i] * rmass[j] / (rmass[i] + rmass[j]);
  return adhfit_step(p, s, in, o, update->setupflag != 0);
}

void PairAdhfit::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  const int nlocal = atom->nlocal;
  double **f = atom->f, **torque = atom->torque, **x = atom->x, **v = atom->v;
  const double *radius = atom->radius;
  const tagint *tag = atom->tag;
  const int *type = atom->type;
  const double dt = update->dt;
  // Last step's lists are read from a copy; this step's are written afresh.
  const int width = history->width;
  if (nlocal > nsaved) {
    nsaved = atom->nmax;
    memory->destroy(saved);
    memory->create(saved, nsaved * width, "adhfit:saved");
  }
  for (int i = 0; i < nlocal; i++) {
    const int used = 1 + static_cast<int>(history->values[i][0]) * ADHFIT_RECORD;
    memcpy(saved + static_cast<bigint>(i) * width, history->values[i], sizeof(double) * used);
    history->values[i][0] = 0.0;
  }
  AdhfitTally step;
  const int inum = list->inum;
  int *ilist = list->ilist, *numneigh = list->numneigh, **firstneigh = list->firstneigh;
  for (int ii = 0; ii < inum; ii++) {
    const int i0 = ilist[ii];
    for (int jj = 0; jj < numneigh[i0]; jj++) {
      const int j0 = firstneigh[i0][jj] & NEIGHMASK;
      // Quick reject: out of range now and at the step's start (h_prev = h - v_n dt with
      // |v_n| bounded by the relative speed plus the spin of both surfaces).
      const double dx = x[i0][0] - x[j0][0], dy = x[i0][1] - x[j0][1], dz = x[i0][2] - x[j0][2];
      const double r = sqrt(dx * dx + dy * dy + dz * dz);
      const double h = radius[i0] + radius[j0] - r;
      const double a = params[type[i0]][type[j0]].a_f0;
      const double dvx = v[i0][0] - v[j0][0], dvy = v[i0][1] - v[j0][1], dvz = v[i0][2] - v[j0][2];
      const double vn = -(dvx * dx + dvy * dy + dvz * dz) / r;
      if (h <= -a && h - vn * dt <= -a) continue;
      // The state is kept as seen from the atom with the lower tag: i is that one.
      const bool swap = tag[i0] > tag[j0];
      const int i = swap ? j0 : i0, j = swap ? i0 : j0;
      AdhfitState s;
      const double *old = nullptr;
      // i0 is owned (a half list's atoms are): its list holds the pair's record.
      {
        const double *lst = saved + static_cast<bigint>(i0) * width;
        const int n = static_cast<int>(lst[0]);
        for (int k = 0; k < n; k++)
          if (lst[1 + k * ADHFIT_RECORD] == static_cast<double>(tag[j0])) {
            old = lst + 2 + k * ADHFIT_RECORD;
            break;
          }
      }
      if (old)
        memcpy(&s, old, sizeof(AdhfitState));
      else
        adhfit_state_init(&s);
      AdhfitOutput o;
      adhfit_check(error, evaluate(i, j, s, o), "pair adhfit");
      // Forces and torques on the owned atoms (newton off: a ghost's owner does its own).
      if (i < nlocal) {
        for (int k = 0; k < 3; k++) {
          f[i][k] += o.force[k];
          torque[i][k] += o.torque_i[k];
        }
      }
      if (j < nlocal) {
        for (int k = 0; k < 3; k++) {
          f[j][k] -= o.force[k];
          torque[j][k] += o.torque_j[k];
        }
      }
      if (s.branch != 0.0) {
        if (i < nlocal) history->append(i, static_cast<double>(tag[j]), s);
        if (j < nlocal) history->append(j, static_cast<double>(tag[i]), s);
      }
      // A pair with a ghost is evaluated on both processes: each counts half.
      const double share = (i < nlocal && j < nlocal) ? 1.0 : 0.5;
      step.in_contact += share * o.in_contact;
      if (o.in_contact && o.escape_energy < 0.0) step.stuck += share;
      step.hysteresis += share * o.hysteresis_loss;
      step.friction += share * o.friction_loss;
      if (evflag) {
        const double fpair = o.f_n / r;
        ev_tally(i0, j0, nlocal, 0, 0.0, 0.0, fpair, dx, dy, dz);
      }
    }
  }
  tally.in_contact = step.in_contact;
  tally.stuck = step.stuck;
  tally.hysteresis += step.hysteresis;
  tally.friction += step.friction;
  if (vflag_fdotr) virial_fdotr_compute();
}

double PairAdhfit::single(int i, int j, int /*itype*/, int /*jtype*/, double /*rsq*/,
                          double /*factor_coul*/, double /*factor_lj*/, double &fforce)
{
  // This step's force: the step re-run from the state the pair had before it (compute()'s
  // copy of the lists, valid until the next force evaluation), the stored state left
  // unchanged. It is the force compute() applied except in a step that crosses a transition
  // (the range's edge, the turning point): compute() saw the half-step velocities of velocity
  // Verlet, an output after the step sees the full-step ones, which place h_prev elsewhere.
  fforce = 0.0;
  for (int k = 0; k < 4; k++) svector[k] = 0.0;
  if (!history) return 0.0;
  const tagint *tag = atom->tag;
  const bool swap = tag[i] > tag[j];
  const int a = swap ? j : i, b = swap ? i : j;
  const int own = i < atom->nlocal ? i : j;
  const double other = static_cast<double>(tag[own == i ? j : i]);
  const double *old = nullptr;
  if (saved && own < nsaved) {
    const double *lst = saved + static_cast<bigint>(own) * history->width;
    const int n = static_cast<int>(lst[0]);
    for (int k = 0; k < n; k++)
      if (lst[1 + k * ADHFIT_RECORD] == other) {
        old = lst + 2 + k * ADHFIT_RECORD;
        break;
      }
  }
  AdhfitState s;
  if (old)
    memcpy(&s, old, sizeof(AdhfitState));
  else
    adhfit_state_init(&s);
  AdhfitOutput o;
  if (evaluate(a, b, s, o) != ADHFIT_OK) return 0.0;
  double **x = atom->x;
  const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
  fforce = o.f_n / sqrt(dx * dx + dy * dy + dz * dz);
  const double sign = swap ? -1.0 : 1.0;
  for (int k = 0; k < 3; k++) svector[k] = sign * o.f_t[k];
  svector[3] = s.branch;
  return 0.0;
}

void PairAdhfit::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) fwrite(&params[i][j], sizeof(AdhfitParams), 1, fp);
    }
}

void PairAdhfit::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0)
          utils::sfread(FLERR, &params[i][j], sizeof(AdhfitParams), 1, fp, nullptr, error);
        MPI_Bcast(&params[i][j], sizeof(AdhfitParams), MPI_BYTE, 0, world);
      }
    }
}

void PairAdhfit::write_restart_settings(FILE *fp)
{
  fwrite(&cut_global, sizeof(double), 1, fp);
}

void PairAdhfit::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) utils::sfread(FLERR, &cut_global, sizeof(double), 1, fp, nullptr, error);
  MPI_Bcast(&cut_global, 1, MPI_DOUBLE, 0, world);
}

double PairAdhfit::memory_usage()
{
  return static_cast<double>(nsaved) * (history ? history->width : 0) * sizeof(double);
}
