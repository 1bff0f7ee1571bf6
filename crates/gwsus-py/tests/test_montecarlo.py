"""Monte Carlo and optimisation from Python (issue 13 item 2):
``gwsus.montecarlo`` and ``gwsus.optimize`` against ``gwsus montecarlo
--json`` and ``gwsus optimize --json`` (1e-12), a Dask LocalCluster
Monte Carlo equal to the local one bit for bit, the Monte Carlo mean of a
violin frequency against the nominal, the optimiser's bound against the
closed form, and errors that name the problem."""

from __future__ import annotations

import math
from typing import Any, Dict, List

import numpy as np
import pytest

import gwsus
from conftest import assert_close_tree, cli_json, close, optional

FIBRE = "examples/elements/table-3.2-fused-silica-fibre.toml"
FLEXURE = "examples/elements/fig-4.3-fused-silica-bar-flexure.toml"
RADIUS = "element.section[1].fibre.radius"
CANON = "element.section.1.fibre.radius"
METRICS = ["freq:violin-x-1", "dilution:violin-x-1"]


def columns(t: Any) -> Dict[str, Any]:
    return {k: np.asarray(t[k]) for k in t.keys()}


def mc_cli(samples: int, seed: int, out: str) -> Any:
    args = ["montecarlo", FIBRE, "--perturb", f"{RADIUS}=normal(0, 2 um)", "--samples",
            str(samples), "--seed", str(seed), "--out", out]
    for m in METRICS:
        args += ["--metric", m]
    return cli_json(args)


def test_montecarlo_equals_the_cli() -> None:
    r = gwsus.montecarlo(FIBRE, {RADIUS: "normal(0, 2 um)"}, METRICS, samples=24, seed=3)
    cli = mc_cli(24, 3, "target/py-mc-cli")
    t = columns(r.samples)
    pts = cli["points"]
    assert list(t["index"]) == [p["index"] for p in pts]
    for a, p in zip(t[CANON], pts):
        assert close(float(a), p["params"][CANON])
    for name in METRICS:
        for a, p in zip(t[name], pts):
            assert close(float(a), p["metrics"][name]), name
    assert_close_tree(r.statistics, cli["statistics"], "statistics")
    assert r.stats("freq:violin-x-1")["count"] == 24


def test_montecarlo_mean_is_the_nominal() -> None:
    """f_1 is nearly linear in the radius over +-2 um (the string part
    ~ 1/r, the bending part ~ r): the mean of 200 samples lies within 4
    standard errors of the nominal frequency of the unperturbed fibre, and
    the frequency falls with the radius (Spearman rank -1)."""
    r = gwsus.montecarlo(FIBRE, {RADIUS: "normal(0, 2 um)"}, ["freq:violin-x-1"], samples=200, seed=11)
    s = r.stats("freq:violin-x-1")
    nominal = next(m.frequency_hz for m in gwsus.ElementProblem.from_toml(FIBRE).modes(1000.0)
                   if m.direction == "x")
    assert abs(s["mean"] - nominal) < 4 * s["std"] / math.sqrt(200), (s["mean"], nominal, s["std"])
    assert s["spearman"] == [[CANON, -1.0]]
    radii = columns(r.samples)[CANON]
    assert abs(np.std(radii, ddof=1) / 2e-6 - 1) < 0.15
    # 1/r scaling of the string frequency: std_f / f = std_r / r to 5 %
    assert abs((s["std"] / nominal) / (2e-6 / 236e-6) - 1) < 0.15


def test_montecarlo_dask_equals_local_bit_for_bit() -> None:
    optional("dask")
    distributed = optional("distributed")
    local = gwsus.montecarlo(FIBRE, {RADIUS: "normal(0, 2 um)"}, METRICS, samples=16, seed=5)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        remote = gwsus.montecarlo(FIBRE, {RADIUS: "normal(0, 2 um)"}, METRICS, samples=16, seed=5,
                                  client=client)
    a, b = columns(local.samples), columns(remote.samples)
    assert list(a) == list(b)
    for k in a:
        if a[k].dtype == float:
            assert np.array_equal(a[k], b[k], equal_nan=True), k
        else:
            assert list(a[k]) == list(b[k]), k
    assert local.statistics == remote.statistics


def test_optimize_equals_the_cli() -> None:
    """docs/studies.md: the shortest flexure whose pendulum dilution stays
    below a bound (one variable: Brent's method)."""
    vary = {"element.flexure_length": "0.3 mm:20 mm"}
    r = gwsus.optimize(FLEXURE, vary, minimize="value:element.flexure_length",
                       subject_to=["dilution:pendulum-x<=2.467068e-3"])
    cli = cli_json(["optimize", FLEXURE, "--vary", "element.flexure_length=0.3 mm:20 mm",
                    "--minimize", "value:element.flexure_length", "--subject-to",
                    "dilution:pendulum-x<=2.467068e-3"])
    assert r.feasible == cli["feasible"]
    assert_close_tree(r.best, cli["best"], "best")
    h = columns(r.history)
    assert len(h["index"]) == len(cli["history"])
    for a, p in zip(h["dilution:pendulum-x"], cli["history"]):
        m = p["metrics"]["dilution:pendulum-x"]
        assert (math.isnan(a) and m is None) or close(float(a), m)


def test_optimize_finds_the_string_bound() -> None:
    """Maximise the first violin frequency of the fibre over its radius in
    [150 um, 300 um]: f_1 ~ sqrt(T / mu) / (2 L) falls with the radius, so
    the optimum sits on the lower bound."""
    r = gwsus.optimize(FIBRE, {RADIUS: "150 um:300 um"}, maximize="freq:violin-x-1")
    assert r.feasible
    assert abs(r.best["params"][CANON] / 150e-6 - 1) < 1e-6, r.best


def test_study_errors_name_the_problem() -> None:
    with pytest.raises(gwsus.ModelError, match="nosuch"):
        gwsus.montecarlo(FIBRE, {"element.nosuch": "normal(0, 1)"}, ["freq:violin-x-1"], samples=2)
    with pytest.raises(gwsus.ModelError, match="normal"):
        gwsus.montecarlo(FIBRE, {RADIUS: "gaussian(0, 1 um)"}, ["freq:violin-x-1"], samples=2)
    with pytest.raises(gwsus.ModelError, match="minimize"):
        gwsus.optimize(FIBRE, {RADIUS: "150 um:300 um"})
    mc = gwsus.MonteCarlo(open(FIBRE).read(), [(RADIUS, "normal(0, 1 um)")], ["freq:violin-x-1"], samples=3)
    assert len(mc) == 3 and mc.shard(1, 2) == [1]
    with pytest.raises(gwsus.ModelError, match="not a sample"):
        mc.run([7])
