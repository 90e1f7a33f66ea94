"""Fits: :func:`fit` (one joint fit of curves, ``adhfit fit``) and :func:`fit_map` (one fit
per curve of files, maps or curves in memory, ``adhfit fit --batch``), with their results."""

from __future__ import annotations

import copy
import inspect
import json
import os
import pathlib
from dataclasses import dataclass
from typing import (
    TYPE_CHECKING,
    Any,
    Dict,
    Iterable,
    List,
    Mapping,
    Optional,
    Sequence,
    Tuple,
    Union,
)

import numpy as np

from . import _adhfit
from ._adhfit import Curve, SettingError
from ._setup import PathLike, Probe, Scenario, scenario_path

if TYPE_CHECKING:  # pandas is optional: only table() needs it
    import pandas as pd

CurveLike = Union[Curve, PathLike]


def _pandas(what: str):
    """pandas, or an ImportError saying that ``what`` needs it and how to install it."""
    try:
        import pandas
    except ImportError as e:
        raise ImportError(
            f"{what} needs pandas, which is not installed: pip install pandas "
            "(or pip install 'adhfit[pandas]')"
        ) from e
    return pandas


def _as_list(curves: Union[CurveLike, Iterable[CurveLike]]) -> List[Any]:
    if isinstance(curves, (Curve, str, bytes)) or hasattr(curves, "__fspath__"):
        return [curves]
    return list(curves)


def _settings(
    *,
    probe: Optional[Probe],
    scenario: Union[Scenario, PathLike, None],
    free: Sequence[str],
    model: Optional[str],
    experiment: Optional[PathLike],
    noise: Optional[float],
    baseline_slope: bool,
    retract_offset: bool,
    max_indentation: Optional[float],
    force_window: Optional[Tuple[float, float]],
    range_m: Optional[Tuple[float, float]],
    segment: Optional[str],
    contact_point: Optional[str],
    range_from: Optional[str],
    initial: Optional[Mapping[str, float]],
    bounds: Optional[Mapping[str, Tuple[float, float]]],
    starts: Optional[int],
    seed: Optional[int],
    max_iterations: Optional[int],
    spring_constant: Optional[float],
    sensitivity: Optional[float],
    stride: Optional[int],
    vcrit: Union[float, Tuple[float, float], None],
    lateral: Sequence[PathLike],
    k_lat: Optional[float],
    lateral_sign: Optional[str],
    strict: bool,
    depth_profile: Optional[int] = None,
    baseline: Optional[str] = None,
    weight_cp: Optional[float] = None,
    smooth_height: bool = False,
) -> Dict[str, Any]:
    """The settings dict the extension parses into the library's fit plan (the command
    line's flags, ``_`` for ``-``)."""
    if isinstance(free, str):
        free = [f for f in free.split(",") if f.strip()]
    if probe is not None and not isinstance(probe, Probe):
        raise SettingError("probe: expected an adhfit.Probe (or give scenario=)")
    if vcrit is None:
        vc = None
    elif isinstance(vcrit, (tuple, list)):
        vc = (float(vcrit[0]), float(vcrit[1]))
    else:
        vc = (float(vcrit), None)
    window = None
    if force_window is not None:
        lo, hi = force_window
        window = (float(lo), float(hi))
    tips = None
    if range_m is not None:
        lo, hi = range_m
        tips = (float(lo), float(hi))
    pairs = [(str(k), float(lo), float(hi)) for k, (lo, hi) in (bounds or {}).items()]
    s: Dict[str, Any] = {
        "probe_file": None,
        "radius": None,
        "poisson": None,
        "probe_modulus": None,
        "probe_poisson": None,
        "tip": None,
        "half_angle": None,
    }
    if probe is not None:
        s.update(probe._settings())
    s.update(
        scenario=scenario_path(scenario),
        experiment=None if experiment is None else os.fspath(experiment),
        model=model,
        free=[str(f).strip() for f in free],
        bounds=pairs,
        initial=[(str(k), float(v)) for k, v in (initial or {}).items()],
        noise=noise,
        baseline_slope=bool(baseline_slope),
        baseline=baseline,
        weight_cp=None if weight_cp is None else float(weight_cp),
        smooth_height=bool(smooth_height),
        retract_offset=bool(retract_offset),
        max_indentation=max_indentation,
        force_window=window,
        range_m=tips,
        segment=segment,
        contact_point=contact_point,
        range_from=range_from,
        stride=None if stride is None else int(stride),
        spring_constant=spring_constant,
        sensitivity=sensitivity,
        vcrit=vc,
        lateral=[os.fspath(p) for p in lateral],
        k_lat=k_lat,
        lateral_sign=lateral_sign,
        starts=starts,
        seed=None if seed is None else int(seed),
        max_iterations=max_iterations,
        strict=bool(strict),
        depth_profile=None if depth_profile is None else int(depth_profile),
    )
    return s


