#!/usr/bin/env python3
"""Independent check of gwsus's exact statics and lumped modes (issue 12 item 2).

A hand-built potential energy of rigid bodies on massless tensioned wires,
written from the physics alone (not from gwsus's assembly code):

    V(q) = sum_bodies m g z_cm
         + sum_wires [ 1/2 k_a (l - L0)^2 + bending + torsion ]

q: per body the centre-of-mass translation u (3) and the rotation vector phi
(3), R = exp([phi]x). Attachment points are body-fixed offsets from the
centre of mass, given at the (unloaded) model geometry, so each wire's
unstretched length L0 is its section length. k_a = E A / L0.

Bending (each wire, both planes through the chord): a massless tensioned
Euler-Bernoulli beam clamped at both ends. With the rigid rotation of the
chord taken out, its energy is 1/2 b^T [[k22, k24], [k24, k22]] b in each
plane, b the rotations of the clamps relative to the chord (the string
stiffness T/L of the lateral motion is the geometry of the axial term):

    lambda = sqrt(E I / T), p = L / lambda, Delta = p sinh p - 2 (cosh p - 1)
    k22 = E I / L p (p cosh p - sinh p) / Delta
    k24 = E I / L p (sinh p - p) / Delta

(the exact static stiffness of a beam-column in tension; k22 -> 4 E I / L,
k24 -> 2 E I / L as T -> 0). A round fibre is isotropic, so for the two
planes together the energy is 1/2 k22 (|b_t|^2 + |b_b|^2) + k24 b_t . b_b
with b = e x c the rotation vector (perpendicular to the chord) taking the
current chord direction e to the clamp direction c; c is the body-fixed
direction of the wire at the model geometry (fixed at the ground end).

Torsion: 1/2 k_t tau^2, tau the relative twist of the two ends about the
chord, k_t = (G J + T I_p / A) / L0, J = I_p = pi r^4 / 2 (Barton's massless
wire; T I_p / A is the tension's contribution to torsion).

T in the bending and torsion coefficients is the equilibrium tension, held
fixed when differentiating (a fixed point: solve, update T, solve again).

Equilibrium: Newton on grad V = 0 from the model geometry. grad V by complex
step (exact to rounding; V is analytic: rotations by their power series,
lengths by sqrt of a sum of squares); the Hessian by a fourth-order central
difference of that gradient. Modes: K x = w^2 M x with, per body, diag(m,
m, m) and for the rotation J^T (R0 I R0^T) J, I = diag(Ixx, Iyy, Izz) of a
uniform box (m (b^2 + c^2) / 12), R0 = R(phi0) the equilibrium turn, J the
left Jacobian of SO(3) at phi0 (R(phi0 + dphi) = exp([J dphi]x) R0; checked
by finite differences of R): the kinetic energy in the script's
coordinates, rotation vectors about the MODEL orientation. The Hessian at
the critical point transforms the same way, so the frequencies do not
depend on the coordinates; at phi0 = 0 (below 1e-12 rad) M = diag(m, I).

Diagnostics (to locate a difference, not to replace the reference): the
same energy linearised at the model geometry with the equilibrium tensions
as constant pulls along the chords (`modes_model_geometry`), and the
tensions of a statics without bending or torsion, with that linearisation
(`tension_without_bending_n`, `modes_model_geometry_chord_tensions`):
docs/model.md describes gwsus's statics and linearisation that way.
For a model whose equilibrium turns a body (tilted.toml): the Hessian with
M = diag(m, I) (`modes_mass_not_turned`), the clamps' pre-bend at the
equilibrium (`prebend_rad`), the modes with the clamps along the
equilibrium chords (`modes_aligned_clamps`, its own equilibrium), and the
linearisation about UNBENT members at the same turned pose in space-frame
rotation coordinates (`modes_unbent_space_frame`: what gwsus's
`linearise = "equilibrium"` does).

Usage:
    python3 hessian.py                   # all variants, writes hessian_modes.json
    HV_ONLY="tilted" python3 hessian.py --out /tmp/x.json   # only some variants
    python3 hessian.py --gwsus PATH      # also runs PATH (the gwsus binary) and compares

numpy only; the model files are read with tomllib (Python >= 3.11).
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tomllib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
MATERIALS = os.path.join(ROOT, "crates", "gwsus", "data", "materials.toml")
ALL_VARIANTS = [("steel", "two_stage.toml"), ("stiff", "two_stage_stiff.toml"),
                ("tilted", "tilted.toml"), ("tilted_stiff", "tilted_stiff.toml"),
                ("tilted_two_stage", "tilted_two_stage.toml")]
# HV_ONLY="tilted tilted_stiff": run only those (a quick look; the committed
# JSON has them all)
VARIANTS = [(n, f) for n, f in ALL_VARIANTS
            if n in os.environ.get("HV_ONLY", " ".join(n for n, _ in ALL_VARIANTS)).split()]
DOF = ["L", "T", "V", "R", "P", "Y"]

# ---------------------------------------------------------------- input ----

UNITS = {
    "m": 1.0, "mm": 1e-3, "um": 1e-6, "kg": 1.0, "Pa": 1.0, "GPa": 1e9,
    "m/s^2": 1.0, "K": 1.0, "kg/m^3": 1.0,
}


def si(value):
    """A quantity of the model file ("0.2 m", "200 um", or a bare number) in SI."""
    if isinstance(value, (int, float)):
        return float(value)
    number, unit = value.split(None, 1)
    return float(number) * UNITS[unit.strip()]


def material(name, model):
    """E and G (Pa) of a material: the model's [[material]] over the database."""
    db = {m["name"]: m for m in tomllib.load(open(MATERIALS, "rb"))["material"]}
    own = {m["name"]: m for m in model.get("material", [])}
    spec = dict(own.get(name, db.get(name)))
    if "base" in spec:
        merged = dict(db[spec["base"]])
        merged.update(spec)
        spec = merged
    e = si(spec["youngs_modulus"])
    if "shear_modulus" in spec:
        g = si(spec["shear_modulus"])
    else:
        g = e / (2.0 * (1.0 + float(spec["poisson_ratio"])))
    return e, g


