/* -*- c++ -*- adhfit_lammps: pair style adhfit (GPL-2.0-only, see adhfit_lammps.h). */

#ifndef ADHFIT_PAIR_ADHFIT_H
#define ADHFIT_PAIR_ADHFIT_H

#include "adhfit_lammps.h"
#include "pair.h"

namespace LAMMPS_NS {

// What the pair and the wall fixes tally for compute adhfit, on this process.
struct AdhfitTally {
  double in_contact = 0.0;    // pairs in contact at the last evaluation
  double stuck = 0.0;         // of those, pairs that cannot separate by themselves
  double hysteresis = 0.0;    // energy lost to the adhesion hysteresis so far [J]
  double friction = 0.0;      // energy taken by the tangential force so far [J]
};

class PairAdhfit : public Pair {
 public:
  PairAdhfit(class LAMMPS *);
  ~PairAdhfit() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  double memory_usage() override;

  AdhfitTally tally;

 protected:
  double cut_global;          // the cut-off of pair_style, or 0: from the radii and a_F0
  AdhfitParams **params;      // per type pair; r_eff and m_eff are filled per contact
  double *maxrad;             // largest radius per type
  FixAdhfitHistory *history;
  double *saved;              // the lists of the last step while this one is written
  int nsaved;

  void allocate();
  // The law on the pair (i, j) at this step; writes the state into `s`.
  int evaluate(int i, int j, AdhfitState &s, AdhfitOutput &o);
};

}    // namespace LAMMPS_NS

#endif