@dataclass(frozen=True)
class CurveFit:
    """The data, model and residual at every point of one experiment at the solution (what
    ``adhfit fit --curves`` writes).

    Attributes
    ----------
    name : str
        The experiment (the curve's file, or its name).
    kind : str
        ``force_curve``, ``lateral``, ``critical_velocity``, ``impact`` or ``history``.
    data, model, residual : numpy.ndarray
        Measured values, model values and model − data, in the experiment's unit (N for
        force curves).
    in_fit : numpy.ndarray of bool
        Whether each point entered the fit (curve points outside the fitting range: False).
    h : numpy.ndarray or None
        Force curves: the data overlap h [m] of each point (the model overlap is
        h − contact_offset).
    segment : numpy.ndarray or None
        Force curves: 0 approach, 1 retract.
    indentation : numpy.ndarray or None
        Force curves: the indentation h − c [m] past the fitted contact point at every point
        (negative before contact; ``--curves``' ``overlap_m``).
    """

    name: str
    kind: str
    data: np.ndarray
    model: np.ndarray
    residual: np.ndarray
    in_fit: np.ndarray
    h: Optional[np.ndarray] = None
    segment: Optional[np.ndarray] = None
    indentation: Optional[np.ndarray] = None


#: The columns of :meth:`FitResult.table` (the library's report rows).
_TABLE = ["experiment", "kind", "name", "value", "std_error", "unit"]


