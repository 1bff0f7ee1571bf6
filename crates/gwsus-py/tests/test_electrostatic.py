"""Electrostatics from Python (issue 13 item 2): ``gwsus.field`` on every
example field file against ``gwsus field FILE --json`` and ``gwsus.esd``
on every actuator file against ``gwsus esd FILE --json`` (1e-12; the
meshes coarsened by the same ``set`` on both sides, so each solve takes
well under a second in a dev build), the parallel-plate limit of a comb
close to a conducting mass, the electrostatic force law F = V^2/2 dC/dx,
and errors that name the field."""

from __future__ import annotations

import math
import shutil
from pathlib import Path
from typing import Any, Dict, List

import pytest

import gwsus
from conftest import ROOT, assert_close_tree, cli_json, close

EPS0 = 8.8541878128e-12

# coarse meshes and short studies for the test (the same on both sides)
COARSE = {"mesh.min_size": "100 um", "mesh.growth": "3.0"}
FIELD_FILES = {
    "thesis_comb.toml": {"study.box_sizes": "[2, 20]", "study.distances": '["1 mm", "2 mm"]'},
    "thesis_comb_8_per_polarity.toml": {"study.distances": '["2 mm"]'},
    "aigo_rings.toml": {"study.distances": '["2 mm"]'},
    "width_sweep.toml": {
        "study.width_sweep.widths": '["2 mm", "4 mm"]',
        "study.width_sweep.distances": '["2 mm"]',
    },
}


def cli_sets(sets: Dict[str, str]) -> List[str]:
    out: List[str] = []
    for k, v in sets.items():
        out += ["--set", f"{k}={v}"]
    return out


def py_sets(sets: Dict[str, str]) -> Dict[str, str]:
    return dict(sets)


def test_every_field_example_is_tested() -> None:
    files = {p.name for p in (ROOT / "examples" / "electrostatic").glob("*.toml")}
    field_files = {f for f in files if "[electrodes." in (ROOT / "examples" / "electrostatic" / f).read_text()}
    assert field_files - {"bad_touching.toml"} == set(FIELD_FILES)


@pytest.mark.parametrize("name", sorted(FIELD_FILES))
def test_field_equals_the_cli(name: str) -> None:
    f = f"examples/electrostatic/{name}"
    sets = {**COARSE, **FIELD_FILES[name]}
    py = gwsus.field(f, set=py_sets(sets))
    cli = cli_json(["field", f, *cli_sets(sets)])
    dcdx = py.pop("dcdx_f_per_m")
    assert_close_tree(py, cli, name)
    if cli["force_n"] is not None:
        assert close(dcdx, 2 * cli["force_n"] / cli["voltage_v"] ** 2)
    assert py["estimated_rel_error"] > 0 and py["rel_error_bound"] >= py["estimated_rel_error"]


def test_esd_gradient_file_equals_the_cli() -> None:
    f = "examples/electrostatic/aigo_actuator.toml"
    assert_close_tree(gwsus.esd(f), cli_json(["esd", f]), f)


def test_esd_solver_file_equals_the_cli(tmp_path: Path) -> None:
    """The actuator whose C(x) comes from the field solver on
    aigo_rings.toml: both files copied with a coarse mesh, three gaps."""
    src = ROOT / "examples" / "electrostatic"
    shutil.copy(src / "aigo_actuator_solver.toml", tmp_path)
    rings = (src / "aigo_rings.toml").read_text()
    rings = rings.replace('min_size = "5 um"', 'min_size = "100 um"').replace("growth = 2.0", "growth = 3.0")
    assert 'min_size = "100 um"' in rings
    (tmp_path / "aigo_rings.toml").write_text(rings)
    f = tmp_path / "aigo_actuator_solver.toml"
    sets = {"capacitance.field.gaps": '["2 mm", "3 mm", "4 mm"]'}
    py = gwsus.esd(f, set=sets)
    cli = cli_json(["esd", str(f), *cli_sets(sets)])
    assert_close_tree(py, cli, "esd solver")
    assert py["capacitance_f"] > 0 and py["dcdx_f_per_m"] < 0


def aigo_actuator() -> gwsus.Actuator:
    """examples/electrostatic/aigo_actuator.toml, typed."""
    return gwsus.Actuator(
        gwsus.Capacitance.gradient(3e-3, 25e-12, -6e-10),
        gap=3e-3, bias=500.0, signal=220.0, name="AIGO quadrant actuator at 3 mm (quoted dC/dx)",
        quadrant_radius=55e-3, pendulum_mass=4.2, pendulum_frequency=0.91, actuator_mass=30.0,
        damping_resistance=10.8e6, damping_actuators=4, pitch_inertia=1.2, pitch_frequency=0.2,
        pitch_arm=0.3, pitch_budget=1.5e-6, pitch_frequencies=[0.0, 1.0, 20.0],
        sensor=gwsus.LrcSensor(3e-3, 250.0, 2.5, load_resistance=5.4e6, stray_capacitance=0.0,
                               mixer_scale=0.1, gain=1, voltage_noise=16e-6,
                               gaps=[2.5e-3, 3e-3, 3.5e-3]),
    )


def test_typed_actuator_equals_the_file() -> None:
    assert_close_tree(gwsus.esd(aigo_actuator()), gwsus.esd("examples/electrostatic/aigo_actuator.toml"),
                      "typed actuator")


