"""Side-by-side timing of nanite's and adhfit's Hertz fit on the shipped real JPK curves.

The same points and the same model on both sides: the approach segment of each file, tip
position = height (measured) + force / spring constant, and nanite's paraboloidal Hertz model

    F = 4/3 E / (1 - nu^2) sqrt(R) max(c - tip, 0)^{3/2} + f0,   R = 5 um, nu = 0.5,

with E, the contact point c and the baseline f0 free, uniform weights (nanite's contact-point
weighting off, weight_cp = 0, so that both minimise the same sum of squares). The curves are
the three adhfit's bench fits (2000, 6000 and 10 000 approach points; src/bench/hertz.rs):

    data/jpk/fmt-jpk-fd_spot3-0192.jpk-force                        2000
    data/jpk/force-save-example.jpk-force                           6000
    data/jpk/fmt-jpk-fd_flipsign_2015.05.22-15.31.49.352.jpk-force  10000

What is timed is the fit call alone, never process start-up: nanite's
`Indentation.fit_model` (lmfit's Levenberg-Marquardt, nanite's default tolerances), its cache
cleared before each call, median of --repeats calls after the file is read and preprocessed
(compute_tip_position, correct_force_offset) and the start guessed once; adhfit's figure is
the median of the fit call that `adhfit bench --hertz-only` measures (bench.json `hertz`,
`time_s`), the objective built once as `adhfit fit FILE --radius 5e-6 --poisson 0.5 --model
hertz --free E` builds it. Both run in each of --rounds rounds, one after the other; the
result is the median over the rounds. The fitted moduli are compared too, and both against
the minimum of the same sum of squares on nanite's points (scipy's Levenberg-Marquardt at
machine-precision tolerances started from nanite's solution, untimed), which says which fit
reached it.

Writes JSON (--output) with, per size, both medians, the ratio nanite / adhfit, whether it
meets issue 15's target (adhfit at least 3x faster) and the relative difference of E. Without
nanite it says so and exits 0 (install: pip install nanite afmformats).

Run: python scripts/nanite_compare.py [--adhfit PATH] [--output FILE.json]
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import os
import pathlib
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    # Imported where used: without nanite (and its numpy) the script only says it skips.
    import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
DATA = ROOT / "data" / "jpk"
RADIUS_M = 5e-6
POISSON = 0.5
# Issue 15: adhfit's fit call at least this many times faster than nanite's.
TARGET_RATIO = 3.0
# (file under data/jpk, approach points), as src/bench/hertz.rs lists them.
CURVES: list[tuple[str, int]] = [
    ("fmt-jpk-fd_spot3-0192.jpk-force", 2000),
    ("force-save-example.jpk-force", 6000),
    ("fmt-jpk-fd_flipsign_2015.05.22-15.31.49.352.jpk-force", 10000),
]


@dataclass
class NaniteFit:
    """One curve's nanite fit: median time of the fit call, the fitted values, and the
    minimum of the same sum of squares on nanite's points found by an independent fit.
    """

    points: int
    median_s: float
    youngs_modulus_pa: float
    contact_point_m: float
    reference_youngs_modulus_pa: float


@dataclass
class AdhfitFit:
    """One curve's adhfit fit, as `adhfit bench --hertz-only` reports it."""

    points: int
    median_s: float
    youngs_modulus_pa: float
    contact_point_m: float
    iterations: int


def nanite_fit(nanite: Any, path: pathlib.Path, repeats: int) -> NaniteFit:
    """Times nanite's fit of the approach of `path` (median of `repeats` calls)."""
    import numpy as np

    idnt = nanite.load_group(str(path))[0]
    idnt.apply_preprocessing(["compute_tip_position", "correct_force_offset"])
    params = idnt.get_initial_fit_parameters(model_key="hertz_para")
    params["R"].set(value=RADIUS_M, vary=False)
    params["nu"].set(value=POISSON, vary=False)
    settings = dict(
        model_key="hertz_para",
        params_initial=params,
        weight_cp=0,
        segment=0,
        range_type="absolute",
        range_x=[0, 0],
        x_axis="tip position",
        y_axis="force",
    )
    times = []
    for _ in range(repeats):
        # Drop the previous result (and its hash), or fit_model returns it without fitting.
        idnt.fit_properties.reset()
        start = time.perf_counter()
        idnt.fit_model(**settings)
        times.append(time.perf_counter() - start)
    fp = idnt.fit_properties
    if not fp.get("success", False):
        raise RuntimeError(f"{path.name}: nanite's fit did not succeed")
    fitted = fp["params_fitted"]
    approach = idnt["segment"] == 0
    e, c = float(fitted["E"].value), float(fitted["contact_point"].value)
    reference = reference_modulus(
        np.asarray(idnt["tip position"][approach], dtype=float),
        np.asarray(idnt["force"][approach], dtype=float),
        (e, c, float(fitted["baseline"].value)),
    )
    return NaniteFit(
        points=int(approach.sum()),
        median_s=statistics.median(times),
        youngs_modulus_pa=e,
        contact_point_m=c,
        reference_youngs_modulus_pa=reference,
    )


