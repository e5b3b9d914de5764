r"""The paper's task-space PID and FOPID as the outer loop of the dynamic model.

:func:`simulate_dynamic` closes the loop of eq. (5) (PID) or eq. (16) (FOPID),
``U = J#(q) (hd' + kp e + ki I(e) + kd D(e))``, around :class:`DynamicUAM` with
:class:`InnerLoops` turning ``U`` into thrust and torques. The controller is the
user's :class:`uam.PIDController` or :class:`uam.FOPIDController` (gains,
fractional orders, ``ik``/``damping``/``weights``), the paper's continuous-time
law, evaluated at every stage of the classical RK4 that integrates the plant:

* ``e = hd - h`` with ``h`` the kinematic model's end effector (``"geometric"``
  convention of :class:`uam.UAM`) at :meth:`DynamicUAM.kinematic_config` of the
  stage's state: the paper's measurement, which neglects the tilt of the
  vehicle (eq. 3); the reference's steps as at the step's start;
* the PID's integral is a state of the same RK4 (``z' = e``) and its
  ``"ideal"`` derivative the measured ``hd' - hdot`` (``hdot = J(q) u``, ``u``
  the stage's yaw-frame velocities and rates);
* the FOPID's ``"exact"`` operators are the product integration of the
  piecewise-linear error with its jumps, as in the kinematic simulator: the
  completed intervals' slopes and the reference jumps from the grid, the
  current interval's partial contribution from the stage's own error
  (:mod:`uam.dynamics.memory`). The stage's error depends on its positions
  only, so the law is explicit (the kinematic run, where ``U`` is the velocity,
  iterates instead).

Convergence in ``dt`` (``tests/uam/test_dynamics_closed_loop.py``): on a smooth
reference the ISE converges with order 2 (PID) and about 1.25 (FOPID, the
``2 - mu`` of the L1 scheme). After a reference step the FOPID's ``D^mu`` of the
jump, ``kd a (t - t_k)^-mu / Gamma(1 - mu)``, is an unbounded command: its grid
average over the first step grows like ``dt^-mu``, and the response converges
slowly (order about 0.5 at ``dt`` of a few ms without actuator saturation,
rising to 1.3 below 0.3 ms); where the kick saturates the rotors and joint
motors the ISE after the step has not settled at ``dt = 0.3`` ms (on a 0.8 s
test with a 1 cm step, not at 78 us either; the paper
scenario's FOPID z ISE with the rated payload, 5 rad/s, 0.05 m pulse: 1.26e-3,
1.15e-3, 1.09e-3, 1.01e-3, 1.13e-3 at ``dt = 5, 2.5, 1.25, 0.625, 0.3125`` ms;
the PID's moves by 1e-8 relative). Not the jump alone: a 1 cm smoothstep over
20 ms, which also saturates the rotors for about 25 ms, leaves 0.2-0.5 % between
successive halvings with erratic orders; without saturation
(``InnerLoops(saturate=False)``) the kick's response converges (slowly, as above),
with the rotors' limits alone (the joint motors' lifted) it does not. The common
factor is the rotors' saturation during the FOPID's fast transient. The paper
scenario's study on this model (``analysis.dynamic_study``) therefore gives the
pulse smooth edges of 0.5 s (``uam.paper.trajectory(rise_time=0.5)``), at which
no actuator saturates and the improvement moves by less than 0.01 point from
``dt = 5`` to 2.5 ms.

The run is the compiled loop of :mod:`uam.dynamics.kernel`; ``implementation=
"python"`` runs the plain-Python reference (:func:`track_velocity` with
:meth:`InnerLoops.wrench`), which agrees with it to round-off. With ideal inner
loops the configuration obeys eq. (3), so the ISE tends to the kinematic one as
the bandwidths grow (shown in ``tests/uam/test_dynamics_outer.py``). Only these
two realisations are implemented on the dynamic model; the others are refused.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fotf.config import get_default, register_default

from ..batch_threads import batch_threads
from ..controllers import FOPIDController, PIDController
from ..fractional_memory import product_weights
from ..kinematics import UAM
from ..simulate import _OTHER_MODELS, SimulationDivergedError, SimulationResult
from ..trajectory import Trajectory
from .derivation import Q_NAMES
from .disturbance import Gust
from .inner import MAX_STEP_BANDWIDTH, InnerLoops, track_velocity
from .kernel import JOINT, OK, STOP_REASONS, TILT, Gust1Cos, OuterLaw, Record, Vehicle, run
from .memory import stage_weights
from .model import DynamicUAM

__all__ = ["DynamicStopError", "simulate_dynamic", "simulate_dynamic_batch"]

#: the exact FOPID's history sums cost O(N^2) (about 9e-9 N^2 s on this machine for a
#: PID+FOPID pair): at most this many grid steps per run
register_default("uam.dynamics.max_fractional_steps", 100_000)
#: floats kept per grid point (histories, weights)
_PER_POINT = 2 * 9 + 2 * 7 + 4 * 3 + 6


def _check(controller: Any) -> None:
    if isinstance(controller, PIDController):
        if controller.derivative != "ideal":
            raise ValueError("on the dynamic model the PID's derivative must be 'ideal' (the "
                             f"only realisation implemented there), got "
                             f"{controller.derivative!r}")
    elif isinstance(controller, FOPIDController):
        if controller.realisation != "exact":
            raise ValueError("on the dynamic model the FOPID's realisation must be 'exact' "
                             "(the only one implemented there), got "
                             f"{controller.realisation!r}")
    else:
        raise TypeError("controller must be a PIDController or FOPIDController, got "
                        f"{type(controller).__name__}")
    if controller.null_gain != 0.0 or controller.feedforward != "smooth":
        raise ValueError("on the dynamic model the controller must have null_gain = 0 and "
                         f"the smooth feed-forward, got null_gain={controller.null_gain!r}, "
                         f"feedforward={controller.feedforward!r}")


class _Law:
    """The outer law at every Runge-Kutta stage (the plain-Python reference).

    :func:`track_velocity` calls :meth:`sample` at each grid time ``t_n`` with the
    accepted state, then the law at the four stages of the step in order; the
    stage's index is counted here. The PID's integral is a state of the same RK4
    (its stage values ``z_n + h a_s e_(s-1)``); the FOPID's operators are
    :mod:`uam.dynamics.memory`'s stage values.
    """

    _C = (0.0, 0.5, 0.5, 1.0)
    _A = (0.0, 0.5, 0.5, 1.0)  # the classical RK4: stage s adds h a_s k_(s-1)

    def __init__(self, controller: Any, kin: UAM, traj: Trajectory, t: NDArray) -> None:
        self.kin, self.traj, self.t = kin, traj, t
        self.dt = dt = float(t[1] - t[0])
        self.kp, self.ki, self.kd = (np.asarray(getattr(controller, k), float) * np.ones(3)
                                     for k in ("kp", "ki", "kd"))
        self.winv = 1.0 / np.asarray(controller.weights, float)
        self.lam2 = controller.damping**2 if controller.ik == "dls" else 0.0
        n = t.size
        self.hd_r = traj.hd(t)  # (n, 3)
        self.hd_l = traj.hd(t, side="left")
        self.stepv = traj.step_sum(t)
        self.e = np.zeros((n, 3))
        self.e_left = np.zeros((n, 3))
        self.h = np.zeros((n, 3))
        self.n = 0
        self.stage = 0
        self.z = np.zeros(3)  # the PID's integral state at t_n
        self.k_z = np.zeros((4, 3))  # its stage slopes (the stage errors)
        self.fractional = isinstance(controller, FOPIDController)
        if self.fractional:
            orders = (-controller.lam, controller.mu)
            self.w0 = [stage_weights(a, n + 1, dt, 0.0) for a in orders]
            self.wh = [stage_weights(a, n, dt, 0.5) for a in orders]
            self.v = [product_weights(a, n, dt)[1] for a in orders]
            self.slope = np.zeros((n, 3))
            self.jumps = np.zeros((2, n, 3))  # integral (with e(0)) and derivative
            self.hist = np.zeros((3, 2, 3))  # stage offsets 0, 1/2, 1; channel; axis

    def sample(self, t: float, q: NDArray, qd: NDArray) -> None:
        """Record the error at grid time ``t_n``; close the previous step's memory."""
        n = self.n
        if n >= self.t.size or abs(t - self.t[n]) > 1e-9 * max(1.0, abs(t)):
            raise RuntimeError(f"the law was called at t = {t} out of order")
        if n > 0 and self.stage != 4:
            raise RuntimeError(f"the law saw {self.stage} stages of the step, not 4")
        self.n += 1
        self.stage = 0
        h = self.kin.fkine(DynamicUAM.kinematic_config(q))
        self.h[n] = h
        e, e_left = self.hd_r[n] - h, self.hd_l[n] - h
        self.e[n], self.e_left[n] = e, e_left
        if n > 0:
            kz = self.k_z
            self.z = self.z + self.dt / 6.0 * (kz[0] + 2.0 * kz[1] + 2.0 * kz[2] + kz[3])
        if not self.fractional:
            return
        if n > 0:
            self.slope[n - 1] = (e_left - self.e[n - 1]) / self.dt
        self.jumps[0, n] = e if n == 0 else e - e_left
        self.jumps[1, n] = 0.0 if n == 0 else e - e_left
        for ch in range(2):
            w0, wh, v = self.w0[ch], self.wh[ch], self.v[ch]
            jump = v[n::-1] @ self.jumps[ch, : n + 1]
            s = self.slope[:n]
            self.hist[0, ch] = w0[n:0:-1] @ s + jump
            self.hist[1, ch] = wh[n:0:-1] @ s + jump
            self.hist[2, ch] = w0[n + 1:1:-1] @ s + jump

    def __call__(self, t: float, q: NDArray, qd: NDArray) -> NDArray:
        """The command ``U`` at the next stage (the reference's steps as at the step's start)."""
        s = self.stage
        if s >= 4:
            raise RuntimeError("the law was called for a fifth stage of one step")
        self.stage += 1
        n = self.n - 1
        qk = DynamicUAM.kinematic_config(q)
        h, J = self.kin.fkine(qk), self.kin.jacobian(qk)
        hdd = self.traj.hd_dot(t)
        e = self.traj.smooth(t) + self.stepv[n] - h
        self.k_z[s] = e
        if self.fractional:  # history + the partial interval's exact term
            c, row = self._C[s], (0, 1, 1, 2)[s]
            slope = (e - self.e[n]) / (c * self.dt) if c > 0.0 else np.zeros(3)
            vI, vD = (self.hist[row, ch] + slope * (0.0, self.wh[ch][0], self.wh[ch][0],
                                                    self.w0[ch][1])[s] for ch in range(2))
        else:  # the integral state's stage value, the measured derivative hd' - J u
            vI = self.z + self.dt * self._A[s] * self.k_z[s - 1] if s > 0 else self.z
            cy, sy = math.cos(q[5]), math.sin(q[5])
            u = np.array([cy * qd[0] + sy * qd[1], -sy * qd[0] + cy * qd[1], qd[2],
                          qd[5], qd[6], qd[7], qd[8]])
            vD = hdd - J @ u
        v = hdd + self.kp * e + self.ki * vI + self.kd * vD
        Jw = J * self.winv
        return Jw.T @ np.linalg.solve(Jw @ J.T + self.lam2 * np.eye(3), v)


