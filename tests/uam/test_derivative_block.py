"""The Simulink Derivative block in the closed loop, against a scalar ode3 loop.

The Derivative block's reference page (MathWorks, Simulink / Continuous,
https://www.mathworks.com/help/simulink/slref/derivative.html) defines its output at
every evaluation time ``t``, major or minor, as ``(u(t) - u(T_prev)) / (t - T_prev)``
with ``T_prev`` the last major time step, and 0 at the start. With ``J J# = I`` each
error axis is a scalar loop; with the arm and yaw made expensive in the weighted
inverse (``W = 1e12`` on ``psi, theta1..3``) the end effector moves with the quadrotor
only, ``h = p + const``, so an ode3 step on ``q`` is an ode3 step on ``h`` (up to
``1e-12``). The loop below integrates ``h``, the controller's filter states and the
ISE with the Bogacki-Shampine tableau written out here, the paper's reference (helix
plus a 2 m pulse held through the stages as a Step block does), and evaluates the
Derivative block at each stage from that stage's state.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.uam.test_paper import _oustaloup_ss as _oustaloup_formula
from uam import UAM, FOPIDController, PIDController, Trajectory, paper, simulate

KP, KI, KD, LAM, MU = 3.0, 0.1, 1.0, 0.1, 0.8
DT = 0.01
T_FINAL = 60.0
# arm and yaw frozen: J# moves the quadrotor position only
WEIGHTS = [1.0, 1.0, 1.0, 1e12, 1e12, 1e12, 1e12]
# the four fixed-step tableaux (c, A, b), written out here (Butcher 2008; ode3 is
# Bogacki-Shampine 1989)
TABLEAUX = {
    "euler": ([0.0], [[0.0]], [1.0]),
    "heun": ([0.0, 1.0], [[0, 0], [1.0, 0]], [0.5, 0.5]),
    "bogacki-shampine": ([0.0, 0.5, 0.75], [[0, 0, 0], [0.5, 0, 0], [0, 0.75, 0]],
                         [2 / 9, 1 / 3, 4 / 9]),
    "rk4": ([0.0, 0.5, 0.5, 1.0], [[0, 0, 0, 0], [0.5, 0, 0, 0], [0, 0.5, 0, 0], [0, 0, 1.0, 0]],
            [1 / 6, 1 / 3, 1 / 3, 1 / 6]),
}


def _oustaloup_ss(alpha):
    """(A, B, C, D) of the Oustaloup filter built in test_paper from its formula."""
    sys = _oustaloup_formula(alpha)
    return tuple(np.asarray(m, float) for m in (sys.A, sys.B, sys.C, sys.D))


def _scalar_loop(filt_i, filt_d, t, solver="bogacki-shampine", kd=KD, traj=None):
    """Closed loop ``h' = hd'(t) + kp e + ki yI + kd Deriv[yD]`` on each axis.

    ``filt_i`` / ``filt_d``: ``(A, B, C, D)`` of the integral channel and of the
    filter in front of the Derivative block; ``traj`` the reference (the paper's by
    default). Returns ``(e, e_left, ise_state)`` on the grid ``t``.
    """
    traj = paper.trajectory() if traj is None else traj
    c_s, A_s, b_s = (np.array(m, float) for m in TABLEAUX[solver])
    ns = c_s.size
    AI, BI, CI, DI = filt_i
    AD, BD, CD, DD = filt_d
    nI, nD = AI.shape[0], AD.shape[0]
    h = traj.hd(0.0).copy()  # starts on the trajectory (e(0) = 0)
    xI = np.zeros((nI, 3))
    xD = np.zeros((nD, 3))
    ise = np.zeros(3)
    u_prev = None
    E, EL, IS = [np.zeros(3)], [np.zeros(3)], [ise.copy()]
    for n in range(t.size - 1):
        tn = t[n]
        step = traj.hd(tn) - traj.smooth(tn)  # the Step block's value, held on the step
        e_n = traj.smooth(tn) + step - h
        u_n = (CD @ xD)[0] + DD[0, 0] * e_n
        d_major = np.zeros(3) if u_prev is None else (u_n - u_prev) / DT
        u_prev = u_n
        y0 = (h, xI, xD, ise)
        ks = []
        for s in range(ns):
            h_s, xI_s, xD_s, ise_s = (
                y + DT * sum(A_s[s, r] * ks[r][j] for r in range(s))
                for j, y in enumerate(y0)
            )
            ts = tn + c_s[s] * DT
            e_s = traj.smooth(ts) + step - h_s
            yI = (CI @ xI_s)[0] + DI[0, 0] * e_s
            u_s = (CD @ xD_s)[0] + DD[0, 0] * e_s
            deriv = d_major if c_s[s] == 0.0 else (u_s - u_n) / (c_s[s] * DT)
            v = KP * e_s + KI * yI + kd * deriv
            ks.append((traj.hd_dot(ts) + v, AI @ xI_s + np.outer(BI[:, 0], e_s),
                       AD @ xD_s + np.outer(BD[:, 0], e_s), e_s**2))
        h, xI, xD, ise = (
            y + DT * sum(b_s[s] * ks[s][j] for s in range(ns)) for j, y in enumerate(y0)
        )
        left = traj.smooth(t[n + 1]) + step - h
        E.append(traj.hd(t[n + 1]) - h)
        EL.append(left)
        IS.append(ise.copy())
    return np.array(E), np.array(EL), np.array(IS)


def _trapezoid_ise(e, e_left, t):
    return np.sum(0.5 * np.diff(t)[:, None] * (e[:-1] ** 2 + e_left[1:] ** 2), axis=0)


INTEGRATOR = (np.zeros((1, 1)), np.ones((1, 1)), np.ones((1, 1)), np.zeros((1, 1)))
IDENTITY = (np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1)))


@pytest.mark.slow  # the reference is a plain-Python ode3 loop over 6000 steps
@pytest.mark.parametrize("solver", list(TABLEAUX))
@pytest.mark.parametrize("controller", ["pid", "fopid"])
def test_derivative_block_matches_scalar_loop(controller, solver):
    # ode1 with a Derivative block is unstable for kd >= 1 (major-step recursion
    # e_n+1 = (1 - kp h - kd) e_n + kd e_n-1 has a root outside the unit circle)
    kd = 0.5 if solver == "euler" else KD
    if controller == "pid":
        c = PIDController(KP, KI, kd, derivative="simulink", weights=WEIGHTS)
        filters = (INTEGRATOR, IDENTITY)
    else:
        c = FOPIDController(KP, KI, kd, LAM, MU, realisation="simulink", weights=WEIGHTS)
        filters = (_oustaloup_ss(-LAM), _oustaloup_ss(MU - 1.0))
    # the paper's 60 s under ode3 (the "simulink" variant); for the others the pulse
    # at 5 and 10 s and 15 s in all: both jumps, in a quarter of the reference's steps
    if solver == "bogacki-shampine":
        traj, t_final = paper.trajectory(), T_FINAL
    else:
        traj, t_final = paper.trajectory(step_times=(5.0, 10.0)), 15.0
    res = simulate(UAM(), c, traj, t_final, DT, solver=solver, hold_steps_in_stages=True)
    e, e_left, ise_state = _scalar_loop(*filters, res.t, solver, kd, traj)
    np.testing.assert_allclose(res.e, e, rtol=0, atol=1e-11)
    ise = _trapezoid_ise(e, e_left, res.t)
    np.testing.assert_allclose(res.metrics().ise, ise, rtol=1e-10)
    np.testing.assert_allclose(res.metrics(ise_method="state").ise, ise_state[-1], rtol=1e-10)


def test_held_quotient_is_not_the_derivative_block():
    # the quotient of the major step held through the stages is a different
    # discretisation: for kd = 1 it barely damps the Nyquist mode
    traj = paper.trajectory()
    kw = dict(solver="bogacki-shampine", hold_steps_in_stages=True)
    runs = {d: simulate(UAM(), PIDController(KP, KI, KD, derivative=d), traj, 25.0, DT, **kw)
            for d in ("simulink", "held-quotient")}
    block, held = (runs[d].metrics().ise for d in ("simulink", "held-quotient"))
    assert np.all(held > 3 * block)
    # before the first step both start on the trajectory and stay there
    k = np.searchsorted(runs["simulink"].t, 20.0)
    np.testing.assert_allclose(runs["held-quotient"].e[:k], runs["simulink"].e[:k], atol=1e-3)


@pytest.mark.parametrize("solver", list(TABLEAUX))
@pytest.mark.parametrize("kd", [0.5, 0.9])
def test_step_through_a_derivative_block_closed_form(solver, kd):
    # pure derivative loop e' = -kd Deriv[e] after a step a held through the stages.
    # With A_s,s-1 = c_s the only nonzero entry of each row (all four tableaux), the
    # stage rule makes stage s see the previous stage's slope: k_s = -kd k_(s-1),
    # k_1 = -kd (jump of the last major step) / h. Each major step thus returns the
    # fraction g = sum_s b_s kd^s (-1)^(s-1) of the last change, with alternating
    # sign, and e settles at a / (1 + g) (arm frozen: an RK step on q is one on h).
    c_s, A_s, b_s = TABLEAUX[solver]
    g = sum(b * kd ** (s + 1) * (-1) ** s for s, b in enumerate(b_s))
    a = 0.3
    traj = Trajectory(lambda t: np.zeros(3), lambda t: np.zeros(3), steps=[(0.1, a)])
    c = PIDController(0.0, 0.0, kd, derivative="simulink", weights=WEIGHTS)
    res = simulate(UAM(), c, traj, 3.0, DT,
                   solver=solver, hold_steps_in_stages=True)
    np.testing.assert_allclose(res.e[-1], a / (1.0 + g), rtol=1e-9)
