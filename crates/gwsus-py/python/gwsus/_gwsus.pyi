"""Type stubs of the native module gwsus._gwsus (crates/gwsus-py/src/lib.rs)."""

import os
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

from ._types import Mode, NoiseSpectrum, StateSpace

__version__: str

Vec3 = Union[Tuple[float, float, float], Sequence[float]]
FreqLike = Union[str, float, Sequence[float], npt.NDArray[np.float64]]
SetValue = Union[str, int, float, bool]

class ModelError(ValueError):
    field: Optional[str]

class ModelParseError(ModelError): ...
class FotonError(ModelError): ...
class InternalError(RuntimeError): ...

class Cylinder:
    def __init__(self, diameter: float, thickness: float, axis: str = "x") -> None: ...

class Box:
    def __init__(self, x: float, y: float, z: float) -> None: ...

class Body:
    def __init__(
        self,
        name: str,
        *,
        mass: Optional[float] = None,
        shape: Union[Cylinder, Box, None] = None,
        material: Optional[str] = None,
        inertia: Union[Vec3, Sequence[Sequence[float]], None] = None,
        position: Optional[Vec3] = None,
        points: Optional[Mapping[str, Vec3]] = None,
    ) -> None: ...
    @property
    def name(self) -> str: ...

class End:
    @staticmethod
    def ground(at: Vec3) -> End: ...
    @staticmethod
    def body(name: str, at: Vec3) -> End: ...
    @staticmethod
    def point(body: str, point: str) -> End: ...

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

class Blade:
    def __init__(
        self,
        stiffness: float,
        *,
        loss: Optional[float] = None,
        material: Optional[str] = None,
        thickness: Optional[float] = None,
    ) -> None: ...

class Element:
    def __init__(
        self,
        name: str,
        top: End,
        bottom: End,
        sections: Sequence[Section],
        *,
        temperature: Optional[float] = None,
        mirror: Union[str, Sequence[str], None] = None,
        blade: Optional[Blade] = None,
        allow_thin_sections: bool = False,
    ) -> None: ...

class SpringLoss:
    @staticmethod
    def structural(angle: float) -> SpringLoss: ...
    @staticmethod
    def viscous(angle: float, at_hz: float) -> SpringLoss: ...
    @staticmethod
    def debye(peak_angle: float, peak_hz: float) -> SpringLoss: ...
    @staticmethod
    def table(frequency_hz: Sequence[float], angle: Sequence[float]) -> SpringLoss: ...

class Spring:
    def __init__(
        self,
        name: str,
        from_: End,
        to: End,
        *,
        diagonal: Optional[Sequence[float]] = None,
        matrix: Optional[Sequence[Sequence[float]]] = None,
        preload: Optional[Sequence[float]] = None,
        loss: Union[float, SpringLoss, None] = None,
        temperature: Optional[float] = None,
    ) -> None: ...

class Readout:
    def __init__(self, body: str, *, spot: Optional[Vec3] = None, beam: Optional[Vec3] = None) -> None: ...

class AssemblyBuilder:
    def body(self, body: Body) -> AssemblyBuilder: ...
    def element(self, element: Element) -> AssemblyBuilder: ...
    def spring(self, spring: Spring) -> AssemblyBuilder: ...
    def ground_point(self, name: str, at: Vec3) -> AssemblyBuilder: ...
    def readout(self, readout: Readout) -> AssemblyBuilder: ...
    def build(self) -> Assembly: ...

class Assembly:
    @staticmethod
    def from_toml(
        path_or_text: Union[str, "os.PathLike[str]"], set: Optional[Dict[str, SetValue]] = None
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
    def transfer(self, drive: str, probe: str, freq_hz: FreqLike) -> npt.NDArray[np.complex128]: ...
    @overload
    def thermal_noise(self, freq_hz: FreqLike, breakdown: Literal[False] = False) -> npt.NDArray[np.float64]: ...
    @overload
    def thermal_noise(self, freq_hz: FreqLike, breakdown: Literal[True]) -> NoiseSpectrum: ...
    def statespace(self) -> StateSpace: ...
    def equilibrium(self) -> Dict[str, Any]: ...

class Zpk:
    def __init__(self, zeros: Sequence[complex], poles: Sequence[complex], gain: float) -> None: ...
    @staticmethod
    def from_foton(text: str) -> Zpk: ...
    @property
    def zeros(self) -> npt.NDArray[np.complex128]: ...
    @property
    def poles(self) -> npt.NDArray[np.complex128]: ...
    @property
    def gain(self) -> float: ...
    def dc_gain(self) -> float: ...
    def eval(self, freq_hz: FreqLike) -> npt.NDArray[np.complex128]: ...
    def to_foton(self, plane: str = "n") -> str: ...

def foton_parse(text: str) -> Zpk: ...
def materials(temperature: Optional[float] = None) -> List[Dict[str, Any]]: ...
def _panic_for_test() -> None: ...