class FitResult:
    """The result of :func:`fit`: the command line's report and the per-point model.

    Attributes
    ----------
    values : dict
        Fitted value [SI] of each free parameter, in the order of ``free``.
    std_errors : dict
        Standard error [SI] of each (None where not determined).
    free : list of str
        The free parameters.
    correlation : numpy.ndarray
        Correlation matrix of the free parameters (order of ``free``).
    status : str
        The verdict: ``good``, ``poor`` (converged, but the data do not support it:
        ``reasons``) or ``failed`` (not converged).
    reasons : list of str
        Why the verdict is not good.
    warnings : list of str
        Every warning of the report.
    converged : bool
        Whether the optimiser met a convergence test.
    model : str
        The model fitted (for ``auto``, the one chosen).
    curves : list of CurveFit
        Data, model and residual per experiment, in input order.
    contact_point, max_indentation : numpy.ndarray
        Per force curve (input order): the fitted contact point [m] in tip coordinates (the
        file's tip position, as ``map.csv``'s ``contact_point_m``) and the largest
        indentation past it [m].
    indentation : list of numpy.ndarray
        Per force curve: the indentation [m] at every point (:attr:`CurveFit.indentation`).
    """

    __slots__ = ("_report", "curves", "_rows")

    def __init__(
        self,
        report: Dict[str, Any],
        curves: List[CurveFit],
        rows: Optional[List[Dict[str, Any]]] = None,
    ) -> None:
        self._report = report
        self.curves = curves
        self._rows = rows or []

    @property
    def values(self) -> Dict[str, float]:
        return {k: v["value"] for k, v in self._report["parameters"].items()}

    @property
    def std_errors(self) -> Dict[str, Optional[float]]:
        return {k: v["std_error"] for k, v in self._report["parameters"].items()}

    @property
    def free(self) -> List[str]:
        return list(self._report["parameters"])

    @property
    def correlation(self) -> np.ndarray:
        return np.asarray(self._report["correlation"], dtype=float)

    @property
    def status(self) -> str:
        return self._report["status"]

    @property
    def reasons(self) -> List[str]:
        return list(self._report["reasons"])

    @property
    def warnings(self) -> List[str]:
        return list(self._report["warnings"])

    @property
    def converged(self) -> bool:
        return bool(self._report["converged"])

    @property
    def model(self) -> str:
        return self._report["model"]

    def _per_curve(self, name: str) -> np.ndarray:
        """The ``curve`` rows named ``name``, one per force curve in input order."""
        values = [r["value"] for r in self._rows if r["kind"] == "curve" and r["name"] == name]
        return np.array([np.nan if v is None else v for v in values], dtype=float)

    @property
    def contact_point(self) -> np.ndarray:
        return self._per_curve("contact_point")

    @property
    def max_indentation(self) -> np.ndarray:
        return self._per_curve("max_indentation")

    @property
    def indentation(self) -> List[np.ndarray]:
        return [c.indentation for c in self.curves if c.indentation is not None]

    def table(self) -> "pd.DataFrame":
        """The fit as a pandas DataFrame, one row per number: columns ``experiment`` (the
        curve; None for shared parameters), ``kind``, ``name``, ``value``, ``std_error``,
        ``unit``. ``kind`` is ``parameter`` (the free parameters), ``derived`` (dependent
        quantities: E* of E, k_H of W, ...), ``nuisance`` (per curve: ``contact_offset``,
        ``force_offset``, and ``baseline_slope``, ``retract_offset`` where fitted),
        ``curve`` (per curve: ``contact_point`` in tip coordinates, ``max_indentation``,
        ``pull_off``, ``noise``) or ``fit`` (per experiment: ``rms``, ``r2``,
        ``quality``). ``table().query("kind == 'parameter'")`` is the values and errors;
        ``pivot`` gives a row per curve.

        Raises
        ------
        ImportError
            pandas is not installed (the message says how to install it).
        """
        pd = _pandas("FitResult.table()")
        return pd.DataFrame(self._rows, columns=_TABLE)

    @property
    def predictions(self) -> List[np.ndarray]:
        """Model values per experiment (force curves: the model force [N] at every point)."""
        return [c.model for c in self.curves]

    @property
    def residuals(self) -> List[np.ndarray]:
        """Model − data per experiment."""
        return [c.residual for c in self.curves]

    def to_dict(self) -> Dict[str, Any]:
        """The report as the command line's JSON (``adhfit fit --json``): the same keys and
        values (a copy)."""
        return copy.deepcopy(self._report)

    def __getstate__(self):
        return (self._report, self.curves, self._rows)

    def __setstate__(self, state) -> None:
        self._report, self.curves, self._rows = state

    def __repr__(self) -> str:
        vals = ", ".join(f"{k}={v:.6g}" for k, v in self.values.items())
        return f"FitResult({self.model}: {vals}; {self.status})"


