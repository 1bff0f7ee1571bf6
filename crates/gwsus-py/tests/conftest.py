"""Shared helpers: run the gwsus CLI (the independent side of every
comparison) and compare numbers."""

from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path
from typing import Any, List

import pytest

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples" / "assembly"


def cli_path() -> str:
    """The CLI binary: $GWSUS_CLI, else target/debug/gwsus (built if missing)."""
    env = os.environ.get("GWSUS_CLI")
    if env:
        return env
    exe = ROOT / "target" / "debug" / "gwsus"
    if not exe.exists():
        subprocess.run(["cargo", "build", "-q", "-p", "gwsus-cli"], cwd=ROOT, check=True)
    return str(exe)


def run_cli(args: List[str], check: bool = True) -> "subprocess.CompletedProcess[str]":
    p = subprocess.run([cli_path(), *args], cwd=ROOT, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"gwsus {' '.join(args)} failed: {p.stderr}")
    return p


MODEL_KEYS = ["kind", "name", "set", "source"]


def cli_json(args: List[str]) -> Any:
    """The CLI's ``--json`` document, without the ``model`` object every
    command that reads a model file puts first (docs/conventions.md): it
    names the file, which the Python results do not repeat. Its shape is
    checked here."""
    doc = json.loads(run_cli([*args, "--json"]).stdout)
    m = doc.get("model") if isinstance(doc, dict) else None
    if isinstance(m, dict) and sorted(m) == MODEL_KEYS:
        assert isinstance(m["name"], str) and isinstance(m["source"], str), m
        assert isinstance(m["set"], list) and isinstance(m["kind"], str), m
        del doc["model"]
    return doc


# Both sides run the same library code on the same inputs; the CLI's JSON
# round-trips f64 exactly (serde_json float_roundtrip), so agreement is
# expected to the last bit. 1e-12 relative leaves room for nothing but
# summation order, which would itself be a finding.
REL = 1e-12


def close(a: float, b: float, rel: float = REL) -> bool:
    return a == b or math.isclose(a, b, rel_tol=rel, abs_tol=0.0)


def assert_close_seq(py: Any, cli: Any, what: str, rel: float = REL) -> None:
    py = [float(x) for x in py]
    cli = [float(x) for x in cli]
    assert len(py) == len(cli), f"{what}: {len(py)} values vs the CLI's {len(cli)}"
    for i, (a, b) in enumerate(zip(py, cli)):
        assert close(a, b, rel), f"{what}[{i}]: python {a!r} vs CLI {b!r}"


def assert_close_tree(py: Any, cli: Any, what: str) -> None:
    """Compare plain JSON-like trees: floats to REL, everything else equal."""
    if isinstance(cli, dict):
        assert isinstance(py, dict), what
        assert sorted(py) == sorted(cli), f"{what}: keys {sorted(py)} vs {sorted(cli)}"
        for k in cli:
            assert_close_tree(py[k], cli[k], f"{what}.{k}")
    elif isinstance(cli, list):
        assert len(py) == len(cli), f"{what}: length {len(py)} vs {len(cli)}"
        for i, (a, b) in enumerate(zip(py, cli)):
            assert_close_tree(a, b, f"{what}[{i}]")
    elif isinstance(cli, float) and not isinstance(cli, bool):
        assert close(float(py), cli), f"{what}: python {py!r} vs CLI {cli!r}"
    else:
        assert py == cli, f"{what}: python {py!r} vs CLI {cli!r}"


MODELS = ["aigo.toml", "aligo-quad.toml", "aigo-chain.toml"]


@pytest.fixture(params=MODELS)
def model(request: Any) -> str:
    """A model path relative to the repository root (as the CLI is given it)."""
    return f"examples/assembly/{request.param}"


@pytest.fixture(autouse=True)
def at_repository_root(monkeypatch: pytest.MonkeyPatch) -> None:
    """Model paths are relative to the repository root, for the CLI and the
    package alike, wherever pytest is started from."""
    monkeypatch.chdir(ROOT)


def optional(name: str) -> Any:
    """Import an optional dependency of a bridge (python-control, pygwinc).
    Without it the test is skipped, visibly; with GWSUS_PY_REQUIRE_OPTIONAL=1
    (scripts/ci-python sets it, having installed them) a missing one fails,
    so CI never skips a bridge silently."""
    if os.environ.get("GWSUS_PY_REQUIRE_OPTIONAL") == "1":
        return __import__(name)
    return pytest.importorskip(name)
