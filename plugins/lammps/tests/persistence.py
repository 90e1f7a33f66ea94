"""What a production run needs beyond one uninterrupted run: the contact history survives a
restart (the pair's history in fix ADHFIT_HISTORY, the wall's in fix adhfit/wall), and
`compute pair/local` reads the pair's force through `single()`.

Restart: an oblique AD2 contact (two spheres, and a sphere on the wall) is run for N1 steps
into its unloading branch with a loaded tangential spring, written with `write_restart`, read
back in a new LAMMPS process and run N2 more steps; the final positions, velocities, spin and
forces must equal those of one run of N1 + N2 steps. A restart file holds doubles as they
are, so the tolerance is round-off: 1e-12 relative (in practice the runs agree bit for bit).

single(): on the head-on pair, `compute pair/local force p4` (the normal force and the branch
code) against the force LAMMPS applied to the atoms in the same step. single() re-runs the
step from the state before it, with the velocities held at output time (the full-step ones;
the force evaluation saw the half-step ones), so the two agree to 1e-12 relative in every step
in range except those within two steps of a transition (entering the range, the turning
point, leaving it), and the branch codes run approach (0) → loading (1) → unloading (2) →
detachment (3) in order.
"""

import os

import scenes
from scenes import A_F0, E_STAR, F_L, G_EFF, MU, R, RHO, W, hertz_contact_time

MASS = scenes.MASS

SETUP = """units si
atom_style sphere
atom_modify map array
boundary f f f
newton off
comm_modify vel yes
region box block -6e-6 6e-6 -6e-6 6e-6 -6e-6 6e-6
create_box 1 box
"""

#: The thermo columns compared after the runs.
COLUMNS = "v_x1 v_z1 v_vx1 v_vz1 v_wy1 v_fx1 v_fz1"

OUTPUT = """variable x1 equal x[1]
variable z1 equal z[1]
variable vx1 equal vx[1]
variable vz1 equal vz[1]
compute om1 first property/atom omegay
compute wy1 first reduce sum c_om1
variable wy1 equal c_wy1
variable fx1 equal fx[1]
variable fz1 equal fz[1]
thermo_style custom step {columns}
thermo_modify format float %.17g
thermo {every}
"""


def _law(model):
    return f"{E_STAR!r} {G_EFF} {MU} {A_F0} {F_L} {W} {model}"


def _scene(lmp, kind, model, v_n, v_t):
    """The atoms, the law and the fixes of an oblique contact, and the step dt, the steps to
    the maximum overlap and the steps of the whole contact."""
    gap = A_F0 * (1.0 - 1e-9)
    if kind == "pair":
        t_c = hertz_contact_time(R / 2.0, MASS / 2.0, v_n)
        atoms = f"""create_atoms 1 single 0 0 {R + gap / 2.0!r}
create_atoms 1 single 0 0 {-R - gap / 2.0!r}
set type 1 diameter {2 * R!r}
set type 1 density {RHO!r}
group a id 1
group b id 2
group first id 1
velocity a set {v_t / 2.0!r} 0 {-v_n / 2.0!r}
velocity b set {-v_t / 2.0!r} 0 {v_n / 2.0!r}
"""
        law = f"pair_style adhfit\npair_coeff * * {_law(model)}\n"
        wall = ""
    else:
        t_c = hertz_contact_time(R, MASS, v_n)
        atoms = f"""create_atoms 1 single 0 0 {R + gap!r}
set type 1 diameter {2 * R!r}
set type 1 density {RHO!r}
group first id 1
velocity all set {v_t!r} 0 {-v_n!r}
"""
        law = "pair_style zero 1e-6\npair_coeff * *\n"
        wall = f"fix w all adhfit/wall zlo 0.0 {_law(model)}\n"
    dt = t_c / 100.0
    return atoms, law, wall, dt, int(round(gap / v_n / dt + 60)), int(round(3.0 * t_c / dt))


def _last(out):
    rows = scenes.thermo_rows(out)
    if not rows:
        raise RuntimeError("no thermo rows:\n" + out[-2000:])
    return rows[-1]


def restart(lmp, tmp, kind, model="AD2"):
    """(one run's last row, the restarted run's last row, N1, N2) for `kind` pair or wall."""
    atoms, law, wall, dt, n1, n_total = _scene(lmp, kind, model, 1.0, 1.0)
    n2 = n_total - n1
    common = f"""neighbor 2e-7 bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere
"""
    out = OUTPUT.format(columns=COLUMNS, every=n_total)
    head = SETUP + atoms + f"plugin load {lmp.plugin}\n" + law + wall + common
    one = _last(lmp.run(head + f"timestep {dt!r}\n" + out + f"run {n_total}\n"))
    path = os.path.join(tmp, f"{kind}.restart")
    lmp.run(head + f"timestep {dt!r}\nrun {n1}\nwrite_restart {path}\n")
    # The new process: the plugin before the restart (its pair style is in the file), the
    # fixes again under their IDs (fixes are not in a restart file; their per-atom history
    # is, and comes back to a fix of the same ID and style).
    again = (f"plugin load {lmp.plugin}\nread_restart {path}\nnewton off\n" + wall + common
             + OUTPUT.format(columns=COLUMNS, every=n2) + f"run {n2}\n")
    two = _last(lmp.run(again))
    return one, two, n1, n2


def single(lmp, model="AD1", v=2.0):
    """Per step in range: (the force on atom 1 along z, pair/local's force, branch code)."""
    t_c = hertz_contact_time(R / 2.0, MASS / 2.0, v)
    dt = t_c / 100.0
    gap = A_F0 * (1.0 - 1e-9)
    n = int(round(3.0 * t_c / dt + 2.0 * A_F0 / v / dt)) + 20
    text = SETUP + f"""create_atoms 1 single 0 0 {R + gap / 2.0!r}
create_atoms 1 single 0 0 {-R - gap / 2.0!r}
set type 1 diameter {2 * R!r}
set type 1 density {RHO!r}
group a id 1
group b id 2
velocity a set 0 0 {-v / 2.0!r}
velocity b set 0 0 {v / 2.0!r}
plugin load {lmp.plugin}
pair_style adhfit
pair_coeff * * {_law(model)}
neighbor 2e-7 bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere
compute pl all pair/local force p4
compute plf all reduce sum c_pl[1] inputs local
compute plb all reduce max c_pl[2] inputs local
variable fz1 equal fz[1]
variable h equal {2 * R!r}-(z[1]-z[2])
timestep {dt!r}
thermo_style custom step v_h v_fz1 c_plf c_plb
thermo_modify format float %.17g
thermo 1
run {n}
"""
    rows = scenes.thermo_rows(lmp.run(text))
    return [(r["v_h"], r["v_fz1"], r["c_plf"], r["c_plb"]) for r in rows if r["v_h"] > -A_F0]


def single_mismatches(rows):
    """The rows where pair/local's force differs from the applied one by more than 1e-12
    relative and that are not within two rows of a transition (the first and last row in
    range, the deepest row); and whether the branch codes never go back."""
    turn = max(range(len(rows)), key=lambda k: rows[k][0])
    near = {0, turn, len(rows) - 1}
    off = [k for k, (_, f, got, _) in enumerate(rows)
           if abs(got - f) > 1e-12 * abs(f) and min(abs(k - m) for m in near) > 2]
    codes = [c for *_, c in rows]
    return off, all(a <= b for a, b in zip(codes, codes[1:])), sorted(set(codes))
