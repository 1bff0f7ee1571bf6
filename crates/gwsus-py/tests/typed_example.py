"""A small typed user of the package: `mypy --strict` on it checks that the
.pyi stubs describe what the tests use (scripts/ci-python runs it)."""

from __future__ import annotations

from typing import List

import numpy as np
import numpy.typing as npt

import gwsus


def bounce_hz(path: str) -> List[float]:
    asm: gwsus.Assembly = gwsus.Assembly.from_toml(path, set={"model.elements": "massless"})
    return [m.frequency_hz for m in asm.modes(100.0) if m.dof == "V"]


def noise(asm: gwsus.Assembly) -> float:
    total: npt.NDArray[np.float64] = asm.thermal_noise([10.0, 100.0])
    s: gwsus.NoiseSpectrum = asm.thermal_noise("1:10:100", breakdown=True)
    return float(total[0] + s.by_mechanism["bulk"][0])


def built() -> gwsus.Assembly:
    b: gwsus.AssemblyBuilder = gwsus.Assembly.builder("x", temperature=300.0, elements="exact")
    b.body(gwsus.Body("tm", mass=1.0, shape=gwsus.Box(0.1, 0.1, 0.1), material="fused-silica"))
    b.element(gwsus.Element("w", gwsus.End.ground((0.0, 0.0, 0.5)), gwsus.End.body("tm", (0.0, 0.0, 0.05)),
                            [gwsus.Section.fibre(0.45, "fused-silica", 2e-4)]))
    return b.readout(gwsus.Readout("tm")).build()


def control() -> complex:
    z: gwsus.Zpk = gwsus.foton_parse('zpk([1],[10],1,"n")')
    h: npt.NDArray[np.complex128] = z.eval(np.array([1.0]))
    ss: gwsus.StateSpace = built().statespace()
    return complex(h[0]) + float(ss.a.shape[0])


def errors() -> str:
    try:
        gwsus.Assembly.from_toml("[model]\nname = 1\n")
    except gwsus.ModelError as e:
        return str(e.field)
    return ""


def element_problem() -> float:
    p: gwsus.ElementProblem = gwsus.ElementProblem(
        "f", [gwsus.Section.fibre(0.4, "fused-silica", 236e-6)], load=7.4, top="clamped",
        bottom={"mass": 7.4},
    )
    modes: List[gwsus.ElementMode] = p.modes(1000.0, motion="bending")
    n: gwsus.ElementNoise = gwsus.ElementProblem.from_toml(
        "examples/elements/table-3.2-fused-silica-fibre.toml"
    ).thermal_noise([100.0, 600.0], end="bottom", direction="x")
    return modes[0].frequency_hz + float(n.exact_asd[0]) + p.tension_n


def losses_and_materials() -> float:
    fs: gwsus.Material = gwsus.materials()["fused-silica"]
    loss = gwsus.loss("fused-silica", "1:10:1000", fibre_radius=2e-4, motion="bending")
    total: npt.NDArray[np.float64] = loss["total"]
    r = gwsus.cryo("sapphire", absorbed_power=0.5, mirror_temperature=20.0, bath_temperature=4.0,
                   length=0.25, mirror_radius=0.14, mirror_thickness=0.12, elements=4)
    return float(total[0]) * fs.youngs_modulus_pa + float(r["fibre_radius_m"])


def electrostatics() -> float:
    c = gwsus.field("examples/electrostatic/thesis_comb.toml", set={"mesh.min_size": "100 um"})
    a = gwsus.esd("examples/electrostatic/aigo_actuator.toml")
    return float(c["capacitance_f"]) + float(a["force_at_bias_n"])


def studies() -> float:
    mc: gwsus.MonteCarloResult = gwsus.montecarlo(
        "examples/elements/table-3.2-fused-silica-fibre.toml",
        {"element.section[1].fibre.radius": "normal(0, 2 um)"}, ["freq:violin-x-1"],
        samples=4, seed=1,
    )
    opt: gwsus.OptimizeResult = gwsus.optimize(
        "examples/elements/table-3.2-fused-silica-fibre.toml",
        {"element.section[1].fibre.radius": "150 um:300 um"}, maximize="freq:violin-x-1",
    )
    return float(mc.stats("freq:violin-x-1")["mean"]) + float(opt.best["metrics"]["freq:violin-x-1"])


def typed_layout() -> float:
    layout = gwsus.ElectrodeLayout(
        gwsus.Comb(4, 20e-3, 2e-3, 50e-3), voltage=10.0,
        test_mass=gwsus.TestMass(0.2e-3, conductor=True), box_size=4, mesh=(20e-6, 20e-3, 3.0),
    )
    rings = gwsus.Rings(60e-3, 3e-3, 3e-3, 9, quadrants=4)
    return float(gwsus.field(layout)["capacitance_f"]) + float(repr(rings) != "")


def typed_actuator() -> float:
    act = gwsus.Actuator(
        gwsus.Capacitance.parallel_plate(2e-3), gap=2e-3, bias=300.0, signal=10.0,
        quadrant_radius=55e-3, sensor=gwsus.LrcSensor(2e-3, 1.0, 2.5, gaps=[2e-3]),
    )
    return float(gwsus.esd(act)["force_at_bias_n"])
# ---- 1-D chain and user materials (src/chain.rs)


def chain_noise() -> float:
    steel = gwsus.MaterialSpec("my-steel", base="steel-c85", temperature=300.0, loss_bulk=2e-4)
    stage = gwsus.StageDesc("tm", 40.0, 0.6, 4, "my-steel", 2e-4, blade=gwsus.Blade(3e3, loss=1e-4))
    c: gwsus.Chain1d = gwsus.Chain1d("x", [stage], vh_coupling=1e-3, materials=[steel])
    r: gwsus.ChainResponse = c.response(np.array([10.0, 100.0]))
    h: npt.NDArray[np.complex128] = r.h_tf
    return float(r.noise[0] + r.noise_h[0, 0] + abs(h[0]))
