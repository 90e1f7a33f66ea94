/* adhfit_lammps: compute adhfit, the contact statistics of pair adhfit and the fixes
   adhfit/wall (GPL-2.0-only, see adhfit_lammps.h).

   compute ID all adhfit

   A global vector of 4: contacts (pairs and wall contacts in contact at the last force
   evaluation), stuck contacts (of those, the ones that cannot separate by themselves: normal
   kinetic energy plus the potential of the way out < 0), the energy lost to the adhesion
   hysteresis so far [J] and the energy taken by the tangential forces so far [J]. */

#include "compute_adhfit.h"

#include "error.h"
#include "fix_adhfit_wall.h"
#include "force.h"
#include "modify.h"
#include "pair_adhfit.h"

#include <mpi.h>

using namespace LAMMPS_NS;

ComputeAdhfit::ComputeAdhfit(LAMMPS *lmp, int narg, char **arg) : Compute(lmp, narg, arg)
{
  if (narg != 3) error->all(FLERR, "compute adhfit: ID group adhfit");
  vector_flag = 1;
  size_vector = 4;
  extvector = 1;
  vector = new double[4];
}

ComputeAdhfit::~ComputeAdhfit()
{
  delete[] vector;
}

void ComputeAdhfit::init() {}

void ComputeAdhfit::compute_vector()
{
  invoked_vector = update_step();
  double local[4] = {0.0, 0.0, 0.0, 0.0};
  auto add = [&local](const AdhfitTally &t) {
    local[0] += t.in_contact;
    local[1] += t.stuck;
    local[2] += t.hysteresis;
    local[3] += t.friction;
  };
  if (auto *pair = dynamic_cast<PairAdhfit *>(force->pair_match("adhfit", 1))) add(pair->tally);
  for (auto *fix : modify->get_fix_by_style("^adhfit/wall"))
    if (auto *wall = dynamic_cast<FixAdhfitWall *>(fix)) add(wall->tally);
  MPI_Allreduce(local, vector, 4, MPI_DOUBLE, MPI_SUM, world);
}

bigint ComputeAdhfit::update_step() const
{
  return update->ntimestep;
}
