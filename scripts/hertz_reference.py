"""Independent Hertz fit of the shipped real curve, for tests/it/probe.rs.

Reads data/afm/force-save-example.tab with numpy alone (not adhfit), takes the approach
segment, computes the tip position as nanite does (height (measured) + force / spring
constant), and fits nanite's paraboloidal Hertz model

    F(tip) = (4/3) E / (1 - nu^2) sqrt(R) delta^{3/2} + f0,  delta = max(c - tip, 0),

with free E, contact point c (tip coordinates) and baseline f0, R = 5 um, nu = 0.5, by
scipy's Levenberg-Marquardt with tolerances at machine precision. Uniform weights: the
same minimiser as adhfit's sigma-weighted least squares on one curve.

Writes data/afm/force-save-example.hertz.json. Run: python scripts/hertz_reference.py
(numpy, scipy).
"""

from __future__ import annotations

import json
import pathlib

import numpy as np
from scipy.optimize import least_squares

ROOT = pathlib.Path(__file__).resolve().parent.parent
TAB = ROOT / "data/afm/force-save-example.tab"
OUT = ROOT / "data/afm/force-save-example.hertz.json"
RADIUS_M = 5e-6
POISSON = 0.5


def read_tab(path: pathlib.Path) -> tuple[dict, np.ndarray, list[str]]:
    """Metadata, data rows and column names of an afmformats .tab file."""
    lines = path.read_text().splitlines()
    begin = lines.index("# BEGIN METADATA")
    end = lines.index("# END METADATA")
    meta = json.loads("\n".join(line[2:] for line in lines[begin + 1 : end]))
    header = [line for line in lines if line.startswith("#")][-1]
    names = [n.strip() for n in header[1:].split("\t")]
    rows = [line for line in lines if line and not line.startswith("#")]
    data = np.array([[float(x) for x in r.split("\t")] for r in rows])
    return meta, data, names


def main() -> None:
    meta, data, names = read_tab(TAB)
    col = {n: i for i, n in enumerate(names)}
    k = meta["spring constant"]
    approach = data[:, col["segment"]] == 0
    force = data[approach, col["force"]]
    tip = data[approach, col["height (measured)"]] + force / k
    e_star_factor = 4.0 / 3.0 / (1.0 - POISSON**2) * np.sqrt(RADIUS_M)

    def residuals(p: np.ndarray) -> np.ndarray:
        e, c, f0 = p[0] * 100.0, p[1] * 1e-6, p[2] * 1e-9
        delta = np.clip(c - tip, 0.0, None)
        return (e_star_factor * e * delta**1.5 + f0 - force) * 1e10

    # Start: contact where the force leaves the baseline by 10 % of its range.
    f0 = np.median(force[: len(force) // 5])
    c0 = tip[np.argmax(force > f0 + 0.1 * (force.max() - f0))]
    fit = least_squares(
        residuals,
        [3.0, c0 * 1e6, f0 * 1e9],
        method="lm",
        xtol=1e-15,
        ftol=1e-15,
        gtol=1e-15,
        max_nfev=100000,
    )
    e, c, f0 = fit.x[0] * 100.0, fit.x[1] * 1e-6, fit.x[2] * 1e-9
    out = {
        "source": "scripts/hertz_reference.py (numpy + scipy.optimize.least_squares, lm)",
        "model": "F = 4/3 E/(1-nu^2) sqrt(R) max(c - tip, 0)^1.5 + f0, tip = height (measured) + F/k",
        "radius_m": RADIUS_M,
        "poisson_ratio": POISSON,
        "spring_constant_n_m": k,
        "points": int(approach.sum()),
        "youngs_modulus_pa": e,
        "contact_point_tip_m": c,
        "baseline_n": f0,
        "rms_n": float(np.sqrt(np.mean((fit.fun / 1e10) ** 2))),
        "status": int(fit.status),
    }
    OUT.write_text(json.dumps(out, indent=2) + "\n")
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