def fit(
    curves: Union[CurveLike, Iterable[CurveLike]],
    *,
    probe: Optional[Probe] = None,
    scenario: Union[Scenario, PathLike, None] = None,
    free: Sequence[str] = (),
    model: Optional[str] = None,
    experiment: Optional[PathLike] = None,
    noise: Optional[float] = None,
    baseline_slope: bool = False,
    baseline: Optional[str] = None,
    weight_cp: Optional[float] = None,
    smooth_height: bool = False,
    retract_offset: bool = False,
    max_indentation: Optional[float] = None,
    force_window: Optional[Tuple[float, float]] = None,
    range_m: Optional[Tuple[float, float]] = None,
    segment: Optional[str] = None,
    contact_point: Optional[str] = None,
    range_from: Optional[str] = None,
    initial: Optional[Mapping[str, float]] = None,
    bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
    starts: Optional[int] = None,
    seed: Optional[int] = None,
    max_iterations: Optional[int] = None,
    spring_constant: Optional[float] = None,
    sensitivity: Optional[float] = None,
    stride: Optional[int] = None,
    vcrit: Union[float, Tuple[float, float], None] = None,
    lateral: Sequence[PathLike] = (),
    k_lat: Optional[float] = None,
    lateral_sign: Optional[str] = None,
    strict: bool = False,
    depth_profile: Optional[int] = None,
) -> FitResult:
    """Fits curves jointly: shared parameters, a contact point and baseline per curve, as
    ``adhfit fit CURVE... [flags]`` (the same plan, the same report). Each keyword is the
    flag of the same name with the same default: a keyword left out (None) is the flag left
    out, and the library chooses what the command line would.

    Parameters
    ----------
    curves : Curve, path, or a sequence of them
        Curves in memory (:func:`read`, :meth:`Curve.from_arrays`, :func:`synth`) or curve
        files, read with ``spring_constant``, ``sensitivity`` and ``stride``.
    probe : Probe, optional
        Probe–sample description for force curves (``--radius``, ``--probe``, ...).
    scenario : Scenario or path, optional
        Scenario with the fixed parameters (``--scenario``), for impact data and joint fits;
        refused together with ``probe``.
    free : sequence of str
        Free parameters: ``a_F0``, ``F_L``, ``k_H`` or ``W``, ``E_star`` or ``E``, ``G_eff``,
        ``mu``, ``k_lat``, ``w_adh`` (JKR's work of adhesion [J/m²], ``model="jkr"``)
        (``--free``).
    model : str or None
        ``hertz``, ``dmt``, ``ad``, ``jkr`` (the JKR law with ``w_adh`` free), ``auto`` (fit
        the three nested models, and JKR where a Tabor parameter leaves the DMT regime, and
        keep the smallest BIC; with a scenario only on lateral records) or a preset ``and``, ``ad1``,
        ``ad2``. None (the default): the library chooses, as ``adhfit fit`` without
        ``--model`` (the experiment file's; with a probe ``hertz`` when no adhesion parameter
        is free, else ``auto``; with a scenario ``ad2``).
    experiment : path, optional
        Experiment file (TOML) with curves, targets, weights, bounds (``--experiment``).
    noise : float, optional
        Force noise σ [N] of the curves (default: estimated from each curve).
    baseline_slope, retract_offset : bool
        Also fit a baseline slope [N/m] / a retract offset [N] per curve.
    baseline : str, optional
        ``"fit"`` (default: the force offset a free nuisance) or ``"fixed"`` (held at the mean
        force of the approach before the estimated contact point), ``--baseline``.
    weight_cp : float, optional
        Contact-point weighting distance d [m] (``--weight-cp``): each residual times
        min(|x − c|/d, 1) around the fitted contact point c, as nanite's ``weight_cp``.
        None (default): uniform weights.
    smooth_height : bool
        Smooth each curve's height before the fit as nanite's ``smooth_height`` does
        (``--smooth-height``): a median of 15 points per segment, widened until monotonic.
    max_indentation : float, optional
        Fit only points up to this indentation [m] past the estimated contact point.
    force_window : (float, float), optional
        Fit only points with LO ≤ F − baseline ≤ HI [N] (``-inf``/``inf`` allowed).
    range_m : (float, float), optional
        Fit only points whose tip position lies in LO ≤ x ≤ HI [m] (``--range``): absolute
        tip positions, or with ``range_from`` given from the estimated or fitted contact point.
    segment : str, optional
        ``approach``, ``retract`` or ``both`` (default: the model's).
    contact_point : str, optional
        ``deviation`` (default), ``gradient`` or ``piecewise``.
    range_from : str, optional
        ``estimate`` (default) or ``fitted``.
    initial : dict, optional
        Starting values [SI] by name; ``contact_offset`` [m] starts the contact point of the
        curves given here (``--initial``).
    bounds : dict, optional
        ``{name: (lo, hi)}`` [SI] (``--bounds``).
    starts, seed, max_iterations : int, optional
        Number of starts, seed of the multi-start scan (None: the command line's default,
        ``adhfit._adhfit.FIT_DEFAULTS["seed"]``), iteration limit per start.
    spring_constant, sensitivity : float, optional
        Reading overrides [N/m], [m/V] for curve files (``--spring-constant``,
        ``--sensitivity``).
    stride : int, optional
        Keep every N-th row of curve files (None: every row, the command line's default).
    vcrit : float or (float, float), optional
        A critical sticking velocity v [m/s] (σ 1 % of it) or (v, σ) to fit as well.
    lateral : sequence of paths
        Lateral force records (friction loops) to fit jointly; need a scenario.
    k_lat : float, optional
        Lateral stiffness [N/m] of their lever (the start when ``k_lat`` is free).
    lateral_sign : str, optional
        ``tip`` (default) or ``lever``.
    strict : bool
        The stricter verdict (``--strict``): a misfit beyond 3x the noise makes a fit
        ``poor`` (by default it is a warning with its size).
    depth_profile : int, optional
        Fit each curve's modulus in this many windows of equal indentation depth, the
        contact point and baseline held (``--depth-profile N``): ``to_dict()["experiments"][k]
        ["depth_profile"]``, a list of ``from_m``, ``to_m``, ``E``, ``E_std_error``.

    Returns
    -------
    FitResult
        Its :meth:`FitResult.to_dict` is the command line's JSON. A fit that converges with
        a poor verdict, or does not converge, is returned (``status``), not raised.

    Raises
    ------
    InputError
        A curve file cannot be read (the message names the file).
    SettingError
        A setting or combination is refused (the message names the keyword as its flag).
    FitError
        No start gave a finite cost, or a simulation inside the fit failed.
    """
    s = _settings(
        probe=probe,
        scenario=scenario,
        free=free,
        model=model,
        experiment=experiment,
        noise=noise,
        baseline_slope=baseline_slope,
        baseline=baseline,
        weight_cp=weight_cp,
        smooth_height=smooth_height,
        retract_offset=retract_offset,
        max_indentation=max_indentation,
        force_window=force_window,
        range_m=range_m,
        segment=segment,
        contact_point=contact_point,
        range_from=range_from,
        initial=initial,
        bounds=bounds,
        starts=starts,
        seed=seed,
        max_iterations=max_iterations,
        spring_constant=spring_constant,
        sensitivity=sensitivity,
        stride=stride,
        vcrit=vcrit,
        lateral=lateral,
        k_lat=k_lat,
        lateral_sign=lateral_sign,
        strict=strict,
        depth_profile=depth_profile,
    )
    report, rows, points = _adhfit.fit(_as_list(curves), s)
    fits = [
        CurveFit(
            name=p["name"],
            kind=p["kind"],
            data=p["data"],
            model=p["model"],
            residual=p["residual"],
            in_fit=p["in_fit"],
            h=p.get("h"),
            segment=p.get("segment"),
            indentation=p.get("indentation"),
        )
        for p in points
    ]
    return FitResult(json.loads(report), fits, json.loads(rows))


