"""Fits from Python: a twin experiment recovers its parameters within 3 standard errors;
to_dict() and the map rows equal the command line's JSON for the same fit (the wall times
aside); the per-point model equals the command line's --curves CSV."""

import csv
import json
import sys

import numpy as np
import pytest

import adhfit

from conftest import run_cli, without_wall_times

SCENARIO = "data/scenarios/paper_silica.toml"
SHIPPED = [f"data/curves/silica_{x}.csv" for x in ("0.5uN", "1uN", "2uN")]
FREE = ["a_F0", "F_L", "k_H", "E_star"]
JPK = "data/jpk/force-save-example.jpk-force"
MAP = "data/jpk/fmt-jpk-fd_map-data-reference-points.jpk-force-map"


def test_twin_fit_recovers_the_truth():
    sc = adhfit.Scenario.load(SCENARIO)
    # The scenario's values (docs/model.md §8): a_F0, F_L, k_H = W/(a_F0 F_L), E* of silica on
    # silica.
    a_f0, f_l, w = 0.336e-9, 5e-9, 0.5e-15
    e, nu = 75e9, 0.17
    truth = {"a_F0": a_f0, "F_L": f_l, "k_H": w / (a_f0 * f_l), "E_star": e / (2 * (1 - nu**2))}
    curves = [
        adhfit.synth(sc, load, noise=2e-9, seed=20 + i, contact_offset=1e-9 * i,
                     force_offset=-1e-9, name=f"twin{i}")
        for i, load in enumerate([0.5e-6, 1e-6, 2e-6])
    ]
    r = adhfit.fit(curves, scenario=sc, free=FREE, model="ad2", initial={"E_star": 30e9})
    assert r.converged and r.status == "good", r.reasons
    assert r.free == FREE
    for name, want in truth.items():
        se = r.std_errors[name]
        assert se is not None and se > 0
        assert abs(r.values[name] - want) < 3 * se, (name, r.values[name], want, se)
    # Per-curve predictions and residuals: model − data at every point.
    assert [c.name for c in r.curves] == ["twin0", "twin1", "twin2"]
    for c, curve in zip(r.curves, curves):
        assert np.array_equal(c.data, curve.force)
        assert np.array_equal(c.residual, c.model - c.data)
        assert np.array_equal(c.h, curve.h) and c.in_fit.all()
        # The residuals are the noise: RMS within 20 % of σ = 2 nN.
        assert np.sqrt(np.mean(c.residual**2)) == pytest.approx(2e-9, rel=0.2)
    assert r.correlation.shape == (4, 4)
    assert np.allclose(np.diag(r.correlation), 1.0)


def test_to_dict_equals_cli_json(adhfit_bin):
    cli = run_cli(adhfit_bin, "fit", *SHIPPED, "--scenario", SCENARIO,
                  "--free", ",".join(FREE), "--json")
    r = adhfit.fit(SHIPPED, scenario=SCENARIO, free=FREE, model="ad2")
    assert without_wall_times(r.to_dict()) == without_wall_times(json.loads(cli.stdout))


def test_probe_fit_of_read_curves_equals_cli_json(adhfit_bin, tmp_path):
    points = tmp_path / "points.csv"
    cli = run_cli(adhfit_bin, "fit", JPK, "--radius", "5e-6", "--poisson", "0.5", "--model",
                  "hertz", "--free", "E", "--max-indentation", "2e-6", "--json",
                  "--accept-poor", "--curves", str(points))
    r = adhfit.fit(adhfit.read(JPK), probe=adhfit.Probe(radius=5e-6, poisson=0.5),
                   free=["E"], model="hertz", max_indentation=2e-6)
    assert without_wall_times(r.to_dict()) == without_wall_times(json.loads(cli.stdout))
    rows = list(csv.DictReader(open(points)))
    (c,) = r.curves
    assert [float(x["model"]) for x in rows] == c.model.tolist()
    assert [float(x["residual"]) for x in rows] == c.residual.tolist()
    assert [x["in_fit"] == "1" for x in rows] == c.in_fit.tolist()


SPOT3 = "data/jpk/fmt-jpk-fd_spot3-0192.jpk-force"


