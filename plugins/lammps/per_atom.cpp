/* adhfit_lammps: per-atom storage that moves with its atoms (GPL-2.0-only, see
   adhfit_lammps.h). */

#include "adhfit_lammps.h"

#include "atom.h"
#include "error.h"
#include "memory.h"

#include <cstring>

using namespace LAMMPS_NS;

void LAMMPS_NS::adhfit_check(Error *error, int code, const char *where)
{
  if (code != ADHFIT_OK) error->one(FLERR, "adhfit: {}: {}", where, adhfit_error_message(code));
}

int LAMMPS_NS::adhfit_step(const AdhfitParams &p, AdhfitState &s, AdhfitInput &in,
                           AdhfitOutput &o, bool setup)
{
  if (!setup) return adhfit_contact_step(&p, &s, &in, &o);
  double vn = 0.0;
  for (int k = 0; k < 3; k++) {
    vn -= in.velocity[k] * in.normal[k];
    in.velocity[k] = 0.0;
  }
  AdhfitState kept = s;
  const int code = adhfit_contact_step(&p, &kept, &in, &o);
  o.escape_energy += 0.5 * p.m_eff * vn * vn;
  o.hysteresis_loss = 0.0;
  o.friction_loss = 0.0;
  return code;
}

FixAdhfitPerAtom::FixAdhfitPerAtom(LAMMPS *lmp, int narg, char **arg, int w) :
    Fix(lmp, narg, arg), width(w), values(nullptr)
{
  restart_peratom = 1;
  create_attribute = 1;
  maxexchange = width;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nmax; i++) set_arrays(i);
}

FixAdhfitPerAtom::~FixAdhfitPerAtom()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(values);
}

void FixAdhfitPerAtom::grow_arrays(int nmax)
{
  memory->grow(values, nmax, width, "adhfit:values");
}

void FixAdhfitPerAtom::copy_arrays(int i, int j, int /*delflag*/)
{
  memcpy(values[j], values[i], sizeof(double) * width);
}

void FixAdhfitPerAtom::set_arrays(int i)
{
  memset(values[i], 0, sizeof(double) * width);
}

int FixAdhfitPerAtom::pack_exchange(int i, double *buf)
{
  memcpy(buf, values[i], sizeof(double) * width);
  return width;
}

int FixAdhfitPerAtom::unpack_exchange(int nlocal, double *buf)
{
  memcpy(values[nlocal], buf, sizeof(double) * width);
  return width;
}

int FixAdhfitPerAtom::pack_restart(int i, double *buf)
{
  // The first value is the count of values that follow, itself included (LAMMPS' layout).
  buf[0] = width + 1;
  memcpy(buf + 1, values[i], sizeof(double) * width);
  return width + 1;
}

void FixAdhfitPerAtom::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  memcpy(values[nlocal], &extra[nlocal][m], sizeof(double) * width);
}

int FixAdhfitPerAtom::size_restart(int /*i*/)
{
  return width + 1;
}

int FixAdhfitPerAtom::maxsize_restart()
{
  return width + 1;
}

double FixAdhfitPerAtom::memory_usage()
{
  return static_cast<double>(atom->nmax) * width * sizeof(double);
}

/* ---------------------------------------------------------------------- */

FixAdhfitHistory::FixAdhfitHistory(LAMMPS *lmp, int narg, char **arg) :
    FixAdhfitPerAtom(lmp, narg, arg, 1 + ADHFIT_MAX_CONTACTS * ADHFIT_RECORD)
{
}

double *FixAdhfitHistory::find(int i, double tag) const
{
  double *v = values[i];
  const int n = static_cast<int>(v[0]);
  for (int k = 0; k < n; k++) {
    double *rec = v + 1 + k * ADHFIT_RECORD;
    if (rec[0] == tag) return rec + 1;
  }
  return nullptr;
}

void FixAdhfitHistory::append(int i, double tag, const AdhfitState &s)
{
  double *v = values[i];
  const int n = static_cast<int>(v[0]);
  if (n >= ADHFIT_MAX_CONTACTS)
    error->one(FLERR, "adhfit: atom {} has more than {} interacting partners", atom->tag[i],
               ADHFIT_MAX_CONTACTS);
  double *rec = v + 1 + n * ADHFIT_RECORD;
  rec[0] = tag;
  memcpy(rec + 1, &s, sizeof(AdhfitState));
  v[0] = n + 1;
}
