"""Bridge to pygwinc (optional dependency: ``pip install gwsus[gwinc]``, or
``pip install gwinc==0.6.2``): gwsus's suspension model in a pygwinc noise
budget.

- :func:`quad_from_ifo`: from a pygwinc ifo's ``Suspension`` block the gwsus
  1-D chain (:class:`gwsus.Chain1d`, pygwinc's ``suspQuad`` physics: the
  longitudinal and vertical springs of every stage, violin and bounce modes
  of the last) and, for a four-stage block, the 6-DOF quad as an
  :class:`gwsus.Assembly` (bodies, wires, blades and fibres; pitch, roll,
  yaw and the transverse motions too).
- :class:`SuspensionThermal`: a ``gwinc.nb.Noise`` computing suspension
  thermal noise with the gwsus chain, calibrated as pygwinc 0.6.2's own
  ``gwinc.noise.suspensionthermal.SuspensionThermal`` (four test masses,
  displacement PSD; the budget's ``Strain`` calibration divides by the arm
  length), usable in its place.
- :func:`use_gwsus_suspension`: a loaded budget with its suspension thermal
  noise replaced by :class:`SuspensionThermal`.

What maps onto what (pygwinc numbers stages from the test mass up,
``Stage[0]`` = TM; gwsus from the top down):

========================================  ======================================
pygwinc ``Suspension``                    gwsus
========================================  ======================================
``Stage[i].Mass``, ``Length``, ``NWires``  :class:`gwsus.StageDesc` mass, length,
                                          wires
``Stage[i].WireRadius`` (nan: ``Fiber.``  radius
``Radius`` or ``Ribbon.Width``)
``Stage[i].K``, ``Blade``                 a :class:`gwsus.Blade` of that
                                          stiffness, its material's bulk and
                                          thermoelastic loss at that thickness
``Stage[i].Dilution`` (nan: computed)     dilution (None: L / d_bend)
``Stage[i].Temp``, ``Suspension.Temp``    per-stage temperature (pygwinc's
                                          joints, below)
``WireMaterial[Upper|Lower]``,            :class:`gwsus.MaterialSpec` named
``BladeMaterial``, default ``C70Steel``,  ``pygwinc-KEY`` at each temperature
``Silica``, ``MaragingSteel``             it is used at
``MAT.Rho, Y, Phi, Alpha, dlnEdT, C, K,   density, youngs_modulus, loss_bulk,
Dissdepth``                               thermal_expansion, dlne_dt,
                                          specific_heat, thermal_conductivity,
                                          dissipation_depth
``FiberType: Tapered`` + ``Fiber.End*``   the last stage's taper
``FiberType: Ribbon`` + ``Ribbon.*``      the last stage's ribbons
``VHCoupling.theta`` (else                vh_coupling
``Infrastructure.Length / R_earth``)
========================================  ======================================

pygwinc gives each stage two joints (the wire's top and bottom), each with
its temperature and wire material, and splits the horizontal loss half and
half between them; the blade's loss belongs to the top joint. The top joint
of stage n is at the temperature of the stage above (``Suspension.Temp``
for the top stage when given). When every stage's two joints agree (aLIGO,
A+, CE1, CE2silica) one chain is the model. When they differ (Voyager's and
CE2silicon's penultimate stage: steel at 295 K above, 123 K below) the
noise is the fluctuation-dissipation sum over the joints, as pygwinc's: a
second chain at the top joints' temperatures and materials gives their
halves of the horizontal loss and the blades' vertical loss. Noise is
linear in the loss angles to the order pygwinc's per-joint model holds, so
this is exact to it. The test mass's two joints must agree (they do in
every gwinc 0.6.2 ifo); the 6-DOF model has one temperature and material
per wire: the stage's own (``Stage[i].Temp``, its lower joint).

Anything in a used block that gwsus does not model raises
:class:`gwsus.ModelError` naming the ifo key; it never silently changes the
answer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
from numpy.typing import NDArray

from ._gwsus import (
    Assembly,
    Blade,
    Body,
    Box,
    Chain1d,
    Cylinder,
    Element,
    End,
    MaterialSpec,
    ModelError,
    Readout,
    Section,
    StageDesc,
    with_materials,
    with_thermoelastic,
)



def _import_gwinc() -> Tuple[Any, Any]:
    try:
        import gwinc  # type: ignore[import-untyped]  # optional dependency
        from gwinc import nb
    except ImportError as e:  # pragma: no cover - exercised without gwinc
        raise ImportError(
            "gwsus.gwinc needs pygwinc: pip install 'gwsus[gwinc]' (or gwinc==0.6.2)"
        ) from e
    return gwinc, nb


_gwinc, _nb = _import_gwinc()
_Noise: Any = _nb.Noise

__all__ = [
    "PYGWINC_VERSION",
    "QuadModel",
    "SuspensionThermal",
    "quad_from_ifo",
    "suspension_noise",
    "use_gwsus_suspension",
]

#: The pygwinc release the bridge follows (its ``suspQuad`` and budget
#: conventions).
PYGWINC_VERSION = "0.6.2"

# pygwinc material keys -> gwsus.MaterialSpec keywords
_MATERIAL_KEYS = {
    "Rho": "density",
    "Y": "youngs_modulus",
    "Phi": "loss_bulk",
    "Alpha": "thermal_expansion",
    "dlnEdT": "dlne_dt",
    "C": "specific_heat",
    "K": "thermal_conductivity",
}
_MATERIAL_OPTIONAL = {"Dissdepth"}

# Not in pygwinc's blocks and not used by the 1-D chain; the 6-DOF model
# needs a Poisson ratio (torsion) and a breaking strength (safety factors).
# Handbook values: fused silica 0.17 and 4 GPa (pristine drawn fibres, as
# examples/assembly/aligo-quad.toml), steels 0.29 and 2 GPa, silicon 0.27
# (isotropic average) and 1 GPa.
_POISSON_BREAKING = {
    "silica": (0.17, 4e9),
    "steel": (0.29, 2e9),
    "silicon": (0.27, 1e9),
}

_STAGE_KEYS = {
    "Mass",
    "Length",
    "NWires",
    "WireRadius",
    "Blade",
    "K",
    "Dilution",
    "Temp",
    "WireMaterial",
    "WireMaterialUpper",
    "WireMaterialLower",
    "BladeMaterial",
}
_FIBER_KEYS = {"Radius", "EndRadius", "EndLength"}
_RIBBON_KEYS = {"Width", "Thickness"}
_FIBER_TYPES = ("Round", "Ribbon", "Tapered")

# aLIGO quad geometry (examples/assembly/aligo-quad.toml, top first): body
# shapes and the wire attachment offsets (x, y) from the body centres, m.
_REF_TOTAL_MASS = 22.1 + 21.8 + 39.6 + 39.6
_REF_OFFSETS = [(0.0, 0.100), (0.010, 0.150), (0.005, 0.172), (0.005, 0.172)]


def _isnan(v: Any) -> bool:
    return isinstance(v, float) and math.isnan(v)


def _get(block: Any, key: str) -> Any:
    return block[key] if key in block else None


def _number(v: Any, where: str) -> float:
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise ModelError(f"{where}: {v!r} is not a number") from None
    return x


def _keys(block: Any) -> List[str]:
    return [k for k, _ in block.items()]


@dataclass(frozen=True)
class _Joint:
    temp: float
    wire: str


@dataclass(frozen=True)
class _StagePlan:
    """One stage, top first, as pygwinc's suspQuad sees it."""

    key: str  # "Suspension.Stage[i]"
    name: str
    mass: float
    length: float
    wires: int
    radius: Optional[float]
    taper: Optional[Tuple[float, float]]
    ribbon: Optional[Tuple[float, float]]
    dilution: Optional[float]
    blade_k: Optional[float]
    blade_t: Optional[float]
    blade_mat: str
    upper: _Joint
    lower: _Joint
    last: bool


