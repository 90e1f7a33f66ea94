#!/usr/bin/env bash
# Builds plugins/lammps/build/adhfit_lammps.so against the LAMMPS of a virtual environment
# with the lammps[mpi] wheel, and prints its path.
#
#   bash plugins/lammps/build.sh [VENV]   (default: target/ci-env/venv, the one .ci/run makes)
#
# The Rust side is crates/adhfit-capi alone (so adhfit-core is built without dual numbers),
# in its own target folder, linked statically; the C++ side is compiled with the wheel's
# headers and -Wall -Wextra -Werror. MPI and LAMMPS symbols are resolved by the host `lmp`.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="${1:-$root/target/ci-env/venv}"
py="$venv/bin/python"
[ -x "$py" ] || { echo "build.sh: no Python in $venv (give the virtual environment with lammps[mpi])" >&2; exit 2; }
lmpdir="$("$py" -c 'import lammps, os; print(os.path.dirname(lammps.__file__))')"
inc="$lmpdir/include/lammps"
[ -f "$inc/pair.h" ] || { echo "build.sh: no LAMMPS headers in $inc" >&2; exit 2; }
mpi_inc="$venv/include"
[ -f "$mpi_inc/mpi.h" ] || { echo "build.sh: no mpi.h in $mpi_inc (the mpich wheel)" >&2; exit 2; }
out="$here/build"
mkdir -p "$out"
CARGO_TARGET_DIR="$out/cargo" cargo build --release --quiet -p adhfit-capi \
  --manifest-path "$root/Cargo.toml"
lib="$out/cargo/release/libadhfit_capi.a"
# What is linked is GPL-2-compatible: no code of num-dual or nalgebra in the archive.
if nm -C "$lib" 2>/dev/null | grep -qE 'nalgebra|num_dual|simba'; then
  echo "build.sh: $lib contains num-dual/nalgebra code" >&2; exit 1
fi
CXX="${CXX:-g++}"
"$CXX" -std=c++17 -O2 -fPIC -shared -Wall -Wextra -Werror -DLAMMPS_SMALLBIG \
  -I"$here" -I"$root/crates/adhfit-capi/include" -I"$inc" -I"$mpi_inc" \
  "$here"/plugin.cpp "$here"/per_atom.cpp "$here"/pair_adhfit.cpp \
  "$here"/fix_adhfit_wall.cpp "$here"/compute_adhfit.cpp \
  -o "$out/adhfit_lammps.so" "$lib" -lpthread -ldl -lm
echo "$out/adhfit_lammps.so"
