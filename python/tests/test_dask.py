"""Curves and maps shard over Dask: a LocalCluster of worker processes (a real cluster's
stand-in) fits several curves and returns the same values as a serial run, and the example
gathers one table of a folder of maps."""

import subprocess
import sys

import pytest

import adhfit

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_curves_on_a_cluster_equal_serial(client):
    sc = adhfit.Scenario.load("data/scenarios/paper_silica.toml")
    curves = [adhfit.synth(sc, load, noise=2e-9, seed=s, name=f"c{s}")
              for s, load in enumerate([0.5e-6, 1e-6, 1.5e-6, 2e-6])]
    kw = dict(scenario=sc, free=["F_L", "E_star"], model="ad2")
    serial = [adhfit.fit(c, **kw) for c in curves]
    futures = client.map(adhfit.fit, curves, **kw)
    remote = client.gather(futures)
    assert [r.values for r in remote] == [r.values for r in serial]
    assert [r.std_errors for r in remote] == [r.std_errors for r in serial]
    assert [r.curves[0].name for r in remote] == ["c0", "c1", "c2", "c3"]


def test_map_example(client, root, tmp_path):
    pytest.importorskip("pandas")
    # A folder of maps: the shipped maps copied in.
    for name in ("fmt-jpk-fd_map-data-reference-points.jpk-force-map",
                 "fmt-jpk-fd_map2x2_extracted.jpk-force-map"):
        (tmp_path / name).write_bytes((root / "data/jpk" / name).read_bytes())
    example = root / "python/examples/dask_maps.py"
    # The workers import the example's task function by name: ship the module to them.
    client.upload_file(str(example))
    sys.path.insert(0, str(example.parent))
    try:
        import dask_maps
    finally:
        sys.path.pop(0)
    table = dask_maps.fit_folder(client, tmp_path, probe=adhfit.Probe(radius=5e-6), free=["E"],
                                 model="hertz")
    serial = [adhfit.fit_map(p, probe=adhfit.Probe(radius=5e-6), free=["E"], model="hertz")
              for p in sorted(tmp_path.glob("*.jpk-force-map"))]
    assert len(table) == sum(len(m) for m in serial) == 7
    want = [r["E"] for m in serial for r in m.records()]
    got = table["E"].tolist()
    assert [x for x in got if x == x] == [x for x in want if x is not None]
