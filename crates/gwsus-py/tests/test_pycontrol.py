"""The python-control bridge (issue 13 item 4): ``StateSpace.to_control()``,
``Zpk.to_control()`` and ``Assembly.to_frd()``, checked against direct
evaluation of the exported matrices, closed forms of the AIGO pendulum, and
gwsus's own exact response."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

import gwsus
from conftest import optional

AIGO = "examples/assembly/aigo.toml"
M_TM = 4.2  # kg, the AIGO test mass


def direct(a: Any, b: Any, c: Any, d: Any, s: complex) -> Any:
    """C (sI - A)^-1 B + D, by a dense solve (the independent side)."""
    n = a.shape[0]
    return c @ np.linalg.solve(s * np.eye(n) - a, b) + d


def test_statespace_to_control_is_the_same_system_with_its_port_names() -> None:
    control = optional("control")
    ss = gwsus.Assembly.from_toml(AIGO).statespace()
    sys = ss.to_control()
    assert isinstance(sys, control.StateSpace)
    # python-control reserves '.' for subsystem signals: tm.L is tm_L
    assert list(sys.input_labels) == [n.replace(".", "_") for n in ss.inputs]
    assert list(sys.output_labels) == [n.replace(".", "_") for n in ss.outputs]
    assert list(sys.state_labels) == [n.replace(".", "_") for n in ss.states]
    f = np.logspace(-2, 2, 120)
    for k, fk in enumerate(f):
        s = 2j * math.pi * fk
        want = direct(ss.a, ss.b, ss.c, ss.d, s)
        got = np.asarray(sys(s))
        scale = np.abs(want).max()
        # 1e-9 of the largest entry: the balancing is exact (powers of 2),
        # the two solves round differently at the 1e-13 level
        assert np.abs(got - want).max() <= 1e-9 * scale, f"{fk} Hz"
    # closed forms of a 4.2 kg pendulum on 0.3 m ribbons (0.91 Hz):
    # ground -> test mass is 1 at DC, force -> displacement is -1/(m w^2)
    # well above the body modes
    i_g, i_f = ss.inputs.index("ground.L"), ss.inputs.index("tm.L")
    o = ss.outputs.index("tm.L")
    h0 = complex(np.asarray(sys(2j * math.pi * 1e-3))[o, i_g])
    assert abs(h0 - 1.0) < 1e-5, h0  # (1 mHz / 0.91 Hz)^2 = 1.2e-6
    w = 2 * math.pi * 100.0
    h = complex(np.asarray(sys(1j * w))[o, i_f])
    assert abs(h / (-1.0 / (M_TM * w * w)) - 1.0) < 1e-3, h  # (0.91/100)^2 ~ 1e-4


def test_unbalanced_export_is_the_matrices_themselves() -> None:
    optional("control")
    ss = gwsus.Assembly.from_toml(AIGO).statespace()
    sys = ss.to_control(balanced=False)
    assert np.array_equal(np.asarray(sys.A), ss.a)
    assert np.array_equal(np.asarray(sys.B), ss.b)
    assert np.array_equal(np.asarray(sys.C), ss.c)
    assert np.array_equal(np.asarray(sys.D), ss.d)


def test_balancing_is_a_power_of_two_similarity() -> None:
    optional("scipy")
    from gwsus.pycontrol import balance

    ss = gwsus.Assembly.from_toml(AIGO).statespace()
    ab, bb, cb, t = balance(ss.a, ss.b, ss.c)
    assert np.all(np.log2(t) == np.round(np.log2(t)))
    assert np.array_equal(ab, ss.a * t[None, :] / t[:, None])
    assert np.array_equal(bb, ss.b / t[:, None])
    assert np.array_equal(cb, ss.c * t[None, :])


def test_zpk_to_control_is_the_same_transfer_function() -> None:
    control = optional("control")
    z = gwsus.foton_parse('zpk([1],[10;10],10,"n")')
    tf = z.to_control()
    assert isinstance(tf, control.TransferFunction)
    f = np.array([0.1, 1.0, 10.0, 100.0])
    got = np.array([complex(tf(2j * math.pi * fk)) for fk in f])
    want = z.eval(f)
    assert np.allclose(got, want, rtol=1e-12, atol=0.0)
    # closed form of plane "n": 10 (1 + i f/1 Hz)/(1 + i f/10 Hz)^2 (DC
    # gain 10), at 10 Hz: 10 (1 + 10i)/(1 + i)^2 = 50 - 5i
    assert abs(got[2] - 10 * (1 + 10j) / (1 + 1j) ** 2) < 1e-12 * abs(got[2])


def test_to_frd_is_the_exact_response_violin_modes_included() -> None:
    control = optional("control")
    asm = gwsus.Assembly.from_toml(AIGO)
    # the first x-bending violin mode the test mass sees (of the four
    # ribbons' modes at one frequency, three are combinations the body does
    # not see: no readout effective mass, a zero of its response)
    violin = next(
        m
        for m in asm.modes(1000.0)
        if m.motion == "bending" and m.direction == "x" and m.readout_effective_mass_kg
    )
    fv = violin.frequency_hz
    f = np.array([10.0, 0.5 * fv, fv, 2.0 * fv])
    frd = asm.to_frd(f, inputs=["tm.L", "ground.L"], outputs=["readout", "tm.L"])
    assert isinstance(frd, control.FrequencyResponseData)
    assert list(frd.input_labels) == ["tm_L", "ground_L"]
    assert list(frd.output_labels) == ["readout", "tm_L"]
    assert np.allclose(frd.omega, 2 * math.pi * f, rtol=1e-15, atol=0.0)
    for o, probe in enumerate(["readout", "tm.L"]):
        for i, drive in enumerate(["tm.L", "ground.L"]):
            want = asm.transfer(drive, probe, f)
            # one factorisation per frequency serves both drives
            # (transfer_many): the same numbers to rounding, 1e-16 off
            # resonance, 6e-14 on the violin mode (the system's condition
            # number there is ~Q): 1e-12
            assert np.allclose(frd.frdata[o, i, :], want, rtol=1e-12, atol=0.0), (drive, probe)
    # the lumped (massless-wire) model has no mode at the first violin
    # frequency: the exact response there is resonantly larger
    ss = asm.statespace()
    lumped = ss.to_control()
    o, i = ss.outputs.index("tm.L"), ss.inputs.index("tm.L")
    h_l = complex(np.asarray(lumped(2j * math.pi * fv))[o, i])
    assert abs(frd.frdata[1, 0, 2]) > 10 * abs(h_l)
    # away from it (10 Hz) the two agree to the wire-mass correction
    h10 = complex(np.asarray(lumped(2j * math.pi * 10.0))[o, i])
    assert abs(frd.frdata[1, 0, 0] / h10 - 1.0) < 1e-2


def test_to_frd_defaults_to_the_state_space_ports_and_reports_bad_ports() -> None:
    optional("control")
    asm = gwsus.Assembly.from_toml(AIGO)
    ss = asm.statespace()
    frd = asm.to_frd([10.0])
    assert list(frd.input_labels) == [n.replace(".", "_") for n in ss.inputs]
    assert list(frd.output_labels) == [n.replace(".", "_") for n in ss.outputs]
    try:
        asm.to_frd([10.0], inputs=["tm.Q"], outputs=["readout"])
    except gwsus.ModelError as e:
        assert "tm.Q" in str(e)
    else:
        raise AssertionError("a bad drive must raise gwsus.ModelError")
