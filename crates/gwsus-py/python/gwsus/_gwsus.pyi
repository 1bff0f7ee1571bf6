"""Type stubs of the native module gwsus._gwsus (crates/gwsus-py/src/lib.rs)."""

import os
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union, final, overload

import numpy as np
import numpy.typing as npt

from ._types import Mode, NoiseSpectrum, StateSpace

__version__: str

_Vec3 = Union[Tuple[float, float, float], Sequence[float]]
_FreqLike = Union[str, float, Sequence[float], npt.NDArray[np.float64]]
_SetValue = Union[str, int, float, bool]

class ModelError(ValueError):
    field: Optional[str]

class ModelParseError(ModelError): ...
class FotonError(ModelError): ...
class InternalError(RuntimeError): ...

@final
class Cylinder:
    def __new__(cls, diameter: float, thickness: float, axis: str = "x") -> Cylinder: ...

@final
class Box:
    def __new__(cls, x: float, y: float, z: float) -> Box: ...

@final
class Body:
    def __new__(
        cls,
        name: str,
        *,
        mass: Optional[float] = None,
        shape: Union[Cylinder, Box, None] = None,
        material: Optional[str] = None,
        inertia: Union[_Vec3, Sequence[Sequence[float]], None] = None,
        position: Optional[_Vec3] = None,
        points: Optional[Mapping[str, _Vec3]] = None,
    ) -> Body: ...
    @property
    def name(self) -> str: ...

@final
class End:
    @staticmethod
    def ground(at: _Vec3) -> End: ...
    @staticmethod
    def body(name: str, at: _Vec3) -> End: ...
    @staticmethod
    def point(body: str, point: str) -> End: ...

@final
class Section:
    @staticmethod
    def fibre(length: float, material: str, radius: float, *, angle: Optional[float] = None) -> Section: ...
    @staticmethod
    def ribbon(
        length: float,
        material: str,
        thickness: float,
        width: float,
        thin_along: str = "x",
        *,
        angle: Optional[float] = None,
    ) -> Section: ...
    @staticmethod
    def tube(
        length: float, material: str, outer_diameter: float, wall: float, *, angle: Optional[float] = None
    ) -> Section: ...
    @staticmethod
    def bar(length: float, material: str, x: float, y: float, *, angle: Optional[float] = None) -> Section: ...

@final
class Blade:
    def __new__(
        cls,
        stiffness: float,
        *,
        loss: Optional[float] = None,
        material: Optional[str] = None,
        thickness: Optional[float] = None,
        direction: Optional[_Vec3] = None,
        across_stiffness: Optional[float] = None,
    ) -> Blade: ...

@final
class Element:
    def __new__(
        cls,
        name: str,
        top: End,
        bottom: End,
        sections: Sequence[Section],
        *,
        temperature: Optional[float] = None,
        mirror: Union[str, Sequence[str], None] = None,
        blade: Optional[Blade] = None,
        allow_thin_sections: bool = False,
    ) -> Element: ...

@final
class SpringLoss:
    @staticmethod
    def structural(angle: float) -> SpringLoss: ...
    @staticmethod
    def viscous(angle: float, at_hz: float) -> SpringLoss: ...
    @staticmethod
    def debye(peak_angle: float, peak_hz: float) -> SpringLoss: ...
    @staticmethod
    def table(frequency_hz: Sequence[float], angle: Sequence[float]) -> SpringLoss: ...

@final
class Spring:
    def __new__(
        cls,
        name: str,
        from_: End,
        to: End,
        *,
        diagonal: Optional[Sequence[float]] = None,
        matrix: Optional[Sequence[Sequence[float]]] = None,
        preload: Optional[Sequence[float]] = None,
        loss: Union[float, SpringLoss, None] = None,
        temperature: Optional[float] = None,
    ) -> Spring: ...

@final
class Readout:
    def __new__(cls, body: str, *, spot: Optional[_Vec3] = None, beam: Optional[_Vec3] = None) -> Readout: ...

