"""One meaning per call: every keyword of the Python functions is a flag of the command line
with the same default, argument by argument (compared with the `[default: …]` values and
switches of `adhfit fit --help`, `adhfit synth --help` and `adhfit simulate --help`), and the
README's calls give the command line's values (the main job with a scenario, and the Dask
line over the shipped map)."""

import inspect
import json
import re

import pytest

import adhfit

from conftest import run_cli, without_wall_times

SCENARIO = "data/scenarios/paper_silica.toml"
SHIPPED = [f"data/curves/silica_{x}.csv" for x in ("0.5uN", "1uN", "2uN")]
FREE = ["a_F0", "F_L", "k_H", "E_star"]
MAP = "data/jpk/fmt-jpk-fd_map2x2_extracted.jpk-force-map"

#: adhfit.fit's keywords and the flags of `adhfit fit` that give them.
FIT = {
    "scenario": "--scenario",
    "free": "--free",
    "model": "--model",
    "experiment": "--experiment",
    "noise": "--noise",
    "baseline_slope": "--baseline-slope",
    "retract_offset": "--retract-offset",
    "max_indentation": "--max-indentation",
    "force_window": "--force-window",
    "range_m": "--range",
    "segment": "--segment",
    "contact_point": "--contact-point",
    "range_from": "--range-from",
    "initial": "--initial",
    "bounds": "--bounds",
    "starts": "--starts",
    "seed": "--seed",
    "max_iterations": "--max-iterations",
    "spring_constant": "--spring-constant",
    "sensitivity": "--sensitivity",
    "stride": "--stride",
    "vcrit": "--vcrit",
    "lateral": "--lateral",
    "k_lat": "--k-lat",
    "lateral_sign": "--lateral-sign",
    "strict": "--strict",
    "depth_profile": "--depth-profile",
    "baseline": "--baseline",
    "weight_cp": "--weight-cp",
    "smooth_height": "--smooth-height",
}
#: adhfit.fit_map's own keywords (the others are adhfit.fit's).
FIT_MAP = {"jobs": "--jobs", "shard": "--shard"}
#: adhfit.Probe's fields (the probe= keyword of fit and fit_map).
PROBE = {
    "radius": "--radius",
    "poisson": "--poisson",
    "probe_modulus": "--probe-modulus",
    "probe_poisson": "--probe-poisson",
    "file": "--probe",
    "tip": "--tip",
    "half_angle": "--half-angle",
}
#: Flags of `adhfit fit` with no keyword: outputs and what the terminal shows (a Python call
#: returns its results), and the choice between a joint fit and a batch (fit or fit_map).
FIT_CLI_ONLY = {
    "--output",
    "--curves",
    "--plot",
    "--batch",
    "--summary",
    "--map-plot",
    "--map-scale",
    "--report",
    "--accept-poor",
    "--quiet",
    "--json",
    "--verbose",
    "--force",
    "--help",
}
#: adhfit.synth's keywords and the flags of `adhfit synth`.
SYNTH = {
    "max_load": "--max-load",
    "noise": "--noise",
    "points": "--points",
    "seed": "--seed",
    "model": "--model",
    "contact_offset": "--contact-offset",
    "force_offset": "--force-offset",
}
#: adhfit.simulate's keywords and the flags of `adhfit simulate`.
SIMULATE = {"model": "--model"}


def cli_flags(exe, command):
    """The flags of `adhfit COMMAND --help`: {flag: (takes_value, default or None)}."""
    text = run_cli(exe, command, "--help").stdout
    opts = text.split("Options:", 1)[1]
    flags, last = {}, None
    for line in opts.splitlines():
        m = re.match(
            r"^\s+(?:-\w, )?(--[a-z][a-z0-9-]*)( <[^>]+>(?:\.\.\.)?)?(?:\s{2,}(.*))?$", line
        )
        if m:
            last = m.group(1)
            flags[last] = [m.group(2) is not None, m.group(3) or ""]
        elif last:
            flags[last][1] += " " + line.strip()
    out = {}
    for flag, (value, help_text) in flags.items():
        d = re.search(r"\[default: ([^\]]*)\]", help_text)
        out[flag] = (value, d.group(1) if d else None)
    return out