@pytest.mark.parametrize("relative", [False, True])
def test_a_range_of_tip_positions_equals_the_cli(adhfit_bin, relative):
    # range_m= is --range: absolute tip positions, or from the fitted contact point with
    # range_from= given (nanite's "relative cp").
    lo, hi = (-0.1e-6, 0.15e-6) if relative else (17.95e-6, 18.2e-6)
    extra = ["--range-from", "fitted"] if relative else []
    cli = run_cli(adhfit_bin, "fit", SPOT3, "--radius", "10e-6", "--model", "hertz",
                  "--free", "E", "--range", f"{lo!r}:{hi!r}", *extra, "--json")
    r = adhfit.fit(SPOT3, probe=adhfit.Probe(radius=10e-6), free=["E"], model="hertz",
                   range_m=(lo, hi), range_from="fitted" if relative else None)
    assert without_wall_times(r.to_dict()) == without_wall_times(json.loads(cli.stdout))
    assert r.to_dict()["experiments"][0]["points"] == (124 if relative else 116)
    with pytest.raises(adhfit.SettingError, match="range_m"):
        adhfit.fit(SPOT3, probe=adhfit.Probe(radius=10e-6), free=["E"], range_m=(hi, lo))


@pytest.mark.parametrize(
    "tip, size",
    [("cone", {"half_angle": 30.0}), ("pyramid4", {"half_angle": 20.0}),
     ("sphere", {"radius": 40e-9})],
)
def test_a_tip_shape_equals_the_cli(adhfit_bin, tip, size):
    # tip= and half_angle= of Probe are --tip and --half-angle.
    flags = [x for k, v in size.items() for x in (f"--{k.replace('_', '-')}", repr(v))]
    cli = run_cli(adhfit_bin, "fit", SPOT3, "--tip", tip, *flags, "--free", "E", "--json")
    r = adhfit.fit(SPOT3, probe=adhfit.Probe(tip=tip, **size), free=["E"])
    assert without_wall_times(r.to_dict()) == without_wall_times(json.loads(cli.stdout))
    assert r.status == "good"
    with pytest.raises(adhfit.SettingError, match="half_angle="):
        adhfit.Probe(tip="cone")
    with pytest.raises(adhfit.SettingError, match="tip="):
        adhfit.fit(SPOT3, probe=adhfit.Probe(tip="cone", half_angle=30.0), free=["E"],
                   model="dmt")


def test_a_depth_profile_equals_the_cli(adhfit_bin):
    # depth_profile= is --depth-profile N: the windows in to_dict()["experiments"].
    cli = run_cli(adhfit_bin, "fit", SPOT3, "--radius", "10e-6", "--free", "E",
                  "--depth-profile", "3", "--json")
    r = adhfit.fit(SPOT3, probe=adhfit.Probe(radius=10e-6), free=["E"], depth_profile=3)
    assert without_wall_times(r.to_dict()) == without_wall_times(json.loads(cli.stdout))
    windows = r.to_dict()["experiments"][0]["depth_profile"]
    assert [sorted(w) for w in windows] == [["E", "E_std_error", "from_m", "points", "to_m"]] * 3
    with pytest.raises(adhfit.SettingError, match="^depth_profile: "):
        adhfit.fit(SPOT3, probe=adhfit.Probe(radius=10e-6), free=["E"], depth_profile=0)


def test_a_fixed_baseline_equals_the_cli(adhfit_bin):
    # baseline="fixed" is --baseline fixed: the offset held, named in the nuisance entry.
    cli = run_cli(adhfit_bin, "fit", SPOT3, "--tip", "cone", "--half-angle", "30",
                  "--baseline", "fixed", "--free", "E", "--json")
    r = adhfit.fit(SPOT3, probe=adhfit.Probe(tip="cone", half_angle=30.0), free=["E"],
                   baseline="fixed")
    assert without_wall_times(r.to_dict()) == without_wall_times(json.loads(cli.stdout))
    assert r.to_dict()["nuisance"][SPOT3]["baseline"] == "fixed"
    with pytest.raises(adhfit.SettingError, match="^baseline: "):
        adhfit.fit(SPOT3, probe=adhfit.Probe(radius=10e-6), free=["E"], baseline="held")


