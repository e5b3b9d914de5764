"""Exact time responses of rational systems (state space and the matrix exponential).

Used by :mod:`fotf.timeresp` for integer-order systems (method ``"lti"``) and for
rational approximations (method ``"approx"``). The system is realised from its
poles, zeros and gain as a cascade of first/second-order sections
(:func:`fotf.approx_realize._zpk_to_ss`), never in the companion form of its
polynomials, so high degrees and near pole-zero cancellations stay well
conditioned. Between samples the input is linear (first-order hold), as in
:func:`control.forced_response` for continuous-time systems; the step and the
impulse are exact at any times.
"""

from __future__ import annotations

import warnings

import control
import numpy as np
from numpy.typing import NDArray
from scipy.linalg import expm

from .approx_realize import _zpk_to_ss
from .approx_zpk import _real_poly_roots, _Zpk, _zpk
from .core import FOTF

__all__: list[str] = []


def _is_rational(G: FOTF) -> bool:
    """Whether every order of `G` is an integer (to 1e-12): a rational function of s."""
    orders = np.concatenate([G.num_orders, G.den_orders])
    return bool(np.all(np.abs(orders - np.round(orders)) <= 1e-12))


def _rational_zpk(G: FOTF) -> _Zpk:
    """Poles, zeros and gain of a rational `G` (integer orders, no delay)."""
    shift = int(round(min(np.min(G.num_orders), np.min(G.den_orders))))

    def poly(coef: NDArray, orders: NDArray) -> NDArray[np.float64]:
        deg = np.round(orders).astype(int) - shift  # both sides times s^-shift
        out = np.zeros(int(deg.max()) + 1)
        for c, d in zip(coef, deg, strict=True):
            out[deg.max() - d] += c
        return np.trim_zeros(out, "f")

    num = poly(np.asarray(G.num, float), np.asarray(G.num_orders, float))
    den = poly(np.asarray(G.den, float), np.asarray(G.den_orders, float))
    if num.size == 0:
        return _zpk((), (), 0.0)
    return _zpk(
        _real_poly_roots(num, "numerator of G"),
        _real_poly_roots(den, "denominator of G"),
        num[0] / den[0],
    )


def _state_space(z: _Zpk, what: str) -> tuple[NDArray, NDArray, NDArray, float]:
    """``(A, B, C, D)`` of the cascade realisation of a proper `z`."""
    if z.zeros.size > z.poles.size:
        raise ValueError(
            f"{what}: the system is improper ({z.zeros.size} zeros, {z.poles.size} poles); "
            "its response contains Dirac impulses, which a state space cannot represent"
        )
    if z.gain == 0:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), 0.0
    S: control.StateSpace = _zpk_to_ss(z)
    n = S.nstates
    A = np.asarray(S.A, float).reshape(n, n)
    return A, np.asarray(S.B, float).reshape(n, 1), np.asarray(S.C, float).reshape(1, n), float(
        np.asarray(S.D).reshape(-1)[0]
    )


def _propagate(M: NDArray, x0: NDArray, ts: NDArray[np.float64]) -> NDArray:
    """States ``expm(M t_k) x0`` for increasing ``t_k >= 0`` (one exponential per step size)."""
    out = np.empty((ts.size, x0.size))
    steps = np.diff(ts)
    x = expm(M * ts[0]) @ x0 if ts[0] != 0 else x0.copy()
    out[0] = x
    if steps.size and np.ptp(steps) <= 1e-12 * steps.mean():  # a uniform grid
        P = expm(M * steps.mean())
        for k in range(1, ts.size):
            x = P @ x
            out[k] = x
        return out
    cache: dict[float, NDArray] = {}
    for k in range(1, ts.size):
        h = float(steps[k - 1])
        P = cache.get(h)
        if P is None:
            P = cache[h] = expm(M * h)
        x = P @ x
        out[k] = x
    return out


def lti_step_impulse(
    z: _Zpk, ts: NDArray[np.float64], kind: str, what: str = "G", warn_dirac: bool = True
) -> NDArray[np.float64]:
    """Step or impulse response of a proper rational `z` at increasing times ``>= 0``.

    As in :func:`control.impulse_response`, the impulse response leaves out the
    Dirac part ``D delta(t)`` of a biproper system, with a ``UserWarning`` if
    `warn_dirac`.
    """
    A, B, C, D = _state_space(z, what)
    n = A.shape[0]
    if kind == "step":
        M = np.zeros((n + 1, n + 1))
        M[:n, :n], M[:n, n:] = A, B
        x0 = np.zeros(n + 1)
        x0[n] = 1.0
        row = np.concatenate([C.ravel(), [D]])
        return _propagate(M, x0, ts) @ row
    if D != 0 and warn_dirac:
        warnings.warn(
            f"{what} has direct feedthrough (D = {D:.6g}): its impulse response contains "
            "D delta(t), which is left out (as in control.impulse_response)",
            UserWarning,
            stacklevel=4,
        )
    if n == 0:
        return np.zeros(ts.size)
    return _propagate(A, B.ravel(), ts) @ C.ravel()


def lti_forced(
    z: _Zpk, t: NDArray[np.float64], u: NDArray[np.float64], what: str = "G"
) -> NDArray[np.float64]:
    """Response to `u` sampled at increasing `t`, linear between samples, at rest at ``t[0]``.

    On ``[t_k, t_k + h]`` the state ``(x, u, u')`` of the augmented system with
    ``u'`` constant evolves by ``expm([[A, B, 0], [0, 0, 1], [0, 0, 0]] h)``, which
    is exact for piecewise-linear inputs (first-order hold, as python-control's
    :func:`control.forced_response`; C. F. Van Loan, "Computing integrals
    involving the matrix exponential", IEEE Trans. Automatic Control 23(3),
    395-404, 1978). Steps may differ (one exponential per distinct step).
    """
    A, B, C, D = _state_space(z, what)
    n = A.shape[0]
    y = D * u
    if n == 0:
        return np.asarray(y, dtype=float)
    M = np.zeros((n + 2, n + 2))
    M[:n, :n], M[:n, n] = A, B.ravel()
    M[n, n + 1] = 1.0
    cache: dict[float, tuple[NDArray, NDArray, NDArray]] = {}
    x = np.zeros(n)
    out = np.empty(t.size)
    out[0] = 0.0
    hbar = float(t[-1] - t[0]) / (t.size - 1) if t.size > 1 else 0.0
    for k in range(1, t.size):
        h = float(t[k] - t[k - 1])
        key = hbar if abs(h - hbar) <= 1e-12 * hbar else h  # one exponential if uniform
        blocks = cache.get(key)
        if blocks is None:
            E = expm(M * key)
            blocks = cache[key] = (E[:n, :n], E[:n, n], E[:n, n + 1])
        P, G1, G2 = blocks
        x = P @ x + G1 * u[k - 1] + G2 * (u[k] - u[k - 1]) / h
        out[k] = C.ravel() @ x
    return out + y


def check_finite(y: NDArray[np.float64], what: str) -> NDArray[np.float64]:
    """`y`, or ``RuntimeError`` if the simulation overflowed."""
    if not np.all(np.isfinite(y)):
        raise RuntimeError(
            f"{what}: the state-space simulation overflows double precision on this time "
            "span (unstable system)"
        )
    return y

