"""Everything that crosses a process boundary pickles: curves (bit for bit), probes,
scenarios (with their text, usable where the file is not), results."""

import pickle

import numpy as np

import adhfit

MAP = "data/jpk/fmt-jpk-fd_map-data-reference-points.jpk-force-map"


def round_trip(x):
    return pickle.loads(pickle.dumps(x))


def test_curves():
    for c in adhfit.read(MAP) + [adhfit.synth("data/scenarios/paper_silica.toml", 1e-6, noise=1e-9)]:
        d = round_trip(c)
        assert isinstance(d, adhfit.Curve) and d.name == c.name
        for attr in ("h", "force", "segment", "tip_position"):
            assert getattr(d, attr).tobytes() == getattr(c, attr).tobytes(), attr
        for attr in ("time", "height"):
            a, b = getattr(c, attr), getattr(d, attr)
            assert (a is None and b is None) or a.tobytes() == b.tobytes()
        assert d.meta == c.meta and d.spring_constant == c.spring_constant


def test_probe_and_scenario(tmp_path):
    p = adhfit.Probe(radius=5e-6, poisson=0.4)
    assert round_trip(p) == p
    copy = tmp_path / "sc.toml"
    copy.write_text(open("data/scenarios/paper_silica.toml").read())
    sc = adhfit.Scenario.load(copy)
    blob = pickle.dumps(sc)
    copy.unlink()  # as on a worker without the file
    again = pickle.loads(blob)
    assert again == sc and again.name == "paper_silica" and again.path != str(copy)
    assert adhfit.simulate(again, "ad2").to_dict()["rebound"] == adhfit.simulate(
        "data/scenarios/paper_silica.toml", "ad2").to_dict()["rebound"]


def test_results():
    probe = adhfit.Probe(radius=5e-6)
    r = adhfit.fit("data/jpk/force-save-example.jpk-force", probe=probe, free=["E"], model="hertz")
    d = round_trip(r)
    assert d.to_dict() == r.to_dict() and d.values == r.values
    assert np.array_equal(d.curves[0].residual, r.curves[0].residual)
    m = adhfit.fit_map(MAP, probe=probe, free=["E"], model="hertz")
    assert round_trip(m).rows == m.rows
    s = adhfit.simulate("data/scenarios/paper_silica.toml", "ad2", trace=True)
    t = round_trip(s)
    assert t.to_dict() == s.to_dict() and np.array_equal(t.trace["h_m"], s.trace["h_m"])
