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


# ---- 1-D chain and user materials (src/chain.rs)


def chain_noise() -> float:
    steel = gwsus.Material("my-steel", base="steel-c85", temperature=300.0, loss_bulk=2e-4)
    stage = gwsus.StageDesc("tm", 40.0, 0.6, 4, "my-steel", 2e-4, blade=gwsus.Blade(3e3, loss=1e-4))
    c: gwsus.Chain1d = gwsus.Chain1d("x", [stage], vh_coupling=1e-3, materials=[steel])
    r: gwsus.ChainResponse = c.response(np.array([10.0, 100.0]))
    h: npt.NDArray[np.complex128] = r.h_tf
    return float(r.noise[0] + r.noise_h[0, 0] + abs(h[0]))
