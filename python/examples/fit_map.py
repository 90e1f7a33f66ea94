"""Read the shipped JPK force map, fit every curve with Hertz and draw the modulus as a heat
map: what a notebook cell by cell would do.

Run::

    python python/examples/fit_map.py [OUTPUT.png]   # needs matplotlib for the figure
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import adhfit

ROOT = Path(__file__).resolve().parents[2]
MAP = ROOT / "data/jpk/fmt-jpk-fd_map2x2_extracted.jpk-force-map"

# %% Read the map: one Curve per grid cell, arrays in SI units, metadata from the file.
curves = adhfit.read(MAP)
for c in curves:
    print(f"{c.name}: grid {c.meta['grid']}, {len(c)} points, k = {c.spring_constant:.4g} N/m")

# %% Fit each curve on its own (Hertz, a 5 µm sphere, the first micrometre of indentation).
probe = adhfit.Probe(radius=5e-6, poisson=0.5)
result = adhfit.fit_map(curves, probe=probe, free=["E"], model="hertz", max_indentation=1e-6)
for rec in result.records():
    e, se = rec["E"], rec["E_std_error"]
    value = "—" if e is None else f"{e:.1f} ± {se:.1f} Pa"
    print(f"cell ({rec['ix']}, {rec['iy']}): E = {value} ({rec['verdict']})")

# %% The modulus on the grid: NaN where no curve was measured or the fit failed.
grid = result.grid("E")

# %% A heat map, if matplotlib is installed.
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figure (pip install matplotlib)")
else:
    fig, ax = plt.subplots(figsize=(4, 3.5))
    im = ax.imshow(np.ma.masked_invalid(grid), origin="lower", cmap="viridis")
    fig.colorbar(im, ax=ax, label="E [Pa]")
    ax.set(xlabel="grid x", ylabel="grid y", title=MAP.name[:32])
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("fit_map.png")
    fig.savefig(out, dpi=120, bbox_inches="tight")
    print(f"wrote {out}")