def test_contact_point_weights_equal_the_cli(adhfit_bin):
    # weight_cp= is --weight-cp DIST_M: the distance named in the nuisance entry.
    cli = run_cli(adhfit_bin, "fit", SPOT3, "--radius", "10e-6", "--weight-cp", "1e-6",
                  "--free", "E", "--json")
    r = adhfit.fit(SPOT3, probe=adhfit.Probe(radius=10e-6), free=["E"], weight_cp=1e-6)
    assert without_wall_times(r.to_dict()) == without_wall_times(json.loads(cli.stdout))
    assert r.to_dict()["nuisance"][SPOT3]["weight_cp_m"] == 1e-6
    with pytest.raises(adhfit.SettingError, match="^weight_cp: "):
        adhfit.fit(SPOT3, probe=adhfit.Probe(radius=10e-6), free=["E"], weight_cp=-1e-6)


def test_a_smoothed_height_equals_the_cli(adhfit_bin):
    # smooth_height=True is --smooth-height: the windows named in the nuisance entry.
    cli = run_cli(adhfit_bin, "fit", SPOT3, "--radius", "10e-6", "--smooth-height",
                  "--free", "E", "--json")
    r = adhfit.fit(SPOT3, probe=adhfit.Probe(radius=10e-6), free=["E"], smooth_height=True)
    assert without_wall_times(r.to_dict()) == without_wall_times(json.loads(cli.stdout))
    windows = r.to_dict()["nuisance"][SPOT3]["smooth_height"]
    assert windows == {"approach_window": 15, "retract_window": 31}


def test_strict_reads_a_misfit_as_poor_as_the_cli_does(adhfit_bin):
    # Hertz leaves a misfit of 3.1x the noise on the shipped cell curve: a warning by default,
    # a reason with strict=True (--strict), the same report as the command line's either way.
    probe = adhfit.Probe(radius=5e-6, poisson=0.5)
    plain = adhfit.fit(JPK, probe=probe, free=["E"])
    strict = adhfit.fit(JPK, probe=probe, free=["E"], strict=True)
    assert plain.status == "good" and any("systematic misfit" in w for w in plain.warnings)
    assert strict.status == "poor" and strict.reasons[0].startswith("misfit:")
    assert strict.values["E"] == plain.values["E"]
    cli = run_cli(adhfit_bin, "fit", JPK, "--radius", "5e-6", "--poisson", "0.5", "--free", "E",
                  "--strict", "--json", "--accept-poor")
    assert without_wall_times(strict.to_dict()) == without_wall_times(json.loads(cli.stdout))


def test_auto_model_equals_cli_json(adhfit_bin):
    cli = run_cli(adhfit_bin, "fit", SHIPPED[1], "--radius", "6e-7", "--poisson", "0.17",
                  "--model", "auto", "--free", "E_star", "--json", ok=(0, 3))
    r = adhfit.fit(SHIPPED[1], probe=adhfit.Probe(radius=6e-7, poisson=0.17), free=["E_star"],
                   model="auto")
    d = r.to_dict()
    assert "model_selection" in d
    assert without_wall_times(d) == without_wall_times(json.loads(cli.stdout))


def test_fit_map_rows_equal_cli_batch_json(adhfit_bin):
    cli = run_cli(adhfit_bin, "fit", MAP, "--batch", "--radius", "5e-6", "--model", "hertz",
                  "--free", "E", "--json", "--jobs", "2", ok=(0, 1, 3))
    m = adhfit.fit_map(MAP, probe=adhfit.Probe(radius=5e-6), free=["E"], model="hertz", jobs=2)
    assert without_wall_times(m.rows) == without_wall_times(json.loads(cli.stdout))
    # The same curves in memory give the same rows.
    mem = adhfit.fit_map(adhfit.read(MAP), probe=adhfit.Probe(radius=5e-6), free=["E"],
                         model="hertz")
    assert without_wall_times(mem.rows) == without_wall_times(m.rows)


def test_map_grid_and_table():
    m = adhfit.fit_map(MAP, probe=adhfit.Probe(radius=5e-6), free=["E"], model="hertz")
    assert len(m) == 3 and m.free == ["E"]
    grid = m.grid("E")
    # The map's whole 25 × 25 grid (its header's), not the span of its three curves' indices
    # (9,4), (20,5), (16,16), which would be 17 × 21.
    assert grid.shape == m.shape == (25, 25)
    assert all(r["grid_size"] == [25, 25] for r in m.rows)
    for r in m.rows:
        ix, iy = r["grid"]
        value = r["report"]["parameters"]["E"]["value"] if r["report"] else np.nan
        assert np.array_equal(grid[iy, ix], value, equal_nan=True)
    assert np.isnan(grid).sum() == grid.size - sum(r["report"] is not None for r in m.rows)
    pd = pytest.importorskip("pandas")
    t = m.table()
    assert isinstance(t, pd.DataFrame) and len(t) == 3
    assert list(t.columns[:8]) == ["index", "x_m", "y_m", "ix", "iy", "status", "E", "E_std_error"]
    assert t["verdict"].tolist() == [r["verdict"] for r in m.rows]