def load(path):
    """Bodies and wires of a model file (docs/model.md)."""
    model = tomllib.load(open(path, "rb"))
    gravity = si(model["model"].get("gravity", "9.80665 m/s^2"))
    bodies, index = [], {}
    for b in model["body"]:
        m = si(b["mass"])
        box = b["shape"]["box"]
        a, bb, c = si(box["x"]), si(box["y"]), si(box["z"])
        inertia = m / 12.0 * np.array([bb**2 + c**2, a**2 + c**2, a**2 + bb**2])
        pos = np.array([si(v) for v in b.get("position", [0, 0, 0])])
        index[b["name"]] = len(bodies)
        bodies.append({"name": b["name"], "m": m, "I": inertia, "p0": pos})
    wires = []
    for el in model["element"]:
        (sec,) = el["section"]
        e_mod, g_mod = material(sec["material"], model)
        r = si(sec["fibre"]["radius"])
        ends = []
        for key in ("top", "bottom"):
            end = el[key]
            ends.append((index.get(end["body"], -1), np.array([si(v) for v in end["at"]])))
        mirrors = el.get("mirror", [])
        # copies: as given, x mirrored, y mirrored, both (docs/model.md)
        signs = [np.ones(3)]
        if "x" in mirrors:
            signs.append(np.array([-1.0, 1, 1]))
        if "y" in mirrors:
            signs = signs + [s * np.array([1.0, -1, 1]) for s in signs]
        for k, s in enumerate(signs):
            wire = {
                "name": f"{el['name']}-{k + 1}" if len(signs) > 1 else el["name"],
                "top": (ends[0][0], ends[0][1] * s),
                "bottom": (ends[1][0], ends[1][1] * s),
                "L0": si(sec["length"]), "E": e_mod, "G": g_mod, "r": r,
            }
            d0 = model_point(bodies, wire["top"]) - model_point(bodies, wire["bottom"])
            wire["d0"] = d0
            wire["d0sq"] = d0 @ d0
            wire["mismatch"] = d0 @ d0 - wire["L0"] ** 2  # the file's points to rounding
            wire["n0"] = d0 / math.sqrt(d0 @ d0)
            set_clamps(wire, wire["n0"], wire["n0"])
            wires.append(wire)
    return bodies, wires, gravity


def set_clamps(wire, top, bottom):
    """The clamp directions of a wire: unit vectors fixed to the top and
    bottom bodies (given at the model orientation; fixed at the ground).
    The reference has both along the model chord n0 (then d0 x c = 0
    exactly); the diagnostic `modes_aligned_clamps` has them along the
    equilibrium chord. `d0xc_*` = d0 x c, kept to form e x c precisely."""
    wire["c_top"], wire["c_bot"] = np.array(top, dtype=float), np.array(bottom, dtype=float)
    same = top is wire["n0"] and bottom is wire["n0"]
    wire["d0xc_top"] = np.zeros(3) if same else np.cross(wire["d0"], wire["c_top"])
    wire["d0xc_bot"] = np.zeros(3) if same else np.cross(wire["d0"], wire["c_bot"])


# ----------------------------------------------------------- kinematics ----

def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]], dtype=v.dtype)


SERIES_A = [(-1) ** n / math.factorial(2 * n + 1) for n in range(10)]
SERIES_B = [(-1) ** n / math.factorial(2 * n + 2) for n in range(10)]