class DynamicStopError(SimulationDivergedError):
    """The dynamic state left the model's validity; the run up to there is kept.

    A :class:`uam.SimulationDivergedError` (``t`` the last valid sample's time,
    ``state`` its kinematic configuration) with the reason in the message and
    the samples up to ``t`` in :attr:`result`.

    Attributes
    ----------
    reason : str
        What left its range, and the range.
    result : uam.SimulationResult
        The run up to the last valid sample.
    """

    def __init__(self, message: str, t: float, state: NDArray, reason: str,
                 result: SimulationResult) -> None:
        super().__init__(message, t, state)
        self.reason = reason
        self.result = result


def _vehicle(model: DynamicUAM, loops: InnerLoops) -> Vehicle:
    from ..kinematics import CONVENTIONS

    p = model.params
    A = p.mixer()
    lim = np.asarray(p.joint_limits, dtype=float)
    return Vehicle(model.compiled_kernels().p, UAM(p.lengths).params.as_array(),
                   CONVENTIONS.index("geometric"), loops.velocity_bandwidth,
                   loops.attitude_bandwidth, loops.joint_bandwidth, loops.saturate, A,
                   np.linalg.inv(A), float(p.thrust_min), float(p.thrust_max),
                   np.asarray(p.joint_torque_max, dtype=float), np.asarray(p.drag, dtype=float),
                   float(p.max_tilt), lim[:, 0].copy(), lim[:, 1].copy())


