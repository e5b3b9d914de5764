"""Metrics against closed-form integrals."""

import math

import numpy as np
import pytest
import scipy.optimize

from uam.metrics import compute_metrics


def test_integrals_of_exponential():
    T = 5.0
    t = np.linspace(0, T, 50001)
    e = np.exp(-t)[:, None] * np.array([1.0, -2.0, 0.5])
    m = compute_metrics(t=t, e=e)
    c2 = np.array([1.0, 4.0, 0.25])
    c1 = np.array([1.0, 2.0, 0.5])
    np.testing.assert_allclose(m.ise, c2 * (1 - math.exp(-2 * T)) / 2, rtol=1e-7)
    np.testing.assert_allclose(m.iae, c1 * (1 - math.exp(-T)), rtol=1e-7)
    np.testing.assert_allclose(m.itae, c1 * (1 - (1 + T) * math.exp(-T)), rtol=1e-7)
    np.testing.assert_allclose(m.itse, c2 * (1 - (1 + 2 * T) * math.exp(-2 * T)) / 4, rtol=1e-7)


def test_jump_not_smeared_with_left_limits():
    # e = 1 on [0, 1), 0 after: sample at t = 1 holds the value after the jump
    t = np.linspace(0, 2, 21)
    e = np.where(t < 1, 1.0, 0.0)[:, None] * np.ones(3)
    e_left = np.where(t <= 1, 1.0, 0.0)[:, None] * np.ones(3)
    np.testing.assert_allclose(compute_metrics(t=t, e=e, e_left=e_left).ise, 1.0)
    assert compute_metrics(t=t, e=e).ise[0] == pytest.approx(0.95)


def test_settling_and_overshoot():
    t = np.linspace(0, 20, 200001)
    zeta, w = 0.5, 2.0
    e = (np.exp(-zeta * t) * np.cos(w * t))[:, None] * np.ones(3)
    m = compute_metrics(t=t, e=e, settle_tol=0.02)
    # last time |e - e_final| > 0.02, near the envelope crossing
    t_env = math.log(50) / zeta
    ef = math.exp(-zeta * 20) * math.cos(w * 20)
    f = lambda x: np.abs(np.exp(-zeta * x) * np.cos(w * x) - ef) - 0.02  # noqa: E731
    grid = np.linspace(t_env - 3, t_env, 30001)
    last = grid[np.nonzero(f(grid) > 0)[0][-1]]
    np.testing.assert_allclose(m.settling_time, last, atol=2e-4)
    res = scipy.optimize.minimize_scalar(lambda x: np.exp(-zeta * x) * np.cos(w * x),
                                         bounds=(0.5, 3.0), method="bounded")
    np.testing.assert_allclose(m.overshoot, (ef - res.fun) / (1 - ef), rtol=1e-6)


def test_effort_and_window():
    t = np.linspace(0, 2, 2001)
    U = np.ones((t.size, 7)) * np.arange(7)
    m = compute_metrics(t=t, e=np.zeros((t.size, 3)), U=U, t_start=0.5, t_end=1.5)
    np.testing.assert_allclose(m.effort_per_input, np.arange(7) ** 2 * 1.0, rtol=1e-12)
    assert m.window == (0.5, 1.5)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"e": np.zeros((5, 2))}, "e must have shape"),
        ({"t_start": 3.0}, "t_start"),
        ({"settle_tol": -1.0}, "settle_tol"),
        ({"event_time": 9.0}, "event_time"),
        ({"U": np.zeros((5, 6))}, "U must have shape"),
    ],
)
def test_bad_input(kwargs, match):
    args = {"t": np.linspace(0, 1, 5), "e": np.zeros((5, 3))}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        compute_metrics(**args)


def test_ise_state_agrees_with_closed_form():
    # P law after a step: e = a exp(-kp (t - ts)), ISE = a^2 (1 - exp(-2 kp T)) / (2 kp)
    import uam

    kp, a, ts, T = 2.0, 0.3, 0.25, 1.0
    traj = uam.Trajectory(lambda t: np.zeros(3), lambda t: np.zeros(3), steps=[(ts, a)])
    res = uam.simulate(uam.UAM(), uam.PIDController(kp, 0, 0), traj, ts + T, 0.01)
    exact = a**2 * (1 - math.exp(-2 * kp * T)) / (2 * kp)
    state = res.metrics(ise_method="state").ise
    trap = res.metrics().ise
    np.testing.assert_allclose(state, exact, rtol=1e-8)   # RK4 order
    np.testing.assert_allclose(trap, exact, rtol=1e-3)    # trapezoid, O(dt^2)
    with pytest.raises(ValueError, match="ise_method"):
        res.metrics(ise_method="simpson")


def test_window_ends_between_samples_are_exact():
    # the integrals run over [t_start, t_end] itself, not the samples inside it
    t = np.linspace(0, 2, 21)
    e = np.column_stack([t, np.ones_like(t), 2 * t])
    U = np.ones((t.size, 7)) * np.arange(7)
    for t0, t1 in ((0.05, 1.37), (0.51, 0.52), (0.0, 1.95), (0.33, 2.0)):
        m = compute_metrics(t=t, e=e, U=U, t_start=t0, t_end=t1)
        # trapezoids are exact for linear |e| and constant e^2, U^2
        np.testing.assert_allclose(m.iae[[0, 2]], [1, 2] * np.array((t1**2 - t0**2) / 2),
                                   rtol=1e-12)
        np.testing.assert_allclose(m.ise[1], t1 - t0, rtol=1e-12)
        np.testing.assert_allclose(m.effort_per_input, np.arange(7) ** 2 * (t1 - t0),
                                   rtol=1e-12)
        assert m.window == (t0, t1)


def test_window_between_samples_with_ise_state():
    import uam

    kp, a, ts = 2.0, 0.3, 0.25
    traj = uam.Trajectory(lambda t: np.zeros(3), lambda t: np.zeros(3), steps=[(ts, a)])
    res = uam.simulate(uam.UAM(), uam.PIDController(kp, 0, 0), traj, 1.5, 0.01)
    for t0, t1 in ((ts + 0.033, ts + 0.771), (ts + 0.412, ts + 0.418)):
        exact = a**2 / (2 * kp) * (math.exp(-2 * kp * (t0 - ts)) - math.exp(-2 * kp * (t1 - ts)))
        np.testing.assert_allclose(res.metrics(t_start=t0, t_end=t1, ise_method="state").ise,
                                   exact, rtol=2e-4)
        np.testing.assert_allclose(res.metrics(t_start=t0, t_end=t1).ise, exact, rtol=2e-3)


def test_non_finite_errors_are_rejected():
    t = np.linspace(0, 1, 11)
    e = np.zeros((11, 3))
    e[4, 1] = np.nan
    with pytest.raises(ValueError, match="e must be finite"):
        compute_metrics(t=t, e=e)
    with pytest.raises(ValueError, match="U must be finite"):
        compute_metrics(t=t, e=np.zeros((11, 3)), U=np.full((11, 7), np.inf))