def rotation_minus_identity(phi):
    """exp([phi]x) - I = A K + B K^2, A = sin t / t, B = (1 - cos t) / t^2 as
    power series in s = t^2 = phi . phi (analytic, so complex-step safe; the
    identity is left out so that small rotations keep their full precision)."""
    s = phi @ phi
    assert abs(s) < 0.01, "rotation beyond the series' range"
    a = sum(c * s**n for n, c in enumerate(SERIES_A))
    b = sum(c * s**n for n, c in enumerate(SERIES_B))
    k = skew(phi)
    return a * k + b * (k @ k)


def vee_asym(r):
    """vee((R - R^T) / 2) = sin(t) * axis: the rotation vector to second order
    (the twist enters only squared and is zero at the symmetric equilibrium,
    so the Hessian there needs only its exact first-order part)."""
    return 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])


def motion(q, end):
    """Displacement of an attachment point from its model position,
    u + (R - I) r, and R - I of its body (zero for ground)."""
    b, r = end
    if b < 0:
        return np.zeros(3, dtype=q.dtype), np.zeros((3, 3), dtype=q.dtype)
    rm = rotation_minus_identity(q[6 * b + 3:6 * b + 6])
    return q[6 * b:6 * b + 3] + rm @ r, rm


def model_point(bodies, end):
    b, r = end
    return r if b < 0 else bodies[b]["p0"] + r


# -------------------------------------------------------------- physics ----

def section_props(w):
    r = w["r"]
    area = math.pi * r**2
    inertia = math.pi * r**4 / 4.0  # I, each bending plane
    polar = math.pi * r**4 / 2.0  # J = I_p
    return area, inertia, polar


def coefficients(w, tension, length=None):
    """k_a, k22, k24, k_t of a wire at tension T and length L (both held
    fixed). L is the beam's length: the equilibrium chord length l of the
    stretched wire (`length`; the reference), or the unstretched L0 when
    `length` is None (a diagnostic: the difference is of the order of the
    strain times the bending's share of the stiffness, lambda / L).
    k_a = E A / L0 always: the slope of T = E A (l - L0) / L0."""
    area, inertia, polar = section_props(w)
    l0, ei = w["L0"], w["E"] * inertia
    length = l0 if length is None else length
    k_a = w["E"] * area / l0
    lam = math.sqrt(ei / tension)
    p = length / lam
    delta = p * math.sinh(p) - 2.0 * (math.cosh(p) - 1.0)
    k22 = ei / length * p * (p * math.cosh(p) - math.sinh(p)) / delta
    k24 = ei / length * p * (math.sinh(p) - p) / delta
    k_t = (w["G"] * polar + tension * polar / area) / length
    return k_a, k22, k24, k_t


def chord(q, w):
    """The wire's chord at q: d = d0 + delta (top minus bottom), its length l,
    the stretch l - L0, and R - I of the two ends' bodies. The stretch is
    (|d0|^2 - L0^2 + 2 d0.delta + delta.delta) / (l + L0), so the small
    displacements keep their full precision (no difference of two lengths)."""
    m_top, r_top = motion(q, w["top"])
    m_bot, r_bot = motion(q, w["bottom"])
    delta = m_top - m_bot
    growth = 2.0 * (w["d0"] @ delta) + delta @ delta
    length = np.sqrt(w["d0sq"] + growth)
    stretch = (w["mismatch"] + growth) / (length + w["L0"])
    return delta, length, stretch, r_top, r_bot


def energy(q, bodies, wires, coeffs, gravity, preload=None):
    """V(q). With `preload` (one tension per wire) each wire also does the work
    T s of a constant pull T along its chord: the Hessian of that at q = 0 is
    the linearisation at the model geometry with the equilibrium forces."""
    v = 0.0
    for b, body in enumerate(bodies):
        v = v + body["m"] * gravity * q[6 * b + 2]  # m g z_cm, less a constant
    for i, (w, (k_a, k22, k24, k_t)) in enumerate(zip(wires, coeffs)):
        delta, length, stretch, r_top, r_bot = chord(q, w)
        v = v + 0.5 * k_a * stretch**2
        if preload is not None:
            v = v + preload[i] * stretch
        e = (w["d0"] + delta) / length
        # clamp directions: c (the model-geometry chord n0 for the reference)
        # carried by each end's body, R c; b = e x (R c) = e x c + e x ((R - I) c),
        # e x c = (d0 x c + delta x c) / l (d0 x n0 = 0: delta x n0 / l)
        c_top, c_bot = w["c_top"], w["c_bot"]
        b_top = (w["d0xc_top"] + np.cross(delta, c_top)) / length + np.cross(e, r_top @ c_top)
        b_bot = (w["d0xc_bot"] + np.cross(delta, c_bot)) / length + np.cross(e, r_bot @ c_bot)
        v = v + 0.5 * k22 * (b_top @ b_top + b_bot @ b_bot) + k24 * (b_top @ b_bot)
        # twist: R_top R_bot^T - I = r_top + r_bot^T + r_top r_bot^T
        # (R_bot^T = I + r_bot^T), its rotation vector projected on the chord
        rel = r_top + r_bot.T + r_top @ r_bot.T
        if "twist_ref_t" in w:
            # twist from a reference relative rotation Ref (R_top R_bot^T =
            # Ref at rest): vee_asym of R_top R_bot^T Ref^T - I
            # = vee_asym(Ref^T) + vee_asym(rel Ref^T) (diagnostic (4) only)
            tau = e @ (vee_asym(w["twist_ref_t"]) + vee_asym(rel @ w["twist_ref_t"]))
        else:
            tau = e @ vee_asym(rel)
        v = v + 0.5 * k_t * tau**2
    return v


