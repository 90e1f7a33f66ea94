"""The LAMMPS scenes of the plugin's checks: input files for two spheres head-on and a sphere
on a wall, the runs (1 or 2 MPI ranks) and what they give (h_U, F_U, e_N, contact time,
rebound v_t and spin), read from LAMMPS's own thermo output."""

import math
import os
import subprocess

# The reference silica case (docs/model.md §8), SI.
R = 0.6e-6
RHO = 2201.0
E, NU = 75e9, 0.17
E_STAR = 1.0 / (2.0 * (1.0 - NU * NU) / E)
G_EFF = 5.838e9
MU = 0.3
A_F0 = 0.336e-9
F_L = 5e-9
W = 0.5e-15
MASS = 4.0 / 3.0 * math.pi * R**3 * RHO
HERTZ_TIME_FACTOR = 2.943275184324705


def hertz_contact_time(r_eff, m_eff, v):
    """Hertz contact time 2.9432 h_max / v with h_max = (5 m v^2 / (4 K))^(2/5)."""
    k = 4.0 / 3.0 * E_STAR * math.sqrt(r_eff)
    h_max = (5.0 * m_eff * v * v / (4.0 * k)) ** 0.4
    return HERTZ_TIME_FACTOR * h_max / v


class Lammps:
    """How to run lmp: the virtual environment and the plugin."""

    def __init__(self, venv, plugin):
        self.venv = os.path.abspath(venv)
        self.plugin = os.path.abspath(plugin)
        self.env = dict(os.environ)
        lib = os.path.join(venv, "lib")
        self.env["LD_LIBRARY_PATH"] = lib + ":" + self.env.get("LD_LIBRARY_PATH", "")
        self.env["OMP_NUM_THREADS"] = "1"

    def run(self, text, ranks=1, cwd=None):
        lmp = os.path.join(self.venv, "bin", "lmp")
        cmd = [lmp, "-log", "none", "-nocite"]
        if ranks > 1:
            cmd = [os.path.join(self.venv, "bin", "mpirun"), "-np", str(ranks)] + cmd
        p = subprocess.run(cmd, input=text, capture_output=True, text=True, env=self.env,
                           cwd=cwd, timeout=600)
        if p.returncode != 0:
            raise RuntimeError("lmp failed:\n" + p.stdout[-3000:] + p.stderr[-3000:])
        return p.stdout


def thermo_rows(out):
    """The rows of the (single) thermo table as dicts of floats."""
    rows, header = [], None
    for line in out.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            header = words
            continue
        if header and words[:1] == ["Loop"]:
            header = None
            continue
        if header and len(words) == len(header):
            try:
                rows.append(dict(zip(header, map(float, words))))
            except ValueError:
                pass
    return rows


PREAMBLE = """units si
atom_style sphere
atom_modify map array
boundary f f f
newton off
comm_modify vel yes
processors {procs}
region box block -6e-6 6e-6 -6e-6 6e-6 -6e-6 6e-6
create_box 1 box
"""


def two_spheres(lmp, model, v, dt_frac=100.0, drift=0.0, ranks=1, steps=None, pair=None):
    """Two reference spheres head-on along z at relative speed v, starting a_F0 apart (just
    inside the range), with a common drift velocity along z (and the ranks split at z = 0)."""
    r_eff, m_eff = R / 2.0, MASS / 2.0
    t_c = hertz_contact_time(r_eff, m_eff, v)
    dt = t_c / dt_frac
    gap = A_F0 * (1.0 - 1e-9)
    # With a drift the pair is placed so that the lower sphere crosses z = 0 mid-contact.
    t_mid = gap / v + 0.5 * t_c
    z_shift = R + gap / 2.0 - (drift + v / 2.0) * t_mid if drift else 0.0
    z1, z2 = z_shift + R + gap / 2.0, z_shift - R - gap / 2.0
    n = steps or int(round(3.0 * t_c / dt + 2.0 * A_F0 / v / dt)) + 20
    pair = pair or (
        "plugin load {so}\npair_style adhfit\n"
        "pair_coeff * * {e} {g} {mu} {a} {fl} {w} {model}\n").format(
            so=lmp.plugin, e=repr(E_STAR), g=G_EFF, mu=MU, a=A_F0, fl=F_L, w=W, model=model)
    text = PREAMBLE.format(procs="1 1 2" if ranks > 1 else "1 1 1") + f"""
create_atoms 1 single 0 0 {z1!r}
create_atoms 1 single 0 0 {z2!r}
set type 1 diameter {2 * R!r}
set type 1 density {RHO!r}
velocity all set 0 0 0
group a id 1
group b id 2
velocity a set 0 0 {drift - v / 2.0!r}
velocity b set 0 0 {drift + v / 2.0!r}
{pair}
neighbor 2e-7 bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere
variable h equal {2 * R!r}-(z[1]-z[2])
variable vrel equal vz[1]-vz[2]
variable fz1 equal fz[1]
variable z2 equal z[2]
timestep {dt!r}
thermo_style custom step v_h v_fz1 v_vrel v_z2
thermo_modify format float %.17g
thermo 1
run {n}
"""
    rows = thermo_rows(lmp.run(text, ranks))
    res = analyse(rows, dt, v, "v_h", "v_fz1", "v_vrel", a_f0=A_F0)
    inside = [r["v_z2"] for r in rows if r["v_h"] > 0.0]
    res["z2_range"] = (inside[0], inside[-1]) if inside else (0.0, 0.0)
    return res


