"""nanite's fits of JPK spot3-0192 with contact-point weighting (`weight_cp`), as the reference
values of `tests/it/weight_cp.rs` (`adhfit fit --weight-cp DIST_M`).

nanite 4.2.3 multiplies each residual by its `compute_contact_point_weights` (nanite.model.
residuals): w = min(|x - cp| / weight_cp, 1), x the tip position and cp the contact point of
the parameters being evaluated (the weights follow the fit). Set-up as
`scripts/nanite_tip_reference.py`'s `fits`: the whole approach (segment 0, range_x = [0, 0]),
x axis the tip position (compute_tip_position), the force offset corrected first
(correct_force_offset), E, the contact point and the baseline free, nu = 0.5 fixed; the
paraboloid `hertz_para` (R = 10 um) at weight_cp = 5e-7 m (the residual function's default)
and 1e-6 m (nanite's fit default, FP_DEFAULT), and the cone `hertz_cone` (half-opening angle
30 degrees) at 1e-6 m. Written per case: nanite's E [Pa], contact point [m] and baseline [N],
and the minimum of the same weighted sum of squares found independently: scipy's
Levenberg-Marquardt (finite differences) at tight tolerances on the sum written out here
(F = k E g(max(c - x, 0)) + f0, g = delta^1.5 or delta^2, k = (4/3) sqrt(R)/(1 - nu^2) or
(2/pi) tan(alpha)/(1 - nu^2), each residual times min(|x - c|/d, 1)) from nanite's solution
and from 8 starts spread over the contact points around it, the lowest kept.

Run: python scripts/nanite_weight_reference.py OUTPUT.json (with nanite 4.2.3 installed)
"""

from __future__ import annotations

import importlib.metadata
import json
import math
import pathlib
import sys
from typing import Any

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from nanite_tip_reference import FILE, POISSON, RADIUS, nanite_fit  # noqa: E402


def weighted(tip: Any, force: Any, k: float, power: float, d: float, p: tuple) -> Any:
    """The weighted residuals at (E, c, f0): (k E max(c - x, 0)^power + f0 - F) w."""
    import numpy as np

    e, c, f0 = p
    model = k * e * np.clip(c - tip, 0.0, None) ** power + f0
    w = np.minimum(np.abs(tip - c) / d, 1.0)
    return (model - force) * w


def minimum(tip: Any, force: Any, k: float, power: float, d: float, start: tuple) -> dict:
    """The lowest weighted sum of squares from `start` (nanite's solution) and 8 starts
    with the contact point moved by up to +-200 nm (E and f0 from the start)."""
    import numpy as np
    from scipy.optimize import least_squares  # type: ignore[import-untyped]

    e0, c0, f00 = start
    scale = 1.0 / float(np.std(force))

    def run(c_start: float) -> tuple[float, tuple]:
        def res(q: Any) -> Any:
            p = (q[0] * e0, c_start + q[1] * 1e-7, f00 + q[2] * 1e-10)
            return weighted(tip, force, k, power, d, p) * scale

        fit = least_squares(
            res,
            [1.0, 0.0, 0.0],
            method="lm",
            xtol=1e-15,
            ftol=1e-15,
            gtol=1e-15,
            max_nfev=20000,
        )
        p = (fit.x[0] * e0, c_start + fit.x[1] * 1e-7, f00 + fit.x[2] * 1e-10)
        return float(np.sum(weighted(tip, force, k, power, d, p) ** 2)), p

    runs = [run(c) for c in [c0] + [c0 + s * 50e-9 for s in (-4, -3, -2, -1, 1, 2, 3, 4)]]
    ss, best = min(runs, key=lambda r: r[0])
    at_nanite = float(np.sum(weighted(tip, force, k, power, d, start) ** 2))
    return {
        "sum_of_squares_n2": at_nanite,
        "minimum_youngs_modulus_pa": best[0],
        "minimum_contact_point_m": best[1],
        "minimum_baseline_n": best[2],
        "minimum_sum_of_squares_n2": ss,
    }


def main() -> None:
    nu2 = 1.0 - POISSON**2
    cone = 2 / math.pi * math.tan(math.radians(30.0)) / nu2
    cases = [
        ("paraboloid", "hertz_para", {"R": RADIUS}, 4 / 3 * RADIUS**0.5 / nu2, 1.5, 5e-7),
        ("paraboloid", "hertz_para", {"R": RADIUS}, 4 / 3 * RADIUS**0.5 / nu2, 1.5, 1e-6),
        ("cone", "hertz_cone", {"alpha": 30.0}, cone, 2.0, 1e-6),
    ]
    out = []
    for shape, key, fixed, k, power, d in cases:
        tip, force, values, success = nanite_fit(key, fixed, d)
        e, c, f0 = values
        best = minimum(tip, force, k, power, d, values)
        out.append(
            {
                "tip": shape,
                "model_key": key,
                "fixed": fixed,
                "weight_cp_m": d,
                "success": success,
                "points": int(tip.size),
                "youngs_modulus_pa": e,
                "contact_point_m": c,
                "baseline_n": f0,
                **best,
            }
        )
    doc = {
        "file": pathlib.Path(FILE).name,
        "made_by": "scripts/nanite_weight_reference.py",
        "nanite": importlib.metadata.version("nanite"),
        "scipy": importlib.metadata.version("scipy"),
        "afmformats": importlib.metadata.version("afmformats"),
        "settings": {
            "poisson_ratio": POISSON,
            "segment": 0,
            "x_axis": "tip position",
            "preprocessing": ["compute_tip_position", "correct_force_offset"],
            "range_x": [0, 0],
        },
        "fits": out,
    }
    pathlib.Path(sys.argv[1]).write_text(json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main()
