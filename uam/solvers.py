r"""Fixed-step explicit Runge–Kutta solvers: the tableaux and one step.

``"euler"`` (Simulink ode1), ``"heun"`` (ode2), ``"bogacki-shampine"`` (ode3, the
3-stage third-order method of P. Bogacki and L. F. Shampine, Appl. Math. Lett. 2(4),
1989) and ``"rk4"`` (ode4); tableaux as in J. C. Butcher, *Numerical Methods for
Ordinary Differential Equations*, Wiley, 2008. In every one the only nonzero entry
of row ``s`` of ``A`` is ``A[s, s-1] = c[s]`` (used in the analysis of the
Derivative block, :mod:`uam.realisations.derivative_block`).

:func:`rk_step` advances the closed loop of :mod:`uam.control_law` over one grid
interval; on ``[t_n, t_n+1)`` every stage sees the reference step value of ``t_n``
and the smooth part at the stage time.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from .control_law import rhs
from .plant import clamp_joints

__all__ = ["SOLVERS", "TABLEAUX", "Grid", "rk_step"]

SOLVERS = ("euler", "heun", "bogacki-shampine", "rk4")

#: (c, A, b) of each solver
TABLEAUX = {
    "euler": (np.array([0.0]), np.zeros((1, 1)), np.array([1.0])),
    "heun": (np.array([0.0, 1.0]), np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([0.5, 0.5])),
    "bogacki-shampine": (
        np.array([0.0, 0.5, 0.75]),
        np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.75, 0.0]]),
        np.array([2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0]),
    ),
    "rk4": (
        np.array([0.0, 0.5, 0.5, 1.0]),
        np.array([[0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0],
                  [0.0, 0.0, 1.0, 0.0]]),
        np.array([1.0, 2.0, 2.0, 1.0]) / 6.0,
    ),
}

#: |state| above which a step is reported as an overflow
STATE_LIMIT = 1e8


class Grid(NamedTuple):
    """The time grid, the tableau and the reference sampled on it.

    Attributes: ``t`` (N+1,); ``c, A, b`` the tableau; ``hs``, ``hds`` (stages, N, 3)
    smooth reference and its derivative at the stage times (``hds`` has one more
    row: the derivative at ``t_n+1``); ``pos`` (N+1, 3) smooth reference at the grid
    times; ``stepv`` (N+1, 3) sum of the steps up to ``t_n``; ``jump`` (N+1, 3) the
    step at ``t_n``.
    """

    t: np.ndarray
    c: np.ndarray
    A: np.ndarray
    b: np.ndarray
    hs: np.ndarray
    hds: np.ndarray
    pos: np.ndarray
    stepv: np.ndarray
    jump: np.ndarray


#: status codes of a step
OK, OVERFLOW, SINGULAR = 0, 1, 3


@numba.njit(cache=True)
def rk_step(y, n, dt, grid, plant, ctl, work):  # pragma: no cover - compiled
    """One step from ``t_n`` into ``work.ynew``; the first stage's ``U`` into ``work.U0``.

    `ctl` is the member's :class:`uam.control_law.MemberLaw`. Returns :data:`OK`,
    :data:`OVERFLOW` (a stage state non-finite or above :data:`STATE_LIMIT`) or
    :data:`SINGULAR` (the pseudoinverse failed).
    """
    cs = grid.c
    A = grid.A
    hs = grid.hs
    hds = grid.hds
    stepv = grid.stepv
    K = work.K
    ytmp = work.ytmp
    ns = cs.shape[0]
    ny = y.shape[0]
    for s in range(ns):
        big = False
        for k in range(ny):
            acc = y[k]
            for r in range(s):
                acc += dt * A[s, r] * K[r, k]
            ytmp[k] = acc
            big |= not (abs(acc) < STATE_LIMIT)
        if big:
            return OVERFLOW
        hd = (hs[s, n, 0] + stepv[n, 0], hs[s, n, 1] + stepv[n, 1], hs[s, n, 2] + stepv[n, 2])
        hdd = (hds[s, n, 0], hds[s, n, 1], hds[s, n, 2])
        dstage = 1.0 / (cs[s] * dt) if cs[s] > 0.0 else 0.0
        if not rhs(ytmp, hd, hdd, dstage, plant, ctl, work, K[s]):
            return SINGULAR
        if s == 0:
            U = work.U
            U0 = work.U0
            for j in range(7):
                U0[j] = U[j]
    bw = grid.b
    ynew = work.ynew
    for k in range(ny):
        acc = y[k]
        for s in range(ns):
            acc += dt * bw[s] * K[s, k]
        ynew[k] = acc
    clamp_joints(plant, ynew)
    return OK