def test_parallel_plate_actuator_and_sensor_closed_forms() -> None:
    """C = eps0 A / x: the force at the bias F = V^2/2 dC/dx = -eps0 A V^2
    / (2 x^2), the stiffness k = -V^2/2 d2C/dx2 = -eps0 A V^2 / x^3
    (an anti-spring, thesis ch. 6), and the LRC sensor's resonance at the
    gap 1 / (2 pi sqrt(L C)) (thesis sec. 6.3.1; open load, no stray, a
    small coil resistance)."""
    area, x, v = 2e-3, 2e-3, 300.0
    a = gwsus.esd(gwsus.Actuator(
        gwsus.Capacitance.parallel_plate(area), gap=x, bias=v, signal=10.0,
        sensor=gwsus.LrcSensor(2e-3, 1.0, 2.5, gaps=[x]),
    ))
    c = EPS0 * area / x
    assert math.isclose(a["capacitance_f"], c, rel_tol=1e-12)
    assert math.isclose(a["force_at_bias_n"], -EPS0 * area * v**2 / (2 * x**2), rel_tol=1e-9)
    assert math.isclose(abs(a["stiffness_n_per_m"]), EPS0 * area * v**2 / x**3, rel_tol=1e-9)
    f0 = 1 / (2 * math.pi * math.sqrt(2e-3 * c))
    assert abs(a["sensor"]["resonance_hz"] / f0 - 1) < 1e-6, (a["sensor"]["resonance_hz"], f0)


def parallel_plates(distance: float) -> gwsus.ElectrodeLayout:
    """Four 20 mm strips, 50 mm long, 2 mm apart, a floating conductor
    `distance` away (a typed layout, no file)."""
    return gwsus.ElectrodeLayout(
        gwsus.Comb(4, 20e-3, 2e-3, 50e-3), voltage=10.0, name="plates",
        test_mass=gwsus.TestMass(distance, conductor=True), box_size=4, mesh=(20e-6, 20e-3, 3.0),
    )


def test_comb_close_to_a_conductor_is_parallel_plates() -> None:
    """Four electrodes (+ - + -) of width w and length l a distance d from
    a floating conductor: each polarity is a parallel-plate capacitor
    eps0 2 w l / d to the mass, the two in series, C = eps0 w l / d, as
    d / w -> 0; the fringe fields add a fraction of order d / w, so halving
    d halves the excess. The force on the mass is F = V^2/2 dC/dx =
    -V^2 C / (2 d) (thesis app. A)."""
    w, l = 20e-3, 50e-3
    excess = []
    for d in (0.2e-3, 0.1e-3):
        r = gwsus.field(parallel_plates(d))
        assert r["converged"], r
        plate = EPS0 * w * l / d
        excess.append(r["capacitance_f"] / plate - 1)
        assert 0 < excess[-1] < 8 * d / w, (d, r["capacitance_f"], plate)
        f_plate = -(10.0**2) * plate / (2 * d)
        assert abs(r["force_n"] / f_plate - 1) < 0.01, (d, r["force_n"], f_plate)
        assert math.isclose(r["dcdx_f_per_m"], 2 * r["force_n"] / 100.0)
    assert 1.6 < excess[0] / excess[1] < 2.2, excess


def test_typed_layout_equals_the_file() -> None:
    """thesis_comb.toml as a gwsus.ElectrodeLayout: the same numbers."""
    f = "examples/electrostatic/thesis_comb.toml"
    sets = {**COARSE, "mesh.max_size": "100 mm", **FIELD_FILES["thesis_comb.toml"]}
    from_file = gwsus.field(f, set=sets)
    layout = gwsus.ElectrodeLayout(
        gwsus.Comb(8, 3e-3, 3e-3, 80e-3), voltage=100.0, name=from_file["name"],
        substrate=(1e-3, 4.5), test_mass=gwsus.TestMass(1e-3, eps_r=9.4), box_size=20,
        mesh=(100e-6, 0.1, 3.0), box_sizes=[2, 20], distances=[1e-3, 2e-3],
    )
    assert_close_tree(gwsus.field(layout), from_file, "layout")
    with pytest.raises(gwsus.ModelError, match="set"):
        gwsus.field(layout, set={"voltage": "1 V"})


def test_field_errors_name_the_field() -> None:
    with pytest.raises(gwsus.ModelError, match="distance"):
        gwsus.field(gwsus.ElectrodeLayout(gwsus.Comb(4, 3e-3, 3e-3, 80e-3), voltage=100.0,
                                          test_mass=gwsus.TestMass(0.0, conductor=True)))
    with pytest.raises(gwsus.ModelError, match="pendulum_frequency"):
        gwsus.Actuator(gwsus.Capacitance.gradient(3e-3, 25e-12, -6e-10), gap=3e-3, bias=500.0,
                       signal=220.0, pendulum_mass=4.2)
    with pytest.raises(gwsus.ModelError, match="operating.gap"):
        gwsus.esd(gwsus.Actuator(gwsus.Capacitance.gradient(3e-3, 25e-12, -6e-10), gap=0.0,
                                 bias=500.0, signal=220.0))
    with pytest.raises(gwsus.ModelError, match="count"):
        gwsus.field(gwsus.ElectrodeLayout(gwsus.Comb(1, 3e-3, 3e-3, 80e-3), voltage=100.0))
    with pytest.raises(gwsus.ModelError, match="test_mass.distance") as e:
        gwsus.field("examples/electrostatic/bad_touching.toml")
    assert "bad_touching.toml" in str(e.value)
    cli = cli_json_error(["field", "examples/electrostatic/bad_touching.toml"])
    assert str(e.value) in cli
    with pytest.raises(gwsus.ModelError, match="electrodes"):
        gwsus.field('name = "x"\nvoltage = "1 V"\n[electrodes.spiral]\ncount = 2\n')
    with pytest.raises(gwsus.ModelError, match="operating.gap"):
        gwsus.esd("examples/electrostatic/aigo_actuator.toml", set={"operating.gap": "0 mm"})


def cli_json_error(args: List[str]) -> str:
    from conftest import run_cli

    p = run_cli(args, check=False)
    assert p.returncode != 0
    return p.stderr