@dataclass
class QuadModel:
    """The gwsus model of a pygwinc ``Suspension`` block (:func:`quad_from_ifo`).

    ``chain``: the 1-D chain at each stage's own temperature and wire
    material (pygwinc's lower joints); ``chain_upper``: the chain at the
    upper joints' temperatures and materials when a stage's two joints
    differ, else None; ``assembly``: the 6-DOF quad (None when not asked
    for); ``theta``: the vertical-to-beam coupling, rad; ``stage_names``:
    top first; ``materials``: the gwsus materials made from the block.
    """

    chain: Chain1d
    chain_upper: Optional[Chain1d]
    assembly: Optional[Assembly]
    theta: float
    stage_names: List[str]
    materials: List[MaterialSpec] = field(default_factory=list)
    _plan: List[_StagePlan] = field(default_factory=list, repr=False)

    def thermal_noise(self, freq_hz: Any) -> Dict[str, NDArray[np.float64]]:
        """Suspension thermal noise of ONE suspension along the beam, m^2/Hz,
        composed as pygwinc's ``suspension_thermal``: ``total``, and
        ``horizontal`` and ``vertical`` (theta^2 included), each an array
        (stages top first, frequencies) by spring."""
        return suspension_noise(self, freq_hz)


def _stage_name(n: int, count: int) -> str:
    names = {4: ["top", "uim", "pum", "tm"], 3: ["top", "pum", "tm"]}
    return names.get(count, [f"stage{k}" for k in range(count - 1)] + ["tm"])[n]


