"""nanite's `smooth_height` on JPK spot3-0192, as the reference values of
`tests/it/smooth_height.rs` (`adhfit fit --smooth-height`).

nanite 4.2.3's preprocessing ["compute_tip_position", "correct_force_offset", "smooth_height"]:
the tip position of each segment made monotonic by `smooth_axis_monotone` (a median filter of
15 points, doubled while the gradient changes sign, equal neighbours spread). Written: the
smoothed tip position of every point (approach then retract) and how many points it moved, the
final window of each segment (from nanite's DoubledSmoothingWindowWarning messages), and
nanite's Hertz fit of the smoothed approach as `scripts/nanite_tip_reference.py` sets it up
(`hertz_para`, R = 10 um, nu = 0.5, E, the contact point and the baseline free, the whole
approach, weight_cp = 0).

Run: python scripts/nanite_smooth_reference.py OUTPUT.json (with nanite 4.2.3 installed)
"""

from __future__ import annotations

import importlib.metadata
import json
import pathlib
import re
import sys
import warnings

FILE = "data/jpk/fmt-jpk-fd_spot3-0192.jpk-force"


def main() -> None:
    import nanite
    import numpy as np
    from nanite import smooth

    root = pathlib.Path(__file__).resolve().parent.parent
    idnt = nanite.load_group(str(root / FILE))[0]
    idnt.apply_preprocessing(["compute_tip_position", "correct_force_offset"])
    raw = np.asarray(idnt["tip position"]).copy()
    segment = np.asarray(idnt["segment"])
    windows = []
    for s in (0, 1):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            smooth.smooth_axis_monotone(raw[segment == s])
        sizes = [
            int(m.group(1))
            for w in caught
            if (m := re.search(r"window` size to (\d+)", str(w.message)))
        ]
        windows.append(sizes[-1] if sizes else 15)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        idnt.apply_preprocessing(["compute_tip_position", "correct_force_offset", "smooth_height"])
    smoothed = np.asarray(idnt["tip position"]).copy()
    params = idnt.get_initial_fit_parameters(model_key="hertz_para")
    params["R"].set(value=10e-6, vary=False)
    params["nu"].set(value=0.5, vary=False)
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
    fitted = idnt.fit_properties["params_fitted"]
    doc = {
        "file": pathlib.Path(FILE).name,
        "made_by": "scripts/nanite_smooth_reference.py",
        "nanite": importlib.metadata.version("nanite"),
        "scipy": importlib.metadata.version("scipy"),
        "afmformats": importlib.metadata.version("afmformats"),
        "preprocessing": ["compute_tip_position", "correct_force_offset", "smooth_height"],
        "approach_points": int(np.sum(segment == 0)),
        "approach_window": windows[0],
        "retract_window": windows[1],
        "changed_points": int(np.sum(raw != smoothed)),
        "smoothed_tip_position_m": [float(x) for x in smoothed],
        "fit": {
            "model_key": "hertz_para",
            "radius_m": 10e-6,
            "poisson_ratio": 0.5,
            "youngs_modulus_pa": float(fitted["E"].value),
            "contact_point_m": float(fitted["contact_point"].value),
            "success": bool(idnt.fit_properties.get("success", False)),
        },
    }
    pathlib.Path(sys.argv[1]).write_text(json.dumps(doc) + "\n")


if __name__ == "__main__":
    main()
