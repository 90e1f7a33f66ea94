#!/usr/bin/env python3
"""The plugin against `adhfit simulate` (issue 25's acceptance checks), run by .ci/run:

    python3 plugins/lammps/tests/check_lammps.py VENV PLUGIN ADHFIT

VENV has the lammps[mpi] wheel (bin/lmp, bin/mpirun), PLUGIN is build/adhfit_lammps.so,
ADHFIT the release binary. Without lmp or the plugin it prints why and checks nothing.
Tolerances (issue 25): h_U and F_U 2e-4 relative, e_N 2e-3 absolute at dt = t_c/100, the
contact time to two steps, rebound v_t and spin 1e-3 relative, the critical velocity of a
bisection in LAMMPS 1e-3 relative against sqrt(2W/m_eff); 2 ranks equal to 1 rank within
round-off (1e-9 relative: the same arithmetic, summed in another order).
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import persistence  # noqa: E402
import scenes  # noqa: E402
from scenes import A_F0, E_STAR, F_L, G_EFF, MASS, MU, R, RHO, W  # noqa: E402

PASSED, FAILED = [], []


def check(name, ok, detail=""):
    (PASSED if ok else FAILED).append(name)
    print(("ok     " if ok else "FAILED ") + name + (f"  ({detail})" if detail else ""))


def rel(a, b):
    return abs(a - b) / abs(b)


SCENARIO = """name = "{name}"
[particle]
radius_m = {r!r}
density_kg_m3 = {rho!r}
youngs_modulus_pa = 75e9
poisson_ratio = 0.17
[target]
{target}
youngs_modulus_pa = 75e9
poisson_ratio = 0.17
[contact]
adhesion_distance_m = {a!r}
adhesion_force_n = {fl!r}
hysteresis_energy_j = {w!r}
shear_modulus_eff_pa = {g!r}
friction_coefficient = {mu!r}
[impact]
normal_velocity_m_s = 1.0
tangential_velocity_m_s = {vt!r}
"""


def scenario(tmp, name, target, vt=0.0):
    path = os.path.join(tmp, name + ".toml")
    with open(path, "w") as f:
        f.write(SCENARIO.format(name=name, r=R, rho=RHO, target=target, a=A_F0, fl=F_L, w=W,
                                g=G_EFF, mu=MU, vt=vt))
    return path


def simulate(adhfit, path, model, vn, vt=None):
    cmd = [adhfit, "simulate", path, "--model", model, "--json", "--vn", repr(vn)]
    if vt is not None:
        cmd += ["--vt", repr(vt)]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def compare(name, got, ref, v0):
    u = ref["points"]["U"]
    check(f"{name}: h_U", rel(got["h_u"], u["h"]) <= 2e-4,
          f"{got['h_u']:.6e} vs {u['h']:.6e}")
    check(f"{name}: F_U", rel(got["f_u"], u["f_n"]) <= 2e-4,
          f"{got['f_u']:.6e} vs {u['f_n']:.6e}")
    e_ref = ref["rebound"]["e_n"]
    check(f"{name}: e_N", abs(got["e_n"] - e_ref) <= 2e-3, f"{got['e_n']:.6f} vs {e_ref:.6f}")
    t_contact = ref["points"]["A"]["t"] - ref["points"]["L"]["t"]
    steps = t_contact / got["dt"]
    check(f"{name}: contact time", abs(got["contact_steps"] - steps) <= 2.0,
          f"{got['contact_steps']} steps vs {steps:.2f}")


def same(name, a, b, keys):
    worst = max(rel(a[k], b[k]) if b[k] != 0.0 else abs(a[k]) for k in keys)
    check(f"{name}: 2 ranks = 1 rank", worst <= 1e-9, f"largest relative difference {worst:.1e}")


def critical_velocity(lmp):
    """Bisection on stick/rebound of the head-on pair (AD1) in LAMMPS."""
    v_cr = math.sqrt(2.0 * W / (MASS / 2.0))
    lo, hi = 0.95 * v_cr, 1.05 * v_cr
    t_c = scenes.hertz_contact_time(R / 2.0, MASS / 2.0, v_cr)
    while (hi - lo) > 2e-4 * v_cr:
        mid = 0.5 * (lo + hi)
        # Long enough for a slow rebound to cross the range: 60 contact times.
        res = scenes.two_spheres(lmp, "AD1", mid, steps=int(60 * 100))
        if res["left"]:
            hi = mid
        else:
            lo = mid
    del t_c
    return 0.5 * (lo + hi), v_cr


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    venv, plugin, adhfit = sys.argv[1:]
    lmp_bin = os.path.join(venv, "bin", "lmp")
    for what, path in [("lmp", lmp_bin), ("the plugin", plugin), ("adhfit", adhfit)]:
        if not os.path.exists(path):
            print(f"LAMMPS checks skipped: {what} is not at {path}")
            return 0
    start = time.time()
    lmp = scenes.Lammps(venv, plugin)
    tmp = tempfile.mkdtemp()
    pair = scenario(tmp, "two_spheres",
                    f'kind = "sphere"\nradius_m = {R!r}\ndensity_kg_m3 = {RHO!r}')
    plane = scenario(tmp, "plane", 'kind = "plane"', vt=1.0)
    v_cr = math.sqrt(2.0 * W / (MASS / 2.0))
    # Two spheres head-on at 1.05, 1.5, 2 and 5 v_cr (AD1), on 1 rank and on 2 ranks with the
    # lower sphere crossing the ranks' boundary mid-contact.
    for factor in [1.05, 1.5, 2.0, 5.0]:
        v = factor * v_cr
        ref = simulate(adhfit, pair, "AD1", v)
        one = scenes.two_spheres(lmp, "AD1", v)
        compare(f"spheres {factor} v_cr", one, ref, v)
        drift = 2.0 * R / scenes.hertz_contact_time(R / 2.0, MASS / 2.0, v)
        d1 = scenes.two_spheres(lmp, "AD1", v, drift=drift)
        d2 = scenes.two_spheres(lmp, "AD1", v, drift=drift, ranks=2)
        lo, hi = d2["z2_range"]
        check(f"spheres {factor} v_cr: one sphere crosses the ranks' boundary in contact",
              lo < 0.0 < hi, f"z from {lo:.2e} to {hi:.2e}")
        same(f"spheres {factor} v_cr", d2, d1, ["h_u", "f_u", "e_n", "contact_steps"])
    # The paper's oblique impact on a wall (1 m/s, 45°), AnD, AD1, AD2.
    for model in ["AnD", "AD1", "AD2"]:
        ref = simulate(adhfit, plane, model, 1.0, 1.0)
        one = scenes.wall(lmp, model, 1.0, 1.0)
        compare(f"wall {model}", one, ref, 1.0)
        reb = ref["rebound"]
        check(f"wall {model}: rebound v_t", rel(one["v_t"], reb["v_t"]) <= 1e-3,
              f"{one['v_t']:.6f} vs {reb['v_t']:.6f}")
        check(f"wall {model}: rebound spin", rel(one["omega"], reb["omega"]) <= 1e-3,
              f"{one['omega']:.6e} vs {reb['omega']:.6e}")
        b = ref["points"]["B"]
        check(f"wall {model}: peak |F_T|", rel(one["f_t_peak"], abs(b["f_t"])) <= 1e-2,
              f"{one['f_t_peak']:.4e} vs {abs(b['f_t']):.4e}")
        d1 = scenes.wall(lmp, model, 1.0, 1.0, drift=100.0)
        d2 = scenes.wall(lmp, model, 1.0, 1.0, drift=100.0, ranks=2)
        lo, hi = d2["x_range"]
        check(f"wall {model}: crosses the ranks' boundary in contact", lo < 0.0 < hi,
              f"x from {lo:.2e} to {hi:.2e}")
        same(f"wall {model}", d2, d1, ["h_u", "f_u", "e_n", "v_t", "omega"])
    # The critical velocity by bisection in LAMMPS.
    v_found, v_closed = critical_velocity(lmp)
    check("critical velocity", rel(v_found, v_closed) <= 1e-3,
          f"{v_found:.6f} vs sqrt(2W/m_eff) = {v_closed:.6f}")
    mappings(lmp, adhfit, pair)
    wall_mapping(lmp, adhfit, plane)
    restarts_and_single(lmp, tmp)
    user_path(lmp, adhfit, tmp)
    print(f"LAMMPS checks: {time.time() - start:.0f} s")
    print(f"{len(PASSED)} passed, {len(FAILED)} failed")
    return 1 if FAILED else 0


def mappings(lmp, adhfit, pair_path):
    """The built-in mappings of DEM-HANDOFF.md: dmt (γ = F_L/(4π R_eff)) keeps the elastic
    part but has e_N = 1, unlike the AD law; jkr with γ_J from W (c = 11.12) reproduces the
    AD law's e_N(v) within 1e-3 (at dt = t_c/1000: jkr's own step error at t_c/100 is
    5e-3, its contact outlasting the Hertz time)."""
    r_eff = R / 2.0
    e_lmp = 2.0 * E_STAR * (1.0 - 0.0)  # E with ν = 0: E_eff = E/2 per body pair → E*
    gamma = F_L / (4.0 * math.pi * r_eff)
    gamma_j = (W * E_STAR ** (2.0 / 3.0) / (11.12 * r_eff ** (4.0 / 3.0))) ** 0.6
    for v in [2.0, 3.0]:
        ref = simulate(adhfit, pair_path, "AD1", v)
        dmt = (f"pair_style granular\npair_coeff * * dmt {e_lmp!r} 0.0 0.0 {gamma!r} "
               f"damping viscoelastic tangential linear_nohistory 0.0 0.0\n")
        got = scenes.two_spheres(lmp, "AD1", v, pair=dmt)
        closed = math.sqrt(1.0 - 2.0 * W / (MASS / 2.0) / v**2)
        check(f"dmt mapping at {v} m/s: e_N = 1, the AD law's sqrt(1 - v_cr^2/v^2)",
              abs(got["e_n"] - 1.0) <= 2e-3 and abs(ref["rebound"]["e_n"] - closed) <= 2e-3,
              f"dmt {got['e_n']:.5f}, AD {ref['rebound']['e_n']:.5f}")
        jkr = (f"pair_style granular\npair_coeff * * jkr {e_lmp!r} 0.0 0.0 {gamma_j!r} "
               f"damping viscoelastic tangential linear_nohistory 0.0 0.0\n")
        got = scenes.two_spheres(lmp, "AD1", v, pair=jkr, dt_frac=1000.0)
        check(f"jkr mapping (gamma from W) at {v} m/s: e_N of the AD law",
              abs(got["e_n"] - ref["rebound"]["e_n"]) <= 1e-3,
              f"jkr {got['e_n']:.5f}, AD {ref['rebound']['e_n']:.5f}")


def wall_mapping(lmp, adhfit, plane_path):
    """The nearest built-in model of a wall contact, `fix wall/gran granular dmt` (E = 2E*,
    ν = 0, γ = F_L/(4π R): a wall's R_eff is R) + `mindlin/force` (k_t = 8 G_eff), on the
    paper's oblique impact against the AnD law: DEM-HANDOFF.md says it keeps the Hertz
    stiffness and the tangential response; the tolerance it states is 0.5 % on the rebound
    v_t, the spin, the largest |F_T|, h_max and F_max."""
    gamma = F_L / (4.0 * math.pi * R)
    fix = (f"pair_style zero 1e-6\npair_coeff * *\nfix w all wall/gran granular dmt "
           f"{2.0 * E_STAR!r} 0.0 0.0 {gamma!r} damping viscoelastic tangential mindlin/force "
           f"{8.0 * G_EFF!r} 0.0 {MU} zplane 0.0 NULL\n")
    got = scenes.wall(lmp, "AnD", 1.0, 1.0, granular=fix)
    ref = simulate(adhfit, plane_path, "AnD", 1.0, 1.0)
    reb, b, u = ref["rebound"], ref["points"]["B"], ref["points"]["U"]
    for what, a, x in [("rebound v_t", got["v_t"], reb["v_t"]),
                       ("spin", got["omega"], reb["omega"]),
                       ("largest |F_T|", got["f_t_peak"], abs(b["f_t"])),
                       ("h_max", got["h_u"], u["h"]), ("F_max", got["f_u"], u["f_n"])]:
        check(f"wall dmt + mindlin/force against AnD: {what} within 0.5 %", rel(a, x) <= 5e-3,
              f"{a:.6e} vs {x:.6e}")


def restarts_and_single(lmp, tmp):
    """A restart in mid-contact changes nothing; compute pair/local reads the pair's force
    (persistence.py)."""
    for kind in ["pair", "wall"]:
        one, two, n1, n2 = persistence.restart(lmp, tmp, kind)
        worst = max(abs(two[k] - one[k]) / abs(one[k]) if one[k] != 0.0 else abs(two[k])
                    for k in one)
        check(f"restart of the {kind} contact after {n1} of {n1 + n2} steps (AD2, oblique): "
              f"the same end state", worst <= 1e-12, f"largest relative difference {worst:.1e}")
    rows = persistence.single(lmp)
    off, ordered, codes = persistence.single_mismatches(rows)
    check("single(): compute pair/local gives the applied normal force", not off,
          f"{len(rows)} steps in range, differing away from transitions: {off}")
    check("single(): branch codes approach -> loading -> unloading -> detachment",
          ordered and codes == [0.0, 1.0, 2.0, 3.0], f"codes seen {codes}")


def user_path(lmp, adhfit, tmp):
    """fit -> export -> lmp -in: the shipped curves fitted, the report exported with the
    scenario, and LAMMPS running the exported self-check, whose e_N must be adhfit's."""
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))))
    sc = os.path.join(root, "data/scenarios/paper_silica.toml")
    curves = [os.path.join(root, f"data/curves/silica_{x}.csv") for x in ["0.5uN", "1uN", "2uN"]]
    fit = os.path.join(tmp, "fit.json")
    subprocess.run([adhfit, "fit", *curves, "--scenario", sc, "--free", "a_F0,F_L,k_H,E_star",
                    "--output", fit], check=True, capture_output=True)
    out = os.path.join(tmp, "export")
    subprocess.run([adhfit, "export", "lammps", fit, "--scenario", sc, "--output", out,
                    "--samples", "2", "--seed", "3"], check=True, capture_output=True)
    text = open(os.path.join(out, "in.check")).read()
    log = lmp.run(f"variable adhfit_plugin index {lmp.plugin}\n" + text, cwd=out)
    expect = float(log.split("adhfit expects e_N = ")[1].split()[0])
    got = float(log.split("LAMMPS gives   e_N = ")[1].split()[0])
    check("fit -> export -> lmp -in in.check", abs(got - expect) <= 2e-3,
          f"LAMMPS e_N {got:.6f}, adhfit {expect:.6f}")


if __name__ == "__main__":
    sys.exit(main())
