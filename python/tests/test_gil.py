"""Long calls release the GIL: fits on two threads finish sooner than the same fits one after
the other (the wall times compared with each other, no fixed time), and Python code runs on
another thread while a fit is under way."""

import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

import adhfit

JPK = "data/jpk/force-save-example.jpk-force"


def one_fit(curve):
    return adhfit.fit(curve, probe=adhfit.Probe(radius=5e-6, poisson=0.5), free=["E"],
                      model="hertz").values["E"]


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores")
def test_threads_fit_in_parallel():
    (curve,) = adhfit.read(JPK)
    curves = [curve] * 8
    one_fit(curve)  # warm up
    ratios = []
    # Best of up to ten rounds, so that another job's burst on this 2-core machine does not decide
    # it; with the GIL held the threaded run takes as long as the serial one or longer (ratio
    # ≥ 1), released it takes about half (0.5–0.6 measured on an idle 2-core machine).
    for _ in range(10):
        t0 = time.perf_counter()
        serial = [one_fit(c) for c in curves]
        t1 = time.perf_counter()
        with ThreadPoolExecutor(2) as ex:
            threaded = list(ex.map(one_fit, curves))
        t2 = time.perf_counter()
        assert threaded == serial
        ratios.append((t2 - t1) / (t1 - t0))
        if ratios[-1] < 0.9:
            break
    assert min(ratios) < 0.9, f"threaded / serial wall time: {ratios}"


def test_python_runs_during_a_fit():
    (curve,) = adhfit.read(JPK)
    done = threading.Event()
    ticks = 0

    def work():
        for _ in range(50):
            one_fit(curve)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    # Fifty fits take over a hundred milliseconds (a Hertz fit of this curve takes a few ms since
    # issue 26); a held GIL would let the loop run only between them.
    assert ticks > 10
