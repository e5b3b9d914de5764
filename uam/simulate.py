r"""Closed-loop simulation of the kinematic UAM under task-space control.

:func:`simulate` integrates ``qdot = T(q) U`` (eq. 1-3) with ``U`` from a
:class:`uam.PIDController` or :class:`uam.FOPIDController`, on a fixed step
grid, in a numba loop (the kinematics kernels of :mod:`uam.kinematics` and
:func:`uam.ik.pinv_nb`). :func:`simulate_batch` runs many gain sets at once.

Grid and events
---------------
The grid is ``t_n = n dt``, ``n = 0..N``, ``N = t_final / dt``, which must be an
integer (a ``ValueError`` otherwise: no shortened last step). A reference step
at a grid time is an event there: on ``[t_n, t_n+1)`` every solver stage sees
the step value of ``t_n`` and the smooth part at the stage time, so a step at
``t_k`` is seen from ``t_k`` on, never earlier. A step time that is not a grid
time is inserted into the grid (two shorter steps), except for the ``"exact"``
fractional realisation, which needs a uniform grid (``ValueError``), and with
``hold_steps_in_stages=True``, which models a Simulink ``Step`` block: the grid
is not split, the step appears at the first major step ``t_n >= t_k`` and is
held through the stages.

Integer-order states (``q``, controller filter states, velocity-lag states)
are advanced by the explicit Runge–Kutta method named by `solver`: ``"euler"``
(ode1), ``"heun"`` (ode2), ``"bogacki-shampine"`` (ode3, the 3-stage
third-order method), ``"rk4"`` (ode4).

The exact fractional operators
------------------------------
With ``FOPIDController(realisation="exact")`` the terms ``D^-lam e`` and
``D^mu e`` are functionals of the whole error history. On the grid the error is
represented by its piecewise-linear interpolant plus its jumps (reference
steps, which are known exactly), and both operators are applied to that
representation exactly (product integration: the L1 weights for the Caputo
derivative, the product-trapezoidal weights for the integral; the jump of a
step contributes ``a (t - t_k)^-mu / Gamma(1 - mu)`` and
``a (t - t_k)^lam / Gamma(1 + lam)``). Over ``[t_n, t_n+1]`` the RK stages use the
*interval average* of the fractional terms, which is linear in the unknown
slope ``(e_n+1 - e_n) / dt``; the slope is found by quasi-Newton iteration
(tolerance ``1e-13``, at most 100 iterations, non-convergence raises). The
closed loop is thus solved as a fractional ODE on the grid, and `solver` only
applies to the integer-order part. The history sums use the Hairer–Lubich–
Schlichte splitting into a direct near field and FFT far-field blocks.
Grünwald–Letnikov weights on samples would converge only like ``dt^(1 - mu)``
after a reference jump (a 27% ISE error for the paper's ``mu = 0.8`` at
``dt = 1 ms``); the scheme here is exact for the jump and first order in the
smooth remainder.
"""

from __future__ import annotations

import functools
import math
import numbers
from dataclasses import dataclass, field
from typing import Any, Literal

import control
import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .controllers import EXACT, FOPIDController, PIDController
from .ik import pinv_nb
from .kinematics import INPUT_NAMES, Q_NAMES, UAM
from .trajectory import Trajectory

__all__ = ["SimulationDivergedError", "SimulationResult", "simulate", "simulate_batch"]

SOLVERS = ("euler", "heun", "bogacki-shampine", "rk4")