def _outer_law(controller: Any, t: NDArray, grid: Any) -> OuterLaw:
    n, dt = t.size, float(t[1] - t[0])
    three = [np.asarray(getattr(controller, k), float) * np.ones(3) for k in ("kp", "ki", "kd")]
    fractional = isinstance(controller, FOPIDController)
    if fractional:
        orders = (-controller.lam, controller.mu)
        w0 = np.array([stage_weights(a, n + 1, dt, 0.0) for a in orders])
        wh = np.array([stage_weights(a, n, dt, 0.5) for a in orders])
        v = np.array([product_weights(a, n, dt)[1] for a in orders])
    else:
        w0 = wh = v = np.zeros((2, 1))
    jump_n = np.concatenate([[0], np.flatnonzero(np.any(grid.jump[1:] != 0.0, axis=1)) + 1])
    return OuterLaw(*three, 1.0 / np.asarray(controller.weights, float),
                    controller.damping**2 if controller.ik == "dls" else 0.0, fractional,
                    w0, wh, v, jump_n.astype(np.int64))


def _gust(disturbance: Gust | None) -> Gust1Cos:
    if disturbance is None:
        return Gust1Cos(0.0, 1.0, np.zeros(3))
    return Gust1Cos(disturbance.start, disturbance.duration,
                    disturbance.amplitude * np.asarray(disturbance.direction))


