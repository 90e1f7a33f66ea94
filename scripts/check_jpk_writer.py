"""Check adhfit's JPK writer against afmformats 0.18.7.

Loads a force map written by adhfit with afmformats and prints what it read: every curve's
enum, grid index, position, spring constant, sensitivity, point count and value ranges.

With ``--expected FILE.json`` (written by ``cargo run --example jpk_map``) it also compares
every force, height (measured) and height (piezo) sample with the values written, in units of
the encoder step, and fails unless all agree to the step (half a step plus rounding).

Without it (a map from ``adhfit synth --map``) it checks the structure: the number of curves,
the grid shape, and that curve N sits in grid cell (N mod nx, N div nx) at that cell's centre.

Usage::

    python scripts/check_jpk_writer.py MAP.jpk-force-map [--expected MAP.jpk-force-map.json]
        [--spring-constant K] [--sensitivity S] [--grid NXxNY]
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

import afmformats  # type: ignore[import-untyped]
import numpy as np


def parse_args(argv: list[str]) -> argparse.Namespace:
    """The command line."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("map", help="the .jpk-force-map file")
    p.add_argument(
        "--expected", help="JSON of the written values (examples/jpk_map.rs)"
    )
    p.add_argument("--spring-constant", type=float, help="expected k [N/m]")
    p.add_argument("--sensitivity", type=float, help="expected sensitivity [m/V]")
    p.add_argument("--grid", help="expected grid NXxNY")
    p.add_argument(
        "--heat",
        action="store_true",
        help="print the deepest tip position (height + force/k) of each cell as a grid [nm]",
    )
    return p.parse_args(argv)


def close(a: float, b: float, rel: float = 1e-12) -> bool:
    """Whether two metadata floats agree to `rel`."""
    return abs(a - b) <= rel * max(abs(a), abs(b))


def main(argv: list[str]) -> int:
    """Loads the map, prints what afmformats read, returns the number of failed checks."""
    args = parse_args(argv)
    print(f"afmformats {afmformats.__version__}: {args.map}")
    data = afmformats.load_data(args.map)
    expected: dict[str, Any] | None = None
    if args.expected:
        with open(args.expected) as fd:
            expected = json.load(fd)
    failures: list[str] = []

    def check(ok: bool, what: str) -> None:
        if not ok:
            failures.append(what)

    md0 = data[0].metadata
    nx, ny = int(md0["grid shape x"]), int(md0["grid shape y"])
    print(
        f"{len(data)} curves, grid {nx}x{ny}, size {md0['grid size x']:.6g} x "
        f"{md0['grid size y']:.6g} m, centre ({md0['grid center x']:.6g}, "
        f"{md0['grid center y']:.6g}) m, imaging mode {md0['imaging mode']}"
    )
    check(len(data) == nx * ny, f"{len(data)} curves, grid {nx}x{ny}")
    if args.grid:
        gx, gy = (int(v) for v in args.grid.split("x"))
        check((nx, ny) == (gx, gy), f"grid {nx}x{ny}, expected {args.grid}")
    k_want = args.spring_constant or (expected or {}).get("spring_constant")
    s_want = args.sensitivity or (expected or {}).get("sensitivity")
    step_x = md0["grid size x"] / nx
    step_y = md0["grid size y"] / ny
    deepest = np.full((ny, nx), np.nan)
    worst = {"force": 0.0, "height (measured)": 0.0, "height (piezo)": 0.0}
    for n, d in enumerate(data):
        md = d.metadata
        enum = int(md["enum"])
        gi, gj = int(md["grid index x"]), int(md["grid index y"])
        k, s = float(md["spring constant"]), float(md["sensitivity"])
        seg = np.asarray(d["segment"])
        force = np.asarray(d["force"])
        hm = np.asarray(d["height (measured)"])
        hp = np.asarray(d["height (piezo)"])
        counts = [int(np.sum(seg == i)) for i in range(int(seg.max()) + 1)]
        print(
            f"curve {n}: enum {enum}, grid index ({gi}, {gj}), position "
            f"({md['position x']:.9g}, {md['position y']:.9g}) m, k {k:.12g} N/m, "
            f"s {s:.12g} m/V, points {counts}, force {force.min():.6g} .. "
            f"{force.max():.6g} N, height {hm.min():.6g} .. {hm.max():.6g} m, "
            f"id {md['curve id']}"
        )
        deepest[gj % ny, gi % nx] = float(np.min(hm + force / k))
        check(enum == n, f"curve {n}: enum {enum}")
        check((gi, gj) == (n % nx, n // nx), f"curve {n}: grid index ({gi}, {gj})")
        cx = md["grid center x"] - md["grid size x"] / 2 + (gi + 0.5) * step_x
        cy = md["grid center y"] - md["grid size y"] / 2 + (gj + 0.5) * step_y
        check(
            abs(md["position x"] - cx) <= 1e-9 * step_x
            and abs(md["position y"] - cy) <= 1e-9 * step_y,
            f"curve {n}: position not at the centre of cell ({gi}, {gj})",
        )
        if k_want is not None:
            check(close(k, k_want), f"curve {n}: k {k} != {k_want}")
        if s_want is not None:
            check(close(s, s_want), f"curve {n}: s {s} != {s_want}")
        if expected is None:
            continue
        e = expected["curves"][n]
        check(counts == e["points"], f"curve {n}: points {counts} != {e['points']}")
        check(
            close(md["position x"], e["x_m"]) and close(md["position y"], e["y_m"]),
            f"curve {n}: position",
        )
        f_want, h_want = np.asarray(e["force"]), np.asarray(e["height"])
        for col, got, want, step in [
            ("force", force, f_want, expected["force_step"]),
            ("height (measured)", hm, h_want, expected["height_step"]),
            ("height (piezo)", hp, h_want, expected["height_step"]),
        ]:
            err = float(np.max(np.abs(got - want))) / step
            worst[col] = max(worst[col], err)
            check(err <= 0.5 + 1e-3, f"curve {n}: {col} off by {err:.4f} steps")
    if args.heat:
        print("deepest tip position (height + force/k) [nm], row j = 0 first:")
        for row in deepest:
            print(" ".join(f"{1e9 * v:7.2f}" for v in row))
    if expected is not None:
        print(
            f"encoder steps: force {expected['force_step']:.6g} N, height "
            f"{expected['height_step']:.6g} m"
        )
        for col, err in worst.items():
            print(f"largest |read - written| of {col}: {err:.4f} steps")
    for f in failures:
        print(f"FAIL {f}")
    print("OK" if not failures else f"{len(failures)} checks failed")
    return len(failures)


if __name__ == "__main__":
    sys.exit(1 if main(sys.argv[1:]) else 0)