def _expand(inputs: List[Any]) -> List[Any]:
    """Directories as the curve files in them (sorted, not recursive, those a curve format
    recognises), as ``adhfit fit DIR`` expands them (the library's ``curve_files``); files
    and curves as given. A path that does not exist is an InputError, as on the command line."""
    if any(isinstance(x, Curve) for x in inputs):
        return inputs
    files, _skipped = _adhfit.curve_files([os.fspath(x) for x in inputs])
    return [os.fspath(f) for f in files]


#: The columns of :meth:`MapResult.table` before and after the free parameters: those of
#: ``map.csv`` (``adhfit fit --batch --map-plot DIR``).
_PLACE = ["index", "x_m", "y_m", "ix", "iy", "status"]
_AFTER = [
    "contact_point_m",
    "contact_point_m_std_error",
    "baseline_n",
    "baseline_n_std_error",
    "rms_n",
    "r2",
    "file",
    "quality",
    "model",
    "verdict",
]


class MapResult:
    """The result of :func:`fit_map`: a row per curve, as ``adhfit fit --batch --json``.

    Attributes
    ----------
    rows : list of dict
        Per curve: ``file``, ``index``, ``status`` (``converged``, ``not_converged``,
        ``failed``), ``verdict``, ``error``, ``x_m``, ``y_m``, ``grid``, ``grid_size``
        (the map's [nx, ny]), ``values``
        (contact point, baseline, pull-off, maximum indentation, RMS over noise) and
        ``report`` (the curve's fit report, None where it failed).
    free : list of str
        The free parameters (for ``auto``, those of its richest candidate).
    """

    __slots__ = ("rows", "free", "_report")

    def __init__(
        self,
        rows: List[Dict[str, Any]],
        free: List[str],
        report: Optional[Tuple[str, bytes]] = None,
    ) -> None:
        self.rows = rows
        self.free = free
        # The report's page (JSON) and its map.csv, as the library made them from the fits.
        self._report = report

    def __len__(self) -> int:
        return len(self.rows)

    def __getstate__(self):
        return (self.rows, self.free, self._report)

    def __setstate__(self, state) -> None:
        self.rows, self.free = state[0], state[1]
        self._report = state[2] if len(state) > 2 else None

    def report(self, directory: PathLike) -> pathlib.Path:
        """Writes the batch's HTML report into ``directory`` (created if missing) as
        ``index.html``, with ``map.csv`` beside it: the page ``adhfit fit --batch --report DIR``
        writes (one self-contained file: heat maps, histogram, filter, every curve's data,
        model, residuals, values and verdict), written by the same library function.

        Returns
        -------
        pathlib.Path
            The path of ``index.html``.

        Raises
        ------
        InputError
            ``directory`` cannot be created or written (the message names it); nothing is
            left half-written.
        """
        if self._report is None:
            raise SettingError("report: this MapResult holds no report (fit the map again)")
        page, table = self._report
        return pathlib.Path(_adhfit.write_report(os.fspath(directory), page, table))

    def __repr__(self) -> str:
        verdicts = [r["verdict"] for r in self.rows]
        counts = ", ".join(f"{verdicts.count(v)} {v}" for v in ("good", "poor", "failed"))
        return f"MapResult({len(self.rows)} curves: {counts})"

    def records(self) -> List[Dict[str, Any]]:
        """A flat record per curve with the columns of ``map.csv``: ``index, x_m, y_m, ix,
        iy, status``, each free parameter and its ``_std_error``, ``contact_point_m``,
        ``contact_point_m_std_error``, ``baseline_n``, ``baseline_n_std_error``, ``rms_n``,
        ``r2``, ``file``, ``quality``, ``model``, ``verdict`` (None where a value is missing)."""
        out = []
        for r in self.rows:
            rep = r.get("report") or {}
            params = rep.get("parameters", {})
            ex = (rep.get("experiments") or [{}])[0]
            v = r.get("values") or {}
            grid = r.get("grid") or [None, None]
            rec: Dict[str, Any] = {
                "index": r["index"],
                "x_m": r.get("x_m"),
                "y_m": r.get("y_m"),
                "ix": grid[0],
                "iy": grid[1],
                "status": r["status"],
            }
            for f in self.free:
                p = params.get(f, {})
                rec[f] = p.get("value")
                rec[f + "_std_error"] = p.get("std_error")
            rec.update(
                contact_point_m=v.get("contact_point_m"),
                contact_point_m_std_error=v.get("contact_point_std_error_m"),
                baseline_n=v.get("baseline_n"),
                baseline_n_std_error=v.get("baseline_std_error_n"),
                rms_n=ex.get("rms"),
                r2=ex.get("r2"),
                file=r["file"],
                quality=ex.get("quality"),
                model=rep.get("model"),
                verdict=r["verdict"],
            )
            out.append(rec)
        return out

    def table(self) -> "pd.DataFrame":
        """The records as a pandas DataFrame (the columns of ``map.csv``).

        Raises
        ------
        ImportError
            pandas is not installed (the message says how to install it).
        """
        pd = _pandas("MapResult.table()")

        cols = _PLACE + [c for f in self.free for c in (f, f + "_std_error")] + _AFTER
        return pd.DataFrame(self.records(), columns=cols)

    @property
    def shape(self) -> Tuple[int, int]:
        """(ny, nx): the map's whole grid, as its file describes it (``grid_size``: a map
        extract, or a batch that fits part of a map, covers all of it), and at least the
        grid the curves' indices span (max index + 1); (0, 0) if no curve has a grid index."""
        grids = [r["grid"] for r in self.rows if r.get("grid")]
        if not grids:
            return (0, 0)
        sizes = [r["grid_size"] for r in self.rows if r.get("grid") and r.get("grid_size")]
        nx = max([g[0] + 1 for g in grids] + [s[0] for s in sizes])
        ny = max([g[1] + 1 for g in grids] + [s[1] for s in sizes])
        return (ny, nx)

    def grid(self, name: str) -> np.ndarray:
        """A quantity on the map's grid: a (ny, nx) float array (:attr:`shape`: the whole grid
        the file describes), ``[iy, ix]`` the curve at grid index (ix, iy), NaN where no
        curve or no value.

        ``name`` is a free parameter (its value), ``NAME_std_error``, or a column of
        :meth:`records` (``contact_point_m``, ``baseline_n``, ``rms_n``, ``r2``,
        ``quality``), or a key of the rows' ``values`` (``pull_off_n``,
        ``max_indentation_m``, ``rms_over_noise``).
        """
        out = np.full(self.shape, np.nan)
        for r, rec in zip(self.rows, self.records()):
            g = r.get("grid")
            if not g:
                continue
            value = rec.get(name)
            if value is None and name not in rec:
                value = (r.get("values") or {}).get(name)
            if isinstance(value, (int, float)):
                out[g[1], g[0]] = value
        return out