_TABLEAUX = {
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

#: status codes of the kernel
_OK, _DIVERGED, _NOCONV, _SINGULAR = 0, 1, 2, 3
_MAXIT = 100
_REASONS = {
    _DIVERGED: "the state became non-finite or exceeded 1e8 in magnitude",
    _NOCONV: f"the implicit fractional step did not converge in {_MAXIT} iterations",
    _SINGULAR: "J J^T + damping^2 I is not positive definite (pseudoinverse failed)",
}
_BLOCK = 256


class SimulationDivergedError(RuntimeError):
    """The closed-loop simulation diverged or failed numerically.

    Parameters
    ----------
    message : str
        What happened.
    t : float
        Time of the last good grid point (the failing step starts there).
    state : numpy.ndarray
        The configuration ``q`` (7,) at `t`.
    batch_index : int
        Which member of a batch failed (0 for :func:`simulate`).

    Examples
    --------
    >>> import numpy as np
    >>> from uam import SimulationDivergedError
    >>> err = SimulationDivergedError("diverged", 1.5, np.zeros(7))
    >>> err.t
    1.5
    """

    def __init__(
        self, message: str, t: float, state: NDArray[np.float64], batch_index: int = 0
    ) -> None:
        super().__init__(message)
        self.t = t
        self.state = state
        self.batch_index = batch_index


# ----------------------------------------------------------------------------- kernel
def _build(fk: Any, jac: Any) -> Any:
    """Compile the simulation loop around one convention's kinematics kernels.

    ``fk(q, l1, l2, l3, lc, out)`` and ``jac(...)`` are closed over (not passed
    as arguments), so numba calls them directly; the link lengths are a run-time
    argument ``L``, so one compilation serves every :class:`UAMParams`.
    """

    @numba.njit
    def _rhs(y, hd, hdd, Fi, Fd, dblk, dstage, ctrl, kinds, opts, work, dy):  # pragma: no cover
        """Right-hand side; writes ``dy``, the applied input ``U`` and ``e``.

        ``dblk`` holds the Derivative-block memory of each axis: row 0 the
        output of the last major step, row 1 the block input ``u(T_prev)`` there;
        ``dstage = 1 / (t - T_prev)`` at this stage (0 at the major step itself).
        """
        kp, ki, kd, iA, iB, iC, iD, dA, dB, dC, dD, lam2, k0, qt = ctrl
        i_kind, d_kind, lag = kinds
        sat, tau, jlo, jhi = opts
        h, J, P, winv, U, e, L = work
        nI = iA.shape[0]
        nD = dA.shape[0]
        fk(y[:7], L[0], L[1], L[2], L[3], h)
        jac(y[:7], L[0], L[1], L[2], L[3], J)
        if pinv_nb(J, winv, lam2, P) < 0.0:
            return False
        v0 = 0.0
        v1 = 0.0
        v2 = 0.0
        for i in range(3):
            ei = hd[i] - h[i]
            e[i] = ei
            vi = hdd[i] + kp[i] * ei
            # integral channel
            if i_kind == 2:
                vi += ki[i] * Fi[i]
            else:
                base = 7 + i * nI
                yi = iD * ei
                for r in range(nI):
                    yi += iC[r] * y[base + r]
                    acc = iB[r] * ei
                    for c in range(nI):
                        acc += iA[r, c] * y[base + c]
                    dy[base + r] = acc
                vi += ki[i] * yi
            # derivative channel
            if d_kind == 2:
                vi += kd[i] * Fd[i]
            else:
                base = 7 + 3 * nI + i * nD
                yd = dD * ei
                for r in range(nD):
                    yd += dC[r] * y[base + r]
                    acc = dB[r] * ei
                    for c in range(nD):
                        acc += dA[r, c] * y[base + c]
                    dy[base + r] = acc
                if d_kind == 1 and dstage > 0.0:
                    # Derivative block at a minor step: (u(t) - u(T_prev)) / (t - T_prev)
                    vi += kd[i] * (yd - dblk[1, i]) * dstage
                elif d_kind == 1 or d_kind == 3:
                    # major step (or the held quotient): the last major step's output
                    vi += kd[i] * dblk[0, i]
                else:
                    vi += kd[i] * yd
            if i == 0:
                v0 = vi
            elif i == 1:
                v1 = vi
            else:
                v2 = vi
        # null-space home task (uam.ik.home_task): U = U0 + J# (v - J U0),
        # U0 = k0 (qt - q) on theta1..theta3 (T(q)^-1 is the identity there)
        n4 = 0.0
        n5 = 0.0
        n6 = 0.0
        if k0 > 0.0:
            n4 = k0 * (qt[0] - y[4])
            n5 = k0 * (qt[1] - y[5])
            n6 = k0 * (qt[2] - y[6])
            v0 -= J[0, 4] * n4 + J[0, 5] * n5 + J[0, 6] * n6
            v1 -= J[1, 4] * n4 + J[1, 5] * n5 + J[1, 6] * n6
            v2 -= J[2, 4] * n4 + J[2, 5] * n5 + J[2, 6] * n6
        ia = 7 + 3 * nI + 3 * nD
        for j in range(7):
            u = P[j, 0] * v0 + P[j, 1] * v1 + P[j, 2] * v2
            if j == 4:
                u += n4
            elif j == 5:
                u += n5
            elif j == 6:
                u += n6
            if u > sat[j]:
                u = sat[j]
            elif u < -sat[j]:
                u = -sat[j]
            if lag and tau[j] > 0.0:
                dy[ia + j] = (u - y[ia + j]) / tau[j]
                U[j] = y[ia + j]
            else:
                dy[ia + j] = 0.0
                U[j] = u
        for i in range(3):
            dy[ia + 7 + i] = e[i] * e[i]  # ISE integrator states
        for j in range(4, 7):
            qj = y[j]
            if (qj >= jhi[j - 4] and U[j] > 0.0) or (qj <= jlo[j - 4] and U[j] < 0.0):
                U[j] = 0.0
        c = math.cos(y[3])
        s = math.sin(y[3])
        dy[0] = c * U[0] - s * U[1]
        dy[1] = s * U[0] + c * U[1]
        for j in range(2, 7):
            dy[j] = U[j]
        return True


    @numba.njit
    def _rk_step(y, n, dt, tab, traj, Fi, Fd, dblk, ctrl, kinds, opts, work, U0, e0, K, ytmp,
                 ynew, hd):  # pragma: no cover - compiled
        """One explicit RK step from ``t_n``; ``U0``/``e0`` get the first-stage values."""
        cs, A, bw = tab
        hs, hds, stepv = traj
        jlo = opts[2]
        jhi = opts[3]
        U = work[4]
        e = work[5]
        ns = cs.shape[0]
        ny = y.shape[0]
        for s in range(ns):
            for k in range(ny):
                acc = y[k]
                for r in range(s):
                    acc += dt * A[s, r] * K[r, k]
                ytmp[k] = acc
            for i in range(3):
                hd[i] = hs[s, n, i] + stepv[n, i]
            dstage = 1.0 / (cs[s] * dt) if cs[s] > 0.0 else 0.0
            ok = _rhs(ytmp, hd, hds[s, n], Fi, Fd, dblk, dstage, ctrl, kinds, opts, work,
                      K[s])
            if not ok:
                return False
            if s == 0:
                for j in range(7):
                    U0[j] = U[j]
                for i in range(3):
                    e0[i] = e[i]
        for k in range(ny):
            acc = y[k]
            for s in range(ns):
                acc += dt * bw[s] * K[s, k]
            ynew[k] = acc
        for j in range(4, 7):
            if ynew[j] > jhi[j - 4]:
                ynew[j] = jhi[j - 4]
            elif ynew[j] < jlo[j - 4]:
                ynew[j] = jlo[j - 4]
        return True


    @numba.njit
    def _impulse(y, a, lam2, jlo, jhi, J, P, winv, L):  # pragma: no cover - compiled
        """Move ``q`` along ``dq/ds = T(q) J#(q) a``, ``s`` in [0, 1] (RK4, 16 substeps)."""
        m = 16
        ds = 1.0 / m
        q = np.empty(7)
        k = np.empty((4, 7))
        for _ in range(m):
            for st in range(4):
                for j in range(7):
                    q[j] = y[j]
                    if st == 1 or st == 2:
                        q[j] += 0.5 * ds * k[st - 1, j]
                    elif st == 3:
                        q[j] += ds * k[2, j]
                jac(q, L[0], L[1], L[2], L[3], J)
                if pinv_nb(J, winv, lam2, P) < 0.0:
                    return False
                u = np.empty(7)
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
            y[j] = min(max(y[j], jlo[j - 4]), jhi[j - 4])
        return True


    @numba.njit
    def _run(n0, n1, N, t, cs, A, bw, hs, hds, pos, stepv, jump, Y, kp, ki, kd, iA, iB, iC, iD,
             dA, dB, dC, dD, i_kind, d_kind, lam2, Wi, K0, QT, sat, tau, lag, jlo, jhi, impulsive,
             dblock, Fbar, wkI, wjI, wkD, wjD, sig, jmpI, jmpD, farI, farD, eprev, Q, Uo, H,
             E, EM, HD, Fo, IS, status, fail_n, L):  # pragma: no cover - compiled
        """Integrate grid points ``n0 <= n < n1`` for every batch member."""
        nb = Y.shape[0]
        ny = Y.shape[1]
        ns = cs.shape[0]
        h = np.empty(3)
        J = np.empty((3, 7))
        P = np.empty((7, 3))
        winv = np.ones(7)
        U = np.empty(7)
        U0 = np.empty(7)
        K = np.empty((ns, ny))
        ytmp = np.empty(ny)
        ynew = np.empty(ny)
        e = np.empty(3)
        e0 = np.empty(3)
        Fi = np.zeros(3)
        Fd = np.zeros(3)
        histI = np.zeros(3)
        histD = np.zeros(3)
        slope = np.zeros(3)
        res = np.zeros(3)
        prev_slope = np.zeros(3)
        prev_res = np.zeros(3)
        hdv = np.empty(3)
        exact = i_kind == 2 or d_kind == 2
        nI = iA.shape[1]
        nD = dA.shape[1]
        tab = (cs, A, bw)
        traj = (hs, hds, stepv)
        kinds = (i_kind, d_kind, lag)
        opts = (sat, tau, jlo, jhi)
        work = (h, J, P, winv, U, e, L)
        for b in range(nb):
            if status[b] != 0:
                continue
            y = Y[b]
            ctrl = (kp[b], ki[b], kd[b], iA[b], iB[b], iC[b], iD[b], dA[b], dB[b], dC[b], dD[b],
                    lam2[b], K0[b], QT[b])
            for j in range(7):
                winv[j] = Wi[b, j]  # diagonal of W^-1 of this member (shared by work)
            for n in range(n0, n1):
                # --- left limit of the error (reference before the step, h before an impulse)
                fk(y[:7], L[0], L[1], L[2], L[3], h)
                for i in range(3):
                    prev = stepv[n - 1, i] if n > 0 else stepv[0, i]
                    EM[b, n, i] = pos[n, i] + prev - h[i]
                # --- events at the grid point: impulsive feed-forward
                dh0 = 0.0
                dh1 = 0.0
                dh2 = 0.0
                if impulsive and (jump[n, 0] != 0.0 or jump[n, 1] != 0.0 or jump[n, 2] != 0.0):
                    hb0, hb1, hb2 = h[0], h[1], h[2]
                    if not _impulse(y, jump[n], lam2[b], jlo, jhi, J, P, winv, L):
                        status[b] = 3
                        fail_n[b] = n
                        break
                    fk(y[:7], L[0], L[1], L[2], L[3], h)
                    dh0, dh1, dh2 = h[0] - hb0, h[1] - hb1, h[2] - hb2
                dh = (dh0, dh1, dh2)
                # --- record the grid point
                for i in range(3):
                    hdn = pos[n, i] + stepv[n, i]
                    HD[b, n, i] = hdn
                    H[b, n, i] = h[i]
                    E[b, n, i] = hdn - h[i]
                for j in range(7):
                    Q[b, n, j] = y[j]
                for i in range(3):
                    IS[b, n, i] = y[ny - 3 + i]
                # --- Derivative block at the major step t_n: output (u_n - u_n-1) / dt,
                # then T_prev = t_n and u(T_prev) = u_n for the stages of this step
                if d_kind == 1 or d_kind == 3:
                    for i in range(3):
                        base = 7 + 3 * nI + i * nD
                        yd = dD[b] * E[b, n, i]
                        for r in range(nD):
                            yd += dC[b, r] * y[base + r]
                        if n == 0:
                            dblock[b, 0, i] = 0.0
                        else:
                            dblock[b, 0, i] = (yd - dblock[b, 1, i]) / (t[n] - t[n - 1])
                        dblock[b, 1, i] = yd
                if n == N:
                    # final point: input with the last interval's fractional terms
                    hd = np.empty(3)
                    for i in range(3):
                        hd[i] = HD[b, n, i]
                        Fi[i] = Fbar[b, 0, i]
                        Fd[i] = Fbar[b, 1, i]
                        Fo[b, n, 0, i] = Fi[i]
                        Fo[b, n, 1, i] = Fd[i]
                    ok = _rhs(y, hd, hds[ns, n - 1], Fi, Fd, dblock[b], 0.0, ctrl, kinds, opts,
                              work, K[0])
                    for j in range(7):
                        Uo[b, n, j] = U[j]
                    break
                dt = t[n + 1] - t[n]
                if not exact:
                    ok = _rk_step(y, n, dt, tab, traj, Fi, Fd, dblock[b], ctrl, kinds, opts,
                                  work, U0, e0, K, ytmp, ynew, hdv)
                    if not ok:
                        status[b] = 3
                        fail_n[b] = n
                        break
                else:
                    # jumps of the error at t_n (reference jump minus the h jump of an impulse)
                    for i in range(3):
                        a_e = jump[n, i] - dh[i]
                        if n == 0:
                            jmpI[b, i, 0] = E[b, 0, i]
                            jmpD[b, i, 0] = 0.0
                        else:
                            jmpI[b, i, n] = a_e
                            jmpD[b, i, n] = a_e
                        eprev[b, i] = E[b, n, i]
                        # near field of the history (this block), far field precomputed
                        sI = farI[b, i, n]
                        sD = farD[b, i, n]
                        for m in range(n0, n):
                            sI += wkI[b, n - m] * sig[b, i, m]
                            sD += wkD[b, n - m] * sig[b, i, m]
                        for m in range(n0, n + 1):
                            sI += wjI[b, n - m] * jmpI[b, i, m]
                            sD += wjD[b, n - m] * jmpD[b, i, m]
                        histI[i] = sI
                        histD[i] = sD
                        # predictor: linear extrapolation of the slope (not across a jump)
                        if n > 1 and jump[n, i] == 0.0 and jump[n - 1, i] == 0.0:
                            slope[i] = 2.0 * sig[b, i, n - 1] - sig[b, i, n - 2]
                        elif n > 0:
                            slope[i] = sig[b, i, n - 1]
                        else:
                            slope[i] = 0.0
                    converged = False
                    for it in range(_MAXIT):
                        for i in range(3):
                            Fi[i] = histI[i] + wkI[b, 0] * slope[i]
                            Fd[i] = histD[i] + wkD[b, 0] * slope[i]
                        ok = _rk_step(y, n, dt, tab, traj, Fi, Fd, dblock[b], ctrl, kinds,
                                      opts, work, U0, e0, K, ytmp, ynew, hdv)
                        if not ok:
                            break
                        fk(ynew[:7], L[0], L[1], L[2], L[3], h)
                        worst = 0.0
                        for i in range(3):
                            e_new = pos[n + 1, i] + stepv[n, i] - h[i]
                            r = (e_new - eprev[b, i]) / dt - slope[i]
                            # residual r(slope) has dr/dslope in [-c, -1] (c: the task-space
                            # dynamics without lag or saturation); secant estimate, clamped
                            c = 1.0 + (ki[b, i] * wkI[b, 0] + kd[b, i] * wkD[b, 0]) * (
                                1.0 - 0.5 * kp[b, i] * dt)
                            drd = -c
                            if it > 0 and slope[i] != prev_slope[i]:
                                drd = (r - prev_res[i]) / (slope[i] - prev_slope[i])
                                drd = min(-1.0, max(-c, drd))
                            prev_slope[i] = slope[i]
                            prev_res[i] = r
                            res[i] = -r / drd
                            err = abs(r) * dt / (1.0 + abs(e_new))
                            if err > worst:
                                worst = err
                        if worst < 1e-13:
                            converged = True
                            break
                        for i in range(3):
                            slope[i] += res[i]
                    if not ok:
                        status[b] = 3
                        fail_n[b] = n
                        break
                    if not converged:
                        status[b] = 2
                        fail_n[b] = n
                        break
                    for i in range(3):
                        sig[b, i, n] = slope[i]
                        Fbar[b, 0, i] = Fi[i]
                        Fbar[b, 1, i] = Fd[i]
                        Fo[b, n, 0, i] = Fi[i]
                        Fo[b, n, 1, i] = Fd[i]
                for j in range(7):
                    Uo[b, n, j] = U0[j]
                finite = True
                for k in range(ny):
                    if not (abs(ynew[k]) < 1e8):
                        finite = False
                if not finite:
                    status[b] = 1
                    fail_n[b] = n
                    break
                for k in range(ny):
                    y[k] = ynew[k]
        return 0

    return _run, _rhs, _rk_step


@functools.cache
def _kernel(convention: str) -> Any:
    """The simulation kernels of one convention (link lengths are arguments)."""
    from .kinematics import _generic_nb

    fk, jac = _generic_nb(convention)
    return _build(fk, jac)


# ---------------------------------------------------------------------- weights
def _product_weights(alpha: float, n: int, dt: float) -> tuple[NDArray, NDArray]:
    """Interval-averaged product-integration weights of ``D^alpha``.

    For the error written as slopes ``sigma_j`` on ``[t_j, t_j+1]`` plus jumps
    ``a_m`` at ``t_m``, the average of ``D^alpha e`` (Caputo, ``alpha < 1``;
    ``alpha < 0`` the Riemann–Liouville integral) over ``[t_n, t_n+1]`` is
    ``sum_j sigma_j w_(n-j) + sum_m a_m v_(n-m)``. Returns ``(w, v)``.

    The L1 scheme (Oldham and Spanier, 1974; Lin and Xu, J. Comput. Phys.
    225, 2007) and the product-trapezoidal rule (Diethelm, Ford and Freed,
    Nonlinear Dynamics 29, 2002), averaged over the interval.
    """
    m = np.arange(n, dtype=float)
    p2 = 2.0 - alpha
    w = np.empty(n)
    w[0] = 1.0
    mm = m[1:]
    w[1:] = (mm + 1.0) ** p2 - 2.0 * mm**p2 + (mm - 1.0) ** p2
    w *= dt ** (1.0 - alpha) / math.gamma(3.0 - alpha)
    p1 = 1.0 - alpha
    v = ((m + 1.0) ** p1 - m**p1) * dt ** (-alpha) / math.gamma(2.0 - alpha)
    return w, v


def _sample_weights(scheme: str, alpha: float, n: int, dt: float) -> tuple[NDArray, NDArray]:
    """Sample-convolution weights in the slope/jump form of :func:`_product_weights`.

    A convolution quadrature on the samples, ``h^-alpha sum_k omega_k z_(n+1-k)``
    at ``t_n+1``, rewritten for ``z`` given by slopes and jumps: the weights are
    the partial sums ``C_m`` of ``omega``, ``w_m = h^(1 - alpha) C_m`` and
    ``v_m = h^-alpha C_(m+1)``. ``omega`` are the Grünwald–Letnikov weights
    (``scheme="gl"``; Grünwald 1867, Letnikov 1868) or Lubich's fractional BDF2
    weights (``"flmm"``; Ch. Lubich, "Discretized fractional calculus", SIAM J.
    Math. Anal. 17(3), 1986), both from :mod:`fotf.weights`, without starting
    weights (as :class:`fotf.operator.FractionalOperator`).
    """
    from fotf.weights import gl_weights, lubich_weights

    omega = gl_weights(alpha, n + 1) if scheme == "gl" else lubich_weights(alpha, n + 1, 2)
    C = np.cumsum(omega)
    return C[:n] * dt ** (1.0 - alpha), C[1:] * dt ** (-alpha)


class _FarField:
    """FFT far field of the history sums (Hairer, Lubich and Schlichte).

    E. Hairer, Ch. Lubich, M. Schlichte, "Fast numerical solution of nonlinear
    Volterra convolution equations", SIAM J. Sci. Stat. Comput. 6(3), 1985: the
    lower-triangular Toeplitz matrix is tiled with squares of doubling size;
    after block ``k`` the square of size ``lowbit(k)`` blocks is added by FFT.
    """

    def __init__(self, weights: dict[str, NDArray], block: int) -> None:
        self.w = weights  # name -> (B, Lw)
        self.block = block
        self._cache: dict[tuple[str, int], NDArray] = {}

    def _wf(self, name: str, L: int) -> NDArray:
        key = (name, L)
        if key not in self._cache:
            self._cache[key] = np.fft.rfft(self.w[name][:, : 2 * L], 2 * L)
        return self._cache[key]

    def update(self, k: int, sig, jmpI, jmpD, farI, farD) -> None:
        s = k & -k
        L = s * self.block
        a = (k - s) * self.block
        n_out = farI.shape[2]
        lo, hi = k * self.block, min(k * self.block + L, n_out)
        if lo >= hi:
            return
        X = np.fft.rfft(sig[:, :, a : a + L], 2 * L)
        JI = np.fft.rfft(jmpI[:, :, a : a + L], 2 * L)
        JD = np.fft.rfft(jmpD[:, :, a : a + L], 2 * L)
        yI = np.fft.irfft(
            X * self._wf("kI", L)[:, None, :] + JI * self._wf("jI", L)[:, None, :], 2 * L
        )
        yD = np.fft.irfft(
            X * self._wf("kD", L)[:, None, :] + JD * self._wf("jD", L)[:, None, :], 2 * L
        )
        farI[:, :, lo:hi] += yI[:, :, L : L + hi - lo]
        farD[:, :, lo:hi] += yD[:, :, L : L + hi - lo]


# ------------------------------------------------------------------------ result
@dataclass
class SimulationResult:
    """Time histories of one closed-loop simulation.

    Parameters
    ----------
    t : numpy.ndarray
        Grid times, shape ``(N,)``.
    q : numpy.ndarray
        Configuration, ``(N, 7)``.
    U : numpy.ndarray
        Applied inputs (after saturation, lag and joint limits), ``(N, 7)``;
        the value used on the step starting at ``t`` (its first solver stage).
    h : numpy.ndarray
        End-effector position, ``(N, 3)``.
    hd : numpy.ndarray
        Desired position (right-continuous at steps), ``(N, 3)``.
    e : numpy.ndarray
        Tracking error ``hd - h``, ``(N, 3)``.
    controller : str
        ``"PID"`` or ``"FOPID"``.
    realisation : str
        Realisation of the controller's operators.
    solver : str
        The Runge–Kutta method.
    dt : float
        Nominal step.
    step_times : tuple of float
        Reference step times within the horizon.
    options : dict
        The other simulation options (lag, saturation, joint limits, ...).
    e_left : numpy.ndarray or None
        Left limits ``e(t^-)`` of the error at the grid times, ``(N, 3)``:
        equal to `e` except at reference steps (used by the metrics to
        integrate across jumps without smearing).
    fractional : numpy.ndarray or None
        For the ``"exact"`` FOPID: the fractional terms ``D^-lam e`` and
        ``D^mu e`` (shape ``(N, 2, 3)``) used on the step starting at each grid
        time (their interval averages for ``scheme="product"``, the
        sample sums at the step's end for ``"gl"`` and ``"flmm"``); ``None``
        otherwise.
    ise_state : numpy.ndarray or None
        ``int_0^t e^2`` per axis, ``(N, 3)``, from integrator states advanced by
        the solver with the other states (``compute_metrics(...,
        ise_method="state")``).

    Examples
    --------
    >>> import numpy as np
    >>> from uam import UAM, PIDController, Trajectory, simulate
    >>> traj = Trajectory(lambda t: np.array([t, 0.0, 1.0]), lambda t: np.array([1.0, 0, 0]))
    >>> res = simulate(UAM(), PIDController(3, 0.1, 1), traj, t_final=1.0, dt=0.01)
    >>> res.q.shape, float(abs(res.e).max()) < 1e-9
    ((101, 7), True)
    """

    t: NDArray[np.float64]
    q: NDArray[np.float64]
    U: NDArray[np.float64]
    h: NDArray[np.float64]
    hd: NDArray[np.float64]
    e: NDArray[np.float64]
    controller: str
    realisation: str
    solver: str
    dt: float
    step_times: tuple[float, ...] = ()
    options: dict = field(default_factory=dict)
    e_left: NDArray[np.float64] | None = None
    fractional: NDArray[np.float64] | None = None
    ise_state: NDArray[np.float64] | None = None

    def metrics(self, **kwargs: Any):
        """Performance indices of this run (see :func:`uam.compute_metrics`).

        Parameters
        ----------
        **kwargs
            Passed to :func:`uam.compute_metrics`.

        Returns
        -------
        uam.Metrics
            ISE, IAE, ITAE, ITSE, settling time, overshoot, effort.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import UAM, PIDController, Trajectory, simulate
        >>> traj = Trajectory(lambda t: np.zeros(3), lambda t: np.zeros(3), steps=[(0.5, 0.1)])
        >>> res = simulate(UAM(), PIDController(3, 0, 0), traj, t_final=1.0, dt=0.01)
        >>> m = res.metrics()
        >>> m.ise.shape
        (3,)
        """
        from .metrics import compute_metrics

        return compute_metrics(self, **kwargs)

    def to_timeresponse(self) -> control.TimeResponseData:
        """The run as a ``control.TimeResponseData``.

        Outputs are ``h`` (``x_ee, y_ee, z_ee``) and ``e`` (``ex, ey, ez``),
        inputs the seven ``U``, states the seven ``q``.

        Returns
        -------
        control.TimeResponseData
            With named signals.

        Examples
        --------
        >>> import numpy as np
        >>> from uam import UAM, PIDController, Trajectory, simulate
        >>> traj = Trajectory(lambda t: np.zeros(3), lambda t: np.zeros(3))
        >>> r = simulate(UAM(), PIDController(1, 0, 0), traj, 0.1, 0.01).to_timeresponse()
        >>> r.output_labels[:3], r.outputs.shape
        (['x_ee', 'y_ee', 'z_ee'], (6, 11))
        """
        return control.TimeResponseData(
            self.t,
            np.vstack([self.h.T, self.e.T]),
            self.q.T,
            self.U.T,
            output_labels=["x_ee", "y_ee", "z_ee", "ex", "ey", "ez"],
            input_labels=list(INPUT_NAMES),
            state_labels=list(Q_NAMES),
            title=f"{self.controller} ({self.realisation}), {self.solver}, dt={self.dt}",
        )


# --------------------------------------------------------------------- validation
def _positive_real(value: Any, name: str) -> float:
    if not isinstance(value, numbers.Real) or isinstance(value, bool):
        raise TypeError(f"{name} must be a positive real number, got {value!r}")
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be positive and finite, got {value!r}")
    return v


def _float_array(value: Any, name: str, what: str) -> NDArray[np.float64]:
    """``value`` as a float array; TypeError naming `name` for non-numbers."""
    arr = np.asarray(value)
    if isinstance(value, str | bytes) or arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must be {what}, got {value!r}")
    return arr.astype(float)


def _per_input(value: Any, name: str, allow_zero: bool) -> NDArray[np.float64]:
    arr = _float_array(value, name, "a number or 7 numbers (one per input)")
    if arr.ndim == 0:
        arr = np.full(7, float(arr))
    if arr.shape != (7,):
        raise ValueError(f"{name} must be a scalar or have 7 entries (one per input), "
                         f"got shape {arr.shape}")
    # a lag must be finite (tau = inf would freeze that input); a saturation may be inf
    bad = np.isnan(arr) | (arr < 0) | ((arr == 0) & (not allow_zero))
    if allow_zero:
        bad |= np.isinf(arr)
    if np.any(bad):
        what = "finite and >= 0" if allow_zero else "> 0 (inf allowed)"
        raise ValueError(f"{name} entries must be {what}, got {arr.tolist()}")
    return arr


def _joint_limits(value: Any) -> tuple[NDArray, NDArray]:
    if value is None:
        return np.full(3, -np.inf), np.full(3, np.inf)
    arr = _float_array(value, "joint_limits", "[[lo1, hi1], [lo2, hi2], [lo3, hi3]] (rad)")
    if arr.shape != (3, 2) or np.any(np.isnan(arr)) or np.any(arr[:, 0] >= arr[:, 1]):
        raise ValueError(
            "joint_limits must be [[lo1, hi1], [lo2, hi2], [lo3, hi3]] (rad) with lo < hi, "
            f"got {value!r}"
        )
    return arr[:, 0].copy(), arr[:, 1].copy()


def _initial_configuration(model: UAM, trajectory: Trajectory, q0: Any) -> NDArray:
    if q0 is None:
        q = model.qh.copy()
        q[:3] = 0.0
        q[:3] = trajectory.hd(0.0) - model.fkine(q)
        return q
    arr = _float_array(q0, "q0", f"7 real numbers {Q_NAMES}")
    if arr.shape != (7,):
        raise ValueError(f"q0 must have 7 entries {Q_NAMES}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"q0 must be finite, got {arr.tolist()}")
    return arr.copy()


def _stack_specs(controllers: list) -> dict[str, Any]:
    specs = [c._spec() for c in controllers]
    first = specs[0]
    for k, s in enumerate(specs[1:], start=1):
        same = (
            s.i_kind == first.i_kind
            and s.d_kind == first.d_kind
            and s.i_filter.nx == first.i_filter.nx
            and s.d_filter.nx == first.d_filter.nx
            and s.impulsive == first.impulsive
            and type(controllers[k]) is type(controllers[0])
            and controllers[k].realisation == controllers[0].realisation
        )
        if not same:
            raise ValueError(
                "all controllers of a batch must have the same type, realisation and "
                f"feed-forward; controller {k} ({controllers[k]!r}) differs from "
                f"controller 0 ({controllers[0]!r})"
            )
    return {
        "kp": np.array([s.kp for s in specs]),
        "ki": np.array([s.ki for s in specs]),
        "kd": np.array([s.kd for s in specs]),
        "iA": np.array([s.i_filter.A for s in specs]).reshape(len(specs), first.i_filter.nx,
                                                              first.i_filter.nx),
        "iB": np.array([s.i_filter.B for s in specs]).reshape(len(specs), -1),
        "iC": np.array([s.i_filter.C for s in specs]).reshape(len(specs), -1),
        "iD": np.array([s.i_filter.D for s in specs]),
        "dA": np.array([s.d_filter.A for s in specs]).reshape(len(specs), first.d_filter.nx,
                                                              first.d_filter.nx),
        "dB": np.array([s.d_filter.B for s in specs]).reshape(len(specs), -1),
        "dC": np.array([s.d_filter.C for s in specs]).reshape(len(specs), -1),
        "dD": np.array([s.d_filter.D for s in specs]),
        "lam2": np.array([s.lam2 for s in specs]),
        "winv": np.array([s.winv for s in specs]),
        "null_gain": np.array([s.null_gain for s in specs]),
        "null_target": [s.null_target for s in specs],
        "i_kind": first.i_kind,
        "d_kind": first.d_kind,
        "i_order": np.array([s.i_order for s in specs]),
        "d_order": np.array([s.d_order for s in specs]),
        "impulsive": first.impulsive,
        "scheme": [s.scheme for s in specs],
        "nI": first.i_filter.nx,
        "nD": first.d_filter.nx,
    }


def _grid(trajectory: Trajectory, t_final: float, dt: float, hold: bool, exact: bool):
    ratio = t_final / dt
    N = int(round(ratio))
    if N < 1 or abs(N - ratio) > 1e-9 * max(1.0, ratio):
        raise ValueError(
            f"t_final must be a positive integer multiple of dt; t_final / dt = {ratio!r} "
            f"(t_final={t_final!r}, dt={dt!r})"
        )
    t = np.arange(N + 1) * dt
    extra = []
    for ts in trajectory.step_times:
        if ts <= 0.0 or ts > t_final:
            continue
        k = ts / dt
        if abs(k - round(k)) <= 1e-9 * max(1.0, k):
            continue
        if hold:
            continue
        if exact:
            raise ValueError(
                f"the 'exact' fractional realisation needs a uniform grid: the step time {ts} "
                f"is not a multiple of dt={dt}; choose a dt that divides it or set "
                "hold_steps_in_stages=True (Simulink Step-block semantics)"
            )
        extra.append(ts)
    if extra:
        t = np.union1d(t, np.array(extra))
    # snap grid points that are step times (within round-off) onto the step times
    st = np.array([ts for ts in trajectory.step_times if 0 < ts <= t_final])
    if st.size:  # also with hold: a step "on" the grid up to round-off is seen there
        idx = np.clip(np.searchsorted(t, st), 1, t.size - 1)
        for i, ts in zip(idx, st, strict=True):
            j = i if abs(t[i] - ts) < abs(t[i - 1] - ts) else i - 1
            if abs(t[j] - ts) <= 1e-9 * max(1.0, abs(ts)):
                t[j] = ts
    return t


# -------------------------------------------------------------------------- driver
def simulate_batch(
    model: UAM,
    controllers: list[PIDController | FOPIDController],
    trajectory: Trajectory,
    t_final: float,
    dt: float,
    solver: Literal["euler", "heun", "bogacki-shampine", "rk4"] = "rk4",
    q0: ArrayLike | None = None,
    velocity_lag: ArrayLike | None = None,
    saturation: ArrayLike | None = None,
    joint_limits: ArrayLike | None = None,
    hold_steps_in_stages: bool = False,
) -> list[SimulationResult]:
    """Simulate several controllers of one kind at once (a parameter sweep).

    All controllers must share their type, realisation and feed-forward (their
    gains and fractional orders may differ); the loop runs over the batch
    inside one compiled kernel and the FFT far field of the ``"exact"``
    operators is batched. The results equal separate :func:`simulate` runs.

    This is a convenience, not a speed-up: the cost is the members' own work,
    so a batch takes about as long as the same runs one by one
    (``benchmarks/bench_uam.py``: 16 exact-FOPID runs of 60 s, 9.3 to 9.7 s
    batched against 8.2 to 9.3 s separately). See :doc:`/uam_simulation`
    (Sweeps).

    Parameters
    ----------
    model : UAM
        Kinematic model.
    controllers : sequence of PIDController or FOPIDController
        The controllers, length ``B >= 1``.
    trajectory : Trajectory
        Desired end-effector trajectory.
    t_final : float
        Horizon in s, an integer multiple of `dt`.
    dt : float
        Step in s.
    solver : {"euler", "heun", "bogacki-shampine", "rk4"}, default "rk4"
        See :func:`simulate`.
    q0 : array_like, optional
        See :func:`simulate`.
    velocity_lag : float or array_like, optional
        See :func:`simulate`.
    saturation : float or array_like, optional
        See :func:`simulate`.
    joint_limits : array_like, optional
        See :func:`simulate`.
    hold_steps_in_stages : bool, default False
        See :func:`simulate`.

    Returns
    -------
    list of SimulationResult
        One per controller.

    Raises
    ------
    SimulationDivergedError
        If any member diverges (its ``batch_index`` says which).

    Examples
    --------
    >>> import numpy as np
    >>> from uam import UAM, PIDController, Trajectory, simulate_batch
    >>> traj = Trajectory(lambda t: np.zeros(3), lambda t: np.zeros(3), steps=[(0.1, 1.0)])
    >>> runs = simulate_batch(UAM(), [PIDController(kp, 0, 0) for kp in (1, 2)], traj, 1, 0.01)
    >>> [round(float(r.e[-1, 0]), 4) for r in runs]
    [0.4066, 0.1653]
    """
    if not isinstance(model, UAM):
        raise TypeError(f"model must be a uam.UAM, got {type(model).__name__}")
    if not isinstance(trajectory, Trajectory):
        raise TypeError(f"trajectory must be a uam.Trajectory, got {type(trajectory).__name__}")
    controllers = list(controllers)
    if not controllers:
        raise ValueError("controllers must hold at least one controller, got none")
    for k, c in enumerate(controllers):
        if not isinstance(c, PIDController | FOPIDController):
            raise TypeError(
                f"controllers[{k}] must be a PIDController or FOPIDController, "
                f"got {type(c).__name__}"
            )
    if solver not in SOLVERS:
        raise ValueError(f"solver must be one of {SOLVERS}, got {solver!r}")
    if not isinstance(hold_steps_in_stages, bool):
        raise TypeError(
            f"hold_steps_in_stages must be True or False, got {hold_steps_in_stages!r}"
        )
    t_final = _positive_real(t_final, "t_final")
    dt = _positive_real(dt, "dt")
    spec = _stack_specs(controllers)
    exact = spec["i_kind"] == EXACT or spec["d_kind"] == EXACT
    lag = velocity_lag is not None
    tau = _per_input(velocity_lag, "velocity_lag", True) if lag else np.zeros(7)
    sat = _per_input(saturation, "saturation", False) if saturation is not None else np.full(
        7, np.inf)
    jlo, jhi = _joint_limits(joint_limits)
    if spec["impulsive"] and (lag or saturation is not None):
        raise ValueError(
            "feedforward='impulsive' cannot be combined with velocity_lag or saturation: an "
            "impulse in U cannot pass through a lag or a saturation"
        )
    q_init = _initial_configuration(model, trajectory, q0)
    if joint_limits is not None and np.any((q_init[4:] < jlo) | (q_init[4:] > jhi)):
        which = "q0" if q0 is not None else "the default q0 (arm at model.qh)"
        raise ValueError(
            f"{which} has joints theta1..theta3 = {q_init[4:].tolist()} outside joint_limits "
            f"{np.column_stack([jlo, jhi]).tolist()}; pass a q0 inside the limits"
        )

    t = _grid(trajectory, t_final, dt, hold_steps_in_stages, exact)
    N = t.size - 1
    cs, A, bw = _TABLEAUX[solver]
    ns = cs.size
    dts = np.diff(t)
    tst = (t[:-1, None] + cs[None, :] * dts[:, None]).T  # (ns, N)
    vec = trajectory._call
    hs = np.empty((ns, N, 3))
    hds = np.empty((ns + 1, N, 3))
    for s in range(ns):
        hs[s] = vec(trajectory._position, "position", tst[s])
        hds[s] = vec(trajectory._velocity, "velocity", tst[s])
    pos = vec(trajectory._position, "position", t)
    hds[ns] = vec(trajectory._velocity, "velocity", t[1:])  # at t_n+1, for the last record
    stepv = trajectory.step_sum(t, side="right")
    jump = np.zeros((N + 1, 3))
    jump[1:] = np.diff(stepv, axis=0)

    B = len(controllers)
    nI, nD = spec["nI"], spec["nD"]
    ia = 7 + 3 * nI + 3 * nD
    ny = ia + 7 + 3  # q, filter states, lag states, ISE integrators
    Y = np.zeros((B, ny))
    Y[:, :7] = q_init
    _run = _kernel(model.convention)[0]
    lengths = model.params.as_array()
    null_target = np.array([model.qh[4:] if qt is None else qt for qt in spec["null_target"]])
    if lag:
        # the lag starts in steady state with the command at t = 0 (terms of the
        # derivative/fractional channels taken as zero)
        J = model.jacobian(q_init)
        e0 = pos[0] + stepv[0] - model.fkine(q_init)
        for b in range(B):
            v = hds[0, 0] + spec["kp"][b] * e0
            Jw = J * spec["winv"][b]
            Pb = Jw.T @ np.linalg.inv(Jw @ J.T + spec["lam2"][b] * np.eye(3))
            u0 = np.zeros(7)
            u0[4:] = spec["null_gain"][b] * (null_target[b] - q_init[4:])
            u = np.clip(u0 + Pb @ (v - J @ u0), -sat, sat)
            Y[b, ia:ia + 7] = np.where(tau > 0, u, 0.0)
    Npad = ((N + _BLOCK - 1) // _BLOCK) * _BLOCK if exact else 1
    Lw = 2 * Npad if exact else 1
    wts = {"kI": np.zeros((B, Lw)), "jI": np.zeros((B, Lw)), "kD": np.zeros((B, Lw)),
           "jD": np.zeros((B, Lw))}
    if exact:
        for b in range(B):
            scheme = spec["scheme"][b]
            for ch, order in (("I", spec["i_order"][b]), ("D", spec["d_order"][b])):
                if scheme == "product":
                    wts["k" + ch][b], wts["j" + ch][b] = _product_weights(order, Lw, dt)
                else:
                    wts["k" + ch][b], wts["j" + ch][b] = _sample_weights(scheme, order, Lw, dt)
    sig = np.zeros((B, 3, Npad))
    jmpI = np.zeros((B, 3, Npad))
    jmpD = np.zeros((B, 3, Npad))
    farI = np.zeros((B, 3, Npad))
    farD = np.zeros((B, 3, Npad))
    Q = np.zeros((B, N + 1, 7))
    Uo = np.zeros((B, N + 1, 7))
    H = np.zeros((B, N + 1, 3))
    E = np.zeros((B, N + 1, 3))
    EM = np.zeros((B, N + 1, 3))
    Fo = np.zeros((B, N + 1, 2, 3))
    IS = np.zeros((B, N + 1, 3))
    HD = np.zeros((B, N + 1, 3))
    status = np.zeros(B, dtype=np.int64)
    fail_n = np.full(B, -1, dtype=np.int64)
    dblock = np.zeros((B, 2, 3))
    Fbar = np.zeros((B, 2, 3))
    eprev = np.zeros((B, 3))

    def call(n0: int, n1: int) -> None:
        _run(n0, n1, N, t, cs, A, bw, hs, hds, pos, stepv, jump, Y, spec["kp"], spec["ki"],
             spec["kd"], spec["iA"], spec["iB"], spec["iC"], spec["iD"], spec["dA"],
             spec["dB"], spec["dC"], spec["dD"], spec["i_kind"], spec["d_kind"], spec["lam2"],
             spec["winv"], spec["null_gain"], null_target,
             sat, tau, lag, jlo, jhi, spec["impulsive"], dblock, Fbar, wts["kI"],
             wts["jI"], wts["kD"], wts["jD"], sig, jmpI, jmpD, farI, farD, eprev, Q, Uo,
             H, E, EM, HD, Fo, IS, status, fail_n, lengths)

    if exact:
        far = _FarField(wts, _BLOCK)
        nblocks = Npad // _BLOCK
        for k in range(nblocks):
            if k > 0:
                far.update(k, sig, jmpI, jmpD, farI, farD)
            n0 = k * _BLOCK
            n1 = min(n0 + _BLOCK, N) if k < nblocks - 1 else N + 1
            call(n0, n1)
            if np.any(status != _OK):
                break
    else:
        call(0, N + 1)
    for b in range(B):
        if status[b] != _OK:
            n = int(fail_n[b])
            raise SimulationDivergedError(
                f"simulation failed at t = {t[n]:.6g} s (controller {b}): "
                f"{_REASONS[int(status[b])]}",
                float(t[n]),
                Y[b, :7].copy(),
                b,
            )
    steps = tuple(ts for ts in trajectory.step_times if 0 < ts <= t_final)
    options = {
        "velocity_lag": None if not lag else tau.copy(),
        "saturation": None if saturation is None else sat.copy(),
        "joint_limits": None if joint_limits is None else np.column_stack([jlo, jhi]),
        "hold_steps_in_stages": hold_steps_in_stages,
        "feedforward": controllers[0].feedforward,
    }
    return [
        SimulationResult(
            t.copy(), Q[b], Uo[b], H[b], HD[b], E[b], controllers[b].name,
            controllers[b].realisation, solver, dt, steps, options | {"ik": controllers[b].ik},
            EM[b],
            Fo[b] if exact else None, IS[b],
        )
        for b in range(B)
    ]


def simulate(
    model: UAM,
    controller: PIDController | FOPIDController,
    trajectory: Trajectory,
    t_final: float,
    dt: float,
    solver: Literal["euler", "heun", "bogacki-shampine", "rk4"] = "rk4",
    q0: ArrayLike | None = None,
    velocity_lag: ArrayLike | None = None,
    saturation: ArrayLike | None = None,
    joint_limits: ArrayLike | None = None,
    hold_steps_in_stages: bool = False,
) -> SimulationResult:
    r"""Simulate the UAM under a task-space controller on a fixed grid.

    Parameters
    ----------
    model : UAM
        Kinematic model (its numba kernels are used).
    controller : PIDController or FOPIDController
        The control law and its realisation.
    trajectory : Trajectory
        Desired end-effector trajectory.
    t_final : float
        Horizon in s; must be an integer multiple of `dt` (``ValueError``
        otherwise).
    dt : float
        Step in s.
    solver : {"euler", "heun", "bogacki-shampine", "rk4"}, default "rk4"
        Fixed-step explicit Runge–Kutta method (Simulink ode1, ode2, ode3,
        ode4) for the integer-order states.
    q0 : array_like, optional
        Initial configuration (7,). Default: *on the trajectory*, the arm at the
        home pose ``model.qh`` (``psi = 0``, ``theta = [0, pi/4, pi/4]``) and the
        quadrotor position solved from ``fkine(q0) = hd(0)``.
    velocity_lag : float or array_like, optional
        Time constants ``tau`` (scalar or (7,), s) of a first-order velocity
        tracking lag ``U' = (U_cmd - U) / tau`` (``tau = 0``: no lag on that
        input). The lag states start at the command of ``t = 0`` computed with
        the derivative and fractional terms zero. Default: perfect velocity
        tracking (the paper's assumption).
    saturation : float or array_like, optional
        Limits ``|U_cmd_j| <= saturation_j`` (scalar or (7,), ``inf`` allowed),
        applied to the command before the lag.
    joint_limits : array_like, optional
        ``[[lo, hi]] * 3`` for ``theta1..theta3`` (rad): the joint is clamped
        into the range and its rate is zeroed while it pushes outwards.
    hold_steps_in_stages : bool, default False
        Simulink ``Step``-block semantics: step times are not inserted into the
        grid; a step shows at the first major step at or after its time and is
        held through the stages. (With step times on the grid both settings
        give the same result.)

    Returns
    -------
    SimulationResult
        Time histories and metadata.

    Raises
    ------
    SimulationDivergedError
        If the state becomes non-finite or exceeds ``1e8``, the pseudoinverse
        fails, or the implicit fractional step does not converge; carries the
        time and configuration of the last good grid point.
    ValueError, TypeError
        On bad arguments.

    Notes
    -----
    The page :doc:`/uam_simulation` describes the grid, the events
    and the exact fractional scheme. With ``feedforward="impulsive"`` each
    reference step ``a`` at ``t_k`` moves the configuration instantaneously
    along ``dq/ds = T(q) J#(q) a``, ``s in [0, 1]`` (16 RK4 substeps), the
    configuration that an impulse ``a delta(t - t_k)`` in ``hd'`` produces; with
    ``J#`` the pseudoinverse ``h`` jumps by exactly ``a`` (up to the substep
    error). The recorded sample at ``t_k`` is the one after the jump.

    A controller with ``null_gain > 0`` adds the null-space home task of
    :func:`uam.ik.resolve` / :func:`uam.ik.home_task` to the command,
    ``U = J# v + (I - J# J) U0`` (arm joints ``theta1..theta3`` pulled toward
    the controller's ``null_target``, default ``model.qh[4:]``); with
    ``ik="pinv"`` it leaves ``hdot`` and the error unchanged.

    References: the L1 scheme for the Caputo derivative, K. B. Oldham and
    J. Spanier, *The Fractional Calculus*, Academic Press, 1974, and Y. Lin and
    C. Xu, J. Comput. Phys. 225, 2007; the product-trapezoidal rule for the
    fractional integral, K. Diethelm, N. J. Ford and A. D. Freed, Nonlinear
    Dynamics 29, 2002; the FFT splitting, E. Hairer, Ch. Lubich and
    M. Schlichte, SIAM J. Sci. Stat. Comput. 6(3), 1985; the Runge–Kutta
    tableaux, J. C. Butcher, *Numerical Methods for Ordinary Differential
    Equations*, Wiley, 2008 (Bogacki–Shampine: Appl. Math. Lett. 2(4), 1989).

    Examples
    --------
    >>> import numpy as np
    >>> from uam import UAM, PIDController, Trajectory, simulate
    >>> traj = Trajectory(lambda t: np.zeros(3), lambda t: np.zeros(3), steps=[(0.5, 0.1)])
    >>> res = simulate(UAM(), PIDController(2.0, 0.0, 0.0), traj, t_final=1.5, dt=0.001)
    >>> # e' = -kp e after the step: e(1.5) = 0.1 exp(-2)
    >>> bool(abs(res.e[-1, 0] - 0.1 * np.exp(-2.0)) < 1e-9)
    True
    """
    return simulate_batch(
        model, [controller], trajectory, t_final, dt, solver=solver, q0=q0,
        velocity_lag=velocity_lag, saturation=saturation, joint_limits=joint_limits,
        hold_steps_in_stages=hold_steps_in_stages,
    )[0]
