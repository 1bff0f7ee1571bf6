"""Studies from Python (issue 13 items 2 and 5): ``gwsus.sweep`` against
``gwsus sweep --json``, the dilution scaling of a ribbon, and a Dask
LocalCluster run equal to the local one bit for bit."""

from __future__ import annotations

import math
from typing import Any, Dict

import numpy as np
import pytest

import gwsus
from conftest import cli_json, close, optional

FLEXURE = "examples/elements/fig-4.3-fused-silica-bar-flexure.toml"
RIBBON = "examples/elements/fig-4.7-fused-silica-ribbon.toml"
FIBRE = "examples/elements/table-3.2-fused-silica-fibre.toml"


def columns(t: Any) -> Dict[str, Any]:
    """A DataFrame or a dict of arrays, as a dict of numpy arrays."""
    return {k: np.asarray(t[k]) for k in t.keys()}


def test_sweep_equals_the_cli() -> None:
    vary = {"element.flexure_length": "log:0.5 mm:20 mm:7"}
    t = columns(gwsus.sweep(FLEXURE, vary, ["dilution:pendulum-x", "freq:violin-x-1"]))
    cli = cli_json(
        [
            "sweep", FLEXURE, "--vary", "element.flexure_length=log:0.5 mm:20 mm:7",
            "--metric", "dilution:pendulum-x", "--metric", "freq:violin-x-1", "--out",
            "target/py-sweep-cli",
        ]
    )
    pts = cli["points"]
    assert list(t["index"]) == [p["index"] for p in pts]
    for name in ("dilution:pendulum-x", "freq:violin-x-1"):
        for a, p in zip(t[name], pts):
            assert close(float(a), p["metrics"][name]), (name, a, p["metrics"][name])
    assert np.allclose(
        t["element.flexure_length"], [p["params"]["element.flexure_length"] for p in pts], rtol=0
    )
    assert t["feasible"].all()


def test_ribbon_dilution_follows_the_bending_length() -> None:
    """Pendulum dilution of a ribbon clamped at the top, its body free to
    hang: D = lambda / (L - lambda) with the bending length
    lambda = sqrt(E I / T), I = w t^3 / 12, T = m g / N (the flexure
    shortens the pendulum by lambda; thesis sec. 2.2). At a fixed load the
    ratio between 400 um and 200 um ribbons is independent of the loss
    model: 2^1.5 (L - lambda_1) / (L - lambda_2) = 2.8966 (2.4 % above the
    pure t^1.5 scaling)."""
    t = columns(gwsus.sweep(RIBBON, {"element.thickness": "200 um, 400 um"}, ["dilution:pendulum-x"]))
    d = t["dilution:pendulum-x"]
    e = gwsus.materials()["fused-silica"].youngs_modulus_pa
    tension = 7.5 * 9.80665 / 4
    length, width = 0.3, 5.5e-3

    def lam(th: float) -> float:
        return math.sqrt(e * width * th**3 / 12 / tension)

    want = (lam(400e-6) / (length - lam(400e-6))) / (lam(200e-6) / (length - lam(200e-6)))
    assert abs(d[1] / d[0] / want - 1.0) < 1e-3, (d[1] / d[0], want)


def test_sweep_errors_name_the_problem() -> None:
    with pytest.raises(gwsus.ModelError, match="nosuch"):
        gwsus.sweep(RIBBON, {"element.thickness": "50 um"}, ["nosuch:metric"])
    with pytest.raises(gwsus.ModelError, match="grid"):
        gwsus.sweep(RIBBON, {"element.thickness": "50 um"}, ["dilution:pendulum-x"], grid="diagonal")
    sw = gwsus.Sweep(open(RIBBON).read(), [("element.thickness", "50 um, 100 um")], ["safety_factor"])
    assert len(sw) == 2 and sw.shard(1, 2) == [1]
    with pytest.raises(gwsus.ModelError, match="not a point"):
        sw.run([5])


def test_dask_local_cluster_equals_the_local_sweep_bit_for_bit() -> None:
    optional("dask")
    distributed = optional("distributed")
    vary = {
        "element.thickness": "log:200 um:800 um:5",
        "element.width": "3 mm, 5.5 mm",
    }
    metrics = ["dilution:pendulum-x", "freq:violin-x-1", "safety_factor"]
    local = columns(gwsus.sweep(RIBBON, vary, metrics))
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        remote = columns(gwsus.sweep(RIBBON, vary, metrics, client=client))
        # A parameter of names (an object column), points that fail the
        # constraint, and shard counts that do not divide the points or
        # exceed them: the workers' columns merged in index order.
        mvary = {
            "element.section[1].material": "fused-silica, niobium, c70-steel",
            "element.section[1].fibre.radius": "100 um:300 um:5",
        }
        mmetrics = ["freq:violin-x-1", "safety_factor"]
        mlocal = columns(gwsus.sweep(FIBRE, mvary, mmetrics, constraints=["safety_factor>=3"]))
        mremote = [
            columns(
                gwsus.sweep(
                    FIBRE, mvary, mmetrics, constraints=["safety_factor>=3"], client=client,
                    shards=n,
                )
            )
            for n in (1, 4, 40)
        ]
    for a, b in [(local, remote)] + [(mlocal, r) for r in mremote]:
        assert list(a) == list(b)
        for k in a:
            assert a[k].dtype == b[k].dtype, k
            if a[k].dtype == float:
                assert np.array_equal(a[k].view(np.uint64), b[k].view(np.uint64)), k
            else:
                assert list(a[k]) == list(b[k]), k
    assert len(local["index"]) == 10 and not math.isnan(local["safety_factor"][0])
    assert list(mlocal["element.section.1.material"][:6]) == ["fused-silica"] * 5 + ["niobium"]
    assert 0 < int(np.sum(mlocal["feasible"])) < 15
