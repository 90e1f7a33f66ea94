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

Two ways to run it, one measurement:

- `adhfit bench --peers [--python PY]` starts this script as `PY nanite_compare.py --serve`
  (the script is compiled into adhfit) and drives it: per round and curve, --repeats nanite
  fit calls here, then as many adhfit fit calls in adhfit's process, one after the other, so
  that both are timed in the same window of a noisy machine. The table goes into bench.md
  and bench.json (`peers`).
- `python scripts/nanite_compare.py [--adhfit PATH] [--output FILE.json]` runs
  `adhfit bench --hertz-only --peers --python <this interpreter>` and writes its comparison
  as JSON (--output, default nanite-compare.json) and a line per curve.

What is timed is the fit call alone, never process start-up: nanite's
`Indentation.fit_model` (lmfit's Levenberg-Marquardt, nanite's default tolerances), its cache
cleared before each call, after the file is read and preprocessed (compute_tip_position,
correct_force_offset) and the start guessed once; adhfit's own `effort.wall_time_s` of each
fit call, the objective built once as `adhfit fit FILE --radius 5e-6 --poisson 0.5 --model
hertz --free E` builds it. nanite's fit does not report its evaluations: one more, untimed,
call counts them, as lmfit's `nfev` (lmfit.minimize wrapped to keep its result; lmfit counts
the residual calls of its finite-difference Jacobians too) and as the calls of the model's
residual function during the fit (`model_evaluations`). The fitted moduli are compared too,
and both against the minimum of the same sum of squares on nanite's points (scipy's
Levenberg-Marquardt at machine-precision tolerances started from nanite's solution,
untimed), which says which fit reached it.

The --serve protocol, one JSON object per line: on start the script writes
{"ready": true, "nanite_version": ..., "lmfit_version": ..., "afmformats_version": ...,
"python": ...} (or {"ready": false, "error": WHY} and exits 0 when nanite cannot be
imported); then for each request {"file": PATH, "repeats": N} on stdin it answers
{"file", "points", "times_s", "youngs_modulus_pa", "contact_point_m", "baseline_n", "nfev",
"model_evaluations", "reference_youngs_modulus_pa"} (or {"error": WHY}); end of input ends it.

Without nanite the script says so and exits 0 (install: pip install nanite afmformats).
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import os
import pathlib
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    # Imported where used: without nanite (and its numpy) the script only says it skips.
    import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
RADIUS_M = 5e-6
POISSON = 0.5
MODEL_KEY = "hertz_para"


@dataclass
class Prepared:
    """One curve read and preprocessed by nanite, with its fit settings and (after the first
    fit) the counts and the reference minimum, which do not change between calls."""

    idnt: Any
    settings: dict[str, Any]
    counts: tuple[int, int] | None = None
    reference_youngs_modulus_pa: float | None = None


def prepare(nanite: Any, path: pathlib.Path) -> Prepared:
    """Reads `path` with nanite, preprocesses it and guesses the start, as once per curve."""
    idnt = nanite.load_group(str(path))[0]
    idnt.apply_preprocessing(["compute_tip_position", "correct_force_offset"])
    params = idnt.get_initial_fit_parameters(model_key=MODEL_KEY)
    params["R"].set(value=RADIUS_M, vary=False)
    params["nu"].set(value=POISSON, vary=False)
    settings = {
        "model_key": MODEL_KEY,
        "params_initial": params,
        "weight_cp": 0,
        "segment": 0,
        "range_type": "absolute",
        "range_x": [0, 0],
        "x_axis": "tip position",
        "y_axis": "force",
    }
    return Prepared(idnt=idnt, settings=settings)


def timed_fit(p: Prepared) -> float:
    """One nanite fit call [s], its previous result dropped first."""
    # Drop the previous result (and its hash), or fit_model returns it without fitting.
    p.idnt.fit_properties.reset()
    start = time.perf_counter()
    p.idnt.fit_model(**p.settings)
    return time.perf_counter() - start


