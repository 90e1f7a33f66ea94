"""Reading from Python equals the Rust reader: afmformats 0.18.7's values of the shipped JPK
files (data/jpk/*.expected.json, independent of adhfit) and `adhfit convert`'s CSV of the
same files (the command line's reader), bit for bit; in-memory curves."""

import json

import numpy as np
import pytest

import adhfit

from conftest import run_cli

JPK = [
    "data/jpk/force-save-example.jpk-force",
    "data/jpk/fmt-jpk-fd_map-data-reference-points.jpk-force-map",
]

# The Curve attribute of each afmformats column.
COLUMNS = {
    "force": "force",
    "height (measured)": "height",
    "time": "time",
    "tip position": "tip_position",
}


@pytest.mark.parametrize("path", JPK)
def test_jpk_matches_afmformats(path):
    want = json.load(open(path + ".expected.json"))
    curves = adhfit.read(path)
    assert len(curves) == want["n_curves"]
    for c, w in zip(curves, want["curves"]):
        assert c.spring_constant == w["spring_constant"]
        assert c.meta["sensitivity_m_v"] == w["sensitivity"]
        assert c.meta["x_m"] == w["position_x"] and c.meta["y_m"] == w["position_y"]
        if "grid_index_x" in w:
            assert c.meta["grid"] == [w["grid_index_x"], w["grid_index_y"]]
        assert c.retract_start == w["segment_point_counts"][0]
        assert list(np.bincount(c.segment)) == w["segment_point_counts"]
        for name, attr in COLUMNS.items():
            col = w["columns"][name]
            got = getattr(c, attr)
            assert got.dtype == np.float64 and len(got) == col["length"]
            idx = [i for i, _ in col["samples"]]
            vals = [v for _, v in col["samples"]]
            # Bit for bit: the JSON holds Python repr floats.
            assert got[idx].tolist() == vals, name
            assert got.min() == col["min"] and got.max() == col["max"], name
            assert int(got.argmin()) == col["argmin"] and int(got.argmax()) == col["argmax"]
            assert got.mean() == pytest.approx(col["mean"], rel=1e-12)
        # The fit's overlap is minus the tip position (it grows into the sample).
        assert np.array_equal(c.h, -c.tip_position)


def test_map_matches_convert(adhfit_bin, tmp_path):
    path = JPK[1]
    out = tmp_path / "map.csv"
    run_cli(adhfit_bin, "convert", path, "--output", str(out))
    lines = [l for l in out.read_text().splitlines() if not l.startswith("#")]
    header = lines[0].split(",")
    cells = [l.split(",") for l in lines[1:]]
    col = lambda name: np.array([r[header.index(name)] for r in cells])
    rows = {n: col(n) for n in header}
    for n in header[2:]:
        rows[n] = rows[n].astype(float)  # shortest round-trip text: the same f64s
    rows["curve"] = rows["curve"].astype(int)
    curves = adhfit.read(path)
    for i, c in enumerate(curves):
        r = {k: v[rows["curve"] == i] for k, v in rows.items()}
        assert r["time_s"].tolist() == c.time.tolist()
        assert r["height_measured_m"].tolist() == c.height.tolist()
        assert r["force_n"].tolist() == c.force.tolist()
        assert r["tip_position_m"].tolist() == c.tip_position.tolist()
        seg = (r["segment"] == "retract").astype(np.uint8)
        assert seg.tolist() == c.segment.tolist()
        assert c.name == f"{path}#{i}"


def test_text_curve_matches_info(adhfit_bin):
    path = "data/afm/force-save-example.tab"
    info = json.loads(run_cli(adhfit_bin, "info", "--json", path).stdout)
    (c,) = adhfit.read(path)
    meta = dict(info["curves"][0])
    assert c.meta == meta
    assert c.spring_constant == meta["spring_constant_n_m"]
    assert c.time is None and c.height is None
    assert [len(c) - c.retract_start, c.retract_start] == [
        meta["segments"][1]["points"],
        meta["segments"][0]["points"],
    ]


def test_spring_constant_override_recomputes_force():
    path = "data/jpk/fmt-jpk-fd_single-modified_2023.jpk-force"
    want = json.load(open(path + ".override-k12.expected.json"))["curves"][0]
    (c,) = adhfit.read(path, spring_constant=12.0)
    col = want["columns"]["force"]
    idx = [i for i, _ in col["samples"]]
    assert c.force[idx].tolist() == [v for _, v in col["samples"]]
    assert c.spring_constant == 12.0


def test_from_arrays():
    h = np.linspace(-1e-8, 1e-8, 20)
    f = np.where(h > 0, 1e-9 * h / 1e-8, 0.0)
    c = adhfit.Curve.from_arrays(
        np.r_[h, h[::-1]], np.r_[f, f[::-1]], ["approach"] * 20 + ["retract"] * 20,
        spring_constant=0.1, name="mine",
    )
    assert (c.name, len(c), c.retract_start, c.spring_constant) == ("mine", 40, 20, 0.1)
    assert np.array_equal(c.h, np.r_[h, h[::-1]])
    assert np.array_equal(c.tip_position, -c.h)
    assert c.segment.tolist() == [0] * 20 + [1] * 20
    assert c.meta is None and c.time is None
    # Codes and booleans are segments too.
    same = adhfit.Curve.from_arrays(c.h, c.force, c.segment.astype(bool))
    assert same.retract_start == 20