@dataclass(frozen=True)
class _Prepared:
    """One run's checked arguments and start, shared by the single and the batch runs."""

    model: DynamicUAM
    controller: Any
    trajectory: Trajectory
    loops: InnerLoops
    disturbance: Gust | None
    implementation: str
    t: NDArray
    dt: float
    q_start: NDArray
    rate0: NDArray


def _kernel_inputs(p: _Prepared, grid: Any = None, veh: Vehicle | None = None) -> tuple:
    """The compiled loop's arguments ``(grid, veh, law, gust, q0, qd0, rec)`` for run `p`.

    `grid` and `veh` depend only on the trajectory, grid, model and loops: a batch
    passes them once for all its members.
    """
    from ..simulate import _sample_reference

    grid = _sample_reference(p.trajectory, p.t, "rk4") if grid is None else grid
    veh = _vehicle(p.model, p.loops) if veh is None else veh
    n = p.t.size
    rec = Record(*(np.zeros((n, k)) for k in (9, 9, 7, 7, 3, 3, 3, 3)),
                 np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64), np.zeros(2))
    return (grid, veh, _outer_law(p.controller, p.t, grid), _gust(p.disturbance), p.q_start,
            p.rate0, rec)


def _outcome(p: _Prepared, rec: Record) -> tuple:
    """``(last, reason, q, U, h, e, e_left)`` of a compiled run's record."""
    last = int(rec.last[0])
    status = int(rec.status[0])
    reason = None
    if status != OK:
        k, value = int(rec.info[0]), float(rec.info[1])
        prm = p.model.params
        if status == TILT:
            reason = f"{Q_NAMES[k]} = {value:.6g} rad is past max_tilt = {prm.max_tilt:.6g} rad"
        elif status == JOINT:
            lo, hi = prm.joint_limits[k - 6]
            reason = (f"{Q_NAMES[k]} = {value:.6g} rad is outside its joint limits "
                      f"[{lo:.6g}, {hi:.6g}] rad")
        else:
            reason = STOP_REASONS[status]
    return last, reason, rec.q, rec.U, rec.h, rec.e, rec.e_left