def counted_fit(p: Prepared) -> tuple[int, int]:
    """One untimed nanite fit with its evaluations counted: lmfit's `nfev` (lmfit.minimize
    wrapped to keep its result) and the calls of the model's residual function during the
    fit (nanite calls it once more after the fit, for the residuals it stores: not counted).
    """
    import lmfit  # type: ignore[import-untyped]
    from nanite import model as nanite_model  # type: ignore[import-untyped]

    md = nanite_model.models_available[MODEL_KEY]
    minimize = lmfit.minimize
    residual = md.residual
    nfev: list[int] = []
    calls = [0]

    def counting_minimize(*args: Any, **kwargs: Any) -> Any:
        result = minimize(*args, **kwargs)
        nfev.append(int(result.nfev))
        return result

    def counting_residual(*args: Any, **kwargs: Any) -> Any:
        calls[0] += 1
        return residual(*args, **kwargs)

    lmfit.minimize = counting_minimize
    md.residual = counting_residual
    try:
        timed_fit(p)
    finally:
        lmfit.minimize = minimize
        md.residual = residual
    if len(nfev) != 1:
        raise RuntimeError(f"expected one lmfit.minimize call, saw {len(nfev)}")
    return nfev[0], calls[0] - 1


def nanite_fit(p: Prepared, path: pathlib.Path, repeats: int) -> dict[str, Any]:
    """`repeats` timed nanite fit calls of the approach of `path`, the fitted values, the
    evaluation counts and the reference minimum (the last two computed once per curve)."""
    import numpy as np

    times = [timed_fit(p) for _ in range(repeats)]
    fp = p.idnt.fit_properties
    if not fp.get("success", False):
        raise RuntimeError(f"{path.name}: nanite's fit did not succeed")
    fitted = fp["params_fitted"]
    e, c = float(fitted["E"].value), float(fitted["contact_point"].value)
    f0 = float(fitted["baseline"].value)
    approach = p.idnt["segment"] == 0
    if p.counts is None:
        p.counts = counted_fit(p)
    if p.reference_youngs_modulus_pa is None:
        p.reference_youngs_modulus_pa = reference_modulus(
            np.asarray(p.idnt["tip position"][approach], dtype=float),
            np.asarray(p.idnt["force"][approach], dtype=float),
            (e, c, f0),
        )
    return {
        "file": str(path),
        "points": int(approach.sum()),
        "times_s": times,
        "youngs_modulus_pa": e,
        "contact_point_m": c,
        "baseline_n": f0,
        "nfev": p.counts[0],
        "model_evaluations": p.counts[1],
        "reference_youngs_modulus_pa": p.reference_youngs_modulus_pa,
    }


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


def version(package: str) -> str | None:
    """An installed package's version, if installed."""
    try:
        return importlib.metadata.version(package)
    except importlib.metadata.PackageNotFoundError:
        return None


def answer(line: str, prepared: dict[str, Prepared], nanite: Any) -> dict[str, Any]:
    """The answer to one request line of the --serve protocol."""
    try:
        request = json.loads(line)
        path = pathlib.Path(str(request["file"]))
        repeats = int(request["repeats"])
        if repeats < 1:
            raise ValueError(f"repeats must be >= 1, not {repeats}")
        key = str(path)
        if key not in prepared:
            prepared[key] = prepare(nanite, path)
        return nanite_fit(prepared[key], path, repeats)
    except Exception as e:  # noqa: BLE001 - every failure is an answer, the server goes on
        return {"error": f"{type(e).__name__}: {e}"}


def serve(read: Callable[[], str], write: Callable[[dict[str, Any]], None]) -> None:
    """The --serve protocol (module docstring) over `read` (a line, "" at the end) and
    `write` (one JSON object)."""
    try:
        import nanite  # type: ignore[import-untyped]
    except ImportError as e:
        write({"ready": False, "error": f"nanite is not installed ({e})"})
        return
    write(
        {
            "ready": True,
            "nanite_version": version("nanite"),
            "lmfit_version": version("lmfit"),
            "afmformats_version": version("afmformats"),
            "python": platform.python_version(),
        }
    )
    prepared: dict[str, Prepared] = {}
    while line := read():
        if line.strip():
            write(answer(line, prepared, nanite))


