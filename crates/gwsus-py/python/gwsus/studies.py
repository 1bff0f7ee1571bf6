"""Design studies from Python: :func:`sweep` runs a parameter sweep of a
model (the CLI's ``gwsus sweep``; docs/studies.md for the PATH, SPEC and
metric syntax) locally in parallel, or over a Dask cluster (``client=``),
and returns a table: a pandas DataFrame when pandas is installed, else a
dict of numpy arrays. Every point is evaluated by the same library code
wherever it runs, so a distributed sweep equals the local one bit for bit.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np

from ._gwsus import Sweep

ModelLike = Union[str, "os.PathLike[str]"]


def _model_text(model: ModelLike) -> str:
    """A path (str without a newline, or os.PathLike) is read; a str with
    a newline is the model text itself (as ``Assembly.from_toml``)."""
    if isinstance(model, str) and "\n" in model:
        return model
    return Path(model).read_text()


def _spec(
    text: str,
    vary: Mapping[str, str],
    metrics: Sequence[str],
    derive: Optional[Mapping[str, str]],
    constraints: Sequence[str],
    grid: str,
    fmax_hz: Optional[float],
    reference: Optional[str],
) -> Dict[str, Any]:
    return {
        "text": text,
        "vary": list(vary.items()),
        "metrics": list(metrics),
        "derive": list((derive or {}).items()),
        "constraints": list(constraints),
        "grid": grid,
        "fmax_hz": fmax_hz,
        "reference": reference,
    }


def _build(spec: Dict[str, Any]) -> Sweep:
    s = dict(spec)
    return Sweep(s.pop("text"), s.pop("vary"), s.pop("metrics"), **s)


def _run_shard(spec: Dict[str, Any], indices: List[int]) -> Dict[str, Any]:
    """Evaluate the points ``indices`` of the sweep ``spec`` (on a Dask
    worker: it rebuilds the sweep from its description), as
    :func:`_columns`: a few arrays and lists travel back to the client
    faster than one dict per point."""
    sw = _build(spec)
    return _columns(sw.run(indices), sw.param_names, sw.metric_names)


def _columns(
    points: Sequence[Dict[str, Any]], params: Sequence[str], metrics: Sequence[str]
) -> Dict[str, Any]:
    """Points as columns before :func:`_finish`: ``index``, the metrics
    (NaN where not available) and ``feasible`` as numpy arrays, the
    parameters (whose dtype depends on every point) and ``errors`` as
    lists."""
    cols: Dict[str, Any] = {"index": np.array([p["index"] for p in points], dtype=np.int64)}
    for name in params:
        cols[name] = [p["params"].get(name) for p in points]
    for name in metrics:
        cols[name] = np.array(
            [np.nan if p["metrics"][name] is None else p["metrics"][name] for p in points],
            dtype=float,
        )
    cols["feasible"] = np.array([p["feasible"] for p in points], dtype=bool)
    cols["errors"] = ["; ".join(p["errors"]) for p in points]
    return cols


def _merge(parts: Sequence[Dict[str, Any]], params: Sequence[str]) -> Dict[str, Any]:
    """Shards' :func:`_columns` as one, in the order of ``index``."""
    index = np.concatenate([c["index"] for c in parts])
    order = np.argsort(index, kind="stable")
    out: Dict[str, Any] = {}
    for name in parts[0]:
        if name in params or name == "errors":
            flat = [v for c in parts for v in c[name]]
            out[name] = [flat[i] for i in order]
        else:
            out[name] = np.concatenate([c[name] for c in parts])[order]
    return out


def _finish(cols: Dict[str, Any], params: Sequence[str]) -> Any:
    """:func:`_columns` as the table :func:`table` returns."""
    for name in params:
        vals = cols[name]
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
            cols[name] = np.array(vals, dtype=float)
        else:
            cols[name] = np.array(vals, dtype=object)
    cols["errors"] = np.array(cols["errors"], dtype=object)
    try:
        import pandas  # type: ignore[import-untyped]  # optional
    except ImportError:
        return cols
    return pandas.DataFrame(cols)


def table(points: Sequence[Dict[str, Any]], params: Sequence[str], metrics: Sequence[str]) -> Any:
    """Points (``Sweep.run``'s dicts) as columns: ``index``, one column per
    parameter and metric (NaN where a metric is not available), ``feasible``
    and ``errors`` (``"; "``-joined). A pandas DataFrame when pandas is
    installed, else a dict of numpy arrays."""
    return _finish(_columns(points, params, metrics), params)


def sweep(
    model: ModelLike,
    vary: Mapping[str, str],
    metrics: Sequence[str],
    *,
    derive: Optional[Mapping[str, str]] = None,
    constraints: Sequence[str] = (),
    grid: str = "product",
    fmax_hz: Optional[float] = None,
    reference: Optional[str] = None,
    client: Any = None,
    shards: Optional[int] = None,
) -> Any:
    """Sweep ``model`` (a path or model text) over ``vary`` (PATH -> SPEC)
    and evaluate ``metrics`` at every point, as ``gwsus sweep MODEL --vary
    PATH=SPEC ... --metric NAME ...``.

    With ``client`` (a ``dask.distributed.Client``) the points are split
    into ``shards`` (default 4 per worker; shard k holds every n-th point
    from k, as ``gwsus sweep --shard``), evaluated on the workers and put
    back in order (each worker sends its shard back as columns, not one
dict per point). Returns :func:`table` of the points.
    """
    spec = _spec(_model_text(model), vary, metrics, derive, constraints, grid, fmax_hz, reference)
    sw = _build(spec)
    if client is None:
        return table(list(sw.run()), sw.param_names, sw.metric_names)
    n = shards or max(1, 4 * len(client.scheduler_info().get("workers", {})))
    parts = [sw.shard(k, n) for k in range(n)]
    parts = [p for p in parts if p]
    if not parts:
        return table([], sw.param_names, sw.metric_names)
    futures = client.map(_run_shard, [spec] * len(parts), parts, pure=False)
    return _finish(_merge(client.gather(futures), sw.param_names), sw.param_names)
