"""adhfit: fit AFM force curves with an adhesive contact model, and simulate microparticle
impacts (DMT adhesion, Hertz elasticity, adhesion hysteresis, Mindlin stick/slip).

Python bindings of the Rust library and command line ``adhfit``: the same readers, the same
fit plan and the same reports, as numpy arrays and dictionaries. SI units everywhere (m, N,
Pa, s, J). Names follow the command line: ``adhfit fit --max-indentation 3e-7`` is
``adhfit.fit(..., max_indentation=3e-7)``.

>>> import adhfit
>>> curves = adhfit.read("data/jpk/force-save-example.jpk-force")
>>> probe = adhfit.Probe(radius=5e-6, poisson=0.5)
>>> result = adhfit.fit(curves, probe=probe, free=["E"], model="hertz")
>>> round(result.values["E"])
292

Functions: :func:`read`, :func:`fit`, :func:`fit_map`, :func:`simulate`, :func:`synth`.
Classes: :class:`Curve`, :class:`Probe`, :class:`Scenario`, :class:`FitResult`,
:class:`MapResult`, :class:`Summary`. Errors: :class:`Error` and its subclasses
:class:`InputError`, :class:`SettingError`, :class:`FitError`. Every object that crosses a
process boundary (curves, probes, scenarios, results) pickles, so Dask and multiprocessing
can move it between workers (``examples/dask_maps.py``).
"""

from ._adhfit import (
    Curve,
    Error,
    FitError,
    InputError,
    SettingError,
    __version__,
    read,
)
from ._fit import CurveFit, FitResult, MapResult, fit, fit_map
from ._setup import Probe, Scenario
from ._simulate import Summary, simulate, synth

__all__ = [
    "Curve",
    "CurveFit",
    "Error",
    "FitError",
    "FitResult",
    "InputError",
    "MapResult",
    "Probe",
    "Scenario",
    "SettingError",
    "Summary",
    "__version__",
    "fit",
    "fit_map",
    "read",
    "simulate",
    "synth",
]
