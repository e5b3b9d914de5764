"""Benchmark of the UAM closed-loop simulation (the paper scenario).

Rows (see ``benchmarks/run.py``):

* the whole paper scenario, PID ("ideal") and FOPID ("exact"), 60 s at
  dt = 1 ms, against a plain-Python RK4 loop of the PID run over 2 s,
  extrapolated to 60 s; the error column is the relative ISE error of the
  FOPID run against the Laplace-inversion reference ``e = 2 g(t-20) - 2 g(t-40)``,
  ``g`` the impulse response of ``1 / (s + C(s))`` (mpmath Talbot);
* a batched sweep of 16 FOPID gain sets against 16 single runs. Expect a ratio
  near 1 (measured 0.89 and 0.96): ``simulate_batch`` is a convenience, not a speed-up;
  the time is the members' own work (see ``docs/uam_simulation.rst``, Sweeps).
"""

from __future__ import annotations

import time

import mpmath as mp
import numpy as np
from run import best_of

import uam

KP, KI, KD, LAM, MU = 3.0, 0.1, 1.0, 0.1, 0.8
T_FINAL, DT = 60.0, 1e-3


def _python_pid(model, traj, t_final, dt):
    """Plain Python/numpy RK4 loop of the ideal PID (eq. 9), the baseline."""
    kp, ki = KP / (1 + KD), KI / (1 + KD)
    q = model.qh.copy()
    q[:3] = traj.hd(0.0) - model.fkine(q)
    y = np.concatenate([q, np.zeros(3)])
    n = int(round(t_final / dt))

    def f(y, t, steps):
        e = traj.smooth(t) + steps - model.fkine(y[:7])
        v = traj.hd_dot(t) + kp * e + ki * y[7:]
        J = model.jacobian(y[:7])
        U = J.T @ np.linalg.solve(J @ J.T, v)
        return np.concatenate([model.input_to_rate(y[:7], U), e])

    for k in range(n):
        t = k * dt
        steps = traj.step_sum(t)
        k1 = f(y, t, steps)
        k2 = f(y + dt / 2 * k1, t + dt / 2, steps)
        k3 = f(y + dt / 2 * k2, t + dt / 2, steps)
        k4 = f(y + dt * k3, t + dt, steps)
        y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return y


def _g(t):
    return float(mp.invertlaplace(
        lambda s: 1 / (s + KP + KI * s ** (-LAM) + KD * s**MU), t, method="talbot"))


def _reference_ise():
    """ISE per axis of e = 2 g(t - 20) - 2 g(t - 40) on [20, 60] (Gauss in t = u^5)."""
    mp.mp.dps = 20
    u, w = np.polynomial.legendre.leggauss(40)
    ub = 20.0**0.2
    nodes, weights = 0.5 * ub * (u + 1), 0.5 * ub * w * 5 * (0.5 * ub * (u + 1)) ** 4
    total = 0.0
    for ui, wi in zip(nodes, weights, strict=True):
        tau = ui**5  # time after a step
        g_tau = _g(tau)
        total += wi * ((2 * g_tau) ** 2 + (2 * _g(20.0 + tau) - 2 * g_tau) ** 2)
    return total


def run():
    """Rows ``(name, seconds, baseline_seconds, ratio, error, target)``."""
    model = uam.UAM()
    traj = uam.paper.trajectory()
    pid = uam.PIDController(KP, KI, KD)
    fopid = uam.FOPIDController(KP, KI, KD, LAM, MU)

    def scenario():
        return (uam.simulate(model, pid, traj, T_FINAL, DT),
                uam.simulate(model, fopid, traj, T_FINAL, DT))

    sec, (r_pid, r_fo) = best_of(scenario)  # after a compiling warm-up call
    t_base = 2.0
    t0 = time.perf_counter()
    _python_pid(model, traj, t_base, DT)
    base = (time.perf_counter() - t0) * T_FINAL / t_base
    ise_ref = _reference_ise()
    err = float(np.max(np.abs(r_fo.metrics().ise - ise_ref)) / ise_ref)
    rows = [(
        "paper scenario PID+FOPID(exact), 60 s, dt=1 ms (baseline: Python RK4, 2 s x 30)",
        sec, base, base / sec, err, "seconds <= 1.0, error <= 5e-3",
    )]

    rng = np.random.default_rng(0)
    B = 16
    ctrls = [uam.FOPIDController(kp, KI, kd, LAM, mu)
             for kp, kd, mu in zip(rng.uniform(1, 5, B), rng.uniform(0.2, 2, B),
                                   rng.uniform(0.5, 0.95, B), strict=True)]
    uam.simulate_batch(model, ctrls[:2], traj, 1.0, DT)
    t0 = time.perf_counter()
    batch = uam.simulate_batch(model, ctrls, traj, T_FINAL, DT)
    sec_b = time.perf_counter() - t0
    t0 = time.perf_counter()
    singles = [uam.simulate(model, c, traj, T_FINAL, DT) for c in ctrls]
    sec_s = time.perf_counter() - t0
    diff = max(float(np.max(np.abs(a.e - b.e))) for a, b in zip(batch, singles, strict=True))
    rows.append((f"FOPID(exact) sweep, {B} gain sets x 60 s (baseline: {B} single runs)",
                 sec_b, sec_s, sec_s / sec_b, diff, "error <= 1e-12"))
    return rows


if __name__ == "__main__":
    for row in run():
        print(row)
