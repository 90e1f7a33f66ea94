"""Simulations and synthetic data: :func:`simulate` (one impact per model, ``adhfit
simulate``) and :func:`synth` (a synthetic force curve for twin experiments, ``adhfit
synth``)."""

from __future__ import annotations

import copy
import json
from typing import Any, Dict, List, Optional, Union

import numpy as np

from . import _adhfit
from ._adhfit import Curve
from ._setup import PathLike, Scenario, scenario_path


class Summary:
    """One simulated impact: the summary ``adhfit simulate --json`` prints, and its time
    history.

    Attributes
    ----------
    model : str
        ``AnD``, ``AD1`` or ``AD2``.
    status : str
        ``rebound`` or ``stuck``.
    points : dict
        The characteristic points L, U, B, F, C, G, A, D (None where not reached), times [s],
        overlaps [m], forces [N].
    rebound : dict or None
        ``v_n``, ``v_t`` [m/s], ``omega`` [rad/s], ``e_n``; None when stuck.
    energy : dict
        Energy balance [J].
    trace : dict or None
        With ``trace=True``: the ``--trace`` CSV's columns as arrays (``t_s``, ``h_m``,
        ``f_n_N``, ``f_t_N``, ``delta_m``, ..., numbers as float arrays; ``model``,
        ``branch``, ``stick``, ``event`` as string arrays), a row per accepted step and per
        event.
    """

    __slots__ = ("_summary", "trace")

    def __init__(self, summary: Dict[str, Any], trace: Optional[Dict[str, np.ndarray]]) -> None:
        self._summary = summary
        self.trace = trace

    @property
    def model(self) -> str:
        return self._summary["model"]

    @property
    def status(self) -> str:
        return self._summary["status"]

    @property
    def points(self) -> Dict[str, Any]:
        return copy.deepcopy(self._summary["points"])

    @property
    def rebound(self) -> Optional[Dict[str, float]]:
        r = self._summary["rebound"]
        return None if r is None else dict(r)

    @property
    def energy(self) -> Dict[str, float]:
        return dict(self._summary["energy"])

    def to_dict(self) -> Dict[str, Any]:
        """The summary as ``adhfit simulate --json`` writes it (a copy)."""
        return copy.deepcopy(self._summary)

    def __getstate__(self):
        return (self._summary, self.trace)

    def __setstate__(self, state) -> None:
        self._summary, self.trace = state

    def __repr__(self) -> str:
        r = self._summary["rebound"]
        tail = "stuck" if r is None else f"e_n = {r['e_n']:.6g}"
        return f"Summary({self.model}: {tail})"


def simulate(
    scenario: Union[Scenario, PathLike], model: str = "all", *, trace: bool = False
) -> Union[Summary, List[Summary]]:
    """Simulates the scenario's impact, as ``adhfit simulate SCENARIO --model MODEL``.

    Parameters
    ----------
    scenario : Scenario or path
        The scenario (its ``[impact]`` and ``[integration]`` settings are used).
    model : str
        ``and``, ``ad1``, ``ad2`` or ``all`` (the default, as ``adhfit simulate``: the
        three, in that order).
    trace : bool
        Also return the time history as arrays (``Summary.trace``).

    Returns
    -------
    Summary, or a list of them for ``all``.

    Raises
    ------
    InputError
        The scenario cannot be read or is invalid.
    SettingError
        A refused setting (e.g. a Verlet step above a tenth of the contact time).
    FitError
        The simulation did not finish (time or step limit, non-finite state).
    """
    runs = _adhfit.simulate(scenario_path(scenario), model, trace)
    out = []
    for summary, tr in runs:
        if tr is not None:
            tr = {k: np.asarray(v) for k, v in tr.items()}
        out.append(Summary(json.loads(summary), tr))
    return out if model.lower() == "all" else out[0]


def synth(
    scenario: Union[Scenario, PathLike],
    max_load: float,
    *,
    noise: float = 0.0,
    points: int = 1000,
    seed: int = 1,
    model: str = "ad2",
    contact_offset: float = 0.0,
    force_offset: float = 0.0,
    name: str = "synth",
) -> Curve:
    """A synthetic approach/retract curve from the scenario's parameters, as ``adhfit
    synth`` makes it (for twin experiments: fit it and compare with the scenario's values).

    Parameters
    ----------
    scenario : Scenario or path
        The parameters that make the curve.
    max_load : float
        Force at the turning point [N], > 0.
    noise : float
        Standard deviation of Gaussian force noise [N].
    points : int
        Points per segment (≥ 5), equally spaced from max(3 a_F0, h_U/2) before contact to
        the turning point and back.
    seed : int
        Noise seed.
    model : str
        ``and``, ``ad1`` or ``ad2``.
    contact_offset : float
        Contact point in data coordinates [m]: h_data = h + contact_offset.
    force_offset : float
        Force baseline [N].
    name : str
        The curve's name.

    Returns
    -------
    Curve
    """
    return _adhfit.synth(
        scenario_path(scenario),
        float(max_load),
        float(noise),
        int(points),
        int(seed),
        model,
        float(contact_offset),
        float(force_offset),
        name,
    )