@final
class AssemblyBuilder:
    def body(self, body: Body) -> AssemblyBuilder: ...
    def element(self, element: Element) -> AssemblyBuilder: ...
    def spring(self, spring: Spring) -> AssemblyBuilder: ...
    def ground_point(self, name: str, at: _Vec3) -> AssemblyBuilder: ...
    def readout(self, readout: Readout) -> AssemblyBuilder: ...
    def build(self) -> Assembly: ...

@final
class Assembly:
    @staticmethod
    def from_toml(
        path_or_text: Union[str, "os.PathLike[str]"], set: Optional[Dict[str, _SetValue]] = None
    ) -> Assembly: ...
    @staticmethod
    def builder(
        name: str, *, temperature: float = 300.0, gravity: Optional[float] = None, elements: str = "exact"
    ) -> AssemblyBuilder: ...
    @property
    def name(self) -> str: ...
    @property
    def n_dof(self) -> int: ...
    @property
    def dof_names(self) -> List[str]: ...
    def modes(self, fmax_hz: float) -> List[Mode]: ...
    def transfer(self, drive: str, probe: str, freq_hz: _FreqLike) -> npt.NDArray[np.complex128]: ...
    @overload
    def thermal_noise(self, freq_hz: _FreqLike, breakdown: Literal[False] = False) -> npt.NDArray[np.float64]: ...
    @overload
    def thermal_noise(self, freq_hz: _FreqLike, breakdown: Literal[True]) -> NoiseSpectrum: ...
    def statespace(self) -> StateSpace: ...
    def to_frd(
        self,
        freq_hz: _FreqLike,
        inputs: Optional[Sequence[str]] = None,
        outputs: Optional[Sequence[str]] = None,
    ) -> Any: ...
    def equilibrium(self) -> Dict[str, Any]: ...

@final
class Zpk:
    def __new__(cls, zeros: Sequence[complex], poles: Sequence[complex], gain: float) -> Zpk: ...
    @staticmethod
    def from_foton(text: str) -> Zpk: ...
    @property
    def zeros(self) -> npt.NDArray[np.complex128]: ...
    @property
    def poles(self) -> npt.NDArray[np.complex128]: ...
    @property
    def gain(self) -> float: ...
    def dc_gain(self) -> float: ...
    def eval(self, freq_hz: _FreqLike) -> npt.NDArray[np.complex128]: ...
    def to_foton(self, plane: str = "n") -> str: ...
    def to_control(self) -> Any: ...
    def series(self, other: Zpk) -> Zpk: ...
    def __mul__(self, value: Zpk, /) -> Zpk: ...
    def __rmul__(self, value: Zpk, /) -> Zpk: ...

@final
class NoiseSource:
    def __new__(
        cls,
        name: str,
        asd: Union[str, Tuple[Sequence[float], Sequence[float]]],
        path: str = "plant",
        shaping: Optional[Zpk] = None,
    ) -> NoiseSource: ...

@final
class FeedbackLoop:
    def __new__(
        cls,
        name: str,
        plant: Union[Zpk, Tuple[Sequence[float], Sequence[complex]]],
        controller: Optional[Zpk] = None,
        *,
        grid_hz: Optional[Sequence[float]] = None,
        open_loop_unstable_poles: Optional[int] = None,
        origin_poles: int = 0,
        noises: Sequence[NoiseSource] = ...,
    ) -> FeedbackLoop: ...
    @property
    def name(self) -> str: ...
    @property
    def controller(self) -> Zpk: ...
    def analyse(self) -> Dict[str, Any]: ...

@final
class Sweep:
    def __new__(
        cls,
        text: str,
        vary: Sequence[Tuple[str, str]],
        metrics: Sequence[str],
        *,
        derive: Sequence[Tuple[str, str]] = ...,
        constraints: Sequence[str] = ...,
        grid: str = "product",
        fmax_hz: Optional[float] = None,
        reference: Optional[str] = None,
    ) -> Sweep: ...
    def __len__(self) -> int: ...
    @property
    def param_names(self) -> List[str]: ...
    @property
    def metric_names(self) -> List[str]: ...
    def run(self, indices: Optional[Sequence[int]] = None) -> List[Dict[str, Any]]: ...
    def shard(self, k: int, n: int) -> List[int]: ...

