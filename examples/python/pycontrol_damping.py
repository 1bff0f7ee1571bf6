"""Velocity damping of the AIGO pendulum mode, designed with python-control
on gwsus's exact plant (examples/assembly/aigo.toml: 4.2 kg on four niobium
ribbons; x along the laser beam).

The plant is the exact response of the model, force along x on the test
mass to its displacement along x (`Assembly.to_frd`: violin modes
included), as a python-control FrequencyResponseData; the controller is a
velocity feedback `H(s) = g s / (1 + s/w_c)^2` with g = m w0 / Q_target
(for a closed-loop Q of about 10) and a 10 Hz double roll-off. At the
pendulum frequency w0 the loop gain is enormous (the open-loop Q is 5e7), so
the closed-loop compliance there is 1 / |H(i w0)|: the damper's
admittance.

Needs python-control: pip install control. Run from the repository root:
python examples/python/pycontrol_damping.py
"""

from __future__ import annotations

import math
from typing import Any, Dict

import control
import numpy as np

import gwsus

M = 4.2  # kg, the test mass
Q_TARGET = 10.0


def main() -> Dict[str, Any]:
    asm = gwsus.Assembly.from_toml("examples/assembly/aigo.toml")
    pend = next(m for m in asm.modes(10.0) if m.dof == "L")
    f0 = pend.frequency_hz
    w0 = 2 * math.pi * f0
    g = M * w0 / Q_TARGET  # N s/m
    wc = 2 * math.pi * 10.0
    s = control.tf("s")
    h = g * s / (1 + s / wc) ** 2

    # a log grid, dense (0.05 %) across the mode so that the unity-gain
    # crossings 5 % either side of it are resolved, and the mode itself
    f = np.unique(
        np.concatenate([np.logspace(-1, 2, 400), np.linspace(0.8 * f0, 1.2 * f0, 801), [f0]])
    )
    plant = asm.to_frd(f, inputs=["tm.L"], outputs=["tm.L"])
    loop = plant * h
    closed = control.feedback(plant, h)  # x/F with the damper on

    k0 = int(np.searchsorted(f, f0))
    open_at_f0 = abs(plant.frdata[0, 0, k0])
    closed_at_f0 = abs(closed.frdata[0, 0, k0])
    damper = 1.0 / abs(complex(h(1j * w0)))
    # python-control finds the unity-gain crossings on the grid; the phase
    # margin at each is then the exact plant's (Assembly.transfer at the
    # crossing) times the controller: 180 deg minus |arg L|
    # (gain margins, phase margins, stability margins, phase crossovers,
    # gain crossovers, ...): the gain crossovers, rad/s
    crossings = control.stability_margins(loop, returnall=True)[4]
    wx = np.asarray(crossings, dtype=float)
    lx = asm.transfer("tm.L", "tm.L", wx / (2 * math.pi)) * np.array(
        [complex(h(1j * w)) for w in wx]
    )
    pms = 180.0 - np.degrees(np.abs(np.angle(lx)))
    k = int(np.argmin(pms))
    return {
        "pendulum_hz": f0,
        "open_loop_q": float(pend.q or float("nan")),
        "gain_n_s_per_m": g,
        "open_compliance_at_f0_m_per_n": open_at_f0,
        "closed_compliance_at_f0_m_per_n": closed_at_f0,
        "damper_admittance_at_f0_m_per_n": damper,
        "phase_margin_deg": float(pms[k]),
        "unity_gain_hz": float(wx[k]) / (2 * math.pi),
        "crossings": len(wx),
    }


if __name__ == "__main__":
    r = main()
    print(f"pendulum mode {r['pendulum_hz']:.4f} Hz, open-loop Q {r['open_loop_q']:.3e}")
    print(f"velocity gain {r['gain_n_s_per_m']:.3f} N s/m (closed-loop Q about {Q_TARGET:g})")
    print(
        "compliance at the mode: open {:.3e} m/N, closed {:.4e} m/N "
        "(1/|H(i w0)| = {:.4e} m/N)".format(
            r["open_compliance_at_f0_m_per_n"],
            r["closed_compliance_at_f0_m_per_n"],
            r["damper_admittance_at_f0_m_per_n"],
        )
    )
    print(f"phase margin {r['phase_margin_deg']:.1f} deg at {r['unity_gain_hz']:.3f} Hz")