def _plan(sus: Any) -> List[_StagePlan]:
    if "Stage" not in sus:
        raise ModelError("Suspension.Stage: missing (the stages, test mass first)")
    stages = list(sus.Stage)
    if not stages:
        raise ModelError("Suspension.Stage: no stages")
    fiber_type = _get(sus, "FiberType")
    if fiber_type not in _FIBER_TYPES:
        raise ModelError(
            f"Suspension.FiberType: {fiber_type!r}; pygwinc 0.6.2 knows "
            f"{', '.join(_FIBER_TYPES)}"
        )
    sus_temp = _get(sus, "Temp")
    count = len(stages)
    # pygwinc's getJointParams, top first
    top_down = stages[::-1]
    plans = []
    for n, st in enumerate(top_down):
        i = count - 1 - n
        key = f"Suspension.Stage[{i}]"
        for k in _keys(st):
            if k not in _STAGE_KEYS:
                raise ModelError(
                    f"{key}.{k}: not a key pygwinc 0.6.2's suspQuad reads; gwsus "
                    "does not model it (remove it or model the suspension in gwsus)"
                )
        last = n == count - 1

        def temp_of(s: Any, where: str) -> float:
            if "Temp" in s:
                return _number(s.Temp, f"{where}.Temp")
            if sus_temp is None:
                raise ModelError(f"{where}.Temp: missing, and no Suspension.Temp")
            return _number(sus_temp, "Suspension.Temp")

        t_low = temp_of(st, key)
        if n == 0:
            t_up = _number(sus_temp, "Suspension.Temp") if sus_temp is not None else t_low
        else:
            t_up = temp_of(top_down[n - 1], f"Suspension.Stage[{i + 1}]")
        if "WireMaterialUpper" in st and "WireMaterialLower" in st:
            w_up, w_low = str(st.WireMaterialUpper), str(st.WireMaterialLower)
        elif "WireMaterial" in st:
            w_up = w_low = str(st.WireMaterial)
        elif "WireMaterialUpper" in st or "WireMaterialLower" in st:
            raise ModelError(
                f"{key}.WireMaterialUpper: give both WireMaterialUpper and "
                "WireMaterialLower (pygwinc reads them as a pair)"
            )
        else:
            w_up = w_low = "Silica" if last else "C70Steel"
        blade_mat = str(st.BladeMaterial) if "BladeMaterial" in st else "MaragingSteel"
        mass = _number(st.Mass, f"{key}.Mass")
        length = _number(st.Length, f"{key}.Length")
        nw = _number(st.NWires, f"{key}.NWires")
        if not (nw >= 1 and nw == int(nw)):
            raise ModelError(f"{key}.NWires: {nw}: must be a whole number >= 1")
        wr = _get(st, "WireRadius")
        radius: Optional[float] = None
        ribbon: Optional[Tuple[float, float]] = None
        taper: Optional[Tuple[float, float]] = None
        if wr is not None and not _isnan(wr):
            radius = _number(wr, f"{key}.WireRadius")
        if last and fiber_type == "Ribbon":
            if "Ribbon" not in sus:
                raise ModelError("Suspension.Ribbon: missing, and FiberType is Ribbon")
            for k in _keys(sus.Ribbon):
                if k not in _RIBBON_KEYS:
                    raise ModelError(f"Suspension.Ribbon.{k}: not modelled by gwsus")
            width = radius if radius is not None else _number(
                sus.Ribbon.Width, "Suspension.Ribbon.Width"
            )
            ribbon = (width, _number(sus.Ribbon.Thickness, "Suspension.Ribbon.Thickness"))
            radius = None
        elif radius is None:
            if fiber_type == "Ribbon":
                # pygwinc takes the ribbon width as an upper stage's radius
                radius = _number(sus.Ribbon.Width, "Suspension.Ribbon.Width")
            else:
                if "Fiber" not in sus:
                    raise ModelError(f"{key}.WireRadius: nan, and no Suspension.Fiber")
                radius = _number(sus.Fiber.Radius, "Suspension.Fiber.Radius")
        if last and fiber_type == "Tapered":
            for k in _keys(sus.Fiber):
                if k not in _FIBER_KEYS:
                    raise ModelError(f"Suspension.Fiber.{k}: not modelled by gwsus")
            taper = (
                _number(sus.Fiber.EndRadius, "Suspension.Fiber.EndRadius"),
                _number(sus.Fiber.EndLength, "Suspension.Fiber.EndLength"),
            )
        dil = _get(st, "Dilution")
        dilution = None if dil is None or _isnan(dil) else _number(dil, f"{key}.Dilution")
        kb = _get(st, "K")
        blade_k = None if kb is None or _isnan(kb) else _number(kb, f"{key}.K")
        tb = _get(st, "Blade")
        blade_t = None if tb is None or _isnan(tb) else _number(tb, f"{key}.Blade")
        if blade_k is None and not last:
            raise ModelError(
                f"{key}.K: nan; pygwinc's upper stages hang from blades (their "
                "vertical spring), so a stage above the test mass needs K"
            )
        if blade_k is not None and blade_t is None:
            raise ModelError(f"{key}.Blade: the blade thickness is needed with K")
        plans.append(
            _StagePlan(
                key=key,
                name=_stage_name(n, count),
                mass=mass,
                length=length,
                wires=int(nw),
                radius=radius,
                taper=taper,
                ribbon=ribbon,
                dilution=dilution,
                blade_k=blade_k,
                blade_t=blade_t,
                blade_mat=blade_mat,
                upper=_Joint(t_up, w_up),
                lower=_Joint(t_low, w_low),
                last=last,
            )
        )
    tm = plans[-1]
    if tm.upper != tm.lower:
        what = "Temp" if tm.upper.temp != tm.lower.temp else "WireMaterialUpper"
        raise ModelError(
            f"{tm.key}.{what}: the test-mass fibres' two joints differ "
            f"({tm.upper} above, {tm.lower} below); gwsus models a temperature "
            "step along the wires of the stages above the test mass only"
        )
    return plans