def margins(open_loop: Zpk) -> Dict[str, Any]: ...
def filter_gain(k: float) -> Zpk: ...
def filter_integrator(f_unity_hz: float) -> Zpk: ...
def filter_lead_lag(a: float, t_s: float) -> Zpk: ...
def filter_thesis_notch(f0_hz: float, q: float) -> Zpk: ...
def filter_notch(f0_hz: float, q: float, depth_db: float) -> Zpk: ...
def filter_resonant_gain(f0_hz: float, q: float, gain_db: float) -> Zpk: ...
def filter_resonance(f0_hz: float, q: float) -> Zpk: ...
def filter_lowpass(f_hz: float, order: int) -> Zpk: ...
def filter_zeros_term(f_hz: float, order: int) -> Zpk: ...
def filter_butterworth(order: int, f_hz: float) -> Zpk: ...
def filter_elliptic(order: int, rp_db: float, rs_db: float, f_hz: float) -> Zpk: ...
def filter_deemphasis(corner_hz: float, flat_hz: float, order: int) -> Zpk: ...
def foton_parse(text: str) -> Zpk: ...
def materials(temperature: Optional[float] = None) -> List[Dict[str, Any]]: ...
def _panic_for_test() -> None: ...

# ---------------------------------------------------------------------------
# Element problems (src/element.rs)

from .problems import ElementMode, ElementNoise

_EndLike = Union[str, Mapping[str, float]]

@final
class ElementProblem:
    def __new__(
        cls,
        name: str,
        sections: Sequence[Section],
        *,
        tension: Optional[float] = None,
        load: Optional[float] = None,
        top: Optional[_EndLike] = None,
        bottom: Optional[_EndLike] = None,
        temperature: Optional[float] = None,
        n_elements: int = 1,
        poisson: bool = False,
        allow_thin_sections: bool = False,
        nonlinear_thermoelastic: bool = False,
    ) -> ElementProblem: ...
    @staticmethod
    def from_toml(
        path_or_text: Union[str, os.PathLike[str]],
        set: Optional[Mapping[str, _SetValue]] = None,
    ) -> ElementProblem: ...
    @property
    def name(self) -> str: ...
    @property
    def n_sections(self) -> int: ...
    @property
    def length_m(self) -> float: ...
    @property
    def tension_n(self) -> float: ...
    @property
    def temperature_k(self) -> float: ...
    def modes(self, fmax_hz: float = 5000.0, motion: Optional[str] = None) -> List[ElementMode]: ...
    def thermal_noise(
        self,
        freq_hz: _FreqLike,
        end: str = "bottom",
        direction: str = "x",
        fmax_hz: Optional[float] = None,
    ) -> ElementNoise: ...

# ---------------------------------------------------------------------------
# Loss, cryo and the material table (src/loss.rs)

def loss(
    material: str,
    freq_hz: _FreqLike,
    *,
    fibre_radius: Optional[float] = None,
    ribbon_thickness: Optional[float] = None,
    ribbon_width: Optional[float] = None,
    tube_outer_radius: Optional[float] = None,
    tube_wall: Optional[float] = None,
    elements: int = 1,
    tension: Optional[float] = None,
    temperature: Optional[float] = None,
    motion: str = "bending",
) -> Dict[str, Any]: ...
def cryo(
    material: str,
    *,
    absorbed_power: float,
    mirror_temperature: float,
    bath_temperature: float,
    length: float,
    mirror_radius: float,
    mirror_thickness: float,
    elements: int,
    conductivity_temperature: Optional[float] = None,
) -> Dict[str, Any]: ...
def material_table(temperature: Optional[float] = None) -> Dict[str, Dict[str, Any]]: ...

# ---------------------------------------------------------------------------
# Electrostatics (src/electrostatic.rs)

