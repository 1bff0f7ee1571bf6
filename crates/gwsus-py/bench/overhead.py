"""Python overhead against the Rust benchmark (issue 13, docs/performance.md):
the AIGO model's 10^4-point suspension thermal noise (total) from Python,
the same job as the divan bench `aigo_noise_1e4_total`
(crates/gwsus/benches/assembly.rs: 10^4 log-spaced points, 1 Hz to 5 kHz).

Build the package in release first (`maturin develop --release` in
crates/gwsus-py, or `pip install ./crates/gwsus-py`), then from the
repository root:

    python crates/gwsus-py/bench/overhead.py [REPEATS]

prints the median wall time, ms. Compare with
`cargo bench -p gwsus --bench assembly -- aigo_noise_1e4_total`.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

import gwsus


def main() -> None:
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 21
    asm = gwsus.Assembly.from_toml("examples/assembly/aigo.toml")
    f = np.exp(np.linspace(np.log(1.0), np.log(5000.0), 10_000))
    asm.thermal_noise(f)  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        asm.thermal_noise(f)
        times.append(time.perf_counter() - t0)
    print(f"aigo_noise_1e4_total from Python: median {statistics.median(times) * 1e3:.2f} ms "
          f"over {repeats} runs (min {min(times) * 1e3:.2f} ms)")


if __name__ == "__main__":
    main()
