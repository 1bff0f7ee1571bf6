"""AIGO test mass (examples/assembly/aigo.toml): its modes below 1 kHz and
its suspension thermal noise, the same numbers as

    gwsus modes examples/assembly/aigo.toml --fmax 1000
    gwsus noise examples/assembly/aigo.toml --freq 10,100,1000

Run from the repository root: python examples/python/aigo_modes_noise.py
"""

from __future__ import annotations

import gwsus
import numpy as np


def main() -> None:
    asm = gwsus.Assembly.from_toml("examples/assembly/aigo.toml")
    print(f"{asm.name}: {asm.n_dof} body coordinates")
    print(f"{'#':>3} {'freq_Hz':>12}  {'motion':<8} {'dof':<3} {'Q':>11}")
    for m in asm.modes(1000.0):
        q = f"{m.q:.4e}" if m.q is not None else "-"
        print(f"{m.index:>3} {m.frequency_hz:>12.5f}  {m.motion:<8} {m.dof:<3} {q:>11}")

    f = np.array([10.0, 100.0, 1000.0])
    s = asm.thermal_noise(f, breakdown=True)
    print("\nthermal noise at the readout, m/sqrt(Hz)")
    print(f"{'freq_Hz':>8} {'total':>11} " + " ".join(f"{k:>13}" for k in s.by_mechanism))
    for i, fi in enumerate(s.frequency_hz):
        terms = " ".join(f"{v[i]:>13.4e}" for v in s.by_mechanism.values())
        print(f"{fi:>8g} {s.total[i]:>11.4e} {terms}")

    # the same model from the builder, in SI floats
    built = (
        gwsus.Assembly.builder("AIGO test mass on four niobium ribbons", temperature=300.0)
        .body(gwsus.Body("tm", mass=4.2, shape=gwsus.Cylinder(0.15, 0.06, axis="x"), material="sapphire"))
        .element(
            gwsus.Element(
                "ribbon",
                top=gwsus.End.ground((0.005, 0.075, 0.3)),
                bottom=gwsus.End.body("tm", (0.005, 0.075, 0.0)),
                sections=[gwsus.Section.ribbon(0.3, "niobium", 25e-6, 3e-3, thin_along="x")],
                mirror="xy",
            )
        )
        .readout(gwsus.Readout("tm", spot=(-0.03, 0.0, 0.0)))
        .build()
    )
    worst = max(abs(a.frequency_hz / b.frequency_hz - 1) for a, b in zip(built.modes(1000.0), asm.modes(1000.0)))
    print(f"\nbuilder vs file: largest relative mode-frequency difference {worst:.1e}")


if __name__ == "__main__":
    main()