@final
class Comb:
    def __new__(
        cls, count: int, width: float, gap: float, length: float, *, thickness: float = 0.0
    ) -> Comb: ...

@final
class Rings:
    def __new__(
        cls,
        inner_diameter: float,
        width: float,
        gap: float,
        count: int,
        *,
        quadrants: int = 1,
        thickness: float = 0.0,
    ) -> Rings: ...

@final
class TestMass:
    def __new__(
        cls,
        distance: float,
        *,
        eps_r: Optional[float] = None,
        conductor: bool = False,
        thickness: Optional[float] = None,
        width: Optional[float] = None,
    ) -> TestMass: ...

@final
class ElectrodeLayout:
    def __new__(
        cls,
        electrodes: Union[Comb, Rings],
        *,
        voltage: float,
        name: Optional[str] = None,
        substrate: Optional[Tuple[float, float]] = None,
        test_mass: Optional[TestMass] = None,
        box_size: Optional[float] = None,
        box_grounded: bool = False,
        mesh: Optional[Tuple[float, float, float]] = None,
        tolerance: Optional[float] = None,
        distances: Optional[Sequence[float]] = None,
        box_sizes: Optional[Sequence[float]] = None,
    ) -> ElectrodeLayout: ...

def field(
    path_or_text: Union[str, os.PathLike[str], ElectrodeLayout],
    set: Optional[Mapping[str, _SetValue]] = None,
) -> Dict[str, Any]: ...
@final
class Capacitance:
    @staticmethod
    def parallel_plate(
        area: float, *, offset: Optional[float] = None, stray: Optional[float] = None
    ) -> Capacitance: ...
    @staticmethod
    def gradient(x0: float, c0: float, dcdx: float) -> Capacitance: ...
    @staticmethod
    def table(gap: Sequence[float], capacitance: Sequence[float]) -> Capacitance: ...

@final
class LrcSensor:
    def __new__(
        cls,
        inductance: float,
        series_resistance: float,
        pump_amplitude: float,
        *,
        load_resistance: Optional[float] = None,
        stray_capacitance: Optional[float] = None,
        mixer_scale: float = 0.1,
        gain: float = 1.0,
        gaps: Optional[Sequence[float]] = None,
        pump_frequencies: Optional[Sequence[float]] = None,
        voltage_noise: Optional[float] = None,
    ) -> LrcSensor: ...

@final
class Actuator:
    def __new__(
        cls,
        capacitance: Capacitance,
        *,
        gap: float,
        bias: float,
        signal: float,
        name: Optional[str] = None,
        quadrant_radius: Optional[float] = None,
        quadrant_positions: Optional[Sequence[Tuple[float, float]]] = None,
        pendulum_mass: Optional[float] = None,
        pendulum_frequency: Optional[float] = None,
        actuator_mass: Optional[float] = None,
        damping_resistance: Optional[float] = None,
        damping_actuators: float = 4.0,
        pitch_inertia: Optional[float] = None,
        pitch_frequency: Optional[float] = None,
        pitch_arm: Optional[float] = None,
        pitch_budget: Optional[float] = None,
        pitch_frequencies: Optional[Sequence[float]] = None,
        sensor: Optional[LrcSensor] = None,
    ) -> Actuator: ...

def esd(
    path_or_text: Union[str, os.PathLike[str], Actuator],
    set: Optional[Mapping[str, _SetValue]] = None,
) -> Dict[str, Any]: ...

# ---------------------------------------------------------------------------
# Monte Carlo and optimisation (src/study.rs)

@final
class MonteCarlo:
    def __new__(
        cls,
        text: str,
        perturb: Sequence[Tuple[str, str]],
        metrics: Sequence[str],
        *,
        derive: Sequence[Tuple[str, str]] = ...,
        constraints: Sequence[str] = ...,
        samples: int = 100,
        seed: int = 0,
        fmax_hz: Optional[float] = None,
    ) -> MonteCarlo: ...
    def __len__(self) -> int: ...
    @property
    def param_names(self) -> List[str]: ...
    @property
    def metric_names(self) -> List[str]: ...
    def run(self, indices: Optional[Sequence[int]] = None) -> List[Dict[str, Any]]: ...
    def shard(self, k: int, n: int) -> List[int]: ...
    def statistics(self, points: Sequence[Mapping[str, Any]]) -> List[Dict[str, Any]]: ...

