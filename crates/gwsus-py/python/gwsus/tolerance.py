"""Tolerance Monte Carlo and optimisation from Python, as
:func:`gwsus.sweep` (python/gwsus/studies.py): :func:`montecarlo` is the
CLI's ``gwsus montecarlo`` (locally in parallel, or over a Dask cluster
with ``client=``: sample s depends on (seed, s) only, so the distributed
run equals the local one bit for bit) and :func:`optimize` is ``gwsus
optimize``. Tables are pandas DataFrames when pandas is installed, else
dicts of numpy arrays (:func:`gwsus.studies.table`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence

from ._gwsus import MonteCarlo, Optimize
from .studies import ModelLike, _model_text, table


@dataclass(frozen=True)
class MonteCarloResult:
    """A Monte Carlo run: ``samples`` the table of every sample (one row
    each: ``index``, the perturbed parameters, the metrics, ``feasible``,
    ``errors``) and ``statistics`` per metric (dicts with the keys of
    ``gwsus montecarlo --json``'s ``statistics``: ``metric``, ``count``,
    ``mean``, ``std``, ``min``, ``max``, ``percentiles`` [[p, value]],
    ``histogram`` [[lo, hi, count]], ``spearman`` [[param, rho]])."""

    samples: Any
    statistics: List[Dict[str, Any]]

    def stats(self, metric: str) -> Dict[str, Any]:
        """The statistics of one metric."""
        for s in self.statistics:
            if s["metric"] == metric:
                return s
        raise KeyError(metric)


def _mc_spec(
    text: str,
    perturb: Mapping[str, str],
    metrics: Sequence[str],
    derive: Optional[Mapping[str, str]],
    constraints: Sequence[str],
    samples: int,
    seed: int,
    fmax_hz: Optional[float],
) -> Dict[str, Any]:
    return {
        "text": text,
        "perturb": list(perturb.items()),
        "metrics": list(metrics),
        "derive": list((derive or {}).items()),
        "constraints": list(constraints),
        "samples": samples,
        "seed": seed,
        "fmax_hz": fmax_hz,
    }


def _mc_build(spec: Dict[str, Any]) -> MonteCarlo:
    s = dict(spec)
    return MonteCarlo(s.pop("text"), s.pop("perturb"), s.pop("metrics"), **s)


def _mc_shard(spec: Dict[str, Any], indices: List[int]) -> List[Dict[str, Any]]:
    """Evaluate the samples ``indices`` of the Monte Carlo ``spec`` (on a
    Dask worker: it rebuilds the study from its description)."""
    return list(_mc_build(spec).run(indices))


def montecarlo(
    model: ModelLike,
    perturb: Mapping[str, str],
    metrics: Sequence[str],
    *,
    samples: int = 100,
    seed: int = 0,
    derive: Optional[Mapping[str, str]] = None,
    constraints: Sequence[str] = (),
    fmax_hz: Optional[float] = None,
    client: Any = None,
    shards: Optional[int] = None,
) -> MonteCarloResult:
    """Perturb ``model`` (a path or model text) by ``perturb`` (PATH ->
    DIST: ``normal(MEAN, SD)``, ``uniform(LO, HI)``, ``truncnormal(MEAN,
    SD, LO, HI)``, added to the file's value, ``%`` for relative) in
    ``samples`` seeded samples and evaluate ``metrics`` on each, as ``gwsus
    montecarlo MODEL --perturb PATH=DIST ... --samples N --seed S --metric
    NAME ...``.

    With ``client`` (a ``dask.distributed.Client``) the samples are split
    into ``shards`` (default 4 per worker; shard k holds every n-th sample
    from k), evaluated on the workers and put back in order: the result is
    the local one bit for bit.
    """
    spec = _mc_spec(
        _model_text(model), perturb, metrics, derive, constraints, samples, seed, fmax_hz
    )
    mc = _mc_build(spec)
    if client is None:
        points = list(mc.run())
    else:
        n = shards or max(1, 4 * len(client.scheduler_info().get("workers", {})))
        parts = [mc.shard(k, n) for k in range(n)]
        parts = [p for p in parts if p]
        futures = client.map(_mc_shard, [spec] * len(parts), parts, pure=False)
        points = sorted(
            (p for part in client.gather(futures) for p in part), key=lambda p: p["index"]
        )
    return MonteCarloResult(
        samples=table(points, mc.param_names, mc.metric_names),
        statistics=list(mc.statistics(points)),
    )


@dataclass(frozen=True)
class OptimizeResult:
    """An optimisation: ``best`` the best evaluated point (a dict as
    ``gwsus.Sweep.run``'s: ``index``, ``params``, ``metrics``,
    ``feasible``, ``errors``), ``feasible`` whether it satisfies every
    constraint, ``history`` the table of every evaluation in order."""

    best: Dict[str, Any]
    feasible: bool
    history: Any


def optimize(
    model: ModelLike,
    vary: Mapping[str, str],
    *,
    minimize: Optional[str] = None,
    maximize: Optional[str] = None,
    subject_to: Sequence[str] = (),
    derive: Optional[Mapping[str, str]] = None,
    fmax_hz: Optional[float] = None,
    x_tol: float = 1e-10,
    max_evals: int = 500,
) -> OptimizeResult:
    """Minimise (or maximise) a metric of ``model`` over ``vary`` (PATH ->
    ``"LO:HI"``, units allowed; one variable: Brent's method, several:
    Nelder-Mead) subject to ``subject_to`` constraints (``METRIC>=X``), as
    ``gwsus optimize MODEL --vary PATH=LO:HI ... --minimize METRIC``."""
    opt = Optimize(
        _model_text(model),
        list(vary.items()),
        minimize=minimize,
        maximize=maximize,
        subject_to=list(subject_to),
        derive=list((derive or {}).items()),
        fmax_hz=fmax_hz,
        x_tol=x_tol,
        max_evals=max_evals,
    )
    r = opt.run()
    hist = r["history"]
    params = list(hist[0]["params"]) if hist else [v[0] for v in opt.variables]
    return OptimizeResult(
        best=r["best"],
        feasible=bool(r["feasible"]),
        history=table(hist, params, opt.metric_names),
    )
