"""Control from Python (issue 13 item 2): the filter library, margins and
the loop analysis (``gwsus.FeedbackLoop``), against closed forms and
against ``gwsus loop --json`` on the thesis loop."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest

import gwsus
from conftest import assert_close_seq, cli_json, close
from gwsus import filters


def test_filters_are_their_closed_forms() -> None:
    # integrator: unity gain at f_unity, -90 degrees
    h = complex(filters.integrator(2.0).eval([2.0])[0])
    assert abs(abs(h) - 1.0) < 1e-15 and abs(cmath.phase(h) + math.pi / 2) < 1e-15
    # lead-lag (1 + a T s)/(1 + T s): maximum lead asin((a-1)/(a+1)) at
    # w = 1/(T sqrt(a)) (thesis Table 5.3: a = 5, T = 0.71 s)
    a, t = 5.0, 0.71
    f = 1.0 / (2 * math.pi * t * math.sqrt(a))
    ph = cmath.phase(complex(filters.lead_lag(a, t).eval([f])[0]))
    assert abs(ph - math.asin((a - 1) / (a + 1))) < 1e-12
    # three real poles at 10 Hz, unit DC gain: (1/sqrt 2)^3 at 10 Hz
    assert abs(abs(filters.lowpass(10.0, 3).eval([10.0])[0]) - 2 ** -1.5) < 1e-15
    # Butterworth order 4: |H|^2 = 1/(1 + (f/fc)^8)
    for fk in (50.0, 100.0, 200.0):
        g = abs(filters.butterworth(4, 100.0).eval([fk])[0])
        assert abs(g * g * (1 + (fk / 100.0) ** 8) - 1.0) < 1e-12, fk
    # a resonance of Q 20 at 3 Hz: |H(f0)| = Q, unit DC gain
    r = filters.resonance(3.0, 20.0)
    assert abs(abs(r.eval([3.0])[0]) / 20.0 - 1.0) < 1e-12
    assert abs(r.dc_gain() - 1.0) < 1e-15
    # series is the product
    fs = np.array([0.1, 1.0, 10.0])
    ab = (filters.lead_lag(a, t) * filters.lowpass(10.0, 3)).eval(fs)
    assert np.allclose(ab, filters.lead_lag(a, t).eval(fs) * filters.lowpass(10.0, 3).eval(fs), rtol=1e-14)


def test_filter_errors_name_the_parameter() -> None:
    with pytest.raises(gwsus.ModelError, match="f_unity_hz"):
        filters.integrator(-1.0)


def test_integrator_loop_margins_and_noise_are_closed_forms() -> None:
    """L = w_c/s: unity gain at w_c/2 pi, 90 degrees of phase margin; white
    noise a through the sensitivity integrates to
    a^2 [(f2 - f1) - f_c (atan(f2/f_c) - atan(f1/f_c))]."""
    wc = 20.0
    fc = wc / (2 * math.pi)
    plant = gwsus.Zpk([], [0.0], wc)
    m = gwsus.margins(plant)
    assert len(m["crossings"]) == 1
    assert close(m["crossings"][0]["ugf_hz"], fc, 1e-9)
    assert abs(m["crossings"][0]["phase_margin_deg"] - 90.0) < 1e-6
    f1, f2, a = 0.01, 100.0, 3e-9
    loop = gwsus.FeedbackLoop(
        "integrator",
        plant,
        filters.gain(1.0),
        grid_hz=list(np.logspace(math.log10(f1), math.log10(f2), 200)),
        noises=[gwsus.NoiseSource("white", ([1e-3, 1e3], [a, a]), path="sensitivity")],
    )
    r = loop.analyse()
    n = r["noises"][0]
    want = math.sqrt(a * a * ((f2 - f1) - fc * (math.atan(f2 / fc) - math.atan(f1 / fc))))
    assert abs(n["rms_closed"] / want - 1.0) < 1e-6  # POWER_REL_TOL/2 of the library
    assert n["integration"] == "adaptive"
    assert r["open_loop"].dtype == np.complex128 and len(r["open_loop"]) == 200
    w = 2 * math.pi * r["frequency_hz"]
    assert np.allclose(r["open_loop"], wc / (1j * w), rtol=1e-12)


def test_thesis_local_horizontal_loop_in_python_equals_the_cli() -> None:
    """Thesis Tables 5.2 and 5.3, written with gwsus.filters, against
    `gwsus loop examples/control/local_horizontal.toml --json`."""
    pairs = [
        (-0.0098, 0.1977), (-0.0301, 0.6051), (-0.0879, 3.8896), (-0.0102, 5.8974),
        (-0.1978, 8.4753), (-0.2685, 12.429), (-0.0364, 14.164), (-1.3216, 52.900),
        (-0.8490, 61.220), (-1.6570, 66.429),
    ]
    poles = [complex(re, s * im) for re, im in pairs for s in (1, -1)]
    k = float(np.prod([-p for p in poles]).real)
    plant = gwsus.Zpk([], poles, k)
    h = (
        filters.gain(1.0)
        * filters.lead_lag(5.0, 0.71)
        * filters.thesis_notch(0.095, 10.0)
        * filters.thesis_notch(0.93, 30.0)
        * filters.lowpass(300.0, 5)
    )
    grid = list(np.logspace(-3, 2, 4000))
    r = gwsus.FeedbackLoop(
        "local", plant, h, grid_hz=grid, noises=[gwsus.NoiseSource("seismic", "urban")]
    ).analyse()
    cli = cli_json(["loop", "examples/control/local_horizontal.toml"])
    got, want = r["analysis"]["crossings"], cli["crossings"]
    assert len(got) == len(want)
    assert_close_seq([c["ugf_hz"] for c in got], [c["ugf_hz"] for c in want], "ugf_hz", 1e-10)
    assert_close_seq(
        [c["phase_margin_deg"] for c in got], [c["phase_margin_deg"] for c in want], "pm", 1e-10
    )
    # the thesis (sec. 5.4.1, fig. 5.12) reads off its plot "a unity gain
    # frequency of approximately 0.04Hz with phase margin close to 45°"
    # (gwsus: 0.049 Hz, 41.2 degrees)
    assert 0.035 < got[0]["ugf_hz"] < 0.055 and 35.0 < got[0]["phase_margin_deg"] < 50.0
    n, nc = r["noises"][0], cli["noise"][0]
    for key in ("rms_open", "rms_closed", "rms_velocity_closed"):
        assert close(n[key], nc[key], 1e-10), key


def test_a_sampled_plant_is_judged_by_nyquist_with_the_same_crossing() -> None:
    wc = 20.0
    f = np.logspace(-2, 2, 4000)
    sampled = (list(f), list(wc / (2j * math.pi * f)))
    r = gwsus.FeedbackLoop("sampled", sampled, open_loop_unstable_poles=0, origin_poles=1).analyse()
    c = r["analysis"]["crossings"]
    assert len(c) == 1 and abs(c[0]["ugf_hz"] / (wc / (2 * math.pi)) - 1.0) < 1e-4
    assert r["analysis"]["method"] == "nyquist"


def test_loop_errors_are_model_errors_naming_the_problem() -> None:
    sampled = ([1.0, 2.0], [1 + 0j, 1 + 0j])
    with pytest.raises(gwsus.ModelError, match="its own frequency grid"):
        gwsus.FeedbackLoop("x", sampled, grid_hz=[1.0, 2.0])
    with pytest.raises(gwsus.ModelError, match="path"):
        gwsus.NoiseSource("n", "urban", path="nowhere")
    with pytest.raises(gwsus.ModelError, match="given twice"):
        n = gwsus.NoiseSource("n", "urban")
        gwsus.FeedbackLoop("x", gwsus.Zpk([], [-1.0], 1.0), noises=[n, n])
