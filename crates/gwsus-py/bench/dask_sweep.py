"""The Dask benchmark of issue 13 (docs/performance.md, "Dask sweep"): a
10^4-point element sweep run (a) locally (`gwsus.sweep(..., client=None)`,
the points in parallel by rayon on the machine's cores) and (b) on a
`LocalCluster(n_workers=2, threads_per_worker=1)` (`client=`), which the
issue asks to be within 1.3x of (a).

The problem: the fused-silica fibre of thesis Table 3.2
(examples/elements/table-3.2-fused-silica-fibre.toml: one fibre of a 7.4 kg
test mass, clamped at both ends) over a 100 x 100 grid of fibre radius
(150-400 um, log-spaced) and length (0.3-0.7 m), with the first violin
mode, the pendulum dilution factor and the safety factor at every point.
This is the map a designer draws to choose a monolithic stage's fibres
(violin mode above the detection band's busy region, dilution as small as
the breaking strength allows), and it is a realistic load for Dask: each
point is a short Wittrick-Williams mode search plus the static pendulum
shape (0.3-0.5 ms on one core of this machine), so the whole sweep takes
seconds, not minutes, and what Dask adds (task scheduling, shipping the
spec and the 10^4 results back, merging them) is not hidden behind long
tasks.

Each side has a warm-up run first (the workers import gwsus then); the
cluster's start-up is not timed. The runs alternate (a, b, a, b, ...);
prints every run, the medians, the ratio (b)/(a) and the load average, and
asserts that both tables are identical bit for bit (every column, floats
compared as their 64-bit patterns). Build the extension in release first
(`maturin develop --release` in crates/gwsus-py, or `maturin build
--release` and put the wheel's contents on PYTHONPATH), then from the
repository root:

    python crates/gwsus-py/bench/dask_sweep.py [REPEATS [WORKER_THREADS]]

WORKER_THREADS, when given, is the workers' RAYON_NUM_THREADS (through the
nannies' `env`): by default each worker's rayon pool has a thread per core,
so the 2 workers run 4 compute threads on the 2 cores where the local run
has 2; `1` gives both sides the same thread count.
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from typing import Any, Callable, Dict, List

import numpy as np
from dask.distributed import Client, LocalCluster

import gwsus

MODEL = "examples/elements/table-3.2-fused-silica-fibre.toml"
VARY = {
    "element.section[1].fibre.radius": "log:150 um:400 um:100",
    "element.section[1].length": "0.3 m:0.7 m:100",
}
METRICS = ["freq:violin-x-1", "dilution:pendulum-x", "safety_factor"]


def columns(t: Any) -> Dict[str, np.ndarray]:
    """The table as numpy columns (a DataFrame or a dict of arrays)."""
    return {str(k): np.asarray(t[k]) for k in t.keys()}


def assert_identical(a: Any, b: Any) -> None:
    """Same columns, same order, same values: float columns bit for bit."""
    ca, cb = columns(a), columns(b)
    assert list(ca) == list(cb), (list(ca), list(cb))
    for k in ca:
        x, y = ca[k], cb[k]
        assert x.dtype == y.dtype and x.shape == y.shape, k
        if x.dtype == np.float64:
            assert np.array_equal(x.view(np.uint64), y.view(np.uint64)), k
        else:
            assert np.array_equal(x, y), k


def timed(fn: Callable[[], Any]) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def load() -> str:
    return "{:.2f} {:.2f} {:.2f}".format(*os.getloadavg())


def main() -> None:
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    print(f"load average before: {load()}; RAYON_NUM_THREADS="
          f"{os.environ.get('RAYON_NUM_THREADS', '(unset)')}; cores {os.cpu_count()}")
    env = {"RAYON_NUM_THREADS": sys.argv[2]} if len(sys.argv) > 2 else {}
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, env=env
    ) as cluster, Client(cluster) as client:
        jobs: Dict[str, Callable[[], Any]] = {
            "local (rayon)": lambda: gwsus.sweep(MODEL, VARY, METRICS),
            "dask (2 workers)": lambda: gwsus.sweep(MODEL, VARY, METRICS, client=client),
        }
        rayon = client.run(lambda: os.environ.get("RAYON_NUM_THREADS", "(unset)"))
        print(f"workers' RAYON_NUM_THREADS: {sorted(rayon.values())}")
        local = jobs["local (rayon)"]()  # warm-up, and the tables compared
        remote = jobs["dask (2 workers)"]()
        assert len(local) == 10_000, len(local)
        assert_identical(local, remote)
        times: Dict[str, List[float]] = {k: [] for k in jobs}
        for r in range(repeats):
            row = []
            for name, fn in jobs.items():
                t = timed(fn)
                times[name].append(t)
                row.append(f"{name} {t * 1e3:7.1f} ms")
            print(f"run {r + 1}: " + ", ".join(row) + f"; load {load()}")
        assert_identical(local, jobs["dask (2 workers)"]())
    med = {k: statistics.median(v) for k, v in times.items()}
    for name, v in times.items():
        print(f"{name}: median {med[name] * 1e3:.1f} ms over {repeats} runs "
              f"(min {min(v) * 1e3:.1f} ms)")
    ratio = med["dask (2 workers)"] / med["local (rayon)"]
    print(f"ratio dask/local: {ratio:.2f} (issue 13 asks <= 1.3); load average after: {load()}")
    print("tables identical bit for bit: True")


if __name__ == "__main__":
    main()
