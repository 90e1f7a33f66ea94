"""nanite's fits of JPK spot3-0192 with its sharp and spherical tip models, as the reference
values of `tests/it/tips.rs` (`adhfit fit --tip ...`).

nanite 4.2.3's `hertz_cone` (half-opening angle 30 degrees), `hertz_pyr3s` (face angle 20
degrees: nanite's own test settings) and `sneddon_spher_approx` (R = 10 um), and
`hertz_para` at R = 10 um for comparison, each on the whole approach (segment 0, range_x =
[0, 0]), x axis the tip position (compute_tip_position), the force offset corrected first
(correct_force_offset), E, the contact point and the baseline free, nu = 0.5 fixed,
uniform weights (weight_cp = 0): the set-up of `adhfit fit FILE --tip SHAPE ... --poisson
0.5 --free E` (the contact point and the baseline free). Written per model: nanite's E [Pa],
contact point [m], baseline [N], and the minimum of the same sum of squares on the same
points (scipy, from nanite's solution and 24 independent starts:
`nanite_map_reference.minimum`) with each law written out here: F = k E g(delta) with
k = (2/pi) tan(alpha)/(1 - nu^2), g = delta^2 (cone; Sneddon 1965); k = 0.8887 tan(alpha)/(1 -
nu^2), g = delta^2 (three-sided pyramid; Bilodeau 1992); k = (4/3) sqrt(R)/(1 - nu^2) and
nanite's series g = delta^1.5 (1 - delta/(10R) - delta^2/(840R^2) + 11 delta^3/(15120R^3) +
1357 delta^4/(6652800R^4)) for the sphere, whose truncation is of order (delta/R)^5, below
1e-6 here. The four-sided pyramid (k = 0.7453 tan(alpha)/(1 - nu^2), Bilodeau 1992), which
nanite lacks, is given by its minimum alone.

`nanite_tests` repeats nanite's own test cases of the same file (tests/test_model_hertz_cone.py,
test_model_hertz_pyramid_three.py, test_model_hertz_parabol.py,
test_model_sneddon_spherical_approximation.py): the approach cropped to its last 3 (n - idp)
points (idp nanite's contact-point estimate), the baseline held at 0 after
correct_force_offset, E started at 300 kPa, no weights; with the cropped points' range of tip
positions (`adhfit fit --range LO:HI --baseline fixed`) and nanite's E and contact point.

Run: python scripts/nanite_tip_reference.py OUTPUT.json (with nanite 4.2.3 installed)
"""

from __future__ import annotations

import importlib.metadata
import json
import math
import pathlib
import sys
from typing import Any

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from nanite_map_reference import minimum  # noqa: E402

FILE = "data/jpk/fmt-jpk-fd_spot3-0192.jpk-force"
POISSON = 0.5
RADIUS = 10e-6


def sphere_series(delta: Any) -> Any:
    """nanite's `sneddon_spher_approx` shape function at R = RADIUS."""
    x = delta / RADIUS
    return delta**1.5 * (1 - x / 10 - x**2 / 840 + 11 * x**3 / 15120 + 1357 * x**4 / 6652800)


def squared(delta: Any) -> Any:
    """A cone's and a pyramid's shape function delta^2."""
    return delta**2


def nanite_fit(
    key: str, fixed: dict[str, float], weight_cp: float = 0
) -> tuple[Any, Any, tuple[float, ...], bool]:
    """nanite's fit of model `key` with the parameters `fixed` held (and contact-point
    weighting `weight_cp` [m], none by default): the approach's tip positions and forces, (E,
    contact point, baseline), success."""
    import nanite
    import numpy as np

    root = pathlib.Path(__file__).resolve().parent.parent
    idnt = nanite.load_group(str(root / FILE))[0]
    idnt.apply_preprocessing(["compute_tip_position", "correct_force_offset"])
    params = idnt.get_initial_fit_parameters(model_key=key)
    params["nu"].set(value=POISSON, vary=False)
    for name, value in fixed.items():
        params[name].set(value=value, vary=False)
    idnt.fit_model(
        model_key=key,
        params_initial=params,
        weight_cp=weight_cp,
        segment=0,
        range_type="absolute",
        range_x=[0, 0],
        x_axis="tip position",
        y_axis="force",
    )
    fp = idnt.fit_properties
    fitted = fp["params_fitted"]
    values = tuple(float(fitted[n].value) for n in ("E", "contact_point", "baseline"))
    approach = np.asarray(idnt["segment"]) == 0
    tip = np.asarray(idnt["tip position"])[approach]
    force = np.asarray(idnt["force"])[approach]
    return tip, force, values, bool(fp.get("success", False))


