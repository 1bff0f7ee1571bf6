"""Every script in examples/python runs (issue 13 item 6), and the physics
it prints holds."""

from __future__ import annotations

import importlib.util
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from conftest import ROOT, optional

SCRIPTS = sorted((ROOT / "examples" / "python").glob("*.py"))


def load(path: Path) -> Any:
    spec = importlib.util.spec_from_file_location(path.stem, path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_there_are_examples() -> None:
    assert len(SCRIPTS) >= 3


@pytest.mark.parametrize("script", SCRIPTS, ids=[p.name for p in SCRIPTS])
def test_example_runs(script: Path) -> None:
    if "pycontrol" in script.name:
        optional("control")
    if "dask" in script.name:
        optional("distributed")
    if "aligo_budget" in script.name:
        optional("gwinc")
    p = subprocess.run([sys.executable, str(script)], cwd=ROOT, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip(), f"{script.name} printed nothing"


def test_velocity_damping_example_physics() -> None:
    optional("control")
    r = load(ROOT / "examples" / "python" / "pycontrol_damping.py").main()
    # the ideal pendulum sqrt(g/L)/2 pi of the 0.3 m ribbons, to 1e-3
    # (bending stiffness, report docs)
    ideal = math.sqrt(9.80665 / 0.3) / (2 * math.pi)
    assert abs(r["pendulum_hz"] / ideal - 1.0) < 1e-3
    # on resonance the loop gain is ~Q_open/Q_target = 5e6: the closed-loop
    # compliance is the damper's admittance 1/|H(i w0)| to 1e-5
    assert abs(
        r["closed_compliance_at_f0_m_per_n"] / r["damper_admittance_at_f0_m_per_n"] - 1.0
    ) < 1e-5
    # and the open-loop compliance there is Q/(m w0^2) to 1 % (the grid
    # point is the mode frequency itself)
    w0 = 2 * math.pi * r["pendulum_hz"]
    want = r["open_loop_q"] / (4.2 * w0 * w0)
    assert abs(r["open_compliance_at_f0_m_per_n"] / want - 1.0) < 1e-2
    # velocity feedback on a resonance: two crossings, |L| = 1 where
    # |w0^2 - w^2| = w0 w / Q_target, 5 % either side of the mode; the
    # smaller margin is the upper one, 90 deg minus the roll-off's lag
    # 2 atan(f/10 Hz) (the plant is real there: Q_open = 5e7)
    assert r["crossings"] == 2
    fx = r["unity_gain_hz"]
    assert abs(fx / (r["pendulum_hz"] * (0.05 + math.sqrt(1 + 0.05**2))) - 1.0) < 1e-3
    want = 90.0 - 2 * math.degrees(math.atan(fx / 10.0))
    assert abs(r["phase_margin_deg"] - want) < 0.5, (r["phase_margin_deg"], want)


def test_aligo_budget_example_physics(tmp_path: Path) -> None:
    """examples/python/aligo_budget.py: the aLIGO budget with gwsus's
    suspension thermal noise equals pygwinc's total to 0.1 % everywhere and
    its suspension term to 0.1 % from 10 to 100 Hz (test_gwinc.py has the
    full comparison); the plot is written into the directory given."""
    optional("gwinc")
    r = load(ROOT / "examples" / "python" / "aligo_budget.py").main(str(tmp_path))
    assert r["total_max_dev"] < 1e-3
    assert r["suspension_max_dev_10_100"] < 1e-3
    # pygwinc's aLIGO suspension thermal strain ASD at 20 Hz, 5.016e-24
    # (gwinc 0.6.2, 3000-point grid), to 0.1 %
    assert abs(r["suspension_asd_20hz"] / 5.0158e-24 - 1.0) < 1e-3
    if r["plot"] is not None:
        assert Path(r["plot"]).parent == tmp_path and Path(r["plot"]).stat().st_size > 0