def wall(lmp, model, v_n, v_t, dt_frac=100.0, drift=0.0, ranks=1, granular=None):
    """The paper's oblique impact of a reference sphere on a wall at z = 0 (fix adhfit/wall,
    or the built-in `granular` lines given), with a drift along x that carries the sphere
    across x = 0 (the ranks' boundary) mid-contact."""
    t_c = hertz_contact_time(R, MASS, v_n)
    dt = t_c / dt_frac
    gap = A_F0 * (1.0 - 1e-9)
    t_mid = gap / v_n + 0.5 * t_c
    x0 = -(v_t + drift) * t_mid if drift else 0.0
    n = int(round(3.0 * t_c / dt + 2.0 * A_F0 / v_n / dt)) + 20
    if granular is None:
        wall_fix = (f"plugin load {lmp.plugin}\npair_style zero 1e-6\npair_coeff * *\n"
                    f"fix w all adhfit/wall zlo 0.0 {E_STAR!r} {G_EFF} {MU} {A_F0} {F_L} {W} "
                    f"{model}\n")
    else:
        wall_fix = granular
    text = PREAMBLE.format(procs="2 1 1" if ranks > 1 else "1 1 1") + f"""
create_atoms 1 single {x0!r} 0 {R + gap!r}
set type 1 diameter {2 * R!r}
set type 1 density {RHO!r}
velocity all set {v_t + drift!r} 0 {-v_n!r}
{wall_fix}
neighbor 2e-7 bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere
compute om all property/atom omegay
compute omsum all reduce sum c_om
variable h equal {R!r}-z[1]
variable vz equal vz[1]
variable vx equal vx[1]-{drift!r}
variable fz equal fz[1]
variable fx equal fx[1]
variable x equal x[1]
variable wy equal c_omsum
timestep {dt!r}
thermo_style custom step v_h v_fz v_vz v_vx v_wy v_fx v_x
thermo_modify format float %.17g
thermo 1
run {n}
"""
    rows = thermo_rows(lmp.run(text, ranks))
    res = analyse(rows, dt, v_n, "v_h", "v_fz", "v_vz", a_f0=A_F0)
    res["v_t"] = rows[-1]["v_vx"]
    res["omega"] = rows[-1]["v_wy"]
    res["f_t_peak"] = max(abs(r["v_fx"]) for r in rows)
    inside = [r["v_x"] for r in rows if r["v_h"] > 0.0]
    res["x_range"] = (inside[0], inside[-1]) if inside else (0.0, 0.0)
    return res


def peak(rows, key, k):
    """The extremum of a parabola through the samples k-1, k, k+1 of `key`."""
    y0, y1, y2 = rows[k - 1][key], rows[k][key], rows[k + 1][key]
    den = y0 - 2.0 * y1 + y2
    s = 0.5 * (y0 - y2) / den if den != 0.0 else 0.0
    return s, y1 - 0.25 * (y0 - y2) * s


def analyse(rows, dt, v0, hkey, fkey, vkey, a_f0):
    """h_U and F_U (parabolas through the samples around the largest h), the steps in contact
    (h > 0), e_N (the final relative speed over v0), whether the pair left the range."""
    k = max(range(1, len(rows) - 1), key=lambda i: rows[i][hkey])
    s, h_u = peak(rows, hkey, k)
    f0, f1, f2 = rows[k - 1][fkey], rows[k][fkey], rows[k + 1][fkey]
    f_u = f1 + 0.5 * s * (f2 - f0) + 0.5 * s * s * (f0 - 2.0 * f1 + f2)
    contact = sum(1 for r in rows if r[hkey] > 0.0)
    left = rows[-1][hkey] <= -a_f0
    return {
        "h_u": h_u,
        "f_u": f_u,
        "contact_steps": contact,
        "dt": dt,
        "e_n": rows[-1][vkey] / v0,
        "left": left,
        "rows": len(rows),
    }
