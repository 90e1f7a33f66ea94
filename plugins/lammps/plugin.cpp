/* adhfit_lammps: the plugin's entry, registering pair adhfit, fix adhfit/wall, compute adhfit
   and the internal fix adhfit/history (GPL-2.0-only, see adhfit_lammps.h). */

#include "adhfit_lammps.h"
#include "compute_adhfit.h"
#include "fix_adhfit_wall.h"
#include "pair_adhfit.h"

#include "lammps.h"

using namespace LAMMPS_NS;

static Pair *pair_creator(LAMMPS *lmp)
{
  return new PairAdhfit(lmp);
}

static Fix *wall_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixAdhfitWall(lmp, argc, argv);
}

static Fix *history_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixAdhfitHistory(lmp, argc, argv);
}

static Compute *compute_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new ComputeAdhfit(lmp, argc, argv);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = reinterpret_cast<adhfit_plugin_regfunc>(regfunc);
  adhfit_plugin_t plugin;
  plugin.version = "22 Jul 2025";
  plugin.author = "adhfit";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "adhfit";
  plugin.info = "adhfit's adhesive-dissipative contact law (Jasevicius et al. 2014)";
  plugin.creator.v1 = reinterpret_cast<adhfit_plugin_factory1 *>(&pair_creator);
  reg(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "adhfit/wall";
  plugin.info = "adhfit's contact law between spheres and a plane";
  plugin.creator.v2 = reinterpret_cast<adhfit_plugin_factory2 *>(&wall_creator);
  reg(&plugin, lmp);

  plugin.name = "adhfit/history";
  plugin.info = "per-contact history of pair adhfit (created by the pair style)";
  plugin.creator.v2 = reinterpret_cast<adhfit_plugin_factory2 *>(&history_creator);
  reg(&plugin, lmp);

  plugin.style = "compute";
  plugin.name = "adhfit";
  plugin.info = "stuck contacts and the energy lost to W and friction";
  plugin.creator.v2 = reinterpret_cast<adhfit_plugin_factory2 *>(&compute_creator);
  reg(&plugin, lmp);
}
