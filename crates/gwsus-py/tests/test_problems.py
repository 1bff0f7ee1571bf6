"""Element problems, loss, cryo and the material table from Python (issue
13 item 2): every example element file against ``gwsus modes FILE --json``
and ``gwsus violin-noise FILE --json`` to 1e-12, loss and cryo against
their commands, and independent physics: the violin modes of a clamped
fibre against the stiff-string closed form, the thermoelastic peak of a
fibre against Zener's 2.16 kappa / (rho C d^2), the cryo radius put back
into the heat balance of thesis eq. 2.11."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Dict, List

import numpy as np
import pytest

import gwsus
from conftest import ROOT, assert_close_seq, assert_close_tree, cli_json, close, run_cli

ELEMENT_FILES = sorted(p.name for p in (ROOT / "examples" / "elements").glob("*.toml"))
FIBRE = "examples/elements/table-3.2-fused-silica-fibre.toml"
G_N = 9.80665


@pytest.fixture(params=ELEMENT_FILES)
def element_file(request: Any) -> str:
    return f"examples/elements/{request.param}"


def mode_rows(modes: List[gwsus.ElementMode]) -> List[Dict[str, Any]]:
    keys = ["index", "frequency_hz", "motion", "direction", "dilution", "loss_angle", "q",
            "end_amplitude_sq_per_kg"]
    return [{k: getattr(m, k) for k in keys} for m in modes]


def test_element_modes_equal_the_cli(element_file: str) -> None:
    p = gwsus.ElementProblem.from_toml(element_file)
    cli = cli_json(["modes", element_file])
    assert cli["modes"], element_file
    assert_close_tree(mode_rows(p.modes(5000.0)), cli["modes"], element_file)


def test_element_noise_equals_the_cli(element_file: str) -> None:
    p = gwsus.ElementProblem.from_toml(element_file)
    n = p.thermal_noise("20, 300, 2000", end="bottom", direction="x")
    cli = cli_json(["violin-noise", element_file, "--freq", "20, 300, 2000"])
    assert close(n.temperature_k, cli["temperature_k"])
    assert_close_seq(n.frequency_hz, cli["frequency_hz"], "f")
    assert_close_seq(n.exact_m2_per_hz, cli["exact_m2_per_hz"], "exact")
    assert_close_seq(n.modal_m2_per_hz, cli["modal_m2_per_hz"], "modal")


def test_element_options_equal_the_cli() -> None:
    """`set` overrides, a motion filter, the top end and y direction."""
    f = "examples/elements/table-4.3-niobium-ribbon.toml"
    p = gwsus.ElementProblem.from_toml(f, set={"element.section[1].ribbon.thickness": "60 um"})
    cli = cli_json(["modes", f, "--set", 'element.section[1].ribbon.thickness="60 um"',
                    "--motion", "bending", "--fmax", "2000"])
    assert_close_tree(mode_rows(p.modes(2000.0, motion="bending")), cli["modes"], f)
    n = p.thermal_noise([100.0, 700.0], end="top", direction="y", fmax_hz=3000.0)
    cli = cli_json(["violin-noise", f, "--set", 'element.section[1].ribbon.thickness="60 um"',
                    "--freq", "100,700", "--end", "top", "--direction", "y", "--fmax", "3000"])
    assert_close_seq(n.exact_m2_per_hz, cli["exact_m2_per_hz"], "exact")
    assert_close_seq(n.modal_m2_per_hz, cli["modal_m2_per_hz"], "modal")


def test_element_builder_equals_the_file() -> None:
    """The typed builder gives the file's problem, number for number."""
    built = gwsus.ElementProblem(
        "table-3.2-fibre", [gwsus.Section.fibre(0.40, "fused-silica", 236e-6)],
        load=7.4, top="clamped", bottom="clamped",
    )
    loaded = gwsus.ElementProblem.from_toml(FIBRE)
    assert built.tension_n == loaded.tension_n and built.length_m == loaded.length_m
    assert mode_rows(built.modes(3000.0)) == mode_rows(loaded.modes(3000.0))
    assert built.name == "table-3.2-fibre" and built.n_sections == 1


