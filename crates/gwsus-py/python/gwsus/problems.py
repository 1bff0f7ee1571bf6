"""Result types of the element problems (``gwsus.ElementProblem``) and the
material table (:func:`materials`). All values SI."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional

import numpy as np
import numpy.typing as npt

from . import _gwsus

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class ElementMode:
    """One mode of an element problem, as a row of ``gwsus modes FILE
    --json`` (the CLI's keys), plus its multiplicity."""

    index: int
    """Index from 1, in order of frequency."""
    frequency_hz: float
    """Natural frequency, Hz."""
    motion: str
    """``bending``, ``axial`` or ``torsion``."""
    direction: str
    """Plane of bending in the global frame, ``x`` or ``y`` (``z`` for axial and torsion)."""
    dilution: float
    """Dilution factor E_el / (E_el + E_tens) (thesis eq. 3.6)."""
    loss_angle: float
    """Loss angle at the mode frequency (energy-weighted material losses)."""
    q: Optional[float]
    """Quality factor 1 / loss angle (None without loss)."""
    end_amplitude_sq_per_kg: List[float]
    """psi_n^2 of thesis eq. 3.9 at [top, bottom], 1/kg (rad^2/(kg m^2) for torsion)."""
    multiplicity: int = 1
    """Number of coincident modes at this frequency."""


@dataclass(frozen=True)
class ElementNoise:
    """Thermal displacement noise at an end of an element problem
    (``gwsus violin-noise FILE --json``), one-sided PSDs in m^2/Hz."""

    frequency_hz: FloatArray
    exact_m2_per_hz: FloatArray
    """Fluctuation-dissipation on the end compliance (all losses)."""
    modal_m2_per_hz: FloatArray
    """The modal sum of thesis eq. 3.9."""
    temperature_k: float

    @property
    def exact_asd(self) -> FloatArray:
        """The exact ASD, m/sqrt(Hz)."""
        return np.sqrt(self.exact_m2_per_hz)

    @property
    def modal_asd(self) -> FloatArray:
        """The eq. 3.9 ASD, m/sqrt(Hz)."""
        return np.sqrt(self.modal_m2_per_hz)


@dataclass(frozen=True)
class Material:
    """A material of the database (thesis Tables 2.1-2.3 plus standard
    values) at one temperature; the fields are ``gwsus materials --json``'s
    keys, plus three derived properties."""

    name: str
    description: str
    temperature_k: float
    density_kg_m3: float
    youngs_modulus_pa: float
    poisson_ratio: float
    breaking_strength_pa: float
    loss_bulk: float
    """Bulk (structural) loss angle."""
    surface_model: str
    """``none``, ``depth`` (thesis eqs. 2.5-2.7) or ``niobium``."""
    dissipation_depth_m: Optional[float]
    thermal_expansion_per_k: float
    thermal_conductivity_w_per_m_k: float
    specific_heat_j_per_kg_k: float
    dlne_dt_per_k: float
    """d ln E / dT, 1/K."""
    working_stress_fraction: float
    """Working stress as a fraction of the breaking strength (thesis sec. 2.3.1)."""
    shear_modulus_pa: float
    """E / (2 (1 + nu))."""
    working_stress_pa: float
    thermal_diffusivity_m2_s: float
    sources: Dict[str, str] = field(default_factory=dict, repr=False)
    """Where each value comes from."""


def materials(temperature: Optional[float] = None) -> Dict[str, Material]:
    """The material table: name -> :class:`Material` (each material's
    default entry, as ``gwsus materials``; with ``temperature`` in K, the
    entries tabulated at it)."""
    return {k: Material(**v) for k, v in _gwsus.material_table(temperature).items()}
