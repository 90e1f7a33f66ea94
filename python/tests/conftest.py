"""Shared fixtures: the repository root (tests run from it, so curve names match the command
line's), the command-line binary the bindings are compared with, and the shipped data."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _binary() -> Path:
    """The `adhfit` binary: $ADHFIT_BIN, else the release build of the workspace (in
    $CARGO_TARGET_DIR or target/), built if missing."""
    if os.environ.get("ADHFIT_BIN"):
        return Path(os.environ["ADHFIT_BIN"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    exe = target / "release" / "adhfit"
    if not exe.exists():
        cargo = shutil.which("cargo")
        if cargo is None:
            pytest.fail("no adhfit binary: set ADHFIT_BIN or build it (cargo build --release)")
        subprocess.run([cargo, "build", "--release", "--bin", "adhfit"], cwd=ROOT, check=True)
    return exe


@pytest.fixture(scope="session")
def adhfit_bin() -> Path:
    return _binary()


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    """Every test runs in the repository root, with the paths the command line is given."""
    monkeypatch.chdir(ROOT)


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


def run_cli(exe: Path, *args: str, ok=(0,)) -> subprocess.CompletedProcess:
    """Runs `adhfit ARGS` in the repository root; fails the test on an unexpected exit."""
    p = subprocess.run([str(exe), *args], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode in ok, f"adhfit {' '.join(args)}: exit {p.returncode}\n{p.stderr}"
    return p


def without_wall_times(x):
    """`x` without its `wall_time_s` entries (they differ between any two runs)."""
    if isinstance(x, dict):
        return {k: without_wall_times(v) for k, v in x.items() if k != "wall_time_s"}
    if isinstance(x, list):
        return [without_wall_times(v) for v in x]
    return x
