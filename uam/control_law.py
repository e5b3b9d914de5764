r"""The task-space law at one solver stage: ``U = J#(hd' + kp e + ki I[e] + kd D[e])``.

With the null-space home task ``U = J# v + (I - J# J) U0`` (:func:`uam.ik.resolve`)
and the channels of :mod:`uam.realisations`; the command then goes through the
plant (:mod:`uam.plant`). :func:`rhs` is the right-hand side of the closed loop that
the solvers of :mod:`uam.solvers` integrate.

State layout of ``y``: ``q`` (7), the integral channel's filter states (``3 nI``),
the derivative channel's (``3 nD``), the lag states (7) and three ISE integrators
(``e_i^2``).
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from ._kinematics_generated import fkine_nb, jacobian_nb
from .ik import pinv_nb
from .plant import command_to_input, rates
from .realisations import stage_value


class Law(NamedTuple):
    """Per-member parameters of the law (arrays over the batch, first index ``b``).

    Attributes: ``kp, ki, kd`` (B, 3); ``lam2`` (B,) squared damping of ``J#``;
    ``winv`` (B, 7) diagonal of ``W^-1``; ``k0`` (B,) null-space gain; ``qt`` (B, 3)
    its target; ``impulsive``: steps enter the feed-forward as impulses.
    """

    kp: np.ndarray
    ki: np.ndarray
    kd: np.ndarray
    lam2: np.ndarray
    winv: np.ndarray
    k0: np.ndarray
    qt: np.ndarray
    impulsive: bool


class Channel(NamedTuple):
    """One channel over the batch: its kind and filter ``(A, B, C, D)`` per member."""

    kind: int
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray


class Channels(NamedTuple):
    """The integral (``i``) and derivative (``d``) channels."""

    i: Channel
    d: Channel


class Work(NamedTuple):
    """Scratch arrays of one member's step (allocated once per kernel call)."""

    h: np.ndarray  # (3,) end effector
    J: np.ndarray  # (3, 7)
    P: np.ndarray  # (7, 3) J#
    winv: np.ndarray  # (7,) this member's W^-1
    U: np.ndarray  # (7,) applied input
    e: np.ndarray  # (3,) error
    hd: np.ndarray  # (3,) reference at the stage
    hdd: np.ndarray  # (3,) its smooth derivative
    F: np.ndarray  # (2, 3) exact fractional terms of the step
    dblk: np.ndarray  # (2, 3) Derivative-block memory of this member
    dstage: np.ndarray  # (1,) 1 / (t - T_prev) at this stage, 0 at the major step
    U0: np.ndarray  # (7,) input of the first stage
    e0: np.ndarray  # (3,) error of the first stage
    K: np.ndarray  # (stages, ny) stage slopes
    ytmp: np.ndarray  # (ny,) stage state
    ynew: np.ndarray  # (ny,) end of step
    imp: np.ndarray  # (6, 3) the implicit step's history sums, slopes and residuals
    chv: np.ndarray  # (2, 3) the channels' values at a stage


@numba.njit(cache=True)
def make_work(ns, ny):  # pragma: no cover - compiled
    """Allocate a :class:`Work` for `ns` stages and `ny` states."""
    return Work(np.empty(3), np.empty((3, 7)), np.empty((7, 3)), np.ones(7), np.empty(7),
                np.empty(3), np.empty(3), np.empty(3), np.zeros((2, 3)), np.zeros((2, 3)),
                np.zeros(1), np.empty(7), np.empty(3), np.empty((ns, ny)), np.empty(ny),
                np.empty(ny), np.zeros((6, 3)), np.zeros((2, 3)))


@numba.njit(cache=True, inline="always")
def rhs(y, b, law, chans, plant, work, dy):  # pragma: no cover - compiled
    """Right-hand side at ``y`` for member `b`; writes `dy`, ``work.U`` and ``work.e``.

    Returns False when ``J W^-1 J^T + lam2 I`` is not positive definite.
    """
    h = work.h
    J = work.J
    P = work.P
    e = work.e
    conv = plant.conv
    L = plant.L
    fkine_nb(conv, y, L, h)
    jacobian_nb(conv, y, L, J)
    winv = work.winv
    if pinv_nb(J, winv, law.lam2[b], P) < 0.0:
        return False
    chI = chans.i
    chD = chans.d
    nI = chI.A.shape[1]
    nD = chD.A.shape[1]
    hd = work.hd
    hdd = work.hdd
    dstage = work.dstage[0]
    for i in range(3):
        e[i] = hd[i] - h[i]
    chv = work.chv
    vI = chv[0]
    vD = chv[1]
    F = work.F
    dblk = work.dblk
    stage_value(chI, b, e, y, 7, dy, F[0], dblk, dstage, vI)
    stage_value(chD, b, e, y, 7 + 3 * nI, dy, F[1], dblk, dstage, vD)
    kp = law.kp
    ki = law.ki
    kd = law.kd
    v0 = hdd[0] + kp[b, 0] * e[0] + ki[b, 0] * vI[0] + kd[b, 0] * vD[0]
    v1 = hdd[1] + kp[b, 1] * e[1] + ki[b, 1] * vI[1] + kd[b, 1] * vD[1]
    v2 = hdd[2] + kp[b, 2] * e[2] + ki[b, 2] * vI[2] + kd[b, 2] * vD[2]
    # null-space home task (uam.ik.home_task): U = U0 + J# (v - J U0),
    # U0 = k0 (qt - q) on theta1..theta3 (T(q)^-1 is the identity there)
    n4 = 0.0
    n5 = 0.0
    n6 = 0.0
    k0 = law.k0[b]
    if k0 > 0.0:
        n4 = k0 * (law.qt[b, 0] - y[4])
        n5 = k0 * (law.qt[b, 1] - y[5])
        n6 = k0 * (law.qt[b, 2] - y[6])
        v0 -= J[0, 4] * n4 + J[0, 5] * n5 + J[0, 6] * n6
        v1 -= J[1, 4] * n4 + J[1, 5] * n5 + J[1, 6] * n6
        v2 -= J[2, 4] * n4 + J[2, 5] * n5 + J[2, 6] * n6
    ia = 7 + 3 * nI + 3 * nD
    U = work.U
    sat = plant.sat
    tau = plant.tau
    lag = plant.lag
    for j in range(7):
        u = P[j, 0] * v0 + P[j, 1] * v1 + P[j, 2] * v2
        if j == 4:
            u += n4
        elif j == 5:
            u += n5
        elif j == 6:
            u += n6
        U[j] = command_to_input(sat, tau, lag, y, j, u, ia, dy)
    for i in range(3):
        dy[ia + 7 + i] = e[i] * e[i]  # ISE integrator states
    rates(plant, y, U, dy)
    return True