def reference_modulus(
    tip: np.ndarray, force: np.ndarray, start: tuple[float, float, float]
) -> float:
    """E [Pa] at the minimum of the Hertz sum of squares on these points, by scipy's
    Levenberg-Marquardt at machine-precision tolerances from `start` (E, c, f0), in scaled
    coordinates (as scripts/hertz_reference.py): which of the two fits reached it."""
    import numpy as np
    from scipy.optimize import least_squares  # type: ignore[import-untyped]

    e0, c0, f00 = start
    k = 4.0 / 3.0 / (1.0 - POISSON**2) * np.sqrt(RADIUS_M)
    scale = 1.0 / max(float(np.std(force)), 1e-30)

    def residuals(p: np.ndarray) -> np.ndarray:
        e, c, f0 = p[0] * e0, c0 + p[1] * 1e-6, f00 + p[2] * 1e-9
        delta = np.clip(c - tip, 0.0, None)
        return np.asarray((k * e * delta**1.5 + f0 - force) * scale)

    fit = least_squares(
        residuals,
        [1.0, 0.0, 0.0],
        method="lm",
        xtol=1e-15,
        ftol=1e-15,
        gtol=1e-15,
        max_nfev=100000,
    )
    return float(fit.x[0] * e0)


def adhfit_fits(adhfit: pathlib.Path) -> tuple[dict[str, AdhfitFit], dict[str, Any]]:
    """Runs `adhfit bench --hertz-only`; its fits by file, and the whole bench.json."""
    with tempfile.TemporaryDirectory(prefix="nanite-compare-") as tmp:
        out = pathlib.Path(tmp) / "report"
        run = subprocess.run(
            [str(adhfit), "bench", "--hertz-only", "--output", str(out)],
            capture_output=True,
            text=True,
        )
        if run.returncode != 0:
            sys.exit(f"{adhfit} bench --hertz-only failed:\n{run.stderr}")
        report = json.loads((out / "bench.json").read_text())
    fits = {
        h["file"]: AdhfitFit(
            points=int(h["points"]),
            median_s=float(h["time_s"]),
            youngs_modulus_pa=float(h["youngs_modulus_pa"]),
            contact_point_m=float(h["contact_point_m"]),
            iterations=int(h["iterations"]),
        )
        for h in report["hertz"]
    }
    return fits, report


def find_adhfit(given: str | None) -> pathlib.Path:
    """The adhfit binary: --adhfit, else the release build (CARGO_TARGET_DIR or target/),
    else `adhfit` on PATH."""
    if given:
        return pathlib.Path(given)
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    built = target / "release" / "adhfit"
    if built.is_file():
        return built
    on_path = shutil.which("adhfit")
    if on_path:
        return pathlib.Path(on_path)
    sys.exit("adhfit not found: build it (cargo build --release) or give --adhfit PATH")


