"""The aLIGO noise budget (pygwinc 0.6.2) with gwsus's suspension thermal
noise in place of pygwinc's, and a plot of both (issue 13 item 6).

    pip install 'gwsus[gwinc]' matplotlib     # gwinc==0.6.2
    python examples/python/aligo_budget.py [OUTPUT_DIR]

prints the two suspension terms and totals at a few frequencies and the
largest deviations (docs/python.md, "pygwinc"), and writes
OUTPUT_DIR/aligo_budget.png (a temporary directory without the argument;
no plot without matplotlib).
"""

from __future__ import annotations

import os
import sys
import tempfile
from typing import Any, Dict, Optional

import numpy as np

import gwinc  # type: ignore[import-untyped]
import gwsus.gwinc


def main(outdir: Optional[str] = None) -> Dict[str, Any]:
    freq = np.logspace(np.log10(5.0), np.log10(3000.0), 3000)
    theirs = gwinc.load_budget("aLIGO", freq=freq).run()
    budget = gwsus.gwinc.use_gwsus_suspension(gwinc.load_budget("aLIGO", freq=freq))
    ours = budget.run()

    st_o = ours["SuspensionThermal"].psd
    st_t = theirs["SuspensionThermal"].psd
    print("aLIGO strain ASD, 1/sqrt(Hz): suspension thermal (gwsus, pygwinc), total (gwsus, pygwinc)")
    for fx in (10.0, 20.0, 50.0, 100.0):
        i = int(np.argmin(np.abs(freq - fx)))
        print(
            f"{freq[i]:8.2f} Hz  {np.sqrt(st_o[i]):.4e} {np.sqrt(st_t[i]):.4e}"
            f"   {np.sqrt(ours.psd[i]):.4e} {np.sqrt(theirs.psd[i]):.4e}"
        )
    d_total = np.abs(ours.psd / theirs.psd - 1.0)
    k = int(np.argmax(d_total))
    print(f"total strain PSD: largest deviation {d_total[k]:.2e} at {freq[k]:.1f} Hz")
    # the suspension term on its own, 10-100 Hz (no violin or bounce mode)
    band = (freq >= 10.0) & (freq <= 100.0)
    d_st = np.abs(st_o[band] / st_t[band] - 1.0)
    print(f"suspension thermal PSD, 10-100 Hz: largest deviation {d_st.max():.2e}")

    out: Dict[str, Any] = {
        "total_max_dev": float(d_total[k]),
        "suspension_max_dev_10_100": float(d_st.max()),
        "suspension_asd_20hz": float(np.sqrt(st_o[int(np.argmin(np.abs(freq - 20.0)))])),
        "plot": None,
    }
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed: no plot")
        return out
    outdir = outdir or tempfile.mkdtemp(prefix="gwsus-aligo-")
    fig, ax = plt.subplots(figsize=(7, 5))
    for name, trace in theirs.items():
        if name != "SuspensionThermal":
            ax.loglog(freq, trace.asd, lw=1, alpha=0.6, label=trace.style.get("label", name))
    ax.loglog(freq, np.sqrt(st_t), "k--", lw=1.5, label="Suspension thermal (pygwinc)")
    ax.loglog(freq, np.sqrt(st_o), color="#0d75f8", lw=1, label="Suspension thermal (gwsus)")
    ax.loglog(freq, ours.asd, "k", lw=2, label="Total (gwsus suspension)")
    ax.set_xlim(5, 3000)
    ax.set_ylim(1e-25, 1e-20)
    ax.set_xlabel("Frequency [Hz]")
    ax.set_ylabel("Strain [1/sqrt(Hz)]")
    ax.set_title("aLIGO (pygwinc 0.6.2) with gwsus suspension thermal noise")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    path = os.path.join(outdir, "aligo_budget.png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"plot: {path}")
    out["plot"] = path
    return out


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