def parsed(text):
    """A `[default: …]` value as Python reads it."""
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def check_defaults(fn, table, flags, fixed=()):
    """Each keyword of `fn` in `table` has its flag's default: the same value, or None where
    the library's default stands behind it (adhfit._adhfit.FIT_DEFAULTS names it); unset
    (None, or an empty sequence) where the flag has no default; False for a switch."""
    params = inspect.signature(fn).parameters
    for arg, flag in table.items():
        assert arg in params, f"{fn.__name__} has no keyword {arg} ({flag})"
        assert flag in flags, f"{flag} is not a flag ({fn.__name__}'s {arg})"
        default = params[arg].default
        takes_value, cli = flags[flag]
        where = f"{fn.__name__}({arg}=…) against {flag}"
        if arg in fixed:
            continue
        if not takes_value:
            assert default is False, f"{where}: a switch defaults to False, not {default!r}"
        elif cli is None:
            assert default is None or default == (), (
                f"{where}: the flag has no default, the keyword {default!r}"
            )
        elif default is None:
            lib = adhfit._adhfit.FIT_DEFAULTS
            assert arg in lib, f"{where}: None, but the library's default is not known"
            assert lib[arg] == parsed(cli), (
                f"{where}: the library's {lib[arg]!r}, the command line's {cli!r}"
            )
        else:
            assert default == parsed(cli), f"{where}: {default!r}, the command line's {cli!r}"


def test_fit_keywords_are_the_flags_with_their_defaults(adhfit_bin):
    flags = cli_flags(adhfit_bin, "fit")
    check_defaults(adhfit.fit, FIT, flags)
    check_defaults(
        adhfit.fit_map,
        {k: v for k, v in FIT.items() if k in inspect.signature(adhfit.fit_map).parameters},
        flags,
    )
    check_defaults(adhfit.fit_map, FIT_MAP, flags)
    check_defaults(adhfit.Probe, PROBE, flags)
    # Every flag is a keyword or said to be the command line's own; every keyword a flag.
    covered = set(FIT.values()) | set(FIT_MAP.values()) | set(PROBE.values()) | FIT_CLI_ONLY
    assert set(flags) <= covered, f"flags without a keyword: {sorted(set(flags) - covered)}"
    assert set(flags) >= covered - {"--map-scale"}, sorted(covered - set(flags))
    own = {"curves", "probe"}
    assert set(inspect.signature(adhfit.fit).parameters) == set(FIT) | own
    map_params = set(inspect.signature(adhfit.fit_map).parameters)
    assert map_params <= set(FIT) | set(FIT_MAP) | {"path_or_curves", "probe"}
    # fit_map's keywords default as fit's.
    fit_params = inspect.signature(adhfit.fit).parameters
    for k, p in inspect.signature(adhfit.fit_map).parameters.items():
        if k in fit_params:
            assert p.default == fit_params[k].default, k
    # No model is chosen in Python: the library chooses, as without --model.
    assert fit_params["model"].default is None


def test_synth_and_simulate_keywords_are_the_flags_with_their_defaults(adhfit_bin):
    check_defaults(adhfit.synth, SYNTH, cli_flags(adhfit_bin, "synth"), fixed=("max_load",))
    check_defaults(adhfit.simulate, SIMULATE, cli_flags(adhfit_bin, "simulate"))


def test_the_readme_main_job_gives_the_command_line_values(adhfit_bin):
    cli = run_cli(
        adhfit_bin,
        "fit",
        *SHIPPED,
        "--scenario",
        SCENARIO,
        "--free",
        ",".join(FREE),
        "--json",
        ok=(0, 3),
    )
    r = adhfit.fit(SHIPPED, scenario=adhfit.Scenario.load(SCENARIO), free=FREE)
    want = json.loads(cli.stdout)
    assert r.model == want["model"] == "AD2"
    assert without_wall_times(r.to_dict()) == without_wall_times(want)


def test_the_readme_dask_line_gives_the_command_line_values(adhfit_bin):
    """`client.map(adhfit.fit, curves, probe=probe, free=["E"])` calls adhfit.fit on each
    curve of the map: the values of `adhfit fit MAP --batch --radius … --free E`."""
    probe = adhfit.Probe(radius=5e-6, poisson=0.5)
    cli = run_cli(
        adhfit_bin,
        "fit",
        MAP,
        "--batch",
        "--radius",
        "5e-6",
        "--poisson",
        "0.5",
        "--free",
        "E",
        "--json",
        ok=(0, 1, 3),
    )
    rows = json.loads(cli.stdout)
    curves = adhfit.read(MAP)
    assert len(rows) == len(curves) == 4
    fitted = 0
    for row, curve in zip(rows, curves):
        if row["report"] is None:
            # A curve the command line cannot fit is an error from Python, with its reason.
            with pytest.raises(adhfit.Error):
                adhfit.fit(curve, probe=probe, free=["E"])
            continue
        r = adhfit.fit(curve, probe=probe, free=["E"])
        want = row["report"]
        assert r.model == want["model"] == "hertz", row["file"]
        assert r.values == {k: v["value"] for k, v in want["parameters"].items()}, row["file"]
        assert r.std_errors == {k: v["std_error"] for k, v in want["parameters"].items()}
        assert r.status == want["status"]
        fitted += 1
    assert fitted >= 3