class _Materials:
    """gwsus materials made from the pygwinc blocks, one per (key, temperature)."""

    def __init__(self, sus: Any) -> None:
        self.sus = sus
        self.made: Dict[Tuple[str, float], MaterialSpec] = {}

    def name(self, key: str, temp: float) -> str:
        if (key, temp) not in self.made:
            self.made[(key, temp)] = self._make(key, temp)
        return f"pygwinc-{key}"

    def _make(self, key: str, temp: float) -> MaterialSpec:
        where = f"Suspension.{key}"
        if key not in self.sus:
            raise ModelError(f"{where}: the material block is missing")
        block = self.sus[key]
        kw: Dict[str, Any] = {}
        for k in _keys(block):
            if k in _MATERIAL_KEYS:
                kw[_MATERIAL_KEYS[k]] = _number(block[k], f"{where}.{k}")
            elif k not in _MATERIAL_OPTIONAL:
                raise ModelError(
                    f"{where}.{k}: not a material property pygwinc 0.6.2 reads; "
                    "gwsus does not model it"
                )
        for k, kwname in _MATERIAL_KEYS.items():
            if kwname not in kw:
                raise ModelError(f"{where}.{k}: missing")
        depth = _get(block, "Dissdepth")
        if depth is not None and _number(depth, f"{where}.Dissdepth") > 0:
            kw["surface_model"] = "depth"
            kw["dissipation_depth"] = _number(depth, f"{where}.Dissdepth")
        else:
            kw["surface_model"] = "none"
        low = key.lower()
        family = "silica" if "silica" in low else "silicon" if "silicon" in low else "steel"
        kw["poisson_ratio"], kw["breaking_strength"] = _POISSON_BREAKING[family]
        src = {k: f"pygwinc ifo {where}" for k in kw if k not in ("poisson_ratio", "breaking_strength")}
        src["poisson_ratio"] = f"not in pygwinc: handbook {family} (gwsus.gwinc)"
        src["breaking_strength"] = f"not in pygwinc: handbook {family} (gwsus.gwinc)"
        return MaterialSpec(
            f"pygwinc-{key}",
            description=f"pygwinc {where} at {temp} K",
            temperature=temp,
            source=src,
            **kw,
        )

    def all(self) -> List[MaterialSpec]:
        return list(self.made.values())


