r"""The plant of the closed loop: kinematics, velocity lag, saturation, joint limits.

``qdot = T(q) U`` (eq. 1-3) with, optionally, a saturation of the command
``|U_cmd,j| <= sat_j``, a first-order velocity-tracking lag ``U' = (U_cmd - U)/tau_j``
per input (its states among the solver's), and joint limits on ``theta1..theta3``
(the rate is zeroed while a joint pushes outwards; after each step the joint is
clamped into its range). The kinematics are the generated kernels of
:mod:`uam._kinematics_generated`, the convention chosen at run time by its index.

Compiled part: :func:`command_to_input` (saturation and lag of one input),
:func:`rates` (joint limits and ``T(q) U``), :func:`clamp_joints`, :func:`impulse`
(the configuration jump of an impulsive feed-forward).

The per-input limits and time constants are tuples of floats, not arrays: the
stage code reads them at every solver stage, and a tuple of floats travels
between compiled functions without a reference count (each array argument of a
compiled function costs an atomic increment and decrement per call).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from ._kinematics_generated import jacobian_nb
from .ik import pinv_nb


class Plant(NamedTuple):
    """What the compiled loop knows of the plant.

    Attributes
    ----------
    conv : int
        Index of the kinematics convention in :data:`uam.kinematics.CONVENTIONS`.
    L : numpy.ndarray
        Link lengths ``(l1, l2, l3, lc)``.
    sat : tuple of float
        Command limits (7), ``inf`` for none.
    tau : tuple of float
        Lag time constants (7), 0 for none.
    lag : bool
        Whether the lag states exist.
    jlo, jhi : tuple of float
        Joint limits of ``theta1..theta3`` (3).
    """

    conv: int
    L: np.ndarray
    sat: tuple[float, ...]
    tau: tuple[float, ...]
    lag: bool
    jlo: tuple[float, ...]
    jhi: tuple[float, ...]

    @classmethod
    def build(cls, conv: int, L: np.ndarray, sat: np.ndarray, tau: np.ndarray, lag: bool,
              jlo: np.ndarray, jhi: np.ndarray) -> Plant:
        """A :class:`Plant` from arrays (the limits become tuples of floats)."""
        def floats(a):
            return tuple(float(x) for x in np.asarray(a, dtype=float))

        return cls(int(conv), np.ascontiguousarray(L, dtype=float), floats(sat), floats(tau),
                   bool(lag), floats(jlo), floats(jhi))


@numba.njit(cache=True, inline="always")
def command_to_input(u, sat_j, tau_j, lag, x_j):  # pragma: no cover - compiled
    """Saturate the command `u` of one input; returns ``(input, d(lag state)/dt)``.

    `sat_j`, `tau_j`: the input's limit and lag time constant; `lag`: whether the
    lag states exist; `x_j`: the input's lag state (ignored without a lag).
    """
    if u > sat_j:
        u = sat_j
    elif u < -sat_j:
        u = -sat_j
    if lag and tau_j > 0.0:
        return x_j, (u - x_j) / tau_j
    return u, 0.0


@numba.njit(cache=True, inline="always")
def rates(plant, y, U, cpsi, spsi, dy):  # pragma: no cover - compiled
    """Joint limits on `U`, then ``dy[:7] = T(q) U``.

    `cpsi`, `spsi`: ``cos(psi)`` and ``sin(psi)`` of ``y``'s yaw. The caller
    has them already: the first two columns of ``J = dh/dq T(q)`` are those of
    ``R_z(psi)``, as ``h`` depends on ``xE, yE`` by translation (both conventions).
    """
    jlo = plant.jlo
    jhi = plant.jhi
    for j in range(4, 7):
        qj = y[j]
        if (qj >= jhi[j - 4] and U[j] > 0.0) or (qj <= jlo[j - 4] and U[j] < 0.0):
            U[j] = 0.0
    dy[0] = cpsi * U[0] - spsi * U[1]
    dy[1] = spsi * U[0] + cpsi * U[1]
    for j in range(2, 7):
        dy[j] = U[j]


@numba.njit(cache=True, inline="always")
def clamp_joints(plant, y):  # pragma: no cover - compiled
    """Clamp ``theta1..theta3`` of `y` into the joint limits."""
    for j in range(4, 7):
        if y[j] > plant.jhi[j - 4]:
            y[j] = plant.jhi[j - 4]
        elif y[j] < plant.jlo[j - 4]:
            y[j] = plant.jlo[j - 4]


@numba.njit(cache=True)
def impulse(plant, y, a, lam2, work):  # pragma: no cover - compiled
    """Move ``q`` along ``dq/ds = T(q) J#(q) a``, ``s`` in [0, 1] (RK4, 16 substeps)."""
    m = 16
    ds = 1.0 / m
    q = np.empty(7)
    k = np.empty((4, 7))
    u = np.empty(7)
    J = work.J
    P = work.P
    for _ in range(m):
        for st in range(4):
            for j in range(7):
                q[j] = y[j]
                if st == 1 or st == 2:
                    q[j] += 0.5 * ds * k[st - 1, j]
                elif st == 3:
                    q[j] += ds * k[2, j]
            jacobian_nb(plant.conv, q, plant.L, J)
            if pinv_nb(J, work.winv, lam2, P) < 0.0:
                return False
            for j in range(7):
                u[j] = P[j, 0] * a[0] + P[j, 1] * a[1] + P[j, 2] * a[2]
            c = math.cos(q[3])
            s = math.sin(q[3])
            k[st, 0] = c * u[0] - s * u[1]
            k[st, 1] = s * u[0] + c * u[1]
            for j in range(2, 7):
                k[st, j] = u[j]
        for j in range(7):
            y[j] += ds * (k[0, j] + 2.0 * k[1, j] + 2.0 * k[2, j] + k[3, j]) / 6.0
    for j in range(4, 7):
        y[j] = min(max(y[j], plant.jlo[j - 4]), plant.jhi[j - 4])
    return True
