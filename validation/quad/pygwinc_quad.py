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