def _chain(name: str, plans: Sequence[_StagePlan], mats: _Materials, theta: float,
           joint: str, g: float) -> Chain1d:
    stages = []
    for p in plans:
        j = p.upper if joint == "upper" else p.lower
        blade = None
        if p.blade_k is not None:
            # the blade belongs to the upper joint: its loss at that
            # joint's temperature (pygwinc bladeTELoss)
            blade = Blade(
                p.blade_k,
                material=mats.name(p.blade_mat, j.temp),
                thickness=p.blade_t,
            )
        stages.append(
            StageDesc(
                p.name,
                p.mass,
                p.length,
                p.wires,
                mats.name(j.wire, j.temp),
                p.radius,
                taper=p.taper,
                ribbon=p.ribbon,
                dilution=p.dilution,
                blade=blade,
                temperature=j.temp,
                continuum=p.last,
                wire_vertical=p.last,
            )
        )
    return Chain1d(
        name,
        stages,
        temperature=plans[-1].lower.temp,
        gravity=g,
        vh_coupling=theta,
        stress_thermoelastic=True,
        materials=mats.all(),
    )


def _assembly(name: str, plans: Sequence[_StagePlan], mats: _Materials, g: float) -> Assembly:
    if len(plans) != 4:
        raise ModelError(
            f"Suspension.Stage: {len(plans)} stages; the 6-DOF model follows the "
            "aLIGO quad's geometry (4 stages): use six_dof=False for the chain alone"
        )
    # the aLIGO quad's geometry scaled by the cube root of the total mass
    scale = (sum(p.mass for p in plans) / _REF_TOTAL_MASS) ** (1.0 / 3.0)
    gap = 0.001 * scale
    z = [0.0] * 4
    for n in (2, 1, 0):  # centres: the test mass at 0, each stage above
        z[n] = z[n + 1] + plans[n + 1].length + 2 * gap
    ground_z = z[0] + plans[0].length + gap
    b = Assembly.builder(name, temperature=plans[-1].lower.temp, gravity=g, elements="exact")
    for n, p in enumerate(plans):
        if n < 2:
            shape: Any = Box(0.20 * scale, 0.40 * scale, 0.10 * scale)
        else:
            shape = Cylinder(0.34 * scale, 0.20 * scale, "x")
        b = b.body(Body(p.name, mass=p.mass, shape=shape, position=[0.0, 0.0, z[n]]))
    for n, p in enumerate(plans):
        ox, oy = _REF_OFFSETS[n]
        ox, oy = ox * scale, oy * scale
        if p.wires == 2:
            mirror, at = "y", (0.0, oy)
        elif p.wires == 4:
            mirror, at = "xy", (ox, oy)
        else:
            raise ModelError(
                f"{p.key}.NWires: {p.wires}; the 6-DOF quad hangs each stage from "
                "2 or 4 wires (use six_dof=False for the chain alone)"
            )
        top = End.ground([at[0], at[1], ground_z]) if n == 0 else End.body(
            plans[n - 1].name, [at[0], at[1], -gap]
        )
        bottom = End.body(p.name, [at[0], at[1], gap])
        j = p.lower  # one temperature and material per wire: the stage's own
        mat = mats.name(j.wire, j.temp)
        if p.ribbon is not None:
            w, t = p.ribbon
            sections = [Section.ribbon(p.length, mat, t, w, "x")]
        elif p.taper is not None:
            re, le = p.taper
            assert p.radius is not None
            sections = [
                Section.fibre(le, mat, re),
                Section.fibre(p.length - 2 * le, mat, p.radius),
                Section.fibre(le, mat, re),
            ]
        else:
            assert p.radius is not None
            sections = [Section.fibre(p.length, mat, p.radius)]
        blade = None
        if p.blade_k is not None:
            blade = Blade(
                p.blade_k / p.wires,
                material=mats.name(p.blade_mat, p.upper.temp),
                thickness=p.blade_t,
            )
        b = b.element(
            Element(
                f"{p.name}-wire",
                top,
                bottom,
                sections,
                temperature=j.temp,
                mirror=mirror,
                blade=blade,
                allow_thin_sections=True,
            )
        )
    b = b.readout(Readout(plans[-1].name, spot=[0.0, 0.0, 0.0], beam=[1.0, 0.0, 0.0]))
    # the builder looks every element's material up at the model's
    # temperature as well as at the element's own: define each there too
    # (the same pygwinc values; pygwinc's are temperature independent)
    t_model = plans[-1].lower.temp
    for key, _t in list(mats.made):
        mats.name(key, t_model)
    b = with_materials(b, mats.all())
    b = with_thermoelastic(b, "stress")
    return b.build()