def gradient(q, *args):
    """Complex-step gradient: exact to rounding (no subtraction)."""
    h = 1e-40
    g = np.empty(len(q))
    for i in range(len(q)):
        qc = q.astype(complex)
        qc[i] += 1j * h
        g[i] = energy(qc, *args).imag / h
    return g


def hessian(q, step, *args, order=4):
    """Fourth-order central difference of the complex-step gradient,
    H e_j = (8 (g(+h) - g(-h)) - (g(+2h) - g(-2h))) / (12 h), symmetrised
    (order=2: (g(+h) - g(-h)) / (2 h), for the Newton iterations only)."""
    n = len(q)
    hm = np.empty((n, n))
    for j in range(n):
        dq = np.zeros(n)
        dq[j] = step
        g1 = gradient(q + dq, *args) - gradient(q - dq, *args)
        if order == 2:
            hm[:, j] = g1 / (2.0 * step)
            continue
        g2 = gradient(q + 2 * dq, *args) - gradient(q - 2 * dq, *args)
        hm[:, j] = (8.0 * g1 - g2) / (12.0 * step)
    return 0.5 * (hm + hm.T)


def tensions(q, bodies, wires):
    return np.array([w["E"] * section_props(w)[0] / w["L0"] * chord(q, w)[2] for w in wires])


def lengths(q, wires):
    return np.array([chord(q, w)[1] for w in wires])


def solve(bodies, wires, gravity, step, bending=True, stretched=True, start=None):
    """Equilibrium (Newton, fixed point on T and the chord lengths l) and the
    Hessian there. With bending=False the statics leaves the bending and
    torsion out (each wire pulls along its chord), a diagnostic only; with
    stretched=False the bending and torsion coefficients use L0 (the
    earlier reference, a diagnostic). `start`: the Newton start (default
    the model geometry, q = 0)."""
    n = 6 * len(bodies)
    q = np.zeros(n) if start is None else np.array(start, dtype=float)
    weight = sum(b["m"] for b in bodies) * gravity
    # starting tensions: each stage's weight shared by its four wires, vertical
    t = np.full(len(wires), weight / 4.0)
    history = []
    for outer in range(20):
        ls = lengths(q, wires) if stretched else [None] * len(wires)
        coeffs = [coefficients(w, ti, li) for w, ti, li in zip(wires, t, ls)]
        if not bending:
            coeffs = [(c[0], 0.0, 0.0, 0.0) for c in coeffs]
        args = (bodies, wires, coeffs, gravity)
        for it in range(30):
            g = gradient(q, *args)
            dq = np.linalg.solve(hessian(q, step, *args, order=2), g)
            # a step limit (10 mm, 10 mrad): at the unloaded model geometry the
            # wires are slack, so a body that must swing and turn (tilted.toml)
            # has almost no stiffness there; the symmetric models never reach it
            rot = np.arange(n) % 6 >= 3
            scale = max(np.max(np.abs(dq[~rot])) / 1e-2, np.max(np.abs(dq[rot])) / 1e-2, 1.0)
            q = q - dq / scale
            if np.max(np.abs(dq)) < 1e-17:  # m, rad: at rounding
                break
        t_new = tensions(q, bodies, wires)
        change = np.max(np.abs(t_new / t - 1.0))
        history.append(change)
        t = t_new
        if change < 1e-14:
            break
    ls = lengths(q, wires) if stretched else [None] * len(wires)
    coeffs = [coefficients(w, ti, li) for w, ti, li in zip(wires, t, ls)]
    args = (bodies, wires, coeffs, gravity)
    g = gradient(q, *args)
    return q, t, hessian(q, step, *args), np.max(np.abs(g)) / weight, coeffs, history


def rotation(phi):
    """exp([phi]x) (real)."""
    return np.eye(3) + rotation_minus_identity(np.asarray(phi, dtype=float))


def left_jacobian(phi):
    """J_left of SO(3) at phi: R(phi + dphi) = exp([J dphi]x) R(phi) to first
    order; J = I + (1 - cos t) / t^2 K + (t - sin t) / t^3 K^2, K = [phi]x,
    t = |phi| (by its series: (1 - cos t) / t^2 and (t - sin t) / t^3)."""
    phi = np.asarray(phi, dtype=float)
    s = phi @ phi
    a = sum((-1) ** n / math.factorial(2 * n + 2) * s**n for n in range(10))
    b = sum((-1) ** n / math.factorial(2 * n + 3) * s**n for n in range(10))
    k = skew(phi)
    return np.eye(3) + a * k + b * (k @ k)


