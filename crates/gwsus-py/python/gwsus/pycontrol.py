"""Bridge to python-control (optional dependency: ``pip install control``).

- :func:`statespace_to_control` (``StateSpace.to_control()``): the lumped
  state space as a ``control.StateSpace`` with its port names, balanced by
  a diagonal similarity of powers of 2 (``scipy.linalg.matrix_balance``,
  exact in floating point: the transfer functions are unchanged to rounding).
- :func:`zpk_to_control` (``Zpk.to_control()``): a ``control.TransferFunction``
  with the same zeros, poles and leading gain (s in rad/s).
- ``Assembly.to_frd(freq_hz, inputs, outputs)``: the exact complex response
  of the model (violin modes included) as a ``control.FrequencyResponseData``
  on ``omega = 2 pi freq_hz``, built by :func:`frequency_response_data`.

Port names follow ``gwsus statespace``: inputs ``BODY.DOF`` (force along
x, y, z or torque about x, y, z: DOF L T V R P Y, x along the laser beam,
z vertical up) and ``ground.DOF`` (ground displacement), outputs
``BODY.DOF`` and ``readout``. All SI (N, N m, m, rad). python-control
reserves ``.`` in signal names for a subsystem's signals, so in its systems
``tm.L`` is spelled ``tm_L`` (:func:`port_name`).
"""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np


def _control() -> Any:
    try:
        import control  # type: ignore[import-untyped]  # optional dependency
    except ImportError as e:  # pragma: no cover - exercised without control
        raise ImportError(
            "gwsus's python-control bridge needs python-control: pip install control"
        ) from e
    return control


def port_name(name: str) -> str:
    """A gwsus port or state name as python-control accepts it: ``.``
    becomes ``_`` (``tm.L`` -> ``tm_L``; ``readout`` stays)."""
    return name.replace(".", "_")


def balance(
    a: np.ndarray, b: np.ndarray, c: np.ndarray
) -> "tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]":
    """Balance ``(A, B, C)`` by the diagonal similarity ``x = T z`` of
    ``scipy.linalg.matrix_balance`` (powers of 2, no permutation):
    returns ``(T^-1 A T, T^-1 B, C T, diag(T))``. The transfer function
    ``C (sI - A)^-1 B`` is unchanged; the rows and columns of A become
    comparable in norm, which the eigenvalue and frequency-response
    routines of python-control need for a suspension's mixed units (m and
    rad, kg and kg m^2)."""
    from scipy.linalg import matrix_balance  # type: ignore[import-untyped]

    ab, t = matrix_balance(a, permute=False, separate=True)
    scale = np.asarray(t[0], dtype=float)
    return ab, b / scale[:, None], c * scale[None, :], scale


def statespace_to_control(ss: Any, balanced: bool = True) -> Any:
    """A gwsus ``StateSpace`` as a ``control.StateSpace`` with the state,
    input and output names. With ``balanced`` (default) the states are
    scaled by powers of 2 (see :func:`balance`); state ``i`` is then the
    named state divided by ``T_ii``."""
    control = _control()
    a, b, c, d = (np.asarray(m, dtype=float) for m in (ss.a, ss.b, ss.c, ss.d))
    if balanced and a.shape[0] > 0:
        a, b, c, _ = balance(a, b, c)
    return control.ss(
        a,
        b,
        c,
        d,
        states=[port_name(n) for n in ss.states],
        inputs=[port_name(n) for n in ss.inputs],
        outputs=[port_name(n) for n in ss.outputs],
    )


def zpk_to_control(zeros: Sequence[complex], poles: Sequence[complex], gain: float) -> Any:
    """``k prod(s - z) / prod(s - p)`` (s in rad/s) as a
    ``control.TransferFunction``."""
    control = _control()
    return control.zpk(list(zeros), list(poles), gain)


def frequency_response_data(
    response: np.ndarray,
    freq_hz: np.ndarray,
    inputs: Optional[Sequence[str]] = None,
    outputs: Optional[Sequence[str]] = None,
) -> Any:
    """A ``control.FrequencyResponseData`` from ``response[output, input,
    k]`` at ``freq_hz[k]`` (omega = 2 pi f, rad/s), with port names."""
    control = _control()
    resp = np.asarray(response, dtype=complex)
    omega = 2.0 * np.pi * np.asarray(freq_hz, dtype=float)
    kw = {}
    if inputs is not None:
        kw["inputs"] = [port_name(n) for n in inputs]
    if outputs is not None:
        kw["outputs"] = [port_name(n) for n in outputs]
    return control.FrequencyResponseData(resp, omega, **kw)