def _run_compiled(p: _Prepared) -> tuple:
    args = _kernel_inputs(p)
    run(*args)
    return _outcome(p, args[-1])


def _run_python(p: _Prepared) -> tuple:
    kin = UAM(p.model.params.lengths, convention="geometric")
    law = _Law(p.controller, kin, p.trajectory, p.t)
    force = None if p.disturbance is None else p.disturbance.force
    res = track_velocity(p.model, p.loops, law, p.t, p.q_start, p.rate0, on_step=law.sample,
                         force=force)
    last = res.time.size
    reason = None
    if res.stopped is not None:
        reason = res.stopped.split(": ", 1)[1]
    return last, reason, res.q, res.u, law.h, law.e, law.e_left


_RUNNERS = {"compiled": _run_compiled, "python": _run_python}


def _prepare(model: Any, controller: Any, trajectory: Any, t_final: Any, dt: Any,
             loops: Any, q0: Any, disturbance: Any, implementation: Any,
             members: int = 1) -> _Prepared:
    """Check the arguments of one run (of a batch of `members`) and find its start."""
    from ..simulate import _initial_configuration, _positive_real

    if not isinstance(model, DynamicUAM):
        raise TypeError(f"model must be a DynamicUAM, got {type(model).__name__}")
    if not isinstance(trajectory, Trajectory):
        raise TypeError(f"trajectory must be a uam.Trajectory, got {type(trajectory).__name__}")
    loops = InnerLoops() if loops is None else loops
    if not isinstance(loops, InnerLoops):
        raise TypeError(f"loops must be an InnerLoops, got {type(loops).__name__}")
    _check(controller)
    if disturbance is not None and not isinstance(disturbance, Gust):
        raise TypeError(f"disturbance must be a uam.dynamics.Gust or None, got "
                        f"{type(disturbance).__name__}")
    if implementation not in _RUNNERS:
        raise ValueError(f"implementation must be one of {tuple(_RUNNERS)}, got "
                         f"{implementation!r}")
    t_final, dt = _positive_real(t_final, "t_final"), _positive_real(dt, "dt")
    N = round(t_final / dt)
    if N < 1 or abs(N * dt - t_final) > 1e-9 * t_final:
        raise ValueError(f"t_final must be an integer multiple of dt (t_final={t_final!r}, "
                         f"dt={dt!r})")
    fastest = max(loops.attitude_bandwidth, loops.velocity_bandwidth, loops.joint_bandwidth)
    if dt * fastest > MAX_STEP_BANDWIDTH:
        raise ValueError(
            f"dt = {dt:.3g} s is too long for a loop of {fastest:.3g} rad/s: dt times the "
            f"fastest bandwidth must be at most {MAX_STEP_BANDWIDTH} "
            "(uam.dynamics.inner.MAX_STEP_BANDWIDTH)")
    max_steps = int(get_default("uam.dynamics.max_fractional_steps"))
    if isinstance(controller, FOPIDController) and N > max_steps:
        raise ValueError(
            f"t_final / dt = {N} steps is above uam.dynamics.max_fractional_steps = "
            f"{max_steps} (the exact FOPID's history costs O(N^2) time, about 90 s at the "
            "limit); increase dt, decrease t_final or raise the limit with "
            "fotf.config.set_defaults")
    need = 8.0 * _PER_POINT * (N + 1) * members
    limit = float(get_default("uam.simulate.max_bytes"))
    if not need <= limit:
        runs = "" if members == 1 else f" x {members} runs"
        raise ValueError(
            f"t_final / dt = {N} steps{runs} would need about {need / 1e9:.3g} GB of histories, "
            f"above uam.simulate.max_bytes = {limit / 1e9:.3g} GB; increase dt or decrease "
            "t_final (or raise the limit with fotf.config.set_defaults)")
    t = np.arange(N + 1) * dt
    for ts in trajectory.step_times:
        if 0 < ts <= t_final and abs(ts / dt - round(ts / dt)) > 1e-9 * max(1.0, ts / dt):
            raise ValueError(f"the step time {ts} is not a multiple of dt={dt}")
    kin = UAM(model.params.lengths, convention="geometric")
    qk0 = _initial_configuration(kin, trajectory, q0)
    q_start = np.concatenate([qk0[:3], [0.0, 0.0], qk0[3:]])
    model.check_state(q_start)
    # the rates start at the command of t = 0 with the memory zero (the PID's ideal
    # derivative solved as on the kinematic model, J U (1 + kd) = (1 + kd) hd' + kp e)
    kp = np.asarray(controller.kp, float) * np.ones(3)
    kd = 1.0 + np.asarray(controller.kd, float) if isinstance(controller, PIDController) else 1.0
    e0 = trajectory.hd(0.0) - kin.fkine(qk0)
    J0 = kin.jacobian(qk0)
    Jw = J0 / np.asarray(controller.weights, float)
    lam2 = controller.damping**2 if controller.ik == "dls" else 0.0
    u0 = Jw.T @ np.linalg.solve(Jw @ J0.T + lam2 * np.eye(3),
                                trajectory.hd_dot(0.0) + kp * e0 / kd)
    cy, sy = math.cos(qk0[3]), math.sin(qk0[3])
    rate0 = np.array([cy * u0[0] - sy * u0[1], sy * u0[0] + cy * u0[1], u0[2], 0.0, 0.0,
                      u0[3], u0[4], u0[5], u0[6]])
    return _Prepared(model, controller, trajectory, loops, disturbance, implementation, t, dt,
                     q_start, rate0)


