/* -*- c++ -*- -------------------------------------------------------------
   adhfit_lammps: adhfit's adhesive-dissipative contact law as a LAMMPS plugin.

   This program is free software; you can redistribute it and/or modify it
   under the terms of the GNU General Public License version 2 as published
   by the Free Software Foundation (SPDX-License-Identifier: GPL-2.0-only).
   It links the MIT-licensed static library of crates/adhfit-capi.

   The declarations below are those the lammps[mpi] wheel does not ship
   (its include folder has no lammpsplugin.h): the plugin registration
   record of LAMMPS' plugin ABI (src/PLUGIN/plugin.cpp), written anew here,
   and the per-contact storage shared by the plugin's styles.
------------------------------------------------------------------------- */

#ifndef ADHFIT_LAMMPS_H
#define ADHFIT_LAMMPS_H

#include "adhfit.h"
#include "fix.h"

extern "C" {
// A style factory: v1 for pair styles (LAMMPS *), v2 for fix and compute styles
// (LAMMPS *, argc, argv).
typedef void *(adhfit_plugin_factory1)(void *);
typedef void *(adhfit_plugin_factory2)(void *, int, char **);

// The registration record LAMMPS' `plugin load` reads, field by field in this order.
typedef struct {
  const char *version;
  const char *style;
  const char *name;
  const char *info;
  const char *author;
  union {
    void *v0;
    adhfit_plugin_factory1 *v1;
    adhfit_plugin_factory2 *v2;
  } creator;
  void *handle;
} adhfit_plugin_t;

typedef void (*adhfit_plugin_regfunc)(adhfit_plugin_t *, void *);

// The entry LAMMPS looks up in the shared object.
void lammpsplugin_init(void *lmp, void *handle, void *regfunc);
}

namespace LAMMPS_NS {

// The error of a failed call into the law, as LAMMPS reports it.
void adhfit_check(class Error *error, int code, const char *where);

// One contact's step, or, in a run's setup (LAMMPS evaluates the forces again at the positions
// of the last step, at the start of every run and after a restart), the force of the stored
// state at the same positions without another step: the relative velocity is taken as 0, so
// no branch is crossed, no tangential increment added and nothing lost, and the caller keeps
// the stored state. The escape energy still counts the real normal kinetic energy.
int adhfit_step(const AdhfitParams &p, AdhfitState &s, AdhfitInput &in, AdhfitOutput &o,
                bool setup);

// A per-atom array of `width` doubles that moves with its atom: it grows with the atom
// arrays, is copied when atoms are sorted or deleted, packed into the exchange buffer when an
// atom changes process, and written into (and read back from) restart files. The contact
// history of pair adhfit and the wall contacts of fix adhfit/wall are two of these.
class FixAdhfitPerAtom : public Fix {
 public:
  FixAdhfitPerAtom(class LAMMPS *, int, char **, int width);
  ~FixAdhfitPerAtom() override;
  int setmask() override { return 0; }

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

  int width;
  double **values;    // values[i][0 .. width-1]
};

// The contact lists of pair adhfit: per atom the number of partners n, then n records of
// (partner tag, AdhfitState) — 1 + ADHFIT_MAX_CONTACTS * (1 + ADHFIT_STATE_LEN) doubles.
// Both atoms of a pair hold the same record (the state as seen from the atom with the
// lower tag), so whichever process owns either atom has it after a migration.
#define ADHFIT_MAX_CONTACTS 24
#define ADHFIT_RECORD (1 + ADHFIT_STATE_LEN)

class FixAdhfitHistory : public FixAdhfitPerAtom {
 public:
  FixAdhfitHistory(class LAMMPS *, int, char **);
  // The record of partner `tag` in atom i's list, or nullptr.
  double *find(int i, double tag) const;
  // Appends (tag, state) to atom i's list of this step (an error past the capacity).
  void append(int i, double tag, const AdhfitState &s);
};

}    // namespace LAMMPS_NS

#endif