def left_jacobian_check(phi, h=1e-6):
    """|J_left(phi) - J_fd| / |J|, J_fd e_i = vee((R(phi + h e_i) - R(phi - h e_i))
    R(phi)^T) / (2 h): the convention checked by finite differences of R
    (the central difference is exact to h^2 ~ 1e-12 plus rounding / h)."""
    r0 = rotation(phi)
    fd = np.empty((3, 3))
    for i in range(3):
        d = np.zeros(3)
        d[i] = h
        w = (rotation(np.asarray(phi) + d) - rotation(np.asarray(phi) - d)) @ r0.T / (2 * h)
        fd[:, i] = [w[2, 1], w[0, 2], w[1, 0]]
    j = left_jacobian(phi)
    return float(np.max(np.abs(j - fd)) / np.max(np.abs(j)))


def mass_matrix(bodies, q, turned=True):
    """M in the script's coordinates (u, phi about the MODEL orientation,
    points c + R(phi) r) at q: per body diag(m, m, m) and, for the rotation,
    J^T (R0 I R0^T) J with R0 = R(phi0), J = J_left(phi0) (the kinetic energy
    1/2 w^T (R0 I R0^T) w, w = J dphi the angular velocity in the space frame);
    diag(m, I) at phi0 = 0. turned=False: diag(m, I) at any q (a diagnostic:
    the inertia left at the model orientation and the coordinates' Jacobian
    ignored)."""
    n = 6 * len(bodies)
    m = np.zeros((n, n))
    for b, body in enumerate(bodies):
        m[6 * b:6 * b + 3, 6 * b:6 * b + 3] = body["m"] * np.eye(3)
        inertia = np.diag(body["I"])
        phi0 = q[6 * b + 3:6 * b + 6]
        # below 1e-12 rad (the rounding of a symmetric model's equilibrium)
        # the turn changes M by less than 1e-12: diag(m, I) is kept, so such
        # models' numbers are those of the diagonal mass matrix exactly
        if turned and np.max(np.abs(phi0)) > 1e-12:
            r0, j = rotation(phi0), left_jacobian(phi0)
            inertia = j.T @ (r0 @ inertia @ r0.T) @ j
        m[6 * b + 3:6 * b + 6, 6 * b + 3:6 * b + 6] = inertia
    return m


def modes(k, bodies, q=None, turned=True):
    """Modes of K x = w^2 M x, M = mass_matrix(bodies, q) (q = None: the
    model geometry, M = diag(m, I))."""
    q = np.zeros(k.shape[0]) if q is None else q
    return modes_with_mass(k, mass_matrix(bodies, q, turned), bodies)


def chord_angles(q, bodies, wires):
    out = []
    for w in wires:
        d = w["d0"] + chord(q, w)[0]
        out.append(math.atan2(math.hypot(d[0], d[1]), d[2]))
    return out


# --------------------------------------------------------------- driver ----

def run(path, step=1e-5):
    bodies, wires, gravity = load(path)
    q, t, k, residual, coeffs, history = solve(bodies, wires, gravity, step)
    # the difference step's effect: the same Hessian with the step halved
    args = (bodies, wires, coeffs, gravity)
    k_half = hessian(q, step / 2, *args)
    f = np.array([m["frequency_hz"] for m in modes(k, bodies, q)])
    # diagnostic: the same energy linearised at the model geometry (q = 0)
    # with the equilibrium tensions as constant pulls along the chords (the
    # coefficients at the unstretched length: nothing is stretched there)
    args_model = (bodies, wires, [coefficients(w, ti) for w, ti in zip(wires, t)], gravity)
    k_model = hessian(np.zeros(len(q)), step, *args_model, list(t))
    modes_model = modes(k_model, bodies)
    # diagnostic: the earlier reference, the Hessian at the equilibrium with
    # the bending and torsion coefficients at L0
    q_l0, _, k_l0 = solve(bodies, wires, gravity, step, stretched=False)[:3]
    modes_l0 = modes(k_l0, bodies, q_l0)
    # diagnostic: the tensions of a statics without bending (chord pulls only),
    # and the model-geometry linearisation with them
    t_chord = solve(bodies, wires, gravity, step, bending=False)[1]
    args_chord = (bodies, wires, [coefficients(w, ti) for w, ti in zip(wires, t_chord)], gravity)
    modes_chord = modes(hessian(np.zeros(len(q)), step, *args_chord, list(t_chord)), bodies)
    f_half = np.array([m["frequency_hz"] for m in modes(k_half, bodies, q)])
    zero = np.zeros(len(q))
    area = section_props(wires[0])[0]
    turned = {}
    if result_rotation(q, bodies) > 1e-6:
        turned = turned_diagnostics(bodies, wires, gravity, step, q, k, coeffs)
    return {
        "model": os.path.relpath(path, ROOT),
        "gravity_m_s2": gravity,
        "residual_over_weight": residual,
        "tension_fixed_point_changes": history,
        "hessian_step": step,
        "hessian_step_halved_max_entry_change": float(np.max(np.abs(k_half - k)) / np.max(np.abs(k))),
        "hessian_step_halved_max_frequency_change": float(np.max(np.abs(f_half / f - 1.0))),
        "members": [
            {
                "name": w["name"],
                "tension_n": float(ti),
                "tension_without_bending_n": float(tc),
                "strain": float(ti / (w["E"] * area)),
                "chord_angle_model_rad": a0,
                "chord_angle_rad": a1,
                "k22_n_m": c[1],
                "k24_n_m": c[2],
                "k_t_n_m": c[3],
            }
            for w, ti, tc, a0, a1, c in zip(wires, t, t_chord, chord_angles(zero, bodies, wires),
                                            chord_angles(q, bodies, wires), coeffs)
        ],
        "sag_m": {b["name"]: float(q[6 * i + 2]) for i, b in enumerate(bodies)},
        "rotation_max_rad": float(max(np.max(np.abs(q[6 * i + 3:6 * i + 6])) for i in range(len(bodies)))),
        "modes": modes(k, bodies, q),
        "modes_model_geometry": modes_model,
        "modes_unstretched_coefficients": modes_l0,
        "modes_model_geometry_chord_tensions": modes_chord,
        **turned,
    }


