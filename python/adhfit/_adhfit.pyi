"""Type stubs of the extension module adhfit._adhfit (see the docstrings of the Rust source)."""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, "os.PathLike[str]"]

__version__: str
FIT_DEFAULTS: Dict[str, int]

class Error(Exception): ...
class InputError(Error): ...
class SettingError(Error): ...
class FitError(Error): ...

class Curve:
    @staticmethod
    def from_arrays(
        height: npt.ArrayLike,
        force: npt.ArrayLike,
        segment: npt.ArrayLike,
        spring_constant: Optional[float] = None,
        name: str = "curve",
    ) -> "Curve": ...
    @property
    def name(self) -> str: ...
    @property
    def h(self) -> npt.NDArray[np.float64]: ...
    @property
    def force(self) -> npt.NDArray[np.float64]: ...
    @property
    def segment(self) -> npt.NDArray[np.uint8]: ...
    @property
    def tip_position(self) -> npt.NDArray[np.float64]: ...
    @property
    def height(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def time(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def retract_start(self) -> int: ...
    @property
    def spring_constant(self) -> Optional[float]: ...
    @property
    def meta(self) -> Optional[Dict[str, Any]]: ...
    def __len__(self) -> int: ...

def read(
    path: _Path, spring_constant: Optional[float] = None, sensitivity: Optional[float] = None
) -> List[Curve]: ...
def recognise(path: _Path) -> Optional[str]: ...
def curve_files(paths: Sequence[_Path]) -> Tuple[List[_Path], List[Tuple[_Path, str]]]: ...
def fit(
    curves: Sequence[Union[Curve, _Path]], settings: Dict[str, Any]
) -> Tuple[str, str, List[Dict[str, Any]]]: ...
def fit_map(
    inputs: Sequence[Union[Curve, _Path]],
    settings: Dict[str, Any],
    jobs: Optional[int] = None,
    shard: Optional[str] = None,
    title: str = "",
    given: Sequence[Tuple[str, str]] = (),
) -> Tuple[str, List[str], str, bytes]: ...
def write_report(directory: _Path, page: str, map_csv: bytes) -> _Path: ...
def simulate(
    scenario: _Path, model: str = "all", trace: bool = False
) -> List[Tuple[str, Optional[Dict[str, Any]]]]: ...
def synth(
    scenario: _Path,
    max_load: float,
    noise: float = 0.0,
    points: int = 1000,
    seed: int = 1,
    model: str = "ad2",
    contact_offset: float = 0.0,
    force_offset: float = 0.0,
    name: str = "synth",
) -> Curve: ...
def check_probe(
    file: Optional[_Path] = None,
    radius: Optional[float] = None,
    poisson: Optional[float] = None,
    probe_modulus: Optional[float] = None,
    probe_poisson: Optional[float] = None,
    tip: Optional[str] = None,
    half_angle: Optional[float] = None,
) -> None: ...
def check_scenario(path: _Path) -> str: ...
