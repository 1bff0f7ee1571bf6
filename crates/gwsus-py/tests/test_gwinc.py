"""The pygwinc bridge (issue 13 item 3): gwsus.gwinc against pygwinc 0.6.2
itself, computed live (the comparison validation/quad/ makes from a stored
JSON, now from Python and for every gwinc 0.6.2 ifo).

Exclusion rule (validation/quad/README.md, crates/gwsus/tests/quad_pygwinc.rs):
a point within 2 % in frequency of a local maximum of the reference
quantity, found in pygwinc's own output (|x/F| for the transfer functions,
the PSDs for the noise), is skipped: the violin and bounce modes, where a
first-order difference of the two loss models (all losses on at once in
gwsus, one joint at a time in pygwinc) is no longer small.
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Sequence, Tuple

import numpy as np
import pytest

from conftest import optional

gwinc = optional("gwinc")

import gwsus  # noqa: E402

# the module under test imports gwinc itself, so only after `optional`
import gwsus.gwinc as gg  # noqa: E402

from gwinc.suspension import precomp_suspension  # noqa: E402
from gwinc.noise.suspensionthermal import suspension_thermal, susptherm_stage  # noqa: E402

IFOS = ["aLIGO", "Aplus", "Voyager", "CE1", "CE2silica", "CE2silicon"]
F = np.logspace(np.log10(5.0), np.log10(3000.0), 3000)
TOL = 1e-3  # 0.1 %, as quad_pygwinc.rs


def peaks(y: np.ndarray) -> List[float]:
    """Frequencies of the strict local maxima of y on the grid F."""
    i = np.nonzero((y[1:-1] > y[:-2]) & (y[1:-1] > y[2:]))[0] + 1
    return [float(F[k]) for k in i]


def worst(got: np.ndarray, want: np.ndarray, res: Sequence[float]) -> Tuple[float, float, int]:
    """Largest |got/want - 1| over points at least 2 % from every peak:
    (deviation, its frequency, points compared)."""
    keep = np.ones(F.size, dtype=bool)
    for r in res:
        keep &= np.abs(F / r - 1.0) >= 0.02
    d = np.abs(got[keep] / want[keep] - 1.0)
    k = int(np.argmax(d))
    return float(d[k]), float(F[keep][k]), int(keep.sum())


def load_ifo(name: str) -> Any:
    return gwinc.load_budget(name).ifo


def pygwinc_reference(ifo: Any) -> Dict[str, Any]:
    sus = ifo.Suspension
    sustf = precomp_suspension(F, ifo)
    n = len(sus.Stage)
    return {
        "theta": sustf.VHCoupling.theta,
        "h_tf": np.asarray(sustf.tst_suscept),
        # vertical force -> displacement with the test-mass joint's loss on
        "v_tf": np.asarray(sustf.vForce[2 * (n - 1)]),
        "noise": suspension_thermal(F, sus, sustf),
        "noise_h": sum(susptherm_stage(F, sus, sustf, k, "horiz") for k in range(n)),
        "noise_v": sum(susptherm_stage(F, sus, sustf, k, "vert") for k in range(n)),
    }


def compare_chain(name: str) -> Dict[str, Tuple[float, float, int]]:
    ifo = load_ifo(name)
    ref = pygwinc_reference(ifo)
    model = gg.quad_from_ifo(ifo, six_dof=False)
    assert math.isclose(model.theta, ref["theta"], rel_tol=1e-12)
    r = model.chain.response(F)
    noise = model.thermal_noise(F)
    h_ref = np.abs(ref["h_tf"])
    v_ref = ref["v_tf"].real
    res_h = peaks(h_ref)
    res_v = peaks(np.abs(v_ref))
    res_n = peaks(ref["noise"]) + peaks(ref["noise_h"]) + peaks(ref["noise_v"]) + res_h + res_v
    return {
        "|x/F| longitudinal": worst(np.abs(r.h_tf), h_ref, res_h),
        "Re x/F vertical": worst(r.v_tf.real, v_ref, res_v),
        "noise total": worst(noise["total"], ref["noise"], res_n),
        "noise horizontal": worst(noise["horizontal"].sum(axis=0), ref["noise_h"], res_n),
        "noise vertical": worst(noise["vertical"].sum(axis=0), ref["noise_v"], res_n),
    }


@pytest.mark.parametrize("name", IFOS)
def test_chain_agrees_with_pygwinc(name: str) -> None:
    """quad_from_ifo's chain against pygwinc's suspQuad TFs and suspension
    thermal noise, 5 Hz - 3 kHz, 0.1 % away from resonances; for every ifo
    of gwinc 0.6.2 (aLIGO the issue's check; A+ its copy; Voyager silicon
    ribbons at 123 K with a 295 K / 123 K joint; CE1 and CE2silica 2 m
    silica fibres; CE2silicon silicon ribbons at 123 K)."""
    for what, (dev, at, n) in compare_chain(name).items():
        print(f"{name} {what}: max deviation {dev:.3e} at {at:.2f} Hz over {n} points")
        assert n > 2000, f"{name} {what}: too few points compared ({n})"
        assert dev < TOL, f"{name} {what}: {dev * 100:.3f} % at {at:.1f} Hz"


def budget_pair(name: str) -> Tuple[Any, Any]:
    ours = gg.use_gwsus_suspension(gwinc.load_budget(name, freq=F))
    theirs = gwinc.load_budget(name, freq=F)
    return ours.run(), theirs.run()


def test_aligo_budget_with_gwsus_suspension_matches_pygwinc() -> None:
    """The aLIGO budget with gwsus.gwinc.SuspensionThermal in place of
    pygwinc's: the total strain noise equals pygwinc's total within 0.1 %
    at every frequency (the same physics), and the suspension term itself
    within 0.1 % away from its resonances."""
    ours, theirs = budget_pair("aLIGO")
    st_o = ours["SuspensionThermal"].psd
    st_t = theirs["SuspensionThermal"].psd
    res = peaks(st_t)
    dev, at, n = worst(st_o, st_t, res)
    print(f"aLIGO SuspensionThermal (strain PSD): {dev:.3e} at {at:.2f} Hz over {n} points")
    assert n > 2000 and dev < TOL, (dev, at)
    d_total = np.abs(ours.psd / theirs.psd - 1.0)
    k = int(np.argmax(d_total))
    print(f"aLIGO total strain PSD: max deviation {d_total[k]:.3e} at {F[k]:.2f} Hz (all points)")
    assert d_total[k] < TOL, (d_total[k], F[k])
    # the term is the one gwsus computed: its label says so, and it is not
    # pygwinc's own sub-budget
    assert "gwsus" in ours["SuspensionThermal"].style["label"]
    # and the calibration is pygwinc's: strain = displacement * dh/dL^2
    from gwinc.ifo.noises import dhdl

    dh2, _ = dhdl(F, gwinc.load_budget("aLIGO").ifo.Infrastructure.Length)
    q = gg.quad_from_ifo(gwinc.load_budget("aLIGO").ifo, six_dof=False)
    want = 4 * q.thermal_noise(F)["total"] * dh2
    assert np.allclose(st_o, want, rtol=1e-12, atol=0.0)


def lowest_pendulum_hz(chain: Any) -> float:
    """The lowest longitudinal mode: the first peak of |x/F| on a fine grid."""
    f = np.logspace(-1.5, 0.7, 20000)
    h = np.abs(chain.response(f).h_tf)
    i = np.nonzero((h[1:-1] > h[:-2]) & (h[1:-1] > h[2:]))[0] + 1
    return float(f[i[0]])


@pytest.mark.parametrize("name", IFOS)
def test_every_ifo_loads_and_runs_with_physics(name: str) -> None:
    """Each ifo loads (chain and 6-DOF quad) and runs in its budget with
    gwsus's term; the chain's lowest pendulum mode is pygwinc's own |x/F|
    peak (fine grid, 0.2 %) and above the closed-form sqrt(g / L_total) /
    2 pi of one pendulum of the whole length."""
    ifo = load_ifo(name)
    model = gg.quad_from_ifo(ifo)
    assert model.assembly is not None
    f = np.logspace(-1.5, 0.7, 20000)
    sus = precomp_suspension(f, ifo)
    h = np.abs(sus.tst_suscept)
    i = np.nonzero((h[1:-1] > h[:-2]) & (h[1:-1] > h[2:]))[0] + 1
    f_pyg = float(f[i[0]])
    f_ours = lowest_pendulum_hz(model.chain)
    print(f"{name}: lowest pendulum mode gwsus {f_ours:.5f} Hz, pygwinc {f_pyg:.5f} Hz")
    assert abs(f_ours / f_pyg - 1.0) < 2e-3
    # closed form bounds: between the single pendulum of the total length
    # and that of the shortest stage (sqrt(g/L) / 2 pi)
    lengths = [p["length_m"] for p in model.chain.stages()]
    g = 9.80665
    assert math.sqrt(g / sum(lengths)) / (2 * math.pi) < f_ours
    # the budget runs and its gwsus term is finite and positive
    ours = gg.use_gwsus_suspension(gwinc.load_budget(name, freq=F)).run()
    st = ours["SuspensionThermal"].psd
    assert np.all(np.isfinite(st)) and np.all(st > 0)


def test_noise_scales_with_temperature() -> None:
    """Fluctuation-dissipation: at fixed loss angles the thermal-noise PSD
    is proportional to T. The aLIGO block with every material's
    thermoelastic coupling switched off (Alpha = dlnEdT = 0: loss bulk and
    surface only, independent of T) at 290 K and 145 K: ratio 2 to 1e-12."""
    ifo = load_ifo("aLIGO")
    for k in ("C70Steel", "Silica", "MaragingSteel"):
        ifo.Suspension[k].Alpha = 0.0
        ifo.Suspension[k].dlnEdT = 0.0
    hot = gg.quad_from_ifo(ifo, six_dof=False).thermal_noise(F)["total"]
    ifo.Suspension.Temp = 145.0
    cold = gg.quad_from_ifo(ifo, six_dof=False).thermal_noise(F)["total"]
    assert np.allclose(hot / cold, 2.0, rtol=1e-12, atol=0.0)


def test_voyager_cryogenic_stages() -> None:
    """Voyager: the test mass and penultimate stage at 123 K (silicon
    ribbons, Silicon_123K), steel at 295 K above; the 123 K stage's
    material is tabulated at 123 K, and the PUM's two joints (C70Steel at
    295 K above, C70Steel_123K at 123 K below) give a second chain."""
    model = gg.quad_from_ifo(load_ifo("Voyager"))
    st = model.chain.stages()
    assert [s["temperature_k"] for s in st] == [295.0, 295.0, 123.0, 123.0]
    assert st[-1]["material"] == "pygwinc-Silicon_123K"
    assert model.chain_upper is not None
    up = model.chain_upper.stages()
    assert [s["temperature_k"] for s in up] == [295.0, 295.0, 295.0, 123.0]
    assert up[2]["material"] == "pygwinc-C70Steel"


@pytest.mark.parametrize("name", IFOS)
def test_six_dof_quad_agrees_with_pygwinc_longitudinally(name: str) -> None:
    """The 6-DOF quad from quad_from_ifo: its longitudinal test-mass
    response 10-100 Hz (above the pendulum modes, below the violin modes)
    against pygwinc's tst_suscept to 1 % (measured 3.5e-6 aLIGO, 9.6e-7
    Voyager, 4.5e-6 CE1, 2.8e-7 CE2silicon)."""
    ifo = load_ifo(name)
    model = gg.quad_from_ifo(ifo)
    asm = model.assembly
    assert asm is not None
    f = np.logspace(1, 2, 50)
    ours = np.abs(asm.transfer("tm.L", "tm.L", f))
    ref = np.abs(precomp_suspension(f, ifo).tst_suscept)
    d = np.max(np.abs(ours / ref - 1.0))
    print(f"{name} 6-DOF |x/F| 10-100 Hz against pygwinc: {d:.3e}")
    assert d < 1e-2


def test_unmodelled_keys_raise_model_error() -> None:
    """A key the bridge does not model raises ModelError naming it."""
    ifo = load_ifo("aLIGO")
    ifo.Suspension.Stage[1].Stiction = 1.0
    with pytest.raises(gwsus.ModelError, match=r"Suspension\.Stage\[1\]\.Stiction"):
        gg.quad_from_ifo(ifo)
    ifo = load_ifo("aLIGO")
    ifo.Suspension.Silica.Q = 1e8
    with pytest.raises(gwsus.ModelError, match=r"Suspension\.Silica\.Q"):
        gg.quad_from_ifo(ifo)
    ifo = load_ifo("aLIGO")
    ifo.Suspension.FiberType = "Helix"
    with pytest.raises(gwsus.ModelError, match=r"Suspension\.FiberType"):
        gg.quad_from_ifo(ifo)
    ifo = load_ifo("aLIGO")
    ifo.Suspension.Stage[0].Temp = 20.0  # test-mass joints differ
    with pytest.raises(gwsus.ModelError, match=r"Suspension\.Stage\[0\]\.Temp"):
        gg.quad_from_ifo(ifo)
    ifo = load_ifo("aLIGO")
    del ifo.Suspension.C70Steel["Rho"]
    with pytest.raises(gwsus.ModelError, match=r"Suspension\.C70Steel\.Rho"):
        gg.quad_from_ifo(ifo)
    ifo = load_ifo("aLIGO")
    ifo.Suspension.Stage[2].K = float("nan")
    with pytest.raises(gwsus.ModelError, match=r"Suspension\.Stage\[2\]\.K"):
        gg.quad_from_ifo(ifo)


def test_chain_binding_single_pendulum_closed_form() -> None:
    """The Chain1d binding on its own: one 40 kg mass on four 0.6 m lumped
    fused-silica fibres; far above sqrt(g/L) / 2 pi the response is the free
    mass -1 / (m w^2), and its lowest mode is sqrt(g/L) / 2 pi (the
    dilution-stiffened correction is below 1e-3)."""
    c = gwsus.Chain1d(
        "single", [gwsus.StageDesc("tm", 40.0, 0.6, 4, "fused-silica", 200e-6)]
    )
    r = c.response([100.0])
    w = 2 * math.pi * 100.0
    assert abs(r.h_tf[0].real * 40.0 * w * w + 1.0) < 1e-3
    assert abs(lowest_pendulum_hz(c) / (math.sqrt(9.80665 / 0.6) / (2 * math.pi)) - 1) < 1e-3
    with pytest.raises(gwsus.ModelError, match=r"stage\.tm\.mass") as e:
        gwsus.Chain1d("bad", [gwsus.StageDesc("tm", -1.0, 0.6, 4, "fused-silica", 2e-4)])
    assert e.value.field == "stage.tm.mass"
    with pytest.raises(gwsus.ModelError, match=r"material\.x\.density"):
        gwsus.MaterialSpec("x", temperature=300.0, density=-1.0, youngs_modulus=1e11,
                       poisson_ratio=0.3, breaking_strength=1e9, loss_bulk=1e-4,
                       thermal_expansion=1e-5, thermal_conductivity=10.0,
                       specific_heat=500.0)


def test_in_a_budget_class_as_pygwinc_term() -> None:
    """gwsus.gwinc.SuspensionThermal listed in a budget class in place of
    pygwinc's (the way a pygwinc user writes a budget) gives the same
    traces as use_gwsus_suspension on a loaded budget, and pygwinc's
    total to 0.1 %."""
    from gwinc.ifo.aLIGO import aLIGO
    from gwinc.noise.suspensionthermal import SuspensionThermal as Theirs

    noises = [gg.SuspensionThermal if n is Theirs else n for n in aLIGO.noises]
    assert noises != list(aLIGO.noises)

    class ALIGOgwsus(aLIGO):
        pass

    ALIGOgwsus.noises = noises
    ifo = load_ifo("aLIGO")
    ours = ALIGOgwsus(freq=F, ifo=ifo).run()
    swapped = gg.use_gwsus_suspension(gwinc.load_budget("aLIGO", freq=F)).run()
    theirs = gwinc.load_budget("aLIGO", freq=F).run()
    assert np.array_equal(ours["SuspensionThermal"].psd, swapped["SuspensionThermal"].psd)
    assert np.max(np.abs(ours.psd / theirs.psd - 1.0)) < TOL


def test_six_dof_needs_four_stages() -> None:
    """A three-stage block: the chain builds (stages top, pum, tm) and runs;
    the 6-DOF quad (the aLIGO quad's geometry) raises ModelError naming
    Suspension.Stage; a budget without a SuspensionThermal term is refused."""
    ifo = load_ifo("aLIGO")
    del ifo.Suspension.Stage[3]
    model = gg.quad_from_ifo(ifo, six_dof=False)
    assert model.stage_names == ["top", "pum", "tm"]
    assert np.all(model.thermal_noise(F)["total"] > 0)
    with pytest.raises(gwsus.ModelError, match=r"Suspension\.Stage: 3 stages"):
        gg.quad_from_ifo(ifo)
    b = gwinc.load_budget("aLIGO", freq=F)
    del b._noise_objs["SuspensionThermal"]
    with pytest.raises(gwsus.ModelError, match="no SuspensionThermal term"):
        gg.use_gwsus_suspension(b)