def result_rotation(q, bodies):
    return float(max(np.linalg.norm(q[6 * i + 3:6 * i + 6]) for i in range(len(bodies))))


def prebend(q, wires):
    """|b| of each clamp (top, bottom) at q: the clamp's angle from the chord."""
    out = []
    for w in wires:
        delta, length, _, r_top, r_bot = chord(q, w)
        e = (w["d0"] + delta) / length
        out.append([float(np.linalg.norm(np.cross(e, (np.eye(3) + r) @ c)))
                    for r, c in ((r_top, w["c_top"]), (r_bot, w["c_bot"]))])
    return out


def turned_diagnostics(bodies, wires, gravity, step, q, k, coeffs):
    """For a model whose equilibrium turns a body: (1) the left Jacobian's
    convention checked by finite differences of R at each body's phi0; (2)
    the same Hessian with M = diag(m, I) (the inertia not turned, the
    coordinates' Jacobian ignored: how much the turned mass matrix matters);
    (3) the clamps' pre-bend at the equilibrium (angle from the chord) and the
    modes with the clamps set along the equilibrium chords (no pre-bend: the
    statics solved again with each clamp direction the body-fixed direction
    of its chord at the previous equilibrium; the first pass from the
    equilibrium of the statics without bending, where clamps along the
    chords are at rest but for the small pre-twist; three passes), which
    separates the pre-bend's second-order energy from the turned offsets
    and inertia."""
    phis = [q[6 * i + 3:6 * i + 6] for i in range(len(bodies))]
    out = {
        "rotation_vector_rad": {b["name"]: [float(v) for v in p] for b, p in zip(bodies, phis)},
        "left_jacobian_check": max(left_jacobian_check(p) for p in phis),
        "prebend_rad": {w["name"]: pb for w, pb in zip(wires, prebend(q, wires))},
        "modes_mass_not_turned": modes(k, bodies, q, turned=False),
    }
    aligned = [dict(w) for w in wires]
    qa = solve(bodies, wires, gravity, step, bending=False)[0]
    passes = []
    for _ in range(3):
        for w in aligned:
            delta, length, _, r_top, r_bot = chord(qa, w)
            e = (w["d0"] + delta) / length
            set_clamps(w, (np.eye(3) + r_top).T @ e, (np.eye(3) + r_bot).T @ e)
        qa, _, ka = solve(bodies, aligned, gravity, step, start=qa)[:3]
        passes.append(float(np.max(prebend(qa, aligned))))
    out["aligned_clamps_prebend_rad"] = passes
    out["modes_aligned_clamps"] = modes(ka, bodies, qa)
    # (4) the linearisation about UNBENT members at the same equilibrium q:
    # the clamps reset along the chords at q (same coefficients, so the
    # bending energy and its gradient vanish there and only its quadratic
    # part about the straight member is left: the pre-bend's second-order
    # energy is what this drops; likewise the twist measured from the
    # relative turn of the ends at q, dropping the small pre-twist), the Hessian taken in the space-frame
    # rotation coordinates psi about the turned pose (R = exp([psi]x) R0, the
    # coordinates in which a constant force at a turned offset has the
    # geometric stiffness (f.r) I - sym(f r^T)), M = diag(m, R0 I R0^T). q is
    # not a critical point of this energy (the gradient is minus the
    # dropped bending moments), so the coordinates matter at first order in
    # that moment: these are the coordinates of a linearisation about the
    # turned pose.
    unbent = [dict(w) for w in wires]
    for w in unbent:
        delta, length, _, r_top, r_bot = chord(q, w)
        e = (w["d0"] + delta) / length
        set_clamps(w, (np.eye(3) + r_top).T @ e, (np.eye(3) + r_bot).T @ e)
        w["twist_ref_t"] = ((np.eye(3) + r_top) @ (np.eye(3) + r_bot).T).T
    args = (bodies, unbent, coeffs, gravity)
    k_w = hessian_space_frame(q, step, *args)
    m_w = mass_matrix(bodies, np.zeros(len(q)))
    for b, body in enumerate(bodies):
        r0 = rotation(q[6 * b + 3:6 * b + 6])
        m_w[6 * b + 3:6 * b + 6, 6 * b + 3:6 * b + 6] = r0 @ np.diag(body["I"]) @ r0.T
    out["modes_unbent_space_frame"] = modes_with_mass(k_w, m_w, bodies)
    return out


