r"""The compiled closed loop of the dynamic model: outer law, inner loops, plant, RK4.

:func:`run` integrates ``M(q) qddot + bias(q, qdot) = B(q) w + f_drag + f_gust``
with the inputs ``w`` of the inner loops (:meth:`uam.dynamics.InnerLoops.wrench`,
the same arithmetic) following the command ``U`` of the paper's task-space law
(:mod:`uam.dynamics.outer`), all evaluated at every stage of the classical RK4 on
the grid. The model's terms are the generated kernels of
:meth:`uam.dynamics.DynamicUAM.compiled_kernels`; the kinematics of the law are
those of :mod:`uam._kinematics_generated`; the fractional operators' stage values
are those of :mod:`uam.dynamics.memory`.

Arguments are a few named tuples grouped by meaning (:class:`uam.solvers.Grid`
for the reference, :class:`Vehicle`, :class:`OuterLaw`, :class:`Gust1Cos`,
:class:`Record`), as the kinematic loop of :mod:`uam.closed_loop`; numba compiles
them as typed structures and caches the kernel on disk (kept consistent with its
sources by :mod:`uam._numba_cache`).

A state that leaves the model's validity ends the run: ``Record.status`` says
why (:data:`STOP_REASONS`), ``Record.info`` which coordinate and its value, and
the samples up to the last valid one are kept (``Record.last``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from .._kinematics_generated import fkine_jacobian_nb, fkine_nb
from ..ik_kernels import pinv_nb
from ._generated import bias_nb, input_map_nb, mass_matrix_nb

#: ``Record.status`` values: reached the end, tilt past ``max_tilt``, a joint outside its
#: limits, a non-finite state, the law's ``J W^-1 J^T + lam2 I`` not positive definite
OK, TILT, JOINT, OVERFLOW, SINGULAR = 0, 1, 2, 3, 4
STOP_REASONS = ("", "tilt past max_tilt", "joint outside its limits", "the state overflowed",
                "J W^-1 J^T + damping^2 I is not positive definite")

_C = (0.0, 0.5, 0.5, 1.0)  # classical RK4: stage offsets; stage s adds h c_s k_(s-1)


class Vehicle(NamedTuple):
    """The plant and its inner loops, as the kernel reads them.

    Attributes: ``p`` the model's parameter vector; ``L`` the kinematic lengths
    ``(l1, l2, l3, lc)`` and ``conv`` the convention index of the law's
    ``fkine``; ``wv, wa, wj`` the loop bandwidths; ``saturate``; ``mixer``
    ``(4, 4)`` and ``mixer_inv``; ``fmin, fmax`` rotor thrust limits;
    ``tau_max`` (3,) joint torques; ``drag`` (3,) body-axis linear drag;
    ``max_tilt``; ``jlo, jhi`` (3,) joint limits.
    """

    p: np.ndarray
    L: np.ndarray
    conv: int
    wv: float
    wa: float
    wj: float
    saturate: bool
    mixer: np.ndarray
    mixer_inv: np.ndarray
    fmin: float
    fmax: float
    tau_max: np.ndarray
    drag: np.ndarray
    max_tilt: float
    jlo: np.ndarray
    jhi: np.ndarray


class OuterLaw(NamedTuple):
    """The task-space law: gains (3,), ``winv`` (7,), ``lam2`` and the fractional memory.

    ``fractional``: an exact FOPID (else the PID with the ideal derivative);
    ``w0`` ``(2, N+2)`` and ``wh`` ``(2, N+1)`` the stage weights
    (:func:`uam.dynamics.memory.stage_weights`, ``c = 0`` and ``1/2``) and ``v``
    ``(2, N+1)`` the jump weights of the integral (row 0) and the derivative
    (row 1); ``jump_n`` the grid indices where the error can jump (0 and the
    reference steps).
    """

    kp: np.ndarray
    ki: np.ndarray
    kd: np.ndarray
    winv: np.ndarray
    lam2: float
    fractional: bool
    w0: np.ndarray
    wh: np.ndarray
    v: np.ndarray
    jump_n: np.ndarray


class Gust1Cos(NamedTuple):
    """A force ``(F/2) (1 - cos(2 pi (t - start) / duration))`` on the vehicle, world frame.

    ``force`` (3,) its peak; zero for no disturbance.
    """

    start: float
    duration: float
    force: np.ndarray


class Record(NamedTuple):
    """Histories ``(N+1, ...)``: ``q, qdot`` (9), ``U, w`` (7), ``h, e, e_left`` (3);
    the memory ``slope`` (N+1, 3); ``status``, ``last`` (1,) ints, ``info`` (2,)
    (the coordinate's index and value at a stop)."""

    q: np.ndarray
    qdot: np.ndarray
    U: np.ndarray
    w: np.ndarray
    h: np.ndarray
    e: np.ndarray
    e_left: np.ndarray
    slope: np.ndarray
    status: np.ndarray
    last: np.ndarray
    info: np.ndarray


@numba.njit(cache=True)
def gust_force(g, t, out):  # pragma: no cover - compiled
    """Write the gust's force at time `t` into `out` (3,)."""
    s = 0.0
    if g.duration > 0.0 and g.start <= t <= g.start + g.duration:
        s = 0.5 * (1.0 - math.cos(2.0 * math.pi * (t - g.start) / g.duration))
    for i in range(3):
        out[i] = s * g.force[i]


@numba.njit(cache=True)
def _chol_solve(M, r, out):  # pragma: no cover - compiled
    """``out = M^-1 r`` for a symmetric positive definite `M` (Cholesky, in place of M)."""
    n = M.shape[0]
    for j in range(n):
        d = M[j, j]
        for k in range(j):
            d -= M[j, k] * M[j, k]
        d = math.sqrt(d)
        M[j, j] = d
        for i in range(j + 1, n):
            s = M[i, j]
            for k in range(j):
                s -= M[i, k] * M[j, k]
            M[i, j] = s / d
    for i in range(n):
        s = r[i]
        for k in range(i):
            s -= M[i, k] * out[k]
        out[i] = s / M[i, i]
    for i in range(n - 1, -1, -1):
        s = out[i]
        for k in range(i + 1, n):
            s -= M[k, i] * out[k]
        out[i] = s / M[i, i]


@numba.njit(cache=True, inline="always")
def _row(M, b, qdd, i):  # pragma: no cover - compiled
    """``(M qdd + b)[i]``: a row of the computed torque."""
    s = b[i]
    for k in range(9):
        s += M[i, k] * qdd[k]
    return s


@numba.njit(cache=True)
def wrench(veh, q, qd, u, M, b, qdd, w):  # pragma: no cover - compiled
    """:meth:`uam.dynamics.InnerLoops.wrench`: the inputs `w` (7,) for the command `u`."""
    phi = q[3]
    theta = q[4]
    cy = math.cos(q[5])
    sy = math.sin(q[5])
    wv = veh.wv
    qdd[0] = wv * (cy * u[0] - sy * u[1] - qd[0])
    qdd[1] = wv * (sy * u[0] + cy * u[1] - qd[1])
    qdd[2] = wv * (u[2] - qd[2])
    qdd[3] = 0.0
    qdd[4] = 0.0
    qdd[5] = wv * (u[3] - qd[5])
    for j in range(3):
        qdd[6 + j] = veh.wj * (u[4 + j] - qd[6 + j])
    f0 = _row(M, b, qdd, 0)
    f1 = _row(M, b, qdd, 1)
    f2 = _row(M, b, qdd, 2)
    n0 = cy * f0 + sy * f1
    n1 = -sy * f0 + cy * f1
    theta_d = math.atan2(n0, f2)
    phi_d = math.atan2(-n1, math.hypot(n0, f2))
    wa = veh.wa
    qdd[3] = wa * wa * (phi_d - phi) - 2.0 * wa * qd[3]
    qdd[4] = wa * wa * (theta_d - theta) - 2.0 * wa * qd[4]
    sp = math.sin(phi)
    cp = math.cos(phi)
    st = math.sin(theta)
    ct = math.cos(theta)
    t0, t1, t2, t3, t4, t5 = (_row(M, b, qdd, 0), _row(M, b, qdd, 1), _row(M, b, qdd, 2),
                              _row(M, b, qdd, 3), _row(M, b, qdd, 4), _row(M, b, qdd, 5))
    w[0] = (cy * st * cp + sy * sp) * t0 + (sy * st * cp - cy * sp) * t1 + ct * cp * t2
    # W^T x = tau[3:6], W the Euler-rate Jacobian [[1, 0, -st], [0, cp, sp ct], [0, -sp, cp ct]]
    w[1] = t3
    r2 = (t5 + st * t3) / ct
    w[2] = cp * t4 + sp * r2
    w[3] = -sp * t4 + cp * r2
    for j in range(3):
        w[4 + j] = _row(M, b, qdd, 6 + j)
    if veh.saturate:
        A = veh.mixer
        Ai = veh.mixer_inv
        f = np.empty(4)
        for i in range(4):
            s = 0.0
            for k in range(4):
                s += Ai[i, k] * w[k]
            f[i] = min(max(s, veh.fmin), veh.fmax)
        for i in range(4):
            s = 0.0
            for k in range(4):
                s += A[i, k] * f[k]
            w[i] = s
        for j in range(3):
            w[4 + j] = min(max(w[4 + j], -veh.tau_max[j]), veh.tau_max[j])


class _Scratch(NamedTuple):
    """Scratch arrays of a stage (allocated once per run)."""

    qk: np.ndarray
    h: np.ndarray
    J: np.ndarray
    P: np.ndarray
    M: np.ndarray
    b: np.ndarray
    B: np.ndarray
    qdd: np.ndarray
    rhs: np.ndarray
    fg: np.ndarray
    e: np.ndarray
    hist: np.ndarray
    kz: np.ndarray


@numba.njit(cache=True)
def _scratch():  # pragma: no cover - compiled
    return _Scratch(np.empty(7), np.empty(3), np.empty((3, 7)), np.empty((7, 3)),
                    np.empty((9, 9)), np.empty(9), np.empty((9, 7)), np.empty(9),
                    np.empty(9), np.empty(3), np.empty(3), np.zeros((3, 2, 3)),
                    np.zeros((4, 3)))


@numba.njit(cache=True, inline="always")
def _kinematic_config(q, qk):  # pragma: no cover - compiled
    """:meth:`DynamicUAM.kinematic_config` of `q` into `qk` (7,), returned."""
    for j in range(3):
        qk[j] = q[j]
        qk[4 + j] = q[6 + j]
    qk[3] = q[5]
    return qk


@numba.njit(cache=True)
def _stage(at, state, grid, veh, law, gust, rec, sc, out):  # pragma: no cover
    """Stage ``s`` of the step from ``t_n`` at time ``t`` (``at = (s, n, t)``) from the
    stage's ``state = (q, qd, z)``: writes ``out = (acc (9,), U (7,), w (7,))``.

    Returns False when the law's pseudoinverse fails.
    """
    s, n, t = at
    q, qd, z = state
    acc, U, w = out
    qk = _kinematic_config(q, sc.qk)
    h = sc.h
    J = sc.J
    fkine_jacobian_nb(veh.conv, qk, veh.L, h, J)
    e = sc.e
    for i in range(3):
        e[i] = grid.hs[s, n, i] + grid.stepv[n, i] - h[i] if n < grid.hs.shape[1] \
            else grid.pos[n, i] + grid.stepv[n, i] - h[i]
        sc.kz[s, i] = e[i]
    if n < grid.hs.shape[1]:
        hdd = grid.hds[s, n]
    else:  # the last grid point: the derivative at t_N
        hdd = grid.hds[4, n - 1]
    vI = np.empty(3)
    vD = np.empty(3)
    if law.fractional:
        c = _C[s]
        row = 0 if s == 0 else (2 if s == 3 else 1)
        for i in range(3):
            slope = (e[i] - rec.e[n, i]) / (c * (grid.t[1] - grid.t[0])) if c > 0.0 else 0.0
            for ch in range(2):
                wp = law.w0[ch, 1] if s == 3 else law.wh[ch, 0]
                val = sc.hist[row, ch, i] + slope * wp
                if ch == 0:
                    vI[i] = val
                else:
                    vD[i] = val
    else:
        dt = grid.t[1] - grid.t[0]
        cy = math.cos(q[5])
        sy = math.sin(q[5])
        uq0 = cy * qd[0] + sy * qd[1]
        uq1 = -sy * qd[0] + cy * qd[1]
        for i in range(3):
            vI[i] = z[i] + dt * _C[s] * sc.kz[s - 1, i] if s > 0 else z[i]
            hdot = (J[i, 0] * uq0 + J[i, 1] * uq1 + J[i, 2] * qd[2] + J[i, 3] * qd[5]
                    + J[i, 4] * qd[6] + J[i, 5] * qd[7] + J[i, 6] * qd[8])
            vD[i] = hdd[i] - hdot
    P = sc.P
    if pinv_nb(J, law.winv, law.lam2, P) < 0.0:
        return False
    v0 = hdd[0] + law.kp[0] * e[0] + law.ki[0] * vI[0] + law.kd[0] * vD[0]
    v1 = hdd[1] + law.kp[1] * e[1] + law.ki[1] * vI[1] + law.kd[1] * vD[1]
    v2 = hdd[2] + law.kp[2] * e[2] + law.ki[2] * vI[2] + law.kd[2] * vD[2]
    for j in range(7):
        U[j] = P[j, 0] * v0 + P[j, 1] * v1 + P[j, 2] * v2
    M = sc.M
    b = sc.b
    B = sc.B
    mass_matrix_nb(q, veh.p, M)
    bias_nb(q, qd, veh.p, b)
    input_map_nb(q, veh.p, B)
    wrench(veh, q, qd, U, M, b, sc.qdd, w)
    r = sc.rhs
    for k in range(9):
        s_ = -b[k]
        for j in range(7):
            s_ += B[k, j] * w[j]
        r[k] = s_
    if veh.drag[0] != 0.0 or veh.drag[1] != 0.0 or veh.drag[2] != 0.0:
        _add_drag(veh, q, qd, r)
    gust_force(gust, t, sc.fg)
    for i in range(3):
        r[i] += sc.fg[i]
    _chol_solve(M, r, acc)  # M is overwritten (recomputed at the next stage)
    return True


@numba.njit(cache=True)
def _add_drag(veh, q, qd, r):  # pragma: no cover - compiled
    """Add ``-R diag(drag) R^T pdot`` (:meth:`DynamicUAM.drag_force`) to ``r[:3]``."""
    c0, s0 = math.cos(q[3]), math.sin(q[3])
    c1, s1 = math.cos(q[4]), math.sin(q[4])
    c2, s2 = math.cos(q[5]), math.sin(q[5])
    R = np.array([[c2 * c1, c2 * s1 * s0 - s2 * c0, c2 * s1 * c0 + s2 * s0],
                  [s2 * c1, s2 * s1 * s0 + c2 * c0, s2 * s1 * c0 - c2 * s0],
                  [-s1, c1 * s0, c1 * c0]])
    vb = np.zeros(3)
    for i in range(3):
        for k in range(3):
            vb[i] += R[k, i] * qd[k]
        vb[i] *= veh.drag[i]
    for i in range(3):
        for k in range(3):
            r[i] -= R[i, k] * vb[k]


@numba.njit(cache=True)
def _sample(n, q, grid, veh, law, rec, sc, z):  # pragma: no cover - compiled
    """Record the error at ``t_n`` and close the memory of the step that ended there."""
    qk = _kinematic_config(q, sc.qk)
    h = sc.h
    fkine_nb(veh.conv, qk, veh.L, h)
    dt = grid.t[1] - grid.t[0]
    for i in range(3):
        rec.h[n, i] = h[i]
        rec.e[n, i] = grid.pos[n, i] + grid.stepv[n, i] - h[i]
        rec.e_left[n, i] = grid.pos[n, i] + (grid.stepv[n - 1, i] if n > 0
                                             else grid.stepv[0, i]) - h[i]
    if n > 0:
        kz = sc.kz
        for i in range(3):
            z[i] += dt / 6.0 * (kz[0, i] + 2.0 * kz[1, i] + 2.0 * kz[2, i] + kz[3, i])
    if not law.fractional:
        return
    sl = rec.slope
    if n > 0:
        for i in range(3):
            sl[n - 1, i] = (rec.e_left[n, i] - rec.e[n - 1, i]) / dt
    w0 = law.w0
    wh = law.wh
    hist = sc.hist
    for i in range(3):
        a0 = 0.0
        ah = 0.0
        a1 = 0.0
        d0 = 0.0
        dh = 0.0
        d1 = 0.0
        for j in range(n):
            k = n - j
            sj = sl[j, i]
            a0 += w0[0, k] * sj
            ah += wh[0, k] * sj
            a1 += w0[0, k + 1] * sj
            d0 += w0[1, k] * sj
            dh += wh[1, k] * sj
            d1 += w0[1, k + 1] * sj
        jI = 0.0
        jD = 0.0
        for m in law.jump_n:
            if m > n:
                break
            if m == 0:
                jI += law.v[0, n] * rec.e[0, i]
            else:
                a = rec.e[m, i] - rec.e_left[m, i]
                jI += law.v[0, n - m] * a
                jD += law.v[1, n - m] * a
        hist[0, 0, i] = a0 + jI
        hist[1, 0, i] = ah + jI
        hist[2, 0, i] = a1 + jI
        hist[0, 1, i] = d0 + jD
        hist[1, 1, i] = dh + jD
        hist[2, 1, i] = d1 + jD


@numba.njit(cache=True)
def _check(veh, q, qd, rec):  # pragma: no cover - compiled
    """The stop status of an accepted state (:data:`OK` if valid); `info` names it."""
    for k in range(9):
        if not (math.isfinite(q[k]) and math.isfinite(qd[k])):
            rec.info[0] = k
            rec.info[1] = q[k]
            return OVERFLOW
    for k in (3, 4):
        if abs(q[k]) > veh.max_tilt:
            rec.info[0] = k
            rec.info[1] = q[k]
            return TILT
    for j in range(3):
        if not (veh.jlo[j] <= q[6 + j] <= veh.jhi[j]):
            rec.info[0] = 6 + j
            rec.info[1] = q[6 + j]
            return JOINT
    return OK


@numba.njit(cache=True, nogil=True)
def run(grid, veh, law, gust, q0, qd0, rec):  # pragma: no cover - compiled
    """Integrate the closed loop over the grid from ``(q0, qd0)``; fills `rec`."""
    sc = _scratch()
    t = grid.t
    N = t.shape[0] - 1
    q = q0.copy()
    qd = qd0.copy()
    z = np.zeros(3)
    a = np.empty((4, 9))
    U = np.empty(7)
    w = np.empty(7)
    Us = np.empty(7)
    ws = np.empty(7)
    qs = np.empty(9)
    qds = np.empty(9)
    vs = np.empty((4, 9))
    rec.status[0] = OK
    rec.last[0] = N + 1
    # stage 0 as a typed int64, like the later stages' index: the literal 0 typed the
    # tuple (Literal[int](0), int64, float64), and numba compiled _stage twice
    first = np.int64(0)
    for n in range(N + 1):
        _sample(n, q, grid, veh, law, rec, sc, z)
        if not _stage((first, n, t[n]), (q, qd, z), grid, veh, law, gust, rec, sc,
                      (a[0], U, w)):
            rec.status[0] = SINGULAR
            rec.last[0] = n
            return
        for k in range(9):
            rec.q[n, k] = q[k]
            rec.qdot[n, k] = qd[k]
        for j in range(7):
            rec.U[n, j] = U[j]
            rec.w[n, j] = w[j]
        if n == N:
            return
        dt = t[n + 1] - t[n]
        # the classical RK4 on (q, qd): velocities of the stages are qd + h c_s a_(s-1)
        for k in range(9):
            vs[0, k] = qd[k]
        for s in range(1, 4):
            hc = dt * _C[s]
            for k in range(9):
                vs[s, k] = qd[k] + hc * a[s - 1, k]
                qs[k] = q[k] + hc * vs[s - 1, k]
                qds[k] = vs[s, k]
            if not _stage((s, n, t[n] + hc), (qs, qds, z), grid, veh, law, gust, rec,
                          sc, (a[s], Us, ws)):
                rec.status[0] = SINGULAR
                rec.last[0] = n + 1
                return
        for k in range(9):
            q[k] += dt / 6.0 * (vs[0, k] + 2.0 * vs[1, k] + 2.0 * vs[2, k] + vs[3, k])
            qd[k] += dt / 6.0 * (a[0, k] + 2.0 * a[1, k] + 2.0 * a[2, k] + a[3, k])
        status = _check(veh, q, qd, rec)
        if status != OK:
            rec.status[0] = status
            rec.last[0] = n + 1
            return
