"""The builder, errors, panics, the GIL and the control types."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np
import pytest

import gwsus
from conftest import assert_close_seq, assert_close_tree, cli_json, run_cli

AIGO = "examples/assembly/aigo.toml"


def aigo_built() -> gwsus.Assembly:
    """examples/assembly/aigo.toml, written with the builder."""
    return (
        gwsus.Assembly.builder("AIGO test mass on four niobium ribbons", temperature=300.0)
        .body(gwsus.Body("tm", mass=4.2, shape=gwsus.Cylinder(0.15, 0.06, axis="x"), material="sapphire"))
        .element(
            gwsus.Element(
                "ribbon",
                top=gwsus.End.ground((0.005, 0.075, 0.3)),
                bottom=gwsus.End.body("tm", (0.005, 0.075, 0.0)),
                sections=[gwsus.Section.ribbon(0.3, "niobium", 25e-6, 3e-3, thin_along="x")],
                mirror="xy",
            )
        )
        .readout(gwsus.Readout("tm", spot=(-0.03, 0.0, 0.0), beam=(1.0, 0.0, 0.0)))
        .build()
    )


def test_version() -> None:
    # the crate's version (workspace Cargo.toml), the same as `gwsus --version`
    cli = run_cli(["--version"]).stdout.split()[-1]
    assert gwsus.__version__ == cli


def test_builder_aigo_equals_file_and_cli() -> None:
    # The file's values are "5 mm", "25 um", ...: the file side converts
    # units, the builder side takes SI floats; 1e-12 allows the last-bit
    # differences of "25 um" -> 2.5e-5 against the literal 25e-6.
    built = aigo_built()
    cli = cli_json(["modes", AIGO, "--fmax", "1000"])
    keys = ["frequency_hz", "loss_angle", "q", "dilution", "energy_fraction", "readout_effective_mass_kg"]
    bm = built.modes(1000.0)
    assert [m.motion for m in bm] == [r["motion"] for r in cli["modes"]]
    assert [m.element for m in bm] == [r.get("element") for r in cli["modes"]]
    for k in keys:
        assert_close_seq([getattr(m, k) or 0.0 for m in bm],
                         [r[k] or 0.0 for r in cli["modes"]], k)
    f = "1:30:3000"
    noise = cli_json(["noise", AIGO, "--freq", f])
    s = built.thermal_noise(f, breakdown=True)
    assert_close_seq(s.total, noise["total_m_per_rthz"], "noise total")
    for t in noise["by_element"]:
        assert_close_seq(s.by_element[t["name"]], t["asd_m_per_rthz"], t["name"])
    tf = cli_json(["tf", AIGO, "--from", "ground.L", "--to", "readout", "--freq", f])
    h = built.transfer("ground.L", "readout", f)
    assert_close_seq(h.real, tf["re"], "re")
    assert_close_seq(h.imag, tf["im"], "im")
    ss = cli_json(["statespace", AIGO])
    bss = built.statespace()
    assert_close_seq(bss.a.ravel(), np.ravel(ss["a"]), "A")
    assert_close_seq(bss.b.ravel(), np.ravel(ss["b"]), "B")
    assert built.n_dof == 6 and built.dof_names[0] == "tm.L"


def test_builder_spring_blade_and_points() -> None:
    # A body on one fibre with a top blade, plus a soft 6x6 spring to
    # ground: the vertical (bounce) mode is the closed form
    # f = sqrt(k_series / m) / 2 pi with k_series = (k_blade^-1 + k_fibre^-1)^-1
    # plus the spring's z stiffness, for a massless fibre.
    m, L, r = 1.0, 0.5, 2e-4
    e_si = gwsus.materials()["fused-silica"].youngs_modulus_pa
    k_fibre = e_si * np.pi * r**2 / L
    k_blade, k_z = 2000.0, 50.0
    asm = (
        gwsus.Assembly.builder("bob", elements="massless")
        .body(gwsus.Body("bob", mass=m, inertia=(1e-3, 1e-3, 1e-3), points={"top": (0.0, 0.0, 0.0)}))
        .ground_point("hang", (0.0, 0.0, L))
        .element(gwsus.Element("fibre", gwsus.End.point("ground", "hang"), gwsus.End.point("bob", "top"),
                               [gwsus.Section.fibre(L, "fused-silica", r)],
                               blade=gwsus.Blade(k_blade, loss=1e-4)))
        .spring(gwsus.Spring("soft", gwsus.End.ground((0.0, 0.0, 0.0)), gwsus.End.body("bob", (0.0, 0.0, 0.0)),
                             diagonal=[1.0, 1.0, k_z, 1e-3, 1e-3, 1e-3], loss=gwsus.SpringLoss.viscous(1e-3, 10.0)))
        .readout(gwsus.Readout("bob"))
        .build()
    )
    k = 1.0 / (1.0 / k_blade + 1.0 / k_fibre) + k_z
    f_z = np.sqrt(k / m) / (2 * np.pi)
    vert = [x for x in asm.modes(100.0) if x.dof == "V"]
    assert len(vert) == 1
    # 1e-6: the tension's own (geometric) stiffness is zero along the wire
    # axis, so only bisection tolerance separates the two
    assert vert[0].frequency_hz == pytest.approx(f_z, rel=1e-6)
    assert "soft" in asm.thermal_noise([10.0], breakdown=True).by_element


def test_malformed_model_file_raises_model_error_naming_the_field(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(Path(AIGO).read_text().replace('mass = "4.2 kg"', 'mass = "-4.2 kg"'))
    with pytest.raises(gwsus.ModelError) as e:
        gwsus.Assembly.from_toml(str(bad))
    cli = run_cli(["modes", str(bad)], check=False)
    assert cli.returncode != 0
    assert cli.stderr.strip() == f"error: {e.value}"
    assert e.value.field == "body.tm.mass"
    assert isinstance(e.value, ValueError)


def test_unknown_key_is_a_parse_error_with_the_cli_message(tmp_path: Path) -> None:
    bad = tmp_path / "typo.toml"
    bad.write_text(Path(AIGO).read_text().replace('mass = "4.2 kg"', 'mas = "4.2 kg"'))
    with pytest.raises(gwsus.ModelParseError) as e:
        gwsus.Assembly.from_toml(bad)
    assert "unknown field `mas`" in str(e.value)
    cli = run_cli(["modes", str(bad)], check=False).stderr.strip()
    assert cli == f"error: {e.value}".strip()


def test_bad_set_names_the_set() -> None:
    with pytest.raises(gwsus.ModelError) as e:
        gwsus.Assembly.from_toml(AIGO, set={"element.ribbon.thicknes": "50 um"})
    cli = run_cli(["modes", AIGO, "--set", "element.ribbon.thicknes=50 um"], check=False)
    assert cli.stderr.strip() == f"error: {e.value}"
    assert e.value.field is not None and e.value.field.startswith("--set element.ribbon.thicknes")


def test_builder_error_names_the_field() -> None:
    with pytest.raises(gwsus.ModelError) as e:
        gwsus.Assembly.builder("x").body(gwsus.Body("tm")).build()
    assert str(e.value) == "body.tm.mass: missing: give `mass`, or `shape` and `material`"
    assert e.value.field == "body.tm.mass"
    with pytest.raises(gwsus.ModelError, match="axis"):
        gwsus.Cylinder(0.1, 0.1, axis="w")
    with pytest.raises(gwsus.ModelError, match="elements"):
        gwsus.Assembly.builder("x", elements="rigid")


def test_bad_drive_and_freq_match_cli_messages() -> None:
    asm = gwsus.Assembly.from_toml(AIGO)
    with pytest.raises(gwsus.ModelError) as e:
        asm.transfer("nobody.L", "readout", 10.0)
    cli = run_cli(["tf", AIGO, "--from", "nobody.L", "--to", "readout", "--freq", "10"], check=False)
    assert cli.stderr.strip() == f"error: {e.value}"
    with pytest.raises(gwsus.ModelError) as e:
        asm.thermal_noise("1:0:5")
    cli = run_cli(["noise", AIGO, "--freq", "1:0:5"], check=False)
    # the CLI names its flag first (issue 15: errors name the flag), then
    # the same message as the library
    assert cli.stderr.strip() == f'error: --freq "1:0:5": {e.value}'
    assert e.value.field == "freq"
    with pytest.raises(gwsus.ModelError, match="freq_hz"):
        asm.thermal_noise([[1.0, 2.0]])
    with pytest.raises(gwsus.ModelError):
        asm.modes(-1.0)


def test_missing_file_is_file_not_found() -> None:
    with pytest.raises(FileNotFoundError):
        gwsus.Assembly.from_toml("no/such/model.toml")


def test_panic_becomes_internal_error() -> None:
    with pytest.raises(gwsus.InternalError, match="deliberate test panic"):
        gwsus._gwsus._panic_for_test()  # type: ignore[attr-defined]


def test_gil_is_released_during_a_long_call() -> None:
    # While a worker thread is inside one library call, the main thread
    # must keep running Python code. With the GIL held it could not execute
    # a bytecode until the call returned: no tick would fall inside the
    # call's interval. The grid grows until one call lasts > 0.1 s (the
    # release build is much faster than the dev one).
    asm = gwsus.Assembly.from_toml("examples/assembly/aligo-quad.toml")
    ticks: list = []
    calls: list = []
    done = threading.Event()

    def work() -> None:
        n = 2000
        while True:
            t0 = time.perf_counter()
            asm.thermal_noise(f"1:{n}:5000")
            t1 = time.perf_counter()
            calls.append((t0, t1))
            if t1 - t0 > 0.1 or n >= 10_000_000:
                break
            n *= 4
        done.set()

    th = threading.Thread(target=work)
    th.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    th.join()
    t0, t1 = calls[-1]
    assert t1 - t0 > 0.1, "the call is too short to tell"
    inside = sum(1 for t in ticks if t0 < t < t1)
    assert inside >= 10, f"main thread ran {inside} times during a {t1 - t0:.3f} s call"


def test_zpk_eval_is_the_closed_form_and_matches_cli() -> None:
    text = 'zpk([1],[10;10],10,"n")'
    z = gwsus.foton_parse(text)
    f = np.array([1.0, 10.0, 100.0])
    # "n" plane: unit-DC factors, H = 10 (1 + i f/1) / (1 + i f/10)^2
    closed = 10 * (1 + 1j * f / 1.0) / (1 + 1j * f / 10.0) ** 2
    np.testing.assert_allclose(z.eval(f), closed, rtol=1e-13)
    cli = cli_json(["filter", text, "--freq", "1,10,100"])
    h = z.eval(f)
    assert_close_seq(h.real, cli["response"]["re"], "re")
    assert_close_seq(h.imag, cli["response"]["im"], "im")
    assert z.to_foton() == cli["foton"]["n"] and z.to_foton("s") == cli["foton"]["s"]
    assert z.gain == pytest.approx(cli["gain"], rel=1e-15)
    assert z.dc_gain() == pytest.approx(10.0, rel=1e-14)
    np.testing.assert_array_equal(z.zeros, [-2 * np.pi])
    # a round trip through the s-plane string is the same system
    z2 = gwsus.Zpk.from_foton(z.to_foton("s"))
    np.testing.assert_allclose(z2.eval(f), h, rtol=1e-13)
    z3 = gwsus.Zpk([-2 * np.pi], [-20 * np.pi, -20 * np.pi], z.gain)
    np.testing.assert_allclose(z3.eval(f), h, rtol=1e-13)


def test_zpk_errors() -> None:
    with pytest.raises(gwsus.FotonError):
        gwsus.foton_parse("zpk([1],[10")
    with pytest.raises(gwsus.FotonError, match="conjugate"):
        gwsus.Zpk([], [complex(-1, 1)], 1.0)
    with pytest.raises(gwsus.ModelError, match="plane"):
        gwsus.foton_parse('zpk([1],[10],1,"n")').to_foton("q")


def test_equilibrium_of_builder_is_plain_data() -> None:
    eq = aigo_built().equilibrium()
    ref = gwsus.Assembly.from_toml(AIGO).equilibrium()
    assert_close_tree(eq, ref, "equilibrium")
    # four vertical ribbons carry the mirror and their own weight; the
    # tension reported is the ribbon's mean (mid-length) tension, so
    # sum T = (m + 4 m_ribbon / 2) g
    rho = gwsus.materials()["niobium"].density_kg_m3
    m_ribbon = rho * 0.3 * 25e-6 * 3e-3
    t = [m["tension_n"] for m in eq["members"]]
    assert len(t) == 4
    assert sum(t) == pytest.approx((4.2 + 2 * m_ribbon) * 9.80665, rel=1e-9)
