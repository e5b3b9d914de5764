r"""Channels that are linear filters, integrated with the plant by the solver.

A channel ``x' = A x + B e``, ``y = C x + D e`` (SISO, one copy per axis) with its
states among the solver's states. The PID's ``"ideal"`` derivative (the algebraic
elimination of eq. 9: an integrator channel and scaled gains), its ``"filtered"``
derivative ``N s / (s + N)`` and the FOPID's ``"oustaloup"`` filters are such
channels.

Compiled part: :func:`stage` (the channel's output at a solver stage and the
derivative of its states).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

#: channel kind of a linear filter (see :mod:`uam.realisations`)
KIND = 0


@dataclass(frozen=True)
class Filter:
    """``x' = A x + B u, y = C x + D u`` (SISO, one copy per axis)."""

    A: NDArray[np.float64]
    B: NDArray[np.float64]
    C: NDArray[np.float64]
    D: float

    @property
    def nx(self) -> int:
        return self.A.shape[0]


def ss_filter(sys: Any) -> Filter:
    """A :class:`Filter` from a SISO state-space system (python-control or fotf)."""
    A = np.asarray(sys.A, dtype=float)
    return Filter(
        A.reshape(A.shape[0], A.shape[0]),
        np.asarray(sys.B, dtype=float).reshape(-1),
        np.asarray(sys.C, dtype=float).reshape(-1),
        float(np.asarray(sys.D, dtype=float).reshape(())),
    )


INTEGRATOR = Filter(np.zeros((1, 1)), np.ones(1), np.ones(1), 0.0)
IDENTITY = Filter(np.zeros((0, 0)), np.zeros(0), np.zeros(0), 1.0)
ZERO = Filter(np.zeros((0, 0)), np.zeros(0), np.zeros(0), 0.0)


def oustaloup_filter(alpha: float, band: tuple[float, float], order: int) -> Filter:
    """The Oustaloup filter of ``s^alpha`` (:func:`fotf.approx.to_ss`, FOMCON form).

    Memoised (its arrays read-only): a sweep builds the same few filters for
    every run, and building one costs about as much as a short simulation.
    """
    return _oustaloup_filter(float(alpha), (float(band[0]), float(band[1])), int(order))


@functools.lru_cache(maxsize=256)
def _oustaloup_filter(alpha: float, band: tuple[float, float], order: int) -> Filter:
    from fotf import FOTF
    from fotf.approx import to_ss

    f = ss_filter(to_ss(FOTF([1.0], [alpha], [1.0], [0.0]), method="oustaloup",
                        band=band, order=order))
    for arr in (f.A, f.B, f.C):
        arr.setflags(write=False)
    return f


# ---------------------------------------------------------------- builders
def pid_ideal(c: Any) -> dict[str, Any]:
    """PID ``"ideal"``: eq. (9), ``U = J#(hd' + (kp e + ki z)/(1 + kd))``, ``z' = e``."""
    scale = 1.0 / (1.0 + c.kd)
    return dict(kp=c.kp * scale, ki=c.ki * scale, kd=np.zeros(3), i_kind=KIND, d_kind=KIND,
                i_filter=INTEGRATOR, d_filter=ZERO)


def pid_filtered(c: Any) -> dict[str, Any]:
    """PID ``"filtered"``: ``kd N s / (s + N)`` acting on ``e``, one state per axis."""
    n = c.N
    return dict(i_kind=KIND, d_kind=KIND, i_filter=INTEGRATOR,
                d_filter=Filter(np.array([[-n]]), np.array([n]), np.array([-n]), n))


def fopid_oustaloup(c: Any) -> dict[str, Any]:
    """FOPID ``"oustaloup"``: ``s^-lam`` and ``s^mu`` by Oustaloup filters."""
    return dict(i_kind=KIND, d_kind=KIND, i_filter=oustaloup_filter(-c.lam, c.band, c.order),
                d_filter=oustaloup_filter(c.mu, c.band, c.order))


# ---------------------------------------------------------------- compiled
@numba.njit(cache=True, inline="always")
def stage(S, e, y, base, dy):  # pragma: no cover - compiled
    """Outputs ``C x + D e`` of the three axes' filters; writes ``x'`` into `dy`.

    `S` is the member's system matrix ``[[A, B], [C, D]]``, `e` the three errors
    (a tuple); axis `i`'s states are ``y[base + i n : base + (i + 1) n]``. The
    outputs are returned as a tuple of three floats (no array to pass back).
    """
    n = S.shape[0] - 1
    d = S[n, n]
    o0 = 0.0
    o1 = 0.0
    o2 = 0.0
    for i in range(3):
        ei = e[i]
        bi = base + i * n
        acc_out = d * ei
        for r in range(n):
            acc_out += S[n, r] * y[bi + r]
            acc = S[r, n] * ei
            for k in range(n):
                acc += S[r, k] * y[bi + k]
            dy[bi + r] = acc
        if i == 0:
            o0 = acc_out
        elif i == 1:
            o1 = acc_out
        else:
            o2 = acc_out
    return o0, o1, o2


@numba.njit(cache=True, inline="always")
def output(S, e, y, base):  # pragma: no cover - compiled
    """Outputs ``C x + D e`` of the three axes (no state derivative), a tuple."""
    n = S.shape[0] - 1
    d = S[n, n]
    o0 = d * e[0]
    o1 = d * e[1]
    o2 = d * e[2]
    for r in range(n):
        c = S[n, r]
        o0 += c * y[base + r]
        o1 += c * y[base + n + r]
        o2 += c * y[base + 2 * n + r]
    return o0, o1, o2