def write_line(obj: dict[str, Any]) -> None:
    """One JSON object on a line of stdout, flushed (the other end waits for it)."""
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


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


def compare(adhfit: pathlib.Path, rounds: int, repeats: int) -> dict[str, Any]:
    """Runs `adhfit bench --hertz-only --peers` with this interpreter; its bench.json."""
    with tempfile.TemporaryDirectory(prefix="nanite-compare-") as tmp:
        out = pathlib.Path(tmp) / "report"
        command = [
            str(adhfit),
            "bench",
            "--hertz-only",
            "--peers",
            "--python",
            sys.executable,
            "--peer-rounds",
            str(rounds),
            "--peer-repeats",
            str(repeats),
            "--output",
            str(out),
        ]
        run = subprocess.run(command, check=False, capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit(f"{' '.join(command)} failed:\n{run.stderr}")
        report: dict[str, Any] = json.loads((out / "bench.json").read_text())
    return report


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--adhfit", help="adhfit binary (default: the release build)")
    parser.add_argument(
        "--output",
        default="nanite-compare.json",
        help="JSON to write (default: nanite-compare.json)",
    )
    parser.add_argument(
        "--repeats", type=int, default=21, help="fit calls per curve, side and round"
    )
    parser.add_argument("--rounds", type=int, default=3, help="rounds over the curves")
    parser.add_argument(
        "--serve",
        action="store_true",
        help="answer adhfit bench --peers on stdin/stdout (the protocol above)",
    )
    args = parser.parse_args()
    if args.serve:
        serve(sys.stdin.readline, write_line)
        return
    if args.repeats < 1 or args.rounds < 1:
        parser.error("--repeats and --rounds must be >= 1")
    try:
        import nanite  # type: ignore[import-untyped]  # noqa: F401
    except ImportError:
        print(
            "nanite is not installed (pip install nanite afmformats): skipping the "
            "comparison, nothing written",
            file=sys.stderr,
        )
        return
    adhfit = find_adhfit(args.adhfit)
    report = compare(adhfit, args.rounds, args.repeats)
    peers = report["peers"]
    if not peers["measured"]:
        sys.exit(f"the comparison was not measured: {peers['reason']}")
    out = {
        "machine": report.get("machine"),
        "adhfit": {"binary": str(adhfit), "version": report.get("version")},
        **{k: v for k, v in peers.items() if k not in ("measured", "reason")},
    }
    pathlib.Path(args.output).write_text(json.dumps(out, indent=2) + "\n")
    for s in peers["curves"]:
        print(
            f"{s['points']:>6} points: nanite {s['nanite_median_s'] * 1e3:8.2f} ms "
            f"(nfev {s['nanite_nfev']}), adhfit {s['adhfit_median_s'] * 1e3:8.3f} ms "
            f"({s['adhfit_iterations']} iterations, {s['adhfit_cost_evaluations']} "
            f"residual and {s['adhfit_gradient_evaluations']} Jacobian evaluations), "
            f"nanite/adhfit {s['speedup']:.2f} (target >= {peers['target_speedup']:g}); "
            f"E {s['nanite_youngs_modulus_pa']:.6g} vs {s['adhfit_youngs_modulus_pa']:.6g} "
            f"Pa (rel. diff. {s['modulus_relative_difference']:.1e}; against the minimum "
            f"{s['reference_youngs_modulus_pa']:.6g} Pa: nanite "
            f"{s['nanite_vs_reference']:.1e}, adhfit {s['adhfit_vs_reference']:.1e})"
        )
    print(f"wrote {args.output}", file=sys.stderr)


if __name__ == "__main__":
    main()