def _finish(p: _Prepared, last: int, reason: str | None, Q9: NDArray, U: NDArray,
            H: NDArray, E: NDArray, EL: NDArray) -> tuple[SimulationResult,
                                                          DynamicStopError | None]:
    """The run's result, and the error to raise when it stopped early (else None)."""
    t, trajectory, controller = p.t, p.trajectory, p.controller
    Q = Q9[:last][:, [0, 1, 2, 5, 6, 7, 8]]
    hd = trajectory.hd(t)
    steps = tuple(ts for ts in trajectory.step_times if 0 < ts <= t[last - 1])
    options = {"model": "dynamic", "loops": p.loops, "payload": p.model.params.payload,
               "ik": controller.ik, "feedforward": controller.feedforward,
               "disturbance": p.disturbance, "implementation": p.implementation}
    res = SimulationResult(t=t[:last].copy(), q=Q, U=U[:last], h=H[:last], hd=hd[:last],
                           e=E[:last], controller=controller.name,
                           realisation=controller.realisation, solver="rk4", dt=p.dt,
                           step_times=steps, options=options, e_left=EL[:last])
    if reason is None:
        return res, None
    ts = float(t[last]) if last < t.size else float(t[-1])
    return res, DynamicStopError(f"dynamic simulation stopped at t = {ts:.6g} s: {reason}",
                                 float(t[last - 1]), Q[-1].copy(), reason, res)




