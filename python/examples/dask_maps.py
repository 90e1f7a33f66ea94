"""Fit a folder of AFM maps on a Dask cluster and gather one table.

Each map is one task: a worker reads its curves and fits them (``adhfit.fit_map``, on the
worker's threads), and the client gathers a DataFrame per map into one table, with a ``map``
column naming the file. Nothing here is specific to one machine: the same code runs on a
``LocalCluster`` (the default below, and the test suite's stand-in for a cluster) or on a
batch-scheduled cluster through dask-jobqueue::

    from dask_jobqueue import SLURMCluster          # or PBSCluster, SGECluster, ...
    cluster = SLURMCluster(cores=8, processes=1, memory="8GB", walltime="01:00:00")
    cluster.scale(jobs=10)                          # ten batch jobs of 8 cores each
    client = Client(cluster)
    table = fit_folder(client, "maps/", probe=adhfit.Probe(radius=5e-6), free=["E"],
                       model="hertz", jobs=8)

The maps must be readable from every worker (a shared filesystem), as the scenario and probe
files; curves, probes, scenarios and results pickle, so ``client.map(adhfit.fit, curves,
...)`` moves curves in memory to the workers as well. Without Dask, array jobs split a batch
with the command line: ``adhfit fit maps/ --batch --shard $SLURM_ARRAY_TASK_ID/N ...``.

Run::

    python python/examples/dask_maps.py [FOLDER]    # default: the shipped maps (data/jpk)
"""

from __future__ import annotations

import sys
from pathlib import Path

import adhfit


def fit_one(path: str, **fit_kwargs):
    """The table of one map (runs on a worker)."""
    table = adhfit.fit_map(path, **fit_kwargs).table()
    table.insert(0, "map", Path(path).name)
    return table


def fit_folder(client, folder, pattern: str = "*.jpk-force-map", **fit_kwargs):
    """Fits every map of ``folder`` on ``client``'s cluster, one task per map; returns one
    pandas DataFrame (the columns of ``map.csv`` with a ``map`` column first), maps in sorted
    order. ``fit_kwargs`` are :func:`adhfit.fit_map`'s keywords."""
    import pandas as pd

    paths = [str(p) for p in sorted(Path(folder).glob(pattern))]
    futures = client.map(fit_one, paths, **fit_kwargs)
    return pd.concat(client.gather(futures), ignore_index=True)


def main() -> None:
    from distributed import Client, LocalCluster

    root = Path(__file__).resolve().parents[2]
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else root / "data/jpk"
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        with Client(cluster) as client:
            table = fit_folder(client, folder, probe=adhfit.Probe(radius=5e-6, poisson=0.5),
                               free=["E"], model="hertz", max_indentation=1e-6, jobs=1)
    cols = ["map", "index", "ix", "iy", "E", "E_std_error", "verdict"]
    print(table[cols].to_string(index=False))


if __name__ == "__main__":
    main()
