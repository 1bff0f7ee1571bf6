"""A ribbon design sweep on a Dask cluster: the pendulum dilution, first
violin mode and safety factor of a fused-silica ribbon suspension
(examples/elements/fig-4.7-fused-silica-ribbon.toml: 7.5 kg on four
300 mm ribbons) over 5 thicknesses and 2 widths, on a 2-worker
LocalCluster, checked equal to the local run.

Needs dask.distributed (pip install "dask[distributed]" pandas). Run from
the repository root: python examples/python/dask_sweep.py
"""

from __future__ import annotations

from typing import Any

import numpy as np
from dask.distributed import Client, LocalCluster

import gwsus

MODEL = "examples/elements/fig-4.7-fused-silica-ribbon.toml"
VARY = {"element.thickness": "log:200 um:800 um:5", "element.width": "3 mm, 5.5 mm"}
METRICS = ["dilution:pendulum-x", "freq:violin-x-1", "safety_factor"]


def main() -> Any:
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, Client(cluster) as client:
        remote = gwsus.sweep(MODEL, VARY, METRICS, client=client)
    local = gwsus.sweep(MODEL, VARY, METRICS)
    for k in METRICS:
        assert np.array_equal(np.asarray(local[k]), np.asarray(remote[k]), equal_nan=True), k
    return remote


if __name__ == "__main__":
    t = main()
    print("thickness_m width_m  dilution   violin_x1_Hz  safety")
    for i in range(len(t["index"])):
        print(
            f"{t['element.thickness'][i]:.3e} {t['element.width'][i]:.4f} "
            f"{t['dilution:pendulum-x'][i]:.4e} {t['freq:violin-x-1'][i]:12.3f} "
            f"{t['safety_factor'][i]:7.2f}"
        )
    print("distributed == local: True")