def simulate_dynamic(model: DynamicUAM, controller: PIDController | FOPIDController,
                     trajectory: Trajectory, t_final: float, dt: float,
                     loops: InnerLoops | None = None,
                     q0: ArrayLike | None = None, *, disturbance: Gust | None = None,
                     implementation: str = "compiled") -> SimulationResult:
    """Simulate the dynamic UAM under the paper's task-space controller and inner loops.

    Parameters
    ----------
    model : DynamicUAM
        The plant (its payload in ``model.params``).
    controller : PIDController or FOPIDController
        The outer loop: a PID with the ``"ideal"`` derivative or an ``"exact"``
        FOPID, ``null_gain = 0``, smooth feed-forward (others: ``ValueError``).
    trajectory : Trajectory
        Desired end-effector trajectory; its step times must be grid times.
    t_final, dt : float
        Horizon and step (s), ``t_final`` an integer multiple of `dt`, `dt`
        within :func:`track_velocity`'s limit for `loops`.
    loops : InnerLoops, optional
        Default ``InnerLoops()``.
    q0 : array_like, optional
        Kinematic start configuration ``(7,)`` (roll and pitch start at zero);
        default on the trajectory, the arm at ``UAM().qh``. The rates start at the
        command of ``t = 0`` (as the velocity-lag simulation's lag states).
    disturbance : Gust, optional
        A force on the vehicle (:class:`uam.dynamics.Gust`); default none.
    implementation : {"compiled", "python"}, default "compiled"
        The compiled loop (:mod:`uam.dynamics.kernel`), or the plain-Python
        reference (:func:`track_velocity` with :meth:`InnerLoops.wrench` and
        the law in numpy, some thousand times slower) that checks it.

    Returns
    -------
    SimulationResult
        ``q`` the kinematic coordinates of the dynamic state, ``U`` the commands;
        its :meth:`~uam.SimulationResult.metrics` are those of the kinematic runs.

    Raises
    ------
    TypeError, ValueError
        On bad arguments.
    DynamicStopError
        If the dynamic state leaves the model's validity (a
        :class:`uam.SimulationDivergedError` with the time, the reason and the
        run up to the last valid sample).

    Examples
    --------
    >>> import numpy as np
    >>> from uam import PIDController, Trajectory
    >>> from uam.dynamics import DynamicUAM, InnerLoops, simulate_dynamic
    >>> traj = Trajectory(lambda t: np.array([0.0, 0.3, -0.5]), lambda t: np.zeros(3),
    ...                   steps=[(0.5, 0.1)])
    >>> res = simulate_dynamic(DynamicUAM(), PIDController(3, 0, 0), traj, 3.0, 0.01,
    ...                        InnerLoops(5.0))
    >>> bool(abs(res.e[-1, 0]) < 0.01)
    True
    """
    p = _prepare(model, controller, trajectory, t_final, dt, loops, q0, disturbance,
                 implementation)
    res, error = _finish(p, *_RUNNERS[implementation](p))
    if error is not None:
        raise error
    return res


def _run_members(inputs: list[tuple], threads: int) -> list[bool]:
    """Run the compiled loop of every member on `threads` threads; which members ran.

    The threads take the members in index order from one queue (the PID's and the
    FOPID's runs differ in cost, so no fixed cut); a member whose index is above
    one already failed is not started (the error reported is the lowest failed
    index's, and every member below it is always run). An exception in a thread
    stops the others after their current member and is raised here.
    """
    lock = threading.Lock()
    queue = iter(range(len(inputs)))
    failed = [len(inputs)]  # the lowest failed index so far; -1: stop (an exception)
    ran = [False] * len(inputs)

    def work() -> None:
        try:
            while True:
                with lock:
                    b = next(queue, None)
                if b is None or b > failed[0]:
                    return
                run(*inputs[b])  # nogil: the threads run in parallel
                ran[b] = True
                if inputs[b][-1].status[0] != OK:
                    with lock:
                        failed[0] = min(failed[0], b)
        except BaseException:
            failed[0] = -1  # the other threads stop after their current member
            raise

    if threads <= 1:
        work()
        return ran
    with ThreadPoolExecutor(threads) as pool:  # leaving it joins every thread
        for future in [pool.submit(work) for _ in range(threads)]:
            try:
                future.result()
            except BaseException:  # an interrupt here, or a thread's exception
                failed[0] = -1
                raise
    return ran