def version(package: str) -> str | None:
    """An installed package's version, if installed."""
    try:
        return importlib.metadata.version(package)
    except importlib.metadata.PackageNotFoundError:
        return None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--adhfit", help="adhfit binary (default: the release build)")
    parser.add_argument(
        "--output",
        default="nanite-compare.json",
        help="JSON to write (default: nanite-compare.json)",
    )
    parser.add_argument(
        "--repeats", type=int, default=21, help="nanite fit calls per curve and round"
    )
    parser.add_argument(
        "--rounds", type=int, default=3, help="rounds of nanite then adhfit (median)"
    )
    args = parser.parse_args()
    if args.repeats < 1 or args.rounds < 1:
        parser.error("--repeats and --rounds must be >= 1")
    try:
        import nanite  # type: ignore[import-untyped]
    except ImportError:
        print(
            "nanite is not installed (pip install nanite afmformats): skipping the "
            "comparison, nothing written",
            file=sys.stderr,
        )
        return
    adhfit = find_adhfit(args.adhfit)
    nanite_rounds: dict[str, list[NaniteFit]] = {f: [] for f, _ in CURVES}
    adhfit_rounds: dict[str, list[AdhfitFit]] = {f: [] for f, _ in CURVES}
    report: dict[str, Any] = {}
    for r in range(args.rounds):
        for file, _ in CURVES:
            nanite_rounds[file].append(nanite_fit(nanite, DATA / file, args.repeats))
        fits, report = adhfit_fits(adhfit)
        for file, _ in CURVES:
            if file not in fits:
                sys.exit(f"{adhfit} bench --hertz-only did not fit {file}")
            adhfit_rounds[file].append(fits[file])
        print(f"round {r + 1} of {args.rounds} done", file=sys.stderr)
    sizes: list[dict[str, Any]] = []
    for file, points in CURVES:
        n, a = nanite_rounds[file], adhfit_rounds[file]
        n_s = statistics.median(x.median_s for x in n)
        a_s = statistics.median(x.median_s for x in a)
        e_n, e_a = n[-1].youngs_modulus_pa, a[-1].youngs_modulus_pa
        e_ref = n[-1].reference_youngs_modulus_pa
        ratio = n_s / a_s
        sizes.append(
            {
                "file": f"data/jpk/{file}",
                "points": points,
                "nanite_points": n[-1].points,
                "adhfit_points": a[-1].points,
                "nanite_median_s": n_s,
                "adhfit_median_s": a_s,
                "ratio_nanite_over_adhfit": ratio,
                "target_ratio": TARGET_RATIO,
                "status": "met" if ratio >= TARGET_RATIO else "missed",
                "nanite_youngs_modulus_pa": e_n,
                "adhfit_youngs_modulus_pa": e_a,
                "modulus_relative_difference": abs(e_n - e_a) / abs(e_a),
                "reference_youngs_modulus_pa": e_ref,
                "nanite_vs_reference": abs(e_n - e_ref) / abs(e_ref),
                "adhfit_vs_reference": abs(e_a - e_ref) / abs(e_ref),
                "nanite_contact_point_m": n[-1].contact_point_m,
                "adhfit_contact_point_m": a[-1].contact_point_m,
                "adhfit_iterations": a[-1].iterations,
                "nanite_round_medians_s": [x.median_s for x in n],
                "adhfit_round_medians_s": [x.median_s for x in a],
            }
        )
    out = {
        "machine": report.get("machine"),
        "adhfit": {"binary": str(adhfit), "version": report.get("version")},
        "nanite_version": version("nanite"),
        "lmfit_version": version("lmfit"),
        "afmformats_version": version("afmformats"),
        "python": platform.python_version(),
        "model": "F = 4/3 E/(1-nu^2) sqrt(R) max(c - tip, 0)^1.5 + f0; free E, c, f0",
        "radius_m": RADIUS_M,
        "poisson_ratio": POISSON,
        "rounds": args.rounds,
        "nanite_repeats": args.repeats,
        "sizes": sizes,
    }
    pathlib.Path(args.output).write_text(json.dumps(out, indent=2) + "\n")
    for s in sizes:
        print(
            f"{s['points']:>6} points: nanite {s['nanite_median_s'] * 1e3:8.2f} ms, "
            f"adhfit {s['adhfit_median_s'] * 1e3:8.2f} ms, nanite/adhfit "
            f"{s['ratio_nanite_over_adhfit']:.2f} ({s['status']}, target >= "
            f"{TARGET_RATIO:g}); E {s['nanite_youngs_modulus_pa']:.6g} vs "
            f"{s['adhfit_youngs_modulus_pa']:.6g} Pa (rel. diff. "
            f"{s['modulus_relative_difference']:.1e}; against the minimum "
            f"{s['reference_youngs_modulus_pa']:.6g} Pa: nanite "
            f"{s['nanite_vs_reference']:.1e}, adhfit {s['adhfit_vs_reference']:.1e})"
        )
    print(f"wrote {args.output}", file=sys.stderr)


if __name__ == "__main__":
    main()