def quad_from_ifo(ifo: Any, *, six_dof: bool = True) -> QuadModel:
    """The gwsus model of a pygwinc ifo's suspension (a ``gwinc.Struct``
    with ``Suspension``; ``gwinc.load_budget(name).ifo``): the 1-D chain
    (and the upper-joint chain when a stage's joints differ) and, with
    ``six_dof`` and a four-stage block, the 6-DOF quad (aLIGO quad geometry
    scaled by the cube root of the total mass; stage masses, lengths,
    wires, fibres or ribbons, blades, materials and temperatures from the
    ifo; the stress-dependent thermoelastic strength, as pygwinc). Raises
    ModelError naming the ifo key of anything not modelled."""
    if ifo is None or "Suspension" not in ifo:
        raise ModelError("Suspension: the ifo has no Suspension block")
    sus = ifo.Suspension
    if "VHCoupling" in sus:
        theta = _number(sus.VHCoupling.theta, "Suspension.VHCoupling.theta")
    else:
        if "Infrastructure" not in ifo or "Length" not in ifo.Infrastructure:
            raise ModelError(
                "Infrastructure.Length: needed for the vertical-to-beam coupling "
                "(L / R_earth) when Suspension.VHCoupling is not given"
            )
        theta = _number(ifo.Infrastructure.Length, "Infrastructure.Length") / _gwinc.const.R_earth
    plans = _plan(sus)
    mats = _Materials(sus)
    g = float(_gwinc.const.g)
    chain = _chain("pygwinc Suspension", plans, mats, theta, "lower", g)
    split = any(p.upper != p.lower for p in plans)
    chain_upper = (
        _chain("pygwinc Suspension (upper joints)", plans, mats, theta, "upper", g)
        if split
        else None
    )
    assembly = _assembly("pygwinc Suspension, 6-DOF", plans, mats, g) if six_dof else None
    return QuadModel(
        chain=chain,
        chain_upper=chain_upper,
        assembly=assembly,
        theta=theta,
        stage_names=[p.name for p in plans],
        materials=mats.all(),
        _plan=list(plans),
    )