def so3_log(r):
    """The rotation vector of a rotation matrix (angles well below pi)."""
    w = vee_asym(r)
    s = np.linalg.norm(w)
    t = math.atan2(s, 0.5 * (np.trace(r) - 1.0))
    return w * (t / s if s > 0 else 1.0)


def hessian_space_frame(q, step, *args):
    """The Hessian of V in the coordinates (u, psi) about q, psi the
    space-frame rotation of each body from its pose R0 = R(phi0):
    R(phi(psi)) = exp([psi]x) R0. The gradient in them is (u part)
    g_u, (psi part) J_left(phi)^-T g_phi (dphi / dpsi = J_left(phi)^-1);
    fourth-order central differences of it in psi."""
    n = len(q)
    nb = n // 6

    def coords(dpsi):
        qq = np.array(q, dtype=float)
        qq[np.arange(n) % 6 < 3] += dpsi[np.arange(n) % 6 < 3]
        for b in range(nb):
            phi0 = q[6 * b + 3:6 * b + 6]
            qq[6 * b + 3:6 * b + 6] = so3_log(rotation(dpsi[6 * b + 3:6 * b + 6]) @ rotation(phi0))
        return qq

    def grad(dpsi):
        qq = coords(dpsi)
        g = gradient(qq, *args)
        for b in range(nb):
            j = left_jacobian(qq[6 * b + 3:6 * b + 6])
            g[6 * b + 3:6 * b + 6] = np.linalg.solve(j.T, g[6 * b + 3:6 * b + 6])
        return g

    hm = np.empty((n, n))
    for j in range(n):
        d = np.zeros(n)
        d[j] = step
        hm[:, j] = (8.0 * (grad(d) - grad(-d)) - (grad(2 * d) - grad(-2 * d))) / (12.0 * step)
    return 0.5 * (hm + hm.T)


def modes_with_mass(k, mm, bodies):
    """Modes of K x = w^2 M x. The dominant coordinate and its energy
    fraction are read off the mass-normalised vector L^T x (M = L L^T)."""
    if np.count_nonzero(mm - np.diag(np.diag(mm))) == 0:
        # diagonal: scale by 1 / sqrt(m) (the same numbers as before the
        # turned mass matrix came in)
        s = 1.0 / np.sqrt(np.diag(mm))
        lam, vec = np.linalg.eigh(k * np.outer(s, s))
    else:
        low = np.linalg.cholesky(mm)
        inv = np.linalg.inv(low)
        a = inv @ k @ inv.T
        lam, vec = np.linalg.eigh(0.5 * (a + a.T))
    out = []
    for j in np.argsort(lam):
        x = vec[:, j]
        i = int(np.argmax(x**2))
        out.append({
            "frequency_hz": math.sqrt(lam[j]) / (2 * math.pi),
            "dominant": f"{bodies[i // 6]['name']}.{DOF[i % 6]}",
            "energy_fraction": float(x[i] ** 2),
        })
    return out


