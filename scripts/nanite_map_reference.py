"""nanite's Hertz fit of every curve of a file (a JPK map, an AFM Workshop curve or map, any
file afmformats reads), as the reference values of a test.

nanite's `hertz_para` model on the approach segment (segment 0), x axis the tip position
(compute_tip_position), the force offset corrected first (correct_force_offset), E, the
contact point and the baseline free, R and nu fixed, uniform weights (weight_cp = 0), the
whole approach (range_x = [0, 0]): the fit `adhfit fit MAP --batch --radius R --poisson NU
--free E` makes with its default settings (hertz on the approach, the contact point and the
baseline free). Writes JSON with the settings, the versions and, per curve index, nanite's E
[Pa], contact point [m] (tip position), baseline [N] and sum of squares [N^2], and the
minimum of the same sum of squares on nanite's points: scipy's Levenberg-Marquardt at
machine-precision tolerances started from nanite's solution and from 24 independent starts
spread over the contact points, the lowest kept (`minimum_*`, with `nanite_at_minimum`).
lmfit stops at its default tolerances, which on these curves can be a few tenths of a
percent in E short of the minimum (a larger sum of squares), or on a flat stretch away from
it: the minimum is the value both fits aim at.

Run: python scripts/nanite_map_reference.py FILE OUTPUT.json [--radius 10e-6] [--poisson 0.5]
[--spring-constant K] [--sensitivity S] (afmformats' meta_override, for files that lack the
calibration; both are recorded in the output's settings)
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import pathlib
from typing import Any, Callable, Optional

Shape = Optional[Callable[[Any], Any]]


def shape_of(shape: Shape, delta: Any) -> Any:
    """The model's shape function g(delta) at indentations delta >= 0 (F = k E g): the
    paraboloid's delta^1.5 where `shape` is None."""
    return delta**1.5 if shape is None else shape(delta)


def polish(
    tip: Any, force: Any, start: tuple[float, float, float], k: float, shape: Shape = None
) -> Any:
    """scipy's Levenberg-Marquardt on the Hertz sum of squares
    sum (k E g(max(c - tip, 0)) + f0 - F)^2, g(d) = d^1.5 unless `shape` says otherwise, from
    `start` (E, c, f0), in scaled coordinates, at machine-precision tolerances: (E, c, f0, sum
    of squares)."""
    import numpy as np
    from scipy.optimize import least_squares  # type: ignore[import-untyped]

    e0, c0, f00 = start
    e0 = e0 if e0 > 0 else 1.0
    scale = 1.0 / max(float(np.std(force)), 1e-30)

    def model(e: float, c: float, f0: float) -> Any:
        return k * e * shape_of(shape, np.clip(c - tip, 0.0, None)) + f0 - force

    def residuals(p: Any) -> Any:
        return model(p[0] * e0, c0 + p[1] * 1e-6, f00 + p[2] * 1e-9) * scale

    fit = least_squares(
        residuals, [1.0, 0.0, 0.0], method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=100000
    )
    e, c, f0 = fit.x[0] * e0, c0 + fit.x[1] * 1e-6, f00 + fit.x[2] * 1e-9
    return e, c, f0, float(np.sum(model(e, c, f0) ** 2))


def linear_start(
    tip: Any, force: Any, c: float, k: float, shape: Shape = None
) -> tuple[float, float, float]:
    """E and f0 by linear least squares at a fixed contact point c (the model is linear in
    both): a start for `polish` independent of nanite's."""
    import numpy as np

    a = np.column_stack([k * shape_of(shape, np.clip(c - tip, 0.0, None)), np.ones_like(tip)])
    (e, f0), *_ = np.linalg.lstsq(a, force, rcond=None)
    return float(e), c, float(f0)


