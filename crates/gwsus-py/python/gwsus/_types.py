"""Plain result types of gwsus analyses (dataclasses holding numpy arrays)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Mode:
    """One mode of an assembly, as a row of ``gwsus modes --json``.

    ``shape`` is the mass-normalised shape on the body coordinates
    (``Assembly.dof_names``); the other fields are the CLI's JSON keys.
    """

    index: int
    """Index from 1, in order of frequency."""
    frequency_hz: float
    """Natural frequency, Hz."""
    motion: str
    """``body``, or a member's own mode: ``bending``, ``axial`` or ``torsion``."""
    direction: str
    """``x``, ``y``, ``z``, ``rx``, ``ry`` or ``rz``."""
    body: str
    """Dominant body."""
    element: Optional[str]
    """The member whose own mode this is (None for body modes)."""
    dof: str
    """Dominant body coordinate: L, T, V, R, P or Y."""
    group: Optional[int]
    """Near-degenerate group number, or None."""
    energy_fraction: float
    """Kinetic-energy share of the dominant coordinate or member motion."""
    loss_angle: Optional[float]
    """Loss angle of the mode (every loss in the model, dilution included)."""
    q: Optional[float]
    """Quality factor, 1 / loss angle."""
    dilution: Optional[float]
    """Dilution factor (thesis eq. 3.6)."""
    readout_effective_mass_kg: Optional[float]
    """Effective mass at the readout, kg (None if the readout does not see it)."""
    shape: FloatArray = field(repr=False, compare=False)
    """Mass-normalised shape on the body coordinates."""


@dataclass(frozen=True)
class NoiseSpectrum:
    """Suspension thermal noise at the readout (``gwsus noise --json``).

    ASDs in m/sqrt(Hz); the dicts map a trace name to its ASD, in the
    CLI's order.
    """

    frequency_hz: FloatArray
    total: FloatArray
    by_element: Dict[str, FloatArray] = field(repr=False)
    """Per element (mirrored copies by their names NAME-1, ...) and spring."""
    by_mechanism: Dict[str, FloatArray] = field(repr=False)
    """Per loss mechanism: bulk, surface, thermoelastic."""
    by_motion: Dict[str, FloatArray] = field(repr=False)
    """Per motion: bending, axial, torsion (and spring, with springs)."""


@dataclass(frozen=True)
class StateSpace:
    """The lumped state-space model x' = A x + B u, y = C x + D u
    (``gwsus statespace --json``)."""

    a: FloatArray
    b: FloatArray
    c: FloatArray
    d: FloatArray
    states: List[str]
    inputs: List[str]
    outputs: List[str]

    def to_control(self, balanced: bool = True) -> Any:
        """This model as a ``control.StateSpace`` (python-control), with the
        port names; balanced by a diagonal similarity of powers of 2 unless
        ``balanced=False`` (see ``gwsus.pycontrol``)."""
        from .pycontrol import statespace_to_control

        return statespace_to_control(self, balanced=balanced)
