/* -*- c++ -*- adhfit_lammps: fix adhfit/wall (GPL-2.0-only, see adhfit_lammps.h). */

#ifndef ADHFIT_FIX_ADHFIT_WALL_H
#define ADHFIT_FIX_ADHFIT_WALL_H

#include "adhfit_lammps.h"
#include "pair_adhfit.h"

namespace LAMMPS_NS {

class FixAdhfitWall : public FixAdhfitPerAtom {
 public:
  FixAdhfitWall(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;

  AdhfitTally tally;

 private:
  int axis;          // 0, 1, 2: x, y, z
  double side;       // +1: the particles are on the high side of the plane (xlo ...), -1: low
  double position;   // the plane [m]
  AdhfitParams params;
};

}    // namespace LAMMPS_NS

#endif
