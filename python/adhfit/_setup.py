"""What a fit or simulation is set up with: a probe–sample description (:class:`Probe`,
for force curves) or a scenario file (:class:`Scenario`, for impacts and joint fits)."""

from __future__ import annotations

import hashlib
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Union

from . import _adhfit

PathLike = Union[str, "os.PathLike[str]"]


@dataclass(frozen=True)
class Probe:
    """A probe–sample description for force-curve fits, as ``adhfit fit --radius ...``.

    Parameters
    ----------
    radius : float, optional
        Probe radius R [m] (paraboloid, sphere or cylinder), ``--radius``.
    poisson : float, optional
        Poisson ratio ν of the sample in (−1, 0.5] (default 0.5), ``--poisson``.
    probe_modulus : float, optional
        Young's modulus [Pa] of an elastic probe, ``--probe-modulus``; without it the probe is
        rigid.
    probe_poisson : float, optional
        Poisson ratio of an elastic probe, ``--probe-poisson``.
    file : str or os.PathLike, optional
        A probe–sample TOML file (``--probe``); the values above override it.
    tip : str, optional
        Tip shape, ``--tip``: ``"paraboloid"`` (default; Hertz and the adhesion models),
        ``"sphere"`` (exact Sneddon), ``"cone"``, ``"pyramid3"``, ``"pyramid4"`` (Bilodeau) or
        ``"cylinder"`` (flat punch); the shapes other than the paraboloid fit elastically.
    half_angle : float, optional
        A cone's half-opening angle or a pyramid's face angle [degrees], ``--half-angle``.

    Raises
    ------
    InputError
        A value is outside its physical range, or the file cannot be read (the message names
        the flag or the file's key).
    """

    radius: Optional[float] = None
    poisson: Optional[float] = None
    probe_modulus: Optional[float] = None
    probe_poisson: Optional[float] = None
    file: Optional[str] = None
    tip: Optional[str] = None
    half_angle: Optional[float] = None

    def __post_init__(self) -> None:
        if self.file is not None:
            object.__setattr__(self, "file", os.fspath(self.file))
        _adhfit.check_probe(
            self.file,
            self.radius,
            self.poisson,
            self.probe_modulus,
            self.probe_poisson,
            self.tip,
            self.half_angle,
        )

    @classmethod
    def load(cls, path: PathLike, **overrides: Union[None, float, str]) -> "Probe":
        """The description of the probe–sample file ``path`` ([probe], [sample], [adhesion]
        tables, units in the keys), with keyword overrides as the flags give them."""
        return cls(file=os.fspath(path), **overrides)

    def _settings(self) -> dict:
        return {
            "probe_file": self.file,
            "radius": self.radius,
            "poisson": self.poisson,
            "probe_modulus": self.probe_modulus,
            "probe_poisson": self.probe_poisson,
            "tip": self.tip,
            "half_angle": self.half_angle,
        }


class Scenario:
    """A scenario file (TOML: particle, target, contact, impact, integration), read and
    checked: the fixed parameters of a fit with ``scenario=``, and the scene of
    :func:`adhfit.simulate` and :func:`adhfit.synth`.

    A scenario pickles with its text: unpickled where its path does not hold the same text
    (another machine), it is written to a file in the temporary directory and used from
    there.

    Attributes
    ----------
    path : str
        The file the library reads.
    name : str
        The scenario's ``name`` (empty if it gives none).
    text : str
        The file's content when it was loaded.
    """

    __slots__ = ("path", "name", "text")

    def __init__(self, path: PathLike, text: Optional[str] = None) -> None:
        path = os.fspath(path)
        if text is None:
            try:
                text = Path(path).read_text(encoding="utf-8")
            except OSError:
                text = ""  # the library's check below names the file and the reason
        self.path = path
        self.text = text
        self.name = _adhfit.check_scenario(path)

    @classmethod
    def load(cls, path: PathLike) -> "Scenario":
        """Reads and checks the scenario at ``path``.

        Raises
        ------
        InputError
            The file cannot be read, is not valid TOML of the layout, or a value is outside
            its physical range (the message names the file and the field).
        """
        return cls(path)

    def __reduce__(self):
        return (_restore_scenario, (self.path, self.text))

    def __repr__(self) -> str:
        return f"Scenario({self.path!r}, name={self.name!r})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and other.text == self.text

    def __hash__(self) -> int:
        return hash(self.text)


def _restore_scenario(path: str, text: str) -> Scenario:
    """A pickled scenario: its path where that still holds its text, else a copy of the text
    in the temporary directory (named by its hash, so each worker writes it once)."""
    try:
        same = Path(path).read_text(encoding="utf-8") == text
    except OSError:
        same = False
    if not same:
        digest = hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
        copy = Path(tempfile.gettempdir()) / f"adhfit-scenario-{digest}.toml"
        if not copy.exists():
            tmp = copy.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_text(text, encoding="utf-8")
            os.replace(tmp, copy)
        path = str(copy)
    return Scenario(path, text)


def scenario_path(scenario: Union[Scenario, PathLike, None]) -> Optional[str]:
    """The path of a scenario given as a :class:`Scenario` or a path."""
    if scenario is None:
        return None
    if isinstance(scenario, Scenario):
        return scenario.path
    return os.fspath(scenario)