@final
class Optimize:
    def __new__(
        cls,
        text: str,
        vary: Sequence[Tuple[str, str]],
        *,
        minimize: Optional[str] = None,
        maximize: Optional[str] = None,
        subject_to: Sequence[str] = ...,
        derive: Sequence[Tuple[str, str]] = ...,
        fmax_hz: Optional[float] = None,
        x_tol: float = 1e-10,
        max_evals: int = 500,
    ) -> Optimize: ...
    @property
    def metric_names(self) -> List[str]: ...
    @property
    def variables(self) -> List[Tuple[str, float, float]]: ...
    def run(self) -> Dict[str, Any]: ...
# ---------------------------------------------------------------- 1-D chain and user materials
# (crates/gwsus-py/src/chain.rs)

@final
class MaterialSpec:
    def __new__(
        cls,
        name: str,
        *,
        base: Optional[str] = None,
        description: Optional[str] = None,
        temperature: Optional[float] = None,
        density: Optional[float] = None,
        youngs_modulus: Optional[float] = None,
        poisson_ratio: Optional[float] = None,
        breaking_strength: Optional[float] = None,
        loss_bulk: Optional[float] = None,
        surface_model: Optional[Literal["none", "depth", "niobium"]] = None,
        dissipation_depth: Optional[float] = None,
        thermal_expansion: Optional[float] = None,
        thermal_conductivity: Optional[float] = None,
        specific_heat: Optional[float] = None,
        dlne_dt: Optional[float] = None,
        working_stress: Optional[float] = None,
        source: Optional[Mapping[str, str]] = None,
    ) -> MaterialSpec: ...
    @property
    def name(self) -> str: ...
    @property
    def temperature(self) -> float: ...
    def to_dict(self) -> Dict[str, Any]: ...

def with_materials(builder: AssemblyBuilder, materials: Sequence[MaterialSpec]) -> AssemblyBuilder: ...
def with_thermoelastic(builder: AssemblyBuilder, kind: Literal["linear", "stress"]) -> AssemblyBuilder: ...

@final
class StageDesc:
    def __new__(
        cls,
        name: str,
        mass: float,
        length: float,
        wires: int,
        material: str,
        radius: Optional[float] = None,
        *,
        taper: Optional[Tuple[float, float]] = None,
        ribbon: Optional[Tuple[float, float]] = None,
        dilution: Optional[float] = None,
        blade: Optional[Blade] = None,
        temperature: Optional[float] = None,
        continuum: bool = False,
        wire_vertical: bool = True,
    ) -> StageDesc: ...
    @property
    def name(self) -> str: ...

@final
class ChainResponse:
    @property
    def freq_hz(self) -> npt.NDArray[np.float64]: ...
    @property
    def h_tf(self) -> npt.NDArray[np.complex128]: ...
    @property
    def v_tf(self) -> npt.NDArray[np.complex128]: ...
    @property
    def noise(self) -> npt.NDArray[np.float64]: ...
    @property
    def noise_h(self) -> npt.NDArray[np.float64]: ...
    @property
    def noise_v(self) -> npt.NDArray[np.float64]: ...

@final
class Chain1d:
    def __new__(
        cls,
        name: str,
        stages: Sequence[StageDesc],
        *,
        temperature: float = 300.0,
        gravity: Optional[float] = None,
        vh_coupling: float = 0.0,
        stress_thermoelastic: bool = True,
        materials: Optional[Sequence[MaterialSpec]] = None,
    ) -> Chain1d: ...
    @property
    def name(self) -> str: ...
    @property
    def theta(self) -> float: ...
    @property
    def stage_names(self) -> List[str]: ...
    def stages(self) -> List[Dict[str, Any]]: ...
    def response(self, freq_hz: _FreqLike) -> ChainResponse: ...
