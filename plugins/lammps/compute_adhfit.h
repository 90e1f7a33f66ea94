/* -*- c++ -*- adhfit_lammps: compute adhfit (GPL-2.0-only, see adhfit_lammps.h). */

#ifndef ADHFIT_COMPUTE_ADHFIT_H
#define ADHFIT_COMPUTE_ADHFIT_H

#include "compute.h"
#include "update.h"

namespace LAMMPS_NS {

class ComputeAdhfit : public Compute {
 public:
  ComputeAdhfit(class LAMMPS *, int, char **);
  ~ComputeAdhfit() override;
  void init() override;
  void compute_vector() override;

 private:
  bigint update_step() const;
};

}    // namespace LAMMPS_NS

#endif
