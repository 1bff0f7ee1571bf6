"""The Python package against the CLI's --json output on the example models
(examples/assembly/aigo.toml, aligo-quad.toml, aigo-chain.toml): modes,
transfer functions, thermal noise, state space, equilibrium and --set."""

from __future__ import annotations

import numpy as np

import gwsus
from conftest import REL, assert_close_seq, assert_close_tree, cli_json

FMAX_HZ = 1000.0
FREQ = "1:30:3000"
MODE_KEYS = [
    "index", "frequency_hz", "motion", "direction", "body", "element", "dof", "group",
    "energy_fraction", "loss_angle", "q", "dilution", "readout_effective_mass_kg",
]


def mode_rows(modes: list) -> list:
    return [{k: getattr(m, k) for k in MODE_KEYS} for m in modes]


def test_modes_match_cli(model: str) -> None:
    cli = cli_json(["modes", model, "--fmax", str(FMAX_HZ)])
    py = gwsus.Assembly.from_toml(model).modes(FMAX_HZ)
    assert len(py) > 0
    # the CLI omits `element` for body modes
    rows = [{k: r.get(k) for k in MODE_KEYS} for r in cli["modes"]]
    assert_close_tree(mode_rows(py), rows, "modes")


def test_statespace_eigenvalues_are_the_modes(model: str) -> None:
    # Independent of the CLI: numpy's eigenvalues of the lumped A are
    # +-i w_n of the massless-element model, whose modes() come from
    # Wittrick-Williams bisection on D(w). Tolerance 1e-8 relative: the
    # bisection's convergence, not round-off, limits the agreement.
    asm = gwsus.Assembly.from_toml(model, set={"model.elements": "massless"})
    ss = asm.statespace()
    w = np.linalg.eigvals(ss.a)
    f_ss = np.sort(np.abs(w.imag[w.imag > 0]) / (2 * np.pi))
    f_modes = np.array([m.frequency_hz for m in asm.modes(f_ss.max() * 1.01)])
    assert len(f_modes) == len(f_ss) == asm.n_dof
    np.testing.assert_allclose(f_modes, f_ss, rtol=1e-8)
    for m in asm.modes(f_ss.max() * 1.01):
        assert m.shape.shape == (asm.n_dof,) and np.any(m.shape != 0.0)


def test_transfer_matches_cli(model: str) -> None:
    asm = gwsus.Assembly.from_toml(model)
    for drive, probe in [("ground.L", "readout"), ("tm.L", "tm.P"), ("tm@0,0,30mm.x", "tm.L")]:
        cli = cli_json(["tf", model, "--from", drive, "--to", probe, "--freq", FREQ])
        h = asm.transfer(drive, probe, FREQ)
        assert h.dtype == np.complex128
        assert_close_seq(h.real, cli["re"], f"{drive}->{probe} re")
        assert_close_seq(h.imag, cli["im"], f"{drive}->{probe} im")
        # an explicit array gives the same as the spec string
        h2 = asm.transfer(drive, probe, np.array(cli["frequency_hz"]))
        assert np.array_equal(h, h2)


def test_noise_matches_cli(model: str) -> None:
    cli = cli_json(["noise", model, "--freq", FREQ])
    asm = gwsus.Assembly.from_toml(model)
    total = asm.thermal_noise(FREQ)
    assert_close_seq(total, cli["total_m_per_rthz"], "total")
    s = asm.thermal_noise(FREQ, breakdown=True)
    assert isinstance(s, gwsus.NoiseSpectrum)
    assert_close_seq(s.frequency_hz, cli["frequency_hz"], "frequency_hz")
    assert_close_seq(s.total, cli["total_m_per_rthz"], "total")
    for key in ["by_element", "by_mechanism", "by_motion"]:
        got = getattr(s, key)
        assert list(got) == [t["name"] for t in cli[key]], key
        for t in cli[key]:
            assert_close_seq(got[t["name"]], t["asd_m_per_rthz"], f"{key}.{t['name']}")


def test_statespace_matches_cli(model: str) -> None:
    cli = cli_json(["statespace", model])
    ss = gwsus.Assembly.from_toml(model).statespace()
    assert (ss.states, ss.inputs, ss.outputs) == (cli["states"], cli["inputs"], cli["outputs"])
    for k in "abcd":
        m = getattr(ss, k)
        ref = np.array(cli[k], dtype=float).reshape(m.shape)
        assert m.shape == (
            len(cli["states"] if k in "ab" else cli["outputs"]),
            len(cli["states"] if k in "ac" else cli["inputs"]),
        ), k
        assert_close_seq(m.ravel(), ref.ravel(), k)


def test_equilibrium_matches_cli(model: str) -> None:
    # `gwsus statespace` reports the massless-wire model's equilibrium (its
    # lumped model is built with massless members whatever the file says)
    cli = cli_json(["statespace", model])
    asm = gwsus.Assembly.from_toml(model, set={"model.elements": "massless"})
    assert_close_tree(asm.equilibrium(), cli["equilibrium"], "equilibrium")


def test_set_overrides_match_cli() -> None:
    model = "examples/assembly/aigo.toml"
    cli = cli_json(["modes", model, "--fmax", "500", "--set", 'element.ribbon.thickness="50 um"',
                    "--set", "model.elements=massless"])
    asm = gwsus.Assembly.from_toml(
        model, set={"element.ribbon.thickness": "50 um", "model.elements": "massless"})
    rows = [{k: r.get(k) for k in MODE_KEYS} for r in cli["modes"]]
    assert_close_tree(mode_rows(asm.modes(500.0)), rows, "modes")
    # and the override changed something: the unmodified model differs
    plain = gwsus.Assembly.from_toml(model).modes(500.0)
    assert len(plain) != len(rows) or abs(plain[0].frequency_hz - rows[0]["frequency_hz"]) > 1e-6


def test_text_and_path_load_the_same_model() -> None:
    from conftest import ROOT
    path = ROOT / "examples/assembly/aigo-chain.toml"
    a = gwsus.Assembly.from_toml(path)  # os.PathLike
    b = gwsus.Assembly.from_toml(path.read_text())
    fa = [m.frequency_hz for m in a.modes(FMAX_HZ)]
    fb = [m.frequency_hz for m in b.modes(FMAX_HZ)]
    assert fa == fb and a.name == b.name


def test_materials_match_cli() -> None:
    # the native list (every entry); gwsus.materials() is the table by name
    # (tests/test_problems.py)
    assert_close_tree(gwsus._gwsus.materials(), cli_json(["materials"]), "materials")
    cold = gwsus._gwsus.materials(temperature=20.0)
    assert cold and all(m["temperature_k"] == 20.0 for m in cold)


def test_rel_is_strict() -> None:
    # guard against a loosened tolerance creeping in
    assert REL <= 1e-12
