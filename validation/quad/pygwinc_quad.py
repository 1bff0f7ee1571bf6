#!/usr/bin/env python3
"""Reference for the gwsus 1-D quad chain: pygwinc 0.6.2 on its aLIGO ifo.

Runs pygwinc's suspension model (gwinc.suspension.suspQuad via
precomp_suspension, and gwinc.noise.suspensionthermal.suspension_thermal)
on 3000 log-spaced points from 5 Hz to 3 kHz and writes pygwinc_quad.json
next to this script:

- freq_hz
- h_tf_re/im: test-mass force along the beam -> test-mass displacement
  along the beam, all losses on (pygwinc `tst_suscept`), m/N
- v_tf_fibre_re/im: vertical force on the test mass -> its vertical
  displacement with only the fibre joint's loss on (pygwinc vForce[6]), m/N
- noise_total: suspension thermal noise of ONE suspension, m^2/Hz
  (suspension_thermal; the aLIGO budget multiplies this by 4 test masses)
- noise_h, noise_v: its horizontal part and its vertical part (already
  multiplied by theta^2), m^2/Hz
- noise_total_dil_nan, noise_h_dil_nan, noise_v_dil_nan: the same three
  with ifo.yaml's Stage[1..3].Dilution (106, 80, 87) set to nan, so that
  pygwinc computes the steel wires' dilution itself, length / d_bend
  (suspQuad: "if not, calculate"), the physics of a 6-DOF model that has
  no dilution input
- theta: the vertical-horizontal coupling angle pygwinc used (rad)
- timing: median wall time of the job (suspension TFs + thermal noise)

Rerun (standard venv + pip; the wheel is on PyPI):

    python3 -m venv /tmp/pgvenv
    /tmp/pgvenv/bin/pip install gwinc==0.6.2
    /tmp/pgvenv/bin/python validation/quad/pygwinc_quad.py
"""
import json
import os
import statistics
import time

import numpy as np
import gwinc
from gwinc.suspension import precomp_suspension
from gwinc.noise.suspensionthermal import suspension_thermal, susptherm_stage


def job(freq, ifo):
    sustf = precomp_suspension(freq, ifo)
    noise = suspension_thermal(freq, ifo.Suspension, sustf)
    return sustf, noise


def main():
    freq = np.logspace(np.log10(5.0), np.log10(3000.0), 3000)
    ifo = gwinc.Struct.from_file(
        os.path.join(os.path.dirname(gwinc.__file__), "ifo", "aLIGO", "ifo.yaml")
    )
    sustf, noise = job(freq, ifo)
    sus = ifo.Suspension
    noise_h = sum(susptherm_stage(freq, sus, sustf, n, "horiz") for n in range(4))
    noise_v = sum(susptherm_stage(freq, sus, sustf, n, "vert") for n in range(4))

    # the steel stages with pygwinc's computed dilution, length / d_bend
    ifo_nan = gwinc.Struct.from_file(
        os.path.join(os.path.dirname(gwinc.__file__), "ifo", "aLIGO", "ifo.yaml")
    )
    for n in range(1, 4):
        ifo_nan.Suspension.Stage[n].Dilution = float("nan")
    sustf_nan, noise_nan = job(freq, ifo_nan)
    sus_nan = ifo_nan.Suspension
    noise_h_nan = sum(susptherm_stage(freq, sus_nan, sustf_nan, n, "horiz") for n in range(4))
    noise_v_nan = sum(susptherm_stage(freq, sus_nan, sustf_nan, n, "vert") for n in range(4))

    # timing: the whole job (TFs + noise), median of repeated runs
    times = []
    for _ in range(60):
        t0 = time.perf_counter()
        job(freq, ifo)
        times.append(time.perf_counter() - t0)
    med = statistics.median(times)

    def g(a):
        return [float("%.9e" % x) for x in np.asarray(a).ravel()]

    out = {
        "source": "pygwinc %s, gwinc/ifo/aLIGO/ifo.yaml, Suspension (Quad, tapered fibres)"
        % gwinc.__version__,
        "freq_hz": g(freq),
        "theta": float(sustf.VHCoupling.theta),
        "h_tf_re": g(np.real(sustf.tst_suscept)),
        "h_tf_im": g(np.imag(sustf.tst_suscept)),
        "v_tf_fibre_re": g(np.real(sustf.vForce[6])),
        "v_tf_fibre_im": g(np.imag(sustf.vForce[6])),
        "noise_total": g(noise),
        "noise_h": g(noise_h),
        "noise_v": g(noise_v),
        "noise_total_dil_nan": g(noise_nan),
        "noise_h_dil_nan": g(noise_h_nan),
        "noise_v_dil_nan": g(noise_v_nan),
        "timing": {
            "what": "precomp_suspension + suspension_thermal, 3000 points",
            "median_ms": med * 1e3,
            "min_ms": min(times) * 1e3,
            "runs": len(times),
        },
    }
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "pygwinc_quad.json")
    with open(path, "w") as fh:
        json.dump(out, fh, separators=(",", ":"))
        fh.write("\n")
    print("wrote %s; pygwinc job median %.2f ms (min %.2f ms, %d runs)"
          % (path, med * 1e3, min(times) * 1e3, len(times)))


if __name__ == "__main__":
    main()