def minimum(
    tip: Any, force: Any, start: tuple[float, float, float], k: float, shape: Shape = None
) -> dict[str, Any]:
    """The minimum of the Hertz sum of squares on these points: polished from `start`
    (nanite's solution) and from 24 independent starts (contact points spread over the tip
    positions, E and f0 by linear least squares there), the lowest kept; with the sum of
    squares at `start` and whether nanite's solution is that minimum (its sum of squares
    within 1e-6 of it; lmfit can also stop on a flat stretch, e.g. a contact point beyond
    the data, where E does not change the model)."""
    import numpy as np

    e0, c0, f00 = start
    k_model = k * e0 * shape_of(shape, np.clip(c0 - tip, 0.0, None)) + f00 - force
    at_start = float(np.sum(k_model**2))
    lo, hi = float(np.min(tip)), float(np.max(tip))
    grid = np.linspace(lo, hi, 26)[1:-1]
    starts = [start] + [linear_start(tip, force, c, k, shape) for c in grid]
    best = min((polish(tip, force, s, k, shape) for s in starts), key=lambda r: r[3])
    return {
        "start_sum_of_squares_n2": at_start,
        "minimum_youngs_modulus_pa": float(best[0]),
        "minimum_contact_point_m": float(best[1]),
        "minimum_sum_of_squares_n2": float(best[3]),
        "nanite_at_minimum": bool(at_start <= best[3] * (1.0 + 1e-6)),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("map", type=pathlib.Path)
    ap.add_argument("output", type=pathlib.Path)
    ap.add_argument("--radius", type=float, default=10e-6)
    ap.add_argument("--poisson", type=float, default=0.5)
    ap.add_argument("--spring-constant", type=float, default=None)
    ap.add_argument("--sensitivity", type=float, default=None)
    args = ap.parse_args()
    override = {}
    if args.spring_constant is not None:
        override["spring constant"] = args.spring_constant
    if args.sensitivity is not None:
        override["sensitivity"] = args.sensitivity
    import nanite

    curves = []
    for index, idnt in enumerate(nanite.load_group(str(args.map), meta_override=override or None)):
        idnt.apply_preprocessing(["compute_tip_position", "correct_force_offset"])
        params = idnt.get_initial_fit_parameters(model_key="hertz_para")
        params["R"].set(value=args.radius, vary=False)
        params["nu"].set(value=args.poisson, vary=False)
        idnt.fit_model(
            model_key="hertz_para",
            params_initial=params,
            weight_cp=0,
            segment=0,
            range_type="absolute",
            range_x=[0, 0],
            x_axis="tip position",
            y_axis="force",
        )
        fp = idnt.fit_properties
        fitted = fp["params_fitted"]
        e, c, f0 = (float(fitted[n].value) for n in ("E", "contact_point", "baseline"))
        approach = idnt["segment"] == 0
        k = 4.0 / 3.0 / (1.0 - args.poisson**2) * args.radius**0.5
        best = minimum(idnt["tip position"][approach], idnt["force"][approach], (e, c, f0), k)
        curves.append(
            {
                "index": index,
                "success": bool(fp.get("success", False)),
                "points": int(approach.sum()),
                "youngs_modulus_pa": e,
                "contact_point_m": c,
                "baseline_n": f0,
                "sum_of_squares_n2": best.pop("start_sum_of_squares_n2"),
                **best,
            }
        )
    out = {
        "file": args.map.name,
        "made_by": "scripts/nanite_map_reference.py",
        "nanite": importlib.metadata.version("nanite"),
        "scipy": importlib.metadata.version("scipy"),
        "afmformats": importlib.metadata.version("afmformats"),
        "settings": {
            "model_key": "hertz_para",
            "radius_m": args.radius,
            "poisson_ratio": args.poisson,
            "segment": 0,
            "x_axis": "tip position",
            "preprocessing": ["compute_tip_position", "correct_force_offset"],
            "weight_cp": 0,
            "range_x": [0, 0],
            "meta_override": override,
        },
        "curves": curves,
    }
    args.output.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