def test_clamped_fibre_violin_modes_follow_the_stiff_string() -> None:
    """A uniform fibre clamped at both ends under tension T: the violin
    modes of the stiff string, f_n = n/(2L) sqrt(T/mu) (1 + 2 e +
    (4 + n^2 pi^2 / 2) e^2) with e = sqrt(E I / T) / L (Fletcher and
    Rossing; thesis sec. 3.3), and the dilution 2 e (1 + n^2 pi^2 e / 2)
    to first order (Gonzalez and Saulson 1994)."""
    fs = gwsus.materials()["fused-silica"]
    r, length, mass = 150e-6, 0.5, 4.0
    p = gwsus.ElementProblem("f", [gwsus.Section.fibre(length, "fused-silica", r)], load=mass)
    tension = mass * G_N
    assert close(p.tension_n, tension)
    mu = fs.density_kg_m3 * math.pi * r**2
    e = math.sqrt(fs.youngs_modulus_pa * math.pi * r**4 / 4 / tension) / length
    violins = [m for m in p.modes(1800.0, motion="bending") if m.direction == "x"]
    assert len(violins) >= 3
    for n, m in enumerate(violins[:3], start=1):
        want = n / (2 * length) * math.sqrt(tension / mu) * (1 + 2 * e + (4 + n**2 * math.pi**2 / 2) * e**2)
        assert abs(m.frequency_hz / want - 1) < 2e-5, (n, m.frequency_hz, want)
        assert abs(m.dilution / (2 * e * (1 + n**2 * math.pi**2 * e / 2)) - 1) < 0.02, (n, m.dilution)
        assert m.q is not None and math.isclose(m.q, 1 / m.loss_angle)


def test_element_errors_name_the_field(tmp_path: Path) -> None:
    bad = '[element]\nload = "7 kg"\n[[element.section]]\nlength = "-0.4 m"\nmaterial = "fused-silica"\nfibre = { radius = "236 um" }\n'
    with pytest.raises(gwsus.ModelError, match="length") as e:
        gwsus.ElementProblem.from_toml(bad)
    assert e.value.field is not None and "length" in e.value.field
    f = tmp_path / "bad.toml"
    f.write_text(bad)
    with pytest.raises(gwsus.ModelError) as e:
        gwsus.ElementProblem.from_toml(f)
    cli = run_cli(["modes", str(f)], check=False)
    assert cli.returncode != 0 and cli.stderr.strip() == f"error: {e.value}"
    with pytest.raises(FileNotFoundError):
        gwsus.ElementProblem.from_toml(tmp_path / "missing.toml")
    with pytest.raises(gwsus.ModelError, match="nosuch"):
        gwsus.ElementProblem("f", [gwsus.Section.fibre(0.4, "nosuch", 1e-4)], load=1.0)
    with pytest.raises(gwsus.ModelError, match="top"):
        gwsus.ElementProblem("f", [gwsus.Section.fibre(0.4, "fused-silica", 1e-4)], load=1.0, top="glued")
    with pytest.raises(gwsus.ModelError, match="table-3.2-fused-silica-fibre.toml"):
        gwsus.ElementProblem.from_toml(FIBRE, set={"element.nosuch": "1"})
    p = gwsus.ElementProblem.from_toml(FIBRE)
    with pytest.raises(gwsus.ModelError, match="motion"):
        p.modes(100.0, motion="wobble")


# ---------------------------------------------------------------- loss

LOSS_CASES = [
    (dict(material="fused-silica", fibre_radius=200e-6),
     ["--material", "fused-silica", "--fibre-radius", "200 um"]),
    (dict(material="niobium", ribbon_thickness=50e-6, ribbon_width=5e-3, elements=4, motion="bending-width"),
     ["--material", "niobium", "--ribbon-thickness", "50 um", "--ribbon-width", "5 mm",
      "--elements", "4", "--motion", "bending-width"]),
    (dict(material="fused-silica", tube_outer_radius=1e-3, tube_wall=100e-6, motion="torsion"),
     ["--material", "fused-silica", "--tube-outer-radius", "1 mm", "--tube-wall", "100 um",
      "--motion", "torsion"]),
    (dict(material="sapphire", temperature=20.0, fibre_radius=1e-3, tension=50.0, motion="axial"),
     ["--material", "sapphire", "--temperature", "20 K", "--fibre-radius", "1 mm",
      "--tension", "50 N", "--motion", "axial"]),
    (dict(material="fused-silica", ribbon_thickness=100e-6, ribbon_width=2e-3, tension=30.0),
     ["--material", "fused-silica", "--ribbon-thickness", "100 um", "--ribbon-width", "2 mm",
      "--tension", "30 N"]),
]


@pytest.mark.parametrize("py,cli", LOSS_CASES)
def test_loss_equals_the_cli(py: Dict[str, Any], cli: List[str]) -> None:
    freq = "1:40:3000"
    r = gwsus.loss(freq_hz=freq, **py)
    c = cli_json(["loss", *cli, "--freq", freq])
    cols = ("frequency_hz", "bulk", "surface", "thermoelastic", "total")
    rest = {k: v for k, v in c.items() if k not in cols}
    assert_close_tree({k: r[k] for k in rest}, rest, "loss")
    for k in cols:
        assert_close_seq(r[k], c[k], k)


