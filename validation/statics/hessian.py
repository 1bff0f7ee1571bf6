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
difference of that gradient. Modes: K x = w^2 M x with M = diag(m, m, m,
Ixx, Iyy, Izz) per body (uniform boxes, I = m (b^2 + c^2) / 12).

Diagnostics (to locate a difference, not to replace the reference): the
same energy linearised at the model geometry with the equilibrium tensions
as constant pulls along the chords (`modes_model_geometry`), and the
tensions of a statics without bending or torsion, with that linearisation
(`tension_without_bending_n`, `modes_model_geometry_chord_tensions`):
docs/model.md describes gwsus's statics and linearisation that way.

Usage:
    python3 hessian.py                   # both variants, writes hessian_modes.json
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
VARIANTS = [("steel", "two_stage.toml"), ("stiff", "two_stage_stiff.toml")]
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
            wires.append(wire)
    return bodies, wires, gravity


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
        # clamp directions: the model-geometry chord n0 carried by each end's
        # body, R n0; b = e x (R n0) = e x n0 + e x ((R - I) n0), where
        # e x n0 = delta x n0 / l because d0 is along n0
        n0 = w["n0"]
        en0 = np.cross(delta, n0) / length
        b_top = en0 + np.cross(e, r_top @ n0)
        b_bot = en0 + np.cross(e, r_bot @ n0)
        v = v + 0.5 * k22 * (b_top @ b_top + b_bot @ b_bot) + k24 * (b_top @ b_bot)
        # twist: R_top R_bot^T - I = r_top + r_bot^T + r_top r_bot^T
        # (R_bot^T = I + r_bot^T), its rotation vector projected on the chord
        tau = e @ vee_asym(r_top + r_bot.T + r_top @ r_bot.T)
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


def solve(bodies, wires, gravity, step, bending=True, stretched=True):
    """Equilibrium (Newton, fixed point on T and the chord lengths l) and the
    Hessian there. With bending=False the statics leaves the bending and
    torsion out (each wire pulls along its chord), a diagnostic only; with
    stretched=False the bending and torsion coefficients use L0 (the
    earlier reference, a diagnostic)."""
    n = 6 * len(bodies)
    q = np.zeros(n)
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
            q = q - dq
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


def modes(k, bodies):
    mdiag = np.concatenate([np.concatenate([[b["m"]] * 3, b["I"]]) for b in bodies])
    s = 1.0 / np.sqrt(mdiag)
    lam, vec = np.linalg.eigh(k * np.outer(s, s))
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
    f = np.array([m["frequency_hz"] for m in modes(k, bodies)])
    # diagnostic: the same energy linearised at the model geometry (q = 0)
    # with the equilibrium tensions as constant pulls along the chords (the
    # coefficients at the unstretched length: nothing is stretched there)
    args_model = (bodies, wires, [coefficients(w, ti) for w, ti in zip(wires, t)], gravity)
    k_model = hessian(np.zeros(len(q)), step, *args_model, list(t))
    modes_model = modes(k_model, bodies)
    # diagnostic: the earlier reference, the Hessian at the equilibrium with
    # the bending and torsion coefficients at L0
    k_l0 = solve(bodies, wires, gravity, step, stretched=False)[2]
    modes_l0 = modes(k_l0, bodies)
    # diagnostic: the tensions of a statics without bending (chord pulls only),
    # and the model-geometry linearisation with them
    t_chord = solve(bodies, wires, gravity, step, bending=False)[1]
    args_chord = (bodies, wires, [coefficients(w, ti) for w, ti in zip(wires, t_chord)], gravity)
    modes_chord = modes(hessian(np.zeros(len(q)), step, *args_chord, list(t_chord)), bodies)
    f_half = np.array([m["frequency_hz"] for m in modes(k_half, bodies)])
    zero = np.zeros(len(q))
    area = section_props(wires[0])[0]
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
        "modes": modes(k, bodies),
        "modes_model_geometry": modes_model,
        "modes_unstretched_coefficients": modes_l0,
        "modes_model_geometry_chord_tensions": modes_chord,
    }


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
