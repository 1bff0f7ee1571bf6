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

def foton_parse(text: str) -> Zpk: ...
def materials(temperature: Optional[float] = None) -> List[Dict[str, Any]]: ...
def _panic_for_test() -> None: ...