def test_fibre_thermoelastic_peak_and_bulk_loss() -> None:
    """A round fibre: the thermoelastic peak at f = 2.16 kappa / (rho C d^2)
    (Zener; thesis eq. 2.9), the bulk loss the material's, the total the
    sum of the three."""
    d = 400e-6
    fs = gwsus.materials()["fused-silica"]
    r = gwsus.loss("fused-silica", [10.0, 1000.0], fibre_radius=d / 2)
    want = 2.16 * fs.thermal_conductivity_w_per_m_k / (fs.density_kg_m3 * fs.specific_heat_j_per_kg_k * d**2)
    assert abs(r["thermoelastic_peak_hz"] / want - 1) < 2e-3, (r["thermoelastic_peak_hz"], want)
    assert np.all(r["bulk"] == fs.loss_bulk)
    assert np.allclose(r["total"], r["bulk"] + r["surface"] + r["thermoelastic"], rtol=1e-14)


def test_loss_errors_name_the_argument() -> None:
    with pytest.raises(gwsus.ModelError, match="material") as e:
        gwsus.loss("unobtainium", 10.0, fibre_radius=1e-4)
    assert e.value.field == "material"
    with pytest.raises(gwsus.ModelError, match="give one shape"):
        gwsus.loss("fused-silica", 10.0)
    with pytest.raises(gwsus.ModelError, match="breaking strength"):
        gwsus.loss("fused-silica", 10.0, fibre_radius=10e-6, tension=100.0)
    with pytest.warns(UserWarning, match="working stress"):
        gwsus.loss("fused-silica", 10.0, fibre_radius=100e-6, tension=40.0)


# ---------------------------------------------------------------- cryo

CRYO = dict(absorbed_power=0.5, mirror_temperature=20.0, bath_temperature=4.0, length=0.25,
            mirror_radius=0.14, mirror_thickness=0.12, elements=4)
CRYO_CLI = ["--absorbed-power", "0.5 W", "--mirror-temperature", "20 K", "--bath-temperature",
            "4 K", "--length", "250 mm", "--mirror-radius", "140 mm", "--mirror-thickness",
            "120 mm", "--elements", "4"]


@pytest.mark.parametrize("material", ["sapphire", "silicon"])
def test_cryo_equals_the_cli(material: str) -> None:
    assert_close_tree(gwsus.cryo(material, **CRYO), cli_json(["cryo", "--material", material, *CRYO_CLI]), "cryo")


def test_cryo_radius_balances_the_heat() -> None:
    """Thesis eq. 2.11: the absorbed power leaves through N fibres of
    radius r (N kappa pi r^2 / L) and by radiation (4 sigma T0^3 A, A the
    mirror's surface) across T_m - T_0."""
    r = gwsus.cryo("sapphire", **CRYO)
    kappa = gwsus.materials(temperature=20.0)["sapphire"].thermal_conductivity_w_per_m_k
    sigma = 5.670374419e-8
    a = 2 * math.pi * 0.14**2 + 2 * math.pi * 0.14 * 0.12
    g = 4 * kappa * math.pi * r["fibre_radius_m"] ** 2 / 0.25 + 4 * sigma * 4.0**3 * a
    assert abs(g * (20.0 - 4.0) / 0.5 - 1) < 1e-12
    with pytest.raises(gwsus.ModelError, match="bath_temperature"):
        gwsus.cryo("sapphire", **{**CRYO, "bath_temperature": 30.0})


# ---------------------------------------------------------------- materials

def test_material_table_equals_the_cli() -> None:
    table = gwsus.materials()
    cli = cli_json(["materials"])
    names = list(dict.fromkeys(m["name"] for m in cli))
    assert list(table) == names
    for name, m in table.items():
        row = next(x for x in cli if x["name"] == name)  # the default entry comes first
        assert isinstance(m, gwsus.Material)
        assert_close_tree({k: getattr(m, k) for k in row}, row, name)
        assert close(m.shear_modulus_pa, m.youngs_modulus_pa / (2 * (1 + m.poisson_ratio)))
    cold = gwsus.materials(temperature=20.0)
    assert cold and all(m.temperature_k == 20.0 for m in cold.values())
    assert set(cold) == {m["name"] for m in cli if m["temperature_k"] == 20.0}


# ---------------------------------------------------------------- docs

DOC_SECTIONS = ["Element problems", "Loss, cryo and materials", "Electrostatics",
                "Monte Carlo and optimisation"]


def doc_blocks(section: str) -> List[str]:
    text = (ROOT / "docs" / "python.md").read_text()
    body = text.split(f"\n## {section}\n", 1)[1].split("\n## ", 1)[0]
    return [b.split("```", 1)[0] for b in body.split("```python\n")[1:]]


@pytest.mark.parametrize("section", DOC_SECTIONS)
def test_docs_worked_examples_print_what_they_say(section: str, capsys: Any) -> None:
    """Each worked example of docs/python.md's sections on these bindings
    prints exactly its `# ` comment lines."""
    blocks = doc_blocks(section)
    assert blocks, section
    for code in blocks:
        want = [ln[2:] for ln in code.splitlines() if ln.startswith("# ")]
        assert want, code
        exec(compile(code, f"docs/python.md ({section})", "exec"), {})
        got = capsys.readouterr().out.splitlines()
        assert got == want, (section, got, want)
