"""gwsus: gravitational-wave detector test-mass suspensions, from Python.

Models come from a TOML model file (``Assembly.from_toml``) or from the
builder (``Assembly.builder``); analyses return numpy arrays and plain
dataclasses. All values are SI (kg, m, K, Hz, N/m, rad). See docs/python.md.
"""

from ._gwsus import (
    Assembly,
    AssemblyBuilder,
    Blade,
    Body,
    Box,
    Chain1d,
    ChainResponse,
    Cylinder,
    Element,
    End,
    FeedbackLoop,
    FotonError,
    InternalError,
    MaterialSpec,
    ModelError,
    ModelParseError,
    NoiseSource,
    Readout,
    Section,
    Spring,
    SpringLoss,
    StageDesc,
    Sweep,
    Zpk,
    __version__,
    foton_parse,
    margins,
    with_materials,
    with_thermoelastic,
)
from . import filters
from .studies import sweep
from ._types import Mode, NoiseSpectrum, StateSpace

# element problems, loss, cryo, materials, electrostatics, Monte Carlo and
# optimisation (issue 13 item 2)
from ._gwsus import Comb, ElectrodeLayout, ElementProblem, MonteCarlo, Optimize, Rings, TestMass
from ._gwsus import Actuator, Capacitance, LrcSensor, cryo, esd, field, loss
from .problems import ElementMode, ElementNoise, Material, materials
from .tolerance import MonteCarloResult, OptimizeResult, montecarlo, optimize

__all__ = [
    "Assembly",
    "AssemblyBuilder",
    "Blade",
    "Body",
    "Box",
    "Chain1d",
    "ChainResponse",
    "Cylinder",
    "Element",
    "End",
    "FeedbackLoop",
    "FotonError",
    "InternalError",
    "Material",
    "Mode",
    "ModelError",
    "ModelParseError",
    "NoiseSource",
    "NoiseSpectrum",
    "Readout",
    "Section",
    "Spring",
    "SpringLoss",
    "StageDesc",
    "Sweep",
    "StateSpace",
    "Zpk",
    "__version__",
    "filters",
    "foton_parse",
    "margins",
    "materials",
    "sweep",
    "ElementProblem",
    "ElementMode",
    "ElementNoise",
    "MaterialSpec",
    "MonteCarlo",
    "MonteCarloResult",
    "Optimize",
    "OptimizeResult",
    "cryo",
    "esd",
    "field",
    "loss",
    "montecarlo",
    "optimize",
    "Comb",
    "Rings",
    "TestMass",
    "ElectrodeLayout",
    "Actuator",
    "Capacitance",
    "LrcSensor",
    "with_materials",
    "with_thermoelastic",
]
