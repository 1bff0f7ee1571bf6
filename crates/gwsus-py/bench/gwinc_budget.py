"""The pygwinc-budget benchmark of issue 13 (docs/performance.md, "pygwinc
budget with gwsus suspension noise"): on pygwinc 0.6.2's aLIGO ifo, 3000
log-spaced points from 5 Hz to 3 kHz,

- `term`: the suspension thermal term alone, pygwinc's own
  (`gwinc.noise.suspensionthermal.SuspensionThermal`: `precomp_suspension`
  = `suspQuad`, and its seven stage terms) against gwsus's
  (`gwsus.gwinc.SuspensionThermal`: `quad_from_ifo` from the ifo, the 1-D
  chain's TFs and noise), each with a fresh precomp cache (nothing reused
  between runs);
- `budget`: the whole aLIGO budget (`calc_trace()` with a fresh cache:
  every term recomputed) with pygwinc's term and with gwsus's. pygwinc's
  quantum noise still calls `precomp_suspension` for the test-mass
  susceptibility, so the gwsus budget runs both suspension models.

The two sides alternate run by run; prints medians (and the fastest run),
ms, and the load average. Build the extension in release first (`maturin
develop --release` in crates/gwsus-py, or `maturin build --release` and
put the wheel's contents on PYTHONPATH), then from the repository root:

    python crates/gwsus-py/bench/gwinc_budget.py [REPEATS]
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from typing import Any, Callable, Dict, List

import numpy as np

import gwinc  # type: ignore[import-untyped]
from gwinc.noise.suspensionthermal import SuspensionThermal as PygwincST  # type: ignore[import-untyped]

import gwsus
import gwsus.gwinc


def timed(fn: Callable[[], Any]) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main() -> None:
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 41
    freq = np.logspace(np.log10(5.0), np.log10(3000.0), 3000)
    ifo = gwinc.load_budget("aLIGO").ifo
    theirs_term = PygwincST(freq=freq, ifo=ifo)
    ours_term = gwsus.gwinc.SuspensionThermal(freq=freq, ifo=ifo)
    theirs_budget = gwinc.load_budget("aLIGO", freq=freq)
    ours_budget = gwsus.gwinc.use_gwsus_suspension(gwinc.load_budget("aLIGO", freq=freq))
    jobs: Dict[str, Callable[[], Any]] = {
        "term pygwinc": lambda: theirs_term.calc_trace(),
        "term gwsus": lambda: ours_term.calc_trace(),
        "budget pygwinc": lambda: theirs_budget.calc_trace(),
        "budget gwsus": lambda: ours_budget.calc_trace(),
    }
    # the same numbers (the tests check 0.1 %): a guard that the jobs are
    # the ones meant
    a = theirs_term.calc_trace().psd
    b = ours_term.calc_trace().psd
    assert np.nanmax(np.abs(b[(freq > 10) & (freq < 100)] / a[(freq > 10) & (freq < 100)] - 1)) < 1e-3
    for fn in jobs.values():  # warm-up
        fn()
    times: Dict[str, List[float]] = {k: [] for k in jobs}
    load0 = os.getloadavg()
    for _ in range(repeats):
        for k, fn in jobs.items():
            times[k].append(timed(fn))
    load1 = os.getloadavg()
    print(f"gwsus {gwsus.__version__} from {gwsus.__file__}; gwinc {gwinc.__version__}")
    print(f"3000 points, {repeats} alternated runs; load average "
          f"{load0[0]:.2f} before, {load1[0]:.2f} after")
    for k, t in times.items():
        print(f"{k:<16} median {statistics.median(t) * 1e3:7.2f} ms   fastest {min(t) * 1e3:7.2f} ms")


if __name__ == "__main__":
    main()
