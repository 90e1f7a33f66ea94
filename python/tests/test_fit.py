"""Fits from Python: a twin experiment recovers its parameters within 3 standard errors;
to_dict() and the map rows equal the command line's JSON for the same fit (the wall times
aside); the per-point model equals the command line's --curves CSV."""

import csv
import json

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


def test_auto_model_equals_cli_json(adhfit_bin):
    cli = run_cli(adhfit_bin, "fit", SHIPPED[1], "--radius", "6e-7", "--poisson", "0.17",
                  "--model", "auto", "--free", "E_star", "--json", ok=(0, 3))
    r = adhfit.fit(SHIPPED[1], probe=adhfit.Probe(radius=6e-7, poisson=0.17), free=["E_star"])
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
    assert grid.shape == m.shape == (17, 21)  # grid indices (9,4), (20,5), (16,16)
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
