"""The controller filter library (``gwsus::control::filters``, thesis
Table 5.3 and sec. 5.5): each function returns a :class:`gwsus.Zpk` (s in
rad/s; frequencies in Hz, times in s). Chain them with ``a * b`` or
``a.series(b)``; the same filters as a loop file's ``[[filter]]`` types."""

from __future__ import annotations

from ._gwsus import (
    filter_butterworth as butterworth,
    filter_deemphasis as deemphasis,
    filter_elliptic as elliptic,
    filter_gain as gain,
    filter_integrator as integrator,
    filter_lead_lag as lead_lag,
    filter_lowpass as lowpass,
    filter_notch as notch,
    filter_resonance as resonance,
    filter_resonant_gain as resonant_gain,
    filter_thesis_notch as thesis_notch,
    filter_zeros_term as zeros_term,
)

__all__ = [
    "butterworth",
    "deemphasis",
    "elliptic",
    "gain",
    "integrator",
    "lead_lag",
    "lowpass",
    "notch",
    "resonance",
    "resonant_gain",
    "thesis_notch",
    "zeros_term",
]