def nanite_test(module: str, fixed: dict[str, float]) -> dict[str, Any]:
    """nanite's test case of model module `module` (nanite.model.model_*) with `fixed`: the
    cropped range of tip positions, the points in it, E, the contact point, the offset
    subtracted."""
    import importlib

    import lmfit
    import nanite
    import numpy as np

    root = pathlib.Path(__file__).resolve().parent.parent
    ar = nanite.IndentationGroup(str(root / FILE))[0]
    raw = np.array(ar["force"], copy=True)
    ar.apply_preprocessing(["compute_tip_position", "correct_force_offset"])
    idp = ar.estimate_contact_point_index()
    approach = ar["segment"] == 0
    x = np.asarray(ar["tip position"])[approach]
    y = np.asarray(ar["force"])[approach]
    distcp = x.shape[0] - idp
    x, y = x[-3 * distcp :], y[-3 * distcp :]
    params = lmfit.Parameters()
    params.add("contact_point", value=float(x[0]))
    params.add("baseline", value=0, vary=False)
    params.add("E", value=300e3, min=0)
    params.add("nu", value=0.5, vary=False)
    for name, value in fixed.items():
        params.add(name, value=value, vary=False)
    model = importlib.import_module(f"nanite.model.{module}")
    # nanite's tests: params["contact_point"] = x[idp] of the uncropped approach.
    params["contact_point"].set(value=float(np.asarray(ar["tip position"])[approach][idp]))
    fit = lmfit.minimize(model.residual, params, args=(x, y, False))
    return {
        "model": module,
        "fixed": fixed,
        "range_m": [float(np.min(x)), float(np.max(x))],
        "points": int(x.size),
        "offset_n": float(np.mean(raw[:idp]) - 0.0) if idp else float(raw[0]),
        "youngs_modulus_pa": float(fit.params["E"].value),
        "contact_point_m": float(fit.params["contact_point"].value),
        "success": bool(fit.success),
    }


def main() -> None:
    nu2 = 1.0 - POISSON**2
    tan = lambda deg: math.tan(math.radians(deg))  # noqa: E731
    cases = [
        ("paraboloid", "hertz_para", {"R": RADIUS}, 4 / 3 * RADIUS**0.5 / nu2, None),
        ("sphere", "sneddon_spher_approx", {"R": RADIUS}, 4 / 3 * RADIUS**0.5 / nu2, sphere_series),
        ("cone", "hertz_cone", {"alpha": 30.0}, 2 / math.pi * tan(30.0) / nu2, squared),
        ("pyramid3", "hertz_pyr3s", {"alpha": 20.0}, 0.8887 * tan(20.0) / nu2, squared),
    ]
    out = []
    tip = force = None
    for shape, key, fixed, k, g in cases:
        tip, force, start, success = nanite_fit(key, fixed)
        best = minimum(tip, force, start, k, g)
        out.append(
            {
                "tip": shape,
                "model_key": key,
                "fixed": fixed,
                "success": success,
                "points": int(tip.size),
                "youngs_modulus_pa": start[0],
                "contact_point_m": start[1],
                "baseline_n": start[2],
                "sum_of_squares_n2": best.pop("start_sum_of_squares_n2"),
                **best,
            }
        )
    # The four-sided pyramid: nanite has no model; the three-sided one's solution starts it.
    e3, c3, f3 = out[-1]["youngs_modulus_pa"], out[-1]["contact_point_m"], out[-1]["baseline_n"]
    k4 = 0.7453 * tan(20.0) / nu2
    best = minimum(tip, force, (e3 * 0.8887 / 0.7453, c3, f3), k4, squared)
    best.pop("start_sum_of_squares_n2")
    best.pop("nanite_at_minimum")
    out.append({"tip": "pyramid4", "fixed": {"alpha": 20.0}, "points": int(tip.size), **best})
    doc = {
        "file": pathlib.Path(FILE).name,
        "made_by": "scripts/nanite_tip_reference.py",
        "nanite": importlib.metadata.version("nanite"),
        "scipy": importlib.metadata.version("scipy"),
        "afmformats": importlib.metadata.version("afmformats"),
        "settings": {
            "poisson_ratio": POISSON,
            "segment": 0,
            "x_axis": "tip position",
            "preprocessing": ["compute_tip_position", "correct_force_offset"],
            "weight_cp": 0,
            "range_x": [0, 0],
        },
        "fits": out,
        "nanite_tests": [
            nanite_test("model_conical_indenter", {"alpha": 30.0}),
            nanite_test("model_hertz_three_sided_pyramid", {"alpha": 20.0}),
            nanite_test("model_hertz_paraboloidal", {"R": 40e-9}),
            nanite_test("model_sneddon_spherical_approximation", {"R": 40e-9}),
        ],
    }
    pathlib.Path(sys.argv[1]).write_text(json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main()