def suspension_noise(model: QuadModel, freq_hz: Any) -> Dict[str, NDArray[np.float64]]:
    """One suspension's thermal noise along the beam, m^2/Hz, as pygwinc's
    ``suspension_thermal`` composes it (see :meth:`QuadModel.thermal_noise`)."""
    low = model.chain.response(freq_hz)
    nh = np.array(low.noise_h)
    nv = np.array(low.noise_v)
    if model.chain_upper is not None:
        up = model.chain_upper.response(freq_hz)
        uh, uv = np.asarray(up.noise_h), np.asarray(up.noise_v)
        for n, p in enumerate(model._plan):
            if p.last:
                # its joints agree (checked): the lower chain is the stage
                continue
            # half the bending loss at each joint; the blade (all of an
            # upper stage's vertical loss) at the upper joint
            nh[n] = 0.5 * (nh[n] + uh[n])
            nv[n] = uv[n]
    total = nh.sum(axis=0) + nv.sum(axis=0)
    return {"total": total, "horizontal": nh, "vertical": nv}


def _precomp_gwsus(freq: NDArray[np.float64], ifo: Any) -> Dict[str, NDArray[np.float64]]:
    """pygwinc precomp: the gwsus chain's noise of one suspension."""
    return suspension_noise(quad_from_ifo(ifo, six_dof=False), freq)


class SuspensionThermal(_Noise):  # type: ignore[misc]  # gwinc is untyped
    """Suspension thermal noise computed with gwsus's 1-D chain, a drop-in
    for pygwinc 0.6.2's ``gwinc.noise.suspensionthermal.SuspensionThermal``:
    the displacement PSD of one suspension (``suspension_noise``) times 4,
    the four test masses, as pygwinc's stage terms (``abs(n) * 4``); the
    budget's calibrations (``Strain``: dh/dL^2 with the arm length) apply
    to it as to pygwinc's."""

    style = dict(
        label="Suspension Thermal (gwsus)",
        color="#0d75f8",
    )

    @_nb.precomp(gwsus=_precomp_gwsus)  # type: ignore[untyped-decorator]
    def calc(self, gwsus: Dict[str, NDArray[np.float64]]) -> NDArray[np.float64]:
        return np.abs(gwsus["total"]) * 4


def use_gwsus_suspension(budget: Any) -> Any:
    """``budget`` (a loaded pygwinc budget, e.g. ``gwinc.load_budget('aLIGO')``)
    with its ``SuspensionThermal`` term replaced by gwsus's
    :class:`SuspensionThermal`, in place (same name, position and
    calibrations); returns the budget. Raises ModelError if the budget has
    no ``SuspensionThermal`` term."""
    objs = budget._noise_objs
    if "SuspensionThermal" not in objs:
        raise ModelError(
            f"budget {budget.name}: no SuspensionThermal term to replace "
            f"(it has {', '.join(objs)})"
        )
    new = SuspensionThermal(**budget.kwargs)
    new.ifo = budget.ifo
    new.update(ifo=budget.ifo, _freq=budget.freq)
    objs["SuspensionThermal"] = new
    # a later budget.run() recomputes everything (the ifo hash is reset)
    budget._ifo_hash = 0
    return budget