def gwsus_json(binary, args):
    out = subprocess.run([binary] + args, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def compare(binary, name, path, result):
    rel = os.path.relpath(path, os.getcwd())
    eq = ["--set", "model.linearise=equilibrium"]
    g = gwsus_json(binary, ["modes", rel, "--fmax", "1000", "--json"] + eq)
    fg = sorted(m["frequency_hz"] for m in g["modes"])
    g = gwsus_json(binary, ["modes", rel, "--fmax", "1000", "--json"])
    fm = sorted(m["frequency_hz"] for m in g["modes"])
    print(f"\n{name}: gwsus modes {rel} --fmax 1000 --json [{' '.join(eq)}] ({len(fg)} modes)")
    print(f"{'equilibrium Hz':>16} {'gwsus eq. Hz':>16} {'gwsus/eq-1':>11} "
          f"{'model-geom Hz':>16} {'gwsus mg. Hz':>16} {'gwsus/mg-1':>11}  dominant")
    worst, worst_model = 0.0, 0.0
    worst_chord = max(abs(b / m["frequency_hz"] - 1.0)
                      for m, b in zip(result["modes_model_geometry_chord_tensions"], fm))
    for m, mm, b, bm in zip(result["modes"], result["modes_model_geometry"], fg, fm):
        d = b / m["frequency_hz"] - 1.0
        dm = bm / mm["frequency_hz"] - 1.0
        worst, worst_model = max(worst, abs(d)), max(worst_model, abs(dm))
        print(f"{m['frequency_hz']:16.10f} {b:16.10f} {d:11.2e} "
              f"{mm['frequency_hz']:16.10f} {bm:16.10f} {dm:11.2e}  {m['dominant']}")
    print(f"worst relative frequency difference: {worst:.3e} (linearise = equilibrium) against the "
          f"Hessian at equilibrium, {worst_model:.3e} (the default, model geometry) against the "
          f"linearisation at the model geometry, {worst_chord:.3e} against that with the tensions "
          f"of a statics without bending")
    s = gwsus_json(binary, ["statespace", rel, "--json"])
    members = {m["name"]: m for m in s["equilibrium"]["members"]}
    worst_t = max(abs(members[m["name"]]["tension_n"] / m["tension_n"] - 1.0)
                  for m in result["members"])
    worst_tc = max(abs(members[m["name"]]["tension_n"] / m["tension_without_bending_n"] - 1.0)
                   for m in result["members"])
    sag = s["equilibrium"]["sag"]
    worst_sag = max(abs(sag[i][2] / v - 1.0) for i, v in enumerate(result["sag_m"].values()))
    print(f"worst relative tension difference (statespace --json equilibrium): {worst_t:.3e}; "
          f"sag: {worst_sag:.3e}; against the script's statics without bending: {worst_tc:.3e}")
    # with linearise = equilibrium the statics also has the clamps' bending
    s_eq = gwsus_json(binary, ["statespace", rel, "--json"] + eq)
    members_eq = {m["name"]: m for m in s_eq["equilibrium"]["members"]}
    worst_t_eq = max(abs(members_eq[m["name"]]["tension_n"] / m["tension_n"] - 1.0)
                     for m in result["members"])
    sag_eq = s_eq["equilibrium"]["sag"]
    worst_sag_eq = max(abs(sag_eq[i][2] / v - 1.0) for i, v in enumerate(result["sag_m"].values()))
    print(f"with {' '.join(eq)} (statics with the clamps' bending): tensions {worst_t_eq:.3e}, "
          f"sag {worst_sag_eq:.3e}")
    return {"worst_frequency": worst, "worst_frequency_model_geometry": worst_model,
            "worst_frequency_model_geometry_chord_tensions": worst_chord,
            "worst_tension": worst_t, "worst_tension_without_bending": worst_tc, "worst_sag": worst_sag,
            "worst_tension_linearise_equilibrium": worst_t_eq, "worst_sag_linearise_equilibrium": worst_sag_eq,
            "gwsus_frequency_hz": fg, "gwsus_model_geometry_frequency_hz": fm}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gwsus", help="gwsus binary to compare with")
    ap.add_argument("--out", default=os.path.join(HERE, "hessian_modes.json"))
    opts = ap.parse_args()
    results = {}
    for name, file in VARIANTS:
        path = os.path.join(HERE, file)
        r = run(path)
        results[name] = r
        print(f"== {name}: {r['model']}")
        print(f"residual |grad V| / weight = {r['residual_over_weight']:.1e}; "
              f"Hessian step {r['hessian_step']:g} (m, rad); halving it changes the entries by "
              f"{r['hessian_step_halved_max_entry_change']:.1e} of the largest, the frequencies by "
              f"{r['hessian_step_halved_max_frequency_change']:.1e}")
        for m in r["members"][::4]:
            print(f"  {m['name']}: T = {m['tension_n']:.12g} N, strain {m['strain']:.3e}, "
                  f"chord angle {m['chord_angle_model_rad']:.12f} -> {m['chord_angle_rad']:.12f} rad")
        print("  sag: " + ", ".join(f"{k} {v:.6e} m" for k, v in r["sag_m"].items()))
        for i, m in enumerate(r["modes"]):
            print(f"  mode {i + 1:2d}: {m['frequency_hz']:.10f} Hz  {m['dominant']}")
        if opts.gwsus:
            r["comparison"] = compare(opts.gwsus, name, path, r)
    with open(opts.out, "w") as f:
        json.dump({"source": "validation/statics/hessian.py", "variants": results}, f, indent=1)
        f.write("\n")
    print(f"wrote {os.path.relpath(opts.out, os.getcwd())}")


if __name__ == "__main__":
    sys.exit(main())
