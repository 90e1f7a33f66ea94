"""simulate and synth from Python against the command line on the same scenario."""

import csv
import json

import numpy as np

import adhfit

from conftest import run_cli, without_wall_times

SCENARIO = "data/scenarios/paper_silica.toml"


def test_simulate_equals_cli_json(adhfit_bin, tmp_path):
    trace = tmp_path / "trace.csv"
    cli = run_cli(adhfit_bin, "simulate", SCENARIO, "--model", "all", "--json",
                  "--trace", str(trace))
    runs = adhfit.simulate(adhfit.Scenario.load(SCENARIO), "all", trace=True)
    assert [s.model for s in runs] == ["AnD", "AD1", "AD2"]
    want = json.loads(cli.stdout)
    assert without_wall_times([s.to_dict() for s in runs]) == without_wall_times(want)
    rows = list(csv.DictReader(open(trace)))
    for s in runs:
        mine = [r for r in rows if r["model"] == s.model]
        assert len(s.trace["t_s"]) == len(mine)
        assert s.trace["t_s"].tolist() == [float(r["t_s"]) for r in mine]
        assert s.trace["f_n_N"].tolist() == [float(r["f_n_N"]) for r in mine]
        assert s.trace["event"].tolist() == [r["event"] for r in mine]
    ad2 = adhfit.simulate(SCENARIO, "ad2")
    assert ad2.trace is None and ad2.rebound["e_n"] == runs[2].rebound["e_n"]
    # The default is the command line's: all three models.
    every = adhfit.simulate(SCENARIO)
    assert [s.model for s in every] == [s.model for s in runs]
    assert every[2].rebound == ad2.rebound


def test_synth_equals_cli(adhfit_bin, tmp_path):
    out = tmp_path / "s.csv"
    run_cli(adhfit_bin, "synth", "--scenario", SCENARIO, "--max-load", "1e-6", "--noise",
            "2e-9", "--seed", "7", "--points", "200", "--contact-offset", "1e-9", "-o", str(out))
    c = adhfit.synth(SCENARIO, 1e-6, noise=2e-9, seed=7, points=200, contact_offset=1e-9)
    rows = [r for r in csv.reader(l for l in open(out) if not l.startswith("#"))][1:]
    # The CSV holds nm and nN in shortest round-trip form of the scaled values.
    assert np.allclose([float(r[0]) * 1e-9 for r in rows], c.h, rtol=1e-15, atol=0)
    assert np.allclose([float(r[1]) * 1e-9 for r in rows], c.force, rtol=1e-15, atol=0)
    assert [r[2] == "retract" for r in rows] == c.segment.astype(bool).tolist()