def simulate_dynamic_batch(model: DynamicUAM,
                           controllers: Sequence[PIDController | FOPIDController],
                           trajectory: Trajectory, t_final: float, dt: float,
                           loops: InnerLoops | None = None, q0: ArrayLike | None = None, *,
                           disturbance: Gust | None = None) -> list[SimulationResult]:
    """Simulate several controllers on the dynamic UAM at once, on threads (a sweep).

    Each controller's run is :func:`simulate_dynamic`'s compiled run with the same
    `model`, `trajectory`, grid, `loops`, `q0` and `disturbance`: the results are
    equal to the last bit to separate :func:`simulate_dynamic` calls, whatever the
    number of threads. The controllers may mix PIDs and FOPIDs (each must be
    accepted by :func:`simulate_dynamic`). The arguments of every member are
    checked and its inputs built first; then the members' compiled loops
    (:func:`uam.dynamics.kernel.run`, which releases the GIL) run on the threads of
    the knob ``"uam.simulate.batch_threads"`` of :mod:`fotf.config` (the knob of
    :func:`uam.simulate_batch`; default ``None``: all cores, ``NUMBA_NUM_THREADS``;
    :func:`uam.batch_threads.batch_threads`), each thread taking the next member
    in index order. ``benchmarks/bench_dynamics.py`` times 16 runs on 2 threads
    against the 16 runs one by one.

    Parameters
    ----------
    model : DynamicUAM
        The plant.
    controllers : sequence of PIDController or FOPIDController
        One run per controller (at least one).
    trajectory, t_final, dt, loops, q0, disturbance
        As for :func:`simulate_dynamic` (shared by all the runs); the histories of
        all the runs together must fit in ``"uam.simulate.max_bytes"``.

    Returns
    -------
    list of SimulationResult
        In the order of `controllers`.

    Raises
    ------
    TypeError, ValueError
        On bad arguments (the first bad controller's, before any run).
    DynamicStopError
        If some runs leave the model's validity: the error :func:`simulate_dynamic`
        raises for the lowest-indexed of them (its :attr:`~DynamicStopError.result`
        the run up to the stop); members above it may not have been run.

    Examples
    --------
    >>> import numpy as np
    >>> from uam import PIDController, Trajectory
    >>> from uam.dynamics import DynamicUAM, InnerLoops, simulate_dynamic, simulate_dynamic_batch
    >>> traj = Trajectory(lambda t: np.array([0.0, 0.3, -0.5]), lambda t: np.zeros(3),
    ...                   steps=[(0.5, 0.1)])
    >>> ctrls = [PIDController(kp, 0, 0) for kp in (2.0, 3.0, 4.0)]
    >>> runs = simulate_dynamic_batch(DynamicUAM(), ctrls, traj, 1.0, 0.01, InnerLoops(5.0))
    >>> one = simulate_dynamic(DynamicUAM(), ctrls[1], traj, 1.0, 0.01, InnerLoops(5.0))
    >>> bool(np.array_equal(runs[1].e, one.e))
    True
    """
    if not isinstance(controllers, Sequence) or isinstance(controllers, str):
        raise TypeError("controllers must be a sequence of PIDController or FOPIDController, "
                        f"got {type(controllers).__name__}")
    if not controllers:
        raise ValueError("controllers must hold at least one controller, got an empty "
                         "sequence")
    B = len(controllers)
    preps = [_prepare(model, c, trajectory, t_final, dt, loops, q0, disturbance, "compiled",
                      members=B) for c in controllers]
    first = _kernel_inputs(preps[0])
    inputs = [first] + [_kernel_inputs(p, first[0], first[1]) for p in preps[1:]]
    ran = _run_members(inputs, batch_threads(B))
    results = []
    for p, args, done in zip(preps, inputs, ran, strict=True):
        if not done:  # above a failed member: never reached (raised below)
            break
        res, error = _finish(p, *_outcome(p, args[-1]))
        if error is not None:
            raise error
        results.append(res)
    return results


# uam.simulate(model=DynamicUAM(...)) runs here (uam.simulate cannot import this module:
# it imports uam.simulate)
_OTHER_MODELS[DynamicUAM] = simulate_dynamic
