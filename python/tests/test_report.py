"""MapResult.report(DIR): the batch's HTML report, written by the library function the command
line's --report calls (through the binding): one self-contained file (nothing loaded from a
URL), map.csv beside it, the same page as `adhfit fit --batch --report DIR` but for the
settings' first line (the Python call instead of the command line); it survives pickling; a
directory that cannot be written is an InputError naming it."""

import csv
import json
import pickle
import re

import pytest

import adhfit

from conftest import run_cli

MAP = "data/jpk/fmt-jpk-fd_map-data-reference-points.jpk-force-map"


def _page(html: str) -> dict:
    """The page data embedded in the report."""
    m = re.search(r'<script type="application/json" id="adhfit-data">(.*?)</script>', html, re.S)
    assert m, "the data script"
    return json.loads(m.group(1))


def _fit():
    return adhfit.fit_map(MAP, probe=adhfit.Probe(radius=5e-6), free=["E"], model="hertz", jobs=2)


def test_map_report_is_one_self_contained_file_with_map_csv(tmp_path):
    m = _fit()
    path = m.report(tmp_path / "rep")
    assert path == tmp_path / "rep" / "index.html"
    html = path.read_text(encoding="utf-8")
    # Nothing from elsewhere: no URL in a src or href, no linked resource, no URL at all.
    assert not re.search(r"""(?:src|href)\s*=\s*["']?\s*(?:https?:|//)""", html, re.I)
    assert "<link" not in html.lower()
    assert "http://" not in html and "https://" not in html
    page = _page(html)
    assert page["kind"] == "batch"
    assert len(page["curves"]["verdict"]) == len(m) == 3
    assert page["map_csv"] == "map.csv"
    # The values shown are the rows' (to the page's 7 significant digits).
    e = next(q for q in page["quantities"] if q["name"] == "E")
    for shown, row in zip(e["values"], m.rows):
        assert shown == pytest.approx(row["report"]["parameters"]["E"]["value"], rel=1e-6)
    # map.csv beside it holds a row per curve, in the rows' order.
    with open(tmp_path / "rep" / "map.csv", newline="") as f:
        table = list(csv.DictReader(f))
    assert [int(r["index"]) for r in table] == [r["index"] for r in m.rows]
    assert [float(r["E"]) for r in table] == pytest.approx(
        [r["report"]["parameters"]["E"]["value"] for r in m.rows], rel=1e-12
    )
    # The settings: the call, then the plan's resolved model and free quantities.
    first = page["settings"][0]
    assert first["name"] == "call" and first["value"].startswith("adhfit.fit_map(")
    assert "free=['E']" in first["value"] and "jobs=2" in first["value"]
    names = {s["name"]: s["value"] for s in page["settings"]}
    assert names["model"] == "hertz" and names["free"] == "E"
    assert page["version"] == f"adhfit {adhfit.__version__}"


def test_the_report_is_the_command_lines_page(adhfit_bin, tmp_path):
    m = _fit()
    py = _page(m.report(tmp_path / "py").read_text(encoding="utf-8"))
    run_cli(
        adhfit_bin,
        "fit",
        MAP,
        "--batch",
        "--quiet",
        "--radius",
        "5e-6",
        "--free",
        "E",
        "--model",
        "hertz",
        "--jobs",
        "2",
        "--report",
        str(tmp_path / "cli"),
        ok=(0, 3),
    )
    cli = _page((tmp_path / "cli" / "index.html").read_text(encoding="utf-8"))
    assert cli["settings"][0]["name"] == "command"
    assert py["settings"][1:] == cli["settings"][1:]
    for key in ("title", "kind", "grid", "curves", "quantities", "sketches", "colours"):
        assert py[key] == cli[key], key
    assert (tmp_path / "py" / "map.csv").read_bytes() == (tmp_path / "cli" / "map.csv").read_bytes()


def test_a_pickled_map_result_keeps_its_report(tmp_path):
    m = pickle.loads(pickle.dumps(_fit()))
    assert _page(m.report(tmp_path / "r").read_text(encoding="utf-8"))["kind"] == "batch"


def test_a_directory_that_cannot_be_written_is_refused(tmp_path):
    m = _fit()
    blocker = tmp_path / "a-file"
    blocker.write_text("keep")
    with pytest.raises(adhfit.InputError, match="a-file"):
        m.report(blocker)
    with pytest.raises(adhfit.InputError, match="a-file"):
        m.report(blocker / "sub")
    assert blocker.read_text() == "keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file"]