def test_shards_partition_a_batch():
    probe = adhfit.Probe(radius=5e-6)
    files = [MAP, JPK]  # 3 + 1 curves, positions 0..3
    whole = adhfit.fit_map(files, probe=probe, free=["E"], model="hertz")
    parts = [adhfit.fit_map(files, probe=probe, free=["E"], model="hertz", shard=f"{k}/2")
             for k in (1, 2)]
    assert [r["file"] for r in parts[0].rows] == [whole.rows[0]["file"], whole.rows[2]["file"]]
    assert [r["file"] for r in parts[1].rows] == [whole.rows[1]["file"], whole.rows[3]["file"]]


def _map_extract(src, dst, keep):
    """A copy of the JPK map `src` at `dst` with only the curves whose folder number N
    (`index/N/`) `keep` accepts, as JPK's extracts are."""
    import zipfile

    with zipfile.ZipFile(src) as z, zipfile.ZipFile(dst, "w") as out:
        for info in z.infolist():
            parts = info.filename.split("/")
            if parts[0] == "index" and len(parts) > 2 and parts[1] and not keep(int(parts[1])):
                continue
            out.writestr(info, z.read(info.filename))


def test_grid_covers_the_whole_map_of_a_synthetic_25x25(adhfit_bin, tmp_path):
    """A synthetic 25 × 25 map, fitted whole, as an extract of its middle (a file), and as
    curves in memory: grid() is 25 × 25 each time, each curve at its cell."""
    full = tmp_path / "map.jpk-force-map"
    run_cli(adhfit_bin, "synth", "--scenario", "data/scenarios/cellhesion_map.toml", "--map", "25x25",
            "--max-load", "1e-9", "--points", "40", "--vary", "E_star=2e3..8e3",
            "-o", str(full))
    probe = adhfit.Probe(radius=5e-6)
    whole = adhfit.fit_map(full, probe=probe, free=["E_star"], model="hertz")
    assert len(whole) == 625 and whole.shape == (25, 25)
    e = whole.grid("E_star")
    assert not np.isnan(e).any()
    # Curve N in cell (N mod 25, N div 25).
    for r in whole.rows:
        assert r["grid"] == [r["index"] % 25, r["index"] // 25]
        assert e[r["index"] // 25, r["index"] % 25] == r["report"]["parameters"]["E_star"]["value"]
    # An extract keeping rows 4..12 and columns 3..19: the grid is still the map's.
    inner = lambda n: 4 <= n // 25 <= 12 and 3 <= n % 25 <= 19
    part = tmp_path / "part.jpk-force-map"
    _map_extract(full, part, inner)
    for m in (
        adhfit.fit_map(part, probe=probe, free=["E_star"], model="hertz"),
        adhfit.fit_map([c for i, c in enumerate(adhfit.read(full)) if inner(i)], probe=probe,
                       free=["E_star"], model="hertz"),
    ):
        assert len(m) == 9 * 17
        g = m.grid("E_star")
        assert g.shape == m.shape == (25, 25)
        kept = np.array([[inner(25 * iy + ix) for ix in range(25)] for iy in range(25)])
        assert np.isnan(g[~kept]).all()
        assert np.array_equal(g[kept], e[kept])


def test_results_table_and_per_curve_arrays(adhfit_bin, tmp_path):
    pd = pytest.importorskip("pandas")
    points = tmp_path / "points.csv"
    cli = run_cli(adhfit_bin, "fit", *SHIPPED, "--scenario", SCENARIO, "--free",
                  ",".join(FREE), "--json", "--curves", str(points), ok=(0, 3))
    want = json.loads(cli.stdout)
    r = adhfit.fit(SHIPPED, scenario=SCENARIO, free=FREE)
    t = r.table()
    assert isinstance(t, pd.DataFrame)
    assert list(t.columns) == ["experiment", "kind", "name", "value", "std_error", "unit"]
    par = t[t.kind == "parameter"]
    assert par.name.tolist() == FREE
    assert par.value.tolist() == [r.values[k] for k in FREE]
    assert par.std_error.tolist() == [r.std_errors[k] for k in FREE]
    assert par.unit.tolist() == [want["parameters"][k]["unit"] for k in FREE]
    assert par.experiment.isna().all()
    der = t[t.kind == "derived"]
    assert der.name.tolist() == list(want["derived"])
    # Per curve: the nuisances with their errors, the contact point, indentation, noise.
    for name, n in want["nuisance"].items():
        rows = t[t.experiment == name]
        nu = rows[rows.kind == "nuisance"].set_index("name")
        assert nu.loc["contact_offset", "value"] == n["contact_offset"]
        assert nu.loc["contact_offset", "unit"] == "m"
        assert nu.loc["force_offset", "value"] == n["force_offset"]
        assert nu.loc["force_offset", "std_error"] == n["std_errors"]["force_offset"]
        cu = rows[rows.kind == "curve"].set_index("name")
        assert cu.loc["contact_point", "value"] == n["contact_point"]["tip_position_m"]
        assert cu.loc["max_indentation", "value"] == n["max_indentation_m"]
        assert cu.loc["noise", "value"] == n["noise"]
        fi = rows[rows.kind == "fit"].set_index("name")
        ex = next(e for e in want["experiments"] if e["name"] == name)
        assert fi.loc["rms", "value"] == ex["rms"] and fi.loc["rms", "unit"] == "N"
    # The per-curve arrays, in input order.
    names = list(want["nuisance"])
    assert r.contact_point.tolist() == [want["nuisance"][k]["contact_point"]["tip_position_m"]
                                        for k in names]
    assert r.max_indentation.tolist() == [want["nuisance"][k]["max_indentation_m"]
                                          for k in names]
    rows = list(csv.DictReader(open(points)))
    assert len(r.indentation) == 3
    for c, ind in zip(r.curves, r.indentation):
        assert ind is c.indentation
        mine = [x for x in rows if x["experiment"] == c.name]
        assert [float(x["overlap_m"]) for x in mine] == ind.tolist()
        assert np.array_equal(ind, c.h - want["nuisance"][c.name]["contact_offset"])
    # A single curve from a file: the same layout.
    one = adhfit.fit(JPK, probe=adhfit.Probe(radius=5e-6, poisson=0.5), free=["E"])
    t = one.table()
    assert t[t.kind == "parameter"].name.tolist() == ["E"]
    assert one.contact_point.shape == one.max_indentation.shape == (1,)
    # It pickles with its table.
    import pickle
    again = pickle.loads(pickle.dumps(one))
    assert again.table().equals(t) and again.contact_point.tolist() == one.contact_point.tolist()


def test_tables_without_pandas_say_how_to_install_it(monkeypatch):
    r = adhfit.fit(JPK, probe=adhfit.Probe(radius=5e-6, poisson=0.5), free=["E"])
    m = adhfit.fit_map(MAP, probe=adhfit.Probe(radius=5e-6), free=["E"])
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas raises ImportError
    for call, what in ((r.table, "FitResult.table()"), (m.table, "MapResult.table()")):
        with pytest.raises(ImportError) as e:
            call()
        msg = str(e.value)
        assert "pandas" in msg and "pip install pandas" in msg and what in msg, msg


JKR_GEL = "data/soft/jkr_gel.csv"


def test_jkr_fit_recovers_the_gel_and_equals_cli_json(adhfit_bin):
    # The shipped JKR curve (scripts/jkr_curve.py): E = 15 kPa, w_adh = 1 mJ/m², R = 5 µm.
    probe = adhfit.Probe(radius=5e-6, poisson=0.5)
    r = adhfit.fit(JKR_GEL, probe=probe, free=["E", "w_adh"], model="jkr")
    d = r.to_dict()
    assert d["model"] == "jkr"
    for name, truth in (("E", 15e3), ("w_adh", 1e-3)):
        p = d["parameters"][name]
        assert abs(p["value"] - truth) < 3 * p["std_error"], (name, p)
    cli = run_cli(adhfit_bin, "fit", JKR_GEL, "--radius", "5e-6", "--poisson", "0.5",
                  "--model", "jkr", "--free", "E,w_adh", "--json")
    assert without_wall_times(d) == without_wall_times(json.loads(cli.stdout))
    with pytest.raises(adhfit.SettingError, match="w_adh"):
        adhfit.fit(JKR_GEL, probe=probe, free=["E"], model="jkr")