def fit_map(
    path_or_curves: Union[CurveLike, Iterable[CurveLike]],
    *,
    jobs: Optional[int] = None,
    shard: Optional[str] = None,
    probe: Optional[Probe] = None,
    scenario: Union[Scenario, PathLike, None] = None,
    free: Sequence[str] = (),
    model: Optional[str] = None,
    noise: Optional[float] = None,
    baseline_slope: bool = False,
    retract_offset: bool = False,
    max_indentation: Optional[float] = None,
    force_window: Optional[Tuple[float, float]] = None,
    range_m: Optional[Tuple[float, float]] = None,
    segment: Optional[str] = None,
    contact_point: Optional[str] = None,
    range_from: Optional[str] = None,
    initial: Optional[Mapping[str, float]] = None,
    bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
    starts: Optional[int] = None,
    seed: Optional[int] = None,
    max_iterations: Optional[int] = None,
    spring_constant: Optional[float] = None,
    sensitivity: Optional[float] = None,
    stride: Optional[int] = None,
    strict: bool = False,
) -> MapResult:
    """Fits every curve on its own, as ``adhfit fit --batch``: every curve of every file (a
    map's curves read one at a time), of every curve file of a directory, or every
    :class:`Curve` given.

    Parameters
    ----------
    path_or_curves : path, Curve, or a sequence of them
        Files or directories (not mixed with curves), or curves in memory.
    jobs : int, optional
        Threads (default: all cores), ``--jobs``.
    shard : str, optional
        ``"K/N"``: fit only share K of N (the curves whose position i in the batch has
        i mod N = K − 1), ``--shard``.
    probe, scenario, free, model, ..., strict :
        As :func:`fit`; each curve is fitted with them on its own.

    Returns
    -------
    MapResult
        A row per curve, failed curves included (their ``error`` says why); the batch goes
        on past a curve that cannot be read or fitted.

    Raises
    ------
    SettingError
        A setting that concerns every curve is refused (before any fit).
    InputError
        A path does not exist, or a directory holds no curve files (the message lists the
        extensions read), as ``adhfit fit --batch`` refuses them (exit 2) before any fit.
    """
    s = _settings(
        probe=probe,
        scenario=scenario,
        free=free,
        model=model,
        experiment=None,
        noise=noise,
        baseline_slope=baseline_slope,
        retract_offset=retract_offset,
        max_indentation=max_indentation,
        force_window=force_window,
        range_m=range_m,
        segment=segment,
        contact_point=contact_point,
        range_from=range_from,
        initial=initial,
        bounds=bounds,
        starts=starts,
        seed=seed,
        max_iterations=max_iterations,
        spring_constant=spring_constant,
        sensitivity=sensitivity,
        stride=stride,
        vcrit=None,
        lateral=(),
        k_lat=None,
        lateral_sign=None,
        strict=strict,
    )
    inputs = _expand(_as_list(path_or_curves))
    given = [("call", _call_text("adhfit.fit_map", fit_map, dict(locals(), path_or_curves=inputs)))]
    rows, free_names, page, table = _adhfit.fit_map(inputs, s, jobs, shard, _title(inputs), given)
    return MapResult(json.loads(rows), list(free_names), (page, bytes(table)))


def _title(inputs: List[Any]) -> str:
    """A report's title: the files' names (the first three, then how many more), or the
    count of curves in memory."""
    if inputs and isinstance(inputs[0], Curve):
        return f"{len(inputs)} curves"
    names = [os.path.basename(os.fspath(x)) for x in inputs[:3]]
    more = f" and {len(inputs) - 3} more" if len(inputs) > 3 else ""
    return ", ".join(names) + more


def _call_text(name: str, function: Any, given: Dict[str, Any]) -> str:
    """The call of ``function`` with the arguments in ``given`` that differ from its
    defaults, as Python text (curves in memory as their count)."""
    parts = []
    for p in inspect.signature(function).parameters.values():
        v = given.get(p.name, p.default)
        if p.default is inspect.Parameter.empty:
            items = _as_list(v)
            curves = sum(isinstance(x, Curve) for x in items)
            parts.append(f"<{curves} curves>" if curves else repr([os.fspath(x) for x in items]))
        elif v is not p.default and v != p.default:
            parts.append(f"{p.name}={v!r}")
    return f"{name}({', '.join(parts)})"
